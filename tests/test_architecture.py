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


#: Longest function body (lines of code, the docstring not counted) and longest
#: parameter list (``self``/``cls`` not counted) of the package.
MAX_FUNCTION_LINES = 80
MAX_PARAMETERS = 8
#: Known exceptions, with the size they may not exceed. A scikit-learn
#: estimator's ``__init__`` lists every parameter (its convention), so it is not
#: counted; the wide ones are public functions whose keywords are user options.
LONG_FUNCTIONS = {
}
WIDE_FUNCTIONS = {
    # documented in docs/online.md: the options of `skshapelet replay` in Python
    "cli/_replay.py::replay": 11,
    # public: the reader options of read_episode, labels and return_X_y
    "io/_folders.py::read_episodes": 9,
}


def _functions():
    """``(name, code lines, parameters, is_estimator_init)`` of every function."""
    package = ROOT / "skshapelet"
    for path in sorted(package.rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        yield from _walk(tree, path.relative_to(package).as_posix() + "::", None)


def _walk(node, prefix, owner):
    for child in ast.iter_child_nodes(node):
        if isinstance(child, ast.ClassDef):
            yield from _walk(child, prefix + child.name + ".", child)
        elif isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
            body = child.body
            lines = child.end_lineno - child.lineno + 1
            if (body and isinstance(body[0], ast.Expr)
                    and isinstance(body[0].value, ast.Constant)
                    and isinstance(body[0].value.value, str)):
                lines -= body[0].end_lineno - body[0].lineno + 1
            a = child.args
            n = (len(a.posonlyargs) + len(a.args) + len(a.kwonlyargs)
                 + (a.vararg is not None) + (a.kwarg is not None))
            if a.args and a.args[0].arg in ("self", "cls"):
                n -= 1
            estimator_init = (child.name == "__init__" and owner is not None
                              and any(isinstance(s, ast.AnnAssign | ast.Assign)
                                      and "_parameter_constraints" in ast.dump(s)
                                      for s in owner.body))
            yield prefix + child.name, lines, n, estimator_init
            yield from _walk(child, prefix + child.name + ".", None)


def test_functions_are_short_and_take_few_parameters():
    long, wide, seen = [], [], set()
    for name, lines, n, estimator_init in _functions():
        seen.add(name)
        if lines > LONG_FUNCTIONS.get(name, MAX_FUNCTION_LINES):
            long.append(f"{name}: {lines} lines")
        if not estimator_init and n > WIDE_FUNCTIONS.get(name, MAX_PARAMETERS):
            wide.append(f"{name}: {n} parameters")
    assert not long, f"functions over {MAX_FUNCTION_LINES} lines of code: {long}"
    assert not wide, f"parameter lists over {MAX_PARAMETERS}: {wide}"
    # an exception that was split or renamed leaves the list
    assert set(LONG_FUNCTIONS) | set(WIDE_FUNCTIONS) <= seen
