"""Small seeded synthetic episodes with known event shapes, for fast tests."""

import numpy as np
import pandas as pd

CHANNELS = ("fx", "fy", "fz", "tx", "ty", "tz")

# label -> (channel index, shape)
SHAPES = {
    "bump": (0, 3.0 * np.sin(np.linspace(0, np.pi, 12))),
    "step": (2, np.r_[np.zeros(4), np.linspace(0, 2.5, 6), np.full(4, 2.5)]),
    "wave": (4, 0.6 * np.sin(np.linspace(0, 2 * np.pi, 14))),
}


def make_toy_events(n_episodes=40, *, length=150, rate=25.0, seed=0,
                    frames=True, p_event=0.5, labels=("bump", "step", "wave")):
    """Noise episodes with randomly placed event shapes; timed labels."""
    rng = np.random.RandomState(seed)
    X, y = [], []
    for _ in range(n_episodes):
        x = rng.normal(0.0, 0.05, (length, 6))
        x[:, 3:] *= 0.2
        events = []
        slots = rng.permutation(np.arange(10, length - 30, 35))
        for k, lab in enumerate(labels):
            if rng.rand() < p_event:
                ch, shape = SHAPES[lab]
                start = int(slots[k]) + rng.randint(0, 5)
                x[start:start + len(shape), ch] += shape * rng.uniform(0.8, 1.2)
                events.append((lab, (start + len(shape) / 2) / rate))
        events.sort(key=lambda e: e[1])
        t = np.arange(length) / rate
        X.append(pd.DataFrame(x, index=pd.Index(t, name="time"),
                              columns=list(CHANNELS)) if frames else x)
        y.append(events)
    return X, y
