"""Plan-based rejection: only the labels the current plan step allows (thesis §5).

The thesis proposes, as future work on responsiveness, shorter shapelets
whose extra false alarms are rejected by the robot's plan: a robot that is
wiping cannot hit a fixed screw while it is still approaching the table. The
application states which labels its plan allows from which time on, as a
*schedule* of steps ``[(since, labels), ...]``: a step applies to the events
whose time is at or after its ``since`` (seconds, the stream's clock) and
before the next step's; events before the first step are all allowed, and a
step's ``labels`` of None allows every label.

Batch (``predict_events(X, allowed=...)``) and stream
(``OnlineEventDetector.set_allowed``) both filter with :func:`allowed_events`,
by the event time, so a stream told the same schedule emits exactly the
events of batch detection.
"""

from __future__ import annotations

import numbers
from collections.abc import Iterable

import numpy as np

__all__ = ["check_schedule", "check_allowed", "allowed_events"]


def _label_set(labels, where):
    if labels is None:
        return None
    if isinstance(labels, str) or not isinstance(labels, Iterable):
        raise TypeError(f"{where}: the allowed labels must be a collection of "
                        f"label strings or None, got {labels!r}")
    out = frozenset(labels)
    bad = [lab for lab in out if not isinstance(lab, str)]
    if bad:
        raise TypeError(f"{where}: labels must be strings, got {bad[0]!r}")
    return out


def check_schedule(spec, where="allowed"):
    """One episode's plan as a schedule ``[(since, frozenset or None), ...]``.

    Parameters
    ----------
    spec : None, collection of str, or sequence of (float, collection or None)
        None: every label is allowed; a collection of labels: those labels for
        the whole episode; steps ``(since, labels)`` in increasing ``since``.
    where : str
        Named in error messages.

    Returns
    -------
    schedule : list of (float, frozenset or None)

    Examples
    --------
    >>> check_schedule({"touch"})
    [(-inf, frozenset({'touch'}))]
    >>> check_schedule([(0.0, ["touch"]), (2.5, None)])
    [(0.0, frozenset({'touch'})), (2.5, None)]
    """
    if spec is None:
        return [(-np.inf, None)]
    items = list(spec) if not isinstance(spec, (set, frozenset, str)) else None
    if items is None or all(isinstance(x, str) for x in items):
        return [(-np.inf, _label_set(spec, where))]
    steps = []
    for k, step in enumerate(items):
        try:
            since, labels = step
        except (TypeError, ValueError):
            raise TypeError(f"{where}: step {k} must be a (since, labels) pair, "
                            f"got {step!r}") from None
        if not isinstance(since, numbers.Real) or np.isnan(since):
            raise ValueError(f"{where}: step {k} needs a time in seconds, "
                             f"got {since!r}")
        if steps and since <= steps[-1][0]:
            raise ValueError(f"{where}: the steps' times must increase, step {k} "
                             f"at {since!r} follows {steps[-1][0]!r}")
        steps.append((float(since), _label_set(labels, f"{where}, step {k}")))
    return steps


def check_allowed(allowed, n_episodes):
    """One schedule per episode from ``predict_events``' ``allowed``.

    Examples
    --------
    >>> check_allowed(None, 2)
    [None, None]
    >>> check_allowed([{"a"}, None], 2)[0]
    [(-inf, frozenset({'a'}))]
    """
    if allowed is None:
        return [None] * n_episodes
    if isinstance(allowed, (str, set, frozenset)) or not isinstance(allowed,
                                                                   Iterable):
        raise TypeError("allowed must hold one entry per episode (None, a "
                        "collection of labels or a list of (since, labels) "
                        f"steps), got {allowed!r}")
    allowed = list(allowed)
    if len(allowed) != n_episodes:
        raise ValueError(f"allowed has {len(allowed)} entries for {n_episodes} "
                         "episodes; give one per episode")
    return [None if a is None else check_schedule(a, f"allowed, episode {i}")
            for i, a in enumerate(allowed)]


def allowed_events(events, schedule):
    """The events whose label the schedule allows at their time.

    Parameters
    ----------
    events : list of tuple
        ``(label, time, ...)``.
    schedule : list of (float, frozenset or None) or None
        From :func:`check_schedule`; None allows everything.

    Returns
    -------
    events : list of tuple

    Examples
    --------
    >>> plan = check_schedule([(0.0, {"touch"}), (5.0, {"lift"})])
    >>> allowed_events([("touch", 1.0), ("lift", 2.0), ("touch", 6.0),
    ...                 ("lift", 7.0)], plan)
    [('touch', 1.0), ('lift', 7.0)]
    """
    if not schedule or not events:
        return events
    starts = np.array([s for s, _ in schedule])
    out = []
    for event in events:
        k = int(np.searchsorted(starts, event[1], side="right")) - 1
        labels = schedule[k][1] if k >= 0 else None
        if labels is None or event[0] in labels:
            out.append(event)
    return out
