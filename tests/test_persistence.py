"""Persistence of fitted detectors and pipelines (SPEC §1, §5; issue 6).

- joblib round trip, loaded in a fresh Python process: identical predictions;
- the pickle holds the shapelets, not the training data, and stays small;
- loading a model saved by another skshapelet version warns;
- skops secure persistence (when skops is installed) with the trust list of
  skshapelet's own classes.
"""

import dataclasses
import io
import os
import pickle
import subprocess
import sys
import textwrap
import warnings
from pathlib import Path

import joblib
import numpy as np
import pytest

import skshapelet
from skshapelet import (
    Downsampler,
    GravityCompensator,
    TaskFrameTransformer,
    WeakShapeletEventDetector,
)
from skshapelet.datasets import make_wiping_episodes
from skshapelet.pipeline import EventPipeline, make_event_pipeline

pytestmark = pytest.mark.filterwarnings("ignore:label .* cannot be learned")

CHEAP = dict(max_length=20, n_lengths=1, max_dims=1, threshold=0.2, random_state=0)

#: Upper bound of the pickle of a detector with ten shapelets (bytes).
MAX_PICKLE_BYTES = 20_000


@pytest.fixture(scope="module")
def task_data():
    return make_wiping_episodes(40, raw=False, random_state=0)


@pytest.fixture(scope="module")
def raw_data():
    return make_wiping_episodes(10, raw=True, random_state=1)


@pytest.fixture(scope="module")
def detector(task_data):
    X, y = task_data
    return WeakShapeletEventDetector(**CHEAP).fit(X, y)


@pytest.fixture(scope="module")
def pipeline(raw_data):
    X, y = raw_data
    attrs = X[0].attrs               # the simulator's payload (one per call)
    return make_event_pipeline(
        GravityCompensator(mass=attrs["mass"], center_of_mass=attrs["center_of_mass"],
                           bias=attrs["sensor_bias"]),
        TaskFrameTransformer(),
        Downsampler(25.0),
        WeakShapeletEventDetector(**CHEAP),
    ).fit(X, y)


def dumps(model) -> bytes:
    buffer = io.BytesIO()
    joblib.dump(model, buffer)
    return buffer.getvalue()


def loads(data: bytes):
    return joblib.load(io.BytesIO(data))


def assert_same_events(a, b):
    """Labels, times and distances equal bitwise."""
    assert len(a) == len(b)
    for ea, eb in zip(a, b):
        assert ea == eb


def arrays_in(obj, seen=None):
    """Every ndarray reachable from a fitted model's attributes."""
    seen = set() if seen is None else seen
    if id(obj) in seen:
        return []
    seen.add(id(obj))
    if isinstance(obj, np.ndarray):
        return [obj] if obj.dtype != object else [
            a for item in obj.ravel() for a in arrays_in(item, seen)]
    if isinstance(obj, dict):
        return [a for v in obj.values() for a in arrays_in(v, seen)]
    if isinstance(obj, (list, tuple, set, frozenset)):
        return [a for v in obj for a in arrays_in(v, seen)]
    if dataclasses.is_dataclass(obj):
        return [a for f in dataclasses.fields(obj)
                for a in arrays_in(getattr(obj, f.name), seen)]
    if hasattr(obj, "__dict__"):
        return [a for v in vars(obj).values() for a in arrays_in(v, seen)]
    return []


# ----------------------------------------------------------------- joblib


def test_fresh_process_predicts_identically(tmp_path, detector, pipeline,
                                            task_data, raw_data):
    X, _ = task_data
    X_raw, _ = raw_data
    joblib.dump(detector, tmp_path / "detector.joblib")
    joblib.dump(pipeline, tmp_path / "pipeline.joblib")
    joblib.dump({"task": X, "raw": X_raw}, tmp_path / "X.joblib")
    script = textwrap.dedent("""
        import warnings
        import joblib
        warnings.simplefilter("error", UserWarning)   # no version warning
        det = joblib.load("detector.joblib")
        pipe = joblib.load("pipeline.joblib")
        X = joblib.load("X.joblib")
        joblib.dump({
            "detector_events": list(det.predict_events(X["task"])),
            "detector_transform": det.transform(X["task"]),
            "detector_labels": list(det.predict_labels(X["task"])),
            "pipeline_events": list(pipe.predict_events(X["raw"])),
            "pipeline_predict": list(pipe.predict(X["raw"])),
            "pipeline_type": type(pipe).__name__,
        }, "out.joblib")
    """)
    # a fresh interpreter, started elsewhere: nothing but the files is shared
    # (the checkout under test first on the path, not an installed copy)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(Path(__file__).resolve().parents[1]), os.environ.get("PYTHONPATH", "")]))
    subprocess.run([sys.executable, "-c", script], cwd=tmp_path, check=True,
                   timeout=120, env=env)
    out = joblib.load(tmp_path / "out.joblib")
    assert_same_events(out["detector_events"], detector.predict_events(X))
    np.testing.assert_array_equal(out["detector_transform"], detector.transform(X))
    assert out["detector_labels"] == list(detector.predict_labels(X))
    expected = pipeline.predict_events(X_raw)
    assert sum(map(len, expected)) > 0
    assert_same_events(out["pipeline_events"], expected)
    assert_same_events(out["pipeline_predict"], expected)
    assert out["pipeline_type"] == "EventPipeline"


def test_round_trip_in_process(detector, pipeline, task_data, raw_data):
    X, y = task_data
    loaded = loads(dumps(detector))
    assert_same_events(loaded.predict_events(X), detector.predict_events(X))
    assert loaded.score(X, y) == detector.score(X, y)
    assert list(loaded.classes_) == list(detector.classes_)
    for label, s in detector.shapelets_.items():
        t = loaded.shapelets_[label]
        np.testing.assert_array_equal(t.values, s.values)
        assert (t.delta, t.channels, t.source_episode) == (
            s.delta, s.channels, s.source_episode)
    X_raw, _ = raw_data
    loaded_pipe = loads(dumps(pipeline))
    assert isinstance(loaded_pipe, EventPipeline)
    assert_same_events(loaded_pipe.predict_events(X_raw),
                       pipeline.predict_events(X_raw))
    # a loaded detector still streams
    online = loaded.stream()
    events = online.update(X[1]) + online.flush()
    assert sorted(e[:3] for e in events) == sorted(detector.predict_events(X[1:2])[0])


def test_memory_mapped_load_detector(tmp_path, detector, task_data):
    X, _ = task_data
    path = tmp_path / "detector.joblib"
    joblib.dump(detector, path)
    loaded = joblib.load(path, mmap_mode="r")
    assert_same_events(loaded.predict_events(X), detector.predict_events(X))


def test_memory_mapped_load_pipeline(tmp_path, pipeline, raw_data):
    X_raw, _ = raw_data
    path = tmp_path / "pipeline.joblib"
    joblib.dump(pipeline, path)
    loaded = joblib.load(path, mmap_mode="r")
    assert_same_events(loaded.predict_events(X_raw), pipeline.predict_events(X_raw))


# ------------------------------------------------ the pickle holds the model


def test_pickle_holds_shapelets_not_training_data(detector, pipeline, task_data,
                                                  raw_data):
    X, y = task_data
    data = dumps(detector)
    training_bytes = sum(x.to_numpy().nbytes for x in X)
    print(f"\ndetector pickle: {len(data)} bytes (training data "
          f"{training_bytes} bytes)")
    assert len(data) < MAX_PICKLE_BYTES
    assert len(data) < training_bytes / 50
    # every array inside is a shapelet-sized or per-channel array
    n_channels = detector.n_features_in_
    largest = max(a.size for a in arrays_in(loads(data)))
    assert largest <= detector.max_length * n_channels
    # and its size does not grow with the training set
    half = WeakShapeletEventDetector(**CHEAP).fit(X[:20], y[:20])
    assert len(data) < 2 * len(dumps(half))

    pipe_data = dumps(pipeline)
    X_raw, _ = raw_data
    raw_bytes = sum(x.to_numpy().nbytes for x in X_raw)
    print(f"pipeline pickle: {len(pipe_data)} bytes (raw training data "
          f"{raw_bytes} bytes)")
    assert len(pipe_data) < MAX_PICKLE_BYTES
    largest = max(a.size for a in arrays_in(loads(pipe_data)))
    assert largest <= max(detector.max_length * n_channels, 13)


# ------------------------------------------------------------ versions


def test_same_version_loads_silently(detector, task_data):
    X, _ = task_data
    data = dumps(detector)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        loaded = loads(data)
    # silently, and the same model
    assert loaded.get_params() == detector.get_params()
    assert list(loaded.predict_events(X[:5])) == list(detector.predict_events(X[:5]))


def test_other_skshapelet_version_warns(detector, task_data):
    X, _ = task_data
    # a copy: on Python >= 3.11 __getstate__ returns the instance's __dict__
    state = dict(detector.__getstate__())
    assert state["_skshapelet_version"] == skshapelet.__version__
    state["_skshapelet_version"] = "0.0.1"
    other = WeakShapeletEventDetector.__new__(WeakShapeletEventDetector)
    with pytest.warns(UserWarning, match=r"saved with skshapelet 0\.0\.1 and is "
                      rf"loaded with {skshapelet.__version__}"):
        other.__setstate__(state)
    # the model is still usable after the warning
    assert_same_events(other.predict_events(X[:3]), detector.predict_events(X[:3]))


def test_other_skshapelet_version_warns_through_joblib_and_pipeline(pipeline):
    edited = loads(dumps(pipeline))
    edited[-1]._skshapelet_version = "99.0"
    data = dumps(edited)
    with pytest.warns(UserWarning, match=r"saved with skshapelet 99\.0"):
        loads(data)
    with pytest.warns(UserWarning, match=r"saved with skshapelet 99\.0"):
        pickle.loads(pickle.dumps(edited))


# ---------------------------------------------------------------- skops


def test_skops_secure_persistence(tmp_path, detector, pipeline, task_data,
                                  raw_data):
    sio = pytest.importorskip("skops.io")
    X, _ = task_data
    X_raw, _ = raw_data
    for model, data in ((detector, X), (pipeline, X_raw)):
        path = tmp_path / "model.skops"
        sio.dump(model, path)
        untrusted = sio.get_untrusted_types(file=path)
        # skops trusts numpy, scipy, sklearn and builtins; it asks to trust
        # exactly skshapelet's own classes, nothing else
        assert untrusted and all(t.startswith("skshapelet.") for t in untrusted)
        with pytest.raises(Exception, match="Untrusted types"):
            sio.load(path)
        loaded = sio.load(path, trusted=untrusted)
        assert type(loaded) is type(model)
        assert_same_events(loaded.predict_events(data), model.predict_events(data))
    assert set(untrusted) == {
        "skshapelet.detect._detector.WeakShapeletEventDetector",
        "skshapelet.core._shapelet.Shapelet",
        "skshapelet.preprocessing._np_normalizer.NpNormalizer",
        "skshapelet.preprocessing._transformers.GravityCompensator",
        "skshapelet.preprocessing._transformers.TaskFrameTransformer",
        "skshapelet.preprocessing._transformers.Downsampler",
        "skshapelet.pipeline.EventPipeline",
    }


# ------------------------------------------- safe loading (issue 20, security)


class _Marker:
    """Unpickling it creates a file: a harmless stand-in for os.system."""

    def __init__(self, path):
        self.path = str(path)

    def __reduce__(self):
        return (open, (self.path, "w"))


def test_save_and_load_model_skops(tmp_path, detector, pipeline, task_data,
                                   raw_data):
    pytest.importorskip("skops.io")
    from skshapelet.core._persistence import file_format, load_model, save_model

    for model, (X, _) in ((detector, task_data), (pipeline, raw_data)):
        path = tmp_path / "model.skops"
        assert save_model(model, path) == "skops"
        assert file_format(path) == "skops"
        loaded = load_model(path)
        assert type(loaded) is type(model)
        assert_same_events(loaded.predict_events(X[:5]), model.predict_events(X[:5]))


def test_trusted_types_are_the_packages_own():
    from skshapelet.core._persistence import trusted_types

    names = trusted_types()
    assert all(n.startswith("skshapelet.") for n in names)
    assert "skshapelet.detect._detector.WeakShapeletEventDetector" in names
    assert "skshapelet.pipeline.EventPipeline" in names


def test_pickle_is_refused_without_trust(tmp_path, detector, task_data):
    from skshapelet.core._persistence import load_model, save_model

    path = tmp_path / "model.joblib"
    save_model(detector, path)
    with pytest.raises(ValueError, match="not a skops file but a pickle.*runs any "
                       "code"):
        load_model(path)
    X, _ = task_data
    assert_same_events(load_model(path, trust_pickle=True).predict_events(X[:3]),
                       detector.predict_events(X[:3]))


def test_malicious_pickle_payload_does_not_run(tmp_path):
    from skshapelet.cli._replay import detect, replay
    from skshapelet.core._persistence import load_model

    marker = tmp_path / "marker"
    evil = tmp_path / "evil.joblib"
    joblib.dump(_Marker(marker), evil)
    for attempt in (lambda: load_model(evil), lambda: replay(evil, "x.csv"),
                    lambda: detect(evil, ["x.csv"])):
        with pytest.raises(ValueError, match="runs any code"):
            attempt()
    assert not marker.exists()
    with pytest.raises(TypeError, match="not a skshapelet model"):
        load_model(evil, trust_pickle=True)
    assert marker.exists()     # the payload is live: trusting it runs it


def test_skops_file_with_foreign_types_is_refused(tmp_path):
    sio = pytest.importorskip("skops.io")
    from sklearn.linear_model import LogisticRegression

    from skshapelet.core._persistence import load_model

    path = tmp_path / "foreign.skops"
    sio.dump(_Marker(tmp_path / "never"), path)
    with pytest.raises(ValueError, match=r"does not trust: \['tests\.test_persistence"
                       r"\._Marker'\]"):
        load_model(path)
    assert not (tmp_path / "never").exists()
    sio.dump(LogisticRegression().fit([[0.0], [1.0]], [0, 1]), path)
    with pytest.raises(TypeError, match="holds a LogisticRegression, not a "
                       "skshapelet model"):
        load_model(path)
    data = path.read_bytes()
    path.write_bytes(data[:300])
    with pytest.raises(ValueError, match="is a damaged zip file"):
        load_model(path)
    import zipfile

    with zipfile.ZipFile(tmp_path / "other.zip", "w") as archive:
        archive.writestr("readme.txt", "hello")
    with pytest.raises(ValueError, match="zip file without a skops schema"):
        load_model(tmp_path / "other.zip")
    path.write_bytes(b"\x80\x04not a zip")
    with pytest.raises(ValueError, match="named .skops but is not a skops file"):
        load_model(path)


def test_save_model_checks_model_and_format(tmp_path, detector):
    from skshapelet.core._persistence import model_format, save_model

    with pytest.raises(ValueError, match="unfitted WeakShapeletEventDetector"):
        save_model(WeakShapeletEventDetector(), tmp_path / "m.skops")
    with pytest.raises(TypeError, match="holds a dict"):
        save_model({}, tmp_path / "m.skops")
    with pytest.raises(ValueError, match="cannot tell the model format"):
        save_model(detector, tmp_path / "m.bin")
    assert model_format("m.bin", "joblib") == "joblib"
    assert model_format("M.SKOPS") == "skops"
    with pytest.raises(ValueError, match="format must be one of"):
        model_format("m.skops", "pickle")
