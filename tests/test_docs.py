"""Build the Sphinx documentation with warnings as errors.

Runs ``python -m sphinx -W -b html docs <tmp>/html`` (the command of
docs/conf.py) in a subprocess; skipped when the documentation tools of the
``dev`` extra are not installed.
"""

import subprocess
import sys
from pathlib import Path

import pytest

for _tool in ("sphinx", "numpydoc", "pydata_sphinx_theme", "myst_parser"):
    pytest.importorskip(_tool)

DOCS = Path(__file__).resolve().parents[1] / "docs"


@pytest.fixture(scope="module")
def html(tmp_path_factory):
    out = tmp_path_factory.mktemp("docs")
    proc = subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-b", "html",
         "-d", str(out / "doctrees"), str(DOCS), str(out / "html")],
        capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, (
        "the documentation build failed (warnings are errors):\n"
        + proc.stderr[-6000:])
    return out / "html"


def test_docs_build(html):
    for page in ("index", "getting_started", "concepts", "tuning", "data_model",
                 "hiro", "api", "changelog", "preprocessing", "datasets"):
        assert (html / f"{page}.html").is_file(), page


def test_api_reference_is_generated_from_docstrings(html):
    page = (html / "api" / "skshapelet.html").read_text(encoding="utf-8")
    for anchor in ("skshapelet.WeakShapeletEventDetector.fit",
                   "skshapelet.WeakShapeletEventDetector.predict_events",
                   "skshapelet.OnlineEventDetector.update",
                   "skshapelet.GravityCompensator"):
        assert f'id="{anchor}"' in page, anchor
    metrics = (html / "api" / "metrics.html").read_text(encoding="utf-8")
    assert 'id="skshapelet.metrics.make_event_scorer"' in metrics
    plotting = (html / "api" / "plotting.html").read_text(encoding="utf-8")
    assert 'id="skshapelet.plotting.plot_detection"' in plotting


def test_changelog_is_included(html):
    text = (html / "changelog.html").read_text(encoding="utf-8")
    assert "Unreleased" in text
