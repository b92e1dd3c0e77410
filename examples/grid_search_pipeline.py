"""Tune, evaluate and ship a preprocessing + detector pipeline.

On simulated raw wiping recordings (500 Hz, sensor frame, with the gripper's
weight), this script

1. calibrates the payload once from contact-free samples,
2. builds an :class:`~skshapelet.pipeline.EventPipeline`: gravity compensation,
   task-frame rotation, 500 Hz -> 25 Hz resampling and the shapelet detector,
3. tunes a transformer and a detector parameter with ``GridSearchCV`` and the
   event scorers (precision, recall, F1 matched within 2 s; refit on F1),
   in two worker processes,
4. estimates the tuned pipeline's performance with ``cross_validate`` and on
   held-out episodes (per-label report like thesis Table 4.2),
5. saves it with joblib, loads it back and checks that it predicts the same.

Run ``python examples/grid_search_pipeline.py`` (about 30 s on two cores);
``SKSHAPELET_EXAMPLES_SMALL=1`` makes it smaller (40 episodes, a 2 x 2 grid,
2 folds: the same steps, about a half of the fits on less data); add
``--dask`` to run the grid search on a local dask cluster instead, the same
code as on a real cluster (see ``docs/scaling.md``).
"""

import os
import sys
import tempfile
import time
import warnings
from pathlib import Path

import joblib
import numpy as np
import pandas as pd
from _reference import full_data_f1  # examples/ is on the path
from sklearn.model_selection import GridSearchCV, KFold, cross_validate

from skshapelet import (
    Downsampler,
    GravityCompensator,
    TaskFrameTransformer,
    WeakShapeletEventDetector,
)
from skshapelet.datasets import make_wiping_episodes
from skshapelet.metrics import event_report, event_scorers
from skshapelet.pipeline import make_event_pipeline

SMALL = os.environ.get("SKSHAPELET_EXAMPLES_SMALL") == "1"

#: Where the full-data figure is: 10-fold CV of the default detector on the 520
#: simulated task-frame episodes (``python benchmarks/bench_precision.py --data
#: sim --variants thesis,new``).
SIM_DEFAULT_F1 = ("bench_precision_sim.json", "results", "sim", "variants", "new",
                  "dt_2", "macro", "f1")


def main(use_dask: bool = False) -> None:
    t_start = time.perf_counter()
    # labels missing from a small training fold are skipped with a warning
    warnings.filterwarnings("ignore", message="label .* cannot be learned")

    # -- data: 60 raw episodes (40 small), 3/4 to tune and evaluate, 1/4 held out
    n = 40 if SMALL else 60
    X, y = make_wiping_episodes(n, raw=True, random_state=0)
    n_train = n * 3 // 4
    X_train, y_train = X[:n_train], y[:n_train]
    X_test, y_test = X[n_train:], y[n_train:]
    print(f"{len(X)} of the 520 simulated raw episodes"
          f"{' (SKSHAPELET_EXAMPLES_SMALL=1)' if SMALL else ''}, {X[0].shape[1]} "
          "channels at 500 Hz; cheap detector settings (one length of 0.8 s, one "
          "channel per shapelet)")

    # -- 1. calibrate the payload once, from recordings that start in free
    #    space (cut recordings start in contact and would bias the fit) ---------
    free_start = [x for x in X_train if x.attrs["cut"] is None]
    calibration = GravityCompensator(calibration_duration=0.5).fit(free_start)
    print(f"payload: {calibration.mass_:.3f} kg (simulated "
          f"{X[0].attrs['mass']:.3f} kg), centre of mass "
          f"{np.round(calibration.center_of_mass_ * 100, 1)} cm")

    # -- 2. the pipeline; the calibrated payload is fixed, not refitted per fold
    pipe = make_event_pipeline(
        GravityCompensator(mass=calibration.mass_,
                           center_of_mass=calibration.center_of_mass_,
                           bias=calibration.bias_),
        TaskFrameTransformer(),
        Downsampler(25.0),
        WeakShapeletEventDetector(max_length=20, n_lengths=1, max_dims=1,
                                  threshold=0.2, random_state=0),
    )

    # -- 3. grid search over a transformer and a detector parameter ------------
    grid = {
        "downsampler__method": ["decimate", "poly"],
        "weakshapeleteventdetector__threshold": [0.15, 0.25] if SMALL
        else [0.15, 0.2, 0.25],
    }
    cv = KFold(2 if SMALL else 3, shuffle=True, random_state=0)
    search = GridSearchCV(pipe, grid, scoring=event_scorers(dt_max=2.0),
                          refit="f1", cv=cv, n_jobs=2)
    t = time.perf_counter()
    if use_dask:
        from distributed import Client, LocalCluster

        # scatter: send the episodes to the workers once, not with every task
        with LocalCluster(n_workers=2, threads_per_worker=1) as cluster, \
                Client(cluster), \
                joblib.parallel_backend("dask", scatter=[X_train, y_train]):
            search.fit(X_train, y_train)
    else:
        search.fit(X_train, y_train)
    results = pd.DataFrame(search.cv_results_)
    columns = ["param_downsampler__method",
               "param_weakshapeleteventdetector__threshold",
               "mean_test_precision", "mean_test_recall", "mean_test_f1"]
    print(f"\ngrid search ({time.perf_counter() - t:.1f} s):")
    print(results[columns].round(3).to_string(index=False))
    print(f"best: {search.best_params_}, F1 {search.best_score_:.3f}")
    best = search.best_estimator_

    # -- 4. cross-validated estimate and held-out report ------------------------
    t = time.perf_counter()
    cv_res = cross_validate(best, X_train, y_train, cv=cv,
                            scoring=event_scorers(), return_estimator=True,
                            n_jobs=2)
    print(f"\ncross_validate ({time.perf_counter() - t:.1f} s): F1 "
          f"{cv_res['test_f1'].mean():.3f} ± {cv_res['test_f1'].std():.3f}, "
          f"{len(cv_res['estimator'])} fitted pipelines")
    y_pred = best.predict_events(X_test)
    print(f"\nheld-out episodes ({len(X_test)}):")
    print(event_report(y_test, y_pred))

    # -- 5. ship it: joblib round trip ------------------------------------------
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "wiping_pipeline.joblib"
        joblib.dump(best, path)
        loaded = joblib.load(path)
        same = all(a == b for a, b in zip(loaded.predict_events(X_test), y_pred))
        print(f"\nsaved {path.name}: {path.stat().st_size / 1024:.1f} kB "
              f"({len(best[-1].classes_)} shapelets); the loaded pipeline "
              f"predicts {'the same' if same else 'DIFFERENTLY'}")
        assert same
    reference = full_data_f1(*SIM_DEFAULT_F1)
    print(f"({len(X)} episodes and cheap settings: expect less than on the full data"
          + ("" if reference is None else
             f", where the default detector gives macro F1 {reference:.3f} on the "
             f"task-frame data, benchmarks/results/{SIM_DEFAULT_F1[0]}")
          + "; `skshapelet demo --full` prints the raw pipeline's F1 beside it)")
    print(f"total {time.perf_counter() - t_start:.1f} s")


if __name__ == "__main__":
    main(use_dask="--dask" in sys.argv[1:])
