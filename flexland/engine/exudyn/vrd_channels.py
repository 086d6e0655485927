"""Sensors of the VRD lander and its channels and energy balance (numpy post-processing)."""
from __future__ import annotations

import exudyn as exu
import exudyn.itemInterface as eii
import numpy as np

from flexland.engine.exudyn import runner
from flexland.engine.exudyn.lander_flexible import flexible_part_energies
from flexland.physics import soil as soil_law
from flexland.systems import vrd_lander as sysdef

OV = exu.OutputVariableType


def _cumtrapz(y, t):
    return np.concatenate([[0.0], np.cumsum(0.5 * (y[1:] + y[:-1]) * np.diff(t))])


def _node_sensor(mbs, node, var):
    return mbs.AddSensor(eii.SensorNode(nodeNumber=node, storeInternal=True, outputVariableType=var))


def add_sensors(mbs, handles) -> dict:
    sens: dict = {"parts": []}
    parts = [handles["structure"]] + [leg["part"] for leg in handles["legs"]]
    parts += [leg["part"].extra["pad_part"] for leg in handles["legs"] if "pad_part" in leg["part"].extra]
    for j, part in enumerate(parts):
        s = {k: _node_sensor(mbs, part.node, v) for k, v in
             (("pos", OV.Position), ("vel", OV.Velocity), ("omega", OV.AngularVelocity),
              ("omega_local", OV.AngularVelocityLocal), ("rot", OV.RotationMatrix))}
        if "handle" in part.extra:  # FFRF leg: modal coordinates
            modal = part.extra["handle"].modal_node
            s["q"] = _node_sensor(mbs, modal, OV.Coordinates)
            s["q_t"] = _node_sensor(mbs, modal, OV.Coordinates_t)
        sens["parts"].append((part, s))
    sens["acc"] = _node_sensor(mbs, handles["structure"].node, OV.Acceleration)
    for i, leg in enumerate(handles["legs"]):
        for name, obj, var in (("rot", leg["vrd"], OV.Rotation), ("rate", leg["vrd"], OV.AngularVelocityLocal),
                               ("pad", leg["contact"], OV.Displacement)):
            sens[(i, name)] = mbs.AddSensor(eii.SensorObject(objectNumber=obj, storeInternal=True,
                                                             outputVariableType=var))
        for name, var in (("pad_vel", OV.Velocity), ("pad_omega", OV.AngularVelocity)):
            sens[(i, name)] = mbs.AddSensor(eii.SensorMarker(
                markerNumber=leg["part"].markers["pad"], storeInternal=True, outputVariableType=var))
    return sens


def channels_from_sensors(mbs, case: sysdef.VrdCase, handles, sens):
    g_vec = sysdef.gravity_vector(case)
    up = sysdef.world_up(case)
    sp = case.soil.params()
    stop = sysdef.cover_stop(case)
    rp = case.ratchet.params()
    _, vrd_potential = sysdef.leg_torque_laws(case)
    torque, _ = sysdef.leg_torque_laws(case)
    theta0 = handles["theta0"]
    chans: dict = {}
    potential = power = 0.0
    t = None
    for i, leg in enumerate(handles["legs"]):
        n = i + 1
        t, rotation = runner.sensor_values(mbs, sens[(i, "rot")])
        _, rate = runner.sensor_values(mbs, sens[(i, "rate")])
        _, centre = runner.sensor_values(mbs, sens[(i, "pad")])
        _, vel = runner.sensor_values(mbs, sens[(i, "pad_vel")])
        theta, thd = rotation[:, 0] + theta0, rate[:, 0]
        runner.check_finite(f"leg_rotation_{n}", t, theta, 3.0, "likely cause: the leg folded over")
        _, omega = runner.sensor_values(mbs, sens[(i, "pad_omega")])
        rho = leg["layout"]["pad_radius_m"]
        f, _, normal, speed = soil_law.pad_force_torque(centre.T, vel.T, omega.T, rho, sp)
        pen = rho - centre[:, 2]
        chans[f"leg_rotation_{n}"] = theta
        chans[f"vrd_torque_{n}"] = torque(theta)
        chans[f"contact_force_{n}"] = normal
        chans[f"friction_force_{n}"] = np.hypot(f[0], f[1])
        chans[f"pad_sinkage_{n}"] = np.maximum(pen, 0.0)
        potential = potential + vrd_potential(theta) + soil_law.stop_energy_j(theta, 0.0, stop) \
            + soil_law.elastic_energy_j(pen, sp)
        power = power + ((normal - soil_law.elastic_force_n(pen, sp)) * (-vel[:, 2])
                         + soil_law.friction_power_w(normal, speed, sp)
                         + soil_law.stop_power_w(theta, thd, 0.0, stop))
        if handles["ratchet"] is not None:
            lock = handles["ratchet"].lock_history(t, i)
            chans[f"ratchet_lock_{n}"] = lock
            potential = potential + soil_law.stop_energy_j(theta, lock, rp.stop)
            power = power + soil_law.ratchet_power_w(theta, thd, lock, rp)
    _, acc = runner.sensor_values(mbs, sens["acc"])
    chans["accel"] = acc @ up
    chans["accel_magnitude"] = np.linalg.norm(acc, axis=1)
    kinetic = strain = 0.0
    for j, (part, ps) in enumerate(sens["parts"]):
        _, pos = runner.sensor_values(mbs, ps["pos"])
        _, vel = runner.sensor_values(mbs, ps["vel"])
        _, om_local = runner.sensor_values(mbs, ps["omega_local"])
        if "handle" in part.extra:
            _, rmat = runner.sensor_values(mbs, ps["rot"])
            _, q = runner.sensor_values(mbs, ps["q"])
            _, q_t = runner.sensor_values(mbs, ps["q_t"])
            # gravity along -z of the energy helper: rotate into a frame with g along -z
            e = flexible_part_energies(part, pos, vel, rmat, om_local, q, q_t, 0.0)
            com = flexible_com(part, pos, rmat, q)
            kinetic = kinetic + e["kinetic"] + payload_kinetic(part, vel, rmat, om_local)
            strain = strain + e["strain"]
            potential = potential + e["strain"] - part.mass_kg * (com @ g_vec)
            power = power + e["damping_power"]
            continue
        jm = part.inertia_local_kg_m2
        kinetic = kinetic + 0.5 * part.mass_kg * np.einsum("ij,ij->i", vel, vel) \
            + 0.5 * np.einsum("ij,jk,ik->i", om_local, jm, om_local)
        potential = potential - part.mass_kg * (pos @ g_vec)
        if j == 0:
            _, rmat = runner.sensor_values(mbs, ps["rot"])
            axis = rmat.reshape(-1, 3, 3)[:, :, 2]
            chans["structure_height"] = pos[:, 2]
            chans["downhill_displacement"] = -(pos[:, 0] - pos[0, 0])
            chans["structure_vertical_velocity"] = vel @ up
            chans["tilt"] = np.arccos(np.clip(axis @ up, -1.0, 1.0))
            chans["slope_tilt"] = np.arccos(np.clip(axis[:, 2], -1.0, 1.0))
            _, omega = runner.sensor_values(mbs, ps["omega"])
            chans["yaw_rate"] = np.einsum("ij,ij->i", omega, axis)
    dissipated = _cumtrapz(power, t)
    total = kinetic + potential + dissipated
    chans["energy_kinetic"] = kinetic
    chans["energy_potential"] = potential
    chans["energy_dissipated"] = dissipated
    chans["energy_error"] = total - total[0]
    if any("handle" in p.extra for p, _ in sens["parts"]):
        chans["energy_strain"] = strain
    return resample(case, t, chans)


def resample(case: sysdef.VrdCase, t: np.ndarray, chans: dict) -> tuple:
    """Channels on the uniform output grid (sensors ran at every solver step, reduced steps
    included); the low-passed channels are filtered on that grid."""
    sim = case.simulation
    n = int(round(t[-1] / sim.output_step_s)) + 1
    grid = np.minimum(np.arange(n) * sim.output_step_s, t[-1])
    keep = np.concatenate([[True], np.diff(t) > 0])  # drop duplicate times (a rejected step)
    t, chans = t[keep], {k: v[keep] for k, v in chans.items()}
    out = {}
    for k, v in chans.items():
        if k.startswith("ratchet_lock"):  # piecewise constant: the value in effect at the sample
            idx = np.clip(np.searchsorted(t, grid, side="right") - 1, 0, len(t) - 1)
            out[k] = v[idx]
        else:
            out[k] = np.interp(grid, t, v)
    cut = case.output.lowpass_hz
    out["accel_lowpass"] = sysdef.gaussian_lowpass(grid, out["accel"], cut)
    for k in list(out):
        if k.startswith("contact_force_") and "lowpass" not in k:
            out[k.replace("contact_force_", "contact_force_lowpass_")] = sysdef.gaussian_lowpass(grid, out[k], cut)
    units = sysdef.SYSTEM.channel_units()
    return grid, {k: out[k] for k in units if k in out}


def flexible_com(part, pos, rmat, q) -> np.ndarray:
    """World centre of mass of an FFRF leg (payload included) per sample."""
    inv = part.extra["handle"].prepared.invariants
    a = rmat.reshape(-1, 3, 3)
    com_local = inv.center_of_mass_m[None, :] + q @ inv.mPhitTPsi.T / inv.mass_kg
    return pos + np.einsum("kij,kj->ki", a, com_local)


def payload_kinetic(part, vel, rmat, om_local) -> np.ndarray:
    """Kinetic energy of the rigid hub payload clamped at the leg's frame interface."""
    pl = part.extra.get("payload")
    if not pl:
        return np.zeros(len(vel))
    a = rmat.reshape(-1, 3, 3)
    v_local = np.einsum("kji,kj->ki", a, vel) + np.cross(om_local, pl["point_m"][None, :])
    return 0.5 * pl["mass_kg"] * np.einsum("ij,ij->i", v_local, v_local) \
        + 0.5 * np.einsum("ij,jk,ik->i", om_local, pl["inertia_kg_m2"], om_local)
