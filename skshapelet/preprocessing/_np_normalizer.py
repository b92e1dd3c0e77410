"""NpNormalizer: the n_p normalisation of Def. 14 as a scikit-learn transformer."""

from __future__ import annotations

from numbers import Real

import numpy as np
from sklearn.base import BaseEstimator, TransformerMixin

from ..core._compat import Interval
from ..core._compat import fit_context as _fit_context
from ..core._data import MAX_ABS_VALUE
from ..core._normalization import np_normalize

__all__ = ["NpNormalizer"]


class NpNormalizer(TransformerMixin, BaseEstimator):
    """Per-channel n_p normalisation of subsequences (thesis Definition 14).

    This is Eq. 3.6 of the thesis as a scikit-learn transformer.

    Every channel of every window is centred and divided by its p-norm,
    ``(w - mean(w)) / ||w - mean(w)||_p``, unless its standard deviation is
    below ``sigma_min``: then it becomes the zero vector, which keeps sensor
    noise from being amplified into random shapes (thesis §3.4.2). With
    ``p=2`` the result is the z-normalisation scaled by ``1/sqrt(length)``;
    two normalised vectors are then at most 2 apart in the matching p-norm
    (Theorem 1, the "<= 2 property").

    :class:`WeakShapeletEventDetector` composes this transformer; it is the
    only implementation of the formula in the package.

    Parameters
    ----------
    p : float, default=2
        Order of the norm: 2 for the euclidean and angular metrics, 1 for the
        manhattan metric.
    sigma_min : float, array-like of shape (n_channels,), dict or "auto", \
default=0.0
        Noise floor per channel. Transforming windows directly takes a float or
        one value per channel; a dict by channel name or prefix and ``"auto"``
        are resolved by :class:`WeakShapeletEventDetector`, which knows the
        channel names and the data.

    See Also
    --------
    WeakShapeletEventDetector : Uses this normaliser inside the best match
        distance.

    Examples
    --------
    >>> import numpy as np
    >>> from skshapelet import NpNormalizer
    >>> windows = np.array([[[1.0, 10.0], [2.0, 10.0], [3.0, 10.01]]])
    >>> out = NpNormalizer(p=2, sigma_min=[0.1, 0.1]).fit_transform(windows)
    >>> np.round(out[0], 3)
    array([[-0.707,  0.   ],
           [ 0.   ,  0.   ],
           [ 0.707,  0.   ]])
    """

    _parameter_constraints: dict = {
        "p": [Interval(Real, 0, None, closed="neither")],
        "sigma_min": [Interval(Real, 0, None, closed="left"), "array-like", dict,
                      str],
    }

    def __init__(self, p=2, sigma_min=0.0):
        self.p = p
        self.sigma_min = sigma_min

    def _numeric_sigma(self, n_channels):
        if isinstance(self.sigma_min, (dict, str)):
            raise ValueError(
                f"sigma_min={self.sigma_min!r} needs channel names and data; use it "
                "through WeakShapeletEventDetector(normalizer=...) or pass numbers"
            )
        try:
            sigma = np.asarray(self.sigma_min, dtype=np.float64)
        except (TypeError, ValueError):
            raise TypeError(f"sigma_min must be a number or one number per channel, "
                            f"got {self.sigma_min!r}") from None
        if sigma.ndim > 1 or (sigma.ndim == 1 and sigma.size != n_channels):
            raise ValueError(
                f"sigma_min has {sigma.size} values but the windows have "
                f"{n_channels} channels"
            )
        if np.any(~np.isfinite(sigma)) or np.any(sigma < 0):
            raise ValueError("sigma_min must be finite and non-negative")
        return sigma

    @staticmethod
    def _check_windows(X):
        if X is None or isinstance(X, (str, bytes)):
            raise TypeError(f"expected an array of windows, got {X!r}")
        try:
            raw = np.asarray(X)
        except ValueError:  # nested lists of unequal lengths
            raise ValueError("the windows are ragged: every window must have the "
                             "same length and channels") from None
        if raw.dtype.kind == "O":
            try:
                raw = raw.astype(np.float64)
            except (TypeError, ValueError) as exc:
                raise TypeError(f"windows must be real numbers: {exc}") from None
        if raw.dtype.kind == "c":
            raise ValueError(f"Complex data not supported: windows must be real "
                             f"numbers, got dtype {raw.dtype}")
        if raw.dtype.kind not in "fiub":
            raise TypeError(f"windows must be real numbers, got an array of dtype "
                            f"{raw.dtype}")
        X = raw.astype(np.float64, copy=False)
        if X.ndim not in (2, 3):
            raise ValueError(
                f"expected windows of shape (n_windows, length, n_channels) or "
                f"(n_windows, length), got an array of shape {X.shape}"
                + ("; Reshape your data with x.reshape(1, -1) for one window"
                   if X.ndim == 1 else "")
            )
        if not np.all(np.isfinite(X)):
            raise ValueError("windows contain NaN or infinite values")
        if X.size and np.abs(X).max() > MAX_ABS_VALUE:
            raise ValueError(f"windows contain values of magnitude above "
                             f"{MAX_ABS_VALUE:g}, whose squares overflow; rescale "
                             "them")
        if X.shape[1] == 0:
            raise ValueError(f"windows of length 0 cannot be normalised (array of "
                             f"shape {X.shape})")
        return X

    @_fit_context(prefer_skip_nested_validation=True)
    def fit(self, X, y=None):
        """Check the parameters against the windows' shape; nothing is learned.

        Parameters
        ----------
        X : array-like of shape (n_windows, length, n_channels) or (n_windows, \
length)
        y : None
            Ignored.

        Returns
        -------
        self : NpNormalizer
        """
        X = self._check_windows(X)
        self.n_features_in_ = X.shape[2] if X.ndim == 3 else 1
        self._numeric_sigma(self.n_features_in_)
        return self

    def transform(self, X):
        """Normalise every channel of every window.

        Parameters
        ----------
        X : array-like of shape (n_windows, length, n_channels) or (n_windows, \
length)

        Returns
        -------
        X_new : ndarray of the same shape
        """
        X = self._check_windows(X)
        n_channels = X.shape[2] if X.ndim == 3 else 1
        return np_normalize(X, self.p, self._numeric_sigma(n_channels))

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.requires_fit = False
        tags.input_tags.two_d_array = True
        tags.input_tags.three_d_array = True
        return tags
