"""Elastomer shock absorber (ESA) of the lever-spring gear, seed 004 §3.2.2.

Stiffness from Shore hardness (eqs 14-21):

* G = 0.117 exp(0.03 HA) MPa (eq 14, polyurethane, empirical [39]);
* E_c = i G (eq 15) with the shape coefficient i = 3.6 (1 + 2.22 S^2) (eq 16) and the
  shape factor S = a b / (2 (a + b) h) (eq 17: loaded area over free area);
* K_c = E_c a b / h (eq 18);
* the "capsule" cross-section (a rectangle m x n with two half-discs of diameter n) is
  replaced by the rectangle of equal area: a = pi n / 4 + m, b = n (eq 19).

With m = 200 mm, n = 128 mm, h = 100 mm and 65A these give a = 300.53 mm, i = 5.210,
G = 0.822 MPa, E_c = 4.284 MPa and K_c = 1648 N/mm (the paper's numbers; tests reproduce
them from the relations).

Force law (compression ``s`` > 0 [m], rate ``v`` = ds/dt [m/s], force resisting compression
positive [N]), branch-free so that it can be compiled to an exudyn symbolic function:

    F = K_c s + K_q max(s - s_knee, 0)^2 + c v

The quadratic term is the optional stiffening the paper measured beyond ~40 mm (Fig. 11a:
"increases a little faster" than the linear fit; the paper gives no numbers, so the
coefficient is a labelled case input, 0 = off). The spring is two-sided like the paper's
linear model (eq 4).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

MPA = 1.0e6


def shear_modulus_pa(shore_a):
    """Eq 14: G = 0.117 exp(0.03 HA) MPa, returned in Pa (a parameter, numpy only)."""
    return 0.117 * MPA * np.exp(0.03 * np.asarray(shore_a, dtype=float))


def capsule_equivalent_rectangle_m(length_m: float, width_m: float) -> tuple[float, float]:
    """Eq 19: capsule of straight length m and width n -> rectangle a = pi n/4 + m, b = n."""
    return math.pi * width_m / 4.0 + length_m, width_m


def shape_factor(a_m: float, b_m: float, height_m: float) -> float:
    """Eq 17: S = a b / (2 (a + b) h), loaded area over free (bulging) area."""
    return a_m * b_m / (2.0 * (a_m + b_m) * height_m)


def shape_coefficient(s: float) -> float:
    """Eq 16: i = 3.6 (1 + 2.22 S^2) (rectangular block in compression)."""
    return 3.6 * (1.0 + 2.22 * s * s)


@dataclass(frozen=True)
class CapsuleESA:
    """Geometry and hardness of one capsule-section elastomer block."""

    shore_a: float
    length_m: float  # m: straight part of the capsule
    width_m: float  # n: capsule width (= diameter of the round ends)
    height_m: float  # h: block height (compression direction)

    def rectangle_m(self) -> tuple[float, float]:
        return capsule_equivalent_rectangle_m(self.length_m, self.width_m)

    def shape_factor(self) -> float:
        a, b = self.rectangle_m()
        return shape_factor(a, b, self.height_m)

    def shape_coefficient(self) -> float:
        return shape_coefficient(self.shape_factor())

    def shear_modulus_pa(self) -> float:
        return float(shear_modulus_pa(self.shore_a))

    def compression_modulus_pa(self) -> float:
        """Eq 15: E_c = i G."""
        return self.shape_coefficient() * self.shear_modulus_pa()

    def compression_stiffness_n_m(self) -> float:
        """Eq 18: K_c = E_c a b / h."""
        a, b = self.rectangle_m()
        return self.compression_modulus_pa() * a * b / self.height_m


@dataclass(frozen=True)
class ESAParams:
    stiffness_n_m: float  # K_c
    damping_n_s_m: float  # c_1
    knee_m: float = 0.04  # onset of the optional stiffening
    stiffening_n_m2: float = 0.0  # K_q; 0 = linear (the paper's model)


def esa_elastic_force_n(s, p: ESAParams, xp=np):
    """K_c s + K_q max(s - s_knee, 0)^2."""
    over = xp.maximum(s - p.knee_m, 0.0)
    return p.stiffness_n_m * s + p.stiffening_n_m2 * over * over


def esa_force_n(s, v, p: ESAParams, xp=np):
    """Elastic force plus the linear damper c v (eq 4 with the optional stiffening)."""
    return esa_elastic_force_n(s, p, xp) + p.damping_n_s_m * v


def esa_elastic_energy_j(s, p: ESAParams):
    """Integral of the elastic force from 0 to s (numpy)."""
    s = np.asarray(s, dtype=float)
    over = np.maximum(s - p.knee_m, 0.0)
    return 0.5 * p.stiffness_n_m * s * s + p.stiffening_n_m2 * over**3 / 3.0


def esa_dissipated_power_w(v, p: ESAParams):
    """Power absorbed by the damper, c v^2 (>= 0)."""
    v = np.asarray(v, dtype=float)
    return p.damping_n_s_m * v * v


def tangent_stiffness_n_m(s, p: ESAParams):
    """dF/ds of the elastic force (the slope the paper reads off Fig. 11a)."""
    s = np.asarray(s, dtype=float)
    return p.stiffness_n_m + 2.0 * p.stiffening_n_m2 * np.maximum(s - p.knee_m, 0.0)


# --- hysteresis (seed 004 §5.1.1 future work: "Bouc-Wen ... and Maxwell models") ------------
@dataclass(frozen=True)
class MaxwellParams:
    """A Maxwell branch (spring k_m in series with a damper c_m) in parallel with the ESA: the
    catalog's ``elastomer_hysteresis`` extension. Internal state u = damper elongation;
    branch force k_m (s - u) = c_m du/dt."""

    stiffness_n_m: float
    damping_n_s_m: float

    @property
    def relaxation_time_s(self) -> float:
        return self.damping_n_s_m / self.stiffness_n_m


def maxwell_force_n(s, u, p: MaxwellParams, xp=np):
    return p.stiffness_n_m * (s - u)


def maxwell_internal_rate(s, u, p: MaxwellParams):
    """du/dt = k_m (s - u) / c_m."""
    return p.stiffness_n_m * (s - u) / p.damping_n_s_m


def maxwell_energy_j(s, u, p: MaxwellParams):
    d = np.asarray(s, dtype=float) - np.asarray(u, dtype=float)
    return 0.5 * p.stiffness_n_m * d * d


def maxwell_dissipated_power_w(s, u, p: MaxwellParams):
    f = maxwell_force_n(np.asarray(s, float), np.asarray(u, float), p)
    return f * f / p.damping_n_s_m


@dataclass(frozen=True)
class BoucWenParams:
    """Bouc-Wen hysteretic ESA, F = alpha k s + (1 - alpha) k z + c s', with the hysteretic
    displacement z: dz/dt = s' (1 - (beta sign(s' z) + gamma) |z / z_y|^n) (A = 1, so z
    saturates at z_y when beta + gamma = 1). Rate-independent: a different physics from the
    Maxwell branch, used as an independent truth model of elastomer hysteresis."""

    stiffness_n_m: float  # k (the linear ESA stiffness)
    damping_n_s_m: float  # c
    alpha: float = 0.6  # post-yield / elastic stiffness ratio
    yield_displacement_m: float = 0.02
    beta: float = 0.5
    gamma: float = 0.5
    n: float = 1.5


def bouc_wen_rate(sd, z, p: BoucWenParams):
    r = np.abs(z / p.yield_displacement_m) ** p.n
    return sd * (1.0 - (p.beta * np.sign(sd * z) + p.gamma) * r)


def bouc_wen_force_n(s, sd, z, p: BoucWenParams):
    return p.alpha * p.stiffness_n_m * s + (1.0 - p.alpha) * p.stiffness_n_m * z + p.damping_n_s_m * sd


def bouc_wen_stored_energy_j(s, z, p: BoucWenParams):
    """Elastic energy of both springs (the hysteretic one stores (1 - alpha) k z^2 / 2)."""
    return 0.5 * p.stiffness_n_m * (p.alpha * np.asarray(s) ** 2 + (1.0 - p.alpha) * np.asarray(z) ** 2)


def bouc_wen_dissipated_power_w(sd, z, zd, p: BoucWenParams):
    """(1 - alpha) k z (s' - z') + c s'^2 (>= 0 for beta >= |gamma|)."""
    return (1.0 - p.alpha) * p.stiffness_n_m * z * (sd - zd) + p.damping_n_s_m * sd * sd
