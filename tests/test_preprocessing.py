"""Tests of the preprocessing transformers (issue 5, thesis §3.3.1).

Episodes are synthesised here from known payloads, poses and contact forces, so
every check compares against an analytic answer. Naive per-sample loops with a
hand-written quaternion formula are the reference twins of the kernels.
"""

import numpy as np
import pandas as pd
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy import signal
from scipy.spatial.transform import Rotation
from sklearn import config_context
from sklearn.base import clone
from sklearn.exceptions import NotFittedError
from sklearn.pipeline import make_pipeline
from sklearn.utils._param_validation import InvalidParameterError

from skshapelet.core._config import FT_CHANNELS, POS_CHANNELS, QUAT_CHANNELS
from skshapelet.detect._online import OnlineStepError
from skshapelet.preprocessing._kinematics import (
    calibrate_payload,
    continuous_quaternions,
    gravity_in_sensor_frame,
    gravity_wrench,
    rotate_wrench,
    task_frame_rotation,
)
from skshapelet.preprocessing._resample import (
    CausalDecimator,
    causal_decimation_taps,
    rational_ratio,
)
from skshapelet.preprocessing._transformers import (
    Downsampler,
    GravityCompensator,
    TaskFrameTransformer,
)

FT = list(FT_CHANNELS)
QUAT = list(QUAT_CHANNELS)
POS = list(POS_CHANNELS)
RAW = FT + QUAT + POS
G = np.array([0.0, 0.0, -9.81])
MASS, COM = 1.35, np.array([0.004, -0.012, 0.083])
BIAS = np.array([1.2, -0.7, 3.1, 0.05, -0.08, 0.02])


# ------------------------------------------------------------- naive twins


def naive_matrix(q):
    """Rotation matrix of a scalar-last unit quaternion, written out by hand."""
    x, y, z, w = np.asarray(q) / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def naive_gravity_wrench(quat, mass, com, gravity=G):
    out = np.empty((len(quat), 6))
    for k, q in enumerate(quat):
        g_s = naive_matrix(q).T @ gravity
        f = mass * g_s
        c = com
        tau = np.array([c[1] * f[2] - c[2] * f[1],
                        c[2] * f[0] - c[0] * f[2],
                        c[0] * f[1] - c[1] * f[0]])
        out[k] = np.concatenate([f, tau])
    return out


def naive_task_rotation(v_s, v_e):
    x = np.array([v_e[0] - v_s[0], v_e[1] - v_s[1], 0.0])
    x /= np.sqrt(x @ x)
    z = np.array([0.0, 0.0, -1.0])
    y = np.cross(z, x)
    y /= np.sqrt(y @ y)
    return np.array([x, y, z])


def naive_rotate(quat, wrench, T):
    out = np.empty_like(wrench)
    for k in range(len(quat)):
        M = T @ naive_matrix(quat[k])
        out[k, :3] = M @ wrench[k, :3]
        out[k, 3:] = M @ wrench[k, 3:]
    return out


# --------------------------------------------------------- synthetic data


def frame(values, columns, rate=500.0, t0=0.0):
    t = t0 + np.arange(len(values)) / rate
    return pd.DataFrame(values, columns=columns, index=pd.Index(t, name="time"))


def static_episodes(n_episodes, n_samples, *, seed, noise=(0.0, 0.0),
                    contact_after=None, rate=500.0):
    """Episodes each held in one random static pose, payload + bias + noise.

    After ``contact_after`` seconds a large contact wrench is added, which a
    calibration restricted to the first 0.5 s must ignore.
    """
    rng = np.random.default_rng(seed)
    quats = Rotation.random(n_episodes, random_state=seed).as_quat()
    episodes = []
    for q in quats:
        quat = np.tile(q, (n_samples, 1))
        ft = gravity_wrench(gravity_in_sensor_frame(quat, G), MASS, MASS * COM)
        ft = ft + BIAS
        ft[:, :3] += rng.normal(0, noise[0], (n_samples, 3))
        ft[:, 3:] += rng.normal(0, noise[1], (n_samples, 3))
        if contact_after is not None:
            t = np.arange(n_samples) / rate
            ft[t >= contact_after] += [5.0, -3.0, 20.0, 0.4, 0.9, -0.3]
        episodes.append(frame(np.hstack([ft, quat]), FT + QUAT, rate))
    return episodes


def wiping_episode(seed, *, rate=500.0, duration=4.0):
    """A raw wiping episode with a known contact wrench in the task frame.

    Returns the DataFrame and a function giving the task-frame contact wrench
    at any times.
    """
    rng = np.random.default_rng(seed)
    t = np.arange(int(duration * rate)) / rate
    base = Rotation.random(random_state=seed)
    axis = rng.normal(size=3)
    wobble = Rotation.from_rotvec(np.outer(0.1 * np.sin(2 * np.pi * 0.3 * t),
                                           axis / np.linalg.norm(axis)))
    rot = base * wobble
    quat = rot.as_quat()
    angle = rng.uniform(0, 2 * np.pi)
    direction = np.array([np.cos(angle), np.sin(angle), rng.uniform(-0.1, 0.1)])
    start = rng.uniform(-0.5, 0.5, 3)
    pos = start + np.outer(0.4 * t / t[-1], direction)
    amp = rng.uniform(0.5, 1.5, 6) * [3.0, 1.0, 10.0, 0.2, 0.5, 0.1]

    def contact(times):  # smooth, contact-free in the first 0.5 s
        envelope = np.exp(-(((times - 2.2) / 0.4) ** 2))
        wave = 1 + 0.3 * np.sin(2 * np.pi * 0.7 * times)
        return (envelope * wave)[:, None] * amp

    T = naive_task_rotation(pos[0], pos[-1])
    M = rot.as_matrix().transpose(0, 2, 1) @ T.T  # task -> sensor
    w_task = contact(t)
    ft = np.hstack([np.einsum("nij,nj->ni", M, w_task[:, :3]),
                    np.einsum("nij,nj->ni", M, w_task[:, 3:])])
    ft += naive_gravity_wrench(quat, MASS, COM) + BIAS
    return frame(np.hstack([ft, quat, pos]), RAW, rate), contact


# ---------------------------------------------------------- kernel twins


@pytest.mark.parametrize("seed", range(5))
def test_gravity_wrench_matches_naive(seed):
    rng = np.random.default_rng(seed)
    quat = rng.normal(size=(30, 4))  # non-unit on purpose
    mass, com = rng.uniform(0.1, 3), rng.normal(0, 0.1, 3)
    g_s = gravity_in_sensor_frame(quat, G)
    np.testing.assert_allclose(gravity_wrench(g_s, mass, mass * com),
                               naive_gravity_wrench(quat, mass, com), atol=1e-12)


@pytest.mark.parametrize("seed", range(5))
def test_rotate_wrench_matches_naive(seed):
    rng = np.random.default_rng(seed)
    quat = rng.normal(size=(30, 4))
    wrench = rng.normal(size=(30, 6))
    v_s, v_e = rng.normal(size=3), rng.normal(size=3)
    T = task_frame_rotation(v_e - v_s)
    np.testing.assert_allclose(T, naive_task_rotation(v_s, v_e), atol=1e-15)
    assert np.isclose(np.linalg.det(T), 1.0)
    np.testing.assert_allclose(rotate_wrench(quat, wrench, T),
                               naive_rotate(quat, wrench, T), atol=1e-12)


def test_continuous_quaternions_removes_sign_flips():
    q = Rotation.from_rotvec(np.outer(np.linspace(0, 1, 20), [0, 0, 1])).as_quat()
    flipped = q * np.where(np.arange(20) % 3 == 0, -1.0, 1.0)[:, None]
    np.testing.assert_allclose(continuous_quaternions(flipped), q * -1.0)


@given(st.floats(min_value=1.0, max_value=2000.0),
       st.floats(min_value=1.0, max_value=2000.0))
def test_rational_ratio_is_close_and_small(source, target):
    try:
        up, down = rational_ratio(source, target, 1000)
    except ValueError:
        return
    assert 1 <= down <= 1000 and up >= 1
    assert abs(up / down - target / source) <= 1e-4 * target / source


def test_rational_ratio_rejects_unrepresentable():
    assert rational_ratio(500.0, 25.0, 1000) == (1, 20)
    with pytest.raises(ValueError, match="rational"):
        rational_ratio(1000.0, np.pi, 10)


# --------------------------------------------------- GravityCompensator


def test_known_payload_is_removed_exactly():
    quat = Rotation.random(500, random_state=1).as_quat()
    ft = naive_gravity_wrench(quat, MASS, COM) + BIAS
    pos = np.random.default_rng(1).normal(size=(500, 3))
    df = frame(np.hstack([ft, quat, pos]), RAW)
    comp = GravityCompensator(MASS, COM, bias=BIAS).fit([df])
    out = comp.transform([df])[0]
    assert isinstance(out, pd.DataFrame)
    assert list(out.columns) == RAW
    assert np.abs(out[FT].to_numpy()).max() < 1e-9
    np.testing.assert_array_equal(out[QUAT + POS].to_numpy(), df[QUAT + POS])
    np.testing.assert_array_equal(out.index, df.index)
    assert comp.n_calibration_samples_ == 0 and np.isnan(comp.residual_).all()


def test_known_payload_without_bias_leaves_the_bias():
    quat = Rotation.random(50, random_state=2).as_quat()
    ft = naive_gravity_wrench(quat, MASS, COM) + BIAS
    df = frame(np.hstack([ft, quat]), FT + QUAT)
    out = GravityCompensator(MASS, COM).fit_transform([df])[0]
    np.testing.assert_allclose(out[FT].to_numpy(), np.tile(BIAS, (50, 1)),
                               atol=1e-9)


def test_calibration_exact_without_noise():
    episodes = static_episodes(6, 300, seed=3, contact_after=0.5)
    comp = GravityCompensator().fit(episodes)
    assert comp.mass_ == pytest.approx(MASS, rel=1e-10)
    np.testing.assert_allclose(comp.center_of_mass_, COM, atol=1e-10)
    np.testing.assert_allclose(comp.bias_, BIAS, atol=1e-9)
    assert comp.residual_.max() < 1e-9
    assert comp.n_calibration_samples_ == 6 * 250
    out = comp.transform(episodes)
    for o in out:
        np.testing.assert_allclose(o[FT].to_numpy()[:250], 0, atol=1e-9)
        np.testing.assert_allclose(o[FT].to_numpy()[250:],
                                   np.tile([5.0, -3.0, 20.0, 0.4, 0.9, -0.3],
                                           (50, 1)), atol=1e-9)


def test_calibration_recovers_payload_from_noisy_samples():
    episodes = static_episodes(60, 300, seed=4, noise=(0.1, 0.01),
                               contact_after=0.5)
    comp = GravityCompensator().fit(episodes)
    assert comp.mass_ == pytest.approx(MASS, rel=0.01)
    assert np.linalg.norm(comp.center_of_mass_ - COM) < 2e-3
    bias_error = np.abs(comp.bias_ - BIAS)
    assert bias_error[:3].max() < 0.02 and bias_error[3:].max() < 2e-3, bias_error
    np.testing.assert_allclose(comp.residual_, [0.1, 0.01], rtol=0.05)


def test_calibration_column_selects_samples_and_is_dropped():
    episodes = []
    for df in static_episodes(8, 200, seed=5, contact_after=0.2):
        df = df.copy()
        df["quiet"] = df.index < 0.2
        episodes.append(df)
    comp = GravityCompensator(calibration_column="quiet").fit(episodes)
    assert comp.mass_ == pytest.approx(MASS, rel=1e-9)
    assert comp.n_calibration_samples_ == 8 * 100
    assert "quiet" not in comp.get_feature_names_out()
    assert list(comp.transform(episodes)[0].columns) == FT + QUAT
    with pytest.raises(ValueError, match="calibration column 'still'"):
        GravityCompensator(calibration_column="still").fit(episodes)
    none = [df.assign(quiet=False) for df in episodes]
    with pytest.raises(ValueError, match="no calibration samples"):
        GravityCompensator(calibration_column="quiet").fit(none)


def test_known_mass_estimates_center_of_mass():
    episodes = static_episodes(5, 300, seed=6)
    comp = GravityCompensator(mass=MASS).fit(episodes)
    np.testing.assert_allclose(comp.center_of_mass_, COM, atol=1e-10)
    np.testing.assert_allclose(comp.bias_, BIAS, atol=1e-9)


@pytest.mark.parametrize("seed", range(3))
def test_calibrate_payload_kernel(seed):
    quat = Rotation.random(40, random_state=seed).as_quat()
    g_s = gravity_in_sensor_frame(quat, G)
    wrench = naive_gravity_wrench(quat, MASS, COM) + BIAS
    for known in ({}, {"mass": MASS}, {"center_of_mass": COM}, {"bias": BIAS}):
        cal = calibrate_payload(g_s, wrench, **known)
        assert cal.mass == pytest.approx(MASS, rel=1e-12)
        np.testing.assert_allclose(cal.center_of_mass, COM, atol=1e-12)
        np.testing.assert_allclose(cal.bias, BIAS, atol=1e-12)
        assert cal.residual.max() < 1e-12 and cal.pose_spread > 0.3
    with pytest.raises(ValueError, match="do not identify"):
        calibrate_payload(g_s[:1].repeat(40, 0), wrench[:1].repeat(40, 0))


def _single_pose(n_episodes, quat_of):
    episodes = []
    for i in range(n_episodes):
        quat = np.tile(quat_of(i), (300, 1))
        ft = naive_gravity_wrench(quat, MASS, COM) + BIAS
        ft += np.random.default_rng(i).normal(0, 1e-3, ft.shape)
        episodes.append(frame(np.hstack([ft, quat]), FT + QUAT))
    return episodes


def test_rank_deficient_poses_raise():
    one = Rotation.random(random_state=7).as_quat()
    with pytest.raises(ValueError, match="do not identify the payload"):
        GravityCompensator().fit(_single_pose(5, lambda i: one))
    # rotations about the vertical do not change gravity in the sensor frame
    yaw = lambda i: (Rotation.from_euler("z", 40 * i, degrees=True)  # noqa: E731
                     * Rotation.from_euler("x", 30, degrees=True)).as_quat()
    with pytest.raises(ValueError, match="do not identify the payload"):
        GravityCompensator().fit(_single_pose(6, yaw))
    # two orientations identify the mass but not the centre of mass
    two = Rotation.random(2, random_state=8).as_quat()
    with pytest.raises(ValueError, match="do not identify the payload"):
        GravityCompensator().fit(_single_pose(4, lambda i: two[i % 2]))
    # ... unless the bias is known
    comp = GravityCompensator(bias=BIAS).fit(_single_pose(4, lambda i: two[i % 2]))
    assert comp.mass_ == pytest.approx(MASS, rel=1e-3)
    # a single pose is enough to estimate only the bias of a known payload
    comp = GravityCompensator(MASS, COM, bias="estimate").fit(
        _single_pose(2, lambda i: one))
    np.testing.assert_allclose(comp.bias_, BIAS, atol=1e-3)


def test_wrong_quaternion_convention_is_reported():
    episodes = static_episodes(6, 300, seed=9)
    with pytest.raises(ValueError, match="not positive"):
        GravityCompensator(gravity=(0, 0, 9.81)).fit(episodes)


def test_missing_orientation_columns_raise():
    df = frame(np.zeros((10, 6)), FT)
    for est in (GravityCompensator(), TaskFrameTransformer()):
        with pytest.raises(ValueError, match=r"episode 0 has no orientation "
                                             r"columns \['qx', 'qy', 'qz', 'qw'\]"):
            est.fit([df])
    with pytest.raises(ValueError, match="pass channels="):
        GravityCompensator().fit([np.zeros((10, 13))])


def test_zero_quaternion_names_the_episode():
    episodes = static_episodes(4, 300, seed=10)
    bad = episodes[2].copy()
    bad.iloc[7, 6:10] = 0.0
    episodes[2] = bad
    with pytest.raises(ValueError, match="episode 2: .*zero norm at sample 7"):
        GravityCompensator(MASS, COM).fit(episodes).transform(episodes)


def test_numpy_input_with_channel_names():
    episodes = static_episodes(5, 300, seed=11)
    arrays = np.stack([df.to_numpy() for df in episodes])
    comp = GravityCompensator(channels=FT + QUAT, sampling_rate=500.0)
    out = comp.fit_transform(arrays)
    assert isinstance(out, np.ndarray) and out.shape == arrays.shape
    assert comp.mass_ == pytest.approx(MASS, rel=1e-9)
    np.testing.assert_allclose(out[:, :, :6], 0, atol=1e-9)


# ------------------------------------------------- TaskFrameTransformer


@pytest.mark.parametrize("seed", range(4))
def test_task_frame_force_comes_back_exactly(seed):
    rng = np.random.default_rng(seed)
    n = 100
    quat = Rotation.random(n, random_state=seed).as_quat()
    v_s, v_e = rng.normal(size=3), rng.normal(size=3)
    pos = v_s + np.outer(np.linspace(0, 1, n), v_e - v_s)
    T = naive_task_rotation(v_s, v_e)
    w_task = rng.normal(size=(n, 6))
    w_sensor = np.empty_like(w_task)
    for k in range(n):  # F_S = R(q)^T T^T F_A
        M = naive_matrix(quat[k]).T @ T.T
        w_sensor[k] = np.concatenate([M @ w_task[k, :3], M @ w_task[k, 3:]])
    df = frame(np.hstack([w_sensor, quat, pos]), RAW)
    out = TaskFrameTransformer().fit_transform([df])[0]
    assert list(out.columns) == FT
    np.testing.assert_allclose(out.to_numpy(), w_task, atol=1e-12)
    # the same with a fixed direction or explicit start/end, without positions
    no_pos = [df[FT + QUAT]]
    for est in (TaskFrameTransformer(direction=v_e - v_s),
                TaskFrameTransformer(direction=(v_e - v_s)[:2]),
                TaskFrameTransformer(start=v_s, end=v_e),
                TaskFrameTransformer(start=[v_s], end=[v_e])):
        np.testing.assert_allclose(est.fit_transform(no_pos)[0].to_numpy(),
                                   w_task, atol=1e-12)


def test_task_frame_keep_pose_and_feature_names():
    df, _ = wiping_episode(0, duration=1.0)
    est = TaskFrameTransformer(keep_pose=True).fit([df])
    assert list(est.get_feature_names_out()) == RAW
    out = est.transform([df])[0]
    np.testing.assert_array_equal(out[QUAT + POS].to_numpy(), df[QUAT + POS])
    assert list(TaskFrameTransformer().fit([df]).get_feature_names_out()) == FT


def test_task_frame_errors():
    df, _ = wiping_episode(1, duration=4.0)
    still = df.copy()
    still[POS] = still[POS].iloc[0].to_numpy()
    with pytest.raises(ValueError, match="episode 1: the tool motion .* is 0 m in "
                                         "the table plane"):
        TaskFrameTransformer().fit_transform([df, still])
    vertical = df.copy()
    vertical["pz"] += np.linspace(0, 1, len(df))
    vertical[["px", "py"]] = vertical[["px", "py"]].iloc[0].to_numpy()
    with pytest.raises(ValueError, match="episode 0: the tool motion"):
        TaskFrameTransformer().fit_transform([vertical])
    with pytest.raises(ValueError, match=r"episode 0 has no position columns "
                                         r"\['px', 'py', 'pz'\]"):
        TaskFrameTransformer().fit([df[FT + QUAT]])
    with pytest.raises(ValueError, match="direction has no component"):
        TaskFrameTransformer(direction=(0, 0, 1)).fit([df])
    with pytest.raises(ValueError, match="both start and end"):
        TaskFrameTransformer(start=(0, 0, 0)).fit([df])
    with pytest.raises(ValueError, match="not both"):
        TaskFrameTransformer((1, 0), start=(0, 0, 0), end=(1, 0, 0)).fit([df])
    est = TaskFrameTransformer(start=[(0, 0, 0)] * 2, end=[(1, 0, 0)] * 2)
    with pytest.raises(ValueError, match="hold 2 episodes but X has 1"):
        est.fit([df, df]).transform([df])


def test_task_frame_stream_with_the_plan_equals_transform():
    df, _ = wiping_episode(2, duration=3.0)
    est = TaskFrameTransformer().fit([df])
    expected = est.transform([df])[0].to_numpy()
    pos = df[POS].to_numpy()
    est.reset_stream(start=pos[0], end=pos[-1])
    values, times = df.to_numpy(), df.index.to_numpy()
    rows = [est.stream_transform(values[k:k + 9], times[k:k + 9])
            for k in range(0, len(df), 9)]
    np.testing.assert_array_equal(np.concatenate(rows), expected)


def test_task_frame_running_direction():
    df, _ = wiping_episode(3, duration=3.0)
    est = TaskFrameTransformer(direction="running").fit([df])
    out = est.transform([df])[0].to_numpy()
    # at the end the motion so far is the whole wipe: the 'auto' rotation
    auto = TaskFrameTransformer().fit_transform([df])[0].to_numpy()
    np.testing.assert_allclose(out[-1], auto[-1], atol=1e-9)
    # before the tool has moved min_displacement, world +x is the direction
    pos = df[POS].to_numpy()
    still = np.hypot(*(pos[:, :2] - pos[0, :2]).T) <= est.min_displacement
    fixed = TaskFrameTransformer(direction=(1.0, 0.0)).fit_transform([df])[0]
    np.testing.assert_allclose(out[still], fixed.to_numpy()[still], atol=1e-12)
    est.reset_stream()
    rows = [est.stream_transform(df.to_numpy()[k:k + 1], None)
            for k in range(len(df))]
    np.testing.assert_array_equal(np.concatenate(rows), out)
    with pytest.raises(ValueError, match="not both"):
        TaskFrameTransformer("running", start=(0, 0, 0), end=(1, 0, 0)).fit([df])


def test_task_frame_stream_errors():
    df, _ = wiping_episode(1, duration=2.0)
    est = TaskFrameTransformer().fit([df])
    with pytest.raises(OnlineStepError, match="LAST tool positions"):
        est.reset_stream()
    with pytest.raises(ValueError, match="start must be 3 finite numbers"):
        est.reset_stream(start=(0, 0), end=(1, 0, 0))
    with pytest.raises(ValueError, match="end - start is 0 m"):
        est.reset_stream(start=(0, 0, 0), end=(0, 0, 1))
    fixed = TaskFrameTransformer(direction=(1.0, 0.0)).fit([df])
    with pytest.raises(ValueError, match="a fixed direction and needs no plan"):
        fixed.reset_stream(start=(0, 0, 0), end=(1, 0, 0))


# --------------------------------------------------------- Downsampler


def _sine_fit(t, x, freq):
    A = np.column_stack([np.sin(2 * np.pi * freq * t), np.cos(2 * np.pi * freq * t),
                         np.ones_like(t)])
    coef, *_ = np.linalg.lstsq(A, x, rcond=None)
    return np.hypot(coef[0], coef[1]), np.arctan2(coef[1], coef[0]), x - A @ coef


@pytest.mark.parametrize("method", ["decimate", "poly"])
def test_downsampler_keeps_1hz_removes_60hz(method):
    t = np.arange(5000) / 500.0
    x = 2.0 * np.sin(2 * np.pi * t) + 1.0 * np.sin(2 * np.pi * 60 * t) + 5.0
    df = pd.DataFrame({"fx": x}, index=t)
    out = Downsampler(25.0, method=method).fit_transform([df])[0]
    assert len(out) == 250
    np.testing.assert_allclose(out.index, np.arange(250) / 25.0, atol=1e-12)
    inner = slice(25, -25)  # one second away from the edges
    amp, phase, rest = _sine_fit(out.index[inner], out["fx"].to_numpy()[inner], 1.0)
    assert abs(amp - 2.0) / 2.0 < 0.03
    assert abs(phase) < 1e-3  # zero phase: no delay
    assert np.sqrt(np.mean(rest**2)) < 0.01  # the 60 Hz tone (rms 0.71) is gone


def test_downsampler_non_integer_ratio():
    t = 3.2 + np.arange(2000) / 200.0
    x = np.column_stack([np.sin(2 * np.pi * t), np.cos(2 * np.pi * 2 * t)])
    df = pd.DataFrame(x, columns=["fx", "fy"], index=t)
    for method in ("decimate", "poly"):
        out = Downsampler(30.0, method=method).fit_transform([df])[0]
        assert len(out) == 300  # ceil(2000 * 3 / 20)
        np.testing.assert_allclose(out.index, 3.2 + np.arange(300) / 30.0,
                                   atol=1e-12)
        inner = slice(30, -30)
        expected = np.column_stack([np.sin(2 * np.pi * out.index),
                                    np.cos(2 * np.pi * 2 * out.index)])
        np.testing.assert_allclose(out.to_numpy()[inner], expected[inner],
                                   atol=0.02)


def test_downsampler_upsamples_too():
    t = np.arange(100) / 25.0
    df = pd.DataFrame({"fx": np.sin(2 * np.pi * 0.5 * t)}, index=t)
    out = Downsampler(100.0).fit_transform([df])[0]
    assert len(out) == 400
    np.testing.assert_allclose(out.index, np.arange(400) / 100.0, atol=1e-12)
    np.testing.assert_allclose(out["fx"].to_numpy()[40:-40],
                               np.sin(2 * np.pi * 0.5 * out.index[40:-40]),
                               atol=0.01)


def test_downsampler_time_index_and_kinds():
    x = np.random.default_rng(0).normal(size=(3, 1000, 6))
    out3d = Downsampler(25.0, source_rate=500.0).fit_transform(x)
    assert isinstance(out3d, np.ndarray) and out3d.shape == (3, 50, 6)
    ragged = [x[0], x[1, :730]]
    out = Downsampler(25.0, source_rate=500.0).fit_transform(ragged)
    assert isinstance(out, list) and [o.shape for o in out] == [(50, 6), (37, 6)]
    frames = [frame(x[0], FT, 500.0, t0=10.0), frame(x[1, :730], FT, 500.0)]
    est = Downsampler(25.0).fit(frames)
    out = est.transform(frames)
    assert all(isinstance(o, pd.DataFrame) for o in out)
    np.testing.assert_allclose(out[0].index, 10.0 + np.arange(50) / 25.0)
    np.testing.assert_allclose(out[1].index, np.arange(37) / 25.0)
    assert out[0].index.name == "time" and list(out[0].columns) == FT
    # a given source_rate must agree with the index
    with pytest.raises(ValueError, match="episode 0 is not sampled regularly at "
                                         "200 Hz"):
        Downsampler(25.0, source_rate=200.0).fit(frames)
    with pytest.raises(ValueError, match="give source_rate"):
        Downsampler(25.0).fit(x)


def test_downsampler_irregular_index():
    t = np.arange(1000) / 500.0
    jitter = t + np.random.default_rng(1).uniform(-1e-4, 1e-4, 1000)  # 5 % jitter
    gap = np.delete(t, 400)
    x = np.sin(2 * np.pi * t)[:, None]
    good = pd.DataFrame(x, index=jitter, columns=["fx"])
    bad = pd.DataFrame(np.delete(x, 400, axis=0), index=gap, columns=["fx"])
    assert len(Downsampler().fit_transform([good])[0]) == 50
    with pytest.raises(ValueError, match="episode 1 is not sampled regularly.*"
                                         "step before sample 400"):
        Downsampler().fit([good, bad])
    out = Downsampler(irregular="interpolate").fit_transform([good, bad])
    np.testing.assert_allclose(out[1]["fx"].to_numpy()[5:-5],
                               np.sin(2 * np.pi * out[1].index[5:-5]), atol=0.02)


# ------------------------------------------------ Downsampler(causal=True)


def _chunks(n, rng, max_size):
    """Random split points of n samples into chunks of 1..max_size."""
    pos, out = 0, []
    while pos < n:
        k = int(rng.integers(1, max_size + 1))
        out.append(slice(pos, pos + k))
        pos += k
    return out


def test_causal_taps_are_a_linear_phase_lowpass():
    taps = causal_decimation_taps(20)
    assert len(taps) == 121 and np.allclose(taps, taps[::-1])
    assert taps.sum() == pytest.approx(1.0, abs=1e-12)
    _, h = signal.freqz(taps, worN=[1.0, 12.5, 20.0, 100.0], fs=500.0)
    gain = 20 * np.log10(np.abs(h))
    assert gain[0] > -0.1 and -16 < gain[1] < -12 and gain[2] < -60
    assert gain[3] < -60
    np.testing.assert_array_equal(causal_decimation_taps(1), [1.0])
    with pytest.raises(ValueError, match="at least 1"):
        causal_decimation_taps(0)
    with pytest.raises(ValueError, match="odd"):
        causal_decimation_taps(4, numtaps=10)


def test_causal_decimator_output_is_the_fir_at_every_factor_th_sample():
    rng = np.random.default_rng(3)
    x = rng.normal(size=(400, 3))
    t = np.arange(400) / 500.0
    dec = CausalDecimator(8, 500.0)
    out, out_t = dec.process(x, t)
    # naive twin: the FIR on the signal extended backwards by its first sample
    ext = np.vstack([np.repeat(x[:1], len(dec.taps) - 1, axis=0), x])
    expected = np.array([[dec.taps @ ext[j:j + len(dec.taps), c][::-1]
                          for c in range(3)] for j in range(0, 400, 8)])
    np.testing.assert_allclose(out, expected, rtol=0, atol=1e-12)
    np.testing.assert_allclose(out_t, t[::8] - (len(dec.taps) - 1) / 2 / 500.0)
    assert dec.group_delay == pytest.approx(24 / 500.0)


@pytest.mark.parametrize("seed", range(6))
def test_causal_decimator_any_chunking_is_bitwise_one_call(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(50, 3000))
    t = np.cumsum(rng.uniform(0.0019, 0.0021, n))
    if seed % 2:                               # a gap restarts the filter
        t[n // 3:] += 0.4
    x = rng.normal(size=(n, 4)) * 10
    dec = CausalDecimator(20, 500.0, gap_tolerance=0.12)
    ref_v, ref_t = dec.process(x, t)
    dec.reset()
    parts = []
    for sl in _chunks(n, rng, 1 if seed == 0 else 150):
        due = dec.next_outputs(t[sl])
        parts.append(dec.process(x[sl], t[sl]))
        assert len(due) == len(parts[-1][1])
        np.testing.assert_array_equal(parts[-1][1], t[sl][due] - dec.group_delay)
    np.testing.assert_array_equal(np.concatenate([p[0] for p in parts]), ref_v)
    np.testing.assert_array_equal(np.concatenate([p[1] for p in parts]), ref_t)


def test_causal_decimator_restarts_at_gaps():
    t = np.concatenate([np.arange(30), 100 + np.arange(30)]) / 500.0
    x = np.concatenate([np.zeros((30, 1)), np.ones((30, 1))])
    out, out_t = CausalDecimator(4, 500.0, gap_tolerance=0.1).process(x, t)
    # the segment after the gap starts at rest at 1, not with a step from 0
    assert len(out) == 8 + 8 and np.all(out[8:] == pytest.approx(1.0, abs=1e-12))
    assert out_t[8] == pytest.approx(t[30] - 12 / 500.0)   # 25 taps


def test_downsampler_causal_batch_equals_stream_and_keeps_shapes():
    rng = np.random.default_rng(0)
    t = np.arange(5000) / 500.0
    x = np.column_stack([2.0 * np.sin(2 * np.pi * t) + np.sin(2 * np.pi * 60 * t),
                         rng.normal(size=5000)])
    df = pd.DataFrame(x, columns=["fx", "fy"], index=t)
    est = Downsampler(25.0, causal=True).fit([df])
    assert (est.factor_, est.source_rate_) == (20, 500.0)
    assert est.group_delay_ == pytest.approx(0.12)
    out = est.transform([df])[0]
    assert len(out) == 250
    np.testing.assert_allclose(out.index, np.arange(250) / 25.0 - 0.12, atol=1e-12)
    # the output time convention keeps the 1 Hz sine in phase, the 60 Hz is gone
    inner = slice(25, None)
    amp, phase, rest = _sine_fit(out.index[inner], out["fx"].to_numpy()[inner], 1.0)
    assert abs(amp - 2.0) / 2.0 < 0.03 and abs(phase) < 1e-3
    assert np.sqrt(np.mean(rest**2)) < 0.01
    for max_size in (1, 37, 5000):
        est.reset_stream()
        parts = [est.stream_transform(x[sl], t[sl])
                 for sl in _chunks(5000, rng, max_size)]
        np.testing.assert_array_equal(np.concatenate([p[0] for p in parts]),
                                      out.to_numpy())
        np.testing.assert_array_equal(np.concatenate([p[1] for p in parts]),
                                      out.index.to_numpy())


def test_downsampler_causal_quaternions_stream_like_batch():
    t = np.arange(1000) / 500.0
    rot = Rotation.from_rotvec(np.outer(np.sin(2 * np.pi * 0.5 * t), [0.3, 0.2, 1]))
    quat = rot.as_quat() * np.where(np.arange(1000) % 7 == 0, -1, 1)[:, None]
    df = pd.DataFrame(np.hstack([np.zeros((1000, 6)), quat]), columns=FT + QUAT,
                      index=t)
    est = Downsampler(causal=True).fit([df])
    out = est.transform([df])[0]
    np.testing.assert_allclose(np.linalg.norm(out[QUAT].to_numpy(), axis=1), 1.0)
    est.reset_stream()
    parts = [est.stream_transform(df.to_numpy()[i:i + 3], t[i:i + 3])[0]
             for i in range(0, 1000, 3)]
    np.testing.assert_array_equal(np.concatenate(parts), out.to_numpy())


def test_downsampler_causal_errors():
    t = np.arange(600) / 200.0
    df = pd.DataFrame({"fx": np.sin(t)}, index=t)
    with pytest.raises(ValueError, match="integer factor.*200 Hz / target_rate "
                                         "30 Hz = 6.66667"):
        Downsampler(30.0, causal=True).fit([df])
    with pytest.raises(ValueError, match="interpolate' cannot be combined"):
        Downsampler(causal=True, irregular="interpolate").fit([df])
    fast = pd.DataFrame({"fx": np.sin(t)}, index=t / 2.5)
    with pytest.raises(ValueError, match="episode 2 is sampled at 500 Hz"):
        Downsampler(25.0, causal=True).fit([df, df, fast])
    est = Downsampler(25.0, causal=True).fit([df])
    with pytest.raises(ValueError, match="episode 0 is sampled at 500 Hz .*not "
                                         "at the 200 Hz"):
        est.transform([fast])
    with pytest.raises(OnlineStepError, match="causal=False its zero-phase"):
        Downsampler().fit([df]).reset_stream()


def test_downsampler_too_short_episode():
    frames = [frame(np.ones((1000, 1)), ["fx"]), frame(np.ones((15, 1)), ["fx"])]
    with pytest.raises(ValueError, match="episode 1 is too short"):
        Downsampler(method="poly").fit_transform(frames)
    with pytest.raises(ValueError, match="episode 1 is too short for "
                                         "method='decimate'"):
        Downsampler().fit_transform([frames[0], frame(np.ones((25, 1)), ["fx"])])
    with pytest.raises(ValueError, match="episode 0 has a single sample"):
        Downsampler().fit([frame(np.ones((1, 1)), ["fx"])])


def test_downsampler_renormalises_quaternions():
    t = np.arange(1000) / 500.0
    rot = Rotation.from_rotvec(np.outer(np.sin(2 * np.pi * 0.5 * t), [0.3, 0.2, 1]))
    quat = rot.as_quat() * np.where(np.arange(1000) % 7 == 0, -1, 1)[:, None]
    df = pd.DataFrame(np.hstack([np.zeros((1000, 6)), quat]), columns=FT + QUAT,
                      index=t)
    out = Downsampler().fit_transform([df])[0]
    np.testing.assert_allclose(np.linalg.norm(out[QUAT].to_numpy(), axis=1), 1.0)
    expected = Rotation.from_rotvec(
        np.outer(np.sin(2 * np.pi * 0.5 * out.index), [0.3, 0.2, 1]))
    angle = (Rotation.from_quat(out[QUAT].to_numpy()) * expected.inv()).magnitude()
    assert angle[5:-5].max() < 5e-3  # the passband ripple of decimate


# ----------------------------------------------------------- sklearn API

ESTIMATORS = [GravityCompensator(MASS, tuple(COM)), TaskFrameTransformer(),
              Downsampler()]


@pytest.mark.parametrize("est", ESTIMATORS, ids=lambda e: type(e).__name__)
def test_params_clone_round_trip(est):
    params = est.get_params()
    twin = clone(est)
    assert twin.get_params() == params
    twin.set_params(channels=RAW)
    assert twin.get_params()["channels"] == RAW and est.channels is None
    assert type(est)(**params).get_params() == params


@pytest.mark.parametrize("est, bad", [
    (GravityCompensator(), {"mass": -1.0}),
    (GravityCompensator(), {"bias": "zero"}),
    (GravityCompensator(), {"calibration_duration": 0}),
    (GravityCompensator(), {"keep_pose": "yes"}),
    (TaskFrameTransformer(), {"direction": "north"}),
    (TaskFrameTransformer(), {"min_displacement": -1}),
    (Downsampler(), {"target_rate": 0}),
    (Downsampler(), {"method": "fft"}),
    (Downsampler(), {"irregular": "skip"}),
    (Downsampler(), {"max_denominator": 0.5}),
], ids=lambda p: str(p) if isinstance(p, dict) else type(p).__name__)
def test_invalid_parameters(est, bad):
    df, _ = wiping_episode(0, duration=1.0)
    with pytest.raises(InvalidParameterError):
        clone(est).set_params(**bad).fit([df])


def test_invalid_vector_parameters():
    df, _ = wiping_episode(0, duration=1.0)
    with pytest.raises(ValueError, match="center_of_mass must be 3"):
        GravityCompensator(1.0, (0, 0)).fit([df])
    with pytest.raises(ValueError, match="bias must be 6"):
        GravityCompensator(1.0, (0, 0, 0), bias=[1, 2]).fit([df])
    with pytest.raises(ValueError, match="zero vector"):
        GravityCompensator(1.0, (0, 0, 0), gravity=(0, 0, 0)).fit([df])


@pytest.mark.parametrize("est", ESTIMATORS, ids=lambda e: type(e).__name__)
def test_not_fitted(est):
    df, _ = wiping_episode(0, duration=1.0)
    with pytest.raises(NotFittedError):
        clone(est).transform([df])
    with pytest.raises(NotFittedError):
        clone(est).get_feature_names_out()


@pytest.mark.parametrize("est", ESTIMATORS, ids=lambda e: type(e).__name__)
def test_set_output_pandas_and_tags(est):
    df, _ = wiping_episode(0, duration=1.0)
    arrays = [df.to_numpy(), df.to_numpy()[:400]]
    kwargs = {"channels": RAW}
    kwargs.update({"source_rate": 500.0} if isinstance(est, Downsampler)
                  else {"sampling_rate": 500.0})
    est = clone(est).set_params(**kwargs)
    out = est.fit_transform(arrays)
    assert isinstance(out, list) and isinstance(out[0], np.ndarray)
    names = list(est.get_feature_names_out())
    assert out[0].shape[1] == len(names)
    assert est.set_output(transform="pandas") is est
    frames = est.transform(arrays)
    assert all(isinstance(f, pd.DataFrame) for f in frames)
    assert list(frames[0].columns) == names and frames[0].index.name == "time"
    np.testing.assert_array_equal(frames[0].to_numpy(), out[0])
    expected_rate = 25.0 if isinstance(est, Downsampler) else 500.0
    np.testing.assert_allclose(frames[1].index,
                               np.arange(len(frames[1])) / expected_rate)
    assert clone(est)._sklearn_output_config == {"transform": "pandas"}
    with pytest.raises(ValueError, match="'default' or 'pandas'"):
        est.set_output(transform="polars")
    with config_context(transform_output="pandas"):
        assert isinstance(clone(est).fit_transform(arrays)[0], pd.DataFrame)
    with pytest.raises(ValueError, match="input_features"):
        est.get_feature_names_out(["a"])
    tags = est.__sklearn_tags__()
    assert not tags.input_tags.two_d_array and tags.input_tags.three_d_array
    assert tags.requires_fit


def test_transform_checks_channels_seen_in_fit():
    df, _ = wiping_episode(0, duration=1.0)
    est = TaskFrameTransformer().fit([df])
    shuffled = df[list(reversed(RAW))]
    np.testing.assert_array_equal(est.transform([shuffled])[0], est.transform([df])[0])
    with pytest.raises(ValueError, match="episode 0 has channels"):
        est.transform([df.drop(columns="fx")])


def test_pipeline_of_the_three_transformers():
    episodes, contacts = zip(*(wiping_episode(seed) for seed in range(10)),
                               strict=True)
    pipe = make_pipeline(GravityCompensator(), TaskFrameTransformer(),
                         Downsampler(25.0))
    out = pipe.fit_transform(list(episodes))
    comp = pipe[0]
    assert comp.mass_ == pytest.approx(MASS, rel=1e-6)
    np.testing.assert_allclose(comp.center_of_mass_, COM, atol=1e-6)
    assert list(pipe.get_feature_names_out()) == FT
    for o, contact in zip(out, contacts, strict=True):
        assert isinstance(o, pd.DataFrame) and list(o.columns) == FT
        assert len(o) == 100
        np.testing.assert_allclose(o.index, np.arange(100) / 25.0, atol=1e-12)
        expected = contact(o.index.to_numpy())
        scale = np.abs(expected).max(axis=0)
        err = np.abs(o.to_numpy() - expected)[5:-5] / scale
        assert err.max() < 0.015  # decimate's passband ripple is <= 1.2 %
    arrays = [df.to_numpy() for df in episodes]
    pipe_np = make_pipeline(
        GravityCompensator(channels=RAW, sampling_rate=500.0),
        TaskFrameTransformer(channels=list(pipe[0].get_feature_names_out()),
                             sampling_rate=500.0),
        Downsampler(25.0, source_rate=500.0),
    ).set_output(transform="pandas")
    out_np = pipe_np.fit_transform(arrays)
    for a, b in zip(out_np, out, strict=True):
        pd.testing.assert_frame_equal(a, b)


def test_calibration_leaves_out_episodes_that_start_in_contact():
    """A recording that starts in contact must not spoil the payload fit."""
    from skshapelet.datasets import make_wiping_episodes

    X, _ = make_wiping_episodes(60, raw=True, random_state=3)
    # press on the tool during the calibration window of a few episodes
    spoiled = [2, 11, 25]
    X = [x.copy() for x in X]
    for i in spoiled:
        start = X[i].index < 0.5
        X[i].loc[start, "fz"] += 12.0
        X[i].loc[start, "fx"] -= 4.0
    with pytest.warns(UserWarning, match="left out of the calibration"):
        gc = GravityCompensator().fit(X)
    assert set(spoiled) <= set(gc.calibration_outliers_.tolist())
    mass = X[0].attrs["mass"]
    com = np.asarray(X[0].attrs["center_of_mass"])
    assert abs(gc.mass_ - mass) / mass < 0.01
    assert np.linalg.norm(gc.center_of_mass_ - com) < 2e-3
