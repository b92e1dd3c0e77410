"""Quickstart: learn event shapelets from weak labels, then detect events.

Every training episode only says *which* events happened in it (weak labels); the
detector learns one shapelet and one distance threshold per event and then finds
*when* the events happen in new episodes. Run::

    python examples/quickstart.py [--plots DIR]

``--plots DIR`` also saves the learned shapelets and a detection trace as PNG files
(needs matplotlib: ``pip install skshapelet[plot]``). Set
``SKSHAPELET_EXAMPLES_SMALL=1`` for a smaller, faster run.
"""

import argparse
import os
from pathlib import Path

from sklearn.model_selection import train_test_split

from skshapelet import WeakShapeletEventDetector
from skshapelet.datasets import make_wiping_episodes
from skshapelet.metrics import event_report

SMALL = os.environ.get("SKSHAPELET_EXAMPLES_SMALL") == "1"


#: Where the full-data figure is: 10-fold CV of the default detector on the 520
#: simulated task-frame episodes (``python benchmarks/bench_precision.py --data
#: sim --variants thesis,new``).
SIM_DEFAULT_F1 = ("bench_precision_sim.json", "results", "sim", "variants", "new",
                  "dt_2", "macro", "f1")

def full_data_f1(name, *keys):
    """A figure of a benchmark JSON in benchmarks/results/ (None without it).

    The full-data reference is read where the benchmark wrote it, never copied.
    """
    import json

    path = Path(__file__).resolve().parents[1] / "benchmarks" / "results" / name
    if not path.exists():
        return None
    value = json.loads(path.read_text(encoding="utf-8"))
    for key in keys:
        value = value[key]
    return value

def main(plots=None):
    # Simulated wiping episodes, already gravity-compensated, in the task frame
    # and at 25 Hz (raw=False). y holds (label, time) events per episode.
    X, y = make_wiping_episodes(60 if SMALL else 160, raw=False, random_state=0)
    X_train, X_test, y_train, y_test = train_test_split(
        X, y, test_size=0.25, random_state=0)
    print(f"data: {len(X)} of the 520 simulated episodes"
          f"{' (SKSHAPELET_EXAMPLES_SMALL=1)' if SMALL else ''}, trained on "
          f"{len(X_train)}, tested on {len(X_test)}; cheap settings (shapelets of "
          "at most 1.2 s, 2 lengths, fixed delta 0.2)\n")

    # Training needs only the label sets; the times are used for evaluation.
    y_weak = [{label for label, _ in events} for events in y_train]

    # Cheap settings: shapelets of 15 and 30 samples (0.6 and 1.2 s), a fixed
    # threshold delta = 0.2 (the thesis's best configuration uses it too).
    detector = WeakShapeletEventDetector(max_length=30, n_lengths=2,
                                         threshold=0.2, random_state=0)
    detector.fit(X_train, y_weak)

    print("Learned shapelets:")
    for label, s in detector.shapelets_.items():
        print(f"  {label:18s} {s.length:3d} samples on {', '.join(s.channels):12s}"
              f" delta={s.delta:.2f} information gain={s.info_gain:.2f}")

    y_pred = detector.predict_events(X_test)
    i = max(range(len(y_test)), key=lambda k: len(y_test[k]))
    print(f"\nTest episode {i} (times in seconds):")
    print("  labelled:", [(lab, round(t, 2)) for lab, t in y_test[i]])
    print("  detected:", [(lab, round(t, 2)) for lab, t, *_ in y_pred[i]])

    print("\nEvent report on the test episodes (a detection is a true positive "
          "within 2 s of a labelled event):")
    print(event_report(y_test, y_pred))
    print(f"\nmacro event F1: {detector.score(X_test, y_test):.3f}")
    reference = full_data_f1(*SIM_DEFAULT_F1)
    print("(a subset and cheap settings: expect less than on the full data"
          + ("" if reference is None else
             f", where 10-fold CV of the default detector gives macro F1 "
             f"{reference:.3f}, benchmarks/results/{SIM_DEFAULT_F1[0]}")
          + "; `skshapelet demo --full` prints every configuration)")

    if plots:
        import matplotlib

        matplotlib.use("Agg")
        from skshapelet.plotting import plot_detection, plot_shapelets

        os.makedirs(plots, exist_ok=True)
        plot_shapelets(detector).savefig(os.path.join(plots, "shapelets.png"))
        plot_detection(detector, X_test[i], events=y_test[i]).savefig(
            os.path.join(plots, "detection.png"))
        print(f"saved shapelets.png and detection.png to {plots}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plots", metavar="DIR", help="save figures into DIR")
    main(parser.parse_args().plots)
