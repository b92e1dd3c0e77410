"""What causal preprocessing costs in F1, and what the stream's latency is (issue 18).

Target: macro event F1 (dt_max = 2 s) of the causal chain within 0.02 of the
zero-phase chain, with the latency a user feels printed beside it
(confirmation time minus labelled time, median and 95th percentile per label,
from the streaming path).

- Simulator, 10-fold (KFold, shuffled, seed 0) on raw 500 Hz episodes
  (``make_wiping_episodes(raw=True)``), three chains before the default
  ``WeakShapeletEventDetector(random_state=0)``:

  ``zero-phase``: GravityCompensator -> TaskFrameTransformer() -> Downsampler(25)
  ``causal``:     GravityCompensator -> TaskFrameTransformer() -> Downsampler(25,
                  causal=True); its predict_events are exactly what a stream gives
                  when told each episode's start and end (the plan)
  ``running``:    as causal with TaskFrameTransformer(direction="running"), the
                  estimate from the motion so far, for streams without a plan.

- HIRO snap assembly (200 Hz -> 25 Hz, the data folder's 5-fold GroupKFold by
  trial, see ``bench_hiro.py``): ``Downsampler(25)`` vs ``Downsampler(25,
  causal=True)`` before the default detector.

For each causal chain the test episodes are also streamed (one update per
episode: the events and their delays do not depend on the chunking, see
tests/test_online.py), which checks stream == batch and gives the latencies.

Run from the repository root::

    python benchmarks/bench_causal.py [--episodes 520] [--quick] [--skip-hiro]

It prints the tables and writes ``benchmarks/results/bench_causal.json``
(``bench_causal_quick.json`` with ``--quick``: 120 episodes, 3 folds).

``--latency`` (issue 25) instead compares the confirmation rules on the causal
chains, per label: the thesis rule (``suppression_window="shapelet"``, Alg. 6's
``±len(s)``, today's default), skshapelet 0.1's ``"half_shapelet"`` and the
early rule applied to the same default model, and the low-latency mode (a
model fitted with ``suppression_window="early"``). Data: the simulator and
HIRO as above, ``make_contact_episodes`` (25 Hz, seed 0) and a held-out-style
synthetic set (``make_contact_episodes`` at 50 Hz, more noise, seed 7). For
every mode: macro and per-label F1 at 2 s, latency (median, p95) per label, F1
under latency budgets (a report later than the budget counts as wrong) and
the budget below which each label's F1 falls by more than 0.01. Writes
``bench_causal_latency[_quick].json`` and, with matplotlib, a plot of F1
against median latency (``bench_causal_latency[_quick].png``)::

    python benchmarks/bench_causal.py --latency --quick

``--only NAME...`` runs some data sets, ``--modes PART...`` reruns the modes
whose names contain a part (e.g. ``--modes low-latency``); the rest of the
JSON is kept from the last run (with the commit it came from).
"""

from __future__ import annotations

import argparse
import json
import time
import warnings
from pathlib import Path

import numpy as np
from _common import git_state, machine_meta, write_results
from sklearn.model_selection import GroupKFold, KFold

from skshapelet import (
    Downsampler,
    GravityCompensator,
    TaskFrameTransformer,
    WeakShapeletEventDetector,
)
from skshapelet.datasets import make_wiping_episodes
from skshapelet.metrics import detection_latency, event_precision_recall_fscore
from skshapelet.pipeline import make_event_pipeline

REPO = Path(__file__).resolve().parents[1]
RESULTS = REPO / "benchmarks" / "results"


def sim_chain(kind):
    steps = [GravityCompensator(),
             TaskFrameTransformer(direction="running" if kind == "running"
                                  else "auto"),
             Downsampler(25.0, causal=kind != "zero-phase")]
    return make_event_pipeline(*steps, WeakShapeletEventDetector(random_state=0))


def hiro_chain(kind):
    return make_event_pipeline(Downsampler(25.0, causal=kind != "zero-phase"),
                               WeakShapeletEventDetector(random_state=0))


def weak(events):
    return {label for label, *_ in events}


def stream_episode(model, episode, plan):
    """One update with the whole episode, then flush; events with delays."""
    kwargs = {}
    if plan:
        pos = episode[["px", "py", "pz"]].to_numpy()
        kwargs = {"start": pos[0], "end": pos[-1]}
    online = model.stream(**kwargs)
    return online.update(episode) + online.flush()


def cross_validate(X, y, splits, kinds, make, plan_of):
    """Pooled out-of-fold events (and streamed events) of every chain."""
    out = {}
    for kind in kinds:
        pred, streamed = [None] * len(X), [None] * len(X)
        fits, equal = [], 0
        for train, test in splits:
            model = make(kind)
            start = time.perf_counter()
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)
                model.fit([X[i] for i in train], [weak(y[i]) for i in train])
            fits.append(time.perf_counter() - start)
            events = model.predict_events([X[i] for i in test])
            for j, i in enumerate(test):
                pred[i] = [(e[0], float(e[1])) for e in events[j]]
                if kind != "zero-phase":
                    got = stream_episode(model, X[i], plan_of(kind))
                    streamed[i] = got
                    equal += (sorted((e[:3] for e in got),
                                     key=lambda e: (e[1], e[0])) == events[j])
        f1 = event_precision_recall_fscore(y, pred, dt_max=2.0, average="macro")[2]
        f1_05 = event_precision_recall_fscore(y, pred, dt_max=0.5,
                                              average="macro")[2]
        result = {"macro_f1_2s": round(float(f1), 4),
                  "macro_f1_0.5s": round(float(f1_05), 4),
                  "fit_seconds_median": round(float(np.median(fits)), 2)}
        if kind != "zero-phase":
            lat = detection_latency(y, streamed, dt_max=2.0)
            result["stream_equals_batch"] = f"{equal}/{len(X)}"
            result["latency"] = {
                row.label: {"n": int(row.n), "median_s": round(row.median, 3),
                            "p95_s": round(row.p95, 3)}
                for row in lat.itertuples() if row.n}
            all_lat = np.concatenate([v for v in lat["latencies"] if len(v)])
            result["latency_all"] = {
                "n": int(all_lat.size),
                "median_s": round(float(np.median(all_lat)), 3),
                "p95_s": round(float(np.percentile(all_lat, 95)), 3)}
        out[kind] = result
        print(f"  {kind:<11} macro F1 {f1:.3f} (2 s), {f1_05:.3f} (0.5 s); fit "
              f"{np.median(fits):.1f} s/fold"
              + (f"; stream == batch {result['stream_equals_batch']}; latency "
                 f"median {result['latency_all']['median_s']:.2f} s, p95 "
                 f"{result['latency_all']['p95_s']:.2f} s"
                 if kind != "zero-phase" else ""), flush=True)
    return out


def print_latency(name, result):
    labels = sorted(result["latency"])
    print(f"  latency of the {name} stream (confirmation - labelled time, s):")
    print(f"    {'label':<20}{'n':>5}{'median':>9}{'p95':>8}")
    for label in labels:
        r = result["latency"][label]
        print(f"    {label:<20}{r['n']:>5}{r['median_s']:>9.2f}{r['p95_s']:>8.2f}")


#: The confirmation modes of ``--latency``: (name, suppression_window at fit,
#: suppression_window at detection).
LATENCY_MODES = [("thesis/default (shapelet)", "shapelet", "shapelet"),
                 ("0.1 (half_shapelet)", "shapelet", "half_shapelet"),
                 ("early rule, default model", "shapelet", "early"),
                 ("low-latency mode (early)", "early", "early")]

#: Latency budgets (s) of the F1-under-budget curves.
BUDGETS = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0)


def _set_rule(model, rule):
    det = model.steps[-1][1] if hasattr(model, "steps") else model
    det.set_params(suppression_window=rule)


def budget_f1(y_true, streamed, labels, dt_max=2.0):
    """Per label F1 when a true positive must be confirmed within each budget.

    Late true positives count as wrong reports (neither hit nor missed event
    in time): F1_b = 2 TP_b / (n_predicted + n_true).
    """
    from skshapelet.metrics import detection_latency

    lat = detection_latency(y_true, streamed, dt_max=dt_max, labels=labels)
    n_true = {lab: sum(e[0] == lab for ev in y_true for e in ev) for lab in labels}
    n_pred = {lab: sum(e[0] == lab for ev in streamed for e in ev) for lab in labels}
    out = {}
    for row in lat.itertuples():
        values = np.asarray(row.latencies)
        denom = n_true[row.label] + n_pred[row.label]
        curve = [2 * int((values <= b).sum()) / denom if denom else 0.0
                 for b in BUDGETS]
        full = 2 * values.size / denom if denom else 0.0
        holds = [b for b, f in zip(BUDGETS, curve) if f >= full - 0.01]
        out[row.label] = {"f1_by_budget": [round(f, 4) for f in curve],
                          "f1_unlimited": round(full, 4),
                          "falls_below_s": holds[0] if holds else None}
    return out


def latency_modes(X, y, splits, make, plan_of, modes=LATENCY_MODES):
    """Pooled out-of-fold stream events of every confirmation mode."""
    streamed = {name: [None] * len(X) for name, *_ in modes}
    fits = {}
    for train, test in splits:
        models = {}
        for name, fit_rule, rule in modes:
            if fit_rule not in models:
                model = make(fit_rule)
                start = time.perf_counter()
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", UserWarning)
                    model.fit([X[i] for i in train], [weak(y[i]) for i in train])
                fits.setdefault(fit_rule, []).append(time.perf_counter() - start)
                models[fit_rule] = model
            model = models[fit_rule]
            _set_rule(model, rule)
            events = model.predict_events([X[i] for i in test])
            for j, i in enumerate(test):
                online = model.stream(**plan_of(X[i]))
                got = online.update(X[i]) + online.flush()
                assert sorted((e[:3] for e in got),
                              key=lambda e: (e[1], e[0])) == events[j], \
                    "stream != batch"
                streamed[name][i] = got
            _set_rule(model, fit_rule)
    labels = sorted({e[0] for ev in y for e in ev})
    out = {}
    for name, fit_rule, _ in modes:
        pred = [[(e[0], e[1]) for e in ev] for ev in streamed[name]]
        p, r, f, _ = event_precision_recall_fscore(y, pred, dt_max=2.0,
                                                   labels=labels)
        lat = detection_latency(y, streamed[name], dt_max=2.0, labels=labels)
        every = np.concatenate([v for v in lat["latencies"] if len(v)] or [[]])
        budgets = budget_f1(y, streamed[name], labels)
        out[name] = {
            "macro_f1_2s": round(float(np.mean(f)), 4),
            "latency_all": {"n": int(every.size),
                            "median_s": round(float(np.median(every)), 3),
                            "p95_s": round(float(np.percentile(every, 95)), 3)},
            "fit_seconds_median": round(float(np.median(fits[fit_rule])), 2),
            "per_label": {lab: {
                "f1_2s": round(float(f[k]), 4), "precision": round(float(p[k]), 4),
                "recall": round(float(r[k]), 4), "n_tp": int(lat["n"][k]),
                "median_s": (round(float(lat["median"][k]), 3)
                             if lat["n"][k] else None),
                "p95_s": round(float(lat["p95"][k]), 3) if lat["n"][k] else None,
                **budgets[lab]} for k, lab in enumerate(labels)}}
    return out


def print_modes(title, result):
    print(f"  {title}")
    names = list(result)
    print("    " + f"{'mode':<28}{'macro F1':>9}{'median':>8}{'p95':>7}")
    for name in names:
        r = result[name]
        print(f"    {name:<28}{r['macro_f1_2s']:>9.3f}"
              f"{r['latency_all']['median_s']:>8.2f}{r['latency_all']['p95_s']:>7.2f}")
    labels = list(result[names[0]]["per_label"])
    print("    per label: F1 / median latency (s) / budget below which F1 falls")
    print("    " + f"{'label':<20}" + "".join(f"{n[:24]:>26}" for n in names))
    for lab in labels:
        cells = []
        for n in names:
            r = result[n]["per_label"][lab]
            med = "-" if r["median_s"] is None else f"{r['median_s']:.2f}"
            cells.append(f"{r['f1_2s']:.3f} / {med} / {r['falls_below_s']}")
        print("    " + f"{lab:<20}" + "".join(f"{c:>26}" for c in cells))


def plot_modes(report, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("  (matplotlib not installed: no plot)")
        return
    data = {k: v for k, v in report.items() if isinstance(v, dict) and "modes" in v}
    fig, axes = plt.subplots(1, len(data), figsize=(4.2 * len(data), 3.8),
                             squeeze=False)
    for ax, (name, d) in zip(axes[0], data.items()):
        for mode, r in d["modes"].items():
            ax.scatter(r["latency_all"]["median_s"], r["macro_f1_2s"], s=40,
                       label=mode)
            ax.errorbar(r["latency_all"]["median_s"], r["macro_f1_2s"],
                        xerr=[[0], [r["latency_all"]["p95_s"]
                                    - r["latency_all"]["median_s"]]],
                        fmt="none", alpha=0.4)
        ax.set_title(name)
        ax.set_xlabel("median latency [s] (bar: to p95)")
        ax.set_ylabel("macro F1 at 2 s")
        ax.axvline(0.5, color="grey", lw=0.5, ls="--")
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(f"  plot: {path}")


def run_latency(args):
    from skshapelet.datasets import make_contact_episodes

    report = {"benchmark": "bench_causal --latency", "quick": args.quick,
              "modes": [m[0] for m in LATENCY_MODES],
              "target": "median <= 0.5 s, p95 <= 1.0 s (simulator, HIRO); macro "
                        "F1 at 2 s >= today's default - 0.01 everywhere"}

    def det(rule):
        return WeakShapeletEventDetector(random_state=0, suppression_window=rule)

    def sim(rule):
        return make_event_pipeline(GravityCompensator(), TaskFrameTransformer(),
                                   Downsampler(25.0, causal=True), det(rule))

    def hiro(rule):
        return make_event_pipeline(Downsampler(25.0, causal=True), det(rule))

    def plan(episode):
        pos = episode[["px", "py", "pz"]].to_numpy()
        return {"start": pos[0], "end": pos[-1]}

    n_c = 100 if args.quick else 200

    def load_sim():
        X, y = make_wiping_episodes(args.episodes, raw=True, random_state=0)
        return X, y, list(KFold(args.folds, shuffle=True, random_state=0)
                          .split(X)), sim, plan

    def load_hiro():
        from skshapelet.datasets import load_hiro_snap_assembly

        folder = args.hiro_dir or REPO.parent / "shared" / "data" / \
            "hiro_snap_assembly"
        data = load_hiro_snap_assembly(folder)
        X, y = list(data.X), list(data.y)
        return X, y, list(GroupKFold(n_splits=5).split(
            X, groups=np.asarray(data.groups))), hiro, lambda e: {}

    def load_contacts(**kwargs):
        X, y = make_contact_episodes(n_c, **kwargs)
        return X, y, list(KFold(3, shuffle=True, random_state=0).split(X)), det, \
            lambda e: {}

    sets = [("simulator", load_sim), ("HIRO", load_hiro),
            ("contacts", lambda: load_contacts(random_state=0)),
            ("synthetic 50 Hz", lambda: load_contacts(
                sampling_rate=50.0, noise=0.12, random_state=7))]
    stem = "bench_causal_latency" + ("_quick" if args.quick else "")
    old = RESULTS / (stem + ".json")
    previous = json.loads(old.read_text()) if old.exists() else {}
    for name, load in sets:
        if (args.only and name not in args.only) or (name == "HIRO"
                                                     and args.skip_hiro):
            continue
        X, y, splits, make, plan_of = load()
        print(f"{name}: {len(X)} episodes, {len(splits)} folds", flush=True)
        chosen = [m for m in LATENCY_MODES
                  if not args.modes or any(k in m[0] for k in args.modes)]
        modes = latency_modes(X, y, splits, make, plan_of, chosen)
        print_modes(name, modes)
        report[name] = {"n_episodes": len(X), "folds": len(splits), "modes": modes}
        if args.modes and name in previous:   # the other modes from the last run
            kept = {k: v for k, v in previous[name]["modes"].items()
                    if k not in modes}
            report[name]["modes"] = {k: modes.get(k, kept.get(k))
                                     for k in [m[0] for m in LATENCY_MODES]
                                     if k in modes or k in kept}
            report[name]["git_other_modes"] = previous[name].get(
                "git", previous.get("git"))
    commit, dirty = git_state()
    report["git"] = {"commit": commit, "dirty": dirty}
    report["machine"] = machine_meta(numpy=np.__version__)
    if args.only and previous:   # a partial run updates its data sets only
        for name in [k for k, v in previous.items()
                     if isinstance(v, dict) and "modes" in v and k not in report]:
            report[name] = {**previous[name], "git": previous.get("git")}
    write_results(stem + ".json", report)
    plot_modes(report, RESULTS / (stem + ".png"))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=520)
    parser.add_argument("--folds", type=int, default=10)
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--skip-hiro", action="store_true")
    parser.add_argument("--hiro-dir", default=None)
    parser.add_argument("--latency", action="store_true",
                        help="compare the confirmation rules (issue 25)")
    parser.add_argument("--only", nargs="*", default=None,
                        help="with --latency: data sets to run (by name)")
    parser.add_argument("--modes", nargs="*", default=None,
                        help="with --latency: modes to rerun (parts of their "
                             "names); the others are kept from the last run")
    args = parser.parse_args()
    if args.quick:
        args.episodes, args.folds = 120, 3
    if args.latency:
        run_latency(args)
        return
    report = {"benchmark": "bench_causal", "quick": args.quick,
              "target": "causal macro F1 within 0.02 of zero-phase",
              "detector": "WeakShapeletEventDetector(random_state=0), defaults"}

    print(f"simulator: {args.episodes} raw 500 Hz episodes, {args.folds}-fold")
    X, y = make_wiping_episodes(args.episodes, raw=True, random_state=0)
    splits = list(KFold(args.folds, shuffle=True, random_state=0).split(X))
    sim = cross_validate(X, y, splits, ["zero-phase", "causal", "running"],
                         sim_chain, lambda kind: kind == "causal")
    for kind in ("causal", "running"):
        sim[kind]["f1_minus_zero_phase"] = round(
            sim[kind]["macro_f1_2s"] - sim["zero-phase"]["macro_f1_2s"], 4)
    print_latency("causal (planned frame)", sim["causal"])
    report["simulator"] = {"n_episodes": args.episodes, "folds": args.folds, **sim}

    if not args.skip_hiro:
        from skshapelet.datasets import load_hiro_snap_assembly

        folder = args.hiro_dir or REPO.parent / "shared" / "data" / \
            "hiro_snap_assembly"
        data = load_hiro_snap_assembly(folder)
        Xh, yh, groups = list(data.X), list(data.y), np.asarray(data.groups)
        splits = list(GroupKFold(n_splits=5).split(Xh, groups=groups))
        print(f"HIRO: {len(Xh)} crops at 200 Hz, 5-fold GroupKFold by trial")
        hiro = cross_validate(Xh, yh, splits, ["zero-phase", "causal"],
                              hiro_chain, lambda kind: False)
        hiro["causal"]["f1_minus_zero_phase"] = round(
            hiro["causal"]["macro_f1_2s"] - hiro["zero-phase"]["macro_f1_2s"], 4)
        print_latency("causal", hiro["causal"])
        report["hiro"] = {"n_crops": len(Xh), **hiro}

    commit, dirty = git_state()
    report["git"] = {"commit": commit, "dirty": dirty}
    report["machine"] = machine_meta(numpy=np.__version__)
    write_results("bench_causal_quick.json" if args.quick else "bench_causal.json",
                  report)


if __name__ == "__main__":
    main()
