"""Run every script in examples/ in a subprocess, on small data.

The examples read ``SKSHAPELET_EXAMPLES_SMALL=1`` and scale themselves down, so
the whole module stays cheap; the timeout only guards against a hang (timings
are measured by benchmarks/, never by tests).
"""

import ast
import os
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
SCRIPTS = sorted(p for p in EXAMPLES.glob("*.py") if not p.name.startswith("_"))


def test_examples_exist():
    names = {p.name for p in SCRIPTS}
    assert {"quickstart.py", "raw_sensor_pipeline.py", "save_load_predict.py",
            "online_replay.py", "hiro_real_data.py"} <= names


@pytest.mark.parametrize("script", SCRIPTS, ids=[p.name for p in SCRIPTS])
def test_example_has_a_docstring(script):
    doc = ast.get_docstring(ast.parse(script.read_text(encoding="utf-8")))
    assert doc and len(doc.splitlines()) >= 3, f"{script.name}: explain it"


@pytest.mark.parametrize("script", SCRIPTS, ids=[p.name for p in SCRIPTS])
def test_example_runs(script, tmp_path):
    # the checkout under test first on the path, not an installed copy
    path = os.pathsep.join([str(EXAMPLES.parent), os.environ.get("PYTHONPATH", "")])
    env = dict(os.environ, SKSHAPELET_EXAMPLES_SMALL="1", MPLBACKEND="Agg",
               PYTHONPATH=path)
    proc = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, (
        f"{script.name} exited with {proc.returncode}\n--- stdout\n"
        f"{proc.stdout[-3000:]}\n--- stderr\n{proc.stderr[-3000:]}")
    assert proc.stdout.strip(), f"{script.name} printed nothing"


def test_hiro_example_without_data(tmp_path):
    path = os.pathsep.join([str(EXAMPLES.parent), os.environ.get("PYTHONPATH", "")])
    env = dict(os.environ, SKSHAPELET_EXAMPLES_SMALL="1", PYTHONPATH=path,
               SKSHAPELET_HIRO_DIR=str(tmp_path / "missing"))
    proc = subprocess.run([sys.executable, str(EXAMPLES / "hiro_real_data.py")],
                          cwd=tmp_path, env=env, capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "does not exist" in proc.stdout
