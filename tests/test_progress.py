import io

import pytest

from skshapelet.core._progress import (
    FIT_PREFIX,
    VERBOSE_EVERY_STEP,
    Progress,
    fit_progress,
    format_seconds,
)


class Clock:
    def __init__(self, *times):
        self.times = list(times)

    def __call__(self):
        return self.times.pop(0)


@pytest.mark.parametrize("seconds, text", [
    (0.04, "0.0 s"), (59.94, "59.9 s"), (60, "1 min 00 s"), (3599, "59 min 59 s"),
    (7322, "2 h 02 min"), (float("nan"), "?"), (-1, "?")])
def test_format_seconds(seconds, text):
    assert format_seconds(seconds) == text


def test_lines_have_count_percentage_elapsed_and_eta():
    out = io.StringIO()
    p = Progress(4, "cv", out=out, unit="folds", clock=Clock(0, 10, 20, 30, 40))
    for _ in range(4):
        p.update(note="x")
    lines = out.getvalue().splitlines()
    assert lines[0] == "cv: 1/4 folds (25%) elapsed 10.0 s, ETA 30.0 s  x"
    assert lines[2] == "cv: 3/4 folds (75%) elapsed 30.0 s, ETA 10.0 s  x"
    assert lines[3] == "cv: 4/4 folds (100%) elapsed 40.0 s  x"


def test_throttled_lines_keep_the_last_one():
    out = io.StringIO()
    p = Progress(5, "t", out=out, min_interval=2.5,
                 clock=Clock(0, 1, 2, 3, 4, 5))
    for _ in range(5):
        p.update()
    # printed at 1 s, at 4 s (the first step 2.5 s or more later) and the last
    lines = out.getvalue().splitlines()
    assert [ln.split(":")[1].split()[0] for ln in lines] == ["1/5", "4/5", "5/5"]


def test_unknown_total_and_disabled():
    out = io.StringIO()
    Progress(None, "n", out=out, clock=Clock(0, 1)).update(3)
    assert out.getvalue() == "n: 3 elapsed 1.0 s\n"
    out = io.StringIO()
    p = Progress(2, "off", out=out, enabled=False)
    p.update()
    p.close()
    assert out.getvalue() == "" and p.done == 0


def test_plain_text_when_not_a_terminal_and_bad_bar():
    out = io.StringIO()  # not a tty: plain lines even with tqdm installed
    p = Progress(1, "x", out=out)
    assert p._tqdm is None
    with pytest.raises(ValueError, match="bar must be"):
        Progress(1, "x", bar="fancy")


def test_tqdm_bar_is_optional():
    try:
        import tqdm  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="skshapelet\\[progress\\]"):
            Progress(2, "x", out=io.StringIO(), bar="tqdm")
        return
    out = io.StringIO()
    with Progress(2, "bar", out=out, bar="tqdm") as p:
        p.update(2, note="done")
    assert "bar" in out.getvalue() and "2/2" in out.getvalue()


def test_fit_progress_levels(capsys):
    quiet = fit_progress(0, "phase", 3)
    quiet.update()
    assert not quiet.enabled
    every = fit_progress(VERBOSE_EVERY_STEP, "phase", 3)
    assert every.min_interval == 0 and every.desc == f"{FIT_PREFIX} phase"
    for _ in range(3):
        every.update()
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 3 and err[-1].startswith("[skshapelet] phase: 3/3 tasks")
    assert fit_progress(1, "phase", 3).min_interval > 0
