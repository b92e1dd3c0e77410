"""The forward channel search of this tree beside another checkout's (issue 28).

Runs ``channel_search="forward"`` with the default detector (``random_state=0``,
or ``--random-state``; ``--search exhaustive`` runs the thesis's search instead)
on data sets with many channels, 3-fold cross-validation (``KFold(shuffle=True,
random_state=0)``, weak labels in the training folds), and reports per data
set the median CPU seconds of a fit (one core) and the event F1 per label and
macro (dt_max = 2 s, greedy matching) of the pooled out-of-fold predictions:

- ``sim+6`` / ``sim+18``: ``make_wiping_episodes(n, raw=False)`` with 6 / 18
  slow random walks added (``bench_fit.widen``: 12 / 24 channels);
- ``bimanual``, ``bimanual+12``: the 12-channel stand-in of
  ``benchmarks/_standins.py``, without and with 12 random walks;
- ``pickplace+6``, ``contacts+6``: the 6-channel pick-and-place stand-in and
  ``make_contact_episodes`` with 6 random walks;
- ``gait``: the 9-gyroscope stand-in (``"auto"`` would search it exhaustively;
  the forward search is forced here to compare the searches).

With ``--other PATH`` (a checkout of an earlier commit, e.g. ``git worktree
add /tmp/base <commit>``) every data set is also run with that code, in
separate processes alternating with this tree's, and both are printed side by
side::

    python benchmarks/bench_forward.py [--other /tmp/base] [--data sim+6,...]
        [--output bench_forward.json]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys

from _common import REPO, git_state, machine_meta, write_results

#: name -> (generator, episodes, random walks added)
DATA = {
    "sim+6": ("sim", 300, 6),
    "sim+18": ("sim", 240, 18),
    "bimanual": ("bimanual", 240, 0),
    "bimanual+12": ("bimanual", 200, 12),
    "pickplace+6": ("pickplace", 240, 6),
    "contacts+6": ("contacts", 240, 6),
    "gait": ("gait", 240, 0),
}

CHILD = r"""
import json, sys, time, warnings
sys.path.insert(0, "benchmarks")
import numpy as np
from sklearn.model_selection import KFold
from _standins import STANDINS
from bench_fit import widen
from skshapelet import WeakShapeletEventDetector
from skshapelet.datasets import make_contact_episodes, make_wiping_episodes
from skshapelet.metrics import event_precision_recall_fscore

name, n, walks, seed, search = json.loads(sys.argv[1])
if name == "sim":
    X, y = make_wiping_episodes(n, raw=False, random_state=0)
elif name == "contacts":
    X, y = make_contact_episodes(n, random_state=0)
else:
    X, y = STANDINS[name](n, random_state=0)
if walks:
    X = widen(X, X[0].shape[1] + walks)
y = [[(e[0], float(e[1])) for e in ev] for ev in y]
preds, cpu, channels = [None] * len(X), [], []
for train, test in KFold(3, shuffle=True, random_state=0).split(X):
    det = WeakShapeletEventDetector(random_state=seed, channel_search=search)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        start = time.process_time()
        det.fit([X[i] for i in train], [{lab for lab, _ in y[i]} for i in train])
        cpu.append(time.process_time() - start)
        found = det.predict_events([X[i] for i in test])
    channels.append({lab: list(s.channels) for lab, s in det.shapelets_.items()})
    for i, ev in zip(test, found):
        preds[i] = [(e[0], float(e[1])) for e in ev]
labels = sorted({lab for ev in y for lab, _ in ev})
f1 = event_precision_recall_fscore(y, preds, dt_max=2.0, labels=labels)[2]
print(json.dumps({"cpu_s": float(np.median(cpu)), "macro_f1": float(np.mean(f1)),
                  "per_label_f1": {lab: float(v) for lab, v in zip(labels, f1)},
                  "n_channels": int(X[0].shape[1]), "channels": channels}))
"""


def run(root, spec, seed, search):
    out = subprocess.run([sys.executable, "-c", CHILD,
                          json.dumps([*spec, seed, search])],
                         cwd=root,
                         capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--other", help="checkout to compare with")
    parser.add_argument("--data", default=",".join(DATA))
    parser.add_argument("--random-state", type=int, default=0,
                        help="the detector's random_state (clustering seeds)")
    parser.add_argument("--search", default="forward",
                        help="channel_search of the detector (default: forward)")
    parser.add_argument("--output", default="bench_forward.json")
    args = parser.parse_args(argv)
    trees = {"this": REPO}
    if args.other:
        trees = {"other": args.other, "this": REPO}
    results = {"meta": machine_meta(other=args.other, folds=3,
                                    random_state=args.random_state,
                                    channel_search=args.search),
               "git": git_state(),
               "data": {}}
    for name in args.data.split(","):
        entry = {tree: run(root, DATA[name], args.random_state, args.search)
                 for tree, root in trees.items()}
        entry["episodes"], entry["walks"] = DATA[name][1], DATA[name][2]
        results["data"][name] = entry
        for tree in trees:
            r = entry[tree]
            print(f"{name:12s} {tree:5s} {r['n_channels']:2d} ch  fit {r['cpu_s']:6.2f}"
                  f" s CPU  macro F1 {r['macro_f1']:.3f}  " + " ".join(
                      f"{lab}={v:.2f}" for lab, v in r["per_label_f1"].items()),
                  flush=True)
    write_results(args.output, results)


if __name__ == "__main__":
    main()
