"""How much channel-subset search a fit asks for, checked before it starts.

The *work* is ``n_lengths`` times the summed channel count of the subsets a
search may score (each (length, subset) group cuts, clusters and scores
windows of all its channels). The exhaustive search of Alg. 1 scores every
subset of at most ``max_dims`` channels; the forward search every single
channel plus, per label and stage, at most ``BEAM_WIDTH * TOP_CHANNELS``
extensions (:mod:`skshapelet.learn._channels`). A fit warns above
:data:`WARN_WORK` and refuses above :data:`MAX_WORK`, both multiples of the
thesis set-up (6 F/T channels, ``max_dims=3``, 3 lengths, exhaustive).
"""

from __future__ import annotations

import warnings
from math import comb

from ._channels import BEAM_WIDTH, TOP_CHANNELS

__all__ = ["search_work", "check_search_budget", "resolve_channel_search",
           "WARN_WORK", "MAX_WORK"]

#: Work of the thesis set-up.
DEFAULT_WORK = 3 * sum(k * comb(6, k) for k in range(1, 4))  # 288
WARN_WORK = 50 * DEFAULT_WORK
MAX_WORK = 1000 * DEFAULT_WORK


def search_work(n_channels: int, max_dims: int, n_lengths: int,
                channel_search: str = "exhaustive", n_labels: int = 1
                ) -> tuple[int, int]:
    """Most channel subsets a search scores, and its work.

    Examples
    --------
    >>> search_work(6, 3, 3)
    (41, 288)
    >>> search_work(24, 3, 3, "forward", n_labels=10)
    (384, 2772)
    """
    per_size = [comb(n_channels, k) for k in range(1, min(max_dims, n_channels) + 1)]
    if channel_search == "forward":
        per_size = per_size[:1] + [min(c, n_labels * BEAM_WIDTH * TOP_CHANNELS)
                                   for c in per_size[1:]]
    work = sum(k * c for k, c in enumerate(per_size, start=1))
    return sum(per_size), n_lengths * work


def resolve_channel_search(channel_search: str, n_channels: int, max_dims: int,
                           n_labels: int) -> str:
    """The search a fit runs (``"auto"`` resolved).

    ``"auto"`` is the forward search where it can score fewer subsets than
    the exhaustive one, the exhaustive one elsewhere: the forward search
    scores in stages, each with its own screening and final pass, which costs
    more than one exhaustive pass over as many subsets.

    Examples
    --------
    >>> [resolve_channel_search("auto", n, 3, 10) for n in (6, 9, 12)]
    ['exhaustive', 'exhaustive', 'forward']
    >>> resolve_channel_search("exhaustive", 24, 3, 10)
    'exhaustive'
    """
    if channel_search != "auto":
        return channel_search
    forward = search_work(n_channels, max_dims, 1, "forward", n_labels)[0]
    return "forward" if forward < search_work(n_channels, max_dims, 1)[0] else (
        "exhaustive")


def check_search_budget(n_channels: int, max_dims: int, n_lengths: int,
                        channel_search: str = "exhaustive", n_labels: int = 1
                        ) -> int:
    """The work of :func:`search_work`; warn or refuse when it explodes.

    Raises
    ------
    ValueError
        Above :data:`MAX_WORK`, naming the subsets and what to do.

    Examples
    --------
    >>> check_search_budget(6, 3, 3)
    288
    >>> check_search_budget(16, 16, 3)
    Traceback (most recent call last):
    ...
    ValueError: max_dims=16 with 16 channels means up to 65,535 channel \
subsets, 5461x the search of the thesis set-up (limit 1000x); use \
channel_search='forward', lower max_dims or give fewer channels
    >>> check_search_budget(24, 3, 3, "forward", n_labels=10)
    2772
    """
    n_subsets, work = search_work(n_channels, max_dims, n_lengths, channel_search,
                                  n_labels)
    if work <= WARN_WORK:
        return work
    advice = ("" if channel_search == "forward" else "use channel_search='forward', "
              ) + "lower max_dims or give fewer channels"
    what = (f"max_dims={max_dims} with {n_channels} channels means up to "
            f"{n_subsets:,} channel subsets, {work / DEFAULT_WORK:.0f}x the search "
            "of the thesis set-up")
    if work > MAX_WORK:
        raise ValueError(f"{what} (limit {MAX_WORK // DEFAULT_WORK}x); {advice}")
    warnings.warn(f"{what}: the fit may take long; {advice}", UserWarning,
                  stacklevel=4)
    return work
