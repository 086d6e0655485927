"""Post-processing of the sea Monte Carlo (cases/studies/rlv_sea_mc.toml): the deck state at
touchdown of every sample (regenerated from its seed and phase, the same fit the engine used)
against the responses -> deck_state.png, deck_state.csv.

    python cases/studies/results/rlv_sea_mc/postprocess.py STUDY_OUT_DIR [FIG_DIR]
"""
from __future__ import annotations

import csv
import sys
from pathlib import Path

import numpy as np

from flexland.case import load_case
from flexland.engine.exudyn.sea_deck import fit_deck

HERE = Path(__file__).resolve().parent
CASE = HERE.parents[2] / "rlv_sea_1_2_1.toml"
FOOTPRINT_M = 3.9  # leg-1 pad x at touchdown (rlv_1_2_1 geometry)


def main(study_dir: Path, fig_dir: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = list(csv.DictReader((study_dir / "summary.csv").open()))
    out = []
    for r in rows:
        if r["status"] != "ok":
            continue
        case = load_case(CASE, [f"sea.deck_seed={int(float(r['sea.deck_seed']))}",
                                f"sea.deck_phase_s={r['sea.deck_phase_s']}",
                                "simulation.end_time_s=0.8"])
        d = fit_deck(case.sea, 0.8)
        v_rel = 2.0 + d.heave_rate_m_s(0.0) + d.pitch_rate_rad_s(0.0) * FOOTPRINT_M
        out.append({"sample": r["sample"], "heave_rate_0_m_s": d.heave_rate_m_s(0.0),
                    "pitch_0_rad": d.pitch_rad(0.0), "impact_velocity_leg1_m_s": v_rel,
                    "fit_relative_residual": d.relative_residual(),
                    **{k: float(r[k]) for k in ("peak_strut_force_n", "peak_accel_g",
                                                "max_stroke_m", "min_stability_margin")}})
    with (fig_dir / "deck_state.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(out[0]))
        w.writeheader()
        w.writerows(out)
    v = np.array([o["impact_velocity_leg1_m_s"] for o in out])
    th = np.degrees([o["pitch_0_rad"] for o in out])
    fig, ax = plt.subplots(1, 4, figsize=(16, 3.8))
    for a, key, lim, scale, label in (
            (ax[0], "peak_strut_force_n", 1.8e5, 1e-3, "peak strut load [kN]"),
            (ax[1], "peak_accel_g", 4.0, 1.0, "peak accel [g]"),
            (ax[2], "max_stroke_m", 0.185, 1e3, "max stroke [mm]")):
        y = np.array([o[key] for o in out]) * scale
        sc = a.scatter(v, y, c=th, cmap="coolwarm", s=14)
        a.axhline(lim * scale, color="k", ls="--", lw=0.8, label="design limit")
        a.set_xlabel("leg-1 impact velocity rel. deck [m/s]")
        a.set_ylabel(label)
        a.legend(fontsize=7)
    y = [o["min_stability_margin"] for o in out]
    ax[3].scatter(th, y, s=14)
    ax[3].set_xlabel("deck pitch at touchdown [deg]")
    ax[3].set_ylabel("min stability margin D [m]")
    fig.colorbar(sc, ax=ax[2], label="deck pitch at touchdown [deg]")
    fig.suptitle(f"rlv_sea_mc: {len(out)} ok samples (rigid); 2 m/s + h'(0) + theta'(0) x_pad1")
    fig.tight_layout()
    fig.savefig(fig_dir / "deck_state.png", dpi=110)
    print(f"corr(v_rel, strut) = {np.corrcoef(v, [o['peak_strut_force_n'] for o in out])[0, 1]:.3f}; "
          f"max fit residual {max(o['fit_relative_residual'] for o in out):.2e} of RMS")


if __name__ == "__main__":
    sd = Path(sys.argv[1])
    main(sd, Path(sys.argv[2]) if len(sys.argv) > 2 else HERE)
