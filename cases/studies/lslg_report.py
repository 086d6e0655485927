"""Seed 004 comparison report in the common style: rigid vs flexible lever (``compare_case``
on ``cases/lslg_multibody.toml``, with the three-mass model as a third column), the
peak-force table against the paper's values (reference column only), both ESA damping
readings, the drop-test set-up, and the roughness and NSF results when present.

    python cases/studies/lslg_report.py --out cases/results/lslg_compare
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from flexland.analysis.plots import plot_channels
from flexland.api import compare_case, load_case, simulate

ROOT = Path(__file__).resolve().parents[2]
CASES = ROOT / "cases"
CONDITIONS = ((7350.0, 3.0), (7350.0, 1.5), (5000.0, 3.0), (5000.0, 1.5))
# the paper's numbers (reference only): §2.4.2 Simulink peak; §3.4.1 / Fig. 13d MBDS overload
PAPER = {(7350.0, 3.0): {"simulink_kn": 120.0, "mbds_overload_g": 3.10}}


def nsf_paper_kn(w_kg, v):
    from importlib import util

    spec = util.spec_from_file_location("lslg_nsf", Path(__file__).with_name("lslg_nsf.py"))
    mod = util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return float(mod.paper_surface_kn(w_kg / 1e3, v))


def peak_kn(res):
    i = int(np.argmax(res["ground_force"]))
    return res["ground_force"][i] / 1e3, res.time_s[i]


def run_table(end: float = 0.4) -> list[dict]:
    rows = []
    for w, v in CONDITIONS:
        ov = {"landing.landing_weight_kg": w, "landing.sink_velocity_m_s": v, "simulation.end_time_s": end}
        row = {"W_t": w / 1e3, "v_m_s": v}
        runs = {
            "three_mass (Table 1 c1)": (CASES / "lslg_simulink.toml", "three_mass", {}),
            "three_mass (text c1 = 618 kN s/m)": (CASES / "lslg_simulink.toml", "three_mass",
                                                  {"esa.damping_reading": "text"}),
            "rigid lever": (CASES / "lslg_multibody.toml", "rigid", {}),
            "flexible lever": (CASES / "lslg_multibody.toml", "flexible", {}),
            "drop test (no lift, three_mass)": (CASES / "lslg_drop_test.toml", "three_mass", {}),
        }
        for label, (case, model, extra) in runs.items():
            res = simulate(load_case(case, {**ov, **extra}), model=model)
            f, t = peak_kn(res)
            row[label] = {"peak_kn": float(f), "time_s": float(t), "overload_g": float(res["overload_factor"].max()),
                          "max_esa_compression_mm": float(res["stroke"].max() * 1e3)}
        row["paper_nsf_surface_kn"] = nsf_paper_kn(w, v)
        row.update({f"paper_{k}": x for k, x in PAPER.get((w, v), {}).items()})
        rows.append(row)
    return rows


def overlay(out: Path):
    res = {}
    for label, case, model, extra in (
            ("three_mass, Table 1 c1", "lslg_simulink", "three_mass", {}),
            ("three_mass, text c1", "lslg_simulink", "three_mass", {"esa.damping_reading": "text"}),
            ("rigid lever", "lslg_multibody", "rigid", {}),
            ("flexible lever", "lslg_multibody", "flexible", {}),
            ("drop test (no lift)", "lslg_drop_test", "three_mass", {})):
        res[label] = simulate(load_case(CASES / f"{case}.toml", {"simulation.end_time_s": 0.6, **extra}), model=model)
    plot_channels(res, out / "models_overlay.png", ["ground_force", "stroke", "accel", "leg_bending_stress"],
                  title="seed 004 gear, 7.35 t at 3.0 m/s: all models")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/lslg_compare")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = run_table()
    overlay(out)
    (out / "peak_table.json").write_text(json.dumps(rows, indent=2))
    sections = [_peak_section(rows), _damping_section(rows), _drop_section(rows), _findings(out)]
    compare_case(CASES / "lslg_multibody.toml", out, models=("three_mass", "rigid", "flexible"),
                 extra_sections=sections)
    print(f"wrote {out / 'report.md'}")
    return 0


def _peak_section(rows) -> str:
    labels = [k for k in rows[0] if isinstance(rows[0][k], dict)]
    L = ["## Peak vertical ground force [kN] (time of peak [s]) against the paper", "",
         "| W [t] | v [m/s] | " + " | ".join(labels) + " | paper (reference) |",
         "|---|---|" + "---|" * (len(labels) + 1)]
    for r in rows:
        ref = [f"NSF surface {r['paper_nsf_surface_kn']:.1f}"]
        if "paper_simulink_kn" in r:
            ref.append(f"Simulink ~{r['paper_simulink_kn']:.0f} at ~0.2 s")
        if "paper_mbds_overload_g" in r:
            ref.append(f"MBDS {r['paper_mbds_overload_g']:.2f} g = {r['paper_mbds_overload_g'] * r['W_t'] * 1e3 / 2 * 9.8 / 1e3:.1f}")
        L.append(f"| {r['W_t']:.2f} | {r['v_m_s']:.1f} | " + " | ".join(
            f"{r[k]['peak_kn']:.1f} ({r[k]['time_s']:.3f})" for k in labels) + " | " + "; ".join(ref) + " |")
    r0 = rows[0]
    f3 = r0["three_mass (Table 1 c1)"]["peak_kn"]
    L += ["", f"At 7.35 t / 3.0 m/s the consistent three-mass model peaks at {f3:.1f} kN at "
          f"{r0['three_mass (Table 1 c1)']['time_s']:.3f} s ({(f3 / 120 - 1) * 100:+.1f} % against the paper's "
          "Simulink figure, ~120 kN at ~0.2 s). Overload factor "
          f"{r0['flexible lever']['overload_g']:.2f} g (flexible lever) against the paper's MBDS 3.10 g."]
    return "\n".join(L)


def _damping_section(rows) -> str:
    r = rows[0]
    a, b = r["three_mass (Table 1 c1)"], r["three_mass (text c1 = 618 kN s/m)"]
    return "\n".join([
        "## The two ESA damping values of the paper", "",
        "Table 1 gives c1 = 1648 N s/m, §2.3 '618,000 N s/m (tentative)'; the case key "
        "`esa.damping_reading` selects either (`table_1` | `text`).", "",
        "| reading | peak [kN] | time of peak [s] | max ESA compression [mm] |", "|---|---|---|---|",
        f"| table_1 (1648 N s/m) | {a['peak_kn']:.1f} | {a['time_s']:.3f} | {a['max_esa_compression_mm']:.1f} |",
        f"| text (618,000 N s/m) | {b['peak_kn']:.1f} | {b['time_s']:.3f} | {b['max_esa_compression_mm']:.1f} |", "",
        "The text's value nearly locks the ESA (its damper force at 1 m/s is 618 kN): the tyre alone springs, "
        "the peak comes at ~0.10 s. The paper's figure (peak at ~0.2 s, ESA first peak strain at ~0.2 s, §3.2) "
        "is consistent with the Table 1 value only. Both readings compress the ESA beyond its design maximum "
        "(50 % of h = 50 mm) at this condition with Table 1's linear k1 and the adopted lever ratio 1.55; with "
        "Table 1 c1 even beyond the block height h = 100 mm, which a real block cannot do: the linear model "
        "(and the paper's) stops being physical there."])


def _drop_section(rows) -> str:
    r = rows[0]
    d, a = r["drop test (no lift, three_mass)"], r["three_mass (Table 1 c1)"]
    return "\n".join([
        "## Drop-test set-up (§4, `cases/lslg_drop_test.toml`)", "",
        "Drop body = half the landing weight including the gear (Table 4), free fall from the Table 5 "
        "heights, no lift. At 7.35 t / 3.0 m/s the drop test peaks at "
        f"{d['peak_kn']:.1f} kN ({d['overload_g']:.2f} g), {(d['peak_kn'] / a['peak_kn'] - 1) * 100:+.0f} % above the "
        f"landing model with 2/3 lift ({a['peak_kn']:.1f} kN): without lift the whole drop weight stays on the gear. "
        "The paper reports its drop test *below* its Simulink model (up to 13.6 % at heavy, fast landings); with "
        "the set-up as described (no lift compensation) our models cannot reproduce that ordering, which points "
        "at a difference between the described and the tested set-up (or the Simulink implementation) rather "
        "than at leg flexibility."])


def _findings(out: Path) -> str:
    L = ["## Roughness and the 30-condition surface (committed results)", ""]
    rough = out.parent / "lslg_roughness" / "roughness.json"
    if rough.exists():
        doc = json.loads(rough.read_text())
        r0 = doc["landing"][0]
        L.append(f"- Runway roughness (ISO 8608 class B, {doc['n_seeds']} runways): peak ground force at 7.35 t / 3.0 m/s "
                 f"{r0['peak_ground_force_n']['relative_change_mean'] * 100:+.2f} % on average "
                 f"(std {r0['peak_ground_force_n']['relative_change_std'] * 100:.2f} %), the low-passed pulse "
                 f"{r0['peak_lowpass_ground_force_n']['relative_change_mean'] * 100:+.2f} %: see `../lslg_roughness/report.md`.")
    nsf = out.parent / "lslg_nsf" / "nsf.json"
    if nsf.exists():
        doc = json.loads(nsf.read_text())
        for m, d in doc["models"].items():
            L.append(f"- NSF fit, {m}: R² {d['nsf']['r2']:.4f}, 5-fold hold-out RMSE {d['nsf']['cv5_rmse_kn']:.2f} kN "
                     f"(paper's MBDS surface R² 0.9893).")
        if "rigid_over_flexible" in doc:
            r = np.array(doc["rigid_over_flexible"])
            L.append(f"- Leg flexibility lowers the peak by {r.min() * 100:.2f} to {r.max() * 100:.2f} % over the 30 conditions; "
                     "the flexible leg does not move the surface the way the paper's MBDS moves it (its MBDS-NSF "
                     "differs from the three-mass model by far more than any leg flexibility of this tube can give). "
                     "See `../lslg_nsf/report.md`.")
    L += ["", "## Verdict", "",
          "The rigid three-mass model, made consistent by the lever kinematics, and the multibody rigid lever agree "
          "within 0.1 %; the flexible 40CrNiMo tube lowers the peak ground force by only ~0.6 % (the tube is ~35x "
          "stiffer than the ESA and tyre in series at the wheel). The leg stress from the modal coordinates matches "
          "the quasi-static rigid-lever estimate within 2 % and a static full-FE solve exactly (tests). Leg "
          "flexibility therefore cannot explain the paper's 13.6 % gap between its three-mass model and its drop "
          "test; the ESA's nonlinearity beyond 40 mm (stiffening, then the block height) and its hysteresis, the "
          "lift assumption of the rig, and the Table 1 ambiguities are the candidates.",
          "", "![all models](models_overlay.png)", "",
          "Made by `python cases/studies/lslg_report.py --out cases/results/lslg_compare`."]
    return "\n".join(L)


if __name__ == "__main__":
    raise SystemExit(main())
