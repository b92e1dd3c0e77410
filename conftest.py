"""How many processes run the tests (pytest-xdist, ``-n auto`` in pyproject.toml).

The whole suite, ``python -m pytest`` with no file or test named, runs on one
worker process per CPU. A run that names files or tests
(``python -m pytest tests/test_io.py -k csv``) stays in one process, where a
few tests start faster than two workers do; ``-n 2`` (or the
``PYTEST_XDIST_AUTO_NUM_WORKERS`` variable) still distributes it and ``-n 0``
keeps any run in one process.
"""

import os

import pytest


def pytest_xdist_auto_num_workers(config):
    """Workers for ``-n auto``: 0 (no workers) unless the whole suite runs."""
    if os.environ.get("PYTEST_XDIST_AUTO_NUM_WORKERS"):
        return None  # xdist's own rule reads it
    if config.args_source != pytest.Config.ArgsSource.TESTPATHS:
        return 0
    return None  # xdist's rule: the CPUs this process may use
