"""skshapelet: learn and detect contact events in force/torque streams.

Multidimensional shapelets learned from weakly labelled episodes (only the set of
events of each episode is known), detection and classification of the events in
new streams offline and online, event-aware metrics and scikit-learn
preprocessing transformers for robot force/torque data.
"""

__version__ = "0.1.0"

__all__ = ["__version__"]
