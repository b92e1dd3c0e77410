"""Session-wide test hooks.

At the end of a session that ran ``tests/test_common.py``, the terminal
summary states how many of scikit-learn's estimator checks passed, per
estimator, and how many are expected failures (listed with their reasons in
``tests/test_common.py``), whatever the ``-r``/``-q``/``-s`` options.
"""

from collections import Counter

_CHECK_TESTS = ("test_sklearn_compatible_estimator", "test_collection_estimators_api")
_outcomes: Counter = Counter()


def _estimator_of(nodeid):
    # test_x[<estimator repr>-<check name>]: the repr up to its first "("
    params = nodeid.split("[", 1)[1].rstrip("]") if "[" in nodeid else ""
    if "test_collection_estimators_api" in nodeid:  # [<check>-<estimator>]
        return f"{params.rsplit('-', 1)[-1]} (data-free API checks)"
    name = params.split("(", 1)[0]
    if name == "OneChannelEpisodes":
        inner = params.split("estimator=", 1)[-1]
        name = f"{inner.split('(', 1)[0]} (adapted)"
    return name or "?"


def pytest_runtest_logreport(report):
    if not any(t in report.nodeid for t in _CHECK_TESTS):
        return
    if report.when == "call" or (report.when == "setup" and report.skipped):
        if hasattr(report, "wasxfail"):
            outcome = "xfailed" if report.skipped else "xpassed"
        else:
            outcome = report.outcome
        _outcomes[(_estimator_of(report.nodeid), outcome)] += 1


def pytest_terminal_summary(terminalreporter):
    if not _outcomes:
        return
    tr = terminalreporter
    tr.section("scikit-learn estimator checks")
    names = sorted({name for name, _ in _outcomes})
    for name in names:
        counts = {o: _outcomes[(name, o)] for o in
                  ("passed", "failed", "xfailed", "xpassed", "skipped")}
        tr.write_line(f"{name}: {counts['passed']} passed, {counts['xfailed']} "
                      f"expected failures, {counts['skipped']} skipped"
                      + (f", {counts['failed']} FAILED" if counts["failed"] else "")
                      + (f", {counts['xpassed']} XPASS" if counts["xpassed"] else ""))
    total = sum(v for (_, o), v in _outcomes.items() if o == "passed")
    tr.write_line(f"scikit-learn estimator checks passed: {total}")
