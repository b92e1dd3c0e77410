"""Prediction uses what was fitted, whatever ``set_params`` changed since.

The shapelets' thresholds were learned with ``metric``: a model whose metric
was changed after ``fit`` predicts with the fitted one and warns that a refit
is needed for the new one. (``suppression_window`` is different: a fixed rule
set after fit is a detection choice that applies to every shapelet, see
``tests/test_precision.py``.)
"""

from __future__ import annotations

import warnings

__all__ = ["FITTED_PARAMETERS", "fitted_param", "record_fitted"]

#: Parameters whose fitted value prediction uses.
FITTED_PARAMETERS = ("metric",)


def record_fitted(detector) -> None:
    """Keep the parameters prediction depends on, at the end of ``fit``."""
    detector._fit_params = {name: getattr(detector, name)
                            for name in FITTED_PARAMETERS}


def fitted_param(detector, name: str):
    """The value of ``name`` the detector was fitted with (warns if changed).

    Models saved before this was recorded use the current value.

    Examples
    --------
    >>> class Det:
    ...     metric = "euclidean"
    >>> d = Det()
    >>> record_fitted(d)
    >>> d.metric = "manhattan"
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as w:
    ...     warnings.simplefilter("always")
    ...     fitted_param(d, "metric")
    'euclidean'
    >>> "after fit" in str(w[0].message)
    True
    """
    current = getattr(detector, name)
    fitted = getattr(detector, "_fit_params", {}).get(name, current)
    if current != fitted:
        warnings.warn(
            f"{name}={current!r} was set after fit; the model was fitted with "
            f"{name}={fitted!r} and predicts with it (refit to use {current!r})",
            UserWarning, stacklevel=3)
    return fitted
