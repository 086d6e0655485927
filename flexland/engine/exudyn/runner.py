"""Common exudyn solve: settings from the case, divergence detection, sensor read-back."""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Callable

import exudyn as exu
import numpy as np

from flexland.errors import SimulationDiverged
from flexland.results import Result


@dataclass
class BuiltModel:
    """What a system's builder hands the run skeleton: the assembled-to-be system, how to
    read its channels after the solve, solver tuning, metadata and the divergence hint."""

    sc: object
    mbs: object
    read_channels: Callable  # () -> (time_s, {channel: samples}) after the solve
    divergence_hint: str
    configure: Callable | None = None  # (SimulationSettings) -> None, model-specific tuning
    meta: dict = field(default_factory=dict)
    keep: list = field(default_factory=list)  # user functions that must outlive the solve


def run(built: BuiltModel, case, model: str, progress: bool = False) -> Result:
    """The one run skeleton: assemble -> settings -> solve (divergence check) -> channels ->
    Result with the engine metadata (version, model, step, solver statistics)."""
    built.mbs.Assemble()
    settings = make_settings(case.simulation, progress=progress)
    if built.configure is not None:
        built.configure(settings)
    info = solve(built.mbs, case.simulation, settings, built.divergence_hint)
    info.update(solver_statistics(built.mbs))
    t, chans = built.read_channels()
    meta = {"engine": "exudyn", "exudyn_version": exu.__version__, "model": model,
            "force_path": case.simulation.force_path, "step_s": case.simulation.step_s,
            "solver": case.simulation.solver, **built.meta, **info}
    built.keep.clear()
    return Result(t, chans, {}, meta)


def solver_statistics(mbs) -> dict:
    stats = mbs.sys["dynamicSolver"].it if "dynamicSolver" in mbs.sys else None
    if stats is None:
        return {}
    return {"steps": int(stats.currentStepIndex), "newton_iterations": int(stats.newtonStepsCount),
            "jacobian_updates": int(stats.newtonJacobiCount)}


def make_settings(sim, progress: bool = False, newton_modified: bool = True):
    """SimulationSettings for ``sim`` (a case's [simulation] section)."""
    s = exu.SimulationSettings()
    n_steps = int(round(sim.end_time_s / sim.step_s))
    s.timeIntegration.numberOfSteps = n_steps
    s.timeIntegration.endTime = sim.end_time_s
    s.timeIntegration.verboseMode = 0
    s.solution.file.write = False
    s.solution.sensors.writePeriod = sim.output_step_s
    s.solution.file.writeInitialValues = True
    s.show.computationTime = False
    s.show.statistics = False
    if sim.solver == "trapezoidal":
        s.timeIntegration.generalizedAlpha.spectralRadius = 1.0
    else:
        s.timeIntegration.generalizedAlpha.spectralRadius = 0.9
    s.timeIntegration.generalizedAlpha.computeInitialAccelerations = True
    s.timeIntegration.newton.useModifiedNewton = newton_modified
    s.timeIntegration.newton.relativeTolerance = 1e-10
    s.timeIntegration.newton.absoluteTolerance = 1e-8
    s.timeIntegration.newton.maxIterations = 25
    s.timeIntegration.adaptiveStep = False
    s.timeIntegration.stepInformation = 0
    s.linearSolver.solverType = exu.LinearSolverType.EXUdense
    if progress:
        s.timeIntegration.verboseMode = 1
    return s


def solve(mbs, sim, settings, likely_cause: str) -> dict:
    """Run the dynamic solve; raise SimulationDiverged with time and cause on failure."""
    solver_type = (exu.DynamicSolverType.RK44 if sim.solver == "rk4"
                   else exu.DynamicSolverType.GeneralizedAlpha)
    t0 = time.perf_counter()
    ok = True
    message = ""
    exu.config.printToConsole = False  # exudyn prints failure banners; we raise one line
    try:
        ok = mbs.SolveDynamic(settings, solverType=solver_type, showHints=False)
    except Exception as exc:  # exudyn raises on Newton failure / NaN
        ok, message = False, str(exc).strip().splitlines()[-1] if str(exc).strip() else repr(exc)
    finally:
        exu.config.printToConsole = True
    wall = time.perf_counter() - t0
    t_reached = float(mbs.systemData.GetTime())
    if not ok:
        raise SimulationDiverged(
            f"stopped at t = {t_reached:.6g} s of {sim.end_time_s:g} s; {likely_cause}"
            + (f" (solver: {message})" if message else ""))
    return {"wall_time_s": wall, "t_end_s": t_reached}


def sensor_values(mbs, sensor) -> tuple[np.ndarray, np.ndarray]:
    data = np.asarray(mbs.GetSensorStoredData(sensor))
    return data[:, 0], data[:, 1:]


def check_finite(name: str, t: np.ndarray, values: np.ndarray, limit: float, cause: str) -> None:
    """Raise SimulationDiverged at the first sample that is non-finite or beyond ``limit``."""
    bad = ~np.isfinite(values) | (np.abs(values) > limit)
    if np.any(bad):
        i = int(np.argmax(bad))
        raise SimulationDiverged(
            f"{name} = {values[i]:.3g} at t = {t[i]:.6g} s exceeds {limit:g}; {cause}")


def is_finite_number(x: float) -> bool:
    return isinstance(x, float) and math.isfinite(x)
