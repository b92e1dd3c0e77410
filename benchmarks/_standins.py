"""Synthetic stand-ins for the real data sets of issue 24 that the project has not seen.

Each generator reproduces one failure mode reported on real recordings, not the
recordings themselves (their statistics are unknown here); they exist to test
whether a change of the method helps *for a reason*, and are deliberately
unlike the simulator:

- :func:`make_pickplace`: 20 Hz, six channels named as a pick-and-place logger
  names them (``force_norm``, ``torque_norm``, ``lin_speed``, ``ang_speed``,
  ``tactile_left``, ``tactile_right``); ``collision`` is a short (0.10-0.25 s),
  low-amplitude (3-6 noise standard deviations) transient on the force and
  torque norms, in a stream whose carrying phase has motion-induced inertial
  wobble; ``slip`` is a pad-pressure drop; ``bump`` a slower, larger contact.
- :func:`make_gait`: 100 Hz, nine gyroscope channels (three IMUs x three
  axes); ``gait_start`` and ``gait_stop`` are the beginning and the end of a
  stride oscillation (0.8-1.2 Hz, amplitude and phase varying), ``turn`` a
  yaw-rate bump during walking.
- :func:`make_bimanual`: 100 Hz, twelve F/T channels (``left_fx`` ...
  ``right_tz``); an episode runs the first k phases of grasp -> lift -> place
  -> release, each a smooth step of 0.3-1.0 s on several channels with a
  slowly drifting sensor offset; the labels are the phase changes.

Every generator returns ``X`` (list of DataFrames, time index in s) and timed
``y`` (list of ``(label, time)``).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from sklearn.utils import check_random_state

from skshapelet.datasets._shapes import pulse as _pulse
from skshapelet.datasets._shapes import smooth_step as _step


def _frame(x, t, columns):
    return pd.DataFrame(x, index=pd.Index(t, name="time"), columns=list(columns))


PICKPLACE_CHANNELS = ("force_norm", "torque_norm", "lin_speed", "ang_speed",
                      "tactile_left", "tactile_right")


def make_pickplace(n_episodes=200, *, p_event=0.5, rate=20.0, random_state=None):
    """Pick-and-place at 20 Hz with short low-amplitude collisions."""
    rng = check_random_state(random_state)
    n = int(round(20.0 * rate))
    t = np.arange(n) / rate
    X, y = [], []
    for _ in range(n_episodes):
        x = np.zeros((n, 6))
        noise = (0.3, 0.03, 0.004, 0.01, 0.004, 0.004)
        for c, s in enumerate(noise):
            x[:, c] = rng.normal(0, s, n)
        grasp = rng.uniform(2.5, 3.5)
        lift = grasp + rng.uniform(0.8, 1.2)
        place = rng.uniform(17.0, 18.5)
        hold = _step(t - grasp, 0.4) * (1 - _step(t - place, 0.4))
        load = _step(t - lift, 0.5) * (1 - _step(t - place, 0.5))
        mass = rng.uniform(3.0, 6.0)
        x[:, 0] += mass * load + 2.0  # the norm of a biased sensor
        x[:, 1] += 0.1 * mass * load + 0.2
        x[:, 4] += 0.1 * hold
        x[:, 5] += 0.1 * hold
        # the carry: 2-4 moves, each an acceleration and a deceleration whose
        # inertial loads wobble the norms (not events)
        moving = np.zeros(n)
        for start in np.sort(rng.uniform(lift + 0.5, place - 2.0, rng.randint(2, 5))):
            d = rng.uniform(1.0, 2.0)
            moving += _pulse(t - start, d)
            acc = _pulse(t - start, d / 2) - _pulse(t - start - d / 2, d / 2)
            x[:, 0] += 0.8 * mass * 0.1 * acc
            x[:, 1] += 0.05 * mass * 0.1 * acc
        x[:, 2] += 0.25 * np.minimum(moving, 1.0)
        x[:, 3] += 0.3 * np.minimum(moving, 1.0) * rng.uniform(0.5, 1.0)
        events = []
        slots = rng.permutation(np.arange(lift + 1.5, place - 1.0, 3.0))
        kinds = [k for k in ("collision", "slip", "bump") if rng.rand() < p_event]
        for k, slot in zip(kinds, slots):
            at = float(slot + rng.uniform(0.0, 0.6))
            if k == "collision":
                width = rng.uniform(0.10, 0.25)
                amp = rng.uniform(3.0, 6.0)
                x[:, 0] += amp * 0.3 * _pulse(t - at, width)
                x[:, 1] += amp * 0.03 * _pulse(t - at, width) * rng.choice([-1, 1])
                x[:, 2] -= 0.02 * _pulse(t - at, 2 * width)
                events.append(("collision", at + width / 2))
            elif k == "slip":
                amp = rng.uniform(0.6, 1.0)
                x[:, 4] -= amp * 0.03 * _pulse(t - at, 0.6)
                x[:, 5] -= amp * 0.015 * _pulse(t - at, 0.6)
                x[:, 0] -= amp * 0.6 * _pulse(t - at - 0.1, 0.6)
                events.append(("slip", at + 0.3))
            else:
                amp = rng.uniform(0.8, 1.2)
                x[:, 0] += amp * 3.0 * _pulse(t - at, 0.8)
                x[:, 1] += amp * 0.3 * _pulse(t - at, 0.8)
                events.append(("bump", at + 0.4))
        events.sort(key=lambda e: e[1])
        X.append(_frame(x, t, PICKPLACE_CHANNELS))
        y.append(events)
    return X, y


GAIT_CHANNELS = tuple(f"gyro_{s}_{a}" for s in ("pelvis", "thigh", "shank")
                      for a in "xyz")


def make_gait(n_episodes=200, *, p_event=0.5, rate=100.0, random_state=None):
    """Gait at 100 Hz on nine gyroscopes: starts, stops, turns.

    Subjects differ (amplitude 0.4-1.6, per-channel gains +-40 %, stride
    0.7-1.3 Hz); a stop fades out over 0.3-2 s into a slow sway; half of the
    walking episodes slow down to 30-50 % of their amplitude for a while
    without stopping (a look-alike of a stop).
    """
    rng = check_random_state(random_state)
    n = int(round(16.0 * rate))
    t = np.arange(n) / rate
    gains = np.array([[0.3, 0.2, 0.15], [2.0, 0.4, 0.3], [3.0, 0.5, 0.4]])
    X, y = [], []
    for _ in range(n_episodes):
        x = rng.normal(0, 0.05, (n, 9))
        start = rng.uniform(2.0, 5.0) if rng.rand() < p_event else -10.0
        stop = rng.uniform(10.5, 14.0) if rng.rand() < p_event else 99.0
        f = rng.uniform(0.7, 1.3)
        phase = rng.uniform(0, 2 * np.pi)
        ramp_in, ramp_out = rng.uniform(0.5, 1.5), rng.uniform(0.3, 2.0)
        envelope = _step(t - start, ramp_in) * (1 - _step(t - stop, ramp_out))
        if rng.rand() < 0.5:  # a slow-down that is not a stop
            at = rng.uniform(max(start, 0) + 2.0, max(start, 0) + 5.0)
            depth = rng.uniform(0.5, 0.7)
            envelope *= 1 - depth * _pulse(t - at, rng.uniform(2.0, 4.0))
        amp = rng.uniform(0.4, 1.6)
        g = gains * rng.uniform(0.6, 1.4, gains.shape)
        sway = 0.1 * np.sin(2 * np.pi * rng.uniform(0.2, 0.4) * t)
        for s in range(3):
            for a in range(3):
                lag = 0.3 * s + 0.5 * a
                h = np.sin(2 * np.pi * f * t + phase + lag) + 0.3 * np.sin(
                    4 * np.pi * f * t + phase + 2 * lag)
                x[:, 3 * s + a] += amp * g[s, a] * envelope * h + sway * g[s, a]
        events = []
        if start > 0:
            events.append(("gait_start", float(start + ramp_in / 2)))
        if stop < 50:
            events.append(("gait_stop", float(stop + ramp_out / 2)))
        lo, hi = max(start, 0.0) + 2.0, min(stop, 16.0) - 2.5
        if hi > lo and rng.rand() < p_event:
            at = rng.uniform(lo, hi)
            d = rng.uniform(1.0, 2.0)
            sign = rng.choice([-1, 1])
            for s in range(3):
                x[:, 3 * s + 2] += sign * (1.0 + 0.3 * s) * amp * _pulse(t - at, d)
            events.append(("turn", float(at + d / 2)))
        events.sort(key=lambda e: e[1])
        X.append(_frame(x, t, GAIT_CHANNELS))
        y.append(events)
    return X, y


BIMANUAL_CHANNELS = tuple(f"{side}_{a}" for side in ("left", "right")
                          for a in ("fx", "fy", "fz", "tx", "ty", "tz"))
PHASES = ("grasp", "lift", "place", "release")


def make_bimanual(n_episodes=200, *, rate=100.0, random_state=None):
    """Bimanual F/T at 100 Hz: the changes between the phases of a joint lift.

    Noise (0.5 N, 0.05 N m) above the thesis's floors, a drifting offset,
    phase changes of 0.3-2.5 s, squeeze 2-10 N and load 2-15 N, and the
    carrying motion's inertial wobble on every channel while lifted.
    """
    rng = check_random_state(random_state)
    n = int(round(16.0 * rate))
    t = np.arange(n) / rate
    torque = [3, 4, 5, 9, 10, 11]
    X, y = [], []
    for _ in range(n_episodes):
        x = rng.normal(0, 0.5, (n, 12))
        x[:, torque] *= 0.1
        # a drifting offset (a warm sensor), a random walk per channel
        drift = np.cumsum(rng.normal(0, 0.02, (n, 12)), axis=0)
        drift[:, torque] *= 0.1
        x += drift
        k = rng.randint(0, 5)  # the first k phases happen
        times = 1.0 + np.cumsum(rng.uniform(2.0, 3.2, 4))
        squeeze, mass = rng.uniform(2, 10), rng.uniform(2, 15)
        events = []
        profile = np.zeros((4, n))
        for i in range(k):
            width = rng.uniform(0.3, 2.5)
            profile[i] = _step(t - times[i], width)
            events.append((PHASES[i], float(times[i] + width / 2)))
        grip = profile[0] * (1 - profile[3])
        load = profile[1] * (1 - profile[2])
        wobble = np.zeros((n, 12))
        for c in range(12):
            f = rng.uniform(0.3, 1.0)
            wobble[:, c] = 0.15 * mass * np.sin(2 * np.pi * f * t + rng.uniform(0, 6))
        wobble[:, torque] *= 0.1
        x += wobble * load[:, None]
        for side, sign in ((0, 1.0), (6, -1.0)):
            x[:, side + 0] += sign * squeeze * grip
            x[:, side + 2] -= 0.5 * mass * load
            x[:, side + 4] += sign * 0.05 * mass * load
            x[:, side + 3] += 0.02 * squeeze * grip
        X.append(_frame(x, t, BIMANUAL_CHANNELS))
        y.append(events)
    return X, y


STANDINS = {"pickplace": make_pickplace, "gait": make_gait,
            "bimanual": make_bimanual}
