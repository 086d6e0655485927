"""Public Python API: what case scripts and the CLI call."""
from __future__ import annotations

from pathlib import Path

from flexland.case import load_case
from flexland.engine.base import simulate
from flexland.metrics import summarize
from flexland.results import Result, write_json

__all__ = ["load_case", "simulate", "run_case", "impact_energy_j", "summarize", "Result"]


def impact_energy_j(case) -> float:
    """Kinetic energy at touchdown: the scale of a case's energy-balance error."""
    if case.system == "drop_rig":
        from flexland.systems.drop_rig import initial_energy_j

        return initial_energy_j(case)
    from flexland.systems import rlv_lander

    return rlv_lander.initial_energy_j(case)


def run_case(case_or_path, model: str = "rigid", overrides=(), out_dir: str | Path | None = None,
             progress: bool = False) -> tuple[Result, dict]:
    """Load (if needed), simulate and summarise a case; write result.csv, summary.json and
    a figure to ``out_dir`` when given. Returns (result, summary)."""
    case = load_case(case_or_path, overrides) if not hasattr(case_or_path, "system") else case_or_path
    result = simulate(case, model=model, progress=progress)
    summary = summarize(result, impact_energy_j(case))
    summary.update({"case": case.name, "model": model,
                    "wall_time_s": result.meta.get("wall_time_s"),
                    "engine": {k: v for k, v in result.meta.items() if k != "dense"}})
    if out_dir is not None:
        from flexland.plots import plot_channels

        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        result.save_csv(out / "result.csv")
        write_json(out / "summary.json", summary)
        chans = [c for c in ("accel", "strut_force", "stroke", "ground_force") if c in result.channels]
        if not chans:  # multi-leg systems: first leg
            chans = [c for c in ("accel", "strut_force_1", "stroke_1", "ground_force_1")
                     if c in result.channels]
        plot_channels({f"{case.name} ({model})": result}, out / "channels.png", chans,
                      title=f"{case.name}: {model} model")
    return result, summary
