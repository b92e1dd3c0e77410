"""Online detection speed: per-sample update cost for 10 learned shapelets.

Thesis anchor (§4.6): the thesis's ROS tool buffered the last 10 s of readings and
re-ran detection over the whole window for every new reading: 2.3 ms per label per
update, 23 ms for its 10 labels, "more than fast enough" at 25 Hz. The online
detector here keeps one window per shapelet length and computes one distance per
new sample and shapelet. Targets (issue 7): under 100 us per sample for all 10
labels in single-sample mode, over 100k samples/s in 25-sample chunks.

The detector is fitted on the simulated wiping data (``make_wiping_episodes``,
25 Hz task frame, ten labels) with the thesis's shapelet lengths (max_length=50,
n_lengths=3: lengths 16, 33 and 50) and fixed delta (the thesis's best
configuration). The stream is a concatenation of unseen episodes. Every figure is
the median over repeated runs; the streamed events are checked to equal
``predict_events`` on the whole stream.

Run: ``python benchmarks/bench_online.py [--repeats 5] [--episodes 60]``; prints a
table and writes ``benchmarks/results/bench_online.json``. Wall-clock and process
CPU time are both reported: on a shared machine the wall clock includes other
processes' load (the load average is recorded).
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from pathlib import Path

import numpy as np
from _common import write_results

from skshapelet import WeakShapeletEventDetector
from skshapelet._online import OnlineEventDetector
from skshapelet.datasets import make_wiping_episodes

THESIS_MS_PER_LABEL = 2.3
RESULTS = Path(__file__).parent / "results" / "bench_online.json"


def fit_detector(n_episodes: int):
    X, y = make_wiping_episodes(n_episodes, raw=False, random_state=0)
    start = time.perf_counter()
    det = WeakShapeletEventDetector(threshold=0.2, max_length=50, n_lengths=3,
                                    max_dims=2, random_state=0).fit(X, y)
    return det, time.perf_counter() - start


def make_stream(n_episodes: int) -> np.ndarray:
    X, _ = make_wiping_episodes(n_episodes, raw=False, random_state=1)
    return np.concatenate([x.to_numpy() for x in X])


def feed(online, stream, chunk):
    """Feed the whole stream; return (wall s, cpu s, events, update latencies)."""
    events = []
    latencies = np.empty((len(stream) + chunk - 1) // chunk)
    cpu = time.process_time()
    start = time.perf_counter()
    if chunk == 1:
        for k, sample in enumerate(stream):
            t0 = time.perf_counter()
            events += online.update(sample)
            latencies[k] = time.perf_counter() - t0
    else:
        for j, pos in enumerate(range(0, len(stream), chunk)):
            t0 = time.perf_counter()
            events += online.update(stream[pos:pos + chunk])
            latencies[j] = time.perf_counter() - t0
    events += online.flush()
    wall = time.perf_counter() - start
    return wall, time.process_time() - cpu, events, latencies


def measure(det, stream, chunk, repeats, ref, model=None):
    runs, cpus, p99 = [], [], []
    for _ in range(repeats):
        online = OnlineEventDetector(det if model is None else model)
        seconds, cpu, events, latencies = feed(online, stream, chunk)
        got = sorted((e[:3] for e in events), key=lambda e: (e[1], e[0]))
        if ref is not None and got != ref:
            raise AssertionError(f"chunk={chunk}: streamed events differ from "
                                 "predict_events")
        runs.append(seconds)
        cpus.append(cpu)
        p99.append(np.percentile(latencies, 99))
    seconds = float(np.median(runs))
    cpu = float(np.median(cpus))
    return {
        "chunk_size": chunk,
        "us_per_sample": 1e6 * seconds / len(stream),
        "samples_per_s": len(stream) / seconds,
        "cpu_us_per_sample": 1e6 * cpu / len(stream),
        "cpu_samples_per_s": len(stream) / cpu,
        "us_per_update_p99": 1e6 * float(np.median(p99)),
        "runs_s": [round(r, 4) for r in runs],
    }


def pipeline_model(det):
    """Per-sample preprocessing (payload removal, fixed task frame) in front."""
    import pandas as pd
    from sklearn.pipeline import make_pipeline

    from skshapelet._preprocessing import GravityCompensator, TaskFrameTransformer

    raw = ["fx", "fy", "fz", "tx", "ty", "tz", "qx", "qy", "qz", "qw"]
    frame = pd.DataFrame(np.tile([0, 0, 0, 0, 0, 0, 0, 0, 0, 1.0], (3, 1)),
                         columns=raw, index=[0.0, 0.04, 0.08])
    comp = GravityCompensator(1.0, (0.0, 0.0, 0.05)).fit([frame])
    task = TaskFrameTransformer(direction=(1.0, 0.0)).fit(comp.transform([frame]))
    return make_pipeline(comp, task, det), raw


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--episodes", type=int, default=60,
                        help="training episodes (the fit takes a while)")
    parser.add_argument("--stream-episodes", type=int, default=40)
    args = parser.parse_args()

    det, fit_seconds = fit_detector(args.episodes)
    lengths = sorted(s.length for s in det.shapelets_.values())
    stream = make_stream(args.stream_episodes)
    ref = det.predict_events([stream])[0]
    n_labels = len(det.classes_)
    print(f"fitted {n_labels} shapelets (lengths {lengths}) in {fit_seconds:.1f} s; "
          f"stream of {len(stream)} samples, {len(ref)} events")

    results = {}
    for name, chunk in [("single", 1), ("chunk25", 25), ("whole", len(stream))]:
        results[name] = measure(det, stream, chunk, args.repeats, ref)

    model, raw = pipeline_model(det)
    quat = np.tile([0.0, 0.0, 0.0, 1.0], (len(stream), 1))
    raw_stream = np.hstack([stream[:, [0, 1, 2, 3, 4, 5]], quat])[:5000]
    results["pipeline_single"] = measure(det, raw_stream, 1, args.repeats, None,
                                         model=model)
    results["pipeline_chunk25"] = measure(det, raw_stream, 25, args.repeats, None,
                                          model=model)

    single_us = results["single"]["us_per_sample"]
    thesis_us = THESIS_MS_PER_LABEL * 1e3 * n_labels
    report = {
        "benchmark": "bench_online",
        "thesis_anchor": "2.3 ms per label per update (10 s window recomputed), "
                         "i.e. 23 ms per update for 10 labels (thesis §4.6)",
        "targets": {"single_us_per_sample": 100, "chunk25_samples_per_s": 100_000},
        "n_labels": n_labels,
        "shapelet_lengths": lengths,
        "metric": det.metric,
        "stream_samples": len(stream),
        "stream_events": len(ref),
        "repeats": args.repeats,
        "fit_seconds": round(fit_seconds, 2),
        "results": results,
        "us_per_label_per_update_single": single_us / n_labels,
        "speedup_vs_thesis_single": thesis_us / single_us,
        "exact": True,
        "machine": {"python": platform.python_version(), "cpus": os.cpu_count(),
                    "platform": platform.platform(),
                    "numpy": np.__version__,
                    "load_average": (list(os.getloadavg())
                                     if hasattr(os, "getloadavg") else None)},
        "note": "us_per_sample / samples_per_s are wall-clock medians; the cpu_* "
                "figures are process CPU time, less affected by other load on a "
                "shared machine",
    }
    print(f"{'mode':<18}{'us/sample':>11}{'samples/s':>12}{'cpu us/sample':>15}"
          f"{'cpu samples/s':>15}{'p99 us/update':>15}")
    for name, r in results.items():
        print(f"{name:<18}{r['us_per_sample']:>11.1f}{r['samples_per_s']:>12.0f}"
              f"{r['cpu_us_per_sample']:>15.1f}{r['cpu_samples_per_s']:>15.0f}"
              f"{r['us_per_update_p99']:>15.1f}")
    print(f"single-sample: {single_us / n_labels:.1f} us per label per update vs "
          f"the thesis's {THESIS_MS_PER_LABEL} ms ({thesis_us / single_us:.0f}x)")
    write_results(RESULTS, report)


if __name__ == "__main__":
    main()
