"""Helpers shared by the benchmark scripts of this folder.

The scripts are run as ``python benchmarks/<script>.py``, which puts this
folder on ``sys.path``, so they import this module as ``_common``.
"""

import json
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
# measure the code of this tree, not an installed copy of skshapelet
# (``python benchmarks/x.py`` puts only this folder on sys.path)
if str(REPO) not in sys.path:
    sys.path.insert(0, str(REPO))
RESULTS_DIR = Path(__file__).resolve().parent / "results"


def timed(func, repeats):
    """Run ``func`` ``repeats`` times: median seconds, all runs, last result."""
    times, out = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        out = func()
        times.append(time.perf_counter() - start)
    return statistics.median(times), times, out


def machine_meta(**extra):
    """Python version, core count and load average, plus ``extra``."""
    return {"python": platform.python_version(), "cpus": os.cpu_count(), **extra,
            "load_average": os.getloadavg()}


def git_state():
    """The repository's commit and whether the working tree had local changes."""
    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=REPO,
                                capture_output=True, text=True, check=True
                                ).stdout.strip()
        dirty = bool(subprocess.run(["git", "status", "--porcelain",
                                     "--untracked-files=no"], cwd=REPO,
                                    capture_output=True, text=True, check=True
                                    ).stdout.strip())
    except (OSError, subprocess.CalledProcessError):
        return None, None
    return commit, dirty


def write_results(path, results, *, indent=2, ensure_ascii=True):
    """Write ``results`` as JSON to ``path`` (a name inside ``results/`` or a path)."""
    path = Path(path)
    if not path.is_absolute() and path.parent == Path("."):
        path = RESULTS_DIR / path
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(results, indent=indent, ensure_ascii=ensure_ascii)
                    + "\n")
    print(f"wrote {path}")
    return path
