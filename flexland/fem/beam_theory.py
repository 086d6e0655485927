"""Analytic beam references for verifying the 3D FE chain (Euler-Bernoulli, Timoshenko).

Timoshenko bending, w(x) deflection and psi(x) section rotation::

    EI psi'' + kGA (w' - psi) + rho I w^2 psi = 0,   kGA (w'' - psi') + rho A w^2 w = 0

Below the cut-off w_c = sqrt(kGA / (rho I)) the general solution is
w = C1 cosh(a x) + C2 sinh(a x) + C3 cos(b x) + C4 sin(b x) with s^2 in {a^2, -b^2} the roots
of  EI kGA s^4 + w^2 (EI rho A + rho I kGA) s^2 + rho A w^2 (rho I w^2 - kGA) = 0.
Boundary conditions: free (EI psi' = 0, kGA (w' - psi) = 0, c = rho A w^2 / kGA) or clamped (w = 0, psi = 0);
the frequency equation det B(w) = 0 is solved with a scan and brentq.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

EB_FREE_FREE_BETA_L = (4.730040744862704, 7.853204624095838, 10.995607838001671,
                       14.137165491257464)  # same roots for clamped-clamped


@dataclass(frozen=True)
class BeamSection:
    area_m2: float
    second_moment_m4: float  # about a principal axis through the centroid
    shear_coefficient: float  # Timoshenko k


def tube_section(outer_radius_m: float, wall_thickness_m: float | None, poisson_ratio: float) -> BeamSection:
    """Hollow (or solid) circular section; Cowper (1966) shear coefficient
    k = 6 (1 + nu) (1 + m^2)^2 / ((7 + 6 nu) (1 + m^2)^2 + (20 + 12 nu) m^2), m = r_i / r_o."""
    ro = outer_radius_m
    ri = ro - wall_thickness_m if wall_thickness_m else 0.0
    nu = poisson_ratio
    m2 = (ri / ro) ** 2
    k = 6 * (1 + nu) * (1 + m2) ** 2 / ((7 + 6 * nu) * (1 + m2) ** 2 + (20 + 12 * nu) * m2)
    return BeamSection(area_m2=np.pi * (ro**2 - ri**2),
                       second_moment_m4=np.pi / 4 * (ro**4 - ri**4), shear_coefficient=k)


def box_section_area_inertia(width_m: float, height_m: float, wall_m: float | None) -> tuple[float, float, float]:
    """Area, I_xx (bending in y, about x) and I_yy (bending in x) of a rectangular hollow section."""
    w, h = width_m, height_m
    a, ixx, iyy = w * h, w * h**3 / 12, h * w**3 / 12
    if wall_m:
        wi, hi = w - 2 * wall_m, h - 2 * wall_m
        a, ixx, iyy = a - wi * hi, ixx - wi * hi**3 / 12, iyy - hi * wi**3 / 12
    return a, ixx, iyy


def euler_bernoulli_hz(length_m: float, youngs_pa: float, density: float, section: BeamSection,
                       n: int = 3) -> np.ndarray:
    """Free-free (= clamped-clamped) bending frequencies of an Euler-Bernoulli beam."""
    bl = np.asarray(EB_FREE_FREE_BETA_L[:n])
    ei, rho_a = youngs_pa * section.second_moment_m4, density * section.area_m2
    return bl**2 / (2 * np.pi * length_m**2) * np.sqrt(ei / rho_a)


def timoshenko_hz(length_m: float, youngs_pa: float, shear_pa: float, density: float,
                  section: BeamSection, bc: str = "free-free", n: int = 3) -> np.ndarray:
    """Lowest ``n`` bending frequencies of a Timoshenko beam, ``bc`` "free-free" or
    "clamped-clamped" (rigid-body modes excluded)."""
    if bc not in ("free-free", "clamped-clamped"):
        raise ValueError(f"bc {bc!r}: expected 'free-free' or 'clamped-clamped'")
    p = _params(length_m, youngs_pa, shear_pa, density, section)
    f_eb = euler_bernoulli_hz(length_m, youngs_pa, density, section, n=min(n, 4))[0]
    top = ((n + 1) * np.pi / EB_FREE_FREE_BETA_L[0]) ** 2 * f_eb  # above the n-th EB root
    grid = 2 * np.pi * np.linspace(0.05 * f_eb, top, 400 * (n + 1))
    grid = grid[grid < 0.999 * p["omega_cut"]]
    det = np.array([_det(w, p, bc) for w in grid])
    roots = []
    for i in np.flatnonzero(np.sign(det[:-1]) * np.sign(det[1:]) < 0):
        roots.append(brentq(_det, grid[i], grid[i + 1], args=(p, bc), xtol=1e-12, rtol=1e-14))
        if len(roots) == n:
            break
    if len(roots) < n:
        raise RuntimeError(f"found {len(roots)} Timoshenko roots below the scan limit, wanted {n}")
    return np.asarray(roots) / (2 * np.pi)


def _params(length_m, youngs_pa, shear_pa, density, section) -> dict:
    ei = youngs_pa * section.second_moment_m4
    kga = section.shear_coefficient * shear_pa * section.area_m2
    return {"L": length_m, "EI": ei, "kGA": kga, "rhoA": density * section.area_m2,
            "rhoI": density * section.second_moment_m4,
            "omega_cut": np.sqrt(kga / (density * section.second_moment_m4))}


def _wavenumbers(w: float, p: dict) -> tuple[float, float]:
    a4 = p["EI"] * p["kGA"]
    a2 = w**2 * (p["EI"] * p["rhoA"] + p["rhoI"] * p["kGA"])
    a0 = p["rhoA"] * w**2 * (p["rhoI"] * w**2 - p["kGA"])  # < 0 below cut-off
    disc = np.sqrt(a2**2 - 4 * a4 * a0)
    s2_pos = (-a2 + disc) / (2 * a4)
    s2_neg = (-a2 - disc) / (2 * a4)
    return np.sqrt(s2_pos), np.sqrt(-s2_neg)


def _det(w: float, p: dict, bc: str) -> float:
    a, b = _wavenumbers(w, p)
    c = p["rhoA"] * w**2 / p["kGA"]
    ga, gb = a + c / a, b - c / b  # psi amplitudes, see module docstring
    rows = []
    for x in (0.0, p["L"]):
        ch, sh, co, si = np.cosh(a * x), np.sinh(a * x), np.cos(b * x), np.sin(b * x)
        w_row = np.array([ch, sh, co, si])
        psi_row = np.array([ga * sh, ga * ch, -gb * si, gb * co])
        if bc == "clamped-clamped":
            rows += [w_row, psi_row]
        else:
            dpsi = np.array([ga * a * ch, ga * a * sh, -gb * b * co, -gb * b * si])
            # (w' - psi) / c, written out to avoid cancellation when kGA is large
            shear = np.array([-sh / a, -ch / a, -si / b, co / b])
            rows += [dpsi, shear]
    mat = np.array(rows)
    scale = np.cosh(a * p["L"])
    mat[:, :2] /= scale  # keep the determinant O(1)
    return float(np.linalg.det(mat))
