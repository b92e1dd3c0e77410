"""Sampling rates: the rate a model works at and checks of new data against it.

Shapelet lengths are counts of samples (thesis Eq. 3.14: 50 samples at 25 Hz,
2 s). So that the defaults mean the same at any sensor rate, the detector

- works at :data:`WORKING_RATE` (the thesis's 25 Hz): faster data is first
  decimated by an integer factor with the causal anti-aliasing filter of
  :class:`~skshapelet.Downsampler` (``causal=True``), in fit, predict and the
  stream alike, so a 200 Hz or 500 Hz recording is learned from and detected
  in as the thesis's pipeline would after its resampling;
- sizes its longest shapelet in seconds (:data:`MAX_SHAPELET_SECONDS`) at that
  rate;
- checks the rate of every episode it predicts (and every stream) against
  the rate it was fitted at: an integer multiple of the shapelets' rate is
  decimated to it (the same causal filter), a time index in milliseconds or
  nanoseconds is an error, a rate above :data:`FAST_RATE` in training data a
  warning (milliseconds read as seconds look like it), any other rate a
  :class:`SamplingRateWarning`. Never silent.

Pure functions; :class:`~skshapelet.WeakShapeletEventDetector` and
:class:`~skshapelet.OnlineEventDetector` call them.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

__all__ = [
    "MAX_SHAPELET_SECONDS",
    "WORKING_RATE",
    "RATE_TOLERANCE",
    "SamplingRateWarning",
    "episode_rate",
    "decimation_factor",
    "check_time_unit",
    "check_rates",
    "rate_factor",
    "numpy_rate_note",
    "FAST_RATE",
]

#: Duration of the longest default shapelet (thesis §4.2.6: 50 samples at 25 Hz).
MAX_SHAPELET_SECONDS = 2.0
#: Default rate at which shapelets are learned and matched (the thesis's).
WORKING_RATE = 25.0
#: Relative difference of two rates still taken as the same rate.
RATE_TOLERANCE = 0.01
#: Plausible rates of a force/torque stream (Hz); outside them the time index
#: is almost surely not in seconds.
PLAUSIBLE_RATES = (1.0, 1e5)
#: Above this rate (Hz) training data warn: force/torque sensors rarely
#: sample faster, and a 25 Hz index in milliseconds read as seconds is 25 kHz.
FAST_RATE = 1e4

_UNITS = ((1e3, "milliseconds"), (1e6, "microseconds"), (1e9, "nanoseconds"))


class SamplingRateWarning(UserWarning):
    """Data reached a model at another sampling rate than it was fitted at."""


def episode_rate(times: np.ndarray) -> float:
    """The sampling rate of one episode: 1 / its median time step (Hz).

    NaN for an episode of fewer than two samples.

    Examples
    --------
    >>> import numpy as np
    >>> episode_rate(np.arange(10) / 200.0)
    200.0
    """
    times = np.asarray(times, dtype=np.float64)
    if times.size < 2:
        return math.nan
    return float(1.0 / np.median(np.diff(times)))


def decimation_factor(rate: float, working_rate: float | None) -> int:
    """Integer factor that brings ``rate`` down to about ``working_rate``.

    The largest factor ``k`` with ``rate / k >= working_rate`` (1 when the
    data are not faster than twice the working rate, or ``working_rate`` is
    None).

    Examples
    --------
    >>> decimation_factor(500.0, 25.0), decimation_factor(200.0, 25.0)
    (20, 8)
    >>> decimation_factor(30.0, 25.0), decimation_factor(100.0, None)
    (1, 1)
    """
    if working_rate is None or not rate > 0:
        return 1
    return max(1, int(math.floor(rate / working_rate * (1 + 1e-9))))


def check_time_unit(rate: float, where: str, *, warn_fast: bool = False,
                    parameter: float | None = None) -> None:
    """Raise a ValueError when a rate says the time index is not in seconds.

    Parameters
    ----------
    rate : float
    where : str
        What is sampled at ``rate`` (for the message).
    warn_fast : bool, default=False
        Warn (:class:`SamplingRateWarning`) above :data:`FAST_RATE`.
    parameter : float, optional
        The ``sampling_rate`` parameter the rate comes from (numpy input,
        which has no time index): the message names it.

    Examples
    --------
    >>> check_time_unit(25.0, "episode 0")
    >>> check_time_unit(2.5e-8, "episode 3")
    Traceback (most recent call last):
    ...
    ValueError: episode 3: the median time step is 4e+07, i.e. 2.5e-08 Hz, ...
    """
    lo, hi = PLAUSIBLE_RATES
    if np.isnan(rate):
        return
    if parameter is not None and not lo <= rate <= hi:
        raise ValueError(
            f"sampling_rate={parameter!r} Hz (the rate of numpy episodes, which "
            f"have no time index) is outside {lo:g}-{hi:g} Hz: give the rate of "
            "the samples in Hz (samples per second)")
    if lo <= rate <= hi:
        if warn_fast and rate > FAST_RATE:
            warnings.warn(
                f"{where}: the time index says {rate:.4g} Hz, faster than force/"
                f"torque sensors usually sample: if it is in milliseconds, the "
                f"data are at {rate / 1e3:.4g} Hz and every time comes out 1000x "
                "too small; convert it (index / 1e3) or give a TimedeltaIndex",
                SamplingRateWarning, stacklevel=3)
        return
    step = 1.0 / rate
    guess = ""
    for scale, name in _UNITS:
        if lo <= rate * scale <= hi:
            guess = (f"; it looks like {name} (the same data in seconds would "
                     f"be sampled at {rate * scale:.4g} Hz)")
            break
    raise ValueError(
        f"{where}: the median time step is {step:.3g}, i.e. {rate:.3g} Hz, "
        f"outside {lo:g}-{hi:g} Hz: the time index must be in seconds{guess}. "
        "Convert it (e.g. index / 1e9 for nanoseconds) or give a "
        "DatetimeIndex/TimedeltaIndex")


def rate_factor(rate: float, model_rate: float) -> int:
    """The integer decimation factor from ``rate`` to ``model_rate``, or 0.

    ``k`` when ``rate`` is ``k * model_rate`` within :data:`RATE_TOLERANCE`
    (``k >= 1``), 0 when it is no integer multiple.

    Examples
    --------
    >>> rate_factor(50.0, 25.0), rate_factor(100.2, 25.0), rate_factor(37.5, 25.0)
    (2, 4, 0)
    >>> rate_factor(12.5, 25.0)
    0
    """
    if not (rate > 0 and model_rate > 0):
        return 0
    k = int(round(rate / model_rate))
    if k >= 1 and abs(rate / (k * model_rate) - 1.0) <= RATE_TOLERANCE:
        return k
    return 0


def check_rates(rates, fitted_rate: float, working_rate: float | None,
                model_rate: float, *, names=None) -> list:
    """Compare the rates of new episodes with a fitted model's; their factors.

    An episode whose rate is an integer multiple ``k * model_rate`` of the
    rate the shapelets were learned at (:func:`rate_factor`) is decimated by
    ``k``, whatever rate the model was fitted at: a 25 Hz model reads 50 Hz
    data as a 200 Hz model does. Any other rate warns and is decimated as far
    as an integer factor brings it towards ``model_rate``.

    Parameters
    ----------
    rates : sequence of float
        The episodes' rates (NaN: too short to tell, not checked).
    fitted_rate : float
        The training data's rate (unit check and messages).
    working_rate : float or None
        The model's ``working_rate`` parameter (kept for the callers; the
        factor depends on ``model_rate`` alone).
    model_rate : float
        The rate of the learned shapelets.
    names : sequence of str, optional
        How to name each episode in messages (default ``episode <i>``).

    Returns
    -------
    factors : list of int
        The decimation factor of every episode (1: none; NaN rates: 0, the
        caller's default).

    Raises
    ------
    ValueError
        A time index that is off by a factor 1e3, 1e6 or 1e9 (not seconds).

    Warns
    -----
    SamplingRateWarning
        Episodes at another rate, with the rates and what to do.

    Examples
    --------
    >>> check_rates([25.0, 50.0, 100.0], 25.0, 25.0, 25.0)
    [1, 2, 4]
    """
    rates = np.asarray(list(rates), dtype=np.float64)
    if names is None:
        names = [f"episode {i}" for i in range(rates.size)]
    bad, factors = [], []
    for name, rate in zip(names, rates):
        if np.isnan(rate):
            factors.append(0)
            continue
        ratio = rate / fitted_rate
        for scale, unit in _UNITS:
            if abs(ratio * scale - 1.0) < 0.05 or abs(ratio / scale - 1.0) < 0.05:
                raise ValueError(
                    f"{name}: sampled at {rate:.4g} Hz by its time index, the "
                    f"model was fitted at {fitted_rate:.4g} Hz: a factor "
                    f"{scale:.0e} apart, so one of the time indexes is probably "
                    f"in {unit} instead of seconds (if the rates are right, "
                    "resample the data first, e.g. with Downsampler)")
        check_time_unit(rate, name)
        k = rate_factor(rate, model_rate)
        if k:
            factors.append(k)
            continue
        k = max(1, int(math.floor(rate / model_rate * (1 + 1e-9))))
        factors.append(k)
        bad.append((name, rate, rate / k))
    if bad:
        name, rate, effective = bad[0]
        more = f" (and {len(bad) - 1} more)" if len(bad) > 1 else ""
        warnings.warn(
            f"{name}{more} is sampled at {rate:.4g} Hz and reaches the shapelets "
            f"at {effective:.4g} Hz, but they were learned at {model_rate:.4g} Hz "
            f"(training data at {fitted_rate:.4g} Hz): shapelet lengths are "
            "counts of samples, so detections at another rate are unreliable. "
            "Resample the data to the model's rate (or an integer multiple of "
            "it, e.g. with Downsampler), fit at this rate, or check the time "
            "index / sampling_rate",
            SamplingRateWarning, stacklevel=3)
    return factors


def numpy_rate_note(parameter: float, fitted_rate: float, model_rate: float,
                    what: str = "numpy episodes") -> None:
    """Warn when samples without times are read at another rate than fitted.

    Numpy episodes (and stream samples without timestamps) have no time
    index: they are taken to be at the ``sampling_rate`` parameter. When that
    is not the rate of the training data (e.g. ``set_params(sampling_rate=50)``
    after a fit at 25 Hz) every time depends on it, so say what is done: an
    integer multiple of the shapelets' rate is decimated to it. (Other rates
    already warn in :func:`check_rates`.)

    Examples
    --------
    >>> numpy_rate_note(25.0, 25.0, 25.0)  # the fitted rate: silent
    """
    if not (parameter > 0 and fitted_rate > 0):
        return
    if abs(parameter / fitted_rate - 1.0) <= RATE_TOLERANCE:
        return
    k = rate_factor(parameter, model_rate)
    if not k:
        return
    done = (f"decimated by {k} to the shapelets' {model_rate:.4g} Hz" if k > 1
            else f"the shapelets' rate ({model_rate:.4g} Hz)")
    warnings.warn(
        f"{what} have no time index: they are read at sampling_rate="
        f"{parameter:.4g} Hz ({done}), but the model was fitted on "
        f"{fitted_rate:.4g} Hz data; event times follow sampling_rate. If the "
        f"samples are at {fitted_rate:.4g} Hz, set sampling_rate="
        f"{fitted_rate:.4g}", SamplingRateWarning, stacklevel=4)
