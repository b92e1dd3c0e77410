"""Benchmark of the event matching: 10,000 episodes x 20 labelled events.

Times (median of repeated runs, seconds):

- ``kernel_*``: the matching kernels alone on the flattened arrays;
- ``match_events_*``: the public function end to end, including the validation
  of ``y_true`` and ``y_pred`` with ``skshapelet.core._data.check_events``;
- ``validation``: that validation alone (both event lists);
- ``scores_macro``: ``event_precision_recall_fscore(..., average="macro")``;
- ``kernel_optimal_lsa``: the alternative to the dynamic program that issue 17
  asked about: ``match_optimal`` with every component of several true and several
  predicted events solved by ``scipy.optimize.linear_sum_assignment`` (one call
  per component) instead of the DP (vectorised over components of equal shape).
  It reports how many matched pairs differ from the DP's (equally good matchings
  that break ties differently change ``mean_dt``/``std_dt``, not the counts).

Run ``python benchmarks/bench_metrics.py [--repeats N]``; it prints the figures
and writes ``benchmarks/results/bench_metrics.json``.
"""

import argparse
import os
import platform

import numpy as np
from _common import timed, write_results
from scipy.optimize import linear_sum_assignment

import skshapelet
from skshapelet.core._data import check_events
from skshapelet.metrics import _matching, event_precision_recall_fscore, match_events
from skshapelet.metrics._classification import _flatten
from skshapelet.metrics._matching import match_greedy, match_optimal

LABELS = ["wipe_start", "wipe_end", "force_inc", "force_dec", "slide_left_start",
          "slide_left_end", "slide_right_start", "slide_right_end", "movable_box",
          "fixed_screw"]


def make_events(n_episodes=10_000, n_events=20, duration=60.0, seed=0):
    """Labelled events and a plausible detector's output for them.

    Each labelled event is missed (10 %), found once (70 %) or twice (20 %,
    a trivial match) with a N(0.1 s, 0.5 s) time error; 3 spurious detections
    per episode.
    """
    rng = np.random.default_rng(seed)
    y_true, y_pred = [], []
    for _ in range(n_episodes):
        times = np.sort(rng.uniform(0, duration, n_events))
        labels = rng.choice(LABELS, n_events)
        true = [(str(lab), float(t)) for lab, t in zip(labels, times, strict=True)]
        copies = rng.choice(3, n_events, p=[0.1, 0.7, 0.2])
        pred = [(lab, t + float(rng.normal(0.1, 0.5)))
                for (lab, t), k in zip(true, copies, strict=True) for _ in range(k)]
        pred += [(str(rng.choice(LABELS)), float(rng.uniform(0, duration)))
                 for _ in range(3)]
        pred.sort(key=lambda e: e[1])
        y_true.append(true)
        y_pred.append(pred)
    return y_true, y_pred


def _lsa_component(true_time, pred_time, dt_max):
    """Most pairs with |dt| < dt_max, then the least total |dt|, by scipy."""
    d = np.abs(pred_time[None, :] - true_time[:, None])
    valid = d < dt_max
    big = (min(d.shape) + 1) * dt_max + 1.0  # one more pair always wins
    rows, cols = linear_sum_assignment(np.where(valid, d - big, 0.0))
    ok = valid[rows, cols]
    return list(zip(rows[ok].tolist(), cols[ok].tolist(), strict=True))


def match_optimal_lsa(*args):
    """``match_optimal`` with linear_sum_assignment for the multi-event components."""
    saved = _matching._dp_one, _matching._BATCH_MIN
    _matching._dp_one, _matching._BATCH_MIN = _lsa_component, np.inf
    try:
        return match_optimal(*args)
    finally:
        _matching._dp_one, _matching._BATCH_MIN = saved


def median_time(func, repeats):
    """Median seconds of ``repeats`` runs of ``func`` and all runs."""
    return timed(func, repeats)[:2]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--episodes", type=int, default=10_000)
    parser.add_argument("--events", type=int, default=20)
    args = parser.parse_args()

    y_true, y_pred = make_events(args.episodes, args.events)
    n_true = sum(map(len, y_true))
    n_pred = sum(map(len, y_pred))

    true, pred = check_events(y_true, "y_true"), check_events(y_pred, "y_pred")
    code_of = {label: i for i, label in enumerate(sorted(LABELS))}
    t_ep, t_code, t_time = _flatten(true, code_of)
    p_ep, p_code, p_time = _flatten(pred, code_of)
    t_group = t_ep * len(code_of) + t_code
    p_group = p_ep * len(code_of) + p_code

    results = {}
    cases = {
        "kernel_greedy": lambda: match_greedy(t_group, t_time, p_group, p_time, 2.0),
        "kernel_optimal": lambda: match_optimal(t_group, t_time, p_group, p_time,
                                                2.0),
        "kernel_optimal_lsa": lambda: match_optimal_lsa(t_group, t_time, p_group,
                                                        p_time, 2.0),
        "validation": lambda: (check_events(y_true, "y_true"),
                               check_events(y_pred, "y_pred")),
        "match_events_greedy": lambda: match_events(y_true, y_pred),
        "match_events_optimal": lambda: match_events(y_true, y_pred,
                                                     matching="optimal"),
        "scores_macro": lambda: event_precision_recall_fscore(
            y_true, y_pred, average="macro"),
    }
    print(f"{args.episodes} episodes, {n_true} labelled and {n_pred} predicted "
          f"events, median of {args.repeats} runs:")
    for name, func in cases.items():
        median, runs = median_time(func, args.repeats)
        results[name] = {"median_s": median, "runs_s": runs}
        print(f"  {name:<22s} {median * 1e3:9.1f} ms")

    dp = match_optimal(t_group, t_time, p_group, p_time, 2.0)
    lsa = match_optimal_lsa(t_group, t_time, p_group, p_time, 2.0)
    pairs_dp, pairs_lsa = set(zip(*map(list, dp))), set(zip(*map(list, lsa)))
    ratio = (results["kernel_optimal_lsa"]["median_s"]
             / results["kernel_optimal"]["median_s"])
    print(f"  optimal: DP {len(pairs_dp)} pairs, linear_sum_assignment "
          f"{len(pairs_lsa)}, {len(pairs_dp - pairs_lsa)} pairs differ; "
          f"the DP is {ratio:.1f}x faster")
    greedy = match_events(y_true, y_pred)
    optimal = match_events(y_true, y_pred, matching="optimal")
    summary = {
        "tp_greedy": int(greedy["tp"].sum()),
        "tp_optimal": int(optimal["tp"].sum()),
        "macro_f1_greedy": event_precision_recall_fscore(
            y_true, y_pred, average="macro")[2],
        "pairs_optimal_dp": len(pairs_dp),
        "pairs_optimal_lsa": len(pairs_lsa),
        "pairs_differing_dp_lsa": len(pairs_dp - pairs_lsa),
        "lsa_over_dp_time": ratio,
    }
    print("  " + ", ".join(f"{k}={v:.4g}" for k, v in summary.items()))

    out = {
        "benchmark": "event matching (skshapelet.metrics)",
        "n_episodes": args.episodes,
        "n_events_per_episode": args.events,
        "n_true_events": n_true,
        "n_pred_events": n_pred,
        "dt_max": 2.0,
        "repeats": args.repeats,
        "results": results,
        "summary": summary,
        "skshapelet": skshapelet.__version__,
        "numpy": np.__version__,
        "python": platform.python_version(),
        "machine": platform.machine(),
        "cpu_count": os.cpu_count(),
        "load_average_1_5_15min": list(os.getloadavg()),
    }
    write_results("bench_metrics.json", out)


if __name__ == "__main__":
    main()
