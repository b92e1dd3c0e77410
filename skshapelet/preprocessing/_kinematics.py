"""Rigid-body kernels for force/torque preprocessing (thesis §3.3.1).

Pure functions on numpy arrays, no scikit-learn: the estimators of
:mod:`skshapelet.preprocessing._transformers` validate their input and call these.

Conventions (``docs/data_model.md``): a quaternion ``(qx, qy, qz, qw)`` (scipy's
scalar-last order) rotates sensor-frame vectors into the world frame,
``v_world = R(q) v_S``;
world z points up; a wrench is ``(fx, fy, fz, tx, ty, tz)`` in the sensor frame,
the torque taken about the sensor origin.

Row-wise arithmetic: every kernel that maps samples to samples computes each
output row from its input row with elementwise operations in a fixed order
(:func:`quaternion_norms`, :func:`rotation_matrices`, :func:`apply_rotations`),
not with ``einsum``, ``matmul`` or reductions, whose summation order may depend
on how many rows are processed at once. A sample's result is therefore bitwise
the same whether it is transformed alone, in a chunk or in a whole episode,
which is what makes streamed preprocessing equal batch preprocessing exactly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "PayloadCalibration",
    "apply_rotations",
    "calibrate_payload",
    "check_quaternions",
    "continuous_quaternions",
    "gravity_in_sensor_frame",
    "gravity_wrench",
    "normalize_quaternions",
    "quaternion_norms",
    "quaternion_signs",
    "rotate_wrench",
    "rotation_matrices",
    "task_frame_rotation",
    "task_frame_rotations",
]

#: Quaternions whose norm is below this are rejected (they encode no rotation).
QUAT_NORM_MIN = 1e-6


def quaternion_norms(quat: np.ndarray) -> np.ndarray:
    """Euclidean norm of every quaternion, row by row.

    Parameters
    ----------
    quat : ndarray of shape (n_samples, 4)

    Returns
    -------
    norms : ndarray of shape (n_samples,)

    Examples
    --------
    >>> quaternion_norms(np.array([[0.0, 0.0, 3.0, 4.0]]))
    array([5.])
    """
    x, y, z, w = quat[:, 0], quat[:, 1], quat[:, 2], quat[:, 3]
    return np.sqrt(((x * x + y * y) + z * z) + w * w)


#: Entry (i, j) of ``R(q)`` for a unit quaternion is
#: ``_R_BASE + _R_SCALE * (p[_R_FIRST] + _R_SIGN * p[_R_SECOND])`` with ``p``
#: the 16 products ``q_a q_b`` (index ``4 a + b``, order x, y, z, w): the
#: standard matrix, e.g. ``R_00 = 1 - 2 (y y + z z)``, ``R_01 = 2 (x y - w z)``.
_R_FIRST = np.array([5, 1, 2, 1, 0, 6, 2, 6, 0])     # yy xy xz | xy xx yz | xz yz xx
_R_SECOND = np.array([10, 14, 13, 14, 10, 12, 13, 12, 5])  # zz wz wy | wz zz wx | ..
_R_SIGN = np.array([1.0, -1.0, 1.0, 1.0, 1.0, -1.0, -1.0, 1.0, 1.0])
_R_SCALE = np.array([-2.0, 2.0, 2.0, 2.0, -2.0, 2.0, 2.0, 2.0, -2.0])
_R_BASE = np.array([1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0])


def rotation_matrices(quat: np.ndarray) -> np.ndarray:
    """Rotation matrices ``R(q)`` of scalar-last quaternions, row by row.

    The quaternions are scaled to unit norm first (as
    :meth:`scipy.spatial.transform.Rotation.from_quat` does); the matrix is the
    standard one of a unit quaternion, e.g. ``R_00 = 1 - 2 (q_y^2 + q_z^2)``,
    and equals scipy's ``as_matrix`` to rounding. Every entry is computed with
    elementwise operations from its own row's products, so a row's matrix is
    bitwise the same in a chunk of any size.

    Parameters
    ----------
    quat : ndarray of shape (n_samples, 4)
        ``(qx, qy, qz, qw)`` of non-zero norm.

    Returns
    -------
    matrices : ndarray of shape (n_samples, 3, 3)
        ``R(q)`` rotating sensor-frame vectors into the world frame.

    Examples
    --------
    >>> q = np.array([[0.0, 0.0, np.sin(np.pi / 4), np.cos(np.pi / 4)]])
    >>> np.round(rotation_matrices(q)[0], 12) + 0.0      # 90 degrees about z
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    norm = quaternion_norms(quat)
    if not np.all(norm >= QUAT_NORM_MIN):
        check_quaternions(quat)
    unit = quat / norm[:, None]
    products = (unit[:, :, None] * unit[:, None, :]).reshape(len(quat), 16)
    pairs = products[:, _R_FIRST] + _R_SIGN * products[:, _R_SECOND]
    return (_R_BASE + _R_SCALE * pairs).reshape(len(quat), 3, 3)


def apply_rotations(matrices: np.ndarray, vectors: np.ndarray) -> np.ndarray:
    """``matrices[k] @ vectors[k]`` for every row, as three fixed-order sums.

    Parameters
    ----------
    matrices : ndarray of shape (..., 3, 3)
    vectors : ndarray of shape (..., 3)
        Broadcast against ``matrices`` without their last axis.

    Returns
    -------
    rotated : ndarray of shape (..., 3)

    Examples
    --------
    >>> apply_rotations(np.eye(3)[None], np.array([[1.0, 2.0, 3.0]]))
    array([[1., 2., 3.]])
    """
    m = np.asarray(matrices, dtype=np.float64)
    v = np.asarray(vectors, dtype=np.float64)
    return ((m[..., 0] * v[..., 0, None] + m[..., 1] * v[..., 1, None])
            + m[..., 2] * v[..., 2, None])


def check_quaternions(quat: np.ndarray) -> None:
    """Raise a ValueError for quaternions of (near) zero norm.

    Parameters
    ----------
    quat : ndarray of shape (n_samples, 4)
        Scalar-last quaternions.

    Examples
    --------
    >>> check_quaternions(np.array([[0.0, 0.0, 0.0, 1.0]]))
    >>> check_quaternions(np.zeros((2, 4)))
    Traceback (most recent call last):
    ...
    ValueError: the orientation quaternion (qx, qy, qz, qw) has zero norm at sample 0
    """
    norm = quaternion_norms(quat)
    bad = np.flatnonzero(~(norm >= QUAT_NORM_MIN))
    if bad.size:
        raise ValueError(
            "the orientation quaternion (qx, qy, qz, qw) has zero norm at sample "
            f"{int(bad[0])}"
        )


def normalize_quaternions(quat: np.ndarray) -> np.ndarray:
    """Scale every quaternion to unit norm.

    Parameters
    ----------
    quat : ndarray of shape (n_samples, 4)

    Returns
    -------
    unit : ndarray of shape (n_samples, 4)

    Examples
    --------
    >>> normalize_quaternions(np.array([[0.0, 0.0, 0.0, 2.0]]))
    array([[0., 0., 0., 1.]])
    """
    check_quaternions(quat)
    return quat / quaternion_norms(quat)[:, None]


def quaternion_signs(quat: np.ndarray, previous: np.ndarray | None = None,
                     previous_sign: float = 1.0) -> np.ndarray:
    """Signs that make consecutive quaternions lie in the same hemisphere.

    ``q`` and ``-q`` are the same rotation; recorders (ROS tf among them) may
    switch between them. A sign flips wherever the dot product of a
    quaternion with its predecessor is negative.

    Parameters
    ----------
    quat : ndarray of shape (n_samples, 4)
    previous : ndarray of shape (4,), optional
        The quaternion before the first one (as given, before any sign
        change), for a stream processed in chunks.
    previous_sign : float, default=1.0
        The sign that ``previous`` received.

    Returns
    -------
    signs : ndarray of shape (n_samples,)
        ``+1.0`` or ``-1.0`` per quaternion.

    Examples
    --------
    >>> q = np.array([[0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, -1.0]])
    >>> quaternion_signs(q)
    array([ 1., -1.])
    >>> quaternion_signs(q[1:], previous=q[0])
    array([-1.])
    """
    quat = np.asarray(quat, dtype=np.float64)
    if previous is not None:
        ext = np.vstack([np.asarray(previous, dtype=np.float64)[None], quat])
    else:
        ext = quat
        if len(quat) == 0:
            return np.ones(0)
    a, b = ext[1:], ext[:-1]
    dots = ((a[:, 0] * b[:, 0] + a[:, 1] * b[:, 1]) + a[:, 2] * b[:, 2]
            ) + a[:, 3] * b[:, 3]
    parity = np.concatenate([[0], np.cumsum(dots < 0) % 2])
    signs = np.where(parity == 1, -previous_sign, previous_sign)
    return signs[1:] if previous is not None else signs


def continuous_quaternions(quat: np.ndarray) -> np.ndarray:
    """Flip signs so that consecutive quaternions lie in the same hemisphere.

    Filtering across a sign switch would average ``q`` with ``-q`` (a
    quaternion near zero), so resampling makes the sign continuous first
    (:func:`quaternion_signs`).

    Parameters
    ----------
    quat : ndarray of shape (n_samples, 4)

    Returns
    -------
    continuous : ndarray of shape (n_samples, 4)
        The same rotations, ``dot(q[k], q[k - 1]) >= 0`` for every k.

    Examples
    --------
    >>> q = np.array([[0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, -1.0]])
    >>> continuous_quaternions(q)
    array([[0., 0., 0., 1.],
           [0., 0., 0., 1.]])
    """
    quat = np.asarray(quat, dtype=np.float64)
    return quat * quaternion_signs(quat)[:, None] + 0.0


def gravity_in_sensor_frame(quat: np.ndarray, gravity: np.ndarray) -> np.ndarray:
    """Gravity seen from the sensor, ``g_S = R(q)^T g`` per sample.

    Parameters
    ----------
    quat : ndarray of shape (n_samples, 4)
        Scalar-last quaternions rotating sensor-frame vectors into the world.
    gravity : ndarray of shape (3,)
        Gravitational acceleration in the world frame, e.g. ``(0, 0, -9.81)``.

    Returns
    -------
    g_sensor : ndarray of shape (n_samples, 3)

    Examples
    --------
    >>> # sensor rotated by 90 degrees about world x: its y axis points down
    >>> q = np.array([[np.sin(np.pi / 4), 0.0, 0.0, np.cos(np.pi / 4)]])
    >>> np.round(gravity_in_sensor_frame(q, np.array([0.0, 0.0, -9.81])), 6)
    array([[ 0.  , -9.81,  0.  ]])
    """
    g0, g1, g2 = (float(c) for c in np.asarray(gravity, dtype=np.float64))
    # R^T g: row i of the result is column i of R dotted with g, fixed order
    r = rotation_matrices(quat)
    return (r[:, 0, :] * g0 + r[:, 1, :] * g1) + r[:, 2, :] * g2


def gravity_wrench(
    g_sensor: np.ndarray, mass: float, first_moment: np.ndarray
) -> np.ndarray:
    """Wrench of a static payload, thesis Eq. 3.11.

    ``f_g = m g_S`` and ``tau_g = c x f_g = (m c) x g_S``.

    Parameters
    ----------
    g_sensor : ndarray of shape (n_samples, 3)
        Gravity in the sensor frame (:func:`gravity_in_sensor_frame`).
    mass : float
        Payload mass ``m`` (kg).
    first_moment : ndarray of shape (3,)
        ``m c``: mass times centre of mass in the sensor frame (kg m).

    Returns
    -------
    wrench : ndarray of shape (n_samples, 6)
        ``(fx, fy, fz, tx, ty, tz)`` caused by the payload (N, N m).

    Examples
    --------
    >>> g = np.array([[0.0, 0.0, -9.81]])
    >>> gravity_wrench(g, 1.0, np.array([0.1, 0.0, 0.0]))
    array([[ 0.   ,  0.   , -9.81 ,  0.   ,  0.981,  0.   ]])
    """
    a0, a1, a2 = (float(c) for c in np.asarray(first_moment, dtype=np.float64))
    g0, g1, g2 = g_sensor[:, 0], g_sensor[:, 1], g_sensor[:, 2]
    out = np.empty((len(g_sensor), 6))
    out[:, :3] = mass * g_sensor
    # (m c) x g_S, component by component (row-wise, like np.cross)
    out[:, 3] = a1 * g2 - a2 * g1
    out[:, 4] = a2 * g0 - a0 * g2
    out[:, 5] = a0 * g1 - a1 * g0
    return out


def _skew(v: np.ndarray) -> np.ndarray:
    """Cross-product matrices ``[v]_x`` (``[v]_x w = v x w``) of rows of ``v``."""
    out = np.zeros(v.shape[:-1] + (3, 3))
    out[..., 0, 1], out[..., 0, 2] = -v[..., 2], v[..., 1]
    out[..., 1, 0], out[..., 1, 2] = v[..., 2], -v[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -v[..., 1], v[..., 0]
    return out


def _spread(regressor: np.ndarray, centre: bool) -> float:
    """Smallest singular value per sample of a (centred) stacked regressor.

    ``regressor`` is ``(n_samples, 3, k)``, built from unit gravity directions.
    Centring removes what a constant bias can absorb.
    """
    n = regressor.shape[0]
    if centre:
        regressor = regressor - regressor.mean(axis=0)
    sv = np.linalg.svd(regressor.reshape(3 * n, -1), compute_uv=False)
    return float(sv[-1] / np.sqrt(n))


def _solve(regressor, target: np.ndarray, fit_bias: bool) -> tuple[np.ndarray, float]:
    """Least squares of ``target`` (n, 3) on an ``(n, 3, k)`` regressor and a bias.

    ``regressor`` None: no unknown but the bias (if ``fit_bias``). Returns the
    solution (regressor coefficients, then the bias) and the rms residual (of
    ``target`` itself when there is nothing to fit).
    """
    n = target.shape[0]
    blocks = [] if regressor is None else [regressor]
    if fit_bias:
        blocks.append(np.broadcast_to(np.eye(3), (n, 3, 3)))
    if not blocks:
        return np.zeros(0), float(np.sqrt(np.mean(target**2)))
    design = np.concatenate(blocks, axis=2).reshape(3 * n, -1)
    rhs = target.reshape(3 * n)
    coef, *_ = np.linalg.lstsq(design, rhs, rcond=None)
    residual = rhs - design @ coef
    return coef, float(np.sqrt(np.mean(residual**2)))


@dataclass(frozen=True)
class PayloadCalibration:
    """Result of :func:`calibrate_payload`.

    Attributes
    ----------
    mass : float
        Payload mass (kg).
    center_of_mass : ndarray of shape (3,)
        Centre of mass in the sensor frame (m).
    bias : ndarray of shape (6,)
        Constant sensor offset ``(fx, fy, fz, tx, ty, tz)``.
    residual : ndarray of shape (2,)
        Root mean square residual of the force (N) and torque (N m) fits.
    pose_spread : float
        The identifiability measure compared with ``min_pose_spread``.
    """

    mass: float
    center_of_mass: np.ndarray
    bias: np.ndarray
    residual: np.ndarray
    pose_spread: float


def calibrate_payload(
    g_sensor: np.ndarray,
    wrench: np.ndarray,
    *,
    mass: float | None = None,
    center_of_mass: np.ndarray | None = None,
    bias: np.ndarray | None = None,
    min_pose_spread: float = 0.05,
    require_positive_mass: bool = True,
) -> PayloadCalibration:
    """Estimate payload mass, centre of mass and sensor bias by least squares.

    A contact-free static reading is ``f = m g_S + b_f`` and
    ``tau = (m c) x g_S + b_tau = -[g_S]_x (m c) + b_tau`` (Eq. 3.11 plus a
    constant bias). Both are linear: the force in ``(m, b_f)`` and the torque in
    ``(m c, b_tau)``, so two linear least-squares problems give the payload;
    ``c = (m c) / m``. Unknowns given as arguments are held fixed.

    Identifiability: a constant bias absorbs whatever does not change between
    poses, so the gravity direction seen by the sensor must vary. The force fit
    needs two distinct directions, the torque fit three (two span only one
    tilt axis), and rotations about the vertical change nothing. The measure is
    the smallest singular value, per sample, of the centred regressor built from
    unit gravity directions (for the torque fit the second principal spread of
    the directions, about the rms tilt in radians); below ``min_pose_spread``
    the fit is refused instead of returning garbage.

    Parameters
    ----------
    g_sensor : ndarray of shape (n_samples, 3)
        Gravity in the sensor frame of every calibration sample.
    wrench : ndarray of shape (n_samples, 6)
        Measured ``(fx, fy, fz, tx, ty, tz)`` of the same contact-free samples.
    mass : float, optional
        Known mass (kg); estimated when None.
    center_of_mass : ndarray of shape (3,), optional
        Known centre of mass (m, sensor frame); estimated when None.
    bias : ndarray of shape (6,), optional
        Known sensor bias; estimated when None.
    min_pose_spread : float, default=0.05
        Smallest accepted identifiability measure (see above).
    require_positive_mass : bool, default=True
        Raise when the estimated mass is not positive; False returns the fit
        anyway (used while screening calibration samples for contacts).

    Returns
    -------
    calibration : PayloadCalibration

    Raises
    ------
    ValueError
        When the poses do not identify the unknowns, or the estimated mass is
        not positive (typically a quaternion or gravity sign convention error).

    Examples
    --------
    >>> from scipy.spatial.transform import Rotation
    >>> q = Rotation.random(50, random_state=0).as_quat()
    >>> g = gravity_in_sensor_frame(q, np.array([0.0, 0.0, -9.81]))
    >>> w = gravity_wrench(g, 0.8, 0.8 * np.array([0.0, 0.01, 0.05])) + 0.5
    >>> cal = calibrate_payload(g, w)
    >>> round(cal.mass, 6), np.round(cal.center_of_mass, 6), np.round(cal.bias, 6)
    (0.8, array([0.  , 0.01, 0.05]), array([0.5, 0.5, 0.5, 0.5, 0.5, 0.5]))
    """
    g_sensor = np.asarray(g_sensor, dtype=np.float64)
    wrench = np.asarray(wrench, dtype=np.float64)
    n = g_sensor.shape[0]
    if n == 0:
        raise ValueError("there are no calibration samples")
    g_norm = np.linalg.norm(g_sensor, axis=1)
    if not np.all(g_norm > 0):
        raise ValueError("gravity must not be the zero vector")
    unit = g_sensor / g_norm[:, None]
    force, torque = wrench[:, :3], wrench[:, 3:]
    fit_bias = bias is None
    bias_out = np.zeros(6) if fit_bias else np.asarray(bias, float).copy()

    # Force: f - b_f(known) = g_S m + b_f, unknowns (m?, b_f?).
    spreads = []
    target = force - (0.0 if fit_bias else bias_out[:3])
    if mass is None:
        spreads.append(_spread(unit[:, :, None], fit_bias))
    else:
        target = target - float(mass) * g_sensor
    coef, force_rms = _solve(g_sensor[:, :, None] if mass is None else None,
                             target, fit_bias)
    if mass is None:
        mass, coef = float(coef[0]), coef[1:]
    if fit_bias:
        bias_out[:3] = coef

    # Torque: tau - b_tau(known) = -[g_S]_x (m c) + b_tau, unknowns (m c?, b_tau?).
    target = torque - (0.0 if fit_bias else bias_out[3:])
    com = None if center_of_mass is None else np.asarray(center_of_mass, float)
    if com is None:
        spreads.append(_spread(-_skew(unit), fit_bias))
    else:
        target = target - np.cross(float(mass) * com, g_sensor)
    spread = min(spreads) if spreads else float("inf")
    if spread < min_pose_spread:
        raise ValueError(
            "the calibration samples do not identify the payload: the direction "
            "of gravity in the sensor frame hardly varies between them (pose "
            f"spread {spread:.3g} < min_pose_spread={min_pose_spread:g}). The "
            "force fit needs at least 2 and the torque fit at least 3 distinct "
            "sensor orientations tilted against gravity (rotations about the "
            "vertical do not count). Record contact-free samples in more "
            "orientations, or give mass and center_of_mass"
        )
    coef, torque_rms = _solve(-_skew(g_sensor) if com is None else None, target,
                              fit_bias)
    if com is None:
        moment, coef = coef[:3], coef[3:]
    if fit_bias:
        bias_out[3:] = coef
    if require_positive_mass and not mass > 0:
        raise ValueError(
            f"the estimated payload mass is {mass:.4g} kg, not positive; check "
            "that the quaternions rotate sensor-frame vectors into the world frame "
            "(scalar-last qx qy qz qw) and the sign of gravity, and that the "
            "calibration samples are contact-free"
        )
    if com is None:
        com = moment / mass if mass != 0 else np.zeros(3)
    return PayloadCalibration(
        mass=float(mass),
        center_of_mass=np.asarray(com, dtype=np.float64),
        bias=bias_out,
        residual=np.array([force_rms, torque_rms]),
        pose_spread=spread,
    )


def task_frame_rotations(directions: np.ndarray) -> np.ndarray:
    """Rotations ``T_{A<-0}`` of many motion directions, row by row, Eq. 3.12.

    For a direction ``d``: ``x = (d_x, d_y, 0) / |(d_x, d_y)|`` along the
    motion in the table plane (world z is orthogonal to the table),
    ``z = (0, 0, -1)`` into the table and ``y = z x x / |z x x|``; the rows of
    ``T`` are ``x, y, z``.

    Parameters
    ----------
    directions : ndarray of shape (n, 2) or (n, 3)
        Motion directions in the world frame; vertical components are ignored.

    Returns
    -------
    rotations : ndarray of shape (n, 3, 3)
        Proper rotation matrices (determinant 1).

    Raises
    ------
    ValueError
        When a direction has no component in the table plane.

    Examples
    --------
    >>> task_frame_rotations(np.array([[0.0, 2.0], [1.0, 0.0]]))[:, 0]
    array([[0., 1., 0.],
           [1., 0., 0.]])
    """
    d = np.asarray(directions, dtype=np.float64)
    norm = np.hypot(d[:, 0], d[:, 1])
    if not np.all(norm > 0):
        raise ValueError("the motion direction has no component in the table plane")
    ux, uy = d[:, 0] / norm, d[:, 1] / norm
    # y = z x x = (ux_y, -ux_x, 0) for z = (0, 0, -1), scaled to unit length
    ynorm = np.hypot(uy, ux)
    out = np.zeros((len(d), 3, 3))
    out[:, 0, 0], out[:, 0, 1] = ux, uy
    out[:, 1, 0], out[:, 1, 1] = uy / ynorm, -ux / ynorm
    out[:, 2, 2] = -1.0
    return out + 0.0  # + 0.0 turns -0.0 into 0.0


def task_frame_rotation(direction: np.ndarray) -> np.ndarray:
    """Rotation ``T_{A<-0}`` from the world frame into the task frame, Eq. 3.12.

    ``x`` is the motion direction projected onto the table plane (world z is
    orthogonal to the table), ``z = (0, 0, -1)`` points into the table and
    ``y = z x x / |z x x|``; the rows of ``T`` are ``x, y, z``
    (:func:`task_frame_rotations` for one direction).

    Parameters
    ----------
    direction : ndarray of shape (2,) or (3,)
        Motion direction in the world frame, e.g. ``v_e - v_s``; its vertical
        component is ignored.

    Returns
    -------
    rotation : ndarray of shape (3, 3)
        A proper rotation matrix (determinant 1).

    Raises
    ------
    ValueError
        When the direction has no component in the table plane.

    Examples
    --------
    >>> task_frame_rotation(np.array([0.0, 2.0, 0.5]))
    array([[ 0.,  1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0., -1.]])
    """
    d = np.asarray(direction, dtype=np.float64)
    return task_frame_rotations(d[None, :2])[0]


def rotate_wrench(
    quat: np.ndarray, wrench: np.ndarray, world_to_task: np.ndarray
) -> np.ndarray:
    """Express sensor-frame wrenches in the task frame, Eq. 3.13.

    ``F_A = T_{A<-0} R(q) F_S`` and the same for the torque, per sample.

    Parameters
    ----------
    quat : ndarray of shape (n_samples, 4)
        Scalar-last quaternions rotating sensor-frame vectors into the world.
    wrench : ndarray of shape (n_samples, 6)
        ``(fx, fy, fz, tx, ty, tz)`` in the sensor frame.
    world_to_task : ndarray of shape (3, 3) or (n_samples, 3, 3)
        ``T_{A<-0}`` from :func:`task_frame_rotation`, one for all samples or
        one per sample.

    Returns
    -------
    wrench_task : ndarray of shape (n_samples, 6)

    Examples
    --------
    >>> q = np.array([[0.0, 0.0, 0.0, 1.0]])   # sensor aligned with the world
    >>> T = task_frame_rotation(np.array([1.0, 0.0]))
    >>> rotate_wrench(q, np.array([[1.0, 2, 3, 4, 5, 6]]), T)
    array([[ 1., -2., -3.,  4., -5., -6.]])
    """
    rotation = np.asarray(world_to_task, dtype=np.float64)
    pair = np.asarray(wrench, dtype=np.float64).reshape(len(wrench), 2, 3)
    # F_A = T (R(q) F_S): the sensor rotation, then the task-frame rotation,
    # applied to the force and the torque together (row-wise, fixed order)
    world = apply_rotations(rotation_matrices(quat)[:, None], pair)
    task = apply_rotations(rotation if rotation.ndim == 2 else rotation[:, None],
                           world)
    return task.reshape(len(wrench), 6)

