"""Peak-only campaigns (a paper's test table): the same diagnosis on peak values."""
from __future__ import annotations

import numpy as np

from flexland.api import load_case, simulate
from flexland.analysis.metrics import peak
from flexland.validation.diagnose import diagnose


def test_peaks_table_names_hidden_gas_exponent(tmp_path):
    rng = np.random.default_rng(3)
    rows = ["name,role,peak_accel_g,peak_strut_force_n,max_stroke_m,drop.touchdown_velocity_m_s"]
    for i, v in enumerate((1.5, 2.0, 2.5, 1.75)):
        case = load_case("drop_rig", {"drop.touchdown_velocity_m_s": v,
                                      "buffer.polytropic_exponent": 1.4})
        r = simulate(case)
        noisy = [peak(r.time_s, r[c])[0] * (1 + rng.normal(0, 0.005))
                 for c in ("accel", "strut_force", "stroke")]
        role = "validate" if i == 3 else "calibrate"
        rows.append(f"run{i},{role},{noisy[0] / 9.80665:.5f},{noisy[1]:.1f},{noisy[2]:.6f},{v}")
    (tmp_path / "peaks.csv").write_text("\n".join(rows) + "\n")
    (tmp_path / "campaign.toml").write_text('case = "drop_rig"\npeaks_file = "peaks.csv"\n'
                                            "peaks_uncertainty = 0.01\n")
    doc = diagnose(tmp_path, None, workers=1, report=False, quiet=True,
                   causes=["gas_polytropic_exponent", "seal_friction", "orifice_damping"])
    assert doc["cause"] == "gas_polytropic_exponent", doc["decision"]
    gamma = doc["ranking"][0]["params"]["buffer.polytropic_exponent"]
    assert abs(gamma - 1.4) < 0.03
    assert doc["gain"] >= 0.5
