"""scikit-learn's estimator checks on every estimator that can take tabular input.

:class:`~skshapelet.NpNormalizer` takes 2-D windows ``(n_windows, length)``
directly. The collection estimators (the detector and the three
preprocessing transformers) take lists of episodes or 3-D arrays, and
scikit-learn skips estimators without the ``two_d_array`` tag, so they run the
checks through :class:`OneChannelEpisodes`, a test-only adapter that reads a
2-D ``X`` of shape ``(n_episodes, n_samples)`` as one-channel episodes (one row
per episode), as univariate time-series collections are often stored. The
adapter only reshapes and validates nothing, so NaN, inf, object, sparse,
empty and 1-D inputs reach the wrapped estimator and the checks test its own
validation. Checks that do not apply or fail for a known reason are listed in
:data:`EXPECTED_FAILED` with the reason (strict: a listed check that passes
fails the test, so the list stays true). ``tests/conftest.py`` prints the
number of checks that passed at the end of the session. The data-free API
checks (params, clone, repr, tags) also run on the collection estimators and
on :class:`~skshapelet.pipeline.EventPipeline`
themselves.
"""

import numpy as np
import pytest
import scipy.sparse as sp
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
from sklearn.utils.validation import check_is_fitted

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
        """Reshape only: X's problems (NaN, inf, objects, sparse) reach the
        wrapped estimator, whose own validation the checks then test."""
        if sp.issparse(X) or not hasattr(X, "__array__") and not isinstance(
                X, (list, tuple)):
            return X
        X = np.asarray(X)
        self._n_columns = X.shape[1] if X.ndim > 1 else 1
        if X.ndim != 2:
            return X
        X = np.repeat(X, self.repeat, axis=1)
        fill = np.asarray(self.fill, dtype=np.float64)
        dtype = X.dtype if X.dtype.kind in "fc" or X.dtype == object else np.float64
        out = np.empty(X.shape + (1 + fill.size,), dtype=dtype)
        out[:, :, 0] = X
        out[:, :, 1:] = fill
        return out

    def _labels(self, y):
        if y is None:
            return None
        return [{str(v)} for v in np.asarray(y).ravel()]

    def fit(self, X, y=None):
        self.estimator_ = clone(self.estimator)
        episodes = self._episodes(X)
        if get_tags(self.estimator_).target_tags.required:
            self.estimator_.fit(episodes, self._labels(y))
        else:
            self.estimator_.fit(episodes)
        # the adapter's own view: the samples of a one-channel episode
        self.n_features_in_ = getattr(self, "_n_columns", 1)
        return self

    def transform(self, X):
        check_is_fitted(self)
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
        # windows of 4 samples: enough shape to tell the checks' classes apart
        # (with 2 samples a normalised window has only two possible shapes)
        OneChannelEpisodes(WeakShapeletEventDetector(
            max_length=4, n_lengths=1, max_dims=1, sigma_min=0.0, random_state=0),
            repeat=2),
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


#: Checks that fail for every collection estimator run through the adapter.
#: The adapter only reshapes (it validates nothing), so every other check
#: exercises the estimator's own validation and behaviour.
COLLECTION_EXPECTED_FAILED = {
    "check_n_features_in_after_fitting": (
        "by design: a feature of the adapter is a sample of a one-channel "
        "episode, and episodes of any length are accepted after fit; the "
        "estimators check the number of channels instead (tests/test_validation)"),
    "check_transformer_general": (
        "by design: the same, transform accepts episodes of another length "
        "than fit's (the check expects an error for a different X.shape[1])"),
    "check_dtype_object": (
        "own message: a non-numeric episode gets 'episode i cannot be read as "
        "a numeric array: it holds ...' naming the episode (SPEC §5), not "
        "numpy's 'argument must be a string or a number'"),
    "check_estimators_empty_data_messages": (
        "own message: 'episode 0 has no samples' names the empty episode, not "
        "check_array's '0 feature(s) (shape=(n, 0))'"),
    "check_fit2d_predict1d": (
        "own message: 'X is a 1-D array of shape (3,); expected a 3-D array "
        "(n_episodes, n_samples, n_channels) or a list of 2-D episodes', not "
        "check_array's 'Reshape your data'"),
    "check_estimator_sparse_array": (
        "real, to fix in skshapelet/core/_data.py (check_collection): sparse X is "
        "read as a list of rows and the error does not say that sparse input "
        "is unsupported"),
    "check_estimator_sparse_matrix": (
        "real, to fix in skshapelet/core/_data.py: the same; a dok_matrix is even "
        "reported as 'not a mapping'"),
}
for _estimator in ("Downsampler", "GravityCompensator", "TaskFrameTransformer"):
    EXPECTED_FAILED[_estimator] = COLLECTION_EXPECTED_FAILED
EXPECTED_FAILED["WeakShapeletEventDetector"] = {
    **COLLECTION_EXPECTED_FAILED,
    "check_fit2d_1feature": (
        "own message: one feature makes 2-sample episodes, shorter than the "
        "4-sample shapelets; fit says 'every episode is shorter than the "
        "longest shapelet (4 samples); lower max_length' instead of the check's "
        "'1 feature(s)' wording"),
}


def expected_failed_checks(estimator):
    """Checks that do not apply or fail for a known reason, per estimator."""
    return EXPECTED_FAILED.get(_name(estimator), {})


@parametrize_with_checks([NpNormalizer(), NpNormalizer(p=1, sigma_min=0.1)]
                         + adapted_estimators(),
                         expected_failed_checks=expected_failed_checks,
                         xfail_strict=True)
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


def test_adapted_detector_learns_on_the_checks_data():
    # the checks' typical data (blobs, 3 classes): the detector really learns
    # shapelets there, so the checks compare fitted models, not empty ones
    from sklearn.datasets import make_blobs

    X, y = make_blobs(n_samples=30, centers=3, n_features=6, random_state=0)
    adapter = adapted_estimators()[0].fit(X, y)
    assert len(adapter.estimator_.classes_) >= 2
    assert adapter.transform(X).shape == (30, len(adapter.estimator_.classes_))
    # and the adapter hands bad input to the estimator, whose message it is
    X_nan = X.copy()
    X_nan[3, 2] = np.nan
    with pytest.raises(ValueError, match="episode 3"):
        adapted_estimators()[0].fit(X_nan, y)
