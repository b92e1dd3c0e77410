"""Peers: skshapelet vs aeon's shapelet classifiers on bag-level label presence.

The task every method can do: given an episode, which labels occur in it (the
*set* of labels is the bag label)? Only skshapelet also says *when* (it detects
timed events); the aeon classifiers answer the bag question only.

Data and splits (the same for every method):

- ``make_wiping_episodes(520, raw=False, random_state=0)``: 6 channels
  ``fx .. tz`` at 25 Hz, unequal lengths (118-424 samples), ten labels;
- ``KFold(n_splits=--folds, shuffle=True, random_state=0)`` (default 5 folds);
- with ``--hiro``, also the real HIRO snap-assembly crops with their protocol's
  5-fold ``GroupKFold`` by trial (see ``bench_hiro.py``), resampled
  200 Hz -> 25 Hz with skshapelet's ``Downsampler`` for every method (a
  stateless per-episode resampling, so applying it before the split equals
  applying it inside the pipeline).

Methods, all single-threaded (aeon ``n_jobs=1``; skshapelet's default
``n_jobs=None`` is sequential) with ``random_state=0``:

- ``skshapelet``: ``WeakShapeletEventDetector(random_state=0)`` (defaults),
  fitted on the label sets of the training episodes; ``predict_labels`` gives
  the label set of every test episode. One fit learns all labels.
- ``aeon RDST``: ``RDSTClassifier()`` with its defaults (``max_shapelets=10000``,
  ridge classifier), one binary classifier per label (target: the label is in
  the episode), i.e. one-vs-rest over labels;
- ``aeon STC``: ``ShapeletTransformClassifier(n_shapelet_samples=1000)``
  (default 10000 is ~10x slower: ~5 min per binary fit here), default
  rotation forest, one binary classifier per label.

Both aeon classifiers have ``capability:unequal_length`` (checked at run time),
so they get the episodes as a list of ``(n_channels, n_timepoints)`` arrays,
without truncation. Their shapelets are drawn no longer than the shortest
*training* episode, and RDST refuses to transform a shorter episode; so a test
episode shorter than the shortest training episode of its fold is padded at its
end to that length by repeating its last sample (edge padding: zero padding
would add a force step that looks like a contact event). On the simulated data
this pads 3 test episodes, all in one fold; the JSON records the count per
fold (``n_padded``). A label whose training target is constant in a
fold (never or always present) gets that constant as prediction instead of a
classifier. A method's fit time per fold is the time of all its fits in that
fold (one fit for skshapelet, one per label for aeon).

Scores per fold: bag macro F1 over labels (per-label binary F1 of presence on a
``MultiLabelBinarizer`` matrix, ``f1_score(average="macro")``,
``zero_division=0``) and micro F1; the table shows the median fit time per
fold, macro F1 mean ± std over folds, micro F1 mean. The JSON also holds the
per-label F1 of the pooled out-of-fold predictions.

Run (aeon pins pandas < 3.1, so it lives in its own venv)::

    python -m venv /tmp/venv-bench
    /tmp/venv-bench/bin/pip install -e ".[bench]"
    /tmp/venv-bench/bin/python benchmarks/bench_peers.py [--folds 5] [--hiro]

Without aeon the script says so and runs skshapelet alone. ``--quick`` runs the
first fold only with small aeon sizes (a smoke run: it writes JSON only with
``--output``). ``--repeats N`` repeats every fit N times (median fit time,
scores of the last fit). It prints the tables and writes
``benchmarks/results/bench_peers.json``.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import sklearn
from _common import git_state, write_results
from sklearn.metrics import f1_score
from sklearn.model_selection import GroupKFold, KFold
from sklearn.preprocessing import MultiLabelBinarizer

import skshapelet
from skshapelet import Downsampler, WeakShapeletEventDetector
from skshapelet.datasets import load_hiro_snap_assembly, make_wiping_episodes

REPO = Path(__file__).resolve().parents[1]
RESULTS = Path(__file__).parent / "results" / "bench_peers.json"

try:
    import aeon
    from aeon.classification.shapelet_based import (
        RDSTClassifier,
        ShapeletTransformClassifier,
    )
except ImportError as exc:  # the benchmark still runs skshapelet alone
    aeon = None
    AEON_ERROR = str(exc)
else:
    AEON_ERROR = None


def label_set(events):
    """The bag label of one episode: the set of its labels."""
    return frozenset(e[0] for e in events)


# Methods: fit(X, label_sets, labels) -> predict(X) -> list of label sets


class SkshapeletMethod:
    name = "skshapelet"

    def __init__(self, n_jobs=None):
        self.n_jobs = n_jobs

    def params(self):
        return {"estimator": "WeakShapeletEventDetector(random_state=0)",
                "n_jobs": self.n_jobs}

    def fit(self, X, bags, labels):
        self.det_ = WeakShapeletEventDetector(random_state=0, n_jobs=self.n_jobs)
        self.det_.fit(X, [set(b) for b in bags])
        return self

    def predict(self, X):
        return [frozenset(s) for s in self.det_.predict_labels(X)]


class OneVsRestAeon:
    """One binary aeon classifier per label; target: the label is present."""

    def __init__(self, name, factory, params):
        self.name = name
        self.factory = factory
        self._params = params

    def params(self):
        return self._params

    @staticmethod
    def to_aeon(X):
        # aeon's unequal-length input: list of (n_channels, n_timepoints) arrays;
        # always writable C-ordered copies (pandas may hand out read-only views,
        # and numba refuses a list mixing read-only and writable arrays)
        return [np.array(np.asarray(x, dtype=np.float64).T, order="C", copy=True)
                for x in X]

    def fit(self, X, bags, labels):
        A = self.to_aeon(X)
        self.min_length_ = min(a.shape[1] for a in A)
        self.models_ = {}
        for lab in labels:
            target = np.array([lab in b for b in bags], dtype=int)
            if target.min() == target.max():  # constant in this fold
                self.models_[lab] = int(target[0])
                continue
            self.models_[lab] = self.factory().fit(A, target)
        return self

    def pad(self, A):
        """Edge-pad episodes shorter than the shortest training episode."""
        out = [a if a.shape[1] >= self.min_length_ else
               np.pad(a, ((0, 0), (0, self.min_length_ - a.shape[1])), mode="edge")
               for a in A]
        self.n_padded_ = sum(a.shape[1] < self.min_length_ for a in A)
        return out

    def predict(self, X):
        A = self.pad(self.to_aeon(X))
        present = {lab: (np.full(len(A), model, dtype=int) if isinstance(model, int)
                         else np.asarray(model.predict(A)).astype(int))
                   for lab, model in self.models_.items()}
        return [frozenset(lab for lab, p in present.items() if p[i])
                for i in range(len(A))]


def aeon_methods(quick):
    rdst_kw = {"max_shapelets": 1000 if quick else 10000}
    stc_kw = {"n_shapelet_samples": 200 if quick else 1000}
    for cls in (RDSTClassifier, ShapeletTransformClassifier):
        if not cls().get_tag("capability:unequal_length"):
            raise RuntimeError(f"{cls.__name__} lacks capability:unequal_length; "
                               "this script passes unequal-length episodes")
    return [
        OneVsRestAeon(
            "aeon RDST", lambda: RDSTClassifier(**rdst_kw, n_jobs=1, random_state=0),
            {"estimator": f"RDSTClassifier({rdst_kw}, n_jobs=1, random_state=0)",
             "multilabel": "one binary classifier per label",
             "input": "list of (6, n_timepoints) float64 arrays, unequal length"}),
        OneVsRestAeon(
            "aeon STC", lambda: ShapeletTransformClassifier(**stc_kw, n_jobs=1,
                                                            random_state=0),
            {"estimator": f"ShapeletTransformClassifier({stc_kw}, n_jobs=1, "
                          "random_state=0) (default RotationForest)",
             "multilabel": "one binary classifier per label",
             "input": "list of (6, n_timepoints) float64 arrays, unequal length"}),
    ]


def bag_f1(true_bags, pred_bags, labels):
    mlb = MultiLabelBinarizer(classes=labels)
    true = mlb.fit_transform(true_bags)
    pred = mlb.transform([set(p) & set(labels) for p in pred_bags])
    return (float(f1_score(true, pred, average="macro", zero_division=0.0)),
            float(f1_score(true, pred, average="micro", zero_division=0.0)),
            [float(v) for v in f1_score(true, pred, average=None, zero_division=0.0)])


def run_dataset(title, X, bags, labels, splits, methods, repeats):
    """Fit and score every method on every split; return a results dict."""
    out = {}
    for method in methods:
        folds = []
        pooled = [None] * len(X)
        for k, (train, test) in enumerate(splits):
            X_tr = [X[i] for i in train]
            b_tr = [bags[i] for i in train]
            X_te = [X[i] for i in test]
            times = []
            for _ in range(repeats):
                start = time.perf_counter()
                method.fit(X_tr, b_tr, labels)
                times.append(time.perf_counter() - start)
            start = time.perf_counter()
            pred = method.predict(X_te)
            predict_s = time.perf_counter() - start
            for j, i in enumerate(test):
                pooled[i] = pred[j]
            macro, micro, _ = bag_f1([bags[i] for i in test], pred, labels)
            folds.append({"fold": k, "n_train": len(train), "n_test": len(test),
                          "fit_s": round(statistics.median(times), 2),
                          "fit_runs_s": [round(t, 2) for t in times],
                          "predict_s": round(predict_s, 2),
                          "n_padded": int(getattr(method, "n_padded_", 0)),
                          "macro_f1": round(macro, 4), "micro_f1": round(micro, 4)})
            print(f"[{title}] {method.name:10s} fold {k}: fit "
                  f"{folds[-1]['fit_s']:7.1f} s, predict {predict_s:6.1f} s, "
                  f"macro F1 {macro:.3f}, micro F1 {micro:.3f} "
                  f"(load {os.getloadavg()[0]:.1f})", flush=True)
        done = [i for i, p in enumerate(pooled) if p is not None]
        _, _, per_label = bag_f1([bags[i] for i in done], [pooled[i] for i in done],
                                 labels)
        macro = [f["macro_f1"] for f in folds]
        micro = [f["micro_f1"] for f in folds]
        out[method.name] = {
            "params": method.params(),
            "fit_s_median": round(statistics.median(f["fit_s"] for f in folds), 2),
            "predict_s_median": round(statistics.median(f["predict_s"]
                                                        for f in folds), 2),
            "macro_f1_mean": round(float(np.mean(macro)), 4),
            "macro_f1_std": round(float(np.std(macro)), 4),
            "micro_f1_mean": round(float(np.mean(micro)), 4),
            "micro_f1_std": round(float(np.std(micro)), 4),
            "pooled_f1_per_label": dict(zip(labels, (round(v, 4)
                                                     for v in per_label))),
            "localises_events": method.name == "skshapelet",
            "folds": folds,
        }
    print_table(title, out, labels)
    return out


def print_table(title, res, labels):
    print(f"\n{title}: bag-level label presence "
          "(only skshapelet also localises the events in time)")
    print(f"{'method':12s} {'fit/fold (median)':>18s} {'macro F1':>16s} "
          f"{'micro F1':>9s}")
    for name, r in res.items():
        print(f"{name:12s} {r['fit_s_median']:16.1f} s "
              f"{r['macro_f1_mean']:8.3f} ± {r['macro_f1_std']:.3f} "
              f"{r['micro_f1_mean']:9.3f}")
    print("pooled out-of-fold F1 per label:")
    print(f"{'label':20s} " + " ".join(f"{n:>11s}" for n in res))
    for lab in labels:
        print(f"{lab:20s} " + " ".join(f"{r['pooled_f1_per_label'][lab]:11.3f}"
                                        for r in res.values()))
    print(flush=True)




def version(module):
    try:
        return __import__(module).__version__
    except ImportError:
        return None


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--folds", type=int, default=5,
                        help="KFold splits on the simulated data (default 5)")
    parser.add_argument("--repeats", type=int, default=1,
                        help="fits per method and fold (median fit time)")
    parser.add_argument("--quick", action="store_true",
                        help="first fold only, small aeon sizes (smoke run)")
    parser.add_argument("--no-aeon", action="store_true", help="skshapelet only")
    parser.add_argument("--hiro", action="store_true",
                        help="also the HIRO snap-assembly crops (GroupKFold by "
                             "trial, 5 folds)")
    parser.add_argument("--data", type=Path, default=None,
                        help="HIRO data folder (default $SKSHAPELET_HIRO_DIR or "
                             "../shared/data/hiro_snap_assembly)")
    parser.add_argument("--output", type=Path, default=None,
                        help="JSON output (default benchmarks/results/"
                             "bench_peers.json; --quick writes only when given)")
    args = parser.parse_args(argv)

    load_start = os.getloadavg()
    methods = [SkshapeletMethod()]
    if args.no_aeon:
        print("aeon skipped (--no-aeon): skshapelet alone")
    elif aeon is None:
        print(f"aeon is not importable ({AEON_ERROR}): skshapelet alone. Install it "
              "in its own venv: python -m venv /tmp/venv-bench && "
              "/tmp/venv-bench/bin/pip install -e '.[bench]'")
    else:
        methods += aeon_methods(args.quick)
    commit, dirty = git_state()
    results = {"benchmark": "bench_peers", "task": "bag-level label presence"}

    X, y = make_wiping_episodes(520, raw=False, random_state=0)
    bags = [label_set(ev) for ev in y]
    labels = sorted(set().union(*bags))
    splits = list(KFold(n_splits=args.folds, shuffle=True,
                        random_state=0).split(X))
    if args.quick:
        splits = splits[:1]
    results["wiping"] = {
        "data": "make_wiping_episodes(520, raw=False, random_state=0)",
        "cv": f"KFold(n_splits={args.folds}, shuffle=True, random_state=0)"
              + (", first fold only (--quick)" if args.quick else ""),
        "labels": labels,
        "methods": run_dataset("wiping (simulated)", X, bags, labels, splits,
                               methods, args.repeats),
    }

    if args.hiro:
        folder = args.data or Path(os.environ.get(
            "SKSHAPELET_HIRO_DIR", REPO.parent / "shared" / "data"
            / "hiro_snap_assembly"))
        if not folder.is_dir():
            print(f"HIRO data folder not found: {folder}; skipped", file=sys.stderr)
        else:
            data = load_hiro_snap_assembly(folder)
            print(data.licence)
            Xh = Downsampler(target_rate=25.0).fit_transform(data.X)
            bags_h = [label_set(ev) for ev in data.y]
            labels_h = sorted(set().union(*bags_h))
            groups = np.asarray(data.groups)
            splits_h = list(GroupKFold(n_splits=5).split(Xh, groups=groups))
            if args.quick:
                splits_h = splits_h[:1]
            results["hiro"] = {
                "data": "load_hiro_snap_assembly: 488 crops, Downsampler 200 -> "
                        "25 Hz for every method",
                "cv": "GroupKFold(n_splits=5) by trial"
                      + (", first fold only (--quick)" if args.quick else ""),
                "labels": labels_h,
                "licence": data.licence,
                "methods": run_dataset("HIRO snap assembly", Xh, bags_h, labels_h,
                                       splits_h, methods, args.repeats),
            }

    results["meta"] = {
        "skshapelet": skshapelet.__version__,
        "skshapelet_path": str(Path(skshapelet.__file__).resolve().parent),
        "git_commit": commit,
        "git_local_changes": dirty,
        "aeon": getattr(aeon, "__version__", None), "numba": version("numba"),
        "numpy": np.__version__, "scikit-learn": sklearn.__version__,
        "pandas": version("pandas"), "python": platform.python_version(),
        "cpus": os.cpu_count(), "n_jobs": 1, "repeats": args.repeats,
        "quick": args.quick,
        "load_average_start": load_start, "load_average_end": os.getloadavg(),
        "date": time.strftime("%Y-%m-%d %H:%M:%S"),
    }
    path = args.output or (None if args.quick else RESULTS)
    if path is not None:
        write_results(path, results, indent=1, ensure_ascii=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
