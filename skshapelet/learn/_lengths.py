"""Candidate shapelet lengths: the thesis's linear grid and an octave grid.

The thesis (Eq. 3.14) spaces the ``N_max`` lengths linearly,
``floor(sl_max * i / N_max)``: with three lengths and ``sl_max`` 2 s the
shortest is 2/3 s. An event much shorter than a window is diluted in it: a
transient of ``w`` samples in a window of ``L`` raises the window's standard
deviation by a factor that shrinks like ``sqrt(w / L)``, so a short impact in
a 2/3 s window stays below a noise floor it clears in a 1/4 s window, and its
window becomes the zero vector (thesis §3.4.2), neither a candidate nor a
match. Durations of contact events span several scales (an impact lasts
tenths of a second, a phase change seconds), and a change of scale matters in
ratio, not in difference, so :func:`octave_lengths` halves the length from
``sl_max`` down: the same count of lengths covers durations from 2 s to
``2 / 2**(N_max - 1)`` s.
"""

from __future__ import annotations

from ._search import candidate_lengths

__all__ = ["octave_lengths", "shapelet_lengths", "LENGTH_SPACINGS",
           "MIN_OCTAVE_LENGTH", "DEFAULT_N_LENGTHS"]

#: ``length_spacing`` options of the detector.
LENGTH_SPACINGS = ("linear", "octaves", "linear+octaves")
#: ``n_lengths=None``: the thesis's three linear lengths (2/3, 4/3 and 2 s at
#: the default ``max_length``), four octaves (1/4, 1/2, 1 and 2 s).
DEFAULT_N_LENGTHS = {"linear": 3, "octaves": 4, "linear+octaves": 3}
#: Shortest octave length in samples: fewer samples hardly have a shape.
MIN_OCTAVE_LENGTH = 4


def octave_lengths(max_length: int, n_lengths: int) -> list[int]:
    """``n_lengths`` lengths halving from ``max_length``, none below 4 samples.

    Parameters
    ----------
    max_length : int
        The longest length (``sl_max``), in samples.
    n_lengths : int
        Number of lengths (``N_max``); lengths below :data:`MIN_OCTAVE_LENGTH`
        (or below ``max_length`` when that is shorter) are left out.

    Returns
    -------
    lengths : list of int
        Increasing, without repeats.

    Examples
    --------
    >>> octave_lengths(50, 4)
    [6, 12, 25, 50]
    >>> octave_lengths(40, 4), octave_lengths(10, 4)
    ([5, 10, 20, 40], [5, 10])
    """
    max_length = int(max_length)
    floor = min(MIN_OCTAVE_LENGTH, max_length)
    lengths = {int(round(max_length / 2 ** k)) for k in range(int(n_lengths))}
    return sorted(v for v in lengths if v >= floor)


def short_octaves(lengths, ratio=8):
    """Octaves below the shortest of ``lengths``, down to ``max / ratio`` (>= 4).

    Examples
    --------
    >>> short_octaves([16, 33, 50])
    [6, 12]
    >>> short_octaves([13, 26, 40]), short_octaves([5, 10])
    ([5, 10], [])
    """
    top = max(lengths)
    low = max(MIN_OCTAVE_LENGTH, top / ratio - 0.5)
    out = [v for v in octave_lengths(top, 8) if low <= v < min(lengths)]
    return sorted(out)


def shapelet_lengths(max_length: int, n_lengths, spacing: str) -> list[int]:
    """The candidate lengths of one ``length_spacing`` rule.

    ``n_lengths=None`` takes :data:`DEFAULT_N_LENGTHS` of the rule.

    Examples
    --------
    >>> shapelet_lengths(50, 3, "linear"), shapelet_lengths(50, 3, "octaves")
    ([16, 33, 50], [12, 25, 50])
    >>> shapelet_lengths(50, None, "linear"), shapelet_lengths(50, None, "octaves")
    ([16, 33, 50], [6, 12, 25, 50])
    """
    if n_lengths is None and spacing in DEFAULT_N_LENGTHS:
        n_lengths = DEFAULT_N_LENGTHS[spacing]
    if spacing == "linear":
        return candidate_lengths(max_length, n_lengths)
    if spacing == "octaves":
        return octave_lengths(max_length, n_lengths)
    if spacing == "linear+octaves":
        linear = candidate_lengths(max_length, n_lengths)
        return short_octaves(linear) + linear
    raise ValueError(f"length_spacing must be one of {LENGTH_SPACINGS}, "
                     f"got {spacing!r}")
