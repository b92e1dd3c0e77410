"""Simulated wiping episodes: a physical model of the thesis's setup (thesis §3.3).

A 6-DOF arm holds a sponge in a gripper under a wrist force/torque sensor and
wipes a table. Every episode is simulated from a trajectory (tool position and
sensor orientation at 500 Hz) and a set of contacts, each a force acting on the
tool at a known contact point. The sensor reads the wrench the payload exerts on
it about its own origin, in its own frame::

    f_S   = R^T (f_contact + m (g - a)) + b_f + noise
    tau_S = R^T tau_contact + c x (m R^T (g - a)) + b_tau + noise

with ``R`` the sensor orientation (sensor frame -> world frame), ``g`` gravity,
``a`` the tool's acceleration, ``m`` and ``c`` the payload's mass and centre of
mass (sensor frame), ``b`` a constant sensor bias and ``tau_contact`` the sum of
``r x f`` over the contacts, ``r`` pointing from the sensor origin to the contact
point. The task-frame form (``raw=False``) is computed from the raw form by the
private pipeline of this module (:func:`_raw_to_task`).

That pipeline, and the quaternion and rotation helpers of the simulation, are an
independent implementation of thesis Eq. 3.11-3.13 *on purpose*: the simulator is
the ground truth against which the public transformers
(:class:`~skshapelet.GravityCompensator`, :class:`~skshapelet.TaskFrameTransformer`,
:class:`~skshapelet.Downsampler`) are tested, so it must not be computed with them
(a bug in a transformer would then be invisible), and it must keep producing the
same episodes for a seed whatever the transformers' numerics. Its resampling
(zero-phase ``resample_poly`` with edge padding) also differs from the
Downsampler's defaults by design. ``tests/test_datasets.py`` asserts that the
public transformers, given the episode's known payload and bias, reproduce the
simulator's task-frame steps (``test_public_transformers_reproduce_task_form``).
"""

from __future__ import annotations

import numbers
from fractions import Fraction

import numpy as np
import pandas as pd
from scipy.signal import resample_poly
from scipy.spatial.transform import Rotation
from sklearn.utils import check_random_state

from ..core._config import FT_CHANNELS, POS_CHANNELS, QUAT_CHANNELS

__all__ = ["make_wiping_episodes"]

#: Sampling rate of the raw sensor stream and of the task-frame form (Hz, §3.3.1).
RAW_RATE = 500.0
TASK_RATE = 25.0

#: World gravity (world z up), m/s^2.
GRAVITY = np.array([0.0, 0.0, -9.81])

#: Standard deviation of the white sensor noise (N, N m).
FORCE_NOISE = 0.1
TORQUE_NOISE = 0.01
_NOISE = np.repeat([FORCE_NOISE, TORQUE_NOISE], 3)

#: Boundary assumption of the anti-aliased resampling: the signal is held at its
#: first and last value, so episodes that start or end in contact (cut slide
#: recordings) get no artificial step at their edges.
RESAMPLE_PADTYPE = "edge"

RAW_COLUMNS = FT_CHANNELS + QUAT_CHANNELS + POS_CHANNELS

_E_Z = np.array([0.0, 0.0, 1.0])
# Regularising speed of Coulomb friction (m/s) and Stribeck speed (m/s).
_V_COULOMB = 0.002
_V_STRIBECK = 0.01
# Minimum gap between two events and between an event and the wipe's ends (s).
_GAP = 1.2

# Episode mix per 520 episodes: (kind, cut, count). The counts reproduce the label
# counts of thesis Table 4.2 (wipe_start 430, wipe_end 420, force_inc/dec 30,
# slide_left 50, slide_right 60, moveable_box 80, fixed_screw 170) as closely as
# a physical episode mix allows; see docs/datasets.md.
_MIX = (
    ("contact_free", None, 35),
    ("empty", None, 127),
    ("screws", None, 78),
    ("moveable_box", None, 64),
    ("screw_and_moveable_box", None, 16),
    ("fixed_box_left", None, 36),
    ("fixed_box_left", "first", 14),
    ("fixed_box_left", "second", 14),
    ("fixed_box_right", None, 44),
    ("fixed_box_right", "first", 16),
    ("fixed_box_right", "second", 16),
    ("force_inc", None, 30),
    ("force_dec", None, 30),
)

# Share of moveable_box episodes with the unlabelled push_end confound (thesis §4.3).
_PUSH_END_SHARE = 0.7


def make_wiping_episodes(
    n_episodes: int = 520,
    *,
    raw: bool = True,
    random_state: int | np.random.Generator | np.random.RandomState | None = 0,
) -> tuple[list[pd.DataFrame], list[list[tuple[str, float]]]]:
    """Simulate wiping episodes with timed contact events (thesis §3.3).

    A physically motivated stand-in for the thesis's 520 private recordings: a
    gripper holding a sponge (about 1 kg, centre of mass a few cm off the sensor
    axis) under a wrist F/T sensor approaches the table from above, touches down,
    wipes in a straight line, lifts off and retreats. Speed, distance, normal
    force, sensor orientation and the wipe direction relative to the gripper vary
    between episodes; the orientation also drifts slowly within an episode. The
    environments produce the ten event classes of thesis §3.3: an empty table
    (``wipe_start``, ``wipe_end``), one to three screws (``fixed_screw``), a box
    fixed beside the path (``slide_left_start``/``_end`` or
    ``slide_right_start``/``_end``), a movable box in the path
    (``moveable_box``, most of them with the unlabelled push_end confound of
    thesis §4.3) and commanded force ramps (``force_inc``, ``force_dec``). Some
    slide recordings are cut between their start and end event (thesis §3.3.1).
    The physical model is described in ``docs/datasets.md``.

    Parameters
    ----------
    n_episodes : int, default=520
        Number of episodes. The mix of environments is that of the thesis data
        set (label counts like thesis Table 4.2) scaled to ``n_episodes``; from
        13 episodes on every kind of episode occurs at least once.
    raw : bool, default=True
        If True, return the 500 Hz sensor-frame readings including the payload's
        weight and the sensor bias, with the columns ``fx fy fz tx ty tz`` (N,
        N m), ``qx qy qz qw`` (scipy scalar-last quaternion rotating sensor-frame
        vectors into the world frame; world z up) and ``px py pz`` (tool
        position in the world frame, m). If False, return what the thesis's
        learner saw: the same episodes with the known payload wrench and bias
        removed (Eq. 3.11), rotated into the task frame (x along the wipe,
        z into the table, y = z x x; Eq. 3.12-3.13) and resampled to 25 Hz,
        columns ``fx fy fz tx ty tz``.
    random_state : int, numpy.random.Generator, numpy.random.RandomState or None, \
default=0
        Seed of the simulation. The same seed gives the same episodes for both
        values of ``raw``.

    Returns
    -------
    X : list of pandas.DataFrame
        One episode per item; the index is the time in seconds from 0 (float,
        name ``"time"``, exactly ``k / 500`` or ``k / 25``). ``DataFrame.attrs``
        holds the ground truth: ``mass`` (kg), ``center_of_mass`` (m, sensor
        frame), ``sensor_bias`` (``fx ... tz``), ``tool_center_point`` (m,
        sensor frame), ``gravity``, ``environment`` (one of
        ``"contact_free"``, ``"empty"``, ``"screws"``, ``"moveable_box"``,
        ``"screw_and_moveable_box"``, ``"fixed_box_left"``,
        ``"fixed_box_right"``, ``"force_inc"``, ``"force_dec"``), ``cut``
        (None, ``"first"`` or ``"second"`` half of a slide recording),
        ``wipe_direction`` (unit vector, world frame), ``normal_force``
        (commanded, N), ``speed`` (cruise speed, m/s), ``contact_intervals``
        (list of ``(start, end)`` seconds during which any contact force acts),
        ``unlabelled_events`` (physical moments that carry no label:
        ``push_end``, and the force-free ``touch_down``/``lift_off`` of force
        ramps), ``frame`` (``"sensor"`` or ``"task"``) and ``sampling_rate``.
        The payload and the sensor bias are drawn once per call (one robot);
        everything else varies per episode.
    y : list of list of (str, float)
        Timed labels per episode, sorted by time: the physical moment of each
        event (first contact, impact, release; the mid point of a force ramp).

    See Also
    --------
    load_hiro_snap_assembly : Real force/torque recordings with timed events.

    Notes
    -----
    The sensor reads the wrench the payload exerts on it, so the weight shows as
    ``m R^T g`` (Eq. 3.11) and a contact force enters with the direction it has
    on the tool: the table's reaction points up (world +z), which is ``-fz`` in
    the task frame whose z axis points into the table; friction opposes the
    motion (``-fx`` in the task frame).

    The task-frame form is computed from the raw form by exactly these steps:
    subtract ``sensor_bias`` and the gravity wrench ``f_g = m R^T g``,
    ``tau_g = c x f_g``; rotate force and torque with the per-sample orientation
    ``R`` into the world frame and then into the task frame ``T_A0`` built from
    the episode's first and last tool position projected onto the table
    (Eq. 3.12); resample with
    ``scipy.signal.resample_poly(x, 1, 20, axis=0, padtype="edge")``. The small
    inertial force of the accelerating payload is not removed, as in the thesis.

    References
    ----------
    Thesis §3.3 (experimental setup and events), §3.3.1 (data set, Eq. 3.11-3.13),
    §4.3 (push_end), appendix A.5 (examples), Table 4.2 (label counts).

    Examples
    --------
    >>> from skshapelet.datasets import make_wiping_episodes
    >>> X, y = make_wiping_episodes(5, random_state=0)
    >>> list(X[0].columns)
    ['fx', 'fy', 'fz', 'tx', 'ty', 'tz', 'qx', 'qy', 'qz', 'qw', 'px', 'py', 'pz']
    >>> float(X[0].index[1])
    0.002
    >>> X[4].attrs["environment"]
    'screws'
    >>> [(label, round(time, 2)) for label, time in y[4]]
    [('wipe_start', 2.56), ('fixed_screw', 4.23), ('fixed_screw', 5.62),
     ('fixed_screw', 8.77), ('wipe_end', 10.95)]
    >>> Xt, yt = make_wiping_episodes(5, raw=False, random_state=0)
    >>> list(Xt[0].columns), float(Xt[0].index[1])
    (['fx', 'fy', 'fz', 'tx', 'ty', 'tz'], 0.04)
    >>> yt == y
    True
    """
    if isinstance(n_episodes, bool) or not isinstance(n_episodes, numbers.Integral):
        raise TypeError(f"n_episodes must be an int, got {type(n_episodes).__name__}.")
    if n_episodes < 1:
        raise ValueError(f"n_episodes must be at least 1, got {n_episodes}.")
    rng = _check_generator(random_state)
    payload = _draw_payload(rng)
    kinds = _allocate_kinds(int(n_episodes))
    order = rng.permutation(len(kinds))
    X, y = [], []
    for index in order:
        kind, cut = kinds[index]
        frame, events = _simulate_episode(kind, cut, payload, rng)
        if not raw:
            frame = _raw_to_task(frame)
        X.append(frame)
        y.append(events)
    return X, y


# --------------------------------------------------------------------------
# The pipeline raw (sensor frame, 500 Hz) -> task frame, 25 Hz: independent of
# skshapelet's transformers on purpose (see the module docstring)
# --------------------------------------------------------------------------


def _gravity_wrench(
    rotation: Rotation, mass: float, center_of_mass, gravity=GRAVITY
) -> np.ndarray:
    """Wrench of the payload's weight in the sensor frame, Eq. 3.11.

    ``f_g = m R^T g`` and ``tau_g = c x f_g`` per sample, ``R`` the sensor
    orientation (sensor -> world). Returns an array ``(n, 6)``.
    """
    force = mass * rotation.apply(np.asarray(gravity, dtype=float), inverse=True)
    torque = np.cross(np.asarray(center_of_mass, dtype=float), force)
    return np.hstack([force, torque])


def _remove_payload(
    wrench: np.ndarray, rotation: Rotation, mass: float, center_of_mass, bias
) -> np.ndarray:
    """Subtract the sensor bias and the payload's gravity wrench (sensor frame)."""
    return (
        wrench
        - np.asarray(bias, dtype=float)
        - _gravity_wrench(rotation, mass, center_of_mass)
    )


def _task_frame_matrix(positions: np.ndarray) -> np.ndarray:
    """Rotation ``T_A0`` from the world frame into the task frame, Eq. 3.12.

    x along the first-to-last tool position projected onto the table plane,
    z = (0, 0, -1) into the table, y = z x x. Rows are the task axes.
    """
    delta = np.asarray(positions[-1], dtype=float) - np.asarray(positions[0], float)
    delta[2] = 0.0
    length = np.linalg.norm(delta)
    if length < 1e-9:
        raise ValueError(
            "The first and last tool positions coincide on the table plane; the "
            "wipe direction is undefined."
        )
    x_axis = delta / length
    z_axis = np.array([0.0, 0.0, -1.0])
    y_axis = np.cross(z_axis, x_axis)
    y_axis /= np.linalg.norm(y_axis)
    return np.vstack([x_axis, y_axis, z_axis])


def _to_task_frame(
    wrench: np.ndarray, rotation: Rotation, task_matrix: np.ndarray
) -> np.ndarray:
    """Rotate sensor-frame force and torque into the task frame, Eq. 3.13."""
    force = rotation.apply(wrench[:, :3]) @ task_matrix.T
    torque = rotation.apply(wrench[:, 3:6]) @ task_matrix.T
    return np.hstack([force, torque])


def _resample(values: np.ndarray, source_rate: float, target_rate: float) -> np.ndarray:
    """Anti-aliased zero-phase polyphase resampling along the time axis."""
    ratio = Fraction(target_rate / source_rate).limit_denominator(10_000)
    return resample_poly(
        values,
        ratio.numerator,
        ratio.denominator,
        axis=0,
        padtype=RESAMPLE_PADTYPE,
    )


def _raw_to_task(frame: pd.DataFrame, target_rate: float = TASK_RATE) -> pd.DataFrame:
    """Turn one raw episode into its gravity-free, task-frame, 25 Hz form.

    Uses the episode's columns, its per-sample orientation and the payload and
    bias stored in its ``attrs``.
    """
    attrs = frame.attrs
    columns = frame.columns.get_indexer(list(RAW_COLUMNS))
    if (columns < 0).any():
        raise ValueError(f"A raw episode needs the columns {' '.join(RAW_COLUMNS)}.")
    values = frame.to_numpy(dtype=float)
    wrench = values[:, columns[:6]]
    rotation = Rotation.from_quat(values[:, columns[6:10]])
    positions = values[:, columns[10:]]
    compensated = _remove_payload(
        wrench, rotation, attrs["mass"], attrs["center_of_mass"], attrs["sensor_bias"]
    )
    task = _to_task_frame(compensated, rotation, _task_frame_matrix(positions))
    resampled = _resample(task, attrs["sampling_rate"], target_rate)
    time = pd.Index(np.arange(len(resampled)) / target_rate, name="time")
    out = pd.DataFrame(resampled, index=time, columns=list(FT_CHANNELS))
    out.attrs = dict(attrs, frame="task", sampling_rate=float(target_rate))
    return out


# --------------------------------------------------------------------------
# Random state, payload and episode mix
# --------------------------------------------------------------------------


def _check_generator(random_state) -> np.random.Generator:
    """Turn an int, None, a Generator or a RandomState into a Generator."""
    if isinstance(random_state, np.random.Generator):
        return random_state
    if isinstance(random_state, numbers.Integral) and not isinstance(
        random_state, bool
    ):
        if random_state < 0:
            raise ValueError(
                f"random_state must be a non-negative int, got {random_state}."
            )
        return np.random.default_rng(int(random_state))
    if random_state is None or isinstance(random_state, np.random.RandomState):
        state = check_random_state(random_state)
        return np.random.default_rng(state.randint(np.iinfo(np.int32).max))
    raise ValueError(
        "random_state must be an int, None, a numpy Generator or a RandomState, "
        f"got {random_state!r}."
    )


def _draw_payload(rng: np.random.Generator) -> dict:
    """The robot's payload, fixed for one call: gripper, sponge and sensor."""
    return {
        "mass": float(rng.uniform(0.9, 1.1)),
        "center_of_mass": np.array(
            [
                rng.uniform(-0.02, 0.02),
                rng.uniform(-0.02, 0.02),
                rng.uniform(0.03, 0.06),
            ]
        ),
        # sponge bottom centre (the tool centre point) in the sensor frame
        "tool_center_point": np.array(
            [
                rng.uniform(-0.005, 0.005),
                rng.uniform(-0.005, 0.005),
                rng.uniform(0.16, 0.2),
            ]
        ),
        "sensor_bias": np.concatenate(
            [rng.normal(0.0, 1.5, 3), rng.normal(0.0, 0.05, 3)]
        ),
        "sponge_half_length": float(rng.uniform(0.03, 0.045)),
        "gripper_half_width": float(rng.uniform(0.03, 0.05)),
    }


def _allocate_kinds(n_episodes: int) -> list[tuple[str, str | None]]:
    """Episode kinds in the proportions of ``_MIX`` (largest remainder)."""
    weights = np.array([count for *_, count in _MIX], dtype=float)
    quota = weights / weights.sum() * n_episodes
    counts = np.floor(quota).astype(int)
    remainder = n_episodes - counts.sum()
    counts[np.argsort(-(quota - counts), kind="stable")[:remainder]] += 1
    if n_episodes >= len(_MIX):
        for i in np.flatnonzero(counts == 0):
            counts[np.argmax(counts)] -= 1
            counts[i] += 1
    kinds = []
    for (kind, cut, _), count in zip(_MIX, counts):
        kinds.extend([(kind, cut)] * int(count))
    return kinds


# --------------------------------------------------------------------------
# Signal helpers. Vectors are stored component-major, shape (3, n_samples).
# --------------------------------------------------------------------------


def _min_jerk(x: np.ndarray) -> np.ndarray:
    """Minimum-jerk profile 0 -> 1 on [0, 1], clipped outside."""
    x = np.clip(x, 0.0, 1.0)
    return x**3 * (10.0 - 15.0 * x + 6.0 * x**2)


def _smooth_noise(
    t: np.ndarray, rng: np.random.Generator, low: float, high: float, n_terms: int = 4
) -> np.ndarray:
    """Band-limited random signal of unit standard deviation (sum of sines).

    Evaluated on a 100 Hz grid and interpolated linearly (all its frequencies
    stay below 10 Hz).
    """
    freq = rng.uniform(low, high, n_terms)
    phase = rng.uniform(0.0, 2.0 * np.pi, n_terms)
    if len(t) == 0:
        return np.zeros(0)
    coarse = np.arange(t[0], t[-1] + 0.02, 0.01)
    values = np.sin(2.0 * np.pi * coarse[:, None] * freq + phase).sum(axis=1)
    return np.interp(t, coarse, values) * np.sqrt(2.0 / n_terms)


def _cross(a, b) -> np.ndarray:
    """Cross product of component-major vectors ``(3, ...)`` (broadcasting)."""
    return np.array(
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    )


def _rotate(matrix: np.ndarray, vectors, inverse: bool = False) -> np.ndarray:
    """``R v`` (or ``R^T v``) per sample; ``matrix`` is ``(3, 3, n)``."""
    if inverse:
        return matrix[0] * vectors[0] + matrix[1] * vectors[1] + matrix[2] * vectors[2]
    return (
        matrix[:, 0] * vectors[0]
        + matrix[:, 1] * vectors[1]
        + matrix[:, 2] * vectors[2]
    )


def _quat_to_matrix(quat: np.ndarray) -> np.ndarray:
    """Rotation matrices ``(3, 3, n)`` of unit scalar-last quaternions ``(4, n)``."""
    x, y, z, w = quat
    xx, yy, zz = x * x, y * y, z * z
    xy, xz, yz, xw, yw, zw = x * y, x * z, y * z, x * w, y * w, z * w
    return 2.0 * np.array(
        [
            [0.5 - (yy + zz), xy - zw, xz + yw],
            [xy + zw, 0.5 - (xx + zz), yz - xw],
            [xz - yw, yz + xw, 0.5 - (xx + yy)],
        ]
    )


def _spaced_times(
    rng: np.random.Generator, low: float, high: float, count: int, gap: float
) -> np.ndarray:
    """``count`` sorted random times in [low, high], at least ``gap`` apart."""
    room = high - low - (count - 1) * gap
    if room < 0:  # pragma: no cover - the wipe duration is chosen to avoid this
        raise RuntimeError("wipe too short for its events")
    return low + np.sort(rng.uniform(0.0, room, count)) + gap * np.arange(count)


def _crossing(t: np.ndarray, values: np.ndarray, start: int, upward: bool) -> float:
    """Time of the first zero crossing of ``values`` at or after index ``start``.

    Linear interpolation between the two samples around the crossing.
    """
    after = values[start:] > 0 if upward else values[start:] <= 0
    i = start + int(np.argmax(after))
    if i == 0:
        return float(t[0])
    v0, v1 = values[i - 1], values[i]
    return float(t[i - 1] + (t[i] - t[i - 1]) * v0 / (v0 - v1))


def _decaying_pulse(tau: np.ndarray, rise: float, decay: float) -> np.ndarray:
    """``(1 - exp(-tau/rise)) exp(-tau/decay)`` for tau >= 0, peak 1, else 0."""
    tau_c = np.maximum(tau, 0.0)
    peak_at = rise * np.log1p(decay / rise)
    peak = (1.0 - np.exp(-peak_at / rise)) * np.exp(-peak_at / decay)
    return (1.0 - np.exp(-tau_c / rise)) * np.exp(-tau_c / decay) / peak


def _release(t: np.ndarray, end: float, duration: float) -> np.ndarray:
    """1 before ``end - duration``, cosine fall to 0 at ``end``, 0 after."""
    x = np.clip((t - (end - duration)) / duration, 0.0, 1.0)
    return 0.5 * (1.0 + np.cos(np.pi * x))


def _ringing(tau: np.ndarray, freq: float, decay: float) -> np.ndarray:
    """Damped sine starting at tau = 0 (0 before)."""
    tau_c = np.maximum(tau, 0.0)
    return np.exp(-tau_c / decay) * np.sin(2.0 * np.pi * freq * tau_c)


# --------------------------------------------------------------------------
# One episode, in named physical steps. Each step draws its random numbers in a
# fixed order, and the steps run in a fixed order, so a seed gives one episode.
# --------------------------------------------------------------------------


class _Episode:
    """The state the steps of :func:`_simulate_episode` share.

    ``t`` the raw time grid (s), ``force_w``/``moment_w`` the contact forces on
    the tool and their moments about the table point below the tool centre point
    (world frame, ``(3, n)``), ``events``/``unlabelled``/``contacts`` what the
    steps record, and the quantities named in the steps below.
    """

    def __init__(self, kind: str, cut: str | None, payload: dict):
        self.kind, self.cut, self.payload = kind, cut, payload
        self.has_box = kind in ("moveable_box", "screw_and_moveable_box")
        self.side = {"fixed_box_left": 1.0, "fixed_box_right": -1.0}.get(kind)
        self.events: list[tuple[str, float]] = []
        self.unlabelled: list[tuple[str, float]] = []
        self.contacts: list[tuple[float, float]] = []

    def span(self, start: float, stop: float = np.inf) -> slice:
        """Samples with ``start <= t < stop``."""
        t = self.t
        return slice(
            int(np.searchsorted(t, start)),
            int(np.searchsorted(t, stop)) if np.isfinite(stop) else self.n,
        )

    def add_contact(self, where: slice, arm: np.ndarray, force: np.ndarray) -> None:
        """A contact force on the tool at ``arm`` from the table point."""
        self.force_w[:, where] += force
        self.moment_w[:, where] += _cross(arm[:, None], force)


def _plan_events(ep: _Episode, rng: np.random.Generator) -> float:
    """How many screws, how long a slide or ramp: the wipe time they need (s)."""
    ep.n_screws = 0
    if ep.kind == "screws":
        ep.n_screws = int(rng.choice([1, 2, 3], p=[0.3, 0.45, 0.25]))
    elif ep.kind == "screw_and_moveable_box":
        ep.n_screws = 1
    ep.slide_length = ep.ramp_time = 0.0
    if ep.side is not None:
        ep.slide_length = rng.uniform(3.0, 6.0) if ep.cut else rng.uniform(1.5, 5.0)
        return 2 * _GAP + ep.slide_length + 0.3
    if ep.has_box:
        return 2 * _GAP + 0.8 + (2.0 if ep.n_screws else 0.0) + 0.5
    if ep.kind in ("force_inc", "force_dec"):
        # force_inc recordings are longer on average (thesis §4.6)
        ep.ramp_time = (
            rng.uniform(3.0, 7.0) if ep.kind == "force_inc" else rng.uniform(2.0, 7.0)
        )
        return ep.ramp_time + 1.1
    return 2 * _GAP + max(ep.n_screws - 1, 0) * 1.3 + 0.5


def _timeline(ep: _Episode, need: float, rng: np.random.Generator) -> None:
    """Hold, approach, dwell, wipe, dwell, lift, tail: the phases and time grid."""
    ep.hold = rng.uniform(0.2, 0.8)
    ep.approach = rng.uniform(1.5, 3.0)
    ep.start_height = rng.uniform(0.04, 0.10)
    dwell_start = rng.uniform(0.2, 0.7)
    ep.accel_time = rng.uniform(0.4, 0.8)
    ep.speed = rng.uniform(0.025, 0.08)
    ep.wipe_time = max(rng.uniform(3.5, 9.0), need + rng.uniform(0.0, 1.5))
    dwell_end = rng.uniform(0.1, 0.5)
    ep.lift = rng.uniform(1.5, 2.5)
    ep.box_height = rng.uniform(0.03, 0.06)
    ep.end_height = max(rng.uniform(0.05, 0.10), ep.box_height + 0.03)
    tail = rng.uniform(0.5, 1.5)

    ep.t_app0 = ep.hold
    ep.t_app1 = ep.t_app0 + ep.approach
    ep.t_move0 = ep.t_app1 + dwell_start
    ep.t_move1 = ep.t_move0 + ep.wipe_time
    ep.t_lift0 = ep.t_move1 + dwell_end
    ep.duration = ep.t_lift0 + ep.lift + tail
    ep.n = int(np.ceil(ep.duration * RAW_RATE))
    ep.t = np.arange(ep.n) / RAW_RATE
    ep.approach_s = ep.span(0.0, ep.t_app1)
    ep.wipe_s = ep.span(ep.t_app1, ep.t_lift0)
    ep.lift_s = ep.span(ep.t_lift0)
    ep.move_s = ep.span(ep.t_move0, ep.t_move1)


def _vertical_motion(ep: _Episode, rng: np.random.Generator) -> None:
    """Commanded normal force -> sponge penetration: the tool height ``z``.

    Force control presses the sponge (a spring with damping) into the table,
    with table unevenness and control ripple; a force ramp changes the command
    during the wipe; a contact-free episode hovers above the table.
    """
    t, kind = ep.t, ep.kind
    ep.stiffness = rng.uniform(2500.0, 4500.0)  # N/m, sponge
    ep.damping = rng.uniform(60.0, 150.0)  # N s/m, sponge
    t_wipe = t[ep.wipe_s]
    ep.ramp_mid = None
    if kind == "contact_free":  # the same motion, hovering above the table
        level_app = level_lift = -ep.stiffness * rng.uniform(0.005, 0.03)
        force_nom = np.full(len(t_wipe), level_app)
        ep.force_level = 0.0
    elif kind in ("force_inc", "force_dec"):
        low, high = rng.uniform(0.1, 0.3), rng.uniform(12.0, 25.0)
        if kind == "force_dec":
            low, high = high, low
        ramp_start = ep.t_move0 + 0.3 + rng.uniform(
            0.0, ep.wipe_time - ep.ramp_time - 0.6)
        ep.ramp_mid = ramp_start + 0.5 * ep.ramp_time
        force_nom = low + (high - low) * _min_jerk(
            (t_wipe - ramp_start) / ep.ramp_time)
        level_app, level_lift = low, high
        ep.force_level = max(low, high)
    else:
        ep.force_level = level_app = level_lift = rng.uniform(5.0, 20.0)
        force_nom = np.full(len(t_wipe), ep.force_level)
    window = _min_jerk((t_wipe - ep.t_app1) / 0.4) * _min_jerk(
        (ep.t_lift0 - t_wipe) / 0.4)
    # table unevenness and force-control ripple (none while hovering in the air)
    unevenness = 0.04 * _smooth_noise(t_wipe, rng, 0.3, 3.0) * window
    if kind == "contact_free":
        unevenness[:] = 0.0
    depth_app, depth_lift = level_app / ep.stiffness, level_lift / ep.stiffness
    z = np.empty(ep.n)
    z[ep.approach_s] = ep.start_height - (depth_app + ep.start_height) * _min_jerk(
        (t[ep.approach_s] - ep.t_app0) / ep.approach
    )
    z[ep.wipe_s] = -force_nom / ep.stiffness * (1.0 + unevenness)
    z[ep.lift_s] = -depth_lift + (ep.end_height + depth_lift) * _min_jerk(
        (t[ep.lift_s] - ep.t_lift0) / ep.lift
    )
    ep.z = z


def _horizontal_motion(ep: _Episode, rng: np.random.Generator) -> None:
    """Straight wipe of varying speed: direction, speed, position, acceleration."""
    t, n, move_s = ep.t, ep.n, ep.move_s
    heading = rng.uniform(0.0, 2.0 * np.pi)
    ep.u = u = np.array([np.cos(heading), np.sin(heading), 0.0])  # world frame
    ep.y_task = np.cross(-_E_Z, u)  # task-frame y axis in the world frame
    t_move = t[move_s]
    v = np.zeros(n)
    v[move_s] = (
        ep.speed
        * (
            1.0
            + rng.uniform(0.0, 0.15)
            * np.sin(2 * np.pi * rng.uniform(0.05, 0.3) * t_move + rng.uniform(0, 6.3))
        )
        * _min_jerk((t_move - ep.t_move0) / ep.accel_time)
        * _min_jerk((ep.t_move1 - t_move) / ep.accel_time)
    )
    ep.v = v
    s = np.cumsum(v) * (1.0 / RAW_RATE)
    start_xy = np.array([rng.uniform(0.35, 0.55), rng.uniform(-0.2, 0.2), 0.0])
    offset_app = rng.uniform(-0.003, 0.003, 2)
    offset_ret = rng.uniform(-0.003, 0.003, 2)
    position = np.empty((3, n))
    position[:2] = start_xy[:2, None] + u[:2, None] * s
    position[:2, ep.approach_s] += offset_app[:, None] * (
        1.0 - _min_jerk((t[ep.approach_s] - ep.t_app0) / ep.approach)
    )
    position[:2, ep.lift_s] += offset_ret[:, None] * _min_jerk(
        (t[ep.lift_s] - ep.t_lift0) / ep.lift
    )
    position[2] = ep.z
    ep.position = position
    dt = 1.0 / RAW_RATE
    ep.accel = np.gradient(np.gradient(position, dt, axis=1), dt, axis=1)


def _sensor_orientation(ep: _Episode, rng: np.random.Generator) -> None:
    """Gripper yaw, tilt and their slow drift: quaternions and matrices."""
    t = ep.t
    yaw = (rng.uniform(0.0, 2.0 * np.pi)
           + np.deg2rad(rng.uniform(-5, 5)) * t / ep.duration)
    tilt_dir = rng.uniform(0.0, 2.0 * np.pi)
    tilt_mag = np.deg2rad(rng.uniform(0.0, 15.0))
    drift_dir = rng.uniform(0.0, 2.0 * np.pi)
    drift_phase = rng.uniform(0.0, 2.0 * np.pi)
    drift = np.deg2rad(rng.uniform(1.0, 4.0)) * (
        np.sin(2 * np.pi * t / rng.uniform(8.0, 30.0) + drift_phase)
        - np.sin(drift_phase)
    )
    tilt_x = tilt_mag * np.cos(tilt_dir) + drift * np.cos(drift_dir)
    tilt_y = tilt_mag * np.sin(tilt_dir) + drift * np.sin(drift_dir)
    # q = yaw (about world z) * tilt (horizontal rotation vector) * 180 degrees
    # about x, the last one pointing the sensor's z axis down to the tool; closed
    # form, so that q stays continuous (no sign flips) along the episode
    tilt_angle = np.hypot(tilt_x, tilt_y)
    tilt_sin = np.sin(0.5 * tilt_angle) / np.maximum(tilt_angle, 1e-12)
    tx, ty, tw = tilt_x * tilt_sin, tilt_y * tilt_sin, np.cos(0.5 * tilt_angle)
    yz, yw = np.sin(0.5 * yaw), np.cos(0.5 * yaw)
    qx, qy, qz, qw = yw * tx - yz * ty, yw * ty + yz * tx, yz * tw, yw * tw
    ep.quat = np.array([qw, qz, -qy, -qx])  # q * (1, 0, 0, 0)
    ep.matrix = _quat_to_matrix(ep.quat)  # sensor -> world, (3, 3, n)
    # arm from the sensor origin to the table point below the tool centre point
    ep.to_table = _rotate(ep.matrix, ep.payload["tool_center_point"])
    ep.to_table[2] -= ep.z


def _table_contact(ep: _Episode, rng: np.random.Generator) -> None:
    """Sponge normal force and Stribeck friction; touch-down and release events."""
    t, z, move_s = ep.t, ep.z, ep.move_s
    ep.force_w = np.zeros((3, ep.n))
    ep.moment_w = np.zeros((3, ep.n))
    penetration = -z
    normal_raw = ep.stiffness * penetration + ep.damping * -np.gradient(
        z, 1.0 / RAW_RATE)
    normal = np.where(penetration > 0, np.maximum(normal_raw, 0.0), 0.0)
    mu_dyn = rng.uniform(0.3, 0.7)
    mu_static = mu_dyn * rng.uniform(1.1, 1.4)
    v_move = ep.v[move_s]
    mu = (
        (mu_dyn + (mu_static - mu_dyn) * np.exp(-((v_move / _V_STRIBECK) ** 2)))
        * np.tanh(v_move / _V_COULOMB)
        * (1.0 + 0.05 * _smooth_noise(t[move_s], rng, 0.5, 5.0))
    )
    ep.force_w[2] = normal
    ep.force_w[:, move_s] -= ep.u[:, None] * (mu * normal[move_s])

    ep.t_touch = ep.t_release = None
    if ep.kind != "contact_free":
        i_touch = int(np.argmax(penetration > 0))
        ep.t_touch = _crossing(t, penetration, i_touch, upward=True)
        i_release = i_touch + int(np.argmax(normal[i_touch:] <= 0))
        ep.t_release = _crossing(t, normal_raw, i_release, upward=False)
        ep.contacts.append((ep.t_touch, ep.t_release))
        # A force ramp from (almost) zero has no touch-down or release shape, so
        # it is not labelled (thesis Fig. A.1, row 7: force_inc with wipe_end).
        if ep.kind == "force_inc":
            ep.unlabelled.append(("touch_down", ep.t_touch))
        else:
            ep.events.append(("wipe_start", ep.t_touch))
        if ep.kind == "force_dec":
            ep.unlabelled.append(("lift_off", ep.t_release))
        else:
            ep.events.append(("wipe_end", ep.t_release))
    # cruise window for the environment's events
    ep.low = max(ep.t_move0 + ep.accel_time, (ep.t_touch or 0.0) + _GAP)
    ep.high = ep.t_move1 - _GAP
    if ep.ramp_mid is not None:
        ep.events.append((ep.kind, ep.ramp_mid))


def _screws(ep: _Episode, rng: np.random.Generator) -> None:
    """Short snag while the sponge's front edge slides over a screw head."""
    ep.box_time = None
    if not ep.n_screws:
        return
    t, u = ep.t, ep.u
    if ep.has_box:  # the box lies directly behind the screw (thesis Fig. A.1, row 8)
        gap = rng.uniform(1.3, 2.0)
        ep.box_time = rng.uniform(ep.low + gap, ep.high - 0.8)
        screw_times = [ep.box_time - gap]
    else:
        screw_times = list(_spaced_times(rng, ep.low, ep.high, ep.n_screws, 1.3))
    for t_k in screw_times:
        where = ep.span(t_k, t_k + 1.5)
        tau = t[where] - t_k
        decay = rng.uniform(0.06, 0.15)
        snag = rng.uniform(2.0, 6.0) + 0.2 * ep.force_level
        drag = snag * (
            _decaying_pulse(tau, rng.uniform(0.01, 0.03), decay)
            + rng.uniform(0.1, 0.3) * _ringing(tau, rng.uniform(4.0, 9.0), decay)
        )
        bump = rng.uniform(0.5, 2.5) * _decaying_pulse(
            tau, rng.uniform(0.01, 0.03), 1.5 * decay
        )
        arm = (ep.payload["sponge_half_length"] * u
               + rng.uniform(-0.02, 0.02) * ep.y_task)
        ep.add_contact(where, arm, _E_Z[:, None] * bump - u[:, None] * drag)
        ep.events.append(("fixed_screw", float(t_k)))


def _moveable_box(ep: _Episode, rng: np.random.Generator) -> None:
    """A movable box in the path: impact, push and the optional push_end."""
    if not ep.has_box:
        return
    t, v, u = ep.t, ep.v, ep.u
    if ep.box_time is None:
        ep.box_time = rng.uniform(ep.low, ep.high - 0.8)
    box_time = ep.box_time
    where = ep.span(box_time)
    tw = t[where]
    tau = tw - box_time
    box_mass = rng.uniform(0.3, 1.5)
    f_static = rng.uniform(0.45, 0.7) * box_mass * 9.81
    f_dynamic = f_static * rng.uniform(0.55, 0.8)
    contact_stiffness = rng.uniform(400.0, 1200.0)  # N/m, sponge against box
    v_hit = max(float(np.interp(box_time, t, v)), 0.5 * ep.speed)
    compress = min(f_static / (contact_stiffness * v_hit), 0.4)
    sliding = f_dynamic * (1.0 + 0.1 * _smooth_noise(tw, rng, 2.0, 8.0)) + (
        f_static - f_dynamic
    ) * np.exp(-np.maximum(tau - compress, 0.0) / rng.uniform(0.02, 0.06))
    moving = np.tanh(v[where] / (3.0 * _V_COULOMB))
    confound = rng.random() < _PUSH_END_SHARE
    residual = rng.uniform(1.0, 3.0) if confound else 0.0
    push = np.where(
        tau < compress,
        f_static * (tau / compress) ** 1.3,
        sliding * moving + residual * (1.0 - moving),
    )
    # collision: the sponge (stiffness k) brings the box's mass up to the
    # wiping speed, a half-sine force pulse of duration pi sqrt(m / k) and
    # peak v sqrt(k m) on top of the friction it then has to overcome
    pulse_time = np.pi * np.sqrt(box_mass / contact_stiffness)
    pulse_peak = v_hit * np.sqrt(contact_stiffness * box_mass) * rng.uniform(
        3.0, 6.0)  # the box is hit by the rigid gripper edge through the sponge
    in_pulse = (tau >= 0) & (tau < pulse_time)
    push = push + np.where(in_pulse, pulse_peak * np.sin(
        np.pi * np.clip(tau, 0.0, None) / pulse_time), 0.0)
    vertical = np.zeros(len(tw))
    if confound:
        # the compressed sponge keeps pressing on the box while it lifts and
        # the box pushes back until the sponge clears its top (thesis §4.3)
        i_lift = int(np.searchsorted(t, ep.t_lift0))
        t_clear = _crossing(t, ep.z - ep.box_height, i_lift, upward=True)
        drop = rng.uniform(0.03, 0.08)
        releasing = _release(tw, t_clear, drop)
        push = np.where(tw > ep.t_release, residual, push) * releasing
        push += (
            residual
            * rng.uniform(0.1, 0.3)
            * _ringing(tw - t_clear, rng.uniform(3.0, 6.0), rng.uniform(0.08, 0.2))
        )
        climbing = (tw > ep.t_release) & (tw < t_clear)
        vertical = np.where(climbing, -rng.uniform(0.2, 0.5) * residual, 0.0)
        vertical *= releasing
        ep.unlabelled.append(("push_end", t_clear))
        ep.contacts.append((ep.t_release, t_clear))
    angle = rng.uniform(-0.25, 0.25)
    direction = -(np.cos(angle) * u + np.sin(angle) * ep.y_task)
    arm = (ep.payload["sponge_half_length"] + rng.uniform(0.0, 0.01)) * u + rng.uniform(
        0.01, 0.04
    ) * _E_Z
    ep.add_contact(where, arm, direction[:, None] * push + _E_Z[:, None] * vertical)
    ep.events.append(("moveable_box", float(box_time)))


def _fixed_box(ep: _Episode, rng: np.random.Generator) -> None:
    """A box fixed beside the path: the lateral slide along its wall."""
    ep.t_cut = None
    side = ep.side
    if side is None:
        return
    t, u, y_task = ep.t, ep.u, ep.y_task
    slide_start = rng.uniform(ep.low, ep.high - ep.slide_length)
    slide_end = slide_start + ep.slide_length
    where = ep.span(slide_start, slide_end + 1.5)
    tw = t[where]
    tau = tw - slide_start
    level = rng.uniform(3.0, 10.0)
    rise_time = rng.uniform(0.03, 0.12)
    overshoot_time = rng.uniform(0.03, 0.08)
    rise = (1.0 - np.exp(-tau / rise_time)) + rng.uniform(0.1, 0.4) * (
        tau / overshoot_time
    ) * np.exp(1.0 - tau / overshoot_time)
    modulation = (
        1.0
        + rng.uniform(-0.3, 0.3) * np.minimum(tau / ep.slide_length, 1.0)
        + 0.08 * _smooth_noise(tw, rng, 0.5, 4.0)
    )
    lateral = (
        level * rise * modulation * _release(tw, slide_end, rng.uniform(0.02, 0.06))
    )
    ring = (
        level
        * rng.uniform(0.1, 0.3)
        * _ringing(tw - slide_end, rng.uniform(3.0, 7.0), rng.uniform(0.08, 0.2))
    )
    wall_friction = (
        rng.uniform(0.15, 0.45) * lateral * np.tanh(ep.v[where] / _V_COULOMB)
    )
    arm = (
        -side * ep.payload["gripper_half_width"] * y_task
        + rng.uniform(0.02, 0.05) * _E_Z
    )
    ep.add_contact(
        where,
        arm,
        y_task[:, None] * (side * (lateral + ring)) - u[:, None] * wall_friction,
    )
    name = "slide_left" if side > 0 else "slide_right"
    ep.events.append((f"{name}_start", float(slide_start)))
    ep.events.append((f"{name}_end", float(slide_end)))
    if ep.cut:
        ep.t_cut = rng.uniform(slide_start + _GAP, slide_end - _GAP)


def _sensor_reading(ep: _Episode, rng: np.random.Generator) -> np.ndarray:
    """What the sensor reads: contacts, weight, inertia, bias, noise; and the pose.

    Returns the ``(13, n)`` rows of :data:`RAW_COLUMNS`.
    """
    n, matrix, payload = ep.n, ep.matrix, ep.payload
    mass = payload["mass"]
    com = payload["center_of_mass"]
    torque_w = ep.moment_w + _cross(ep.to_table, ep.force_w)
    weight_s = _rotate(matrix, mass * (GRAVITY[:, None] - ep.accel), inverse=True)
    values = np.empty((13, n))
    values[:3] = _rotate(matrix, ep.force_w, inverse=True) + weight_s
    values[3:6] = _rotate(matrix, torque_w, inverse=True) + _cross(com, weight_s)
    values[:6] += payload["sensor_bias"][:, None]
    values[:6] += rng.standard_normal((6, n)) * _NOISE[:, None]
    values[6:10] = ep.quat
    values[10:] = ep.position
    return values


def _cut_recording(ep: _Episode, values: np.ndarray) -> np.ndarray:
    """Keep the first or second part of a cut slide recording (thesis §3.3.1)."""
    if ep.t_cut is None:
        return values
    dt = 1.0 / RAW_RATE
    i_cut = int(round(ep.t_cut * RAW_RATE))
    offset = 0.0
    if ep.cut == "first":
        values = values[:, :i_cut]
        kept = (0.0, i_cut * dt)
    else:
        values = values[:, i_cut:]
        offset = i_cut * dt
        kept = (offset, ep.duration + 1.0)
    length = (values.shape[1] - 1) * dt
    ep.events = [
        (lab, time - offset) for lab, time in ep.events if kept[0] < time < kept[1]
    ]
    ep.unlabelled = [
        (lab, time - offset) for lab, time in ep.unlabelled if kept[0] < time < kept[1]
    ]
    ep.contacts = [
        (max(a - offset, 0.0), min(b - offset, length))
        for a, b in ep.contacts
        if b - offset > 0 and a - offset < length
    ]
    return values


def _episode_frame(ep: _Episode, values: np.ndarray) -> pd.DataFrame:
    """The raw episode as a DataFrame, with its ground truth in ``attrs``."""
    payload = ep.payload
    time_index = pd.Index(np.arange(values.shape[1]) / RAW_RATE, name="time")
    frame = pd.DataFrame(
        values.T, index=time_index, columns=list(RAW_COLUMNS), copy=False
    )
    frame.attrs = {
        "mass": payload["mass"],
        "center_of_mass": tuple(float(c) for c in payload["center_of_mass"]),
        "sensor_bias": tuple(float(b) for b in payload["sensor_bias"]),
        "tool_center_point": tuple(float(c) for c in payload["tool_center_point"]),
        "gravity": tuple(float(g) for g in GRAVITY),
        "environment": ep.kind,
        "cut": ep.cut,
        "wipe_direction": tuple(float(c) for c in ep.u),
        "normal_force": float(ep.force_level),
        "speed": float(ep.speed),
        "contact_intervals": [(float(a), float(b)) for a, b in ep.contacts],
        "unlabelled_events": [(lab, float(time)) for lab, time in ep.unlabelled],
        "frame": "sensor",
        "sampling_rate": RAW_RATE,
    }
    return frame


def _simulate_episode(
    kind: str, cut: str | None, payload: dict, rng: np.random.Generator
) -> tuple[pd.DataFrame, list[tuple[str, float]]]:
    """Simulate one raw episode of ``kind`` and return it with its timed labels."""
    ep = _Episode(kind, cut, payload)
    need = _plan_events(ep, rng)
    _timeline(ep, need, rng)
    _vertical_motion(ep, rng)
    _horizontal_motion(ep, rng)
    _sensor_orientation(ep, rng)
    _table_contact(ep, rng)
    _screws(ep, rng)
    _moveable_box(ep, rng)
    _fixed_box(ep, rng)
    values = _cut_recording(ep, _sensor_reading(ep, rng))
    ep.events.sort(key=lambda event: (event[1], event[0]))
    ep.unlabelled.sort(key=lambda event: (event[1], event[0]))
    frame = _episode_frame(ep, values)
    return frame, [(lab, float(time)) for lab, time in ep.events]
