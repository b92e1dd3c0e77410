"""Event-aware metrics and scorers for timed event predictions (thesis §4.1).

A predicted ``(label, time)`` event is a true positive when it is the match of a
labelled event of the same label in the same episode less than ``dt_max``
seconds away (thesis Alg. 7); see :func:`match_events`.

- :func:`match_events`: TP, FP, FN and time differences per label;
- :func:`event_precision_recall_fscore`: precision, recall, F1 and support,
  per label or averaged, like :func:`sklearn.metrics.precision_recall_fscore_support`;
- :func:`event_report`: the per-label table of thesis Table 4.2;
- :func:`detection_latency`: when a stream confirms its true positives;
- :func:`label_confusion`: which label fires near which labelled event;
- :func:`make_event_scorer`, :func:`event_scorers`, :data:`EVENT_SCORERS`:
  scorers for ``GridSearchCV`` and ``cross_validate``.
"""

from ._bag import bag_precision_recall_fscore, bag_report
from ._classification import (
    EventReport,
    event_precision_recall_fscore,
    event_report,
    match_events,
)
from ._confusion import label_confusion
from ._latency import detection_latency
from ._scorer import EVENT_SCORERS, event_scorers, make_event_scorer

__all__ = [
    "EVENT_SCORERS",
    "EventReport",
    "detection_latency",
    "bag_precision_recall_fscore",
    "bag_report",
    "event_precision_recall_fscore",
    "event_report",
    "event_scorers",
    "label_confusion",
    "make_event_scorer",
    "match_events",
]
