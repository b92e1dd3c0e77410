"""Tests of skshapelet.io and the replay functions (issue 7).

ROS bags are written here with rosbags' own writers (ROS1 and ROS2, sqlite3 and
mcap storage) and read back; the ROS tests are skipped when rosbags is absent.
"""

import io as _io
import sys

import joblib
import numpy as np
import pandas as pd
import pytest

from skshapelet import WeakShapeletEventDetector
from skshapelet import io as skio
from skshapelet._persistence import save_model
from skshapelet._replay import detect, format_event, load_recording, replay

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
