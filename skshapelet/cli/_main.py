"""The ``skshapelet`` command line: demo, cut, fit, detect, evaluate, replay, plot.

Exit codes: 0 success, 1 bad input (a file that cannot be read or holds wrong
data, a model file that is not a safe skshapelet model, labels that do not
fit), 2 usage (unknown or invalid options and parameters). Errors are one
line on stderr naming the file; no traceback. ``docs/cli.md`` documents every
command.
"""

from __future__ import annotations

import argparse
import inspect
import json
import os
import re
import sys
import warnings
from pathlib import Path

__all__ = ["main", "build_parser", "EXIT_OK", "EXIT_INPUT", "EXIT_USAGE"]

EXIT_OK, EXIT_INPUT, EXIT_USAGE = 0, 1, 2

#: ASCII column names of the evaluate CSV and JSON (the text report keeps the
#: thesis's symbols): mean and standard deviation of the detection time minus
#: the labelled time, in seconds.
ASCII_COLUMNS = {"μtd [s]": "mu_td_s", "σtd": "sigma_td_s",
                 "latency [s]": "latency_s", "p95 latency": "p95_latency_s"}

_PICKLE_HELP = ("accept a joblib/pickle model file. Loading a pickle RUNS ANY CODE "
                "it contains: only for files you made or trust. Without this flag "
                "only .skshapelet and .skops files load")


class UsageError(Exception):
    """A command-line option or parameter is wrong (exit code 2)."""


# ------------------------------------------------------------------ helpers


class _Names:
    """Replace ``episode <i>`` in messages by the i-th file's path."""

    def __init__(self, paths=()):
        self.paths = [str(p) for p in paths]

    def __call__(self, message: str) -> str:
        def sub(match):
            i = int(match.group(1))
            return self.paths[i] if 0 <= i < len(self.paths) else match.group(0)

        message = re.sub(r"\by\[(\d+)\] \(episode \1\)",
                         lambda m: f"the labels of {sub(m)}", message)
        return re.sub(r"\bepisode (\d+)\b", sub, message)


def _value(text: str):
    """Read a --param value.

    JSON (numbers, lists, true/false/null), None/True/False, else the string.
    """
    if text in ("None", "True", "False"):
        return {"None": None, "True": True, "False": False}[text]
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        return text


def _positive(kind):
    """An argparse type: a positive ``kind`` (float or int)."""

    def parse(text):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected a positive {'number' if kind is float else 'integer'}, "
                f"got {text!r}") from None
        if not value > 0 or value != value or value == float("inf"):
            raise argparse.ArgumentTypeError(f"must be positive and finite, got "
                                             f"{text!r}")
        return value

    return parse


def _names(text: str) -> list[str]:
    """An argparse type: comma-separated column names."""
    names = [c.strip() for c in text.split(",")]
    if not all(names):
        raise argparse.ArgumentTypeError(f"expected comma-separated column names, "
                                         f"e.g. fx,fy,fz,tx,ty,tz, got {text!r}")
    return names


def _note(command: str, text: str) -> None:
    """A line on stderr for the user (not a warning, not an error)."""
    print(f"skshapelet {command}: {text}", file=sys.stderr, flush=True)


def _parse_params(items) -> dict:
    params = {}
    for item in items or []:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise UsageError(f"--param expects NAME=VALUE, got {item!r}")
        params[key.strip()] = _value(value.strip())
    return params


def _read_params(args) -> dict:
    """Keyword arguments of io.read_episode from the reading options."""
    if args.sampling_rate is not None and args.time_column is not None:
        raise UsageError("give either --time-column (files with a time column) or "
                         "--sampling-rate (files without one), not both")
    time_column = None if args.sampling_rate is not None else (
        args.time_column or "time")
    return dict(time_column=time_column, time_unit=args.time_unit,
                sampling_rate=args.sampling_rate, time_source=args.time_source)


def _collect(sources, exclude=None) -> tuple[list[Path], list[str]]:
    """Episode paths from files and folders (a folder: its episode files), names."""
    from ..io._folders import _check_names, episode_paths

    paths = episode_paths(sources, skip=exclude)
    return paths, _check_names(paths)


def _read_all(paths, args, channels=None):
    """Read and check every episode before anything is computed or printed.

    With ``channels``, every file must have them and only they are kept.
    """
    from .. import io
    from ..core._progress import Progress

    read = _read_params(args)
    frames = []
    with Progress(len(paths), f"skshapelet {args.command}: reading", unit="files",
                  enabled=bool(getattr(args, "verbose", 0)) and len(paths) > 1,
                  bar="plain", min_interval=2.0) as progress:
        for p in paths:
            frames.append(io.read_episode(p, topic=args.topic, **read))
            progress.update()
    if channels is not None:
        for path, frame in zip(paths, frames):
            missing = [c for c in channels if c not in frame.columns]
            if missing:
                who = "--channels names" if args.command == "fit" else \
                    "the model needs channels"
                raise ValueError(f"{path}: {who} {channels}, the file has "
                                 f"{[str(c) for c in frame.columns]} (missing "
                                 f"{missing})")
        frames = [f[channels] for f in frames]
    return frames


def _load(args):
    from ..core._persistence import load_model

    return load_model(args.model, trust_pickle=args.trust_pickle)


def _channels(model) -> list[str]:
    names = getattr(model, "feature_names_in_", None)
    if names is None:
        raise ValueError(f"{type(model).__name__} is not a fitted skshapelet model")
    return [str(c) for c in names]


def _validate(estimator) -> None:
    """Check an estimator's parameters now (sklearn's own validation)."""
    from ..core._compat import InvalidParameterError, validate_params

    steps = getattr(estimator, "steps", None)
    for est in [s for _, s in steps] if steps else [estimator]:
        try:
            validate_params(est)
        except InvalidParameterError as exc:
            raise UsageError(str(exc)) from None


def _causal_supported() -> bool:
    from ..preprocessing._transformers import Downsampler

    return "causal" in inspect.signature(Downsampler).parameters


def _build_model(args):
    """The detector, or the raw chain ending in it, from the fit options."""
    from ..detect._detector import WeakShapeletEventDetector
    from ..pipeline import make_event_pipeline
    from ..preprocessing._transformers import (
        Downsampler,
        GravityCompensator,
        TaskFrameTransformer,
    )

    params = _parse_params(args.param)
    own = {k: v for k, v in params.items() if "__" not in k}
    nested = {k: v for k, v in params.items() if "__" in k}
    if args.channels is not None:
        if "channels" in own:
            raise UsageError("give the channels with --channels or with --param "
                             "channels=..., not both")
        own["channels"] = args.channels
    if args.verbose and "verbose" not in own:
        own["verbose"] = 1 if args.verbose == 1 else 10
    try:
        detector = WeakShapeletEventDetector(**own)
    except TypeError as exc:
        raise UsageError(f"--param: {exc}") from None
    steps = []
    if args.raw:
        if (args.mass is None) != (args.center_of_mass is None):
            raise UsageError("give --mass and --center-of-mass together (a known "
                             "payload), or neither (calibrate it from the data)")
        steps.append(GravityCompensator(
            mass=args.mass,
            center_of_mass=None if args.center_of_mass is None
            else list(args.center_of_mass),
            calibration_duration=args.calibration_duration))
        steps.append(TaskFrameTransformer(direction=args.direction))
    elif args.mass is not None or args.center_of_mass is not None:
        raise UsageError("--mass and --center-of-mass belong to the raw chain: add "
                         "--raw")
    elif args.direction != "auto":
        raise UsageError("--direction belongs to the raw chain: add --raw")
    rate = args.downsample if args.downsample is not None else (
        25.0 if args.raw else None)
    if rate is not None:
        kwargs = {}
        if args.causal:
            if not _causal_supported():
                raise UsageError("--causal: this skshapelet's Downsampler has no "
                                 "causal option")
            kwargs["causal"] = True
        steps.append(Downsampler(target_rate=rate, **kwargs))
    elif args.causal:
        raise UsageError("--causal applies to the Downsampler: add --raw or "
                         "--downsample HZ")
    model = make_event_pipeline(*steps, detector) if steps else detector
    if nested:
        if not steps:
            raise UsageError(f"--param {next(iter(nested))}=...: step parameters "
                             "(STEP__NAME) need a pipeline (--raw or --downsample)")
        try:
            model.set_params(**nested)
        except ValueError as exc:
            raise UsageError(f"--param: {exc}; the steps are "
                             f"{[name for name, _ in model.steps]}") from None
    _validate(model)
    return model


def _final(model):
    return model.steps[-1][1] if hasattr(model, "steps") else model


def _summary(model) -> str:
    labels = list(_final(model).classes_)
    return f"{len(labels)} shapelets ({', '.join(labels)})"


def _with_euler(model, columns, args):
    """The raw chain with EulerToQuaternion first when the pose is roll/pitch/yaw."""
    from ..core._config import POS_CHANNELS
    from ..pipeline import EventPipeline
    from ..preprocessing._orientation import EulerToQuaternion, has_euler_pose

    if not isinstance(model, EventPipeline) or not has_euler_pose(columns):
        return model
    columns = [str(c) for c in columns]
    position = (("x", "y", "z") if all(c in columns for c in "xyz")
                and not any(c in columns for c in POS_CHANNELS) else None)
    step = EulerToQuaternion(seq=args.euler_seq, degrees=args.degrees,
                             position=position)
    _note("fit", f"the pose is roll/pitch/yaw: the chain starts with "
                 f"EulerToQuaternion(seq={args.euler_seq!r}, degrees={args.degrees}"
                 + (", position x y z -> px py pz" if position else "") + ")")
    return EventPipeline([("eulertoquaternion", step), *model.steps])


def _check_useful(model, y, episode_names, labels_path) -> None:
    """Refuse a model without shapelets, saying why (nothing is saved)."""
    import pandas as pd

    det = None if model is None else _final(model)
    if det is not None and len(det.classes_):
        return
    given = sorted({lab for entry in y for lab in
                    (entry if isinstance(entry, set) else [e[0] for e in entry])})
    if not given:
        try:
            listed = pd.read_csv(labels_path, dtype=str,
                                 keep_default_na=False)["episode"].str.strip()
        except (KeyError, ValueError, OSError):
            listed = pd.Series([], dtype=str)
        listed = list(dict.fromkeys(listed))
        from .. import io

        stripped = {io.episode_name(Path(n)) for n in listed}
        why = (f"none of the {len(episode_names)} episodes has a label in "
               f"{labels_path}")
        if stripped & set(episode_names):
            example = next(n for n in listed
                           if io.episode_name(Path(n)) in episode_names)
            why += (": the labels file names episodes with a file suffix (e.g. "
                    f"{example!r}); name them by file name without suffix (e.g. "
                    f"{io.episode_name(Path(example))!r})")
        elif listed:
            why += (f": it lists episodes {listed[:3]}"
                    f"{' ...' if len(listed) > 3 else ''}, the given episodes "
                    f"are {episode_names[:3]}{' ...' if len(episode_names) > 3 else ''}"
                    " (an episode is named by its file name without suffix)")
        else:
            why += " (the file lists no events)"
        raise ValueError(f"learned 0 shapelets, nothing saved: {why}")
    skipped = getattr(det, "skipped_labels_", {}) or {}
    reasons = "; ".join(f"{lab}: {why}" for lab, why in skipped.items())
    raise ValueError("learned 0 shapelets, nothing saved: no label could be "
                     f"learned from the {len(episode_names)} episodes"
                     + (f" ({reasons})" if reasons else "")
                     + "; more episodes with and without each label help")


def _stream_problem(model) -> str | None:
    """Why a model cannot be replayed as a stream (None when it can)."""
    from ..preprocessing._transformers import Downsampler

    for name, step in getattr(model, "steps", [])[:-1]:
        if isinstance(step, Downsampler) and not step.causal:
            return (f"its Downsampler ({name}) filters zero-phase, with future "
                    "samples")
    return None


# ----------------------------------------------------------------- commands


def _cmd_demo(args, names):
    from ._demo import run_demo_from_args

    return run_demo_from_args(args)


def _cmd_fit(args, names):
    from .. import io
    from ..core._persistence import model_format, save_model

    try:
        fmt = model_format(args.output, args.format)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    if fmt == "skops":
        from ..core._persistence import skops_io

        skops_io("writing")
    out_dir = Path(args.output).resolve().parent
    if not out_dir.is_dir():
        raise FileNotFoundError(f"cannot write {args.output}: no such folder "
                                f"{out_dir}")
    model = _build_model(args)
    paths, episode_names = _collect(args.episodes, exclude=args.labels)
    names.paths = [str(p) for p in paths]
    # without the raw chain the channels are chosen as the files are read, so
    # that a Downsampler in front of the detector sees only them
    X = _read_all(paths, args, None if args.raw else args.channels)
    y = io.read_labels(args.labels, episode_names)
    if args.raw:
        model = _with_euler(model, X[0].columns, args)
    if args.times is not None:
        # a few timed episodes: their times choose shapelets and place events
        y = io.with_event_times(y, io.read_event_times(args.times), episode_names)
        _final(model).set_params(use_event_times=True)
    labels = sorted({lab for entry in y for lab in
                     (entry if isinstance(entry, set) else [e[0] for e in entry])})
    if not labels:  # fails now, before minutes of fitting
        _check_useful(None, y, episode_names, args.labels)
    if args.verbose or getattr(sys.stderr, "isatty", lambda: False)():
        _note("fit", f"learning {len(labels)} label(s) from {len(X)} episodes "
                     f"({X[0].shape[1]} columns); "
                     + ("progress below" if args.verbose else
                        "this can take minutes on long recordings (--verbose "
                        "shows progress)"))
    import time

    start = time.perf_counter()
    model.fit(X, y)
    _check_useful(model, y, episode_names, args.labels)
    save_model(model, args.output, format=fmt)
    from ..core._progress import format_seconds

    print(f"learned {_summary(model)} from {len(X)} episodes in "
          f"{format_seconds(time.perf_counter() - start)}; saved to "
          f"{args.output} ({fmt})")
    det = model.steps[-1][1] if hasattr(model, "steps") else model
    print("label report (estimated from the training episodes alone, see "
          "docs/will_it_work.md):")
    print(det.label_report().to_string(float_format=lambda v: f"{v:.2f}",
                                       na_rep="-"))
    if args.suggest_times is not None:
        _write_suggestions(model, X, y, episode_names, args)
    problem = _stream_problem(model)
    if problem:
        _note("fit", f"note: this model detects offline (detect, evaluate) but "
                     f"'skshapelet replay' cannot stream it: {problem}. Fit "
                     "with --causal for a model that also replays")
    return EXIT_OK


def _write_suggestions(model, X, y, episode_names, args):
    """Write the episodes worth timing as a CSV for the user to fill in."""
    table = model.suggest_episodes_to_time(X, y, n_per_label=args.n_per_label)
    table = table.assign(episode=[episode_names[i] for i in table["episode"]])
    table = table[["episode", "label", "time", "suggested_time", "why"]]
    table.to_csv(args.suggest_times, index=False, float_format="%.6g")
    print(f"suggested {table['episode'].nunique()} episodes to time "
          f"({len(table)} events) in {args.suggest_times}: fill in the time "
          f"column and refit with --times {args.suggest_times}")


def _cmd_cut(args, names):
    from .. import io

    read = _read_params(args)
    data = io.cut_episodes(args.recordings, args.windows, events=args.events,
                           recording_column=args.recording_column,
                           episode_column=args.episode_column, topic=args.topic,
                           **read)
    paths = io.write_episodes(data.X, args.output, data.names, data.y)
    n_events = sum(len(e) for e in data.y or [])
    recordings = len(set(data.recordings))
    labels = (f"; labels of {n_events} events in {paths[-1]}" if data.y is not None
              else "; no labels (give --events or a labels column)")
    print(f"cut {len(data.X)} episodes from {recordings} recording(s) into "
          f"{args.output}{labels}")
    return EXIT_OK


def _predict(model, X, verbose=0):
    if verbose:
        _final(model).verbose = 1 if verbose == 1 else 10
    return [list(events) for events in model.predict(X)]


def _no_events(command, events, n_files) -> None:
    if not any(events):
        _note(command, f"no events detected in the {n_files} file(s)")


def _cmd_detect(args, names):
    from .. import io

    model = _load(args)
    paths, episode_names = _collect(args.files)
    names.paths = [str(p) for p in paths]
    X = _read_all(paths, args, _channels(model))
    events = _predict(model, X, args.verbose)
    if args.format != "text":
        _no_events("detect", events, len(paths))
    if args.format == "text":
        from ._replay import format_event

        text = "".join(
            f"{path}: {len(ev)} event(s)\n"
            + "".join(f"  {format_event(e)}\n" for e in ev)
            for path, ev in zip(paths, events))
    else:
        text = io.write_detections(events, episodes=episode_names,
                                   format=args.format)
    _emit(text, args.output)
    return EXIT_OK


def _emit(text, output):
    if output is None or output == "-":
        if sys.stdout is None:  # started with stdout closed (e.g. ``>&-``)
            raise OSError("stdout is closed, so the results cannot be written "
                          "there; give a file with -o")
        sys.stdout.write(text)
        sys.stdout.flush()
    else:
        with open(output, "w", encoding="utf-8", newline="") as f:
            f.write(text)


def _cmd_evaluate(args, names):
    from .. import io
    from ..core._data import check_collection, check_labels
    from ..metrics import bag_report, event_report

    model = _load(args)
    paths, episode_names = _collect(args.files, exclude=args.labels)
    names.paths = [str(p) for p in paths]
    X = _read_all(paths, args, _channels(model))
    y = io.read_labels(args.labels, episode_names)
    if any(isinstance(entry, set) for entry in y):
        raise ValueError(f"{args.labels}: evaluate needs event times: the labels "
                         "file needs a 'time' column (seconds)")
    check_labels(y, len(X), require_times=True, collection=check_collection(X))
    pred = _predict(model, X, args.verbose)
    _no_events("evaluate", pred, len(paths))
    events = event_report(y, pred, dt_max=args.dt_max)
    bags = bag_report(y, pred)
    if args.format == "text":
        text = (f"event level (a detection within {args.dt_max:g} s of a labelled "
                f"event of its label), {len(X)} episodes:\n{events}\n\n"
                f"bag level (label present in the episode, at any time):\n{bags}\n")
    else:
        tables = {"event": events.rename(columns=ASCII_COLUMNS),
                  "bag": bags.rename(columns=ASCII_COLUMNS)}
        if args.format == "json":
            text = json.dumps({  # to_json writes NaN as null
                level: json.loads(table.to_json(orient="records",
                                                double_precision=15))
                for level, table in tables.items()}) + "\n"
        else:
            import pandas as pd

            frame = pd.concat([t.assign(level=level) for level, t in tables.items()],
                              ignore_index=True)
            frame = frame[["level", *[c for c in frame.columns if c != "level"]]]
            text = frame.to_csv(index=False, lineterminator="\n")
    _emit(text, args.output)
    return EXIT_OK


def _cmd_replay(args, names):
    from ._replay import needs_plan, replay

    if (args.start is None) != (args.end is None):
        raise UsageError("give --start and --end together (the episode's planned "
                         "tool positions)")
    planned = args.start is not None or args.plan_from_recording
    if args.start is not None and args.plan_from_recording:
        raise UsageError("give --start/--end or --plan-from-recording, not both")
    model = _load(args)
    names.paths = [str(args.recording)]
    plan_needed = needs_plan(model)
    if planned and not plan_needed:
        raise UsageError(
            "--start/--end and --plan-from-recording are the planned tool "
            "positions for a raw chain's TaskFrameTransformer (direction 'auto'); "
            "this model has none")
    if not planned and plan_needed:
        raise UsageError(
            "the model's TaskFrameTransformer (direction 'auto') takes the wipe "
            "direction from the episode's first and last tool positions, which a "
            "stream does not know: pass the planned ones, --start X Y Z --end X Y "
            "Z (world frame, m), or --plan-from-recording to take them from the "
            "recording (what 'detect' does); or fit with --direction running")
    problem = _stream_problem(model)
    if problem:
        raise ValueError(f"{args.model} cannot be replayed as a stream: {problem}. "
                         "Refit it with 'skshapelet fit ... --causal' (a causal "
                         "filter, same events in batch and stream); 'skshapelet "
                         "detect' runs this model offline")
    plan = ({"start": args.start, "end": args.end} if args.start is not None
            else {})
    events = replay(model, args.recording, topic=args.topic,
                    realtime=args.realtime, chunk_size=args.chunk_size,
                    read_params=dict(_read_params(args)),
                    plan_from_recording=args.plan_from_recording,
                    format=args.format, **plan)
    if not events:
        text = f"no events in {args.recording}"
        if args.format == "text":
            print(text, flush=True)
        else:
            _note("replay", text)
    return EXIT_OK


# ------------------------------------------------------------------- parser


class _Formatter(argparse.RawDescriptionHelpFormatter):
    """Keep the epilogs' line breaks; show the defaults that say something."""

    def _get_help_string(self, action):
        text = action.help or ""
        if "default" in text or not action.option_strings or action.default in (
                None, False, argparse.SUPPRESS):
            return text
        return text + " (default: %(default)s)"


def _wrap(text: str) -> str:
    import textwrap

    return textwrap.fill(text, 79)


_EXIT_CODES = ("exit codes: 0 success, 1 bad input (unreadable or wrong files,\n"
               "labels, model files), 2 usage (wrong options or parameters)")
_PICKLE_NOTE = ("Model files: .skshapelet (skshapelet's own format) and .skops "
                "load safely; a .joblib file is a pickle, and "
                "loading a pickle runs any code it contains, so detect, evaluate "
                "and replay refuse it without --trust-pickle.")


def _reading_options() -> argparse.ArgumentParser:
    parent = argparse.ArgumentParser(add_help=False)
    group = parent.add_argument_group("reading episode files")
    group.add_argument("--time-column", metavar="NAME", default=None,
                       help="CSV/Parquet column holding the time (numbers in "
                            "--time-unit, or datetimes); default: 'time'")
    group.add_argument("--time-unit", choices=["s", "ms", "us", "ns"], default="s",
                       help="unit of a numeric time column")
    group.add_argument("--sampling-rate", metavar="HZ", type=_positive(float),
                       default=None,
                       help="the files have no time column: sample k is at "
                            "k / HZ seconds")
    group.add_argument("--topic", default=None,
                       help="WrenchStamped topic of ROS bags (default: the bag's "
                            "only one)")
    group.add_argument("--time-source", choices=["header", "receive"],
                       default="header",
                       help="ROS bags: time from the message header stamp or the "
                            "recorder's receive time")
    return parent


def _model_options() -> argparse.ArgumentParser:
    parent = argparse.ArgumentParser(add_help=False)
    parent.add_argument("model", help="model file written by 'skshapelet fit': "
                        ".skshapelet or .skops (load safely) or, with "
                        "--trust-pickle, .joblib")
    parent.add_argument("--trust-pickle", action="store_true", help=_PICKLE_HELP)
    return parent


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``skshapelet`` command.

    Returns
    -------
    parser : argparse.ArgumentParser
    """
    from .. import __version__

    parser = argparse.ArgumentParser(
        prog="skshapelet", formatter_class=_Formatter,
        description=_wrap("Learn and detect contact events in force/torque "
                          "streams from weakly labelled episodes."),
        epilog=_wrap(_EXIT_CODES + ". " + _PICKLE_NOTE + " See docs/cli.md."))
    parser.add_argument("--version", action="version",
                        version=f"skshapelet {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    reading, modelling = _reading_options(), _model_options()

    _add_demo(sub)
    _add_cut(sub, reading)
    _add_fit(sub, reading)
    _add_detect(sub, [modelling, reading])
    _add_evaluate(sub, [modelling, reading])
    _add_replay(sub, [modelling, reading])
    from ._plot import add_plot_parser

    add_plot_parser(sub, [modelling, reading], _Formatter, _EXIT_CODES)
    return parser


def _verbose_option(parser) -> None:
    parser.add_argument("-v", "--verbose", action="count", default=0,
                        help="progress lines on stderr while reading files and "
                             "computing (-vv: one line per task)")


def _add_cut(sub, reading) -> None:
    """``skshapelet cut``: recordings and a windows file in, episode files out."""
    cut = sub.add_parser(
        "cut", parents=[reading], formatter_class=_Formatter,
        help="cut long recordings into episode files from a windows file",
        description=_wrap("Cut recordings into episodes: every row of the windows "
                          "CSV (recording, start, end in seconds, optionally an "
                          "episode name and a ';'-separated labels column) "
                          "becomes FOLDER/<episode>.csv with its time starting at "
                          "0, and the labels go to FOLDER/labels.csv: the events "
                          "of an --events CSV (recording, label, time) inside "
                          "each window, timed on the episode's axis, or the "
                          "labels column as label sets."),
        epilog="example (the HIRO recordings, docs/cli.md):\n"
               "  skshapelet cut trials/ --windows crops.csv --events events.csv "
               "-o crops/\n\n" + _EXIT_CODES)
    cut.add_argument("recordings", nargs="+", metavar="RECORDINGS",
                     help="recording files or folders of them, named by file "
                          "name without suffix")
    cut.add_argument("--windows", required=True,
                     help="CSV with columns recording (or trial, file), start, "
                          "end [, episode (or crop, name)] [, labels]")
    cut.add_argument("--events", default=None,
                     help="CSV with columns recording (or trial, file), label, "
                          "time: events on the recordings' time axes")
    cut.add_argument("--recording-column", metavar="NAME", default=None,
                     help="the column naming the recording, when it has another "
                          "name")
    cut.add_argument("--episode-column", metavar="NAME", default=None,
                     help="the column naming the episode (default: episode, crop "
                          "or name; without one <recording>_<k>)")
    cut.add_argument("-o", "--output", required=True, metavar="FOLDER",
                     help="folder for the episode files and labels.csv (created "
                          "if missing)")
    cut.set_defaults(func=_cmd_cut)


def _add_demo(sub) -> None:
    """``skshapelet demo``: its options are the demo's own."""
    demo = sub.add_parser(
        "demo", formatter_class=_Formatter, epilog=_EXIT_CODES,
        help="the main job on the embedded simulated wiping data: simulate, "
             "cross-validate, print the per-label report")
    from ._demo import add_demo_arguments

    add_demo_arguments(demo)
    demo.set_defaults(func=_cmd_demo)


def _add_timing_options(fit) -> None:
    """``fit --suggest-times/--n-per-label/--times``: a few timed episodes."""
    timing = fit.add_argument_group("a few timed episodes")
    timing.add_argument("--suggest-times", metavar="FILE", default=None,
                        help="after fitting, write the few episodes whose event "
                             "times would help most to FILE (CSV: episode, label, "
                             "time (blank: fill it in), suggested_time, why)")
    timing.add_argument("--n-per-label", metavar="N", type=_positive(int),
                        default=5,
                        help="episodes to suggest per label")
    timing.add_argument("--times", metavar="FILE", default=None,
                        help="the filled-in --suggest-times CSV (columns "
                             "episode,label,time): these episodes' events are "
                             "timed, the others keep their labels; fits with "
                             "use_event_times=True")


def _add_fit(sub, reading) -> None:
    """``skshapelet fit``: episode files and labels in, a model file out."""
    fit = sub.add_parser(
        "fit", parents=[reading], formatter_class=_Formatter,
        help="learn shapelets from episode files and a labels file",
        description=_wrap("Learn one shapelet per label from episode files "
                          "(CSV, Parquet, ROS bags, or folders of them) and a "
                          "labels CSV, and save the fitted model."),
        epilog="examples:\n"
               "  skshapelet fit episodes/ --labels labels.csv -o model.skops\n"
               "  skshapelet fit raw/ --labels labels.csv -o model.skops --raw \\\n"
               "      --param threshold=0.2 --param max_dims=2\n"
               "  skshapelet fit ep/ --labels l.csv -o w.skops --suggest-times t.csv\n"
               "\n" + _EXIT_CODES)
    fit.add_argument("episodes", nargs="+", metavar="EPISODES",
                     help="episode files (.csv[.gz], .parquet, .bag, .db3, .mcap) "
                          "or folders of them")
    fit.add_argument("--labels", required=True,
                     help="CSV with columns episode,label[,time]; episodes are "
                          "named by file name without suffix; it may list more "
                          "episodes (ignored), an episode it does not list has no "
                          "events")
    fit.add_argument("-o", "--output", required=True,
                     help="model file to write: *.skshapelet (safe to load, "
                          "needs nothing extra), *.skops (safe, needs skops) or "
                          "*.joblib (a pickle)")
    fit.add_argument("--format", choices=["skshapelet", "skops", "joblib"],
                     default=None,
                     help="model file format (default: from the output's suffix)")
    fit.add_argument("--channels", metavar="NAMES", type=_names, default=None,
                     help="comma-separated columns the detector learns from, e.g. "
                          "fx,fy,fz,tx,ty,tz (default: every column; a pose or a "
                          "time stamp beside the wrench gets a warning). With "
                          "--raw: columns after the chain")
    _verbose_option(fit)
    fit.add_argument("--param", action="append", metavar="NAME=VALUE",
                     help="detector parameter, repeatable, e.g. threshold=0.2 or "
                          "sigma_min=auto (JSON values); STEP__NAME=VALUE sets a "
                          "pipeline step's parameter, e.g. "
                          "downsampler__method=poly")
    _add_timing_options(fit)
    chain = fit.add_argument_group("raw sensor chain")
    chain.add_argument("--raw", action="store_true",
                       help="the episodes are raw sensor-frame recordings with "
                            "orientation (qx qy qz qw, or roll pitch yaw) and tool "
                            "position (px py pz, or x y z) columns: fit "
                            "[EulerToQuaternion ->] GravityCompensator -> "
                            "TaskFrameTransformer -> Downsampler -> detector")
    chain.add_argument("--euler-seq", metavar="SEQ", default="xyz",
                       help="axis sequence of roll pitch yaw columns "
                            "(scipy Rotation.from_euler; lower case: fixed axes, "
                            "ROS's roll-pitch-yaw)")
    chain.add_argument("--degrees", action="store_true",
                       help="roll pitch yaw are in degrees (default: radians)")
    chain.add_argument("--downsample", metavar="HZ", type=_positive(float),
                       default=None,
                       help="resample to HZ before the detector (default with "
                            "--raw: 25)")
    chain.add_argument("--causal", action="store_true",
                       help="causal Downsampler filter: same events in batch and "
                            "stream, so 'skshapelet replay' can stream the model "
                            "(without it a --raw/--downsample model detects "
                            "offline only)")
    chain.add_argument("--direction", choices=["auto", "running"], default="auto",
                       help="task frame of the raw chain: 'auto' from each "
                            "episode's first and last tool positions (a replay "
                            "then needs the planned ones, --start/--end), "
                            "'running' a causal estimate from the motion so far")
    chain.add_argument("--mass", metavar="KG", type=_positive(float), default=None,
                       help="known payload mass below the sensor; default: "
                            "calibrate it from the contact-free start of every "
                            "episode")
    chain.add_argument("--center-of-mass", metavar=("X", "Y", "Z"), nargs=3,
                       type=float, default=None,
                       help="known payload centre of mass in the sensor frame (m)")
    chain.add_argument("--calibration-duration", metavar="S",
                       type=_positive(float),
                       default=0.5,
                       help="contact-free seconds at the start of every episode "
                            "used to calibrate the payload")
    fit.set_defaults(func=_cmd_fit)


def _add_detect(sub, parents) -> None:
    """``skshapelet detect``: events of every file, offline."""
    detect = sub.add_parser(
        "detect", parents=parents, formatter_class=_Formatter,
        help="detect events in recordings offline",
        description=_wrap("Detect the events of every file with a fitted model. "
                          "All files are read and checked before anything is "
                          "printed."),
        epilog="examples:\n"
               "  skshapelet detect model.skops run_03.csv run_04.bag\n"
               "  skshapelet detect model.skops runs/ --format json -o events.json"
               "\n\n" + _EXIT_CODES)
    detect.add_argument("files", nargs="+", metavar="FILES",
                        help="episode files or folders of them")
    detect.add_argument("--format", choices=["csv", "json", "text"], default="csv",
                        help="csv: header episode,label,time,distance (usable as a "
                             "labels file); json: a list of such records; text: "
                             "for reading")
    detect.add_argument("-o", "--output", default=None,
                        help="write there instead of stdout")
    _verbose_option(detect)
    detect.set_defaults(func=_cmd_detect)


def _add_evaluate(sub, parents) -> None:
    """``skshapelet evaluate``: event- and bag-level report against timed labels."""
    evaluate = sub.add_parser(
        "evaluate", parents=parents, formatter_class=_Formatter,
        help="event-level and bag-level report against timed labels",
        epilog="example:\n"
               "  skshapelet evaluate model.skops test/ --labels labels.csv\n\n"
               + _EXIT_CODES)
    evaluate.add_argument("files", nargs="+", metavar="FILES",
                          help="episode files or folders of them")
    evaluate.add_argument("--labels", required=True,
                          help="CSV with columns episode,label,time (seconds)")
    evaluate.add_argument("--dt-max", type=_positive(float), default=2.0,
                          help="tolerance (s) between a detection and a labelled "
                               "event")
    evaluate.add_argument("--format", choices=["text", "csv", "json"],
                          default="text", help="report format")
    evaluate.add_argument("-o", "--output", default=None,
                          help="write there instead of stdout")
    _verbose_option(evaluate)
    evaluate.set_defaults(func=_cmd_evaluate)


def _add_replay(sub, parents) -> None:
    """``skshapelet replay``: a recording streamed through a model."""
    replay = sub.add_parser(
        "replay", parents=parents, formatter_class=_Formatter,
        help="stream a recording through a model, printing events as confirmed",
        epilog="examples:\n"
               "  skshapelet replay model.skops run_03.bag --topic /ft/wrench "
               "--realtime\n"
               "  skshapelet replay raw_model.skops raw_03.parquet \\\n"
               "      --start 0.40 -0.10 0.02 --end 0.40 0.25 0.02\n\n"
               + _EXIT_CODES)
    replay.add_argument("recording", help="episode file or ROS bag")
    replay.add_argument("--realtime", action="store_true",
                        help="feed the samples at their recorded times")
    replay.add_argument("--chunk-size", type=_positive(int), default=1,
                        help="samples per update of the online detector")
    replay.add_argument("--format", choices=["text", "jsonl"], default="text",
                        help="text: one line per event for reading; jsonl: one "
                             "JSON object per event (label, time, distance, "
                             "delay), for programs")
    plan = replay.add_argument_group(
        "planned task frame (raw chain with TaskFrameTransformer direction 'auto')")
    plan.add_argument("--start", metavar=("X", "Y", "Z"), nargs=3, type=float,
                      default=None,
                      help="planned start tool position of the episode (world "
                           "frame, m)")
    plan.add_argument("--end", metavar=("X", "Y", "Z"), nargs=3, type=float,
                      default=None,
                      help="planned end tool position of the episode (world "
                           "frame, m)")
    plan.add_argument("--plan-from-recording", action="store_true",
                      help="take start and end from the recording's first and "
                           "last tool positions: the events of 'detect' exactly")
    replay.set_defaults(func=_cmd_replay)


# --------------------------------------------------------------------- main


#: Python advice in library warnings, and what a command-line user does instead.
_CLI_ADVICE = (
    (re.compile(r"Check detector\.alternatives_.*$"),
     "To learn the event itself, give the times of a few of its events (a "
     "'time' column in the labels file) and fit with --param "
     "use_event_times=true; 'skshapelet plot' draws the learned shapelets"),
    (re.compile(r"use Downsampler\(causal=True\)"), "fit with --causal"),
)


def _for_cli(text: str) -> str:
    """A library message with its Python advice replaced by the CLI's."""
    for pattern, advice in _CLI_ADVICE:
        text = pattern.sub(advice, text)
    return text


def _warning_printer(command, names):
    def show(message, category, filename, lineno, file=None, line=None):
        print(f"skshapelet {command}: warning: {_for_cli(names(str(message)))}",
              file=sys.stderr)

    return show


def _quiet_stdout():
    """After a closed pipe: send what is left for stdout to /dev/null."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):  # no real file descriptor
        pass


def main(argv=None) -> int:
    """Entry point of the ``skshapelet`` console script.

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    code : int
        0 success, 1 bad input, 2 usage.
    """
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version and usage errors
        return exc.code if isinstance(exc.code, int) else EXIT_USAGE
    names = _Names()
    prefix = f"skshapelet {args.command}"
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _warning_printer(args.command, names)
            return args.func(args, names)
    except UsageError as exc:
        print(f"{prefix}: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except BrokenPipeError:
        _quiet_stdout()
        return EXIT_OK
    except KeyboardInterrupt:
        print(f"{prefix}: interrupted", file=sys.stderr)
        return 130
    except (ValueError, TypeError, OSError, ImportError, EOFError,
            UnicodeError) as exc:
        print(f"{prefix}: error: {names(str(exc)) or type(exc).__name__}",
              file=sys.stderr)
        return EXIT_INPUT
    except Exception as exc:  # never a traceback for a bad file
        print(f"{prefix}: error: {type(exc).__name__}: {names(str(exc))}",
              file=sys.stderr)
        return EXIT_INPUT


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
