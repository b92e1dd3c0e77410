"""Fit time at the data's own rate against the Downsampler pipeline (issue 15).

HIRO crops at their native 200 Hz given to the default detector (which decimates
to its 25 Hz working rate itself, with the causal ``Downsampler``) against the
data folder's protocol pipeline (``Downsampler(25)`` then the detector), fitted
on the same training crops (fold 0 of the protocol's 5-fold ``GroupKFold``),
alternating the two ``--repeats`` times so that both see the same machine load.
Prints the medians and their ratio and writes
``benchmarks/results/bench_rates.json``. The F1 of both ways is measured by
``bench_precision.py --data hiro,hiro200``.

    python benchmarks/bench_rates.py [--repeats 3]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
import warnings

from _common import git_state, machine_meta, write_results
from bench_precision import load


def fit_seconds(factory, X, y):
    model = factory()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        start = time.perf_counter()
        model.fit(X, y)
    return time.perf_counter() - start


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--output", default="bench_rates.json")
    args = parser.parse_args(argv)
    runs = {}
    data = {}
    for name in ("hiro", "hiro200"):
        X, y, splits, factory = load(name, None)
        train = splits[0][0]
        data[name] = (factory, [X[i] for i in train],
                      [{lab for lab, *_ in y[i]} for i in train])
        runs[name] = []
    for _ in range(args.repeats):
        for name, (factory, X, y) in data.items():
            runs[name].append(fit_seconds(factory, X, y))
    med = {name: statistics.median(t) for name, t in runs.items()}
    ratio = med["hiro200"] / med["hiro"]
    print(f"pipeline (Downsampler 25 Hz) {med['hiro']:.2f} s, native 200 Hz "
          f"{med['hiro200']:.2f} s: ratio {ratio:.2f} (median of {args.repeats}, "
          f"{len(data['hiro'][1])} training crops)")
    commit, dirty = git_state()
    write_results(args.output, {
        "commit": commit, "dirty": dirty, "machine": machine_meta(),
        "n_train": len(data["hiro"][1]),
        "seconds": {name: {"median": med[name], "runs": runs[name]} for name in runs},
        "ratio_native_to_pipeline": ratio})
    return 0


if __name__ == "__main__":
    sys.exit(main())
