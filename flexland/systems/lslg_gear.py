"""Lever-spring landing gear with an elastomer shock absorber (seed 004): one main gear of a
7.5 t UAV with half the aircraft above it.

Geometry (Fig. 2). A straight lever leg is hinged to the airframe; the elastomer shock
absorber (ESA) sits between the airframe and the leg at distance Y1 from the hinge, the
wheel axle at Y2 beyond the ESA. Tyre force pushing the wheel up rotates the leg about the
hinge and compresses the ESA. Eq. 2 (moment balance about the ESA point) and eqs 5-6 (the
hinge pushes the leg up and the airframe down, the ESA pushes the airframe up and the leg
down) fix this topology: the ESA lies *between* hinge and wheel, Y1 = hinge-to-ESA,
Y2 = ESA-to-wheel.

Which Table-1 "Y1" is which. Table 1 labels both 0.401 m and 0.724 m "Y1". We adopt
Y1 = 0.724 m (hinge to ESA) and Y2 = 0.401 m (ESA to wheel): lever ratio
r = (Y1 + Y2) / Y1 = 1.554. Check against the paper's own Simulink figure (7.35 t,
3.0 m/s, §2.4.2: peak ground force ~ 120 kN at ~ 0.2 s), with the consistent model below:
this reading gives 116 kN at 0.164 s; the swapped reading (Y1 = 0.401, Y2 = 0.724,
r = 2.81) gives 85 kN at 0.255 s; reading 0.724 m as the whole hinge-to-wheel length
(Y2 = 0.323 m, r = 1.81) gives 109 kN at 0.181 s. Only the adopted reading comes within a
few percent of the figure's peak (``tests/systems/test_lslg_gear.py`` recomputes all
three). The leg's centre of gravity "directly below the ESA" (§2) also fits a tube whose
heavier outboard end (axle fitting) pulls its GC from mid-length (0.56 m) towards 0.72 m.

Why not eqs 5-8 as printed. Eq 7 (whole gear: F_tyre = sum of m (x'' + g)) minus eqs 5 and
6 leaves m_gear (x3'' + g) = F_tyre - (F_tyre - m_gear g) = m_gear g, i.e. eq 8 reduces to
x3'' = 0 (with the lift that eq 5 has and eq 7 lacks: x3'' = -C_L M g / m_gear, a constant):
the wheel's acceleration does not depend on the tyre force, it would never decelerate. The missing relation is the lever kinematics:
the wheel is tied to the leg. A consistent model (rigid lever, small rotation, the paper's
assumption that theta hardly changes):

* coordinates up-positive, zero at touchdown: airframe x1, ESA compression s = x2 - x1
  (leg at the ESA relative to the airframe; lever rotation phi = s / Y1);
* leg point at the ESA x2 = x1 + s; wheel x3 = x1 + r s; leg GC x_c = x1 + r_c s with
  r_c = y_c / Y1 (y_c = hinge-to-GC distance; paper: y_c = Y1, so r_c = 1);
* kinetic energy T = 1/2 M x1'^2 + 1/2 m_leg x_c'^2 + 1/2 m_gear x3'^2 + 1/2 J s'^2 / Y1^2
  (J: leg inertia about its GC, 0 in the paper's eq 2);
* potential V = (M g - L) x1 + m_leg g x_c + m_gear g x3 + E_ESA(s) + E_tyre(d); lift
  L = C_L M g on the airframe (C_L = 2/3, FAR/CCAR 23.725(b)); ESA force F_ESA(s, s')
  (compression positive) does virtual work -F_ESA ds; tyre force F_tyre(d, d') with
  deflection d = x_r(t) - x3 (runway elevation x_r) does F_tyre dx3 = F_tyre (dx1 + r ds).

Lagrange's equations::

    [M + m_leg + m_gear       m_leg r_c + m_gear r          ] [x1'']   [-(M + m_leg + m_gear) g + L + F_tyre ]
    [m_leg r_c + m_gear r     m_leg r_c^2 + m_gear r^2 + J/Y1^2] [s''] = [-(m_leg r_c + m_gear r) g - F_ESA + r F_tyre]

In statics the second row is eq 6 of the paper (F_ESA = (F_tyre - m_gear g)(Y2/Y1 + 1) -
m_leg g for r_c = 1) and the hinge force on the leg H = F_ESA - (M g - L) - M x1'' is eq 2's
F_w,l; the first row is eq 7. So the model keeps every relation the paper states and adds
only the kinematic tie that eq 8 lacks.

Models (``SYSTEM.engines``): ``three_mass`` (these equations; scipy DOP853 reference and an
exudyn implementation with the lever tie as a constraint), ``rigid`` and ``flexible``
(exudyn multibody lever: rigid body / gmsh-Craig-Bampton FFRF tube, large rotations), and the
scipy truth model ``bouc_wen_esa`` (Bouc-Wen absorber, for synthetic campaigns only).
``lever.mass_model``: "paper" (leg GC at the ESA, J = 0, §2) or "tube" (the tube of
``leg.part``: GC at mid-length, its own inertia; required by ``flexible``).

Options beyond the paper's linear model, all off in its cases: ESA stiffening beyond ~40 mm
(``esa.stiffening_n_m2``), the ``elastomer_hysteresis`` extension (a standard linear solid:
``esa.hysteresis_fraction`` of k1 in a Maxwell branch with ``esa.hysteresis_relaxation_time_s``;
three-mass models), the ISO 8608 runway (``runway.enabled``). The drop test of §4 is the same
system with no lift and the gear inside the drop weight (``cases/lslg_drop_test.toml``).

Channels are computed from the states by :func:`three_mass_channels` (shared by the scipy
reference and the exudyn three-mass model); the exudyn multibody models (rigid lever, FFRF
tube) compute the same channels from their own sensors.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from flexland.schema import quantity, section
from flexland.errors import UserInputError
from flexland.fem.part import load_part
from flexland.physics import elastomer, runway, tyre
from flexland.systems.sections import Simulation, numeric_fields
from flexland.systems.spec import G0, CauseModel, ChannelSpec, Metric, Param, SystemSpec, direct_overrides

# §2.3: "The damping of ESA is temporarily assumed to be c1 = 618,000 N s/m" vs Table 1
# "Damping/c1 1648 N s/m, Temporarily". Both are offered; the case says which it uses.
ESA_DAMPING_READINGS = {"table_1": 1648.0, "text": 618_000.0}


# --- case schema ------------------------------------------------------------------------
@dataclass(frozen=True, kw_only=True)
class Landing:
    landing_weight_kg: float = quantity(gt=0, lt=1e5, doc="aircraft landing weight W (5.00-7.35 t)")
    sink_velocity_m_s: float = quantity(ge=0, lt=20, doc="vertical descent rate at touchdown")
    lift_coefficient: float = quantity(2.0 / 3.0, ge=0, le=1,
                                       doc="lift L = C_L M g on the airframe (FAR/CCAR 23.725(b): 2/3)")
    gear_mass_allowance_kg: float = quantity(100.0, ge=0,
                                             doc="M = W/2 - allowance (Table 1: 2400 kg at 5.00 t, 3575 kg at 7.35 t)")
    gravity_m_s2: float = quantity(9.81, gt=0, lt=100)

    def airframe_mass_kg(self) -> float:
        return 0.5 * self.landing_weight_kg - self.gear_mass_allowance_kg


@dataclass(frozen=True, kw_only=True)
class Lever:
    hinge_to_esa_m: float = quantity(gt=0, lt=10, doc="Y1: hinge to ESA (Table 1 'Y1' 0.724 m, our reading)")
    esa_to_wheel_m: float = quantity(gt=0, lt=10, doc="Y2: ESA to wheel axle (Table 1 'Y1' 0.401 m, our reading)")
    leg_mass_kg: float = quantity(gt=0, doc="m_leg: steel tube leg (Table 1, measured 43 kg)")
    gear_mass_kg: float = quantity(gt=0, doc="m_gear: wheel and tyre (Table 1, measured 66 kg)")
    mass_model: str = quantity("paper", choices=("paper", "tube"),
                               doc="paper: leg GC at the ESA, J = 0 (§2); tube: uniform tube hinge-to-wheel")


@dataclass(frozen=True, kw_only=True)
class ESA:
    shore_hardness_a: float = quantity(65.0, gt=0, le=100, doc="§3.2.2: 65A polyurethane")
    capsule_length_m: float = quantity(0.200, gt=0, doc="m: straight part of the capsule section")
    capsule_width_m: float = quantity(0.128, gt=0, doc="n: capsule width")
    height_m: float = quantity(0.100, gt=0, doc="h: block height")
    stiffness_n_m: float | None = quantity(None, gt=0, doc="k1; omitted: from Shore hardness (eqs 14-21)")
    damping_reading: str = quantity("table_1", choices=("table_1", "text", "explicit"),
                                    doc="c1: Table 1 (1648 N s/m) or §2.3 text (618,000 N s/m) or damping_n_s_m")
    damping_n_s_m: float | None = quantity(None, ge=0, doc="c1 when damping_reading = 'explicit'")
    stiffening_knee_m: float = quantity(0.040, gt=0, doc="onset of the measured stiffening (Fig. 11a)")
    stiffening_n_m2: float = quantity(0.0, ge=0, doc="K_q of K_q max(s - knee, 0)^2; 0 = linear (paper)")
    hysteresis_fraction: float = quantity(0.0, ge=0, lt=1, doc="hysteresis (standard linear solid): fraction "
                                          "phi of k1 in a Maxwell branch; 0 = off (paper)")
    hysteresis_relaxation_time_s: float = quantity(0.05, gt=0, lt=100, doc="hysteresis: branch relaxation time tau")

    def validate(self) -> str | None:
        if self.damping_reading == "explicit" and self.damping_n_s_m is None:
            return "key 'esa.damping_n_s_m' missing: expected a value when esa.damping_reading = 'explicit'"
        if self.damping_reading != "explicit" and self.damping_n_s_m is not None:
            return (f"key 'esa.damping_n_s_m' = {self.damping_n_s_m!r}: expected no value unless "
                    f"esa.damping_reading = 'explicit' (it is {self.damping_reading!r})")
        return None

    def capsule(self) -> elastomer.CapsuleESA:
        return elastomer.CapsuleESA(self.shore_hardness_a, self.capsule_length_m, self.capsule_width_m,
                                    self.height_m)

    def stiffness(self) -> float:
        return self.stiffness_n_m if self.stiffness_n_m is not None else self.capsule().compression_stiffness_n_m()

    def damping(self) -> float:
        if self.damping_reading == "explicit":
            return float(self.damping_n_s_m)
        return ESA_DAMPING_READINGS[self.damping_reading]

    def params(self) -> elastomer.ESAParams:
        """The ESA's equilibrium spring: k1 (1 - phi) with the hysteresis branch, k1 without."""
        k = self.stiffness() * (1.0 - self.hysteresis_fraction)
        return elastomer.ESAParams(k, self.damping(), self.stiffening_knee_m, self.stiffening_n_m2)

    def maxwell(self) -> elastomer.MaxwellParams | None:
        """Standard linear solid: a Maxwell branch k_m = phi k1, c_m = tau k_m in parallel, so
        the instantaneous stiffness stays k1 and a fraction phi relaxes with time constant tau."""
        if self.hysteresis_fraction <= 0:
            return None
        k_m = self.hysteresis_fraction * self.stiffness()
        return elastomer.MaxwellParams(k_m, k_m * self.hysteresis_relaxation_time_s)


@dataclass(frozen=True, kw_only=True)
class Tyre:
    stiffness_n_m: float = quantity(gt=0, doc="k2 (Table 1, from supplier: 693,900 N/m)")
    damping_n_s_m: float = quantity(ge=0, doc="c2 (Table 1, from supplier: 7000 N s/m)")

    def params(self) -> tyre.TyreParams:
        return tyre.TyreParams(self.stiffness_n_m, self.damping_n_s_m)


@dataclass(frozen=True, kw_only=True)
class Runway:
    enabled: bool = quantity(False, doc="uneven runway (ISO 8608) as the tyre's ground input")
    roughness_class: str = quantity("B", choices=tuple(runway.ISO8608_GD_N0_M3), doc="ISO 8608 class")
    gd_n0_m3: float | None = quantity(None, gt=0, doc="G_d(n0) override; omitted: class geometric mean")
    speed_m_s: float = quantity(33.3, gt=0, lt=200, doc="V: forward speed at touchdown (§2.2: 120 km/h)")
    lower_cutoff_hz: float = quantity(0.1, gt=0, lt=10, doc="f0 of eq 9 (§2.2: 0.1 Hz)")
    shortest_wavelength_m: float = quantity(0.3, gt=0, lt=10,
                                            doc="band limit f_max = V / wavelength (tyre footprint length)")
    seed: int = quantity(1, ge=0, doc="random seed of the white noise")

    def params(self) -> runway.RunwayParams:
        gd = self.gd_n0_m3 if self.gd_n0_m3 is not None else runway.ISO8608_GD_N0_M3[self.roughness_class]
        return runway.RunwayParams(gd, runway.ISO8608_N0_CYC_M, self.speed_m_s, self.lower_cutoff_hz,
                                   self.speed_m_s / self.shortest_wavelength_m)


@dataclass(frozen=True, kw_only=True)
class Leg:
    """The steel tube leg as a part (multibody models; its section also gives the stress)."""

    part: str = quantity("", doc="part file of the tube, hinge (end_a) to axle (end_b)")
    n_modes: int = quantity(8, ge=0, le=100, doc="fixed-interface CB modes (--model flexible)")
    damping_ratio: float = quantity(0.02, ge=0, lt=1, doc="modal damping of the tube (flexible)")
    platen_length_m: float = quantity(0.128, gt=0, lt=1,
                                      doc="length of tube held by the lower platen, centred on the ESA")


@dataclass(frozen=True, kw_only=True)
class Reference:
    """The paper's numbers: a labelled reference column, never a result."""

    source: str = quantity(doc="where the numbers come from")
    peak_ground_force_n: float | None = quantity(None, gt=0)
    peak_overload_factor: float | None = quantity(None, gt=0)
    peak_leg_stress_pa: float | None = quantity(None, gt=0)
    note: str = quantity("")

    def as_dict(self) -> dict:
        return numeric_fields(self)


@dataclass(frozen=True, kw_only=True)
class Limits:
    max_stroke_m: float | None = quantity(None, gt=0, doc="ESA compression (50 % strain design max, §3.2)")
    peak_leg_stress_pa: float | None = quantity(None, gt=0, doc="leg bending stress (40CrNiMo yield)")

    def as_dict(self) -> dict:
        return numeric_fields(self)


@dataclass(frozen=True, kw_only=True)
class LslgCase:
    system: str = quantity(choices=("lslg_gear",))
    landing: Landing = None  # type: ignore[assignment]
    lever: Lever = None  # type: ignore[assignment]
    esa: ESA = section(ESA)
    tyre: Tyre = None  # type: ignore[assignment]
    runway: Runway = section(Runway)
    leg: Leg = section(Leg)
    simulation: Simulation = section(Simulation)
    reference: Reference | None = None
    limits: Limits = section(Limits)
    name: str = quantity("lslg_gear")
    description: str = quantity("")
    source_dir: str = quantity("", doc="set by the loader: directory of the case file")

    def validate(self) -> str | None:
        for key in ("landing", "lever", "tyre"):
            if getattr(self, key) is None:
                return f"missing key '{key}'"
        if self.landing.airframe_mass_kg() <= 0:
            return (f"key 'landing.landing_weight_kg' = {self.landing.landing_weight_kg!r}: expected > "
                    f"2 x landing.gear_mass_allowance_kg ({self.landing.gear_mass_allowance_kg!r})")
        if self.simulation.output_step_s < self.simulation.step_s:
            return (f"key 'simulation.output_step_s' = {self.simulation.output_step_s!r}: "
                    f"expected >= simulation.step_s ({self.simulation.step_s!r})")
        if self.lever.mass_model == "tube" and not self.leg.part:
            return "key 'leg.part' is empty: expected a tube part file when lever.mass_model = 'tube'"
        return None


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


def free_fall_velocity_m_s(release_height_m, g: float = 9.81):
    """Drop-test sink velocity from the release height, v = sqrt(2 g h) (§4.2, Table 5)."""
    return np.sqrt(2.0 * g * np.asarray(release_height_m, dtype=float))


def initial_energy_j(case: LslgCase) -> float:
    """Kinetic energy at touchdown (all masses at the sink velocity): the energy-error scale."""
    lv = case.lever
    m = case.landing.airframe_mass_kg() + lv.leg_mass_kg + lv.gear_mass_kg
    return 0.5 * m * case.landing.sink_velocity_m_s**2


# --- declaration -----------------------------------------------------------------------------
CHANNELS = (
    ChannelSpec("ground_force", "N", "vertical tyre-runway force on the gear", peak=True, measured=True,
                display=("vertical ground force [kN]", 1e-3)),
    ChannelSpec("overload_factor", "1", "sum of ground forces / landing weight (symmetric gears: "
                "ground force / (W/2 g))", peak=True, display=("overload factor [g]", 1.0)),
    ChannelSpec("accel", "m/s^2", "airframe (counterweight) vertical acceleration, positive up",
                free_fall_g=-1.0, peak=True, measured=True, display=("airframe acceleration [g]", 1.0 / G0)),
    ChannelSpec("strut_force", "N", "ESA force, compression positive", peak=True,
                display=("ESA force [kN]", 1e-3)),
    ChannelSpec("stroke", "m", "ESA compression", peak=True, measured=True, display=("ESA compression [mm]", 1e3)),
    ChannelSpec("stroke_rate", "m/s", "ESA compression rate"),
    ChannelSpec("tyre_deflection", "m", "runway elevation minus wheel displacement (> 0 in contact)",
                peak=True, display=("tyre deflection [mm]", 1e3)),
    ChannelSpec("hinge_force", "N", "vertical hinge force on the leg, upward positive (eq 2's F_w,l)"),
    ChannelSpec("airframe_displacement", "m", "airframe displacement, up positive"),
    ChannelSpec("wheel_displacement", "m", "wheel axle displacement, up positive"),
    ChannelSpec("runway_elevation", "m", "runway elevation under the tyre (0 at touchdown)"),
    ChannelSpec("lever_rotation", "rad", "leg rotation about the hinge relative to the airframe, wheel-up positive"),
    ChannelSpec("leg_bending_moment", "N m", "tube bending moment where it leaves the lower platen"),
    ChannelSpec("leg_bending_stress", "Pa", "tube outer-fibre bending stress there (M R_o / I)", peak=True,
                display=("leg bending stress [MPa]", 1e-6)),
    ChannelSpec("energy_kinetic", "J", "kinetic energy of airframe, leg and gear (and tube vibration)"),
    ChannelSpec("energy_potential", "J", "gravity - lift + ESA + tyre elastic (+ tube strain) energy"),
    ChannelSpec("energy_dissipated", "J", "ESA + tyre damping work (+ modal damping)"),
    ChannelSpec("energy_runway_work", "J", "work done by the moving runway surface on the tyre"),
    ChannelSpec("energy_error", "J", "total energy minus runway work minus its initial value"),
)

HEADLINE = (
    Metric("peak_ground_force_n", "ground_force", "Peak vertical ground force", "N", display_scale=1e-3,
           display_unit="kN", onset=True),
    Metric("peak_overload_factor", "overload_factor", "Peak overload factor", "1", display_unit="g"),
    Metric("peak_accel_g", "accel", "Peak airframe acceleration", "g", scale=1.0 / G0, display_unit="g"),
    Metric("peak_strut_force_n", "strut_force", "Peak ESA force", "N", display_scale=1e-3, display_unit="kN"),
    Metric("max_stroke_m", "stroke", "Maximum ESA compression", "m", display_scale=1e3, display_unit="mm",
           filterable=False),
    Metric("max_tyre_deflection_m", "tyre_deflection", "Maximum tyre deflection", "m", display_scale=1e3,
           display_unit="mm", filterable=False),
    Metric("peak_leg_stress_pa", "leg_bending_stress", "Peak leg bending stress", "Pa", reduce="max_abs",
           display_scale=1e-6, display_unit="MPa"),
)


def _ground_overrides(case, values: dict) -> dict:
    return {"tyre.stiffness_n_m": values["tyre.stiffness_n_m"], "tyre.damping_n_s_m": values["tyre.damping_n_s_m"]}


SYSTEM = SystemSpec(
    name="lslg_gear",
    description="seed 004: lever-spring main gear of a 7.5 t UAV with an elastomer shock absorber",
    case_class=LslgCase,
    models=("three_mass", "rigid", "flexible"),
    engines={"exudyn": ("three_mass", "rigid", "flexible"), "scipy": ("three_mass", "bouc_wen_esa")},
    channels=CHANNELS,
    headline=HEADLINE,
    limits={"max_stroke_m": "max_stroke_m", "peak_leg_stress_pa": "peak_leg_stress_pa"},
    impact_energy_j=initial_energy_j,
    gravity_key="landing.gravity_m_s2",
    default_case="lslg_multibody",
    part_keys=("leg.part",),
    energy_tolerance=0.01,
    energy_tolerances={"flexible": 0.02},
    smoke_overrides={"simulation.end_time_s": 0.05},
    plot_channels=("ground_force", "stroke", "accel", "leg_bending_stress"),
    roles={"accel": "accel", "load": "ground_force", "stroke": "stroke", "contact_force": "ground_force"},
    onset_channels=("ground_force", "stroke", "accel"),
    campaign_conditions={
        "landing.sink_velocity_m_s": (3.0, 1.5, 2.5, 2.0, 1.0, 0.5),
        "landing.landing_weight_kg": (7350.0, 5000.0, 6500.0, 5500.0, 6000.0)},
    causes={
        "ground_compliance": CauseModel(
            (Param("tyre.stiffness_n_m", 2e5, 2e6, log=True, unit="N/m"),
             Param("tyre.damping_n_s_m", 500.0, 5e4, log=True, unit="N s/m")), _ground_overrides,
            model="three_mass"),
        "structural_flexibility": CauseModel(model="flexible"),
        "elastomer_hysteresis": CauseModel(
            (Param("esa.hysteresis_fraction", 0.01, 0.8),
             Param("esa.hysteresis_relaxation_time_s", 1e-3, 1.0, log=True, unit="s")),
            direct_overrides, model="three_mass"),
    },
    cause_notes={
        "gas_polytropic_exponent": "no gas spring: the absorber is an elastomer block",
        "orifice_damping": "no orifice: the ESA damping is the elastomer's own",
        "seal_friction": "no sliding seal in the elastomer absorber",
        "footpad_friction": "vertical landing without sliding (no footpad)",
    },
    mode_count_key="leg.n_modes",
)
