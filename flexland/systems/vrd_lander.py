"""Seed-001 robotic lander: 0.5 kg hexagonal structure on three legs sprung by preloaded
torsion springs through variable-radius drums (VRD), landing on basaltic sand.

Frames. The *ground frame* has the ground plane z = 0 (outward normal +z) and, on a slope of
``drop.slope_deg`` = beta, rises along +x; gravity is g (-sin beta, 0, -cos beta) there and
the world vertical is (sin beta, 0, cos beta). The *lander frame* has z along the structure's
symmetry axis; leg i (1..3) lies in the vertical plane at azimuth (i - 1) 120 deg, leg 1 along
+x, so on a slope leg 1 is the upstream leg (it touches first, paper Sec. 5.3). At touchdown
the lander is level in the world (its axis vertical), all bodies move with the free-fall
velocity sqrt(2 g H) along gravity, the legs rest on their cover stops, and the lowest pad
touches the ground (H: free-fall height before the first contact).

Leg i: a revolute joint on the structure at radius r (Table 1) about the leg plane's normal;
rotation theta >= 0 splays the leg up and out (the leg turns towards the horizontal as the
structure sinks). Resisting the rotation: the VRD torque (eq 1 or the ADAMS cubic of Sec. 3),
the ratchet (a one-way stop at the last tooth passed, plus the pawl drag) and the cover (the
lower end stop, theta >= 0). The pad touches the sand by eq 11 with friction eq 12.

Leg geometry. ``leg.rest_angle_deg`` phi_r is the angle below the horizontal of the line from
the joint to the pad's contact point at rest. The analytic models (engine scipy, eqs 7-10) put
a point pad at l_c or l_m on that line. The multibody models use the paper's round pad
(``leg.pad_shape = "round"``): a circle (as a sphere) of radius rho centred on the leg axis at
d from the joint, its contact point the lowest point of the circle, so the contact distance
sqrt(d^2 + rho^2 + 2 d rho sin phi_axis) shrinks as the leg splays (Sec. 5.1). d, rho and the
axis angle follow from the paper's definitions (:func:`round_pad_geometry`): contact line at
phi_r at rest, contact distance l_c (the closest) at the end of a ``pad_design_rotation_deg``
stroke, and l_m its mean over that stroke.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from flexland.physics import soil as soil_law
from flexland.physics import vrd as vrd_law
from flexland.results import member_name
from flexland.schema import quantity, section
from flexland.systems.sections import Simulation, numeric_fields
from flexland.systems.spec import (G0, CauseModel, ChannelSpec, Metric, Param, RecordWindow, SystemSpec,
                                   direct_overrides)
from flexland.systems.vrd_geometry import (  # noqa: F401  (re-exported: engines use the module)
    N_LEGS,
    cover_stop, gaussian_lowpass, gravity_vector, leg_layout_at, leg_layout_lander,
    leg_torque_laws, pad_geometry, radial_unit, rest_rotation_rad, rotate_about,
    round_pad_geometry, slope_rotation, toppled, touchdown_pose, touchdown_velocity,
    world_up)

RAD2DEG = 180.0 / math.pi


@dataclass(frozen=True, kw_only=True)
class Structure:
    mass_kg: float = quantity(0.5, gt=0, doc="Table 2 structure (= m of Table 1): hexagon, payload "
                              "and non-functional parts (Sec. 3)")
    inertia_horizontal_kg_m2: float = quantity(430.14e-6, gt=0, doc="Table 2 I_xx = I_zz about "
                                               "the COM (ADAMS y is the vertical axis)")
    inertia_vertical_kg_m2: float = quantity(684.78e-6, gt=0, doc="Table 2 I_yy about the COM")
    joint_radius_m: float = quantity(0.05, gt=0, lt=1, doc="Table 1 r: leg joint axes from the "
                                     "lander's vertical axis")
    joint_height_m: float = quantity(0.0, gt=-0.5, lt=0.5, doc="leg joints above the structure "
                                     "COM (not given: the joint plane through the COM)")
    cover_mass_kg: float = quantity(1e-3, ge=0, doc="Table 2, per leg; fixed to the structure "
                                    "(Table 3), lumped into it")
    ratchet_mass_kg: float = quantity(5e-4, ge=0, doc="Table 2, per leg; lumped into the "
                                      "structure (its rotation is the pawl law)")

    def total_mass_kg(self) -> float:
        return self.mass_kg + N_LEGS * (self.cover_mass_kg + self.ratchet_mass_kg)


@dataclass(frozen=True, kw_only=True)
class Leg:
    mass_kg: float = quantity(0.037, gt=0, doc="Table 1 m_a, Table 2 leg")
    inertia_normal_kg_m2: float = quantity(374.29e-6, gt=0, doc="Table 2 I_xx about the COM: the "
                                           "axis normal to the leg plane (the joint axis), as "
                                           "I_xx = I_yy + I_zz of a planar part shows")
    inertia_in_plane_kg_m2: float = quantity(364.37e-6, gt=0, doc="Table 2 I_zz: in-plane, "
                                             "across the leg")
    inertia_axial_kg_m2: float = quantity(10.67e-6, gt=0, doc="Table 2 I_yy: along the leg")
    length_conservative_m: float = quantity(0.253, gt=0, lt=2, doc="Table 1 l_c: joint to the "
                                            "pad's closest contact point")
    length_mean_m: float = quantity(0.271, gt=0, lt=2, doc="Table 1 l_m: mean contact distance")
    rest_angle_deg: float = quantity(33.55, gt=-30, lt=85, doc="CALIBRATED: joint-to-contact "
                                     "line below the horizontal at rest, so that the rigid "
                                     "multibody model with ratchets reaches 30 deg (Sec. 5.2)")
    pad_shape: str = quantity("round", choices=("round", "point"), doc="multibody pad: the "
                              "paper's round pad, or a point at l_m")
    pad_design_rotation_deg: float = quantity(30.0, gt=1, lt=80, doc="stroke over which the round "
                                              "pad's contact distance runs down to l_c (Sec. 5.1)")
    com_distance_m: float = quantity(0.1355, gt=0, lt=1, doc="multibody: leg COM on the leg "
                                     "axis from the joint (l_m / 2, as eq 7 puts it at l / 2)")
    cover_stop_stiffness_n_m_rad: float = quantity(1.0e3, gt=0, doc="cover end stop (PLA on "
                                                   "PLA, engineering estimate; 160 Hz on the leg)")
    cover_stop_damping_n_m_s_rad: float = quantity(0.2, ge=0, doc="cover stop damper (~10 % "
                                                   "critical on the leg)")
    # flexible model: the leg beam from the joint (end_a) to the pad centre (end_b)
    part: str = quantity("", doc="part file of the flexible PLA leg (--model flexible)")
    youngs_modulus_pa: float = quantity(3.5e9, gt=1e7, lt=1e12, doc="PLA modulus of the "
                                        "flexible leg (replaces the part file's)")
    n_modes: int = quantity(6, ge=0, le=24, doc="fixed-interface CB modes of the leg part")
    reduction_modes: int = quantity(12, ge=1, le=40, doc="CB modes computed and cached")
    damping_ratio: float = quantity(0.02, ge=0, lt=1, doc="modal damping of the flexible leg")
    axial_stiffening: bool = quantity(True, doc="flexible model: the axial-force (stress-stiffening) "
                                      "term of the leg's centre line (ffrf_stiffening_setup). Default "
                                      "on: the PLA leg's peak compression is 0.53 pi^2 EI/L^2 and the "
                                      "term moves the headline peaks by up to 7.9 % "
                                      "(benchmarks/results/2026-12-25-axial)")
    free_free_damping: bool = quantity(False, doc="flexible model: modal damping on the leg's "
                                       "free-free modes instead of its fixed-interface (CB) modes")

    def validate(self) -> str | None:
        if self.length_mean_m < self.length_conservative_m:
            return (f"key 'leg.length_mean_m' = {self.length_mean_m!r}: expected >= "
                    f"leg.length_conservative_m ({self.length_conservative_m!r})")
        if self.n_modes > self.reduction_modes:
            return (f"key 'leg.n_modes' = {self.n_modes!r}: expected <= leg.reduction_modes "
                    f"({self.reduction_modes!r})")
        return None


@dataclass(frozen=True, kw_only=True)
class Vrd:
    torque_law: str = quantity("cubic", choices=("cubic", "eq1"), doc="multibody leg torque: "
                               "the ADAMS cubic of Sec. 3 (the synthesised drum) or eq 1")
    analytic_torque_law: str = quantity("eq1", choices=("cubic", "eq1"), doc="the analytic "
                                        "model's torque (Sec. 2.2: eq 1 in eq 8)")
    preload_torque_n_m: float = quantity(1.54, gt=0, doc="Table 1 M0")
    approximation_factor: float = quantity(1.0e4, gt=0, doc="Table 1 f")
    spring_stiffness_n_m: float = quantity(50.0e3, ge=0, doc="Table 1 k_s")
    leg_pulley_radius_m: float = quantity(3.2e-3, gt=0, doc="Table 1 r1; eq 1's k = k_s r1^2 "
                                          "(the spring seen at the leg pulley: interpretation)")
    cubic_a0_n_mm: float = quantity(1147.0, doc="Sec. 3 a0 [N mm]")
    cubic_a1_n_mm_deg: float = quantity(18.6761, doc="Sec. 3 a1 [N mm/deg]")
    cubic_a2_n_mm_deg2: float = quantity(-0.2175, doc="Sec. 3 a2 [N mm/deg^2]")
    cubic_a3_n_mm_deg3: float = quantity(-1.0823e-4, doc="Sec. 3 a3 [N mm/deg^3]")

    def eq1_params(self) -> vrd_law.Eq1Params:
        return vrd_law.Eq1Params(self.preload_torque_n_m, self.approximation_factor,
                                 self.spring_stiffness_n_m * self.leg_pulley_radius_m**2)

    def cubic_params(self) -> vrd_law.CubicParams:
        return vrd_law.CubicParams(self.cubic_a0_n_mm, self.cubic_a1_n_mm_deg,
                                   self.cubic_a2_n_mm_deg2, self.cubic_a3_n_mm_deg3)


@dataclass(frozen=True, kw_only=True)
class Ratchet:
    enabled: bool = quantity(True, doc="the three ratchets of the multibody model (Sec. 3)")
    pitch_deg: float = quantity(7.0, gt=0.1, lt=90, doc="tooth pitch: 'overcomes four teeth' "
                                "(Sec. 5.2) within a rotation slightly below 30 deg")
    stiffness_n_m_rad: float = quantity(1.0e3, gt=0, doc="pawl on a tooth (as the cover stop)")
    damping_n_m_s_rad: float = quantity(0.2, ge=0)
    pawl_stiffness_n_m_rad: float = quantity(0.288, ge=0, doc="Sec. 3 k_r,eq = EI/l = 288 N mm/rad")
    pawl_deflection_rad: float = quantity(0.1, ge=0, lt=1, doc="pawl lift over a tooth (assumed)")
    drag_rate_rad_s: float = quantity(0.5, gt=0, doc="tanh onset of the pawl drag")

    def params(self) -> soil_law.RatchetParams:
        return soil_law.RatchetParams(math.radians(self.pitch_deg),
                                      soil_law.StopParams(self.stiffness_n_m_rad, self.damping_n_m_s_rad),
                                      self.pawl_stiffness_n_m_rad * self.pawl_deflection_rad,
                                      self.drag_rate_rad_s)


@dataclass(frozen=True, kw_only=True)
class Soil:
    stiffness_n_m_delta: float = quantity(7.0e4, gt=0, doc="Sec. 2.3 k_eq = 70 N/mm (plate test)")
    exponent: float = quantity(1.0, ge=1.0, le=3.0, doc="delta of eq 11 (not given; 1 matches "
                               "k_eq's N/mm unit)")
    damping_n_s_m: float = quantity(700.0, ge=0, doc="Sec. 2.3 c_eq = 0.7 N s/mm")
    damping_ramp_m: float = quantity(1.0e-4, ge=0, lt=0.01, doc="multibody: ADAMS 'nonlinear "
                                     "damper' ramp depth (0.1 mm, the ADAMS default; not stated)")
    analytic_damping_ramp_m: float = quantity(0.0, ge=0, lt=0.01, doc="analytic model: 0 = the "
                                              "linear damper of eq 11 (Sec. 5.1)")
    static_friction: float = quantity(0.804, gt=0, le=2, doc="Sec. 2.3 mu_s = tan(38.82 deg)")
    kinetic_friction: float = quantity(0.563, ge=0, le=2, doc="Sec. 2.3 mu_k = 0.7 mu_s")
    stiction_velocity_m_s: float = quantity(0.1, gt=0, doc="ADAMS default stiction transition "
                                            "velocity (100 mm/s; not stated)")
    sliding_velocity_m_s: float = quantity(1.0, gt=0, doc="ADAMS default friction transition "
                                           "velocity (1000 mm/s; not stated)")

    def validate(self) -> str | None:
        if self.sliding_velocity_m_s <= self.stiction_velocity_m_s:
            return (f"key 'soil.sliding_velocity_m_s' = {self.sliding_velocity_m_s!r}: expected > "
                    f"soil.stiction_velocity_m_s ({self.stiction_velocity_m_s!r})")
        if self.kinetic_friction > self.static_friction:
            return (f"key 'soil.kinetic_friction' = {self.kinetic_friction!r}: expected <= "
                    f"soil.static_friction ({self.static_friction!r})")
        return None

    def params(self, analytic: bool = False) -> soil_law.SoilParams:
        ramp = self.analytic_damping_ramp_m if analytic else self.damping_ramp_m
        return soil_law.SoilParams(self.stiffness_n_m_delta, self.exponent, self.damping_n_s_m,
                                   ramp, self.static_friction, self.kinetic_friction,
                                   self.stiction_velocity_m_s, self.sliding_velocity_m_s)


@dataclass(frozen=True, kw_only=True)
class Drop:
    height_m: float = quantity(0.45, gt=0, lt=20, doc="Table 1 H: free fall before the first contact")
    gravity_m_s2: float = quantity(9.81, gt=0, lt=100, doc="Table 1 g")
    slope_deg: float = quantity(0.0, ge=0, lt=80, doc="ground slope (Case 2: 1:5 = 11.31 deg)")

    def touchdown_velocity_m_s(self) -> float:
        return math.sqrt(2.0 * self.gravity_m_s2 * self.height_m)


@dataclass(frozen=True, kw_only=True)
class Output:
    lowpass_hz: float = quantity(100.0, gt=1, lt=1e4, doc="cut-off of the *_lowpass channels "
                                 "(zero-phase Gaussian); the paper filters 'slightly', cut-off "
                                 "not stated")
    topple_tilt_deg: float = quantity(90.0, gt=5, lt=180, doc="a run counts as toppled when the "
                                      "structure axis tilts this far from the ground normal (a "
                                      "lander standing on its pads stays within ~ the slope)")


@dataclass(frozen=True, kw_only=True)
class VrdReference:
    """The paper's figures (a reference column, never a result), with their source."""

    source: str = quantity(doc="where the numbers come from")
    peak_accel_lowpass_g: float | None = quantity(None, gt=0, doc="the paper's curves are "
                                                  "'slightly filtered': compared with the low-passed peak")
    max_leg_rotation_deg: float | None = quantity(None, gt=0)
    peak_contact_force_lowpass_n: float | None = quantity(None, gt=0, doc="filtered, as above")
    critical_slope_deg: float | None = quantity(None, gt=0)
    note: str = quantity("")

    def as_dict(self) -> dict:
        return numeric_fields(self)


@dataclass(frozen=True, kw_only=True)
class VrdLimits:
    peak_accel_g: float | None = quantity(None, gt=0)
    max_leg_rotation_deg: float | None = quantity(None, gt=0)
    peak_contact_force_n: float | None = quantity(None, gt=0)

    def as_dict(self) -> dict:
        return numeric_fields(self)


@dataclass(frozen=True, kw_only=True)
class VrdCase:
    system: str = quantity(choices=("vrd_lander",))
    structure: Structure = section(Structure)
    leg: Leg = section(Leg)
    vrd: Vrd = section(Vrd)
    ratchet: Ratchet = section(Ratchet)
    soil: Soil = section(Soil)
    drop: Drop = section(Drop)
    output: Output = section(Output)
    simulation: Simulation = field(default_factory=lambda: Simulation(end_time_s=0.7))
    reference: VrdReference | None = None
    limits: VrdLimits = section(VrdLimits)
    name: str = quantity("vrd_lander")
    description: str = quantity("")
    source_dir: str = quantity("", doc="set by the loader: directory of the case file")

    def validate(self) -> str | None:
        try:
            pad = pad_geometry(self)
        except ValueError as exc:
            return f"key 'leg.rest_angle_deg' = {self.leg.rest_angle_deg!r}: {exc}"
        if pad["centre_distance_m"] <= self.leg.com_distance_m * 0.5:
            return f"key 'leg.com_distance_m' = {self.leg.com_distance_m!r}: expected inside the leg"
        return None

    def total_mass_kg(self) -> float:
        return self.structure.total_mass_kg() + N_LEGS * self.leg.mass_kg


# --- channels -----------------------------------------------------------------------------------
_MBS = ("rigid", "flexible")
_G = ("vertical acceleration [g]", 1.0 / G0)
CHANNELS = (
    ChannelSpec("accel", "m/s^2", "structure COM acceleration along the world vertical, positive up",
                free_fall_g=-1.0, peak=True, measured=True, display=_G),
    ChannelSpec("accel_lowpass", "m/s^2", "accel through the output.lowpass_hz Gaussian low-pass",
                free_fall_g=-1.0, display=_G),
    ChannelSpec("accel_magnitude", "m/s^2", "|structure COM acceleration| (incline plots)",
                free_fall_g=1.0, models=_MBS),
    ChannelSpec("leg_rotation", "rad", "rotation of leg i from rest, splaying positive", count=N_LEGS,
                peak=True, measured=True, display=("leg rotation [deg]", RAD2DEG)),
    ChannelSpec("vrd_torque", "N m", "VRD torque on leg i (resisting its rotation)", count=N_LEGS,
                display=("VRD torque [N m]", 1.0)),
    ChannelSpec("contact_force", "N", "normal pad-soil force of leg i (eq 11)", count=N_LEGS, peak=True,
                measured=True, display=("pad-soil force [N]", 1.0)),
    ChannelSpec("contact_force_lowpass", "N", "contact_force through the output.lowpass_hz low-pass",
                count=N_LEGS, display=("pad-soil force [N]", 1.0)),
    ChannelSpec("pad_sinkage", "m", "depth of leg i's pad (its lowest point) below the undisturbed "
                "sand surface, 0 out of contact: a pad displacement gauge (laser or LVDT against the "
                "surface; what soil stiffness and damping set, slowly, over the stroke)", count=N_LEGS,
                measured=True, display=("pad sinkage [mm]", 1e3)),
    ChannelSpec("friction_force", "N", "tangential pad-soil force magnitude of leg i (eq 12)",
                count=N_LEGS),
    ChannelSpec("ratchet_lock", "rad", "lock angle of the ratchet of leg i (last tooth passed)",
                count=N_LEGS, models=_MBS, when="ratchet.enabled"),
    ChannelSpec("structure_height", "m", "structure COM above the ground plane (along its normal)"),
    ChannelSpec("structure_vertical_velocity", "m/s", "structure COM velocity along the world vertical"),
    ChannelSpec("downhill_displacement", "m", "structure COM displacement down the slope (along "
                "the ground plane, -x of the ground frame)", models=_MBS),
    ChannelSpec("tilt", "rad", "structure axis from the world vertical", models=_MBS),
    ChannelSpec("slope_tilt", "rad", "structure axis from the ground normal (topple criterion)",
                models=_MBS),
    ChannelSpec("yaw_rate", "rad/s", "structure angular velocity about its own axis (Fig. 15)",
                models=_MBS),
    ChannelSpec("energy_kinetic", "J", "kinetic energy of all bodies"),
    ChannelSpec("energy_potential", "J", "gravity + VRD springs + stops + soil elastic (+ strain)"),
    ChannelSpec("energy_dissipated", "J", "soil damping + pad friction + ratchet + stop dampers "
                "(+ modal damping)"),
    ChannelSpec("energy_strain", "J", "elastic strain energy of the flexible legs",
                models=("flexible",)),
    ChannelSpec("energy_error", "J", "total energy minus its initial value"),
)


def impact_energy_j(case: VrdCase) -> float:
    """Kinetic energy of the lander at touchdown."""
    return 0.5 * case.total_mass_kg() * case.drop.touchdown_velocity_m_s() ** 2


def _friction_overrides(case, values: dict) -> dict:
    s = values["friction_coefficient_scale"]  # both, so that mu_k <= mu_s holds
    return {"soil.static_friction": min(case.soil.static_friction * s, 2.0),
            "soil.kinetic_friction": min(case.soil.kinetic_friction * s, 2.0)}


_HEADLINE = (
    Metric("peak_accel_g", "accel", "Peak vertical acceleration", "g", scale=1.0 / G0,
           display_unit="g", onset=True),
    Metric("max_leg_rotation_deg", "leg_rotation", "Maximum leg rotation, any leg", "deg",
           scale=RAD2DEG, over_family=True, filterable=False),
    Metric("peak_contact_force_n", "contact_force", "Peak pad-soil force, any leg", "N",
           over_family=True),
    Metric("peak_accel_lowpass_g", "accel_lowpass", "Peak vertical acceleration, low-passed", "g",
           scale=1.0 / G0, display_unit="g", filterable=False),
    Metric("peak_contact_force_lowpass_n", "contact_force_lowpass",
           "Peak pad-soil force, low-passed, any leg", "N", over_family=True, filterable=False),
)

SYSTEM = SystemSpec(
    name="vrd_lander",
    description="seed 001: 0.5 kg three-leg robotic lander with variable-radius-drum torsion-spring "
                "legs on basaltic sand",
    case_class=VrdCase,
    models=("rigid", "flexible", "analytic_lc", "analytic_lm", "reduced_rigid"),
    engines={"exudyn": ("rigid", "flexible"),
             # reduced_rigid: the rigid multibody model reduced by the flat-ground symmetry
             # (engine/scipy_ref/vrd_reduced.py), the independent truth of diagnosis campaigns
             "scipy": ("analytic_lc", "analytic_lm", "reduced_rigid")},
    channels=CHANNELS,
    headline=_HEADLINE,
    study=(*_HEADLINE,
           Metric("min_structure_height_m", "structure_height", "Lowest structure COM height", "m",
                  reduce="min", filterable=False),
           Metric("final_tilt_deg", "tilt", "Final tilt from the vertical", "deg", reduce="final",
                  scale=RAD2DEG, filterable=False),
           Metric("max_tilt_deg", "tilt", "Largest tilt from the vertical", "deg", scale=RAD2DEG,
                  filterable=False),
           Metric("max_slope_tilt_deg", "slope_tilt", "Largest tilt from the ground normal", "deg",
                  scale=RAD2DEG, filterable=False)),
    limits={"peak_accel_g": "peak_accel_g", "max_leg_rotation_deg": "max_leg_rotation_deg",
            "peak_contact_force_n": "peak_contact_force_n"},
    impact_energy_j=impact_energy_j,
    gravity_key="drop.gravity_m_s2",
    default_case="vrd_flat",
    part_keys=("leg.part",),
    energy_tolerance=0.02,
    energy_tolerances={"analytic_lc": 1e-3, "analytic_lm": 1e-3, "reduced_rigid": 1e-3},
    smoke_overrides={"simulation.end_time_s": 0.02},
    plot_channels=("accel_lowpass", member_name("leg_rotation", 1), member_name("vrd_torque", 1),
                   member_name("contact_force_lowpass", 1)),
    roles={"accel": "accel", "contact_force": member_name("contact_force", 1)},
    onset_channels=(member_name("contact_force", 1), "accel"),
    campaign_conditions={"drop.height_m": (0.45, 0.30, 0.40, 0.35, 0.50, 0.25, 0.42, 0.32)},
    causes={
        "ground_compliance": CauseModel(
            (Param("soil.stiffness_n_m_delta", 1e3, 1e7, log=True, unit="N/m^delta"),
             Param("soil.damping_n_s_m", 1.0, 3e3, log=True, unit="N s/m")), direct_overrides),
        "footpad_friction": CauseModel((Param("friction_coefficient_scale", 0.2, 2.0, log=True),),
                                       _friction_overrides),
        "structural_flexibility": CauseModel(model="flexible"),
    },
    cause_notes={"gas_polytropic_exponent": "no gas spring: the legs are sprung by VRD torsion springs",
                 "orifice_damping": "no oleo-pneumatic buffer",
                 "seal_friction": "no buffer seals",
                 "elastomer_hysteresis": "no elastomer element"},
    mode_count_key="leg.n_modes",
    mode_count_max_key="leg.reduction_modes",
    # diagnosis compares the first stroke, touchdown to just after the ratchet catch (the largest
    # rotation at 0.074 / 0.091 / 0.099 s after 0.30 / 0.40 / 0.45 m drops): the pad lift-off
    # after it (~0.12-0.13 s) moves by 10 % of the accel range between exudyn steps of 1e-4 and
    # 2.5e-5 s, and by 9 % (accel) / 5 % (sinkage) NRMSE between exudyn and the Radau truth over
    # 0.13 s; over 0.09 s they agree within 0.3 % (accel), 0.7 % (rotation), 0.4 % (pad load). The fit step resolves the pad impact (m_leg /
    # c_eq = 53 us): the pad sinkage jumps to ~0.18 mm within 0.2 ms, then relaxes to N / k_eq with
    # c_eq / k_eq = 10 ms; the exudyn rigid model overshoots that jump by 12 % at 5e-5 s (sinkage
    # NRMSE 2.4 % against the Radau truth, 150 Hz), 0.5 % at 2.5e-5 s, 0.1 % at 1.25e-5 s
    record=RecordWindow(window_s=0.09, fit_step_s=2.5e-5),
)
