"""Real data: detect the snap-assembly events of a HIRO robot from weak labels.

Wrist force/torque recordings (200 Hz) of a Kawada HIRO robot snapping a camera
part into a fixed part, cut into crops by the data folder's ``crops.csv``; each crop
is labelled with the events it contains (``rotation_start``, ``insertion_start``,
``mating_start``). The model resamples to 25 Hz inside the pipeline; a
``GroupKFold`` keeps all crops of one trial on the same side of a split.

The data are not part of skshapelet. Point ``SKSHAPELET_HIRO_DIR`` at the folder
(default: ``../shared/data/hiro_snap_assembly`` next to the repository). They are
licensed under the Open Database License (ODbL 1.0), contents under the Database
Contents License (DbCL 1.0); attribution: "HIRO snap assembly data, AIST /
HongminWu/HIRO_SA_DATA".

To stay under a minute this script uses a subset of the trials, three folds and
cheap detector settings. ``benchmarks/bench_hiro.py`` runs the full protocol (all
488 crops, five folds, default parameters); its figures are in docs/hiro.md.
Run ``python examples/hiro_real_data.py``; ``SKSHAPELET_EXAMPLES_SMALL=1`` makes it
smaller still.
"""

import os
import sys
from pathlib import Path

import numpy as np
from sklearn.model_selection import GroupKFold

from skshapelet import Downsampler, WeakShapeletEventDetector
from skshapelet.datasets import load_hiro_snap_assembly
from skshapelet.metrics import event_report
from skshapelet.pipeline import make_event_pipeline

SMALL = os.environ.get("SKSHAPELET_EXAMPLES_SMALL") == "1"
REPO = Path(__file__).resolve().parents[1]


def data_folder():
    env = os.environ.get("SKSHAPELET_HIRO_DIR")
    return Path(env) if env else REPO.parent / "shared" / "data" / "hiro_snap_assembly"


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

def main():
    folder = data_folder()
    if not folder.is_dir():
        print(f"The HIRO data folder {folder} does not exist; set "
              "SKSHAPELET_HIRO_DIR to the hiro_snap_assembly folder to run this "
              "example. Nothing to do.")
        return 0
    data = load_hiro_snap_assembly(folder)
    print(data.licence)

    # a subset of the trials, spread over the recording sessions
    trials = np.array(sorted(set(data.groups)))
    n_trials = 9 if SMALL else 18
    chosen = set(trials[np.linspace(0, len(trials) - 1, n_trials).astype(int)])
    keep = [i for i, g in enumerate(data.groups) if g in chosen]
    X = [data.X[i] for i in keep]
    y = [data.y[i] for i in keep]
    groups = data.groups[keep]
    print(f"{len(X)} crops of {len(chosen)} of the {len(trials)} trials"
          f"{' (SKSHAPELET_EXAMPLES_SMALL=1)' if SMALL else ''}, 200 Hz, "
          f"{sum(map(len, y))} events; cheap settings (one length of 1 s, fixed "
          "delta 0.2)")

    y_pred = [None] * len(X)
    for k, (train, test) in enumerate(GroupKFold(n_splits=3).split(X, groups=groups)):
        model = make_event_pipeline(
            Downsampler(target_rate=25.0),  # 200 Hz -> 25 Hz inside the pipeline
            WeakShapeletEventDetector(max_length=25, n_lengths=1, threshold=0.2,
                                      random_state=0),
        )
        # fit on weak labels: only the set of events of every crop
        model.fit([X[i] for i in train], [{lab for lab, _ in y[i]} for i in train])
        predicted = model.predict_events([X[i] for i in test])
        for i, events in zip(test, predicted):
            y_pred[i] = events
        learned = ", ".join(f"{lab} ({'/'.join(s.channels)})"
                            for lab, s in model[-1].shapelets_.items())
        print(f"fold {k}: {len(train)} training crops; learned {learned}")

    print("\nEvents on the held-out crops (true positive within 2 s):")
    print(event_report(y, y_pred, dt_max=2.0))
    print("\nWithin 0.5 s:")
    print(event_report(y, y_pred, dt_max=0.5))
    reference = full_data_f1("bench_hiro.json", "scores_pooled_out_of_fold",
                             "dt_max_2s", -1, "f1")
    print("(a subset and cheap settings"
          + ("" if reference is None else
             f"; on all crops with the default detector `python "
             f"benchmarks/bench_hiro.py` gives macro F1 {reference:.3f} at 2 s, "
             "benchmarks/results/bench_hiro.json")
          + ")")
    return 0


if __name__ == "__main__":
    sys.exit(main())
