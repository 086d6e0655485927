"""Seed 000: the footpad as a meshed flexible part, and its equivalence to a contact compliance
(issue 14 item 1).

    python cases/studies/rlv_footpad.py [--smoke] [--end-time S] [--case NAME] [--core] --out DIR
    python cases/studies/rlv_footpad.py --collect --out DIR    (table over DIR and DIR/<case>/)

1. The pad part (``fem_meshes/rlv_footpad.toml``: gmsh tet10, Craig-Bampton with the joint
   interface at F and the contact patch on the sole): mass, static stiffness of the patch
   against the joint (normal and tangential; CB basis vs the full FE model with the same rigid
   patch vs the full FE model under a uniform patch traction) and the first joint-clamped
   frequencies (CB vs full FE) -> ``pad.json``.
2. The case (default all legs) with flexible legs and the pad models: ``rigid`` (the case),
   ``compliance`` (a sole plate on springs whose stiffnesses are the CB static stiffnesses of
   step 1, damping critical as the Adams default gives every pad mode above 1 kHz; sole mass
   either the pad's Guyan mass of the patch translation or the sole plate under the patch) and
   ``meshed`` (the CB/FFRF pad itself), plus checks of the meshed pad with static modes only
   and with half the time step (``--core``: rigid, compliance with the patch sole, meshed).
   Peaks of accel, strut 1, stroke 1, ground force 1, the leg-1 pad stick time after the
   touchdown transient, pad deflections and CPU time -> ``footpad.json``, ``footpad.md``,
   ``histories.png``.
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from flexland.analysis.metrics import G0, headline_metrics
from flexland.analysis.runs import simulate
from flexland.case import load_case
from flexland.fem.footpad import build_footpad_body, footpad_report
from flexland.systems.rlv_lander import SYSTEM

REPO = Path(__file__).resolve().parents[2]
CORE = ("rigid pad", "compliance (CB stiffness, sole under the patch)", "meshed pad (CB/FFRF)")
PAD_PART = "../fem_meshes/rlv_footpad.toml"


def pad_data(case, smoke: bool = False) -> dict:
    """Step 1: the pad part's FE/CB figures, plus the compliance-model values derived from them."""
    from flexland.engine.exudyn.lander_footpad import footpad_part

    pad = footpad_part(case)
    t0 = time.perf_counter()
    body = build_footpad_body(pad, case.footpad.n_modes)
    rep = footpad_report(body, 4 if smoke else 6, free_patch=not smoke)
    rep["report_s"] = time.perf_counter() - t0
    psi = body.mode_basis[:, :body.n_static_modes]  # patch x, y, z, rotations
    guyan = psi.T @ (body.mass_matrix @ psi)
    k_t, k_n = rep["stiffness_cb"]["tangential_n_m"], rep["stiffness_cb"]["normal_n_m"]
    m_sole = float(np.mean(np.diag(guyan)[:3]))
    rep["compliance"] = {"tangential_stiffness_n_m": k_t, "normal_stiffness_n_m": k_n,
                         "sole_mass_kg": m_sole,
                         "tangential_damping_n_s_m": 2.0 * np.sqrt(k_t * m_sole),
                         "normal_damping_n_s_m": 2.0 * np.sqrt(k_n * m_sole),
                         "sole_tangential_hz": float(np.sqrt(k_t / m_sole) / (2 * np.pi)),
                         "sole_normal_hz": float(np.sqrt(k_n / m_sole) / (2 * np.pi)),
                         "guyan_mass_xyz_kg": np.diag(guyan)[:3].tolist()}
    rep["part"] = pad.geometry_dict()
    return rep


def smoke_part(out: Path) -> str:
    """A coarse copy of the pad part file (mesh 40 mm) for --smoke."""
    text = (REPO / "fem_meshes" / "rlv_footpad.toml").read_text()
    coarse = text.replace("mesh_size_m = 0.02", "mesh_size_m = 0.04")
    assert coarse != text
    path = out / "rlv_footpad.toml"  # same name and geometry as the test suite's coarse pad (cache)
    path.write_text(coarse)
    return str(path.resolve())


def runs(pad: dict, part: str, smoke: bool) -> dict:
    """Pad models, plus three checks: the compliance with the light sole plate under the patch
    only (the touchdown spike's mass), the meshed pad with static modes only (do its ~400 Hz
    modes matter?) and with half the time step (is the stick-slip history resolved?)."""
    c = pad["compliance"]

    def comp(sole_kg):
        keys = ("tangential_stiffness_n_m", "normal_stiffness_n_m")
        damp = {"tangential_damping_n_s_m": 2.0 * np.sqrt(c["tangential_stiffness_n_m"] * sole_kg),
                "normal_damping_n_s_m": 2.0 * np.sqrt(c["normal_stiffness_n_m"] * sole_kg)}
        return (["footpad.model=compliance", f"footpad.sole_mass_kg={sole_kg:.6g}"]
                + [f"footpad.{k}={c[k]:.6g}" for k in keys] + [f"footpad.{k}={v:.6g}" for k, v in damp.items()])

    meshed = ["footpad.model=meshed", f"footpad.part={part}"]
    g = pad["part"]
    patch_kg = np.pi * g["patch_radius_m"] ** 2 * g["sole_thickness_m"] * g["material"]["density_kg_m3"]
    return {"rigid pad": [], "compliance (CB stiffness, Guyan sole mass)": comp(c["sole_mass_kg"]),
            "compliance (CB stiffness, sole under the patch)": comp(patch_kg),
            "meshed pad (CB/FFRF)": meshed,
            "meshed pad, static modes only": meshed + ["footpad.n_modes=0"],
            "meshed pad, step / 2": meshed + ["simulation.step_s=5e-5"]}


def summary(case, res, cpu_s: float) -> dict:
    raw = headline_metrics(res, SYSTEM)
    t = res.time_s
    vs = case.friction.static_transition_velocity_m_s
    stuck = (res["pad_slip_speed_1"] < vs) & (res["ground_force_1"] > 0) & (t > 1e-3)
    dt = float(np.median(np.diff(t)))
    out = {"peak_accel_g": raw["peak_accel_g"], "time_of_peak_accel_ms": raw["time_of_peak_accel_g_s"] * 1e3,
           "peak_strut_force_n": raw["peak_strut_force_n"], "max_stroke_m": raw["max_stroke_m"],
           "peak_ground_force_n": float(np.max(res["ground_force_1"])),
           "pad1_stick_ms": float(np.count_nonzero(stuck) * dt * 1e3),
           "pad1_first_stick_ms": float(t[stuck][0] * 1e3) if stuck.any() else None,
           "cpu_s": cpu_s, "wall_s": res.meta.get("wall_time_s"),
           "energy_error_rel": float(np.max(np.abs(res["energy_error"]))
                                     / SYSTEM.impact_energy_j(case))}
    for key in ("pad_normal_deflection_1", "pad_tangential_deflection_1"):
        if key in res.channels:
            out[f"max_{key}_m"] = float(np.max(res[key]))
    return out


def table(rows: dict) -> str:
    base, ref = rows["rigid pad"], rows["meshed pad (CB/FFRF)"]
    lines = ["| pad model | accel [g] | strut 1 [kN] | stroke 1 [mm] | ground 1 [kN] | vs rigid pad "
             "(accel / strut / stroke) | vs meshed pad (accel / strut / stroke / ground) | pad 1 "
             "stuck after 1 ms [ms] (first) | pad 1 max deflection n / t [um] | CPU [s] |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    keys = ("peak_accel_g", "peak_strut_force_n", "max_stroke_m", "peak_ground_force_n")
    for name, r in rows.items():
        rel = " / ".join(f"{100 * (r[k] / base[k] - 1):+.2f} %" for k in keys[:3])
        rel_m = " / ".join(f"{100 * (r[k] / ref[k] - 1):+.2f} %" for k in keys)
        dn = r.get("max_pad_normal_deflection_1_m")
        defl = "-" if dn is None else f"{dn * 1e6:.1f} / {r['max_pad_tangential_deflection_1_m'] * 1e6:.1f}"
        first = r["pad1_first_stick_ms"]
        lines.append(f"| {name} | {r['peak_accel_g']:.4f} | {r['peak_strut_force_n'] / 1e3:.2f} | "
                     f"{r['max_stroke_m'] * 1e3:.2f} | {r['peak_ground_force_n'] / 1e3:.1f} | {rel} | "
                     f"{rel_m} | {r['pad1_stick_ms']:.1f} ({'-' if first is None else f'{first:.1f}'}) | "
                     f"{defl} | {r['cpu_s']:.1f} |")
    return "\n".join(lines)


def reading(rows: dict) -> str:
    """Computed reading: how far each pad model is from the meshed pad on the three headline
    peaks, and whether the step-halved meshed run agrees."""
    ref = rows["meshed pad (CB/FFRF)"]
    keys = ("peak_accel_g", "peak_strut_force_n", "max_stroke_m")
    out = []
    for name, r in rows.items():
        if name == "meshed pad (CB/FFRF)":
            continue
        worst = max(abs(r[k] / ref[k] - 1) for k in keys)
        stick = r["pad1_stick_ms"] - ref["pad1_stick_ms"]
        out.append(f"- {name}: largest headline deviation from the meshed pad {100 * worst:.2f} % "
                   f"({'within 1 %' if worst <= 0.01 else 'within 2 %' if worst <= 0.02 else 'beyond 2 %'}); "
                   f"pad-1 stick time {stick:+.1f} ms; CPU {r['cpu_s'] / ref['cpu_s']:.2f}x the meshed pad's")
    return "\n".join(out)


def pad_table(p: dict) -> str:
    s = p["stiffness_cb"], p["stiffness_full_rbe2"], p["stiffness_full_traction"]
    lines = ["| pad stiffness | CB (static modes) | full FE, rigid patch | full FE, uniform traction |",
             "|---|---|---|---|"]
    for key, label in (("normal_n_m", "normal [N/m]"), ("tangential_n_m", "tangential [N/m]")):
        lines.append(f"| {label} | {s[0][key]:.4g} | {s[1][key]:.4g} | {s[2][key]:.4g} |")
    f = p["clamped_frequencies_cb_hz"], p["clamped_frequencies_full_rbe2_hz"], p["clamped_frequencies_full_free_patch_hz"]
    lines += ["", "| joint-clamped mode | CB [Hz] | full FE, rigid patch [Hz] | full FE, free patch [Hz] |",
              "|---|---|---|---|"]
    lines += [f"| {i + 1} | {a:.1f} | {b:.1f} | {c:.1f} |" for i, (a, b, c) in enumerate(zip(*f))]
    return "\n".join(lines)


def plot(results: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    keys = [("accel", 1 / G0, "accel [g]", 0.05), ("strut_force_1", 1e-3, "strut 1 [kN]", 0.05),
            ("ground_force_1", 1e-3, "ground force 1 [kN]", 0.01),
            ("pad_slip_speed_1", 1.0, "pad 1 slip speed [m/s]", None),
            ("pad_tangential_deflection_1", 1e6, "pad 1 tangential deflection [um]", 0.05)]
    fig, axes = plt.subplots(len(keys), 1, figsize=(8, 12))
    for c, (name, res) in enumerate(results.items()):
        for ax, (key, scale, label, xmax) in zip(axes, keys):
            if key in res.channels:
                sel = res.time_s <= (xmax if xmax else res.time_s[-1])
                ax.plot(res.time_s[sel] * 1e3, res[key][sel] * scale, label=name, lw=1, color=f"C{c}")
            ax.set_ylabel(label)
    axes[0].legend(fontsize=7)
    for ax in axes:
        ax.set_xlabel("time after touchdown [ms]")
    axes[3].set_yscale("symlog", linthresh=1e-3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def collect(out: Path) -> str:
    """``--collect``: one table over the conditions run into OUT (all legs) and OUT/<case>/."""
    files = [out / "footpad.json"] + sorted(out.glob("*/footpad.json"))
    lines = ["| condition | pad model | accel [g] | strut 1 [kN] | stroke 1 [mm] | vs meshed pad "
             "(accel / strut / stroke) | pad 1 stuck [ms] | CPU [s] | command |", "|---|---|---|---|---|---|---|---|---|"]
    keys = ("peak_accel_g", "peak_strut_force_n", "max_stroke_m")
    for f in files:
        if not f.is_file():
            continue
        d = json.loads(f.read_text())
        ref = d["runs"]["meshed pad (CB/FFRF)"]
        for name in CORE:
            r = d["runs"][name]
            rel = " / ".join(f"{100 * (r[k] / ref[k] - 1):+.2f} %" for k in keys)
            lines.append(f"| {d.get('case', 'rlv_all_legs')} | {name} | {r['peak_accel_g']:.4f} | "
                         f"{r['peak_strut_force_n'] / 1e3:.2f} | {r['max_stroke_m'] * 1e3:.2f} | {rel} | "
                         f"{r['pad1_stick_ms']:.1f} | {r['cpu_s']:.1f} | `{d['command']}` |")
    text = ("# Footpad models over the three Table-1 conditions (flexible legs)\n\n"
            "Command: `python cases/studies/rlv_footpad.py --collect --out " + str(out) + "` (after the "
            "runs named in the last column)\n\n" + "\n".join(lines) + "\n")
    (out / "conditions.md").write_text(text)
    return text


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--smoke", action="store_true", help="coarse pad mesh (40 mm, 4 modes), 4 ms")
    ap.add_argument("--end-time", type=float, default=None, help="simulated time [s] (default 0.6, the case)")
    ap.add_argument("--extra", action="append", default=[], help="KEY=VALUE override for every "
                    "run (e.g. coarse leg part files)")
    ap.add_argument("--collect", action="store_true", help="only write OUT/conditions.md from "
                    "the footpad.json files in OUT and OUT/<case>/")
    ap.add_argument("--case", default="rlv_all_legs", help="lander case in cases/ (default rlv_all_legs)")
    ap.add_argument("--core", action="store_true", help="only the rigid, compliance (patch sole) "
                    "and meshed pads (no Guyan-mass, static-mode and step checks)")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.collect:
        print(collect(out))
        return {}
    end = args.end_time or (0.004 if args.smoke else 0.6)
    part = smoke_part(out) if args.smoke else PAD_PART
    base = [f"simulation.end_time_s={end}", f"footpad.part={part}"] + (
        ["footpad.n_modes=4"] if args.smoke else []) + list(args.extra)
    case_path = REPO / "cases" / f"{args.case}.toml"
    pad = pad_data(load_case(case_path, base), args.smoke)
    (out / "pad.json").write_text(json.dumps(pad, indent=1, allow_nan=True))
    results, rows, variants = {}, {}, runs(pad, part, args.smoke)
    if args.core:
        variants = {k: v for k, v in variants.items() if k in CORE}
    for name, overrides in variants.items():
        case = load_case(case_path, base + overrides)
        c0 = time.process_time()
        res = simulate(case, model="flexible")
        results[name] = res
        rows[name] = summary(case, res, time.process_time() - c0)
        print(name, json.dumps(rows[name]), flush=True)
    command = ("python cases/studies/rlv_footpad.py" + (" --smoke" if args.smoke else "")
               + (f" --end-time {args.end_time:g}" if args.end_time else "")
               + (f" --case {args.case}" if args.case != "rlv_all_legs" else "")
               + (" --core" if args.core else "") + "".join(f" --extra {e}" for e in args.extra)
               + f" --out {args.out}")
    data = {"command": command, "case": args.case, "smoke": args.smoke, "end_time_s": end, "overrides": variants,
            "runs": rows, "pad": {k: pad[k] for k in ("mass_kg", "stiffness_cb", "compliance")}}
    (out / "footpad.json").write_text(json.dumps(data, indent=1))
    text = (f"# Footpad models: rigid vs compliance vs meshed (seed 000, {args.case}, flexible legs)\n\n"
            f"Command: `{command}` ({end:g} s simulated)\n\n"
            f"## The pad part ({pad['n_nodes']} nodes, {pad['n_elements']} tet10, "
            f"{pad['mass_kg']:.2f} kg, CB basis {pad['n_modes_basis']} modes)\n\n"
            + pad_table(pad) + "\n\nCompliance-model values from the CB column: "
            + ", ".join(f"{k} = {v:.4g}" for k, v in pad["compliance"].items() if not isinstance(v, list))
            + f"\n\n## Lander, {args.case}, flexible legs\n\n" + table(rows)
            + "\n\n'ground 1' is the touchdown spike of the pad-1 ground force; CPU is process time "
            "of the run (the meshed pad's invariants are prepared in its first run, then cached)."
            "\n\n## Reading (computed)\n\n" + reading(rows)
            + "\n\n![histories](histories.png)\n")
    (out / "footpad.md").write_text(text)
    plot(results, out / "histories.png")
    data["results"] = results  # for callers (tests); not written
    return data


if __name__ == "__main__":
    main()
