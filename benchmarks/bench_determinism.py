"""What the n_jobs-independent BLAS path costs, and whether models are the same bits.

Fits the default configuration on 468 of ``make_wiping_episodes(520,
raw=False)`` with ``n_jobs=1`` and ``n_jobs=2`` (two workers forced: no load
rule), with the code of this repository and with that of ``--other`` (a
checkout of an earlier commit, e.g. ``git worktree add /tmp/base <commit>``),
alternating in separate processes so that all see the same machine load.
Prints the median fit times, their ratios, and a digest of every model (the
shapelets' values, delta, gain and quality as bytes): equal digests are
bitwise-equal models. Writes ``benchmarks/results/bench_determinism.json``.

    python benchmarks/bench_determinism.py --other /tmp/base [--repeats 3]

Run it once as is and once with ``OPENBLAS_CORETYPE=Haswell`` (or another
kernel) to see the rounding of another BLAS kernel.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

from _common import REPO, git_state, machine_meta, write_results

CHILD = r"""
import hashlib, json, sys, time, warnings
import numpy as np
from skshapelet import WeakShapeletEventDetector
from skshapelet.core import _parallel
from skshapelet.datasets import make_wiping_episodes
_parallel.idle_cores = lambda: 2
X, y = make_wiping_episodes(520, raw=False, random_state=0)
weak = [{label for label, *_ in ev} for ev in y]
n_jobs = int(sys.argv[1])
with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    start = time.perf_counter()
    det = WeakShapeletEventDetector(random_state=0, n_jobs=n_jobs).fit(
        X[:468], weak[:468])
    seconds = time.perf_counter() - start
digest = hashlib.sha256()
for lab in det.classes_:
    s = det.shapelets_[lab]
    digest.update(np.ascontiguousarray(s.values).tobytes())
    digest.update(np.array([s.delta, s.info_gain, s.quality]).tobytes())
print(json.dumps({"seconds": seconds, "digest": digest.hexdigest()[:16]}))
"""


def fit(root, n_jobs):
    out = subprocess.run([sys.executable, "-c", CHILD, str(n_jobs)], cwd=root,
                         capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--other", required=True, help="checkout to compare with")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--output", default="bench_determinism.json")
    args = parser.parse_args(argv)
    roots = {"this": REPO, "other": Path(args.other).resolve()}
    runs = {(v, n): [] for v in roots for n in (1, 2)}
    for _ in range(args.repeats):
        for n_jobs in (1, 2):
            for version, root in roots.items():
                runs[version, n_jobs].append(fit(root, n_jobs))
    result = {}
    for (version, n_jobs), r in runs.items():
        digests = sorted({x["digest"] for x in r})
        result[f"{version}_n_jobs{n_jobs}"] = {
            "median_s": statistics.median(x["seconds"] for x in r),
            "seconds": [x["seconds"] for x in r], "digests": digests}
    for version in roots:
        one, two = result[f"{version}_n_jobs1"], result[f"{version}_n_jobs2"]
        same = one["digests"] == two["digests"] and len(one["digests"]) == 1
        print(f"{version:5s} n_jobs=1 {one['median_s']:6.2f} s  n_jobs=2 "
              f"{two['median_s']:6.2f} s  models n_jobs=1 {one['digests']} "
              f"n_jobs=2 {two['digests']}  same bits: {same}")
    for n_jobs in (1, 2):
        this = result[f"this_n_jobs{n_jobs}"]["median_s"]
        other = result[f"other_n_jobs{n_jobs}"]["median_s"]
        result[f"ratio_n_jobs{n_jobs}"] = this / other
        print(f"n_jobs={n_jobs}: this / other = {this / other:.3f}")
    other_commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"],
                                  cwd=roots["other"], capture_output=True,
                                  text=True).stdout.strip()
    commit, dirty = git_state()
    env = {k: v for k, v in os.environ.items() if k.startswith("OPENBLAS")}
    write_results(args.output, {"commit": commit, "dirty": dirty,
                                "other_commit": other_commit,
                                "machine": machine_meta(openblas_env=env),
                                "results": result})


if __name__ == "__main__":
    sys.exit(main())
