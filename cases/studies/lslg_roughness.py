"""Does runway roughness change the landing peak? (seed 004 §2.4: "negligible"). And the
taxiing response on the ISO 8608 class-B runway (§2.4.1, Fig. 6).

Landing: the three-mass model (exudyn, ``cases/lslg_simulink.toml``) at four corner
conditions, flat runway vs ``--seeds`` independent class-B runways; the change of the peak
ground force, overload factor and ESA compression per seed (mean, std, extremes).

Taxiing (sink velocity 0, tyre in contact throughout): the model is linear then, so the
runway-induced airframe motion is exactly (rough - flat); its amplitude over 1-5 s is
compared with the paper's Fig. 6 description (about 5 mm and 32 mm/s; reference only).

    python cases/studies/lslg_roughness.py --out cases/results/lslg_roughness [--seeds 20]
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from flexland.analysis.metrics import lowpass
from flexland.api import load_case, simulate

HERE = Path(__file__).resolve().parent
CASE = HERE.parent / "lslg_simulink.toml"
CONDITIONS = ((7350.0, 3.0), (7350.0, 1.5), (5000.0, 3.0), (5000.0, 1.5))
PAPER_TAXI = {"airframe_displacement_amplitude_m": 0.005, "airframe_velocity_amplitude_m_s": 0.032,
              "source": "seed 004 §2.4.1 text on Fig. 6 ('about 5 mm and 32 mm/s')"}


LOWPASS_HZ = 20.0  # separates the landing pulse (~3 Hz) from the runway's broadband content


def landing(w, v, seed=None, end=0.35, model="three_mass", extra=None):
    ov = {"landing.landing_weight_kg": w, "landing.sink_velocity_m_s": v, "simulation.end_time_s": end}
    if seed is not None:
        ov.update({"runway.enabled": True, "runway.seed": int(seed)})
    ov.update(extra or {})
    r = simulate(load_case(CASE, ov), model=model)
    i = int(np.argmax(r["ground_force"]))
    smooth = lowpass(r.time_s, r["ground_force"], LOWPASS_HZ)
    return {"peak_ground_force_n": float(r["ground_force"][i]), "time_of_peak_s": float(r.time_s[i]),
            "peak_lowpass_ground_force_n": float(smooth.max()),
            "peak_overload_factor": float(r["overload_factor"].max()), "max_stroke_m": float(r["stroke"].max()),
            "max_abs_energy_error_j": float(np.max(np.abs(r["energy_error"])))}, r


def taxi(w, seed, end=5.0):
    base = {"landing.landing_weight_kg": w, "landing.sink_velocity_m_s": 0.0, "simulation.end_time_s": end,
            "simulation.output_step_s": 1e-3}
    flat = simulate(load_case(CASE, base), model="three_mass")
    rough = simulate(load_case(CASE, {**base, "runway.enabled": True, "runway.seed": int(seed)}), model="three_mass")
    t = flat.time_s
    sel = t >= 1.0
    dx = rough["airframe_displacement"] - flat["airframe_displacement"]
    dv = np.gradient(dx, t)
    contact = bool(np.all(rough["tyre_deflection"][sel] > 0))
    return {"landing_weight_kg": w, "seed": seed, "tyre_in_contact_throughout": contact,
            "airframe_displacement_std_m": float(np.std(dx[sel])),
            "airframe_displacement_peak_to_peak_m": float(np.ptp(dx[sel])),
            "airframe_velocity_std_m_s": float(np.std(dv[sel])),
            "airframe_velocity_max_abs_m_s": float(np.max(np.abs(dv[sel] - dv[sel].mean()))),
            "runway_elevation_std_m": float(np.std(rough["runway_elevation"][sel])),
            "runway_rate_std_m_s": float(np.std(np.gradient(rough["runway_elevation"], t)[sel]))}, t, dx


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/lslg_roughness")
    ap.add_argument("--seeds", type=int, default=20)
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    rows, traces = [], {}
    for w, v in CONDITIONS:
        flat, r_flat = landing(w, v)
        rough = [landing(w, v, seed)[0] for seed in range(1, args.seeds + 1)]
        _, r_rough = landing(w, v, 1)
        traces[(w, v)] = (r_flat, r_rough)
        row = {"landing_weight_kg": w, "sink_velocity_m_s": v, "flat": flat}
        for key in ("peak_ground_force_n", "peak_lowpass_ground_force_n", "peak_overload_factor", "max_stroke_m",
                    "time_of_peak_s"):
            vals = np.array([r[key] for r in rough])
            rel = vals / flat[key] - 1.0
            row[key] = {"flat": flat[key], "rough_mean": float(vals.mean()), "rough_std": float(vals.std()),
                        "relative_change_mean": float(rel.mean()), "relative_change_std": float(rel.std()),
                        "relative_change_min": float(rel.min()), "relative_change_max": float(rel.max())}
        row["max_abs_energy_error_j"] = max(r["max_abs_energy_error_j"] for r in rough)
        rows.append(row)
        print(f"[roughness] {w / 1000:.2f} t, {v} m/s: flat {flat['peak_ground_force_n'] / 1e3:.1f} kN, rough "
              f"{row['peak_ground_force_n']['rough_mean'] / 1e3:.1f} +- {row['peak_ground_force_n']['rough_std'] / 1e3:.1f} kN",
              flush=True)
    # band sensitivity: the runway's shortest wavelength (tyre footprint) sets its rate content
    band = []
    for lam in (0.3, 1.0, 3.0):
        vals = [landing(*CONDITIONS[0], seed, extra={"runway.shortest_wavelength_m": lam})[0]["peak_ground_force_n"]
                for seed in range(1, min(args.seeds, 10) + 1)]
        band.append({"shortest_wavelength_m": lam, "relative_change_mean": float(np.mean(vals) / rows[0]["flat"]["peak_ground_force_n"] - 1),
                     "relative_change_std": float(np.std(vals) / rows[0]["flat"]["peak_ground_force_n"])})
    taxis = [taxi(w, seed)[0] for w in (5000.0, 7350.0) for seed in range(1, 6)]
    _, tt, dx = taxi(7350.0, 1)
    doc = {"case": str(CASE.relative_to(HERE.parent.parent)), "model": "three_mass (exudyn)",
           "runway": "ISO 8608 class B, G_d(n0) = 64e-6 m^3, V = 33.3 m/s, f0 = 0.1 Hz, band V / 0.3 m",
           "n_seeds": args.seeds, "landing": rows, "band_sensitivity_7.35t_3.0m_s": band, "taxi": taxis,
           "lowpass_hz": LOWPASS_HZ, "paper_taxi_reference": PAPER_TAXI,
           "wall_time_s": time.perf_counter() - t0}
    (out / "roughness.json").write_text(json.dumps(doc, indent=2))
    _figure(out / "roughness.png", traces, tt, dx)
    _report(out / "report.md", doc)
    print(f"wrote {out / 'report.md'}")
    return 0


def _figure(path, traces, tt, dx):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    for (w, v), (flat, rough) in traces.items():
        line, = axes[0].plot(flat.time_s, flat["ground_force"] / 1e3, label=f"{w / 1e3:.2f} t, {v} m/s flat")
        axes[0].plot(rough.time_s, rough["ground_force"] / 1e3, "--", color=line.get_color(), label="class B, seed 1")
    axes[0].set(xlabel="time [s]", ylabel="ground force [kN]", title="landing: flat vs rough runway")
    axes[0].legend(fontsize=7)
    w, v = CONDITIONS[0]
    flat, rough = traces[(w, v)]
    axes[1].plot(rough.time_s, rough["runway_elevation"] * 1e3)
    axes[1].set(xlabel="time [s]", ylabel="runway elevation [mm]", title="runway under the tyre (seed 1)")
    axes[2].plot(tt, dx * 1e3)
    axes[2].set(xlabel="time [s]", ylabel="airframe displacement, rough - flat [mm]",
                title="taxiing at 33.3 m/s, 7.35 t (seed 1)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _report(path, doc):
    L = ["# Seed 004: runway roughness and the landing peak", "",
         f"Model: {doc['model']} of `{doc['case']}`; runway: {doc['runway']}; {doc['n_seeds']} seeds per condition.",
         "", "## Landing peaks, flat vs rough (change relative to flat)", "",
         "| W [t] | v [m/s] | flat peak [kN] | rough mean [kN] | change mean | change std | change min..max | "
         f"change of the {doc['lowpass_hz']:g} Hz low-passed peak | ESA compression change |",
         "|---|---|---|---|---|---|---|---|---|"]
    for r in doc["landing"]:
        f, o, s = r["peak_ground_force_n"], r["peak_lowpass_ground_force_n"], r["max_stroke_m"]
        L.append(f"| {r['landing_weight_kg'] / 1e3:.2f} | {r['sink_velocity_m_s']} | {f['flat'] / 1e3:.1f} | "
                 f"{f['rough_mean'] / 1e3:.1f} | {f['relative_change_mean'] * 100:+.2f} % | "
                 f"{f['relative_change_std'] * 100:.2f} % | {f['relative_change_min'] * 100:+.1f} .. "
                 f"{f['relative_change_max'] * 100:+.1f} % | {o['relative_change_mean'] * 100:+.2f} % | "
                 f"{s['relative_change_mean'] * 100:+.2f} % |")
    worst = max(abs(r["peak_ground_force_n"][k]) for r in doc["landing"]
                for k in ("relative_change_min", "relative_change_max"))
    mean_abs = max(abs(r["peak_ground_force_n"]["relative_change_mean"]) for r in doc["landing"])
    lp = max(abs(r["peak_lowpass_ground_force_n"]["relative_change_mean"]) for r in doc["landing"])
    st = max(abs(r["max_stroke_m"]["relative_change_mean"]) for r in doc["landing"])
    se = max(r["peak_ground_force_n"]["relative_change_std"] for r in doc["landing"]) / np.sqrt(doc["n_seeds"])
    L += ["", f"Verdict: on the class-B runway the raw peak ground force changes by at most {mean_abs * 100:.1f} % on "
          f"average over seeds (standard error <= {se * 100:.1f} %) and by up to {worst * 100:.1f} % for a single "
          "runway. That shift is the broadband tyre-damper force c2 x_r' of the runway's rate riding on the "
          f"landing pulse: after a {doc['lowpass_hz']:g} Hz low-pass the mean change is at most {lp * 100:.1f} %, the "
          f"ESA compression changes by at most {st * 100:.1f} % on average, and a narrower runway band shrinks the "
          "raw-peak shift (table below). The landing dynamics are insensitive to roughness, as the paper says; "
          "the raw peak of an unfiltered force signal scatters by a few percent per runway.", "",
          "| shortest wavelength [m] (band = 33.3 m/s / wavelength) | mean change of the peak, 7.35 t 3.0 m/s | std |",
          "|---|---|---|"]
    for b in doc["band_sensitivity_7.35t_3.0m_s"]:
        L.append(f"| {b['shortest_wavelength_m']:g} | {b['relative_change_mean'] * 100:+.2f} % | "
                 f"{b['relative_change_std'] * 100:.2f} % |")
    L += ["",
          "## Taxiing (sink velocity 0), runway-induced airframe motion over 1-5 s", "",
          "Rough minus flat run (exact while the tyre stays in contact: the model is linear then); the "
          "runway's own elevation std for comparison (the aircraft follows the long waves).", "",
          "| W [t] | seed | displacement std [mm] | runway std [mm] | peak-to-peak [mm] | velocity std [mm/s] | max abs velocity [mm/s] | tyre in contact throughout |",
          "|---|---|---|---|---|---|---|---|"]
    for r in doc["taxi"]:
        L.append(f"| {r['landing_weight_kg'] / 1e3:.2f} | {r['seed']} | {r['airframe_displacement_std_m'] * 1e3:.2f} | "
                 f"{r['runway_elevation_std_m'] * 1e3:.2f} | "
                 f"{r['airframe_displacement_peak_to_peak_m'] * 1e3:.1f} | {r['airframe_velocity_std_m_s'] * 1e3:.1f} | "
                 f"{r['airframe_velocity_max_abs_m_s'] * 1e3:.1f} | {r['tyre_in_contact_throughout']} |")
    ref = doc["paper_taxi_reference"]
    d_std = [r["airframe_displacement_std_m"] for r in doc["taxi"]]
    lost = sum(not r["tyre_in_contact_throughout"] for r in doc["taxi"])
    L += ["", f"The runway-induced airframe motion (std {min(d_std) * 1e3:.0f}-{max(d_std) * 1e3:.0f} mm) exceeds the "
          "runway's own std: with Table 1's light ESA damping (1648 N s/m) the ~2 Hz airframe mode amplifies the "
          f"class-B spectrum, and the tyre leaves the runway in {lost} of {len(d_std)} runs (only a third of "
          "the airframe weight rests on it under 2/3 lift; then rough - flat is no longer exact)."]
    L += ["", f"Reference (paper, not a result): amplitudes of about {ref['airframe_displacement_amplitude_m'] * 1e3:g} mm "
          f"and {ref['airframe_velocity_amplitude_m_s'] * 1e3:g} mm/s ({ref['source']}).", "",
          "![roughness](roughness.png)", "",
          f"Energy balance: max |energy error| over all rough landings "
          f"{max(r['max_abs_energy_error_j'] for r in doc['landing']):.2f} J. Wall time {doc['wall_time_s']:.0f} s.",
          "", "Made by `python cases/studies/lslg_roughness.py --out cases/results/lslg_roughness`."]
    path.write_text("\n".join(L) + "\n")


if __name__ == "__main__":
    raise SystemExit(main())
