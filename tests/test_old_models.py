"""Models saved by skshapelet 0.1 still load and predict as 0.1 did.

The files in ``tests/data`` were made by ``tests/data/make_v0_1_models.py``
with the code of 0.1 (commit 4e8e210): a detector and a raw-data pipeline
(joblib pickles), the episodes to predict on and 0.1's predictions.
"""

import json
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from skshapelet import WeakShapeletEventDetector
from skshapelet.core._persistence import load_model
from skshapelet.pipeline import EventPipeline

DATA = Path(__file__).parent / "data"


def _inputs(kind):
    with np.load(DATA / "v0_1_inputs.npz") as f:
        columns = list(f[f"{kind}_columns"])
        n = sum(k.startswith(f"{kind}_time_") for k in f.files)
        return [pd.DataFrame(f[f"{kind}_{i}"].astype(np.float64), columns=columns,
                             index=pd.Index(f[f"{kind}_time_{i}"], name="time"))
                for i in range(n)]


def _expected(kind):
    return json.loads((DATA / "v0_1_expected.json").read_text())[kind]


def _load(name):
    """Load a 0.1 file as the command line does.

    Once the version number moves on, loading warns that the model was saved
    with 0.1.0; nothing else may warn.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        warnings.filterwarnings("ignore", "this model was saved with skshapelet 0.1.0")
        return load_model(DATA / name, trust_pickle=True)


def _as_hex(pred):
    return [[[str(e[0])] + [float(v).hex() for v in e[1:]] for e in ep]
            for ep in pred]


def test_v0_1_detector_loads_with_the_thesis_rules_and_predicts_as_0_1():
    det = _load("v0_1_detector.joblib")
    assert isinstance(det, WeakShapeletEventDetector)
    # parameters added after 0.1 take the behaviour the model was made with
    assert det.suppression_window == "half_shapelet"
    assert det.selection == "gain" and det.use_event_times is False
    assert det.alternatives_ == {}
    np.testing.assert_array_equal(det.normalizer_.sigma_min, det.sigma_min_)
    want = _expected("detector")
    assert [str(c) for c in det.classes_] == want["classes"]
    got = _as_hex(det.predict_events(_inputs("task")))
    assert sum(map(len, got)) > 0
    assert got == want["events"]


def test_v0_1_pipeline_loads_and_predicts_as_0_1_on_raw_data():
    pipe = _load("v0_1_pipeline.joblib")
    assert isinstance(pipe, EventPipeline)
    det = pipe[-1]
    assert det.suppression_window == "half_shapelet" and det.selection == "gain"
    want = _expected("pipeline")
    assert [str(c) for c in det.classes_] == want["classes"]
    got = pipe.predict_events(_inputs("raw"))
    assert sum(map(len, got)) > 0
    # the same events at the same times; the preprocessing's arithmetic has
    # changed since 0.1 in the last bits, and so have the distances
    assert [[e[:2] for e in ep] for ep in _as_hex(got)] == [
        [e[:2] for e in ep] for ep in want["events"]]
    np.testing.assert_allclose(
        [e[2] for ep in got for e in ep],
        [float.fromhex(e[2]) for ep in want["events"] for e in ep], rtol=1e-12)


def test_skops_file_of_the_old_module_paths_loads_and_predicts_the_same():
    """A .skops file names classes by module path; files saved before the
    package was laid out by concept name the old private modules."""
    pytest.importorskip("skops")
    import skops.io as sio

    names = sio.get_untrusted_types(file=DATA / "v0_2dev_pipeline.skops")
    assert "skshapelet._detector.WeakShapeletEventDetector" in names  # relayout: keep
    pipe = load_model(DATA / "v0_2dev_pipeline.skops")
    assert isinstance(pipe, EventPipeline)
    X = _inputs("raw")
    got = _as_hex(pipe.predict_events(X))
    assert sum(map(len, got)) > 0
    assert got == _as_hex(_load("v0_1_pipeline.joblib").predict_events(X))


def test_an_old_module_path_is_the_new_module(monkeypatch):
    """What ``_legacy`` makes of an old path: the same module object, with its
    own name, spec and package (relative imports inside it keep working)."""
    import importlib
    import sys

    from skshapelet import _legacy

    old = "skshapelet._a_path_that_moved"
    monkeypatch.setitem(_legacy.OLD_MODULES, old, "skshapelet.pipeline")
    monkeypatch.delitem(sys.modules, old, raising=False)
    monkeypatch.setattr(sys, "meta_path", list(sys.meta_path))
    _legacy.install()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        module = importlib.import_module(old)
        from skshapelet import pipeline
    assert module is pipeline and sys.modules[old] is pipeline
    assert module.__name__ == module.__spec__.name == "skshapelet.pipeline"
    assert module.__package__ == module.__spec__.parent == "skshapelet"
    assert importlib.import_module(old).EventPipeline is EventPipeline
    monkeypatch.delitem(sys.modules, old)
    assert _legacy.legacy_type_names(["skshapelet.pipeline.EventPipeline"]) == [
        f"{old}.EventPipeline"]
