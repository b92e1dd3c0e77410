"""Progress lines for long runs: CV folds of the demo and phases of a fit.

One small reporter, :class:`Progress`, counts finished steps of a known total
and prints ``desc: done/total (pct) elapsed ..., ETA ...`` lines. It writes
plain text, one line per reported step, so that a log file or a pipe reads
well; on a terminal it uses a ``tqdm`` bar when that optional package is
installed (``pip install skshapelet[progress]``) and rewrites one line
otherwise. The learner and the detector route their ``verbose`` output here
(through :mod:`skshapelet.core._parallel`), never through joblib's own verbose
printing.
"""

from __future__ import annotations

import sys
import time
from typing import TextIO

__all__ = ["Progress", "format_seconds", "fit_progress"]

#: Prefix of the lines a fit prints with ``verbose > 0``.
FIT_PREFIX = "[skshapelet]"
#: With ``0 < verbose < VERBOSE_EVERY_STEP`` a phase prints at most one line
#: per this many seconds (plus its last one); from ``VERBOSE_EVERY_STEP`` on,
#: one line per finished task.
VERBOSE_INTERVAL_S = 2.0
VERBOSE_EVERY_STEP = 10


def format_seconds(seconds: float) -> str:
    """A short human duration: ``"4.2 s"``, ``"3 min 05 s"``, ``"1 h 02 min"``.

    Examples
    --------
    >>> format_seconds(4.24)
    '4.2 s'
    >>> format_seconds(185)
    '3 min 05 s'
    >>> format_seconds(3720)
    '1 h 02 min'
    """
    if seconds != seconds or seconds < 0:  # NaN or negative: unknown
        return "?"
    if seconds < 60:
        return f"{seconds:.1f} s"
    minutes, secs = divmod(int(round(seconds)), 60)
    if minutes < 60:
        return f"{minutes} min {secs:02d} s"
    hours, minutes = divmod(minutes, 60)
    return f"{hours} h {minutes:02d} min"


def _tqdm_class():
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    return tqdm


class Progress:
    """Count finished steps and print progress with the elapsed time and an ETA.

    Parameters
    ----------
    total : int or None
        Number of steps; None when unknown (no percentage, no ETA).
    desc : str
        What is counted, printed at the start of every line.
    out : file-like, default=sys.stderr
    enabled : bool, default=True
        False makes every method a no-op.
    min_interval : float, default=0.0
        Seconds between two printed lines (the last step always prints).
    bar : {"auto", "tqdm", "plain"}, default="auto"
        ``"auto"`` uses a tqdm bar on a terminal when tqdm is installed,
        plain text lines otherwise; ``"plain"`` always writes plain lines.
    unit : str, default=""
        Name of a step, printed after the count (e.g. ``"folds"``).

    Examples
    --------
    >>> import io
    >>> out = io.StringIO()
    >>> with Progress(2, "folds", out=out, clock=iter([0.0, 2.0, 5.0]).__next__) as p:
    ...     p.update(note="F1 0.8")
    ...     p.update()
    >>> print(out.getvalue(), end="")
    folds: 1/2 (50%) elapsed 2.0 s, ETA 2.0 s  F1 0.8
    folds: 2/2 (100%) elapsed 5.0 s
    """

    def __init__(self, total: int | None, desc: str, *, out: TextIO | None = None,
                 enabled: bool = True, min_interval: float = 0.0,
                 bar: str = "auto", unit: str = "", clock=time.perf_counter):
        if bar not in ("auto", "tqdm", "plain"):
            raise ValueError(f"bar must be 'auto', 'tqdm' or 'plain', got {bar!r}")
        self.total = None if total is None else int(total)
        self.desc = desc
        self.out = sys.stderr if out is None else out
        self.enabled = bool(enabled)
        self.min_interval = float(min_interval)
        self.unit = unit
        self.done = 0
        self._clock = clock
        self._start = clock() if self.enabled else 0.0
        self._last_print = -float("inf")
        self._tqdm = None
        if self.enabled and bar != "plain":
            tqdm = _tqdm_class()
            isatty = getattr(self.out, "isatty", lambda: False)()
            if bar == "tqdm" and tqdm is None:
                raise ImportError("bar='tqdm' needs the tqdm package: "
                                  "pip install skshapelet[progress]")
            if tqdm is not None and (bar == "tqdm" or isatty):
                self._tqdm = tqdm(total=self.total, desc=desc, file=self.out,
                                  unit=f" {unit}" if unit else "it", leave=True)

    @property
    def elapsed(self) -> float:
        """Seconds since the reporter was created."""
        return self._clock() - self._start

    def eta(self, elapsed: float | None = None) -> float:
        """Estimated seconds left (mean time per step so far); NaN if unknown."""
        if not self.total or not self.done:
            return float("nan")
        elapsed = self.elapsed if elapsed is None else elapsed
        return elapsed / self.done * max(self.total - self.done, 0)

    def line(self, note: str = "", now: float | None = None) -> str:
        """The progress line for the current state (at clock time ``now``)."""
        elapsed = self.elapsed if now is None else now - self._start
        count = f"{self.done}" if self.total is None else f"{self.done}/{self.total}"
        if self.unit:
            count += f" {self.unit}"
        text = f"{self.desc}: {count}"
        if self.total:
            text += f" ({100 * self.done / self.total:.0f}%)"
        text += f" elapsed {format_seconds(elapsed)}"
        if self.total and self.done < self.total:
            text += f", ETA {format_seconds(self.eta(elapsed))}"
        if note:
            text += f"  {note}"
        return text

    def update(self, n: int = 1, note: str = "") -> None:
        """Record ``n`` finished steps and print a line unless throttled."""
        if not self.enabled:
            return
        self.done += n
        if self._tqdm is not None:
            self._tqdm.update(n)
            if note:
                self._tqdm.set_postfix_str(note)
            return
        now = self._clock()
        last = self.total is not None and self.done >= self.total
        if not last and now - self._last_print < self.min_interval:
            return
        self._last_print = now
        print(self.line(note, now), file=self.out, flush=True)

    def close(self) -> None:
        """End the reporter (closes a tqdm bar)."""
        if self._tqdm is not None:
            self._tqdm.close()
            self._tqdm = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


def fit_progress(verbose, desc: str, total: int | None) -> Progress:
    """The reporter of one phase of a fit or prediction for ``verbose``.

    ``verbose`` 0 (or False) prints nothing; from 1 on a phase prints at most
    one line per :data:`VERBOSE_INTERVAL_S` seconds and its last one; from
    :data:`VERBOSE_EVERY_STEP` on one line per finished task. Lines go to
    stderr, prefixed with :data:`FIT_PREFIX`, as plain text (a fit has many
    short phases, too many for bars).

    Examples
    --------
    >>> fit_progress(0, "clustering", 6).enabled
    False
    >>> fit_progress(1, "clustering", 6).desc
    '[skshapelet] clustering'
    """
    level = int(verbose or 0)
    return Progress(total, f"{FIT_PREFIX} {desc}", enabled=level > 0, bar="plain",
                    unit="tasks",
                    min_interval=0.0 if level >= VERBOSE_EVERY_STEP
                    else VERBOSE_INTERVAL_S)
