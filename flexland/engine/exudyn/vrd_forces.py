"""Force elements of the VRD lander in exudyn, compiled from the numpy laws of
flexland.physics.vrd / soil as symbolic user functions (or the Python reference path):

* leg spring: ``ObjectConnectorTorsionalSpringDamper`` about the splay axis carrying the VRD
  torque (eq 1 or the ADAMS cubic) plus the cover stop (theta >= 0);
* ratchet: a second torsional connector whose ``offset`` is the lock angle (last tooth passed),
  advanced between steps by :class:`RatchetUpdater` (a pre-step function: the lock moves only
  while the leg is ahead of it, so moving it never loads the stop);
* pad-soil contact: ``ObjectConnectorRigidBodySpringDamper`` between the ground and the pad
  centre, returning the eq-11 normal force and the eq-12 friction at the round pad's contact
  point (force and its torque about the centre) from the centre's displacement, velocity and
  the leg's angular velocity.
"""
from __future__ import annotations

import exudyn
import exudyn.itemInterface as eii
import numpy as np
from exudyn.advancedUtilities import CreateSymbolicUserFunction

from flexland.engine.exudyn.symbolic_ops import SymbolicOps
from flexland.physics import soil as soil_law

_esym = exudyn.symbolic


class VrdSymbolicOps(SymbolicOps):
    """The shared symbolic namespace plus the functions the VRD laws need."""

    @staticmethod
    def arctan(a):
        return _esym.atan(a)

    @staticmethod
    def cos(a):
        return _esym.cos(a)


VSYM = VrdSymbolicOps()


def _torsional_uf(mbs, law, path: str, keep: list):
    """``law(rotation, angular_velocity, offset, xp) -> torque`` as a torsional user function."""
    if path == "python":
        def uf(mbs, t, itemNumber, rotation, angularVelocity, stiffness, damping, offset):
            return float(law(rotation, angularVelocity, offset, np))
        return uf

    def uf_sym(mbs, t, itemNumber, rotation, angularVelocity, stiffness, damping, offset):
        return law(rotation, angularVelocity, offset, VSYM)

    uf = CreateSymbolicUserFunction(mbs, uf_sym, "springTorqueUserFunction",
                                    itemTypeName="ObjectConnectorTorsionalSpringDamper")
    keep.append(uf)
    return uf


def leg_spring_law(torque, rest_rotation_rad: float, stop: soil_law.StopParams):
    """Resisting torque of the VRD and the cover stop at theta = rotation + theta_0."""
    def law(rotation, omega, offset, xp):
        theta = rotation + rest_rotation_rad
        return torque(theta, xp) + soil_law.stop_torque_n_m(theta, omega, 0.0, stop, xp)
    return law


def ratchet_law(rest_rotation_rad: float, params: soil_law.RatchetParams):
    def law(rotation, omega, offset, xp):
        return soil_law.ratchet_torque_n_m(rotation + rest_rotation_rad, omega, offset, params, xp)
    return law


def _rotated_marker(mbs, marker, rot):
    """A copy of ``marker`` whose frame is turned by ``rot`` (marker frame -> joint frame): the
    connector's joint frame as the marker's ``localHT`` (exudyn's ``rotationMarker0/1`` are
    deprecated since 1.12.244)."""
    d = dict(mbs.GetMarker(marker))
    d.pop("name", None)
    ht = np.asarray(d.get("localHT", np.eye(4)), dtype=float).copy()
    ht[:3, :3] = ht[:3, :3] @ np.asarray(rot, dtype=float)
    d["localHT"] = ht.tolist()
    d["Vshow"] = False
    return mbs.AddMarker(d)


def add_torsional(mbs, markers, rot0, rot1, law, path: str, keep: list, offset: float = 0.0):
    """Torsional connector about the z axis of the joint frame (``rot0``/``rot1``: joint frame in
    the two markers' frames); returns the object number."""
    uf = _torsional_uf(mbs, law, path, keep)
    frames = [_rotated_marker(mbs, m, r) for m, r in zip(markers, (rot0, rot1))]
    return mbs.AddObject(eii.ObjectConnectorTorsionalSpringDamper(
        markerNumbers=frames, offset=float(offset),
        springTorqueUserFunction=uf, visualization=eii.VObjectConnectorTorsionalSpringDamper(show=False)))


def pad_contact_vector(disp, vel, omega, radius_m: float, sp: soil_law.SoilParams, xp):
    """6-vector the connector applies (it acts as minus this on the pad marker): the soil force
    at the contact point and its torque about the pad centre, ground frame."""
    f, t, _, _ = soil_law.pad_force_torque(disp, vel, omega, radius_m, sp, xp)
    return [-f[0], -f[1], -f[2], -t[0], -t[1], -t[2]]


def add_pad_contact(mbs, ground_marker, pad_marker, radius_m: float, sp: soil_law.SoilParams,
                    path: str, keep: list):
    if path == "python":
        def uf(mbs, t, itemNumber, displacement, rotation, velocity, angularVelocity, stiffness,
               damping, rotJ0, rotJ1, offset):
            v = pad_contact_vector(np.asarray(displacement), np.asarray(velocity),
                                   np.asarray(angularVelocity), radius_m, sp, np)
            return [float(x) for x in v]
    else:
        def uf_sym(mbs, t, itemNumber, displacement, rotation, velocity, angularVelocity, stiffness,
                   damping, rotJ0, rotJ1, offset):
            return pad_contact_vector(displacement, velocity, angularVelocity, radius_m, sp, VSYM)

        uf = CreateSymbolicUserFunction(mbs, uf_sym, "springForceTorqueUserFunction",
                                        itemTypeName="ObjectConnectorRigidBodySpringDamper")
        keep.append(uf)
    return mbs.AddObject(eii.ObjectConnectorRigidBodySpringDamper(
        markerNumbers=[ground_marker, pad_marker], springForceTorqueUserFunction=uf,
        visualization=eii.VObjectConnectorRigidBodySpringDamper(show=False)))


class RatchetUpdater:
    """Pre-step function: advances each ratchet's lock to the last tooth its leg has passed and
    records every change (time, leg, lock) for the channels and the energy balance."""

    def __init__(self, connectors, rest_rotation_rad: float, params: soil_law.RatchetParams):
        self.connectors = list(connectors)
        self.rest = float(rest_rotation_rad)
        self.params = params
        self.theta_max = [0.0] * len(self.connectors)
        self.lock = [0.0] * len(self.connectors)
        self.events: list = []  # (t, leg index, new lock)

    def __call__(self, mbs, t):
        for i, obj in enumerate(self.connectors):
            theta = float(mbs.GetObjectOutput(obj, exudyn.OutputVariableType.Rotation)) + self.rest
            if theta > self.theta_max[i]:
                self.theta_max[i] = theta
                lock = float(soil_law.ratchet_lock_rad(theta, self.params))
                if lock > self.lock[i]:
                    self.lock[i] = lock
                    mbs.SetObjectParameter(obj, "offset", lock)
                    self.events.append((float(t), i, lock))
        return True

    def lock_history(self, t: np.ndarray, i: int) -> np.ndarray:
        """Lock of leg i in effect during the step ending at each sample time (a lock set by
        the pre-step at t_e acts from the step starting at t_e on)."""
        out = np.zeros_like(t)
        for te, j, lock in self.events:
            if j == i:
                out[t > te + 1e-12] = lock
        return out
