"""Seed-000 rocket lander: 5.2 t vehicle on four inverted legs (case schema, geometry, channels).

Frames: world z up, ground plane z = 0. The *vehicle frame* has its z along the rocket axis and
its origin on the axis in the base plane (the rocket's aft end); leg i (1..4) lies in the
vertical plane at azimuth (i - 1) * 90 deg, leg 1 along +x. Per leg (paper Sec. 1.3):

    rocket --revolute(A)-- main strut (outer cylinder) --cylindrical(axis A-F)-- piston rod
    piston rod --revolute(F)-- footpad --fixed-- auxiliary beam --spherical(B)-- rocket

Both revolute axes are normal to the leg plane. Loop mobility (Grübler): joint freedoms
1 + 2 + 1 + 3 = 7, minus 6 loop equations = 1 (the stroke); the rank check in the tests
confirms no redundant constraint, so no joint needs relaxing (see the engine module).

Touchdown (t = 0): the lowest footpad touches the ground, every body moves down at the
vertical touchdown velocity (horizontal velocity along +x), buffers at their free-fall
equilibrium (gas preload held by the extension stop). The landing form is realised by
rotating the vehicle by ``pitch_deg`` about a horizontal axis: 1-2-1 about the axis normal to
leg 1's plane (leg 1 first, legs 2 and 4 together, leg 3 last), 2-2 about the axis normal to
the bisector of legs 1 and 2 (legs 1 and 2 first, then 3 and 4), and/or, as the drop test
does it, by differential leg height (``touchdown.leg_height_step_m`` or
``leg_height_offsets_m``): the floor under a shorter leg lies that much lower (a floor step,
leg geometry unchanged, so the four legs keep identical kinematics).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from flexland.schema import quantity, section
from flexland.physics import oleo
from flexland.physics.modal_damping import SCHEMES as DAMPING_SCHEMES
from flexland.results import member_name
from flexland.systems.rlv_explain import explain_comparison
from flexland.systems.rlv_footpad import Footpad, check_footpad_case
from flexland.systems.rlv_sea import Sea, check_sea_end_time
from flexland.systems.sections import (BUFFER_LIMITS, Buffer, Friction, Ground, Limits, Reference,
                                      Simulation, buffer_ground_causes, buffer_headline,
                                      footpad_friction_cause)
from flexland.systems.spec import (G0, CauseModel, ChannelSpec, Metric, RecordWindow, SystemSpec,
                                   get_dotted)

N_LEGS = 4
LANDING_FORMS = ("all_legs", "1-2-1", "2-2")


@dataclass(frozen=True, kw_only=True)
class Vehicle:
    total_mass_kg: float = quantity(5200.0, gt=0, doc="Table 1: rocket weight incl. legs")
    inertia_xx_kg_m2: float = quantity(gt=0, doc="rocket body (without legs) about its CG")
    inertia_yy_kg_m2: float = quantity(gt=0)
    inertia_zz_kg_m2: float = quantity(gt=0, doc="about the rocket axis")
    cg_height_m: float = quantity(gt=0, doc="rocket body CG above the base plane")
    radius_m: float = quantity(gt=0, doc="rocket body radius (drawing, checks)")


@dataclass(frozen=True, kw_only=True)
class Leg:
    """Geometry in the leg plane, vehicle frame; identical for the four legs."""

    strut_hinge_radius_m: float = quantity(gt=0, doc="revolute rocket-strut (A) from the axis")
    strut_hinge_height_m: float = quantity(doc="A above the base plane")
    strut_length_m: float = quantity(gt=0, doc="A to the footpad revolute F, buffer extended")
    strut_angle_deg: float = quantity(gt=0, lt=80, doc="main strut A-F from the vehicle axis")
    aux_hinge_radius_m: float = quantity(gt=0, doc="spherical rocket-aux beam (B) from the axis")
    aux_hinge_height_m: float = quantity(doc="B above the base plane")
    footpad_radius_m: float = quantity(gt=0, doc="footpad disc radius")
    footpad_height_m: float = quantity(gt=0, doc="revolute F above the footpad sole")
    piston_rod_length_m: float = quantity(gt=0, doc="rod from F into the outer cylinder")
    strut_outer_radius_m: float = quantity(gt=0)
    strut_mass_kg: float = quantity(gt=0, doc="outer cylinder + locked sleeves")
    piston_mass_kg: float = quantity(gt=0, doc="piston + rod")
    footpad_mass_kg: float = quantity(gt=0)
    aux_beam_mass_kg: float = quantity(gt=0)
    pad_tangential_stiffness_n_m: float = quantity(0.0, ge=0, le=1e10, doc="tangential "
                                                   "compliance of the footpad sole (0: off): the sole "
                                                   "plate is a separate body sliding in the pad plane "
                                                   "on this spring; contact and friction act on it")
    pad_tangential_damping_n_s_m: float = quantity(0.0, ge=0, le=1e8, doc="damper beside it")
    pad_sole_mass_kg: float = quantity(1.0, gt=0, le=50, doc="sole plate mass (taken from "
                                       "footpad_mass_kg) when the compliance is on")
    # flexible model (--model flexible): CB/FFRF parts replacing strut and auxiliary beam
    strut_part: str = quantity("", doc="part file of the main strut")
    aux_beam_part: str = quantity("", doc="part file of the auxiliary beam")
    n_modes: int = quantity(8, ge=0, le=24, doc="fixed-interface CB modes per part")
    strut_n_modes: int = quantity(0, ge=0, le=24, doc="fixed-interface CB modes of the main strut "
                                  "part (0: leg.n_modes; the aux beam keeps leg.n_modes)")
    auto_modes: bool = quantity(False, doc="choose n_modes by convergence (flexland.analysis.convergence):"
                                " the smallest of 4, 8, 12, 16, 24 whose peaks change < 1 % to the next")
    reduction_modes: int = quantity(24, ge=1, le=60, doc="fixed-interface modes computed and "
                                    "cached per part; a run takes the first n_modes")
    damping_scheme: str = quantity("constant", choices=DAMPING_SCHEMES, doc="modal damping of the "
                                   "flexible parts: 'constant' (damping_ratio on every mode), "
                                   "'per_mode' (damping_ratios), 'adams_default' (1 % < 100 Hz, "
                                   "10 % to 1 kHz, 100 % above, by free-free frequency)")
    damping_ratio: float = quantity(0.02, ge=0, lt=1, doc="modal damping ratio ('constant' scheme)")
    damping_ratios: tuple[float, ...] = quantity((), doc="'per_mode' scheme: one ratio per "
                                                 "reduced mode of each part (6 static + n_modes), "
                                                 "lowest free-free mode first")
    flexible_stiffness_scale: float = quantity(1.0, gt=0, le=1e6, doc="multiplies E of the "
                                               "flexible parts (1000: quasi-rigid check)")
    flexible_newton_max_iterations: int = quantity(
        25, ge=4, le=100, doc="Newton iterations of --model flexible before a step is halved "
        "(issue 16: 12 cuts the Jacobians of failing stick-slip steps, -30 % CPU at sea, peaks "
        "within 0.25 %; the lander cases set 12, cases/rlv_all_legs.toml)")

    def validate(self) -> str | None:
        if self.aux_hinge_height_m >= self.strut_hinge_height_m:
            return (f"key 'leg.aux_hinge_height_m' = {self.aux_hinge_height_m!r}: expected < "
                    f"leg.strut_hinge_height_m ({self.strut_hinge_height_m!r}) (inverted leg)")
        if self.piston_rod_length_m >= 0.8 * self.strut_length_m:
            return (f"key 'leg.piston_rod_length_m' = {self.piston_rod_length_m!r}: expected < "
                    f"0.8 * leg.strut_length_m ({self.strut_length_m!r})")
        if self.damping_scheme == "per_mode" and len(self.damping_ratios) != self.n_modes + 6:
            return (f"key 'leg.damping_ratios' = {list(self.damping_ratios)!r}: expected "
                    f"{self.n_modes + 6} ratios (6 static + leg.n_modes = {self.n_modes} modes) "
                    "for leg.damping_scheme 'per_mode'")
        if any(not 0.0 <= z <= 10.0 for z in self.damping_ratios):
            return (f"key 'leg.damping_ratios' = {list(self.damping_ratios)!r}: expected ratios "
                    "in [0, 10]")
        if self.pad_tangential_stiffness_n_m and self.pad_sole_mass_kg >= self.footpad_mass_kg:
            return (f"key 'leg.pad_sole_mass_kg' = {self.pad_sole_mass_kg!r}: expected < "
                    f"leg.footpad_mass_kg ({self.footpad_mass_kg!r})")
        if self.strut_n_modes > self.reduction_modes:
            return (f"key 'leg.strut_n_modes' = {self.strut_n_modes!r}: expected <= leg.reduction_modes "
                    f"({self.reduction_modes!r})")
        if self.strut_n_modes and self.damping_scheme == "per_mode" and self.strut_n_modes != self.n_modes:
            return (f"key 'leg.strut_n_modes' = {self.strut_n_modes!r}: expected 0 or leg.n_modes "
                    f"({self.n_modes!r}) with leg.damping_scheme 'per_mode' (one ratio list for both parts)")
        if self.n_modes > self.reduction_modes:
            return (f"key 'leg.n_modes' = {self.n_modes!r}: expected <= leg.reduction_modes "
                    f"({self.reduction_modes!r})")
        return None

    def leg_mass_kg(self) -> float:
        return self.strut_mass_kg + self.piston_mass_kg + self.footpad_mass_kg + self.aux_beam_mass_kg




@dataclass(frozen=True, kw_only=True)
class Touchdown:
    vertical_velocity_m_s: float = quantity(2.0, ge=0, lt=20, doc="downward at touchdown")
    horizontal_velocity_m_s: float = quantity(0.0, gt=-20, lt=20, doc="along +x (leg 1)")
    pitch_deg: float = quantity(0.0, ge=0, le=15, doc="vehicle tilt realising the landing form")
    landing_form: str = quantity("all_legs", choices=LANDING_FORMS)
    leg_height_step_m: float = quantity(0.0, ge=0, le=1.0, doc="differential leg height between "
                                        "the touchdown groups of the landing form (the drop "
                                        "test's method): 1-2-1 legs 1..4 at 0, d, 2d, d; 2-2 at "
                                        "0, 0, d, d; separate from the attitude pitch_deg")
    leg_height_offsets_m: tuple[float, ...] = quantity((), doc="explicit per-leg offsets "
                                                       "(legs 1..4, >= 0, smallest 0) instead of "
                                                       "leg_height_step_m")
    gravity_m_s2: float = quantity(9.81, ge=0, lt=100)

    def validate(self) -> str | None:
        offsets = self.leg_offsets_m()
        if self.leg_height_offsets_m:
            if len(self.leg_height_offsets_m) != N_LEGS or min(self.leg_height_offsets_m) != 0.0 \
                    or max(self.leg_height_offsets_m) > 1.0:
                return (f"key 'touchdown.leg_height_offsets_m' = {list(self.leg_height_offsets_m)!r}: "
                        f"expected {N_LEGS} values in [0, 1] m, the smallest 0")
            if self.leg_height_step_m:
                return (f"key 'touchdown.leg_height_step_m' = {self.leg_height_step_m!r}: expected 0 "
                        "with touchdown.leg_height_offsets_m given")
        asymmetric = self.pitch_deg > 0.0 or max(offsets) > 0.0
        if self.landing_form == "all_legs" and self.pitch_deg != 0.0:
            return (f"key 'touchdown.pitch_deg' = {self.pitch_deg!r}: expected 0 for "
                    "landing_form 'all_legs' (use '1-2-1' or '2-2' for a tilted touchdown)")
        if self.landing_form == "all_legs" and self.leg_height_step_m:
            return (f"key 'touchdown.leg_height_step_m' = {self.leg_height_step_m!r}: expected 0 "
                    "for landing_form 'all_legs'")
        if self.landing_form != "all_legs" and not asymmetric:
            return (f"key 'touchdown.pitch_deg' = {self.pitch_deg!r}: expected > 0 for "
                    f"landing_form {self.landing_form!r} (or touchdown.leg_height_step_m > 0)")
        return None

    def leg_offsets_m(self) -> np.ndarray:
        """How much lower each leg's floor lies (legs 1..4): the differential leg height,
        realised as a floor step under the shorter legs (leg geometry unchanged)."""
        if self.leg_height_offsets_m:
            return np.array(self.leg_height_offsets_m, dtype=float)
        d = self.leg_height_step_m
        pattern = {"1-2-1": (0, 1, 2, 1), "2-2": (0, 0, 1, 1)}.get(self.landing_form, (0, 0, 0, 0))
        return d * np.array(pattern, dtype=float)


PROVENANCE_KINDS = ("paper", "reasoning", "calibrated", "numerical")


@dataclass(frozen=True, kw_only=True)
class Provenance:
    """Where each case value comes from (issue 14 item 4): dotted keys per kind. ``paper``:
    given by seed 000; ``reasoning``: chosen by engineering reasoning without test data;
    ``calibrated``: chosen or fitted against the drop-test figures named in
    ``calibrated_against``; ``numerical``: solver/discretisation settings (convergence-checked).
    Listed keys must exist in the case; tests check that every physical key is listed once."""

    paper: tuple[str, ...] = quantity(())
    reasoning: tuple[str, ...] = quantity(())
    calibrated: tuple[str, ...] = quantity(())
    numerical: tuple[str, ...] = quantity(())
    calibrated_against: str = quantity("", doc="the test figures the calibrated keys were set from")

    def kind_of(self, key: str) -> str | None:
        for kind in PROVENANCE_KINDS:
            if key in getattr(self, kind):
                return kind
        return None


@dataclass(frozen=True, kw_only=True)
class LanderCase:
    system: str = quantity(choices=("rlv_lander",))
    vehicle: Vehicle = None  # type: ignore[assignment]
    leg: Leg = None  # type: ignore[assignment]
    buffer: Buffer = None  # type: ignore[assignment]
    ground: Ground = None  # type: ignore[assignment]
    friction: Friction = None  # type: ignore[assignment]
    footpad: Footpad = section(Footpad)
    touchdown: Touchdown = section(Touchdown)
    simulation: Simulation = section(Simulation)
    sea: Sea = section(Sea)
    provenance: Provenance = section(Provenance)
    reference: Reference | None = None
    limits: Limits = field(default_factory=lambda: Limits(peak_accel_g=4.0,
                                                          peak_strut_force_n=1.8e5,
                                                          max_stroke_m=0.185))
    name: str = quantity("rlv_lander")
    description: str = quantity("")
    source_dir: str = quantity("", doc="set by the loader: directory of the case file")

    def validate(self) -> str | None:
        for key in ("vehicle", "leg", "buffer", "ground", "friction"):
            if getattr(self, key) is None:
                return f"missing key '{key}'"
        if self.body_mass_kg() <= 0:
            return (f"key 'vehicle.total_mass_kg' = {self.vehicle.total_mass_kg!r}: expected > "
                    f"the four legs' mass ({N_LEGS * self.leg.leg_mass_kg():g} kg)")
        if self.sea.enabled and np.any(self.touchdown.leg_offsets_m() > 0):
            return ("key 'touchdown.leg_height_step_m': expected 0 with sea.enabled (the deck "
                    "model takes the vehicle pitch only)")
        cross_error = (check_sea_end_time(self.sea, self.simulation.end_time_s)
                       or check_footpad_case(self))
        if cross_error:
            return cross_error
        for kind in PROVENANCE_KINDS:
            for key in getattr(self.provenance, kind):
                try:
                    get_dotted(self, key)
                except (AttributeError, KeyError):
                    return f"key 'provenance.{kind}' lists {key!r}: expected a key of the case"
        if self.provenance.calibrated and not self.provenance.calibrated_against:
            return ("key 'provenance.calibrated_against' is empty: expected the test figures "
                    "the calibrated keys were set from")
        geo = leg_plane_geometry(self)
        if geo["pad_joint_z_m"] - self.leg.footpad_height_m >= -0.05:
            return (f"key 'leg.strut_length_m' = {self.leg.strut_length_m!r}: the footpad sole "
                    "must lie at least 0.05 m below the base plane (engine clearance)")
        return None

    def body_mass_kg(self) -> float:
        """Rocket body alone: the Table 1 total minus the four legs."""
        return self.vehicle.total_mass_kg - N_LEGS * self.leg.leg_mass_kg()


# --- geometry (pure numpy, shared by engines and tests) ---------------------------------

def leg_plane_geometry(case: LanderCase, stroke_m: float = 0.0) -> dict:
    """Leg points in the (radial r, height z) plane of the vehicle frame at buffer stroke
    ``stroke_m`` (0 = fully extended)."""
    lg = case.leg
    th = np.radians(lg.strut_angle_deg)
    a = np.array([lg.strut_hinge_radius_m, lg.strut_hinge_height_m])
    f = a + (lg.strut_length_m - stroke_m) * np.array([np.sin(th), -np.cos(th)])
    b = np.array([lg.aux_hinge_radius_m, lg.aux_hinge_height_m])
    return {"A": a, "F": f, "B": b, "pad_joint_z_m": float(f[1]),
            "footprint_radius_m": float(f[0]), "aux_length_m": float(np.linalg.norm(f - b))}


def leg_azimuth_rad(i: int) -> float:
    """Leg i = 0..3 (leg No. i+1)."""
    return i * np.pi / 2.0


def _rotation(axis, angle_rad) -> np.ndarray:
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle_rad) * k + (1 - np.cos(angle_rad)) * k @ k


def vehicle_pose(case: LanderCase, deck_pitch_rad: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Rotation R and translation t (world = R @ vehicle + t) at touchdown: the first footpad
    sole point (pad centre) to touch on its floor (z = -offset of its leg), or on a deck
    z = theta x pitched by ``deck_pitch_rad`` about +y (tilt in world axes, gravity vertical)."""
    td = case.touchdown
    if td.landing_form == "1-2-1":
        axis = np.array([0.0, 1.0, 0.0])  # +rotation about +y lowers leg 1 (+x)
    elif td.landing_form == "2-2":
        axis = np.array([-1.0, 1.0, 0.0])  # lowers the bisector of legs 1 (+x) and 2 (+y)
    else:
        axis = np.array([0.0, 1.0, 0.0])
    rot = _rotation(axis, np.radians(td.pitch_deg))
    soles = np.array([rot @ sole for sole in pad_sole_points_vehicle(case)])
    floor = -td.leg_offsets_m()  # floor level under each leg (z)
    t = np.array([0.0, 0.0, -(soles[:, 2] - floor - deck_pitch_rad * soles[:, 0]).min()])
    return rot, t


def pad_sole_points_vehicle(case: LanderCase) -> list[np.ndarray]:
    """Footpad sole centres (vehicle frame) at the free-fall stroke, i.e. at touchdown."""
    geo = leg_plane_geometry(case, free_fall_stroke_m(case.buffer.params()))
    out = []
    for i in range(N_LEGS):
        e = radial_unit(i)
        out.append(e * geo["F"][0] + np.array([0, 0, geo["F"][1] - case.leg.footpad_height_m]))
    return out


def radial_unit(i: int) -> np.ndarray:
    az = leg_azimuth_rad(i)
    return np.array([np.cos(az), np.sin(az), 0.0])


def free_fall_stroke_m(p: oleo.OleoParams) -> float:
    """Buffer stroke where gas preload and extension stop balance (F_b(s, 0) = 0, s < 0)."""
    s = 0.0
    for _ in range(50):
        f = float(oleo.buffer_force_n(s, 0.0, p))
        df = (float(oleo.buffer_force_n(s + 1e-7, 0.0, p)) - f) / 1e-7
        s -= f / df
        if abs(f) < 1e-6:
            break
    return s


def static_strut_ratio(case: LanderCase) -> float:
    """Strut axial load per unit vertical footpad load in the leg plane (two-force members)."""
    geo = leg_plane_geometry(case)
    u_fa = (geo["A"] - geo["F"]) / np.linalg.norm(geo["A"] - geo["F"])
    u_fb = (geo["B"] - geo["F"]) / np.linalg.norm(geo["B"] - geo["F"])
    mat = np.column_stack([u_fa, u_fb])
    c_strut, _ = np.linalg.solve(mat, np.array([0.0, 1.0]))
    return float(c_strut)


# --- channels ---------------------------------------------------------------------------
CHANNELS = (
    ChannelSpec("accel", "m/s^2", "rocket body vertical acceleration, positive up", free_fall_g=-1.0,
                peak=True, measured=True, display=("vertical acceleration [g]", 1.0 / G0)),
    ChannelSpec("strut_force", "N", "leg No. 1 (touches first): = strut_force_1", peak=True,
                measured=True, display=("strut force [kN]", 1e-3)),
    ChannelSpec("stroke", "m", "leg No. 1: = stroke_1", peak=True, measured=True,
                display=("buffer stroke [mm]", 1e3)),
    ChannelSpec("ground_force", "N", "leg No. 1: = ground_force_1", peak=True, measured=True,
                display=("footpad ground force [kN]", 1e-3)),
    ChannelSpec("strut_force", "N", "buffer axial force of leg i, compression positive",
                count=N_LEGS, peak=True, measured=True, display=("strut force [kN]", 1e-3)),
    ChannelSpec("strut_gauge_force", "N", "flexible: main-strut axial force at mid-length of leg i "
                "(strain gauges), compression positive", count=N_LEGS, models=("flexible",)),
    ChannelSpec("stroke", "m", "buffer compression of leg i", count=N_LEGS, peak=True, measured=True,
                display=("buffer stroke [mm]", 1e3)),
    ChannelSpec("stroke_rate", "m/s", "buffer compression rate of leg i", count=N_LEGS),
    ChannelSpec("ground_force", "N", "vertical footpad contact force of leg i", count=N_LEGS,
                peak=True, measured=True, display=("footpad ground force [kN]", 1e-3)),
    ChannelSpec("friction_force", "N", "horizontal footpad force magnitude of leg i", count=N_LEGS),
    ChannelSpec("pad_slip_speed", "m/s", "horizontal footpad sole speed on the ground, leg i "
                "(stick below friction.static_transition_velocity_m_s)", count=N_LEGS),
    ChannelSpec("pad_normal_deflection", "m", "footpad of leg i: sole (contact patch) towards the "
                "joint F along the pad axis, compression positive", count=N_LEGS, when="footpad.deflects"),
    ChannelSpec("pad_tangential_deflection", "m", "footpad of leg i: |sole displacement in the pad "
                "plane| relative to the joint F", count=N_LEGS, when="footpad.deflects"),
    ChannelSpec("vehicle_height", "m", "rocket body CG height above the ground"),
    ChannelSpec("vehicle_vertical_velocity", "m/s", "rocket body CG vertical velocity, up"),
    ChannelSpec("vehicle_horizontal_displacement", "m", "|CG horizontal displacement|"),
    ChannelSpec("vehicle_tilt", "rad", "angle of the rocket axis from the vertical"),
    ChannelSpec("stability_margin", "m", "Sec. 4.3: body CG projection to the nearest pad-to-pad "
                "line (horizontal projections, i.e. along gravity)"),
    ChannelSpec("deck_heave", "m", "sea: deck heave h(t) - h(0) at the pitch axis (x = 0)",
                when="sea.enabled"),
    ChannelSpec("deck_pitch", "rad", "sea: deck pitch theta(t), z_deck = h + theta x",
                when="sea.enabled"),
    ChannelSpec("vehicle_downwind_displacement", "m", "sea: body CG displacement along the wind",
                when="sea.enabled"),
    ChannelSpec("settled", "1", "sea: 1 at the last sample if the run ended settled on the deck",
                when="sea.enabled"),
    ChannelSpec("tipped", "1", "sea: 1 at the last sample if the run ended tipped (D <= 0)",
                when="sea.enabled"),
    ChannelSpec("stability_margin_outlook", "m", "sea: stability_margin; at the last sample of a "
                "settled run the minimum of its quasi-static continuation with the deck pitch "
                "to simulation.end_time_s", when="sea.enabled"),
    ChannelSpec("energy_kinetic", "J", "kinetic energy of all bodies"),
    ChannelSpec("energy_potential", "J", "gravity + gas + end stops + ground elastic"),
    ChannelSpec("energy_dissipated", "J", "orifice + seal + ground damping + footpad friction "
                "(+ modal damping)"),
    ChannelSpec("energy_strain", "J", "elastic strain energy of the flexible parts",
                models=("flexible",)),
    ChannelSpec("energy_flexible_kinetic", "J", "kinetic energy of the FFRF parts",
                models=("flexible",)),
    ChannelSpec("energy_error", "J", "total energy minus its initial value"),
)
CHANNEL_UNITS = {n: c.unit for c in CHANNELS for n in c.members()}


def initial_energy_j(case: LanderCase) -> float:
    """Kinetic energy of the whole vehicle at touchdown (the energy-balance scale)."""
    td = case.touchdown
    v2 = td.vertical_velocity_m_s**2 + td.horizontal_velocity_m_s**2
    return 0.5 * case.vehicle.total_mass_kg * v2


SYSTEM = SystemSpec(
    name="rlv_lander",
    description="seed 000: 5.2 t reusable rocket on four inverted legs with oleo-pneumatic buffers",
    case_class=LanderCase,
    models=("rigid", "flexible"),
    engines={"exudyn": ("rigid", "flexible")},
    channels=CHANNELS,
    headline=buffer_headline("accel", member_name("strut_force", 1), member_name("stroke", 1),
                             member_name("ground_force", 1)),
    study=(Metric("peak_accel_g", "accel", "Peak vertical acceleration", "g", scale=1.0 / G0),
           Metric("peak_strut_force_n", "strut_force", "Peak strut load, any leg", "N",
                  over_family=True),
           Metric("max_stroke_m", "stroke", "Maximum buffer stroke, any leg", "m", over_family=True),
           Metric("peak_ground_force_n", "ground_force", "Peak footpad ground force, any leg", "N",
                  over_family=True),
           Metric("min_stability_margin", "stability_margin", "Smallest stability margin (Sec. 4.3)",
                  "m", reduce="min")),
    limits=BUFFER_LIMITS,
    impact_energy_j=initial_energy_j,
    gravity_key="touchdown.gravity_m_s2",
    default_case="rlv_all_legs",
    part_keys=("leg.strut_part", "leg.aux_beam_part"),
    energy_tolerance=0.01,
    energy_tolerances={"flexible": 0.02},
    smoke_overrides={"simulation.end_time_s": 0.04},
    plot_channels=("accel", member_name("strut_force", 1), member_name("stroke", 1),
                   member_name("ground_force", 1)),
    roles={"accel": "accel", "load": "strut_force", "stroke": "stroke",
           "contact_force": "ground_force"},
    onset_channels=("stroke", "strut_force", "accel", "ground_force"),
    causes={**buffer_ground_causes(),
            "structural_flexibility": CauseModel(model="flexible"),  # rigid -> FFRF legs
            "footpad_friction": footpad_friction_cause()},
    cause_notes={"elastomer_hysteresis": "no elastomer element in the oleo-pneumatic buffers"},
    # drop campaigns (cases/studies/rlv_diagnose_campaigns.py): run i drops at value i mod 3
    campaign_conditions={"touchdown.vertical_velocity_m_s": (2.0, 1.5, 2.5)},
    # the impact window: accel and strut-load peaks (5-40 ms) and most of the stroke rise;
    # a flexible fit evaluation costs ~15 s per run at this length (0.45 s: ~25 s)
    record=RecordWindow(window_s=0.25),
    mode_count_key="leg.n_modes",
    mode_count_max_key="leg.reduction_modes",
    convergence_metrics=("peak_strut_force_n", "peak_accel_g"),
    auto_modes_key="leg.auto_modes",
    explain=explain_comparison,
)
