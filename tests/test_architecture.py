"""docs/architecture.md names files and functions that exist.

The page maps the thesis's algorithms and equations to the code; a rename that
forgets the page makes it lie. Every backticked reference is checked:
``module.name`` (a module of the package, then attributes), ``Name.attr`` of a
public name, ``folder/file.py`` and ``tests/file.py::test``. The generated module
table (whose "formerly" column names old modules on purpose) and lines marked
``relayout: keep`` are left out.
"""

import ast
import importlib
import re
from pathlib import Path

import pytest

import skshapelet

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "architecture.md"
TABLE = re.compile(r"<!-- relayout: module table -->.*?"
                   r"<!-- relayout: end of module table -->", re.S)
CODE = re.compile(r"`([^`\n]+)`")
DOTTED = re.compile(r"[A-Za-z_]\w*(?:\.[A-Za-z_]\w*)+")


def _text():
    text = TABLE.sub("", PAGE.read_text(encoding="utf-8"))
    return "\n".join(line for line in text.splitlines()
                     if "relayout: keep" not in line)


def _module(parts):
    """The longest prefix of ``parts`` that is a module of the package."""
    for k in range(len(parts), 0, -1):
        name = "skshapelet." + ".".join(parts[:k])
        try:
            module = importlib.import_module(name)
        except ImportError:
            continue
        # an old path made importable for model files is not a place in the code
        return (module, k) if module.__name__ == name else (None, 0)
    return None, 0


def _resolve(ref):
    parts = ref.split(".")
    module, k = _module(parts)
    if module is None:
        if not hasattr(skshapelet, parts[0]):
            return None  # not a name of the package (Metric.p, a parameter)
        obj, rest = skshapelet, parts
    else:
        obj, rest = module, parts[k:]
    for name in rest:
        obj = getattr(obj, name)
    return obj


def _defines(path, name):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    return any(getattr(node, "name", None) == name for node in ast.walk(tree))


def test_every_reference_of_the_architecture_page_exists():
    checked = 0
    for code in CODE.findall(_text()):
        if re.fullmatch(r"[\w/]+\.py(::\w+)?", code):
            file, _, func = code.partition("::")
            base = ROOT if file.startswith(("tests/", "benchmarks/")) else \
                ROOT / "skshapelet"
            assert (base / file).is_file(), f"{code}: no such file"
            if func:
                assert _defines(base / file, func), f"{code}: not defined"
            checked += 1
            continue
        match = DOTTED.match(code)
        if match is None:
            continue
        try:
            found = _resolve(match.group(0))
        except AttributeError as exc:
            pytest.fail(f"`{code}` in {PAGE.name}: {exc}")
        checked += found is not None
    assert checked >= 50, checked  # the page holds the algorithm and equation maps


def test_every_algorithm_and_equation_of_the_thesis_has_a_row():
    text = _text()
    for alg in range(1, 8):
        assert f"| Alg. {alg} |" in text, alg
    rows = " ".join(re.findall(r"^\| Eq\. ([^|]+)\|", text, re.M))
    covered = set()
    for a, b in re.findall(r"3\.(\d+)(?:-3\.(\d+))?", rows):
        covered.update(range(int(a), int(b or a) + 1))
    assert covered >= set(range(6, 29)), sorted(set(range(6, 29)) - covered)


#: Pages that may name private modules.
PAGES = sorted((ROOT / "docs").glob("*.md")) + [ROOT / "README.md",
                                                ROOT / "benchmarks" / "README.md"]
#: Folders of private modules (the layout of docs/architecture.md).
PRIVATE_FOLDERS = ("core", "learn", "detect", "preprocessing", "cli")


@pytest.mark.parametrize("page", PAGES, ids=[p.name for p in PAGES])
def test_private_names_in_the_docs_exist(page):
    text = page.read_text(encoding="utf-8")
    if page == PAGE:
        text = _text()
    for code in CODE.findall(text):
        for path in re.findall(r"skshapelet/[\w/]+\.py", code):
            assert (ROOT / path).is_file(), f"{page.name}: `{code}`: no such file"
        match = DOTTED.match(code)
        if match is None or re.fullmatch(r"[\w/]+\.py(::\w+)?", code):
            continue
        ref = match.group(0).removeprefix("skshapelet.")
        first = ref.split(".")[0]
        if not (first.startswith("_") or first in PRIVATE_FOLDERS):
            continue  # public names are checked by the API pages' build
        module, _ = _module(ref.split("."))
        assert module is not None, f"{page.name}: `{code}`: no such module"
        try:
            _resolve(ref)
        except AttributeError as exc:
            pytest.fail(f"{page.name}: `{code}`: {exc}")
