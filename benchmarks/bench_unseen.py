"""Recall on subtle events (issue 24, item 4): synthetic stand-ins, rules side by side.

Fits the detector with each variant on the training folds of each stand-in of
``benchmarks/_standins.py`` (short low-amplitude collisions at 20 Hz, the end of
a gait oscillation in nine gyroscopes at 100 Hz, phase changes in twelve
bimanual F/T channels at 100 Hz) and scores the pooled out-of-fold
predictions: event precision / recall / F1 per label (Alg. 7, greedy, dt_max 2 s
and 0.5 s), macro F1, and the count of false alarms per true event.

Run from the repository root::

    python benchmarks/bench_unseen.py [--data pickplace,gait,bimanual]
        [--variants default,...] [--n 150] [--folds 3] [--output FILE]
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings

import numpy as np
from _common import git_state, machine_meta, write_results
from _standins import STANDINS
from sklearn.model_selection import KFold

from skshapelet import WeakShapeletEventDetector
from skshapelet.metrics import event_precision_recall_fscore
from skshapelet.metrics._classification import default_labels

#: name -> detector parameters
VARIANTS = {
    "default": {},
    "linear6": {"n_lengths": 6},
    "auto": {"sigma_min": "auto"},
    "linear": {"length_spacing": "linear"},
    "octaves3": {"length_spacing": "octaves"},
    "octaves4": {"length_spacing": "octaves", "n_lengths": 4},
    "both": {"length_spacing": "linear+octaves"},
    "spread": {"spread_extrema": True},
    "spread+both": {"spread_extrema": True, "length_spacing": "linear+octaves"},
    "spread+octaves": {"spread_extrema": True, "length_spacing": "octaves"},
}


def run(name, variants, n, folds):
    X, y = STANDINS[name](n, random_state=0)
    splits = list(KFold(folds, shuffle=True, random_state=0).split(X))
    table = VARIANTS
    out = {}
    for v in variants:
        preds = [None] * len(X)
        seconds, est = [], {}
        for train, test in splits:
            model = WeakShapeletEventDetector(random_state=0, **table[v])
            weak = [{lab for lab, _ in y[i]} for i in train]
            start = time.perf_counter()
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                model.fit([X[i] for i in train], weak)
            seconds.append(time.perf_counter() - start)
            for lab, q in model.label_quality_.items():
                est.setdefault(lab, []).append((q["precision"], q["recall"],
                                                bool(q["warn"])))
            pred = model.predict([X[i] for i in test])
            for j, i in enumerate(test):
                preds[i] = [(e[0], float(e[1])) for e in pred[j]]
        labels = default_labels(y, preds)
        entry = {"params": table[v], "median_fit_seconds": float(np.median(seconds)),
                 "lengths": [int(v) for v in model.lengths_]}
        for dt in (2.0, 0.5):
            p, r, f, s = event_precision_recall_fscore(y, preds, dt_max=dt,
                                                       labels=labels)
            entry[f"dt_{dt:g}"] = {"macro_f1": float(np.mean(f)), "per_label": {
                lab: {"precision": float(p[k]), "recall": float(r[k]),
                      "f1": float(f[k]), "support": int(s[k])}
                for k, lab in enumerate(labels)}}
        for lab in labels:
            true = sum(1 for ev in y for e in ev if e[0] == lab)
            pr = entry["dt_2"]["per_label"][lab]
            tp = pr["recall"] * true
            n_pred = sum(1 for ev in preds for e in ev if e[0] == lab)
            pr["false_per_event"] = float((n_pred - tp) / max(true, 1))
            if lab in est:
                e = np.array([q[:2] for q in est[lab]], dtype=float)
                pr["est_precision"] = float(np.nanmean(e[:, 0]))
                pr["est_recall"] = float(np.nanmean(e[:, 1]))
                pr["warned_folds"] = int(sum(q[2] for q in est[lab]))
        out[v] = entry
        print(f"{name:10s} {v:10s} macro F1 2s {entry['dt_2']['macro_f1']:.3f} "
              f"0.5s {entry['dt_0.5']['macro_f1']:.3f} "
              f"fit {entry['median_fit_seconds']:.1f} s lengths {entry['lengths']}")
        for lab in labels:
            pr = entry["dt_2"]["per_label"][lab]
            f05 = entry["dt_0.5"]["per_label"][lab]["f1"]
            print(f"    {lab:12s} P {pr['precision']:.2f} R {pr['recall']:.2f} "
                  f"F1 {pr['f1']:.2f} (0.5s {f05:.2f})"
                  f" false/event {pr['false_per_event']:.2f} est P "
                  f"{pr.get('est_precision', float('nan')):.2f} R "
                  f"{pr.get('est_recall', float('nan')):.2f} "
                  f"warned {pr.get('warned_folds', 0)}/{folds}")
        sys.stdout.flush()
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", default="pickplace,gait,bimanual")
    ap.add_argument("--variants", default="default")
    ap.add_argument("--n", type=int, default=150)
    ap.add_argument("--folds", type=int, default=3)
    ap.add_argument("--output", default="bench_unseen.json")
    args = ap.parse_args(argv)
    results = {"meta": machine_meta(n_episodes=args.n, folds=args.folds),
               "git": git_state(), "data": {}}
    for name in args.data.split(","):
        results["data"][name] = run(name, args.variants.split(","), args.n,
                                    args.folds)
    write_results(args.output, results)


if __name__ == "__main__":
    main()
