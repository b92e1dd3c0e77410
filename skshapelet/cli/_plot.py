"""``skshapelet plot``: the figures a user looks at first, saved as PNG files.

- ``shapelets.png``: every learned shapelet
  (:func:`skshapelet.plotting.plot_shapelets`);
- ``detection_<episode>.png`` for the first ``--max-files`` files: the signal,
  the detections and every label's distance series
  (:func:`~skshapelet.plotting.plot_detection`), with the labelled events when
  a labels file is given;
- with timed labels, ``report.png`` (precision, recall and F1 per label,
  :func:`~skshapelet.plotting.plot_event_report`) and ``time_offsets.png``
  (detection time minus labelled time, :func:`~skshapelet.plotting.plot_time_offsets`).

Needs matplotlib (``pip install skshapelet[plot]``).
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["add_plot_parser"]


def add_plot_parser(sub, parents, formatter, exit_codes) -> None:
    """Add ``skshapelet plot`` to the subcommands ``sub``."""
    plot = sub.add_parser(
        "plot", parents=parents, formatter_class=formatter,
        help="save the first figures to look at: shapelets, detections, report",
        description="Save PNG figures of a fitted model into a folder: its "
                    "shapelets and, for given recordings, the detections with "
                    "every label's distance series; with timed labels also the "
                    "per-label report and the time offsets. Needs matplotlib "
                    "(pip install skshapelet[plot]).",
        epilog="example:\n"
               "  skshapelet plot model.skshapelet test/ --labels labels.csv "
               "-o figures/\n\n" + exit_codes)
    plot.add_argument("files", nargs="*", metavar="FILES",
                      help="episode files or folders of them (optional: without "
                           "them only the shapelets are drawn)")
    plot.add_argument("--labels", default=None,
                      help="labels CSV (episode,label,time): labelled events in "
                           "the detection figures, and the report figures")
    plot.add_argument("--dt-max", type=float, default=2.0,
                      help="tolerance (s) between a detection and a labelled "
                           "event, for the report")
    plot.add_argument("--max-files", type=int, default=3,
                      help="detection figures for at most this many files")
    plot.add_argument("-o", "--output", required=True, metavar="FOLDER",
                      help="folder for the PNG files (created if missing)")
    plot.set_defaults(func=cmd_plot)


def cmd_plot(args, names) -> int:
    """Run ``skshapelet plot`` (see the module)."""
    from .. import io
    from ..plotting import _pyplot
    from ._main import EXIT_OK, _channels, _collect, _load, _read_all

    plt = _pyplot()  # before anything is computed: an ImportError says what to do
    import matplotlib

    matplotlib.use("Agg", force=True)
    from ..plotting import (
        plot_detection,
        plot_event_report,
        plot_shapelets,
        plot_time_offsets,
    )

    if args.max_files < 0:
        raise ValueError("--max-files must be 0 or more")
    model = _load(args)
    folder = Path(args.output)
    folder.mkdir(parents=True, exist_ok=True)
    written = []

    def save(fig, name):
        path = folder / name
        fig.savefig(path, dpi=110, bbox_inches="tight")
        plt.close(fig)
        written.append(path)

    save(plot_shapelets(model), "shapelets.png")
    if args.files:
        paths, episode_names = _collect(args.files, exclude=args.labels)
        names.paths = [str(p) for p in paths]
        X = _read_all(paths, args, _channels(model))
        y = (io.read_labels(args.labels, episode_names) if args.labels
             else [None] * len(X))
        for name, x, events in list(zip(episode_names, X, y))[:args.max_files]:
            timed = events if isinstance(events, list) else None
            save(plot_detection(model, x, events=timed), f"detection_{name}.png")
        if args.labels and all(isinstance(e, list) for e in y):
            from ..metrics import event_report

            pred = [list(e) for e in model.predict(X)]
            report = event_report(y, pred, dt_max=args.dt_max)
            save(plot_event_report(report, title=f"{len(X)} episodes, Δt_max = "
                                                 f"{args.dt_max:g} s"),
                 "report.png")
            save(plot_time_offsets(y, pred, dt_max=args.dt_max),
                 "time_offsets.png")
    elif args.labels:
        raise ValueError("--labels needs the episode files it labels")
    print(f"saved {len(written)} figure(s) to {folder}: "
          + ", ".join(p.name for p in written))
    return EXIT_OK
