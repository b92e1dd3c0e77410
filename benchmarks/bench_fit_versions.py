"""Fit time of this tree against another checkout, in one run (issue 15 target).

Fits the default and the thesis-best configuration on 468 of
``make_wiping_episodes(520, raw=False)`` with the code of this repository and
with the code of ``--other`` (a checkout of an earlier commit, e.g. made with
``git worktree add /tmp/base <commit>``), alternating the two in separate
processes so that both see the same machine load. Prints the medians and their
ratio and writes ``benchmarks/results/bench_fit_versions.json``.

    python benchmarks/bench_fit_versions.py --other /tmp/base [--repeats 3]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
from pathlib import Path

from _common import REPO, git_state, machine_meta, write_results

CONFIGS = {"default": {}, "thesis_best": {"threshold": 0.2}}

CHILD = r"""
import json, sys, time, warnings
from skshapelet import WeakShapeletEventDetector
from skshapelet.datasets import make_wiping_episodes
X, y = make_wiping_episodes(520, raw=False, random_state=0)
weak = [{label for label, *_ in ev} for ev in y]
params = json.loads(sys.argv[1])
with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    start = time.perf_counter()
    WeakShapeletEventDetector(random_state=0, **params).fit(X[:468], weak[:468])
print(time.perf_counter() - start)
"""


def fit_seconds(root, params):
    out = subprocess.run([sys.executable, "-c", CHILD, json.dumps(params)],
                         cwd=root, capture_output=True, text=True, check=True)
    return float(out.stdout.strip().splitlines()[-1])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--other", required=True, help="checkout to compare with")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--output", default="bench_fit_versions.json")
    args = parser.parse_args(argv)
    other = Path(args.other).resolve()
    times = {name: {"this": [], "other": []} for name in CONFIGS}
    for _ in range(args.repeats):
        for name, params in CONFIGS.items():
            times[name]["other"].append(fit_seconds(other, params))
            times[name]["this"].append(fit_seconds(REPO, params))
    result = {}
    for name, t in times.items():
        this, base = statistics.median(t["this"]), statistics.median(t["other"])
        result[name] = {"this_s": this, "other_s": base, "ratio": this / base,
                        "runs": t}
        print(f"{name:12s} this {this:6.2f} s   other {base:6.2f} s   "
              f"ratio {this / base:.2f}")
    other_commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=other,
                                  capture_output=True, text=True).stdout.strip()
    commit, dirty = git_state()
    write_results(args.output, {"commit": commit, "dirty": dirty,
                                "other_commit": other_commit,
                                "machine": machine_meta(), "results": result})


if __name__ == "__main__":
    sys.exit(main())
