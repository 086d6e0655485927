"""Lander channels and energy balance from stored sensor data (numpy post-processing)."""
from __future__ import annotations

import numpy as np

from flexland.engine.exudyn import runner
from flexland.engine.exudyn.lander_flexible import flexible_part_energies, gauge_axial_force
from flexland.engine.exudyn.lander_footpad import pad_channels
from flexland.engine.exudyn.sea_deck import deck_penetration
from flexland.physics import contact, friction, oleo
from flexland.physics.stability import stability_margin_m
from flexland.systems import rlv_lander as sysdef


def _cumtrapz(y, t):
    return np.concatenate([[0.0], np.cumsum(0.5 * (y[1:] + y[:-1]) * np.diff(t))])


def leg_states(mbs, sens, i: int, extended_length_m: float) -> dict:
    """Stroke, rate, contact penetration and sole velocity of leg i from its sensors."""
    key = f"leg{i}"
    t, dist = runner.sensor_values(mbs, sens[(key, "dist")])
    _, d = runner.sensor_values(mbs, sens[(key, "bdisp")])
    _, vrel = runner.sensor_values(mbs, sens[(key, "bvel")])
    _, cd = runner.sensor_values(mbs, sens[(key, "cdisp")])
    _, cv = runner.sensor_values(mbs, sens[(key, "cvel")])
    length = dist[:, 0]
    # contact displacement = sole - ground point (sole x, y at touchdown, z = 0)
    length_t = np.einsum("ij,ij->i", d, vrel) / length
    return {"t": t, "stroke": extended_length_m - length, "stroke_rate": -length_t,
            "gap": cd[:, 2], "gap_rate": cv[:, 2], "slide_velocity": cv[:, :2],
            "slide_displacement": cd[:, :2], "disp": cd, "vel": cv}


def channels_from_sensors(mbs, case: sysdef.LanderCase, handles, sens):
    bp, gp, fp = case.buffer.params(), case.ground.params(), case.friction.params()
    g = case.touchdown.gravity_m_s2
    chans: dict = {}
    power = 0.0
    deck_power = 0.0
    potential = 0.0
    t = None
    pads_xy = []
    for i, leg in enumerate(handles["legs"]):
        st = leg_states(mbs, sens, i, leg["layout"]["extended_length_m"])
        pads_xy.append(leg["layout"]["sole"][:2] + st["slide_displacement"])
        t = st["t"]
        s, sd = st["stroke"], st["stroke_rate"]
        runner.check_finite(f"stroke_{i + 1}", t, s, case.buffer.air_height_m,
                            "likely cause: the buffer crushed its gas column (stroke beyond H0)")
        if "deck" in handles:  # moving deck: penetration relative to z = h(t) + theta(t) x

            pen, pen_rate = deck_penetration(st["disp"], st["vel"], t, leg["layout"]["sole"][0],
                                             handles["deck"])
        else:
            pen, pen_rate = -st["gap"], -st["gap_rate"]
        normal = contact.impact_force_n(pen, pen_rate, gp)
        speed = np.linalg.norm(st["slide_velocity"], axis=1)
        mu = np.abs(friction.friction_coefficient(speed, fp))
        n = i + 1
        chans[f"strut_force_{n}"] = oleo.buffer_force_n(s, sd, bp)
        chans[f"stroke_{n}"] = s
        chans[f"stroke_rate_{n}"] = sd
        chans[f"ground_force_{n}"] = normal
        chans[f"friction_force_{n}"] = mu * normal
        chans[f"pad_slip_speed_{n}"] = speed
        potential = potential + (oleo.air_spring_energy_j(s, bp) + oleo.end_stop_energy_j(s, bp)
                                 + contact.impact_elastic_energy_j(pen, gp))
        if "deck" in handles:  # work of the moving deck on the pad: N (h' + theta' x)
            x_pad = leg["layout"]["sole"][0] + st["disp"][:, 0]
            deck_power = deck_power + normal * (handles["deck"].heave_rate_m_s(t)
                                                + handles["deck"].pitch_rate_rad_s(t) * x_pad)
        power = power + (oleo.buffer_dissipated_power_w(sd, bp)
                         + (normal - contact.impact_elastic_force_n(pen, gp)) * pen_rate
                         + mu * normal * speed)
    pad_chans, pad_potential, pad_power = pad_channels(mbs, sens, handles)  # compliant/meshed pads
    chans.update(pad_chans)
    potential, power = potential + pad_potential, power + pad_power
    for i, leg in enumerate(handles["legs"]):
        strut = leg["parts"]["strut"]
        if "gauge_row" in strut.extra:  # compression positive, like strut_force
            j = sens["_parts"].index(strut)
            q = runner.sensor_values(mbs, sens[(j, "q")])[1]
            chans[f"strut_gauge_force_{i + 1}"] = -gauge_axial_force(strut.extra, q)
    for key in ("strut_force", "stroke", "ground_force"):
        chans[key] = chans[f"{key}_1"]
    _, acc = runner.sensor_values(mbs, sens["rocket_acc"])
    chans["accel"] = acc[:, 2]
    kinetic, flex_kinetic, strain = 0.0, 0.0, 0.0
    for j, part in enumerate(sens["_parts"]):
        if part.node is None:
            continue
        _, pos = runner.sensor_values(mbs, sens[(j, "pos")])
        _, vel = runner.sensor_values(mbs, sens[(j, "vel")])
        _, om = runner.sensor_values(mbs, sens[(j, "omega")])
        if "handle" in part.extra:  # FFRF part: exact kinetic energy incl. vibration

            hist = [runner.sensor_values(mbs, sens[(j, k)])[1] for k in ("rot", "q", "q_t")]
            e = flexible_part_energies(part, pos, vel, *hist[:1], om, *hist[1:], g)
            flex_kinetic = flex_kinetic + e["kinetic"]
            kinetic = kinetic + e["kinetic"]
            strain = strain + e["strain"]
            potential = potential + e["potential"] + e["strain"]
            power = power + e["damping_power"]
            continue
        jm = part.inertia_local_kg_m2
        kinetic = kinetic + 0.5 * part.mass_kg * np.einsum("ij,ij->i", vel, vel) \
            + 0.5 * np.einsum("ij,jk,ik->i", om, jm, om)
        potential = potential + part.mass_kg * g * pos[:, 2]
        if j == 0:
            rocket_pos, rocket_vel = pos, vel
    _, rmat = runner.sensor_values(mbs, sens["rocket_rot"])
    chans["vehicle_height"] = rocket_pos[:, 2]
    chans["vehicle_vertical_velocity"] = rocket_vel[:, 2]
    chans["vehicle_horizontal_displacement"] = np.linalg.norm(
        rocket_pos[:, :2] - rocket_pos[0, :2], axis=1)
    chans["vehicle_tilt"] = np.arccos(np.clip(rmat[:, 8], -1.0, 1.0))
    pads = np.stack(pads_xy, axis=1)  # (k, 4, 2), legs in order around the footprint
    chans["stability_margin"] = np.array([stability_margin_m(cg, pp)[-1]
                                          for cg, pp in zip(rocket_pos[:, :2], pads)])
    if "deck" in handles:
        potential = potential + sea_potential_j(handles, rocket_pos, rmat)
        chans["deck_heave"] = handles["deck"].heave_m(t)
        chans["deck_pitch"] = handles["deck"].pitch_rad(t)
        chans["vehicle_downwind_displacement"] = (rocket_pos - rocket_pos[0]) @ handles["wind"]["direction"]
        chans.update(handles["events"].flags(t))
        deck_z = handles["deck"].heave_m(t) + handles["deck"].pitch_rad(t) * rocket_pos[:, 0]
        chans["stability_margin_outlook"] = handles["events"].outlook(
            t, rocket_pos[:, :2], pads, chans["stability_margin"],
            float(rocket_pos[-1, 2] - deck_z[-1]))
    dissipated = _cumtrapz(power, t)
    total = kinetic + potential + dissipated
    if "deck" in handles:  # the deck's work enters the system: balance E - W_deck = const
        total = total - _cumtrapz(deck_power, t)
    chans["energy_kinetic"] = kinetic
    chans["energy_potential"] = potential
    chans["energy_dissipated"] = dissipated
    chans["energy_error"] = total - total[0]
    if any("handle" in p.extra for p in sens["_parts"]):
        chans["energy_strain"] = strain
        chans["energy_flexible_kinetic"] = flex_kinetic
    return t, {k: chans[k] for k in sysdef.CHANNEL_UNITS if k in chans}


def sea_potential_j(handles, rocket_pos, rmat) -> np.ndarray:
    """Potential of the constant wind force (at the body CG) and torque: -F.(p - p0) - M.phi,
    phi the small rotation vector of the body relative to touchdown (skew part of R R0^T)."""
    w = handles["wind"]
    r = rmat.reshape(-1, 3, 3)
    rel = r @ r[0].T
    phi = 0.5 * np.stack([rel[:, 2, 1] - rel[:, 1, 2], rel[:, 0, 2] - rel[:, 2, 0],
                          rel[:, 1, 0] - rel[:, 0, 1]], axis=1)
    return -(rocket_pos - rocket_pos[0]) @ w["force_n"] - phi @ w["torque_n_m"]
