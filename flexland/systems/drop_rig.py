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

from dataclasses import dataclass, field, replace

import numpy as np

from flexland.schema import quantity, section
from flexland.physics import contact, oleo
from flexland.systems.sections import (BUFFER_LIMITS, Buffer, Ground, Limits, Reference, Simulation,
                                      buffer_ground_causes, buffer_headline)
from flexland.systems.spec import G0, CauseModel, ChannelSpec, Param, SystemSpec, direct_overrides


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
class Structure:
    """Structure between carriage and buffer. Rigid unless a compliance (lumped model) or a
    flexible part (``--model flexible``) is given."""

    compliance_m_n: float = quantity(0.0, ge=0, doc="series compliance 1/k; 0 = rigid")
    modal_mass_kg: float = quantity(5.0, gt=0, doc="mass at the buffer top (lumped model)")
    damping_ratio: float = quantity(0.02, ge=0, lt=1, doc="structural damping ratio")
    part: str = quantity("", doc="part file of the flexible structure (--model flexible)")
    n_modes: int = quantity(8, ge=0, le=200, doc="fixed-interface CB modes of that part")
    axial_stiffening: bool = quantity(False, doc="flexible model: the axial-force (stress-stiffening) "
                                      "term of the structure's centre line (ffrf_stiffening_setup). "
                                      "Default off: the peak compression is 2.1 % of pi^2 EI/L^2 and the "
                                      "term moves no peak by more than 1e-8 (vertical subspace: no lateral "
                                      "modes; benchmarks/results/2026-12-25-axial)")
    free_free_damping: bool = quantity(False, doc="flexible model: modal damping on the structure's "
                                       "free-free modes instead of its fixed-interface (CB) modes")




@dataclass(frozen=True, kw_only=True)
class DropRigCase:
    system: str = quantity(choices=("drop_rig",))
    carriage: Carriage = field(default_factory=lambda: Carriage(mass_kg=1300.0))
    footpad: Footpad = field(default_factory=lambda: Footpad(mass_kg=20.0))
    drop: Drop = field(default_factory=lambda: Drop(touchdown_velocity_m_s=2.0))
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
        return None


# --- channels -------------------------------------------------------------------------
_G_DISPLAY = ("vertical acceleration [g]", 1.0 / G0)
_MECH = ("rigid", "flexible")  # full rig models; the scipy gas variant writes the buffer channels only
CHANNELS = (
    ChannelSpec("accel", "m/s^2", "carriage vertical acceleration, positive up", free_fall_g=-1.0,
                peak=True, measured=True, display=_G_DISPLAY),
    ChannelSpec("strut_force", "N", "buffer axial force, compression positive", peak=True,
                measured=True, display=("strut force [kN]", 1e-3)),
    ChannelSpec("stroke", "m", "buffer compression", peak=True, measured=True,
                display=("buffer stroke [mm]", 1e3)),
    ChannelSpec("stroke_rate", "m/s", "buffer compression rate"),
    ChannelSpec("ground_force", "N", "vertical footpad contact force", peak=True, measured=True,
                display=("footpad ground force [kN]", 1e-3)),
    ChannelSpec("carriage_displacement", "m", "carriage displacement, downward", models=_MECH),
    ChannelSpec("footpad_displacement", "m", "footpad displacement, downward (= ground penetration)", models=_MECH),
    ChannelSpec("end_b_displacement", "m", "flexible: buffer-side end of the structure, downward",
                models=("flexible",)),
    ChannelSpec("structure_compression", "m", "flexible: carriage minus buffer-side end displacement",
                models=("flexible",)),
    ChannelSpec("energy_kinetic", "J", "kinetic energy of all masses (and the flexible structure)", models=_MECH),
    ChannelSpec("energy_potential", "J", "gravity + gas + end stop + ground elastic + structure strain", models=_MECH),
    ChannelSpec("energy_dissipated", "J", "orifice + seal + ground damping + structural damping work", models=_MECH),
    ChannelSpec("energy_error", "J", "total energy minus its initial value", models=_MECH),
)
CHANNEL_UNITS = {c.name: c.unit for c in CHANNELS}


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
        power = (oleo.buffer_dissipated_power_w(sd, bp, s)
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
        p_diss = (oleo.buffer_dissipated_power_w(sd, bp, s)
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


STRUCTURE_SEED_MASSES_KG = (10.0, 40.0, 120.0)  # modal masses tried at the residual frequency


def _seed_structure(features: dict, case) -> list:
    """Starts at the residual frequency: for each trial modal mass m_s the series stiffness
    k = (2 pi f)^2 m_red, m_red = m_s M / (m_s + M) (the leg mode with the carriage as the
    other mass; the buffer is soft at touchdown)."""
    f = features.get("residual_frequency_hz")
    if not f:
        return []
    out = []
    for ms in STRUCTURE_SEED_MASSES_KG:
        m_red = ms * case.carriage.mass_kg / (ms + case.carriage.mass_kg)
        k = m_red * (2 * np.pi * f) ** 2
        out.append({"structure.compliance_m_n": 1.0 / k, "structure.damping_ratio": 0.06,
                    "structure.modal_mass_kg": ms})
    return out


def _structure_frequency_hz(case, values: dict) -> float:
    """Frequency of the fitted lumped leg mode (the seeds' definition: series stiffness
    1/compliance against m_red = m_s M / (m_s + M), M the case's carriage mass)."""
    ms, c = values["structure.modal_mass_kg"], values["structure.compliance_m_n"]
    m_red = ms * case.carriage.mass_kg / (ms + case.carriage.mass_kg)
    return float(np.sqrt(1.0 / (c * m_red)) / (2.0 * np.pi))


def _structure_overrides(case, values: dict) -> dict:
    """The modal mass is part of the carriage's mass (the vehicle share is weighed whole):
    the carriage keeps M - m_s, so the total mass moving stays the case's."""
    ms = values["structure.modal_mass_kg"]
    return {"structure.compliance_m_n": values["structure.compliance_m_n"],
            "structure.damping_ratio": values["structure.damping_ratio"],
            "structure.modal_mass_kg": ms,
            "carriage.mass_kg": max(case.carriage.mass_kg - ms, 0.5 * case.carriage.mass_kg)}


def _drop_rig_causes() -> dict:
    """The buffer/ground causes of sections.py, widened: nested model forms for the gas
    (rate-dependent exponent) and the seal (pressure-proportional friction), and a
    structural mode whose modal mass is fitted (real legs put tens of kg on it)."""
    causes = buffer_ground_causes()
    gas, seal = causes["gas_polytropic_exponent"], causes["seal_friction"]
    causes["gas_polytropic_exponent"] = replace(gas, form="constant exponent", forms=(
        CauseModel((Param("buffer.polytropic_exponent", 1.0, 1.6),
                    Param("buffer.dynamic_polytropic_exponent", 1.0, 1.67),
                    Param("buffer.exponent_rate_scale_m_s", 0.05, 3.0, log=True, unit="m/s")),
                   direct_overrides, form="rate-dependent exponent"),))
    causes["seal_friction"] = replace(seal, form="constant force", forms=(
        CauseModel((Param("buffer.seal_friction_n", 0.0, 8000.0, unit="N"),
                    Param("buffer.seal_pressure_coefficient", 0.0, 0.2)),
                   direct_overrides, form="pressure-proportional"),))
    causes["structural_flexibility"] = CauseModel(
        (Param("structure.compliance_m_n", 1e-8, 3e-6, log=True, unit="m/N"),
         Param("structure.damping_ratio", 0.005, 0.5, log=True),
         Param("structure.modal_mass_kg", 2.0, 250.0, log=True, unit="kg")),
        _structure_overrides, seeds=_seed_structure, form="lumped mode, fitted modal mass",
        element="structure", mode_frequency_hz=_structure_frequency_hz)
    return causes


SYSTEM = SystemSpec(
    name="drop_rig",
    description="reference drop rig: one leg's share of the 5.2 t rocket in a drop tower (2 DOF)",
    case_class=DropRigCase,
    models=("rigid", "flexible"),
    engines={"exudyn": ("rigid", "flexible"), "scipy": ("rigid", "rate_dependent_gas")},
    channels=CHANNELS,
    headline=buffer_headline("accel", "strut_force", "stroke", "ground_force"),
    limits=BUFFER_LIMITS,
    impact_energy_j=initial_energy_j,
    gravity_key="drop.gravity_m_s2",
    default_case="drop_rig",
    part_keys=("structure.part",),
    energy_tolerance=0.005,
    energy_tolerances={"flexible": 0.02},
    smoke_overrides={"simulation.end_time_s": 0.05},
    plot_channels=("accel", "strut_force", "stroke", "ground_force"),
    roles={"accel": "accel", "load": "strut_force", "stroke": "stroke",
           "contact_force": "ground_force"},
    onset_channels=("stroke", "strut_force", "accel", "ground_force"),
    campaign_conditions={
        "drop.touchdown_velocity_m_s": (2.0, 1.5, 2.5, 1.75, 2.25, 1.25, 2.75, 1.6, 2.4, 1.9),
        "carriage.mass_kg": (1300.0, 1500.0, 1400.0, 1100.0, 1200.0)},
    causes=_drop_rig_causes(),
    cause_notes={"footpad_friction": "the drop rig moves vertically only: no footpad sliding",
                 "elastomer_hysteresis": "no elastomer element in the oleo-pneumatic buffer"},
)
