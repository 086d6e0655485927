"""Seed 000 lander: named physical parameters ("knobs") of the drop-test conditions and the
condition builder (issue 14 item 5).

Used by ``rlv_loo_sensitivity.py`` (Jacobian of the 9 Table-2 channels) and ``rlv_loo.py
--set`` (``rlv_loo_named.py``: the fit and predictions). A knob is one physical quantity: it may set several tied case keys (pitch and roll
inertia of the axisymmetric body), the test rig (Table 1's pitch and the floor shims that
leave ``group_step`` between touchdown groups: one pair of values for both asymmetric forms),
or the sensor chain (the low-pass of the accelerometer and strain-gauge channels). No knob is
per condition.

Conditions 2-3 follow the ``--reading tilt`` of ``rlv_loo.py``: the vehicle tilted by
``rig.pitch_deg`` and the floor raised under the later legs so that each touchdown group
falls ``rig.group_step_m`` before the next.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from flexland.analysis.calibration import reference_of
from flexland.analysis.report import model_metrics
from flexland.analysis.runs import simulate
from flexland.case import load_case
from flexland.systems import rlv_lander as sysdef

REPO = Path(__file__).resolve().parents[2]
NAMES = ("rlv_all_legs", "rlv_1_2_1", "rlv_2_2")
CASES = {n: REPO / "cases" / f"{n}.toml" for n in NAMES}
CHANNELS = ("peak_accel_g", "peak_strut_force_n", "max_stroke_m")
PATTERN = {"rlv_1_2_1": (0, 1, 2, 1), "rlv_2_2": (0, 0, 1, 1)}
SENSOR_KNOB = "sensor.lowpass_hz"
RIG_KNOBS = ("rig.pitch_deg", "rig.group_step_m")


@dataclass(frozen=True)
class Knob:
    name: str                 # physical name; a case key, rig.*, or sensor.lowpass_hz
    base: float               # value at the reference point of the sensitivity study
    lower: float
    upper: float
    keys: tuple = ()          # tied case keys it sets (default: (name,) for a case key)
    log: bool = True          # fitted in log space
    scale: tuple = ()         # per tied key factor (default 1)
    meaning: str = ""
    bounds: str = ""          # why these bounds (engineering reasoning, no test data)

    def case_keys(self):
        if self.name == SENSOR_KNOB or self.name in RIG_KNOBS:
            return ()
        keys = self.keys or (self.name,)
        return tuple(zip(keys, self.scale or (1.0,) * len(keys)))

    def to_u(self, v):
        return float(np.log(v)) if self.log else float(v)

    def from_u(self, u):
        return float(np.exp(u)) if self.log else float(u)


KNOBS = {k.name: k for k in [
    Knob("buffer.orifice_area_compression_m2", 1.15e-4, 0.6e-4, 2.0e-4,
         meaning="compression orifice A+: oil damping at touchdown",
         bounds="8.7-16 mm orifice in a 120 mm bore: 1e5 N +-50 % at ~1 m/s stroke rate"),
    Knob("buffer.precharge_pressure_pa", 1.6e6, 1.0e6, 2.4e6,
         meaning="gas precharge P0: air-spring preload, settled stroke",
         bounds="static strut load 26 kN reached inside 0-185 mm"),
    Knob("buffer.air_height_m", 0.35, 0.25, 0.9,
         meaning="gas column H0: air-spring stiffness (stroke per unit load change)",
         bounds="> 0.185 m stroke with margin; < the ~1.5 m outer cylinder of a 3.79 m strut"),
    Knob("buffer.polytropic_exponent", 1.10, 1.0, 1.4, log=False,
         meaning="polytropic exponent n of the gas", bounds="isothermal 1.0 to adiabatic 1.4"),
    Knob("vehicle.inertia_xx_kg_m2", 9.0e4, 3.0e4, 2.0e5,
         keys=("vehicle.inertia_xx_kg_m2", "vehicle.inertia_yy_kg_m2"),
         meaning="pitch = roll inertia of the body (axisymmetric, tied)",
         bounds="4900 kg as a 2 m x 8-20 m stage: m(3R^2+L^2)/12 = 2.7e4-1.6e5, +- end masses"),
    Knob("vehicle.cg_height_m", 5.5, 3.5, 8.0,
         meaning="CG above the base plane: lever of the resting tilt", bounds="15 m body, aft-heavy"),
    Knob("leg.strut_angle_deg", 50.0, 42.0, 58.0, log=False,
         meaning="main strut angle from the axis: strut load per pad load",
         bounds="footprint radius 3.3-4.2 m around the paper's 2.4 m stability margin"),
    Knob("ground.stiffness_n_m_r", 1.0e9, 1.0e8, 1.0e10,
         meaning="cement floor contact stiffness k (eq 6)", bounds="0.3-6 mm penetration at 50 kN"),
    Knob("ground.max_damping_n_s_m", 2.0e5, 5.0e4, 1.0e6,
         meaning="floor contact damping c_max (eq 6)", bounds="ADAMS-style 1e4-1e6 N s/m"),
    Knob("friction.static_coefficient", 0.6, 0.3, 0.8,
         keys=("friction.static_coefficient", "friction.dynamic_coefficient"), scale=(1.0, 5.0 / 6.0),
         meaning="pad friction mu_s (mu_d = 5/6 mu_s, tied)", bounds="steel on concrete 0.3-0.8"),
    Knob("buffer.seal_friction_n", 400.0, 100.0, 2000.0,
         meaning="seal friction F_f0", bounds="O-rings to guide bearings on a 120 mm bore"),
    Knob("leg.footpad_mass_kg", 12.0, 6.0, 25.0,
         meaning="footpad mass (unsprung)", bounds="0.5 m steel/aluminium pad"),
    Knob("rig.pitch_deg", 3.0, 2.0, 4.0, log=False,
         meaning="Table 1 pitch at touchdown (conditions 2-3): resting tilt, shims fixed",
         bounds="Table 1 3 deg +- 1 deg rig tolerance"),
    Knob("rig.group_step_m", 0.02, 0.005, 0.08,
         meaning="floor step between touchdown groups (conditions 2-3, both forms)",
         bounds="a few mm levelling tolerance to 80 mm (40 ms lag)"),
    Knob(SENSOR_KNOB, 200.0, 60.0, 500.0,
         meaning="low-pass of the accel and strain-gauge channels",
         bounds="DH8902 anti-alias / typical drop-test filters 60-500 Hz"),
]}


def reference_values(name):
    return reference_of(CASES[name])


def _tilt_offsets(case, pattern, step_m):
    rot, _ = sysdef.vehicle_pose(case)
    z = np.array([(rot @ s)[2] for s in sysdef.pad_sole_points_vehicle(case)])
    floor = z - z.min() - step_m * np.array(pattern, dtype=float)
    return tuple(float(v) for v in floor.max() - floor)


def condition_overrides(name, values: dict, extra: dict | None = None) -> dict:
    """Case overrides of condition ``name`` for knob ``values`` (missing knobs: case values;
    rig knobs missing: 3 deg / 20 mm)."""
    over = dict(extra or {})
    for kname, v in values.items():
        for key, s in KNOBS[kname].case_keys():
            over[key] = v * s
    if name in PATTERN:
        pitch = values.get("rig.pitch_deg", 3.0)
        step = values.get("rig.group_step_m", 0.02)
        probe = load_case(CASES[name], {**over, "touchdown.pitch_deg": pitch,
                                        "touchdown.leg_height_step_m": 0.0})
        over.update({"touchdown.pitch_deg": pitch, "touchdown.leg_height_step_m": 0.0,
                     "touchdown.leg_height_offsets_m": _tilt_offsets(probe, PATTERN[name], step)})
    return over


def run_condition(name, values: dict, extra: dict | None = None, model: str = "rigid"):
    """The Result of condition ``name`` at knob ``values``."""
    return simulate(load_case(CASES[name], condition_overrides(name, values, extra)), model=model)


def channel_values(result, values: dict) -> dict:
    lp = values.get(SENSOR_KNOB, KNOBS[SENSOR_KNOB].base)
    m = model_metrics(result, sysdef.SYSTEM, lp)
    return {k: float(m[k]) for k in CHANNELS}


def evaluate(name, values: dict, extra: dict | None = None, model: str = "rigid") -> dict:
    return channel_values(run_condition(name, values, extra, model), values)
