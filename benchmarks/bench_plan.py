"""What plan-based rejection buys with short shapelets (issue 25, thesis §5).

The thesis's future work on responsiveness: shorter shapelets confirm sooner
but raise more false alarms, which the robot's plan could reject. This script
fits, per fold, the low-latency mode (``suppression_window="early"``) with
the default lengths (up to 2 s) and with short ones (``max_length`` = 0.5 s
of samples at 25 Hz), and scores each with and without the plan filter
(``predict_events(X, allowed=...)``; the stream applies the same filter,
``OnlineEventDetector.set_allowed``, tested in tests/test_early.py).

The plan is a stand-in derived from each data set's own structure, on the
training folds only: every label is allowed in the phase of an episode where
it occurs in the training episodes, as a fraction of the episode's duration
(from the smallest to the largest relative time of its training events,
widened by ``MARGIN`` seconds on each side: a reported event time may lie up
to the matching tolerance from the labelled one). A robot knows its plan's
phases (approach, wipe, lift; mate, insert, rotate) and their planned
durations; relative time is the simplest such knowledge both data sets share.

Run from the repository root::

    python benchmarks/bench_plan.py [--quick] [--skip-hiro] [--hiro-dir DIR]

Prints macro and per-label F1 (2 s) and the median latency, and writes
``benchmarks/results/bench_plan[_quick].json``.
"""

from __future__ import annotations

import argparse
import time
import warnings
from pathlib import Path

import numpy as np
from _common import git_state, machine_meta, write_results
from sklearn.model_selection import GroupKFold, KFold

from skshapelet import (
    Downsampler,
    GravityCompensator,
    TaskFrameTransformer,
    WeakShapeletEventDetector,
)
from skshapelet.datasets import make_wiping_episodes
from skshapelet.metrics import detection_latency, event_precision_recall_fscore
from skshapelet.pipeline import make_event_pipeline

REPO = Path(__file__).resolve().parents[1]

#: Widening of every label's phase on each side (s): half the 2 s tolerance.
MARGIN = 1.0
#: Shapelet lengths of the "short" models: at most this many seconds.
SHORT_SECONDS = 0.5


def phases(X_train, y_train):
    """Every label's phase (lo, hi) as fractions of the episode duration."""
    rel = {}
    for x, ev in zip(X_train, y_train):
        t0, t1 = float(x.index[0]), float(x.index[-1])
        for label, t in ev:
            rel.setdefault(label, []).append((t - t0) / max(t1 - t0, 1e-9))
    return {lab: (min(v), max(v)) for lab, v in rel.items()}


def plan_steps(episode, phase):
    """The (since, labels) steps of one episode from the labels' phases."""
    t0, t1 = float(episode.index[0]), float(episode.index[-1])
    span = {lab: (t0 + lo * (t1 - t0) - MARGIN, t0 + hi * (t1 - t0) + MARGIN)
            for lab, (lo, hi) in phase.items()}
    cuts = sorted({t for pair in span.values() for t in pair})
    steps = [(-np.inf, set())]   # before every phase: nothing expected
    for a, b in zip(cuts, cuts[1:] + [np.inf]):
        mid = (a + b) / 2 if np.isfinite(b) else a + 1.0
        steps.append((a, {lab for lab, (lo, hi) in span.items() if lo <= mid < hi}))
    return steps


def score(y, pred, streamed=None):
    labels = sorted({e[0] for ev in y for e in ev})
    f = event_precision_recall_fscore(y, pred, dt_max=2.0, labels=labels)
    out = {"macro_f1_2s": round(float(np.mean(f[2])), 4),
           "per_label": {lab: {"precision": round(float(f[0][k]), 4),
                               "recall": round(float(f[1][k]), 4),
                               "f1": round(float(f[2][k]), 4)}
                         for k, lab in enumerate(labels)}}
    if streamed is not None:
        lat = detection_latency(y, streamed, dt_max=2.0, labels=labels)
        every = np.concatenate([v for v in lat["latencies"] if len(v)] or [[]])
        out["latency_median_s"] = round(float(np.median(every)), 3)
        out["latency_p95_s"] = round(float(np.percentile(every, 95)), 3)
    return out


def run(X, y, splits, make, plan_of, rate):
    kinds = {"default lengths": None,
             f"short (<= {SHORT_SECONDS} s)": max(2, int(SHORT_SECONDS * rate))}
    out = {}
    for kind, max_length in kinds.items():
        pred = {"no plan": [None] * len(X), "plan": [None] * len(X)}
        streamed = {"no plan": [None] * len(X), "plan": [None] * len(X)}
        fits = []
        for train, test in splits:
            model = make(max_length)
            start = time.perf_counter()
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)
                model.fit([X[i] for i in train],
                          [{lab for lab, *_ in y[i]} for i in train])
            fits.append(time.perf_counter() - start)
            phase = phases([X[i] for i in train], [y[i] for i in train])
            steps = [plan_steps(X[i], phase) for i in test]
            tx = [X[i] for i in test]
            for name, allowed in (("no plan", None), ("plan", steps)):
                events = model.predict_events(tx, allowed=allowed)
                for j, i in enumerate(test):
                    pred[name][i] = [(e[0], e[1]) for e in events[j]]
                    online = model.stream(**plan_of(X[i]))
                    if allowed is not None:
                        for since, labels in allowed[j]:
                            online.set_allowed(labels, since=since)
                    got = online.update(X[i]) + online.flush()
                    assert sorted((e[:3] for e in got),
                                  key=lambda e: (e[1], e[0])) == events[j]
                    streamed[name][i] = got
        out[kind] = {name: score(y, pred[name], streamed[name]) for name in pred}
        out[kind]["fit_seconds_median"] = round(float(np.median(fits)), 2)
        for name in pred:
            r = out[kind][name]
            print(f"  {kind:<22}{name:<9} macro F1 {r['macro_f1_2s']:.3f}, latency "
                  f"median {r['latency_median_s']:.2f} s, p95 "
                  f"{r['latency_p95_s']:.2f} s", flush=True)
        labels = list(out[kind]["plan"]["per_label"])
        for lab in labels:
            a = out[kind]["no plan"]["per_label"][lab]
            b = out[kind]["plan"]["per_label"][lab]
            print(f"    {lab:<20} precision {a['precision']:.3f} -> "
                  f"{b['precision']:.3f}, F1 {a['f1']:.3f} -> {b['f1']:.3f}")
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--skip-hiro", action="store_true")
    parser.add_argument("--skip-sim", action="store_true",
                        help="HIRO only (writes bench_plan_hiro[_quick].json)")
    parser.add_argument("--hiro-dir", default=None)
    args = parser.parse_args()
    n, folds = (120, 3) if args.quick else (520, 5)
    report = {"benchmark": "bench_plan", "quick": args.quick, "margin": MARGIN,
              "short_seconds": SHORT_SECONDS,
              "detector": "WeakShapeletEventDetector(random_state=0, "
                          "suppression_window='early'[, max_length])"}

    def det(max_length):
        return WeakShapeletEventDetector(random_state=0, suppression_window="early",
                                         max_length=max_length)

    X, y = make_wiping_episodes(n if not args.skip_sim else 1, raw=True,
                                random_state=0)

    def sim(max_length):
        return make_event_pipeline(GravityCompensator(), TaskFrameTransformer(),
                                   Downsampler(25.0, causal=True), det(max_length))

    def plan(episode):
        pos = episode[["px", "py", "pz"]].to_numpy()
        return {"start": pos[0], "end": pos[-1]}

    if not args.skip_sim:
        print(f"simulator: {n} raw episodes, {folds}-fold, causal chain")
        report["simulator"] = run(X, y, list(KFold(folds, shuffle=True,
                                                   random_state=0).split(X)),
                                  sim, plan, 25.0)
    if not args.skip_hiro:
        from skshapelet.datasets import load_hiro_snap_assembly

        folder = args.hiro_dir or REPO.parent / "shared" / "data" / \
            "hiro_snap_assembly"
        data = load_hiro_snap_assembly(folder)
        Xh, yh = list(data.X), list(data.y)
        print(f"HIRO: {len(Xh)} crops, 5-fold GroupKFold by trial, causal chain")

        def hiro(max_length):
            return make_event_pipeline(Downsampler(25.0, causal=True),
                                       det(max_length))

        report["hiro"] = run(Xh, yh, list(GroupKFold(5).split(
            Xh, groups=np.asarray(data.groups))), hiro, lambda e: {}, 25.0)
    commit, dirty = git_state()
    report["git"] = {"commit": commit, "dirty": dirty}
    report["machine"] = machine_meta(numpy=np.__version__)
    stem = "bench_plan_hiro" if args.skip_sim else "bench_plan"
    write_results(stem + ("_quick.json" if args.quick else ".json"), report)


if __name__ == "__main__":
    main()
