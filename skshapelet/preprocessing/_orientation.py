"""Tool orientation given as roll, pitch and yaw, for the raw chain.

:class:`~skshapelet.GravityCompensator` and :class:`~skshapelet.TaskFrameTransformer`
read the sensor's orientation as a scalar-last quaternion ``qx qy qz qw`` and
the tool position as ``px py pz``. Many robots log the pose as a position and
roll/pitch/yaw angles instead (the HIRO recordings: ``x y z roll pitch yaw``).
:class:`EulerToQuaternion` converts such columns, as the first step of the
chain, with :meth:`scipy.spatial.transform.Rotation.from_euler`.

Convention (the one of ROS ``tf``/URDF ``rpy``): the angles are rotations
about the *fixed* world axes, first roll about x, then pitch about y, then
yaw about z, so ``R = Rz(yaw) Ry(pitch) Rx(roll)`` maps sensor-frame vectors
to the world frame; scipy's extrinsic sequence ``"xyz"`` (lower case). Other
conventions are a parameter (``seq``, e.g. ``"ZYX"`` for intrinsic
yaw-pitch-roll, which gives the same rotation as extrinsic ``"xyz"`` with
the angles in reversed order).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.spatial.transform import Rotation

from ..core._compat import StrOptions
from ..core._config import POS_CHANNELS, QUAT_CHANNELS
from ..core._data import Collection
from ._transformers import _CollectionTransformer

__all__ = ["EulerToQuaternion", "EULER_CHANNELS", "has_euler_pose"]

#: Column names of the angles that :class:`EulerToQuaternion` reads by default.
EULER_CHANNELS = ("roll", "pitch", "yaw")

_SEQUENCES = {a + b + c for a in "xyz" for b in "xyz" for c in "xyz"
              if a != b and b != c}
_SEQUENCES |= {s.upper() for s in _SEQUENCES}


def has_euler_pose(channels: Sequence[str]) -> bool:
    """Whether ``channels`` hold roll/pitch/yaw and no quaternion.

    Examples
    --------
    >>> has_euler_pose(["fx", "x", "roll", "pitch", "yaw"])
    True
    >>> has_euler_pose(["fx", "qx", "qy", "qz", "qw"])
    False
    """
    names = [str(c) for c in channels]
    return all(c in names for c in EULER_CHANNELS) and not any(
        c in names for c in QUAT_CHANNELS)


class EulerToQuaternion(_CollectionTransformer):
    """Replace roll/pitch/yaw columns by the quaternion ``qx qy qz qw``.

    The first step of a raw chain for recordings whose orientation is given
    as Euler angles (see the module's convention: by default extrinsic
    ``"xyz"``, ROS's roll-pitch-yaw). It can also rename the position columns
    to the ``px py pz`` the chain reads. Every other column passes unchanged;
    each sample is converted on its own, so it streams.

    Parameters
    ----------
    columns : sequence of 3 str, default=("roll", "pitch", "yaw")
        The angle columns, in the order of ``seq``.
    seq : str, default="xyz"
        :meth:`scipy.spatial.transform.Rotation.from_euler` axis sequence:
        lower case extrinsic (fixed axes), upper case intrinsic.
    degrees : bool, default=False
        The angles are in degrees (else radians).
    position : sequence of 3 str or None, default=None
        Position columns to rename to ``px py pz`` (e.g. ``("x", "y", "z")``);
        None keeps the names.
    channels : list of str or None, default=None
        Expected input columns (None: those of the first episode).
    sampling_rate : float, default=500.0
        Rate (Hz) giving numpy input its time base.

    Attributes
    ----------
    n_features_in_ : int
    feature_names_in_ : ndarray of str

    Examples
    --------
    >>> import numpy as np, pandas as pd
    >>> df = pd.DataFrame({"fz": [1.0, 1.0], "x": [0.3, 0.3], "y": [0.0, 0.0],
    ...                    "z": [0.5, 0.5], "roll": [0.0, np.pi],
    ...                    "pitch": [0.0, 0.0], "yaw": [0.0, 0.0]},
    ...                   index=pd.Index([0.0, 0.002], name="time"))
    >>> out = EulerToQuaternion(position=("x", "y", "z")).fit_transform([df])[0]
    >>> list(out.columns)
    ['fz', 'px', 'py', 'pz', 'qx', 'qy', 'qz', 'qw']
    >>> out[["qx", "qw"]].round(6).to_numpy().tolist()
    [[0.0, 1.0], [1.0, 0.0]]
    """

    _parameter_constraints: dict = {
        "columns": ["array-like"],
        "seq": [StrOptions(_SEQUENCES)],
        "degrees": ["boolean"],
        "position": [None, "array-like"],
        "channels": [None, "array-like"],
        "sampling_rate": [float, int],
    }

    def __init__(self, columns=EULER_CHANNELS, *, seq="xyz", degrees=False,
                 position=None, channels=None, sampling_rate=500.0):
        self.columns = columns
        self.seq = seq
        self.degrees = degrees
        self.position = position
        self.channels = channels
        self.sampling_rate = sampling_rate

    def _names(self):
        angles = [str(c) for c in self.columns]
        position = None if self.position is None else [str(c) for c in
                                                        self.position]
        for what, names in (("columns", angles), ("position", position)):
            if names is not None and len(names) != 3:
                raise ValueError(f"{what} must name 3 columns, got {names}")
        return angles, position

    def _plan(self, channels):
        """Input positions of the passed columns and angles; output names."""
        angles, position = self._names()
        channels = [str(c) for c in channels]
        needed = angles + (position or [])
        missing = [c for c in needed if c not in channels]
        if missing:
            raise ValueError(
                f"EulerToQuaternion needs the columns {needed}; missing {missing} "
                f"(the episodes have {channels})")
        clash = [c for c in QUAT_CHANNELS if c in channels]
        if clash:
            raise ValueError(f"the episodes have both roll/pitch/yaw and "
                             f"quaternion columns {clash}: drop one")
        rename = dict(zip(position or [], POS_CHANNELS))
        keep = [i for i, c in enumerate(channels) if c not in angles]
        out = tuple(rename.get(channels[i], channels[i]) for i in keep)
        return keep, [channels.index(c) for c in angles], out + QUAT_CHANNELS

    def _fit(self, collection: Collection) -> None:
        self._plan(collection.channels)

    def _feature_names_out(self, channels):
        return self._plan(channels)[2]

    def _convert(self, v: np.ndarray, plan) -> np.ndarray:
        keep, angles, _ = plan
        quat = Rotation.from_euler(self.seq, v[:, angles],
                                   degrees=self.degrees).as_quat()
        return np.hstack([v[:, keep], quat.reshape(len(v), 4)])

    def _transform(self, collection: Collection):
        plan = self._plan(collection.channels)
        values = [self._convert(np.asarray(v, dtype=np.float64), plan)
                  for v in collection.values]
        return values, collection.times, plan[2]

    #: Output row k depends on input row k only.
    stream_per_sample = True

    def reset_stream(self) -> None:
        """Start a new stream (the conversion is memoryless)."""
        self._stream_plan = self._plan(self.feature_names_in_)

    def stream_transform(self, values, times=None):
        """Convert the next samples of a stream.

        Parameters
        ----------
        values : ndarray of shape (k, n_features_in_)
        times : ndarray of shape (k,), optional
            Unused.

        Returns
        -------
        out : ndarray of shape (k, n_features_out)
        """
        if getattr(self, "_stream_plan", None) is None:
            self.reset_stream()
        values = np.atleast_2d(np.asarray(values, dtype=np.float64))
        return self._convert(values, self._stream_plan)
