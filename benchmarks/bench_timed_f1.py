"""Timed F1 of the fit-time choices: the nearest-free rule before and after its move.

``detect._minima.timed_f1`` counts the matches of
``metrics._matching.match_nearest_free`` (every candidate pair at once). Before,
it looped over every given time with numpy calls on small arrays; that loop is
kept here as the reference. Both run on the same random episodes (0-4
detections and 1-2 given times each, 10 s long, ``dt_max = 2``); the script
checks that they give the same F1 and prints the median time per call of each
and their ratio, measured in the same run::

    python benchmarks/bench_timed_f1.py            # writes results/bench_timed_f1.json
"""

import argparse
import statistics
import timeit

import numpy as np
from _common import git_state, machine_meta, write_results

from skshapelet.detect._minima import timed_f1


def loop_timed_f1(at, given, dt_max):
    """The timed F1 as it was written before (a8ec8fd): a loop per given time."""
    hits = false = n_given = 0
    for det, want in zip(at, given):
        det = np.sort(np.asarray(det, dtype=np.float64))
        want = np.asarray(want, dtype=np.float64)
        n_given += want.size
        used = np.zeros(det.size, dtype=bool)
        for t in want:
            free = np.flatnonzero(~used & (np.abs(det - t) < dt_max))
            if free.size:
                used[free[np.argmin(np.abs(det[free] - t))]] = True
        hits += int(used.sum())
        false += int((~used).sum())
    if hits + false + n_given == 0:
        return 1.0
    return 2 * hits / (2 * hits + false + (n_given - hits)) if hits else 0.0


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--number", type=int, default=50, help="calls per repeat")
    args = parser.parse_args(argv)
    rng = np.random.default_rng(0)
    rows = []
    for n_ep in (10, 40, 160):
        at = [np.sort(rng.uniform(0, 10, rng.integers(0, 5))) for _ in range(n_ep)]
        given = [np.sort(rng.uniform(0, 10, rng.integers(1, 3))) for _ in range(n_ep)]
        assert loop_timed_f1(at, given, 2.0) == timed_f1(at, given, 2.0)
        times = {}
        for name, func in (("loop", loop_timed_f1), ("match_nearest_free", timed_f1)):
            runs = timeit.repeat(lambda f=func, a=at, g=given: f(a, g, 2.0),
                                 number=args.number, repeat=args.repeats)
            times[name] = statistics.median(runs) / args.number
        ratio = times["match_nearest_free"] / times["loop"]
        rows.append({"timed_episodes": n_ep, "loop_us": times["loop"] * 1e6,
                     "new_us": times["match_nearest_free"] * 1e6, "ratio": ratio})
        print(f"{n_ep:4d} timed episodes: loop {times['loop'] * 1e6:8.1f} us, "
              f"match_nearest_free {times['match_nearest_free'] * 1e6:8.1f} us, "
              f"ratio {ratio:.2f}")
    commit, dirty = git_state()
    write_results("bench_timed_f1.json", {"rows": rows, "commit": commit,
                                          "dirty": dirty, **machine_meta()})


if __name__ == "__main__":
    main()
