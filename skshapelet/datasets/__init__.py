"""Data sets: the simulated wiping episodes and the real HIRO snap assembly data.

- :func:`make_wiping_episodes` simulates the thesis's wiping setup (thesis §3.3):
  500 Hz sensor-frame readings with the payload's weight, or the gravity-free
  25 Hz task-frame form the learner sees, with timed contact events.
- :func:`load_hiro_snap_assembly` reads the real HIRO snap assembly recordings
  (ODbL) from a folder outside the package and returns the crops of their fixed
  evaluation protocol as episodes with timed events.
- :func:`make_contact_episodes` builds synthetic events of known structure
  (oscillating, double contacts, ramps, look-alikes, confounds) for
  precision studies.
- :func:`make_gripper_episodes` builds pick-and-place episodes with channels
  that are not forces or torques and labels a shapelet cannot represent
  (an absence, a software tag, two labels that always co-occur).
"""

from ._contacts import CONTACT_KINDS, make_contact_episodes
from ._gripper import GRIPPER_KINDS, make_gripper_episodes
from ._hiro import load_hiro_snap_assembly
from ._wiping import make_wiping_episodes

__all__ = ["CONTACT_KINDS", "GRIPPER_KINDS", "load_hiro_snap_assembly",
           "make_contact_episodes", "make_gripper_episodes", "make_wiping_episodes"]
