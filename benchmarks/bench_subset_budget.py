"""Fit time against the channel-subset search work of ``skshapelet.learn._budget``.

The fit refuses a search above ``MAX_WORK`` and warns above ``WARN_WORK``
(issue 20: ``max_dims`` equal to 16 channels means 65,535 subsets). This script
checks the premise of that rule: for one data set, the fit time grows about in
proportion to the work ``n_lengths * sum(len(subset))``.

Data: ``make_wiping_episodes(n, raw=False)`` (25 Hz task frame, 6 F/T channels),
widened to more channels with extra noisy copies of the F/T channels (the
detector searches every channel alike). Configurations span the work from the
thesis set-up (6 channels, ``max_dims=3``) upwards. Each figure is the median of
``--repeats`` fits (process CPU time and wall clock).

Run: ``python benchmarks/bench_subset_budget.py [--episodes 40] [--repeats 3]``;
prints a table and writes ``benchmarks/results/bench_subset_budget.json``.
"""

from __future__ import annotations

import argparse
import statistics
import time
import warnings

import numpy as np
import pandas as pd
from _common import git_state, machine_meta, write_results

from skshapelet import WeakShapeletEventDetector
from skshapelet.datasets import make_wiping_episodes
from skshapelet.learn._budget import DEFAULT_WORK, MAX_WORK, WARN_WORK, search_work

CONFIGS = [(6, 1), (6, 3), (6, 6), (8, 4), (8, 8), (10, 3), (12, 3), (10, 5)]


def widen(X, n_channels, seed=0):
    """Add noisy copies of the F/T channels until there are ``n_channels``."""
    rng = np.random.default_rng(seed)
    out = []
    for x in X:
        extra = {}
        for j in range(n_channels - x.shape[1]):
            source = x.columns[j % x.shape[1]]
            extra[f"{source}_copy{j}"] = x[source].to_numpy() + rng.normal(
                0.0, 0.5 if source.startswith("f") else 0.1, len(x))
        out.append(pd.concat([x, pd.DataFrame(extra, index=x.index)], axis=1))
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=40)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)
    X, y = make_wiping_episodes(args.episodes, raw=False, random_state=0)
    y = [{label for label, _ in ev} for ev in y]
    rows = []
    print(f"{'channels':>8} {'max_dims':>8} {'subsets':>8} {'work':>7} "
          f"{'x default':>9} {'cpu s':>7} {'wall s':>7} {'ms/work':>8}")
    for n_channels, max_dims in CONFIGS:
        Xw = widen(X, n_channels)
        n_subsets, work = search_work(n_channels, max_dims, 3)
        n_groups = 3 * n_subsets
        cpu, wall = [], []
        for _ in range(args.repeats):
            det = WeakShapeletEventDetector(threshold=0.2, max_dims=max_dims,
                                            channel_search="exhaustive",
                                            random_state=0)
            c0, w0 = time.process_time(), time.perf_counter()
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)
                det.fit(Xw, y)
            cpu.append(time.process_time() - c0)
            wall.append(time.perf_counter() - w0)
        row = dict(n_channels=n_channels, max_dims=max_dims, n_subsets=n_subsets,
                   n_groups=n_groups, work=work, ratio=work / DEFAULT_WORK,
                   cpu_s=statistics.median(cpu), wall_s=statistics.median(wall),
                   cpu_runs=cpu, wall_runs=wall)
        row["cpu_ms_per_work"] = 1e3 * row["cpu_s"] / work
        rows.append(row)
        print(f"{n_channels:>8} {max_dims:>8} {n_subsets:>8} {work:>7} "
              f"{row['ratio']:>9.1f} {row['cpu_s']:>7.2f} {row['wall_s']:>7.2f} "
              f"{row['cpu_ms_per_work']:>8.3f}")
    commit, dirty = git_state()
    write_results("bench_subset_budget.json", dict(
        machine=machine_meta(episodes=args.episodes, repeats=args.repeats),
        commit=commit, dirty=dirty, warn_work=WARN_WORK, max_work=MAX_WORK,
        default_work=DEFAULT_WORK, rows=rows))


if __name__ == "__main__":
    main()
