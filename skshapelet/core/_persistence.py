"""Save and load fitted models: safe formats by default, a pickle only when trusted.

A joblib or pickle file is a program: loading it runs whatever code its author
put into it (``__reduce__``), before anything can check what it holds. The
command line and :func:`skshapelet.cli._replay.replay` therefore load models with
`skops <https://skops.readthedocs.io>`_ (``.skops`` files), which rebuilds
objects from a schema and only instantiates types it trusts: skops' own list
(numpy, scipy, scikit-learn, builtins) plus skshapelet's classes
(:func:`trusted_types`). A pickle is loaded only with ``trust_pickle=True``
(``--trust-pickle`` on the command line).

``.skshapelet`` files (:mod:`skshapelet.core._safe_format`, skshapelet's own
safe format: JSON and numeric arrays, only trusted classes) need no extra
package and are the command line's default; skops is optional (``pip install
skops``); joblib files need nothing extra.
"""

from __future__ import annotations

import os
import zipfile
from pathlib import Path

import numpy as np

from . import _safe_format
from ._safe_format import is_safe_file

__all__ = ["MODEL_FORMATS", "check_model", "file_format", "load_model",
           "model_format", "save_model", "trusted_types"]

#: Formats :func:`save_model` writes.
MODEL_FORMATS = ("skshapelet", "skops", "joblib")

_SUFFIXES = {".skshapelet": "skshapelet", ".skops": "skops", ".joblib": "joblib",
             ".pkl": "joblib", ".pickle": "joblib"}

PICKLE_WARNING = ("loading a pickle (joblib) file runs any code it contains: "
                  "only trust files you made yourself or got from a trusted source")


def trusted_types() -> list[str]:
    """Fully qualified names of the skshapelet classes a model file may hold.

    Returns
    -------
    names : list of str
        E.g. ``"skshapelet.detect._detector.WeakShapeletEventDetector"``, and the
        old names of these classes from before a module moved (files saved
        then name them so, see :mod:`skshapelet._legacy`); passed to
        :func:`skops.io.load` as its ``trusted`` list.

    Examples
    --------
    >>> "skshapelet.core._shapelet.Shapelet" in trusted_types()
    True
    """
    from .. import (
        Downsampler,
        EulerToQuaternion,
        GravityCompensator,
        NpNormalizer,
        Shapelet,
        TaskFrameTransformer,
        WeakShapeletEventDetector,
    )
    from .._legacy import legacy_type_names
    from ..pipeline import EventPipeline

    classes = (WeakShapeletEventDetector, Shapelet, NpNormalizer,
               GravityCompensator, TaskFrameTransformer, Downsampler, EventPipeline,
               EulerToQuaternion)
    names = [f"{c.__module__}.{c.__qualname__}" for c in classes]
    # files saved before a module moved name the classes by their old paths
    return sorted(names + legacy_type_names(names))


def skops_io(action: str):
    try:
        import skops.io as sio
    except ImportError:
        raise ImportError(f"{action} .skops model files needs the optional 'skops' "
                          "package: pip install skops; or use skshapelet's own "
                          "safe format, which needs nothing extra: name the "
                          "file *.skshapelet") from None
    return sio


def model_format(path, format: str | None = None) -> str:
    """The format to write ``path`` in: ``format``, or the one of its suffix.

    Parameters
    ----------
    path : str or path-like
        The model file; ``.skshapelet`` means skshapelet's own safe format,
        ``.skops`` skops, ``.joblib``, ``.pkl`` and ``.pickle`` joblib.
    format : {"skshapelet", "skops", "joblib"}, optional
        Overrides the suffix.

    Returns
    -------
    format : str

    Examples
    --------
    >>> model_format("model.skops"), model_format("m.bin", "joblib")
    ('skops', 'joblib')
    """
    suffix = Path(os.fspath(path)).suffix.lower()
    if format is not None:
        if format not in MODEL_FORMATS:
            raise ValueError(f"format must be one of {list(MODEL_FORMATS)}, got "
                             f"{format!r}")
        implied = _SUFFIXES.get(suffix)
        if implied is not None and implied != format:
            # a pickle named .skops would pass for a file that loads safely
            raise ValueError(
                f"{path}: the suffix {suffix!r} means {implied}, but the format "
                f"asked for is {format!r}; name the file "
                + ", ".join(f"*{k}" for k, v in _SUFFIXES.items() if v == format)
                + " or drop the format")
        return format
    if suffix not in _SUFFIXES:
        raise ValueError(f"{path}: cannot tell the model format from the suffix "
                         f"{suffix!r}; name the file *.skshapelet (safe to "
                         "load, needs nothing extra), *.skops (safe, needs skops) "
                         "or *.joblib (a pickle), or give the format")
    return _SUFFIXES[suffix]


def file_format(path) -> str:
    """Whether a model file is a .skshapelet or skops archive or (presumably) a pickle.

    Only the file's first bytes are read: nothing is unpickled.

    Parameters
    ----------
    path : str or path-like

    Returns
    -------
    format : {"skshapelet", "skops", "pickle"}
        ``"pickle"`` for every file that is not a zip archive (joblib files,
        plain pickles and anything else).

    Raises
    ------
    ValueError
        A damaged zip file, a zip file that is not a skops model, or a
        ``.skops`` file that is not a zip archive.
    """
    path = Path(os.fspath(path))
    if path.is_dir():
        raise IsADirectoryError(f"{path} is a directory, not a model file")
    if not path.exists():
        raise FileNotFoundError(f"no such model file: {path}")
    with open(path, "rb") as f:
        magic = f.read(4)
    if magic == b"PK\x03\x04" or zipfile.is_zipfile(path):
        try:
            with zipfile.ZipFile(path) as archive:
                if "schema.json" in archive.namelist():
                    return "skops"
                if is_safe_file(archive):
                    return "skshapelet"
        except (zipfile.BadZipFile, OSError, EOFError):
            raise ValueError(f"{path} is a damaged zip file (a truncated or "
                             "corrupt .skops model?)") from None
        raise ValueError(f"{path} is a zip file without a skops schema, not a "
                         "skops or .skshapelet model file")
    if path.suffix.lower() in (".skops", ".skshapelet"):
        kind = "skops" if path.suffix.lower() == ".skops" else ".skshapelet"
        raise ValueError(f"{path} is named {path.suffix} but is not a {kind} file "
                         "(no zip "
                         "archive); if it is a pickle, rename it and load it only "
                         "if you trust it (--trust-pickle)")
    return "pickle"


def check_model(model, source="the model"):
    """Return ``model`` if it is a fitted skshapelet detector or pipeline.

    Parameters
    ----------
    model : object
        What a model file held.
    source : str, default="the model"
        Named in the error (usually the file).

    Returns
    -------
    model : WeakShapeletEventDetector or Pipeline ending in one

    Raises
    ------
    TypeError
        When ``model`` is anything else (naming what it is).
    ValueError
        When the detector is not fitted.
    """
    from sklearn.exceptions import NotFittedError
    from sklearn.pipeline import Pipeline
    from sklearn.utils.validation import check_is_fitted

    from ..detect._detector import WeakShapeletEventDetector

    final = model.steps[-1][1] if isinstance(model, Pipeline) and model.steps \
        else model
    if not isinstance(final, WeakShapeletEventDetector):
        what = type(model).__name__
        if isinstance(model, Pipeline):
            what = f"Pipeline ending in a {type(final).__name__}"
        hint = ""
        if any(hasattr(model, a) for a in ("best_estimator_", "param_grid",
                                            "param_distributions")):
            hint = "; save its best_estimator_ instead"
        raise TypeError(f"{source} holds a {what}, not a skshapelet model: "
                        "skshapelet needs a fitted WeakShapeletEventDetector or a "
                        f"Pipeline ending in one{hint}")
    try:
        check_is_fitted(final, "shapelets_")
    except NotFittedError:
        raise ValueError(f"{source} holds an unfitted WeakShapeletEventDetector; "
                         "fit it before saving") from None
    return model


def save_model(model, path, *, format: str | None = None) -> str:
    """Write a fitted model to ``path`` as .skshapelet, skops or joblib.

    Parameters
    ----------
    model : WeakShapeletEventDetector or Pipeline ending in one
        Fitted.
    path : str or path-like
    format : {"skshapelet", "skops", "joblib"}, optional
        Default: from the suffix (see :func:`model_format`).

    Returns
    -------
    format : str
        The format written.

    Examples
    --------
    >>> import os, tempfile
    >>> import numpy as np
    >>> from skshapelet import WeakShapeletEventDetector
    >>> rng = np.random.RandomState(0)
    >>> X = [rng.normal(0, 0.05, (60, 1)) for _ in range(8)]
    >>> for x in X[1::2]:
    ...     x[20:30, 0] += 3
    >>> y = [{"step"} if i % 2 else set() for i in range(8)]
    >>> det = WeakShapeletEventDetector(max_length=10, n_lengths=1,
    ...                                 sigma_min=0.2, random_state=0).fit(X, y)
    >>> path = os.path.join(tempfile.mkdtemp(), "model.joblib")
    >>> save_model(det, path)
    'joblib'
    >>> list(load_model(path, trust_pickle=True).classes_)
    ['step']
    """
    check_model(model)
    format = model_format(path, format)
    if format == "skshapelet":
        _safe_format.dump(model, path, trusted_types())
    elif format == "skops":
        skops_io("writing").dump(model, os.fspath(path),
                                  compression=zipfile.ZIP_DEFLATED)
    else:
        import joblib

        joblib.dump(model, path)
    return format


def load_model(path, *, trust_pickle: bool = False):
    """Load a model file, safely unless ``trust_pickle``.

    Parameters
    ----------
    path : str or path-like
        A ``.skops`` file (read with skops, trusting only skops' defaults and
        :func:`trusted_types`), or a joblib/pickle file.
    trust_pickle : bool, default=False
        Load a pickle. Loading a pickle runs any code it contains: only for
        files you trust.

    Returns
    -------
    model : WeakShapeletEventDetector or Pipeline ending in one

    Raises
    ------
    FileNotFoundError
        When the file does not exist.
    ValueError
        A pickle without ``trust_pickle``; a skops file with types outside the
        trusted ones; a file that is neither format.
    TypeError
        When the file holds something else than a skshapelet model.
    ImportError
        A skops file when skops is not installed.
    """
    if not isinstance(trust_pickle, (bool, np.bool_)):
        raise TypeError(f"trust_pickle must be True or False, got {trust_pickle!r} "
                        f"({type(trust_pickle).__name__})")
    path = Path(os.fspath(path))
    kind = file_format(path)
    if kind == "skshapelet":
        return check_model(_safe_format.load(path, trusted_types()), str(path))
    if kind == "skops":
        sio = skops_io("reading")
        try:
            untrusted = sio.get_untrusted_types(file=path)
        except Exception as exc:  # skops raises its own error types
            raise ValueError(f"{path}: not a readable skops file "
                             f"({type(exc).__name__}: {exc})") from None
        allowed = set(trusted_types())
        unknown = sorted(t for t in untrusted if t not in allowed)
        if unknown:
            raise ValueError(f"{path}: the skops file holds types that skshapelet "
                             f"does not trust: {unknown}; it is not a skshapelet "
                             "model (check them and load it with "
                             "skops.io.load(path, trusted=[...]) yourself)")
        try:
            model = sio.load(path, trusted=untrusted)
        except Exception as exc:
            raise ValueError(f"{path}: cannot be loaded as a skops model "
                             f"({type(exc).__name__}: {exc})") from None
        return check_model(model, str(path))
    if not trust_pickle:
        raise ValueError(f"{path} is not a skops file but a pickle (joblib) file, "
                         "and loading a pickle runs any code it contains; load it "
                         "only if you trust it, with --trust-pickle "
                         "(trust_pickle=True), or save the model as .skops")
    import joblib

    try:
        model = joblib.load(path)
    except Exception as exc:  # unpickling errors of every kind
        raise ValueError(f"{path} is not a model file saved with joblib.dump or "
                         f"skops ({type(exc).__name__}: {exc})") from None
    return check_model(model, str(path))
