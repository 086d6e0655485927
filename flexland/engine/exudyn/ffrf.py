"""ReducedBody -> exudyn ``ObjectFFRFreducedOrder``, with cheap interface markers.

Public API
----------
``add_flexible_body(mbs, body, ...) -> FlexibleBodyHandle``
    Adds the rigid-body (frame) node, the modal node and the FFRF object, modal damping,
    gravity (exactly once, via ``LoadMassProportional``) and one ``MarkerSuperElementRigid``
    per named interface. By default (``basis="restricted"``) exudyn only sees a mode basis
    restricted to 4 virtual nodes per interface plus requested output nodes, while all FFRF
    inertia invariants come from the full FE mass matrix: per-step cost is independent of the
    mesh size. ``basis="full"`` hands exudyn every FE node (verification / visualisation).
``FlexibleBodyHandle.marker(name)`` / ``.position_marker(name)``
    marker numbers (rigid / position) at an interface, usable by joints, connectors, loads.
``add_node_position_marker(mbs, handle, fe_node)``
    ``MarkerSuperElementPosition`` at an FE node (must be listed in ``output_node_indices``
    in restricted mode).
``flexible_state(mbs, handle)``
    modal coordinates, frame pose/velocity and centre of mass of the body (current state).
``load_subspace_body(body, interface_forces, inertial_directions)``
    the body reduced further to the load-dependent Ritz subspace of its CB basis (the modes
    the given loads can excite), for bodies whose frame does not rotate.
``recentred_body(body)``
    the body in a part frame whose origin is its frame interface: that interface then gets
    node markers on the frame node (exact, cheaper joints; used by the lander legs).
``configure_implicit_solver(settings, ...)``
    generalized-alpha + modified Newton settings that keep Newton iterations per step low.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from types import MappingProxyType

import exudyn as exu
import exudyn.itemInterface as eii
import numpy as np
from exudyn.rigidBodyUtilities import GetRigidBodyNode

from flexland.engine.exudyn.ffrf_invariants import (
    FFRFInvariants,
    RestrictedBasis,
    axial_stiffening_jacobian,
    compute_invariants,
    fit_interface_rigid_motion,
    fixed_frame_frequencies_hz,
    full_basis,
    load_participation_basis,
    modal_damping_matrix,
    restricted_basis,
    with_frame_payload,
)
from flexland.fem.reduced_body import ReducedBody

_NODE_TYPES = MappingProxyType({
    "euler_parameters": exu.NodeType.RotationEulerParameters,
    "rotation_vector": exu.NodeType.RotationRotationVector,
    "tait_bryan": exu.NodeType.RotationRxyz,
})


@dataclass(frozen=True)
class PreparedFlexibleBody:
    """Everything derived from a ReducedBody that does not depend on mbs (cache it per body)."""

    body_name: str
    invariants: FFRFInvariants
    basis: RestrictedBasis
    damping_reduced: np.ndarray | None
    fixed_frame_frequencies_hz: np.ndarray
    basis_kind: str


def prepare_flexible_body(body: ReducedBody, *, damping_ratio=0.0, basis: str = "restricted",
                          output_node_indices=(), interface_names=None, frame_payload_mass_kg: float = 0.0,
                          frame_payload_inertia_kg_m2=None) -> PreparedFlexibleBody:
    """Compute invariants, the (restricted) basis and the modal damping matrix once.

    frame_payload_*: a rigid mass clamped at the reference point of the FIRST interface (the
    floating-frame interface), merged exactly into the rigid-body invariants (e.g. a carriage)."""
    if basis not in ("restricted", "full"):
        raise ValueError(f"basis must be 'restricted' or 'full', got {basis!r}")
    names = [i.name for i in body.interfaces] if interface_names is None else list(interface_names)
    interfaces = [body.interface(n) for n in names]
    inv = compute_invariants(body.nodes_m, body.mass_matrix, body.stiffness_matrix, body.mode_basis)
    if frame_payload_mass_kg:
        frame_itf = body.interfaces[0]
        fit = fit_interface_rigid_motion(body.nodes_m, body.mode_basis, frame_itf.node_indices)
        if np.abs(fit.translation).max() > 1e-12 or np.abs(fit.rotation).max() > 1e-12:
            raise ValueError(f"interface {frame_itf.name!r} moves in the mode basis: it is not the frame interface")
        inv = with_frame_payload(inv, frame_payload_mass_kg, fit.reference_point_m, frame_payload_inertia_kg_m2)
    if basis == "restricted":
        rb = restricted_basis(body.nodes_m, body.mode_basis, interfaces, output_node_indices)
    else:
        rb = full_basis(body.nodes_m, body.mode_basis, interfaces)
    zeta = np.asarray(damping_ratio, dtype=float)
    if np.any(zeta < 0):
        raise ValueError("damping_ratio must be >= 0")
    damp = modal_damping_matrix(inv.mass_reduced, inv.stiffness_reduced, zeta) if np.any(zeta > 0) else None
    freqs = fixed_frame_frequencies_hz(inv.mass_reduced, inv.stiffness_reduced)
    return PreparedFlexibleBody(body.name, inv, rb, damp, freqs, basis)


def load_subspace_body(body: ReducedBody, interface_forces: dict, inertial_directions=(), min_fraction: float = 1e-6):
    """``body`` with its mode basis Psi replaced by Psi V, V the participating frame-fixed modes
    plus static correction (:func:`ffrf_invariants.load_participation_basis`) of the loads that can act on it: a force along
    each direction in ``interface_forces[name]`` at that interface's reference point, and the
    inertia/gravity load of a frame acceleration along each of ``inertial_directions`` (all
    in the part frame). Exact for a body whose frame does not rotate (no centrifugal or
    Coriolis coupling) up to the dropped modes' participation (< ``min_fraction`` of the
    static compliance and of the effective mass per load); a body that rotates gets loads in
    every direction and should keep its full basis. Returns (body, V)."""
    inv = compute_invariants(body.nodes_m, body.mass_matrix, body.stiffness_matrix, body.mode_basis)
    cols = [np.asarray(d, float) @ inv.mPhitTPsi for d in inertial_directions]
    for name, dirs in interface_forces.items():
        t = fit_interface_rigid_motion(body.nodes_m, body.mode_basis, body.interface(name).node_indices).translation
        cols += [np.asarray(d, float) @ t for d in dirs]
    V = load_participation_basis(inv.mass_reduced, inv.stiffness_reduced, np.column_stack(cols), min_fraction)
    reduced = replace(body, mode_basis=np.ascontiguousarray(body.mode_basis @ V), n_static_modes=0,
                      meta={**body.meta, "load_subspace_of": body.n_modes})
    return reduced, V


@dataclass(frozen=True)
class FlexibleBodyHandle:
    object_number: int
    rigid_node: int
    modal_node: int
    n_modes: int
    interface_markers: dict[str, int]
    interface_position_markers: dict[str, int]
    prepared: PreparedFlexibleBody
    gravity_load: int | None = None
    extra: dict = field(default_factory=dict)

    def marker(self, interface: str) -> int:
        """MarkerSuperElementRigid (position + orientation) of an interface."""
        try:
            return self.interface_markers[interface]
        except KeyError:
            raise KeyError(f"no marker for interface {interface!r}; have {sorted(self.interface_markers)}") from None

    def position_marker(self, interface: str) -> int:
        """MarkerSuperElementPosition at the interface reference point."""
        try:
            return self.interface_position_markers[interface]
        except KeyError:
            raise KeyError(f"no marker for interface {interface!r}; have {sorted(self.interface_position_markers)}") from None


def add_flexible_body(
    mbs,
    body: ReducedBody | PreparedFlexibleBody,
    *,
    position_m=(0.0, 0.0, 0.0),
    rotation_matrix=None,
    velocity_m_s=(0.0, 0.0, 0.0),
    angular_velocity_rad_s=(0.0, 0.0, 0.0),
    damping_ratio=0.0,
    gravity_m_s2=(0.0, 0.0, 0.0),
    interface_names=None,
    basis: str = "restricted",
    output_node_indices=(),
    rotation_parameters: str = "euler_parameters",
    name: str = "",
    color=(0.2, 0.6, 0.9, 1.0),
    initial_modal_coordinates=None,
    initial_modal_velocities=None,
) -> FlexibleBodyHandle:
    """Add a Craig-Bampton body as ``ObjectFFRFreducedOrder``.

    position_m / rotation_matrix: pose of the part frame (= floating frame; the frame follows the
    first interface of the Craig-Bampton basis). velocity_m_s / angular_velocity_rad_s: initial
    velocity of the frame origin and angular velocity, both global. damping_ratio: modal damping
    ratio (scalar or per reduced mode, lowest first) of the frame-fixed reduced modes.
    gravity_m_s2: applied once through a mass-proportional load. A ``PreparedFlexibleBody`` may be
    passed instead of the ReducedBody to reuse invariants (then damping/basis/output/interface
    arguments must match the prepared ones; they are taken from it). initial_modal_coordinates /
    _velocities: initial values of the reduced (modal) coordinates (default zero)."""
    if isinstance(body, PreparedFlexibleBody):
        prep = body
    else:
        prep = prepare_flexible_body(body, damping_ratio=damping_ratio, basis=basis,
                                     output_node_indices=output_node_indices, interface_names=interface_names)
    if rotation_parameters not in _NODE_TYPES:
        raise ValueError(f"rotation_parameters must be one of {sorted(_NODE_TYPES)}")
    inv, rb = prep.invariants, prep.basis
    n_modes = inv.mass_reduced.shape[0]
    rot = np.eye(3) if rotation_matrix is None else np.asarray(rotation_matrix, dtype=float)
    node_item = GetRigidBodyNode(nodeType=_NODE_TYPES[rotation_parameters], position=list(position_m),
                                 velocity=list(velocity_m_s), rotationMatrix=rot,
                                 angularVelocity=list(angular_velocity_rad_s))
    if name:
        node_item.name = "NodeRigidBody:" + name
    n_rigid = mbs.AddNode(node_item)
    n_modal = mbs.AddNode(eii.NodeGenericODE2(name=("NodeGeneric:" + name) if name else "",
                                              numberOfODE2Coordinates=n_modes,
                                              referenceCoordinates=[0.0] * n_modes,
                                              initialCoordinates=_vec(initial_modal_coordinates, n_modes),
                                              initialCoordinates_t=_vec(initial_modal_velocities, n_modes)))

    def container(a):
        mc = exu.MatrixContainer()
        mc.SetWithDenseMatrix(np.ascontiguousarray(a), useDenseMatrix=True)
        return mc

    damping_mc = container(prep.damping_reduced) if prep.damping_reduced is not None else []
    obj = mbs.AddObject(eii.ObjectFFRFreducedOrder(
        name=name,
        nodeNumbers=[n_rigid, n_modal],
        massMatrixReduced=container(inv.mass_reduced),
        stiffnessMatrixReduced=container(inv.stiffness_reduced),
        dampingMatrixReduced=damping_mc,
        modeBasis=np.ascontiguousarray(rb.mode_basis),
        referencePositions=np.ascontiguousarray(rb.reference_positions_m.ravel()),
        mass=inv.mass_kg,
        inertia=inv.inertia_ref_kg_m2,
        centerOfMass=inv.center_of_mass_m,
        mPsiTildePsi=inv.mPsiTildePsi,
        mPsiTildePsiTilde=inv.mPsiTildePsiTilde,
        mPhitTPsi=inv.mPhitTPsi,
        mPhitTPsiTilde=inv.mPhitTPsiTilde,
        mXRefTildePsi=inv.mXRefTildePsi,
        mXRefTildePsiTilde=inv.mXRefTildePsiTilde,
        computeFFRFterms=True,
        visualization=eii.VObjectFFRFreducedOrder(show=False, color=list(color)),
    ))

    gravity_load = None
    g = np.asarray(gravity_m_s2, dtype=float)
    if np.any(g != 0.0):
        m_body = mbs.AddMarker(eii.MarkerBodyMass(bodyNumber=obj))
        gravity_load = mbs.AddLoad(eii.LoadMassProportional(markerNumber=m_body, loadVector=list(g)))

    markers, pos_markers = {}, {}
    frame_itf = _frame_interface_at_origin(rb)
    for itf_name, local_nodes in rb.interface_nodes.items():
        w = rb.interface_weights[itf_name]
        if itf_name == frame_itf:  # the frame node itself: no superelement marker needed
            markers[itf_name] = mbs.AddMarker(eii.MarkerNodeRigid(nodeNumber=n_rigid))
            pos_markers[itf_name] = mbs.AddMarker(eii.MarkerNodePosition(nodeNumber=n_rigid))
            continue
        markers[itf_name] = mbs.AddMarker(eii.MarkerSuperElementRigid(
            bodyNumber=obj, meshNodeNumbers=[int(i) for i in local_nodes], weightingFactors=list(w),
            useAlternativeApproach=True, rotationsExponentialMap=2,
            visualization=eii.VMarkerSuperElementRigid(show=False)))
        pos_markers[itf_name] = mbs.AddMarker(eii.MarkerSuperElementPosition(
            bodyNumber=obj, meshNodeNumbers=[int(i) for i in local_nodes], weightingFactors=list(w),
            visualization=eii.VMarkerSuperElementPosition(show=False)))
    return FlexibleBodyHandle(obj, n_rigid, n_modal, n_modes, markers, pos_markers, prep, gravity_load)


def _frame_interface_at_origin(rb) -> str | None:
    """The interface that IS the floating frame: its reference point at the frame origin
    (within 1e-12 m) and its basis rows zero (the CB frame interface). Its markers are node
    markers on the frame node, exactly equivalent to the superelement markers and ~15 %
    cheaper per run (the joints there skip the modal part of the marker Jacobian).
    See :func:`recentred_body` to put the first interface there."""
    for name, nodes in rb.interface_nodes.items():
        idx = np.asarray(nodes, dtype=int)
        w = np.asarray(rb.interface_weights[name], dtype=float)
        ref = (w[:, None] * rb.reference_positions_m[idx]).sum(axis=0) / w.sum()
        rows = rb.mode_basis[(3 * idx[:, None] + np.arange(3)).ravel()]
        if np.abs(ref).max() <= 1e-12 and (rows.size == 0 or np.abs(rows).max() <= 1e-12 * max(
                1.0, np.abs(rb.mode_basis).max())):
            return name
    return None


def recentred_body(body: ReducedBody) -> ReducedBody:
    """``body`` in a part frame whose origin is the reference point of its first interface
    (the CB frame interface): node coordinates, interface points and centre of mass shifted;
    matrices and modes unchanged. Poses computed from the body's own interface points stay
    exact, and the frame interface gets node markers (:func:`add_flexible_body`)."""
    shift = np.asarray(body.interfaces[0].reference_point_m, dtype=float)
    itfs = tuple(replace(i, reference_point_m=np.asarray(i.reference_point_m) - shift) for i in body.interfaces)
    return replace(body, nodes_m=body.nodes_m - shift, interfaces=itfs,
                   center_of_mass_m=np.asarray(body.center_of_mass_m) - shift)


def _vec(values, n: int) -> list:
    if values is None:
        return [0.0] * n
    v = np.asarray(values, dtype=float).ravel()
    if v.shape != (n,):
        raise ValueError(f"expected {n} modal values, got {v.size}")
    return [float(x) for x in v]


def add_node_position_marker(mbs, handle: FlexibleBodyHandle, fe_node: int) -> int:
    """MarkerSuperElementPosition at one FE node of the body."""
    local = handle.prepared.basis.output_nodes.get(int(fe_node))
    if local is None:
        raise KeyError(f"FE node {fe_node} is not in the body's basis; pass it in output_node_indices")
    return mbs.AddMarker(eii.MarkerSuperElementPosition(bodyNumber=handle.object_number, meshNodeNumbers=[local],
                                                        weightingFactors=[1.0],
                                                        visualization=eii.VMarkerSuperElementPosition(show=False)))


def flexible_state(mbs, handle: FlexibleBodyHandle) -> dict:
    """Current modal coordinates/velocities, frame pose and velocities, and the centre of mass."""
    q = np.asarray(mbs.GetNodeOutput(handle.modal_node, exu.OutputVariableType.Coordinates))
    q_t = np.asarray(mbs.GetNodeOutput(handle.modal_node, exu.OutputVariableType.Coordinates_t))
    pos = np.asarray(mbs.GetNodeOutput(handle.rigid_node, exu.OutputVariableType.Position))
    vel = np.asarray(mbs.GetNodeOutput(handle.rigid_node, exu.OutputVariableType.Velocity))
    A = np.asarray(mbs.GetNodeOutput(handle.rigid_node, exu.OutputVariableType.RotationMatrix)).reshape(3, 3)
    omega_local = np.asarray(mbs.GetNodeOutput(handle.rigid_node, exu.OutputVariableType.AngularVelocityLocal))
    inv = handle.prepared.invariants
    c_local = inv.center_of_mass_m + inv.mPhitTPsi @ q / inv.mass_kg
    c_local_t = inv.mPhitTPsi @ q_t / inv.mass_kg
    com = pos + A @ c_local
    com_vel = vel + A @ (np.cross(omega_local, c_local) + c_local_t)
    return {"q": q, "q_t": q_t, "frame_position_m": pos, "frame_velocity_m_s": vel, "rotation_matrix": A,
            "angular_velocity_local_rad_s": omega_local, "center_of_mass_m": com,
            "center_of_mass_velocity_m_s": com_vel, "momentum_kg_m_s": inv.mass_kg * com_vel}


_STATE_OUTPUTS = MappingProxyType({
    "frame_position_m": ("rigid_node", exu.OutputVariableType.Position),
    "frame_velocity_m_s": ("rigid_node", exu.OutputVariableType.Velocity),
    "frame_acceleration_m_s2": ("rigid_node", exu.OutputVariableType.Acceleration),
    "rotation_matrix": ("rigid_node", exu.OutputVariableType.RotationMatrix),
    "angular_velocity_local_rad_s": ("rigid_node", exu.OutputVariableType.AngularVelocityLocal),
    "q": ("modal_node", exu.OutputVariableType.Coordinates),
    "q_t": ("modal_node", exu.OutputVariableType.Coordinates_t),
})


def add_state_sensors(mbs, handle: FlexibleBodyHandle, outputs=tuple(_STATE_OUTPUTS)) -> dict:
    """Internally stored node sensors of the frame and the modal coordinates (call before Assemble)."""
    sensors = {}
    for key in outputs:
        node_attr, ov = _STATE_OUTPUTS[key]
        sensors[key] = mbs.AddSensor(eii.SensorNode(nodeNumber=getattr(handle, node_attr), storeInternal=True,
                                                    writeToFile=False, outputVariableType=ov))
    return sensors


def state_history(mbs, handle: FlexibleBodyHandle, sensors: dict) -> dict:
    """Sampled states from ``add_state_sensors`` (time first), plus the centre of mass, its
    velocity and the linear momentum when the needed sensors exist."""
    out = {}
    for key, s in sensors.items():
        data = np.asarray(mbs.GetSensorStoredData(s))
        out["time_s"] = data[:, 0]
        out[key] = data[:, 1:].reshape(len(data), 3, 3) if key == "rotation_matrix" else data[:, 1:]
    need = {"frame_position_m", "frame_velocity_m_s", "rotation_matrix", "angular_velocity_local_rad_s", "q", "q_t"}
    if need <= set(out):
        inv = handle.prepared.invariants
        c = inv.center_of_mass_m[None, :] + out["q"] @ inv.mPhitTPsi.T / inv.mass_kg
        c_t = out["q_t"] @ inv.mPhitTPsi.T / inv.mass_kg
        A = out["rotation_matrix"]
        out["center_of_mass_m"] = out["frame_position_m"] + np.einsum("kij,kj->ki", A, c)
        rel = np.cross(out["angular_velocity_local_rad_s"], c) + c_t
        out["center_of_mass_velocity_m_s"] = out["frame_velocity_m_s"] + np.einsum("kij,kj->ki", A, rel)
        out["momentum_kg_m_s"] = inv.mass_kg * out["center_of_mass_velocity_m_s"]
    return out


def configure_implicit_solver(settings, *, end_time_s: float, step_size_s: float, spectral_radius: float = 0.8,
                              relative_tolerance: float = 1e-8, absolute_tolerance: float = 1e-10,
                              modified_newton: bool = True, jacobian_update_per_step: bool = False,
                              write_solution: bool = False, sensors_every_s: float | None = None) -> None:
    """Generalized-alpha with (by default) modified Newton keeping the Jacobian across steps.

    For FFRF bodies with moderately nonlinear contact this gives ~1-2 Newton iterations per step;
    the Jacobian is only recomputed when the contraction fails (exudyn's modified-Newton restart)."""
    ti = settings.timeIntegration
    ti.endTime = float(end_time_s)
    ti.numberOfSteps = max(1, int(round(end_time_s / step_size_s)))
    ti.generalizedAlpha.spectralRadius = float(spectral_radius)
    ti.generalizedAlpha.computeInitialAccelerations = True
    ti.newton.useModifiedNewton = bool(modified_newton)
    ti.newton.modifiedNewtonJacUpdatePerStep = bool(jacobian_update_per_step)
    ti.newton.relativeTolerance = float(relative_tolerance)
    ti.newton.absoluteTolerance = float(absolute_tolerance)
    ti.verboseMode = 0
    settings.show.computationTime = False
    settings.show.statistics = False
    settings.solution.file.write = bool(write_solution)
    settings.solution.sensors.writePeriod = float(sensors_every_s if sensors_every_s else step_size_s)
    settings.linearSolver.solverType = exu.LinearSolverType.EXUdense


# Analytic Jacobian for the axial-stiffening object (False: exudyn differentiates the user force
# numerically, the pre-issue-16 behaviour; kept as a switch for A/B timing and checks).
AXIAL_STIFFENING_JACOBIAN = True


def add_axial_stiffening(mbs, handle: FlexibleBodyHandle, unit_geometric_stiffness: np.ndarray,
                         axial_force_row: np.ndarray, axial_stiffness_n_m: float,
                         analytic_jacobian: bool | None = None) -> int:
    """Axial-force (stress-stiffening) terms of a beam-like FFRF body: the mean axial Green
    strain of the centre line, so that the bending response no longer depends on where the
    floating frame sits.

    Linear modes give the axial force r q (``axial_force_row``, tension positive: E A / L times
    the chord elongation, :func:`ffrf_invariants.mean_axial_force_row`) and miss the centre
    line's lateral slopes. With the
    unit-tension geometric stiffness K_G (:func:`ffrf_invariants.axial_geometric_stiffness`,
    int v'^2 ds = q^T K_G q) and k_a = E A / L (``axial_stiffness_n_m``) the axial force is
    N = r q + k_a q^T K_G q / 2 and the strain energy gains
    U_G = (r q) q^T K_G q / 2 + k_a (q^T K_G q)^2 / 8 (bounded; exact to second order in the
    slopes for a uniform axial force), i.e. the generalized force f = -N K_G q - (q^T K_G q) r / 2
    on the modal coordinates (an ``ObjectGenericODE2`` on the modal node, Python user
    function). :func:`axial_stiffening_energy` gives U_G for energy balances.

    ``analytic_jacobian`` (default :data:`AXIAL_STIFFENING_JACOBIAN`) adds a
    ``jacobianUserFunction`` with -df/dq (exudyn's Jacobian is that of the LHS, where the user
    force enters with a minus sign) times fODE2
    (:func:`ffrf_invariants.axial_stiffening_jacobian`), instead of exudyn's numerical
    differentiation of the user force (one force call per modal coordinate per Jacobian)."""
    kg = np.ascontiguousarray(unit_geometric_stiffness, dtype=float)
    r = np.ascontiguousarray(axial_force_row, dtype=float)
    k_a = float(axial_stiffness_n_m)
    n = handle.n_modes
    if kg.shape != (n, n) or r.shape != (n,):
        raise ValueError(f"expected K_G ({n}, {n}) and r ({n},), got {kg.shape} and {r.shape}")
    if analytic_jacobian is None:
        analytic_jacobian = AXIAL_STIFFENING_JACOBIAN
    # per call (every Newton iteration, 8 bodies on the lander): one matrix-vector product gives
    # K_G q and r q, Python floats for the scalars (fewer numpy calls, ~10 % less per call)
    kg_r = np.ascontiguousarray(np.vstack([kg, r]))
    half_k_a = 0.5 * k_a
    dot, asarray = np.dot, np.asarray

    def force(mbs_, t, item, q, q_t):
        q = asarray(q)
        y = dot(kg_r, q)
        kq = y[:n]
        g = float(dot(q, kq))
        return (-(float(y[n]) + half_k_a * g)) * kq - (0.5 * g) * r

    def jacobian(mbs_, t, item, q, q_t, f_ode2, f_ode2_t):
        return -f_ode2 * axial_stiffening_jacobian(np.asarray(q), kg, r, k_a)

    extra = {"jacobianUserFunction": jacobian} if analytic_jacobian else {}
    # no massMatrix (the FFRF body has the modal mass): a zero dense matrix would be added entry
    # by entry into the system mass matrix at every Newton iteration (issue 16, perf5)
    return mbs.AddObject(eii.ObjectGenericODE2(
        nodeNumbers=[handle.modal_node], forceUserFunction=force,
        visualization=eii.VObjectGenericODE2(show=False), **extra))


def axial_stiffening_energy(q: np.ndarray, unit_geometric_stiffness: np.ndarray, axial_force_row: np.ndarray,
                            axial_stiffness_n_m: float) -> np.ndarray:
    """U_G of :func:`add_axial_stiffening` per sample (q: (k, m) or (m,))."""
    q = np.atleast_2d(q)
    g = np.einsum("ki,ij,kj->k", q, unit_geometric_stiffness, q)
    return 0.5 * (q @ axial_force_row) * g + 0.125 * float(axial_stiffness_n_m) * g**2
