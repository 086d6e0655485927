"""Reference drop rig (DESIGN.md): one leg's share of the 5.2 t rocket in a drop tower.

Coordinates point down: x1 carriage, x3 structure node (top of the buffer), x2 footpad.
With ``structure.compliance_m_n = 0`` the structure is rigid (x3 = x1) and the rig is the
2-DOF model of DESIGN.md; a positive compliance inserts a series spring with a modal mass
between carriage and buffer (the lumped ``structural_flexibility`` extension).

    M  x1'' = M g  - F_c                      (F_c: series structure force, = F_b if rigid)
    ms x3'' = ms g + F_c - F_b(s, s'),  s = x3 - x2
    mu x2'' = mu g + F_b - F_g(x2, x2')
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from flexland.case import quantity, section
from flexland.physics import contact, oleo
from flexland.systems.common import Limits, Reference


@dataclass(frozen=True, kw_only=True)
class Carriage:
    mass_kg: float = quantity(gt=0, doc="carriage mass M (one leg's share of 5.2 t)")


@dataclass(frozen=True, kw_only=True)
class Footpad:
    mass_kg: float = quantity(gt=0, doc="unsprung mass m_u: piston rod + footpad")


@dataclass(frozen=True, kw_only=True)
class Drop:
    touchdown_velocity_m_s: float = quantity(ge=0, lt=50, doc="v0 at touchdown, downward")
    gravity_m_s2: float = quantity(9.81, ge=0, lt=100)


@dataclass(frozen=True, kw_only=True)
class Buffer:
    air_area_m2: float = quantity(gt=0)
    precharge_pressure_pa: float = quantity(gt=0)
    atmospheric_pressure_pa: float = quantity(101325.0, ge=0)
    air_height_m: float = quantity(gt=0, doc="initial air chamber height H0")
    polytropic_exponent: float = quantity(1.1, ge=1.0, le=1.67)
    oil_density_kg_m3: float = quantity(gt=0)
    hydraulic_area_m2: float = quantity(gt=0)
    discharge_coefficient: float = quantity(gt=0, le=1.0)
    orifice_area_compression_m2: float = quantity(gt=0)
    orifice_area_extension_m2: float = quantity(gt=0)
    seal_friction_n: float = quantity(ge=0)
    friction_velocity_scale_m_s: float = quantity(0.01, gt=0)
    end_stop_stiffness_n_m: float = quantity(gt=0)
    max_stroke_m: float = quantity(gt=0)

    def validate(self) -> str | None:
        if self.air_height_m <= self.max_stroke_m:
            return (f"key 'buffer.air_height_m' = {self.air_height_m!r}: expected > "
                    f"buffer.max_stroke_m ({self.max_stroke_m!r}), else the gas is crushed")
        if self.precharge_pressure_pa <= self.atmospheric_pressure_pa:
            return (f"key 'buffer.precharge_pressure_pa' = {self.precharge_pressure_pa!r}: "
                    f"expected > atmospheric_pressure_pa ({self.atmospheric_pressure_pa!r})")
        return None

    def params(self) -> oleo.OleoParams:
        return oleo.OleoParams(**{k: getattr(self, k) for k in oleo.OleoParams.__dataclass_fields__})


@dataclass(frozen=True, kw_only=True)
class Ground:
    stiffness_n_m_r: float = quantity(gt=0, doc="k in k g^r [N/m^r]")
    exponent: float = quantity(1.5, ge=1.0, le=3.0)
    full_damping_penetration_m: float = quantity(gt=0, doc="d_max of eq 6")
    max_damping_n_s_m: float = quantity(ge=0, doc="c_max of eq 6")

    def params(self) -> contact.ContactParams:
        return contact.ContactParams(self.stiffness_n_m_r, self.exponent,
                                     self.full_damping_penetration_m, self.max_damping_n_s_m)


@dataclass(frozen=True, kw_only=True)
class Structure:
    """Structure between carriage and buffer. Rigid unless a compliance (lumped model) or a
    flexible part (``--model flexible``) is given."""

    compliance_m_n: float = quantity(0.0, ge=0, doc="series compliance 1/k; 0 = rigid")
    modal_mass_kg: float = quantity(5.0, gt=0, doc="mass at the buffer top (lumped model)")
    damping_ratio: float = quantity(0.02, ge=0, lt=1, doc="structural damping ratio")
    part: str = quantity("", doc="part file of the flexible structure (--model flexible)")
    n_modes: int = quantity(8, ge=0, le=200, doc="fixed-interface CB modes of that part")


@dataclass(frozen=True, kw_only=True)
class Simulation:
    end_time_s: float = quantity(0.5, gt=0, le=100)
    step_s: float = quantity(1e-4, gt=0, le=1e-2)
    output_step_s: float = quantity(1e-4, gt=0, le=1e-1)
    solver: str = quantity("generalized_alpha", choices=("generalized_alpha", "trapezoidal", "rk4"))
    force_path: str = quantity("symbolic", choices=("symbolic", "python"),
                               doc="user-function path: compiled symbolic or Python reference")


@dataclass(frozen=True, kw_only=True)
class DropRigCase:
    system: str = quantity(choices=("drop_rig",))
    carriage: Carriage = field(default_factory=lambda: Carriage(1300.0))
    footpad: Footpad = field(default_factory=lambda: Footpad(20.0))
    drop: Drop = field(default_factory=lambda: Drop(2.0))
    buffer: Buffer = None  # type: ignore[assignment]
    ground: Ground = None  # type: ignore[assignment]
    structure: Structure = section(Structure)
    simulation: Simulation = section(Simulation)
    reference: Reference | None = None
    limits: Limits = section(Limits)
    name: str = quantity("drop_rig")
    description: str = quantity("")
    source_dir: str = quantity("", doc="set by the loader: directory of the case file")

    def validate(self) -> str | None:
        if self.buffer is None:
            return "missing key 'buffer'"
        if self.ground is None:
            return "missing key 'ground'"
        if self.simulation.output_step_s < self.simulation.step_s:
            return (f"key 'simulation.output_step_s' = {self.simulation.output_step_s!r}: "
                    f"expected >= simulation.step_s ({self.simulation.step_s!r})")
        return None


# --- channels -------------------------------------------------------------------------
CHANNEL_UNITS = {
    "accel": "m/s^2",  # carriage vertical acceleration, positive up
    "strut_force": "N",  # buffer axial force, compression positive
    "stroke": "m",  # buffer compression
    "stroke_rate": "m/s",
    "ground_force": "N",  # vertical footpad contact force
    "carriage_displacement": "m",  # downward
    "footpad_displacement": "m",  # downward = ground penetration
    "energy_kinetic": "J",
    "energy_potential": "J",  # gravity + gas + end stop + ground elastic + structure
    "energy_dissipated": "J",
    "energy_error": "J",  # total - initial
}


def initial_energy_j(case: DropRigCase) -> float:
    """Kinetic energy at touchdown, the scale of the energy-balance error."""
    m_total = case.carriage.mass_kg + case.footpad.mass_kg + _structure_mass(case)
    return 0.5 * m_total * case.drop.touchdown_velocity_m_s**2


def _structure_mass(case: DropRigCase) -> float:
    return case.structure.modal_mass_kg if case.structure.compliance_m_n > 0 else 0.0


def series_stiffness_damping(case: DropRigCase) -> tuple[float, float]:
    """Series spring k = 1/compliance and damper c = 2 zeta sqrt(k m_s)."""
    k = 1.0 / case.structure.compliance_m_n
    c = 2.0 * case.structure.damping_ratio * np.sqrt(k * case.structure.modal_mass_kg)
    return k, c


def channels_from_states(case: DropRigCase, t, x1, v1, x3, v3, x2, v2, dissipated_j=None):
    """All named channels from sampled states (arrays). ``x3 = x1`` when rigid.

    ``dissipated_j``: accumulated dissipation if the integrator tracked it; otherwise it is
    integrated here from the sampled dissipative powers (trapezoid).
    """
    bp, gp = case.buffer.params(), case.ground.params()
    g = case.drop.gravity_m_s2
    M, mu = case.carriage.mass_kg, case.footpad.mass_kg
    s, sd = x3 - x2, v3 - v2
    fb = oleo.buffer_force_n(s, sd, bp)
    fg = contact.impact_force_n(x2, v2, gp)
    flexible = case.structure.compliance_m_n > 0
    if flexible:
        k, c = series_stiffness_damping(case)
        fc = k * (x1 - x3) + c * (v1 - v3)
        ms = case.structure.modal_mass_kg
        e_struct = 0.5 * k * (x1 - x3) ** 2
        p_struct = c * (v1 - v3) ** 2
    else:
        fc, ms, e_struct, p_struct = fb, 0.0, 0.0 * t, 0.0 * t
    accel_up = (fc - M * g) / M
    kinetic = 0.5 * M * v1**2 + 0.5 * mu * v2**2 + (0.5 * ms * v3**2 if flexible else 0.0)
    potential = (-M * g * x1 - mu * g * x2 - (ms * g * x3 if flexible else 0.0)
                 + oleo.air_spring_energy_j(s, bp) + oleo.end_stop_energy_j(s, bp)
                 + contact.impact_elastic_energy_j(x2, gp) + e_struct)
    if dissipated_j is None:
        power = (oleo.buffer_dissipated_power_w(sd, bp)
                 + (fg - contact.impact_elastic_force_n(x2, gp)) * v2 + p_struct)
        dissipated_j = np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(t))])
    total = kinetic + potential + dissipated_j
    return {
        "accel": accel_up, "strut_force": fb, "stroke": s, "stroke_rate": sd,
        "ground_force": fg, "carriage_displacement": x1, "footpad_displacement": x2,
        "energy_kinetic": kinetic, "energy_potential": potential,
        "energy_dissipated": dissipated_j, "energy_error": total - total[0],
    }


def rhs(case: DropRigCase):
    """Right-hand side f(t, y) of the first-order system for an independent integrator.

    y = [x1, v1, x2, v2, D] (rigid) or [x1, v1, x3, v3, x2, v2, D] (series structure),
    D = dissipated energy (orifice + seal + ground damping + structural damping).
    """
    bp, gp = case.buffer.params(), case.ground.params()
    g = case.drop.gravity_m_s2
    M, mu = case.carriage.mass_kg, case.footpad.mass_kg
    flexible = case.structure.compliance_m_n > 0
    if flexible:
        k, c = series_stiffness_damping(case)
        ms = case.structure.modal_mass_kg

    def forces(x3, v3, x2, v2):
        s, sd = x3 - x2, v3 - v2
        fb = oleo.buffer_force_n(s, sd, bp)
        fg = contact.impact_force_n(x2, v2, gp)
        p_diss = (oleo.buffer_dissipated_power_w(sd, bp)
                  + (fg - contact.impact_elastic_force_n(x2, gp)) * v2)
        return fb, fg, p_diss

    if not flexible:
        def f(t, y):
            x1, v1, x2, v2, _ = y
            fb, fg, p = forces(x1, v1, x2, v2)
            return [v1, g - fb / M, v2, g + (fb - fg) / mu, p]
    else:
        def f(t, y):
            x1, v1, x3, v3, x2, v2, _ = y
            fb, fg, p = forces(x3, v3, x2, v2)
            fc = k * (x1 - x3) + c * (v1 - v3)
            return [v1, g - fc / M, v3, g + (fc - fb) / ms, v2, g + (fb - fg) / mu,
                    p + c * (v1 - v3) ** 2]
    return f


def initial_state(case: DropRigCase) -> np.ndarray:
    v0 = case.drop.touchdown_velocity_m_s
    if case.structure.compliance_m_n > 0:
        return np.array([0.0, v0, 0.0, v0, 0.0, v0, 0.0])
    return np.array([0.0, v0, 0.0, v0, 0.0])
