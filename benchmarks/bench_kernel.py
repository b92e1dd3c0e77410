"""Best-match-distance kernel throughput against the machine's own GEMM (issue 8).

Workload: the 468 training episodes of ``make_wiping_episodes(520, raw=False)``,
shapelet length 33, every channel subset of at most 3 of the 6 channels (41
groups) with ``--centres`` normalised shapelets each, cut from random positions
of the episodes (as clustering centres are). One pair is (window, shapelet):
the throughput is ``n_windows * n_shapelets / time`` of
``skshapelet.core._distance.best_match_distances`` (one BLAS thread, the setting
``fit`` uses).

Reference, measured in the same run: the plain matrix product of all
normalised windows ``(n_windows, 33)`` with the stacked shapelet channels
``(33, sum_g n_shapelets_g * n_dims_g)``, in float32 and float64, i.e. the dot
products a per-channel matrix-product kernel needs before any post-processing.
``gemm_fraction`` = kernel pairs/s / GEMM pairs/s.

Peers, when installed (otherwise reported as skipped), on (window, one-channel
query) pairs, i.e. beside skshapelet's ``channel_pairs_per_s`` (pairs times the
shapelets' mean number of channels): ``stumpy.mass`` (z-normalised distance
profile of one query over one episode, FFT based) and aeon's best-match distance
of ``RandomShapeletTransform`` (``_online_shapelet_distance``, numba, z-normalised
euclidean with early abandoning; a private function of aeon 1.x, timed after a
warm-up call so that numba's compilation is excluded), each over the 468 episodes'
first channel for 20 queries. Both need their own environment here: see
``benchmarks/README.md`` (aeon pins pandas < 3.1).

Run ``python benchmarks/bench_kernel.py [--repeats N] [--centres K]``; it prints
the table and writes ``benchmarks/results/bench_kernel.json``.
"""

import argparse
import importlib.util
from itertools import combinations

import _common
import numpy as np
from threadpoolctl import threadpool_limits

import skshapelet
from skshapelet.core._distance import METRIC_P, best_match_distances
from skshapelet.core._normalization import np_normalize
from skshapelet.datasets import make_wiping_episodes

SIGMA = np.array([0.4, 0.4, 0.4, 0.08, 0.08, 0.08])
LENGTH = 33


def timed(func, repeats):
    """Median seconds of ``repeats`` runs of ``func``."""
    return _common.timed(func, repeats)[0]


def make_groups(episodes, p, n_centres, rng):
    groups = []
    for k in (1, 2, 3):
        for chans in combinations(range(6), k):
            centres = []
            while len(centres) < n_centres:
                v = episodes[rng.randint(len(episodes))]
                s = rng.randint(0, len(v) - LENGTH + 1)
                c = np_normalize(v[s:s + LENGTH, list(chans)][None], p,
                                 SIGMA[list(chans)])[0]
                if np.any(c != 0):
                    centres.append(c)
            groups.append((chans, np.array(centres)))
    return groups


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--centres", type=int, default=100)
    args = parser.parse_args()
    X, _ = make_wiping_episodes(520, raw=False, random_state=0)
    episodes = [np.ascontiguousarray(x.to_numpy(dtype=np.float64)) for x in X[:468]]
    n_windows = sum(len(v) - LENGTH + 1 for v in episodes)
    results = {}
    with threadpool_limits(limits=1, user_api="blas"):
        for metric in ("euclidean", "angular", "manhattan"):
            p = METRIC_P[metric]
            groups = make_groups(episodes, p, args.centres, np.random.RandomState(0))
            n_shapelets = sum(len(c) for _, c in groups)
            pairs = n_windows * n_shapelets

            def kernel(groups=groups, p=p, metric=metric):
                best_match_distances(episodes, groups, LENGTH, p, SIGMA, metric)

            t_kernel = timed(kernel, args.repeats)
            windows = np_normalize(np.concatenate([
                np.lib.stride_tricks.sliding_window_view(v[:, 0], LENGTH)
                for v in episodes]), p, SIGMA[0])
            stack = np.concatenate([c[:, :, j] for _, c in groups
                                    for j in range(c.shape[2])]).T
            gemm = {}
            for dtype in (np.float32, np.float64):
                a = np.ascontiguousarray(windows, dtype=dtype)
                b = np.ascontiguousarray(stack, dtype=dtype)
                out = np.empty((a.shape[0], b.shape[1]), dtype=dtype)

                def product(a=a, b=b, out=out):
                    for i in range(0, a.shape[0], 8192):  # bounded memory
                        np.matmul(a[i:i + 8192], b, out=out[i:i + 8192])

                t = timed(product, args.repeats)
                flops = 2.0 * a.shape[0] * a.shape[1] * b.shape[1]
                gemm[np.dtype(dtype).name] = {
                    "seconds": round(t, 3), "gflops": round(flops / t / 1e9, 1),
                    "pairs_per_s": pairs / t}
            rate = pairs / t_kernel
            mean_dims = np.mean([c.shape[2] for _, c in groups for _ in c])
            results[metric] = {
                "n_windows": n_windows, "n_shapelets": n_shapelets,
                "channel_pairs_per_s": rate * mean_dims,
                "kernel_seconds": round(t_kernel, 3), "pairs_per_s": rate,
                "gemm": gemm,
                "gemm_fraction_f32": round(rate / gemm["float32"]["pairs_per_s"], 3),
                "gemm_fraction_f64": round(rate / gemm["float64"]["pairs_per_s"], 3),
            }
            print(f"{metric:9s}: {rate / 1e9:6.2f} G pairs/s ({t_kernel:.2f} s); "
                  f"GEMM f32 {gemm['float32']['gflops']:.0f} GFLOP/s -> fraction "
                  f"{results[metric]['gemm_fraction_f32']:.2f}, f64 "
                  f"{gemm['float64']['gflops']:.0f} GFLOP/s -> fraction "
                  f"{results[metric]['gemm_fraction_f64']:.2f}", flush=True)
    eu = results["euclidean"]["pairs_per_s"]
    results["manhattan_slowdown_vs_euclidean"] = round(
        eu / results["manhattan"]["pairs_per_s"], 2)
    print(f"manhattan is {results['manhattan_slowdown_vs_euclidean']}x slower "
          "than euclidean")
    for peer in ("stumpy", "aeon"):
        if importlib.util.find_spec(peer) is None:
            results[peer] = "skipped: not installed"
            print(f"{peer}: not installed, skipped")
    series = [np.ascontiguousarray(v[:, 0]) for v in episodes]
    rng = np.random.RandomState(1)
    queries = []
    while len(queries) < 20:
        v = series[rng.randint(len(series))]
        s = rng.randint(0, len(v) - LENGTH + 1)
        q = v[s:s + LENGTH]
        if q.std() > SIGMA[0]:
            queries.append(((q - q.mean()) / q.std(), s))
    peer_pairs = len(queries) * n_windows
    if importlib.util.find_spec("stumpy") is not None:
        import stumpy

        stumpy.mass(queries[0][0], series[0])  # warm-up (numba compilation)

        def run_stumpy():
            for q, _ in queries:
                for v in series:
                    stumpy.mass(q, v)

        t = timed(run_stumpy, args.repeats)
        results["stumpy"] = {"seconds": round(t, 3), "pairs_per_s": peer_pairs / t,
                             "version": stumpy.__version__}
        print(f"stumpy.mass: {peer_pairs / t / 1e6:.2f} M pairs/s ({t:.2f} s)")
    if importlib.util.find_spec("aeon") is not None:
        import aeon
        from aeon.transformations.collection.shapelet_based._shapelet_transform import (
            _online_shapelet_distance,
        )

        prepared = [(q, np.argsort(-np.abs(q), kind="mergesort").astype(np.int32), s)
                    for q, s in queries]
        _online_shapelet_distance(series[0], *prepared[0][:2], 0, LENGTH)  # warm-up

        def run_aeon():
            for q, order, s in prepared:
                for v in series:
                    _online_shapelet_distance(v, q, order, min(s, len(v) - LENGTH),
                                              LENGTH)

        t = timed(run_aeon, args.repeats)
        results["aeon"] = {"seconds": round(t, 3), "pairs_per_s": peer_pairs / t,
                           "version": aeon.__version__}
        print(f"aeon _online_shapelet_distance: {peer_pairs / t / 1e6:.2f} M pairs/s "
              f"({t:.2f} s)")
    for peer in ("stumpy", "aeon"):
        if isinstance(results.get(peer), dict):
            for metric in ("euclidean", "angular", "manhattan"):
                results[peer][f"skshapelet_{metric}_speedup"] = round(
                    results[metric]["channel_pairs_per_s"]
                    / results[peer]["pairs_per_s"], 1)
    results["meta"] = _common.machine_meta(
        skshapelet=skshapelet.__version__, numpy=np.__version__,
        repeats=args.repeats)
    _common.write_results("bench_kernel.json", results)


if __name__ == "__main__":
    main()
