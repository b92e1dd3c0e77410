"""skshapelet: learn and detect contact events in force/torque streams.

Multidimensional shapelets learned from weakly labelled episodes (only the set of
events of each episode is known), detection and classification of the events in
new streams offline and online, event-aware metrics and scikit-learn
preprocessing transformers for robot force/torque data.
"""

__version__ = "0.4.1"

from . import _legacy  # noqa: E402

_legacy.install()  # model files saved before the relayout name old module paths

from .core._rate import SamplingRateWarning  # noqa: E402
from .core._shapelet import Shapelet  # noqa: E402
from .detect._detector import WeakShapeletEventDetector  # noqa: E402
from .detect._online import OnlineEventDetector, OnlineStepError, StreamGapWarning  # noqa: E402
from .detect._sources import stream_events  # noqa: E402
from .learn._ambiguity import AmbiguousLabelWarning  # noqa: E402
from .learn._diagnosis import UnreliableLabelWarning  # noqa: E402
from .preprocessing._np_normalizer import NpNormalizer  # noqa: E402
from .preprocessing._orientation import EulerToQuaternion  # noqa: E402
from .preprocessing._transformers import (  # noqa: E402
    Downsampler,
    GravityCompensator,
    TaskFrameTransformer,
)

__all__ = [
    "WeakShapeletEventDetector",
    "OnlineEventDetector",
    "OnlineStepError",
    "StreamGapWarning",
    "GravityCompensator",
    "TaskFrameTransformer",
    "Downsampler",
    "NpNormalizer",
    "EulerToQuaternion",
    "Shapelet",
    "AmbiguousLabelWarning",
    "UnreliableLabelWarning",
    "SamplingRateWarning",
    "stream_events",
    "__version__",
]
