"""Anti-aliased resampling kernels (thesis §3.3.1: 500 Hz -> 25 Hz).

Pure functions on numpy arrays, no scikit-learn; the public wrapper is
:class:`skshapelet.Downsampler`.

Zero-phase (recorded episodes): output sample ``k`` of :func:`resample` lies at
input position ``k * down / up``, so its time is ``t0 + k / target_rate``:
nothing is delayed. ``"poly"`` uses a symmetric (linear-phase) FIR filter whose
delay :func:`scipy.signal.resample_poly` compensates, ``"decimate"`` filters
forwards and backwards (:func:`scipy.signal.sosfiltfilt` inside
:func:`scipy.signal.decimate`).

Causal (streams): :class:`CausalDecimator` low-pass filters with a
linear-phase FIR (:func:`causal_decimation_taps`) using only past samples and
keeps every ``factor``-th output. Its state carries over between calls, so an
episode processed in any chunking gives bitwise the output of one call. The
filter delays every frequency by the same ``(numtaps - 1) / 2`` input samples,
the group delay; output times are the input times minus it, so a filtered
shape keeps the time of the raw shape it comes from.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
from scipy import signal

__all__ = [
    "CausalDecimator",
    "causal_decimation_taps",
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


#: Taps of the causal anti-aliasing FIR per unit of decimation factor: with
#: ``6 * factor + 1`` taps (Hamming window, cut-off at 0.8 times the output
#: Nyquist frequency) the response is -0.4 dB at a fifth of the output rate,
#: -14 dB at its Nyquist frequency and below -60 dB from 0.8 times the output
#: rate on, for a group delay of ``3 * factor`` input samples (0.12 s for
#: 500 Hz -> 25 Hz).
CAUSAL_TAPS_PER_FACTOR = 6
#: Cut-off of the causal anti-aliasing FIR as a fraction of the output Nyquist
#: frequency (the zero-phase ``"decimate"`` filter uses the same 0.8).
CAUSAL_CUTOFF = 0.8


def causal_decimation_taps(factor: int, numtaps: int | None = None) -> np.ndarray:
    """Linear-phase low-pass FIR taps for decimating by an integer factor.

    A Hamming-windowed sinc (:func:`scipy.signal.firwin`) with its cut-off at
    ``0.8`` times the output Nyquist frequency, ``1 / (2 * factor)`` cycles
    per input sample. The taps are symmetric, so every frequency is delayed by
    the same ``(numtaps - 1) / 2`` input samples, and they sum to one (a
    constant passes unchanged).

    Parameters
    ----------
    factor : int
        Decimation factor (input rate / output rate), at least 1.
    numtaps : int, optional
        Filter length, odd. None: ``6 * factor + 1``.

    Returns
    -------
    taps : ndarray of shape (numtaps,)
        ``[1.0]`` for ``factor == 1`` (no filtering).

    Examples
    --------
    >>> taps = causal_decimation_taps(20)
    >>> len(taps), (len(taps) - 1) / 2, bool(np.allclose(taps, taps[::-1]))
    (121, 60.0, True)
    >>> round(float(taps.sum()), 12)
    1.0
    """
    factor = int(factor)
    if factor < 1:
        raise ValueError(f"the decimation factor must be at least 1, got {factor}")
    if factor == 1:
        return np.ones(1)
    if numtaps is None:
        numtaps = CAUSAL_TAPS_PER_FACTOR * factor + 1
    if numtaps < 3 or numtaps % 2 == 0:
        raise ValueError(f"numtaps must be an odd number >= 3, got {numtaps}")
    return signal.firwin(int(numtaps), CAUSAL_CUTOFF / factor)


def _fir_state(taps: np.ndarray, first: np.ndarray) -> np.ndarray:
    """Filter state of a signal that stood at ``first`` forever (no transient).

    For the direct form II transposed recursion, state ``i`` of a constant
    input ``x`` is ``x * sum(taps[i + 1:])``.
    """
    tail = np.cumsum(taps[::-1])[::-1][1:]
    return tail[:, None] * first[None, :]


#: Denominator of the FIR passed to :func:`scipy.signal.lfilter`. A length-1
#: denominator makes lfilter convolve and add the carried state afterwards,
#: which rounds differently at a chunk boundary than inside a chunk; with a
#: trailing zero it runs its direct form II transposed recursion, one fixed
#: sequence of operations per sample, so the output is bitwise independent of
#: the chunking (the zero coefficient contributes an exact 0).
_FIR_DENOMINATOR = np.array([1.0, 0.0])


class CausalDecimator:
    """Causal anti-aliased decimation by an integer factor, chunk by chunk.

    Every input sample is filtered by the FIR :func:`causal_decimation_taps`
    using only it and earlier samples; the output is the filtered sample at
    segment positions ``0, factor, 2 * factor, ...``. The filter state, the
    decimation phase and the last time carry over between :meth:`process`
    calls, so the concatenated output of any chunking of an episode is
    bitwise that of one call on the whole episode.

    Parameters
    ----------
    factor : int
        Decimation factor (input rate / output rate).
    source_rate : float
        Nominal input rate (Hz), for the group delay in seconds.
    numtaps : int, optional
        FIR length (odd). None: ``6 * factor + 1``.
    gap_tolerance : float, optional
        A step between input times longer than this (s) starts a new segment:
        the filter restarts (see Notes) and the first sample after the gap is
        an output. None: no gaps.

    Attributes
    ----------
    taps : ndarray of shape (numtaps,)
        The FIR.
    group_delay_samples : float
        ``(numtaps - 1) / 2`` input samples.
    group_delay : float
        The same in seconds at ``source_rate``.

    Notes
    -----
    **Time convention.** The output computed at input sample ``j`` gets the
    time ``times[j] - group_delay``: a linear-phase filter's output at ``j``
    is the smoothed input around ``j - (numtaps - 1) / 2``, so shapes, and
    the event times found on them, stay aligned with the raw data. The output
    is *available* ``group_delay`` later, at ``times[j]``.

    **Start of a segment.** The filter starts in the steady state of a signal
    that stood at the first sample forever, so a segment that starts at rest
    shows no start-up transient. The first output is at the first sample.

    Examples
    --------
    >>> dec = CausalDecimator(20, 500.0)
    >>> t = np.arange(1000) / 500.0
    >>> x = np.column_stack([np.sin(2 * np.pi * t), np.cos(2 * np.pi * t)])
    >>> out, out_t = dec.process(x, t)
    >>> out.shape, round(dec.group_delay, 3), out_t[:2].round(3).tolist()
    ((50, 2), 0.12, [-0.12, -0.08])
    >>> _ = dec.reset()                      # the same episode in chunks of 7
    >>> pieces = [dec.process(x[i:i + 7], t[i:i + 7]) for i in range(0, 1000, 7)]
    >>> bool(np.array_equal(np.concatenate([p[0] for p in pieces]), out))
    True
    """

    def __init__(self, factor: int, source_rate: float, *,
                 numtaps: int | None = None,
                 gap_tolerance: float | None = None):
        self.factor = int(factor)
        self.source_rate = float(source_rate)
        self.taps = causal_decimation_taps(self.factor, numtaps)
        self.gap_tolerance = None if gap_tolerance is None else float(gap_tolerance)
        self.group_delay_samples = (len(self.taps) - 1) / 2
        self.group_delay = self.group_delay_samples / self.source_rate
        self.reset()

    def reset(self) -> CausalDecimator:
        """Forget the stream (a new episode starts with the next sample).

        Returns
        -------
        self : CausalDecimator
        """
        self._state = None      # lfilter state (numtaps - 1, n_channels)
        self._count = 0         # samples of the current segment seen
        self._last_time = None  # time of the last sample seen
        return self

    @property
    def countdown(self) -> int:
        """Samples without a gap before the next output (0: the next one)."""
        return (-self._count) % self.factor

    def _segments(self, times: np.ndarray) -> list[tuple[slice, bool]]:
        """Segments of these times; True for those that start a new segment."""
        if self.gap_tolerance is None or len(times) == 0:
            return [(slice(0, len(times)), False)]
        restart_first = (self._last_time is not None
                         and times[0] - self._last_time > self.gap_tolerance)
        inner = np.flatnonzero(times[1:] - times[:-1] > self.gap_tolerance) + 1
        if not inner.size:
            return [(slice(0, len(times)), bool(restart_first))]
        bounds = [0, *inner.tolist(), len(times)]
        return [(slice(a, b), a > 0 or bool(restart_first))
                for a, b in zip(bounds[:-1], bounds[1:])]

    def next_outputs(self, times: np.ndarray) -> np.ndarray:
        """Positions among upcoming samples at which outputs will appear.

        Does not change the state.

        Parameters
        ----------
        times : ndarray of shape (k,)
            Times of the next ``k`` samples, following those already
            processed.

        Returns
        -------
        positions : ndarray of int
            Indices into ``times`` whose samples will produce an output.

        Examples
        --------
        >>> dec = CausalDecimator(4, 100.0)
        >>> dec.next_outputs(np.arange(10) / 100.0)
        array([0, 4, 8])
        """
        times = np.asarray(times, dtype=np.float64)
        count = self._count
        out = []
        for seg, restart in self._segments(times):
            if restart:
                count = 0
            first = (-count) % self.factor
            out.append(np.arange(seg.start + first, seg.stop, self.factor))
        return np.concatenate(out).astype(np.intp)

    def process(self, values: np.ndarray,
                times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Filter and decimate the next samples of the stream.

        Parameters
        ----------
        values : ndarray of shape (k, n_channels)
            The next samples, finite.
        times : ndarray of shape (k,)
            Their times (s), strictly increasing and after the last time seen.

        Returns
        -------
        out_values : ndarray of shape (m, n_channels)
            The outputs these samples complete (``m`` may be 0).
        out_times : ndarray of shape (m,)
            Their times: input time minus :attr:`group_delay`.
        """
        values = np.asarray(values, dtype=np.float64)
        times = np.asarray(times, dtype=np.float64)
        out_v, out_t = [], []
        for seg, restart in self._segments(times):
            if restart:
                self._state, self._count = None, 0
            v, t = values[seg], times[seg]
            if len(t) == 0:
                continue
            first = (-self._count) % self.factor
            if self.factor == 1:
                filtered = v.copy()
            else:
                if self._state is None:
                    self._state = _fir_state(self.taps, v[0])
                filtered, self._state = signal.lfilter(
                    self.taps, _FIR_DENOMINATOR, v, axis=0, zi=self._state)
            out_v.append(filtered[first::self.factor])
            out_t.append(t[first::self.factor] - self.group_delay)
            self._count += len(t)
        if len(times):
            self._last_time = float(times[-1])
        n_channels = values.shape[1] if values.ndim == 2 else 0
        if not out_v:
            return np.empty((0, n_channels)), np.empty(0)
        return (np.ascontiguousarray(np.concatenate(out_v)),
                np.concatenate(out_t))
