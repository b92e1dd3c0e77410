"""scikit-learn's estimator checks on every estimator that can take tabular input.

:class:`~skshapelet.NpNormalizer` takes 2-D windows ``(n_windows, length)``
directly. The collection estimators (the detector and the three
preprocessing transformers) take lists of episodes or 3-D arrays, and
scikit-learn skips estimators without the ``two_d_array`` tag, so they run the
checks through :class:`OneChannelEpisodes`, a test-only adapter that reads a
2-D ``X`` of shape ``(n_episodes, n_samples)`` as one-channel episodes (one row
per episode), as univariate time-series collections are often stored. Checks
that do not apply are listed in :func:`expected_failed_checks` with the
reason. The data-free API checks (params, clone, repr, tags) also run on the
collection estimators and on :class:`~skshapelet.pipeline.EventPipeline`
themselves.
"""

import numpy as np
import pytest
from sklearn.base import BaseEstimator, TransformerMixin, clone
from sklearn.utils import get_tags
from sklearn.utils.estimator_checks import (
    check_do_not_raise_errors_in_init_or_set_params,
    check_estimator_cloneable,
    check_estimator_repr,
    check_estimator_tags_renamed,
    check_get_params_invariance,
    check_no_attributes_set_in_init,
    check_parameters_default_constructible,
    check_set_params,
    check_valid_tag_types,
    parametrize_with_checks,
)
from sklearn.utils.validation import check_is_fitted, validate_data

from skshapelet import (
    Downsampler,
    GravityCompensator,
    NpNormalizer,
    TaskFrameTransformer,
    WeakShapeletEventDetector,
)
from skshapelet.pipeline import make_event_pipeline

FT = ("fx", "fy", "fz", "tx", "ty", "tz")
QUAT = ("qx", "qy", "qz", "qw")


class OneChannelEpisodes(TransformerMixin, BaseEstimator):
    """Test-only adapter: a 2-D ``X`` is a collection of one-channel episodes.

    Row ``i`` of ``X`` is episode ``i``; its ``n_features`` columns are the
    samples of the first channel, each held for ``repeat`` samples (so that a
    check's narrow ``X`` still gives episodes longer than a shapelet or a
    resampling filter). ``fill`` gives constant values of further channels
    (e.g. zero torques and an identity orientation for the F/T transformers).
    The wrapped estimator is fitted on the 3-D array ``(n_episodes,
    n_features * repeat, 1 + len(fill))``; ``transform`` returns the first
    channel of its output, ``(n_episodes, n_out_samples)``, or for the detector
    its shapelet-transform features ``(n_episodes, n_labels)``. ``y`` (class
    labels or regression targets of the checks) becomes the weak label sets
    ``{str(y_i)}``.
    """

    def __init__(self, estimator=None, *, repeat=1, fill=()):
        self.estimator = estimator
        self.repeat = repeat
        self.fill = fill

    def _episodes(self, X):
        X = np.repeat(X, self.repeat, axis=1)
        fill = np.asarray(self.fill, dtype=np.float64)
        out = np.empty(X.shape + (1 + fill.size,))
        out[:, :, 0] = X
        out[:, :, 1:] = fill
        return out

    def fit(self, X, y=None):
        X = validate_data(self, X, reset=True)
        self.estimator_ = clone(self.estimator)
        if get_tags(self.estimator_).target_tags.required:
            labels = None if y is None else [{str(v)} for v in np.asarray(y).ravel()]
            self.estimator_.fit(self._episodes(X), labels)
        else:
            self.estimator_.fit(self._episodes(X))
        return self

    def transform(self, X):
        check_is_fitted(self)
        X = validate_data(self, X, reset=False)
        out = np.asarray(self.estimator_.transform(self._episodes(X)))
        return out[:, :, 0] if out.ndim == 3 else out

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        inner = get_tags(self.estimator)
        tags.target_tags.required = inner.target_tags.required
        tags.input_tags.allow_nan = inner.input_tags.allow_nan
        tags.non_deterministic = inner.non_deterministic
        return tags


#: zero fy..tz and the identity orientation, the channels after fx
FT_POSE_FILL = (0.0,) * 5 + (0.0, 0.0, 0.0, 1.0)


def adapted_estimators():
    return [
        OneChannelEpisodes(WeakShapeletEventDetector(
            max_length=2, n_lengths=1, max_dims=1, sigma_min=0.0, threshold=0.5,
            random_state=0), repeat=2),
        OneChannelEpisodes(Downsampler(12.5, source_rate=25.0, method="poly"),
                           repeat=4),
        OneChannelEpisodes(Downsampler(12.5, source_rate=25.0), repeat=40),
        OneChannelEpisodes(
            GravityCompensator(mass=1.0, center_of_mass=(0.0, 0.0, 0.05),
                               channels=FT + QUAT), fill=FT_POSE_FILL),
        OneChannelEpisodes(
            TaskFrameTransformer(direction=(1.0, 0.0), channels=FT + QUAT),
            fill=FT_POSE_FILL),
    ]


def _name(estimator):
    inner = getattr(estimator, "estimator", None)
    return type(inner if inner is not None else estimator).__name__


_NP_VALIDATION = ("NpNormalizer validates windows with its own np.asarray cast, "
                  "not sklearn's check_array")

EXPECTED_FAILED = {
    "NpNormalizer": {
        "check_n_features_in": (
            "by design: its features are channels; a 2-D X is (n_windows, "
            "length) of ONE channel, so n_features_in_ is 1, not X.shape[1]"),
        "check_n_features_in_after_fitting": (
            "by design: windows of any length are normalised, only the number "
            "of channels is fixed; a 2-D X has one channel"),
        "check_estimators_empty_data_messages": f"{_NP_VALIDATION}: an empty "
            "X (0 windows) is accepted instead of raising a ValueError",
        "check_estimator_sparse_tag": f"{_NP_VALIDATION}: sparse X is not "
            "rejected with a message saying sparse input is unsupported",
        "check_estimator_sparse_array": f"{_NP_VALIDATION}: same, sparse array",
        "check_estimator_sparse_matrix": f"{_NP_VALIDATION}: same, sparse matrix",
    },
}


def expected_failed_checks(estimator):
    """Checks that do not apply or fail for a known reason, per estimator."""
    return EXPECTED_FAILED.get(_name(estimator), {})


@parametrize_with_checks([NpNormalizer(), NpNormalizer(p=1, sigma_min=0.1)]
                         + adapted_estimators(),
                         expected_failed_checks=expected_failed_checks,
                         xfail_strict=False)
def test_sklearn_compatible_estimator(estimator, check):
    check(estimator)


DATA_FREE_CHECKS = [
    check_estimator_cloneable,
    check_estimator_repr,
    check_no_attributes_set_in_init,
    check_parameters_default_constructible,
    check_get_params_invariance,
    check_set_params,
    check_do_not_raise_errors_in_init_or_set_params,
    check_estimator_tags_renamed,
    check_valid_tag_types,
]


@pytest.mark.parametrize("estimator", [
    WeakShapeletEventDetector(),
    GravityCompensator(),
    TaskFrameTransformer(),
    Downsampler(),
    make_event_pipeline(GravityCompensator(), TaskFrameTransformer(),
                        Downsampler(), WeakShapeletEventDetector()),
], ids=lambda e: type(e).__name__)
@pytest.mark.parametrize("check", DATA_FREE_CHECKS, ids=lambda c: c.__name__)
def test_collection_estimators_api(estimator, check):
    check(type(estimator).__name__, estimator)
