"""Make the 0.1 model files of ``tests/test_old_models.py`` (run with 0.1's code).

Run from a checkout of skshapelet 0.1 (commit 4e8e210), which this script puts
first on ``sys.path``::

    cd /path/to/skshapelet-0.1 && python /path/to/tests/data/make_v0_1_models.py \
        /path/to/tests/data

Writes, into the folder given:

- ``v0_1_detector.joblib``: a ``WeakShapeletEventDetector`` fitted on 30
  task-frame episodes of the simulator;
- ``v0_1_pipeline.joblib``: an ``EventPipeline`` (gravity compensation with the
  simulator's payload, task frame, downsampling to 25 Hz, detector) fitted on 20
  raw episodes;
- ``v0_1_inputs.npz``: the episodes to predict on (3 task-frame episodes and 2
  raw ones at 50 Hz, stored as float32, time axes included);
- ``v0_1_expected.json``: the events 0.1 predicts on them, times and
  distances as ``float.hex``.
"""

import json
import os
import sys
from pathlib import Path

import numpy as np
import pandas as pd

sys.path.insert(0, os.getcwd())

import joblib  # noqa: E402

import skshapelet  # noqa: E402
from skshapelet import (  # noqa: E402
    Downsampler,
    GravityCompensator,
    TaskFrameTransformer,
    WeakShapeletEventDetector,
)
from skshapelet.datasets import make_wiping_episodes  # noqa: E402
from skshapelet.pipeline import make_event_pipeline  # noqa: E402


def _frames(arrays, times, columns):
    return [pd.DataFrame(a.astype(np.float64), columns=columns,
                         index=pd.Index(t, name="time"))
            for a, t in zip(arrays, times)]


def _events(pred):
    return [[[str(e[0])] + [float(v).hex() for v in e[1:]] for e in ep]
            for ep in pred]


def main(out: Path) -> None:
    assert skshapelet.__version__ == "0.1.0", skshapelet.__version__
    out.mkdir(parents=True, exist_ok=True)
    # the detector, on task-frame data
    X, y = make_wiping_episodes(33, raw=False, random_state=0)
    det = WeakShapeletEventDetector(max_length=24, n_lengths=2, max_dims=2,
                                    random_state=0).fit(X[:30], y[:30])
    task = [x.to_numpy(np.float32) for x in X[30:]]
    task_times = [x.index.to_numpy() for x in X[30:]]
    task_in = _frames(task, task_times, list(X[0].columns))
    # the pipeline, on raw data; inputs at 50 Hz to keep the file small
    R, yr = make_wiping_episodes(22, raw=True, random_state=1)
    a = R[0].attrs
    pipe = make_event_pipeline(
        GravityCompensator(mass=a["mass"], center_of_mass=a["center_of_mass"],
                           bias=a["sensor_bias"]),
        TaskFrameTransformer(),
        Downsampler(25.0),
        WeakShapeletEventDetector(max_length=24, n_lengths=2, max_dims=2,
                                  threshold=0.2, random_state=0),
    ).fit(R[:20], yr[:20])
    raw = [r.to_numpy(np.float32)[::10] for r in R[20:]]
    raw_times = [r.index.to_numpy()[::10] for r in R[20:]]
    raw_in = _frames(raw, raw_times, list(R[0].columns))
    joblib.dump(det, out / "v0_1_detector.joblib", compress=3)
    joblib.dump(pipe, out / "v0_1_pipeline.joblib", compress=3)
    np.savez_compressed(
        out / "v0_1_inputs.npz",
        task_columns=np.array(X[0].columns, dtype=str),
        raw_columns=np.array(R[0].columns, dtype=str),
        **{f"task_{i}": v for i, v in enumerate(task)},
        **{f"task_time_{i}": t for i, t in enumerate(task_times)},
        **{f"raw_{i}": v for i, v in enumerate(raw)},
        **{f"raw_time_{i}": t for i, t in enumerate(raw_times)})
    expected = {
        "skshapelet": skshapelet.__version__,
        "detector": {"classes": [str(c) for c in det.classes_],
                     "events": _events(det.predict_events(task_in))},
        "pipeline": {"classes": [str(c) for c in pipe[-1].classes_],
                     "events": _events(pipe.predict_events(raw_in))},
    }
    (out / "v0_1_expected.json").write_text(json.dumps(expected, indent=1) + "\n")
    print({k: len(v["events"]) for k, v in expected.items() if k != "skshapelet"},
          [sum(map(len, v["events"])) for k, v in expected.items()
           if k != "skshapelet"])


if __name__ == "__main__":
    main(Path(sys.argv[1]))
