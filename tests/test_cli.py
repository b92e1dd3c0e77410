"""The ``skshapelet`` command line (issues 10, 19, 20).

- ``CLI_CASES``: ``(argv, exit code, stderr regex)`` of bad input and misuse;
  exit codes 0 success, 1 bad input, 2 usage, one line on stderr naming the
  file, never a traceback;
- fit with the raw chain and the reading options, detect/evaluate/replay on
  CSV, compressed CSV, Parquet and ROS bags, detections as CSV or JSON;
- model files: skops by default, a pickle only with ``--trust-pickle`` (a
  malicious pickle's payload does not run without it).

Every model here is tiny (short toy episodes, ``max_length=10``), so the file
runs in seconds.
"""

import contextlib
import io
import json
import os
import re
import subprocess
import sys
import warnings
from pathlib import Path
from types import SimpleNamespace

import joblib
import numpy as np
import pandas as pd
import pytest

from skshapelet import WeakShapeletEventDetector
from skshapelet import io as skio
from skshapelet.cli._main import EXIT_INPUT, EXIT_OK, EXIT_USAGE, build_parser, main
from skshapelet.core._persistence import file_format, load_model, save_model
from skshapelet.datasets import make_wiping_episodes
from skshapelet.pipeline import EventPipeline

from ._synthetic import make_toy_events
from .test_io import ros_writer

ROOT = Path(__file__).resolve().parents[1]
TINY = dict(max_length=10, n_lengths=1, max_dims=1, threshold=0.2, random_state=0)
FIT_TINY = [arg for k, v in TINY.items() for arg in ("--param", f"{k}={v}")]
DEEP = re.compile(r"could not convert|setting an array element|inhomogeneous|"
                  r"index \d+ is out of bounds|operands could not be broadcast")


def run_cli(argv):
    """Run the command in-process: (exit code, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main([str(a) for a in argv])
    return code, out.getvalue(), err.getvalue()


class Evil:
    """A pickle whose loading creates a marker file (a harmless payload)."""

    def __init__(self, marker):
        self.marker = str(marker)

    def __reduce__(self):
        return (open, (self.marker, "w"))


@pytest.fixture(scope="module")
def ctx(tmp_path_factory):
    X, y = make_toy_events(12, seed=0, length=150)  # DataFrames, timed labels
    tmp = tmp_path_factory.mktemp("cli")
    folder = tmp / "episodes"
    folder.mkdir()
    files = {}

    def write(name, text, suffix=".csv"):
        files[name] = str(tmp / f"{name}{suffix}")
        with open(files[name], "w") as f:
            f.write(text)

    for i, x in enumerate(X):
        files[f"ep{i}"] = str(folder / f"ep{i}.csv")
        x.to_csv(files[f"ep{i}"])
    rows = [(f"ep{i}", lab, t) for i, ev in enumerate(y) for lab, t in ev]
    table = pd.DataFrame(rows, columns=["episode", "label", "time"])
    files["labels"] = str(tmp / "labels.csv")
    table.to_csv(files["labels"], index=False)
    # the labels of more episodes than those given (ep12..ep19 do not exist)
    extra = pd.concat([table, pd.DataFrame({"episode": [f"ep{i}" for i in
                                                        range(12, 20)],
                                            "label": "bump", "time": 1.0})])
    files["labels_more"] = str(tmp / "labels_more.csv")
    extra.to_csv(files["labels_more"], index=False)
    write("labels_nolabel", "episode,time\nep0,1.0\n")
    write("labels_strtime", "episode,label,time\nep0,bump,abc\n")
    write("labels_emptylabel", "episode,label,time\nep0,,1.0\n")
    write("labels_weak", "episode,label\nep0,bump\n")
    write("labels_other", "episode,label,time\nrun0,bump,1.0\n")
    write("labels_outside", "episode,label,time\nep0,bump,1000.0\n"
          + "".join(f"ep{i},bump,1.0\n" for i in range(1, 12)))
    write("nan", X[0].assign(fx=np.nan).to_csv())
    write("reversed", X[0].iloc[::-1].to_csv())
    write("five", X[0].drop(columns="fx").to_csv())
    text = X[0].to_csv().rstrip("\n")
    write("cut", text[:text.rindex(",") + 1] + "-0.")  # cut inside its last number
    write("txt", "time,fx\n0,1\n", suffix=".txt")
    write("not_a_model", "hello", suffix=".joblib")
    files["missing"] = str(tmp / "missing.csv")
    files["nodir"] = str(tmp / "no" / "such" / "dir" / "m.skops")
    det = WeakShapeletEventDetector(**TINY).fit(X, y)
    files["model"] = str(tmp / "model.skops")
    save_model(det, files["model"])
    files["pickle"] = str(tmp / "model.joblib")
    joblib.dump(det, files["pickle"])
    files["list_model"] = str(tmp / "list.joblib")
    joblib.dump([1, 2, 3], files["list_model"])
    from sklearn.linear_model import LogisticRegression
    from sklearn.model_selection import GridSearchCV

    other = LogisticRegression().fit([[0.0], [1.0]], [0, 1])
    files["other"] = str(tmp / "other.joblib")
    joblib.dump(other, files["other"])
    files["search"] = str(tmp / "search.joblib")
    joblib.dump(GridSearchCV(WeakShapeletEventDetector(), {}), files["search"])
    files["out"] = str(tmp / "out.skops")
    return SimpleNamespace(X=X, y=y, det=det, files=files, tmp=tmp, folder=folder)


def episodes(c, n=12):
    return [c.files[f"ep{i}"] for i in range(n)]


def fit_argv(c, *extra, labels="labels"):
    return ["fit", *episodes(c), "--labels", c.files[labels], "-o", c.files["out"],
            *FIT_TINY, *extra]


CLI_CASES = [
    # usage (2): options and parameters
    ("no-command", lambda c: [], EXIT_USAGE, "required"),
    ("fit-invalid-parameter", lambda c: fit_argv(c, "--param", "max_length=-1"),
     EXIT_USAGE, "'max_length' parameter"),
    ("fit-unknown-parameter", lambda c: fit_argv(c, "--param", "window=3"),
     EXIT_USAGE, "unexpected keyword argument 'window'"),
    ("fit-param-without-value", lambda c: fit_argv(c, "--param", "max_length"),
     EXIT_USAGE, "--param expects NAME=VALUE"),
    ("fit-step-param-without-pipeline", lambda c: fit_argv(
        c, "--param", "downsampler__method=poly"), EXIT_USAGE, "need a pipeline"),
    ("fit-unknown-step", lambda c: fit_argv(c, "--downsample", "25", "--param",
                                            "filter__order=3"),
     EXIT_USAGE, r"steps are \['downsampler'"),
    ("fit-unknown-suffix", lambda c: ["fit", *episodes(c), "--labels",
                                      c.files["labels"], "-o", "model.bin"],
     EXIT_USAGE, "cannot tell the model format"),
    ("fit-mass-without-raw", lambda c: fit_argv(c, "--mass", "1.0"), EXIT_USAGE,
     "add --raw"),
    ("fit-mass-without-com", lambda c: fit_argv(c, "--raw", "--mass", "1.0"),
     EXIT_USAGE, "--mass and --center-of-mass together"),
    ("fit-causal-without-downsampler", lambda c: fit_argv(c, "--causal"),
     EXIT_USAGE, "--causal applies to the Downsampler"),
    ("fit-time-column-and-rate", lambda c: fit_argv(
        c, "--time-column", "time", "--sampling-rate", "25"), EXIT_USAGE,
     "either --time-column"),
    ("fit-negative-rate", lambda c: fit_argv(c, "--sampling-rate", "-25"),
     EXIT_USAGE, "must be positive"),
    ("evaluate-negative-dt-max", lambda c: [
        "evaluate", c.files["model"], *episodes(c), "--labels", c.files["labels"],
        "--dt-max", "-1"], EXIT_USAGE, "--dt-max: must be positive"),
    ("detect-bad-format", lambda c: ["detect", c.files["model"], c.files["ep0"],
                                     "--format", "xml"], EXIT_USAGE,
     "invalid choice"),
    ("replay-chunk-size", lambda c: ["replay", c.files["model"], c.files["ep0"],
                                     "--chunk-size", "0"], EXIT_USAGE,
     "--chunk-size: must be positive"),
    ("demo-no-episodes", lambda c: ["demo", "--n-episodes", "0"], EXIT_USAGE,
     "--n-episodes: must be positive"),
    # bad input (1): files, labels, models
    ("fit-labels-without-label-column", lambda c: fit_argv(
        c, labels="labels_nolabel"), EXIT_INPUT,
     r"labels_nolabel\.csv: the labels file needs columns 'episode' and 'label'"),
    ("fit-missing-labels-file", lambda c: fit_argv(c, labels="missing"),
     EXIT_INPUT, r"no such labels file: .*missing\.csv"),
    ("fit-NaN-episode", lambda c: ["fit", c.files["nan"], "--labels",
                                   c.files["labels"], "-o", c.files["out"]],
     EXIT_INPUT, r"nan\.csv has NaN or infinite values"),
    ("fit-reversed-episode", lambda c: ["fit", c.files["reversed"], "--labels",
                                        c.files["labels"], "-o", c.files["out"]],
     EXIT_INPUT, r"reversed\.csv.*strictly increasing"),
    ("fit-truncated-episode", lambda c: ["fit", c.files["cut"], "--labels",
                                         c.files["labels"], "-o", c.files["out"]],
     EXIT_INPUT, r"cut\.csv: the file is truncated"),
    ("fit-unsupported-file", lambda c: ["fit", c.files["txt"], "--labels",
                                        c.files["labels"], "-o", c.files["out"]],
     EXIT_INPUT, r"txt\.txt: unsupported episode file"),
    ("fit-missing-episode", lambda c: ["fit", c.files["missing"], "--labels",
                                       c.files["labels"], "-o", c.files["out"]],
     EXIT_INPUT, r"no such file: .*missing\.csv"),
    ("fit-unwritable-output", lambda c: ["fit", *episodes(c), "--labels",
                                         c.files["labels"], "-o",
                                         c.files["nodir"], *FIT_TINY],
     EXIT_INPUT, r"cannot write .*m\.skops: no such folder"),
    ("fit-non-numeric-label-time", lambda c: fit_argv(c, labels="labels_strtime"),
     EXIT_INPUT, r"labels_strtime\.csv: row 2 has a time that is not a finite "
     "number: 'abc'"),
    ("fit-empty-label", lambda c: fit_argv(c, labels="labels_emptylabel"),
     EXIT_INPUT, r"labels_emptylabel\.csv: row 2 \(episode 'ep0'\) has an empty "
     "label"),
    ("fit-duplicate-names", lambda c: ["fit", c.files["ep0"], c.files["ep0"],
                                       "--labels", c.files["labels"], "-o",
                                       c.files["out"]],
     EXIT_INPUT, "two files give the episode name 'ep0'"),
    ("detect-other-channels", lambda c: ["detect", c.files["model"],
                                         c.files["five"]],
     EXIT_INPUT, r"five\.csv: the model needs channels .*missing \['fx'\]"),
    ("detect-NaN", lambda c: ["detect", c.files["model"], c.files["nan"]],
     EXIT_INPUT, r"nan\.csv has NaN or infinite"),
    ("detect-missing-model", lambda c: ["detect", c.files["missing"],
                                        c.files["ep0"]],
     EXIT_INPUT, "no such model file"),
    ("detect-folder-as-model", lambda c: ["detect", str(c.folder), c.files["ep0"]],
     EXIT_INPUT, "is a directory, not a model file"),
    ("detect-pickle-refused", lambda c: ["detect", c.files["pickle"],
                                         c.files["ep0"]],
     EXIT_INPUT, r"model\.joblib is not a skops file but a pickle.*runs any code"
     r".*--trust-pickle"),
    ("detect-not-a-model", lambda c: ["detect", c.files["list_model"],
                                      c.files["ep0"], "--trust-pickle"],
     EXIT_INPUT, r"list\.joblib holds a list, not a skshapelet model"),
    ("detect-other-estimator", lambda c: ["detect", c.files["other"],
                                          c.files["ep0"], "--trust-pickle"],
     EXIT_INPUT, r"other\.joblib holds a LogisticRegression, not a skshapelet"),
    ("detect-search-object", lambda c: ["detect", c.files["search"],
                                        c.files["ep0"], "--trust-pickle"],
     EXIT_INPUT, "holds a GridSearchCV.*save its best_estimator_ instead"),
    ("detect-not-a-joblib-file", lambda c: ["detect", c.files["not_a_model"],
                                            c.files["ep0"], "--trust-pickle"],
     EXIT_INPUT, r"not_a_model\.joblib is not a model file saved with joblib"),
    ("evaluate-weak-labels", lambda c: ["evaluate", c.files["model"],
                                        *episodes(c), "--labels",
                                        c.files["labels_weak"]],
     EXIT_INPUT, "needs event times"),
    ("evaluate-event-outside-episode", lambda c: [
        "evaluate", c.files["model"], *episodes(c), "--labels",
        c.files["labels_outside"]], EXIT_INPUT,
     r"ep0\.csv: event 'bump' at t=1000 s lies outside"),
    ("replay-other-channels", lambda c: ["replay", c.files["model"],
                                         c.files["five"]],
     EXIT_INPUT, r"model needs channels .*missing \['fx'\]"),
    ("replay-missing-recording", lambda c: ["replay", c.files["model"],
                                            c.files["missing"]],
     EXIT_INPUT, "no such recording"),
    ("replay-pickle-refused", lambda c: ["replay", c.files["pickle"],
                                         c.files["ep0"]],
     EXIT_INPUT, "runs any code"),
]


@pytest.mark.parametrize("build, code, match", [
    pytest.param(*row[1:4], id=row[0]) for row in CLI_CASES])
def test_cli_reports_bad_input(ctx, build, code, match):
    got, out, err = run_cli(build(ctx))
    assert got == code, err
    assert "Traceback" not in err
    assert re.search(match, err), err
    assert not DEEP.search(err), err
    if code == EXIT_INPUT:
        assert out == ""
        assert len(err.strip().splitlines()) == 1, err
        assert not re.search(r"\bepisode \d+\b", err), err


# ---------------------------------------------------------------- fit, detect


def test_fit_detect_round_trip(ctx):
    code, out, err = run_cli(fit_argv(ctx))
    assert code == EXIT_OK and "learned 3 shapelets (bump, step, wave)" in out, err
    assert "label report (estimated from the training episodes alone" in out
    assert "est. precision" in out
    assert file_format(ctx.files["out"]) == "skops"
    model = load_model(ctx.files["out"])
    ref = model.predict_events(ctx.X)
    code, out, err = run_cli(["detect", ctx.files["out"], *episodes(ctx)])
    assert code == EXIT_OK, err
    assert out.splitlines()[0] == "episode,label,time,distance"
    table = pd.read_csv(io.StringIO(out))
    assert list(table.columns) == ["episode", "label", "time", "distance"]
    expected = [(f"ep{i}", e[0], e[1], e[2]) for i, ev in enumerate(ref)
                for e in ev]
    assert list(table.itertuples(index=False, name=None)) == expected
    code, out, err = run_cli(["detect", ctx.files["out"], *episodes(ctx),
                              "--format", "json"])
    assert code == EXIT_OK, err
    assert [tuple(r.values()) for r in json.loads(out)] == expected
    assert all(list(r) == ["episode", "label", "time", "distance"]
               for r in json.loads(out))


def test_fit_on_a_folder_with_its_labels_inside(ctx, tmp_path):
    folder = tmp_path / "run"
    folder.mkdir()
    for i in range(12):
        ctx.X[i].to_csv(folder / f"ep{i}.csv")
    labels = folder / "labels.csv"
    labels.write_text(Path(ctx.files["labels"]).read_text())
    out = tmp_path / "m.joblib"
    code, stdout, err = run_cli(["fit", folder, "--labels", labels, "-o", out,
                                 *FIT_TINY])
    assert code == EXIT_OK and "from 12 episodes" in stdout, err
    assert file_format(out) == "pickle"
    model = load_model(out, trust_pickle=True)
    np.testing.assert_array_equal(model.predict_events(ctx.X[:3]),
                                  ctx.det.predict_events(ctx.X[:3]))


def test_labels_file_may_cover_more_episodes(ctx, tmp_path):
    out = tmp_path / "m.skops"
    subset = episodes(ctx)[:8]
    code, _, err = run_cli(["fit", *subset, "--labels", ctx.files["labels_more"],
                            "-o", out, *FIT_TINY])
    assert code == EXIT_OK, err
    ref = WeakShapeletEventDetector(**TINY).fit(ctx.X[:8], ctx.y[:8])
    got = load_model(out)
    assert [s.values.tolist() for s in got.shapelets_.values()] == \
        [s.values.tolist() for s in ref.shapelets_.values()]
    code, out_text, err = run_cli(["evaluate", out, *subset[:4], "--labels",
                                   ctx.files["labels_more"]])
    assert code == EXIT_OK and "macro avg" in out_text, err


def test_fit_writes_either_format(ctx, tmp_path):
    for name, extra, kind in (("a.skops", [], "skops"), ("b.joblib", [], "pickle"),
                              ("c.model", ["--format", "skops"], "skops"),
                              ("d.model", ["--format", "joblib"], "pickle")):
        out = tmp_path / name
        code, _, err = run_cli(["fit", *episodes(ctx), "--labels",
                                ctx.files["labels"], "-o", out, *FIT_TINY, *extra])
        assert code == EXIT_OK, err
        assert file_format(out) == kind


def test_detect_validates_every_file_before_printing(ctx):
    code, out, err = run_cli(["detect", ctx.files["model"], ctx.files["ep1"],
                              ctx.files["ep2"], ctx.files["nan"]])
    assert code == EXIT_INPUT and out == ""
    assert "nan.csv" in err and "ep1" not in err


def test_detections_csv_is_a_labels_file_for_evaluate(ctx, tmp_path):
    detections = tmp_path / "detections.csv"
    code, _, err = run_cli(["detect", ctx.files["model"], *episodes(ctx), "-o",
                            detections])
    assert code == EXIT_OK, err
    code, out, err = run_cli(["evaluate", ctx.files["model"], *episodes(ctx),
                              "--labels", detections, "--format", "csv"])
    assert code == EXIT_OK, err
    table = pd.read_csv(io.StringIO(out))
    assert set(table["level"]) == {"event", "bag"}
    assert (table["F1"] == 1.0).all()   # the model's own detections


def test_evaluate_prints_event_and_bag_reports(ctx):
    code, out, err = run_cli(["evaluate", ctx.files["model"], *episodes(ctx),
                              "--labels", ctx.files["labels"]])
    assert code == EXIT_OK, err
    assert "event level" in out and "bag level" in out
    code, out, err = run_cli(["evaluate", ctx.files["model"], *episodes(ctx),
                              "--labels", ctx.files["labels"], "--format", "json"])
    report = json.loads(out)
    assert [r["label"] for r in report["bag"]] == ["bump", "step", "wave",
                                                  "macro avg"]
    assert report["event"][-1]["label"] == "macro avg"


def test_text_format_and_replay(ctx):
    code, out, err = run_cli(["detect", ctx.files["model"], ctx.files["ep1"],
                              "--format", "text"])
    assert code == EXIT_OK and "ep1.csv: " in out and "distance=" in out, err
    code, out, err = run_cli(["replay", ctx.files["model"], ctx.files["ep1"],
                              "--chunk-size", "7"])
    assert code == EXIT_OK and "delay=" in out, err
    n_events = len(ctx.det.predict_events([ctx.X[1]])[0])
    assert len(out.splitlines()) == n_events


def test_reading_options(ctx, tmp_path):
    """No time column with --sampling-rate; a time column in ms; Parquet; gzip."""
    ref = ctx.det.predict_events([ctx.X[1]])[0]
    x = ctx.X[1]
    variants = {
        "norate.csv": (x.reset_index(drop=True).to_csv(index=False),
                       ["--sampling-rate", "25"]),
        "ms.csv": (x.set_axis(pd.Index(np.round(x.index * 1000), name="t_ms"))
                   .to_csv(), ["--time-column", "t_ms", "--time-unit", "ms"]),
    }
    for name, (text, options) in variants.items():
        (tmp_path / name).write_text(text)
        code, out, err = run_cli(["detect", ctx.files["model"], tmp_path / name,
                                  *options])
        assert code == EXIT_OK, err
        got = pd.read_csv(io.StringIO(out))
        np.testing.assert_allclose(got["time"], [e[1] for e in ref])
    x.to_parquet(tmp_path / "p.parquet")
    x.to_csv(tmp_path / "g.csv.gz")
    code, out, err = run_cli(["detect", ctx.files["model"], tmp_path / "p.parquet",
                              tmp_path / "g.csv.gz"])
    assert code == EXIT_OK, err
    got = pd.read_csv(io.StringIO(out))
    assert got["episode"].tolist() == ["p"] * len(ref) + ["g"] * len(ref)


@pytest.fixture(scope="module")
def ros():
    pytest.importorskip("rosbags")
    return ros_writer()


def write_ros1_bag(ros, path, frame):
    ns = np.int64(1_700_000_000_123_456_789) + np.round(
        frame.index.to_numpy() * 1e9).astype(np.int64)
    return ros(path, frame.to_numpy(), ns, ros1=True)


def test_rosbag_everywhere(ros, ctx, tmp_path):
    x = ctx.X[1]
    bag = tmp_path / "ep1.bag"
    write_ros1_bag(ros, bag, x)
    code, out, err = run_cli(["detect", ctx.files["model"], bag])
    assert code == EXIT_OK, err
    got = pd.read_csv(io.StringIO(out))
    ref = ctx.det.predict_events([skio.read_rosbag(bag)])[0]
    assert list(got[["label", "time"]].itertuples(index=False, name=None)) == \
        [e[:2] for e in ref]
    code, out, err = run_cli(["replay", ctx.files["model"], bag])
    assert code == EXIT_OK and len(out.splitlines()) == len(ref), err
    folder = tmp_path / "bags"
    folder.mkdir()
    for i in range(12):
        write_ros1_bag(ros, folder / f"ep{i}.bag", ctx.X[i])
    code, out, err = run_cli(["fit", folder, "--labels", ctx.files["labels"],
                              "-o", tmp_path / "bag.skops", *FIT_TINY])
    assert code == EXIT_OK and "from 12 episodes" in out, err
    code, out, err = run_cli(["evaluate", tmp_path / "bag.skops", folder,
                              "--labels", ctx.files["labels"]])
    assert code == EXIT_OK and "macro avg" in out, err


# ------------------------------------------------------------------ raw chain


@pytest.fixture(scope="module")
def raw(tmp_path_factory):
    X, y = make_wiping_episodes(10, raw=True, random_state=0)
    tmp = tmp_path_factory.mktemp("raw")
    rows = []
    for i, (x, ev) in enumerate(zip(X, y)):
        x.to_parquet(tmp / f"r{i}.parquet")
        rows += [(f"r{i}", label, t) for label, t in ev]
    pd.DataFrame(rows, columns=["episode", "label", "time"]).to_csv(
        tmp / "labels.csv", index=False)
    return SimpleNamespace(X=X, y=y, tmp=tmp)


RAW_TINY = ["--param", "max_length=20", "--param", "n_lengths=1", "--param",
            "max_dims=1", "--param", "threshold=0.2", "--param", "random_state=0"]


def test_fit_raw_chain_calibrates_the_payload(raw):
    out = raw.tmp / "raw.skops"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        code, stdout, err = run_cli(["fit", raw.tmp, "--labels",
                                     raw.tmp / "labels.csv", "-o", out, "--raw",
                                     *RAW_TINY, "--param",
                                     "downsampler__method=poly"])
    assert code == EXIT_OK, err
    model = load_model(out)
    assert isinstance(model, EventPipeline)
    assert [type(s).__name__ for _, s in model.steps] == [
        "GravityCompensator", "TaskFrameTransformer", "Downsampler",
        "WeakShapeletEventDetector"]
    gravity, down = model.steps[0][1], model.steps[2][1]
    assert gravity.mass is None          # calibrated from the data
    assert abs(gravity.mass_ - raw.X[0].attrs["mass"]) < 0.05
    assert down.target_rate == 25.0 and down.method == "poly"
    code, stdout, err = run_cli(["detect", out, raw.tmp / "r1.parquet"])
    assert code == EXIT_OK, err
    got = pd.read_csv(io.StringIO(stdout))
    ref = model.predict_events([raw.X[1]])[0]
    assert list(got[["label", "time"]].itertuples(index=False, name=None)) == \
        [e[:2] for e in ref]


def test_fit_raw_chain_with_known_payload_and_causal(raw):
    from skshapelet.cli._main import _causal_supported

    attrs = raw.X[0].attrs
    out = raw.tmp / "known.skops"
    argv = ["fit", raw.tmp, "--labels", raw.tmp / "labels.csv", "-o", out, "--raw",
            "--mass", str(attrs["mass"]), "--center-of-mass",
            *map(str, attrs["center_of_mass"]), "--downsample", "20", "--causal",
            *RAW_TINY]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        code, _, err = run_cli(argv)
    if not _causal_supported():
        assert code == EXIT_USAGE and "no causal option" in err
        return
    assert code == EXIT_OK, err
    model = load_model(out)
    gravity, down = model.steps[0][1], model.steps[2][1]
    assert gravity.mass == attrs["mass"]
    assert down.target_rate == 20.0 and down.causal is True


@pytest.fixture(scope="module")
def raw_causal(raw):
    """Causal raw chains fitted by the CLI: planned ('auto') and running frame."""
    models = {}
    for direction in ("auto", "running"):
        out = raw.tmp / f"causal_{direction}.skops"
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            code, _, err = run_cli(["fit", raw.tmp, "--labels",
                                    raw.tmp / "labels.csv", "-o", out, "--raw",
                                    "--causal", "--direction", direction,
                                    *RAW_TINY])
        assert code == EXIT_OK, err
        models[direction] = out
    return models


_EVENT_LINE = re.compile(r"t=\s*(\S+) s\s+(\S+)\s+delay=\s*(\S+) s\s+"
                         r"distance=(\S+)")


def replayed(stdout):
    """(label, time) of the printed events, sorted as predict_events sorts."""
    found = [(m.group(2), float(m.group(1))) for m in map(_EVENT_LINE.match,
                                                          stdout.splitlines())]
    return sorted(found, key=lambda e: (e[1], e[0]))


def rounded(events):
    return [(label, round(t, 3)) for label, t, *_ in events]


def test_replay_raw_chain_with_a_plan_gives_detect_events(raw, raw_causal):
    """A raw 500 Hz recording with poses through the saved causal raw chain."""
    model = load_model(raw_causal["auto"])
    episode = raw.X[1]
    episode.to_csv(raw.tmp / "rec1.csv")
    reference = model.predict_events([episode])[0]
    assert reference
    pos = episode[["px", "py", "pz"]].to_numpy()
    plan = ["--start", *(repr(float(v)) for v in pos[0]), "--end",
            *(repr(float(v)) for v in pos[-1])]
    for recording, extra in [(raw.tmp / "r1.parquet", plan),
                             (raw.tmp / "rec1.csv", plan),
                             (raw.tmp / "r1.parquet", ["--plan-from-recording",
                                                       "--chunk-size", "97"])]:
        code, out, err = run_cli(["replay", raw_causal["auto"], recording, *extra])
        assert code == EXIT_OK, err
        assert replayed(out) == rounded(reference), (recording, extra)
    # the Python function returns the events themselves: exactly predict_events
    from skshapelet.cli._replay import replay

    got = replay(model, raw.tmp / "r1.parquet", out=None, start=pos[0],
                 end=pos[-1])
    assert sorted((e[:3] for e in got), key=lambda e: (e[1], e[0])) == reference


def test_replay_raw_chain_running_direction_needs_no_plan(raw, raw_causal):
    model = load_model(raw_causal["running"])
    reference = model.predict_events([raw.X[2]])[0]
    code, out, err = run_cli(["replay", raw_causal["running"],
                              raw.tmp / "r2.parquet"])
    assert code == EXIT_OK, err
    assert replayed(out) == rounded(reference)
    code, _, err = run_cli(["replay", raw_causal["running"], raw.tmp / "r2.parquet",
                            "--plan-from-recording"])
    assert code == EXIT_USAGE and "this model has none" in err


def test_replay_raw_chain_without_a_plan_is_a_usage_error(raw, raw_causal):
    code, out, err = run_cli(["replay", raw_causal["auto"], raw.tmp / "r1.parquet"])
    assert code == EXIT_USAGE and not out
    assert "--start X Y Z --end X Y Z" in err and "--plan-from-recording" in err
    code, _, err = run_cli(["replay", raw_causal["auto"], raw.tmp / "r1.parquet",
                            "--start", "0", "0", "0"])
    assert code == EXIT_USAGE and "--start and --end together" in err
    code, _, err = run_cli(["replay", raw_causal["auto"], raw.tmp / "r1.parquet",
                            "--start", "0", "0", "0", "--end", "1", "0", "0",
                            "--plan-from-recording"])
    assert code == EXIT_USAGE and "not both" in err
    code, _, err = run_cli(["fit", raw.tmp, "--labels", raw.tmp / "labels.csv",
                            "-o", raw.tmp / "x.skops", "--direction", "running"])
    assert code == EXIT_USAGE and "--direction belongs to the raw chain" in err


def test_replay_raw_chain_on_a_file_without_poses_names_file_and_columns(
        raw, raw_causal):
    wrench_only = raw.tmp / "wrench_only.csv"
    raw.X[1][["fx", "fy", "fz", "tx", "ty", "tz"]].to_csv(wrench_only)
    code, out, err = run_cli(["replay", raw_causal["auto"], wrench_only,
                              "--plan-from-recording"])
    assert code == EXIT_INPUT and not out
    assert str(wrench_only) in err
    assert "['qx', 'qy', 'qz', 'qw', 'px', 'py', 'pz']" in err
    assert "tool pose" in err


def test_replay_raw_chain_from_a_rosbag_names_the_missing_pose(ros, raw,
                                                               raw_causal):
    """A bag holds the WrenchStamped topic only: the raw chain says what is missing.

    Skipped without rosbags (the ``ros`` fixture).
    """
    bag = raw.tmp / "raw1.bag"
    write_ros1_bag(ros, bag, raw.X[1][["fx", "fy", "fz", "tx", "ty", "tz"]])
    code, out, err = run_cli(["replay", raw_causal["auto"], bag,
                              "--start", "0", "0", "0", "--end", "0.3", "0", "0"])
    assert code == EXIT_INPUT and not out
    assert str(bag) in err and "'qx'" in err and "'px'" in err
    assert "ROS bag gives only its WrenchStamped topic" in err


# ----------------------------------------------------------------- security


def test_malicious_pickle_does_not_run_without_trust(ctx, tmp_path):
    marker = tmp_path / "pwned"
    evil = tmp_path / "evil.joblib"
    joblib.dump(Evil(marker), evil)
    code, out, err = run_cli(["detect", evil, ctx.files["ep0"]])
    assert code == EXIT_INPUT and "runs any code" in err
    assert not marker.exists()
    code, out, err = run_cli(["replay", evil, ctx.files["ep0"]])
    assert code == EXIT_INPUT and not marker.exists()
    # the payload is live: trusting the file runs it, then the CLI refuses it
    code, out, err = run_cli(["detect", evil, ctx.files["ep0"], "--trust-pickle"])
    assert marker.exists()
    assert code == EXIT_INPUT and "not a skshapelet model" in err


def test_malicious_pickle_in_a_fresh_process(ctx, tmp_path):
    marker = tmp_path / "pwned"
    evil = tmp_path / "evil.joblib"
    joblib.dump(Evil(marker), evil)
    proc = subprocess.run([sys.executable, "-m", "skshapelet", "detect", str(evil),
                           ctx.files["ep0"]], cwd=ROOT, capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == EXIT_INPUT
    assert "Traceback" not in proc.stderr and "runs any code" in proc.stderr
    assert not marker.exists()


def test_help_warns_about_pickles_and_documents_exit_codes():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.choices and "fit" in a.choices)
    for name, command in sub.choices.items():
        text = command.format_help()
        assert "exit codes: 0 success, 1 bad input" in text, name
        if name in ("detect", "evaluate", "replay"):
            assert "RUNS ANY CODE" in text, name


def test_every_option_has_help():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.choices and "fit" in a.choices)
    for name, command in sub.choices.items():
        for action in command._actions:
            assert action.help and action.help.strip(), (name, action.dest)


def test_help_and_version_exit_zero():
    assert run_cli(["--help"])[0] == EXIT_OK
    assert run_cli(["detect", "--help"])[0] == EXIT_OK
    code, out, _ = run_cli(["--version"])
    assert code == EXIT_OK and out.startswith("skshapelet ")


# --------------------------------------------------------------- pipes, warnings


def test_closed_pipe_is_quiet(ctx):
    read, write = os.pipe()
    os.close(read)            # nobody reads: the first write fails (EPIPE)
    try:
        proc = subprocess.run([sys.executable, "-m", "skshapelet", "detect",
                               ctx.files["model"], ctx.files["ep1"]], cwd=ROOT,
                              stdout=write, stderr=subprocess.PIPE, text=True,
                              timeout=120)
    finally:
        os.close(write)
    assert proc.returncode == EXIT_OK, proc.stderr
    assert proc.stderr == ""


def test_warnings_are_one_line_and_name_the_file(ctx, tmp_path):
    # ep0's label set plus one label present in every episode: a warning
    table = pd.read_csv(ctx.files["labels"])
    every = pd.DataFrame({"episode": [f"ep{i}" for i in range(12)],
                          "label": "always", "time": 1.0})
    labels = tmp_path / "labels.csv"
    pd.concat([table, every]).to_csv(labels, index=False)
    code, _, err = run_cli(["fit", *episodes(ctx), "--labels", labels, "-o",
                            tmp_path / "m.skops", *FIT_TINY])
    assert code == EXIT_OK, err
    lines = [line for line in err.splitlines() if line]
    assert lines and all(line.startswith("skshapelet fit: warning: ")
                         for line in lines), err
    assert any("always" in line for line in lines)
    code, _, err = run_cli(fit_argv(ctx, labels="labels_other"))
    assert re.search(r"skshapelet fit: warning: .*labels_other\.csv: none of the 12 "
                     r"episodes \(ep0, ep1, ep2, \.\.\.\) is in the labels file, "
                     "which lists run0", err), err
    cut = tmp_path / "nl.csv"
    cut.write_text(ctx.X[1].to_csv().rstrip("\n"))
    code, _, err = run_cli(["detect", ctx.files["model"], cut])
    assert code == EXIT_OK
    assert "skshapelet detect: warning: " in err and "nl.csv" in err
