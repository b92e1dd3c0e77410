"""Fit time and peak memory at 520, 2,600 and 5,200 episodes (issue 8).

Each size is ``make_wiping_episodes(n, raw=False, random_state=0)``, fitted
whole with the thesis best configuration (euclidean, fixed delta 0.2) and, with
``--kde``, the default one. Every fit runs in a fresh subprocess so that its
peak resident memory (``resource.getrusage(RUSAGE_SELF).ru_maxrss``, minus the
size before the fit) and its ``tracemalloc`` peak (numpy allocations included)
belong to that fit alone. Targets: time grows at most 12x from 520 to 5,200
episodes, peak memory stays under 4 GB.

Run ``python benchmarks/bench_scaling.py [--sizes 520,2600,5200] [--kde]
[--no-tracemalloc]``; it prints the table and writes
``benchmarks/results/bench_scaling.json``.
"""

import argparse
import json
import os
import platform
import subprocess
import sys
from pathlib import Path

CHILD = r"""
import json, resource, sys, time, tracemalloc
from skshapelet import WeakShapeletEventDetector
from skshapelet.datasets import make_wiping_episodes
n, threshold, trace = int(sys.argv[1]), sys.argv[2], sys.argv[3] == "1"
threshold = threshold if threshold in ("kde", "max_ig") else float(threshold)
X, y = make_wiping_episodes(n, raw=False, random_state=0)
rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
if trace:
    tracemalloc.start()
start = time.perf_counter()
est = WeakShapeletEventDetector("euclidean", threshold=threshold,
                                random_state=0).fit(X, y)
elapsed = time.perf_counter() - start
peak = tracemalloc.get_traced_memory()[1] if trace else None
rss1 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps({"n_episodes": n, "fit_s": elapsed,
                  "tracemalloc_peak_mb": None if peak is None else peak / 2**20,
                  "rss_peak_mb": rss1 / 1024, "rss_before_fit_mb": rss0 / 1024,
                  "n_candidates": {k: int(v) for k, v in est.n_candidates_.items()},
                  "n_shapelets": len(est.shapelets_)}))
"""


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="520,2600,5200")
    parser.add_argument("--kde", action="store_true")
    parser.add_argument("--no-tracemalloc", action="store_true",
                        help="tracemalloc slows numpy-heavy code down; without it "
                             "only the resident-memory peak is reported")
    args = parser.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    thresholds = ["0.2"] + (["kde"] if args.kde else [])
    results = {}
    for threshold in thresholds:
        rows = []
        for n in sizes:
            # time without tracemalloc (it slows allocation-heavy code), then
            # memory with it
            runs = [("0", "time")] + ([] if args.no_tracemalloc else [("1", "mem")])
            row = {}
            for trace, what in runs:
                out = subprocess.run([sys.executable, "-c", CHILD, str(n), threshold,
                                      trace], check=True, capture_output=True,
                                     text=True)
                res = json.loads(out.stdout.strip().splitlines()[-1])
                if what == "time":
                    row.update(res)
                else:
                    row["tracemalloc_peak_mb"] = res["tracemalloc_peak_mb"]
            rows.append(row)
            print(f"threshold={threshold} n={n}: fit {row['fit_s']:.1f} s, "
                  f"rss peak {row['rss_peak_mb']:.0f} MB, tracemalloc peak "
                  f"{row.get('tracemalloc_peak_mb') or float('nan'):.0f} MB, "
                  f"clusters {row['n_candidates']['clusters']}", flush=True)
        base = rows[0]["fit_s"]
        for row in rows:
            row["time_ratio_vs_first"] = round(row["fit_s"] / base, 2)
        results[f"threshold={threshold}"] = rows
    results["meta"] = {"python": platform.python_version(), "cpus": os.cpu_count(),
                       "load_average": os.getloadavg()}
    out = Path(__file__).parent / "results" / "bench_scaling.json"
    out.parent.mkdir(exist_ok=True)
    out.write_text(json.dumps(results, indent=2) + "\n")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
