"""Fit time of WeakShapeletEventDetector on the simulated wiping data (issues 4, 8).

Data: ``make_wiping_episodes(520, raw=False, random_state=0)``; every fit uses
the first 468 episodes (the training part of one 10-fold split, as in the
thesis's per-fold timings). Figures (seconds, median of ``--repeats`` runs):

- ``fit[metric][threshold]``: every metric x threshold method ("kde",
  "max_ig", fixed delta 0.2), all other parameters at their defaults
  (thesis Table 4.2 parameters);
- ``fit_exhaustive[metric][threshold]`` (``--exhaustive``): the same for the
  thesis's exhaustive search (``screen_size=None, max_source_episodes=None``)
  of the configurations run, measured in the same run as the defaults;
- ``fit_channels_exhaustive[metric][threshold]`` (``--channel-search forward
  exhaustive``): the same with the thesis's exhaustive channel-subset search
  (``channel_search="exhaustive"``); ``--train-size`` sets the training
  episodes (default 468; 520 is the thesis's whole set). Every entry also
  records the channels and length of each learned shapelet;
- ``cv10``: 10-fold ``cross_validate`` (fit + event-F1 scoring) of the thesis
  best configuration (euclidean, fixed delta 0.2), once with ``n_jobs=1`` and
  once with the folds in parallel (``--cv-jobs``, default 2);
- ``n_jobs_comparison`` (``--compare-jobs J``, default 2; 0 skips it): for
  every size of ``--sizes`` (training episodes, default 468) and the
  configurations run, the detector's fit sequentially (``n_jobs=None``), with
  ``n_jobs=J`` as the library runs it (``"auto"``: sequential below
  ``skshapelet.core._parallel.MIN_PARALLEL_EPISODES`` episodes or without an idle
  core) and with ``n_jobs=J`` forced onto the workers (``"forced"``: no size
  or load rule), the three timed alternately in every repeat, plus
  ``predict_events`` on all 520 episodes the same three ways. Ratios are
  sequential / parallel of the same run; the load averages are recorded
  before and after.

- ``channel_sweep`` (``--channels 6 9 12 24``; issue 28): the default
  detector fitted on ``--sweep-episodes`` simulated episodes (default 200)
  widened to every channel count with slow random walks (``n0``, ``n1``, ...;
  step std 0.05 N per sample), for every ``--channel-search`` mode (default
  "forward"; "exhaustive" only up to ``--exhaustive-max`` channels). Each fit
  runs in a fresh process (one core, ``n_jobs=None``), which reports its fit
  time (median of ``--repeats``), its peak resident memory, the channels of
  the learned shapelets and the macro event F1 (2 s) on the 100 held-out
  episodes that follow; ratios to the 6-channel fit of the same mode.

Run ``python benchmarks/bench_fit.py [--repeats N] [--n-jobs J] [--quick]
[--sizes N ...] [--compare-jobs J] [--channels C ...] [--out NAME]``; it prints
the tables and writes ``benchmarks/results/NAME`` (default ``bench_fit.json``).
"""

import argparse
import os
import resource
import time
from concurrent.futures import ProcessPoolExecutor
from contextlib import contextmanager
from multiprocessing import get_context

import numpy as np
import pandas as pd
from _common import machine_meta, timed, write_results
from sklearn.model_selection import KFold, cross_validate

import skshapelet
from skshapelet import WeakShapeletEventDetector
from skshapelet.core import _parallel
from skshapelet.datasets import make_wiping_episodes
from skshapelet.detect import _detector
from skshapelet.metrics import make_event_scorer

METRICS = ("euclidean", "manhattan", "angular")
THRESHOLDS = ("kde", "max_ig", 0.2)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--n-jobs", type=int, default=None,
                        help="n_jobs of the detector (default: None, sequential)")
    parser.add_argument("--cv-jobs", type=int, default=2)
    parser.add_argument("--quick", action="store_true",
                        help="only the best configuration and the default one")
    parser.add_argument("--no-cv", action="store_true")
    parser.add_argument("--exhaustive", action="store_true",
                        help="also time the thesis's exhaustive search")
    parser.add_argument("--sizes", type=int, nargs="+", default=[468],
                        help="training sizes of the n_jobs comparison")
    parser.add_argument("--compare-jobs", type=int, default=2,
                        help="n_jobs of the sequential/parallel comparison "
                        "(0: skip it)")
    parser.add_argument("--no-grid", action="store_true",
                        help="skip the metric x threshold table")
    parser.add_argument("--channels", type=int, nargs="*", default=[],
                        help="channel counts of the channel sweep (e.g. 6 9 12 24)")
    parser.add_argument("--channel-search", nargs="+", default=["forward"],
                        help="channel_search modes of the sweep")
    parser.add_argument("--exhaustive-max", type=int, default=12,
                        help="largest channel count swept with 'exhaustive'")
    parser.add_argument("--sweep-episodes", type=int, default=200)
    parser.add_argument("--train-size", type=int, default=468,
                        help="training episodes of the metric x threshold table")
    parser.add_argument("--out", default="bench_fit.json",
                        help="file name under benchmarks/results/")
    args = parser.parse_args()

    results = {}
    if args.channels:
        results["channel_sweep"] = channel_sweep(args)
    X, y = make_wiping_episodes(520, raw=False, random_state=0)
    X_fit, y_fit = X[:args.train_size], y[:args.train_size]
    configs = ([("euclidean", 0.2), ("euclidean", "kde")] if args.quick
               else [(m, t) for m in METRICS for t in THRESHOLDS])
    results.update({"fit": {}, "n_candidates": {}})
    searches = [("fit" if mode == "forward" else f"fit_channels_{mode}",
                 {"channel_search": mode}) for mode in args.channel_search]
    for key, _ in searches:
        results.setdefault(key, {})
    if args.exhaustive:
        results["fit_exhaustive"] = {}
        searches.append(("fit_exhaustive",
                         {"screen_size": None, "max_source_episodes": None}))
    for metric, threshold in ([] if args.no_grid else configs):
        for key, search in searches:
            est = WeakShapeletEventDetector(metric, threshold=threshold,
                                            random_state=0, n_jobs=args.n_jobs,
                                            **search)
            med, times, _ = timed(lambda est=est: est.fit(X_fit, y_fit),
                                  args.repeats)
            results[key].setdefault(metric, {})[str(threshold)] = {
                "shapelets": {lab: [list(sh.channels), len(sh.values)]
                              for lab, sh in sorted(est.shapelets_.items())},
                "median_s": round(med, 3), "runs_s": [round(t, 3) for t in times]}
            if key == "fit":
                results["n_candidates"].setdefault(metric, {})[str(threshold)] = {
                    k: int(v) for k, v in est.n_candidates_.items()}
            print(f"{key:14s} {metric:9s} threshold={threshold!s:6s}: {med:7.2f} s"
                  f" (runs {', '.join(f'{t:.2f}' for t in times)}) "
                  f"clusters={est.n_candidates_['clusters']} "
                  f"screened={est.n_candidates_['screened']}", flush=True)

    if args.compare_jobs:
        results["n_jobs_comparison"] = compare_jobs(
            X, y, configs, args.sizes, args.compare_jobs, args.repeats)

    if not args.no_cv:
        scorer = make_event_scorer()
        cv = KFold(10)
        for jobs in (1, args.cv_jobs):
            est = WeakShapeletEventDetector("euclidean", threshold=0.2, random_state=0,
                                            n_jobs=args.n_jobs)
            start = time.perf_counter()
            res = cross_validate(est, X, y, cv=cv, scoring=scorer, n_jobs=jobs)
            elapsed = time.perf_counter() - start
            results.setdefault("cv10", {})[f"n_jobs={jobs}"] = {
                "total_s": round(elapsed, 2),
                "fit_time_median_s": round(float(np.median(res["fit_time"])), 3),
                "score_time_median_s": round(float(np.median(res["score_time"])), 3),
                "macro_f1_mean": round(float(np.mean(res["test_score"])), 4),
            }
            print(f"10-fold CV best config (cross_validate n_jobs={jobs}): "
                  f"{elapsed:.1f} s, macro F1 {np.mean(res['test_score']):.3f}",
                  flush=True)

    results["meta"] = machine_meta(
        skshapelet=skshapelet.__version__, numpy=np.__version__,
        detector_n_jobs=args.n_jobs, repeats=args.repeats,
        data="make_wiping_episodes(520, raw=False, random_state=0), fit on "
        f"[:{args.train_size}]", channel_search=args.channel_search)
    write_results(args.out, results)


def widen(X, n_channels, seed=1):
    """Add slow random walks ``n0, n1, ...`` until there are ``n_channels``."""
    rng = np.random.default_rng(seed)
    out = []
    for x in X:
        extra = {f"n{j}": np.cumsum(rng.normal(0.0, 0.05, len(x)))
                 for j in range(n_channels - x.shape[1])}
        out.append(pd.concat([x, pd.DataFrame(extra, index=x.index)], axis=1))
    return out


def _sweep_fit(n_channels, mode, n_train, repeats):
    """One sweep point, run in a fresh process: time, peak RSS, channels, F1."""
    X, y = make_wiping_episodes(n_train + 100, raw=False, random_state=0)
    X = widen(X, n_channels)
    sets = [{lab for lab, _ in ev} for ev in y[:n_train]]
    times, cpu = [], []
    for _ in range(repeats):
        est = WeakShapeletEventDetector(random_state=0, channel_search=mode)
        start, start_cpu = time.perf_counter(), time.process_time()
        est.fit(X[:n_train], sets)
        times.append(time.perf_counter() - start)
        cpu.append(time.process_time() - start_cpu)
    f1 = make_event_scorer()(est, X[n_train:], y[n_train:])
    used = sorted({c for s in est.shapelets_.values() for c in s.channels})
    return {"median_s": round(float(np.median(times)), 3),
            "runs_s": [round(t, 3) for t in times],
            "median_cpu_s": round(float(np.median(cpu)), 3),
            "channel_search_": est.channel_search_,
            "peak_rss_gb": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
                                 / 2**20, 3),
            "channels_used": used,
            "noise_channels_used": [c for c in used if c.startswith("n")],
            "shapelets": {lab: [list(s.channels), len(s.values),
                                round(float(s.info_gain), 4)]
                          for lab, s in sorted(est.shapelets_.items())},
            "heldout_macro_f1": round(float(f1), 4),
            "n_candidates": {k: int(v) for k, v in est.n_candidates_.items()}}


def channel_sweep(args):
    """Fit time, memory, chosen channels and F1 against the channel count."""
    out = {"episodes": args.sweep_episodes, "heldout": 100,
           "load_before": os.getloadavg()}
    for mode in args.channel_search:
        rows = {}
        for n in args.channels:
            if mode == "exhaustive" and n > args.exhaustive_max:
                continue
            with ProcessPoolExecutor(1, mp_context=get_context("spawn")) as pool:
                rows[n] = pool.submit(_sweep_fit, n, mode, args.sweep_episodes,
                                      args.repeats).result()
            base = rows[min(rows)]
            rows[n]["x_first"] = round(rows[n]["median_s"] / base["median_s"], 3)
            rows[n]["x_first_cpu"] = round(rows[n]["median_cpu_s"]
                                           / base["median_cpu_s"], 3)
            print(f"channels {mode:10s} {n:3d}: fit {rows[n]['median_s']:7.2f} s "
                  f"(x{rows[n]['x_first']:.2f}), CPU {rows[n]['median_cpu_s']:7.2f} s "
                  f"(x{rows[n]['x_first_cpu']:.2f}, {rows[n]['channel_search_']}), "
                  "peak RSS "
                  f"{rows[n]['peak_rss_gb']:.2f} GB, held-out macro F1 "
                  f"{rows[n]['heldout_macro_f1']:.3f}, channels "
                  f"{' '.join(rows[n]['channels_used'])}", flush=True)
        out[mode] = {str(n): r for n, r in rows.items()}
    out["load_after"] = os.getloadavg()
    return out


@contextmanager
def forced_workers():
    """Let n_jobs use the workers at any size and load (no sequential rule)."""
    saved = (_parallel.MIN_PARALLEL_EPISODES, _detector.MIN_PARALLEL_PREDICT_EPISODES,
             _parallel.idle_cores)
    _parallel.MIN_PARALLEL_EPISODES = 0
    _detector.MIN_PARALLEL_PREDICT_EPISODES = 0
    _parallel.idle_cores = _parallel.cpu_count
    try:
        yield
    finally:
        (_parallel.MIN_PARALLEL_EPISODES, _detector.MIN_PARALLEL_PREDICT_EPISODES,
         _parallel.idle_cores) = saved


def compare_jobs(X, y, configs, sizes, jobs, repeats):
    """Sequential vs auto vs forced n_jobs=jobs, timed alternately."""
    modes = {"sequential": (None, False), "auto": (jobs, False),
             "forced": (jobs, True)}
    out = {"load_before": os.getloadavg()}
    # start the workers once, outside the timings (a fresh process pays this
    # on its first parallel call only; loky keeps the workers up afterwards)
    with forced_workers():
        WeakShapeletEventDetector(threshold=0.2, n_jobs=jobs).fit(X[:100], y[:100])
    for metric, threshold in configs:
        for size in sizes:
            runs = {m: [] for m in modes}
            for _ in range(repeats):
                for mode, (n_jobs, forced) in modes.items():
                    est = WeakShapeletEventDetector(metric, threshold=threshold,
                                                    random_state=0, n_jobs=n_jobs)
                    with forced_workers() if forced else _nothing():
                        start = time.perf_counter()
                        est.fit(X[:size], y[:size])
                        runs[mode].append(time.perf_counter() - start)
            med = {m: float(np.median(v)) for m, v in runs.items()}
            key = f"fit {metric} threshold={threshold} n={size}"
            out[key] = {m: {"median_s": round(med[m], 3),
                            "runs_s": [round(t, 3) for t in runs[m]]} for m in modes}
            out[key]["speedup_auto"] = round(med["sequential"] / med["auto"], 3)
            out[key]["speedup_forced"] = round(med["sequential"] / med["forced"], 3)
            print(f"{key}: sequential {med['sequential']:.2f} s, n_jobs={jobs} "
                  f"auto {med['auto']:.2f} s (x{out[key]['speedup_auto']:.2f}), "
                  f"forced {med['forced']:.2f} s (x{out[key]['speedup_forced']:.2f})"
                  f"  load {os.getloadavg()[0]:.2f}", flush=True)
    fitted = WeakShapeletEventDetector(random_state=0).fit(X[:468], y[:468])
    runs = {m: [] for m in modes}
    for _ in range(repeats):
        for mode, (n_jobs, forced) in modes.items():
            fitted.set_params(n_jobs=n_jobs)
            with forced_workers() if forced else _nothing():
                start = time.perf_counter()
                fitted.predict_events(X)
                runs[mode].append(time.perf_counter() - start)
    med = {m: float(np.median(v)) for m, v in runs.items()}
    key = f"predict_events n={len(X)}"
    out[key] = {m: {"median_s": round(med[m], 3)} for m in modes}
    print(f"{key}: sequential {med['sequential']:.2f} s, auto {med['auto']:.2f} s, "
          f"forced {med['forced']:.2f} s", flush=True)
    out["load_after"] = os.getloadavg()
    return out


@contextmanager
def _nothing():
    yield


if __name__ == "__main__":
    main()
