"""``flexland modes PART.toml [--modes N] [--mesh-size-m X] --out DIR``."""
from __future__ import annotations

import argparse
import logging
import sys


def add_parser(subparsers) -> argparse.ArgumentParser:
    p = subparsers.add_parser("modes", help="mesh a part, compute its modes, write modes.json/.vtu",
                              description="Mesh a part file, build its Craig-Bampton body "
                              "(cached) and write DIR/modes.json and DIR/modes.vtu.")
    p.add_argument("part", help="part file, e.g. fem_meshes/tube_slender.toml or a footpad part (fem_meshes/rlv_footpad.toml)")
    p.add_argument("--modes", type=int, default=8, help="number of modes (default 8)")
    p.add_argument("--mesh-size-m", type=float, default=None, help="override mesh_size_m")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--cache-dir", default=None, help="cache directory (default $FLEXLAND_CACHE_DIR "
                   "or ./.flexland_cache)")
    return p


def main(args) -> int:
    from flexland.fem.modes import write_modes
    from flexland.results import check_output_dir

    check_inputs(args)
    check_output_dir(args.out)
    if args.cache_dir is not None:
        check_output_dir(args.cache_dir, "--cache-dir")
    _log_progress()
    summary = write_modes(args.part, args.modes, args.out, mesh_size_m=args.mesh_size_m,
                          cache_dir=args.cache_dir)
    ff = ", ".join(f"{f:.1f}" for f in summary["free_free_frequencies_hz"][:6])
    print(f"{summary['part']}: {summary['n_dof']} DOF, mass {summary['mass_kg']:.3f} kg, "
          f"free-free [Hz] {ff}; wrote {args.out}/modes.json, modes.vtu")
    return 0


def check_inputs(args):
    """Part file, --mesh-size-m and --modes, before any meshing: the mesh rules of the part
    file apply to --mesh-size-m too, and --modes is bounded (by MAX_MODES and by a tenth
    of the estimated DOF)."""
    import math

    from flexland.errors import UserInputError
    from flexland.fem.cache import MAX_MODES
    from flexland.fem.modes import load_any_part

    part = load_any_part(args.part)
    if args.mesh_size_m is not None:
        if not (math.isfinite(args.mesh_size_m) and args.mesh_size_m > 0):
            raise UserInputError(f"--mesh-size-m {args.mesh_size_m}: expected a length > 0 in "
                                 "metres")
        part = part.with_mesh_size(args.mesh_size_m, "--mesh-size-m")
    dof = part.estimated_dof()
    top = min(MAX_MODES, dof // 10)
    if not 1 <= args.modes <= top:
        raise UserInputError(f"--modes {args.modes}: expected an integer in [1, {top}] (at most "
                             f"{MAX_MODES}, and a tenth of the part's estimated {dof:,} DOF)")
    return part


def _log_progress() -> None:
    logger = logging.getLogger("flexland.fem")
    if not logger.handlers:
        handler = logging.StreamHandler(sys.stderr)
        handler.setFormatter(logging.Formatter("flexland: %(message)s"))
        logger.addHandler(handler)
        logger.setLevel(logging.INFO)
