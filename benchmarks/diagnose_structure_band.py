"""Exploratory, not a committed study (issue 15, session 7): the fitted frequency of the
structural cause's lumped mode, single fit and every pair with it, in rebuilt study campaigns
(the same truths, fits and decision as the study). It shows where the structural mode of a
null false positive sits against the true structural effects:

    python -m benchmarks.diagnose_structure_band OUT.json SPEC [SPEC ...]

SPEC: ``single:S`` (structural-flexibility single-cause scenario seed S), ``single:S:CAUSE``,
``two:S`` or ``null:S`` (campaign seeds as the studies: 1000 + 10 S + cause index, 600 + S,
2000 + S). Mode frequency f = sqrt(1 / (c m)) / 2 pi from the fitted compliance c and modal mass m.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from benchmarks.bench_diagnose import (
    NULL_CSEED,
    RECORD_S,
    SINGLE_CSEED,
    TWO_CSEED,
    make_scenario,
)
from flexland.validation.diagnose import diagnose
from tests.support.diagnosis_scenarios import CAUSE_IDS, build


def freq(p):
    """Lumped-mode frequency of fitted structural parameters [Hz]."""
    m = p["structure.modal_mass_kg"]; c = p["structure.compliance_m_n"]
    return 1 / (2 * np.pi) * np.sqrt(1 / (c * m))

def main():
    out = []
    import tempfile
    tmp = tempfile.mkdtemp(prefix="structure_band_")
    for spec in sys.argv[2:]:
        kind, s = spec.split(":")[0], int(spec.split(":")[1])
        if kind == "null":
            sp = ("null", None, s, NULL_CSEED + s)
        elif kind == "two":
            sp = ("two", None, s, TWO_CSEED + s)
        else:
            c = spec.split(":")[2] if spec.count(":") == 2 else "structural_flexibility"
            sp = ("single", c, s, SINGLE_CSEED + 10 * s + CAUSE_IDS.index(c))
        scn, seed, _sizing = make_scenario(sp)
        d = build(scn, Path(tmp) / scn.name, seed, 3, RECORD_S)
        doc = diagnose(d, None, workers=2, report=False, quiet=True)
        rec = {"scenario": scn.name, "truth": scn.truth, "named": doc["cause"], "secondary": doc.get("secondary")}
        for e in doc["ranking"]:
            if e["cause"] == "structural_flexibility":
                rec["single"] = {"f_hz": freq(e["params"]), "m_kg": e["params"]["structure.modal_mass_kg"], "dbic": e["delta_bic"], "score": e["score"]}
        rec["pairs"] = {p["cause"]: {"f_hz": freq(p["params"]), "m_kg": p["params"]["structure.modal_mass_kg"], "dbic": p["delta_bic"]}
                        for p in doc["pairs"] if "structural" in p["cause"]}
        out.append(rec)
        print(json.dumps(rec, default=str), flush=True)
    Path(sys.argv[1]).write_text(json.dumps(out, indent=1, default=str))

if __name__ == "__main__":
    main()
