"""Where the fit's time goes: phases and kernels of one sequential fit (issue 28).

Fits the default :class:`~skshapelet.WeakShapeletEventDetector` (``n_jobs=None``,
``random_state=0``) on ``make_wiping_episodes(520, raw=False, random_state=0)``
(``--train-size`` episodes, default all 520) ``--repeats`` times (default once)
per ``--threshold`` (default ``kde`` and ``0.2``, the thesis's best
configuration), all in one process (the first fit of a process also pays its
first imports and allocations; ``--warm-up`` fits once untimed first), and
reports, for the fit of median CPU time,

- the wall and CPU seconds of the fit (CPU time of this process, less
  sensitive than the wall time to other processes on a shared machine);
- the wall seconds spent in each phase (candidates and Alg. 5, the screening
  rounds, the final scoring pass, Alg. 1's choice, the detection-aware
  choice, the alternatives, the label report), measured by wrapping the
  library's functions (nested phases are included in their parents);
- with ``--cprofile``, a second fit under :mod:`cProfile` and its
  ``--top`` functions by own time.

Run ``python benchmarks/profile_fit.py [--threshold kde 0.2] [--repeats N]
[--warm-up] [--cprofile] [--out NAME]``; it prints the tables and writes
``benchmarks/results/NAME`` (default ``profile_fit.json``).
"""

import argparse
import cProfile
import functools
import os
import pstats
import time
import warnings

import numpy as np
from _common import machine_meta, write_results

import skshapelet
from skshapelet import WeakShapeletEventDetector
from skshapelet.datasets import make_wiping_episodes
from skshapelet.detect import _detector
from skshapelet.learn import _candidates, _fit, _search

#: (module, function, phase name): the phases timed, outermost first
PHASES = [
    (_detector, "fit_shapelets", "search and choices (fit_shapelets)"),
    (_search, "_candidate_groups", "candidates and Alg. 5"),
    (_candidates, "radius_clustering", "  of which Alg. 5"),
    (_search, "_score_groups", "scores (screening + final pass)"),
    (_search, "_screen", "  of which the screening"),
    (_search, "_choices", "Alg. 1's choice"),
    (_fit, "choose_by_detections", "detection-aware choice"),
    (_fit, "find_alternatives", "alternatives"),
    (_detector, "assess_fit", "label report (assess_fit)"),
]


def _timed_phases(spent):
    """Wrap the phase functions; returns the originals to restore."""
    saved = []
    for module, name, label in PHASES:
        original = getattr(module, name, None)
        if original is None:
            continue

        @functools.wraps(original)
        def wrapper(*args, _f=original, _label=label, **kwargs):
            start = time.perf_counter()
            try:
                return _f(*args, **kwargs)
            finally:
                spent[_label] = spent.get(_label, 0.0) + time.perf_counter() - start

        saved.append((module, name, original))
        setattr(module, name, wrapper)
    return saved


def one_fit(X, y, threshold, spent=None):
    est = WeakShapeletEventDetector(threshold=threshold, random_state=0)
    saved = _timed_phases(spent) if spent is not None else []
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            wall, cpu = time.perf_counter(), time.process_time()
            est.fit(X, y)
            wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    finally:
        for module, name, original in saved:
            setattr(module, name, original)
    return est, wall, cpu


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threshold", nargs="+", default=["kde", "0.2"])
    parser.add_argument("--train-size", type=int, default=520)
    parser.add_argument("--cprofile", action="store_true")
    parser.add_argument("--top", type=int, default=12)
    parser.add_argument("--repeats", type=int, default=1,
                        help="timed fits per threshold (medians reported)")
    parser.add_argument("--warm-up", action="store_true",
                        help="one untimed default fit first, so that no timed fit "
                        "pays the process's first imports and allocations")
    parser.add_argument("--out", default="profile_fit.json")
    args = parser.parse_args()
    X, y = make_wiping_episodes(520, raw=False, random_state=0)
    X, y = X[:args.train_size], y[:args.train_size]
    results = {"load_before": os.getloadavg(), "warm_up": args.warm_up,
               "repeats": args.repeats}
    if args.warm_up:
        one_fit(X, y, "kde")
    for text in args.threshold:
        threshold = text if text in ("kde", "max_ig") else float(text)
        runs = []
        for _ in range(args.repeats):
            spent = {}
            est, wall, cpu = one_fit(X, y, threshold, spent)
            runs.append((cpu, wall, spent))
        cpu, wall, spent = sorted(runs, key=lambda r: r[0])[len(runs) // 2]
        row = {"wall_s": round(wall, 2), "cpu_s": round(cpu, 2),
               "cpu_runs_s": [round(r[0], 2) for r in runs],
               "phases_wall_s": {k: round(v, 2) for k, v in spent.items()},
               "n_candidates": {k: int(v) for k, v in est.n_candidates_.items()}}
        print(f"threshold={text}: fit {wall:.2f} s wall, {cpu:.2f} s CPU "
              f"(median of {len(runs)}; load {os.getloadavg()[0]:.1f})", flush=True)
        for label in [p[2] for p in PHASES if p[2] in spent]:
            print(f"  {label:40s} {spent[label]:7.2f} s", flush=True)
        if args.cprofile:
            prof = cProfile.Profile()
            prof.enable()
            one_fit(X, y, threshold)
            prof.disable()
            stats = pstats.Stats(prof)
            top = sorted(stats.stats.items(), key=lambda kv: -kv[1][2])[:args.top]
            row["cprofile_own_s"] = {
                f"{os.path.basename(f)}:{line}({fn})": round(v[2], 2)
                for (f, line, fn), v in top}
            print("  own time under cProfile:", flush=True)
            for key, seconds in row["cprofile_own_s"].items():
                print(f"    {key:60s} {seconds:6.2f} s", flush=True)
        results[f"threshold={text}"] = row
    results["load_after"] = os.getloadavg()
    results["meta"] = machine_meta(
        skshapelet=skshapelet.__version__, numpy=np.__version__,
        data="make_wiping_episodes(520, raw=False, random_state=0)"
        f"[:{args.train_size}]")
    write_results(args.out, results)


if __name__ == "__main__":
    main()
