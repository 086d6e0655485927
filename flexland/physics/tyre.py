"""Tyre as a vertical spring-damper that never pulls (seed 004 eq 3, Table 1).

Deflection ``d`` = runway elevation minus wheel bottom [m] (> 0 in contact), rate ``d_dot``
[m/s]; force on the wheel, upward positive [N]:

    F = max(0, k max(d, 0) + c d_dot H(d)),   H(d) = (1 + sign d) / 2

* out of contact (d < 0) the force is zero even when the wheel moves towards the ground;
* in contact a fast rebound whose damper term exceeds the spring term gives zero, not a
  pull (the tyre lifts off the runway instead of sticking to it: the paper's
  "F_ground is never less than zero", §2.4.2).

Branch-free: only ``xp.maximum`` and ``xp.sign``, so the same law runs in numpy and as an
exudyn symbolic user function. Dissipated power (F - k d+) d_dot is >= 0 in every state.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class TyreParams:
    stiffness_n_m: float  # k_2
    damping_n_s_m: float  # c_2


def contact_indicator(d, xp=np):
    """H(d): 1 in contact, 0 out of contact, 1/2 exactly at touch."""
    return 0.5 * (1.0 + xp.sign(d))


def tyre_force_n(d, d_dot, p: TyreParams, xp=np):
    """Vertical tyre force (>= 0) for deflection ``d`` and deflection rate ``d_dot``."""
    spring = p.stiffness_n_m * xp.maximum(d, 0.0)
    damper = p.damping_n_s_m * d_dot * contact_indicator(d, xp)
    return xp.maximum(spring + damper, 0.0)


def tyre_elastic_energy_j(d, p: TyreParams):
    d = np.maximum(np.asarray(d, dtype=float), 0.0)
    return 0.5 * p.stiffness_n_m * d * d


def tyre_dissipated_power_w(d, d_dot, p: TyreParams):
    """(F - k d+) d_dot: the damper's work rate, or the stored energy released without
    work when the force is clipped at zero (>= 0 in both cases)."""
    d = np.asarray(d, dtype=float)
    f = tyre_force_n(d, d_dot, p)
    return (f - p.stiffness_n_m * np.maximum(d, 0.0)) * np.asarray(d_dot, dtype=float)
