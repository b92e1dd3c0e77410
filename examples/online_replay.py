"""Replay a recording through the online detector, sample by sample (thesis §3.5).

``detector.stream()`` returns an ``OnlineEventDetector``. Feed it samples as they
arrive with ``update(samples, timestamps)``; it returns the events confirmed by
them, each with its delay: the time from the event (the middle of the match) to
the sample that confirmed it. A match is confirmed once the whole shapelet and
half a shapelet length after it have been seen, so the delay is about one
shapelet length (thesis §4.6). ``flush()`` ends the stream. The events equal
``predict_events`` on the whole recording, whatever the chunking.

Run ``python examples/online_replay.py``; ``SKSHAPELET_EXAMPLES_SMALL=1`` makes it
smaller and faster.

The online detector needs samples at the detector's rate (here 25 Hz, task
frame). ``Downsampler`` filters with zero phase (it looks ahead) and cannot run
online; on a robot, filter causally before ``update`` (see docs/online.md).
"""

import os
import time

import numpy as np

from skshapelet import WeakShapeletEventDetector
from skshapelet.datasets import make_wiping_episodes

SMALL = os.environ.get("SKSHAPELET_EXAMPLES_SMALL") == "1"


def main():
    X, y = make_wiping_episodes(50 if SMALL else 120, raw=False, random_state=0)
    print(f"data: {len(X)} of the 520 simulated episodes"
          f"{' (SKSHAPELET_EXAMPLES_SMALL=1)' if SMALL else ''}, cheap settings "
          "(shapelets of at most 1.2 s, 2 lengths, fixed delta 0.2)")
    detector = WeakShapeletEventDetector(max_length=30, n_lengths=2, threshold=0.2,
                                         random_state=0).fit(X, y)

    # "recordings" the model has never seen, played back one after the other
    X_new, y_new = make_wiping_episodes(3 if SMALL else 6, raw=False,
                                        random_state=1)
    for episode, labelled in zip(X_new, y_new):
        print(f"\nreplaying {len(episode)} samples ({episode.index[-1]:.1f} s); "
              f"labelled: {[(lab, round(t, 2)) for lab, t in labelled]}")
        online = detector.stream()
        streamed = []
        times = episode.index.to_numpy()
        values = episode.to_numpy()
        start = time.perf_counter()
        for t, sample in zip(times, values):  # one sample at a time, as from ROS
            for label, t_event, distance, delay in online.update(sample, t):
                print(f"  t={t:6.2f} s  {label:18s} at {t_event:6.2f} s "
                      f"(distance {distance:.3f}, delay {delay:.2f} s)")
                streamed.append((label, t_event, distance))
        for label, t_event, distance, delay in online.flush():
            print(f"  end of stream  {label:18s} at {t_event:6.2f} s "
                  f"(delay {delay:.2f} s)")
            streamed.append((label, t_event, distance))
        per_sample = (time.perf_counter() - start) / len(times)

        batch = [tuple(e[:3]) for e in detector.predict_events([episode])[0]]
        assert sorted(streamed, key=lambda e: (e[1], e[0])) == batch
        print(f"  = predict_events on the whole recording; "
              f"{per_sample * 1e6:.0f} us per sample")

    # chunks of any size give the same events
    online = detector.stream()
    episode = X_new[0]
    chunks = np.array_split(np.arange(len(episode)), 7)
    events = [e for idx in chunks
              for e in online.update(episode.to_numpy()[idx],
                                     episode.index.to_numpy()[idx])]
    events += online.flush()
    batch = detector.predict_events([episode])[0]
    assert sorted((e[:3] for e in events), key=lambda e: (e[1], e[0])) == [
        tuple(e[:3]) for e in batch]
    print("\nfeeding the first recording in 7 chunks gives the same events")


if __name__ == "__main__":
    main()
