"""Preprocessing transformers for raw robot force/torque episodes (thesis §3.3.1).

Three scikit-learn transformers on collections of episodes (``docs/data_model.md``):

- :class:`GravityCompensator` removes the payload's weight (Eq. 3.11) and the
  sensor bias, and calibrates both from contact-free samples;
- :class:`TaskFrameTransformer` rotates forces and torques from the sensor frame
  into the task frame (Eq. 3.12-3.13);
- :class:`Downsampler` resamples anti-aliased (500 Hz -> 25 Hz), zero-phase for
  recorded episodes or causal (``causal=True``) for streams.

Every transformer also streams (``reset_stream``, ``stream_transform``),
giving bitwise the rows of ``transform`` in any chunking.

They compose in a :class:`~sklearn.pipeline.Pipeline` before the detector. The
numerical kernels live in :mod:`skshapelet.preprocessing._kinematics` and
:mod:`skshapelet.preprocessing._resample`; this module validates and loops over
episodes.

Input is validated by :func:`skshapelet.core._data.check_collection`, not by
:func:`sklearn.utils.validation.validate_data`: a collection is ragged (a list
of episodes of different lengths) or 3-D, carries a time index and named
channels, and the output must keep the input's kind, none of which
``validate_data`` (2-D tabular ``X``) supports.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from numbers import Integral, Real

import numpy as np
from sklearn import get_config
from sklearn.base import BaseEstimator, TransformerMixin
from sklearn.utils.validation import check_is_fitted

from ..core._compat import Interval, StrOptions
from ..core._compat import fit_context as _fit_context
from ..core._config import FT_CHANNELS, POS_CHANNELS, QUAT_CHANNELS
from ..core._data import FRAMES, Collection, check_collection
from ..detect._gaps import default_gap_tolerance
from ..detect._incremental import OnlineStepError
from ._kinematics import (
    calibrate_payload,
    continuous_quaternions,
    gravity_in_sensor_frame,
    gravity_wrench,
    normalize_quaternions,
    quaternion_signs,
    rotate_wrench,
    task_frame_rotation,
    task_frame_rotations,
)
from ._resample import (
    RATIO_RTOL,
    CausalDecimator,
    check_regular,
    infer_sampling_rate,
    rational_ratio,
    resample,
    uniform_grid,
)

__all__ = ["GravityCompensator", "TaskFrameTransformer", "Downsampler"]

_POSE_CHANNELS = QUAT_CHANNELS + POS_CHANNELS


@contextmanager
def _episode(i: int, sep: str = ": ") -> Iterator[None]:
    """Prefix ValueErrors of the kernels with ``episode <i>``."""
    try:
        yield
    except ValueError as exc:
        raise ValueError(f"episode {i}{sep}{exc}") from None


def _vector(value, size: int, name: str) -> np.ndarray:
    """Return a parameter as a finite float vector of ``size`` values."""
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be {size} finite numbers, got "
                         f"{value!r}") from None
    if arr.shape != (size,) or not np.all(np.isfinite(arr)):
        raise ValueError(
            f"{name} must be {size} finite numbers, got {value!r}"
        )
    return arr


def _episodes(collection: Collection):
    """Enumerate ``(values, times)`` of the episodes."""
    return enumerate(zip(collection.values, collection.times, strict=True))


def _indices(channels: Sequence[str], names: Sequence[str]) -> list[int]:
    return [channels.index(c) for c in names]


def _index(positions: Sequence[int]):
    """A slice for consecutive positions (a view when indexing), else a list."""
    positions = list(positions)
    if positions and positions == list(range(positions[0], positions[-1] + 1)):
        return slice(positions[0], positions[-1] + 1)
    return positions


def _columns(channels: Sequence[str], out_channels: Sequence[str]):
    """Where the F/T, orientation and output columns are, and F/T in the output.

    Returns ``(ft, quat, keep, ft_out)``: indices (slices where consecutive)
    of the F/T and quaternion columns of the input, of the output columns in
    the input, and of the F/T columns in the output.
    """
    channels, out_channels = list(channels), list(out_channels)
    return (_index(_indices(channels, FT_CHANNELS)),
            _index(_indices(channels, QUAT_CHANNELS)),
            _index(_indices(channels, out_channels)),
            _index(_indices(out_channels, FT_CHANNELS)))


#: Attributes holding a stream's state (set by reset_stream/stream_transform).
_STREAM_STATE = ("_stream", "_stream_columns", "_stream_rotation", "_stream_first",
                 "_stream_pos")


class _CollectionTransformer(TransformerMixin, BaseEstimator,
                             auto_wrap_output_keys=None):
    """Template of the collection transformers: validate once, then compute.

    ``fit`` validates ``X`` with :func:`~skshapelet.core._data.check_collection`,
    calls ``_fit(collection)`` and records ``n_features_in_`` and
    ``feature_names_in_`` (the channel names); ``transform`` validates ``X``
    against those channels, calls ``_transform(collection)``, which returns
    per-episode values, times and output channel names, and gives the result
    the kind of the input (or DataFrames under ``set_output(transform="pandas")``).

    scikit-learn's automatic output wrapping handles 2-D arrays only, so it is
    switched off (``auto_wrap_output_keys=None``) and :meth:`set_output` is
    implemented here on the same ``_sklearn_output_config`` attribute, which
    :func:`~sklearn.base.clone` and :class:`~sklearn.pipeline.Pipeline` honour.
    """

    _parameter_constraints: dict = {"channels": [None, "array-like"]}

    def __init_subclass__(cls, **kwargs):
        # Subclasses too: no automatic 2-D wrapping of transform/fit_transform.
        kwargs["auto_wrap_output_keys"] = None
        super().__init_subclass__(**kwargs)

    # ----------------------------------------------------------------- hooks
    def _numpy_rate(self) -> float:
        """Return the sampling rate (Hz) that gives numpy input its time base."""
        return float(self.sampling_rate)

    def _fit(self, collection: Collection) -> None:
        """Learn from a validated collection (default: nothing)."""

    def _transform(self, collection: Collection):
        """Return ``(values, times, channels)`` of the output."""
        raise NotImplementedError

    def _feature_names_out(self, channels: tuple[str, ...]) -> tuple[str, ...]:
        return channels

    # ------------------------------------------------------------ machinery
    def _check_collection(self, X, *, reset: bool) -> Collection:
        if reset:
            channels = (
                None if self.channels is None else [str(c) for c in self.channels]
            )
        else:
            channels = list(self.feature_names_in_)
        return check_collection(X, sampling_rate=self._numpy_rate(),
                                channels=channels)

    def _pandas_output(self) -> bool:
        config = getattr(self, "_sklearn_output_config", {}).get(
            "transform", get_config()["transform_output"]
        )
        if config not in ("default", "pandas"):
            raise ValueError(
                f"{type(self).__name__} returns a list of pandas DataFrames or "
                f"numpy arrays; transform output {config!r} is not supported"
            )
        return config == "pandas"

    @_fit_context(prefer_skip_nested_validation=True)
    def fit(self, X, y=None):
        """Validate the collection and fit the transformer.

        Parameters
        ----------
        X : list of DataFrame, list of ndarray or ndarray of shape \
(n_episodes, n_samples, n_channels)
            The episodes.
        y : None
            Ignored; present for Pipeline compatibility.

        Returns
        -------
        self : object
            The fitted transformer.
        """
        collection = self._check_collection(X, reset=True)
        for name in _STREAM_STATE:   # a refit forgets any stream
            self.__dict__.pop(name, None)
        self._fit(collection)
        self.n_features_in_ = collection.n_channels
        self.feature_names_in_ = np.asarray(collection.channels, dtype=object)
        return self

    def transform(self, X):
        """Transform every episode of a collection.

        Parameters
        ----------
        X : list of DataFrame, list of ndarray or ndarray of shape \
(n_episodes, n_samples, n_channels)
            Episodes with the channels seen in ``fit`` (DataFrame columns in
            any order).

        Returns
        -------
        X_out : list of DataFrame, list of ndarray or ndarray
            The kind of ``X`` (a 3-D array stays 3-D when all output lengths
            agree); a list of DataFrames with a ``time`` index when pandas
            output is set.
        """
        check_is_fitted(self)
        collection = self._check_collection(X, reset=False)
        values, times, channels = self._transform(collection)
        kind = FRAMES if self._pandas_output() else None
        return collection.wrap(values, times, channels, kind=kind)

    def get_feature_names_out(self, input_features=None) -> np.ndarray:
        """Names of the output channels.

        Parameters
        ----------
        input_features : array-like of str, optional
            Must equal ``feature_names_in_`` when given.

        Returns
        -------
        feature_names_out : ndarray of str objects
        """
        check_is_fitted(self, "n_features_in_")
        if input_features is not None:
            names = [str(c) for c in input_features]
            if names != list(self.feature_names_in_):
                raise ValueError(
                    f"input_features {names} differ from feature_names_in_ "
                    f"{list(self.feature_names_in_)}"
                )
        names = self._feature_names_out(tuple(self.feature_names_in_))
        return np.asarray(names, dtype=object)

    def set_output(self, *, transform=None):
        """Set the output container of ``transform`` and ``fit_transform``.

        Parameters
        ----------
        transform : {"default", "pandas"}, optional
            ``"pandas"``: a list of DataFrames with a ``time`` index, also for
            numpy input; ``"default"``: the kind of the input; None: unchanged.

        Returns
        -------
        self : object
        """
        if transform is None:
            return self
        if transform not in ("default", "pandas"):
            raise ValueError(
                f"transform must be 'default' or 'pandas', got {transform!r}"
            )
        if not hasattr(self, "_sklearn_output_config"):
            self._sklearn_output_config = {}
        self._sklearn_output_config["transform"] = transform
        return self

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.requires_fit = True
        # Collections of episodes (ragged lists or 3-D arrays), not tabular X.
        tags.input_tags.two_d_array = False
        tags.input_tags.three_d_array = True
        tags.input_tags.allow_nan = False
        tags.target_tags.required = False
        return tags


def _require(channels: Sequence[str], names: Sequence[str], what: str,
             why: str) -> None:
    """Raise a ValueError naming the missing columns."""
    missing = [c for c in names if c not in channels]
    if missing:
        hint = ""
        if all(c in FT_CHANNELS or c.startswith("ch") for c in channels):
            hint = ("; numpy episodes get default names, pass channels=[...] to "
                    "name their columns, e.g. channels=['fx', 'fy', 'fz', 'tx', "
                    "'ty', 'tz', 'qx', 'qy', 'qz', 'qw', 'px', 'py', 'pz']")
        raise ValueError(
            f"episode 0 has no {what} columns {missing}: {why}; its channels are "
            f"{list(channels)}{hint}"
        )


_WHY_QUAT = ("the sensor orientation per sample is needed as scalar-last "
             "quaternion columns qx qy qz qw rotating sensor-frame vectors into "
             "the world frame")


#: Screening of calibration samples: an episode is left out when its force rms
#: residual exceeds this many times the median episode's (and the median plus
#: this many robust standard deviations).
_OUTLIER_FACTOR = 3.0
_OUTLIER_SIGMAS = 5.0


def _contact_free_episodes(g_parts, w_parts, fixed, max_rounds=5):
    """Episodes whose calibration samples fit one static payload.

    A recording that starts in contact (a cut recording, a tool resting on the
    table) spoils the least-squares payload fit of every episode. Fit on all,
    measure each episode's force residual, drop the episodes far above the
    median (both ``_OUTLIER_FACTOR`` times it and ``_OUTLIER_SIGMAS`` robust
    standard deviations above it), refit, until nothing changes.
    """
    use = np.array([len(g) > 0 for g in g_parts])
    for _ in range(max_rounds):
        if use.sum() < 2:
            break
        cal = calibrate_payload(
            np.concatenate([g for g, u in zip(g_parts, use) if u]),
            np.concatenate([w for w, u in zip(w_parts, use) if u]),
            require_positive_mass=False, **fixed)
        moment = cal.mass * cal.center_of_mass
        rms = np.array([
            np.sqrt(np.mean((w[:, :3] - gravity_wrench(g, cal.mass, moment)[:, :3]
                             - cal.bias[:3]) ** 2)) if len(g) else np.inf
            for g, w in zip(g_parts, w_parts)])
        med = float(np.median(rms[use]))
        mad = 1.4826 * float(np.median(np.abs(rms[use] - med)))
        limit = max(_OUTLIER_FACTOR * med, med + _OUTLIER_SIGMAS * mad)
        new = np.isfinite(rms) & (rms <= limit)
        if np.array_equal(new, use) or new.sum() < 2:
            break
        use = new
    return use


class GravityCompensator(_CollectionTransformer):
    """Remove the payload's weight and the sensor bias from F/T readings.

    Subtracts ``f_g = m g_S`` and ``tau_g = c x f_g`` (thesis Eq. 3.11), with
    ``g_S = R(q)^T g`` the gravity seen by the sensor at every sample
    (``R(q)`` from the ``qx qy qz qw`` columns), and the sensor's constant bias.
    With ``mass=None`` (the default) ``fit`` calibrates: it estimates mass,
    centre of mass and bias by linear least squares from contact-free samples,
    which must span several sensor orientations.

    Parameters
    ----------
    mass : float, optional
        Payload mass (kg) below the sensor (gripper, tool); estimated in ``fit``
        when None.
    center_of_mass : array-like of shape (3,), optional
        Payload centre of mass in the sensor frame (m); estimated in ``fit``
        when None.
    gravity : array-like of shape (3,), default=(0, 0, -9.81)
        Gravitational acceleration in the world frame (m/s²), world z up.
    bias : array-like of shape (6,), "estimate" or None, default=None
        Constant sensor offset ``(fx, fy, fz, tx, ty, tz)`` to subtract.
        None: estimated when ``mass`` or ``center_of_mass`` is, else zero;
        ``"estimate"``: estimated from the calibration samples also with a
        known payload.
    calibration_duration : float, default=0.5
        Without ``calibration_column``, the first ``calibration_duration``
        seconds of every episode are the contact-free calibration samples.
    calibration_column : str, optional
        A boolean (0/1) channel marking the contact-free calibration samples.
        It must be present in ``transform`` too and is dropped from the output.
    min_pose_spread : float, default=0.05
        Smallest accepted spread of the gravity direction over the calibration
        samples (about the rms tilt between poses in radians, see Notes); below
        it ``fit`` refuses to calibrate.
    keep_pose : bool, default=True
        Keep the orientation and position columns in the output (the
        :class:`TaskFrameTransformer` needs them next).
    channels : sequence of str, optional
        Names of the columns of numpy episodes, e.g.
        ``["fx", "fy", "fz", "tx", "ty", "tz", "qx", "qy", "qz", "qw"]``;
        DataFrame episodes must have these columns.
    sampling_rate : float, default=25.0
        Sampling rate of numpy episodes (Hz), used for ``calibration_duration``
        and for the time index of pandas output.

    Attributes
    ----------
    mass_ : float
        Payload mass used (kg).
    center_of_mass_ : ndarray of shape (3,)
        Payload centre of mass used (m, sensor frame).
    bias_ : ndarray of shape (6,)
        Sensor bias subtracted (N, N m).
    residual_ : ndarray of shape (2,)
        Root mean square residual of the calibration fit for the force (N) and
        the torque (N m); NaN when nothing was estimated. Much more than the
        sensor noise means contacts or motion in the calibration samples.
    pose_spread_ : float
        Identifiability of the calibration (compared with
        ``min_pose_spread``); NaN when nothing was estimated.
    n_calibration_samples_ : int
        Number of samples used to calibrate (0 when nothing was estimated).
    calibration_outliers_ : ndarray of int
        Episodes left out of the calibration because their calibration samples
        do not fit a static payload (a warning names them); empty when nothing
        was estimated.
    n_features_in_ : int
        Number of input channels.
    feature_names_in_ : ndarray of str objects
        Input channel names.

    See Also
    --------
    TaskFrameTransformer : The next step, rotating F/T into the task frame.

    Notes
    -----
    A static contact-free reading is ``f = m g_S + b_f`` and
    ``tau = (m c) x g_S + b_tau``: linear in ``(m, b_f)`` and in
    ``(m c, b_tau)``, two linear least-squares problems. The bias absorbs
    whatever does not change between poses, so the gravity direction in the
    sensor frame must vary: at least two directions for the force and three
    for the torque, tilted against gravity (rotating about the vertical changes
    nothing). ``fit`` measures this as the smallest singular value, per sample,
    of the centred regressor built from unit gravity directions and raises a
    ValueError below ``min_pose_spread`` rather than return an arbitrary
    payload. Accelerations are neglected (static model, as in the thesis,
    which found the dynamic model worse with joint-state velocities).

    References
    ----------
    Thesis §3.3.1.1, Eq. 3.11.

    Examples
    --------
    >>> import numpy as np, pandas as pd
    >>> from scipy.spatial.transform import Rotation
    >>> q = Rotation.random(200, random_state=0).as_quat()   # 200 static poses
    >>> g = Rotation.from_quat(q).apply([0, 0, -9.81], inverse=True)
    >>> m, c = 0.9, np.array([0.0, 0.01, 0.06])
    >>> ft = np.hstack([m * g, np.cross(m * c, g)]) + [0.3, -0.2, 0.1, 0.01, 0, 0]
    >>> cols = ["fx", "fy", "fz", "tx", "ty", "tz", "qx", "qy", "qz", "qw"]
    >>> df = pd.DataFrame(np.hstack([ft, q]), columns=cols,
    ...                   index=pd.Index(np.arange(200) / 500, name="time"))
    >>> comp = GravityCompensator(calibration_duration=1.0).fit([df])
    >>> round(comp.mass_, 6), np.round(comp.center_of_mass_, 6)
    (0.9, array([0.  , 0.01, 0.06]))
    >>> out = comp.transform([df])[0]
    >>> bool(np.abs(out[["fx", "fy", "fz", "tx", "ty", "tz"]]).max().max() < 1e-9)
    True
    """

    _parameter_constraints: dict = {
        **_CollectionTransformer._parameter_constraints,
        "mass": [Interval(Real, 0, None, closed="neither"), None],
        "center_of_mass": ["array-like", None],
        "gravity": ["array-like"],
        "bias": ["array-like", StrOptions({"estimate"}), None],
        "calibration_duration": [Interval(Real, 0, None, closed="neither")],
        "calibration_column": [str, None],
        "min_pose_spread": [Interval(Real, 0, None, closed="left")],
        "keep_pose": ["boolean"],
        "sampling_rate": [Interval(Real, 0, None, closed="neither")],
    }

    def __init__(
        self,
        mass=None,
        center_of_mass=None,
        gravity=(0.0, 0.0, -9.81),
        *,
        bias=None,
        calibration_duration=0.5,
        calibration_column=None,
        min_pose_spread=0.05,
        keep_pose=True,
        channels=None,
        sampling_rate=25.0,
    ):
        self.mass = mass
        self.center_of_mass = center_of_mass
        self.gravity = gravity
        self.bias = bias
        self.calibration_duration = calibration_duration
        self.calibration_column = calibration_column
        self.min_pose_spread = min_pose_spread
        self.keep_pose = keep_pose
        self.channels = channels
        self.sampling_rate = sampling_rate

    def _fit(self, collection: Collection) -> None:
        channels = collection.channels
        _require(channels, FT_CHANNELS, "force/torque",
                 "GravityCompensator corrects fx fy fz tx ty tz")
        _require(channels, QUAT_CHANNELS, "orientation", _WHY_QUAT)
        gravity = _vector(self.gravity, 3, "gravity")
        if not np.linalg.norm(gravity) > 0:
            raise ValueError("gravity must not be the zero vector")
        com = (None if self.center_of_mass is None
               else _vector(self.center_of_mass, 3, "center_of_mass"))
        if isinstance(self.bias, str):
            known_bias = None
        elif self.bias is None:
            known_bias = None if self.mass is None or com is None else np.zeros(6)
        else:
            known_bias = _vector(self.bias, 6, "bias")
        col = self.calibration_column
        if col is not None:
            if col not in channels:
                raise ValueError(
                    f"episode 0 has no calibration column {col!r}; its channels "
                    f"are {list(channels)}"
                )
            if col in FT_CHANNELS + QUAT_CHANNELS:
                raise ValueError(
                    f"calibration_column={col!r} is a force/torque or orientation "
                    "channel; it must be a boolean column marking contact-free "
                    "samples"
                )
        self._gravity = gravity

        if self.mass is not None and com is not None and known_bias is not None:
            self.mass_ = float(self.mass)
            self.center_of_mass_ = com
            self.bias_ = known_bias
            self.residual_ = np.full(2, np.nan)
            self.pose_spread_ = float("nan")
            self.n_calibration_samples_ = 0
            self.calibration_outliers_ = np.empty(0, dtype=np.intp)
            return

        ft = _indices(channels, FT_CHANNELS)
        qi = _indices(channels, QUAT_CHANNELS)
        g_parts, w_parts = [], []
        for i, (v, t) in _episodes(collection):
            if col is None:
                mask = t - t[0] < self.calibration_duration
            else:
                mask = v[:, channels.index(col)] != 0
            with _episode(i):
                g_parts.append(gravity_in_sensor_frame(v[mask][:, qi], gravity))
            w_parts.append(v[mask][:, ft])
        g_sensor, wrench = np.concatenate(g_parts), np.concatenate(w_parts)
        if len(g_sensor) == 0:
            raise ValueError(
                f"no calibration samples: the column {col!r} is false in every "
                "episode; mark contact-free samples in several sensor "
                "orientations, or give mass and center_of_mass"
            )
        fixed = dict(mass=None if self.mass is None else float(self.mass),
                     center_of_mass=com, bias=known_bias,
                     min_pose_spread=float(self.min_pose_spread))
        use = _contact_free_episodes(g_parts, w_parts, fixed)
        self.calibration_outliers_ = np.flatnonzero(~use)
        if not use.all():
            warnings.warn(
                f"{int((~use).sum())} episode(s) whose calibration samples do not "
                "fit a static payload (contact or motion, e.g. a recording that "
                "starts in contact) are left out of the calibration: episode "
                + ", episode ".join(map(str, self.calibration_outliers_[:10]))
                + (" ..." if (~use).sum() > 10 else ""), UserWarning, stacklevel=3)
        g_sensor = np.concatenate([g for g, u in zip(g_parts, use) if u])
        wrench = np.concatenate([w for w, u in zip(w_parts, use) if u])
        calibration = calibrate_payload(g_sensor, wrench, **fixed)
        self.mass_ = calibration.mass
        self.center_of_mass_ = calibration.center_of_mass
        self.bias_ = calibration.bias
        self.residual_ = calibration.residual
        self.pose_spread_ = calibration.pose_spread
        self.n_calibration_samples_ = int(len(g_sensor))

    def _feature_names_out(self, channels):
        drop = set() if self.keep_pose else set(_POSE_CHANNELS)
        if self.calibration_column is not None:
            drop.add(self.calibration_column)
        return tuple(c for c in channels if c not in drop)

    def _compensate(self, v: np.ndarray, columns) -> np.ndarray:
        """Remove payload and bias from one episode's rows (Eq. 3.11)."""
        ft, qi, keep, ft_out = columns
        g_sensor = gravity_in_sensor_frame(v[:, qi], self._gravity)
        out = np.array(v[:, keep], dtype=np.float64, order="C")
        out[:, ft_out] = (v[:, ft] - gravity_wrench(
            g_sensor, self.mass_, self.mass_ * self.center_of_mass_)) - self.bias_
        return out

    def _transform(self, collection: Collection):
        columns = _columns(collection.channels,
                           self._feature_names_out(collection.channels))
        values = []
        for i, v in enumerate(collection.values):
            with _episode(i):
                values.append(self._compensate(v, columns))
        return (values, collection.times,
                self._feature_names_out(collection.channels))

    # -------------------------------------------------------------- streaming
    #: Output row k depends on input row k only (see TaskFrameTransformer).
    stream_per_sample = True

    def reset_stream(self) -> None:
        """Start a new stream; the compensation is memoryless (nothing to forget)."""
        check_is_fitted(self)
        channels = tuple(self.feature_names_in_)
        self._stream_columns = _columns(channels, self._feature_names_out(channels))

    def stream_transform(self, values, times=None):
        """Compensate the next samples of a stream.

        Parameters
        ----------
        values : ndarray of shape (k, n_features_in_)
            Channels in the order of ``feature_names_in_``.
        times : ndarray of shape (k,), optional
            Unused (every sample is compensated on its own).

        Returns
        -------
        out : ndarray of shape (k, n_features_out)
            Bitwise the rows ``transform`` gives them, in any chunking.
        """
        if getattr(self, "_stream_columns", None) is None:
            self.reset_stream()
        return self._compensate(np.asarray(values, dtype=np.float64),
                                self._stream_columns)


class TaskFrameTransformer(_CollectionTransformer):
    """Rotate forces and torques from the sensor frame into the task frame.

    The task frame A of an episode (thesis Eq. 3.12) has ``x`` along the wipe
    direction projected onto the table plane, ``z = (0, 0, -1)`` into the
    table and ``y = z x x / |z x x|``; every sample is rotated by
    ``F_A = T_{A<-0} R(q) F_S`` (Eq. 3.13), the torque alike, with ``R(q)``
    from the ``qx qy qz qw`` columns.

    Parameters
    ----------
    direction : "auto", "running" or array-like of shape (2,) or (3,), \
default="auto"
        ``"auto"``: from each episode's first to its last tool position
        (``px py pz`` columns) unless ``start`` and ``end`` are given (a stream
        is told them: ``pipeline.stream(start=p0, end=p1)``); ``"running"``:
        a causal estimate for streams without a plan, at every sample from the
        episode's first tool position to the current one, world +x until the
        tool has moved ``min_displacement`` in the table plane; a vector: one
        fixed wipe direction in the world frame for every episode (its
        vertical component is ignored).
    start, end : array-like of shape (3,) or (n_episodes, 3), optional
        Explicit start and end positions of the wipe in the world frame (m),
        one pair for all episodes or one row per episode of ``X`` (then
        ``transform`` only accepts collections of that many episodes).
        Position columns are not needed then.
    keep_pose : bool, default=False
        Keep the orientation and position columns (their values unchanged).
    min_displacement : float, default=1e-3
        Smallest motion in the table plane (m) that defines a direction; an
        episode whose tool moves less raises a ValueError (with
        ``direction="running"``: the samples before it use world +x).
    channels : sequence of str, optional
        Names of the columns of numpy episodes; DataFrame episodes must have
        these columns.
    sampling_rate : float, default=25.0
        Sampling rate of numpy episodes (Hz), used for the time index of pandas
        output.

    Attributes
    ----------
    n_features_in_ : int
        Number of input channels.
    feature_names_in_ : ndarray of str objects
        Input channel names.

    See Also
    --------
    GravityCompensator : The previous step, removing the payload's weight.
    Downsampler : The next step.

    Notes
    -----
    The world z axis is assumed orthogonal to the table (thesis §3.3.1.2).
    Torques stay about the sensor origin; only their axes change.

    **Streaming** (:meth:`reset_stream`, :meth:`stream_transform`). Every
    sample is rotated on its own, so a stream gives bitwise the rows of
    ``transform``. ``direction="auto"`` needs the episode's last position,
    which a stream does not have: it is told the planned ``start`` and
    ``end`` positions instead (the thesis computed the frame from the plan),
    and with the episode's first and last positions as ``start`` and ``end``
    it rotates exactly as ``transform`` does. A fixed direction, one
    ``start``/``end`` pair given at construction, or ``direction="running"``
    stream without a plan.

    References
    ----------
    Thesis §3.3.1.2, Eq. 3.12-3.13.

    Examples
    --------
    >>> import numpy as np, pandas as pd
    >>> cols = ["fx", "fy", "fz", "tx", "ty", "tz", "qx", "qy", "qz", "qw",
    ...         "px", "py", "pz"]
    >>> # sensor aligned with the world, the tool wipes along world +y
    >>> x = np.zeros((3, 13))
    >>> x[:, 2], x[:, 9], x[:, 11] = -5.0, 1.0, [0.0, 0.1, 0.2]
    >>> df = pd.DataFrame(x, columns=cols, index=pd.Index([0.0, 0.5, 1.0]))
    >>> TaskFrameTransformer().fit_transform([df])[0]
           fx   fy   fz   tx   ty   tz
    time
    0.0   0.0  0.0  5.0  0.0  0.0  0.0
    0.5   0.0  0.0  5.0  0.0  0.0  0.0
    1.0   0.0  0.0  5.0  0.0  0.0  0.0
    """

    _parameter_constraints: dict = {
        **_CollectionTransformer._parameter_constraints,
        "direction": [StrOptions({"auto", "running"}), "array-like"],
        "start": ["array-like", None],
        "end": ["array-like", None],
        "keep_pose": ["boolean"],
        "min_displacement": [Interval(Real, 0, None, closed="left")],
        "sampling_rate": [Interval(Real, 0, None, closed="neither")],
    }

    def __init__(
        self,
        direction="auto",
        *,
        start=None,
        end=None,
        keep_pose=False,
        min_displacement=1e-3,
        channels=None,
        sampling_rate=25.0,
    ):
        self.direction = direction
        self.start = start
        self.end = end
        self.keep_pose = keep_pose
        self.min_displacement = min_displacement
        self.channels = channels
        self.sampling_rate = sampling_rate

    def _fit(self, collection: Collection) -> None:
        channels = collection.channels
        _require(channels, FT_CHANNELS, "force/torque",
                 "TaskFrameTransformer rotates fx fy fz tx ty tz")
        _require(channels, QUAT_CHANNELS, "orientation", _WHY_QUAT)
        self._rotation = None
        self._displacements = None
        fixed = not isinstance(self.direction, str)
        if (self.start is None) != (self.end is None):
            raise ValueError("give both start and end, or neither")
        running = isinstance(self.direction, str) and self.direction == "running"
        if self.start is not None:
            if fixed or running:
                raise ValueError(
                    f"give either direction={self.direction!r} or start and end, "
                    "not both"
                )
            try:
                start = np.asarray(self.start, dtype=np.float64)
                end = np.asarray(self.end, dtype=np.float64)
            except (TypeError, ValueError):
                raise ValueError("start and end must be positions of 3 numbers, got "
                                 f"{self.start!r} and {self.end!r}") from None
            if (start.shape != end.shape or start.shape[-1:] != (3,)
                    or start.ndim not in (1, 2) or not np.all(np.isfinite(start))
                    or not np.all(np.isfinite(end))):
                raise ValueError(
                    "start and end must be finite positions of shape (3,) or "
                    f"(n_episodes, 3), got shapes {start.shape} and {end.shape}"
                )
            displacement = end - start
            if displacement.ndim == 1:
                self._rotation = self._checked_rotation(displacement, "end - start")
            else:
                for i, d in enumerate(displacement):
                    self._checked_rotation(d, f"end[{i}] - start[{i}]")
                self._displacements = displacement
        elif fixed:
            try:
                direction = np.asarray(self.direction, dtype=np.float64)
            except (TypeError, ValueError):
                direction = np.full(0, np.nan)  # reported just below
            if direction.shape not in ((2,), (3,)) or not np.all(
                    np.isfinite(direction)):
                raise ValueError(
                    "direction must be 'auto' or a finite vector of 2 or 3 "
                    f"numbers, got {self.direction!r}"
                )
            self._rotation = self._checked_rotation(direction, "direction", 0.0)
        elif running:
            _require(channels, POS_CHANNELS, "position",
                     "direction='running' takes the wipe direction from the tool "
                     "positions px py pz (world frame, m)")
        else:
            _require(channels, POS_CHANNELS, "position",
                     "direction='auto' takes the wipe direction from the first "
                     "and last tool positions px py pz (world frame, m); give "
                     "direction= or start/end otherwise")

    def _checked_rotation(self, displacement, name, minimum=None):
        """Return ``T_{A<-0}`` of a displacement, refusing too short ones."""
        planar = float(np.hypot(displacement[0], displacement[1]))
        if minimum is None:
            minimum = self.min_displacement
            if not planar > minimum:
                raise ValueError(
                    f"{name} is {planar:.3g} m in the table plane (at most "
                    f"min_displacement={minimum:g} m): the wipe direction is "
                    "undefined; give direction= or start/end"
                )
        elif not planar > minimum:
            raise ValueError(f"{name} has no component in the table plane")
        return task_frame_rotation(displacement)

    def _feature_names_out(self, channels):
        if self.keep_pose:
            return channels
        return tuple(c for c in channels if c not in _POSE_CHANNELS)

    def _running(self) -> bool:
        return isinstance(self.direction, str) and self.direction == "running"

    def _running_rotations(self, positions: np.ndarray,
                           first: np.ndarray) -> np.ndarray:
        """Per-sample rotations of ``direction="running"`` (motion so far)."""
        motion = positions[:, :2] - first[:2]
        moved = np.hypot(motion[:, 0], motion[:, 1]) > self.min_displacement
        motion[~moved] = (1.0, 0.0)
        return task_frame_rotations(motion)

    def _rotate(self, v: np.ndarray, rotation: np.ndarray, columns) -> np.ndarray:
        """Rotate the F/T columns of one episode's rows; keep the output columns."""
        ft, qi, keep, ft_out = columns
        out = np.array(v[:, keep], dtype=np.float64, order="C")
        out[:, ft_out] = rotate_wrench(v[:, qi], v[:, ft], rotation)
        return out

    def _transform(self, collection: Collection):
        channels = collection.channels
        if self._displacements is not None and len(self._displacements) != len(
                collection):
            raise ValueError(
                f"start and end hold {len(self._displacements)} episodes but X "
                f"has {len(collection)}"
            )
        columns = _columns(channels, self._feature_names_out(channels))
        values = []
        for i, v in enumerate(collection.values):
            if self._rotation is not None:
                rotation = self._rotation
            elif self._displacements is not None:
                rotation = task_frame_rotation(self._displacements[i])
            elif self._running():
                pos = v[:, _indices(channels, POS_CHANNELS)]
                rotation = self._running_rotations(pos, pos[0])
            else:
                pos = v[:, _indices(channels, POS_CHANNELS)]
                with _episode(i):
                    rotation = self._checked_rotation(
                        pos[-1] - pos[0],
                        "the tool motion from the first to the last sample",
                    )
            with _episode(i):
                values.append(self._rotate(v, rotation, columns))
        return values, collection.times, self._feature_names_out(channels)

    # -------------------------------------------------------------- streaming
    #: Output row k depends on input rows up to k only, one output per input
    #: (a stream may delay calling it without changing its results).
    stream_per_sample = True

    def reset_stream(self, start=None, end=None) -> None:
        """Start a new stream (episode) for :meth:`stream_transform`.

        Parameters
        ----------
        start, end : array-like of shape (3,), optional
            The planned start and end tool positions of this episode (world
            frame, m). Required for ``direction="auto"`` (and for per-episode
            ``start``/``end`` arrays); the rotation is then the one
            ``transform`` computes from an episode whose first and last
            positions are ``start`` and ``end``. Not accepted with a fixed
            direction or ``direction="running"``.

        Raises
        ------
        skshapelet.OnlineStepError
            A TypeError, when the direction needs a plan and none is given.
        ValueError
            For a plan of the wrong shape or too short a motion.
        """
        check_is_fitted(self)
        channels = list(self.feature_names_in_)
        self._stream_first = None
        if start is not None or end is not None:
            if start is None or end is None:
                raise ValueError("give both start and end of the episode, or "
                                 "neither")
            if not (self._rotation is None and not self._running()):
                raise ValueError(
                    "start and end of a stream are for "
                    "TaskFrameTransformer(direction='auto'); this one has "
                    + ("direction='running'" if self._running() else
                       "a fixed direction") + " and needs no plan")
            p0 = _vector(start, 3, "start")
            p1 = _vector(end, 3, "end")
            self._stream_rotation = self._checked_rotation(p1 - p0, "end - start")
        elif self._rotation is not None:
            self._stream_rotation = self._rotation
        elif self._running():
            self._stream_rotation = None
        else:
            self._stream_rotation = None
            raise OnlineStepError(
                "TaskFrameTransformer(direction='auto') takes the wipe direction "
                "from the episode's first and LAST tool positions, which a stream "
                "does not know yet"
                + (" (and it holds one start/end pair per training episode)"
                   if self._displacements is not None else "")
                + ": give the planned start and end tool positions of the "
                "episode, pipeline.stream(start=p0, end=p1) and "
                "online.reset(start=..., end=...) for the next one, or fit "
                "with direction='running' (a causal estimate from the motion "
                "so far) or a fixed direction=(x, y)")
        self._stream_pos = (_index(_indices(channels, POS_CHANNELS))
                            if self._stream_rotation is None else None)
        self._stream_columns = _columns(channels, self._feature_names_out(channels))

    def stream_transform(self, values, times=None):
        """Rotate the next samples of a stream into the task frame.

        Parameters
        ----------
        values : ndarray of shape (k, n_features_in_)
            The next samples, channels in the order of ``feature_names_in_``.
        times : ndarray of shape (k,), optional
            Their times (unused: the rotation of a sample depends on it and,
            for ``direction="running"``, on the stream's first position).

        Returns
        -------
        out : ndarray of shape (k, n_features_out)
            Bitwise the rows ``transform`` gives them.
        """
        if getattr(self, "_stream_columns", None) is None:
            self.reset_stream()
        v = np.asarray(values, dtype=np.float64)
        columns = self._stream_columns
        rotation = self._stream_rotation
        if rotation is None:
            pos = v[:, self._stream_pos]
            if len(pos) == 0:
                return self._rotate(v, np.eye(3), columns)
            first = pos[0] if self._stream_first is None else self._stream_first
            rotation = self._running_rotations(pos, first)
            out = self._rotate(v, rotation, columns)
            self._stream_first = first.copy()
            return out
        return self._rotate(v, rotation, columns)


class Downsampler(_CollectionTransformer):
    """Anti-aliased resampling of every episode to one rate, zero-phase or causal.

    The thesis records at 500 Hz and learns at 25 Hz (§3.3.1). Every channel is
    low-pass filtered below the new Nyquist frequency and resampled. By
    default the filter is zero-phase (it looks at future samples, for recorded
    episodes): output sample ``k`` is at ``t0 + k / target_rate``, ``t0`` the
    episode's first time. With ``causal=True`` the filter uses past samples
    only, the same in ``transform`` and in a stream, so a raw-sensor pipeline
    runs online and streams exactly what ``transform`` gives.

    Parameters
    ----------
    target_rate : float, default=25.0
        Output sampling rate (Hz).
    source_rate : float, optional
        Input sampling rate (Hz). None: inferred per episode from the median
        step of the DataFrame's time index (with ``causal=True``: once in
        ``fit``, see ``source_rate_``); required for numpy input.
    method : {"decimate", "poly"}, default="decimate"
        Zero-phase filter (``causal=False``). ``"decimate"``:
        :func:`scipy.signal.decimate` (order-8 Chebyshev I low-pass run
        forwards and backwards, passband ripple at most 1.2 %) for integer
        down-sampling factors, else as ``"poly"``; ``"poly"``:
        :func:`scipy.signal.resample_poly` (linear-phase FIR, delay
        compensated) by a rational ratio ``up / down``, flatter in the passband
        (0.2 %) but only 6 dB down at the new Nyquist frequency, where
        ``"decimate"`` is 23 dB down. Ignored with ``causal=True``.
    causal : bool, default=False
        Filter causally: a linear-phase FIR of ``6 * factor + 1`` taps
        (:class:`~skshapelet.preprocessing._resample.CausalDecimator`, cut-off at 0.8
        times the new Nyquist frequency, -14 dB at it, below -60 dB from 0.8 times
        the new rate on) on past samples, then every ``factor``-th sample, for
        integer factors ``source_rate / target_rate`` only. Output times are
        the input times minus the filter's group delay ``group_delay_`` (0.12 s
        for 500 Hz -> 25 Hz), so filtered shapes stay at the time of the raw
        ones; time gaps restart the filter (``gap_tolerance``). The same object
        streams (:meth:`stream_transform`).
    tolerance : float, default=0.1
        Largest accepted deviation of a time step from the nominal step
        (``1 / source_rate`` or the median step) as a fraction of it; larger
        deviations (dropped or duplicated messages, merged recordings) raise a
        ValueError unless ``irregular="interpolate"``. With ``causal=True``
        only the median step is checked against it (see Notes).
    irregular : {"raise", "interpolate"}, default="raise"
        What to do with an irregular episode: raise, or interpolate it linearly
        onto the regular grid ``t0 + k / rate`` before resampling
        (``causal=False`` only).
    max_denominator : int, default=1000
        Largest denominator of the rational approximation of
        ``target_rate / source_rate``
        (:meth:`fractions.Fraction.limit_denominator`).
    gap_tolerance : float, optional
        With ``causal=True``: a time step longer than this (s) is a gap, where
        the filter restarts as at the start of an episode. None: 3 periods of
        ``target_rate`` (0.12 s at 25 Hz), the gap rule of
        :class:`~skshapelet.WeakShapeletEventDetector` at that rate.
    channels : sequence of str, optional
        Names of the columns of numpy episodes; DataFrame episodes must have
        these columns.

    Attributes
    ----------
    source_rate_ : float
        With ``causal=True``: the input rate (Hz), given or inferred in ``fit``.
    factor_ : int
        With ``causal=True``: the decimation factor.
    group_delay_ : float
        With ``causal=True``: the causal filter's group delay (s), by which
        output times precede the input sample they are computed at.
    gap_tolerance_ : float
        With ``causal=True``: the gap tolerance used (s).
    n_features_in_ : int
        Number of input channels.
    feature_names_in_ : ndarray of str objects
        Input channel names.

    See Also
    --------
    TaskFrameTransformer : The previous step.
    skshapelet.OnlineEventDetector : Streams pipelines with ``causal=True``.

    Notes
    -----
    Quaternion columns ``qx qy qz qw``, when all present, are made sign
    continuous before filtering and scaled back to unit norm afterwards. Any
    other channel (positions too) is filtered like the forces. A boolean
    channel becomes fractional; resample before adding such columns.

    The zero-phase methods look at future samples, so ``causal=False`` is for
    recorded episodes only, and a pipeline with it cannot stream
    (:class:`~skshapelet.OnlineStepError`).

    With ``causal=True`` an episode must be regular except for gaps: its
    median step must match ``source_rate_`` within ``tolerance``; steps up to
    ``gap_tolerance`` (a dropped message) are filtered as if the samples were
    consecutive, their timestamps kept, the same in batch and in a stream.
    The causal filter's output at a sample equals the zero-phase one's only
    up to the filters' different responses; train and predict through the
    same setting.

    Numpy episodes carry no time index: the output times of ``causal=True``
    (input times minus ``group_delay_``) are then lost and a following step
    numbers the samples from 0. Use DataFrame episodes (or
    ``set_output(transform="pandas")``) to keep them, e.g. for a pipeline
    that streams exactly its batch events.

    Examples
    --------
    >>> import numpy as np, pandas as pd
    >>> t = np.arange(1000) / 500.0                    # 2 s at 500 Hz
    >>> df = pd.DataFrame({"fx": np.sin(2 * np.pi * t)}, index=t)
    >>> out = Downsampler(target_rate=25.0).fit_transform([df])[0]
    >>> out.shape, out.index[:3].tolist()
    ((50, 1), [0.0, 0.04, 0.08])
    >>> x = np.ones((2, 400, 6))                       # numpy: give source_rate
    >>> Downsampler(25.0, source_rate=200.0).fit_transform(x).shape
    (2, 50, 6)
    >>> causal = Downsampler(25.0, causal=True).fit([df])
    >>> out = causal.transform([df])[0]                # times shifted by the delay
    >>> causal.factor_, causal.group_delay_, out.index[:2].round(2).tolist()
    (20, 0.12, [-0.12, -0.08])
    >>> causal.reset_stream()                          # the same, chunk by chunk
    >>> parts = [causal.stream_transform(df.to_numpy()[i:i + 64], t[i:i + 64])
    ...          for i in range(0, 1000, 64)]
    >>> bool(np.array_equal(np.concatenate([p[0] for p in parts]), out.to_numpy()))
    True
    """

    _parameter_constraints: dict = {
        **_CollectionTransformer._parameter_constraints,
        "target_rate": [Interval(Real, 0, None, closed="neither")],
        "source_rate": [Interval(Real, 0, None, closed="neither"), None],
        "method": [StrOptions({"decimate", "poly"})],
        "causal": ["boolean"],
        "tolerance": [Interval(Real, 0, None, closed="left")],
        "irregular": [StrOptions({"raise", "interpolate"})],
        "max_denominator": [Interval(Integral, 1, None, closed="left")],
        "gap_tolerance": [Interval(Real, 0, None, closed="neither"), None],
    }

    def __init__(
        self,
        target_rate=25.0,
        source_rate=None,
        method="decimate",
        causal=False,
        *,
        tolerance=0.1,
        irregular="raise",
        max_denominator=1000,
        gap_tolerance=None,
        channels=None,
    ):
        self.target_rate = target_rate
        self.source_rate = source_rate
        self.method = method
        self.causal = causal
        self.tolerance = tolerance
        self.irregular = irregular
        self.max_denominator = max_denominator
        self.gap_tolerance = gap_tolerance
        self.channels = channels

    def __setstate__(self, state):
        # parameters added after 0.1 take the behaviour the model was made with
        state.setdefault("causal", False)
        state.setdefault("gap_tolerance", None)
        super().__setstate__(state)

    def _numpy_rate(self) -> float:
        # numpy input without source_rate is rejected in _check_collection.
        return 1.0 if self.source_rate is None else float(self.source_rate)

    def _check_collection(self, X, *, reset: bool) -> Collection:
        collection = super()._check_collection(X, reset=reset)
        if collection.kind != FRAMES and self.source_rate is None:
            raise ValueError(
                "numpy episodes have no time index: give source_rate, the "
                "sampling rate of X in Hz"
            )
        return collection

    def _regular(self, i: int, t: np.ndarray, v: np.ndarray):
        """Return times, values and rate ratio of episode ``i`` on a regular grid."""
        with _episode(i, " "):
            if len(t) < 2:
                raise ValueError("has a single sample: it cannot be resampled")
            try:
                if self.source_rate is None:
                    rate = infer_sampling_rate(t, float(self.tolerance))
                else:
                    rate = float(self.source_rate)
                    check_regular(t, rate, float(self.tolerance))
            except ValueError:
                if self.irregular == "raise":
                    raise
                if self.source_rate is None:
                    rate = 1.0 / float(np.median(np.diff(t)))
                t, v = uniform_grid(t, v, rate)
        with _episode(i):
            up, down = rational_ratio(rate, float(self.target_rate),
                                      int(self.max_denominator))
        return t, v, up, down

    def _fit(self, collection: Collection) -> None:
        if self.causal:
            self._fit_causal(collection)
            return
        # Nothing is learned; check every episode's time base early.
        for i, (v, t) in _episodes(collection):
            if self.irregular == "raise":
                self._regular(i, t, v[:, :0])

    # ------------------------------------------------------------ causal mode
    def _fit_causal(self, collection: Collection) -> None:
        if self.irregular != "raise":
            raise ValueError(
                "irregular='interpolate' cannot be combined with causal=True: "
                "the causal filter runs on the samples as they arrive (gaps "
                "restart it, see gap_tolerance); use irregular='raise'"
            )
        if self.source_rate is not None:
            rate = float(self.source_rate)
        else:
            rates = []
            for i, (_, t) in _episodes(collection):
                with _episode(i, " "):
                    rates.append(_median_rate(t))
            rate = float(np.median(rates))
        for i, (_, t) in _episodes(collection):
            with _episode(i, " "):
                self._check_rate(t, rate)
        ratio = rate / float(self.target_rate)
        factor = int(round(ratio))
        if factor < 1 or abs(ratio - factor) > RATIO_RTOL * ratio:
            raise ValueError(
                f"causal=True decimates by an integer factor, but source rate "
                f"{rate:g} Hz / target_rate {float(self.target_rate):g} Hz = "
                f"{ratio:.6g}; choose a target rate that divides the source "
                f"rate (e.g. {rate / max(1, int(np.ceil(ratio))):g} Hz) or "
                "causal=False"
            )
        self.source_rate_ = rate
        self.factor_ = factor
        self.gap_tolerance_ = float(
            default_gap_tolerance(float(self.target_rate))
            if self.gap_tolerance is None else self.gap_tolerance)
        self.group_delay_ = self._decimator().group_delay

    def _check_rate(self, t: np.ndarray, rate: float) -> None:
        """Raise unless the median step of an episode is ``1 / rate``."""
        if len(t) < 2:
            return
        found = _median_rate(t)
        if abs(found - rate) > float(self.tolerance) * rate:
            raise ValueError(
                f"is sampled at {found:.6g} Hz (median step), not at the "
                f"{rate:g} Hz of the other episodes or of source_rate "
                f"(tolerance={float(self.tolerance):g}); causal=True needs one "
                "source rate"
            )

    def _decimator(self) -> CausalDecimator:
        return CausalDecimator(self.factor_, self.source_rate_,
                               gap_tolerance=self.gap_tolerance_)

    def _new_stream(self, channels: Sequence[str]) -> _DownsamplerStream:
        quat = ([channels.index(c) for c in QUAT_CHANNELS]
                if all(c in channels for c in QUAT_CHANNELS) else None)
        return _DownsamplerStream(self._decimator(), quat)

    def _transform(self, collection: Collection):
        if self.causal:
            values, times = [], []
            for i, (v, t) in _episodes(collection):
                with _episode(i, " "):
                    self._check_rate(t, self.source_rate_)
                stream = self._new_stream(collection.channels)
                with _episode(i):
                    out, out_t = stream.process(v, t)
                values.append(out)
                times.append(out_t)
            return values, times, collection.channels
        channels = collection.channels
        has_quat = all(c in channels for c in QUAT_CHANNELS)
        qi = _indices(channels, QUAT_CHANNELS) if has_quat else []
        values, times = [], []
        for i, (v, t) in _episodes(collection):
            t, v, up, down = self._regular(i, t, v)
            if has_quat:
                v = v.copy()
                with _episode(i):
                    v[:, qi] = continuous_quaternions(normalize_quaternions(v[:, qi]))
            with _episode(i, " "):
                out = resample(v, up, down, self.method)
            if has_quat:
                with _episode(i):
                    out[:, qi] = normalize_quaternions(out[:, qi])
            values.append(out)
            times.append(t[0] + np.arange(len(out)) / float(self.target_rate))
        return values, times, channels

    # -------------------------------------------------------------- streaming
    def reset_stream(self) -> None:
        """Start a new stream for :meth:`stream_transform` (``causal=True``).

        Raises
        ------
        skshapelet.OnlineStepError
            A TypeError, for ``causal=False``: the zero-phase filters look at
            future samples.
        """
        check_is_fitted(self)
        if not self.causal:
                raise OnlineStepError(
                "with causal=False its zero-phase "
                "anti-aliasing filters look at future samples (method='decimate' "
                "filters forwards and backwards over the whole episode, "
                "method='poly' centres a symmetric FIR on every output sample); "
                "use Downsampler(causal=True), the same causal filter in batch "
                "and in the stream, and fit the model through it"
            )
        self._stream = self._new_stream(list(self.feature_names_in_))

    def stream_transform(self, values, times):
        """Downsample the next samples of a stream (``causal=True``).

        The filter state, the decimation phase and the gap detection carry
        over between calls: the outputs of any chunking of an episode are
        bitwise those of :meth:`transform` on it.

        Parameters
        ----------
        values : ndarray of shape (k, n_features_in_)
            The next samples, finite, channels in the order of
            ``feature_names_in_``.
        times : ndarray of shape (k,)
            Their times (s), increasing.

        Returns
        -------
        out_values : ndarray of shape (m, n_features_in_)
            The output samples these samples complete (``m`` may be 0).
        out_times : ndarray of shape (m,)
            Their times (input time minus ``group_delay_``).
        """
        if getattr(self, "_stream", None) is None:
            self.reset_stream()
        return self._stream.process(np.asarray(values, dtype=np.float64),
                                    np.asarray(times, dtype=np.float64))

    def stream_outputs_due(self, times) -> np.ndarray:
        """Positions among the next samples at which outputs will appear.

        Lets a stream run the steps before this one only when an output is
        due (they are per-sample, so their results do not change by waiting);
        the state is not changed.

        Parameters
        ----------
        times : ndarray of shape (k,)
            Times of the next samples.

        Returns
        -------
        positions : ndarray of int
        """
        if getattr(self, "_stream", None) is None:
            self.reset_stream()
        return self._stream.decimator.next_outputs(times)

    def stream_countdown(self) -> int:
        """How many more samples without a gap pass before the next output.

        Returns
        -------
        n : int
            0 when the next sample produces an output.
        """
        if getattr(self, "_stream", None) is None:
            self.reset_stream()
        return self._stream.decimator.countdown


class _DownsamplerStream:
    """Causal downsampling state: the decimator and the quaternion signs."""

    def __init__(self, decimator: CausalDecimator, quat: list[int] | None):
        self.decimator = decimator
        self.quat = quat
        self.last_quat = None   # last unit quaternion (before its sign change)
        self.last_sign = 1.0

    def process(self, values: np.ndarray, times: np.ndarray):
        if self.quat is not None and len(values):
            values = values.copy()
            unit = normalize_quaternions(values[:, self.quat])
            signs = quaternion_signs(unit, self.last_quat, self.last_sign)
            self.last_quat, self.last_sign = unit[-1].copy(), float(signs[-1])
            values[:, self.quat] = unit * signs[:, None] + 0.0
        out, out_t = self.decimator.process(values, times)
        if self.quat is not None and len(out):
            out[:, self.quat] = normalize_quaternions(out[:, self.quat])
        return out, out_t


def _median_rate(t: np.ndarray) -> float:
    """Rate (Hz) of an episode's median time step."""
    if len(t) < 2:
        raise ValueError("has a single sample: its sampling rate is undefined")
    return float(np.round(1.0 / float(np.median(np.diff(t))), 9))
