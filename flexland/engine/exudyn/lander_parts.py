"""Parts of the rocket lander as exudyn bodies with named rigid interface markers.

A :class:`Part` is what the mechanism builder sees of a body: a dict of rigid markers at
named interface points (joints and forces attach there), plus what sensors and the energy
balance need. Rigid parts are made here; a flexible (CB/FFRF) part only has to offer the
same interface names (``lander_flexible.py``), so the joints are written once.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import exudyn as exu
import exudyn.itemInterface as eii
import numpy as np
from exudyn.rigidBodyUtilities import RigidBodyInertia


@dataclass
class Part:
    name: str
    markers: dict  # interface name -> rigid MarkerIndex
    mass_kg: float
    node: int | None = None  # rigid-body node (rigid parts); the frame node for FFRF parts
    body: int | None = None
    inertia_local_kg_m2: np.ndarray | None = None  # at the COM, body frame (rigid parts)
    extra: dict = field(default_factory=dict)


def frame_from_axis(axis_z, hint_x=(1.0, 0.0, 0.0)) -> np.ndarray:
    """Rotation matrix whose third column is ``axis_z`` (unit), first column close to hint_x."""
    z = np.asarray(axis_z, float)
    z = z / np.linalg.norm(z)
    x = np.asarray(hint_x, float) - np.dot(hint_x, z) * z
    if np.linalg.norm(x) < 1e-8:
        x = np.cross(z, [0.0, 1.0, 0.0])
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


def rod_inertia(mass_kg: float, length_m: float, radius_m: float, thin_wall: bool) -> np.ndarray:
    """Principal inertia (body z = rod axis) of a solid or thin-walled round rod at its COM."""
    axial = mass_kg * radius_m**2 * (1.0 if thin_wall else 0.5)
    transverse = mass_kg * (length_m**2 / 12.0 + radius_m**2 * (0.5 if thin_wall else 0.25))
    return np.diag([transverse, transverse, axial])


def disc_inertia(mass_kg: float, radius_m: float, height_m: float) -> np.ndarray:
    transverse = mass_kg * (3 * radius_m**2 + height_m**2) / 12.0
    return np.diag([transverse, transverse, 0.5 * mass_kg * radius_m**2])


def add_rigid_part(mbs, name: str, *, mass_kg: float, inertia_kg_m2: np.ndarray,
                   com_m: np.ndarray, rotation: np.ndarray, velocity_m_s: np.ndarray,
                   gravity_m_s2: np.ndarray, interfaces: dict) -> Part:
    """Rigid body at COM ``com_m`` with orientation ``rotation`` (world), moving with
    ``velocity_m_s``; ``interfaces``: name -> world point (rigid marker with body axes)."""
    inertia = RigidBodyInertia(mass=mass_kg, inertiaTensor=np.asarray(inertia_kg_m2, float),
                               com=[0.0, 0.0, 0.0])
    body = mbs.CreateRigidBody(name=name, referencePosition=list(com_m),
                               referenceRotationMatrix=np.asarray(rotation),
                               initialVelocity=list(velocity_m_s), inertia=inertia,
                               gravity=list(gravity_m_s2),
                               nodeType=exu.NodeType.RotationEulerParameters)
    node = mbs.GetObject(body)["nodeNumber"]
    markers = {}
    for iname, point in interfaces.items():
        local = np.asarray(rotation).T @ (np.asarray(point, float) - com_m)
        markers[iname] = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=body,
                                                           localPosition=list(local)))
    return Part(name, markers, mass_kg, node=node, body=body,
                inertia_local_kg_m2=np.asarray(inertia_kg_m2, float))
