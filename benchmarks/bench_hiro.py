"""HIRO snap assembly: the real-data benchmark, with the data folder's fixed protocol.

The protocol of ``hiro_snap_assembly/README.md`` (also in ``docs/hiro.md``), as is:

1. the 488 crops of ``crops.csv``, each cut from its trial and shifted to start at 0
   (``skshapelet.datasets.load_hiro_snap_assembly`` does this);
2. resampling 200 Hz -> 25 Hz with the project's ``Downsampler`` *inside* the
   pipeline (``make_event_pipeline(Downsampler(25.0), WeakShapeletEventDetector())``,
   a scikit-learn ``Pipeline`` that also forwards ``predict_labels``);
3. 5-fold ``GroupKFold`` over the crops grouped by trial; the detector is fitted on
   the weak labels only (the *set* of labels of every training crop);
4. per-label and macro event precision/recall/F1 with dt_max = 2 s and 0.5 s
   (thesis Alg. 7, greedy matching), mu_td and sigma_td, and the bag-level macro F1
   (is a label detected anywhere in a crop that holds it?) from ``predict_labels``.

The detector has its default parameters (``random_state=0`` for a reproducible
clustering). Scores are computed on the pooled out-of-fold predictions of all 488
crops; the per-fold macro F1 at 2 s is reported as well. The thesis's rules
(``selection="gain"``, ``suppression_window="half_shapelet"``) are run too and
printed beside the defaults, per label (``--rules default`` skips them).

Run from the repository root::

    python benchmarks/bench_hiro.py [--data DIR] [--n-jobs N] [--rules default,thesis]

``DIR`` defaults to ``$SKSHAPELET_HIRO_DIR`` or ``../shared/data/hiro_snap_assembly``
relative to the repository. It prints the tables and writes
``benchmarks/results/bench_hiro.json``. ``--trials K`` keeps only K trials (a quick
smoke run; its results are not the benchmark and go to ``--output`` if given).

Data: HIRO snap assembly data, AIST / HongminWu/HIRO_SA_DATA. Open Database License
(ODbL 1.0); contents under the Database Contents License (DbCL 1.0).
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np
from _common import git_state, write_results
from sklearn.metrics import f1_score
from sklearn.model_selection import GroupKFold
from sklearn.preprocessing import MultiLabelBinarizer

import skshapelet
from skshapelet import Downsampler, WeakShapeletEventDetector
from skshapelet.datasets import load_hiro_snap_assembly
from skshapelet.metrics import event_precision_recall_fscore, event_report
from skshapelet.pipeline import make_event_pipeline

REPO = Path(__file__).resolve().parents[1]
RESULTS = Path(__file__).parent / "results" / "bench_hiro.json"
DT_MAX = (2.0, 0.5)
N_SPLITS = 5
TARGET_RATE = 25.0


def default_folder() -> Path:
    env = os.environ.get("SKSHAPELET_HIRO_DIR")
    if env:
        return Path(env)
    return REPO.parent / "shared" / "data" / "hiro_snap_assembly"


#: Detector parameters of the rule sets compared: the defaults, and the
#: thesis's rules (Alg. 1 by information gain, 0.1's ±len/2 neighbourhood).
RULES = {
    "default": {},
    "thesis": {"selection": "gain", "suppression_window": "half_shapelet"},
}


def make_model(n_jobs=None, **params):
    """The benchmark's model: the protocol's resampling and a default detector."""
    return make_event_pipeline(
        Downsampler(target_rate=TARGET_RATE),
        WeakShapeletEventDetector(random_state=0, n_jobs=n_jobs, **params),
    )


def weak(events):
    """The weak label set of one crop's timed events."""
    return {label for label, *_ in events}


def run_folds(X, y, groups, n_jobs=None, verbose=True, params=None):
    """Fit and predict every GroupKFold fold; return pooled predictions and logs."""
    y_pred = [None] * len(X)
    bags = [None] * len(X)
    folds = []
    for k, (train, test) in enumerate(GroupKFold(n_splits=N_SPLITS).split(
            X, groups=groups)):
        model = make_model(n_jobs, **(params or {}))
        X_train = [X[i] for i in train]
        y_train = [weak(y[i]) for i in train]  # weak labels only
        start = time.perf_counter()
        model.fit(X_train, y_train)
        fit_s = time.perf_counter() - start
        X_test = [X[i] for i in test]
        start = time.perf_counter()
        pred = model.predict(X_test)
        predict_s = time.perf_counter() - start
        labels = model.predict_labels(X_test)  # bag level
        detector = model[-1]
        for j, i in enumerate(test):
            y_pred[i] = [(e[0], float(e[1])) for e in pred[j]]
            bags[i] = set(labels[j])
        f1 = event_precision_recall_fscore(
            [y[i] for i in test], [y_pred[i] for i in test], dt_max=2.0,
            average="macro")[2]
        fold = {
            "fold": k,
            "n_train": len(train),
            "n_test": len(test),
            "n_train_trials": len(set(groups[train])),
            "fit_seconds": round(fit_s, 2),
            "predict_seconds": round(predict_s, 3),
            "macro_f1_2s": round(float(f1), 4),
            "n_candidates": {key: int(v) for key, v in
                             detector.n_candidates_.items()},
            "shapelets": {
                lab: {"length": s.length, "channels": list(s.channels),
                      "delta": round(s.delta, 4),
                      "info_gain": round(s.info_gain, 4)}
                for lab, s in detector.shapelets_.items()
            },
            "skipped_labels": dict(getattr(detector, "skipped_labels_", {})),
        }
        folds.append(fold)
        if verbose:
            shp = ", ".join(f"{lab}: {s['length']} x {'/'.join(s['channels'])} "
                            f"δ={s['delta']:.3g}"
                            for lab, s in fold["shapelets"].items())
            print(f"fold {k}: fit {fit_s:7.1f} s, predict {predict_s:5.2f} s, "
                  f"{len(train)} train / {len(test)} test crops, macro F1 (2 s) "
                  f"{f1:.3f}; {shp}", flush=True)
    return y_pred, bags, folds


def report_dict(report):
    rows = []
    for row in report.itertuples(index=False):
        values = dict(zip(report.columns, row))
        rows.append({
            "label": str(values["label"]),
            "n": int(values["#"]),
            "precision": float(values["precision"]),
            "recall": float(values["recall"]),
            "f1": float(values["F1"]),
            "mu_td": None if np.isnan(values["μtd [s]"]) else float(values["μtd [s]"]),
            "sigma_td": None if np.isnan(values["σtd"]) else float(values["σtd"]),
        })
    return rows


def bag_scores(y, bags, labels):
    mlb = MultiLabelBinarizer(classes=labels)
    true = mlb.fit_transform([weak(ev) for ev in y])
    pred = mlb.transform([b & set(labels) for b in bags])
    per_label = f1_score(true, pred, average=None, zero_division=0.0)
    macro = f1_score(true, pred, average="macro", zero_division=0.0)
    return float(macro), {lab: float(v) for lab, v in zip(labels, per_label)}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, default=None,
                        help="HIRO data folder (default: $SKSHAPELET_HIRO_DIR or "
                             "../shared/data/hiro_snap_assembly)")
    parser.add_argument("--n-jobs", type=int, default=None)
    parser.add_argument("--rules", default="default,thesis",
                        help="rule sets to run, of " + ", ".join(RULES)
                             + " (the first gets the full report)")
    parser.add_argument("--trials", type=int, default=None,
                        help="keep only this many trials (smoke run, not the "
                             "benchmark)")
    parser.add_argument("--output", type=Path, default=None,
                        help=f"JSON output (default {RESULTS.relative_to(REPO)}; "
                             "a --trials run writes only when given)")
    args = parser.parse_args(argv)

    folder = args.data or default_folder()
    if not folder.is_dir():
        print(f"HIRO data folder not found: {folder}; set SKSHAPELET_HIRO_DIR or "
              "pass --data", file=sys.stderr)
        return 2
    start = time.perf_counter()
    data = load_hiro_snap_assembly(folder)
    load_s = time.perf_counter() - start
    X, y, groups = data.X, data.y, np.asarray(data.groups)
    if args.trials:
        keep_trials = sorted(set(groups))[: args.trials]
        keep = np.flatnonzero(np.isin(groups, keep_trials))
        X = [X[i] for i in keep]
        y = [y[i] for i in keep]
        groups = groups[keep]
    commit, dirty = git_state()  # the code this run imported
    print(f"{len(X)} crops of {len(set(groups))} trials loaded in {load_s:.1f} s "
          f"from {folder}")
    print(data.licence)

    rules = args.rules.split(",")
    unknown = sorted(set(rules) - set(RULES))
    if unknown:
        parser.error(f"unknown rule set(s) {unknown}; choose from {sorted(RULES)}")
    labels = sorted({lab for ev in y for lab, *_ in ev})
    compared = {}
    for name in rules[1:]:
        print(f"\nRule set {name!r}: {RULES[name]}")
        pred_other, bags_other, folds_other = run_folds(
            X, y, groups, n_jobs=args.n_jobs, params=RULES[name])
        compared[name] = {"params": RULES[name], "scores": {
            f"dt_max_{dt:g}s": report_dict(event_report(y, pred_other, dt_max=dt,
                                                        labels=labels))
            for dt in DT_MAX}, "bag_macro_f1": round(bag_scores(
                y, bags_other, labels)[0], 4),
            "median_fit_seconds": float(np.median(
                [f["fit_seconds"] for f in folds_other]))}

    print(f"\nRule set {rules[0]!r}: {RULES[rules[0]]}")
    wall = time.perf_counter()
    cpu = time.process_time()
    y_pred, bags, folds = run_folds(X, y, groups, n_jobs=args.n_jobs,
                                    params=RULES[rules[0]])
    wall = time.perf_counter() - wall
    cpu = time.process_time() - cpu

    results = {}
    for dt in DT_MAX:
        report = event_report(y, y_pred, dt_max=dt, labels=labels)
        print(f"\nEvent detection, dt_max = {dt:g} s (pooled over the "
              f"{N_SPLITS} test folds)")
        print(report)
        results[f"dt_max_{dt:g}s"] = report_dict(report)
    bag_macro, bag_per_label = bag_scores(y, bags, labels)
    print("\nBag level (label detected anywhere in the crop): macro F1 "
          f"{bag_macro:.3f}; " + ", ".join(f"{k} {v:.3f}"
                                            for k, v in bag_per_label.items()))
    for name, other in compared.items():
        print(f"\n{rules[0]} beside {name} (P / R / F1 per label):")
        for dt in DT_MAX:
            key = f"dt_max_{dt:g}s"
            for a, b in zip(results[key], other["scores"][key]):
                print(f"  {dt:g} s {a['label']:16s} "
                      f"{a['precision']:.3f} / {a['recall']:.3f} / {a['f1']:.3f}   "
                      f"{b['precision']:.3f} / {b['recall']:.3f} / {b['f1']:.3f}")
        print(f"  bag macro F1 {bag_macro:.3f}   {other['bag_macro_f1']:.3f}")
    fold_f1 = [f["macro_f1_2s"] for f in folds]
    print(f"Per-fold macro event F1 (2 s): {np.mean(fold_f1):.3f} "
          f"± {np.std(fold_f1):.3f}; total {wall:.0f} s wall, {cpu:.0f} s CPU "
          "(this process)")

    out = {
        "benchmark": "bench_hiro",
        "protocol": ("hiro_snap_assembly/README.md: crops.csv crops shifted to 0; "
                     "Downsampler 200 -> 25 Hz inside the pipeline; 5-fold "
                     "GroupKFold by trial; fit on weak labels only; event P/R/F1 at "
                     "dt_max 2 s and 0.5 s (greedy Alg. 7), mu_td, sigma_td; "
                     "bag-level macro F1 via predict_labels"),
        "model": "make_event_pipeline(Downsampler(target_rate=25.0), "
                 "WeakShapeletEventDetector(random_state=0))",
        "detector_params": {
            k: (v if isinstance(v, (int, float, str, type(None))) else repr(v))
            for k, v in make_model()[-1].get_params().items()},
        "licence": data.licence,
        "subset_trials": args.trials,
        "n_crops": len(X),
        "n_trials": int(len(set(groups))),
        "rules": {"reported": rules[0], "params": RULES[rules[0]]},
        "scores_pooled_out_of_fold": results,
        "compared_rules": compared,
        "bag_macro_f1": round(bag_macro, 4),
        "bag_f1_per_label": {k: round(v, 4) for k, v in bag_per_label.items()},
        "fold_macro_f1_2s_mean": round(float(np.mean(fold_f1)), 4),
        "fold_macro_f1_2s_std": round(float(np.std(fold_f1)), 4),
        "folds": folds,
        "wall_seconds": round(wall, 1),
        "cpu_seconds_this_process": round(cpu, 1),
        "environment": {
            "skshapelet": skshapelet.__version__,
            "git_commit": commit,
            "git_local_changes": dirty,
            "python": platform.python_version(),
            "machine": platform.machine(),
            "cpu_count": os.cpu_count(),
            "load_average_1min": (round(os.getloadavg()[0], 2)
                                  if hasattr(os, "getloadavg") else None),
            "date": time.strftime("%Y-%m-%d %H:%M:%S"),
        },
    }
    path = args.output or (None if args.trials else RESULTS)
    if path is not None:
        write_results(path, out, indent=1, ensure_ascii=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
