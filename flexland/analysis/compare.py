"""Rigid-vs-flexible (or any models') comparison of one case: runs, comparison.json,
report.md and figures (:mod:`flexland.analysis.report`)."""
from __future__ import annotations

import sys
from pathlib import Path

from flexland.analysis import convergence, report
from flexland.analysis.runs import as_case, simulate
from flexland.case import write_resolved_case
from flexland.errors import UserInputError
from flexland.analysis.metrics import summarize
from flexland.results import check_output_dir, energy_warning
from flexland.systems.registry import system_of
from flexland.systems.spec import get_dotted


def compare_case(case_or_path, out_dir: str | Path, overrides=(), models=("rigid", "flexible"),
                 progress: bool = True, extra_sections: list[str] = (),
                 mode_convergence: bool = False, lowpass_hz: float | None = None) -> dict:
    """Run ``models`` of one case, write report.md, comparison.png and comparison.json.

    The case's optional ``[reference]`` table (e.g. a paper's drop-test peaks) becomes the
    labelled reference column; ``[limits]`` are checked. ``lowpass_hz`` adds a second table
    of peaks after that sensor low-pass; ``mode_convergence`` (flexible landers) adds the
    CB mode-count convergence table. Returns the comparison document.
    """
    case = as_case(case_or_path, overrides)
    spec = system_of(case)
    offered = spec.engines.get("exudyn", ())
    bad = [m for m in models if m not in offered]
    if bad or not models:
        raise UserInputError(f"--models {','.join(models)!r}: expected a comma list of "
                             f"{', '.join(offered)} (system {spec.name!r})")
    check_output_dir(out_dir)  # before computing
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
    extra["energy_relative_error"] = {}
    warnings = []
    for model, res in results.items():
        energy = summarize(res, spec, case).get("energy")
        extra["energy_relative_error"][model] = (energy or {}).get("relative_error")
        w = energy_warning(energy, spec.energy_tolerance_for(model))
        if w:
            warnings.append(f"{model} model: {w}")
    extra["warnings"] = warnings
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
    if spec.explain is not None:
        why = spec.explain(case, results)
        if why:
            sections.insert(0, "## Why (mechanism, from the time histories)\n\n" + "\n".join(why))
    notes = [f"{m}: wall time {t:.2f} s" for m, t in timing.items()]
    notes += [f"WARNING {w}" for w in warnings]
    notes += [n for r in results.values() for n in r.meta.get("report_notes", ())]
    if ref and ref.get("note"):
        notes.append(ref["note"])
    limits = case.limits.as_dict() if getattr(case, "limits", None) is not None else None
    write_resolved_case(case, out_dir)
    report.write_report(out_dir, doc, results, spec, title=f"{case.name}: rigid vs flexible",
                        limits=limits, notes=notes, sections=sections)
    return doc
