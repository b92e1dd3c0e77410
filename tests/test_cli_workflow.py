"""The robot engineer's workflow on the command line (issue 30).

One test (or more) per command path added or changed there: channel selection
and the warning naming extra columns, ``cut``, models that cannot stream said
at fit time and at replay, the ``.skshapelet`` default format without skops,
progress lines, useless models refused, roll/pitch/yaw poses in the raw
chain, ``replay`` without events and as JSON lines, event times without float
noise, an ASCII evaluate CSV, ``plot``. Tiny data throughout.
"""

import json
import re
import sys
import warnings
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest
from scipy.spatial.transform import Rotation

from skshapelet import EulerToQuaternion, OnlineEventDetector
from skshapelet.cli._main import EXIT_INPUT, EXIT_OK, EXIT_USAGE
from skshapelet.core._persistence import file_format, load_model, save_model
from skshapelet.datasets import make_wiping_episodes

from ._synthetic import make_toy_events
from .test_cli import FIT_TINY, RAW_TINY, run_cli


@pytest.fixture(scope="module")
def toy(tmp_path_factory):
    """12 toy episodes with an extra pose column ``x`` and their timed labels."""
    X, y = make_toy_events(12, seed=0, length=150)
    tmp = tmp_path_factory.mktemp("workflow")
    folder = tmp / "episodes"
    folder.mkdir()
    for i, x in enumerate(X):
        x.assign(x=0.3 + 0.001 * np.arange(len(x))).to_csv(folder / f"ep{i}.csv")
    rows = [(f"ep{i}", lab, t) for i, ev in enumerate(y) for lab, t in ev]
    labels = tmp / "labels.csv"
    pd.DataFrame(rows, columns=["episode", "label", "time"]).to_csv(labels,
                                                                     index=False)
    return SimpleNamespace(X=X, y=y, tmp=tmp, folder=folder, labels=labels)


def fit(toy, out, *extra, labels=None):
    return run_cli(["fit", toy.folder, "--labels", labels or toy.labels, "-o", out,
                    *FIT_TINY, *extra])


# ------------------------------------------------------------------ channels


def test_extra_columns_warn_and_channels_select(toy):
    with warnings.catch_warnings():
        warnings.simplefilter("always")
        code, _, err = fit(toy, toy.tmp / "all.skshapelet")
    assert code == EXIT_OK, err
    assert re.search(r"warning: besides the force/torque channels .* the episodes "
                     r"have the columns \['x'\].*--channels fx,fy,fz,tx,ty,tz", err)
    code, out, err = fit(toy, toy.tmp / "ft.skshapelet", "--channels",
                         "fx,fy,fz,tx,ty,tz")
    assert code == EXIT_OK, err and "besides" not in err
    model = load_model(toy.tmp / "ft.skshapelet")
    assert model.channels == ["fx", "fy", "fz", "tx", "ty", "tz"]
    assert list(model.feature_names_in_) == ["fx", "fy", "fz", "tx", "ty", "tz"]
    # the same model as one fitted on the wrench alone
    code, out, err = run_cli(["detect", toy.tmp / "ft.skshapelet", toy.folder])
    assert code == EXIT_OK, err
    from skshapelet import WeakShapeletEventDetector
    from tests.test_cli import TINY

    ref = WeakShapeletEventDetector(**TINY).fit(toy.X, toy.y).predict(toy.X)
    got = pd.read_csv(__import__("io").StringIO(out))
    assert len(got) == sum(len(e) for e in ref)


def test_channels_errors(toy):
    code, _, err = fit(toy, toy.tmp / "bad.skshapelet", "--channels", "fx,nope")
    assert code == EXIT_INPUT and "--channels names ['fx', 'nope']" in err
    assert "(missing ['nope'])" in err
    assert "ep0.csv" in err  # the file, not the position
    code, _, err = fit(toy, toy.tmp / "bad.skshapelet", "--channels", "fx,,fz")
    assert code == EXIT_USAGE and "comma-separated" in err
    code, _, err = fit(toy, toy.tmp / "bad.skshapelet", "--channels", "fx",
                       "--param", "channels=[\"fz\"]")
    assert code == EXIT_USAGE and "not both" in err


# ----------------------------------------------------------------------- cut


@pytest.fixture(scope="module")
def recordings(tmp_path_factory):
    """Two long recordings, a windows file and an events file on their axes."""
    tmp = tmp_path_factory.mktemp("cut")
    (tmp / "rec").mkdir()
    rng = np.random.RandomState(0)
    t = np.arange(0, 20, 0.04)
    for name in ("runA", "runB"):
        frame = pd.DataFrame(rng.normal(0, 0.1, (len(t), 2)), columns=["fx", "fz"],
                             index=pd.Index(t, name="time"))
        frame.to_csv(tmp / "rec" / f"{name}.csv.gz")
    pd.DataFrame({"trial": ["runA", "runA", "runB"], "crop": ["a0", "a1", "b0"],
                  "start": [1.0, 10.0, 2.52], "end": [6.0, 15.0, 8.52]}).to_csv(
        tmp / "windows.csv", index=False)
    pd.DataFrame({"trial": ["runA", "runA", "runB", "runB"],
                  "label": ["touch", "touch", "slip", "touch"],
                  "time": [3.0, 16.0, 2.52, 8.52]}).to_csv(tmp / "events.csv",
                                                         index=False)
    return tmp


def test_cut_writes_episodes_and_carries_timed_labels(recordings, tmp_path):
    out = tmp_path / "episodes"
    code, stdout, err = run_cli(["cut", recordings / "rec", "--windows",
                                 recordings / "windows.csv", "--events",
                                 recordings / "events.csv", "-o", out])
    assert code == EXIT_OK, err
    assert "cut 3 episodes from 2 recording(s)" in stdout
    assert sorted(p.name for p in out.iterdir()) == ["a0.csv", "a1.csv", "b0.csv",
                                                     "labels.csv"]
    labels = pd.read_csv(out / "labels.csv")
    # 3.0 s in runA is 2.0 s into a0; 2.52 s (the start of b0) is inside b0,
    # 8.52 s (its end) is not; 16 s lies outside every window
    assert labels.values.tolist() == [["a0", "touch", 2.0], ["b0", "slip", 0.0]]
    a0 = pd.read_csv(out / "a0.csv", index_col=0)
    assert a0.index[0] == 0.0 and a0.index[-1] == pytest.approx(4.96)
    assert list(a0.columns) == ["fx", "fz"]


def test_cut_with_label_sets_and_errors(recordings, tmp_path):
    windows = tmp_path / "w.csv"
    windows.write_text("recording,start,end,labels\nrunA.csv.gz,1,6,touch;slip\n"
                       "runB,2,4,\n")
    code, _, err = run_cli(["cut", recordings / "rec", "--windows", windows, "-o",
                            tmp_path / "o"])
    assert code == EXIT_OK, err
    labels = pd.read_csv(tmp_path / "o" / "labels.csv")
    assert labels.values.tolist() == [["runA_0", "slip"], ["runA_0", "touch"]]
    windows.write_text("recording,start,end\nrunC,1,6\n")
    code, _, err = run_cli(["cut", recordings / "rec", "--windows", windows, "-o",
                            tmp_path / "o"])
    assert code == EXIT_INPUT and "['runC']" in err and "w.csv" in err
    windows.write_text("recording,start,end\nrunA,6,1\n")
    code, _, err = run_cli(["cut", recordings / "rec", "--windows", windows, "-o",
                            tmp_path / "o"])
    assert code == EXIT_INPUT and "row 2: end 1 is not after start 6" in err
    windows.write_text("file,begin,end\nrunA,1,6\n")
    code, _, err = run_cli(["cut", recordings / "rec", "--windows", windows, "-o",
                            tmp_path / "o"])
    assert code == EXIT_INPUT and "'start' and 'end'" in err


def test_cut_episodes_reproduce_the_hiro_loader():
    """cut_episodes on the HIRO files gives the loader's crops (if the data is here)."""
    from skshapelet.datasets._hiro import HIRO_DIR_ENV  # noqa: F401
    from skshapelet.io import cut_episodes

    folder = __import__("pathlib").Path(
        __file__).resolve().parents[1].parent.parent / "shared" / "data" / \
        "hiro_snap_assembly"
    if not (folder / "crops.csv").exists():
        pytest.skip("HIRO data not here")
    crops = pd.read_csv(folder / "crops.csv")
    two = crops[crops["trial"] == crops["trial"].iloc[0]]
    data = cut_episodes(folder / "trials", two, events=folder / "events.csv")
    from skshapelet.datasets import load_hiro_snap_assembly

    bunch = load_hiro_snap_assembly(folder)
    for name, x, y in zip(data.names, data.X, data.y):
        k = crops.index[crops["crop"] == name][0]
        ref = bunch.X[k]
        np.testing.assert_array_equal(x.index, ref.index)
        np.testing.assert_allclose(x[ref.columns].to_numpy(), ref.to_numpy())
        assert [(lab, round(t, 6)) for lab, t in y] == bunch.y[k]


# ------------------------------------------------- streamable models, --causal


def test_downsampled_model_says_it_will_not_replay(toy, tmp_path):
    out = tmp_path / "down.skshapelet"
    code, _, err = fit(toy, out, "--channels", "fx,fy,fz,tx,ty,tz",
                       "--downsample", "12.5")
    assert code == EXIT_OK, err
    assert "cannot stream it" in err and "--causal" in err
    code, _, err = run_cli(["replay", out, toy.folder / "ep1.csv"])
    assert code == EXIT_INPUT
    assert "--causal" in err and "Downsampler(causal=True)" not in err
    causal = tmp_path / "causal.skshapelet"
    code, _, err = fit(toy, causal, "--channels", "fx,fy,fz,tx,ty,tz",
                       "--downsample", "12.5", "--causal")
    assert code == EXIT_OK and "cannot stream" not in err, err
    code, _, err = run_cli(["replay", causal, toy.folder / "ep1.csv"])
    assert code == EXIT_OK, err


# --------------------------------------------------- safe format without skops


@pytest.fixture
def no_skops(monkeypatch):
    """Pretend skops is not installed (as after ``pip install .``)."""
    for name in list(sys.modules):
        if name == "skops" or name.startswith("skops."):
            monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "skops", None)
    monkeypatch.setitem(sys.modules, "skops.io", None)


def test_default_format_needs_no_skops(toy, tmp_path, no_skops):
    out = tmp_path / "model.skshapelet"
    code, stdout, err = fit(toy, out, "--channels", "fx,fy,fz,tx,ty,tz")
    assert code == EXIT_OK, err
    assert "(skshapelet)" in stdout and file_format(out) == "skshapelet"
    code, _, err = run_cli(["detect", out, toy.folder / "ep0.csv"])
    assert code == EXIT_OK, err
    code, _, err = fit(toy, tmp_path / "model.skops")
    assert code == EXIT_INPUT and "pip install skops" in err
    assert "*.skshapelet" in err


def test_safe_format_round_trip_and_refusals(tmp_path):
    import zipfile

    from skshapelet import (
        Downsampler,
        GravityCompensator,
        TaskFrameTransformer,
        WeakShapeletEventDetector,
    )
    from skshapelet.pipeline import make_event_pipeline

    X, y = make_wiping_episodes(8, raw=True, random_state=0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        pipe = make_event_pipeline(
            GravityCompensator(), TaskFrameTransformer(), Downsampler(25.0),
            WeakShapeletEventDetector(max_length=10, n_lengths=1, max_dims=1,
                                      threshold=0.2, random_state=0)).fit(X, y)
    path = tmp_path / "m.skshapelet"
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no version or other warning
        assert save_model(pipe, path) == "skshapelet"
        loaded = load_model(path)
    det, det2 = pipe.steps[-1][1], loaded.steps[-1][1]
    assert det2.shapelets_[det2.classes_[0]] is det2.shapelets_per_label_[
        det2.classes_[0]][0]  # shared objects stay shared
    assert [list(e) for e in loaded.predict(X)] == [list(e) for e in pipe.predict(X)]
    assert loaded.get_params().keys() == pipe.get_params().keys()
    assert det2.n_candidates_ == det.n_candidates_
    # a file naming a class outside the trusted ones is refused, nothing built
    with zipfile.ZipFile(path) as archive:
        tree = archive.read("skshapelet-model.json").decode()
        arrays = archive.read("arrays.npz")
    evil = tmp_path / "evil.skshapelet"
    with zipfile.ZipFile(evil, "w") as archive:
        archive.writestr("skshapelet-model.json", tree.replace(
            "skshapelet.pipeline.EventPipeline", "os.system"))
        archive.writestr("arrays.npz", arrays)
    with pytest.raises(ValueError, match="holds a os.system, which skshapelet "
                                         "does not trust"):
        load_model(evil)
    broken = tmp_path / "broken.skshapelet"
    broken.write_bytes(path.read_bytes()[:200])
    with pytest.raises(ValueError, match="damaged zip file|not a readable"):
        load_model(broken)
    # a random_state instance cannot be stored safely: said before writing
    det.random_state = np.random.RandomState(0)
    with pytest.raises(TypeError, match="random_state as an int"):
        save_model(det, tmp_path / "rs.skshapelet")
    assert not (tmp_path / "rs.skshapelet").exists()


# ------------------------------------------------------------ progress, verbose


def test_verbose_prints_progress(toy, tmp_path):
    out = tmp_path / "v.skshapelet"
    code, _, err = fit(toy, out, "--channels", "fx,fy,fz,tx,ty,tz", "-v")
    assert code == EXIT_OK, err
    assert "skshapelet fit: reading: 12/12 files" in err
    assert "[skshapelet] candidates and clustering" in err
    code, _, err = run_cli(["detect", out, toy.folder, "-v"])
    assert code == EXIT_OK and "skshapelet detect: reading: 12/12 files" in err
    code, _, err = run_cli(["evaluate", out, toy.folder, "--labels", toy.labels,
                            "-vv"])
    assert code == EXIT_OK and "skshapelet evaluate: reading" in err


def test_demo_help_states_a_measured_time():
    code, out, _ = run_cli(["demo", "--help"])
    assert code == EXIT_OK
    assert "about a minute" not in out
    assert re.search(r"\d+ s .*measured", " ".join(out.split()))


# -------------------------------------------------------------- useless models


def test_model_without_shapelets_is_refused(toy, tmp_path):
    labels = tmp_path / "suffix.csv"
    table = pd.read_csv(toy.labels)
    table.assign(episode=table["episode"] + ".csv").to_csv(labels, index=False)
    out = tmp_path / "useless.skshapelet"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        code, _, err = fit(toy, out, labels=labels)
    assert code == EXIT_INPUT and not out.exists()
    assert "learned 0 shapelets, nothing saved" in err
    assert "'ep0.csv'" in err and "without suffix (e.g. 'ep0')" in err
    every = tmp_path / "every.csv"
    every.write_text("episode,label\n" + "".join(f"ep{i},always\n"
                                                 for i in range(12)))
    code, _, err = fit(toy, out, labels=every)
    assert code == EXIT_INPUT and not out.exists()
    assert "no label could be learned" in err and "always" in err


# ---------------------------------------------------------- roll/pitch/yaw pose


def _as_rpy(frame):
    rpy = Rotation.from_quat(frame[["qx", "qy", "qz", "qw"]].to_numpy()).as_euler(
        "xyz")
    out = frame.drop(columns=["qx", "qy", "qz", "qw"]).rename(
        columns={"px": "x", "py": "y", "pz": "z"})
    return out.assign(roll=rpy[:, 0], pitch=rpy[:, 1], yaw=rpy[:, 2])


def test_raw_chain_accepts_roll_pitch_yaw(tmp_path):
    X, y = make_wiping_episodes(8, raw=True, random_state=0)
    rows = []
    for i, (x, ev) in enumerate(zip(X, y)):
        _as_rpy(x).to_csv(tmp_path / f"r{i}.csv")
        rows += [(f"r{i}", lab, t) for lab, t in ev]
    pd.DataFrame(rows, columns=["episode", "label", "time"]).to_csv(
        tmp_path / "labels.csv", index=False)
    out = tmp_path / "rpy.skshapelet"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        code, _, err = run_cli(["fit", tmp_path, "--labels", tmp_path / "labels.csv",
                                "-o", out, "--raw", "--causal", "--direction",
                                "running", *RAW_TINY])
    assert code == EXIT_OK, err
    assert "EulerToQuaternion(seq='xyz'" in err
    model = load_model(out)
    assert isinstance(model.steps[0][1], EulerToQuaternion)
    assert list(model.steps[0][1].get_feature_names_out())[-4:] == [
        "qx", "qy", "qz", "qw"]
    code, stdout, err = run_cli(["replay", out, tmp_path / "r1.csv"])
    assert code == EXIT_OK, err
    code, det_out, err = run_cli(["detect", out, tmp_path / "r1.csv"])
    assert code == EXIT_OK, err
    n_detected = len(pd.read_csv(__import__("io").StringIO(det_out)))
    n_replayed = 0 if stdout.startswith("no events") else len(stdout.splitlines())
    assert n_replayed == n_detected


def test_euler_matches_the_quaternion_chain():
    X, _ = make_wiping_episodes(2, raw=True, random_state=1)
    step = EulerToQuaternion(position=("x", "y", "z")).fit([_as_rpy(X[0])])
    out = step.transform([_as_rpy(X[0])])[0]
    q, ref = out[["qx", "qy", "qz", "qw"]].to_numpy(), X[0][
        ["qx", "qy", "qz", "qw"]].to_numpy()
    np.testing.assert_allclose(np.abs(np.sum(q * ref, axis=1)), 1.0, atol=1e-9)
    np.testing.assert_array_equal(out[["px", "py", "pz"]].to_numpy(),
                                  X[0][["px", "py", "pz"]].to_numpy())
    chunk = step.stream_transform(_as_rpy(X[0]).to_numpy()[:5])
    np.testing.assert_allclose(chunk, out.to_numpy()[:5])
    with pytest.raises(ValueError, match="needs the columns"):
        EulerToQuaternion().fit([X[0]])
    both = _as_rpy(X[0]).assign(qx=0.0)
    with pytest.raises(ValueError, match="both roll/pitch/yaw and quaternion"):
        EulerToQuaternion().fit([both])
    one = pd.DataFrame({"fz": [0.0, 0.0], "roll": [90.0, 90.0],
                        "pitch": [0.0, 0.0], "yaw": [0.0, 0.0]},
                       index=pd.Index([0.0, 0.002], name="time"))
    deg = EulerToQuaternion(degrees=True).fit([one])
    assert np.allclose(deg.transform([one])[0][["qx", "qw"]].to_numpy(),
                       np.sqrt(0.5))
    assert OnlineEventDetector  # the online path is tested through replay above


# -------------------------------------------------------------------- output


def test_replay_says_when_no_events_and_prints_json_lines(toy, tmp_path):
    model = toy.tmp / "ft.skshapelet"
    if not model.exists():
        fit(toy, model, "--channels", "fx,fy,fz,tx,ty,tz")
    quiet = tmp_path / "quiet.csv"
    pd.DataFrame({c: 0.0 for c in ["fx", "fy", "fz", "tx", "ty", "tz"]},
                 index=pd.Index(np.arange(100) * 0.04, name="time")).to_csv(quiet)
    code, out, err = run_cli(["replay", model, quiet])
    assert code == EXIT_OK, err
    assert out == f"no events in {quiet}\n"
    code, out, err = run_cli(["replay", model, quiet, "--format", "jsonl"])
    assert code == EXIT_OK and out == "" and "no events in" in err
    code, out, err = run_cli(["replay", model, toy.folder / "ep1.csv", "--format",
                              "jsonl"])
    assert code == EXIT_OK, err
    records = [json.loads(line) for line in out.splitlines()]
    assert records and set(records[0]) == {"label", "time", "distance", "delay"}
    code, out, err = run_cli(["detect", model, quiet])
    assert code == EXIT_OK and "no events detected in the 1 file(s)" in err


def test_event_times_have_no_float_noise(toy, tmp_path):
    out = tmp_path / "down.skshapelet"
    code, _, err = fit(toy, out, "--channels", "fx,fy,fz,tx,ty,tz",
                       "--downsample", "12.5", "--causal")
    assert code == EXIT_OK, err
    code, stdout, err = run_cli(["detect", out, toy.folder])
    assert code == EXIT_OK, err
    times = [line.split(",")[2] for line in stdout.splitlines()[1:]]
    assert times and all(len(t.partition(".")[2]) <= 9 for t in times), times


def test_evaluate_csv_and_json_are_ascii(toy):
    model = toy.tmp / "ft.skshapelet"
    if not model.exists():
        fit(toy, model, "--channels", "fx,fy,fz,tx,ty,tz")
    code, out, err = run_cli(["evaluate", model, toy.folder, "--labels", toy.labels,
                              "--format", "csv"])
    assert code == EXIT_OK, err
    header = out.splitlines()[0]
    assert header.isascii() and "mu_td_s" in header and "sigma_td_s" in header
    code, out, err = run_cli(["evaluate", model, toy.folder, "--labels", toy.labels,
                              "--format", "json"])
    assert code == EXIT_OK and out.isascii()
    assert "mu_td_s" in json.loads(out)["event"][0]


def test_plot_saves_the_first_figures(toy, tmp_path):
    pytest.importorskip("matplotlib")
    model = toy.tmp / "ft.skshapelet"
    if not model.exists():
        fit(toy, model, "--channels", "fx,fy,fz,tx,ty,tz")
    code, out, err = run_cli(["plot", model, toy.folder, "--labels", toy.labels,
                              "--max-files", "2", "-o", tmp_path / "figs"])
    assert code == EXIT_OK, err
    names = sorted(p.name for p in (tmp_path / "figs").iterdir())
    assert names == ["detection_ep0.png", "detection_ep1.png", "report.png",
                     "shapelets.png", "time_offsets.png"]
    assert all((tmp_path / "figs" / n).stat().st_size > 1000 for n in names)
    code, out, err = run_cli(["plot", model, "-o", tmp_path / "only"])
    assert code == EXIT_OK and "saved 1 figure(s)" in out
    code, _, err = run_cli(["plot", model, "--labels", toy.labels, "-o",
                            tmp_path / "x"])
    assert code == EXIT_INPUT and "--labels needs the episode files" in err


# ---------------------------------------------------------------------- demo


def test_demo_warnings_are_given_once_for_all_folds():
    from skshapelet import AmbiguousLabelWarning
    from skshapelet.cli._demo import _warn_once

    fold = ("weak labels do not tell which shape is the event for 'box': 1 "
            "distinct shapelet(s) explain it almost as well (information gain "
            "{:.3f}), ...; 'wipe': 1 distinct shapelet(s) explain it ... Check "
            "detector.alternatives_ (and skshapelet.plotting.plot_alternatives)")
    found = [[(AmbiguousLabelWarning, fold.format(0.1 * k)),
              (UserWarning, f"2 episode(s) shorter than {k} samples")]
             for k in range(1, 4)]
    found[0].append((AmbiguousLabelWarning, "weak labels do not tell which shape "
                     "is the event for 'slide': 2 distinct shapelet(s) ..."))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        _warn_once(found, 3)
    messages = [str(w.message) for w in caught]
    assert len(messages) == 2
    assert "box (3 of 3 folds), slide (1 of 3 folds), wipe (3 of 3 folds)" in \
        messages[0]
    assert "detector.alternatives_" not in messages[0]
    assert "--param use_event_times=true" in messages[0]
    assert messages[1] == "2 episode(s) shorter than 1 samples (in 3 of 3 folds)"


def test_demo_explains_its_terms():
    from skshapelet.cli._demo import CONFIGURATIONS, TERMS, run_demo

    for word in ("precision", "recall", "\u03bctd", "KDE delta", "information "
                 "gain", "half a shapelet"):
        assert word in TERMS
    assert "Alg. 1 by information gain" not in TERMS
    out = __import__("io").StringIO()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        run_demo(n_episodes=30, n_splits=2, configurations=CONFIGURATIONS[:1],
                 comparisons=[], out=out, show_progress=False)
    assert "How to read it:" in out.getvalue()


def test_cli_warnings_give_cli_advice(toy, tmp_path):
    from skshapelet.cli._main import _for_cli

    text = _for_cli("weak labels do not tell ... with the label. Check "
                    "detector.alternatives_ (and skshapelet.plotting."
                    "plot_alternatives), or give the times of a few events and "
                    "fit with use_event_times=True")
    assert "alternatives_" not in text and "--param use_event_times=true" in text
