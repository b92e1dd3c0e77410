"""skshapelet's own safe model file format (``.skshapelet``), needing no extra package.

A ``.skshapelet`` file is a zip archive of two members:

- ``skshapelet-model.json``: the model as a tree of plain values. Lists,
  tuples, dicts, sets, numpy scalars and non-finite floats are tagged
  (``{"t": "tuple", "v": [...]}``); an object is ``{"t": "object", "class":
  "<module>.<qualname>", "state": {...}}`` and only the classes of
  :func:`~skshapelet.core._persistence.trusted_types` are allowed;
- ``arrays.npz``: the numeric arrays, referred to by name from the tree, read
  with ``numpy.load(allow_pickle=False)``.

Loading creates nothing but those classes (``cls.__new__`` and their
``__setstate__``, as unpickling would) and plain values: no code from the file
runs, whatever it holds. This is the default of ``skshapelet fit`` because it
works after ``pip install skshapelet`` alone; ``.skops`` files (safe as well)
need the optional ``skops`` package.
"""

from __future__ import annotations

import importlib
import io
import json
import math
import os
import zipfile

import numpy as np

__all__ = ["MEMBER", "dump", "is_safe_file", "load"]

#: Name of the tree inside the archive (how a file is recognised).
MEMBER = "skshapelet-model.json"
_ARRAYS = "arrays.npz"
_FORMAT_VERSION = 1
_PLAIN = (type(None), bool, int, str)


class _Writer:
    def __init__(self, trusted):
        self.trusted = set(trusted)
        self.arrays: dict[str, np.ndarray] = {}
        self.memo: dict[int, int] = {}
        self.keep: list = []  # holds the memo's objects alive

    def node(self, obj, where):
        if isinstance(obj, _PLAIN) and type(obj) in _PLAIN:
            return obj
        if type(obj) is float:
            return obj if math.isfinite(obj) else {"t": "float", "v": repr(obj)}
        # an object met twice (e.g. a shapelet in two attributes) stays one
        if id(obj) in self.memo:
            return {"t": "ref", "v": self.memo[id(obj)]}
        out = self._node(obj, where)
        if isinstance(out, dict):
            self.memo[id(obj)] = out["id"] = len(self.memo)
            self.keep.append(obj)
        return out

    def _node(self, obj, where):
        if isinstance(obj, np.generic):
            if obj.dtype.kind not in "biuf":
                raise TypeError(f"{where}: numpy scalar of dtype {obj.dtype} "
                                "cannot be saved in a .skshapelet file")
            return {"t": "scalar", "dtype": obj.dtype.str,
                    "v": self.node(obj.item(), where)}
        if type(obj) in (list, tuple, set, frozenset):
            items = sorted(obj, key=repr) if isinstance(obj, (set, frozenset)) \
                else obj
            return {"t": type(obj).__name__,
                    "v": [self.node(v, f"{where}[{i}]") for i, v in
                          enumerate(items)]}
        if type(obj) is dict:
            return {"t": "dict", "k": [self.node(k, f"{where} key") for k in obj],
                    "v": [self.node(v, f"{where}[{k!r}]") for k, v in obj.items()]}
        if isinstance(obj, np.ndarray) and type(obj) is np.ndarray:
            if obj.dtype == object:
                return {"t": "objects", "shape": list(obj.shape),
                        "v": [self.node(v, f"{where}[]") for v in obj.ravel()]}
            if obj.dtype.kind not in "biufU":
                raise TypeError(f"{where}: arrays of dtype {obj.dtype} cannot be "
                                "saved in a .skshapelet file")
            name = f"a{len(self.arrays)}"
            self.arrays[name] = obj
            return {"t": "array", "ref": name}
        if isinstance(obj, np.dtype):
            return {"t": "dtype", "v": obj.str}
        cls = type(obj)
        qualified = f"{cls.__module__}.{cls.__qualname__}"
        if qualified not in self.trusted:
            raise TypeError(
                f"{where} is a {qualified}, which a .skshapelet file cannot hold "
                "(only skshapelet's models, plain values and numeric arrays); "
                "e.g. give random_state as an int, or save as .joblib")
        state = obj.__getstate__() if hasattr(obj, "__getstate__") else obj.__dict__
        if not isinstance(state, dict):
            raise TypeError(f"{where}: the state of {qualified} is not a dict")
        return {"t": "object", "class": qualified,
                "state": self.node(dict(state), f"{where}.")}


def dump(model, path, trusted) -> None:
    """Write ``model`` to ``path`` as a ``.skshapelet`` archive.

    Parameters
    ----------
    model : object
        Made of plain values, numeric arrays and instances of ``trusted``.
    path : str or path-like
    trusted : iterable of str
        Fully qualified names of the classes the file may hold.

    Raises
    ------
    TypeError
        Naming the attribute that holds something else (nothing is written).
    """
    writer = _Writer(trusted)
    tree = {"format": "skshapelet-model", "version": _FORMAT_VERSION,
            "model": writer.node(model, "the model")}
    buffer = io.BytesIO()
    np.savez(buffer, **writer.arrays)
    with zipfile.ZipFile(os.fspath(path), "w", zipfile.ZIP_DEFLATED) as archive:
        archive.writestr(MEMBER, json.dumps(tree))
        archive.writestr(_ARRAYS, buffer.getvalue())


def is_safe_file(archive: zipfile.ZipFile) -> bool:
    """Whether an open zip archive is a ``.skshapelet`` model file."""
    return MEMBER in archive.namelist()


class _Reader:
    def __init__(self, arrays, trusted, source):
        self.arrays = arrays
        self.trusted = set(trusted)
        self.source = source
        self.memo: dict[int, object] = {}

    def fail(self, what):
        raise ValueError(f"{self.source}: not a valid .skshapelet model file "
                         f"({what})")

    def node(self, item):
        if item is None or isinstance(item, (bool, int, float, str)):
            return item
        if isinstance(item, list) or not isinstance(item, dict) or "t" not in item:
            self.fail("an untagged container")
        kind = item["t"]
        if kind == "ref":
            if item["v"] not in self.memo:
                self.fail(f"a reference {item['v']!r} before its object")
            return self.memo[item["v"]]
        out = self._node(item, kind)
        if "id" in item:
            self.memo[item["id"]] = out
        return out

    def _node(self, item, kind):
        if kind == "float":
            value = float(item["v"])
            if math.isfinite(value):
                self.fail("a tagged finite float")
            return value
        if kind == "scalar":
            return np.dtype(self._dtype(item["dtype"])).type(self.node(item["v"]))
        if kind in ("list", "tuple", "set", "frozenset"):
            values = [self.node(v) for v in item["v"]]
            return {"list": list, "tuple": tuple, "set": set,
                    "frozenset": frozenset}[kind](values)
        if kind == "dict":
            keys, values = item["k"], item["v"]
            if len(keys) != len(values):
                self.fail("a dict with unequal keys and values")
            return {self.node(k): self.node(v) for k, v in zip(keys, values)}
        if kind == "array":
            if item["ref"] not in self.arrays:
                self.fail(f"a missing array {item['ref']!r}")
            return self.arrays[item["ref"]]
        if kind == "objects":
            values = [self.node(v) for v in item["v"]]
            out = np.empty(len(values), dtype=object)
            out[:] = values
            return out.reshape(item["shape"])
        if kind == "dtype":
            return np.dtype(self._dtype(item["v"]))
        if kind == "object":
            return self._object(item["class"], item["state"])
        self.fail(f"an unknown tag {kind!r}")

    def _dtype(self, text):
        dtype = np.dtype(str(text))
        if dtype.kind not in "biufU":
            self.fail(f"dtype {text!r}")
        return dtype

    def _object(self, qualified, state):
        if qualified not in self.trusted:
            raise ValueError(f"{self.source}: the file holds a {qualified}, which "
                             "skshapelet does not trust; it is not a skshapelet "
                             "model")
        module, _, name = qualified.rpartition(".")
        cls = importlib.import_module(module)
        for part in name.split("."):
            cls = getattr(cls, part)
        state = self.node(state)
        if not isinstance(state, dict):
            self.fail(f"the state of {qualified} is not a dict")
        obj = cls.__new__(cls)
        setstate = getattr(obj, "__setstate__", None)
        if setstate is not None:
            setstate(state)
        else:
            obj.__dict__.update(state)
        return obj


def load(path, trusted):
    """Read a ``.skshapelet`` archive written by :func:`dump`.

    Parameters
    ----------
    path : str or path-like
    trusted : iterable of str
        The classes it may create (fully qualified names, also old names of
        moved classes: the import resolves them).

    Returns
    -------
    model : object

    Raises
    ------
    ValueError
        A damaged file, or one holding a class outside ``trusted``.
    """
    source = os.fspath(path)
    try:
        with zipfile.ZipFile(source) as archive:
            tree = json.loads(archive.read(MEMBER).decode("utf-8"))
            with np.load(io.BytesIO(archive.read(_ARRAYS)),
                         allow_pickle=False) as npz:
                arrays = {name: npz[name] for name in npz.files}
    except (KeyError, zipfile.BadZipFile, OSError, EOFError, ValueError,
            UnicodeDecodeError) as exc:
        raise ValueError(f"{source}: not a readable .skshapelet model file "
                         f"({type(exc).__name__}: {exc})") from None
    if not isinstance(tree, dict) or tree.get("format") != "skshapelet-model":
        raise ValueError(f"{source}: not a .skshapelet model file")
    if tree.get("version") != _FORMAT_VERSION:
        raise ValueError(f"{source}: .skshapelet format version "
                         f"{tree.get('version')!r}; this skshapelet reads version "
                         f"{_FORMAT_VERSION}")
    return _Reader(arrays, trusted, source).node(tree["model"])
