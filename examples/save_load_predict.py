"""Save a fitted model with joblib, load it in a fresh process and predict.

A fitted ``WeakShapeletEventDetector`` (or a Pipeline ending in one) is an
ordinary picklable scikit-learn object: ship the ``.joblib`` file into another
application, e.g. the robot's runtime, and load it there. This script fits a
model, saves it, loads it back in this process *and* in a separate Python process,
and checks that all three predict the same events. Run::

    python examples/save_load_predict.py [--model PATH]

Only load model files you trust: unpickling runs code. A model saved with another
skshapelet version loads with a warning. ``SKSHAPELET_EXAMPLES_SMALL=1`` makes the
run smaller and faster.
"""

import argparse
import ast
import os
import subprocess
import sys
import tempfile

import joblib

from skshapelet import WeakShapeletEventDetector
from skshapelet.datasets import make_wiping_episodes

SMALL = os.environ.get("SKSHAPELET_EXAMPLES_SMALL") == "1"

# What the robot's runtime would run: load the file, predict, print the events.
RUNTIME = """
import sys, joblib
from skshapelet.datasets import make_wiping_episodes
model = joblib.load(sys.argv[1])
X, _ = make_wiping_episodes(int(sys.argv[2]), raw=False, random_state=1)
for events in model.predict_events(X):
    print(repr([(label, float(t)) for label, t, *_ in events]))
"""


def main(path=None):
    X, y = make_wiping_episodes(50 if SMALL else 120, raw=False, random_state=0)
    print(f"data: {len(X)} of the 520 simulated episodes"
          f"{' (SKSHAPELET_EXAMPLES_SMALL=1)' if SMALL else ''}, cheap settings "
          "(shapelets of at most 1.2 s, 2 lengths, fixed delta 0.2)")
    model = WeakShapeletEventDetector(max_length=30, n_lengths=2, threshold=0.2,
                                      random_state=0).fit(X, y)

    with tempfile.TemporaryDirectory() as tmp:
        path = path or os.path.join(tmp, "wiping_detector.joblib")
        joblib.dump(model, path)
        print(f"saved the model to {path} ({os.path.getsize(path) / 1024:.0f} kB)")

        loaded = joblib.load(path)
        n_new = 5 if SMALL else 20
        X_new, y_new = make_wiping_episodes(n_new, raw=False, random_state=1)
        before = model.predict_events(X_new)
        after = loaded.predict_events(X_new)
        assert all(a == b for a, b in zip(before, after)), "loaded model differs"
        print(f"the loaded model predicts the same events on {n_new} new episodes")

        # a fresh interpreter, as in another application
        out = subprocess.run([sys.executable, "-c", RUNTIME, path, str(n_new)],
                             capture_output=True, text=True, check=True).stdout
        fresh = [ast.literal_eval(line) for line in out.splitlines()]
        expected = [[(lab, float(t)) for lab, t, *_ in ev] for ev in before]
        assert fresh == expected, "the model predicts differently in a new process"
        print("a fresh Python process predicts the same events")

    for i in range(3):
        print(f"episode {i}: labelled {[(lab, round(t, 2)) for lab, t in y_new[i]]}")
        print(f"           detected {[(lab, round(t, 2)) for lab, t, *_ in after[i]]}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", help="where to save the model (default: a "
                        "temporary file, deleted at the end)")
    main(parser.parse_args().model)
