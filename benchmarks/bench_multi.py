"""Several shapelets per label: what ``max_shapelets_per_label`` buys, per data set.

Issue 16 part 3. For every data set and every k (``--ks``, default 1,2) the
detector is fitted on every fold twice: with weak labels only, and with the
times of 5 training episodes per label (``use_event_times=True``, the
``timed_labels`` of ``skshapelet demo``; every other episode keeps its label
set). Default parameters otherwise, ``random_state=0``.

Data sets (the protocols of ``bench_precision.py``):

- ``sim``: ``make_wiping_episodes(520, raw=False)``, 10-fold ``KFold(shuffle=True,
  random_state=0)``;
- ``hiro``: the HIRO snap assembly crops, ``Downsampler(25)`` inside the
  pipeline, 5-fold ``GroupKFold`` by trial;
- ``contacts``: ``make_contact_episodes(300)`` with the default kinds plus
  ``"two_families"`` (an event with two distinct shapes), 5-fold ``KFold``.

Scores are event precision / recall / F1 (Alg. 7, dt_max 2 s) on the pooled
out-of-fold predictions, labels the union of true and predicted labels. The
fit time ratio k / k=1 is the median over the folds of the ratio of the two
fits of the same fold in this run. For every label it also counts in how many
folds a further shapelet was kept.

Run from the repository root::

    python benchmarks/bench_multi.py [--data sim,hiro,contacts] [--ks 1,2,3]
        [--quick] [--output FILE]

``--quick`` uses 2 folds and fewer episodes (a smoke run, written to
``bench_multi_quick.json``). Writes ``benchmarks/results/bench_multi.json``.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
import warnings
from pathlib import Path

import numpy as np
from _common import git_state, machine_meta, write_results
from sklearn.model_selection import GroupKFold, KFold

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))  # the checkout this script belongs to

from skshapelet import Downsampler, WeakShapeletEventDetector  # noqa: E402
from skshapelet.cli._demo import timed_labels  # noqa: E402
from skshapelet.datasets import (  # noqa: E402
    load_hiro_snap_assembly,
    make_contact_episodes,
    make_wiping_episodes,
)
from skshapelet.metrics import event_precision_recall_fscore  # noqa: E402
from skshapelet.metrics._classification import default_labels  # noqa: E402
from skshapelet.pipeline import make_event_pipeline  # noqa: E402

CONTACT_KINDS = ("oscillating", "double", "ramp", "lookalike", "two_families")


def hiro_folder() -> Path:
    env = os.environ.get("SKSHAPELET_HIRO_DIR")
    return Path(env) if env else REPO.parent / "shared" / "data" / "hiro_snap_assembly"


def load(name, quick):
    """X, y (timed), the fold splits and a model factory for one data set."""
    if name == "sim":
        X, y = make_wiping_episodes(160 if quick else 520, raw=False, random_state=0)
        splits = list(KFold(2 if quick else 10, shuffle=True,
                            random_state=0).split(X))
        return X, y, splits, lambda **kw: WeakShapeletEventDetector(
            random_state=0, **kw)
    if name == "hiro":
        data = load_hiro_snap_assembly(hiro_folder())
        X, y, groups = data.X, data.y, np.asarray(data.groups)
        if quick:
            keep = np.flatnonzero(np.isin(groups, sorted(set(groups))[:20]))
            X, y, groups = [X[i] for i in keep], [y[i] for i in keep], groups[keep]
        splits = list(GroupKFold(n_splits=2 if quick else 5).split(X, groups=groups))
        return X, y, splits, lambda **kw: make_event_pipeline(
            Downsampler(target_rate=25.0),
            WeakShapeletEventDetector(random_state=0, **kw))
    if name == "contacts":
        X, y = make_contact_episodes(100 if quick else 300, kinds=CONTACT_KINDS,
                                     random_state=0)
        splits = list(KFold(2 if quick else 5, shuffle=True,
                            random_state=0).split(X))
        return X, y, splits, lambda **kw: WeakShapeletEventDetector(
            random_state=0, **kw)
    raise SystemExit(f"unknown data set {name!r}")


def detector_of(model):
    return model[-1] if hasattr(model, "steps") else model


def scores(y, preds):
    labels = default_labels(y, preds)
    p, r, f, s = event_precision_recall_fscore(y, preds, dt_max=2.0, labels=labels)
    return {"macro": {"precision": float(np.mean(p)), "recall": float(np.mean(r)),
                      "f1": float(np.mean(f))},
            "labels": {lab: {"precision": float(a), "recall": float(b),
                             "f1": float(c), "n": int(d)}
                       for lab, a, b, c, d in zip(labels, p, r, f, s)}}


def run(name, ks, quick):
    X, y, splits, factory = load(name, quick)
    out = {"n_episodes": len(X), "n_folds": len(splits), "conditions": {}}
    for timed in (False, True):
        preds = {k: [None] * len(X) for k in ks}
        seconds = {k: [] for k in ks}
        kept = {k: {} for k in ks}
        for train, test in splits:
            y_train = [y[i] for i in train]
            fit_y = (timed_labels(y_train, train) if timed
                     else [{lab for lab, *_ in ev} for ev in y_train])
            for k in ks:
                model = factory(max_shapelets_per_label=k, use_event_times=timed)
                start = time.perf_counter()
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    model.fit([X[i] for i in train], fit_y)
                seconds[k].append(time.perf_counter() - start)
                det = detector_of(model)
                for lab, shapes in det.shapelets_per_label_.items():
                    kept[k][lab] = kept[k].get(lab, 0) + (len(shapes) > 1)
                pred = model.predict([X[i] for i in test])
                for j, i in enumerate(test):
                    preds[k][i] = [(e[0], float(e[1])) for e in pred[j]]
        cond = {}
        for k in ks:
            ratio = [a / b for a, b in zip(seconds[k], seconds[ks[0]])]
            cond[str(k)] = {**scores(y, preds[k]),
                            "median_fit_seconds": float(np.median(seconds[k])),
                            "fit_ratio_vs_first": float(np.median(ratio)),
                            "folds_with_extra_shapelet": kept[k]}
        out["conditions"]["timed" if timed else "weak"] = cond
    return out


def print_tables(name, result):
    for cond, block in result["conditions"].items():
        ks = list(block)
        what = ", 5 timed episodes per label" if cond == "timed" else ""
        print(f"\n== {name} ({cond} labels{what}): "
              f"{result['n_episodes']} episodes, {result['n_folds']} folds, "
              "dt_max 2 s ==")
        print(f"{'label':20s}" + "".join(f"{'k=' + k:>22s}" for k in ks)
              + "   extra shapelet kept (folds)")
        print(f"{'':20s}" + "".join(f"{'P    R    F1':>22s}" for _ in ks))
        labels = sorted(set().union(*(block[k]["labels"] for k in ks)))
        for lab in [*labels, "macro"]:
            cells = []
            for k in ks:
                sc = (block[k]["macro"] if lab == "macro"
                      else block[k]["labels"].get(lab))
                cells.append("-" if sc is None else
                             f"{sc['precision']:.3f} {sc['recall']:.3f} "
                             f"{sc['f1']:.3f}")
            extra = ("" if lab == "macro" else "   " + " / ".join(
                str(block[k]["folds_with_extra_shapelet"].get(lab, 0))
                for k in ks[1:]))
            print(f"{lab:20s}" + "".join(f"{c:>22s}" for c in cells) + extra)
        print(f"{'median fit [s]':20s}" + "".join(
            f"{block[k]['median_fit_seconds']:>22.2f}" for k in ks))
        print(f"{'fit ratio vs k=' + ks[0]:20s}" + "".join(
            f"{block[k]['fit_ratio_vs_first']:>22.3f}" for k in ks))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", default="sim,hiro,contacts")
    parser.add_argument("--ks", default="1,2",
                        help="values of max_shapelets_per_label, the first is "
                        "the reference of the fit time ratio")
    parser.add_argument("--quick", action="store_true",
                        help="2 folds, fewer episodes (a smoke run)")
    parser.add_argument("--output", default=None)
    args = parser.parse_args(argv)
    ks = [int(k) for k in args.ks.split(",")]
    results = {}
    for name in args.data.split(","):
        start = time.perf_counter()
        results[name] = run(name, ks, args.quick)
        results[name]["seconds"] = round(time.perf_counter() - start, 1)
        print_tables(name, results[name])
    commit, dirty = git_state()
    output = args.output or ("bench_multi_quick.json" if args.quick
                             else "bench_multi.json")
    write_results(output, {"commit": commit, "dirty": dirty, "quick": args.quick,
                           "machine": machine_meta(), "results": results})


if __name__ == "__main__":
    sys.exit(main())
