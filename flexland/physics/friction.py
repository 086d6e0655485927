"""STEP friction, seed 000 eq (7) (ADAMS convention: v_s static < v_d dynamic transition).

mu(|v|) rises from 0 at v = 0 to mu_s at v_s (cubic STEP), falls to mu_d at v_d, and stays
mu_d beyond; the force opposes the sliding velocity: F = -sign(v) mu(|v|) N.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from flexland.physics.mathops import step_cubic


@dataclass(frozen=True)
class FrictionParams:
    static_coefficient: float  # mu_s
    dynamic_coefficient: float  # mu_d
    static_transition_velocity_m_s: float  # v_s
    dynamic_transition_velocity_m_s: float  # v_d (> v_s)


def friction_coefficient(v, p: FrictionParams, xp=np):
    """Signed coefficient: negative for positive sliding velocity (the force opposes v)."""
    speed = xp.abs(v)
    vs, vd = p.static_transition_velocity_m_s, p.dynamic_transition_velocity_m_s
    mu = step_cubic(speed, 0.0, 0.0, vs, p.static_coefficient, xp) + step_cubic(
        speed, vs, 0.0, vd, p.dynamic_coefficient - p.static_coefficient, xp
    )
    return -xp.sign(v) * mu


def friction_force_n(v, normal_force_n, p: FrictionParams, xp=np):
    return friction_coefficient(v, p, xp) * normal_force_n
