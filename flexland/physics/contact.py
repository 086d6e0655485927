"""Impact contact, seed 000 eq (6): F = max(0, k g^r + STEP(g, 0, 0, d_max, c_max) dg/dt)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from flexland.physics.mathops import step_cubic


@dataclass(frozen=True)
class ContactParams:
    stiffness_n_m_r: float  # k [N/m^r]
    exponent: float  # r [-]
    full_damping_penetration_m: float  # d_max [m]
    max_damping_n_s_m: float  # c_max [N s/m]


def impact_force_n(g, g_dot, p: ContactParams, xp=np):
    """Normal force for penetration ``g`` [m] (> 0 in contact) and its rate [m/s]."""
    gp = xp.maximum(g, 0.0)
    damping = step_cubic(gp, 0.0, 0.0, p.full_damping_penetration_m, p.max_damping_n_s_m, xp)
    return xp.maximum(p.stiffness_n_m_r * xp.power(gp, p.exponent) + damping * g_dot, 0.0)


def impact_elastic_energy_j(g, p: ContactParams):
    gp = np.maximum(np.asarray(g, dtype=float), 0.0)
    return p.stiffness_n_m_r * gp ** (p.exponent + 1.0) / (p.exponent + 1.0)


def impact_elastic_force_n(g, p: ContactParams, xp=np):
    return p.stiffness_n_m_r * xp.power(xp.maximum(g, 0.0), p.exponent)
