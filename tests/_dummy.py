"""Tiny picklable estimators for the scorer tests (importable by joblib workers)."""

import numpy as np
from sklearn.base import BaseEstimator, TransformerMixin


def step_events(x, threshold, sampling_rate, shift=0.0):
    """Events "rise"/"fall" where channel 0 crosses ``threshold`` up/down."""
    above = x[:, 0] > threshold
    change = np.flatnonzero(np.diff(above.astype(np.int8)))
    events = []
    for i in change + 1:
        label = "rise" if above[i] else "fall"
        events.append((label, i / sampling_rate + shift, 0.0))  # extra field
    return events


def make_step_data(n_episodes=12, n_samples=100, sampling_rate=25.0, seed=0):
    """Episodes with one up and one down step of channel 0 and their true events."""
    rng = np.random.default_rng(seed)
    X = np.zeros((n_episodes, n_samples, 2))
    y = []
    for k in range(n_episodes):
        up = int(rng.integers(5, n_samples // 2))
        down = int(rng.integers(up + 5, n_samples - 5))
        X[k, up:down, 0] = 1.0
        X[k, :, 1] = rng.normal(size=n_samples)
        y.append([("rise", up / sampling_rate), ("fall", down / sampling_rate)])
    return X, y


class StepDetector(BaseEstimator):
    """Detects threshold crossings of channel 0, ``shift`` seconds late."""

    def __init__(self, threshold=0.5, shift=0.0, sampling_rate=25.0):
        self.threshold = threshold
        self.shift = shift
        self.sampling_rate = sampling_rate

    def fit(self, X, y=None):
        self.n_episodes_fit_ = len(X)
        return self

    def predict_events(self, X):
        out = np.empty(len(X), dtype=object)
        for i, x in enumerate(X):
            out[i] = step_events(np.asarray(x), self.threshold, self.sampling_rate,
                                 self.shift)
        return out

    def predict(self, X):
        return self.predict_events(X)


class PredictEventsFirst(StepDetector):
    """Its ``predict`` must never be used by an event scorer."""

    def predict(self, X):
        raise AssertionError("the scorer must call predict_events, not predict")


class PredictOnly(BaseEstimator):
    """Has ``predict`` (returning events) but no ``predict_events``."""

    def __init__(self, threshold=0.5):
        self.threshold = threshold

    def fit(self, X, y=None):
        return self

    def predict(self, X):
        return [step_events(np.asarray(x), self.threshold, 25.0) for x in X]


class Identity(TransformerMixin, BaseEstimator):
    """Pass-through transformer for Pipeline tests (keeps 3-D input)."""

    def fit(self, X, y=None):
        return self

    def transform(self, X):
        return X


class CountingDetector(StepDetector):
    """Counts its ``predict_events`` calls (sequential use only)."""

    calls = 0

    def predict_events(self, X):
        type(self).calls += 1
        return super().predict_events(X)
