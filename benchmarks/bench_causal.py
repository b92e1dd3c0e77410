"""What causal preprocessing costs in F1, and what the stream's latency is (issue 18).

Target: macro event F1 (dt_max = 2 s) of the causal chain within 0.02 of the
zero-phase chain, with the latency a user feels printed beside it
(confirmation time minus labelled time, median and 95th percentile per label,
from the streaming path).

- Simulator, 10-fold (KFold, shuffled, seed 0) on raw 500 Hz episodes
  (``make_wiping_episodes(raw=True)``), three chains before the default
  ``WeakShapeletEventDetector(random_state=0)``:

  ``zero-phase``: GravityCompensator -> TaskFrameTransformer() -> Downsampler(25)
  ``causal``:     GravityCompensator -> TaskFrameTransformer() -> Downsampler(25,
                  causal=True); its predict_events are exactly what a stream gives
                  when told each episode's start and end (the plan)
  ``running``:    as causal with TaskFrameTransformer(direction="running"), the
                  estimate from the motion so far, for streams without a plan.

- HIRO snap assembly (200 Hz -> 25 Hz, the data folder's 5-fold GroupKFold by
  trial, see ``bench_hiro.py``): ``Downsampler(25)`` vs ``Downsampler(25,
  causal=True)`` before the default detector.

For each causal chain the test episodes are also streamed (one update per
episode: the events and their delays do not depend on the chunking, see
tests/test_online.py), which checks stream == batch and gives the latencies.

Run from the repository root::

    python benchmarks/bench_causal.py [--episodes 520] [--quick] [--skip-hiro]

It prints the tables and writes ``benchmarks/results/bench_causal.json``
(``bench_causal_quick.json`` with ``--quick``: 120 episodes, 3 folds).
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


def sim_chain(kind):
    steps = [GravityCompensator(),
             TaskFrameTransformer(direction="running" if kind == "running"
                                  else "auto"),
             Downsampler(25.0, causal=kind != "zero-phase")]
    return make_event_pipeline(*steps, WeakShapeletEventDetector(random_state=0))


def hiro_chain(kind):
    return make_event_pipeline(Downsampler(25.0, causal=kind != "zero-phase"),
                               WeakShapeletEventDetector(random_state=0))


def weak(events):
    return {label for label, *_ in events}


def stream_episode(model, episode, plan):
    """One update with the whole episode, then flush; events with delays."""
    kwargs = {}
    if plan:
        pos = episode[["px", "py", "pz"]].to_numpy()
        kwargs = {"start": pos[0], "end": pos[-1]}
    online = model.stream(**kwargs)
    return online.update(episode) + online.flush()


def cross_validate(X, y, splits, kinds, make, plan_of):
    """Pooled out-of-fold events (and streamed events) of every chain."""
    out = {}
    for kind in kinds:
        pred, streamed = [None] * len(X), [None] * len(X)
        fits, equal = [], 0
        for train, test in splits:
            model = make(kind)
            start = time.perf_counter()
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)
                model.fit([X[i] for i in train], [weak(y[i]) for i in train])
            fits.append(time.perf_counter() - start)
            events = model.predict_events([X[i] for i in test])
            for j, i in enumerate(test):
                pred[i] = [(e[0], float(e[1])) for e in events[j]]
                if kind != "zero-phase":
                    got = stream_episode(model, X[i], plan_of(kind))
                    streamed[i] = got
                    equal += (sorted((e[:3] for e in got),
                                     key=lambda e: (e[1], e[0])) == events[j])
        f1 = event_precision_recall_fscore(y, pred, dt_max=2.0, average="macro")[2]
        f1_05 = event_precision_recall_fscore(y, pred, dt_max=0.5,
                                              average="macro")[2]
        result = {"macro_f1_2s": round(float(f1), 4),
                  "macro_f1_0.5s": round(float(f1_05), 4),
                  "fit_seconds_median": round(float(np.median(fits)), 2)}
        if kind != "zero-phase":
            lat = detection_latency(y, streamed, dt_max=2.0)
            result["stream_equals_batch"] = f"{equal}/{len(X)}"
            result["latency"] = {
                row.label: {"n": int(row.n), "median_s": round(row.median, 3),
                            "p95_s": round(row.p95, 3)}
                for row in lat.itertuples() if row.n}
            all_lat = np.concatenate([v for v in lat["latencies"] if len(v)])
            result["latency_all"] = {
                "n": int(all_lat.size),
                "median_s": round(float(np.median(all_lat)), 3),
                "p95_s": round(float(np.percentile(all_lat, 95)), 3)}
        out[kind] = result
        print(f"  {kind:<11} macro F1 {f1:.3f} (2 s), {f1_05:.3f} (0.5 s); fit "
              f"{np.median(fits):.1f} s/fold"
              + (f"; stream == batch {result['stream_equals_batch']}; latency "
                 f"median {result['latency_all']['median_s']:.2f} s, p95 "
                 f"{result['latency_all']['p95_s']:.2f} s"
                 if kind != "zero-phase" else ""), flush=True)
    return out


def print_latency(name, result):
    labels = sorted(result["latency"])
    print(f"  latency of the {name} stream (confirmation - labelled time, s):")
    print(f"    {'label':<20}{'n':>5}{'median':>9}{'p95':>8}")
    for label in labels:
        r = result["latency"][label]
        print(f"    {label:<20}{r['n']:>5}{r['median_s']:>9.2f}{r['p95_s']:>8.2f}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=520)
    parser.add_argument("--folds", type=int, default=10)
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--skip-hiro", action="store_true")
    parser.add_argument("--hiro-dir", default=None)
    args = parser.parse_args()
    if args.quick:
        args.episodes, args.folds = 120, 3
    report = {"benchmark": "bench_causal", "quick": args.quick,
              "target": "causal macro F1 within 0.02 of zero-phase",
              "detector": "WeakShapeletEventDetector(random_state=0), defaults"}

    print(f"simulator: {args.episodes} raw 500 Hz episodes, {args.folds}-fold")
    X, y = make_wiping_episodes(args.episodes, raw=True, random_state=0)
    splits = list(KFold(args.folds, shuffle=True, random_state=0).split(X))
    sim = cross_validate(X, y, splits, ["zero-phase", "causal", "running"],
                         sim_chain, lambda kind: kind == "causal")
    for kind in ("causal", "running"):
        sim[kind]["f1_minus_zero_phase"] = round(
            sim[kind]["macro_f1_2s"] - sim["zero-phase"]["macro_f1_2s"], 4)
    print_latency("causal (planned frame)", sim["causal"])
    report["simulator"] = {"n_episodes": args.episodes, "folds": args.folds, **sim}

    if not args.skip_hiro:
        from skshapelet.datasets import load_hiro_snap_assembly

        folder = args.hiro_dir or REPO.parent / "shared" / "data" / \
            "hiro_snap_assembly"
        data = load_hiro_snap_assembly(folder)
        Xh, yh, groups = list(data.X), list(data.y), np.asarray(data.groups)
        splits = list(GroupKFold(n_splits=5).split(Xh, groups=groups))
        print(f"HIRO: {len(Xh)} crops at 200 Hz, 5-fold GroupKFold by trial")
        hiro = cross_validate(Xh, yh, splits, ["zero-phase", "causal"],
                              hiro_chain, lambda kind: False)
        hiro["causal"]["f1_minus_zero_phase"] = round(
            hiro["causal"]["macro_f1_2s"] - hiro["zero-phase"]["macro_f1_2s"], 4)
        print_latency("causal", hiro["causal"])
        report["hiro"] = {"n_crops": len(Xh), **hiro}

    commit, dirty = git_state()
    report["git"] = {"commit": commit, "dirty": dirty}
    report["machine"] = machine_meta(numpy=np.__version__)
    write_results("bench_causal_quick.json" if args.quick else "bench_causal.json",
                  report)


if __name__ == "__main__":
    main()
