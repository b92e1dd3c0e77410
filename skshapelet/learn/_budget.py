"""How much candidate search a fit asks for, checked before it starts (issue 20).

Alg. 1 of the thesis searches every (length, channel subset) group: with
``n`` channels and ``max_dims = d`` there are ``sum_k C(n, k)``, ``k <= d``,
subsets, which grows like ``2**n`` once ``d`` approaches ``n`` (16 channels
and ``max_dims=16``: 65,535 subsets). Each group cuts, normalises,
clusters and scores windows of ``k`` channels, so its cost grows with ``k``.
The *search work* counted here is therefore

    work = n_lengths * sum over subsets of (number of channels in the subset),

a count that does not depend on the data; the fit time grows about in
proportion to it for a given data set (``benchmarks/subset_budget.py``
measures the relation). :func:`check_search_budget` warns above
:data:`WARN_WORK` and refuses above :data:`MAX_WORK`, before any work is done.
"""

from __future__ import annotations

import warnings
from math import comb

__all__ = ["search_work", "check_search_budget", "WARN_WORK", "MAX_WORK"]

#: Work of the thesis configuration: 6 F/T channels, max_dims=3, 3 lengths.
DEFAULT_WORK = 3 * sum(k * comb(6, k) for k in range(1, 4))  # 288
#: Above this (50x the default) a fit warns that it may take long.
WARN_WORK = 50 * DEFAULT_WORK
#: Above this (1000x the default) a fit is refused.
MAX_WORK = 1000 * DEFAULT_WORK


def search_work(n_channels: int, max_dims: int, n_lengths: int) -> tuple[int, int, int]:
    """Size of the candidate search of one fit.

    Parameters
    ----------
    n_channels : int
        Number of channels of the training data.
    max_dims : int
        Largest channel subset of a shapelet.
    n_lengths : int
        Number of distinct candidate lengths.

    Returns
    -------
    n_subsets : int
        Number of channel subsets of at most ``max_dims`` channels.
    n_groups : int
        Number of (length, channel subset) groups searched.
    work : int
        ``n_lengths`` times the summed channel count of the subsets.

    Examples
    --------
    >>> search_work(6, 3, 3)
    (41, 123, 288)
    >>> search_work(16, 16, 3)
    (65535, 196605, 1572864)
    """
    dims = min(int(max_dims), int(n_channels))
    n_subsets = sum(comb(n_channels, k) for k in range(1, dims + 1))
    channels = sum(k * comb(n_channels, k) for k in range(1, dims + 1))
    return n_subsets, n_subsets * n_lengths, channels * n_lengths


def check_search_budget(n_channels: int, max_dims: int, n_lengths: int) -> int:
    """Refuse or warn about a fit whose channel-subset search explodes.

    Parameters
    ----------
    n_channels : int
        Number of channels of the training data.
    max_dims : int
        Largest channel subset of a shapelet.
    n_lengths : int
        Number of distinct candidate lengths.

    Returns
    -------
    work : int
        The search work (see :func:`search_work`).

    Raises
    ------
    ValueError
        Above :data:`MAX_WORK`, naming the number of subsets and what to do.

    Warns
    -----
    UserWarning
        Above :data:`WARN_WORK`.

    Examples
    --------
    >>> check_search_budget(6, 3, 3)
    288
    >>> check_search_budget(16, 16, 3)
    Traceback (most recent call last):
    ...
    ValueError: max_dims=16 with 16 channels means 65,535 channel subsets \
(196,605 (length, subset) groups with 3 lengths), about 5461x the candidate \
search of the thesis set-up (6 channels, max_dims=3), above the limit of \
1000x; lower max_dims (max_dims=3 gives 696 subsets here) or give fewer \
channels (e.g. only fx fy fz tx ty tz, without pose columns)
    """
    n_subsets, n_groups, work = search_work(n_channels, max_dims, n_lengths)
    if work <= WARN_WORK:
        return work
    ratio = work / DEFAULT_WORK
    fewer = search_work(n_channels, 3, n_lengths)[0]
    what = (f"max_dims={max_dims} with {n_channels} channels means "
            f"{n_subsets:,} channel subsets ({n_groups:,} (length, subset) groups "
            f"with {n_lengths} length{'s' if n_lengths != 1 else ''}), about "
            f"{ratio:.0f}x the candidate search of the thesis set-up (6 channels, "
            "max_dims=3)")
    advice = ("lower max_dims"
              + (f" (max_dims=3 gives {fewer:,} subsets here)"
                 if max_dims > 3 and n_channels > 3 else "")
              + " or give fewer channels (e.g. only fx fy fz tx ty tz, without "
              "pose columns)")
    if work > MAX_WORK:
        raise ValueError(f"{what}, above the limit of "
                         f"{MAX_WORK // DEFAULT_WORK}x; {advice}")
    warnings.warn(f"{what}; the fit time grows about in proportion, so it may "
                  f"take long; to speed it up, {advice}", UserWarning,
                  stacklevel=4)
    return work
