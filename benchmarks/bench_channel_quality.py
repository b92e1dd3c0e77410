"""Detection quality of the forward channel search beside the exhaustive one (issue 28).

Macro event F1 (dt_max = 2 s, greedy matching) of the default detector
(``random_state=0``) with ``channel_search="forward"`` and ``"exhaustive"`` on:

- ``sim``: fitted on ``make_wiping_episodes(520, raw=False, random_state=0)``
  (weak labels), scored on the held-out synthetic set
  ``make_wiping_episodes(200, raw=False, random_state=1)``;
- ``sim+6 noise``: the same with six slow random walks added to every episode
  (``bench_fit.widen``; forward only unless ``--noise-exhaustive``);
- ``contacts``: ``make_contact_episodes(200, random_state=0)`` against
  ``make_contact_episodes(200, random_state=1)``;
- ``hiro``: the real HIRO protocol of ``bench_hiro.py`` (5-fold GroupKFold by
  trial, 25 Hz inside the pipeline, pooled out-of-fold predictions).

Per data set and search: macro F1, per-label F1, the learned channels per
label, and the fit time (one core, shared machine: indicative only).

With ``--seeds N``, the default detector (``channel_search="auto"``) is also
fitted on the simulator without and with the six noise channels with
``random_state`` 0 .. N-1 (the spread over clustering seeds, beside which the
noise channels' cost is read).

Run ``python benchmarks/bench_channel_quality.py [--data sim,noise,contacts,hiro]
[--noise-exhaustive] [--seeds N] [--out NAME]``; prints a table and writes
``benchmarks/results/NAME`` (default ``bench_channel_quality.json``).
"""

from __future__ import annotations

import argparse
import time
import warnings

import numpy as np
from _common import git_state, machine_meta, write_results
from bench_fit import widen
from bench_hiro import default_folder, run_folds

from skshapelet import WeakShapeletEventDetector
from skshapelet.datasets import (
    load_hiro_snap_assembly,
    make_contact_episodes,
    make_wiping_episodes,
)
from skshapelet.metrics import event_precision_recall_fscore

MODES = ("forward", "exhaustive")


def _weak(y):
    return [{lab for lab, *_ in ev} for ev in y]


def _scores(y_true, y_pred):
    p, r, f, _ = event_precision_recall_fscore(y_true, y_pred, dt_max=2.0)
    labels = sorted({lab for ev in list(y_true) + list(y_pred) for lab, *_ in ev})
    macro = event_precision_recall_fscore(y_true, y_pred, dt_max=2.0,
                                          average="macro")[2]
    return float(macro), {lab: round(float(v), 4) for lab, v in zip(labels, f)}


def held_out(X, y, X_test, y_test, mode, random_state=0):
    det = WeakShapeletEventDetector(random_state=random_state, channel_search=mode)
    start = time.perf_counter()
    det.fit(X, _weak(y))
    fit_s = time.perf_counter() - start
    pred = [[(e[0], float(e[1])) for e in ev] for ev in det.predict_events(X_test)]
    macro, per_label = _scores(y_test, pred)
    return {"macro_f1": round(macro, 4), "per_label_f1": per_label,
            "fit_s": round(fit_s, 2),
            "channels": {lab: list(s.channels)
                         for lab, s in sorted(det.shapelets_.items())}}


def hiro(mode):
    bunch = load_hiro_snap_assembly(default_folder())
    X, y, groups = bunch.X, bunch.y, np.asarray(bunch.groups)
    start = time.perf_counter()
    y_pred, _, folds = run_folds(X, y, groups, verbose=False,
                                 params={"channel_search": mode})
    macro, per_label = _scores(y, y_pred)
    return {"macro_f1": round(macro, 4), "per_label_f1": per_label,
            "fit_s": round(time.perf_counter() - start, 2),
            "channels": [f["shapelets"] for f in folds]}


def seed_sweep(X, y, X_test, y_test, n_seeds):
    """The default detector on the simulator without and with six noise channels.

    One fit per ``random_state`` in ``range(n_seeds)`` (the clustering seeds):
    the two data sets differ by more than seeds do only if the noise channels
    cost something.
    """
    out = {}
    for name, (A, A_test) in {"sim": (X, X_test),
                              "sim+6 noise": (widen(X, 12),
                                              widen(X_test, 12, 2))}.items():
        runs = [held_out(A, y, A_test, y_test, "auto", rs) for rs in range(n_seeds)]
        f1 = [r["macro_f1"] for r in runs]
        out[name] = {"macro_f1": f1, "mean_macro_f1": round(float(np.mean(f1)), 4),
                     "std_macro_f1": round(float(np.std(f1)), 4)}
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", default="sim,noise,contacts,hiro")
    parser.add_argument("--noise-exhaustive", action="store_true")
    parser.add_argument("--seeds", type=int, default=0,
                        help="also fit the simulator without and with the noise "
                        "channels (default search) with random_state 0..SEEDS-1")
    parser.add_argument("--out", default="bench_channel_quality.json")
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    wanted = args.data.split(",")
    results = {}
    if "sim" in wanted or "noise" in wanted:
        X, y = make_wiping_episodes(520, raw=False, random_state=0)
        X_test, y_test = make_wiping_episodes(200, raw=False, random_state=1)
    if "sim" in wanted:
        results["sim"] = {m: held_out(X, y, X_test, y_test, m) for m in MODES}
    if "noise" in wanted:
        modes = MODES if args.noise_exhaustive else ("forward",)
        results["sim+6 noise"] = {m: held_out(widen(X, 12), y, widen(X_test, 12, 2),
                                              y_test, m) for m in modes}
    if args.seeds:
        results["seeds"] = seed_sweep(X, y, X_test, y_test, args.seeds)
    if "contacts" in wanted:
        Xc, yc = make_contact_episodes(200, random_state=0)
        Xc_test, yc_test = make_contact_episodes(200, random_state=1)
        results["contacts"] = {m: held_out(Xc, yc, Xc_test, yc_test, m)
                               for m in MODES}
    if "hiro" in wanted:
        results["hiro"] = {m: hiro(m) for m in MODES}
    print(f"{'data':14s} {'search':10s} {'macro F1':>8s} {'fit s':>7s}")
    for data, by_mode in results.items():
        if data == "seeds":
            for name, r in by_mode.items():
                print(f"{name:14s} {'auto':10s} {r['mean_macro_f1']:8.3f} (seeds "
                      + " ".join(f"{v:.3f}" for v in r["macro_f1"]) + ")")
            continue
        for mode, r in by_mode.items():
            print(f"{data:14s} {mode:10s} {r['macro_f1']:8.3f} {r['fit_s']:7.1f}  "
                  + " ".join(f"{k}={v:.2f}" for k, v in r["per_label_f1"].items()))
    commit, dirty = git_state()
    results["meta"] = machine_meta(commit=commit, dirty=dirty)
    write_results(args.out, results)


if __name__ == "__main__":
    main()
