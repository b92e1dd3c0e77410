"""Which label fires near which labelled event: a confusion count of predictions.

:func:`label_confusion` assigns every predicted event to the nearest labelled
event of its episode; :func:`skshapelet.plotting.plot_label_confusion` draws
the counts.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..core._config import DEFAULT_DT_MAX
from ..core._data import check_events

__all__ = ["NO_EVENT", "label_confusion"]

#: Row of :func:`label_confusion` for predictions with no labelled event near.
NO_EVENT = "(no labelled event)"


def label_confusion(y_true, y_pred, *, dt_max=None):
    """Which label fires where another is labelled: counts of predictions.

    Every predicted event is assigned to the nearest labelled event of its
    episode (any label) within ``dt_max`` seconds, or to :data:`NO_EVENT`
    when there is none. The diagonal counts predictions near an event of
    their own label; an off-diagonal cell ``(a, b)`` counts predictions of
    ``b`` near a labelled ``a``: ``b``'s shapelet confuses the two events.
    Unlike the one-to-one matching of the scores, several predictions can be
    counted at one labelled event.

    Parameters
    ----------
    y_true, y_pred : sequence of list of (str, float)
    dt_max : float, optional
        Tolerance in seconds (default 2.0, the scorer's).

    Returns
    -------
    counts : pandas.DataFrame
        Integer counts, rows the labelled labels (sorted) and
        :data:`NO_EVENT`, columns the predicted labels (sorted; the labelled
        ones first).

    Examples
    --------
    >>> y_true = [[("a", 1.0), ("b", 5.0)]]
    >>> y_pred = [[("a", 1.1), ("a", 5.2), ("b", 9.0)]]
    >>> label_confusion(y_true, y_pred)
                         a  b
    a                    1  0
    b                    1  0
    (no labelled event)  0  1
    """
    dt_max = DEFAULT_DT_MAX if dt_max is None else float(dt_max)
    true = check_events(y_true, "y_true")
    pred = check_events(y_pred, "y_pred")
    if len(true) != len(pred):
        raise ValueError(f"y_true has {len(true)} episodes but y_pred has "
                         f"{len(pred)}; pass one event list per episode to both")
    true_labels = sorted({lab for ev in true for lab, _ in ev})
    pred_labels = sorted({lab for ev in pred for lab, _ in ev})
    columns = true_labels + [lab for lab in pred_labels if lab not in true_labels]
    rows = true_labels + [NO_EVENT]
    counts = pd.DataFrame(0, index=rows, columns=columns, dtype=np.int64)
    for t_ev, p_ev in zip(true, pred):
        if not p_ev:
            continue
        t_time = np.array([t for _, t in t_ev], dtype=float)
        for lab, t in p_ev:
            if t_time.size:
                k = int(np.argmin(np.abs(t_time - t)))
                near = t_ev[k][0] if abs(t_time[k] - t) < dt_max else NO_EVENT
            else:
                near = NO_EVENT
            counts.loc[near, lab] += 1
    return counts
