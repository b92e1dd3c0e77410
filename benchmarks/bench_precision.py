"""Detection precision: the thesis's rules beside skshapelet's, per label and data set.

Issue 15 measures why 12-24 % of the detections were false and what each change
buys. Every variant is a set of detector parameters; variants that differ only
in detection parameters (``suppression_window``) share one fit per fold.

Data sets (default parameters everywhere, no per-data-set tuning):

- ``sim``: ``make_wiping_episodes(520, raw=False)``, 10-fold ``KFold(shuffle=True,
  random_state=0)``, the protocol of ``skshapelet demo``;
- ``hiro``: the real HIRO snap assembly crops with the data folder's protocol
  (``Downsampler(25)`` inside the pipeline, 5-fold ``GroupKFold`` by trial);
- ``hiro200``: the same crops at their native 200 Hz, no Downsampler (the
  detector's own rate handling);
- ``contacts``: ``make_contact_episodes(300)`` (oscillating, double, ramp and
  look-alike events; 5-fold ``KFold``).

Scores are event precision / recall / F1 (Alg. 7, greedy, dt_max 2 s; HIRO also
0.5 s) on the pooled out-of-fold predictions; labels are the union of true and
predicted labels.

Run from the repository root::

    python benchmarks/bench_precision.py [--data sim,hiro,contacts] [--folds K]
        [--variants thesis,window,new] [--output FILE]

It prints one table per data set (macro and per label, variants side by side)
and writes ``benchmarks/results/bench_precision.json``.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np
from _common import git_state, machine_meta, write_results
from sklearn.model_selection import GroupKFold, KFold

from skshapelet import Downsampler, WeakShapeletEventDetector
from skshapelet.datasets import (
    load_hiro_snap_assembly,
    make_contact_episodes,
    make_wiping_episodes,
)
from skshapelet.metrics import event_precision_recall_fscore
from skshapelet.metrics._classification import default_labels
from skshapelet.pipeline import make_event_pipeline

REPO = Path(__file__).resolve().parents[1]

#: name -> (fit parameters, detection parameters). "thesis" is skshapelet 0.1
#: (the thesis's selection by information gain, the ±len/2 neighbourhood).
VARIANTS = {
    "thesis": ({"selection": "gain"}, {"suppression_window": "half_shapelet"}),
    "window": ({"selection": "gain"}, {"suppression_window": "shapelet"}),
    "new": ({}, {}),
    "selection": ({"selection": "detections",
                   "suppression_window": "half_shapelet"}, {}),
    # the neighbourhood chosen per label at fit time
    "auto": ({"suppression_window": "auto"}, {}),
}


def hiro_folder() -> Path:
    env = os.environ.get("SKSHAPELET_HIRO_DIR")
    return Path(env) if env else REPO.parent / "shared" / "data" / "hiro_snap_assembly"


def load(name, folds):
    """X, y, the fold splits and a model factory for one data set."""
    if name == "sim":
        X, y = make_wiping_episodes(520, raw=False, random_state=0)
        splits = list(KFold(folds or 10, shuffle=True, random_state=0).split(X))
        return X, y, splits, lambda **kw: WeakShapeletEventDetector(
            random_state=0, **kw)
    if name in ("hiro", "hiro200"):
        data = load_hiro_snap_assembly(hiro_folder())
        X, y, groups = data.X, data.y, np.asarray(data.groups)
        splits = list(GroupKFold(n_splits=folds or 5).split(X, groups=groups))
        if name == "hiro":
            return X, y, splits, lambda **kw: make_event_pipeline(
                Downsampler(target_rate=25.0),
                WeakShapeletEventDetector(random_state=0, **kw))
        return X, y, splits, lambda **kw: WeakShapeletEventDetector(
            random_state=0, **kw)
    if name == "contacts":
        X, y = make_contact_episodes(300, random_state=0)
        splits = list(KFold(folds or 5, shuffle=True, random_state=0).split(X))
        return X, y, splits, lambda **kw: WeakShapeletEventDetector(
            random_state=0, **kw)
    raise SystemExit(f"unknown data set {name!r}")


def detector_of(model):
    return model[-1] if hasattr(model, "steps") else model


def supported(params):
    """Drop parameters this version of the detector does not have."""
    names = WeakShapeletEventDetector().get_params()
    return {k: v for k, v in params.items() if k in names}


def run(name, variants, folds):
    X, y, splits, factory = load(name, folds)
    by_fit = {}
    for v in variants:
        fit_params, det_params = VARIANTS[v]
        key = tuple(sorted(supported(fit_params).items()))
        by_fit.setdefault(key, []).append((v, supported(det_params)))
    preds = {v: [None] * len(X) for v in variants}
    fit_seconds = {v: [] for v in variants}
    for key, members in by_fit.items():
        for train, test in splits:
            model = factory(**dict(key))
            weak = [{lab for lab, *_ in y[i]} for i in train]
            start = time.perf_counter()
            model.fit([X[i] for i in train], weak)
            elapsed = time.perf_counter() - start
            for v, det_params in members:
                detector_of(model).set_params(**det_params)
                out = model.predict([X[i] for i in test])
                for j, i in enumerate(test):
                    preds[v][i] = [(e[0], float(e[1])) for e in out[j]]
                fit_seconds[v].append(elapsed)
    result = {"n_episodes": len(X), "n_folds": len(splits), "variants": {}}
    dts = (2.0, 0.5) if name.startswith("hiro") else (2.0,)
    for v in variants:
        labels = default_labels(y, preds[v])
        entry = {"median_fit_seconds": float(np.median(fit_seconds[v])),
                 "params": {"fit": supported(VARIANTS[v][0]),
                            "detect": supported(VARIANTS[v][1])}}
        for dt in dts:
            p, r, f, s = event_precision_recall_fscore(y, preds[v], dt_max=dt,
                                                       labels=labels)
            entry[f"dt_{dt:g}"] = {
                "macro": {"precision": float(np.mean(p)), "recall": float(np.mean(r)),
                          "f1": float(np.mean(f))},
                "labels": {lab: {"precision": float(a), "recall": float(b),
                                 "f1": float(c), "n": int(d)}
                           for lab, a, b, c, d in zip(labels, p, r, f, s)},
                "n_pred": int(sum(len(e) for e in preds[v])),
            }
        result["variants"][v] = entry
    return result


def print_table(name, result):
    variants = list(result["variants"])
    for dt_key in [k for k in result["variants"][variants[0]] if k.startswith("dt_")]:
        print(f"\n== {name}: {result['n_episodes']} episodes, "
              f"{result['n_folds']} folds, {dt_key.replace('_', ' = ')} s ==")
        head = f"{'label':20s}" + "".join(f"{v:>22s}" for v in variants)
        print(head)
        print(f"{'':20s}" + "".join(f"{'P    R    F1':>22s}" for _ in variants))
        rows = sorted(result["variants"][variants[0]][dt_key]["labels"])
        for lab in [*rows, "macro"]:
            cells = []
            for v in variants:
                block = result["variants"][v][dt_key]
                sc = block["macro"] if lab == "macro" else block["labels"].get(lab)
                cells.append("-" if sc is None else
                             f"{sc['precision']:.3f} {sc['recall']:.3f} {sc['f1']:.3f}")
            print(f"{lab:20s}" + "".join(f"{c:>22s}" for c in cells))
        print(f"{'detections':20s}" + "".join(
            f"{result['variants'][v][dt_key]['n_pred']:>22d}" for v in variants))
    print(f"{'median fit [s]':20s}" + "".join(
        f"{result['variants'][v]['median_fit_seconds']:>22.2f}" for v in variants))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", default="sim,hiro,contacts")
    parser.add_argument("--variants", default=",".join(VARIANTS))
    parser.add_argument("--folds", type=int, default=None,
                        help="override the number of folds (quick runs)")
    parser.add_argument("--output", default="bench_precision.json")
    args = parser.parse_args(argv)
    variants = args.variants.split(",")
    results = {}
    for name in args.data.split(","):
        start = time.perf_counter()
        results[name] = run(name, variants, args.folds)
        results[name]["seconds"] = round(time.perf_counter() - start, 1)
        print_table(name, results[name])
    commit, dirty = git_state()
    write_results(args.output, {"commit": commit, "dirty": dirty,
                                "machine": machine_meta(), "results": results})


if __name__ == "__main__":
    sys.exit(main())
