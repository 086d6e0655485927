"""Examples as regression tests: every ``cases/*.toml`` and case script stores the headline
figures its runs produce (``cases/expected/<case>.json``, written by this module with the code and
exudyn versions and the date), and ``tests/regression/test_case_figures.py`` reruns each and
compares within the stored relative tolerance.

Runs per case: every model the system offers on exudyn. The rigid model runs the case as
written (full length); the flexible model runs the system's smoke overrides with the part
meshes 2x coarser (``tests.conftest.coarse_part_overrides``) so CI reduces them in seconds.

Case scripts (``SCRIPTS``) store the figures of their smoke run's output folder; the tests
that already run them (``tests/integration/test_all_cases.py``, ``tests/study``) compare.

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
from flexland.errors import UserInputError
from flexland.systems.registry import system_of
from tests.conftest import coarse_part_overrides

REPO = Path(__file__).resolve().parents[2]
CASES = REPO / "cases"
EXPECTED = CASES / "expected"
# Rigid models are bit-reproducible within one installed environment, not across fresh installs:
# the same code (b4b10b4) in a venv rebuilt from PyPI on 2026-12-25 moved the lander's rigid peaks
# by up to 3.9e-7 (rlv_*_uncalibrated, stick-slip footpads amplify round-off of other numpy /
# scipy builds), so rigid runs get 1e-5 - still far below any physics change. Flexible ones are not: a fresh gmsh mesh
# and PARDISO reduction of the same part differ by ~1e-10 m in node positions and ~5e-8 in
# the mode basis (measured, two fresh reductions of the coarse lander strut), and the lander's
# stick-slip footpad with adaptive steps amplifies that to 2e-4 in the sea case's peak strut
# load (measured, two runs). 2e-3 still catches any real physics change.
REL_TOLERANCE = {"rigid": 1e-5}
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
        try:
            res = simulate(load_case(path, overrides), model=model)
        except UserInputError as exc:  # the case does not admit this model: stored as such
            runs.append({"model": model, "rel_tolerance": 0.0, "not_applicable": str(exc),
                         "figures": {}})
            continue
        figs = {k: float(v) for k, v in headline_metrics(res, spec).items()}
        t = [float(x) for x in res.time_s[:2]]
        runs.append({"model": model, "sample_step_s": t[1] - t[0] if len(t) == 2 else 0.0,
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


# --- case scripts: the figures their own output folder holds --------------------------------
def _table2_figures(out: Path) -> dict:
    doc = json.loads((out / "calibration.json").read_text())
    cal, figs = doc["calibration"], {}
    for kind in ("nominal_relative_error", "fitted_relative_error"):
        figs.update({f"calibration.{kind}.{k}": v for k, v in cal[kind].items()})
    for src, pred in doc["predictions"].items():
        figs.update({f"{Path(src).stem}.predicted_relative_error.{k}": v
                     for k, v in pred["predicted_relative_error"].items()})
    return figs


def _friction_surface_figures(out: Path) -> dict:
    import csv

    fits = {f["form"]: f for f in json.loads((out / "surfaces.json").read_text())}
    figs = {f"{form}.r2": fit["r2"] for form, fit in sorted(fits.items())}
    with open(out / "summary.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    accel = [float(r["peak_accel_g"]) for r in rows]
    figs.update({"peak_accel_g.min": min(accel), "peak_accel_g.max": max(accel),
                 "peak_accel_g.sum": sum(accel)})
    return figs


# script -> (arguments after the script path, figures from its --out folder, tolerance)
SCRIPTS = {
    "rlv_table2.py": (["--smoke"], _table2_figures, REL_TOLERANCE["rigid"]),
    "studies/drop_rig_friction_surface.py": (["--num", "4", "--workers", "2"],
                                             _friction_surface_figures, REL_TOLERANCE["rigid"]),
}


def script_key(script: str) -> str:
    return Path(script).stem


def run_script(script: str, out: Path) -> dict:
    """Run a case script as a user would (its own smoke arguments) and collect its figures."""
    import subprocess

    args, figures, tol = SCRIPTS[script]
    r = subprocess.run([sys.executable, str(CASES / script), *args, "--out", str(out)],
                       capture_output=True, text=True, timeout=900, cwd=out if out.is_dir() else None)
    if r.returncode != 0:
        raise RuntimeError(f"{script} failed: {r.stderr[-2000:]}")
    return script_figures(script, out)


def script_figures(script: str, out: Path) -> dict:
    _, figures, tol = SCRIPTS[script]
    return {"case": script, "flexland_version": FLEXLAND_VERSION,
            "date": _dt.date.today().isoformat(),
            "runs": [{"model": "script", "rel_tolerance": tol, "figures": figures(out)}]}


def _is_instant(key: str) -> bool:
    return key.startswith("time_of_") or key.endswith("rise_time_s")


def compare(stored: dict, fresh: dict) -> list[str]:
    """Differences beyond the stored tolerance, one line each."""
    problems = []
    old = {r["model"]: r for r in stored["runs"]}
    for run in fresh["runs"]:
        ref = old.get(run["model"])
        if ref is None:
            problems.append(f"{fresh['case']}: model {run['model']} has no stored figures")
            continue
        if run.get("not_applicable") != ref.get("not_applicable"):
            problems.append(f"{fresh['case']} {run['model']}: applicability changed: "
                            f"{run.get('not_applicable')!r} vs stored {ref.get('not_applicable')!r}")
            continue
        tol = float(ref["rel_tolerance"])
        # an instant read off the samples (time of a peak, rise time) moves in whole output
        # samples: a flexible run's 1e-10 differences (see FLEXIBLE_REL_TOLERANCE) can shift it by
        # one sample, so timing figures of non-bit-reproducible models get one sample's slack
        sample = float(run.get("sample_step_s", 0.0)) if tol > REL_TOLERANCE["rigid"] else 0.0
        for key, v in run["figures"].items():
            r = ref["figures"].get(key)
            abs_tol = 1.01 * sample if _is_instant(key) else 1e-12
            if r is None or not (math.isclose(v, r, rel_tol=tol, abs_tol=max(abs_tol, 1e-12))
                                 or (math.isnan(v) and math.isnan(r))):
                problems.append(f"{fresh['case']} {run['model']} {key}: {v!r} vs stored {r!r}")
    return problems


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--update", action="store_true", help="rewrite cases/expected/*.json")
    ap.add_argument("--check", action="store_true", help="compare fresh runs with the stored figures")
    ap.add_argument("--reason", default="", help="why the figures changed (stored with them)")
    ap.add_argument("cases", nargs="*", help="case file names or case scripts (default: all "
                    "cases/*.toml and the scripts in SCRIPTS)")
    args = ap.parse_args(argv)
    names = args.cases or [p.name for p in case_files()] + list(SCRIPTS)
    EXPECTED.mkdir(exist_ok=True)
    bad = []
    for name in names:
        if name in SCRIPTS:
            with tempfile.TemporaryDirectory() as tmp:
                fresh = run_script(name, Path(tmp))
            target = EXPECTED / f"{script_key(name)}.json"
        else:
            path = CASES / name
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
