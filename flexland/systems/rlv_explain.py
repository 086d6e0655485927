"""Seed-000 lander: the "why" of a rigid-vs-flexible comparison, from the two runs' time
histories (issue 14 item 6). Pure numpy over Result channels; the compare report shows
the lines under "Why" (SystemSpec.explain)."""
from __future__ import annotations

import numpy as np

G0 = 9.80665
STUDY = "cases/studies/results/rlv_verdict/verdict.md"


def _peak(res, ch):
    k = int(np.argmax(res[ch]))
    return float(res[ch][k]), float(res.time_s[k])


def _stick_ms(case, res, t_end: float, leg: int = 1) -> float:
    """Time pad ``leg`` sticks in the impact window (1 ms, t_end]."""
    t = res.time_s
    vs = case.friction.static_transition_velocity_m_s
    stuck = ((res[f"pad_slip_speed_{leg}"] < vs) & (res[f"ground_force_{leg}"] > 0)
             & (t > 1e-3) & (t <= t_end))
    return float(np.count_nonzero(stuck) * np.median(np.diff(t)) * 1e3)


def _rise_ms(res, ch) -> float:
    """Time from touchdown to half the peak (onset)."""
    y = res[ch]
    return float(res.time_s[int(np.argmax(y >= 0.5 * np.max(y)))] * 1e3)


def explain_comparison(case, results: dict) -> list[str]:
    if "rigid" not in results or "flexible" not in results:
        return []
    r, f = results["rigid"], results["flexible"]
    lines = []
    words = {True: "lowers", False: "raises"}
    for ch, label, scale, unit in (("accel", "peak body acceleration", 1 / G0, "g"),
                                   ("strut_force_1", "peak leg-1 strut load", 1e-3, "kN")):
        (pr, tr), (pf, tf) = _peak(r, ch), _peak(f, ch)
        lines.append(f"- Flexibility {words[pf < pr]} the {label} by {abs(pf / pr - 1) * 100:.1f} % "
                     f"({pr * scale:.3g} {unit} rigid at {tr * 1e3:.1f} ms, {pf * scale:.3g} {unit} "
                     f"flexible at {tf * 1e3:.1f} ms after touchdown).")
    (sr, _), (sf, _) = _peak(r, "stroke_1"), _peak(f, "stroke_1")
    lines.append(f"- Leg-1 stroke: {sr * 1e3:.1f} mm rigid, {sf * 1e3:.1f} mm flexible "
                 f"({(sf / sr - 1) * 100:+.1f} %): the buffers absorb the same energy either way.")
    t_acc = _peak(f, "accel")[1]
    k_acc = int(np.argmax(f.time_s >= t_acc))
    e0 = 0.5 * case.vehicle.total_mass_kg * case.touchdown.vertical_velocity_m_s ** 2
    rise_r, rise_f = _rise_ms(r, "accel"), _rise_ms(f, "accel")
    text = (f"- Series compliance: at the flexible acceleration peak the legs hold "
            f"{f['energy_strain'][k_acc]:.0f} J of elastic strain energy "
            f"({f['energy_strain'][k_acc] / e0 * 100:.1f} % of the {e0 / 1e3:.1f} kJ impact "
            f"energy; at most {np.max(f['energy_strain']):.0f} J); acceleration onset (time to "
            f"half peak) {rise_r:.1f} ms rigid vs {rise_f:.1f} ms flexible")
    if rise_f > rise_r + 0.2:
        text += (": struts and auxiliary beams deform in series with the buffer, so the load "
                 "builds up over the legs' elastic travel instead of the ground contact's.")
    else:
        text += " (the onset is set by the touchdown sequence here, not by the legs)."
    lines.append(text)
    window = 3.0 * max(_peak(r, "accel")[1], t_acc)
    st_r, st_f = _stick_ms(case, r, window), _stick_ms(case, f, window)
    text = (f"- Footpad stick-slip: in the impact window 1-{window * 1e3:.0f} ms pad 1 sticks (slip "
            f"speed < {case.friction.static_transition_velocity_m_s * 1e3:g} mm/s) for "
            f"{st_r:.1f} ms rigid and {st_f:.1f} ms flexible")
    if max(st_r, st_f) > 0.5:
        text += (". A sticking pad turns the leg into a rigid triangle (pad pinned, aux beam as "
                 "a tie), which raises the strut load per unit vertical load.")
    else:
        text += ": the pads keep sliding, stick-slip is not what separates the models here."
    lines.append(text)
    scheme = case.leg.damping_scheme
    lines.append(
        f"- Modal damping (here leg.damping_scheme = '{scheme}') sets how far the flexible peaks "
        "move from the rigid ones (less damping of the legs' modes: larger flexible peaks); "
        "the variants (constant 2 % and 10 % on every mode, the Adams default, Adams "
        "friction transition velocities, a low pad friction, quasi-rigid parts E x 1000, which "
        "reproduce the rigid peaks in the 200 Hz band), their numbers and time "
        f"histories: {STUDY} (python cases/studies/rlv_verdict.py).")
    return lines
