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
- ``cv10``: 10-fold ``cross_validate`` (fit + event-F1 scoring) of the thesis
  best configuration (euclidean, fixed delta 0.2), once with ``n_jobs=1`` and
  once with the folds in parallel (``--cv-jobs``, default 2).

Run ``python benchmarks/bench_fit.py [--repeats N] [--n-jobs J] [--quick]
[--out NAME]``; it prints the table and writes ``benchmarks/results/NAME``
(default ``bench_fit.json``).
"""

import argparse
import time

import numpy as np
from _common import machine_meta, timed, write_results
from sklearn.model_selection import KFold, cross_validate

import skshapelet
from skshapelet import WeakShapeletEventDetector
from skshapelet.datasets import make_wiping_episodes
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
    parser.add_argument("--out", default="bench_fit.json",
                        help="file name under benchmarks/results/")
    args = parser.parse_args()

    X, y = make_wiping_episodes(520, raw=False, random_state=0)
    X_fit, y_fit = X[:468], y[:468]
    configs = ([("euclidean", 0.2), ("euclidean", "kde")] if args.quick
               else [(m, t) for m in METRICS for t in THRESHOLDS])
    results = {"fit": {}, "n_candidates": {}}
    searches = [("fit", {})]
    if args.exhaustive:
        results["fit_exhaustive"] = {}
        searches.append(("fit_exhaustive",
                         {"screen_size": None, "max_source_episodes": None}))
    for metric, threshold in configs:
        for key, search in searches:
            est = WeakShapeletEventDetector(metric, threshold=threshold,
                                            random_state=0, n_jobs=args.n_jobs,
                                            **search)
            med, times, _ = timed(lambda est=est: est.fit(X_fit, y_fit),
                                  args.repeats)
            results[key].setdefault(metric, {})[str(threshold)] = {
                "median_s": round(med, 3), "runs_s": [round(t, 3) for t in times]}
            if key == "fit":
                results["n_candidates"].setdefault(metric, {})[str(threshold)] = {
                    k: int(v) for k, v in est.n_candidates_.items()}
            print(f"{key:14s} {metric:9s} threshold={threshold!s:6s}: {med:7.2f} s"
                  f" (runs {', '.join(f'{t:.2f}' for t in times)}) "
                  f"clusters={est.n_candidates_['clusters']} "
                  f"screened={est.n_candidates_['screened']}", flush=True)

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
        data="make_wiping_episodes(520, raw=False, random_state=0), fit on [:468]")
    write_results(args.out, results)


if __name__ == "__main__":
    main()
