"""Fit time and peak memory at 520, 2,600 and 5,200 episodes (issue 8).

Each size is ``make_wiping_episodes(n, raw=False, random_state=0)``, fitted
whole with the thesis best configuration (euclidean, fixed delta 0.2) and, with
``--kde``, the default one; both with the default screening and candidate
sampling (``screen_size=128``, ``max_source_episodes=1000``). At the sizes of
``--exhaustive-sizes`` (default 520) the thesis's exhaustive search
(``screen_size=None, max_source_episodes=None``) runs too, for the gain measured
in the same run. ``--repeats`` fits of each configuration run one after the
other and the median time is reported. Every fit runs in a fresh subprocess so that its
peak resident memory (``resource.getrusage(RUSAGE_SELF).ru_maxrss``, minus the
size before the fit) and its ``tracemalloc`` peak (numpy allocations included)
belong to that fit alone. Targets: time grows at most 12x from 520 to 5,200
episodes, peak memory stays under 4 GB.

Run ``python benchmarks/bench_scaling.py [--sizes 520,2600,5200] [--kde]
[--no-tracemalloc] [--repeats N] [--exhaustive-sizes 520]``; it prints the
table and writes ``benchmarks/results/bench_scaling.json``.
"""

import argparse
import json
import statistics
import subprocess
import sys

from _common import machine_meta, write_results

CHILD = r"""
import json, resource, sys, time, tracemalloc
from skshapelet import WeakShapeletEventDetector
from skshapelet.datasets import make_wiping_episodes
n, threshold, trace = int(sys.argv[1]), sys.argv[2], sys.argv[3] == "1"
exhaustive = sys.argv[4] == "1"
threshold = threshold if threshold in ("kde", "max_ig") else float(threshold)
search = dict(screen_size=None, max_source_episodes=None) if exhaustive else {}
X, y = make_wiping_episodes(n, raw=False, random_state=0)
rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
if trace:
    tracemalloc.start()
start = time.perf_counter()
est = WeakShapeletEventDetector("euclidean", threshold=threshold,
                                random_state=0, **search).fit(X, y)
elapsed = time.perf_counter() - start
peak = tracemalloc.get_traced_memory()[1] if trace else None
rss1 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps({"n_episodes": n, "fit_s": elapsed,
                  "tracemalloc_peak_mb": None if peak is None else peak / 2**20,
                  "rss_peak_mb": rss1 / 1024, "rss_before_fit_mb": rss0 / 1024,
                  "n_candidates": {k: int(v) for k, v in est.n_candidates_.items()},
                  "n_shapelets": len(est.shapelets_),
                  "shapelets": {lab: [s.source_episode, s.source_start,
                                      list(s.channels), s.length, s.info_gain]
                                for lab, s in est.shapelets_.items()}}))
"""


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="520,2600,5200")
    parser.add_argument("--kde", action="store_true")
    parser.add_argument("--no-tracemalloc", action="store_true",
                        help="tracemalloc slows numpy-heavy code down; without it "
                             "only the resident-memory peak is reported")
    parser.add_argument("--repeats", type=int, default=1)
    parser.add_argument("--exhaustive-sizes", default="520",
                        help="sizes at which the thesis's exhaustive search runs "
                             "too ('' for none)")
    args = parser.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    exhaustive_sizes = {int(s) for s in args.exhaustive_sizes.split(",") if s}
    thresholds = ["0.2"] + (["kde"] if args.kde else [])
    results = {}

    def child(n, threshold, trace, exhaustive):
        out = subprocess.run([sys.executable, "-c", CHILD, str(n), threshold,
                              trace, "1" if exhaustive else "0"], check=True,
                             capture_output=True, text=True)
        return json.loads(out.stdout.strip().splitlines()[-1])

    for threshold in thresholds:
        for exhaustive in (False, True):
            rows = []
            for n in sizes:
                if exhaustive and n not in exhaustive_sizes:
                    continue
                # time without tracemalloc (it slows allocation-heavy code),
                # then memory with it
                timed = [child(n, threshold, "0", exhaustive)
                         for _ in range(args.repeats)]
                row = dict(timed[0])
                row["fit_s_runs"] = [r["fit_s"] for r in timed]
                row["fit_s"] = statistics.median(row["fit_s_runs"])
                row["rss_peak_mb"] = max(r["rss_peak_mb"] for r in timed)
                if not args.no_tracemalloc:
                    row["tracemalloc_peak_mb"] = child(
                        n, threshold, "1", exhaustive)["tracemalloc_peak_mb"]
                rows.append(row)
                kind = "exhaustive" if exhaustive else "default"
                print(f"threshold={threshold} {kind} n={n}: "
                      f"fit {row['fit_s']:.1f} s (runs "
                      f"{', '.join(f'{t:.1f}' for t in row['fit_s_runs'])}), "
                      f"rss peak {row['rss_peak_mb']:.0f} MB, tracemalloc peak "
                      f"{row.get('tracemalloc_peak_mb') or float('nan'):.0f} MB, "
                      f"clusters {row['n_candidates']['clusters']}, scored on all "
                      f"{row['n_candidates']['screened']}", flush=True)
            if not rows:
                continue
            base = rows[0]["fit_s"]
            for row in rows:
                row["time_ratio_vs_first"] = round(row["fit_s"] / base, 2)
            key = f"threshold={threshold}" + (" exhaustive" if exhaustive else "")
            results[key] = rows
        ex = results.get(f"threshold={threshold} exhaustive", [])
        for row in ex:
            fast = next(r for r in results[f"threshold={threshold}"]
                        if r["n_episodes"] == row["n_episodes"])
            same = sum(fast["shapelets"].get(k) == v
                       for k, v in row["shapelets"].items())
            print(f"threshold={threshold} n={row['n_episodes']}: exhaustive / default "
                  f"fit time {row['fit_s'] / fast['fit_s']:.2f}x, same shapelet for "
                  f"{same} of {len(row['shapelets'])} labels")
    results["meta"] = machine_meta()
    write_results("bench_scaling.json", results)


if __name__ == "__main__":
    main()
