"""Examples as regression tests: every ``cases/*.toml`` stores the headline figures its
runs produce (``cases/expected/<case>.json``, written by this module with the code and
exudyn versions and the date), and ``tests/regression/test_case_figures.py`` reruns each and
compares within the stored relative tolerance.

Runs per case: every model the system offers on exudyn. The rigid model runs the case as
written (full length); the flexible model runs the system's smoke overrides with the part
meshes 2x coarser (``tests.conftest.coarse_part_overrides``) so CI reduces them in seconds.

A deliberate physics change updates the stored figures in the same commit, with the reason::

    python -m tests.regression.case_figures --update --reason "why the figures moved"
    python -m tests.regression.case_figures --check          # what the test does
"""
from __future__ import annotations

import argparse
import datetime as _dt
import json
import math
import sys
import tempfile
from pathlib import Path

from flexland import __version__ as FLEXLAND_VERSION
from flexland.analysis.metrics import headline_metrics
from flexland.analysis.runs import simulate
from flexland.case import load_case
from flexland.systems.registry import system_of
from tests.conftest import coarse_part_overrides

REPO = Path(__file__).resolve().parents[2]
CASES = REPO / "cases"
EXPECTED = CASES / "expected"
# Rigid models are bit-reproducible (tolerance 1e-9). Flexible ones are not: a fresh gmsh mesh
# and PARDISO reduction of the same part differ by ~1e-10 m in node positions and ~5e-8 in
# the mode basis (measured, two fresh reductions of the coarse lander strut), and the lander's
# stick-slip footpad with adaptive steps amplifies that to 2e-4 in the sea case's peak strut
# load (measured, two runs). 2e-3 still catches any real physics change.
REL_TOLERANCE = {"rigid": 1e-9}
FLEXIBLE_REL_TOLERANCE = 2e-3
COARSE_FACTOR = 2.0


def case_files() -> list[Path]:
    return sorted(CASES.glob("*.toml"))


def _runs(path: Path, part_dir: Path) -> list[dict]:
    case = load_case(path)
    spec = system_of(case)
    runs = []
    for model in spec.engines.get("exudyn", ()):
        overrides = {}
        if model != "rigid":
            overrides = dict(spec.smoke_overrides)
            overrides.update(coarse_part_overrides(spec, load_case(path, overrides), part_dir,
                                                   COARSE_FACTOR))
        res = simulate(load_case(path, overrides), model=model)
        figs = {k: float(v) for k, v in headline_metrics(res, spec).items()}
        runs.append({"model": model,
                     "rel_tolerance": REL_TOLERANCE.get(model, FLEXIBLE_REL_TOLERANCE),
                     "overrides": {k: v for k, v in overrides.items() if k not in spec.part_keys},
                     "coarse_parts": model != "rigid" and bool(spec.part_keys),
                     "figures": figs})
    return runs


def compute(path: Path) -> dict:
    import exudyn  # noqa: F401  (version stamp only; the engine owns the runs)

    with tempfile.TemporaryDirectory() as tmp:
        runs = _runs(path, Path(tmp))
    return {"case": path.name, "flexland_version": FLEXLAND_VERSION,
            "exudyn_version": exudyn.__version__, "date": _dt.date.today().isoformat(),
            "runs": runs}


def compare(stored: dict, fresh: dict) -> list[str]:
    """Differences beyond the stored tolerance, one line each."""
    problems = []
    old = {r["model"]: r for r in stored["runs"]}
    for run in fresh["runs"]:
        ref = old.get(run["model"])
        if ref is None:
            problems.append(f"{fresh['case']}: model {run['model']} has no stored figures")
            continue
        tol = float(ref["rel_tolerance"])
        for key, v in run["figures"].items():
            r = ref["figures"].get(key)
            if r is None or not (math.isclose(v, r, rel_tol=tol, abs_tol=1e-12)
                                 or (math.isnan(v) and math.isnan(r))):
                problems.append(f"{fresh['case']} {run['model']} {key}: {v!r} vs stored {r!r}")
    return problems


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--update", action="store_true", help="rewrite cases/expected/*.json")
    ap.add_argument("--check", action="store_true", help="compare fresh runs with the stored figures")
    ap.add_argument("--reason", default="", help="why the figures changed (stored with them)")
    ap.add_argument("cases", nargs="*", help="case file names (default: all cases/*.toml)")
    args = ap.parse_args(argv)
    paths = [CASES / c for c in args.cases] if args.cases else case_files()
    EXPECTED.mkdir(exist_ok=True)
    bad = []
    for path in paths:
        fresh = compute(path)
        target = EXPECTED / f"{path.stem}.json"
        if args.update:
            if args.reason:
                fresh["reason"] = args.reason
            target.write_text(json.dumps(fresh, indent=2) + "\n")
            print(f"wrote {target.relative_to(REPO)}", file=sys.stderr)
        else:
            bad += compare(json.loads(target.read_text()), fresh)
    for line in bad:
        print(line)
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())
