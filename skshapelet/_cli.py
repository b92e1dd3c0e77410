"""The ``skshapelet`` command line: demo, fit, detect, evaluate, replay."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

__all__ = ["main"]


def _parse_params(items):
    params = {}
    for item in items or []:
        if "=" not in item:
            raise SystemExit(f"--param expects key=value, got {item!r}")
        key, value = item.split("=", 1)
        try:
            params[key] = json.loads(value)
        except json.JSONDecodeError:
            params[key] = value
    return params


def _read_episode(path):
    from . import io

    path = Path(path)
    if path.suffix in (".parquet", ".pq"):
        return io.read_parquet(path)
    if path.suffix == ".csv" or path.name.endswith(".csv.gz"):
        return io.read_csv(path)
    raise SystemExit(f"{path}: unsupported episode file (use .csv, .csv.gz or "
                     ".parquet; ROS bags go through 'skshapelet replay')")


def _episode_name(path):
    name = Path(path).name
    for suffix in (".csv.gz", ".csv", ".parquet", ".pq"):
        if name.endswith(suffix):
            return name[: -len(suffix)]
    return name


def _read_labels(path, names):
    """Labels file: CSV with columns episode, label and optionally time."""
    import pandas as pd

    table = pd.read_csv(path, dtype={"episode": str, "label": str})
    missing = {"episode", "label"} - set(table.columns)
    if missing:
        raise SystemExit(f"{path}: the labels file needs columns 'episode' and "
                         f"'label' (and optionally 'time'); missing {sorted(missing)}")
    timed = "time" in table.columns
    unknown = sorted(set(table["episode"].astype(str)) - set(names))
    if unknown:
        raise SystemExit(f"{path}: labels for unknown episodes {unknown[:5]}")
    empty = table["label"].isna() | (table["label"].astype(str).str.strip() == "")
    if empty.any():
        row = int(np.flatnonzero(empty.to_numpy())[0])
        raise ValueError(f"{path}: row {row + 2} has an empty label")
    if timed:
        times = pd.to_numeric(table["time"], errors="coerce")
        bad = times.isna() | ~np.isfinite(times.to_numpy(dtype=float, na_value=np.nan))
        if bad.any():
            row = int(np.flatnonzero(bad.to_numpy())[0])
            raise ValueError(f"{path}: row {row + 2} has a time that is not a "
                             f"finite number: {table['time'].iloc[row]!r}")
        table = table.assign(time=times)
    y = []
    for name in names:
        rows = table[table["episode"].astype(str) == name]
        if timed:
            y.append([(str(r.label), float(r.time)) for r in rows.itertuples()])
        else:
            y.append({str(v) for v in rows["label"]})
    return y


def _load_model(path):
    """Load a joblib model file with a clear error when it holds no model."""
    import joblib

    try:
        model = joblib.load(path)
    except FileNotFoundError:
        raise
    except Exception as exc:  # unpickling errors of every kind
        raise ValueError(f"{path} is not a model file saved with joblib.dump "
                         f"({type(exc).__name__}: {exc})") from None
    if not hasattr(model, "predict_events") and not hasattr(model, "predict"):
        raise ValueError(f"{path} holds a {type(model).__name__}, not a model: "
                         "skshapelet needs a fitted WeakShapeletEventDetector or a "
                         "Pipeline ending in one")
    return model


def _cmd_demo(args):
    from ._demo import run_demo

    run_demo(n_episodes=args.n_episodes, n_splits=args.folds,
             raw_pipeline=not args.no_raw, plots=args.plots, n_jobs=args.n_jobs,
             random_state=args.random_state)
    return 0


def _cmd_fit(args):
    import joblib

    from ._detector import WeakShapeletEventDetector

    X = [_read_episode(p) for p in args.episodes]
    y = _read_labels(args.labels, [_episode_name(p) for p in args.episodes])
    det = WeakShapeletEventDetector(**_parse_params(args.param)).fit(X, y)
    joblib.dump(det, args.output)
    print(f"learned {len(det.classes_)} shapelets "
          f"({', '.join(det.classes_)}) from {len(X)} episodes; saved to "
          f"{args.output}")
    return 0


def _cmd_detect(args):
    model = _load_model(args.model)
    for path in args.files:
        events = model.predict([_read_episode(path)])[0]
        for event in events:
            print(f"{path}\t{event[0]}\t{event[1]:.3f}")
    return 0


def _cmd_evaluate(args):
    from ._data import check_collection, check_labels
    from .metrics import event_report

    model = _load_model(args.model)
    X = [_read_episode(p) for p in args.files]
    y = _read_labels(args.labels, [_episode_name(p) for p in args.files])
    check_labels(y, len(X), require_times=True, collection=check_collection(X))
    print(event_report(y, list(model.predict(X)), dt_max=args.dt_max))
    return 0


def _cmd_replay(args):
    from ._replay import replay

    model = _load_model(args.model)
    replay(model, args.recording, topic=args.topic, realtime=args.realtime,
           chunk_size=args.chunk_size)
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``skshapelet`` command."""
    parser = argparse.ArgumentParser(
        prog="skshapelet",
        description="Learn and detect contact events in force/torque streams.")
    sub = parser.add_subparsers(dest="command", required=True)

    demo = sub.add_parser("demo", help="the main job on the embedded simulated "
                          "wiping data: simulate, 10-fold CV, per-label report")
    demo.add_argument("--n-episodes", type=int, default=520)
    demo.add_argument("--folds", type=int, default=10)
    demo.add_argument("--no-raw", action="store_true",
                      help="skip the raw-sensor pipeline run")
    demo.add_argument("--plots", metavar="DIR", help="save figures into DIR")
    demo.add_argument("--n-jobs", type=int, default=None)
    demo.add_argument("--random-state", type=int, default=0)
    demo.set_defaults(func=_cmd_demo)

    fit = sub.add_parser("fit", help="learn shapelets from episode files")
    fit.add_argument("episodes", nargs="+", help="CSV/Parquet episode files")
    fit.add_argument("--labels", required=True,
                     help="CSV with columns episode,label[,time]")
    fit.add_argument("-o", "--output", required=True, help="model file (joblib)")
    fit.add_argument("--param", action="append", metavar="KEY=VALUE",
                     help="detector parameter, e.g. threshold=0.2")
    fit.set_defaults(func=_cmd_fit)

    detect = sub.add_parser("detect", help="detect events offline")
    detect.add_argument("model")
    detect.add_argument("files", nargs="+")
    detect.set_defaults(func=_cmd_detect)

    evaluate = sub.add_parser("evaluate", help="event report against labels")
    evaluate.add_argument("model")
    evaluate.add_argument("files", nargs="+")
    evaluate.add_argument("--labels", required=True,
                          help="CSV with columns episode,label,time")
    evaluate.add_argument("--dt-max", type=float, default=2.0)
    evaluate.set_defaults(func=_cmd_evaluate)

    replay = sub.add_parser("replay", help="stream a recording through a model")
    replay.add_argument("model")
    replay.add_argument("recording", help="CSV/Parquet episode or ROS bag")
    replay.add_argument("--topic", default=None)
    replay.add_argument("--realtime", action="store_true")
    replay.add_argument("--chunk-size", type=int, default=1)
    replay.set_defaults(func=_cmd_replay)
    return parser


def main(argv=None) -> int:
    """Entry point of the ``skshapelet`` console script."""
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except (ValueError, TypeError, FileNotFoundError, ImportError) as exc:
        print(f"skshapelet {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
