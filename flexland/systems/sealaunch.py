"""Seed 002 sea launch, prelaunch phase: a 120 t launch vehicle standing on a launchpad and held
by 12 adapters (3 groups of 4) against the guideways of a frame launcher on a rolling,
pitching transport vessel (Wang et al. 2024, Aerospace 11, 399).

Frames (:mod:`flexland.physics.vessel`): world x along the ship, y to port, z up, the
vessel's rotation centre O at the origin; launcher frame L = vessel-fixed, origin O, rotated
by ``Ry(pitch) Rx(roll)``, its z-axis the launcher axis. At t = 0 the vessel is level and
at rest; the vehicle stands upright on the axis, its base on the launchpad (the plane
z_L = l - h_cg, l = ``vessel.rotation_centre_to_cg_m``) at static equilibrium.

The vehicle (rigid, or FFRF with ``--model flexible``) touches the launcher only through
contacts (eq 14 normal force, eq 15 friction, :mod:`flexland.physics.adapter_contact`):

* adapter i (1..12): group j = (i-1) // 4 at height ``adapters.levels_m[j]`` above the
  vehicle base, azimuth ``adapters.azimuth_offset_deg + 90 (i-1) mod 4`` deg, contact
  point on the adapter face at ``adapters.contact_radius_m`` from the vehicle axis, pressed
  ``adapters.interference_m`` into a cylindrical guideway about the launcher axis;
* the launchpad: the vehicle base ring at ``pad.contact_radius_m``, ``pad.contact_points``
  points sharing the pad's Table-3 law (stiffness and damping divided equally, so the
  whole base has the Table-3 force-penetration curve).

``roll`` is the vehicle's rotation about the launcher axis relative to the launcher (the
angle a launcher-mounted sensor sees, Fig. 2), the twist part of R_L^T R_V.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from flexland.physics import contact
from flexland.physics.adapter_contact import StepFrictionParams
from flexland.physics.vessel import VesselMotion
from flexland.schema import quantity, section
from flexland.systems.sections import Simulation, numeric_fields
from flexland.systems.spec import (ALIGN_RECORD_START, CauseModel, ChannelSpec, Metric, Param,
                                   RecordWindow, SystemSpec, direct_overrides)

N_GROUPS, PER_GROUP = 3, 4
N_ADAPTERS = N_GROUPS * PER_GROUP
DEG = 180.0 / math.pi


@dataclass(frozen=True, kw_only=True)
class Vehicle:
    """Table 2 mass properties (about the CG) and the body radius."""

    mass_kg: float = quantity(gt=0, doc="Table 2: 120,000 kg")
    length_m: float = quantity(gt=0, doc="Table 2: 30.888 m")
    cg_from_tip_m: float = quantity(gt=0, doc="Table 2: distance from the CG to the fairing tip")
    inertia_xx_kg_m2: float = quantity(gt=0, doc="Table 2, transverse, about the CG")
    inertia_yy_kg_m2: float = quantity(gt=0, doc="Table 2, transverse, about the CG")
    inertia_zz_kg_m2: float = quantity(gt=0, doc="Table 2, about the vehicle axis")
    radius_m: float = quantity(gt=0, lt=10, doc="body radius (drawing, checks, flexible part)")
    # flexible model (--model flexible): the vehicle as a CB/FFRF body
    part: str = quantity("", doc="part file of the flexible vehicle (fem_meshes/sealaunch_*.toml)")
    n_modes: int = quantity(6, ge=0, le=40, doc="fixed-interface CB modes of the vehicle part")
    reduction_modes: int = quantity(12, ge=1, le=60, doc="modes computed and cached")
    damping_ratio: float = quantity(0.01, ge=0, lt=1, doc="modal damping of the flexible vehicle")
    axial_stiffening: bool = quantity(False, doc="flexible model: the axial-force (stress-stiffening) "
                                      "term of the vehicle's centre line (ffrf_stiffening_setup). Default "
                                      "off: the peak compression is 0.8 % of pi^2 EI/L^2 and the term "
                                      "moves the peaks < 0.4 % (benchmarks/results/2026-12-25-axial)")
    free_free_damping: bool = quantity(False, doc="flexible model: modal damping on the vehicle's "
                                       "free-free modes instead of its fixed-interface (CB) modes")

    def validate(self) -> str | None:
        if self.cg_from_tip_m >= self.length_m:
            return (f"key 'vehicle.cg_from_tip_m' = {self.cg_from_tip_m!r}: expected < "
                    f"vehicle.length_m ({self.length_m!r})")
        if self.n_modes > self.reduction_modes:
            return (f"key 'vehicle.n_modes' = {self.n_modes!r}: expected <= "
                    f"vehicle.reduction_modes ({self.reduction_modes!r})")
        return None

    def cg_height_m(self) -> float:
        """CG above the vehicle base."""
        return self.length_m - self.cg_from_tip_m


@dataclass(frozen=True, kw_only=True)
class Vessel:
    """Table 1 driving (angles ``A sin(2 pi t / T + phase)``, see flexland.physics.vessel)."""

    roll_amplitude_deg: float = quantity(2.6, ge=0, le=30, doc="Table 1: 2.6 deg (level-4 sea)")
    pitch_amplitude_deg: float = quantity(1.1, ge=0, le=30, doc="Table 1: 1.1 deg")
    period_s: float = quantity(7.0, gt=0, le=60, doc="Table 1 / Sec. 4.2: T = 7 s")
    roll_phase_deg: float = quantity(90.0, ge=-360, le=360, doc="Table 1: 90 / 45 / 0 (modes 1-3)")
    pitch_phase_deg: float = quantity(90.0, ge=-360, le=360, doc="Table 1: 90 in every mode")
    ramp_time_s: float = quantity(7.0, ge=0, le=60, doc="amplitude ramp from rest (cubic STEP)")
    rotation_centre_to_cg_m: float = quantity(18.0, gt=0, le=200, doc="Sec. 3.3: l = 18 m, vessel "
                                              "rotation centre to the vehicle CG")
    heave_amplitude_m: float = quantity(0.0, ge=0, le=20, doc="eq 5 heave (0: the 2-DOF drive)")
    heave_phase_deg: float = quantity(0.0, ge=-360, le=360)

    def motion(self) -> VesselMotion:
        return VesselMotion(math.radians(self.roll_amplitude_deg),
                            math.radians(self.pitch_amplitude_deg), self.period_s,
                            math.radians(self.roll_phase_deg), math.radians(self.pitch_phase_deg),
                            self.ramp_time_s, self.heave_amplitude_m,
                            math.radians(self.heave_phase_deg))


@dataclass(frozen=True, kw_only=True)
class ContactSet:
    """Eq 14 normal law + eq 15 friction (Table 3 columns); SI (N/m^e, N s/m, m/s)."""

    stiffness_n_m_e: float = quantity(gt=0, doc="k of k g^e, SI [N/m^e]")
    exponent: float = quantity(ge=1.0, le=3.0, doc="e")
    damping_n_s_m: float = quantity(ge=0, doc="c [N s/m] (full beyond the ramp depth)")
    full_damping_penetration_m: float = quantity(gt=0, doc="'maximum penetration depth' d_max")
    dynamic_coefficient: float = quantity(ge=0, le=2.0, doc="mu_d")
    static_excess: float = quantity(ge=0, le=1.0, doc="mu_s - mu_d (Sec. 4.3.3 study: 0.02)")
    static_transition_velocity_m_s: float = quantity(gt=0, doc="V_s")
    dynamic_transition_velocity_m_s: float = quantity(gt=0, doc="V_d (> V_s)")

    def validate(self) -> str | None:
        if self.dynamic_transition_velocity_m_s <= self.static_transition_velocity_m_s:
            return ("key 'dynamic_transition_velocity_m_s' = "
                    f"{self.dynamic_transition_velocity_m_s!r}: expected > "
                    f"static_transition_velocity_m_s ({self.static_transition_velocity_m_s!r}) "
                    "(eq 15: V_s < V_d)")
        return None

    @property
    def static_coefficient(self) -> float:
        return self.dynamic_coefficient + self.static_excess

    def friction(self) -> StepFrictionParams:
        return StepFrictionParams(self.static_coefficient, self.dynamic_coefficient,
                                  self.static_transition_velocity_m_s,
                                  self.dynamic_transition_velocity_m_s)

    def normal(self, share: float = 1.0) -> contact.ContactParams:
        """The normal law of one of ``1/share`` points sharing this contact."""
        return contact.ContactParams(self.stiffness_n_m_e * share, self.exponent,
                                     self.full_damping_penetration_m, self.damping_n_s_m * share)


@dataclass(frozen=True, kw_only=True)
class Adapters(ContactSet):
    levels_m: tuple[float, ...] = quantity(doc="heights of the 3 groups above the vehicle base")
    azimuth_offset_deg: float = quantity(45.0, ge=-180, le=180, doc="azimuth of adapter 1 from x")
    contact_radius_m: float = quantity(gt=0, lt=10, doc="adapter face from the vehicle axis")
    interference_m: float = quantity(ge=0, lt=0.05, doc="assembly interference of each adapter")

    def validate(self) -> str | None:
        if len(self.levels_m) != N_GROUPS:
            return (f"key 'adapters.levels_m' = {list(self.levels_m)!r}: expected {N_GROUPS} "
                    "heights (3 groups of 4 adapters)")
        return super().validate()


PAD_FRICTION_MODELS = ("distributed", "central")


@dataclass(frozen=True, kw_only=True)
class Pad(ContactSet):
    """The base ring on the launchpad. Normal forces act at the ring points (the base's tilt
    stiffness). Friction either at each ring point from its own slip (``distributed``: a
    friction torque about the axis up to mu W r) or as one force at the base centre from the
    centre's slip and the whole normal force (``central``: no friction lever about the axis,
    the single contact incident an ADAMS solid-to-solid contact of two flat faces reports)."""

    contact_points: int = quantity(8, ge=3, le=64, doc="points of the base ring on the pad")
    contact_radius_m: float = quantity(gt=0, lt=10, doc="base ring radius")
    friction_model: str = quantity("central", choices=PAD_FRICTION_MODELS,
                                   doc="where the pad friction acts (see Pad)")


@dataclass(frozen=True, kw_only=True)
class Environment:
    gravity_m_s2: float = quantity(9.8, ge=0, lt=100, doc="Sec. 4.2 item 5: 9.8 m/s^2")
    wind_force_n: float = quantity(0.0, ge=0, lt=1e7, doc="Sec. 4.2 item 4: 5948 N at the CG "
                                   "(6-DOF drive); 0 in the 2-DOF drive (Sec. 4.3.1)")
    wind_direction_deg: float = quantity(90.0, ge=-360, le=360, doc="azimuth from world x: 90 = +y")


@dataclass(frozen=True, kw_only=True)
class SeaLaunchSimulation(Simulation):
    """The shared settings; this system's force paths: ``compiled`` (all contacts in one
    numba kernel, the default), ``python`` (one connector per contact, the numpy law: the
    readable reference) and ``symbolic`` (the same with exudyn symbolic functions: correct but
    ~200x slower than python here, see flexland/engine/exudyn/sealaunch_kernel.py)."""

    end_time_s: float = quantity(21.0, gt=0, le=600)
    force_path: str = quantity("compiled", choices=("compiled", "python", "symbolic"),
                               doc="contact force path (see SeaLaunchSimulation)")


@dataclass(frozen=True, kw_only=True)
class Reference:
    """The paper's figures (a labelled reference column, never a result)."""

    source: str = quantity(doc="where the numbers come from")
    roll_drift_deg_s: float | None = quantity(None, doc="mean roll rate over a cycle")
    residual_roll_deg: float | None = quantity(None)
    max_abs_roll_deg: float | None = quantity(None)
    note: str = quantity("")

    def as_dict(self) -> dict:
        return numeric_fields(self)


@dataclass(frozen=True, kw_only=True)
class Limits:
    max_abs_roll_deg: float | None = quantity(None, gt=0, doc="signal-interface alignment limit")
    peak_adapter_force_n: float | None = quantity(None, gt=0)

    def as_dict(self) -> dict:
        return numeric_fields(self)


@dataclass(frozen=True, kw_only=True)
class SeaLaunchCase:
    system: str = quantity(choices=("sealaunch",))
    vehicle: Vehicle = None  # type: ignore[assignment]
    adapters: Adapters = None  # type: ignore[assignment]
    pad: Pad = None  # type: ignore[assignment]
    vessel: Vessel = section(Vessel)
    environment: Environment = section(Environment)
    simulation: SeaLaunchSimulation = section(SeaLaunchSimulation)
    reference: Reference | None = None
    limits: Limits = section(Limits)
    name: str = quantity("sealaunch")
    description: str = quantity("")
    source_dir: str = quantity("", doc="set by the loader: directory of the case file")

    def validate(self) -> str | None:
        for key in ("vehicle", "adapters", "pad"):
            if getattr(self, key) is None:
                return f"missing key '{key}'"
        top = max(self.adapters.levels_m)
        if top >= self.vehicle.length_m or min(self.adapters.levels_m) <= 0:
            return (f"key 'adapters.levels_m' = {list(self.adapters.levels_m)!r}: expected "
                    f"heights in (0, vehicle.length_m = {self.vehicle.length_m!r})")
        if self.pad_height_m() <= 0:
            return (f"key 'vessel.rotation_centre_to_cg_m' = "
                    f"{self.vessel.rotation_centre_to_cg_m!r}: expected > the CG height "
                    f"above the base ({self.vehicle.cg_height_m():g} m)")
        return None

    def pad_height_m(self) -> float:
        """Launchpad plane above O in launcher axes (the base rests there, CG at l)."""
        return self.vessel.rotation_centre_to_cg_m - self.vehicle.cg_height_m()

    def guide_radius_m(self) -> float:
        return self.adapters.contact_radius_m - self.adapters.interference_m


# --- geometry (pure numpy: engines and tests) ------------------------------------------
def adapter_points_vehicle(case: SeaLaunchCase) -> np.ndarray:
    """(12, 3) adapter contact points in vehicle axes (origin on the axis at the base)."""
    a = case.adapters
    out = []
    for i in range(N_ADAPTERS):
        j, k = divmod(i, PER_GROUP)
        az = math.radians(a.azimuth_offset_deg + 90.0 * k)
        out.append([a.contact_radius_m * math.cos(az), a.contact_radius_m * math.sin(az),
                    a.levels_m[j]])
    return np.array(out)


def pad_points_vehicle(case: SeaLaunchCase) -> np.ndarray:
    p = case.pad
    az = 2.0 * np.pi * np.arange(p.contact_points) / p.contact_points
    return np.column_stack([p.contact_radius_m * np.cos(az), p.contact_radius_m * np.sin(az),
                            np.zeros(p.contact_points)])


def static_pad_penetration_m(case: SeaLaunchCase) -> float:
    """Base penetration carrying the weight: W = k g^e (the whole pad)."""
    w = case.vehicle.mass_kg * case.environment.gravity_m_s2
    return (w / case.pad.stiffness_n_m_e) ** (1.0 / case.pad.exponent)


def initial_base_height_m(case: SeaLaunchCase) -> float:
    """Vehicle base (z of the vehicle-frame origin) at t = 0, world = launcher axes."""
    return case.pad_height_m() - static_pad_penetration_m(case)


def vessel_kinetic_energy_scale_j(case: SeaLaunchCase, n: int = 2001) -> float:
    """Energy-balance scale: the peak kinetic energy of the vehicle if it moved rigidly with
    the launcher over a steady cycle, 1/2 m |w x r_cg|^2 + 1/2 w.I w (the vehicle starts at
    rest, so its initial kinetic energy is no scale; this is the energy the vessel motion
    puts through the system each cycle)."""
    m = case.vessel.motion()
    steady = VesselMotion(m.roll_amplitude_rad, m.pitch_amplitude_rad, m.period_s,
                          m.roll_phase_rad, m.pitch_phase_rad, 0.0, m.heave_amplitude_m,
                          m.heave_phase_rad)
    t = np.linspace(0.0, m.period_s, n)
    rot, omega, _, o_t = steady.pose(t)
    rot = np.moveaxis(np.array([[np.broadcast_to(np.asarray(e, float), t.shape) for e in r]
                                for r in rot]), (0, 1), (-2, -1))
    w = np.column_stack([np.broadcast_to(np.asarray(c, float), t.shape) for c in omega])
    r_cg = rot @ np.array([0.0, 0.0, case.vessel.rotation_centre_to_cg_m])
    v = np.cross(w, r_cg) + np.column_stack([np.broadcast_to(np.asarray(c, float), t.shape)
                                             for c in o_t])
    v_ = case.vehicle
    inertia = np.diag([v_.inertia_xx_kg_m2, v_.inertia_yy_kg_m2, v_.inertia_zz_kg_m2])
    wl = np.einsum("nji,nj->ni", rot, w)
    ke = 0.5 * v_.mass_kg * np.einsum("ni,ni->n", v, v) + 0.5 * np.einsum("ni,ij,nj->n", wl, inertia, wl)
    return float(ke.max())


# --- channels ---------------------------------------------------------------------------
_ANG = ("roll [deg]", DEG)
CHANNELS = (
    ChannelSpec("roll", "rad", "vehicle rotation about the launcher axis relative to the launcher "
                "(twist of R_L^T R_V), counter-clockwise about +z_L", peak=True, measured=True,
                display=_ANG),
    ChannelSpec("roll_rate", "rad/s", "vehicle axial angular velocity relative to the launcher",
                display=("roll rate [deg/s]", DEG)),
    ChannelSpec("roll_cycle_rate", "rad/s", "(roll(t) - roll(t - T)) / T: the roll drift rate "
                "over the preceding vessel period (from roll(0) while t < T)",
                display=("roll drift over the last period [deg/s]", DEG)),
    ChannelSpec("vessel_roll", "rad", "vessel roll angle alpha (about world x)", display=_ANG),
    ChannelSpec("vessel_pitch", "rad", "vessel pitch angle beta (about world y)",
                display=("pitch [deg]", DEG)),
    ChannelSpec("vehicle_tilt", "rad", "angle between the vehicle axis and the launcher axis",
                display=("tilt [mrad]", 1e3)),
    ChannelSpec("cg_offset_x", "m", "vehicle CG from the launcher axis, launcher x"),
    ChannelSpec("cg_offset_y", "m", "vehicle CG from the launcher axis, launcher y"),
    ChannelSpec("cg_path_x", "m", "vehicle CG world x (horizontal path, Sec. 3.3)"),
    ChannelSpec("cg_path_y", "m", "vehicle CG world y (horizontal path, Sec. 3.3)"),
    ChannelSpec("adapter_force", "N", "normal force of adapter i on its guideway", count=N_ADAPTERS,
                peak=True, measured=True, display=("adapter force [kN]", 1e-3)),
    ChannelSpec("adapter_force_max", "N", "largest adapter normal force at each instant (envelope)",
                display=("largest adapter force [kN]", 1e-3)),
    ChannelSpec("adapter_friction", "N", "friction force magnitude of adapter i", count=N_ADAPTERS),
    ChannelSpec("pad_force", "N", "launchpad normal force on the vehicle base (all points)",
                peak=True, display=("pad force [kN]", 1e-3)),
    ChannelSpec("pad_friction", "N", "magnitude of the launchpad's total friction force",
                display=("pad friction [kN]", 1e-3)),
    ChannelSpec("pad_friction_torque", "N m", "launchpad friction torque about the launcher axis",
                display=("pad torque [kN m]", 1e-3)),
    ChannelSpec("adapter_friction_torque", "N m", "adapters' friction torque about the launcher axis",
                display=("adapter torque [kN m]", 1e-3)),
    ChannelSpec("pad_slip_speed", "m/s", "largest slip speed of the base points on the pad",
                display=("pad slip [mm/s]", 1e3)),
    ChannelSpec("adapter_slip_speed", "m/s", "largest slip speed of the adapters",
                display=("adapter slip [mm/s]", 1e3)),
    ChannelSpec("energy_kinetic", "J", "vehicle kinetic energy (incl. vibration when flexible)"),
    ChannelSpec("energy_potential", "J", "gravity + contact elastic (+ strain) - wind potential"),
    ChannelSpec("energy_dissipated", "J", "contact damping + friction (+ modal damping) work"),
    ChannelSpec("energy_base_work", "J", "work of the launcher (prescribed vessel motion) on the vehicle"),
    ChannelSpec("energy_strain", "J", "elastic strain energy of the flexible vehicle",
                models=("flexible",)),
    ChannelSpec("energy_error", "J", "kinetic + potential + dissipated - base work, minus its initial value"),
)
CHANNEL_UNITS = {n: c.unit for c in CHANNELS for n in c.members()}

HEADLINE = (
    Metric("roll_drift_deg_s", "roll_cycle_rate", "Roll drift rate (last vessel period)", "deg/s",
           reduce="final", scale=DEG, filterable=False),
    Metric("residual_roll_deg", "roll", "Roll at the end of the run", "deg", reduce="final",
           scale=DEG, filterable=False),
    Metric("max_abs_roll_deg", "roll", "Largest |roll|", "deg", reduce="max_abs", scale=DEG,
           filterable=False),
    Metric("peak_adapter_force_n", "adapter_force_max", "Peak adapter force, any adapter", "N",
           display_scale=1e-3, display_unit="kN"),
    Metric("peak_pad_force_n", "pad_force", "Peak launchpad force", "N", display_scale=1e-3,
           display_unit="kN", in_table=False),
)
STUDY = HEADLINE + (
    Metric("mean_roll_rate_deg_s", "roll", "Least-squares roll rate over the run", "deg/s",
           reduce="mean_rate", scale=DEG, filterable=False),
)


def _adapter_friction_seeds(features: dict, case) -> list:
    """Fit start at the case's own adapter coefficients (the nominal model)."""
    a = case.adapters
    return [{"adapters.dynamic_coefficient": a.dynamic_coefficient,
             "adapters.static_excess": a.static_excess}]


SYSTEM = SystemSpec(
    name="sealaunch",
    description="seed 002: 120 t launch vehicle on 12 adapters and a launchpad on a rolling, "
                "pitching sea-launch vessel (roll drift by contact friction)",
    case_class=SeaLaunchCase,
    models=("rigid", "flexible"),
    engines={"exudyn": ("rigid", "flexible"), "scipy": ("rigid",)},
    channels=CHANNELS,
    headline=HEADLINE,
    study=STUDY,
    limits={"max_abs_roll_deg": "max_abs_roll_deg", "peak_adapter_force_n": "peak_adapter_force_n"},
    impact_energy_j=vessel_kinetic_energy_scale_j,
    gravity_key="environment.gravity_m_s2",
    default_case="sealaunch_mode3",
    part_keys=("vehicle.part",),
    energy_tolerance=0.02,
    smoke_overrides={"simulation.end_time_s": 0.5, "vessel.ramp_time_s": 1.0},
    plot_channels=("roll", "vessel_roll", "adapter_force_1", "pad_friction"),
    roles={"load": "adapter_force_max", "contact_force": "pad_force"},
    onset_channels=(),
    # the catalog's contact-friction cause; the vehicle's "feet" here are its 12 adapters on the
    # guideways: their eq-15 coefficients mu_d and mu_s - mu_d (Table 3: 0.10 and 0.05) fitted
    # directly. The launchpad's friction is left out: with the central pad friction of the cases it
    # has no lever about the axis (pad mu_d 0.05 or 0.2 moves roll and adapter forces by < 0.6 %
    # NRMSE over 14 s, measured, against 2-5 % for adapter mu_d 0.05-0.3).
    causes={"footpad_friction": CauseModel(
        (Param("adapters.dynamic_coefficient", 0.02, 0.8, log=True),
         Param("adapters.static_excess", 0.0, 0.4)), direct_overrides, seeds=_adapter_friction_seeds)},
    # roll records (no touchdown): 14-21 s from the vessel's start at rest; data time zero is model
    # time zero up to a clock offset (+-50 ms); the first 0.5 s (filter start-up) is skipped and the
    # window runs to the record's end; 5 Hz comparison low-pass (vessel period 7 s, the adapter
    # contacts' slip-stick events a few Hz)
    record=RecordWindow(align=ALIGN_RECORD_START, window_s=20.5, start_s=0.5, max_offset_s=0.05,
                        lowpass_hz=5.0),
    # runs of a synthetic campaign differ in the vessel's roll phase (Table 1: mode 3 = 0, mode 2
    # = 45, mode 1 = 90 deg) and roll amplitude
    campaign_conditions={"vessel.roll_phase_deg": (0.0, 45.0, 90.0, 22.5, 67.5),
                         "vessel.roll_amplitude_deg": (2.6, 2.6, 2.6, 2.2, 2.2)},
    cause_notes={"gas_polytropic_exponent": "no oleo-pneumatic buffer",
                 "orifice_damping": "no oleo-pneumatic buffer",
                 "seal_friction": "no oleo-pneumatic buffer",
                 "elastomer_hysteresis": "adapters are modelled as eq-14 contacts",
                 "ground_compliance": "not in the catalog form for this system"},
    mode_count_key="vehicle.n_modes",
    mode_count_max_key="vehicle.reduction_modes",
    convergence_metrics=("roll_drift_deg_s", "peak_adapter_force_n"),
)
