"""The learned shapelet: a small immutable record (thesis Def. 7)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Shapelet"]


@dataclass(frozen=True, eq=False)
class Shapelet:
    """A learned multidimensional time series shapelet ``(s, delta, l)``.

    The triple of thesis Definition 7.

    Attributes
    ----------
    label : str
        The event it detects.
    values : ndarray of shape (length, n_dims)
        The n_p-normalised subsequence, one column per channel.
    channels : tuple of str
        Names of its channels, in column order.
    channel_indices : tuple of int
        Positions of those channels among the detector's ``feature_names_in_``.
    delta : float
        Distance threshold: a window closer than ``delta`` is a match.
    info_gain : float
        Information gain of the weak split at ``delta`` on the training set.
    quality : float
        The secondary quality measure used to break ties (Alg. 1-3).
    source_episode : int
        Index of the training episode it was cut from.
    source_start : int
        Sample offset of its first sample in that episode.
    source_time : float
        Time (seconds) of its middle in that episode (the match centre of
        Alg. 6, without ``time_offset``).
    window : str or None
        The neighbourhood rule of Alg. 6 chosen for it at fit time by
        ``suppression_window="auto"`` (``"shapelet"`` or ``"half_shapelet"``);
        None when the detector's fixed rule applies.
    time_offset : float, default=0.0
        Seconds from the match centre to the event, added to every event time
        detection reports (batch and stream alike). Learned from the training
        episodes with given event times (``use_event_times=True``) as the
        median of the given times minus the matched windows' centres; 0.0 (the
        centre, Alg. 6) without timed episodes.
    time_offset_spread : float, default=nan
        Robust spread of those differences (1.4826 times their median absolute
        deviation from ``time_offset``, seconds); nan when not calibrated.
    n_time_pairs : int, default=0
        Number of given events paired with a match to learn ``time_offset``.
    """

    label: str
    values: np.ndarray
    channels: tuple
    channel_indices: tuple
    delta: float
    info_gain: float
    quality: float
    source_episode: int
    source_start: int
    source_time: float
    window: str | None = None
    # defaults: shapelets pickled before the time calibration still load
    time_offset: float = 0.0
    time_offset_spread: float = float("nan")
    n_time_pairs: int = 0

    @property
    def length(self) -> int:
        """Number of samples."""
        return int(self.values.shape[0])

    @property
    def n_dims(self) -> int:
        """Number of channels."""
        return int(self.values.shape[1])

    def __repr__(self) -> str:
        return (
            f"Shapelet(label={self.label!r}, length={self.length}, "
            f"channels={self.channels}, delta={self.delta:.4g}, "
            f"info_gain={self.info_gain:.4g}, quality={self.quality:.4g}, "
            f"source_episode={self.source_episode}, source_start={self.source_start})"
        )
