"""Parameter checks that scikit-learn's validation lets through.

``Interval(Real, ...)`` accepts ``True`` and ``False`` (``bool`` is an
``int``), so ``threshold=True`` would be a delta of 1.0 and
``sampling_rate=True`` 1 Hz. A parameter that is not a boolean refuses them.
"""

from __future__ import annotations

import numbers

import numpy as np

from ._compat import InvalidParameterError

__all__ = ["check_count", "check_gap_tolerance", "check_generator",
           "refuse_bools"]

#: Constraints under which a bool is a meaningful value.
_BOOL_CONSTRAINTS = ("boolean", "verbose")


def refuse_bools(estimator) -> None:
    """Raise InvalidParameterError for a bool given to a non-boolean parameter.

    Examples
    --------
    >>> from skshapelet import WeakShapeletEventDetector
    >>> refuse_bools(WeakShapeletEventDetector(threshold=0.2))
    >>> refuse_bools(WeakShapeletEventDetector(threshold=True))
    Traceback (most recent call last):
    ...
    sklearn.utils._param_validation.InvalidParameterError: The 'threshold' ...
    """
    constraints = getattr(type(estimator), "_parameter_constraints", {})
    for name, allowed in constraints.items():
        value = getattr(estimator, name, None)
        if not isinstance(value, (bool, np.bool_)):
            continue
        if any(isinstance(c, str) and c in _BOOL_CONSTRAINTS for c in allowed):
            continue
        raise InvalidParameterError(
            f"The {name!r} parameter of {type(estimator).__name__} got {value!r}, "
            "a bool, where a number is expected (True would be read as 1); give "
            "a number")


def check_gap_tolerance(value) -> float:
    """``gap_tolerance`` as a float: a positive number of seconds (inf: none).

    The same rule for batch detection and streams.

    Examples
    --------
    >>> check_gap_tolerance(0.12)
    0.12
    >>> check_gap_tolerance(-1)
    Traceback (most recent call last):
    ...
    ValueError: gap_tolerance must be a positive number of seconds, got -1
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(
            value, (numbers.Real, np.number)) or not value > 0:
        raise ValueError(f"gap_tolerance must be a positive number of seconds, "
                         f"got {value!r}")
    return float(value)


def check_count(value, name: str) -> int:
    """A non-negative whole number (``n_episodes`` of the data generators).

    Examples
    --------
    >>> check_count(3, "n_episodes")
    3
    >>> check_count(2.5, "n_episodes")
    Traceback (most recent call last):
    ...
    TypeError: n_episodes must be a whole number of episodes (an int), got 2.5
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(
            value, (numbers.Integral, np.integer)):
        raise TypeError(f"{name} must be a whole number of episodes (an int), got "
                        f"{value!r}")
    if value < 0:
        raise ValueError(f"{name} must be 0 or more, got {value!r}")
    return int(value)


def check_generator(n_episodes, kinds, known, what: str, p_event):
    """The common arguments of the synthetic episode generators, checked.

    Parameters
    ----------
    n_episodes : int
    kinds : iterable of str
        Event kinds asked for; each must be one of ``known``.
    known : sequence of str
    what : str
        The kinds' name in the error (``"contact kind"``).
    p_event : float
        Probability of each kind in an episode, in [0, 1].

    Returns
    -------
    n_episodes : int
    kinds : tuple of str

    Examples
    --------
    >>> check_generator(3, ["a"], ("a", "b"), "kind", 0.5)
    (3, ('a',))
    >>> check_generator(3, ["c"], ("a", "b"), "kind", 0.5)
    Traceback (most recent call last):
    ...
    ValueError: unknown kind 'c'; choose from ['a', 'b']
    """
    kinds = tuple(kinds)
    for kind in kinds:
        if kind not in known:
            raise ValueError(f"unknown {what} {kind!r}; choose from {list(known)}")
    n_episodes = check_count(n_episodes, "n_episodes")
    if not 0.0 <= p_event <= 1.0:
        raise ValueError(f"p_event must be in [0, 1], got {p_event!r}")
    return n_episodes, kinds
