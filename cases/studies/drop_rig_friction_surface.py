"""Seed-002-style response surface over two coefficients, driven from Python.

Seed 002 fits the launch vehicle's roll over a dense grid of two friction coefficients. Here
the drop rig's seal friction and gas polytropic exponent span the grid, the base case is
built in code (a dict, no file), and the full cubic (with cross terms) and the seed-004 NSF
form are fitted to the peak acceleration.

    python cases/studies/drop_rig_friction_surface.py --out out/friction_surface [--num 8]
"""
from __future__ import annotations

import argparse
import dataclasses
import tomllib
from pathlib import Path

from flexland.study import SurfaceSpec, build_spec, run_study

HERE = Path(__file__).resolve().parent


def base_case() -> dict:
    raw = tomllib.loads((HERE.parent / "drop_rig.toml").read_text())
    raw["name"] = "drop_rig_friction_surface"
    raw["simulation"]["end_time_s"] = 0.25     # the acceleration peak comes in a few ms
    raw["drop"]["touchdown_velocity_m_s"] = 2.5
    return raw


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/friction_surface")
    ap.add_argument("--num", type=int, default=8, help="grid levels per coefficient")
    ap.add_argument("--workers", type=int, default=None)
    args = ap.parse_args(argv)
    n = args.num
    spec = build_spec(base_case(), vary=[f"buffer.seal_friction_n=100:900:{n}",
                                         f"buffer.polytropic_exponent=1.0:1.4:{n}"])
    spec = dataclasses.replace(spec, name="friction_surface", surfaces=(
        SurfaceSpec("peak_accel_g", "cubic"), SurfaceSpec("peak_accel_g", "nsf")))
    out = run_study(spec, args.out, workers=args.workers)
    print(f"{out.n_ok}/{spec.design.n_samples} ok; report: {Path(args.out) / 'report.md'}")
    return 0 if out.n_failed == 0 else 1


if __name__ == "__main__":
    raise SystemExit(main())
