"""The label report against the truth: estimated vs measured precision per label.

Issue 24: every fitted detector estimates, from its training data alone, the
precision and recall of each label (``label_quality_``). This script fits the
default detector on the training folds of each data set, keeps every fold's
estimate, predicts the held-out fold, and compares the mean estimate of each
label with its measured event precision and recall on the pooled out-of-fold
predictions (Alg. 7, greedy, dt_max 2 s). It also scores
``unreliable_labels="drop"`` (the labels each fold's fit would leave out
removed from that fold's predictions, which is what dropping does: other
labels' detections do not depend on them) beside the default ``"keep"``.

Data sets are those of ``bench_precision.py`` (``sim``: 10-fold, ``hiro``:
5-fold GroupKFold with ``Downsampler(25)``, ``contacts``: 5-fold) and
``gripper``: ``make_gripper_episodes(300)``, 5-fold (a tactile channel, an
absence event, a software tag, two co-occurring labels). The fit gets the
timed ``y`` (its times only feed the timing spread of the report; the model
is that of the weak labels).

Run from the repository root::

    python benchmarks/bench_quality.py [--data sim,hiro,contacts,gripper]
        [--folds K] [--params name=value,...] [--output FILE]

``--params`` sets detector parameters for every fit (strings, or numbers
where they parse as such), e.g. ``--params length_spacing=linear,n_lengths=3``
for the earlier length rule.
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings

import numpy as np
from _common import git_state, machine_meta, write_results
from bench_precision import detector_of, load
from sklearn.model_selection import KFold

from skshapelet import WeakShapeletEventDetector
from skshapelet.datasets import make_gripper_episodes
from skshapelet.metrics import event_precision_recall_fscore
from skshapelet.metrics._classification import default_labels

#: |estimated - measured| precision counted as a good estimate (issue 24).
TOLERANCE = 0.15


def load_any(name, folds):
    if name == "gripper":
        X, y = make_gripper_episodes(300, random_state=0)
        splits = list(KFold(folds or 5, shuffle=True, random_state=0).split(X))
        return X, y, splits, lambda **kw: WeakShapeletEventDetector(
            random_state=0, **kw)
    return load(name, folds)


def parse_params(text):
    out = {}
    for item in filter(None, (text or "").split(",")):
        key, value = item.split("=", 1)
        if value in ("True", "False"):
            out[key.strip()] = value == "True"
            continue
        for kind in (int, float):
            try:
                value = kind(value)
                break
            except ValueError:
                continue
        out[key.strip()] = value
    return out


def run(name, folds, params=None):
    X, y, splits, factory = load_any(name, folds)
    keep = [None] * len(X)
    drop = [None] * len(X)
    estimates, flagged, seconds = {}, {}, []
    for train, test in splits:
        model = factory(**(params or {}))
        start = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            model.fit([X[i] for i in train], [y[i] for i in train])
        seconds.append(time.perf_counter() - start)
        det = detector_of(model)
        left_out = {lab for lab, q in det.label_quality_.items()
                    if q["below_floor"] or "quiet shapelet" in q["causes"]}
        for lab, q in det.label_quality_.items():
            estimates.setdefault(lab, []).append(
                (q["precision"], q["recall"], q["false_per_event"],
                 q["timed_precision"], q["timed_recall"]))
            if q["warn"]:
                flagged.setdefault(lab, []).append(q["summary"])
        out = model.predict([X[i] for i in test])
        for j, i in enumerate(test):
            keep[i] = [(e[0], float(e[1])) for e in out[j]]
            drop[i] = [e for e in keep[i] if e[0] not in left_out]
    labels = default_labels(y, keep)
    result = {"n_episodes": len(X), "n_folds": len(splits),
              "median_fit_seconds": float(np.median(seconds)), "labels": {}}
    for variant, preds in (("keep", keep), ("drop", drop)):
        p, r, f, s = event_precision_recall_fscore(y, preds, labels=labels)
        result[f"macro_f1_{variant}"] = float(np.mean(f))
        if variant == "keep":
            n_true = {lab: int(n) for lab, n in zip(labels, s)}
            n_pred = {lab: 0 for lab in labels}
            for ev in preds:
                for lab, _ in ev:
                    n_pred[lab] += 1
            for lab, a, b, c in zip(labels, p, r, f):
                est = np.array(estimates.get(lab, [(np.nan,) * 5]))
                fp = n_pred[lab] - a * n_pred[lab]
                result["labels"][lab] = {
                    "measured_precision": float(a), "measured_recall": float(b),
                    "f1": float(c), "n_true": n_true[lab],
                    "measured_false_per_event": (float(fp / n_true[lab])
                                                 if n_true[lab] else None),
                    "estimated_precision": float(np.mean(est[:, 0])),
                    "estimated_recall": float(np.mean(est[:, 1])),
                    "estimated_false_per_event": float(np.mean(est[:, 2])),
                    "timed_precision": float(np.mean(est[:, 3])),
                    "timed_recall": float(np.mean(est[:, 4])),
                    "folds_learned": int(len(estimates.get(lab, []))),
                    "warned_in_folds": len(flagged.get(lab, [])),
                    "warning": flagged.get(lab, [""])[0],
                }
    rows = [v for v in result["labels"].values()
            if np.isfinite(v["estimated_precision"])]
    good = [abs(v["estimated_precision"] - v["measured_precision"]) <= TOLERANCE
            for v in rows]
    result["share_within_tolerance"] = float(np.mean(good)) if good else None
    timed = [abs(v["timed_precision"] - v["measured_precision"]) <= TOLERANCE
             for v in rows if np.isfinite(v["timed_precision"])]
    result["share_within_tolerance_timed"] = (float(np.mean(timed)) if timed
                                              else None)
    result["noisy_unwarned"] = [
        lab for lab, v in result["labels"].items()
        if v["measured_false_per_event"] is not None
        and v["measured_false_per_event"] > 1 and v["warned_in_folds"] == 0]
    return result


def print_table(name, res):
    print(f"\n== {name}: {res['n_episodes']} episodes, {res['n_folds']} folds, "
          f"dt 2 s ==")
    print(f"{'label':20s} {'n':>5s} {'P meas':>7s} {'P est':>7s} {'P timed':>7s} "
          f"{'R meas':>7s} {'R est':>7s} {'FA/ev':>6s} {'warned':>7s}  warning")
    for lab, v in sorted(res["labels"].items()):
        fa = v["measured_false_per_event"]
        print(f"{lab:20s} {v['n_true']:5d} {v['measured_precision']:7.3f} "
              f"{v['estimated_precision']:7.3f} {v['timed_precision']:7.3f} "
              f"{v['measured_recall']:7.3f} "
              f"{v['estimated_recall']:7.3f} "
              f"{'-' if fa is None else format(fa, '6.2f'):>6s} "
              f"{v['warned_in_folds']:3d}/{v['folds_learned']:<3d}  "
              f"{v['warning'][:70]}")
    print(f"macro F1 keep {res['macro_f1_keep']:.3f}, drop {res['macro_f1_drop']:.3f}; "
          f"estimates within {TOLERANCE} of measured precision: "
          f"{res['share_within_tolerance']:.0%} (weak), "
          f"{res['share_within_tolerance_timed'] or 0:.0%} (timed); labels "
          f"with > 1 false alarm per event and no warning: "
          f"{res['noisy_unwarned'] or 'none'}; "
          f"median fit {res['median_fit_seconds']:.1f} s")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", default="sim,hiro,contacts,gripper")
    parser.add_argument("--folds", type=int, default=None)
    parser.add_argument("--params", default="")
    parser.add_argument("--output", default="bench_quality.json")
    args = parser.parse_args(argv)
    params = parse_params(args.params)
    results = {}
    for name in args.data.split(","):
        start = time.perf_counter()
        results[name] = run(name, args.folds, params)
        results[name]["params"] = params
        results[name]["seconds"] = round(time.perf_counter() - start, 1)
        print_table(name, results[name])
    commit, dirty = git_state()
    write_results(args.output, {"commit": commit, "dirty": dirty,
                                "machine": machine_meta(), "results": results})


if __name__ == "__main__":
    sys.exit(main())
