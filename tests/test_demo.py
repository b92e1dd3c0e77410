import io

import numpy as np
import pandas as pd

from skshapelet import WeakShapeletEventDetector
from skshapelet._demo import run_demo, shapelet_origins
from skshapelet.datasets import make_wiping_episodes


def test_run_demo_prints_both_reports_and_the_shapelet_origins():
    out = io.StringIO()
    reports = run_demo(n_episodes=40, n_splits=2, raw_pipeline=False, out=out)
    text = out.getvalue()
    assert "2-fold CV, thesis best configuration" in text
    assert "2-fold CV, default configuration" in text
    assert "where the default configuration's shapelets come from" in text
    origins = reports["origins"]
    assert set(origins.columns) == {"channels", "length", "source_episode",
                                    "source_time", "nearest_event", "offset_s"}
    for title in list(reports)[:2]:
        assert reports[title].iloc[-1]["F1"] > 0.3


def test_shapelet_origins_finds_the_source_event():
    X, y = make_wiping_episodes(60, raw=False, random_state=1)
    det = WeakShapeletEventDetector(random_state=0, threshold=0.2).fit(X, y)
    origins = shapelet_origins(det, X, y)
    assert list(origins.index) == list(det.classes_)
    for lab, row in origins.iterrows():
        s = det.shapelets_[lab]
        assert row["source_episode"] == s.source_episode
        assert row["length"] == s.length
        assert np.isclose(row["source_time"], s.source_time)
        events = y[s.source_episode] + X[s.source_episode].attrs["unlabelled_events"]
        best = min(abs(t - s.source_time) for _, t in events)
        assert np.isclose(abs(row["offset_s"]), best)
    # most shapelets are cut right at an event of their own label
    own = (origins["nearest_event"] == origins.index) & (origins["offset_s"].abs() < 1)
    assert own.mean() >= 0.7
    # numpy episodes carry no unlabelled events: only the timed ones count
    arrays = [x.to_numpy() for x in X]
    det_np = WeakShapeletEventDetector(random_state=0, threshold=0.2).fit(arrays, y)
    assert isinstance(shapelet_origins(det_np, arrays, y), pd.DataFrame)
