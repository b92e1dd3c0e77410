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

The raw chain (issue 18): ``GravityCompensator -> TaskFrameTransformer ->
Downsampler(causal=True) -> WeakShapeletEventDetector`` fitted on raw 500 Hz
simulator episodes (sensor frame, poses, ten labels), streamed from raw samples
with each episode's planned start and end. Three figures: stream == batch on
150 (episode x chunking) runs (same labels, times within 1e-9 s), the cost per
raw sample at several chunk sizes (target: 20 us median), and memory over a
simulated hour at 500 Hz (1.8 million samples fed in 1 s chunks, sampled with
tracemalloc every 5 minutes of stream; target: flat).

Run: ``python benchmarks/bench_online.py [--repeats 5] [--episodes 60]``; prints a
table and writes ``benchmarks/results/bench_online.json``. ``--quick`` shortens
every part (a smoke run, not the benchmark). Wall-clock and process
CPU time are both reported: on a shared machine the wall clock includes other
processes' load (the load average is recorded).

Against an earlier commit (issue 17: online timings within 10 %):
``--other /path/to/checkout`` also fits the 25 Hz detector with that checkout's
code and feeds it one sample at a time and in 25-sample chunks, alternating the
two checkouts in child processes so that both see the same load (medians; the
JSON records the ratios and whether both give the same events);
``--other-raw-episodes N`` adds the raw chain fitted on N raw episodes, fed
single raw samples and chunks of 10 and 500. ``--versions-only`` runs just that
and writes ``benchmarks/results/bench_online_versions.json``.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from _common import REPO, write_results

# this checkout's package, not an installed copy (the script's folder, not
# the repository, is first on sys.path)
sys.path.insert(0, str(REPO))

from skshapelet import WeakShapeletEventDetector  # noqa: E402
from skshapelet.datasets import make_wiping_episodes  # noqa: E402
from skshapelet.detect._online import OnlineEventDetector  # noqa: E402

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

    from skshapelet.preprocessing._transformers import (
        GravityCompensator,
        TaskFrameTransformer,
    )

    raw = ["fx", "fy", "fz", "tx", "ty", "tz", "qx", "qy", "qz", "qw"]
    frame = pd.DataFrame(np.tile([0, 0, 0, 0, 0, 0, 0, 0, 0, 1.0], (3, 1)),
                         columns=raw, index=[0.0, 0.04, 0.08])
    comp = GravityCompensator(1.0, (0.0, 0.0, 0.05)).fit([frame])
    task = TaskFrameTransformer(direction=(1.0, 0.0)).fit(comp.transform([frame]))
    return make_pipeline(comp, task, det), raw


# ---------------------------------------------------------------- raw chain

RAW_RATE = 500.0


def fit_raw_chain(n_episodes: int):
    """The whole raw chain with the thesis's lengths and fixed delta."""
    import warnings

    from skshapelet import Downsampler, GravityCompensator, TaskFrameTransformer
    from skshapelet.pipeline import make_event_pipeline

    X, y = make_wiping_episodes(n_episodes, raw=True, random_state=0)
    pipe = make_event_pipeline(
        GravityCompensator(), TaskFrameTransformer(), Downsampler(25.0, causal=True),
        WeakShapeletEventDetector(threshold=0.2, max_length=50, n_lengths=3,
                                  max_dims=2, random_state=0))
    start = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # calibration outliers
        pipe.fit(X, y)
    return pipe, time.perf_counter() - start


def _plan(episode):
    pos = episode[["px", "py", "pz"]].to_numpy()
    return pos[0], pos[-1]


def _feed_raw(online, values, times, sizes):
    events, pos = [], 0
    for k in sizes:
        if k == 1:
            events += online.update(values[pos], float(times[pos]))
        else:
            events += online.update(values[pos:pos + k], times[pos:pos + k])
        pos += k
    return events + online.flush()


def _random_sizes(n, rng, high):
    sizes = []
    while sum(sizes) < n:
        sizes.append(int(min(rng.randint(1, high + 1), n - sum(sizes))))
    return sizes


def raw_equality(pipe, n_runs):
    """Stream == batch on (episode x chunking) runs: labels, times within 1e-9 s."""
    n_episodes = -(-n_runs // 3)
    X, _ = make_wiping_episodes(n_episodes, raw=True, random_state=1)
    reference = pipe.predict_events(X)
    rng = np.random.RandomState(0)
    runs = equal = bitwise = n_events = 0
    worst = 0.0
    for i, ep in enumerate(X):
        values, times = ep.to_numpy(), ep.index.to_numpy()
        chunkings = [[1] * len(values), _random_sizes(len(values), rng, 1000),
                     [len(values)]]
        for sizes in chunkings:
            if runs == n_runs:
                break
            start, end = _plan(ep)
            got = _feed_raw(pipe.stream(start=start, end=end), values, times, sizes)
            got = sorted((e[:3] for e in got), key=lambda e: (e[1], e[0]))
            ref = list(reference[i])
            same = ([e[0] for e in got] == [e[0] for e in ref]
                    and all(abs(a[1] - b[1]) <= 1e-9 for a, b in zip(got, ref)))
            if same and got:
                worst = max(worst, max(abs(a[1] - b[1]) for a, b in zip(got, ref)))
            equal += same
            bitwise += got == ref
            n_events += len(ref)
            runs += 1
    return {"runs": runs, "equal_within_1e-9_s": equal, "bitwise_equal": bitwise,
            "events_compared": n_events, "max_time_difference_s": worst,
            "chunkings": "single samples, random chunks of 1-1000, whole episode"}


def raw_cost(pipe, n_episodes, chunks, repeats):
    """Median wall and CPU time per raw sample for every chunk size."""
    X, _ = make_wiping_episodes(n_episodes, raw=True, random_state=2)
    data = [(ep.to_numpy(), ep.index.to_numpy(), _plan(ep)) for ep in X]
    n = sum(len(v) for v, _, _ in data)
    out = {}
    for chunk in chunks:
        walls, cpus, p99 = [], [], []
        for _ in range(repeats):
            online = pipe.stream(start=data[0][2][0], end=data[0][2][1])
            lat = []
            cpu, wall = time.process_time(), time.perf_counter()
            for values, times, (start, end) in data:
                online.reset(start=start, end=end)
                for pos in range(0, len(values), chunk):
                    t0 = time.perf_counter()
                    if chunk == 1:
                        online.update(values[pos], float(times[pos]))
                    else:
                        online.update(values[pos:pos + chunk], times[pos:pos + chunk])
                    lat.append(time.perf_counter() - t0)
                online.flush()
            walls.append(time.perf_counter() - wall)
            cpus.append(time.process_time() - cpu)
            p99.append(np.percentile(lat, 99))
        out[f"chunk{chunk}"] = {
            "chunk_size": chunk,
            "chunk_ms_at_500hz": 1e3 * chunk / RAW_RATE,
            "us_per_raw_sample": 1e6 * float(np.median(walls)) / n,
            "cpu_us_per_raw_sample": 1e6 * float(np.median(cpus)) / n,
            "us_per_update_p99": 1e6 * float(np.median(p99)),
            "runs_s": [round(w, 3) for w in walls],
        }
    return out, n


def raw_memory(pipe, seconds, chunk_seconds=1.0, every_s=300.0):
    """Feed ``seconds`` of 500 Hz raw stream in chunks; sample the memory held."""
    import tracemalloc

    X, _ = make_wiping_episodes(40, raw=True, random_state=3)
    data = [(ep.to_numpy(), ep.index.to_numpy(), _plan(ep)) for ep in X]
    chunk = int(chunk_seconds * RAW_RATE)
    online = pipe.stream(start=data[0][2][0], end=data[0][2][1])
    tracemalloc.start()
    fed, offset, k, next_mark = 0, 0.0, 0, 0.0
    samples = []
    wall = time.perf_counter()
    while fed < seconds * RAW_RATE:
        values, times, (start, end) = data[k % len(data)]
        online.reset(start=start, end=end)
        for pos in range(0, len(values), chunk):
            online.update(values[pos:pos + chunk], offset + times[pos:pos + chunk])
            fed += len(values[pos:pos + chunk])
            if fed / RAW_RATE >= next_mark:
                current, _ = tracemalloc.get_traced_memory()
                # allocated blocks too: small blocks that numpy and scipy keep
                # for reuse fill up over the first hour (they level off) and
                # count in the traced bytes; the stream's own buffers do not
                # change (nbytes)
                samples.append({"stream_s": round(fed / RAW_RATE, 1),
                                "traced_bytes": current, "nbytes": online.nbytes,
                                "allocated_blocks": sys.getallocatedblocks()})
                next_mark += every_s
        online.flush()
        offset += times[-1] + 1.0
        k += 1
    wall = time.perf_counter() - wall
    tracemalloc.stop()
    traced = [m["traced_bytes"] for m in samples[1:]] or [0]
    return {"stream_seconds": fed / RAW_RATE, "samples_fed": fed,
            "chunk_samples": chunk, "episodes_streamed": k,
            "wall_s_with_tracemalloc": round(wall, 1), "marks": samples,
            "traced_bytes_min_max_after_first_mark": [min(traced), max(traced)],
            "nbytes_constant": len({m["nbytes"] for m in samples}) == 1}


def raw_main(args, report):
    pipe, fit_s = fit_raw_chain(args.raw_episodes)
    det = pipe.steps[-1][1]
    lengths = sorted(s.length for s in det.shapelets_.values())
    print(f"raw chain: {len(det.classes_)} labels, lengths {lengths}, fitted in "
          f"{fit_s:.1f} s on {args.raw_episodes} raw episodes")
    equality = raw_equality(pipe, args.equality_runs)
    print(f"stream == batch: {equality['equal_within_1e-9_s']}/{equality['runs']} "
          f"runs (bitwise {equality['bitwise_equal']}), "
          f"{equality['events_compared']} events")
    cost, n = raw_cost(pipe, args.cost_episodes, [1, 10, 50, 500], args.repeats)
    print(f"{'raw chunk':<12}{'ms':>6}{'us/sample':>11}{'cpu us/sample':>15}"
          f"{'p99 us/update':>15}")
    for r in cost.values():
        print(f"{r['chunk_size']:<12}{r['chunk_ms_at_500hz']:>6.0f}"
              f"{r['us_per_raw_sample']:>11.1f}{r['cpu_us_per_raw_sample']:>15.1f}"
              f"{r['us_per_update_p99']:>15.0f}")
    memory = raw_memory(pipe, args.hour_seconds)
    lo, hi = memory["traced_bytes_min_max_after_first_mark"]
    print(f"memory over {memory['stream_seconds']:.0f} s of stream "
          f"({memory['samples_fed']} samples): traced {lo}-{hi} bytes after the "
          f"first mark, online.nbytes constant: {memory['nbytes_constant']}")
    report["raw_chain"] = {
        "pipeline": "GravityCompensator -> TaskFrameTransformer(start/end plan) -> "
                    "Downsampler(25.0, causal=True) -> WeakShapeletEventDetector("
                    "threshold=0.2, max_length=50, n_lengths=3, max_dims=2)",
        "targets": {"equality_runs": 150, "us_per_raw_sample_median": 20,
                    "memory": "flat over 1 h at 500 Hz"},
        "n_labels": len(det.classes_), "shapelet_lengths": lengths,
        "fit_seconds": round(fit_s, 1),
        "group_delay_s": pipe.steps[2][1].group_delay_,
        "equality": equality, "cost": cost, "cost_samples": n, "memory": memory,
    }


# ------------------------------------------------- against another checkout

#: One measurement in a child process of either checkout (its cwd, so that
#: ``-c`` imports that checkout's package): the 25 Hz detector of
#: :func:`fit_detector` fed one sample at a time and in 25-sample chunks, and
#: the raw chain of :func:`fit_raw_chain` (fitted on ``n_raw`` raw episodes)
#: fed 3 unseen raw episodes one sample at a time and in chunks of 10 and 500;
#: CPU and wall medians per sample.
VERSION_CHILD = r"""
import json, sys, time, warnings
import numpy as np
from skshapelet import (Downsampler, GravityCompensator, TaskFrameTransformer,
                        WeakShapeletEventDetector)
from skshapelet.datasets import make_wiping_episodes
from skshapelet.pipeline import make_event_pipeline
n_fit, n_stream, inner, n_raw = (int(a) for a in sys.argv[1:5])
X, y = make_wiping_episodes(n_fit, raw=False, random_state=0)
det = WeakShapeletEventDetector(threshold=0.2, max_length=50, n_lengths=3,
                                max_dims=2, random_state=0).fit(X, y)
Xs, _ = make_wiping_episodes(n_stream, raw=False, random_state=1)
stream = np.concatenate([x.to_numpy() for x in Xs])
ref = det.predict_events([stream])[0]
out = {"samples": len(stream), "events": [[e[0], e[1], e[2]] for e in ref]}

def timed(run):
    cpus, walls = [], []
    for _ in range(inner):
        cpu, wall = time.process_time(), time.perf_counter()
        run()
        walls.append(time.perf_counter() - wall)
        cpus.append(time.process_time() - cpu)
    return float(np.median(cpus)), float(np.median(walls))

def feed(chunk):
    online, events = det.stream(), []
    for pos in range(0, len(stream), chunk):
        events.extend(online.update(stream[pos] if chunk == 1
                                    else stream[pos:pos + chunk]))
    events.extend(online.flush())
    got = sorted((e[:3] for e in events), key=lambda e: (e[1], e[0]))
    assert got == ref, "streamed events differ from predict_events"

for name, chunk in (("", 1), ("chunk25_", 25)):
    cpu, wall = timed(lambda: feed(chunk))
    out[name + "cpu_us"] = 1e6 * cpu / len(stream)
    out[name + "wall_us"] = 1e6 * wall / len(stream)
if n_raw:
    Xr, yr = make_wiping_episodes(n_raw, raw=True, random_state=0)
    pipe = make_event_pipeline(
        GravityCompensator(), TaskFrameTransformer(),
        Downsampler(25.0, causal=True), WeakShapeletEventDetector(
            threshold=0.2, max_length=50, n_lengths=3, max_dims=2,
            random_state=0))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        pipe.fit(Xr, yr)
    Xt, _ = make_wiping_episodes(3, raw=True, random_state=2)
    data = [(ep.to_numpy(), ep.index.to_numpy(),
             ep[["px", "py", "pz"]].to_numpy()[[0, -1]]) for ep in Xt]
    n = sum(len(v) for v, _, _ in data)
    raw_ref = pipe.predict_events(Xt)
    out["raw_samples"] = n
    out["raw_events"] = [[list(e) for e in r] for r in raw_ref]

    def feed_raw(chunk):
        for (values, times, plan), want in zip(data, raw_ref):
            online, events = pipe.stream(start=plan[0], end=plan[1]), []
            for pos in range(0, len(values), chunk):
                if chunk == 1:
                    events.extend(online.update(values[pos], float(times[pos])))
                else:
                    events.extend(online.update(values[pos:pos + chunk],
                                                times[pos:pos + chunk]))
            events.extend(online.flush())
            got = sorted((e[:3] for e in events), key=lambda e: (e[1], e[0]))
            assert got == want, "raw stream differs from predict_events"

    for chunk in (1, 10, 500):
        cpu, wall = timed(lambda: feed_raw(chunk))
        out[f"raw{chunk}_cpu_us"] = 1e6 * cpu / n
        out[f"raw{chunk}_wall_us"] = 1e6 * wall / n
print(json.dumps(out))
"""

#: The figures of :data:`VERSION_CHILD` compared (``cpu_us`` is the single
#: samples of the 25 Hz detector, the comparison of issue 17).
VERSION_MODES = ("", "chunk25_", "raw1_", "raw10_", "raw500_")


def _version_run(root, n_fit, n_stream, inner, n_raw):
    out = subprocess.run([sys.executable, "-c", VERSION_CHILD, str(n_fit),
                          str(n_stream), str(inner), str(n_raw)], cwd=root,
                         capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def versions(other, repeats, n_fit, n_stream, inner=3, n_raw=0):
    """Online costs of this checkout and ``other``, alternated (medians)."""
    other = Path(other).resolve()
    runs = {"this": [], "other": []}
    events = {}
    for _ in range(repeats):
        for name, root in (("other", other), ("this", REPO)):
            r = _version_run(root, n_fit, n_stream, inner, n_raw)
            runs[name].append(r)
            events[name] = (r["events"], r.get("raw_events"))
    out = {"other": str(other), "repeats": repeats, "inner_repeats": inner,
           "fit_episodes": n_fit, "raw_fit_episodes": n_raw,
           "stream_samples": runs["this"][0]["samples"],
           "same_events": events["this"] == events["other"]}
    modes = [m for m in VERSION_MODES if m + "cpu_us" in runs["this"][0]]
    for name, rs in runs.items():
        out[name] = {}
        for m in modes:
            key = m.rstrip("_") or "single"
            out[name][key] = {
                "cpu_us_per_sample": float(np.median([r[m + "cpu_us"] for r in rs])),
                "wall_us_per_sample": float(np.median([r[m + "wall_us"]
                                                       for r in rs])),
                "cpu_runs": [round(r[m + "cpu_us"], 2) for r in rs]}
        # the single-sample figures at the top level, as before
        out[name].update(out[name]["single"])
    out["cpu_ratio_this_over_other"] = (out["this"]["cpu_us_per_sample"]
                                        / out["other"]["cpu_us_per_sample"])
    out["wall_ratio_this_over_other"] = (out["this"]["wall_us_per_sample"]
                                         / out["other"]["wall_us_per_sample"])
    out["cpu_ratios"] = {}
    for m in modes:
        key = m.rstrip("_") or "single"
        this, that = out["this"][key], out["other"][key]
        out["cpu_ratios"][key] = this["cpu_us_per_sample"] / that["cpu_us_per_sample"]
        print(f"{key:<10} this {this['cpu_us_per_sample']:6.1f} us CPU, other "
              f"{that['cpu_us_per_sample']:6.1f} us CPU per sample (ratio "
              f"{out['cpu_ratios'][key]:.2f})")
    print(f"vs {other}: same events: {out['same_events']}")
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--episodes", type=int, default=60,
                        help="training episodes (the fit takes a while)")
    parser.add_argument("--stream-episodes", type=int, default=40)
    parser.add_argument("--raw-episodes", type=int, default=120,
                        help="raw training episodes of the raw chain")
    parser.add_argument("--equality-runs", type=int, default=150)
    parser.add_argument("--cost-episodes", type=int, default=10)
    parser.add_argument("--hour-seconds", type=float, default=3600.0)
    parser.add_argument("--raw-only", action="store_true",
                        help="skip the 25 Hz detector part")
    parser.add_argument("--other", default=None,
                        help="a checkout of an earlier commit: also measure its "
                             "single-sample detector, alternating with this one")
    parser.add_argument("--other-raw-episodes", type=int, default=0,
                        help="with --other: also compare the raw chain, fitted "
                             "on this many raw episodes (0: not)")
    parser.add_argument("--versions-only", action="store_true",
                        help="with --other: only that comparison, written to "
                             "bench_online_versions.json")
    parser.add_argument("--quick", action="store_true",
                        help="a smoke run: small everything, results not written "
                             "over the benchmark's")
    args = parser.parse_args()
    if args.quick:
        args.repeats, args.episodes, args.stream_episodes = 1, 30, 5
        args.raw_episodes, args.equality_runs = 40, 9
        args.cost_episodes, args.hour_seconds = 2, 120.0
    if args.versions_only:
        if not args.other:
            parser.error("--versions-only needs --other")
        report = {"benchmark": "bench_online (versions)",
                  "versions": versions(args.other, args.repeats, args.episodes,
                                       args.stream_episodes,
                                       n_raw=args.other_raw_episodes)}
        _machine(report)
        write_results(RESULTS.with_name("bench_online_versions_quick.json"
                                        if args.quick else
                                        "bench_online_versions.json"), report)
        return
    if args.raw_only:
        report = {"benchmark": "bench_online", "repeats": args.repeats}
        raw_main(args, report)
        _machine(report)
        write_results(RESULTS.with_name("bench_online_raw_quick.json" if args.quick
                                        else "bench_online_raw.json"), report)
        return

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
    raw_main(args, report)
    if args.other:
        report["versions"] = versions(args.other, args.repeats, args.episodes,
                                      args.stream_episodes,
                                      n_raw=args.other_raw_episodes)
    _machine(report)
    write_results(RESULTS.with_name("bench_online_quick.json") if args.quick
                  else RESULTS, report)


def _machine(report):
    report["machine_end"] = {"load_average": (list(os.getloadavg()) if
                                              hasattr(os, "getloadavg") else None)}


if __name__ == "__main__":
    main()
