"""ReducedBody: the Craig-Bampton result that the engine turns into an FFRF body.

This is the contract between ``flexland.fem`` (which produces it) and
``flexland.engine.exudyn`` (which consumes it). Plain numpy/scipy data only; no exudyn.

Conventions
-----------
* Node coordinates in the part's own frame, metres; DOF order x0, y0, z0, x1, ... (as exudyn).
* ``mode_basis`` columns: first the static (constraint) modes of the RBE2-like interfaces,
  then the fixed-interface normal modes; rigid-body content is removed the way exudyn's
  ``ComputeHurtyCraigBamptonModes(..., RBE2)`` does it for FFRF use (the six rigid modes
  of the first interface are dropped), so the floating frame carries rigid motion.
  ``n_static_modes`` counts the static columns kept.
* ``fixed_interface_frequencies_hz``: the CB normal modes (all interface nodes clamped);
  ``free_free_frequencies_hz``: full-model elastic free-free frequencies (six rigid modes
  dropped); ``meta["reduced_free_free_frequencies_hz"]``: the same from the reduced model.
* ``surface_triangles``: linear triangles (each boundary six-node triangle split in four),
  ``tets``: tet10 connectivity in VTK/meshio order (see ``flexland.fem.mesh``).
* ``interfaces``: in part-file order; the first one is the one whose six rigid static modes
  are dropped. ``reference_point_m`` is the unweighted mean of the node set.
* Exact basis definition: ``flexland.fem.craig_bampton`` module docstring.
* ``mass_matrix`` / ``stiffness_matrix`` are the full FE matrices (scipy CSR); kept so that
  invariants, static checks and full-model comparisons can be computed. The engine may
  compute its own reduced invariants from them.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp


@dataclass(frozen=True)
class Interface:
    """An RBE2-like node set: all nodes follow the rigid motion of ``reference_point_m``."""

    name: str
    node_indices: np.ndarray  # int array of FE node indices
    reference_point_m: np.ndarray  # (3,) centroid of the node set, part frame


@dataclass(frozen=True)
class ReducedBody:
    name: str
    nodes_m: np.ndarray  # (n, 3) reference node positions, part frame
    mass_matrix: sp.csr_matrix  # (3n, 3n) consistent mass, kg
    stiffness_matrix: sp.csr_matrix  # (3n, 3n) linear-elastic stiffness, N/m
    mode_basis: np.ndarray  # (3n, n_modes) static modes first, then fixed-interface modes
    n_static_modes: int
    fixed_interface_frequencies_hz: np.ndarray  # (n_eigen,)
    free_free_frequencies_hz: np.ndarray  # elastic free-free frequencies (rigid modes dropped)
    interfaces: tuple[Interface, ...]
    mass_kg: float
    center_of_mass_m: np.ndarray  # (3,)
    inertia_kg_m2: np.ndarray  # (3, 3) about the centre of mass, part frame
    volume_m3: float
    n_elements: int
    surface_triangles: np.ndarray | None = None  # (k, 3) node indices, for visualisation
    tets: np.ndarray | None = None  # (m, 10) tet10 connectivity, VTK/meshio node order
    free_free_mode_shapes: np.ndarray | None = None  # (3n, n_ff) full-model elastic modes, M-normalised
    content_hash: str = ""
    meta: dict = field(default_factory=dict)

    @property
    def n_nodes(self) -> int:
        return int(self.nodes_m.shape[0])

    @property
    def n_modes(self) -> int:
        return int(self.mode_basis.shape[1])

    def interface(self, name: str) -> Interface:
        for itf in self.interfaces:
            if itf.name == name:
                return itf
        known = ", ".join(i.name for i in self.interfaces)
        raise KeyError(f"interface {name!r} not found; known: {known}")
