"""FE-side benchmark: Craig-Bampton cost vs DOF, cached reload, FE vs beam theory, CB vs
full transient, FE vs CalculiX. ``run(smoke, out_dir=None) -> list[dict]``."""
from __future__ import annotations

from benchmarks.figures import fig  # noqa: E402

import logging
import os
import tempfile
import time
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from flexland.fem.assembly import assemble, mass_properties
from flexland.fem.beam_theory import euler_bernoulli_hz, timoshenko_hz, tube_section
from flexland.fem.cache import build_reduced_body
from flexland.fem.ccx import ccx_executable, run_ccx_frequencies
from flexland.fem.craig_bampton import craig_bampton, free_free_eigen, to_hz
from flexland.fem.linsolve import resolve_method
from flexland.fem.mesh import count_folded, interface_node_sets, mesh_part
from flexland.fem.part import load_part, part_from_dict
from flexland.fem.verification import (bending_frequencies, classify_beam_modes, half_sine,
                                       newmark, rbe2_constrained_model)

ROOT = Path(__file__).resolve().parents[1]
TUBE = ROOT / "fem_meshes" / "tube_slender.toml"
FULL_SIZES_M = (0.03, 0.02, 0.0145)  # ~26k, 51k, ~100k DOF
SMOKE_SIZES_M = (0.011, 0.0085, 0.0065)  # on the small smoke tube (circle cap 0.0094 m)
CB_MODES = 8
logging.getLogger("skfem").setLevel(logging.WARNING)




def _smoke_tube():
    # L / r_gyration = 0.4 / 0.0096 = 42: stubby, so the Euler-Bernoulli figure has no limit
    return part_from_dict({"shape": "tube", "length_m": 0.4, "outer_radius_m": 0.015,
                           "wall_thickness_m": 0.003, "interfaces": ["end_a", "end_b"],
                           "material": {"youngs_modulus_pa": 2.1e11, "poisson_ratio": 0.3,
                                        "density_kg_m3": 7850}},
                          label="smoke_tube.toml", default_name="smoke_tube")


def _study(part, size_m: float) -> dict:
    """Mesh, assemble, CB (timed), free-free eigensolve, beam-mode frequencies."""
    part = part.with_mesh_size(size_m)
    t0 = time.perf_counter()
    mesh = mesh_part(part)
    t1 = time.perf_counter()
    fe = assemble(mesh, part.material)
    t2 = time.perf_counter()
    sets = interface_node_sets(part, mesh.nodes_m)
    cb = min((craig_bampton(fe.mass, fe.stiffness, mesh.nodes_m, list(sets.values()), CB_MODES)
              for _ in range(2)), key=lambda r: r.timings_s["total_s"])  # best of 2: shared machine
    t3 = time.perf_counter()
    lam, vecs = free_free_eigen(fe.mass, fe.stiffness, 8, 0.05 * cb.fixed_interface_eigenvalues[0])
    t4 = time.perf_counter()
    ff = bending_frequencies(to_hz(lam), classify_beam_modes(mesh.nodes_m, vecs), 3)
    cc = bending_frequencies(cb.fixed_interface_frequencies_hz,
                             classify_beam_modes(mesh.nodes_m, cb.mode_basis[:, 6:]), 3)
    return {"part": part, "mesh": mesh, "fe": fe, "sets": sets, "cb": cb, "n_dof": 3 * mesh.n_nodes,
            "mesh_s": t1 - t0, "assembly_s": t2 - t1, "cb_s": t3 - t2, "free_free_s": t4 - t3,
            "ff_hz": ff, "cc_hz": cc, "mass_kg": mass_properties(fe.mass, mesh.nodes_m)[0]}


def _theory(part) -> dict:
    m = part.material
    sec = tube_section(part.outer_radius_m, part.wall_thickness_m, m.poisson_ratio)
    args = (part.length_m, m.youngs_modulus_pa, m.shear_modulus_pa, m.density_kg_m3, sec)
    return {"eb": euler_bernoulli_hz(part.length_m, m.youngs_modulus_pa, m.density_kg_m3, sec, 3),
            "ff": timoshenko_hz(*args, bc="free-free"), "cc": timoshenko_hz(*args, bc="clamped-clamped"),
            "mass": m.density_kg_m3 * sec.area_m2 * part.length_m}


def _scaling_figures(studies: list[dict], out_dir: Path | None) -> list[dict]:
    out = []
    solver = resolve_method("auto")
    for s in studies:
        n = s["n_dof"]
        out.append(fig(f"fem.cb_time_s.dof_{n}", s["cb"].timings_s["total_s"], "s",
                       f"Craig-Bampton reduction wall time, best of 2 (factorise K_ii with {solver}, 6 static "
                       f"+ {CB_MODES} fixed-interface modes) at {n} DOF, mesh {s['part'].mesh_size_m} m",
                       "<= 20 s" if n >= 80_000 else None))
        out.append(fig(f"fem.assembly_time_s.dof_{n}", s["assembly_s"], "s",
                       f"scikit-fem tet10 M and K assembly + DOF permutation at {n} DOF"))
        out.append(fig(f"fem.free_free_eigensolve_s.dof_{n}", s["free_free_s"], "s",
                       f"full free-free shift-invert eigensolve (8 elastic + 6 rigid) at {n} DOF"))
    dof = np.array([s["n_dof"] for s in studies], float)
    t_cb = np.array([s["cb"].timings_s["total_s"] for s in studies])
    slope = np.polyfit(np.log(dof), np.log(t_cb), 1)[0]
    out.append(fig("fem.cb_time_growth_exponent", slope, "-",
                   "least-squares slope of log(CB time) vs log(DOF) over the three meshes", None))
    out.append(fig("fem.load_average_1min", os.getloadavg()[0], "-",
                   "machine load average while the FE benchmark ran (2 cores, shared)", None))
    if out_dir is not None:
        _plot(dof, t_cb, np.array([s["assembly_s"] for s in studies]), slope, out_dir)
    return out


def _plot(dof, t_cb, t_asm, slope, out_dir: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig_, ax = plt.subplots(figsize=(5, 3.5))
    ax.loglog(dof, t_cb, "o-", label=f"Craig-Bampton (slope {slope:.2f})")
    ax.loglog(dof, t_asm, "s--", label="assembly")
    ax.axhline(20.0, color="r", lw=0.8, ls=":", label="target 20 s")
    ax.set_xlabel("DOF")
    ax.set_ylabel("wall time [s]")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", lw=0.3)
    fig_.tight_layout()
    Path(out_dir).mkdir(parents=True, exist_ok=True)
    fig_.savefig(Path(out_dir) / "fem_cb_time_vs_dof.png", dpi=120)
    plt.close(fig_)


def _accuracy_figures(studies: list[dict], smoke: bool) -> list[dict]:
    th = _theory(studies[0]["part"])
    out = []
    for s in studies:
        n, h = s["n_dof"], s["part"].mesh_size_m
        e_eb = 100 * abs(s["ff_hz"][0] / th["eb"][0] - 1)
        e_ff = 100 * np.abs(s["ff_hz"] / th["ff"] - 1).max()
        e_cc = 100 * np.abs(s["cc_hz"] / th["cc"] - 1).max()
        e_m = 100 * abs(s["mass_kg"] / th["mass"] - 1)
        out += [
            fig(f"fem.first_bending_vs_euler_bernoulli_pct.h_{h}", e_eb, "%",
                f"|f1 FE / f1 EB - 1|, free-free, {n} DOF (EB ignores shear: expected ~1 %)",
                None if smoke else "<= 2 %", "accuracy", None if smoke else {"max": 2.0}),
            fig(f"fem.free_free_vs_timoshenko_pct.h_{h}", e_ff, "%",
                f"max over the first 3 bending pairs of |f FE / f Timoshenko - 1|, free-free, {n} DOF",
                "<= 1 %", "accuracy", {"max": 1.0}),
            fig(f"fem.clamped_vs_timoshenko_pct.h_{h}", e_cc, "%",
                f"same, clamped-clamped (end-face nodes fixed), {n} DOF", "<= 1 %", "accuracy",
                {"max": 1.0}),
            fig(f"fem.mass_vs_analytic_pct.h_{h}", e_m, "%",
                f"|FE mass / (rho A L) - 1| at {n} DOF", "<= 0.2 %", "accuracy", {"max": 0.2}),
        ]
    finest = studies[-1]["ff_hz"][0]
    changes = [abs(s["ff_hz"][0] / finest - 1) for s in studies[:-1]]
    out.append(fig("fem.first_bending_self_convergence_ratio", changes[1] / max(changes[0], 1e-16), "-",
                   "|f1(h2) - f1(h3)| / |f1(h1) - f1(h3)| (h1 > h2 > h3): < 1 means converging", "< 1",
                   "accuracy", {"max": 1.0}))
    return out


def _reload_figures(part, tmp: Path) -> list[dict]:
    build_reduced_body(part, n_modes=CB_MODES, cache_dir=tmp)
    times = []
    for _ in range(3):
        t0 = time.perf_counter()
        body = build_reduced_body(part, n_modes=CB_MODES, cache_dir=tmp)
        times.append(time.perf_counter() - t0)
    return [fig("fem.cached_reload_s", min(times), "s",
                f"build_reduced_body() cache hit incl. checks ({part.name}, {3 * body.n_nodes} DOF, "
                f"{CB_MODES} modes), best of 3", "<= 0.2 s")]


def _transient_figures(study: dict, mode_counts, dt: float, n_steps: int) -> list[dict]:
    fe, sets, nodes = study["fe"], study["sets"], study["mesh"].nodes_m
    length = study["part"].length_m
    full = rbe2_constrained_model(fe.mass, fe.stiffness, nodes, sets["end_a"], sets["end_b"])
    mid = int(np.argmin(np.linalg.norm(nodes - [nodes[:, 0].max(), 0.0, length / 2], axis=1)))
    pulse = half_sine(2000.0, 10 * dt)
    nq = full.mass.shape[0]
    outs = sp.vstack([sp.csr_matrix(([1.0], ([0], [0])), shape=(1, nq)),
                      full.transform[3 * mid:3 * mid + 1]]).tocsr()
    y_full = newmark(full.mass, full.stiffness, lambda t: _unit(nq, pulse(t)), dt, n_steps, outs)
    cb = craig_bampton(fe.mass, fe.stiffness, nodes, [sets["end_a"], sets["end_b"]], max(mode_counts))
    out = []
    for nm in mode_counts:
        phi = cb.mode_basis[:, :6 + nm]
        m_r, k_r = phi.T @ (fe.mass @ phi), phi.T @ (fe.stiffness @ phi)
        y = newmark(0.5 * (m_r + m_r.T), 0.5 * (k_r + k_r.T), lambda t: _unit(6 + nm, pulse(t)), dt,
                    n_steps, np.vstack([np.eye(6 + nm)[0], phi[3 * mid]]))
        peak = 100 * np.abs(np.abs(y).max(0) / np.abs(y_full).max(0) - 1)
        rms = 100 * np.linalg.norm(y - y_full, axis=0) / np.linalg.norm(y_full, axis=0)
        target = "<= 2 %" if nm == 12 else None
        out += [fig(f"fem.cb_transient_peak_err_pct.modes_{nm}", peak.max(), "%",
                    f"CB (6 static + {nm} modes) vs full RBE2-constrained FE ({nq} DOF), end_a clamped, "
                    f"lateral half-sine {10 * dt * 1e3:.1f} ms at end_b, Newmark dt {dt} s x {n_steps}: "
                    "max over tip and mid-span of |peak CB / peak full - 1|", target,
                    "accuracy", {"max": 2.0} if target else None),
                fig(f"fem.cb_transient_rms_err_pct.modes_{nm}", rms[1], "%",
                    "relative L2 error of the mid-span displacement history, same run", None, "accuracy")]
    return out


def _unit(n, value):
    f = np.zeros(n)
    f[0] = value
    return f


def _ccx_figures(study: dict, tmp: Path) -> list[dict]:
    name = "fem.fe_vs_calculix_max_pct"
    if ccx_executable() is None:
        return [fig(name, None, "%", "skipped: ccx (CalculiX, Debian calculix-ccx) not installed",
                    "<= 0.5 %", "accuracy") | {"skipped": True}]
    mesh, sets = study["mesh"], study["sets"]
    if count_folded(mesh.nodes_m, mesh.tets):
        return [fig(name, None, "%", "skipped: mesh has folded curved elements that ccx rejects",
                    "<= 0.5 %", "accuracy") | {"skipped": True}]
    t0 = time.perf_counter()
    f_ccx = run_ccx_frequencies(tmp / "ccx", mesh, study["part"].material, 10,
                                np.concatenate(list(sets.values())))
    f_fe = study["cb"].fixed_interface_frequencies_hz[:10]
    if f_fe.size < 10:
        f_fe = craig_bampton(study["fe"].mass, study["fe"].stiffness, mesh.nodes_m,
                             list(sets.values()), 10).fixed_interface_frequencies_hz
    err = 100 * np.abs(f_fe / f_ccx[:10] - 1).max()
    return [fig(name, err, "%", f"max |f flexland / f CalculiX - 1| over the first 10 clamped-clamped "
                f"modes, same C3D10 mesh ({study['n_dof']} DOF), ccx {time.perf_counter() - t0:.0f} s",
                "<= 0.5 %", "accuracy", {"max": 0.5})]


def _warm_up() -> None:
    """Load the solver library (MKL) before anything is timed."""
    from flexland.fem.linsolve import factorize
    factorize(sp.identity(10, format="csr") * 2.0)(np.ones(10))


def run(smoke: bool, out_dir: str | Path | None = None) -> list[dict]:
    out_dir = out_dir or os.environ.get("FLEXLAND_BENCH_OUT")
    part = _smoke_tube() if smoke else load_part(TUBE)
    sizes = SMOKE_SIZES_M if smoke else FULL_SIZES_M
    _warm_up()
    studies = [_study(part, h) for h in sizes]
    figures = _scaling_figures(studies, Path(out_dir) if out_dir else None)
    figures += _accuracy_figures(studies, smoke)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        figures += _reload_figures(part.with_mesh_size(sizes[0]) if smoke else part, tmp)
        coarse = studies[0]
        modes = (0, 2, 4, 8) if smoke else (0, 2, 4, 8, 12, 20)
        figures += _transient_figures(coarse, modes, dt=2e-4 if not smoke else 5e-5,
                                      n_steps=120 if not smoke else 60)
        figures += _ccx_figures(studies[1], tmp)
    return figures
