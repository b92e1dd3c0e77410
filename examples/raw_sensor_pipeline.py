"""From raw 500 Hz sensor readings to detected events in one scikit-learn Pipeline.

The simulator's raw episodes are what a wrist F/T sensor reports: the payload's
weight (it changes with the sensor's orientation), a sensor bias, forces in the
sensor frame and 500 Hz. The pipeline does the thesis's preprocessing (§3.3.1):

1. ``GravityCompensator`` removes the payload's weight and the sensor bias
   (Eq. 3.11). The payload (mass, centre of mass, bias) is calibrated once by
   least squares from the contact-free first 0.5 s of recordings that start in
   free space, and the calibrated values go into the pipeline;
2. ``TaskFrameTransformer()`` rotates forces and torques into the task frame, x
   along the wipe, z into the table (Eq. 3.12-3.13);
3. ``Downsampler(25.0)`` low-pass filters and resamples to 25 Hz;
4. ``WeakShapeletEventDetector`` learns from the weak labels.

Run ``python examples/raw_sensor_pipeline.py``; ``SKSHAPELET_EXAMPLES_SMALL=1``
makes it smaller and faster.
"""

import os
from pathlib import Path

import numpy as np
from sklearn.model_selection import train_test_split
from sklearn.pipeline import make_pipeline

from skshapelet import (
    Downsampler,
    GravityCompensator,
    TaskFrameTransformer,
    WeakShapeletEventDetector,
)
from skshapelet.datasets import make_wiping_episodes
from skshapelet.metrics import event_report

SMALL = os.environ.get("SKSHAPELET_EXAMPLES_SMALL") == "1"


#: Where the full-data figure is: 10-fold CV of the default detector on the 520
#: simulated task-frame episodes (``python benchmarks/bench_precision.py --data
#: sim --variants thesis,new``).
SIM_DEFAULT_F1 = ("bench_precision_sim.json", "results", "sim", "variants", "new",
                  "dt_2", "macro", "f1")

def full_data_f1(name, *keys):
    """A figure of a benchmark JSON in benchmarks/results/ (None without it).

    The full-data reference is read where the benchmark wrote it, never copied.
    """
    import json

    path = Path(__file__).resolve().parents[1] / "benchmarks" / "results" / name
    if not path.exists():
        return None
    value = json.loads(path.read_text(encoding="utf-8"))
    for key in keys:
        value = value[key]
    return value

def main():
    X_raw, y = make_wiping_episodes(60 if SMALL else 120, raw=True, random_state=0)
    print(f"{len(X_raw)} raw episodes, columns {list(X_raw[0].columns)}, "
          f"{len(X_raw[0])} samples in the first one "
          f"({X_raw[0].index[-1]:.1f} s)")
    X_train, X_test, y_train, y_test = train_test_split(
        X_raw, y, test_size=0.25, random_state=0)
    print(f"data: {len(X_raw)} of the 520 simulated episodes"
          f"{' (SKSHAPELET_EXAMPLES_SMALL=1)' if SMALL else ''}, trained on "
          f"{len(X_train)}, tested on {len(X_test)}; cheap detector settings "
          "(shapelets of at most 1.2 s, 2 lengths, fixed delta 0.2)")
    y_weak = [{label for label, _ in events} for events in y_train]

    # Calibrate the payload once, as on a robot, from recordings that start in
    # free space: the simulator's cut slide recordings (attrs["cut"] == "second")
    # start in contact. (GravityCompensator() inside the pipeline would also
    # work: it leaves such episodes out of its fit, with a warning.)
    free_start = [x for x in X_train if x.attrs.get("cut") != "second"]
    calibration = GravityCompensator().fit(free_start)  # mass=None: estimate
    truth = X_raw[0].attrs  # the simulator stores the true payload
    print(f"calibrated mass {calibration.mass_:.3f} kg (true {truth['mass']:.3f}"
          " kg), centre of mass "
          f"{np.round(calibration.center_of_mass_ * 100, 2)} cm (true "
          f"{np.round(np.asarray(truth['center_of_mass']) * 100, 2)} cm), rms "
          f"residual {calibration.residual_[0]:.3f} N / "
          f"{calibration.residual_[1]:.4f} N m")

    model = make_pipeline(
        GravityCompensator(calibration.mass_, calibration.center_of_mass_,
                           bias=calibration.bias_),
        TaskFrameTransformer(),         # direction from first/last tool position
        Downsampler(target_rate=25.0),  # 500 Hz -> 25 Hz, zero phase
        WeakShapeletEventDetector(max_length=30, n_lengths=2, threshold=0.2,
                                  random_state=0),
    )
    model.fit(X_train, y_weak)

    detector = model[-1]
    print("learned:", ", ".join(f"{lab} ({'/'.join(s.channels)})"
                                for lab, s in detector.shapelets_.items()))
    y_pred = model.predict(X_test)  # the events, as predict_events
    print(event_report(y_test, y_pred))
    print(f"macro event F1: {model.score(X_test, y_test):.3f}")
    reference = full_data_f1(*SIM_DEFAULT_F1)
    print("(a subset and cheap settings: expect less than on the full data"
          + ("" if reference is None else
             f", where the default detector gives macro F1 {reference:.3f} on the "
             f"task-frame data, benchmarks/results/{SIM_DEFAULT_F1[0]}")
          + "; `skshapelet demo --full` prints this pipeline's F1 beside it)")


if __name__ == "__main__":
    main()
