"""The private scikit-learn API that skshapelet uses, in one place.

scikit-learn's parameter validation (``sklearn.utils._param_validation``) and the
``_fit_context`` decorator are what its own estimators use to check constructor
parameters at ``fit`` and to give the uniform ``InvalidParameterError``; they are
private, so every estimator module imports them from here and a change in a
future scikit-learn release is adapted in this file only. Tested with
scikit-learn >= 1.6 (``pyproject.toml``).
"""

from __future__ import annotations

import functools

from sklearn.utils._param_validation import (  # noqa: F401 (re-exported)
    HasMethods,
    Interval,
    InvalidParameterError,
    StrOptions,
)

try:
    from sklearn.base import _fit_context
except ImportError:  # pragma: no cover - a scikit-learn without it
    def _fit_context(*, prefer_skip_nested_validation):
        """Validate the parameters (``_parameter_constraints``), then fit."""
        def decorator(fit_method):
            @functools.wraps(fit_method)
            def wrapper(estimator, *args, **kwargs):
                estimator._validate_params()
                return fit_method(estimator, *args, **kwargs)
            return wrapper
        return decorator

fit_context = _fit_context


def validate_params(estimator) -> None:
    """Check an estimator's constructor parameters now, as its ``fit`` would.

    Raises :class:`InvalidParameterError`; estimators without scikit-learn's
    parameter constraints are not checked.
    """
    if hasattr(estimator, "_validate_params"):
        estimator._validate_params()


__all__ = ["fit_context", "validate_params", "HasMethods", "Interval",
           "InvalidParameterError", "StrOptions"]
