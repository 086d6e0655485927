"""Studies: sweeps, designs of experiments and Monte Carlo over any case, on a pluggable
executor (local process pool by default, Dask distributed), resumable, with response surfaces
and design-limit exceedance probabilities.

Command line::

    flexland sweep CASE.toml --vary KEY=START:STOP:NUM ... [--set KEY=VALUE ...]
        [--lhs N | --mc N] [--seed S] [--dist KEY=normal:MEAN:STD ...]
        [--sample-seed-key KEY] [--study STUDY.toml] [--model rigid|flexible]
        [--workers N | --scheduler ADDRESS] [--surface METRIC[:nsf|quadratic|cubic] ...]
        [--metric min:CHANNEL ...] [--limit 'METRIC<VALUE' ...] [--retry-failed] --out DIR

Python::

    from flexland.study import build_spec, run_study
    spec = build_spec("cases/drop_rig.toml", vary=["drop.touchdown_velocity_m_s=1.5:3:4"])
    outcome = run_study(spec, "out/sweep", workers=2)

Modules: ``design`` (grid, Latin hypercube, Monte Carlo), ``parse``/``spec`` (arguments and
study files → :class:`StudySpec`), ``executors`` (local pool, Dask, in-process),
``store`` (journal, summary.csv, results.nc), ``run`` (orchestration), ``response_surface``,
``stats`` (exceedance), ``report`` (report.md).
"""
from flexland.study.design import Design, Distribution, grid, latin_hypercube, monte_carlo
from flexland.study.run import StudyOutcome, run_study
from flexland.study.spec import StudySpec, SurfaceSpec, build_spec
from flexland.study.store import read_results

__all__ = ("Design", "Distribution", "grid", "latin_hypercube", "monte_carlo", "StudySpec",
           "SurfaceSpec", "build_spec", "run_study", "StudyOutcome", "read_results")
