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

from dataclasses import dataclass

import numpy as np

from flexland.schema import quantity, section
from flexland.physics import elastomer, runway, tyre
from flexland.systems.lslg_model import (  # noqa: F401  (re-exported: engines use lg.<name>)
    GearModel, TubeSection, _cumtrapz, gear_model, initial_state, leg_stress_pa, part_path,
    rigid_section_moment_nm, static_equilibrium, three_mass_channels, three_mass_forces,
    three_mass_rhs, tube_section)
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
    axial_stiffening: bool = quantity(True, doc="flexible model: the axial-force (stress-stiffening) "
                                      "term of the tube's centre line (ffrf_stiffening_setup). Default "
                                      "on: the lever's peak tension is only 0.4 % of pi^2 EI/L^2 but the "
                                      "term lowers peak_leg_stress_pa by 1.1 % (benchmarks/results/"
                                      "2026-12-25-axial)")
    free_free_damping: bool = quantity(False, doc="flexible model: modal damping on the tube's "
                                       "free-free modes instead of its fixed-interface (CB) modes")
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
        if self.lever.mass_model == "tube" and not self.leg.part:
            return "key 'leg.part' is empty: expected a tube part file when lever.mass_model = 'tube'"
        return None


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
