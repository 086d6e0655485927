"""Case sections shared by systems: oleo-pneumatic buffer (seed 000 eqs 1-5), eq-6 ground
contact, eq-7 friction, simulation settings, a measured reference (labelled, never a
result) and design limits."""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from flexland.schema import quantity
from flexland.physics import contact, oleo
from flexland.physics.friction import FrictionParams
from flexland.systems.spec import G0, CauseModel, Metric, Param, direct_overrides


def numeric_fields(section) -> dict:
    """Numeric fields of a section that are set (``None`` = not given)."""
    return {f.name: getattr(section, f.name) for f in dataclasses.fields(section)
            if isinstance(getattr(section, f.name), (int, float))
            and not isinstance(getattr(section, f.name), bool)}


@dataclass(frozen=True, kw_only=True)
class Reference:
    """Measured peaks to compare against (e.g. a paper's drop test), with their source."""

    source: str = quantity(doc="where the numbers come from (paper, table, run)")
    peak_accel_g: float | None = quantity(None, gt=0)
    peak_strut_force_n: float | None = quantity(None, gt=0)
    max_stroke_m: float | None = quantity(None, gt=0)
    note: str = quantity("")

    def as_dict(self) -> dict:
        """Metric key -> measured value for the values that are given."""
        return numeric_fields(self)


@dataclass(frozen=True, kw_only=True)
class Limits:
    """Design limits checked in reports (seed 000: < 4 g, < 1.8e5 N, <= 185 mm)."""

    peak_accel_g: float | None = quantity(None, gt=0)
    peak_strut_force_n: float | None = quantity(None, gt=0)
    max_stroke_m: float | None = quantity(None, gt=0)

    def as_dict(self) -> dict:
        """Limit key -> value for the limits that are set (the spec maps keys to metrics)."""
        return numeric_fields(self)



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
    dynamic_polytropic_exponent: float = quantity(
        0.0, ge=0, le=1.67, doc="exponent at fast strokes (rate-dependent gas); 0 = constant exponent")
    exponent_rate_scale_m_s: float = quantity(0.5, gt=0, doc="stroke rate of the exponent transition")
    seal_pressure_coefficient: float = quantity(
        0.0, ge=0, le=1.0, doc="seal friction per unit gas gauge force (pressure-energised seal)")

    def validate(self) -> str | None:
        if 0 < self.dynamic_polytropic_exponent < 1.0:
            return (f"key 'buffer.dynamic_polytropic_exponent' = {self.dynamic_polytropic_exponent!r}: "
                    f"expected 0 (off) or in [1, 1.67]")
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
class Friction:
    """Seed 000 eq 7 (ADAMS STEP friction), footpad on the cement floor."""

    static_coefficient: float = quantity(gt=0, le=2.0)
    dynamic_coefficient: float = quantity(gt=0, le=2.0)
    static_transition_velocity_m_s: float = quantity(gt=0)
    dynamic_transition_velocity_m_s: float = quantity(gt=0)

    def validate(self) -> str | None:
        if self.dynamic_transition_velocity_m_s <= self.static_transition_velocity_m_s:
            return ("key 'friction.dynamic_transition_velocity_m_s' = "
                    f"{self.dynamic_transition_velocity_m_s!r}: expected > "
                    f"friction.static_transition_velocity_m_s ({self.static_transition_velocity_m_s!r})")
        if self.dynamic_coefficient > self.static_coefficient:
            return (f"key 'friction.dynamic_coefficient' = {self.dynamic_coefficient!r}: expected "
                    f"<= friction.static_coefficient ({self.static_coefficient!r})")
        return None

    def params(self) -> FrictionParams:
        return FrictionParams(self.static_coefficient, self.dynamic_coefficient,
                              self.static_transition_velocity_m_s,
                              self.dynamic_transition_velocity_m_s)


MIN_STEP_S = 1e-6  # smallest solver step accepted (the tests' finest is 1e-5)
MAX_STEPS = 2_000_000  # end_time_s / step_s: beyond, a run takes >= minutes rigid, days flexible


@dataclass(frozen=True, kw_only=True)
class Simulation:
    end_time_s: float = quantity(0.5, gt=0, le=100)
    step_s: float = quantity(1e-4, ge=MIN_STEP_S, le=1e-2,
                             doc="solver step; >= 1 us (no case here needs less)")
    output_step_s: float = quantity(1e-4, gt=0, le=1e-1)
    solver: str = quantity("generalized_alpha", choices=("generalized_alpha", "trapezoidal", "rk4"))
    force_path: str = quantity("symbolic", choices=("symbolic", "python"),
                               doc="user-function path: compiled symbolic or Python reference")

    def validate(self) -> str | None:
        if self.output_step_s < self.step_s:
            return (f"key 'simulation.output_step_s' = {self.output_step_s!r}: "
                    f"expected >= simulation.step_s ({self.step_s!r})")
        if self.end_time_s < self.step_s:
            return (f"key 'simulation.end_time_s' = {self.end_time_s!r}: "
                    f"expected >= simulation.step_s ({self.step_s!r}), at least one step")
        steps = self.end_time_s / self.step_s
        if steps > MAX_STEPS:
            return (f"key 'simulation.step_s' = {self.step_s!r}: end_time_s {self.end_time_s!r} s "
                    f"needs an estimated {steps:,.0f} steps: expected at most {MAX_STEPS:,} "
                    "(raise step_s or shorten end_time_s)")
        return None


# --- how the catalog's buffer and ground causes extend a system with these sections ----------
def _orifice_overrides(case, values: dict) -> dict:
    s = values["orifice_force_scale"]  # F_h ~ 1/A_o^2: scale both areas by 1/sqrt(s)
    b = case.buffer
    return {"buffer.orifice_area_compression_m2": b.orifice_area_compression_m2 / math.sqrt(s),
            "buffer.orifice_area_extension_m2": b.orifice_area_extension_m2 / math.sqrt(s)}


def _seed_seal_friction(features: dict, case) -> list:
    return [{"buffer.seal_friction_n": case.buffer.seal_friction_n * 5}]


def _friction_overrides(case, values: dict) -> dict:
    s = values["friction_coefficient_scale"]  # both coefficients, so dynamic <= static holds
    f = case.friction
    return {"friction.static_coefficient": min(f.static_coefficient * s, 2.0),
            "friction.dynamic_coefficient": min(f.dynamic_coefficient * s, 2.0)}


def buffer_ground_causes() -> dict:
    """Cause id -> CauseModel for a system with the [buffer] and [ground] sections above."""
    return {
        "gas_polytropic_exponent": CauseModel(
            (Param("buffer.polytropic_exponent", 1.0, 1.6),), direct_overrides, element="buffer"),
        "orifice_damping": CauseModel(
            (Param("orifice_force_scale", 0.3, 3.0, log=True),), _orifice_overrides, element="buffer"),
        "seal_friction": CauseModel(
            (Param("buffer.seal_friction_n", 0.0, 8000.0, unit="N"),), direct_overrides,
            seeds=_seed_seal_friction, element="buffer"),
        "ground_compliance": CauseModel(
            (Param("ground.stiffness_n_m_r", 1e6, 1e10, log=True, unit="N/m^r"),
             Param("ground.exponent", 1.0, 2.5),
             Param("ground.max_damping_n_s_m", 1e3, 2e6, log=True, unit="N s/m")),
            direct_overrides, element="ground"),
    }


def footpad_friction_cause() -> CauseModel:
    """The catalog's footpad_friction cause on a system with the [friction] section."""
    return CauseModel((Param("friction_coefficient_scale", 0.2, 3.0, log=True),),
                      _friction_overrides)


def buffer_headline(accel: str, strut: str, stroke: str, ground: str) -> tuple:
    """The Table-2 metrics of a buffered leg (seed 000): body acceleration, strut load and
    buffer stroke of the named channels (the table), plus the footpad ground force."""
    return (
        Metric("peak_accel_g", accel, "Peak vertical acceleration", "g", scale=1.0 / G0,
               display_unit="g", onset=True),
        Metric("peak_strut_force_n", strut, "Peak main-strut load", "N", display_scale=1e-5,
               display_unit="1e5 N", onset=True),
        Metric("max_stroke_m", stroke, "Maximum buffer stroke", "m", display_scale=1e3,
               display_unit="mm", filterable=False),
        Metric("peak_ground_force_n", ground, "Peak footpad ground force", "N",
               display_scale=1e-3, display_unit="kN", in_table=False),
    )


BUFFER_LIMITS = {"peak_accel_g": "peak_accel_g", "peak_strut_force_n": "peak_strut_force_n",
                 "max_stroke_m": "max_stroke_m"}
