"""Studies: sweeps, designs of experiments and Monte Carlo over any case, on a pluggable
executor (local process pool by default, Dask distributed), resumable, with response surfaces.

Python use::

    from flexland.study import build_spec, run_study
    spec = build_spec("cases/drop_rig.toml", vary=["drop.touchdown_velocity_m_s=1.5:3:4"])
    outcome = run_study(spec, "out/sweep", workers=2)
"""
from flexland.study.design import Design, Distribution, grid, latin_hypercube, monte_carlo
from flexland.study.run import StudyOutcome, run_study
from flexland.study.spec import StudySpec, SurfaceSpec, build_spec
from flexland.study.store import read_results

__all__ = ["Design", "Distribution", "grid", "latin_hypercube", "monte_carlo", "StudySpec",
           "SurfaceSpec", "build_spec", "run_study", "StudyOutcome", "read_results"]
