"""Tests of skshapelet.datasets: the wiping simulator and the HIRO loader."""

from __future__ import annotations

import gzip
import os
from collections import Counter
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy.signal import resample_poly
from scipy.spatial.transform import Rotation
from sklearn.model_selection import GroupKFold

from skshapelet.core._config import FT_CHANNELS, POS_CHANNELS, QUAT_CHANNELS
from skshapelet.datasets import load_hiro_snap_assembly, make_wiping_episodes

RAW_COLUMNS = list(FT_CHANNELS + QUAT_CHANNELS + POS_CHANNELS)
LABELS = {
    "wipe_start",
    "wipe_end",
    "force_inc",
    "force_dec",
    "slide_left_start",
    "slide_left_end",
    "slide_right_start",
    "slide_right_end",
    "moveable_box",
    "fixed_screw",
}
# Thesis Table 4.2, events over 520 episodes.
TABLE_4_2 = {
    "wipe_start": 430,
    "wipe_end": 420,
    "force_inc": 30,
    "force_dec": 30,
    "slide_left_start": 50,
    "slide_left_end": 50,
    "slide_right_start": 60,
    "slide_right_end": 60,
    "moveable_box": 80,
    "fixed_screw": 170,
}
N_SMALL = 52
SEED = 7


@pytest.fixture(scope="module")
def raw():
    return make_wiping_episodes(N_SMALL, random_state=SEED)


@pytest.fixture(scope="module")
def task():
    return make_wiping_episodes(N_SMALL, raw=False, random_state=SEED)


def _free_mask(time, intervals, margin):
    free = np.ones(len(time), dtype=bool)
    for start, end in intervals:
        free &= ~((time > start - margin) & (time < end + margin))
    return free


# --------------------------------------------------------------------------
# make_wiping_episodes: contract
# --------------------------------------------------------------------------


def test_raw_shapes_columns_and_rate(raw):
    X, y = raw
    assert isinstance(X, list) and isinstance(y, list)
    assert len(X) == len(y) == N_SMALL
    for frame in X:
        assert isinstance(frame, pd.DataFrame)
        assert list(frame.columns) == RAW_COLUMNS
        assert frame.index.name == "time"
        assert frame.index.dtype == np.float64
        assert frame.to_numpy().dtype == np.float64
        np.testing.assert_array_equal(
            frame.index.to_numpy(), np.arange(len(frame)) / 500.0
        )
        assert np.isfinite(frame.to_numpy()).all()
        assert len(frame) > 5 * 500
        assert frame.attrs["frame"] == "sensor"
        assert frame.attrs["sampling_rate"] == 500.0


def test_task_shapes_columns_and_rate(raw, task):
    X, y = raw
    Xt, yt = task
    assert yt == y
    for frame, frame_t in zip(X, Xt):
        assert list(frame_t.columns) == list(FT_CHANNELS)
        assert frame_t.index.name == "time"
        np.testing.assert_array_equal(
            frame_t.index.to_numpy(), np.arange(len(frame_t)) / 25.0
        )
        assert len(frame_t) == -(-len(frame) // 20)
        assert frame_t.attrs["frame"] == "task"
        assert frame_t.attrs["environment"] == frame.attrs["environment"]


def test_quaternions_are_unit_and_continuous(raw):
    for frame in raw[0]:
        quat = frame.loc[:, list(QUAT_CHANNELS)].to_numpy()
        np.testing.assert_allclose(np.linalg.norm(quat, axis=1), 1.0, atol=1e-12)
        # no sign flips between neighbouring samples
        assert ((quat[1:] * quat[:-1]).sum(axis=1) > 0.99).all()


def test_timed_labels_sorted_inside_and_apart(raw):
    X, y = raw
    for frame, events in zip(X, y):
        duration = frame.index[-1]
        times = [time for _, time in events]
        assert times == sorted(times)
        for label, time in events:
            assert label in LABELS
            assert isinstance(label, str) and isinstance(time, float)
            assert 1.0 <= time <= duration - 1.0
        assert (np.diff(times) >= 1.0).all()
        # unlabelled physical moments never show up among the labels
        for label, _ in frame.attrs["unlabelled_events"]:
            assert label not in LABELS


def test_every_label_occurs_in_some_but_not_all_episodes(raw):
    _, y = raw
    n_with = Counter(label for events in y for label in {lab for lab, _ in events})
    assert set(n_with) == LABELS
    assert all(0 < count < N_SMALL for count in n_with.values())


def test_label_frequencies_match_table_4_2_at_full_scale():
    X, y = make_wiping_episodes(520, random_state=0)
    counts = Counter(label for events in y for label, _ in events)
    for label, expected in TABLE_4_2.items():
        assert abs(counts[label] - expected) <= max(0.1 * expected, 3), label
    # the slide starts and ends pair up once the cut halves are counted
    assert counts["slide_left_start"] == counts["slide_left_end"]
    assert counts["slide_right_start"] == counts["slide_right_end"]
    # some episodes are contact-free and carry no label
    assert any(not events for events in y)
    durations = np.array([frame.index[-1] for frame in X])
    assert 3.0 < durations.min() and durations.max() < 25.0


def test_determinism_and_seeds():
    X1, y1 = make_wiping_episodes(6, random_state=3)
    X2, y2 = make_wiping_episodes(6, random_state=3)
    X3, y3 = make_wiping_episodes(6, random_state=4)
    assert y1 == y2
    assert all(a.equals(b) and a.attrs == b.attrs for a, b in zip(X1, X2))
    assert y1 != y3
    assert not all(
        len(a) == len(b) and np.allclose(a.to_numpy(), b.to_numpy())
        for a, b in zip(X1, X3)
    )
    # Generator and RandomState seeding, None (global state) works
    Xg, yg = make_wiping_episodes(3, random_state=np.random.default_rng(3))
    Xg2, yg2 = make_wiping_episodes(3, random_state=np.random.default_rng(3))
    assert yg == yg2 and all(a.equals(b) for a, b in zip(Xg, Xg2))
    Xr, _ = make_wiping_episodes(3, random_state=np.random.RandomState(3))
    Xr2, _ = make_wiping_episodes(3, random_state=np.random.RandomState(3))
    assert all(a.equals(b) for a, b in zip(Xr, Xr2))
    assert len(make_wiping_episodes(2, random_state=None)[0]) == 2


@pytest.mark.parametrize(
    "kwargs, error",
    [
        ({"n_episodes": 0}, ValueError),
        ({"n_episodes": 2.5}, TypeError),
        ({"n_episodes": True}, TypeError),
        ({"n_episodes": 2, "random_state": "seed"}, ValueError),
        ({"n_episodes": 2, "random_state": -1}, ValueError),
    ],
)
def test_invalid_arguments(kwargs, error):
    with pytest.raises(error):
        make_wiping_episodes(**kwargs)


# --------------------------------------------------------------------------
# make_wiping_episodes: physics
# --------------------------------------------------------------------------


def test_raw_and_task_forms_agree(raw, task):
    """Remove the known payload, rotate with scipy and resample: == raw=False."""
    gravity = np.array([0.0, 0.0, -9.81])
    for frame, frame_t in zip(raw[0], task[0]):
        attrs = frame.attrs
        rotation = Rotation.from_quat(frame.loc[:, list(QUAT_CHANNELS)].to_numpy())
        f_g = attrs["mass"] * rotation.apply(gravity, inverse=True)
        tau_g = np.cross(attrs["center_of_mass"], f_g)
        wrench = frame.loc[:, list(FT_CHANNELS)].to_numpy() - attrs["sensor_bias"]
        wrench -= np.hstack([f_g, tau_g])
        position = frame.loc[:, list(POS_CHANNELS)].to_numpy()
        x_axis = position[-1] - position[0]
        x_axis[2] = 0.0
        x_axis /= np.linalg.norm(x_axis)
        z_axis = np.array([0.0, 0.0, -1.0])
        y_axis = np.cross(z_axis, x_axis)
        task_from_world = np.vstack([x_axis, y_axis, z_axis])
        force = rotation.apply(wrench[:, :3]) @ task_from_world.T
        torque = rotation.apply(wrench[:, 3:]) @ task_from_world.T
        expected = resample_poly(
            np.hstack([force, torque]), 1, 20, axis=0, padtype="edge"
        )
        np.testing.assert_allclose(frame_t.to_numpy(), expected, rtol=0, atol=1e-9)
        # the task x axis is the simulated wipe direction (up to the small
        # approach/retreat offsets of the tool)
        assert x_axis @ np.array(attrs["wipe_direction"]) > 0.99


def test_public_transformers_reproduce_task_form(raw, task):
    """The simulator's own Eq. 3.11-3.13 (kept independent on purpose) agrees
    with GravityCompensator + TaskFrameTransformer given the known payload, and
    its resampling with the Downsampler away from the episode edges."""
    from skshapelet import Downsampler, GravityCompensator, TaskFrameTransformer

    for frame, frame_t in zip(raw[0][:13], task[0][:13]):
        attrs = frame.attrs
        gravity_free = GravityCompensator(
            attrs["mass"], attrs["center_of_mass"], bias=attrs["sensor_bias"],
            sampling_rate=500.0).fit_transform([frame])
        public = TaskFrameTransformer(sampling_rate=500.0).fit_transform(gravity_free)
        public = public[0].loc[:, list(FT_CHANNELS)].to_numpy()
        # the simulator's task form is exactly this, resampled with edge padding
        expected = resample_poly(public, 1, 20, axis=0, padtype="edge")
        np.testing.assert_allclose(frame_t.to_numpy(), expected, rtol=0, atol=1e-9)
        down = Downsampler(25.0, method="poly", source_rate=500.0).fit_transform(
            [public])[0]
        # the padding differs (edge vs line): compare the interior
        np.testing.assert_allclose(np.asarray(down)[10:-10],
                                   frame_t.to_numpy()[10:-10], rtol=0, atol=2e-3)


def test_task_form_is_gravity_free_without_contact(task):
    n_free = 0
    for frame in task[0]:
        time = frame.index.to_numpy()
        free = _free_mask(time, frame.attrs["contact_intervals"], margin=0.5)
        n_free += free.sum()
        force = frame.loc[free, ["fx", "fy", "fz"]].to_numpy()
        torque = frame.loc[free, ["tx", "ty", "tz"]].to_numpy()
        # only noise and the small inertial force of the payload remain
        if len(force):
            assert np.abs(force).max() < 0.6
            assert np.abs(torque).max() < 0.05
            assert np.abs(force).mean() < 0.15
    assert n_free > 25 * N_SMALL  # at least a second per episode


def test_raw_form_carries_the_weight(raw):
    for frame in raw[0]:
        time = frame.index.to_numpy()
        free = _free_mask(time, frame.attrs["contact_intervals"], margin=0.1)
        force = frame.loc[free, ["fx", "fy", "fz"]].to_numpy()
        force = force - np.asarray(frame.attrs["sensor_bias"][:3])
        error = np.linalg.norm(force, axis=1) - 9.81 * frame.attrs["mass"]
        # white noise (0.1 N per axis at 500 Hz) and the payload's inertia
        assert np.abs(np.median(error)) < 0.15
        assert np.abs(error).max() < 1.2


def test_payload_calibration_from_several_poses(raw):
    """Mass, centre of mass and bias follow by least squares (Eq. 3.11)."""
    gravity_s, forces, torques = [], [], []
    for frame in raw[0]:
        time = frame.index.to_numpy()
        free = _free_mask(time, frame.attrs["contact_intervals"], margin=0.1)
        rows = np.flatnonzero(free)[::25]
        quat = frame.loc[:, list(QUAT_CHANNELS)].to_numpy()[rows]
        gravity_s.append(Rotation.from_quat(quat).apply([0, 0, -9.81], inverse=True))
        forces.append(frame.loc[:, ["fx", "fy", "fz"]].to_numpy()[rows])
        torques.append(frame.loc[:, ["tx", "ty", "tz"]].to_numpy()[rows])
    g_s, force, torque = map(np.vstack, (gravity_s, forces, torques))
    n = len(g_s)
    design = np.zeros((3 * n, 4))
    design[:, 0] = g_s.ravel()
    for k in range(3):
        design[k::3, 1 + k] = 1.0
    mass, *bias_f = np.linalg.lstsq(design, force.ravel(), rcond=None)[0]
    f_g = mass * g_s
    design = np.zeros((3 * n, 6))  # tau = c x f_g + b  (linear in c and b)
    design[0::3, 1], design[0::3, 2] = f_g[:, 2], -f_g[:, 1]
    design[1::3, 0], design[1::3, 2] = -f_g[:, 2], f_g[:, 0]
    design[2::3, 0], design[2::3, 1] = f_g[:, 1], -f_g[:, 0]
    for k in range(3):
        design[k::3, 3 + k] = 1.0
    solution = np.linalg.lstsq(design, torque.ravel(), rcond=None)[0]
    attrs = raw[0][0].attrs
    assert mass == pytest.approx(attrs["mass"], rel=0.02)
    np.testing.assert_allclose(bias_f, attrs["sensor_bias"][:3], atol=0.1)
    np.testing.assert_allclose(solution[:3], attrs["center_of_mass"], atol=0.003)
    np.testing.assert_allclose(solution[3:], attrs["sensor_bias"][3:], atol=0.01)


def test_contact_forces_have_physical_directions(task):
    """Table pushes up (-z task), friction opposes the wipe (-x), walls push away."""
    X, y = task
    for frame, events in zip(X, y):
        times = dict((label, time) for label, time in events)
        if {"wipe_start", "wipe_end"} <= set(times) and frame.attrs["cut"] is None:
            middle = 0.5 * (times["wipe_start"] + times["wipe_end"])
            window = frame.loc[middle - 0.5 : middle + 0.5]
            assert window["fz"].mean() < -2.0
            assert window["fx"].mean() < -0.5
        for side, sign in (("left", 1.0), ("right", -1.0)):
            start, end = f"slide_{side}_start", f"slide_{side}_end"
            if {start, end} <= set(times):
                middle = 0.5 * (times[start] + times[end])
                window = frame.loc[middle - 0.3 : middle + 0.3]
                assert sign * window["fy"].mean() > 1.5


def test_event_shapes_are_visible(task):
    """Each event changes the task-frame wrench around its time."""
    X, y = task
    for frame, events in zip(X, y):
        for label, time in events:
            if label in ("force_inc", "force_dec"):
                continue
            before = frame.loc[time - 0.8 : time - 0.2].to_numpy()
            after = frame.loc[time + 0.1 : time + 0.6].to_numpy()
            if label == "fixed_screw":
                after = frame.loc[time : time + 0.3].to_numpy()
                change = np.abs(after - before.mean(axis=0)).max()
            else:
                change = np.abs(after.mean(axis=0) - before.mean(axis=0)).max()
            assert change > 0.8, (label, frame.attrs["environment"], change)


def test_force_ramps_are_long_lived(task):
    X, y = task
    seen = set()
    for frame, events in zip(X, y):
        for label, time in events:
            if label not in ("force_inc", "force_dec"):
                continue
            seen.add(label)
            early = frame.loc[time - 1.5 : time - 1.0, "fz"].mean()
            late = frame.loc[time + 1.0 : time + 1.5, "fz"].mean()
            # fz is minus the normal force in the task frame
            assert (
                (late < early - 1.0) if label == "force_inc" else (late > early + 1.0)
            )
    assert seen == {"force_inc", "force_dec"}


def test_cut_slide_recordings(raw):
    X, y = raw
    cuts = Counter()
    for frame, events in zip(X, y):
        labels = {label for label, _ in events}
        cut = frame.attrs["cut"]
        if cut is None:
            continue
        side = frame.attrs["environment"].removeprefix("fixed_box_")
        cuts[cut] += 1
        if cut == "first":
            assert {"wipe_start", f"slide_{side}_start"} == labels
        else:
            assert {f"slide_{side}_end", "wipe_end"} == labels
            # starts in contact: no free approach, the table pushes from sample 0
            assert frame.attrs["contact_intervals"][0][0] == 0.0
    assert cuts["first"] > 0 and cuts["second"] > 0


def test_push_end_confound_in_some_box_episodes(raw):
    X, y = raw
    box = [
        frame
        for frame, events in zip(X, y)
        if any(label == "moveable_box" for label, _ in events)
    ]
    with_push_end = [
        frame
        for frame in box
        if any(label == "push_end" for label, _ in frame.attrs["unlabelled_events"])
    ]
    assert 0 < len(with_push_end) < len(box)
    for frame in with_push_end:
        (push_end,) = [
            t for lab, t in frame.attrs["unlabelled_events"] if lab == "push_end"
        ]
        assert push_end <= frame.index[-1]


# --------------------------------------------------------------------------
# load_hiro_snap_assembly
# --------------------------------------------------------------------------

_REPO = Path(__file__).resolve().parents[1]


def _hiro_folder():
    candidates = [
        os.environ.get("SKSHAPELET_HIRO_DIR"),
        "/work/shared/data/hiro_snap_assembly",
        _REPO.parent / "shared" / "data" / "hiro_snap_assembly",
    ]
    for candidate in candidates:
        if candidate and (Path(candidate) / "crops.csv").is_file():
            return Path(candidate)
    return None


@pytest.fixture(scope="module")
def hiro():
    folder = _hiro_folder()
    if folder is None:
        pytest.skip("HIRO snap assembly folder not found")
    return folder, load_hiro_snap_assembly(folder)


def test_hiro_real_folder(hiro):
    folder, data = hiro
    crops_csv = pd.read_csv(folder / "crops.csv")
    events_csv = pd.read_csv(folder / "events.csv")
    assert len(data.X) == len(data.y) == len(data.groups) == 488
    assert list(data.groups) == list(crops_csv["trial"])
    assert len(set(data.groups)) == 61
    assert (pd.Series(data.groups).value_counts() == 8).all()
    assert sum(not events for events in data.y) == 118
    assert "ODbL" in data.licence and "HongminWu/HIRO_SA_DATA" in data.licence
    assert "ODbL" in data.DESCR and data.description == data.DESCR
    assert data.sampling_rate == 200.0
    assert data.feature_names == list(FT_CHANNELS)
    for row, (frame, events) in enumerate(zip(data.X, data.y)):
        assert list(frame.columns) == list(FT_CHANNELS)
        assert frame.index.name == "time"
        np.testing.assert_array_equal(
            frame.index.to_numpy(), np.arange(len(frame)) / 200.0
        )
        crop = crops_csv.iloc[row]
        assert abs(frame.index[-1] - (crop.end - crop.start)) < 0.011
        trial_events = events_csv[events_csv.trial == crop.trial]
        inside = trial_events[
            (trial_events.time >= crop.start) & (trial_events.time < crop.end)
        ]
        assert sorted(lab for lab, _ in events) == sorted(inside.label)
        offset = data.crops.offset.iloc[row]
        assert 0.0 <= offset - crop.start < 0.005 + 1e-9
        for label, time in events:
            assert 1.0 <= time <= frame.index[-1] - 1.0  # >= 1.5 s by protocol
            assert np.isclose(inside.time[inside.label == label] - offset, time).any()
        assert np.isfinite(frame.to_numpy()).all()
    # the protocol's grouped CV keeps every trial on one side
    for train, test in GroupKFold(n_splits=5).split(data.X, groups=data.groups):
        assert not set(data.groups[train]) & set(data.groups[test])


def test_hiro_options_on_real_folder(hiro):
    folder, data = hiro
    X, y = load_hiro_snap_assembly(folder, return_X_y=True)
    assert y == data.y and all(a.equals(b) for a, b in zip(X, data.X))
    with pytest.warns(UserWarning, match="no pose columns"):
        posed = load_hiro_snap_assembly(str(folder), pose=True)
    assert list(posed.X[0].columns) == list(FT_CHANNELS) + [
        "px",
        "py",
        "pz",
        "roll",
        "pitch",
        "yaw",
    ]
    np.testing.assert_array_equal(
        posed.X[0].loc[:, list(FT_CHANNELS)].to_numpy(), data.X[0].to_numpy()
    )


def _write_fake_folder(root: Path, with_trial: bool = True) -> Path:
    root.mkdir(parents=True, exist_ok=True)
    (root / "trials").mkdir(exist_ok=True)
    (root / "README.md").write_text("Fake HIRO data. Licence: ODbL 1.0.\n")
    pd.DataFrame(
        {
            "trial": ["T1"],
            "outcome": ["success"],
            "duration_s": [4.0],
            "n_samples": [801],
        }
    ).to_csv(root / "trials.csv", index=False)
    pd.DataFrame(
        {
            "trial": ["T1", "T1"],
            "label": ["rotation_start", "mating_start"],
            "time": [1.5, 3.0],
        }
    ).to_csv(root / "events.csv", index=False)
    pd.DataFrame(
        {
            "crop": ["T1#0", "T1#1"],
            "trial": ["T1", "T1"],
            "start": [0.002, 2.0],
            "end": [2.5, 4.0],
        }
    ).to_csv(root / "crops.csv", index=False)
    if with_trial:
        time = np.round(np.arange(801) * 0.005, 3)
        frame = pd.DataFrame({"time": time})
        for k, name in enumerate(FT_CHANNELS):
            frame[name] = np.sin(time + k)
        with gzip.open(root / "trials" / "T1.csv.gz", "wt") as handle:
            frame.to_csv(handle, index=False)
    return root


def test_hiro_loader_on_fake_folder(tmp_path, monkeypatch):
    folder = _write_fake_folder(tmp_path / "hiro")
    monkeypatch.setenv("SKSHAPELET_HIRO_DIR", str(folder))
    data = load_hiro_snap_assembly()
    assert [len(frame) for frame in data.X] == [499, 400]  # start <= t < end
    assert data.crops.offset.tolist() == [0.005, 2.0]
    # times relative to the crop's first sample
    assert data.y == [[("rotation_start", 1.495)], [("mating_start", 1.0)]]
    np.testing.assert_allclose(
        data.X[0].iloc[0].to_numpy(), np.sin(0.005 + np.arange(6))
    )
    assert list(data.groups) == ["T1", "T1"]
    assert data.crops.n_events.tolist() == [1, 1]
    assert data.crops.outcome.tolist() == ["success", "success"]


def test_hiro_loader_errors(tmp_path, monkeypatch):
    monkeypatch.delenv("SKSHAPELET_HIRO_DIR", raising=False)
    with pytest.raises(ValueError, match="SKSHAPELET_HIRO_DIR"):
        load_hiro_snap_assembly()
    with pytest.raises(FileNotFoundError, match="does not exist"):
        load_hiro_snap_assembly(tmp_path / "nowhere")
    incomplete = _write_fake_folder(tmp_path / "no_trial", with_trial=False)
    with pytest.raises(FileNotFoundError, match="T1.csv.gz"):
        load_hiro_snap_assembly(incomplete)
    (incomplete / "events.csv").unlink()
    with pytest.raises(FileNotFoundError, match="events.csv"):
        load_hiro_snap_assembly(incomplete)
    broken = _write_fake_folder(tmp_path / "broken")
    pd.DataFrame({"crop": ["T1#0"], "trial": ["T1"]}).to_csv(
        broken / "crops.csv", index=False
    )
    with pytest.raises(ValueError, match="start"):
        load_hiro_snap_assembly(broken)
