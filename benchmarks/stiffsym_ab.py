"""Issue 16 (stiffsym): the axial-stiffening object's analytic Jacobian vs exudyn's numerical
differentiation of the user force, interleaved in ONE process (``benchmarks/lander_ab.py``'s
runner; extra variant keys "axial_jacobian": value of ``ffrf.AXIAL_STIFFENING_JACOBIAN``,
"stiffening": ``FlexibleLegFactory.axial_stiffening``, both reset after the run).
Prints per pair of a repeat the largest relative change of any peak (headline + every leg).

    EXP_FAST=1 python benchmarks/stiffsym_ab.py OUT.json REPEATS VARIANTS.json

Not a bench_* module."""
import json
import os
import sys

if os.environ.get("EXP_FAST") == "1":
    sys.exudynFast = True

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lander_ab

from flexland.engine.exudyn import ffrf, lander_flexible

STIFFENING = lander_flexible.FlexibleLegFactory.axial_stiffening


def run_variant(v: dict) -> dict:
    ffrf.AXIAL_STIFFENING_JACOBIAN = bool(v.get("axial_jacobian", True))
    lander_flexible.FlexibleLegFactory.axial_stiffening = bool(v.get("stiffening", STIFFENING))
    try:
        return lander_ab.run_variant(v)
    finally:
        ffrf.AXIAL_STIFFENING_JACOBIAN = True
        lander_flexible.FlexibleLegFactory.axial_stiffening = STIFFENING


def peak_change(a: dict, b: dict) -> float:
    pa, pb = {**a["headline"], **a["leg_peaks"]}, {**b["headline"], **b["leg_peaks"]}
    return max(abs(pb[k] / pa[k] - 1.0) for k in pa)


def main():
    out, repeats = sys.argv[1], int(sys.argv[2])
    with open(sys.argv[3]) as fh:
        variants = json.load(fh)
    res = lander_ab.run_interleaved(variants, repeats, run_variant)
    names = list(variants)
    changes = {f"{names[0]} vs {n}": [peak_change(a, b) for a, b in zip(res[names[0]], res[n])]
               for n in names[1:] if variants[n].get("model", "flexible") == variants[names[0]].get("model", "flexible")}
    print("largest relative peak change:", changes)
    summary = lander_ab.summary(variants, res)
    with open(out, "w") as fh:
        json.dump({"exudyn_fast": bool(getattr(sys, "exudynFast", False)), "repeats": repeats,
                   "order": "interleaved", "peak_change_vs_first": changes, "variants": summary},
                  fh, indent=1, default=float)


if __name__ == "__main__":
    main()
