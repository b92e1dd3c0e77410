"""Tests of skshapelet.io and the replay functions (issue 7).

ROS bags are written here with rosbags' own writers (ROS1 and ROS2, sqlite3 and
mcap storage) and read back; the ROS tests are skipped when rosbags is absent.
"""

import io as _io
import json
import sys
import warnings

import joblib
import numpy as np
import pandas as pd
import pytest

from skshapelet import WeakShapeletEventDetector
from skshapelet import io as skio
from skshapelet.cli._replay import detect, format_event, load_recording, replay
from skshapelet.core._persistence import save_model

FT = ["fx", "fy", "fz", "tx", "ty", "tz"]
T0 = 1_700_000_000.123456789  # a realistic epoch stamp, seconds


# --------------------------------------------------------------------- helpers


def episodes(n_episodes, seed, n_samples=160):
    rng = np.random.RandomState(seed)
    bump = np.sin(np.linspace(0, np.pi, 12)) * 4.0
    X, y = [], []
    for i in range(n_episodes):
        x = rng.normal(0.0, 0.1, (n_samples, 6))
        if i % 2:
            at = rng.randint(10, n_samples - 30)
            x[at:at + 12, 2] += bump
        X.append(x)
        y.append({"press"} if i % 2 else set())
    return X, y


@pytest.fixture(scope="module")
def detector():
    X, y = episodes(24, 0)
    return WeakShapeletEventDetector(max_length=12, n_lengths=1, max_dims=1,
                                     random_state=0).fit(X, y)


@pytest.fixture(scope="module")
def recording():
    X, _ = episodes(4, 1)
    values = np.concatenate([X[1], X[3]])
    return values, np.arange(len(values)) / 25.0


def frame_of(values, times):
    return pd.DataFrame(values, columns=FT, index=pd.Index(times, name="time"))


# ------------------------------------------------------------------ CSV, Parquet


#: ``skshapelet.io.__all__`` of 0.3, when io was one module (io.py): the package
#: skshapelet/io/ keeps this namespace.
IO_NAMES = ["read_csv", "read_parquet", "read_rosbag", "iter_rosbag",
            "rosbag_topics", "read_episode", "read_episodes", "find_episodes",
            "episode_name", "read_labels", "read_event_times", "with_event_times",
            "write_detections", "from_aeon", "to_aeon", "from_sktime", "to_sktime",
            "save_model", "load_model", "event_timestamps", "clean_time",
            "cut_episodes", "write_episodes", "WRENCH_TYPES", "TIME_DECIMALS",
            "EPISODE_SUFFIXES", "DETECTION_COLUMNS", "TIME_UNITS"]


def test_the_io_namespace_is_that_of_the_single_module():
    import importlib

    assert skio.__all__ == IO_NAMES
    module = importlib.import_module("skshapelet.io")
    for name in IO_NAMES:
        exec(f"from skshapelet.io import {name}", {})
        assert getattr(module, name) is getattr(skio, name)
    # the functions keep their documented behaviour, whatever file holds them
    assert skio.episode_name("runs/ep_07.csv.gz") == "ep_07"
    assert skio.TIME_UNITS["ms"] == 1e-3


def test_csv_round_trip(tmp_path, recording):
    values, times = recording
    path = tmp_path / "ep.csv"
    frame_of(values, times).to_csv(path)
    got = skio.read_csv(path)
    assert list(got.columns) == FT
    assert got.index.name == "time"
    np.testing.assert_allclose(got.to_numpy(), values, rtol=1e-15)
    np.testing.assert_allclose(got.index.to_numpy(), times, rtol=1e-15)
    assert list(skio.read_csv(path, channels=["fz", "fx"]).columns) == ["fz", "fx"]


def test_csv_without_time_column(tmp_path, recording):
    values, _ = recording
    path = tmp_path / "ep.csv"
    pd.DataFrame(values, columns=FT).to_csv(path, index=False)
    got = skio.read_csv(path, time_column=None, sampling_rate=50.0)
    assert got.index[1] == pytest.approx(0.02)
    with pytest.raises(ValueError, match="ep.csv.*sampling_rate"):
        skio.read_csv(path, time_column=None)
    with pytest.raises(ValueError, match=r"ep.csv: no time column 'time'"):
        skio.read_csv(path)


def test_csv_datetime_time_column(tmp_path):
    path = tmp_path / "dt.csv"
    path.write_text("time,fz\n2024-01-01 00:00:00.00,1\n2024-01-01 00:00:00.04,2\n")
    got = skio.read_csv(path)
    assert got.index.tolist() == pytest.approx([0.0, 0.04])


def test_csv_errors_name_the_file(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("time,fz\n0.0,1\n0.1,2\n0.05,3\n")
    with pytest.raises(ValueError, match=r"bad.csv: the time index must be strictly"):
        skio.read_csv(path)
    path.write_text("time,fz\n0.0,1\n0.1,\n")
    with pytest.raises(ValueError, match=r"bad.csv has NaN"):
        skio.read_csv(path)
    path.write_text("time,fz\n0.0,a\n0.1,b\n")
    with pytest.raises(TypeError, match=r"bad.csv: channel 'fz' is not numeric"):
        skio.read_csv(path)
    with pytest.raises(ValueError, match=r"bad.csv: no column\(s\) \['fx'\]"):
        path.write_text("time,fz\n0.0,1\n")
        skio.read_csv(path, channels=["fx"])
    with pytest.raises(FileNotFoundError, match="missing.csv"):
        skio.read_csv(tmp_path / "missing.csv")


def test_parquet_round_trip(tmp_path, recording):
    pytest.importorskip("pyarrow")
    values, times = recording
    path = tmp_path / "ep.parquet"
    frame_of(values, times).to_parquet(path)  # time as the index
    got = skio.read_parquet(path)
    np.testing.assert_array_equal(got.to_numpy(), values)
    np.testing.assert_array_equal(got.index.to_numpy(), times)
    frame_of(values, times).reset_index().to_parquet(path)  # time as a column
    assert skio.read_parquet(path).equals(got)
    frame_of(values, times[::-1].copy()).to_parquet(path)
    with pytest.raises(ValueError, match=r"ep.parquet: the time index"):
        skio.read_parquet(path)
    with pytest.raises(FileNotFoundError):
        skio.read_parquet(tmp_path / "nope.parquet")
    (tmp_path / "junk.parquet").write_text("not parquet")
    with pytest.raises(ValueError, match="junk.parquet: cannot be read as Parquet"):
        skio.read_parquet(tmp_path / "junk.parquet")


# ------------------------------------------------------------------- ROS bags


@pytest.fixture(scope="module")
def ros():
    pytest.importorskip("rosbags")
    return ros_writer()


def ros_writer():
    """A function writing WrenchStamped bags with rosbags' own writers."""
    from rosbags.rosbag1 import Writer as Writer1
    from rosbags.rosbag2 import StoragePlugin
    from rosbags.rosbag2 import Writer as Writer2
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_HUMBLE)
    types = store.types
    wrench_type = "geometry_msgs/msg/WrenchStamped"

    def wrench(ns, v):
        stamp = types["builtin_interfaces/msg/Time"](sec=ns // 10**9,
                                                     nanosec=ns % 10**9)
        vec = types["geometry_msgs/msg/Vector3"]
        return types[wrench_type](
            header=types["std_msgs/msg/Header"](stamp=stamp, frame_id="ft"),
            wrench=types["geometry_msgs/msg/Wrench"](
                force=vec(x=v[0], y=v[1], z=v[2]), torque=vec(x=v[3], y=v[4], z=v[5])))

    def write(path, values, stamps_ns, *, ros1=False, storage="sqlite3",
              topics=("/ft",), extra_string_topic=False, receive_offset_ns=1000):
        if ros1:
            writer = Writer1(path)
            serialize = store.serialize_ros1
        else:
            plugin = {"sqlite3": StoragePlugin.SQLITE3,
                      "mcap": StoragePlugin.MCAP}[storage]
            writer = Writer2(path, version=9, storage_plugin=plugin)
            serialize = store.serialize_cdr
        with writer:
            conns = [writer.add_connection(t, wrench_type, typestore=store)
                     for t in topics]
            if extra_string_topic:
                text = writer.add_connection("/log", "std_msgs/msg/String",
                                             typestore=store)
                writer.write(text, int(stamps_ns[0]), serialize(
                    types["std_msgs/msg/String"](data="hello"), "std_msgs/msg/String"))
            for k, (ns, v) in enumerate(zip(stamps_ns, values)):
                for conn in conns:
                    # received a little after the stamp, always increasing
                    writer.write(conn, int(stamps_ns[0]) + k * 40_000_000
                                 + receive_offset_ns,
                                 serialize(wrench(int(ns), v), wrench_type))
        return path

    return write


def stamps(n):
    return np.int64(int(T0 * 1e9)) + np.arange(n, dtype=np.int64) * 40_000_000


@pytest.mark.parametrize("kind", ["ros1", "sqlite3", "mcap", "mcap-file"])
def test_rosbag_round_trip(ros, tmp_path, recording, kind):
    values, _ = recording
    ns = stamps(len(values))
    if kind == "ros1":
        path = ros(tmp_path / "rec.bag", values, ns, ros1=True)
    else:
        storage = "mcap" if kind.startswith("mcap") else "sqlite3"
        path = ros(tmp_path / "rec", values, ns, storage=storage)
        if kind == "mcap-file":
            path = path / "rec.mcap"
    got = skio.read_rosbag(path, "/ft")
    assert list(got.columns) == FT
    assert got.index.name == "time"
    np.testing.assert_array_equal(got.to_numpy(), values)
    np.testing.assert_array_equal(got.index.to_numpy(), (ns - ns[0]) / 1e9)
    assert got.index[0] == 0.0
    assert skio.read_rosbag(path).equals(got)  # the only WrenchStamped topic
    assert skio.rosbag_topics(path) == {"/ft": "geometry_msgs/msg/WrenchStamped"}


def test_iter_rosbag_matches_read_rosbag(ros, tmp_path, recording):
    values, _ = recording
    path = ros(tmp_path / "rec.bag", values[:50], stamps(50), ros1=True)
    frame = skio.read_rosbag(path)
    singles = list(skio.iter_rosbag(path))
    assert len(singles) == 50
    assert [t for t, _ in singles] == frame.index.tolist()
    np.testing.assert_array_equal(np.array([s for _, s in singles]), frame.to_numpy())
    chunks = list(skio.iter_rosbag(path, chunk_size=16))
    assert [len(t) for t, _ in chunks] == [16, 16, 16, 2]
    np.testing.assert_array_equal(np.concatenate([t for t, _ in chunks]),
                                  frame.index.to_numpy())
    with pytest.raises(ValueError, match="chunk_size"):
        next(skio.iter_rosbag(path, chunk_size=0))


def test_rosbag_topic_errors(ros, tmp_path, recording):
    values, _ = recording
    ns = stamps(20)
    two = ros(tmp_path / "two.bag", values[:20], ns, ros1=True,
              topics=("/left/ft", "/right/ft"), extra_string_topic=True)
    with pytest.raises(ValueError, match=r"2 WrenchStamped topics.*/left/ft.*"
                                         r"/right/ft"):
        skio.read_rosbag(two)
    assert len(skio.read_rosbag(two, "/right/ft")) == 20
    with pytest.raises(ValueError, match=r"no topic '/ft'.*'/left/ft'"):
        skio.read_rosbag(two, "/ft")
    with pytest.raises(ValueError, match=r"'/log' has message type "
                                         r"std_msgs/msg/String"):
        skio.read_rosbag(two, "/log")
    none = ros(tmp_path / "none", values[:5], ns[:5], topics=(),
               extra_string_topic=True)
    with pytest.raises(ValueError, match="no geometry_msgs/msg/WrenchStamped topic"
                                         r".*/log \(std_msgs/msg/String\)"):
        skio.read_rosbag(none)
    with pytest.raises(FileNotFoundError, match="nothere.bag"):
        skio.read_rosbag(tmp_path / "nothere.bag")
    (tmp_path / "junk.bag").write_bytes(b"not a bag")
    with pytest.raises(ValueError, match="junk.bag: cannot be opened"):
        skio.read_rosbag(tmp_path / "junk.bag")


def test_rosbag_non_monotonic_header_stamps(ros, tmp_path, recording):
    values, _ = recording
    ns = stamps(30)
    ns[10] = ns[5]  # a driver that repeats a stamp
    path = ros(tmp_path / "rec.bag", values[:30], ns, ros1=True)
    with pytest.raises(ValueError, match=r"rec.bag.*strictly increasing.*"
                                         r"time_source='receive'"):
        skio.read_rosbag(path)
    got = skio.read_rosbag(path, time_source="receive")
    np.testing.assert_allclose(np.diff(got.index), 0.04, rtol=1e-6)
    with pytest.raises(ValueError, match="time_source"):
        skio.read_rosbag(path, time_source="bag")


def test_missing_rosbags_gives_install_hint(monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "rosbags.highlevel", None)
    with pytest.raises(ImportError, match=r"pip install skshapelet\[ros\]"):
        skio.read_rosbag(tmp_path / "rec.bag")


# ----------------------------------------------------------- replay, detect


def test_replay_bag_equals_offline_detection(ros, tmp_path, detector, recording):
    values, _ = recording
    path = ros(tmp_path / "rec.bag", values, stamps(len(values)), ros1=True)
    model = tmp_path / "model.skops"
    save_model(detector, model)
    ref = detector.predict_events([skio.read_rosbag(path)])[0]
    assert len(ref) >= 2
    out = _io.StringIO()
    events = replay(model, path, out=out)
    assert sorted((e[:3] for e in events), key=lambda e: (e[1], e[0])) == ref
    lines = out.getvalue().splitlines()
    assert lines == [format_event(e) for e in events]
    assert all("delay=" in line for line in lines)
    chunked = replay(detector, path, chunk_size=25, out=None)
    assert sorted(chunked) == sorted(events)
    assert detect(model, [path]) == [ref]
    pickled = tmp_path / "model.joblib"
    joblib.dump(detector, pickled)
    with pytest.raises(ValueError, match="runs any code"):
        replay(pickled, path, out=None)
    assert detect(pickled, [path], trust_pickle=True) == [ref]


def test_replay_csv_and_dataframe(tmp_path, detector, recording):
    values, times = recording
    frame = frame_of(values, times)
    path = tmp_path / "rec.csv"
    frame.to_csv(path)
    ref = detector.predict_events([skio.read_csv(path)])[0]
    got = replay(detector, path, out=None)
    assert sorted((e[:3] for e in got), key=lambda e: (e[1], e[0])) == ref
    got = replay(detector, frame, out=None)
    assert sorted((e[:3] for e in got), key=lambda e: (e[1], e[0])) == \
        detector.predict_events([frame])[0]
    out = _io.StringIO()
    result = detect(detector, [path, frame], out=out)
    assert result[0] == ref
    assert "rec.csv: " in out.getvalue()


def test_replay_realtime_waits(detector, recording):
    import time

    values, times = recording
    frame = frame_of(values[:10], times[:10])  # 0.36 s of data
    start = time.monotonic()
    replay(detector, frame, realtime=True, out=None)
    assert time.monotonic() - start >= 0.3


def test_replay_errors(tmp_path, detector, recording):
    values, times = recording
    frame = frame_of(values, times).drop(columns="tz")
    with pytest.raises(ValueError, match=r"missing \['tz'\]"):
        replay(detector, frame, out=None)
    with pytest.raises(FileNotFoundError):
        replay(tmp_path / "no_model.joblib", frame, out=None)
    with pytest.raises(ValueError, match="rec.txt: unsupported episode file"):
        (tmp_path / "rec.txt").write_text("x")
        load_recording(tmp_path / "rec.txt")
    with pytest.raises(TypeError, match="recording must be"):
        load_recording(42)
    with pytest.raises(ValueError, match="chunk_size"):
        replay(detector, frame_of(values, times), chunk_size=0)


# -------------------------------------------------- reader errors (issue 20)


def test_read_csv_of_a_directory_names_it(tmp_path):
    with pytest.raises(IsADirectoryError, match=rf"{tmp_path} is a directory.*"
                       "read_episodes"):
        skio.read_csv(tmp_path)


def test_truncated_gzip_names_the_file(tmp_path, recording):
    values, times = recording
    path = tmp_path / "ep.csv.gz"
    frame_of(values, times).to_csv(path)
    assert skio.read_csv(path).shape == values.shape   # gzip is read
    data = path.read_bytes()
    cut = tmp_path / "cut.csv.gz"
    cut.write_bytes(data[: len(data) // 2])
    with pytest.raises(ValueError, match=r"cut\.csv\.gz: the gzip file is truncated"):
        skio.read_csv(cut)
    bad = tmp_path / "bad.csv.gz"
    bad.write_bytes(b"not gzip at all")
    with pytest.raises(ValueError, match=r"bad\.csv\.gz: not a valid gzip file"):
        skio.read_csv(bad)


def test_datetime_column_whose_first_row_has_no_fraction(tmp_path):
    path = tmp_path / "dt.csv"
    path.write_text("time,fx\n2024-01-01 10:00:00,1\n2024-01-01 10:00:00.040,2\n"
                    "2024-01-01 10:00:00.080,3\n")
    got = skio.read_csv(path)
    np.testing.assert_allclose(got.index.to_numpy(), [0.0, 0.04, 0.08])
    path.write_text("time,fx\n2024-01-01 10:00:00,1\nlater,2\n")
    with pytest.raises(TypeError, match=r"dt\.csv: time column 'time' holds neither "
                       r"numbers nor datetimes \(cannot read 'later' as a time\)"):
        skio.read_csv(path)


def test_csv_cut_inside_its_last_row(tmp_path):
    path = tmp_path / "cut.csv"
    path.write_text("time,fx,fy\n0,1,2\n0.04,2,3\n0.08,3,3.")
    with pytest.raises(ValueError, match=r"cut\.csv: the file is truncated: its last "
                       r"value '3\.' is cut short"):
        skio.read_csv(path)
    path.write_text("time,fx,fy\n0,1,2\n0.04,2,3\n0.08,3")
    with pytest.raises(ValueError, match=r"its last row has 2 of the header's 3 "
                       "fields"):
        skio.read_csv(path)
    path.write_text("time,fx,fy\n0,1,2\n0.04,2,3\n0.08,3,31")  # maybe 3.14 cut
    with pytest.warns(UserWarning, match=r"cut\.csv does not end with a newline"):
        assert skio.read_csv(path).shape == (3, 2)
    path.write_text("time,fx,fy\n0,1,2\n0.04,2,3\n")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        skio.read_csv(path)


def test_time_unit(tmp_path, recording):
    values, times = recording
    frame = frame_of(values, times)
    frame.set_axis(pd.Index(np.round(times * 1000).astype(np.int64), name="time")
                   ).to_csv(tmp_path / "ms.csv")
    got = skio.read_csv(tmp_path / "ms.csv", time_unit="ms")
    np.testing.assert_allclose(got.index.to_numpy(), times)
    frame.set_axis(pd.Index(np.round(times * 1e9).astype(np.int64), name="time")
                   ).to_parquet(tmp_path / "ns.parquet")
    got = skio.read_parquet(tmp_path / "ns.parquet", time_unit="ns")
    np.testing.assert_allclose(got.index.to_numpy(), times)
    with pytest.raises(ValueError, match="time_unit must be one of"):
        skio.read_csv(tmp_path / "ms.csv", time_unit="min")


def test_sampling_rate_with_a_time_column_warns(tmp_path, recording):
    values, times = recording
    frame_of(values, times).to_csv(tmp_path / "ep.csv")
    with pytest.warns(UserWarning, match="has a 'time' column"):
        got = skio.read_csv(tmp_path / "ep.csv", time_column=None, sampling_rate=25)
    assert "time" in got.columns


# ------------------------------------------------------- folders and labels


def write_folder(folder, n, recording):
    values, times = recording
    folder.mkdir()
    for i in range(n):
        frame_of(values + i, times).to_csv(folder / f"ep{i}.csv")


def test_read_episodes_folder_natural_order_and_labels(tmp_path, recording):
    folder = tmp_path / "run"
    write_folder(folder, 11, recording)
    (folder / "notes.txt").write_text("not an episode")
    labels = folder / "labels.csv"
    labels.write_text("episode,label,time\nep10,press,1.0\nep2,press, 2.0\n"
                      "ep2,NA,3.0\nep99,press,1.0\n")
    data = skio.read_episodes(folder, labels)
    assert data.names == [f"ep{i}" for i in range(11)]      # ep2 before ep10
    skio.write_detections([[("press", 1.0, 0.1)]], folder / "detections.csv")
    assert skio.find_episodes(folder) == data.paths   # labels files left out
    assert [p.name for p in data.paths] == [f"ep{i}.csv" for i in range(11)]
    assert data.y[2] == [("press", 2.0), ("NA", 3.0)]        # "NA" is a label
    assert data.y[10] == [("press", 1.0)] and data.y[0] == []
    assert data.X[3].iloc[0, 0] == recording[0][0, 0] + 3
    with pytest.warns(UserWarning, match="none of the 2 episodes"):
        X, y = skio.read_episodes([folder / "ep1.csv", folder / "ep0.csv"],
                                  labels, return_X_y=True)
    assert len(X) == 2 and y == [[], []]


def test_read_episodes_errors(tmp_path, recording):
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(ValueError, match="the folder holds no episode files"):
        skio.read_episodes(empty)
    folder = tmp_path / "a"
    write_folder(folder, 1, recording)
    other = tmp_path / "b"
    write_folder(other, 1, recording)
    with pytest.raises(ValueError, match="two files give the episode name 'ep0'"):
        skio.read_episodes([folder, other])
    with pytest.raises(ValueError, match=r"x\.txt: unsupported episode file"):
        (tmp_path / "x.txt").write_text("time,fx\n0,1\n")
        skio.read_episode(tmp_path / "x.txt")


def test_read_labels_errors(tmp_path):
    path = tmp_path / "labels.csv"
    path.write_text("episode,label\nep0,a\nep1,\n")
    with pytest.raises(ValueError, match=r"labels\.csv: row 3 \(episode 'ep1'\) has "
                       "an empty label"):
        skio.read_labels(path, ["ep0", "ep1"])
    path.write_text("episode,label\nep0,a\nep1,b\n")
    assert skio.read_labels(path, ["ep1", "ep2"]) == [{"b"}, set()]
    with pytest.warns(UserWarning, match="none of the 1 episodes"):
        assert skio.read_labels(path, ["run1"]) == [set()]
    with pytest.raises(TypeError, match="episodes must be a list"):
        skio.read_labels(path, "ep1")
    path.write_text("episode,label,time\nep0,a,inf\n")
    with pytest.raises(ValueError, match="row 2 has a time that is not a finite"):
        skio.read_labels(path, ["ep0"])
    with pytest.raises(FileNotFoundError, match="no such labels file"):
        skio.read_labels(tmp_path / "nope.csv", ["ep0"])


def test_write_detections_round_trip(tmp_path):
    events = [[("a", 0.1 + 0.2, 1 / 3), ("b, c", 2.0, float("nan"))], [],
              [("a", 1e-9, 0.5)]]
    text = skio.write_detections(events, episodes=["x", "y", "z"])
    table = pd.read_csv(_io.StringIO(text))
    assert list(table.columns) == list(skio.DETECTION_COLUMNS)
    # times to the nanosecond, without float noise (clean_time)
    assert table["time"].tolist() == [0.3, 2.0, 1e-9]
    assert table["label"].tolist() == ["a", "b, c", "a"]        # quoted
    assert np.isnan(table["distance"][1])
    records = json.loads(skio.write_detections(events, format="json"))
    assert records[0] == {"episode": "0", "label": "a", "time": 0.3,
                          "distance": 1 / 3}
    assert records[1]["distance"] is None
    path = tmp_path / "d.csv"
    skio.write_detections(events, path, episodes=["x", "y", "z"])
    assert skio.read_labels(path, ["x", "y", "z"]) == [
        [("a", 0.3), ("b, c", 2.0)], [], [("a", 1e-9)]]
    with pytest.raises(ValueError, match="format must be"):
        skio.write_detections(events, format="xml")
    with pytest.raises(ValueError, match="events has 3 episodes"):
        skio.write_detections(events, episodes=["x"])


# ---------------------------------------------------------- aeon and sktime


def test_aeon_round_trip_and_fit(detector):
    X, y = episodes(24, 0)
    aeon = np.stack([x.T for x in X])                    # (n, channels, time)
    frames = skio.from_aeon(aeon, sampling_rate=25.0)
    assert len(frames) == 24 and frames[0].shape == (160, 6)
    assert list(frames[0].columns) == FT
    np.testing.assert_array_equal(frames[3].to_numpy(), X[3])
    np.testing.assert_allclose(frames[0].index.to_numpy(), np.arange(160) / 25.0)
    np.testing.assert_array_equal(skio.to_aeon(frames), aeon)
    np.testing.assert_array_equal(skio.to_aeon(np.stack(X)), aeon)
    assert_same = detector.predict_events(frames)
    assert [list(e) for e in assert_same] == [list(e) for e in
                                              detector.predict_events(X)]
    ragged = [aeon[0][:, :100], aeon[1]]
    back = skio.to_aeon(skio.from_aeon(ragged, sampling_rate=25.0))
    assert isinstance(back, list) and [a.shape for a in back] == [(6, 100), (6, 160)]
    named = skio.from_aeon(aeon[:, :2], sampling_rate=10, channels=["a", "b"])
    assert list(named[0].columns) == ["a", "b"]
    assert list(skio.from_aeon(aeon[:, :2], sampling_rate=10)[0].columns) == \
        ["ch0", "ch1"]


def test_aeon_errors_name_the_layout():
    with pytest.raises(ValueError, match=r"3-D array \(n_episodes, n_channels, "
                       r"n_timepoints\).*2-D array of shape \(4, 50\).*"
                       r"X\[:, np\.newaxis, :\]"):
        skio.from_aeon(np.zeros((4, 50)), sampling_rate=25)
    with pytest.raises(TypeError, match="got a DataFrame; use from_sktime"):
        skio.from_aeon(pd.DataFrame({"a": [1.0]}), sampling_rate=25)
    with pytest.raises(ValueError, match=r"item 1 has shape \(50,\)"):
        skio.from_aeon([np.zeros((1, 50)), np.zeros(50)], sampling_rate=25)
    with pytest.raises(ValueError, match="different numbers of channels"):
        skio.from_aeon([np.zeros((1, 50)), np.zeros((2, 50))], sampling_rate=25)
    with pytest.raises(ValueError, match="sampling_rate must be a positive"):
        skio.from_aeon(np.zeros((1, 2, 50)), sampling_rate=0)
    with pytest.raises(TypeError, match="sampling_rate"):
        skio.from_aeon(np.zeros((1, 2, 50)))
    with pytest.raises(ValueError, match="channels names 1 channels but X has 2"):
        skio.from_aeon(np.zeros((1, 2, 50)), sampling_rate=25, channels=["a"])
    with pytest.raises(TypeError, match="dtype <U1, not real numbers"):
        skio.from_aeon(np.full((1, 2, 5), "a"), sampling_rate=25)
    with pytest.warns(UserWarning, match="is X transposed"):
        skio.from_aeon(np.zeros((2, 160, 6)), sampling_rate=25)


def test_to_aeon_warns_on_irregular_time(recording):
    values, times = recording
    irregular = times.copy()
    irregular[5:] += 0.02
    with pytest.warns(UserWarning, match="not sampled regularly"):
        skio.to_aeon([frame_of(values, irregular)])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        skio.to_aeon([frame_of(values, times)])


def test_sktime_round_trip(recording):
    values, times = recording
    X = [frame_of(values, times), frame_of(values[:50] * 2, times[:50])]
    df = skio.to_sktime(X)
    assert df.index.names == ["episode", "time"] and list(df.columns) == FT
    back = skio.from_sktime(df)
    for a, b in zip(back, X):
        pd.testing.assert_frame_equal(a, b)
    # sktime's usual integer time points need a sampling rate
    index = pd.MultiIndex.from_product([["a", "b"], range(4)])
    ints = pd.DataFrame({"fz": np.arange(8.0)}, index=index)
    with pytest.raises(ValueError, match="integer time points.*give sampling_rate"):
        skio.from_sktime(ints)
    got = skio.from_sktime(ints, sampling_rate=2.0)
    assert got[1].index.tolist() == [0.0, 0.5, 1.0, 1.5]
    assert got[1]["fz"].tolist() == [4.0, 5.0, 6.0, 7.0]
    # nested_univ: one row per instance, a Series per cell
    nested = pd.DataFrame({"fz": [pd.Series([1.0, 2.0], index=[0.0, 0.1]),
                                  pd.Series([3.0, 4.0, 5.0], index=[0.0, 0.1, 0.2])]})
    got = skio.from_sktime(nested)
    assert [g.shape for g in got] == [(2, 1), (3, 1)]
    got = skio.from_sktime(np.zeros((2, 3, 10)), sampling_rate=5)
    assert got[0].shape == (10, 3)


def test_sktime_errors_name_the_layout():
    with pytest.raises(ValueError, match=r"pd-multiindex DataFrame.*single-level "
                       "RangeIndex"):
        skio.from_sktime(pd.DataFrame({"fz": [1.0, 2.0]}))
    index = pd.MultiIndex.from_product([[0], [0], range(3)])
    with pytest.raises(ValueError, match="MultiIndex with 3 levels"):
        skio.from_sktime(pd.DataFrame({"fz": np.zeros(3)}, index=index))
    with pytest.raises(TypeError, match="pd-multiindex DataFrame.*got list"):
        skio.from_sktime([np.zeros((3, 2))])
    with pytest.raises(ValueError, match="numpy3D array has no time points"):
        skio.from_sktime(np.zeros((2, 3, 10)))
