"""A few timed labels: weak-only, 5 random and 5 suggested timed episodes per label.

Issue 29 measures what the times of at most 5 training episodes per label buy
when the detector both chooses its shapelets with them and learns where each
label's event lies in its shapelet (``Shapelet.time_offset``), and whether the
episodes that ``WeakShapeletEventDetector.suggest_episodes_to_time`` names are
better to time than random ones. Per fold (default parameters, ``random_state=0``):

- ``weak``: the weak fit (label sets only);
- ``random``: ``use_event_times=True`` with the true times of 5 random training
  episodes per label (the ``timed_labels`` rule of ``skshapelet demo`` on a
  shuffled training set; an episode serves every label it holds), seeds 0..4;
- ``suggested_<strategy>``: ``use_event_times=True`` with the true times of the
  episodes that the weak fit's ``suggest_episodes_to_time(X, y, n_per_label=5,
  strategy=...)`` names (their complete ground truth, as a user who times every
  event in them); ``--strategies quantiles,medoids,farthest``.

Every other training episode keeps its label set. Scores are event precision /
recall / F1 (Alg. 7, greedy) at dt_max 2 s and 0.5 s on the pooled
out-of-fold predictions, per label and macro (labels: the union of true and
predicted); ``random`` is reported per seed and as the mean over seeds.

Data sets:

- ``sim``: ``make_wiping_episodes(520, raw=False)``, 5-fold ``KFold(shuffle=True,
  random_state=0)``;
- ``hiro``: the HIRO snap assembly crops with the data folder's protocol
  (``Downsampler(25)`` inside the pipeline, 5-fold ``GroupKFold`` by trial).

Run from the repository root::

    python benchmarks/bench_timed.py [--data sim,hiro] [--seeds 5] [--folds K]
        [--strategies quantiles,medoids] [--quick] [--output FILE]

(``--seeds 0`` skips the random condition; the stored runs used ``--folds 3``.)

``--quick`` (a smoke run: 200 simulated episodes, 2 folds, 2 seeds) writes
``bench_timed_quick.json``; the full run ``bench_timed.json``.
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings

import numpy as np
from _common import git_state, machine_meta, write_results
from bench_precision import hiro_folder
from sklearn.model_selection import GroupKFold, KFold

from skshapelet import Downsampler, WeakShapeletEventDetector
from skshapelet.cli._demo import timed_labels
from skshapelet.datasets import load_hiro_snap_assembly, make_wiping_episodes
from skshapelet.metrics import event_precision_recall_fscore
from skshapelet.metrics._classification import default_labels
from skshapelet.pipeline import make_event_pipeline

N_PER_LABEL = 5
DTS = (2.0, 0.5)


def load(name, quick, folds):
    """X, y (timed), the fold splits and a model factory for one data set."""
    if name == "sim":
        X, y = make_wiping_episodes(200 if quick else 520, raw=False,
                                    random_state=0)
        splits = list(KFold(folds or (2 if quick else 5), shuffle=True,
                            random_state=0).split(X))
        return X, y, splits, lambda **kw: WeakShapeletEventDetector(
            random_state=0, **kw)
    if name == "hiro":
        data = load_hiro_snap_assembly(hiro_folder())
        X, y, groups = data.X, data.y, np.asarray(data.groups)
        splits = list(GroupKFold(n_splits=folds or (2 if quick else 5)).split(
            X, groups=groups))
        return X, y, splits, lambda **kw: make_event_pipeline(
            Downsampler(target_rate=25.0),
            WeakShapeletEventDetector(random_state=0, **kw))
    raise SystemExit(f"unknown data set {name!r}")


def detector_of(model):
    return model[-1] if hasattr(model, "steps") else model


def weak(y):
    return [{label for label, *_ in ev} for ev in y]


def random_timed(y_train, seed):
    """5 random training episodes per label keep their times (demo's rule)."""
    order = np.random.RandomState(seed).permutation(len(y_train))
    shuffled = timed_labels([y_train[i] for i in order], order, N_PER_LABEL)
    out = [None] * len(y_train)
    for j, i in enumerate(order):
        out[i] = shuffled[j]
    return out


def suggested_timed(model, X_train, y_train, strategy="quantiles"):
    """The episodes the weak fit suggests keep their (true) times."""
    table = model.suggest_episodes_to_time(X_train, weak(y_train),
                                           n_per_label=N_PER_LABEL,
                                           strategy=strategy)
    out = weak(y_train)
    for i in sorted(set(table["episode"])):
        out[i] = list(y_train[i])
    return out, table


def fit(factory, X, y, **kw):
    model = factory(**kw)
    start = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        model.fit(X, y)
    return model, time.perf_counter() - start


def scores(y, preds):
    labels = default_labels(y, preds)
    out = {}
    for dt in DTS:
        p, r, f, s = event_precision_recall_fscore(y, preds, dt_max=dt,
                                                   labels=labels)
        out[f"dt_{dt:g}"] = {
            "macro": {"precision": float(np.mean(p)), "recall": float(np.mean(r)),
                      "f1": float(np.mean(f))},
            "labels": {lab: {"precision": float(a), "recall": float(b),
                             "f1": float(c), "n": int(d)}
                       for lab, a, b, c, d in zip(labels, p, r, f, s)}}
    return out


def mean_of(blocks):
    """The mean of several score blocks (the random seeds), macro and per label."""
    out = {}
    for dt_key in blocks[0]:
        macro = {k: float(np.mean([b[dt_key]["macro"][k] for b in blocks]))
                 for k in ("precision", "recall", "f1")}
        labels = sorted(set().union(*(b[dt_key]["labels"] for b in blocks)))
        per = {}
        for lab in labels:
            have = [b[dt_key]["labels"][lab] for b in blocks
                    if lab in b[dt_key]["labels"]]
            per[lab] = {k: float(np.mean([h[k] for h in have]))
                        for k in ("precision", "recall", "f1")}
            per[lab]["n"] = have[0]["n"]
        out[dt_key] = {"macro": macro, "labels": per}
    return out


def offsets_of(models):
    """Median over folds of every label's learned time offset and spread."""
    per = {}
    for m in models:
        for lab, s in detector_of(m).shapelets_.items():
            per.setdefault(lab, []).append((s.time_offset, s.time_offset_spread,
                                            s.n_time_pairs))
    return {lab: {"time_offset": float(np.median([v[0] for v in vals])),
                  "time_offset_spread": float(np.nanmedian([v[1] for v in vals]))
                  if any(np.isfinite(v[1]) for v in vals) else None,
                  "n_time_pairs": float(np.median([v[2] for v in vals]))}
            for lab, vals in sorted(per.items())}


def run(name, quick, folds, n_seeds, strategies):
    X, y, splits, factory = load(name, quick, folds)
    suggested = [f"suggested_{s}" for s in strategies]
    conds = ["weak", *suggested] + [f"random_{s}" for s in range(n_seeds)]
    preds = {c: [None] * len(X) for c in conds}
    seconds = {c: [] for c in conds}
    n_timed = {c: [] for c in conds}
    models = {c: [] for c in conds}
    suggest_seconds = []
    for k, (train, test) in enumerate(splits):
        X_train, y_train = [X[i] for i in train], [y[i] for i in train]
        X_test = [X[i] for i in test]
        targets = {}
        model, sec = fit(factory, X_train, weak(y_train))
        fitted = {"weak": (model, sec)}
        for strategy, c in zip(strategies, suggested):
            start = time.perf_counter()
            targets[c], _ = suggested_timed(model, X_train, y_train, strategy)
            suggest_seconds.append(time.perf_counter() - start)
        for s in range(n_seeds):
            targets[f"random_{s}"] = random_timed(y_train, s)
        for c, target in targets.items():
            fitted[c] = fit(factory, X_train, target, use_event_times=True)
            n_timed[c].append(sum(isinstance(e, list) for e in target))
        n_timed["weak"].append(0)
        for c, (model, sec) in fitted.items():
            seconds[c].append(sec)
            models[c].append(model)
            out = model.predict(X_test)
            for j, i in enumerate(test):
                preds[c][i] = [(e[0], float(e[1])) for e in out[j]]
        print(f"  {name} fold {k + 1}/{len(splits)} done", flush=True)
    result = {"n_episodes": len(X), "n_folds": len(splits), "n_seeds": n_seeds,
              "n_per_label": N_PER_LABEL,
              "median_suggest_seconds": float(np.median(suggest_seconds)),
              "conditions": {}}
    for c in conds:
        result["conditions"][c] = {
            **scores(y, preds[c]),
            "median_fit_seconds": float(np.median(seconds[c])),
            "mean_timed_episodes": float(np.mean(n_timed[c])),
            "time_offsets": offsets_of(models[c]),
        }
    randoms = [result["conditions"][f"random_{s}"] for s in range(n_seeds)]
    if not randoms:
        return result
    result["conditions"]["random_mean"] = {
        **mean_of([{k: v for k, v in r.items() if k.startswith("dt_")}
                   for r in randoms]),
        "mean_timed_episodes": float(np.mean([r["mean_timed_episodes"]
                                              for r in randoms]))}
    return result


def print_tables(name, result):
    shown = ["weak", "random_mean"] + [c for c in result["conditions"]
                                       if c.startswith("suggested")]
    shown = [c for c in shown if c in result["conditions"]]
    block = result["conditions"]
    for dt_key in [k for k in block["weak"] if k.startswith("dt_")]:
        print(f"\n== {name}: {result['n_episodes']} episodes, {result['n_folds']} "
              f"folds, {dt_key.replace('_', ' = ')} s; random = mean of "
              f"{result['n_seeds']} seeds ==")
        print(f"{'label':20s}" + "".join(f"{c:>22s}" for c in shown))
        print(f"{'':20s}" + "".join(f"{'P    R    F1':>22s}" for _ in shown))
        labels = sorted(set().union(*(block[c][dt_key]["labels"] for c in shown)))
        for lab in [*labels, "macro"]:
            cells = []
            for c in shown:
                b = block[c][dt_key]
                sc = b["macro"] if lab == "macro" else b["labels"].get(lab)
                cells.append("-" if sc is None else
                             f"{sc['precision']:.3f} {sc['recall']:.3f} "
                             f"{sc['f1']:.3f}")
            print(f"{lab:20s}" + "".join(f"{c:>22s}" for c in cells))
        seeds = [f"{block[f'random_{s}'][dt_key]['macro']['f1']:.3f}"
                 for s in range(result["n_seeds"])]
        print(f"{'random seeds F1':20s}  " + " ".join(seeds))
    print(f"{'timed episodes':20s}" + "".join(
        f"{block[c]['mean_timed_episodes']:>22.1f}" for c in shown))
    print(f"time offsets ({shown[-1]}, median over folds): " + ", ".join(
        f"{lab} {v['time_offset']:+.2f} s" for lab, v in
        block[shown[-1]]["time_offsets"].items()))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", default="sim,hiro")
    parser.add_argument("--seeds", type=int, default=None,
                        help="random seeds of the random condition (default 5, "
                        "2 with --quick)")
    parser.add_argument("--folds", type=int, default=None)
    parser.add_argument("--strategies", default="quantiles",
                        help="suggest_episodes_to_time strategies to run, comma "
                        "separated (quantiles, medoids, farthest)")
    parser.add_argument("--quick", action="store_true",
                        help="200 simulated episodes, 2 folds, 2 seeds")
    parser.add_argument("--output", default=None)
    args = parser.parse_args(argv)
    n_seeds = args.seeds if args.seeds is not None else (2 if args.quick else 5)
    results = {}
    for name in args.data.split(","):
        start = time.perf_counter()
        results[name] = run(name, args.quick, args.folds, n_seeds,
                            args.strategies.split(","))
        results[name]["seconds"] = round(time.perf_counter() - start, 1)
        print_tables(name, results[name])
    commit, dirty = git_state()
    output = args.output or ("bench_timed_quick.json" if args.quick
                             else "bench_timed.json")
    write_results(output, {"commit": commit, "dirty": dirty, "quick": args.quick,
                           "machine": machine_meta(), "results": results})


if __name__ == "__main__":
    sys.exit(main())
