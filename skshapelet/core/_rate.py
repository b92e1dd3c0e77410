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
  the rate it was fitted at: a time index in milliseconds or nanoseconds is
  an error, another rate a :class:`SamplingRateWarning`. Never silent.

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


def check_time_unit(rate: float, where: str) -> None:
    """Raise a ValueError when a rate says the time index is not in seconds.

    Examples
    --------
    >>> check_time_unit(25.0, "episode 0")
    >>> check_time_unit(2.5e-8, "episode 3")
    Traceback (most recent call last):
    ...
    ValueError: episode 3: the median time step is 4e+07, i.e. 2.5e-08 Hz, ...
    """
    lo, hi = PLAUSIBLE_RATES
    if np.isnan(rate) or lo <= rate <= hi:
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


def check_rates(rates, fitted_rate: float, working_rate: float | None,
                model_rate: float, *, names=None) -> None:
    """Compare the rates of new episodes with a fitted model's.

    An episode at ``rate`` is decimated by ``decimation_factor(rate,
    working_rate)``; the result must match ``model_rate`` (the rate the
    shapelets were learned at) within :data:`RATE_TOLERANCE`.

    Parameters
    ----------
    rates : sequence of float
        The episodes' rates (NaN: too short to tell, not checked).
    fitted_rate : float
        The training data's rate (for the message).
    working_rate : float or None
        The model's ``working_rate`` parameter.
    model_rate : float
        The rate of the learned shapelets.
    names : sequence of str, optional
        How to name each episode in messages (default ``episode <i>``).

    Raises
    ------
    ValueError
        A time index that is off by a factor 1e3, 1e6 or 1e9 (not seconds).

    Warns
    -----
    SamplingRateWarning
        Episodes at another rate, with the rates and what to do.
    """
    rates = np.asarray(list(rates), dtype=np.float64)
    if names is None:
        names = [f"episode {i}" for i in range(rates.size)]
    bad = []
    for name, rate in zip(names, rates):
        if np.isnan(rate):
            continue
        check_time_unit(rate, name)
        effective = rate / decimation_factor(rate, working_rate)
        if abs(effective / model_rate - 1.0) <= RATE_TOLERANCE:
            continue
        ratio = rate / fitted_rate
        for scale, unit in _UNITS:
            if abs(ratio * scale - 1.0) < 0.05 or abs(ratio / scale - 1.0) < 0.05:
                raise ValueError(
                    f"{name} is sampled at {rate:.4g} Hz by its time index, the "
                    f"model was fitted at {fitted_rate:.4g} Hz: a factor "
                    f"{scale:.0e} apart, so one of the time indexes is probably "
                    f"in {unit} instead of seconds")
        bad.append((name, rate, effective))
    if bad:
        name, rate, effective = bad[0]
        more = f" (and {len(bad) - 1} more)" if len(bad) > 1 else ""
        warnings.warn(
            f"{name}{more} is sampled at {rate:.4g} Hz and reaches the shapelets "
            f"at {effective:.4g} Hz, but they were learned at {model_rate:.4g} Hz "
            f"(training data at {fitted_rate:.4g} Hz): shapelet lengths are "
            "counts of samples, so detections at another rate are unreliable. "
            "Resample the data to the model's rate (e.g. with Downsampler), fit "
            "at this rate, or check the time index / sampling_rate",
            SamplingRateWarning, stacklevel=3)
