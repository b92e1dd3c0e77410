"""Bad input, edge cases and determinism of every public entry point (issue 10).

SPEC §5: bad input gets a ValueError or TypeError whose message names the
problem and, where an episode is at fault, the episode as ``episode <i>``;
never an IndexError, KeyError or a numpy message from deep inside, never a
silently wrong result. The tables below drive one test each:

- ``BAD_INPUT``: ``(entry point, bad input, exception type, message regex)``;
- ``EDGE_CASES``: inputs that must work, with a UserWarning or silently.

Every input is built lazily from the module's fixture ``ctx`` (small seeded
episodes and tiny fitted detectors), so the whole file runs in seconds.
"""

import re
import warnings
from types import SimpleNamespace

import joblib
import numpy as np
import pandas as pd
import pytest
from sklearn.exceptions import NotFittedError
from sklearn.utils._param_validation import InvalidParameterError

from skshapelet import (
    Downsampler,
    GravityCompensator,
    NpNormalizer,
    TaskFrameTransformer,
    WeakShapeletEventDetector,
)
from skshapelet import io as skio
from skshapelet.datasets import load_hiro_snap_assembly, make_wiping_episodes
from skshapelet.metrics import (
    event_precision_recall_fscore,
    event_report,
    make_event_scorer,
    match_events,
)

from ._synthetic import make_toy_events

TINY = dict(max_length=10, n_lengths=1, max_dims=1, threshold=0.2, random_state=0)
RAW = ["fx", "fy", "fz", "tx", "ty", "tz", "qx", "qy", "qz", "qw", "px", "py", "pz"]
# Messages that must never reach the user: numpy/pandas internals.
DEEP = re.compile(r"could not convert|setting an array element|inhomogeneous|"
                  r"index \d+ is out of bounds|operands could not be broadcast|"
                  r"np\.float64\(|Casting complex")


def tiny(**kwargs):
    return WeakShapeletEventDetector(**{**TINY, **kwargs})


@pytest.fixture(scope="module")
def ctx(tmp_path_factory):
    X, y = make_toy_events(12, seed=0, length=150)  # DataFrames, timed labels
    Xn = [x.to_numpy() for x in X]
    weak = [{e[0] for e in ev} for ev in y]
    det = tiny().fit(Xn, y)
    assert list(det.classes_) == ["bump", "step", "wave"]
    raw = make_wiping_episodes(2, raw=True, random_state=0)[0]

    tmp = tmp_path_factory.mktemp("validation")
    files = {}

    def write(name, text):
        files[name] = str(tmp / f"{name}.csv")
        with open(files[name], "w") as f:
            f.write(text)

    for i, x in enumerate(X):
        files[f"ep{i}"] = str(tmp / f"ep{i}.csv")
        x.to_csv(files[f"ep{i}"])
    rows = [(f"ep{i}", lab, t) for i, ev in enumerate(y) for lab, t in ev]
    table = pd.DataFrame(rows, columns=["episode", "label", "time"])
    files["labels"] = str(tmp / "labels.csv")
    table.to_csv(files["labels"], index=False)
    write("labels_nolabel", "episode,time\nep0,1.0\n")
    write("labels_strtime", "episode,label,time\nep0,bump,abc\n")
    write("labels_emptylabel", "episode,label,time\nep0,,1.0\n")
    write("labels_outside", "episode,label,time\nep0,bump,1000.0\n"
          + "".join(f"ep{i},bump,1.0\n" for i in range(1, 12)))
    write("nan", X[0].assign(fx=np.nan).to_csv())
    write("reversed", X[0].iloc[::-1].to_csv())
    write("duplicated", X[0].set_axis(pd.Index(np.r_[0.0, X[0].index[:-1]],
                                               name="time")).to_csv())
    write("five", X[0].drop(columns="fx").to_csv())
    write("strcol", "time,fx\n0.0,a\n0.04,b\n")
    write("header_only", "time,fx,fy\n")
    write("notime", X[0].reset_index(drop=True).to_csv(index=False))
    write("garbage", 'a,b\n1\n"\n')
    write("not_a_model", "hello")
    files["txt"] = str(tmp / "episode.txt")
    with open(files["txt"], "w") as f:
        f.write("time,fx\n0,1\n")
    files["model"] = str(tmp / "model.joblib")
    joblib.dump(tiny().fit(X, y), files["model"])
    files["list_model"] = str(tmp / "list.joblib")
    joblib.dump([1, 2, 3], files["list_model"])
    files["out"] = str(tmp / "out.joblib")
    files["nodir"] = str(tmp / "no" / "such" / "dir" / "m.joblib")
    files["missing"] = str(tmp / "missing.csv")
    files["dir"] = str(tmp)
    return SimpleNamespace(X=X, Xn=Xn, y=y, weak=weak, det=det, raw=raw,
                           files=files)


# ------------------------------------------------------------ entry points
# Each takes the context and the bad input (already built from the context).


def fit_X(c, X):
    return tiny().fit(X, c.weak)


def fit_y(c, y):
    return tiny().fit(c.Xn, y)


def fit_y_frames(c, y):
    return tiny().fit(c.X, y)


def fit_params(c, params):
    return WeakShapeletEventDetector(**params).fit(c.Xn, c.weak)


def predict_events(c, X):
    return c.det.predict_events(X)


def predict(c, X):
    return c.det.predict(X)


def predict_labels(c, X):
    return c.det.predict_labels(X)


def transform(c, X):
    return c.det.transform(X)


def score_X(c, X):
    return c.det.score(X, c.y[:1])


def score_y(c, y):
    return c.det.score(c.Xn[:2], y)


def unfitted(c, method):
    det = WeakShapeletEventDetector()
    if method == "score":
        return det.score(c.Xn, c.y)
    if method == "stream":
        return det.stream()
    return getattr(det, method)(c.Xn)


def update(c, sample):
    return c.det.stream().update(sample)


def update_ts(c, args):
    return c.det.stream().update(*args)


def update_after(c, args):
    online = c.det.stream()
    first, second = args
    online.update(*first)
    return online.update(*second)


def stream_kwargs(c, kwargs):
    return c.det.stream(**kwargs)


def normalizer(c, args):
    params, windows = args
    return NpNormalizer(**params).fit_transform(windows)


def compensator_fit(c, args):
    params, X = args
    return GravityCompensator(**params).fit(X)


def compensator_transform(c, X):
    return GravityCompensator(mass=1.0, center_of_mass=[0, 0, 0.05]).fit(
        c.raw).transform(X)


def task_frame(c, args):
    params, X = args
    return TaskFrameTransformer(**params).fit_transform(X)


def downsampler(c, args):
    params, X = args
    return Downsampler(**params).fit_transform(X)


def metric(c, args):
    func, y_true, y_pred, kwargs = args
    return func(y_true, y_pred, **kwargs)


def scorer(c, y):
    return make_event_scorer()(c.det, c.Xn[:2], y)


def reader(c, args):
    func, name, kwargs = args
    return func(c.files.get(name, name), **kwargs)


def loader(c, args):
    func, kwargs = args
    return func(**kwargs)


def known_bug(reason):
    """Marks of a row that documents a known weakness (fails until fixed)."""
    return pytest.mark.xfail(strict=True, reason=reason)


def cases(entry, rows):
    """Parametrize rows ``(id, bad input builder, exception, regex[, marks])``."""
    return [pytest.param(entry, *row[1:4], marks=row[4] if len(row) > 4 else (),
                         id=f"{entry.__name__}-{row[0]}")
            for row in rows]


def frame(c, i=0):
    return c.X[i]


def fit_wide(c, max_dims):
    """Fit on 16 channels (the F/T channels repeated), exhaustive search."""
    X = [np.hstack([x, x, x[:, :4]]) for x in c.Xn]
    return tiny(max_dims=max_dims, channel_search="exhaustive").fit(X, c.weak)


def sample_numbers(x):
    """The RangeIndex of ``x`` with row 100 dropped: an int64 index."""
    d = x.reset_index(drop=True)
    return d[d.index != 100]


def clock(x, tz=None):
    """``x`` with a DatetimeIndex (25 Hz) from 2026-01-01 12:00."""
    return x.set_axis(pd.date_range("2026-01-01 12:00", periods=len(x),
                                    freq="40ms", tz=tz))


AEON_FIX = r"aeon/sktime layout.*skshapelet\.io\.from_aeon.*transpose\(0, 2, 1\)"


BAD_INPUT = [
    # -------------------------------------------------- the collection X (fit)
    *cases(fit_X, [
        ("None", lambda c: None, TypeError, "X is None"),
        ("bare-string", lambda c: "episodes", TypeError, "got str"),
        ("number", lambda c: 3.0, TypeError, "got float"),
        ("dict", lambda c: {"a": c.Xn[0]}, TypeError, "X is a dict"),
        ("single-DataFrame", lambda c: c.X[0], TypeError, r"single DataFrame.*\[df\]"),
        ("1-D-array", lambda c: np.zeros(100), ValueError, "1-D array"),
        ("2-D-array", lambda c: c.Xn[0], ValueError, r"2-D array.*\[X\]"),
        ("4-D-array", lambda c: np.zeros((2, 50, 3, 1)), ValueError, "4-D array"),
        ("empty-list", lambda c: [], ValueError, "X is empty"),
        ("empty-3-D", lambda c: np.zeros((0, 50, 6)), ValueError, "X is empty"),
        ("1-D-episode", lambda c: [c.Xn[0], np.zeros(50)], ValueError,
         r"episode 1 is a 1-D array.*reshape\(-1, 1\)"),
        ("3-D-episode", lambda c: [np.zeros((5, 50, 6))], ValueError,
         "episode 0 is a 3-D array"),
        ("no-samples", lambda c: [c.Xn[0], np.zeros((0, 6))], ValueError,
         "episode 1 has no samples"),
        ("no-samples-frame", lambda c: [c.X[0], c.X[1].iloc[:0]], ValueError,
         "episode 1 has no samples"),
        ("no-channels", lambda c: [np.zeros((50, 0))], ValueError,
         "episode 0 has no channels"),
        ("NaN", lambda c: [c.Xn[0], np.where(np.arange(150)[:, None] == 7, np.nan,
                                             c.Xn[1])], ValueError,
         "episode 1 has NaN or infinite values in channel 'fx' .*sample 7"),
        ("inf-frame", lambda c: [c.X[0], c.X[1].assign(tz=np.inf)], ValueError,
         "episode 1 has NaN or infinite values in channel 'tz'"),
        ("pandas-NA", lambda c: [c.X[0].astype("Float64").mask(c.X[0] > 0.1)],
         ValueError, "episode 0 has NaN"),
        ("overflowing-magnitude", lambda c: [c.Xn[0] * 1e300], ValueError,
         "episode 0 has values of magnitude above 1e\\+150"),
        ("complex", lambda c: [c.Xn[0].astype(complex)], ValueError,
         "episode 0 is complex"),
        ("complex-3-D", lambda c: np.zeros((2, 50, 6), complex), ValueError,
         "X is complex"),
        ("complex-frame", lambda c: [c.X[0].astype(complex)], ValueError,
         "episode 0: channel 'fx' is complex"),
        ("strings", lambda c: [np.full((50, 6), "1.0")], TypeError,
         "episode 0 cannot be read as a numeric array"),
        ("objects", lambda c: [np.array([[1.0, None]] * 50, dtype=object)],
         TypeError, "episode 0 cannot be read as a numeric array: it holds None"),
        ("ragged-rows", lambda c: [[[1.0, 2.0], [1.0]]], ValueError,
         "episode 0 is ragged"),
        ("episode-None", lambda c: [c.Xn[0], None], TypeError,
         "episode 1 must be a DataFrame or a 2-D array, got NoneType"),
        ("str-column", lambda c: [c.X[0].assign(fx="a")], TypeError,
         "episode 0: channel 'fx' is not numeric"),
        ("category-column", lambda c: [c.X[0].assign(fx=pd.Categorical(
            ["a"] * 150))], TypeError, "channel 'fx' is not numeric"),
        ("duplicated-column", lambda c: [pd.concat([c.X[0], c.X[0][["fx"]]],
                                                   axis=1)],
         ValueError, r"episode 0 has duplicated channel names \['fx'\]"),
        ("duplicated-time", lambda c: [c.X[0], c.X[1].set_axis(
            np.r_[0.0, c.X[1].index[:-1]])], ValueError,
         r"episode 1: the time index must be strictly increasing, but it is "
         r"duplicated at sample 1 \(t=0\.0 then t=0\.0\)"),
        ("decreasing-time", lambda c: [c.X[0].iloc[::-1]], ValueError,
         "episode 0: .*strictly increasing.*decreasing at sample 1"),
        ("NaN-time", lambda c: [c.X[0].set_axis(np.r_[np.nan, c.X[0].index[1:]])],
         ValueError, "episode 0: the time index has NaN"),
        ("RangeIndex", lambda c: [c.X[0].reset_index(drop=True)], TypeError,
         "episode 0: the DataFrame has a default RangeIndex"),
        ("string-index", lambda c: [c.X[0].set_axis(c.X[0].index.astype(str))],
         TypeError, "episode 0: the index must hold the time"),
        ("channel-names-differ", lambda c: [c.X[0], c.X[1].rename(
            columns={"fx": "ax"})], ValueError,
         r"episode 1 has channels .*missing \['fx'\].*unexpected \['ax'\]"),
        ("channel-count-differs-frame", lambda c: [c.X[0], c.X[1].iloc[:, :5]],
         ValueError, r"episode 1 has channels .*missing \['tz'\]"),
        ("channel-count-differs-array", lambda c: [c.Xn[0], c.Xn[1][:, :5]],
         ValueError, "episode 1 has 5 channels, expected 6"),
        ("mixed-kinds", lambda c: [c.X[0], c.Xn[1]], TypeError,
         "episode 1 is a array but earlier episodes are not"),
        # issue 20: an int64 index of sample numbers was taken as seconds
        ("integer-sample-number-index", lambda c: [c.X[0], sample_numbers(c.X[1])],
         TypeError, r"episode 1: the index holds integers \(dtype int64\) that "
         r"look like sample numbers.*df\.index / sampling_rate"),
        ("integer-nanosecond-index", lambda c: [c.X[0].set_axis(
            np.arange(150) * 40_000_000)], TypeError,
         r"episode 0: the index holds integers .*pd\.to_datetime"),
        ("boolean-index", lambda c: [c.X[0].iloc[:2].set_axis([False, True])],
         TypeError, "episode 0: the index holds integers"),
        # issue 19: aeon/sktime (n, channels, time) arrays and MultiIndex frames
        ("aeon-3-D-array", lambda c: np.stack(c.Xn).transpose(0, 2, 1),
         ValueError, r"X has shape \(12, 6, 150\).*" + AEON_FIX),
        ("aeon-list-of-arrays", lambda c: [x.T for x in c.Xn], ValueError,
         r"episode 0 has shape \(6, 150\): 6 samples of 150 channels.*"
         + AEON_FIX),
        ("aeon-later-episode", lambda c: [c.Xn[0], c.Xn[1].T], ValueError,
         r"episode 1 has shape \(6, 150\).*where 6 are expected.*" + AEON_FIX),
        ("masked-values", lambda c: [c.Xn[0], np.ma.masked_greater(c.Xn[1], 0.5)],
         ValueError, "episode 1 has NaN or infinite values"),
        ("object-column-with-a-string", lambda c: [c.X[0].astype(object).assign(
            fy=pd.Series([1.0] * 149 + ["1.0"], index=c.X[0].index, dtype=object))],
         TypeError,
         r"episode 0: channel 'fy' is not numeric: it holds '1.0' \(str\)"),
        ("sktime-multiindex-frame", lambda c: pd.concat(
            c.X, keys=range(12), names=["instance", "time"]), TypeError,
         r"MultiIndex \['instance', 'time'\].*sktime 'pd-multiindex'.*"
         r"skshapelet\.io\.from_sktime\(X\)"),
    ]),
    # -------------------------------------------------------- the labels y
    *cases(fit_y, [
        ("None", lambda c: None, ValueError,
         "y is None: .*requires y to be passed"),
        ("bare-string", lambda c: "bump", TypeError, "y must be a sequence"),
        ("number", lambda c: 3, TypeError, "y must be a sequence"),
        ("dict", lambda c: {i: s for i, s in enumerate(c.weak)}, TypeError,
         "y is a dict"),
        ("DataFrame", lambda c: pd.DataFrame({"label": ["a"] * 12}), TypeError,
         "y is a DataFrame"),
        ("numeric-array", lambda c: np.zeros(12), TypeError,
         "numeric/string array"),
        ("too-short", lambda c: c.weak[:5], ValueError,
         "y has 5 entries but X has 12 episodes"),
        ("too-long", lambda c: c.weak + [set()], ValueError,
         "y has 13 entries but X has 12 episodes"),
        ("numbers", lambda c: list(range(12)), TypeError,
         r"y\[0\] \(episode 0\) must be a set of labels"),
        ("None-entry", lambda c: c.weak[:3] + [None] + c.weak[4:], TypeError,
         r"y\[3\] \(episode 3\) must be a set"),
        ("bare-string-entries", lambda c: ["bump"] * 12, TypeError,
         r"y\[0\] \(episode 0\) is a bare string 'bump'; wrap it in a set"),
        ("dict-entry", lambda c: [{"bump": 1}] + c.weak[1:], TypeError,
         r"y\[0\] \(episode 0\) is a dict"),
        ("float-label", lambda c: [{1.5}] + c.weak[1:], TypeError,
         r"episode 0\): labels must be strings, got 1.5"),
        ("None-label", lambda c: [{None}] + c.weak[1:], TypeError,
         "labels must be strings, got None"),
        ("bytes-label", lambda c: [{b"bump"}] + c.weak[1:], TypeError,
         "labels must be strings, got b'bump'"),
        ("bool-label", lambda c: [{True}] + c.weak[1:], TypeError,
         "labels must be strings, got True"),
        ("single-event-not-in-list", lambda c: [("bump", 1.0)] + c.y[1:],
         TypeError, r"y\[0\] \(episode 0\) is a single \(label, time\) event"),
        ("event-string-time", lambda c: [[("bump", "1.0")]] + c.y[1:], TypeError,
         "non-numeric time"),
        ("event-NaN-time", lambda c: [[("bump", np.nan)]] + c.y[1:], ValueError,
         "event 'bump' has a non-finite time"),
        ("mixed-within-entry", lambda c: [[("bump", 1.0), "step"]] + c.y[1:],
         TypeError, "mixes .*events and bare labels"),
        ("event-after-end", lambda c: c.y[:4] + [[("bump", 100.0)]] + c.y[5:],
         ValueError, r"episode 4: event 'bump' at t=100 s lies outside the "
         r"episode \(0 s to 5.96 s\)"),
        ("event-before-start", lambda c: c.y[:4] + [[("bump", -0.5)]] + c.y[5:],
         ValueError, "episode 4: event 'bump' at t=-0.5 s lies outside"),
        # issue 20: the API accepted what the CLI rejects
        ("empty-label", lambda c: c.weak[:2] + [{"", "bump"}] + c.weak[3:],
         ValueError, r"y\[2\] \(episode 2\) has the empty label ''"),
        ("blank-label", lambda c: c.weak[:2] + [{"  "}] + c.weak[3:],
         ValueError, r"y\[2\] \(episode 2\) has the empty label '  '"),
        ("empty-label-timed", lambda c: [[("", 1.0)]] + c.y[1:], ValueError,
         r"y\[0\] \(episode 0\) has the empty label"),
        # issue 19: a comma-joined string is several labels, not one
        ("comma-joined-labels", lambda c: ["wipe_start,wipe_end"] * 12, TypeError,
         r"y\[0\] \(episode 0\) is the string 'wipe_start,wipe_end', which looks "
         r"like several labels joined by commas; split it.*"
         r"\['wipe_end', 'wipe_start'\]"),
    ]),
    *cases(fit_y_frames, [
        ("event-outside-frame", lambda c: [[("bump", 6.0)]] + c.y[1:], ValueError,
         "episode 0: event 'bump' at t=6 s lies outside"),
    ]),
    # --------------------------------------------------------- parameters
    *cases(fit_params, [
        (name, lambda c, p=params: {**TINY, **p}, InvalidParameterError,
         f"'{list(params)[0]}' parameter")
        for name, params in [
            ("metric", {"metric": "cosine"}),
            ("threshold-negative", {"threshold": -0.1}),
            ("threshold-string", {"threshold": "otsu"}),
            ("threshold-NaN", {"threshold": float("nan")}),
            ("max_length", {"max_length": 1}),
            ("n_lengths", {"n_lengths": 0}),
            ("max_dims", {"max_dims": 0}),
            ("extrema_window", {"extrema_window": 0}),
            ("cluster_radius", {"cluster_radius": -1.0}),
            ("sampling_rate", {"sampling_rate": 0.0}),
            ("n_jobs-zero", {"n_jobs": 0}),
            ("n_jobs-float", {"n_jobs": 1.5}),
            ("sigma_min-negative", {"sigma_min": -1.0}),
            ("sigma_min-string", {"sigma_min": "quiet"}),
            ("normalizer", {"normalizer": "n2"}),
            ("random_state", {"random_state": "seed"}),
        ]
    ]),
    *cases(fit_params, [
        ("sigma_min-array-length", lambda c: {**TINY, "sigma_min": [0.1] * 5},
         ValueError, r"sigma_min has 5 values but there are 6 channels"),
        ("sigma_min-array-negative", lambda c: {**TINY, "sigma_min": [-1.0] * 6},
         ValueError, "sigma_min must be finite and non-negative"),
        ("sigma_min-array-strings", lambda c: {**TINY, "sigma_min": ["a"] * 6},
         TypeError, "sigma_min must be a number, an array of numbers"),
        ("sigma_min-dict-missing", lambda c: {**TINY, "sigma_min": {"f": 0.4}},
         ValueError, r"sigma_min has no entry for channel\(s\) \['tx'"),
        ("sigma_min-dict-string", lambda c: {**TINY, "sigma_min": {"f": "x",
                                                                   "t": 0.1}},
         TypeError, "sigma_min values must be numbers"),
        ("max_length-too-long", lambda c: {**TINY, "max_length": 1000}, ValueError,
         "every episode is shorter than the longest shapelet"),
        ("normalizer-other-transformer", lambda c: {
            **TINY, "normalizer": Downsampler()}, TypeError,
         "normalizer must be an NpNormalizer or None, got Downsampler"),
    ]),
    # issue 20: max_dims equal to 16 channels hung the fit (65,535 subsets)
    *cases(fit_wide, [
        ("max_dims-16-of-16-channels", lambda c: 16, ValueError,
         r"max_dims=16 with 16 channels means up to 65,535 channel subsets, "
         r"1820x .* use channel_search='forward', lower max_dims or give fewer "
         r"channels"),
        ("max_dims-9-of-16-channels", lambda c: 9, ValueError,
         r"max_dims=9 with 16 channels means up to 50,642 channel subsets.*"
         r"\(limit 1000x\)"),
    ]),
    # ------------------------------------------------ predict and friends
    *[p for entry in (predict_events, predict, predict_labels, transform, score_X)
      for p in cases(entry, [
          ("None", lambda c: None, TypeError, "X is None"),
          ("4-D-array", lambda c: np.zeros((1, 50, 6, 1)), ValueError, "4-D array"),
          ("empty", lambda c: [], ValueError, "X is empty"),
          ("other-channel-count", lambda c: [c.Xn[0][:, :5]], ValueError,
           r"episode 0 has 5 channels, expected 6"),
          ("other-channel-names", lambda c: [c.X[0].rename(columns={"fx": "ax"})],
           ValueError, r"episode 0 has channels .*missing \['fx'\]"),
          ("extra-channel", lambda c: [c.X[0].assign(zz=0.0)], ValueError,
           r"unexpected \['zz'\]"),
          ("NaN", lambda c: [np.full((50, 6), np.nan)], ValueError,
           "episode 0 has NaN"),
          ("aeon-layout", lambda c: [c.Xn[0].T], ValueError,
           r"episode 0 has shape \(6, 150\).*where 6 are expected.*" + AEON_FIX),
          ("aeon-layout-3-D", lambda c: np.stack(c.Xn[:2]).transpose(0, 2, 1),
           ValueError, r"X has shape \(2, 6, 150\).*" + AEON_FIX),
          ("integer-index", lambda c: [sample_numbers(c.X[0])], TypeError,
           "episode 0: the index holds integers .* sample numbers"),
      ])],
    *cases(score_y, [
        ("weak-labels", lambda c: c.weak[:2], ValueError, "needs the timed form"),
        ("wrong-length", lambda c: c.y[:1], ValueError,
         "y has 1 entries but X has 2 episodes"),
        ("event-outside", lambda c: [[("bump", 1000.0)], []], ValueError,
         "episode 0: event 'bump' at t=1000 s lies outside"),
        ("bare-strings", lambda c: ["bump", "step"], TypeError, "bare string"),
    ]),
    *cases(unfitted, [
        (m, lambda c, m=m: m, NotFittedError, "not fitted")
        for m in ("predict_events", "predict", "predict_labels", "transform",
                  "score", "stream")
    ]),
    # --------------------------------------------------------- streaming
    *cases(update, [
        ("short-sample", lambda c: np.zeros(5), ValueError,
         r"update at stream sample 0: a sample must have 6 values.*shape \(5,\)"),
        ("long-sample-list", lambda c: [0.0] * 7, ValueError, r"shape \(7,\)"),
        ("chunk-of-wrong-width", lambda c: np.zeros((3, 5)), ValueError,
         r"shape \(3, 5\), expected \(n_samples, 6\)"),
        ("3-D-chunk", lambda c: np.zeros((3, 6, 1)), ValueError,
         r"expected \(n_samples, 6\)"),
        ("scalar", lambda c: 1.0, ValueError, "a sample must have 6 values"),
        ("None", lambda c: None, TypeError, "samples is None"),
        ("strings", lambda c: ["a"] * 6, TypeError,
         "update at stream sample 0 cannot be read as a numeric array"),
        ("complex", lambda c: np.zeros(6, complex), ValueError,
         "update at stream sample 0 is complex"),
        ("frame-other-channels", lambda c: c.X[0].rename(columns={"fx": "ax"}),
         ValueError, r"stream sample 0 has channels .*missing \['fx'\]"),
        ("frame-complex", lambda c: c.X[0].astype(complex), ValueError,
         "stream sample 0: channel 'fx' is complex"),
        ("frame-RangeIndex", lambda c: c.X[0].reset_index(drop=True), TypeError,
         "stream sample 0: the DataFrame has a default RangeIndex"),
        # issue 20: silently used the first of two columns of one name
        ("frame-duplicated-column", lambda c: pd.concat([c.X[0], c.X[0][["fx"]]],
                                                        axis=1), ValueError,
         r"update at stream sample 0 has duplicated channel names \['fx'\]"),
        ("series-duplicated-name", lambda c: pd.Series(
            np.zeros(7), index=["fx", "fx", "fy", "fz", "tx", "ty", "tz"]),
         ValueError, r"stream sample 0 has duplicated channel names \['fx'\]"),
        # issue 20: sample numbers taken as seconds
        ("frame-integer-index", lambda c: sample_numbers(c.X[0]), TypeError,
         r"stream sample 0: the index holds integers .*sample numbers"),
        # issue 20: batch refuses values above 1e150, the stream took them
        ("huge-sample", lambda c: np.full(6, 1e300), ValueError,
         r"update at stream sample 0 has values of magnitude above 1e\+150 in "
         r"channel 'fx' \(first at sample 0: 1e\+300\)"),
        ("huge-chunk", lambda c: np.r_[np.zeros((2, 6)), [[0, 0, -1e200, 0, 0, 0]]],
         ValueError, r"magnitude above 1e\+150 in channel 'fz' \(first at "
         "sample 2"),
        ("huge-frame", lambda c: c.X[0].assign(ty=1e300), ValueError,
         "magnitude above 1e\\+150 in channel 'ty'"),
        ("huge-int-sample", lambda c: np.full(6, 1e160).astype(object), ValueError,
         "magnitude above"),
        ("ragged-chunk", lambda c: [[0.0] * 6, [0.0] * 5], ValueError,
         "update at stream sample 0 is ragged"),
        ("frame-string-value", lambda c: c.X[0].assign(fx="a"), TypeError,
         r"stream sample 0: channel 'fx' is not numeric"),
        ("series-string-value", lambda c: c.X[0].iloc[0].astype(object).where(
            lambda r: r.index != "tz", "x"), TypeError,
         r"stream sample 0: channel 'tz' is not numeric: it holds 'x'"),
        ("transposed-chunk", lambda c: c.Xn[0].T, ValueError,
         r"shape \(6, 150\), expected \(n_samples, 6\); its rows look like "
         r"channels: pass chunk\.T"),
    ]),
    *cases(update_ts, [
        ("timestamp-NaN", lambda c: (np.zeros(6), float("nan")), ValueError,
         "stream sample 0: the time index has NaN or infinite values"),
        ("timestamp-string", lambda c: (np.zeros((2, 6)), ["a", "b"]), TypeError,
         "timestamps must be numbers"),
        ("timestamps-count", lambda c: (np.zeros((3, 6)), [0.0, 1.0]), ValueError,
         r"3 sample\(s\) need 3 timestamp\(s\)"),
        ("timestamps-decreasing", lambda c: (np.zeros((3, 6)), [0.0, 2.0, 1.0]),
         ValueError, "strictly increasing, but it is decreasing at sample 2"),
        ("frame-with-timestamps", lambda c: (c.X[0], np.arange(150.0)),
         TypeError, "do not also pass timestamps"),
        ("timestamps-datetimes-and-timedeltas", lambda c: (
            np.zeros((2, 6)), [pd.Timestamp("2026-01-01"), pd.Timedelta(1, "s")]),
         TypeError, "timestamps mix datetimes and timedeltas"),
        ("timestamps-NaT", lambda c: (np.zeros((2, 6)), np.array(
            ["2026-01-01", "NaT"], dtype="datetime64[ns]")), ValueError,
         "the time index has NaN or infinite values"),
        ("datetime-timestamps-count", lambda c: (np.zeros((3, 6)), np.array(
            ["2026-01-01", "2026-01-02"], dtype="datetime64[ns]")), ValueError,
         r"3 sample\(s\) need 3 timestamp\(s\)"),
    ]),
    *cases(update_after, [
        ("duplicated-across-updates", lambda c: ((np.zeros(6), 1.0),
                                                 (np.zeros(6), 1.0)),
         ValueError, "duplicated"),
        ("backwards-across-updates", lambda c: ((np.zeros(6), 1.0),
                                                (np.zeros(6), 0.5)),
         ValueError, r"stream sample 1: the time index must be strictly "
         r"increasing, but it is decreasing at sample 0 \(t=1\.0 then t=0\.5\)"),
        # issue 20: pandas' "Cannot subtract tz-naive and tz-aware" message
        ("tz-aware-then-naive", lambda c: ((clock(c.X[0].iloc[:50], "UTC"),),
                                           (clock(c.X[0]).iloc[50:],)),
         ValueError, r"the stream's timestamps are tz-aware \(origin 2026-01-01 "
         r"12:00:00\+00:00\) but these are tz-naive.*tz_localize"),
        ("tz-naive-then-aware", lambda c: ((clock(c.X[0].iloc[:50]),),
                                           (clock(c.X[0], "UTC").iloc[50:],)),
         ValueError, "timestamps are tz-naive .* but these are tz-aware"),
        ("datetimes-then-seconds", lambda c: ((clock(c.X[0].iloc[:50]),),
                                              (c.X[0].iloc[50:],)),
         TypeError, r"this stream's timestamps are datetimes \(counted from "
         r"2026-01-01 12:00:00\), these are numbers; use one kind"),
        ("datetimes-then-timedeltas", lambda c: (
            (np.zeros(6), pd.Timestamp("2026-01-01")),
            (np.zeros(6), pd.Timedelta(1, "s"))),
         TypeError, "timestamps are datetimes .* these are timedeltas"),
        ("seconds-then-datetimes", lambda c: ((np.zeros(6), 1.0), (
            np.zeros(6), np.datetime64("2026-01-01T12:00"))),
         TypeError, "these timestamps are datetimes but the stream's earlier "
         "samples had numeric timestamps"),
        ("implicit-then-datetimes", lambda c: ((np.zeros((3, 6)),),
                                               (clock(c.X[0]),)),
         TypeError, r"earlier samples had no timestamps \(implicit times"),
    ]),
    *cases(stream_kwargs, [
        ("gap_tolerance", lambda c: {"gap_tolerance": -1.0}, ValueError,
         "gap_tolerance must be a positive"),
        ("sampling_rate", lambda c: {"sampling_rate": 0.0}, ValueError,
         "sampling_rate must be a positive"),
    ]),
    # --------------------------------------------------------- NpNormalizer
    *cases(normalizer, [
        ("None", lambda c: ({}, None), TypeError, "expected an array of windows"),
        ("1-D", lambda c: ({}, np.zeros(5)), ValueError,
         r"got an array of shape \(5,\).*Reshape"),
        ("4-D", lambda c: ({}, np.zeros((2, 5, 3, 1))), ValueError,
         r"shape \(2, 5, 3, 1\)"),
        ("NaN", lambda c: ({}, np.full((2, 5, 3), np.nan)), ValueError,
         "NaN or infinite"),
        ("strings", lambda c: ({}, np.full((2, 5, 3), "a")), TypeError,
         "windows must be real numbers"),
        ("complex", lambda c: ({}, np.ones((2, 5, 3), complex)), ValueError,
         "Complex data not supported"),
        ("ragged", lambda c: ({}, [[1.0, 2.0], [1.0]]), ValueError, "ragged"),
        ("length-0", lambda c: ({}, np.zeros((2, 0, 3))), ValueError, "length 0"),
        ("overflowing", lambda c: ({}, np.ones((2, 5, 3)) * 1e300), ValueError,
         "magnitude above"),
        ("sigma-length", lambda c: ({"sigma_min": [0.1, 0.2]}, np.zeros((2, 5, 3))),
         ValueError, "sigma_min has 2 values but the windows have 3 channels"),
        ("sigma-strings", lambda c: ({"sigma_min": ["a"] * 3}, np.zeros((2, 5, 3))),
         TypeError, "sigma_min must be a number"),
        ("sigma-auto", lambda c: ({"sigma_min": "auto"}, np.zeros((2, 5, 3))),
         ValueError, "needs channel names and data"),
        ("p", lambda c: ({"p": 0}, np.zeros((2, 5, 3))), InvalidParameterError,
         "'p' parameter"),
    ]),
    # ------------------------------------------------------- transformers
    *cases(compensator_fit, [
        ("no-quaternions", lambda c: ({}, [r.drop(columns="qw") for r in c.raw]),
         ValueError, r"episode 0 has no orientation columns \['qw'\]"),
        ("numpy-without-names", lambda c: ({}, [r.to_numpy() for r in c.raw]),
         ValueError, "no force/torque columns.*pass channels="),
        ("NaN", lambda c: ({}, [c.raw[0], c.raw[1].assign(fz=np.nan)]), ValueError,
         "episode 1 has NaN"),
        ("gravity-strings", lambda c: ({"gravity": ["a", "b", "c"]}, c.raw),
         ValueError, "gravity must be 3 finite numbers"),
        ("gravity-length", lambda c: ({"gravity": [0, 0]}, c.raw), ValueError,
         "gravity must be 3 finite numbers"),
        ("bias-length", lambda c: ({"bias": [1, 2]}, c.raw), ValueError,
         "bias must be 6 finite numbers"),
        ("mass", lambda c: ({"mass": -1.0}, c.raw), InvalidParameterError,
         "'mass' parameter"),
        ("no-pose-spread", lambda c: ({}, [c.raw[0].assign(qx=0.0, qy=0.0, qz=0.0,
                                                           qw=1.0)]),
         ValueError, "do not identify the payload"),
        ("calibration-column-missing", lambda c: ({"calibration_column": "still"},
                                                  c.raw),
         ValueError, "no calibration column 'still'"),
        ("empty", lambda c: ({}, []), ValueError, "X is empty"),
    ]),
    *cases(compensator_transform, [
        ("zero-quaternion", lambda c: [c.raw[0].assign(qx=0.0, qy=0.0, qz=0.0,
                                                       qw=0.0)],
         ValueError, "episode 0: the orientation quaternion .* zero norm"),
        ("other-channels", lambda c: [c.raw[0].drop(columns="px")], ValueError,
         r"episode 0 has channels .*missing \['px'\]"),
        ("NaN-orientation", lambda c: [c.raw[0], c.raw[1].assign(qx=np.nan)],
         ValueError, "episode 1 has NaN or infinite values in channel 'qx'"),
    ]),
    *cases(task_frame, [
        ("no-positions", lambda c: ({}, [r.drop(columns="px") for r in c.raw]),
         ValueError, r"no position columns \['px'\]"),
        ("tool-at-rest", lambda c: ({}, [c.raw[0], c.raw[1].assign(px=0.0, py=0.0)]),
         ValueError, "episode 1: the tool motion .* wipe direction is undefined"),
        ("direction-strings", lambda c: ({"direction": ["a", "b"]}, c.raw),
         ValueError, "direction must be 'auto' or a finite vector"),
        ("direction-vertical", lambda c: ({"direction": [0, 0, 1]}, c.raw),
         ValueError, "no component in the table plane"),
        ("start-without-end", lambda c: ({"start": [0, 0, 0]}, c.raw), ValueError,
         "give both start and end"),
        ("start-strings", lambda c: ({"start": ["a"] * 3, "end": [1, 0, 0]},
                                     c.raw),
         ValueError, "start and end must be positions"),
    ]),
    *cases(downsampler, [
        ("numpy-without-source_rate", lambda c: ({}, [r.to_numpy() for r in c.raw]),
         ValueError, "give source_rate"),
        ("single-sample", lambda c: ({}, [c.raw[0], c.raw[1].iloc[:1]]), ValueError,
         "episode 1 has a single sample"),
        ("too-short", lambda c: ({}, [c.raw[0].iloc[:10]]), ValueError,
         "episode 0 is too short to resample"),
        ("irregular", lambda c: ({}, [c.raw[0].iloc[np.r_[0:100, 200:300]]]),
         ValueError, "episode 0 is not sampled regularly"),
        ("method", lambda c: ({"method": "fft"}, c.raw), InvalidParameterError,
         "'method' parameter"),
    ]),
    # -------------------------------------------------------------- metrics
    *cases(metric, [
        (f"{f.__name__}-{name}", lambda c, f=f, a=args: (f, *a), exc, match)
        for f in (event_precision_recall_fscore, match_events, event_report)
        for name, args, exc, match in [
            ("y_true-None", (None, [[]], {}), TypeError, "y_true must be a sequence"),
            ("lengths-differ", ([[("a", 1.0)], []], [[]], {}), ValueError,
             "y_true has 2 episodes but y_pred has 1"),
            ("weak-y_true", ([{"a"}], [[("a", 1.0)]], {}), ValueError,
             "y_true holds label sets only"),
            ("weak-y_pred", ([[("a", 1.0)]], [{"a"}], {}), ValueError,
             "y_pred holds label sets only"),
            ("bare-string", (["a"], [[]], {}), TypeError,
             r"y_true\[0\] \(episode 0\) is a bare string"),
            ("numbers", ([1.0], [[]], {}), TypeError,
             r"y_true\[0\] \(episode 0\) must be a set"),
            ("NaN-time", ([[("a", np.nan)]], [[]], {}), ValueError,
             r"y_true\[0\] \(episode 0\): event 'a' has a non-finite time"),
            ("string-time", ([[("a", 1.0)]], [[("a", "x")]], {}), TypeError,
             r"y_pred\[0\] \(episode 0\): event .* non-numeric time"),
            ("float-label", ([[(1.5, 1.0)]], [[]], {}), TypeError,
             "labels must be strings, got 1.5"),
            ("dt_max", ([[]], [[]], {"dt_max": -1.0}), ValueError,
             "dt_max must be positive"),
            ("dt_max-string", ([[]], [[]], {"dt_max": "2"}), TypeError,
             "dt_max must be a number"),
            ("matching", ([[]], [[]], {"matching": "hungarian"}), ValueError,
             "matching must be one of"),
            ("labels-string", ([[]], [[]], {"labels": "a"}), TypeError,
             r"labels must be a list of label strings.*\['a'\]"),
            ("labels-float", ([[]], [[]], {"labels": [1.5]}), TypeError,
             "labels must be strings, got 1.5"),
            ("labels-duplicated", ([[]], [[]], {"labels": ["a", "a"]}), ValueError,
             "duplicated"),
            ("y_true-DataFrame", (pd.DataFrame({"a": [1]}), [[]], {}), TypeError,
             "y_true is a DataFrame; pass a sequence"),
            ("y_true-float-array", (np.zeros(1), [[]], {}), TypeError,
             "y_true is an array of dtype float64"),
            ("labels-empty", ([[]], [[]], {"labels": ["a", ""]}), ValueError,
             "labels holds an empty label"),
            ("empty-label", ([[("", 1.0)]], [[]], {}), ValueError,
             r"y_true\[0\] \(episode 0\) has the empty label"),
        ]
    ]),
    *cases(metric, [
        ("average", lambda c: (event_precision_recall_fscore, [[]], [[]],
                               {"average": "samples"}), ValueError,
         "average must be one of"),
    ]),
    *cases(scorer, [
        ("weak-labels", lambda c: c.weak[:2], ValueError, "timed form"),
        ("wrong-length", lambda c: c.y[:1], ValueError,
         "predicted events for 2 episodes but y has 1"),
    ]),
    # -------------------------------------------------------------- readers
    *cases(reader, [
        ("csv-missing", lambda c: (skio.read_csv, "missing", {}), FileNotFoundError,
         "no such file"),
        ("csv-NaN", lambda c: (skio.read_csv, "nan", {}), ValueError,
         r"nan\.csv has NaN or infinite values in channel 'fx'"),
        ("csv-reversed", lambda c: (skio.read_csv, "reversed", {}), ValueError,
         r"reversed.*strictly increasing.*decreasing at sample 1 \(t=5\.96"),
        ("csv-duplicated", lambda c: (skio.read_csv, "duplicated", {}), ValueError,
         "duplicated.*strictly increasing.*duplicated at sample 1"),
        ("csv-string-column", lambda c: (skio.read_csv, "strcol", {}), TypeError,
         "strcol.*channel 'fx' is not numeric"),
        ("csv-header-only", lambda c: (skio.read_csv, "header_only", {}),
         ValueError, "header_only.* has no samples"),
        ("csv-no-time-column", lambda c: (skio.read_csv, "notime", {}), ValueError,
         "notime.*no time column 'time'"),
        ("csv-no-rate", lambda c: (skio.read_csv, "notime", {"time_column": None}),
         ValueError, "give sampling_rate"),
        ("csv-garbage", lambda c: (skio.read_csv, "garbage", {}), ValueError,
         "garbage.*cannot be read as CSV"),
        ("csv-missing-channel", lambda c: (skio.read_csv, "ep0",
                                           {"channels": ["fx", "zz"]}),
         ValueError, r"no column\(s\) \['zz'\]"),
        ("csv-zero-rate", lambda c: (skio.read_csv, "notime",
                                     {"time_column": None, "sampling_rate": 0}),
         ValueError, "sampling_rate"),
        ("csv-channels-string", lambda c: (skio.read_csv, "ep0",
                                           {"channels": "fx"}),
         TypeError, "channels"),
        ("parquet-garbage", lambda c: (skio.read_parquet, "ep0", {}), ValueError,
         "cannot be read as Parquet"),
        ("rosbag-time_source", lambda c: (skio.read_rosbag, "ep0",
                                          {"time_source": "wall"}),
         ValueError, "time_source must be 'header' or 'receive'"),
    ]),
    *cases(loader, [
        ("wiping-zero", lambda c: (make_wiping_episodes, {"n_episodes": 0}),
         ValueError, "n_episodes must be at least 1"),
        ("wiping-string", lambda c: (make_wiping_episodes, {"n_episodes": "3"}),
         TypeError, "n_episodes must be an int"),
        ("wiping-random_state", lambda c: (make_wiping_episodes,
                                           {"n_episodes": 1, "random_state": "x"}),
         ValueError, "random_state must be"),
        ("hiro-missing-folder", lambda c: (load_hiro_snap_assembly,
                                           {"path": "/nonexistent/hiro"}),
         FileNotFoundError, "does not exist"),
    ]),
]


@pytest.mark.parametrize("entry, build, exc, match", BAD_INPUT)
def test_bad_input_raises_a_clear_error(ctx, entry, build, exc, match):
    bad = build(ctx)
    with warnings.catch_warnings():
        # the error must come first; warnings raised on the way are irrelevant
        warnings.simplefilter("ignore", UserWarning)
        with pytest.raises(exc, match=match) as info:
            entry(ctx, bad)
    message = str(info.value)
    assert not DEEP.search(message), f"numpy/pandas internals leak: {message}"


def test_every_episode_error_names_the_episode(ctx):
    """The row ids above cover it case by case; here the form is pinned."""
    bad = [ctx.Xn[0], ctx.Xn[1], np.where(np.eye(150, 6, -3) > 0, np.inf,
                                          ctx.Xn[2])]
    for entry in (fit_X, predict_events, transform, predict_labels):
        with pytest.raises(ValueError, match=r"^episode 2 has NaN"):
            entry(ctx, bad)


# -------------------------------------------------------------- edge cases
# Inputs that must work: with the UserWarning given (regex) or none at all.


def _short_at_fit(c):
    det = tiny().fit(c.Xn + [c.Xn[0][:5]], c.weak + [set()])
    assert list(det.classes_) == ["bump", "step", "wave"]
    return det


def _short_at_predict(c):
    short = c.Xn[1][:5]
    events = c.det.predict_events([short, c.Xn[1], c.Xn[1][:1]])
    assert events[0] == [] and events[2] == [] and events[1]
    assert c.det.predict_labels([short])[0] == frozenset()
    np.testing.assert_array_equal(c.det.transform([short]), [[2.0, 2.0, 2.0]])
    online = c.det.stream()
    assert online.update(short) + online.flush() == []


def _label_everywhere(c):
    det = tiny().fit(c.Xn, [s | {"always"} for s in c.weak])
    assert "always" not in det.classes_ and "always" in det.skipped_labels_
    assert list(det.classes_) == ["bump", "step", "wave"]


def _label_nowhere_usable(c):
    det = tiny().fit(c.Xn + [c.Xn[0][:5]], c.weak + [{"rare"}])
    assert "rare" in det.skipped_labels_ and "rare" not in det.classes_


def _constant_channel(c):
    X = [np.column_stack([x[:, :5], np.full(len(x), 5.0)]) for x in c.Xn]
    det = tiny().fit(X, c.weak)
    assert "bump" in det.classes_
    assert len(det.predict_events(X)) == len(X)


def _all_constant(c):
    X = [np.full((60, 3), float(i)) for i in range(6)]
    det = tiny().fit(X, [{"a"}, set()] * 3)
    assert len(det.classes_) == 0
    assert [list(e) for e in det.predict_events(X)] == [[]] * 6
    assert det.transform(X).shape == (6, 0)
    online = det.stream()
    assert online.update(X[0]) + online.flush() == []


def _near_constant(c):
    rng = np.random.RandomState(0)
    X = [1.0 + 1e-12 * rng.standard_normal((60, 3)) for _ in range(6)]
    det = tiny(sigma_min="auto").fit(X, [{"a"}, set()] * 3)
    events = det.predict_events(X)
    assert len(events) == 6
    assert np.all(np.isfinite(det.transform(X)))


def _single_episode(c):
    det = tiny().fit([c.Xn[1]], [c.weak[1]])
    assert len(det.classes_) == 0  # every label is in every (= the one) episode
    assert det.predict_events([c.Xn[1]])[0] == []
    assert det.score([c.Xn[1]], [c.y[1]]) == 0.0


def _int_labels(c):
    codes = {"bump": 1, "step": 2, "wave": 3}
    y_int = [[(codes[lab], t) for lab, t in ev] for ev in c.y]
    det = tiny().fit(c.Xn, y_int)
    assert list(det.classes_) == ["1", "2", "3"]
    renamed = [[(str(codes[lab]), t, *rest) for lab, t, *rest in ev]
               for ev in c.det.predict_events(c.Xn)]
    assert [list(ev) for ev in det.predict_events(c.Xn)] == renamed
    # the metrics convert the same way, so int y_true matches str predictions
    f_int = event_precision_recall_fscore(y_int, det.predict_events(c.Xn),
                                          average="macro")[2]
    f_str = event_precision_recall_fscore(c.y, c.det.predict_events(c.Xn),
                                          average="macro")[2]
    assert f_int == f_str > 0.5
    p, r, f, s = event_precision_recall_fscore(y_int, det.predict_events(c.Xn),
                                               labels=[2, 1])
    assert list(s) == [sum(e[0] == lab for ev in c.y for e in ev)
                       for lab in ("step", "bump")]
    assert det.score(c.Xn, y_int) == f_int


def _no_learnable_label(c):
    det = tiny().fit(c.Xn, [set()] * len(c.Xn))
    assert len(det.classes_) == 0
    assert det.transform(c.Xn).shape == (len(c.Xn), 0)
    assert det.score(c.Xn, c.y) == 0.0


def _y_forms(c):
    reference = tiny().fit(c.Xn, c.weak)
    for y in (np.array(c.weak, dtype=object), tuple(list(s) for s in c.weak),
              (frozenset(s) for s in c.weak), pd.Series(c.weak), c.y):
        det = tiny().fit(c.Xn, y)
        assert _model(det) == _model(reference)


def _time_index_kinds(c):
    events = c.det.predict_events(c.X[:2])
    start = pd.Timestamp("2026-01-01 12:00")
    for index, offset in [
        (lambda x: pd.to_timedelta(x.index, unit="s"), 0.0),
        (lambda x: start + pd.to_timedelta(x.index, unit="s"), 0.0),  # relative
        (lambda x: x.index + 1000.0, 1000.0),
    ]:
        got = c.det.predict_events([x.set_axis(index(x)) for x in c.X[:2]])
        for a, b in zip(got, events):
            assert [(e[0], round(e[1] - offset, 9)) for e in a] == \
                [(e[0], round(e[1], 9)) for e in b]


def _array_kinds(c):
    as_list = c.det.predict_events(c.Xn[:3])
    as_3d = c.det.predict_events(np.stack(c.Xn[:3]))
    as_bool = c.det.predict_events([x > 0.5 for x in c.Xn[:3]])
    as_lists = c.det.predict_events([x.tolist() for x in c.Xn[:3]])
    assert [list(e) for e in as_3d] == [list(e) for e in as_list]
    assert [list(e) for e in as_lists] == [list(e) for e in as_list]
    assert len(as_bool) == 3


EDGE_CASES = [
    ("episode-shorter-than-shapelet-at-fit", _short_at_fit,
     r"shorter than the longest shapelet .* skipped: episode 12"),
    ("episode-shorter-than-shapelet-at-predict", _short_at_predict, None),
    ("label-in-every-episode", _label_everywhere,
     "'always' cannot be learned: present in every training episode"),
    ("label-in-no-usable-episode", _label_nowhere_usable,
     "'rare' cannot be learned: present in no usable training episode"),
    # the toy data hold 8 positive episodes per label: named as few
    ("constant-channel", _constant_channel, r"few positive episodes \(8\)"),
    ("all-channels-constant", _all_constant,
     "'a' cannot be learned: no candidate separates"),
    ("near-constant-channels", _near_constant, "cannot be learned"),
    ("single-episode", _single_episode, "present in every training episode"),
    ("integer-labels", _int_labels, r"converted with str\(\)"),
    ("no-learnable-label", _no_learnable_label, None),
    ("other-forms-of-y", _y_forms, r"few positive episodes \(8\)"),
    ("timedelta-datetime-offset-index", _time_index_kinds, None),
    ("3-D-bool-and-nested-list-input", _array_kinds, None),
]


@pytest.mark.parametrize("run, warns", [pytest.param(*row[1:], id=row[0])
                                        for row in EDGE_CASES])
def test_edge_cases_work(ctx, run, warns):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        run(ctx)
    messages = [str(w.message) for w in caught]
    # only UserWarnings (and subclasses) are documented; no RuntimeWarning etc.
    assert all(issubclass(w.category, UserWarning) for w in caught), messages
    if warns is None:
        assert not caught, messages
    else:
        assert any(re.search(warns, m) for m in messages), messages


# ------------------------------------------------------------- determinism


def _model(det):
    return [(lab, s.channels, s.values.tobytes(), s.delta, s.info_gain, s.quality,
             s.source_episode, s.source_start)
            for lab, s in sorted(det.shapelets_.items())]


def _events(events):
    return [list(ev) for ev in events]


@pytest.fixture(scope="module")
def kde_setup(ctx):
    params = dict(max_length=12, n_lengths=2, max_dims=2, random_state=3)
    det = WeakShapeletEventDetector(**params).fit(ctx.X, ctx.y)
    return params, det


def test_equal_random_state_gives_identical_models_and_events(ctx, kde_setup):
    params, det = kde_setup
    again = WeakShapeletEventDetector(**params).fit(ctx.X, ctx.y)
    assert _model(again) == _model(det) and len(det.classes_) == 3
    assert _events(again.predict_events(ctx.X)) == _events(det.predict_events(ctx.X))
    np.testing.assert_array_equal(again.transform(ctx.X), det.transform(ctx.X))


def test_results_do_not_depend_on_the_column_order(ctx, kde_setup):
    params, det = kde_setup
    rng = np.random.RandomState(0)
    order = list(rng.permutation(ctx.X[0].columns))
    assert order != list(ctx.X[0].columns)
    shuffled = [x[order] for x in ctx.X]
    other = WeakShapeletEventDetector(**params).fit(shuffled, ctx.y)
    assert _model(other) == _model(det)
    # the fit order is kept, as sklearn does; the model learns in sorted order
    assert list(other.feature_names_in_) == order
    expected = _events(det.predict_events(ctx.X))
    assert _events(other.predict_events(shuffled)) == expected
    # numpy columns follow the fitted column order (issue 20)
    assert _events(other.predict_events([x.to_numpy() for x in shuffled])) == \
        expected
    assert other.stream().channels_ == tuple(order)
    online = other.stream()
    streamed = online.update(shuffled[1].to_numpy()) + online.flush()
    assert sorted(e[:3] for e in streamed) == sorted(expected[1])
    # a model predicts by name, whatever order the columns come in
    assert _events(det.predict_events(shuffled)) == expected
    online = det.stream()
    streamed = online.update(shuffled[1]) + online.flush()
    assert sorted(e[:3] for e in streamed) == sorted(expected[1])


def test_numpy_and_dataframe_input_give_the_same_model(ctx, kde_setup):
    params, det = kde_setup
    numpy_det = WeakShapeletEventDetector(**params).fit(ctx.Xn, ctx.y)
    assert _model(numpy_det) == _model(det)
    assert _events(numpy_det.predict_events(ctx.Xn)) == \
        _events(det.predict_events(ctx.X))


# ------------------------------------------------------ issue 19/20 fixes


def _comma_label(c):
    det = tiny().fit(c.Xn, [s | {"wipe_start,wipe_end"} if i % 2 else s
                            for i, s in enumerate(c.weak)])
    assert "wipe_start,wipe_end" in det.classes_  # kept, but the user is told


def _spaced_label(c):
    tiny().fit(c.Xn, [s | {" wipe"} if i % 2 else s for i, s in enumerate(c.weak)])


EDGE_CASES_20 = [
    ("label-with-a-comma", _comma_label,
     r"label 'wipe_start,wipe_end' of y\[1\] \(episode 1\) contains a comma: if "
     r"it holds several labels, split it"),
    ("label-with-spaces", _spaced_label,
     r"label ' wipe' of y\[1\] .* leading or trailing spaces, so it differs "
     r"from 'wipe'"),
]


@pytest.mark.parametrize("run, warns", [pytest.param(*row[1:], id=row[0])
                                        for row in EDGE_CASES_20])
def test_suspicious_labels_warn(ctx, run, warns):
    with pytest.warns(UserWarning, match=warns):
        run(ctx)


def test_numpy_columns_follow_the_fitted_column_order(ctx):
    """Issue 20: fit on fz,fx,fy,tz,tx,ty frames, predict ``to_numpy()``."""
    order = ["fz", "fx", "fy", "tz", "tx", "ty"]
    frames = [x[order] for x in ctx.X]
    det = tiny().fit(frames, ctx.y)
    assert list(det.feature_names_in_) == order
    by_name = _events(det.predict_events(frames))
    assert sum(map(len, by_name)) > 10
    assert _events(det.predict_events([x.to_numpy() for x in frames])) == by_name
    assert _events(det.predict_events(np.stack([x.to_numpy() for x in frames]))) \
        == by_name
    np.testing.assert_array_equal(det.transform([x.to_numpy() for x in frames]),
                                  det.transform(frames))
    assert det.stream().channels_ == tuple(order)
    for i in (1, 4):
        online = det.stream()
        got = [e for row in frames[i].to_numpy() for e in online.update(row)]
        assert sorted(e[:3] for e in got + online.flush()) == sorted(by_name[i])


@pytest.mark.parametrize("metric", ["euclidean", "manhattan", "angular"])
def test_multichannel_shapelets_in_fit_order_stream_like_batch(metric):
    """Channel indices in the user's order need not increase (here (3, 0))."""
    rng = np.random.default_rng(0)
    bump = np.sin(np.linspace(0, np.pi, 10)) * 3
    names = ["fx", "fy", "fz", "tx", "ty", "tz"]
    order = ["fz", "tz", "fx", "fy", "ty", "tx"]
    X, y = [], []
    for i in range(16):
        x = rng.normal(0, 0.3, (120, 6))
        if i % 2:   # fy up and fz down together: only the pair separates
            at = rng.integers(10, 90)
            x[at:at + 10, 1] += bump
            x[at:at + 10, 2] -= bump
        else:       # the same two moves, apart
            x[rng.integers(10, 40):][:10, 1] += bump
            x[rng.integers(60, 100):][:10, 2] -= bump
        X.append(pd.DataFrame(x, columns=names, index=np.arange(120) / 25.0)[order])
        y.append({"a"} if i % 2 else set())
    det = WeakShapeletEventDetector(metric, max_length=10, n_lengths=1, max_dims=2,
                                    sigma_min=0.2, random_state=0).fit(X, y)
    shapelet = det.shapelets_["a"]
    assert shapelet.channels == ("fy", "fz") and shapelet.channel_indices == (3, 0)
    for x in X[:6]:
        batch = det.predict_events([x])[0]
        assert det.predict_events([x.to_numpy()])[0] == batch
        for chunk in (1, 7, 200):
            online, got = det.stream(), []
            values = x.to_numpy()
            for start in range(0, len(values), chunk):
                got += online.update(values[start] if chunk == 1
                                     else values[start:start + chunk])
            assert sorted(e[:3] for e in got + online.flush()) == sorted(batch)


STAMP0 = np.datetime64("2026-01-01T12:00:00", "ns")


@pytest.mark.parametrize("form", [
    "datetime64-array", "DatetimeIndex", "Timestamp-per-sample",
    "datetime64-per-sample", "datetime-per-sample", "list-of-Timestamps",
    "tz-aware-Timestamps", "timedelta64-array", "Timedelta-per-sample"])
def test_stream_datetime_timestamps_count_from_the_stream_origin(ctx, form):
    """Issue 20: datetime64 timestamps were read as seconds since 1970."""
    x = ctx.Xn[1]
    offsets = (np.arange(len(x)) * 40).astype("timedelta64[ms]")
    stamps = STAMP0 + offsets
    tz = "Europe/Berlin" if form.startswith("tz") else None
    index = (pd.TimedeltaIndex(offsets) if "elta" in form
             else pd.DatetimeIndex(stamps).tz_localize(tz))
    names = list(ctx.det.feature_names_in_)
    batch = ctx.det.predict_events([pd.DataFrame(x, index=index, columns=names)])[0]
    assert batch  # a stream read in seconds since 1970 finds none of these
    online = ctx.det.stream()
    if form.endswith("per-sample"):
        one = {"Timestamp-per-sample": lambda k: pd.Timestamp(stamps[k]),
               "datetime64-per-sample": lambda k: stamps[k],
               "datetime-per-sample": lambda k: pd.Timestamp(stamps[k])
               .to_pydatetime(),
               "Timedelta-per-sample": lambda k: pd.Timedelta(offsets[k])}[form]
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # no gap warnings
            got = [e for k in range(len(x)) for e in online.update(x[k], one(k))]
    else:
        timestamps = {"datetime64-array": stamps, "DatetimeIndex": index,
                      "list-of-Timestamps": list(index),
                      "tz-aware-Timestamps": list(index),
                      "timedelta64-array": offsets}[form]
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            got = online.update(x[:70], timestamps[:70])
            got += online.update(x[70:], timestamps[70:])
    got += online.flush()
    assert sorted((e[:3] for e in got), key=lambda e: (e[1], e[0])) == batch


def test_search_budget_warns_before_it_refuses():
    from skshapelet.learn._budget import check_search_budget, search_work

    assert search_work(6, 3, 3) == (41, 288)
    # the forward search scores every channel, then a bounded number of
    # extensions per label and stage
    assert search_work(24, 3, 3, "forward", n_labels=10) == (384, 2772)
    assert search_work(6, 3, 3, "forward", n_labels=10) == (41, 288)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_search_budget(6, 3, 3)         # the thesis set-up
        check_search_budget(13, 3, 3)        # raw channels with pose columns
        check_search_budget(8, 8, 3)         # 255 subsets
        check_search_budget(100, 3, 3, "forward", n_labels=10)
    with pytest.warns(UserWarning, match=r"max_dims=12 with 12 channels means up "
                      r"to 4,095 channel subsets, 256x .* may take long; use "
                      r"channel_search='forward'"):
        check_search_budget(12, 12, 3)
    with pytest.raises(ValueError, match="65,535 channel subsets"):
        check_search_budget(16, 16, 3)
    with pytest.raises(ValueError, match="max_dims=20 with 20 channels"):
        check_search_budget(20, 20, 1)
    with pytest.raises(ValueError, match="lower max_dims or give fewer channels"):
        check_search_budget(60, 60, 3, "forward", n_labels=10)


def test_event_timestamps_restore_absolute_times(ctx):
    from skshapelet.core._data import check_collection, event_timestamps

    names = list(ctx.det.feature_names_in_)
    start = pd.Timestamp("2026-03-01 08:30", tz="UTC")
    dated = [pd.DataFrame(x, columns=names, index=start + pd.to_timedelta(
        np.arange(len(x)) / 25.0, unit="s")) for x in ctx.Xn[:2]]
    assert check_collection(dated).origins == (start, start)
    assert check_collection(ctx.Xn[:2]).origins is None
    y_pred = ctx.det.predict_events(dated)
    stamped = event_timestamps(y_pred, dated)
    assert [len(e) for e in stamped] == [len(e) for e in y_pred]
    for ev, mapped in zip(y_pred, stamped):
        for (label, t, d), (label2, when, d2) in zip(ev, mapped):
            assert (label2, d2) == (label, d) and when.tz is not None
            assert abs((when - start).total_seconds() - t) < 1e-6
    # other time axes stay as they are; timedeltas become Timedeltas
    offset = [x.set_axis(x.index + 1000.0) for x in ctx.X[:2]]
    events = ctx.det.predict_events(offset)
    assert event_timestamps(events, offset) == [list(e) for e in events]
    spans = [x.set_axis(pd.to_timedelta(x.index, unit="s")) for x in ctx.X[:2]]
    assert all(isinstance(e[1], pd.Timedelta) for ev in
               event_timestamps(ctx.det.predict_events(spans), spans) for e in ev)
    events = ctx.det.predict_events(np.stack(ctx.Xn[:2]))
    assert event_timestamps(events, np.stack(ctx.Xn[:2])) == [list(e)
                                                              for e in events]
    with pytest.raises(ValueError, match="events hold 1 episode"):
        event_timestamps(events[:1], ctx.Xn[:2])
    with pytest.raises(TypeError, match=r"events\[0\] holds 'bump'"):
        event_timestamps([["bump"]], ctx.Xn[:1])


def test_datetime_index_times_equal_numpy_times_exactly(ctx):
    """Nanoseconds / 1e9 once: a 25 Hz DatetimeIndex gives np.arange(n) / 25."""
    numpy_events = _events(ctx.det.predict_events(ctx.Xn[:4]))
    for tz in (None, "UTC", "Europe/Berlin"):
        dated = [clock(x, tz) for x in ctx.X[:4]]
        assert _events(ctx.det.predict_events(dated)) == numpy_events
        spans = [x.set_axis(pd.to_timedelta(np.arange(len(x)) * 40, unit="ms"))
                 for x in ctx.X[:4]]
        assert _events(ctx.det.predict_events(spans)) == numpy_events


def test_masked_and_object_input(ctx):
    """Masked samples are missing samples; object columns of numbers are numbers."""
    as_object = [x.astype(object) for x in ctx.X[:3]]
    assert _events(ctx.det.predict_events(as_object)) == \
        _events(ctx.det.predict_events(ctx.X[:3]))
    x = ctx.Xn[1]
    masked = np.ma.array(x, mask=np.zeros_like(x, dtype=bool))
    masked.mask[60, 2] = True
    online = ctx.det.stream()
    with pytest.warns(UserWarning, match="1 sample"):
        got = online.update(masked) + online.flush()
    online = ctx.det.stream()
    with pytest.warns(UserWarning, match="1 sample"):
        expected = online.update(np.where(masked.mask, np.nan, x)) + online.flush()
    assert got == expected


def test_event_rows_of_object_arrays_are_events(ctx):
    """``np.array(events, dtype=object)`` per episode is the timed form too."""
    y_pred = ctx.det.predict_events(ctx.Xn)
    as_arrays = [np.array(ev, dtype=object) for ev in y_pred]
    assert event_precision_recall_fscore(ctx.y, as_arrays, average="macro") == \
        event_precision_recall_fscore(ctx.y, y_pred, average="macro")
    det = tiny().fit(ctx.Xn, [np.array(ev, dtype=object) for ev in ctx.y])
    assert _model(det) == _model(ctx.det)


# ------------------------------------------------- the reliability page
# docs/reliability.md states how many bad-input cases these tables hold; the
# test below recounts them, and ``python -m tests.test_validation`` prints the
# table to paste when rows are added.

AREAS = {
    "the collection X (fit)": ["fit_X"],
    "the labels y": ["fit_y", "fit_y_frames"],
    "detector parameters": ["fit_params", "fit_wide"],
    "predict, transform, score, unfitted models": [
        "predict_events", "predict", "predict_labels", "transform", "score_X",
        "score_y", "unfitted"],
    "streaming (update, timestamps, stream options)": [
        "update", "update_ts", "update_after", "stream_kwargs"],
    "transformers (NpNormalizer, GravityCompensator, TaskFrameTransformer, "
    "Downsampler)": ["normalizer", "compensator_fit", "compensator_transform",
                     "task_frame", "downsampler"],
    "metrics and scorers": ["metric", "scorer"],
    "file readers and data loaders": ["reader", "loader"],
}


def case_counts():
    """``{area: count}`` of BAD_INPUT rows, plus the CLI rows, and the total."""
    by_entry = {}
    for row in BAD_INPUT:
        name = row.values[0].__name__
        by_entry[name] = by_entry.get(name, 0) + 1
    known = {e for entries in AREAS.values() for e in entries}
    assert set(by_entry) <= known, set(by_entry) - known  # new entry: map it
    counts = {area: sum(by_entry.get(e, 0) for e in entries)
              for area, entries in AREAS.items()}
    from tests.test_cli import CLI_CASES

    counts["command line (exit code and message)"] = len(CLI_CASES)
    return counts, sum(counts.values())


def case_table():
    counts, total = case_counts()
    lines = ["| input area | bad-input cases |", "|---|---|"]
    lines += [f"| {area} | {n} |" for area, n in counts.items()]
    lines.append(f"| **total** | **{total}** |")
    return "\n".join(lines)


def test_reliability_page_states_the_case_counts():
    from pathlib import Path

    page = (Path(__file__).resolve().parent.parent / "docs" / "reliability.md"
            ).read_text()
    _, total = case_counts()
    assert case_table() in page, "update the table of docs/reliability.md:\n" + \
        case_table()
    assert f"**{total} bad-input cases**" in page
    assert f"{len(EDGE_CASES) + len(EDGE_CASES_20)} edge cases" in page


if __name__ == "__main__":
    print(case_table())
    print(f"edge cases: {len(EDGE_CASES) + len(EDGE_CASES_20)}")
