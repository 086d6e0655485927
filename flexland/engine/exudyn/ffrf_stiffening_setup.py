"""Second-order set-up of a beam-like FFRF body shared by the flexible systems (issue axial).

The rocket lander's legs (``lander_flexible``) carry the mean axial Green strain of their
centre line (``ffrf.add_axial_stiffening``) and damp their free-free modes
(``ffrf_invariants.free_free_damping_matrix``). This module gives the other flexible models
(VRD legs, LSLG lever tube, sea-launch vehicle, drop-rig strut) the same two terms from a
``ReducedBody`` whose ``mode_basis`` columns are the FFRF object's modal coordinates, plus the
section bending stiffness EI and the Euler scales used to decide whether a part needs them
(``benchmarks/axial_load_check.py``, ``benchmarks/results/2026-12-25-axial``).

Beam theory: the part must have a straight centre line from interface ``end_a`` to ``end_b``
(tube or box beam); a continuum part would need a 3-D geometric stiffness (uniform axial
stress) instead.
"""
from __future__ import annotations

import dataclasses

import exudyn as exu
import exudyn.itemInterface as eii
import numpy as np

from flexland.engine.exudyn.ffrf import add_axial_stiffening, axial_stiffening_energy
from flexland.engine.exudyn.ffrf_invariants import (axial_geometric_stiffness, free_free_damping_matrix,
                                                   mean_axial_force_row)
from flexland.engine.exudyn.lander_flexible import flexible_energy_operator, section_ea


@dataclasses.dataclass(frozen=True)
class BeamStiffening:
    """What ``ffrf.add_axial_stiffening`` needs of one body, and its bending scales."""

    geometric_stiffness: np.ndarray  # K_G (m, m), unit tension
    axial_force_row: np.ndarray  # r (m,): N = r q (mean axial strain of the chord), tension > 0
    axial_stiffness_n_m: float  # k_a = E A / L
    length_m: float
    bending_stiffness_n_m2: tuple  # (EI_min, EI_max) of the section

    def axial_force(self, q, stiffened: bool = True) -> np.ndarray:
        """N per sample (q: (k, m)): r q, plus k_a q^T K_G q / 2 when the term is on."""
        q = np.atleast_2d(q)
        force = q @ self.axial_force_row
        if stiffened:
            force = force + 0.5 * self.axial_stiffness_n_m * np.einsum(
                "ki,ij,kj->k", q, self.geometric_stiffness, q)
        return force

    def energy(self, q) -> np.ndarray:
        """U_G per sample (``ffrf.axial_stiffening_energy``)."""
        return axial_stiffening_energy(q, self.geometric_stiffness, self.axial_force_row, self.axial_stiffness_n_m)

    def euler_scales_n(self) -> dict:
        """EI/L^2-type scales of the weak plane: 3 EI/L^2 (where linear FFRF modes of a tie went
        frame-dependent on the lander) and pi^2 EI/L^2 (pinned-pinned Euler load)."""
        ei = float(self.bending_stiffness_n_m2[0])
        l2 = self.length_m ** 2
        return {"ei_min_n_m2": ei, "ei_max_n_m2": float(self.bending_stiffness_n_m2[1]),
                "three_ei_l2_n": 3.0 * ei / l2, "pi2_ei_l2_n": np.pi ** 2 * ei / l2}


def section_bending_stiffness(part, stiffness_scale: float = 1.0) -> tuple:
    """(EI_min, EI_max) of a tube or box-beam part (solid if no wall), modulus scaled."""
    e = part.material.youngs_modulus_pa * stiffness_scale
    if part.shape == "tube":
        ri = part.outer_radius_m - (part.wall_thickness_m or part.outer_radius_m)
        i = 0.25 * np.pi * (part.outer_radius_m ** 4 - ri ** 4)
        return float(e * i), float(e * i)
    w, h, t = part.width_m, part.height_m, part.wall_thickness_m
    wi, hi = (w - 2 * t, h - 2 * t) if t else (0.0, 0.0)
    i_x, i_y = (w * h ** 3 - wi * hi ** 3) / 12.0, (h * w ** 3 - hi * wi ** 3) / 12.0
    return float(e * min(i_x, i_y)), float(e * max(i_x, i_y))


def beam_stiffening(body, part, stiffness_scale: float = 1.0, end_a: str = "end_a",
                    end_b: str = "end_b") -> BeamStiffening:
    """K_G, r and k_a of ``body`` (its mode basis = the FFRF modal coordinates) between two
    interfaces; E A and EI from the part's section (modulus times ``stiffness_scale``)."""
    p_a = body.interface(end_a).reference_point_m
    p_b = body.interface(end_b).reference_point_m
    length = float(np.linalg.norm(np.asarray(p_b) - np.asarray(p_a)))
    k_a = section_ea(part, stiffness_scale) / length
    return BeamStiffening(
        geometric_stiffness=axial_geometric_stiffness(body.nodes_m, body.mode_basis, p_a, p_b),
        axial_force_row=mean_axial_force_row(body.nodes_m, body.mode_basis, body.interface(end_a).node_indices,
                                             body.interface(end_b).node_indices, k_a),
        axial_stiffness_n_m=k_a, length_m=length,
        bending_stiffness_n_m2=section_bending_stiffness(part, stiffness_scale))


def add_beam_stiffening(mbs, handle, stiffening: BeamStiffening) -> int:
    """``ffrf.add_axial_stiffening`` on an FFRF body (handle of ``ffrf.add_flexible_body``)."""
    return add_axial_stiffening(mbs, handle, stiffening.geometric_stiffness, stiffening.axial_force_row,
                                stiffening.axial_stiffness_n_m)


def attach_beam_stiffening(mbs, handle, stiffening: BeamStiffening | None, enabled: bool) -> None:
    """Record ``stiffening`` and the switch on the FFRF body's handle (``extra["stiffening"]``,
    ``extra["axial_stiffening"]``: read by energy channels and ``RecordedFlexibleBodies``) and add
    the term when ``enabled``."""
    handle.extra["stiffening"] = stiffening
    handle.extra["axial_stiffening"] = bool(enabled)
    if enabled:
        add_beam_stiffening(mbs, handle, stiffening)


def with_free_free_damping(prepared, body, damping_ratio):
    """``prepared`` (``ffrf.PreparedFlexibleBody``) with its modal damping on the body's
    free-free elastic modes (mass of the FE part alone, as Adams damps an MNF's modes) instead
    of the modes clamped at the frame interface; unchanged when undamped."""
    if prepared.damping_reduced is None:
        return prepared
    m = body.mode_basis.shape[1]
    mass_full = flexible_energy_operator(body)[:6 + m, :6 + m]
    return dataclasses.replace(prepared, damping_reduced=free_free_damping_matrix(
        mass_full, prepared.invariants.stiffness_reduced, damping_ratio))


class RecordedFlexibleBodies:
    """Context manager for load checks (``benchmarks/axial_load_check.py``): wraps an engine
    module's ``add_flexible_body`` so that every FFRF body it adds gets a stored sensor of its
    modal coordinates; :meth:`axial_forces` then gives each body's axial force history
    (``BeamStiffening.axial_force``, with the quadratic part when the body has the term on)
    from ``handle.extra["stiffening"]`` set by the engine."""

    def __init__(self, module):
        self.module, self.original, self.bodies = module, module.add_flexible_body, []

    def __enter__(self):
        def wrapped(mbs, *args, **kwargs):
            h = self.original(mbs, *args, **kwargs)
            s = mbs.AddSensor(eii.SensorNode(nodeNumber=h.modal_node, storeInternal=True, writeToFile=False,
                                             outputVariableType=exu.OutputVariableType.Coordinates))
            self.bodies.append((h, mbs, s))
            return h
        self.module.add_flexible_body = wrapped
        return self

    def __exit__(self, *exc):
        self.module.add_flexible_body = self.original

    def axial_forces(self) -> dict:
        """{body name: (t (k,), N (k,), BeamStiffening)} of the bodies added inside the block."""
        out = {}
        for k, (h, mbs, sensor) in enumerate(self.bodies):
            st = h.extra["stiffening"]
            data = np.asarray(mbs.GetSensorStoredData(sensor))
            name = mbs.GetObject(h.object_number).get("name") or f"body_{k}"
            out[name] = (data[:, 0], st.axial_force(data[:, 1:], bool(h.extra.get("axial_stiffening"))), st)
        return out
