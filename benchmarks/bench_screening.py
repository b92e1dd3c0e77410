"""How safe is the screening? The rank of the exhaustive winner (issue 8).

For each size ``n`` of ``--sizes`` and each threshold method, the detector is
fitted on ``make_wiping_episodes(n, raw=False, random_state=0)[:0.9 n]`` with
screening switched on but ``screen_top_k`` larger than the number of centres,
so that every centre is scored on all episodes and the fit learns exactly what
the exhaustive search learns (``tests/test_detector.py`` checks this). The
screening's ranking of every label (``skshapelet.learn._search.screen_rankings``) and
the exhaustive winners (``_Scores.select``) are recorded, and the script prints
the winner's position in its label's ranking of each screening round: the
first round (every centre on a stratified half of the sample) passes on the
``SCREEN_FIRST_ROUND * screen_top_k`` (1,024) best per label, the second (the
whole sample) keeps the ``screen_top_k`` (256) best. The defaults are safe
where every first-round position is below 1,024 and every second-round one
below 256.

Run ``python benchmarks/bench_screening.py [--sizes 520,2600] [--screen-size
128]``; it prints the table and writes ``benchmarks/results/bench_screening.json``.
"""

import argparse
import time

from _common import machine_meta, write_results

import skshapelet.learn._search as learn
from skshapelet import WeakShapeletEventDetector
from skshapelet.datasets import make_wiping_episodes


def winner_positions(X, y, threshold, screen_size):
    captured = {}
    rankings, select = learn.screen_rankings, learn._Scores.select

    def spy_rankings(scores, possible):
        captured.setdefault("rankings", []).append(rankings(scores, possible))
        return captured["rankings"][-1]

    def spy_select(self, row_of):
        best = select(self, row_of)
        captured["best"] = [None if b is None else b[0] for b in best]
        return best

    learn.screen_rankings, learn._Scores.select = spy_rankings, spy_select
    try:
        det = WeakShapeletEventDetector(threshold=threshold, random_state=0,
                                        screen_size=screen_size,
                                        screen_top_k=10**9).fit(X, y)
    finally:
        learn.screen_rankings, learn._Scores.select = rankings, select
    sets = [{lab for lab, _ in ev} for ev in y]
    # the labels learn_shapelets scores: in some but not all episodes
    labels = sorted(lab for lab in set().union(*sets)
                    if 0 < sum(lab in s for s in sets) < len(sets))
    out = {}
    for r, per_label in enumerate(captured["rankings"]):
        for lab, ranking, k in zip(labels, per_label, captured["best"]):
            if k is not None:
                out.setdefault(f"round{r + 1}", {})[lab] = int(list(ranking).index(k))
    return out, det.n_candidates_


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="520,2600")
    parser.add_argument("--screen-size", type=int, default=128)
    args = parser.parse_args()
    results = {}
    for n in (int(s) for s in args.sizes.split(",")):
        X, y = make_wiping_episodes(n, raw=False, random_state=0)
        n_fit = int(0.9 * n)
        for threshold in ("kde", 0.2):
            start = time.perf_counter()
            pos, counts = winner_positions(X[:n_fit], y[:n_fit], threshold,
                                           args.screen_size)
            key = f"n={n_fit} threshold={threshold}"
            worst = {r: max(p.values()) for r, p in pos.items()}
            results[key] = {"positions": pos, "worst": worst,
                            "n_candidates": counts,
                            "seconds": round(time.perf_counter() - start, 1)}
            for r, p in pos.items():
                print(f"{key} {r}: worst position {worst[r]} of "
                      f"{counts['clusters']} centres; "
                      + ", ".join(f"{k} {v}" for k, v in sorted(p.items())),
                      flush=True)
    results["meta"] = machine_meta(screen_size=args.screen_size,
                                   first_round=learn.SCREEN_FIRST_ROUND,
                                   first_min_per_class=learn.SCREEN_FIRST_MIN_PER_CLASS)
    write_results("bench_screening.json", results)


if __name__ == "__main__":
    main()
