"""Fingerprint of fitted models, to check that a refactoring changes no model.

Fits :class:`~skshapelet.WeakShapeletEventDetector` for every metric x threshold
method (euclidean / manhattan / angular x ``"kde"`` / ``"max_ig"`` / 0.2) on two
reduced data sets:

- ``wiping``: ``make_wiping_episodes(160, raw=False, random_state=0)``;
- ``hiro``: the crops of the first ``--trials`` trials (default 20) of the HIRO snap
  assembly data, resampled to 25 Hz with the project's ``Downsampler``.

For every fitted model it records, per label, the shapelet's values (the SHA-256 of
their float64 bytes and the values themselves as ``float.hex``), channels, delta
(``float.hex``), information gain, quality and source episode/offset, plus
``n_candidates_`` and the alternatives. This is the *model* fingerprint, compared
bit for bit. It also records the events predicted on the training episodes (times
and distances as ``float.hex``), compared separately (``--compare`` reports how
many differ and by how much), since detection arithmetic may change in the last
bits without changing any model.

Run on two checkouts and compare::

    python benchmarks/check_models.py --output /tmp/base.json      # base commit
    python benchmarks/check_models.py --output /tmp/branch.json    # this branch
    python benchmarks/check_models.py --compare /tmp/base.json /tmp/branch.json

The fit paths beyond the thesis (``selection="gain"``, ``suppression_window=
"auto"``, ``use_event_times`` with the times of every fourth episode,
``max_shapelets_per_label=2``) are fitted on the first 80 simulated episodes
(``wiping-paths``); ``max_shapelets_per_label=2`` also on an event of two
families (``make_contact_episodes(70, kinds=("two_families", "double"))``,
``contacts-paths``), where a second shapelet is kept.

``--quick`` fits only the euclidean/0.2 model on each data set (a smoke run).
``DIR`` of ``--data`` defaults to ``$SKSHAPELET_HIRO_DIR`` or
``../shared/data/hiro_snap_assembly`` relative to the repository.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
# the checkout this script belongs to, not an installed copy
sys.path.insert(0, str(REPO))
METRICS = ("euclidean", "manhattan", "angular")
THRESHOLDS = ("kde", "max_ig", 0.2)
#: the fit paths beyond the thesis, checked on ``wiping-paths``
FIT_PATHS = {
    "gain": dict(selection="gain"),
    "auto-window": dict(suppression_window="auto"),
    "event-times": dict(use_event_times=True),
    "event-times/max_ig": dict(use_event_times=True, threshold="max_ig",
                               suppression_window="auto"),
    "two-shapelets": dict(max_shapelets_per_label=2),
    "two-shapelets/event-times": dict(max_shapelets_per_label=2,
                                      use_event_times=True, threshold=0.2),
}


def _hex(x) -> str:
    return float(x).hex()


def shapelet_record(s) -> dict:
    values = np.ascontiguousarray(s.values, dtype=np.float64)
    return {
        "length": int(values.shape[0]),
        "channels": list(s.channels),
        "values_sha256": hashlib.sha256(values.tobytes()).hexdigest(),
        "values": [[_hex(v) for v in row] for row in values],
        "delta": _hex(s.delta),
        "info_gain": _hex(s.info_gain),
        "quality": _hex(s.quality),
        "source_episode": int(s.source_episode),
        "source_start": int(s.source_start),
    }


def alternative_record(a) -> dict:
    """An entry of ``alternatives_``: the shapelet and how it was compared."""
    out = {"shapelet": shapelet_record(a["shapelet"])}
    out.update({k: (_hex(v) if isinstance(v, float) else v)
                for k, v in a.items() if k != "shapelet"})
    return out


def model_record(det) -> dict:
    return {
        "shapelets": {lab: shapelet_record(s) for lab, s in det.shapelets_.items()},
        "alternatives": {lab: [alternative_record(a) for a in alts]
                         for lab, alts in getattr(det, "alternatives_", {}).items()},
        # further shapelets of a label (max_shapelets_per_label > 1), if any
        "extra_shapelets": {lab: [shapelet_record(s) for s in extra[1:]]
                            for lab, extra in getattr(
                                det, "shapelets_per_label_", {}).items()
                            if len(extra) > 1},
        "n_candidates": {k: int(v) for k, v in det.n_candidates_.items()},
        "sigma_min": [_hex(v) for v in det.sigma_min_],
        "selection_report": _plain(getattr(det, "selection_report_", {})),
    }


def _plain(x):
    """A JSON form of a nested report, floats as ``float.hex``."""
    if isinstance(x, dict):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, (float, np.floating)):
        return _hex(x)
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    return str(x)


def events_record(pred) -> list:
    return [[[str(e[0]), _hex(e[1])] + [_hex(v) for v in e[2:]] for e in episode]
            for episode in pred]


def load_sets(trials: int, data: Path | None):
    from skshapelet import Downsampler
    from skshapelet.datasets import (
        load_hiro_snap_assembly,
        make_contact_episodes,
        make_wiping_episodes,
    )

    X, y = make_wiping_episodes(160, raw=False, random_state=0)
    sets = {"wiping": (X, [{lab for lab, _ in ev} for ev in y])}
    # the fit paths beyond the thesis, on the first 80 episodes: every fourth
    # one keeps its event times (partial supervision)
    timed = [list(ev) if i % 4 == 0 else {lab for lab, _ in ev}
             for i, ev in enumerate(y[:80])]
    sets["wiping-paths"] = (X[:80], timed)
    # an event of two families, which a second shapelet covers
    Xc, yc = make_contact_episodes(70, kinds=("two_families", "double"),
                                   p_event=0.5, random_state=0)
    sets["contacts-paths"] = (Xc, [list(ev) if i % 4 == 0 else
                                   {lab for lab, _ in ev}
                                   for i, ev in enumerate(yc)])
    # a worktree of the repository sits one level deeper than its main checkout
    default = next((d / "shared" / "data" / "hiro_snap_assembly"
                    for d in REPO.parents[:2]
                    if (d / "shared" / "data" / "hiro_snap_assembly").exists()),
                   REPO.parent / "shared" / "data" / "hiro_snap_assembly")
    folder = data or Path(os.environ.get("SKSHAPELET_HIRO_DIR") or default)
    if folder.exists():
        bunch = load_hiro_snap_assembly(folder)
        groups = np.asarray(bunch.groups)
        keep = np.flatnonzero(np.isin(groups, sorted(set(groups))[:trials]))
        Xh = Downsampler(target_rate=25.0).fit_transform([bunch.X[i] for i in keep])
        yh = [{lab for lab, *_ in bunch.y[i]} for i in keep]
        sets["hiro"] = (Xh, yh)
    else:
        print(f"HIRO data not found at {folder}: only the simulator is checked",
              file=sys.stderr)
    return sets


def fingerprint(args) -> dict:
    import warnings

    import skshapelet
    from skshapelet import WeakShapeletEventDetector

    out = {"skshapelet": skshapelet.__version__, "package": skshapelet.__file__,
           "models": {}, "events": {}, "fit_seconds": {}}
    configs = ([("euclidean", 0.2)] if args.quick
               else [(m, t) for m in METRICS for t in THRESHOLDS])
    for name, (X, y) in load_sets(args.trials, args.data).items():
        if args.sets and name not in args.sets:
            continue
        runs = ([(f"{name}/{m}/{t}", dict(metric=m, threshold=t))
                 for m, t in configs] if not name.endswith("-paths") else
                [(f"{name}/{k}", kw) for k, kw in FIT_PATHS.items()
                 if name == "wiping-paths" or "two-shapelets" in k])
        for key, params in runs:
            det = WeakShapeletEventDetector(random_state=0, **params)
            start = time.perf_counter()
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                det.fit(X, y)
            out["fit_seconds"][key] = round(time.perf_counter() - start, 2)
            out["models"][key] = model_record(det)
            out["events"][key] = events_record(det.predict_events(X))
            print(f"{key}: {len(det.shapelets_)} shapelets, fit "
                  f"{out['fit_seconds'][key]} s", flush=True)
    return out


def compare(a_path: str, b_path: str) -> int:
    a = json.loads(Path(a_path).read_text())
    b = json.loads(Path(b_path).read_text())
    status = 0
    for key in sorted(set(a["models"]) | set(b["models"])):
        if key not in a["models"] or key not in b["models"]:
            print(f"{key:32s} only in {'B' if key not in a['models'] else 'A'}")
            status = 1
            continue
        same = a["models"].get(key) == b["models"].get(key)
        ev_a, ev_b = a["events"].get(key), b["events"].get(key)
        n_ev = sum(len(e) for e in ev_a or [])
        if ev_a == ev_b:
            ev = f"events identical ({n_ev})"
        elif [len(e) for e in ev_a] != [
                len(e) for e in ev_b] or any(
                [x[0] for x in ea] != [x[0] for x in eb]
                for ea, eb in zip(ev_a, ev_b)):
            ev = "EVENTS DIFFER (labels or counts)"
            status = 1
        else:
            worst = max((abs(float.fromhex(u) - float.fromhex(v))
                         for ea, eb in zip(ev_a, ev_b) for xa, xb in zip(ea, eb)
                         for u, v in zip(xa[1:], xb[1:])), default=0.0)
            ev = f"events: same labels and counts, max |diff| {worst:.3g}"
        print(f"{key:32s} model {'identical' if same else 'DIFFERS'}; {ev}")
        status |= 0 if same else 1
    print("all models identical" if status == 0 else "DIFFERENCES FOUND")
    return status


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", default=None, help="JSON file to write")
    parser.add_argument("--trials", type=int, default=20,
                        help="HIRO trials to use (8 crops each)")
    parser.add_argument("--data", type=Path, default=None, help="HIRO data folder")
    parser.add_argument("--quick", action="store_true",
                        help="only euclidean / 0.2 on each data set")
    parser.add_argument("--sets", nargs="+", default=None,
                        help="fit only these data sets (wiping, wiping-paths, "
                             "contacts-paths, hiro)")
    parser.add_argument("--compare", nargs=2, metavar=("A", "B"),
                        help="compare two fingerprint files and exit")
    args = parser.parse_args(argv)
    if args.compare:
        return compare(*args.compare)
    result = fingerprint(args)
    path = Path(args.output or REPO / "benchmarks" / "results" / "check_models.json")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(result, indent=1) + "\n")
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
