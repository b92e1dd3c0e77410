"""n_p normalisation of subsequences (thesis Def. 14, Eq. 3.6): the one copy.

:func:`centred_scale` is the only implementation of Eq. 3.6 in the package.
:func:`normalize_rows` applies it to windows stored channel-major (the layout of
the window-distance kernel, :mod:`skshapelet.core._distance`), :func:`np_normalize` to
windows stored sample-major (the layout of candidates and of the public
transformer :class:`skshapelet.NpNormalizer`), and the learning kernels call it on
the rows of one channel. Every reduction runs along the window axis only, so a
window's result does not depend on which other windows are in the batch.
"""

from __future__ import annotations

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

__all__ = [
    "np_normalize",
    "normalize_rows",
    "centred_scale",
    "sum_of_squares",
    "SUMSQ_SUBSCRIPTS",
    "estimate_noise_floor",
]


def np_normalize(windows: np.ndarray, p: float, sigma_min) -> np.ndarray:
    """n_p-normalise every channel of every window (Eq. 3.6).

    ``(w - mean(w)) / ||w - mean(w)||_p`` where the window's standard deviation
    (population, Def. 9) is at least ``sigma_min`` of its channel, the zero vector
    elsewhere (thesis §3.4.2: quiet windows become the zero vector instead of
    amplified noise). A window with zero spread is always the zero vector, even
    with ``sigma_min=0``.

    Every window is processed on its own (reductions run along the window axis
    only), so a window's result does not depend on which other windows are in
    the batch; the online detector relies on this to reproduce batch results
    exactly.

    Parameters
    ----------
    windows : ndarray of shape (n_windows, length, n_channels) or (n_windows, length)
        Raw subsequences.
    p : float
        Order of the norm, 1 or 2 in the thesis.
    sigma_min : float or ndarray of shape (n_channels,)
        Noise floor of each channel.

    Returns
    -------
    normalized : ndarray of the same shape, float64

    Examples
    --------
    >>> import numpy as np
    >>> w = np.array([[1.0, 2.0, 3.0], [5.0, 5.0, 5.1]])
    >>> np.round(np_normalize(w, 2, 0.2), 3)
    array([[-0.707,  0.   ,  0.707],
           [ 0.   ,  0.   ,  0.   ]])
    """
    w = np.asarray(windows, dtype=np.float64)
    squeeze = w.ndim == 2
    if squeeze:
        w = w[:, :, None]
    # (n_windows, n_channels, length): reduce along the contiguous last axis.
    w = np.ascontiguousarray(np.moveaxis(w, 1, 2))
    out = normalize_rows(w, p, sigma_min)
    out += 0.0  # zero vectors as +0.0, not -0.0
    out = np.moveaxis(out, 2, 1)
    return np.ascontiguousarray(out[:, :, 0] if squeeze else out)


#: einsum subscripts of the sum of squares along the last axis, by ndim
SUMSQ_SUBSCRIPTS = {1: "i,i->", 2: "ij,ij->i", 3: "ijk,ijk->ij",
                    4: "hijk,hijk->hij"}
_SUMSQ = SUMSQ_SUBSCRIPTS


def sum_of_squares(v: np.ndarray) -> np.ndarray:
    """Sum of squares along the last axis (einsum's loop, as Eq. 3.6 uses it).

    Examples
    --------
    >>> sum_of_squares(np.array([[3.0, 4.0]]))
    array([25.])
    """
    return np.einsum(_SUMSQ[v.ndim], v, v)


def normalize_rows(windows: np.ndarray, p: float, sigma_min, *,
                   floor_positive=False) -> np.ndarray:
    """n_p-normalise windows stored channel-major, along their last axis.

    Parameters
    ----------
    windows : ndarray of shape (n_windows, n_channels, length) or (n_windows, length)
        Raw windows, float64; only the last axis needs to be contiguous.
    p : float
    sigma_min : float or ndarray of shape (n_channels,)
    floor_positive : bool, default=False
        Every ``sigma_min`` is positive (see :func:`centred_scale`).

    Returns
    -------
    normalized : ndarray of the same shape, C-contiguous
        May hold ``-0.0`` where :func:`np_normalize` holds ``+0.0``.

    Examples
    --------
    >>> import numpy as np
    >>> w = np.array([[[1.0, 2.0, 3.0], [5.0, 5.0, 5.1]]])
    >>> np.round(normalize_rows(w, 2, 0.2), 3) + 0.0
    array([[[-0.707,  0.   ,  0.707],
            [ 0.   ,  0.   ,  0.   ]]])
    """
    centred, scale, _ = centred_scale(windows, p, sigma_min,
                                      floor_positive=floor_positive)
    centred *= scale[..., None]
    return centred


def centred_scale(w: np.ndarray, p: float, sigma_min, *, floor_positive=False):
    """The parts of Eq. 3.6 along the last axis of ``w`` (2-D or 3-D, float64).

    Returns the centred windows ``w - mean(w)``, the factor ``1 / ||.||_p`` that
    normalises them (0 for a window that becomes the zero vector) and the mask
    of the windows that do not (standard deviation at least ``sigma_min`` of
    their channel, the last-but-one axis of a 3-D ``w``, and a non-zero norm).
    :func:`np_normalize`, :func:`normalize_rows` and the learning kernels share
    this arithmetic: it is the only copy of Eq. 3.6.

    ``floor_positive=True`` tells that every ``sigma_min`` is positive: then, for
    ``p`` of 1 or 2, a standard deviation of at least ``sigma_min`` implies a
    non-zero norm and that test is skipped (the same result, one step less for
    the one-window updates of the online detector).

    Examples
    --------
    >>> import numpy as np
    >>> centred, scale, keep = centred_scale(np.array([[1.0, 2.0, 3.0]]), 2, 0.2)
    >>> centred, np.round(scale, 4), keep
    (array([[-1.,  0.,  1.]]), array([0.7071]), array([ True]))
    """
    # the mean as ndarray.mean computes it (pairwise sum, then one division)
    n = float(w.shape[-1])
    centred = w - np.add.reduce(w, axis=-1, keepdims=True) / n
    sumsq = np.einsum(_SUMSQ[w.ndim], centred, centred)
    std = np.sqrt(sumsq / n)
    if p == 2:
        norm = np.sqrt(sumsq)
    elif p == 1:
        norm = np.add.reduce(np.abs(centred), axis=-1)
    else:
        norm = np.add.reduce(np.abs(centred) ** p, axis=-1) ** (1.0 / p)
    if not isinstance(sigma_min, np.ndarray):
        sigma_min = np.asarray(sigma_min, dtype=np.float64)
    keep = std >= sigma_min
    if not (floor_positive and p in (1, 2)):
        keep &= norm > 0
    scale = keep / np.where(keep, norm, 1.0)  # 1 / norm, 0 where not kept
    return centred, scale, keep


#: ``sigma_min="auto"``: multiple of the quiet-window standard deviation.
AUTO_SIGMA_FACTOR = 3.0
#: ``sigma_min="auto"``: quantile of window standard deviations taken as "quiet".
AUTO_SIGMA_QUANTILE = 0.10


def estimate_noise_floor(episodes, channel: int, length: int) -> float:
    """Noise floor of one channel for ``sigma_min="auto"`` (thesis §3.4.2).

    The thesis estimates sigma_min as the standard deviation of short windows
    of contact-free motion. Without knowing which samples are contact-free, the
    quietest windows stand in for them: the 10 % quantile of the (positive)
    standard deviations of all windows of ``length`` samples, times 3, so that
    windows of pure noise become the zero vector with a wide margin (for white
    noise of std s and 16-sample windows this gives about 2.2 s, above the 99 %
    quantile of the noise windows' std, about 1.4 s).

    Parameters
    ----------
    episodes : sequence of ndarray of shape (n_samples_i, n_channels)
    channel : int
    length : int
        Window length, the shortest shapelet length.

    Returns
    -------
    sigma : float
        0.0 for a channel that never varies.

    Examples
    --------
    >>> import numpy as np
    >>> rng = np.random.RandomState(0)
    >>> noise = [rng.normal(0, 0.1, (500, 1)) for _ in range(4)]
    >>> 0.15 < estimate_noise_floor(noise, 0, 16) < 0.3
    True
    """
    stds = []
    for v in episodes:
        if len(v) >= length:
            stds.append(sliding_window_view(v[:, channel], length).std(axis=1))
    if not stds:
        return 0.0
    stds = np.concatenate(stds)
    stds = stds[stds > 0]
    if stds.size == 0:
        return 0.0
    return float(AUTO_SIGMA_FACTOR * np.quantile(stds, AUTO_SIGMA_QUANTILE))
