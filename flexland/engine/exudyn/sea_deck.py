"""Sea landing of seed 000 §4 for the lander engine: moving-deck contact and crosswind.

The deck (heave h, pitch theta about +y, the axis normal to leg 1's plane: the rocket's tilt
direction in 1-2-1) is z_deck(x, t) = h(t) + theta(t) x: theta > 0 raises the deck under
leg 1, so the tilt relative to the deck at touchdown is pitch_deg + theta (theta < -pitch_deg:
leg 3 touches first). The filters' output is zero-mean Gaussian, so the sign convention does
not change the statistics. Its history comes from the paper's
shaping filters (:func:`flexland.physics.environment.deck_motion`, sampled at
``DECK_DT_S``, so seed and phase alone define it); the barge periods are >= 10 s, so over a
landing of < 1 s the history is smooth and is represented by a low-order polynomial in t
fitted to the samples of the run window (:func:`fit_deck`, residual reported). The contact
law then stays a compiled symbolic user function of t (Horner form in the symbolic t).

Contact (eq 6) per footpad, first order in theta (|theta| ~ 0.03 rad): penetration
g = z_deck(x_pad, t) - z_pad measured vertically, its rate the time derivative
(h' + theta' x + theta x' - z'), i.e. relative to the deck surface; the normal force acts along
the deck normal (-theta, 0, 1); friction (eq 7) opposes the horizontal slip velocity, which
is the slip relative to the deck (heave and pitch move a deck point vertically only, to first
order). Pure numpy except :func:`deck_contact_force_vector` with ``xp=SYM``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from flexland.engine.exudyn.lander_forces import add_sole_force
from flexland.physics import contact, friction
from flexland.physics.environment import deck_motion, wind_load

DECK_DT_S = 0.02          # deck history sampling: 1/300 of the shortest barge period (~10 s)
DECK_WARMUP_S = 600.0     # filter warm-up before the stationary history starts
FIT_MARGIN_S = 0.1        # the fit window extends past the end time (adaptive steps)
MAX_PHASE_S = 3600.0      # touchdown instants 0..1 h into the stationary history
MAX_WINDOW_S = 5.0        # the polynomial represents at most 5 s of deck motion
# Always generate the same history length: environment.deck_motion draws its noise as one
# (2, n) array, so the pitch noise (row 2) would change with the duration asked for.
DECK_HISTORY_S = MAX_PHASE_S + MAX_WINDOW_S + FIT_MARGIN_S + 1.0
SPEED_EPS_M_S = 1e-9      # as lander_forces: guards 0/0 in the friction direction


@dataclass(frozen=True)
class DeckFit:
    """h(t) - h(0) and theta(t) on t in [0, window_s] as polynomials (coefficients low to
    high order, t in s). ``residual_*``: RMS of (fit - history) over the window's samples,
    ``max_residual_*`` the largest deviation.

    The residual is not fitting error in the usual sense: eq 12's heave filter falls off only
    as 0.354/w^2, so unit white noise leaves a millimetre-level rough part (components above
    ~10 rad/s) that no smooth curve follows: with the default degree 8 over 1 s the RMS
    residual is 0.06 % of the 1.70 m heave RMS (median; 90th percentile 0.10 %, max 0.13 %
    over 125 windows), the pitch residual ~1e-5 of its RMS (its filter falls as w^-3)."""

    heave_coeffs: tuple
    pitch_coeffs: tuple
    window_s: float
    residual_heave_m: float
    residual_pitch_rad: float
    heave_rms_m: float       # RMS of the whole generated history (scale of the residual)
    pitch_rms_rad: float
    max_residual_heave_m: float = float("nan")
    max_residual_pitch_rad: float = float("nan")

    def heave_m(self, t):
        return poly_value(self.heave_coeffs, t)

    def pitch_rad(self, t):
        return poly_value(self.pitch_coeffs, t)

    def heave_rate_m_s(self, t):
        return poly_value(poly_derivative(self.heave_coeffs), t)

    def pitch_rate_rad_s(self, t):
        return poly_value(poly_derivative(self.pitch_coeffs), t)

    def relative_residual(self) -> float:
        return max(self.residual_heave_m / self.heave_rms_m,
                   self.residual_pitch_rad / self.pitch_rms_rad)


def poly_value(coeffs, t):
    """Horner evaluation; works on floats, numpy arrays and exudyn symbolic reals."""
    out = 0.0 * t + coeffs[-1]
    for c in reversed(coeffs[:-1]):
        out = out * t + c
    return out


def poly_derivative(coeffs) -> tuple:
    d = tuple(k * c for k, c in enumerate(coeffs))[1:]
    return d if d else (0.0,)


def fit_deck(sea, duration_s: float) -> DeckFit:
    """Generate the deck history of ``sea`` (rlv_lander.Sea) and fit the run window
    [deck_phase_s, deck_phase_s + duration_s + FIT_MARGIN_S]."""
    window = duration_s + FIT_MARGIN_S
    if sea.deck_phase_s > MAX_PHASE_S or duration_s > MAX_WINDOW_S:
        raise ValueError(f"deck window {sea.deck_phase_s} + {duration_s} s beyond the history")
    t, heave, pitch = deck_motion(DECK_HISTORY_S, DECK_DT_S, sea.deck_seed, DECK_WARMUP_S)
    # the fit also covers FIT_MARGIN_S before touchdown, so h'(0) is not an end-point value
    i0 = max(int(np.floor((sea.deck_phase_s - FIT_MARGIN_S) / DECK_DT_S)), 0)
    i1 = int(np.ceil((sea.deck_phase_s + window) / DECK_DT_S)) + 1
    tw = t[i0:i1] - sea.deck_phase_s
    out = {}
    for name, hist, scale in (("heave", heave, sea.deck_heave_scale),
                              ("pitch", pitch, sea.deck_pitch_scale)):
        y = scale * hist[i0:i1]
        deg = min(sea.fit_degree, tw.size - 1)
        c = np.polynomial.polynomial.polyfit(tw, y, deg)
        dev = np.polynomial.polynomial.polyval(tw, c) - y
        out[name] = (c, float(np.sqrt(np.mean(dev**2))),
                     float(np.sqrt(np.mean(hist**2))) * max(scale, 1e-300),
                     float(np.max(np.abs(dev))))
    ch, res_h, rms_h, max_h = out["heave"]
    ch = ch.copy()
    ch[0] = 0.0  # heave relative to touchdown: the deck passes z = theta x at t = 0
    if ch.size < 2:
        ch = np.append(ch, 0.0)
    ch[1] += sea.heave_velocity_m_s
    cp, res_p, rms_p, max_p = out["pitch"]
    return DeckFit(tuple(float(v) for v in ch), tuple(float(v) for v in cp), window,
                   res_h, res_p, rms_h, rms_p, max_h, max_p)


def deck_contact_force_vector(disp, vel, t, x0_m: float, deck: DeckFit,
                              gp: contact.ContactParams, fp: friction.FrictionParams, xp=np):
    """CartesianSpringDamper force (acts as -f on the footpad marker) of one footpad on the
    moving deck. ``disp``/``vel``: sole relative to its ground point (x0_m, y0, 0), world axes."""
    x = x0_m + disp[0]
    theta = poly_value(deck.pitch_coeffs, t)
    z_deck = poly_value(deck.heave_coeffs, t) + theta * x
    z_deck_t = (poly_value(poly_derivative(deck.heave_coeffs), t)
                + poly_value(poly_derivative(deck.pitch_coeffs), t) * x + theta * vel[0])
    normal = contact.impact_force_n(z_deck - disp[2], z_deck_t - vel[2], gp, xp)
    speed = xp.sqrt(vel[0] * vel[0] + vel[1] * vel[1] + SPEED_EPS_M_S**2)
    mu_signed = friction.friction_coefficient(speed, fp, xp)  # = -mu(speed)
    scale = -mu_signed * normal / speed
    return [scale * vel[0] + theta * normal, scale * vel[1], -normal]


def deck_penetration(disp, vel, t, x0_m: float, deck: DeckFit):
    """Numpy post-processing: (penetration, rate) histories of one pad (arrays over t)."""
    x = x0_m + disp[:, 0]
    theta = deck.pitch_rad(t)
    pen = deck.heave_m(t) + theta * x - disp[:, 2]
    rate = deck.heave_rate_m_s(t) + deck.pitch_rate_rad_s(t) * x + theta * vel[:, 0] - vel[:, 2]
    return pen, rate


def wind_vectors(sea) -> tuple[np.ndarray, np.ndarray]:
    """Constant crosswind force [N] at the body CG and moment [N m] (eq 18): horizontal force
    along the wind azimuth; moment about the horizontal axis e_z x e_wind (positive tilts
    the nose downwind)."""
    f, m = wind_load(sea.wind_params())
    az = np.radians(sea.wind_direction_deg)
    e_w = np.array([np.cos(az), np.sin(az), 0.0])
    return f * e_w, m * np.cross([0.0, 0.0, 1.0], e_w)


def add_deck_contact(mbs, ground_body, sole_point_m, marker_pad, deck: DeckFit,
                     gp, fp, path: str, keep: list):
    """As lander_forces.add_ground_contact, on the moving deck."""

    x0 = float(sole_point_m[0])
    return add_sole_force(
        mbs, ground_body, sole_point_m, marker_pad,
        lambda d, v, t, xp: deck_contact_force_vector(d, v, t, x0, deck, gp, fp, xp), path, keep)


def add_wind(mbs, rocket_body: int, sea) -> dict:
    """LoadForceVector at the body CG + LoadTorqueVector; returns the vectors (energy)."""
    import exudyn.itemInterface as eii

    force, torque = wind_vectors(sea)
    marker = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=rocket_body, localPosition=[0.0] * 3))
    mbs.AddLoad(eii.LoadForceVector(markerNumber=marker, loadVector=list(force),
                                    bodyFixed=False))
    mbs.AddLoad(eii.LoadTorqueVector(markerNumber=marker, loadVector=list(torque),
                                     bodyFixed=False))
    az = np.radians(sea.wind_direction_deg)
    return {"force_n": force, "torque_n_m": torque,
            "direction": np.array([np.cos(az), np.sin(az), 0.0])}
