"""Anti-aliased, zero-phase resampling kernels (thesis §3.3.1: 500 Hz -> 25 Hz).

Pure functions on numpy arrays, no scikit-learn; the public wrapper is
:class:`skshapelet.Downsampler`.

Output sample ``k`` of every kernel lies at input position ``k * down / up``, so
its time is ``t0 + k / target_rate``: nothing is delayed. Both methods are
zero-phase: ``"poly"`` uses a symmetric (linear-phase) FIR filter whose delay
:func:`scipy.signal.resample_poly` compensates, ``"decimate"`` filters forwards
and backwards (:func:`scipy.signal.sosfiltfilt` inside
:func:`scipy.signal.decimate`).
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
from scipy import signal

__all__ = [
    "check_regular",
    "infer_sampling_rate",
    "rational_ratio",
    "resample",
    "uniform_grid",
]

#: decimate's order-8 Chebyshev filter runs through sosfiltfilt, which pads
#: 3 * (2 * 4 + 1) = 27 samples: the input needs more samples than that.
DECIMATE_MIN_SAMPLES = 28
#: Largest accepted relative gap between the rational ratio up/down and the
#: requested target_rate / source_rate: the output index assumes the latter, so
#: it drifts by at most this fraction of the episode's duration.
RATIO_RTOL = 1e-4


def infer_sampling_rate(times: np.ndarray, tolerance: float) -> float:
    """Return the sampling rate of a regularly sampled episode.

    The nominal step is the median step; every step must lie within
    ``tolerance`` of it (:func:`check_regular`). The rate returned is then the
    least-squares slope of sample number against time, which averages timestamp
    jitter out (the median of jittered steps is off by about the jitter over the
    square root of the number of samples, the slope by far less).

    Parameters
    ----------
    times : ndarray of shape (n_samples,)
        Strictly increasing times (s).
    tolerance : float
        Largest accepted deviation of any step from the median step, as a
        fraction of the median step.

    Returns
    -------
    rate : float
        Samples per second (Hz).

    Raises
    ------
    ValueError
        For fewer than two samples or irregular steps.

    Examples
    --------
    >>> infer_sampling_rate(np.arange(5) / 500.0, 0.1)
    500.0
    """
    if len(times) < 2:
        raise ValueError("has a single sample: its sampling rate is undefined")
    check_regular(times, 1.0 / float(np.median(np.diff(times))), tolerance)
    k = np.arange(len(times), dtype=np.float64) - (len(times) - 1) / 2
    centred = times - times.mean()
    step = float(k @ centred / (k @ k))
    return float(np.round(1.0 / step, 9))


def check_regular(times: np.ndarray, rate: float, tolerance: float) -> None:
    """Raise a ValueError when a time step deviates from ``1 / rate``.

    Parameters
    ----------
    times : ndarray of shape (n_samples,)
        Strictly increasing times (s).
    rate : float
        Nominal sampling rate (Hz).
    tolerance : float
        Largest accepted ``|step - 1 / rate| * rate``.

    Examples
    --------
    >>> check_regular(np.array([0.0, 0.1, 0.3]), 10.0, 0.1)
    Traceback (most recent call last):
    ...
    ValueError: is not sampled regularly at 10 Hz: the step before sample 2 is \
0.2 s, 100 % off the nominal 0.1 s (tolerance=0.1); ...
    """
    if len(times) < 2:
        return
    step = 1.0 / rate
    deviation = np.abs(np.diff(times) - step) / step
    worst = int(np.argmax(deviation))
    if deviation[worst] > tolerance:
        raise ValueError(
            f"is not sampled regularly at {rate:g} Hz: the step before sample "
            f"{worst + 1} is {times[worst + 1] - times[worst]:.6g} s, "
            f"{100 * deviation[worst]:.3g} % off the nominal {step:.6g} s "
            f"(tolerance={tolerance:g}); dropped or duplicated samples? Use "
            "irregular='interpolate' to resample it linearly onto a regular grid "
            "first, or raise the tolerance"
        )


def uniform_grid(
    times: np.ndarray, values: np.ndarray, rate: float
) -> tuple[np.ndarray, np.ndarray]:
    """Linearly interpolate samples onto the grid ``t0 + k / rate``.

    Parameters
    ----------
    times : ndarray of shape (n_samples,)
    values : ndarray of shape (n_samples, n_channels)
    rate : float
        Rate of the grid (Hz).

    Returns
    -------
    grid_times : ndarray of shape (n_grid,)
        ``t0 + k / rate`` up to the last input time.
    grid_values : ndarray of shape (n_grid, n_channels)

    Examples
    --------
    >>> t, v = uniform_grid(np.array([0.0, 0.1, 0.3]), np.array([[0.0], [1], [3]]), 10)
    >>> t, v.ravel()
    (array([0. , 0.1, 0.2, 0.3]), array([0., 1., 2., 3.]))
    """
    n = int(np.floor((times[-1] - times[0]) * rate * (1 + 1e-12))) + 1
    grid = times[0] + np.arange(n) / rate
    out = np.column_stack(
        [np.interp(grid, times, values[:, j]) for j in range(values.shape[1])]
    )
    return grid, out


def rational_ratio(
    source_rate: float, target_rate: float, max_denominator: int
) -> tuple[int, int]:
    """``target_rate / source_rate`` as a ratio ``up / down`` of small integers.

    The ratio with the smallest ``down`` within a relative 1e-4 of the wanted
    one is chosen (:meth:`fractions.Fraction.limit_denominator` with growing
    limits), so a source rate estimated from jittery timestamps (499.998 Hz)
    still gives 1/20 for 25 Hz and the filters stay short.

    Parameters
    ----------
    source_rate, target_rate : float
        Rates (Hz).
    max_denominator : int
        Largest ``down`` considered.

    Returns
    -------
    up, down : int

    Raises
    ------
    ValueError
        When no ratio with ``down <= max_denominator`` is close enough.

    Examples
    --------
    >>> rational_ratio(500.0, 25.0, 1000), rational_ratio(200.0, 30.0, 1000)
    ((1, 20), (3, 20))
    >>> rational_ratio(499.998, 25.0, 1000)
    (1, 20)
    """
    wanted = target_rate / source_rate
    exact = Fraction(wanted)
    for limit in range(1, max_denominator + 1):
        ratio = exact.limit_denominator(limit)
        if ratio > 0 and abs(float(ratio) - wanted) <= RATIO_RTOL * wanted:
            return ratio.numerator, ratio.denominator
    raise ValueError(
        f"the ratio {target_rate:g} Hz / {source_rate:g} Hz has no rational "
        f"approximation with a denominator <= max_denominator={max_denominator} "
        f"within a relative {RATIO_RTOL:g}; raise max_denominator or choose a "
        "target rate that divides the source rate more simply"
    )


def resample(values: np.ndarray, up: int, down: int, method: str) -> np.ndarray:
    """Resample by ``up / down`` with an anti-aliasing, zero-phase filter.

    Parameters
    ----------
    values : ndarray of shape (n_samples, n_channels)
        Regularly sampled values.
    up, down : int
        The rate ratio (:func:`rational_ratio`).
    method : {"decimate", "poly"}
        ``"decimate"`` with ``up == 1``: :func:`scipy.signal.decimate`, an
        order-8 Chebyshev I low-pass at 0.8 times the new Nyquist frequency in
        second-order sections, run forwards and backwards (passband ripple at
        most 1.2 %), then every ``down``-th sample. In one stage: scipy's
        advice to split factors above 13 concerns the transfer-function form,
        second-order sections stay accurate (passband within 1.2 % and the
        same stopband up to factors of 500). Otherwise, and for ``"poly"``,
        :func:`scipy.signal.resample_poly` (Kaiser-windowed FIR, the signal
        extended linearly at both ends so that offsets do not ring).

    Returns
    -------
    resampled : ndarray of shape (ceil(n_samples * up / down), n_channels)

    Raises
    ------
    ValueError
        When the episode is too short: fewer than 2 output samples, or at most
        27 input samples for ``"decimate"``.

    Examples
    --------
    >>> x = np.ones((1000, 2))
    >>> resample(x, 1, 20, "decimate").shape, resample(x, 3, 20, "poly").shape
    ((50, 2), (150, 2))
    >>> np.allclose(resample(x, 3, 20, "poly"), 1.0)
    True
    """
    n = values.shape[0]
    n_out = -(-n * up // down)
    if n_out < 2:
        raise ValueError(
            f"is too short to resample: {n} samples give {n_out} output sample(s) "
            "at the target rate, at least 2 are needed"
        )
    if up == down:
        return values.copy()
    if method != "decimate" or up != 1:
        return signal.resample_poly(values, up, down, axis=0, padtype="line")
    if n < DECIMATE_MIN_SAMPLES:
        raise ValueError(
            f"is too short for method='decimate': {n} samples, at least "
            f"{DECIMATE_MIN_SAMPLES} are needed (its forward-backward filter pads "
            "27 samples); use method='poly'"
        )
    out = signal.decimate(values, down, ftype="iir", axis=0, zero_phase=True)
    return np.ascontiguousarray(out)
