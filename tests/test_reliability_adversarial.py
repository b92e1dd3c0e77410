"""The adversarial pass of issue 26: rates and time units through every entry
point, parameter types, label types, persistence and the command line.

Every row is one case and says what must happen: the right answer
(``"same"``: the events of the 25 Hz recording), a warning or a clear error.
``python -m tests.test_reliability_adversarial`` prints the case counts that
docs/reliability.md states (``test_reliability_page_states_the_adversarial_counts``
keeps them in step).
"""

import enum
import re
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from sklearn.utils._param_validation import InvalidParameterError

from skshapelet import UnreliableLabelWarning, WeakShapeletEventDetector
from skshapelet.core._persistence import load_model, save_model
from skshapelet.core._rate import SamplingRateWarning
from skshapelet.pipeline import make_event_pipeline

from ._synthetic import make_toy_events

ROOT = Path(__file__).resolve().parent.parent
CHEAP = dict(max_length=20, n_lengths=2, max_dims=2, random_state=0)


@pytest.fixture(scope="module")
def model():
    X, y = make_toy_events(30, seed=0)
    return WeakShapeletEventDetector(**CHEAP).fit(X, y)


@pytest.fixture(scope="module")
def pipeline():
    X, y = make_toy_events(30, seed=0)
    return make_event_pipeline(WeakShapeletEventDetector(**CHEAP)).fit(X, y)


@pytest.fixture(scope="module")
def episode():
    X, _ = make_toy_events(3, seed=5)
    return X[2]


# ------------------------------------------------------------ rates and units
def _at(x, k=1, scale=1.0, kind="seconds"):
    """``x`` sampled ``k`` times faster, its index scaled, as ``kind``."""
    t0 = x.index.to_numpy()
    t = np.arange(len(x) * k) / (25.0 * k)
    v = np.column_stack([np.interp(t, t0, x[c].to_numpy()) for c in x.columns])
    t = t * scale
    if kind == "timedelta":
        index = pd.to_timedelta(t, unit="s")
    elif kind == "datetime":
        index = pd.Timestamp("2026-01-01") + pd.to_timedelta(t, unit="s")
    else:
        index = pd.Index(t, name="time")
    return pd.DataFrame(v, index=index, columns=x.columns)


#: (name, k, scale, index kind, expected): "same" events as at 25 Hz, a
#: SamplingRateWarning, or a ValueError matching the text.
RATE_VARIANTS = [
    ("25 Hz", 1, 1.0, "seconds", "same"),
    ("50 Hz", 2, 1.0, "seconds", "same"),
    ("75 Hz", 3, 1.0, "seconds", "same"),
    ("100 Hz", 4, 1.0, "seconds", "same"),
    ("200 Hz", 8, 1.0, "seconds", "same"),
    ("50 Hz timedelta", 2, 1.0, "timedelta", "same"),
    ("100 Hz datetime", 4, 1.0, "datetime", "same"),
    ("37.5 Hz", 3, 2.0, "seconds", "warn"),      # 75 Hz index stretched x2
    ("12.5 Hz", 1, 2.0, "seconds", "warn"),
    ("60 Hz", 12, 5.0, "seconds", "warn"),       # 300 Hz stretched x5
    ("ms read as s", 1, 1e-3, "seconds", "milliseconds"),
    ("us read as s", 1, 1e-6, "seconds", "microseconds"),
    ("s read as ms", 1, 1e3, "seconds", "milliseconds"),
    ("ns index", 1, 1e9, "seconds", "nanoseconds"),
]

ENTRY_POINTS = ["predict_events", "predict", "predict_labels", "transform",
                "pipeline", "stream_frame", "stream_chunks", "stream_rows"]


def _run(entry, model, pipeline, x):
    if entry == "predict_events":
        return [e[:2] for e in model.predict_events([x])[0]]
    if entry == "predict":
        return [e[:2] for e in model.predict([x])[0]]
    if entry == "predict_labels":
        return sorted(model.predict_labels([x])[0])
    if entry == "transform":
        return model.transform([x])[0]
    if entry == "pipeline":
        return [e[:2] for e in pipeline.predict_events([x])[0]]
    online = model.stream()
    if entry == "stream_frame":
        events = online.update(x)
    elif entry == "stream_chunks":
        events = []
        for a in range(0, len(x), 47):
            events += online.update(x.iloc[a:a + 47])
    else:
        events = []
        for a in range(0, len(x)):
            events += online.update(x.iloc[a:a + 1])
    events += online.flush()
    return [e[:2] for e in sorted(events, key=lambda e: (e[1], e[0]))]


def _close(a, b):
    if isinstance(a, np.ndarray):
        return np.allclose(a, b, atol=0.05)
    if a and isinstance(a[0], str):
        return a == b
    return [e[0] for e in a] == [e[0] for e in b] and np.allclose(
        [e[1] for e in a], [e[1] for e in b], atol=0.2)


@pytest.mark.parametrize("entry", ENTRY_POINTS)
@pytest.mark.parametrize("name,k,scale,kind,expected", RATE_VARIANTS,
                         ids=[v[0] for v in RATE_VARIANTS])
def test_rates_and_units_through_every_entry_point(model, pipeline, episode, entry,
                                                   name, k, scale, kind,
                                                   expected):
    if entry == "stream_rows" and k > 2:
        pytest.skip("row by row: two rates suffice (the slowest entry point)")
    x = _at(episode, k, scale, kind)
    if expected == "same":
        ref = _run(entry, model, pipeline, _at(episode))
        with warnings.catch_warnings():
            warnings.simplefilter("error", SamplingRateWarning)
            got = _run(entry, model, pipeline, x)
        assert _close(got, ref)
        if not isinstance(ref, np.ndarray) and entry != "predict_labels":
            assert len(ref) >= 1
    elif expected == "warn":
        with pytest.warns(SamplingRateWarning):
            _run(entry, model, pipeline, x)
    else:
        with pytest.raises(ValueError, match=expected):
            _run(entry, model, pipeline, x)


#: Streams given a sampling_rate (samples without timestamps).
STREAM_RATES = [(25.0, "same"), (50.0, "same"), (100.0, "same"), (75.0, "same"),
                (37.5, "warn"), (30.0, "warn"), (0.025, "milliseconds"),
                (25e3, "milliseconds"), (-1.0, "positive"), (0.0, "positive"),
                ("50", "positive"), (True, "positive"), (np.nan, "positive")]


@pytest.mark.parametrize("rate,expected", STREAM_RATES)
def test_stream_sampling_rate(model, episode, rate, expected):
    if expected == "same":
        x = _at(episode, int(rate // 25))
        ref = [e[:2] for e in model.predict_events([x])[0]]
        online = model.stream(sampling_rate=rate)
        events = []
        for v in x.to_numpy():
            events += online.update(v)
        events += online.flush()
        # implicit times i / rate: the index's times up to rounding
        assert _close([e[:2] for e in events], ref) and len(ref) >= 1
    elif expected == "warn":
        with pytest.warns(SamplingRateWarning):
            model.stream(sampling_rate=rate)
    else:
        with pytest.raises(ValueError, match=expected):
            model.stream(sampling_rate=rate)


#: numpy episodes read at the sampling_rate parameter, after a numpy fit.
NUMPY_RATES = [(25.0, None), (50.0, "sampling_rate=50 Hz"),
               (100.0, "sampling_rate=100 Hz"), (37.5, "learned at 25 Hz"),
               (12.5, "learned at 25 Hz")]


@pytest.mark.parametrize("rate,warning", NUMPY_RATES)
def test_numpy_episodes_at_the_sampling_rate_parameter(rate, warning):
    X, y = make_toy_events(30, seed=0, frames=False)
    det = WeakShapeletEventDetector(**CHEAP).fit(X, y)
    det.set_params(sampling_rate=rate)
    if warning is None:
        with warnings.catch_warnings():
            warnings.simplefilter("error", SamplingRateWarning)
            det.predict_events(X[:2])
    else:
        with pytest.warns(SamplingRateWarning, match=warning):
            det.predict_events(X[:2])


# ---------------------------------------------------------- parameter types
#: (parameter, bad value): every one is an InvalidParameterError naming it.
BAD_PARAMETERS = [
    (name, value)
    for name in ("threshold", "sampling_rate", "working_rate", "cluster_radius",
                 "extrema_window", "max_length", "n_lengths", "max_dims",
                 "screen_size", "screen_top_k", "max_source_episodes",
                 "max_shapelets_per_label")
    for value in (True, "1", np.nan, -1, [1.0])
] + [("metric", "L2"), ("metric", None), ("suppression_window", 3),
     ("selection", True), ("use_event_times", "yes"), ("n_jobs", 0),
     ("n_jobs", 1.5), ("sigma_min", "high"), ("sigma_min", -0.1),
     ("normalizer", "np")]


@pytest.mark.parametrize("name,value", BAD_PARAMETERS)
def test_bad_parameter_types_are_named(name, value):
    X, y = make_toy_events(6, seed=0)
    det = WeakShapeletEventDetector(**CHEAP).set_params(**{name: value})
    with pytest.raises((InvalidParameterError, TypeError, ValueError),
                       match=re.escape(name) if name != "sigma_min" else "sigma_min"):
        det.fit(X, y)


# ---------------------------------------------------------------- label types
class StrKind(str, enum.Enum):
    BUMP = "bump"


class IntKind(enum.IntEnum):
    ONE = 1


class PlainKind(enum.Enum):
    BUMP = "bump"


#: (label given for "bump", expected): "ok" (learned as the string shown),
#: "warn" (converted with a UserWarning) or an error type.
LABEL_TYPES = [
    ("bump", "ok:bump"), (np.str_("bump"), "ok:bump"), (StrKind.BUMP, "ok:bump"),
    (7, "warn:7"), (np.int64(7), "warn:7"), (IntKind.ONE, "warn:1"),
    (PlainKind.BUMP, TypeError), (1.5, TypeError), (True, TypeError),
    (None, TypeError), (b"bump", TypeError), (("bump",), TypeError),
    (frozenset({"bump"}), TypeError), ("", ValueError), ("   ", ValueError),
]


@pytest.mark.parametrize("form", ["weak", "timed"])
@pytest.mark.parametrize("label,expected", LABEL_TYPES,
                         ids=[repr(v[0])[:20] for v in LABEL_TYPES])
def test_label_types(label, expected, form):
    X, y = make_toy_events(16, seed=0)
    if form == "weak":
        y = [{label if lab == "bump" else lab for lab, _ in ev} for ev in y]
    else:
        y = [[(label if lab == "bump" else lab, t) for lab, t in ev] for ev in y]
    det = WeakShapeletEventDetector(max_length=20, n_lengths=1, max_dims=1,
                                    random_state=0)
    if isinstance(expected, type):
        with pytest.raises(expected):
            det.fit(X, y)
        return
    how, name = expected.split(":")
    if how == "warn":
        with pytest.warns(UserWarning, match="converted with str"):
            det.fit(X, y)
    else:
        with warnings.catch_warnings():
            warnings.simplefilter("error", UserWarning)
            # 16 toy episodes: the label report names the few positive
            # episodes, which is the truth, not a label-type conversion
            warnings.simplefilter("ignore", UnreliableLabelWarning)
            det.fit(X, y)
    assert name in det.classes_.tolist()
    assert all(type(c) is str for c in det.classes_)


COLLISIONS = [({1}, {"1"}), ({np.int64(2)}, {"2"}), ({IntKind.ONE}, {"1"}),
              ({"1", 1}, set()), ([("3", 1.0)], [(3, 2.0)])]


@pytest.mark.parametrize("a,b", COLLISIONS)
def test_label_collisions_are_named(a, b):
    X, _ = make_toy_events(6, seed=0)
    y = [a, b] + [set()] * 4
    with pytest.raises(ValueError, match="would merge into one label"):
        WeakShapeletEventDetector(**CHEAP).fit(X, y)


# ----------------------------------------------------------------- persistence
#: (suffix, format, trust, expected): "ok", or the error type on save/load.
PERSISTENCE = [
    (".joblib", None, True, "ok"), (".pkl", None, True, "ok"),
    (".pickle", None, True, "ok"), (".bin", "joblib", True, "ok"),
    (".joblib", None, False, ValueError), (".joblib", None, "no", TypeError),
    (".joblib", None, 1, TypeError), (".skops", "joblib", True, ValueError),
    (".joblib", "skops", True, ValueError), (".bin", None, True, ValueError),
    (".joblib", "pickle", True, ValueError), (".skops", None, False, "ok"),
    (".skops", "skops", False, "ok"),
]


@pytest.mark.parametrize("suffix,fmt,trust,expected", PERSISTENCE)
@pytest.mark.parametrize("which", ["detector", "pipeline"])
def test_persistence_cases(tmp_path, model, pipeline, episode, suffix, fmt, trust,
                           expected, which):
    est = model if which == "detector" else pipeline
    if "skops" in (suffix, fmt) and expected == "ok":
        pytest.importorskip("skops.io")
    path = tmp_path / f"m{suffix}"
    if expected is not ValueError or fmt is None and suffix != ".bin":
        try:
            save_model(est, path, format=fmt)
        except ValueError:
            assert expected is ValueError
            assert not path.exists()
            return
    else:
        with pytest.raises(ValueError):
            save_model(est, path, format=fmt)
        assert not path.exists()
        return
    if expected == "ok":
        loaded = load_model(path, trust_pickle=trust)
        assert [list(e) for e in loaded.predict_events([episode])] == [
            list(e) for e in est.predict_events([episode])]
    else:
        with pytest.raises(expected):
            load_model(path, trust_pickle=trust)


# ------------------------------------------------------------- command line
class _Result:
    def __init__(self, code, out, err):
        self.returncode, self.stdout, self.stderr = code, out, err


def _cli(*args):
    """The command in-process (as tests/test_cli.py runs it)."""
    from .test_cli import run_cli

    return _Result(*run_cli(list(args)))


@pytest.fixture(scope="module")
def cli_files(tmp_path_factory, model, episode):
    d = tmp_path_factory.mktemp("cli")
    save_model(model, d / "m.joblib")
    episode.to_csv(d / "s.csv")
    episode.set_axis(pd.Index(episode.index * 1e3, name="time")).to_csv(d / "ms.csv")
    _at(episode, 2).to_csv(d / "fast.csv")
    return d


#: (file, extra arguments, exit code, stderr/stdout pattern)
CLI_RATE_CASES = [
    ("s.csv", [], 0, r"\d"),
    ("ms.csv", ["--time-unit", "ms"], 0, r"\d"),
    ("fast.csv", [], 0, r"\d"),
    ("s.csv", ["--time-unit", "ms"], 1, "milliseconds"),
    ("ms.csv", [], 1, "milliseconds"),
    ("s.csv", ["--time-unit", "us"], 1, "microseconds|time index"),
    ("s.csv", ["--time-unit", "ns"], 1, "nanoseconds|time index"),
]


@pytest.mark.parametrize("name,extra,code,pattern", CLI_RATE_CASES)
def test_cli_time_units(cli_files, name, extra, code, pattern):
    out = _cli("detect", cli_files / "m.joblib", cli_files / name, "--trust-pickle",
               *extra)
    assert out.returncode == code, out.stderr
    assert "Traceback" not in out.stderr
    assert re.search(pattern, out.stdout if code == 0 else out.stderr)


def test_cli_detect_events_equal_at_twice_the_rate(cli_files):
    slow = _cli("detect", cli_files / "m.joblib", cli_files / "s.csv",
                "--trust-pickle", "--format", "json")
    fast = _cli("detect", cli_files / "m.joblib", cli_files / "fast.csv",
                "--trust-pickle", "--format", "json")
    assert slow.returncode == fast.returncode == 0
    import json

    a, b = json.loads(slow.stdout), json.loads(fast.stdout)
    assert len(a) == len(b) >= 1


@pytest.mark.parametrize("command", ["detect", "evaluate"])
def test_cli_with_stdout_closed_is_a_clear_error(cli_files, command):
    args = [command, cli_files / "m.joblib", cli_files / "s.csv", "--trust-pickle"]
    if command == "evaluate":
        labels = cli_files / "labels.csv"
        pd.DataFrame({"episode": ["s"], "label": ["bump"], "time": [1.0]}).to_csv(
            labels, index=False)
        args += ["--labels", labels]
    # what Python gives a process started with its stdout closed (``>&-``)
    import contextlib
    import io

    from skshapelet.cli._main import main

    err = io.StringIO()
    with contextlib.redirect_stdout(None), contextlib.redirect_stderr(err):
        code = main([str(a) for a in args])
    out = _Result(code, "", err.getvalue())
    assert out.returncode == 1, out.stderr
    assert "stdout is closed" in out.stderr and "Traceback" not in out.stderr


@pytest.mark.parametrize("n", [2.5, "3", True, -1, None])
def test_data_generators_refuse_a_bad_episode_count(n):
    from skshapelet.datasets import make_contact_episodes, make_gripper_episodes

    for make in (make_contact_episodes, make_gripper_episodes):
        with pytest.raises((TypeError, ValueError), match="n_episodes"):
            make(n)


# ---------------------------------------------------------------- the counts
def case_counts():
    """Cases per area, as the table of docs/reliability.md states them."""
    n_rows = sum(1 for v in RATE_VARIANTS for e in ENTRY_POINTS
                 if not (e == "stream_rows" and v[1] > 2))
    return {
        "rates and time units (entry points x rates)": n_rows,
        "stream sampling_rate": len(STREAM_RATES),
        "numpy episodes at sampling_rate": len(NUMPY_RATES),
        "parameter types": len(BAD_PARAMETERS),
        "label types (weak and timed)": 2 * len(LABEL_TYPES) + len(COLLISIONS),
        "persistence (detector and pipeline)": 2 * len(PERSISTENCE),
        "command line": len(CLI_RATE_CASES) + 1 + 2 + 5,
    }


def test_reliability_page_states_the_adversarial_counts():
    text = (ROOT / "docs" / "reliability.md").read_text(encoding="utf-8")
    counts = case_counts()
    for area, n in counts.items():
        assert f"| {area} | {n} |" in text, area
    assert f"**{sum(counts.values())}**" in text


if __name__ == "__main__":  # pragma: no cover
    counts = case_counts()
    for area, n in counts.items():
        print(f"| {area} | {n} |")
    print(f"| **total** | **{sum(counts.values())}** |")
