"""Reference figures for the examples, read from the benchmark results.

The examples run on small data and print the full-data figure beside their own;
that figure is read where its benchmark wrote it (``benchmarks/results/``), never
copied into an example.
"""

import json
from pathlib import Path

RESULTS = Path(__file__).resolve().parents[1] / "benchmarks" / "results"


def full_data_f1(name, *keys):
    """A figure of a benchmark JSON in benchmarks/results/ (None without it)."""
    path = RESULTS / name
    if not path.exists():
        return None
    value = json.loads(path.read_text(encoding="utf-8"))
    for key in keys:
        value = value[key]
    return value
