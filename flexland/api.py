"""Public Python API: what case scripts and the CLI call."""
from __future__ import annotations

from pathlib import Path

from flexland.analysis.metrics import summarize
from flexland.analysis.runs import simulate
from flexland.case import load_case
from flexland.errors import UserInputError
from flexland.results import Result, write_json
from flexland.systems.registry import all_systems, get_system, system_of
from flexland.systems.spec import get_dotted

__all__ = ["load_case", "simulate", "run_case", "compare_case", "impact_energy_j", "summarize",
           "Result", "diagnose", "synth_campaign", "build_reduced_body", "calibrate_and_predict",
           "get_system", "system_of", "all_systems"]


def diagnose(campaign_dir, out_dir=None, workers: int = 2, causes=None, **kwargs) -> dict:
    """Measured campaign -> what the model gets wrong, the named cause, the gain
    (``flexland.validation.diagnose``)."""
    from flexland.validation.diagnose import diagnose as _diagnose

    return _diagnose(campaign_dir, out_dir, workers=workers, causes=causes, **kwargs)


def synth_campaign(case_source, out_dir, causes=(), params=None, seed: int = 0, **kwargs):
    """A synthetic campaign with a hidden effect and a sensor model (``flexland.validation``)."""
    from flexland.validation.synth import synth_campaign as _synth

    return _synth(case_source, out_dir, causes=causes, params=params, seed=seed, **kwargs)


def build_reduced_body(part, n_modes: int = 8, **kwargs):
    """gmsh -> FE -> Craig-Bampton ReducedBody, cached by content hash (``flexland.fem``)."""
    from flexland.fem.cache import build_reduced_body as _build

    return _build(part, n_modes, **kwargs)


def calibrate_and_predict(*args, **kwargs) -> dict:
    """Calibrate named parameters on one case's reference peaks, predict others."""
    from flexland.analysis.calibration import calibrate_and_predict as _cp

    return _cp(*args, **kwargs)


def impact_energy_j(case) -> float:
    """Kinetic energy at touchdown: the scale of a case's energy-balance error."""
    return float(system_of(case).impact_energy_j(case))


def _as_case(case_or_path, overrides=()):
    return case_or_path if hasattr(case_or_path, "system") else load_case(case_or_path, overrides)


def run_case(case_or_path, model: str = "rigid", overrides=(), out_dir: str | Path | None = None,
             progress: bool = False, engine: str = "exudyn") -> tuple[Result, dict]:
    """Load (if needed), simulate and summarise a case; write result.csv (+ result.json
    sidecar), summary.json, the resolved case and a figure to ``out_dir`` when given.
    Returns (result, summary)."""
    case = _as_case(case_or_path, overrides)
    spec = system_of(case)
    result = simulate(case, model=model, engine=engine, progress=progress)
    summary = summarize(result, spec, case)
    summary.update({"case": case.name, "system": spec.name, "model": model,
                    "wall_time_s": result.meta.get("wall_time_s"),
                    "engine": {k: v for k, v in result.meta.items() if k != "dense"}})
    if out_dir is not None:
        from flexland.analysis.plots import plot_channels

        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        result.save(out)
        write_json(out / "summary.json", summary)
        chans = [c for c in spec.plot_channels if c in result.channels]
        plot_channels({f"{case.name} ({model})": result}, out / "channels.png", chans,
                      title=f"{case.name}: {model} model")
    return result, summary


def compare_case(case_or_path, out_dir: str | Path, overrides=(), models=("rigid", "flexible"),
                 progress: bool = True, extra_sections: list[str] = (),
                 mode_convergence: bool = False, lowpass_hz: float | None = None) -> dict:
    """Run ``models`` of one case, write report.md, comparison.png and comparison.json.

    The case's optional ``[reference]`` table (e.g. a paper's drop-test peaks) becomes the
    labelled reference column; ``[limits]`` are checked. ``lowpass_hz`` adds a second table
    of peaks after that sensor low-pass; ``mode_convergence`` (flexible landers) adds the
    CB mode-count convergence table. Returns the comparison document.
    """
    import sys

    from flexland.analysis import convergence, report

    case = _as_case(case_or_path, overrides)
    spec = system_of(case)
    offered = spec.engines.get("exudyn", ())
    bad = [m for m in models if m not in offered]
    if bad or not models:
        raise UserInputError(f"--models {','.join(models)!r}: expected a comma list of "
                             f"{', '.join(offered)} (system {spec.name!r})")
    results, metrics, timing = {}, {}, {}
    for model in models:
        if progress:
            print(f"[compare] {case.name}: running {model} model ...", file=sys.stderr, flush=True)
        res = simulate(case, model=model)
        results[model] = res
        metrics[model] = report.model_metrics(res, spec)
        timing[model] = res.meta.get("wall_time_s")
        if progress:
            print(f"[compare] {case.name}: {model} done in {timing[model]:.2f} s", file=sys.stderr,
                  flush=True)
    ref = None
    if getattr(case, "reference", None) is not None:
        r = case.reference
        ref = {**r.as_dict(), "source": r.source, "note": r.note}
    extra = {"wall_time_s": timing}
    if "rigid" in timing and "flexible" in timing and timing["rigid"]:
        extra["flexible_over_rigid_wall_ratio"] = timing["flexible"] / timing["rigid"]
    extra["system"] = spec.name
    doc = report.build_comparison(case.name, metrics, ref, spec, extra)
    sections = list(extra_sections)
    if lowpass_hz:
        filtered = {m: report.model_metrics(r, spec, lowpass_hz) for m, r in results.items()}
        extra[f"models_lowpass_{lowpass_hz:g}hz"] = filtered
        sub = report.build_comparison(case.name, filtered, ref, spec)
        sections.append(f"## Peaks after a {lowpass_hz:g} Hz sensor low-pass\n\n"
                        "Acceleration and strut load through the no-overshoot Gaussian low-pass "
                        "a drop-test channel applies (the paper does not state its filter); "
                        "stroke unfiltered.\n\n" + "\n".join(report.table_markdown(sub, spec))
                        + ("\n\nIn this band: " + report.verdict(filtered, spec)
                           if report.verdict(filtered, spec) else ""))
    if mode_convergence and "flexible" in models and spec.mode_count_key:
        if progress:
            print(f"[compare] {case.name}: mode-count convergence ...", file=sys.stderr, flush=True)
        rows = convergence.mode_convergence(case, spec=spec)
        extra["mode_convergence"] = rows
        chosen = convergence.choose_mode_count(rows)
        sections.append("## Craig-Bampton mode-count convergence (flexible)\n\n"
                        + convergence.format_table(rows, spec)
                        + f"\n\nSmallest count whose change to the next is < 1 % for all "
                          f"judged peaks: {chosen} modes per part (case uses "
                          f"{get_dotted(case, spec.mode_count_key)}).")
    notes = [f"{m}: wall time {t:.2f} s" for m, t in timing.items()]
    if ref and ref.get("note"):
        notes.append(ref["note"])
    limits = case.limits.as_dict() if getattr(case, "limits", None) is not None else None
    report.write_report(out_dir, doc, results, spec, title=f"{case.name}: rigid vs flexible",
                        limits=limits, notes=notes, sections=sections)
    return doc
