"""Seed-002 contact connectors: each adapter and each launchpad point is one
``ObjectConnectorCartesianSpringDamper`` between a ground marker (the point's position at
t = 0) and the vehicle, whose force is the branch-free law of
:mod:`flexland.physics.adapter_contact` evaluated in the moving launcher frame of
:mod:`flexland.physics.vessel` (the vessel pose is an analytic function of t inside the user
function), compiled as an exudyn symbolic user function (or the Python reference path).
"""
from __future__ import annotations

import exudyn.itemInterface as eii
import numpy as np

from flexland.engine.exudyn.symbolic_ops import SymbolicOps, _esym
from flexland.physics import adapter_contact as ac


class SeaOps(SymbolicOps):
    """The symbolic namespace plus the trigonometry the vessel pose needs."""

    @staticmethod
    def sin(a):
        return _esym.sin(a)

    @staticmethod
    def cos(a):
        return _esym.cos(a)


SEA = SeaOps()


def adapter_law(point0, motion, guide_radius_m, cp, fp):
    """(displacement, velocity, t, xp) -> connector force f (the vehicle receives -f)."""
    def law(d, v, t, xp):
        pose = motion.pose(t, xp)
        q, w = ac.relative_state([point0[i] + d[i] for i in range(3)], [v[0], v[1], v[2]], pose)
        force = ac.world_force(ac.adapter_force_local(q, w, guide_radius_m, cp, fp, xp)[0], pose)
        return [-f for f in force]
    return law


def pad_law(point0, motion, pad_height_m, cp, fp):
    def law(d, v, t, xp):
        pose = motion.pose(t, xp)
        q, w = ac.relative_state([point0[i] + d[i] for i in range(3)], [v[0], v[1], v[2]], pose)
        force = ac.world_force(ac.pad_force_local(q, w, pad_height_m, cp, fp, xp)[0], pose)
        return [-f for f in force]
    return law


def add_point_contact(mbs, ground_body, point0_m, marker_vehicle, law, path: str, keep: list):
    """Cartesian connector carrying ``law(displacement, velocity, t, xp)`` between the ground
    point ``point0_m`` (the vehicle point at t = 0) and the vehicle marker."""
    m_ground = mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=ground_body,
                                                    localPosition=[float(c) for c in point0_m]))
    if path == "python":
        def uf(mbs, t, itemNumber, displacement, velocity, stiffness, damping, offset):
            return [float(f) for f in law(np.asarray(displacement), np.asarray(velocity), t, np)]
    else:
        def uf_sym(mbs, t, itemNumber, displacement, velocity, stiffness, damping, offset):
            return law(displacement, velocity, t, SEA)

        from exudyn.advancedUtilities import CreateSymbolicUserFunction
        uf = CreateSymbolicUserFunction(mbs, uf_sym, "springForceUserFunction",
                                        itemTypeName="ObjectConnectorCartesianSpringDamper")
        keep.append(uf)
    return mbs.AddObject(eii.ObjectConnectorCartesianSpringDamper(
        markerNumbers=[m_ground, marker_vehicle], stiffness=[0.0] * 3, damping=[0.0] * 3,
        springForceUserFunction=uf,
        visualization=eii.VObjectConnectorCartesianSpringDamper(show=False)))
