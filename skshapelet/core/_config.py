"""Tunables and conventions shared by the whole package, kept in one place."""

#: Default channel names of a 6-axis force/torque sensor.
FT_CHANNELS = ("fx", "fy", "fz", "tx", "ty", "tz")

#: Orientation (scipy scalar-last quaternion) and position column names.
QUAT_CHANNELS = ("qx", "qy", "qz", "qw")
POS_CHANNELS = ("px", "py", "pz")

#: Default cluster radius d_max of Alg. 5 per metric, thesis §3.4.4.2 / §4.2.
DEFAULT_CLUSTER_RADIUS = {"euclidean": 0.5, "manhattan": 0.5, "angular": 0.15}

#: Default tolerance between event times for the event-aware scorer (seconds).
DEFAULT_DT_MAX = 2.0
