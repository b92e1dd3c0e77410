"""Smooth event shapes shared by the synthetic data generators (raised cosines)."""

from __future__ import annotations

import numpy as np

__all__ = ["pulse", "smooth_step"]


def pulse(t, width):
    """A smooth pulse of unit height over ``[0, width]``, 0 outside.

    Examples
    --------
    >>> import numpy as np
    >>> pulse(np.array([-1.0, 0.0, 0.5, 1.0, 2.0]), 1.0).round(3) + 0.0
    array([0., 0., 1., 0., 0.])
    """
    inside = (t >= 0) & (t <= width)
    return np.where(inside, 0.5 - 0.5 * np.cos(2 * np.pi * t / width), 0.0)


def smooth_step(t, width):
    """0 before 0, 1 after ``width``, a raised-cosine rise in between.

    Examples
    --------
    >>> import numpy as np
    >>> smooth_step(np.array([-1.0, 0.5, 2.0]), 1.0).round(3) + 0.0
    array([0. , 0.5, 1. ])
    """
    u = np.clip(t / width, 0.0, 1.0)
    return 0.5 - 0.5 * np.cos(np.pi * u)
