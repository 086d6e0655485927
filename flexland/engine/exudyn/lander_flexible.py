"""Flexible legs of the rocket lander (``--model flexible``): the main strut and the auxiliary
beam of every leg become Craig-Bampton/FFRF bodies (``ffrf.add_flexible_body``) built from the
part files ``leg.strut_part`` / ``leg.aux_beam_part``; piston rod and footpad stay rigid.

Geometry: a part file gives section, material and mesh size; its ``length_m`` is REPLACED by
the case geometry (strut: hinge A to the buffer end C; aux beam: rocket B to footpad F at
touchdown), so the joints at both ends close exactly for any leg geometry. Interfaces
``end_a`` / ``end_b`` are mapped onto those points and offer the rigid model's marker names
(strut: ``hinge``/``buffer``; aux beam: ``rocket``/``pad``), so ``rlv_lander.build`` writes
the joints once.

Modes: every part is reduced once with ``leg.reduction_modes`` (>= ``leg.n_modes``)
fixed-interface modes and cached (content hash); a run with n modes takes the first
6 + n columns (static modes, then the n lowest fixed-interface modes: the CB basis of n modes
exactly), so the mode-convergence study costs one reduction per part.
``leg.flexible_stiffness_scale`` multiplies the FE stiffness (= Young's modulus; CB modes
are unchanged by the scaling): 1000 gives a quasi-rigid check of the flexible chain.

Second-order terms (issue ffrfconv): every part gets the axial-force (stress-stiffening) terms
of its centre line (``ffrf.add_axial_stiffening``; the aux beam is a tie near 3 EI/L^2, where
linear modes alone gave a frame-dependent, even singular, bending response), and its modal
damping acts on its free-free modes (``ffrf_invariants.free_free_damping_matrix``).

Energy: :func:`flexible_energy_operator` precomputes G = B^T M B over the exact velocity field
of the FFRF body (frame translation, frame rotation acting on x_ref + Psi q, Psi q_dot), so
the body's kinetic energy is 0.5 c^T G c per sample; strain energy 0.5 q^T K q; modal
damping power q_dot^T D q_dot.
"""
from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np

from flexland.engine.exudyn.ffrf import (add_axial_stiffening, add_flexible_body, axial_stiffening_energy,
                                        prepare_flexible_body, recentred_body)
from flexland.engine.exudyn.ffrf_invariants import (axial_geometric_stiffness, free_free_damping_matrix,
                                                   mean_axial_force_row, skew_stack)
from flexland.engine.exudyn.ffrf_stiffening import add_axial_stiffening_block
from flexland.engine.exudyn.lander_legs import rigid_footpad, rigid_piston
from flexland.engine.exudyn.lander_parts import Part, frame_from_axis
from flexland.errors import UserInputError
from flexland.fem.cache import build_reduced_body, cache_key, cached_by_tag
from flexland.fem.part import load_part
from flexland.physics.modal_damping import damping_ratios, free_free_frequencies_hz

LENGTH_TOLERANCE = 1e-4  # the joints at both ends must close: a length error is a gap
PREPARED_VERSION = 7  # bump when the prepared-body content changes
# issue ffrfconv: the scheme's ratios damp the part's free-free elastic modes (Adams damps an MNF's
# modes), not its frame-fixed ones (the part clamped at the frame interface): the dissipation
# then does not depend on where the frame sits. False: the frame-fixed matrix (A/B runs; it is
# part of the prepared-body cache tag).
FREE_FREE_DAMPING = True


def _part_path(case, key: str) -> Path:
    value = getattr(case.leg, key)
    if not value:
        raise UserInputError(f"key 'leg.{key}' is empty: --model flexible needs a part file")
    p = Path(value)
    if not p.is_absolute():
        p = Path(case.source_dir or ".") / p
    if not p.exists():
        raise UserInputError(f"key 'leg.{key}' = {value!r}: file {p} not found")
    return p


def leg_part(case, key: str, length_m: float):
    """The part of ``leg.<key>`` with the case's length (section/material/mesh from the file)."""
    path = _part_path(case, key)
    part = load_part(path)
    if tuple(part.interfaces[:2]) != ("end_a", "end_b"):
        raise UserInputError(f"key 'leg.{key}': part {path.name} interfaces must start with "
                             f"end_a, end_b (got {list(part.interfaces)})")
    # rounded to 1 nm: world-frame round-off of a tilted pose must not change the cache key
    return dataclasses.replace(part, length_m=round(float(length_m), 9),
                               interfaces=("end_a", "end_b"))


def truncated_body(body, n_modes: int, stiffness_scale: float = 1.0):
    """First 6 static + ``n_modes`` fixed-interface columns; stiffness scaled."""
    n_avail = body.mode_basis.shape[1] - body.n_static_modes
    if n_modes > n_avail:
        raise UserInputError(f"key 'leg.n_modes' = {n_modes}: at most {n_avail} available")
    cols = body.n_static_modes + int(n_modes)
    return dataclasses.replace(
        body, mode_basis=np.ascontiguousarray(body.mode_basis[:, :cols]),
        stiffness_matrix=body.stiffness_matrix * float(stiffness_scale),
        fixed_interface_frequencies_hz=body.fixed_interface_frequencies_hz[:n_modes]
        * np.sqrt(stiffness_scale))


def part_n_modes(leg, key: str) -> int:
    """CB modes of the part ``leg.<key>``: ``leg.strut_n_modes`` for the strut when set, else
    ``leg.n_modes``."""
    return int(leg.strut_n_modes) if key == "strut_part" and leg.strut_n_modes else int(leg.n_modes)


def reduced_leg_body(case, key: str, length_m: float):
    """Cached CB reduction of a leg part (``leg.reduction_modes`` modes, no free-free solve)."""
    n_red = max(int(case.leg.reduction_modes), part_n_modes(case.leg, key))
    return build_reduced_body(leg_part(case, key, length_m), n_modes=n_red, n_free_free=0)


def prepared_leg_body(case, key: str, length_m: float) -> dict:
    """What a run needs of a leg part (FFRF invariants, restricted basis, damping, energy
    operator, interface points), cached on disk next to the CB cache: a rerun neither loads
    the FE matrices nor recomputes the invariants (both O(mesh size))."""
    lg = case.leg
    n_red = max(int(lg.reduction_modes), part_n_modes(lg, key))
    part = leg_part(case, key, length_m)
    tag = json.dumps({"cb": cache_key(part, n_red, 0), "n": part_n_modes(lg, key),
                      "scale": float(lg.flexible_stiffness_scale), "zeta": float(lg.damping_ratio),
                      "scheme": lg.damping_scheme, "zetas": list(lg.damping_ratios), "ffd": FREE_FREE_DAMPING,
                      "v": PREPARED_VERSION}, sort_keys=True)
    return cached_by_tag(part.name, tag, lambda: _build_leg(case, key, length_m, part))


def _build_leg(case, key: str, length_m: float, part) -> dict:
    """One leg part's prepared FFRF data (cached by :func:`prepared_leg_body`)."""
    lg = case.leg
    raw = truncated_body(reduced_leg_body(case, key, length_m), part_n_modes(lg, key),
                         lg.flexible_stiffness_scale)
    body = recentred_body(raw)  # frame origin on end_a: node markers there (ffrf, ~15 % faster)
    energy_operator = flexible_energy_operator(body)
    damping = part_damping(lg, energy_operator, body.stiffness_matrix, body.mode_basis)
    prepared = prepare_flexible_body(body, damping_ratio=damping["frame_fixed_ratios"],
                                     interface_names=["end_a", "end_b"])
    if FREE_FREE_DAMPING and prepared.damping_reduced is not None:  # ratios on the free-free modes
        m = body.mode_basis.shape[1]
        prepared = dataclasses.replace(prepared, damping_reduced=free_free_damping_matrix(
            energy_operator[:6 + m, :6 + m], prepared.invariants.stiffness_reduced, damping["frame_fixed_ratios"]))
    data = {"name": body.name, "gauge_row": axial_gauge_row(raw, part, lg.flexible_stiffness_scale),
            "prepared": prepared,
            "energy_operator": energy_operator, "damping": damping,
            "geometric_stiffness": axial_geometric_stiffness(
                body.nodes_m, body.mode_basis, body.interface("end_a").reference_point_m,
                body.interface("end_b").reference_point_m),
            "axial_stiffness_n_m": section_ea(part, lg.flexible_stiffness_scale) / float(length_m),
            "axial_force_row": mean_axial_force_row(
                body.nodes_m, body.mode_basis, body.interface("end_a").node_indices,
                body.interface("end_b").node_indices, section_ea(part, lg.flexible_stiffness_scale) / float(length_m)),
            "end_a_m": body.interface("end_a").reference_point_m,
            "end_b_m": body.interface("end_b").reference_point_m}
    return data


def part_damping(leg, energy_operator: np.ndarray, stiffness_full, mode_basis) -> dict:
    """Modal damping ratios of one part by ``leg.damping_scheme``.

    The scheme is applied by free-free frequency (as Adams applies CRATIO to the free-free
    modes of an MNF): the free-free elastic modes of the reduced body (frame translation +
    rotation + modal coordinates, mass from the energy operator) sorted ascending, ratio
    zeta_k = scheme(f_k). With ``FREE_FREE_DAMPING`` (default) the damping matrix is built on
    those free-free modes (``ffrf_invariants.free_free_damping_matrix``: independent of the
    frame placement); otherwise exudyn's frame-fixed modal damping (the part clamped at end_a)
    with the k-th frame-fixed mode taking zeta_k by index pairing (the code before ffrfconv:
    at 12+ modes it moved the all-legs peaks by 3.5 % between the two aux-beam frame placements)."""
    psi = mode_basis
    k_red = psi.T @ (stiffness_full @ psi)
    m = psi.shape[1]
    f_ff = free_free_frequencies_hz(energy_operator[:6 + m, :6 + m], k_red)
    zeta = damping_ratios(leg.damping_scheme, f_ff, leg.damping_ratio, leg.damping_ratios)
    return {"scheme": leg.damping_scheme, "free_free_frequencies_hz": f_ff.tolist(),
            "frame_fixed_ratios": zeta, "ratios": zeta.tolist()}


def flexible_energy_operator(body) -> np.ndarray:
    """G = B^T M B with B = [Phi_t, -skew(x_ref), Psi, -skew(Psi)] (part frame), so that the
    kinetic energy is 0.5 c^T G c with c = [A^T v, omega_local, q_dot, kron(q, omega_local)]."""
    psi = body.mode_basis
    n = body.nodes_m.shape[0]
    phi_t = np.tile(np.eye(3), (n, 1))
    basis = np.hstack([phi_t, -skew_stack(body.nodes_m.ravel()), psi, -skew_stack(psi)])
    return basis.T @ (body.mass_matrix @ basis)


def axial_gauge_row(body, part, stiffness_scale: float = 1.0,
                    half_width_m: float = 0.15) -> np.ndarray:
    """Row r with N = r @ q: axial force (tension positive) at mid-length, as strain gauges
    at mid-strut measure it. Least-squares fit u_z = a + b z + c x + d y + e xz + f yz of the
    modal axial displacements of the nodes within +-half_width_m of L/2 (bending cancels in
    b); N = E A b with the part's section area and the (scaled) modulus."""
    nodes = body.nodes_m
    zc = 0.5 * part.length_m
    sel = np.flatnonzero(np.abs(nodes[:, 2] - zc) < half_width_m)
    x, y, z = nodes[sel, 0], nodes[sel, 1], nodes[sel, 2] - zc
    fit = np.linalg.pinv(np.column_stack([np.ones_like(z), z, x, y, x * z, y * z]))
    return section_ea(part, stiffness_scale) * (fit[1] @ body.mode_basis[3 * sel + 2, :])


def section_ea(part, stiffness_scale: float = 1.0) -> float:
    """E A of a tube or box-beam part (modulus scaled)."""
    if part.shape == "tube":
        ri = part.outer_radius_m - (part.wall_thickness_m or part.outer_radius_m)
        area = np.pi * (part.outer_radius_m**2 - ri**2)
    else:
        t = part.wall_thickness_m
        inner = (part.width_m - 2 * t) * (part.height_m - 2 * t) if t else 0.0
        area = part.width_m * part.height_m - inner
    return float(part.material.youngs_modulus_pa * stiffness_scale * area)


@dataclasses.dataclass
class FlexibleLegFactory:
    """Builds one leg's parts; reduces each part file once for the four legs."""

    case: object
    footpad: object = None  # pad factory (lander_footpad.MeshedFootpadFactory); None: rigid pad
    # issue 16 (perf4) experiment, off: True puts the aux beam's floating frame on the footpad
    # end F (node markers for the fixed pad joint, a superelement *position* marker for the
    # spherical joint at B). perf4 measured peaks 7-15 % apart from the frame at B; with the
    # ffrfconv fixes (axial stiffening, free-free damping) the two agree within 0.4 % / 0.05 %
    # (benchmarks/results/2026-12-15-ffrfconv). Class attribute: benchmarks switch it.
    aux_frame_at_pad = False
    # issue 16 (perf4): force connectors (the buffer spring-damper) on the superelement
    # *position* marker of end_b ('<name>_position'): the same point, weights and force as the
    # rigid marker, without its rotation and rotation Jacobian. Class attribute (A/B runs)
    position_markers_for_forces = True
    rotation_parameters = "euler_parameters"  # frame-node rotation coordinates (ffrf._NODE_TYPES)
    # issue ffrfconv: the axial-force (stress-stiffening) term of each leg part. The aux beam is a
    # tie at 80-90 kN, beyond 3 EI/L^2 (51 / 73 kN): without the term the linear FFRF bending
    # response is frame-dependent (peaks 15 % apart for the two frame placements) and singular
    # near 3 EI/L^2 (benchmarks/results/2026-12-15-ffrfconv). Class attribute: A/B runs only.
    axial_stiffening = True
    # issue 16 (perf5): all parts' stiffening terms in ONE ObjectGenericODE2
    # (ffrf_stiffening.add_axial_stiffening_block, added by :meth:`finish`): one Python call per
    # residual instead of 8, same force and Jacobian. False: one object per part (A/B runs).
    stiffening_block = True
    _prepared: dict = dataclasses.field(default_factory=dict)
    _stiffening: list = dataclasses.field(default_factory=list)

    def _prepared_body(self, key: str, length_m: float) -> dict:
        if key not in self._prepared:
            self._prepared[key] = prepared_leg_body(self.case, key, length_m)
        return self._prepared[key]

    def _flexible(self, mbs, key, name, point_a, point_b, hint, velocity, gravity, names,
                  position_only_b: bool = False):
        leg_len = float(np.linalg.norm(point_b - point_a))
        data = self._prepared_body(key, leg_len)
        prep, p_a, p_b = data["prepared"], data["end_a_m"], data["end_b_m"]
        part_len = float(np.linalg.norm(p_b - p_a))
        if abs(part_len / leg_len - 1.0) > LENGTH_TOLERANCE:
            raise UserInputError(f"key 'leg.{key}': part {data['name']} is {part_len:.6g} m "
                                 f"between end_a and end_b, the leg geometry needs {leg_len:.6g} m")
        rot = frame_from_axis(point_b - point_a, hint) @ frame_from_axis(p_b - p_a).T
        origin = np.asarray(point_a) - rot @ p_a
        h = add_flexible_body(mbs, prep, position_m=origin, rotation_matrix=rot,
                              velocity_m_s=velocity, gravity_m_s2=gravity, name=name,
                              rotation_parameters=self.rotation_parameters)
        if self.axial_stiffening:
            term = (h, data["geometric_stiffness"], data["axial_force_row"], data["axial_stiffness_n_m"])
            if self.stiffening_block:
                self._stiffening.append(term)
            else:
                add_axial_stiffening(mbs, *term)
        markers = {names[0]: h.marker("end_a"),
                   names[1]: h.position_marker("end_b") if position_only_b else h.marker("end_b")}
        if self.position_markers_for_forces:  # same point and weights, no marker rotation
            markers[names[1] + "_position"] = h.position_marker("end_b")
        return Part(name, markers, float(prep.invariants.mass_kg), node=h.rigid_node,
                    body=h.object_number, inertia_local_kg_m2=None,
                    extra={"handle": h, "energy_operator": data["energy_operator"],
                           "geometric_stiffness": data["geometric_stiffness"] if self.axial_stiffening else None,
                           "axial_stiffness_n_m": data["axial_stiffness_n_m"], "axial_force_row": data["axial_force_row"],
                           "gauge_row": data["gauge_row"], "damping": data["damping"],
                           "part_key": key, "length_m": leg_len})

    def finish(self, mbs) -> None:
        """After the last leg: the collected stiffening terms as one object (``stiffening_block``)."""
        if self._stiffening:
            add_axial_stiffening_block(mbs, self._stiffening)
            self._stiffening = []

    def __call__(self, mbs, case, lay, velocity, gravity, i: int) -> dict[str, Part]:

        n = i + 1
        return {
            "strut": self._flexible(mbs, "strut_part", f"strut_{n}", lay["A"], lay["C"],
                                    lay["e_r"], velocity, gravity, ("hinge", "buffer")),
            "piston": rigid_piston(mbs, case, lay, velocity, gravity, i),
            "aux_beam": (self._flexible(mbs, "aux_beam_part", f"aux_beam_{n}", lay["F"], lay["B"],
                                        lay["e_z"], velocity, gravity, ("pad", "rocket"), True)
                         if self.aux_frame_at_pad else
                         self._flexible(mbs, "aux_beam_part", f"aux_beam_{n}", lay["B"], lay["F"],
                                        lay["e_z"], velocity, gravity, ("rocket", "pad"))),
            "footpad": (self.footpad or rigid_footpad)(mbs, case, lay, velocity, gravity, i),
        }


def flexible_part_energies(part: Part, pos, vel, rot, omega, q, q_t, g_m_s2: float) -> dict:
    """Per-sample kinetic, gravity-potential, strain energy and modal damping power of an FFRF
    part from its frame-node and modal-node sensor histories (k samples)."""
    h = part.extra["handle"]
    inv = h.prepared.invariants
    a = rot.reshape(-1, 3, 3)
    v_local = np.einsum("kji,kj->ki", a, vel)
    kron = (q[:, :, None] * omega[:, None, :]).reshape(len(q), -1)
    c = np.hstack([v_local, omega, q_t, kron])
    kinetic = 0.5 * np.einsum("ki,ij,kj->k", c, part.extra["energy_operator"], c)
    com_local = inv.center_of_mass_m[None, :] + q @ inv.mPhitTPsi.T / inv.mass_kg
    com_z = pos[:, 2] + np.einsum("kj,kj->k", a[:, 2, :], com_local)
    strain = 0.5 * np.einsum("ki,ij,kj->k", q, inv.stiffness_reduced, q)
    kg = part.extra.get("geometric_stiffness")
    if kg is not None:  # axial-force term U_G (ffrf.add_axial_stiffening)
        strain = strain + axial_stiffening_energy(q, kg, part.extra["axial_force_row"],
                                                  part.extra["axial_stiffness_n_m"])
    d = h.prepared.damping_reduced
    damping_power = (np.einsum("ki,ij,kj->k", q_t, d, q_t) if d is not None
                     else np.zeros(len(q)))
    return {"kinetic": kinetic, "potential": inv.mass_kg * g_m_s2 * com_z, "strain": strain,
            "damping_power": damping_power}


def gauge_axial_force(extra: dict, q: np.ndarray) -> np.ndarray:
    """Mid-length axial force (tension positive) of a flexible part per sample (q: (k, m)): the
    gauge row r_g q, plus, with the axial stiffening on, the centre line's mean slope term
    k_a q^T K_G q / 2 (a gauge measures the Green strain u' + v'^2/2, not u' alone)."""
    q = np.atleast_2d(q)
    force = q @ extra["gauge_row"]
    kg = extra.get("geometric_stiffness")
    if kg is not None:
        force = force + 0.5 * extra["axial_stiffness_n_m"] * np.einsum("ki,ij,kj->k", q, kg, q)
    return force
