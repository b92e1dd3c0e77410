"""Which channels are forces and torques: by the channel's name, never its first letter.

The thesis's noise floors (σ_f = 0.4 N, σ_τ = 0.08 N m, thesis §4.2.6) are
values in newtons and newton metres. They make sense only for channels that
hold one axis of a force or a torque; a tactile pad, a temperature, an
acceleration or the norm of a wrench has other units or another scale. This
module tells force and torque axes from other channels by their names.

A name is split into tokens at ``_``, ``.``, ``-``, ``/``, ``:`` and spaces
(case does not matter). It is a force or torque axis when exactly one token
(or two neighbouring tokens) names an axis, as listed in
:data:`FORCE_AXES` and :data:`TORQUE_AXES`:

- one token: ``fx``, ``forcex``, ``tx``, ``taux``, ``torquex`` (any of the
  axes x, y, z), also followed by a sensor number (``fx1``);
- two tokens: ``f x``, ``force x``, ``t x``, ``tau x``, ``torque x`` (so
  ``force_x``, ``Force.X``, ``wrench.torque.z``, ``torque-z``);

and every other token is a qualifier from :data:`QUALIFIERS` (``left``,
``right``, ``l``, ``r``, ``ft``, ``wrench``, ``sensor``, ``arm``, ``tool``,
``ee``, ``hand``, each optionally followed by digits) or a number, so that
``left_fx``, ``fx_right``, ``ft1_force_z`` and ``wrench.force.x`` (a ROS
``WrenchStamped`` field) are axes, and ``tactile_left``, ``temp``,
``foot_acc``, ``ft_torque_norm`` (a norm, not an axis), ``f`` or ``mx`` (a
moment or a magnetometer: ambiguous) are not.

All functions are pure and work on names only.
"""

from __future__ import annotations

import re

__all__ = ["FORCE_AXES", "TORQUE_AXES", "QUALIFIERS", "force_torque_kind",
           "THESIS_SIGMA_MIN"]

#: One-token spellings of a force axis (x, y or z after them).
FORCE_AXES = ("f", "force")
#: One-token spellings of a torque axis.
TORQUE_AXES = ("t", "tau", "torque")
#: Tokens that may stand beside an axis name without changing what it is;
#: each may carry a number (``arm2``, ``ft1``).
QUALIFIERS = ("left", "right", "l", "r", "lh", "rh", "ft", "wrench", "sensor",
              "arm", "tool", "ee", "hand", "wrist")
#: The thesis's noise floors (§4.2.6): newtons for forces, newton metres for
#: torques.
THESIS_SIGMA_MIN = {"force": 0.4, "torque": 0.08}

_SPLIT = re.compile(r"[_.\-/:\s]+")
_AXIS = re.compile(r"^(force|tau|torque|f|t)([xyz])(\d*)$")
_QUALIFIER = re.compile(r"^(?:" + "|".join(QUALIFIERS) + r")?\d*$")


def _kind_of(word):
    return "force" if word in FORCE_AXES else "torque"


def force_torque_kind(name) -> str | None:
    """``"force"``, ``"torque"`` or None: what one channel's name says it is.

    Parameters
    ----------
    name : str
        A channel name (anything else is never a force or torque).

    Returns
    -------
    kind : {"force", "torque"} or None

    Examples
    --------
    >>> [force_torque_kind(n) for n in ("fx", "Force_Y", "wrench.torque.z",
    ...                                 "left_tx", "ft1_fz")]
    ['force', 'force', 'torque', 'torque', 'force']
    >>> [force_torque_kind(n) for n in ("tactile_left", "temp", "foot_acc",
    ...                                 "ft_torque_norm", "f", "mx")]
    [None, None, None, None, None, None]
    """
    if not isinstance(name, str):
        return None
    tokens = [t for t in _SPLIT.split(name.strip().lower()) if t]
    found = []
    i = 0
    while i < len(tokens):
        tok = tokens[i]
        m = _AXIS.match(tok)
        if m:
            found.append(_kind_of(m.group(1)))
            i += 1
            continue
        nxt = tokens[i + 1] if i + 1 < len(tokens) else ""
        if (tok in FORCE_AXES + TORQUE_AXES
                and re.fullmatch(r"[xyz]\d*", nxt)):
            found.append(_kind_of(tok))
            i += 2
            continue
        if not _QUALIFIER.match(tok):
            return None
        i += 1
    return found[0] if len(found) == 1 else None
