"""Every measured figure quoted in the README and docs/ comes from a benchmark JSON.

A quoted figure carries a tag naming its source, invisible on GitHub and in the
Sphinx build (an HTML comment):

- inline, right after the number: ``0.874<!-- fig bench_hiro.json:PATH -->``;
- a table: ``<!-- table bench_hiro.json 2=PATH 3=PATH ... -->`` on the line
  before it; column ``N`` (0-based) of every body row is checked against
  ``PATH``, where ``{row}`` stands for the row's first cell (without ``**``)
  and ``PATH|PATH2`` tries the second path when the first does not exist
  (e.g. the macro row kept elsewhere in the JSON); a cell's unit after its
  number is ignored, and commas in numbers and row keys are dropped.

``PATH`` walks the JSON by dot-separated keys (``[0.2]`` for a key with a dot),
``[key=value]`` picks the list element whose ``key`` is ``value`` (in a dict it
is the key ``key=value``). The quoted text must be the JSON value
rounded to the decimals shown (``16.5`` for 16.46 is fine, ``16.4`` is not);
``-``/``–`` stands for null. Files live in ``benchmarks/results/``.
"""

import json
import re
from decimal import ROUND_HALF_EVEN, ROUND_HALF_UP, Decimal
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results"
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]

INLINE = re.compile(r"(?P<num>[-+]?[\d,]*\.?\d+)(?P<unit>\s*%?)\**"
                    r"<!-- fig (?P<file>[^:\s]+):(?P<path>.+?) -->")
TABLE = re.compile(r"<!-- table (?P<file>\S+) (?P<cols>.+?) -->")
ANY_TAG = re.compile(r"<!-- (fig|table) ")


def resolve(data, path):
    """The value at ``path`` (see the module), KeyError when it is not there."""
    for part in re.findall(r"\[[^\]]*\]|[^.\[\]]+", path):
        if part.startswith("[") and (isinstance(data, dict) or "=" not in part):
            data = data[part[1:-1]]  # a key with dots or "=": [0.2]
        elif part.startswith("["):
            key, _, value = part[1:-1].partition("=")
            matches = [e for e in data if str(e.get(key)) == value]
            if len(matches) != 1:
                raise KeyError(f"{part}: {len(matches)} matches")
            data = matches[0]
        elif isinstance(data, list):
            data = data[int(part)]
        else:
            data = data[part]
    return data


def agrees(text, value, percent=False) -> bool:
    """Whether the quoted ``text`` is ``value`` rounded to the decimals shown."""
    text = text.replace(",", "").replace("**", "").strip()
    if text in ("-", "–", ""):
        return value is None
    if value is None or isinstance(value, (dict, list, str)):
        return False
    value = float(value) * (100 if percent else 1)
    decimals = len(text.partition(".")[2])
    quoted = Decimal(text)
    step = Decimal(1).scaleb(-decimals)
    # the value as written in the JSON, rounded half up or half even
    exact = Decimal(repr(value))
    return quoted in (exact.quantize(step, ROUND_HALF_UP),
                      exact.quantize(step, ROUND_HALF_EVEN))


def _leading_number(cell):
    """A table cell's number without its unit (``4.6 s`` -> ``4.6``)."""
    m = re.match(r"\**([-+]?[\d,]*\.?\d+)", cell.strip())
    return m.group(1) if m else cell


def check_text(text, where, load):
    """Problems of the tagged figures of one document."""
    problems = []
    for m in INLINE.finditer(text):
        data = load(m["file"])
        try:
            value = resolve(data, m["path"].strip())
        except (KeyError, IndexError, ValueError, TypeError) as exc:
            problems.append(f"{where}: {m['file']}:{m['path']} not found ({exc})")
            continue
        if not agrees(m["num"], value, "%" in m["unit"]):
            problems.append(f"{where}: quotes {m['num']} for {m['file']}:"
                            f"{m['path']}, which is {value!r}")
    lines = text.splitlines()
    for k, line in enumerate(lines):
        m = TABLE.search(line)
        if not m:
            continue
        data = load(m["file"])
        columns = dict(item.split("=", 1) for item in m["cols"].split())
        rows = []
        for body in lines[k + 1:]:
            if not body.startswith("|"):
                if rows:
                    break
                continue
            rows.append(body)
        body_rows = [r for r in rows[2:]]  # header and separator
        if not body_rows:
            problems.append(f"{where}: table tag without a table after it")
        for row in body_rows:
            cells = [c.strip() for c in row.strip().strip("|").split("|")]
            key = cells[0].replace("**", "").replace(",", "")
            for col, template in columns.items():
                value, found = None, False
                for option in template.split("|"):
                    try:
                        value = resolve(data, option.replace("{row}", key))
                        found = True
                        break
                    except (KeyError, IndexError, ValueError, TypeError):
                        continue
                if not found:
                    problems.append(f"{where}: row {key!r} column {col}: "
                                    f"{template} not found")
                elif not agrees(_leading_number(cells[int(col)]), value):
                    problems.append(f"{where}: row {key!r} column {col} quotes "
                                    f"{cells[int(col)]}, {m['file']} has "
                                    f"{value!r}")
    return problems


def _loader():
    cache = {}

    def load(name):
        if name not in cache:
            cache[name] = json.loads((RESULTS / name).read_text(encoding="utf-8"))
        return cache[name]

    return load


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: p.name)
def test_quoted_figures_agree_with_their_json(doc):
    text = doc.read_text(encoding="utf-8")
    problems = check_text(text, doc.name, _loader())
    assert not problems, "\n".join(problems)


def test_every_tag_is_understood():
    """A tag the checker cannot parse would be skipped silently: none is."""
    for doc in DOCS:
        for line in doc.read_text(encoding="utf-8").splitlines():
            n_tags = len(ANY_TAG.findall(line))
            parsed = len(INLINE.findall(line)) + len(TABLE.findall(line))
            assert n_tags == parsed, f"{doc.name}: cannot parse a tag in {line!r}"


def test_the_headline_figures_are_tagged():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert len(INLINE.findall(readme)) >= 8 and TABLE.search(readme)
    for name in ("hiro.md", "getting_started.md", "datasets.md", "tuning.md",
                 "scaling.md"):
        text = (ROOT / "docs" / name).read_text(encoding="utf-8")
        assert ANY_TAG.search(text), f"{name} quotes no tagged figure"


def test_the_checker_catches_a_wrong_figure():
    data = {"a": [{"label": "x", "f1": 0.8651}], "t": 16.46, "none": None}

    def load(_):
        return data

    good = ("F1 0.865<!-- fig r.json:a[label=x].f1 --> in 16.5<!-- fig r.json:t --> "
            "s\n<!-- table r.json 1=a[label={row}].f1 -->\n| label | F1 |\n|---|---|\n"
            "| **x** | 0.87 |\n")
    assert check_text(good, "doc", load) == []
    bad = good.replace("0.865", "0.849").replace("16.5", "16.4").replace(
        "0.87 |", "0.85 |")
    problems = check_text(bad, "doc", load)
    assert len(problems) == 3, problems
    assert check_text("0.1<!-- fig r.json:missing -->", "doc", load)
    assert agrees("–", None) and not agrees("0.5", None)
