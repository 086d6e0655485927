"""Seed-004 gear: parameters derived from a case (tube section, mass and geometry of the lever)
and the consistent three-mass equations with their channels (the derivation is in
:mod:`flexland.systems.lslg_gear`). Pure numpy, shared by the engines and the tests."""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from flexland.errors import UserInputError
from flexland.fem.part import load_part
from flexland.physics import elastomer, runway, tyre

if TYPE_CHECKING:  # annotations only: the case schema lives in the system module
    from flexland.systems.lslg_gear import LslgCase


# --- derived parameters -------------------------------------------------------------------
@dataclass(frozen=True)
class TubeSection:
    length_m: float
    outer_radius_m: float
    inner_radius_m: float
    density_kg_m3: float

    @property
    def area_m2(self) -> float:
        return math.pi * (self.outer_radius_m**2 - self.inner_radius_m**2)

    @property
    def second_moment_m4(self) -> float:
        return 0.25 * math.pi * (self.outer_radius_m**4 - self.inner_radius_m**4)

    @property
    def mass_kg(self) -> float:
        return self.density_kg_m3 * self.area_m2 * self.length_m

    def transverse_inertia_about_centre_kg_m2(self) -> float:
        """Uniform tube about a transverse axis through its centre."""
        return self.mass_kg * (self.length_m**2 / 12.0 + (self.outer_radius_m**2 + self.inner_radius_m**2) / 4.0)


def part_path(case: LslgCase) -> Path:
    p = Path(case.leg.part)
    if not p.is_absolute():
        p = Path(case.source_dir or ".") / p
    if not p.exists():
        raise UserInputError(f"key 'leg.part' = {case.leg.part!r}: file {p} not found")
    return p


def tube_section(case: LslgCase) -> TubeSection | None:
    """The tube of ``leg.part`` (no meshing; None without a part)."""
    if not case.leg.part:
        return None
    part = load_part(part_path(case))
    if part.shape != "tube":
        raise UserInputError(f"key 'leg.part' = {case.leg.part!r}: expected shape 'tube', got {part.shape!r}")
    r_in = part.outer_radius_m - part.wall_thickness_m if part.wall_thickness_m else 0.0
    return TubeSection(part.length_m, part.outer_radius_m, r_in, part.material.density_kg_m3)


@dataclass(frozen=True)
class GearModel:
    """Everything the equations need, derived once from a case (SI)."""

    M: float  # airframe (counterweight) mass
    m_leg: float
    m_gear: float
    J_leg: float  # leg inertia about its GC
    Y1: float
    Y2: float
    y_c: float  # hinge to leg GC
    g: float
    lift_n: float
    v0: float  # sink velocity (downward, > 0)
    landing_weight_kg: float
    esa: elastomer.ESAParams
    tyre: tyre.TyreParams
    profile: runway.RunwayProfile
    section: TubeSection | None
    platen_length_m: float
    maxwell: elastomer.MaxwellParams | None = None

    @property
    def r(self) -> float:
        return (self.Y1 + self.Y2) / self.Y1

    @property
    def r_c(self) -> float:
        return self.y_c / self.Y1

    @property
    def total_mass_kg(self) -> float:
        return self.M + self.m_leg + self.m_gear

    def mass_matrix(self) -> np.ndarray:
        c = self.m_leg * self.r_c + self.m_gear * self.r
        return np.array([[self.total_mass_kg, c],
                         [c, self.m_leg * self.r_c**2 + self.m_gear * self.r**2 + self.J_leg / self.Y1**2]])

    def gravity_forces(self) -> np.ndarray:
        """Generalized gravity + lift forces on (x1, s)."""
        return np.array([-self.total_mass_kg * self.g + self.lift_n,
                         -(self.m_leg * self.r_c + self.m_gear * self.r) * self.g])

    def weight_share_n(self) -> float:
        """The overload factor's denominator: the gear's share of the landing weight (W/2) g."""
        return 0.5 * self.landing_weight_kg * self.g

    def stress_section_m(self) -> float:
        """Hinge distance of the tube section where it leaves the lower platen (outboard edge)."""
        return self.Y1 + 0.5 * self.platen_length_m


def gear_model(case: LslgCase) -> GearModel:
    lv, ld = case.lever, case.landing
    sec = tube_section(case)
    if lv.mass_model == "tube":
        L = lv.hinge_to_esa_m + lv.esa_to_wheel_m
        if abs(sec.length_m - L) > 1e-3:
            raise UserInputError(f"key 'leg.part' = {case.leg.part!r}: tube length {sec.length_m:g} m, expected "
                                 f"lever.hinge_to_esa_m + lever.esa_to_wheel_m = {L:g} m")
        if abs(sec.mass_kg - lv.leg_mass_kg) > 0.03 * lv.leg_mass_kg:
            raise UserInputError(f"key 'lever.leg_mass_kg' = {lv.leg_mass_kg!r}: the tube of leg.part weighs "
                                 f"{sec.mass_kg:.2f} kg; expected them within 3 %")
        m_leg, y_c, J = sec.mass_kg, 0.5 * sec.length_m, sec.transverse_inertia_about_centre_kg_m2()
    else:
        m_leg, y_c, J = lv.leg_mass_kg, lv.hinge_to_esa_m, 0.0
    M = ld.airframe_mass_kg()
    dur = case.simulation.end_time_s + 0.05
    prof = (runway.runway_profile(dur, case.runway.params(), case.runway.seed) if case.runway.enabled
            else runway.flat_runway(dur))
    return GearModel(M=M, m_leg=m_leg, m_gear=lv.gear_mass_kg, J_leg=J, Y1=lv.hinge_to_esa_m,
                     Y2=lv.esa_to_wheel_m, y_c=y_c, g=ld.gravity_m_s2,
                     lift_n=ld.lift_coefficient * M * ld.gravity_m_s2, v0=ld.sink_velocity_m_s,
                     landing_weight_kg=ld.landing_weight_kg, esa=case.esa.params(),
                     tyre=case.tyre.params(), profile=prof, section=sec,
                     platen_length_m=case.leg.platen_length_m, maxwell=case.esa.maxwell())


def static_equilibrium(gm: GearModel) -> dict:
    """Static state on a flat runway under gravity and lift (linear ESA below the knee):
    F_tyre = total weight - lift, F_ESA from row 2, deflections from the laws."""
    f_tyre = gm.total_mass_kg * gm.g - gm.lift_n
    f_esa = gm.r * f_tyre - (gm.m_leg * gm.r_c + gm.m_gear * gm.r) * gm.g
    s = f_esa / gm.esa.stiffness_n_m
    d = f_tyre / gm.tyre.stiffness_n_m
    x3 = -d
    x1 = x3 - gm.r * s
    return {"tyre_force_n": f_tyre, "esa_force_n": f_esa, "stroke_m": s, "tyre_deflection_m": d,
            "airframe_displacement_m": x1, "hinge_force_n": f_esa - (gm.M * gm.g - gm.lift_n)}


# --- three-mass equations and channels -------------------------------------------------------
def three_mass_forces(gm: GearModel, t, x1, v1, s, sd, xp=np):
    """(F_ESA, F_tyre, d, d_dot) at the given states (numpy arrays or scalars)."""
    x3, v3 = x1 + gm.r * s, v1 + gm.r * sd
    d = gm.profile.elevation(t) - x3
    dd = gm.profile.rate(t) - v3
    return (elastomer.esa_force_n(s, sd, gm.esa, xp), tyre.tyre_force_n(d, dd, gm.tyre, xp), d, dd)


def three_mass_rhs(gm: GearModel):
    """f(t, y) for y = [x1, s, v1, s', D, W, u]: D = dissipated energy (ESA + tyre + Maxwell
    branch), W = work of the runway on the tyre, u = the Maxwell damper's elongation (stays 0
    without the branch)."""
    Minv = np.linalg.inv(gm.mass_matrix())
    qg = gm.gravity_forces()
    r = gm.r
    mx = gm.maxwell

    def f(t, y):
        x1, s, v1, sd = y[:4]
        u = y[6]
        fe, ft, d, dd = three_mass_forces(gm, t, x1, v1, s, sd)
        fm = elastomer.maxwell_force_n(s, u, mx) if mx is not None else 0.0
        a1, ss = Minv @ (qg + np.array([ft, -fe - fm + r * ft]))
        p_diss = elastomer.esa_dissipated_power_w(sd, gm.esa) + tyre.tyre_dissipated_power_w(d, dd, gm.tyre)
        ud = 0.0
        if mx is not None:
            p_diss = p_diss + elastomer.maxwell_dissipated_power_w(s, u, mx)
            ud = elastomer.maxwell_internal_rate(s, u, mx)
        return [v1, sd, a1, ss, float(p_diss), float(ft * gm.profile.rate(t)), float(ud)]

    return f


def initial_state(gm: GearModel) -> np.ndarray:
    return np.array([0.0, 0.0, -gm.v0, 0.0, 0.0, 0.0, 0.0])


def _cumtrapz(t, p):
    return np.concatenate([[0.0], np.cumsum(0.5 * (p[1:] + p[:-1]) * np.diff(t))])


def leg_stress_pa(gm: GearModel, moment_nm):
    """Maximum bending stress of the tube section, M R_o / I (0 without a tube part)."""
    if gm.section is None:
        return 0.0 * np.asarray(moment_nm)
    return np.asarray(moment_nm) * gm.section.outer_radius_m / gm.section.second_moment_m4


def rigid_section_moment_nm(gm: GearModel, f_tyre, a1, s_dd, rotation_acc=None):
    """Bending moment of a rigid leg at the platen edge (d'Alembert statics of the outboard
    part: wheel + tube beyond the section), sagging-positive when the tyre pushes up."""
    arm = gm.Y1 + gm.Y2 - gm.stress_section_m()
    phi_dd = s_dd / gm.Y1 if rotation_acc is None else rotation_acc
    a_wheel = a1 + (gm.Y1 + gm.Y2) * phi_dd
    mom = (f_tyre - gm.m_gear * (gm.g + a_wheel)) * arm
    if gm.section is not None and gm.y_c != gm.Y1:  # tube mass model: outboard tube inertia
        m_out = gm.m_leg * arm / (gm.Y1 + gm.Y2)
        a_out = a1 + (gm.stress_section_m() + 0.5 * arm) * phi_dd
        mom = mom - m_out * (gm.g + a_out) * 0.5 * arm - m_out * arm**2 / 12.0 * phi_dd
    return mom


def three_mass_channels(gm: GearModel, t, x1, v1, s, sd, dissipated=None, runway_work=None, u=None,
                        esa_extra_force=None, esa_extra_energy=None, esa_extra_power=None) -> dict:
    """All channels of the three-mass model from sampled states; accelerations, forces and the
    hinge force from the equations of motion at each sample. ``u``: the Maxwell branch state;
    ``esa_extra_*``: an ESA force/stored energy/dissipated power beyond the case's laws (a
    truth model's hysteresis), added to the ESA."""
    t = np.asarray(t, float)
    fe, ft, d, dd = three_mass_forces(gm, t, x1, v1, s, sd)
    extra_e, extra_p = 0.0 * t, 0.0 * t
    if gm.maxwell is not None:
        u = np.zeros_like(t) if u is None else u
        fe = fe + elastomer.maxwell_force_n(s, u, gm.maxwell)
        extra_e = extra_e + elastomer.maxwell_energy_j(s, u, gm.maxwell)
        extra_p = extra_p + elastomer.maxwell_dissipated_power_w(s, u, gm.maxwell)
    if esa_extra_force is not None:
        fe = fe + esa_extra_force
        extra_e = extra_e + esa_extra_energy
        extra_p = extra_p + esa_extra_power
    Minv = np.linalg.inv(gm.mass_matrix())
    qg = gm.gravity_forces()
    q = np.vstack([qg[0] + ft, qg[1] - fe + gm.r * ft])
    a1, sdd = Minv @ q
    x3, v3 = x1 + gm.r * s, v1 + gm.r * sd
    xc, vc = x1 + gm.r_c * s, v1 + gm.r_c * sd
    kinetic = (0.5 * gm.M * v1**2 + 0.5 * gm.m_leg * vc**2 + 0.5 * gm.m_gear * v3**2
               + 0.5 * gm.J_leg * (sd / gm.Y1) ** 2)
    potential = ((gm.M * gm.g - gm.lift_n) * x1 + gm.m_leg * gm.g * xc + gm.m_gear * gm.g * x3
                 + elastomer.esa_elastic_energy_j(s, gm.esa) + tyre.tyre_elastic_energy_j(d, gm.tyre) + extra_e)
    if dissipated is None:
        dissipated = _cumtrapz(t, elastomer.esa_dissipated_power_w(sd, gm.esa)
                               + tyre.tyre_dissipated_power_w(d, dd, gm.tyre) + extra_p)
    if runway_work is None:
        runway_work = _cumtrapz(t, ft * gm.profile.rate(t))
    total = kinetic + potential + dissipated - runway_work
    moment = rigid_section_moment_nm(gm, ft, a1, sdd)
    return {
        "ground_force": ft, "overload_factor": ft / gm.weight_share_n(), "strut_force": fe, "stroke": s,
        "stroke_rate": sd, "tyre_deflection": d, "accel": a1,
        "hinge_force": fe - (gm.M * gm.g - gm.lift_n) - gm.M * a1,
        "airframe_displacement": x1, "wheel_displacement": x3, "runway_elevation": gm.profile.elevation(t),
        "lever_rotation": s / gm.Y1, "leg_bending_moment": moment, "leg_bending_stress": leg_stress_pa(gm, moment),
        "energy_kinetic": kinetic, "energy_potential": potential, "energy_dissipated": dissipated,
        "energy_runway_work": runway_work, "energy_error": total - total[0],
    }
