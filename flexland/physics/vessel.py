"""Transport-vessel motion of seed 002 (sea launch, prelaunch phase): eqs 1-5, the Table-1
driving modes and the path-difference theory of Sec. 3.3 (eqs 6-12).

Kept apart from :mod:`flexland.physics.environment` (seed 000's deck filters and wind) so
the two seeds' environments do not share a module.

Frames. World: x along the ship (bow), y to port, z up; the vessel's rotation centre O (its
"instantaneous centre", Sec. 3.3) at the origin, moving only with heave z_h(t). Launcher
frame L: fixed to the vessel, origin O, axes ``R(t) = Ry(beta) Rx(alpha)`` (ship Tait-Bryan
z-y-x with zero yaw: roll alpha about x, pitch beta about y). The launcher axis is the line
through O along the L z-axis (the paper: the launch cylinder's axis passes through the
vessel's centre).

Eqs 2-5 (linear roll, pitch, heave) give the damped free part plus the forced part
``theta = theta0 e^{-mu t} cos(w_r t) + alpha0 / (1 - (T_theta/tau_b)^2) cos(w_b t + eps)``;
Table 1 is the steady forced part alone: ``alpha = A_r sin(2 pi t/T + phi_r)``,
``beta = A_p sin(2 pi t/T + phi_p)``, A_r = 2.6 deg, A_p = 1.1 deg, T = 7 s and
(phi_r, phi_p) = (pi/2, pi/2), (pi/4, pi/2), (0, pi/2) for modes 1-3. Table 1 prints the
expressions as *velocities* with a factor T/(2 pi) [s], which is dimensionally inconsistent
and contradicts Sec. 3.3 (alpha_max = 2.6 deg, and eq 12 uses 2.6 deg sin(2 pi t/T)); they
are read as the angles. A smooth amplitude ramp ``r(t)`` (cubic STEP over ``ramp_time_s``)
lets a vehicle at rest join the motion without an impulsive start (the paper discards its
start-up transient instead).

Path-difference theory (eqs 6-7): a point at distance l on the launcher axis projects on the
horizontal plane at ``(b, a) = c (sin theta, cos theta)`` with ``tan theta = tan(beta)/tan(alpha)``
and ``c = l (1 + (cos theta / tan alpha)^2)^(-1/2)`` (alpha, beta the projection angles of the
axis in the yz and xz planes; the printed "cot" in eqs 6 and 12 is read as arctan, the angle
whose tangent is b/a). In mode 1 (phases equal) the path is a straight segment (zero area);
a phase difference opens it into an ellipse of area pi l^2 tan(A_r) tan(A_p) sin(dphi) (to
leading order). The launcher frame's own angular velocity about its axis is
``w_z = -beta' sin(alpha)`` (exact for ``Ry Rx``); over a closed cycle its integral is minus
the solid angle the axis encloses, ~ area / l^2 (:func:`twist_per_cycle`). A vehicle with no
torque about its axis keeps its spin zero, so relative to the launcher it rolls by that
solid angle per cycle: the drift the frictional adapters and pad can only hold back.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from flexland.physics.mathops import clip01

TABLE1_PHASES_RAD = {1: (math.pi / 2, math.pi / 2), 2: (math.pi / 4, math.pi / 2),
                     3: (0.0, math.pi / 2)}  # mode -> (roll phase, pitch phase), Table 1


@dataclass(frozen=True)
class VesselMotion:
    """Harmonic roll, pitch (and heave) of the vessel about O, with a start-up ramp."""

    roll_amplitude_rad: float
    pitch_amplitude_rad: float
    period_s: float
    roll_phase_rad: float = 0.0
    pitch_phase_rad: float = 0.0
    ramp_time_s: float = 0.0
    heave_amplitude_m: float = 0.0
    heave_phase_rad: float = 0.0

    @property
    def omega_rad_s(self) -> float:
        return 2.0 * math.pi / self.period_s

    # -- ramp ---------------------------------------------------------------------------
    def ramp(self, t, xp=np):
        """(r, r'): cubic STEP from 0 at t = 0 to 1 at ramp_time_s (1, 0 without a ramp)."""
        if self.ramp_time_s <= 0.0:           # a parameter, not a state: no branch on values
            return 1.0 + 0.0 * t, 0.0 * t
        u = clip01(t / self.ramp_time_s, xp)
        return u * u * (3.0 - 2.0 * u), 6.0 * u * (1.0 - u) / self.ramp_time_s

    def _harmonic(self, t, amplitude, phase, xp):
        r, r_t = self.ramp(t, xp)
        w = self.omega_rad_s
        s, c = xp.sin(w * t + phase), xp.cos(w * t + phase)
        return amplitude * r * s, amplitude * (r_t * s + r * w * c)

    def angles(self, t, xp=np):
        """(alpha, beta, alpha', beta') [rad, rad/s] at time t."""
        a, a_t = self._harmonic(t, self.roll_amplitude_rad, self.roll_phase_rad, xp)
        b, b_t = self._harmonic(t, self.pitch_amplitude_rad, self.pitch_phase_rad, xp)
        return a, b, a_t, b_t

    def heave(self, t, xp=np):
        """(z_h, z_h') [m, m/s]: vertical position and velocity of O."""
        return self._harmonic(t, self.heave_amplitude_m, self.heave_phase_rad, xp)

    def pose(self, t, xp=np):
        """(R, omega, origin, origin_velocity) of the launcher frame at t; R as nested lists
        (world = R @ local + origin), omega the world angular velocity. Works with numpy
        scalars and exudyn symbolic reals alike."""
        a, b, a_t, b_t = self.angles(t, xp)
        sa, ca, sb, cb = xp.sin(a), xp.cos(a), xp.sin(b), xp.cos(b)
        rot = [[cb, sb * sa, sb * ca],
               [0.0 * a, ca, -sa],
               [-sb, cb * sa, cb * ca]]
        omega = [a_t * cb, b_t, -a_t * sb]
        z, z_t = self.heave(t, xp)
        return rot, omega, [0.0 * z, 0.0 * z, z], [0.0 * z_t, 0.0 * z_t, z_t]


def table1_motion(mode: int, period_s: float = 7.0, roll_amplitude_deg: float = 2.6,
                  pitch_amplitude_deg: float = 1.1, ramp_time_s: float = 0.0) -> VesselMotion:
    phi_r, phi_p = TABLE1_PHASES_RAD[mode]
    return VesselMotion(math.radians(roll_amplitude_deg), math.radians(pitch_amplitude_deg),
                        period_s, phi_r, phi_p, ramp_time_s)


def rotation_matrix(motion: VesselMotion, t) -> np.ndarray:
    """R(t) as numpy arrays: shape (3, 3) for scalar t, (n, 3, 3) for an array of times."""
    rot = motion.pose(np.asarray(t, float))[0]
    m = np.array([[np.broadcast_to(np.asarray(e, float), np.shape(t)) for e in row]
                  for row in rot])
    return np.moveaxis(m, (0, 1), (-2, -1))


def body_axis_rate(motion: VesselMotion, t):
    """Launcher's angular velocity about its own axis (L z-component) [rad/s]:
    R^T omega = (alpha', beta' cos alpha, -beta' sin alpha)."""
    a, _, _, b_t = motion.angles(t)
    return -b_t * np.sin(a)


def twist_per_cycle(motion: VesselMotion, n: int = 20001) -> float:
    """Integral of the launcher's axial rate over one steady cycle (no ramp) [rad]: minus the
    solid angle enclosed by the axis; the relative roll per cycle of a torque-free vehicle is
    its negative."""
    steady = VesselMotion(motion.roll_amplitude_rad, motion.pitch_amplitude_rad,
                          motion.period_s, motion.roll_phase_rad, motion.pitch_phase_rad, 0.0)
    t = np.linspace(0.0, motion.period_s, n)
    return float(np.trapezoid(body_axis_rate(steady, t), t))


def torque_free_drift_rate(motion: VesselMotion) -> float:
    """Mean roll rate [rad/s] of a vehicle that feels no torque about its own axis, relative
    to the launcher: -twist_per_cycle / T. Small-angle form (A_r A_p w / 2) sin(phi_r - phi_p):
    0 in mode 1, -A_r A_p w / 2 (= -0.0224 deg/s for Table 1) in mode 3."""
    return -twist_per_cycle(motion) / motion.period_s


# --- Sec. 3.3: path-difference theory --------------------------------------------------
def axis_point_path(motion: VesselMotion, t, length_m: float):
    """Horizontal (x, y) of the launcher-axis point at ``length_m`` from O: exact rigid
    rotation, ``R e_z l``."""
    a, b, _, _ = motion.angles(np.asarray(t, float))
    return length_m * np.cos(a) * np.sin(b), -length_m * np.sin(a)


def paper_projection_path(alpha, beta, length_m: float):
    """Eqs 6-7 as written (projection angles alpha (yz plane) and beta (xz plane)): the
    horizontal point (b, a) at distance c from the axis foot; quadrant from the signs."""
    ta, tb = np.tan(alpha), np.tan(beta)
    theta = np.arctan2(np.abs(tb), np.abs(ta))           # tan theta = b / a
    c = length_m / np.sqrt(1.0 + 1.0 / (ta * ta + tb * tb + 1e-300))
    # eq 7, c = l (1 + (cos theta / tan alpha)^2)^-1/2, rewritten so tan alpha = 0 is finite:
    # cos theta / tan alpha = 1 / sqrt(ta^2 + tb^2)
    # signs of this module's frames: a roll alpha > 0 about x tilts the axis towards -y
    return np.sign(tb) * c * np.sin(theta), -np.sign(ta) * c * np.cos(theta)


def eq7_c(alpha, beta, length_m: float):
    """Eq 7 literally: c = l (1 + (cos theta / tan alpha)^2)^(-1/2), theta = atan(tan b / tan a)."""
    theta = np.arctan(np.tan(beta) / np.tan(alpha))
    return length_m * (1.0 + (np.cos(theta) / np.tan(alpha)) ** 2) ** -0.5


def enclosed_area(x, y) -> float:
    """Signed area of a closed planar path (shoelace; counter-clockwise positive)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


# --- eqs 1-5: linear single-DOF response --------------------------------------------------
@dataclass(frozen=True)
class LinearMotionDOF:
    """Eq 2 / eq 4: I theta'' + n theta' + K theta = M_b, K = Delta g GM (roll), Delta g GM_L
    (pitch) or rho g A_w (heave, with I the heaving mass)."""

    inertia: float
    damping: float
    restoring: float

    @property
    def natural_period_s(self) -> float:
        return 2.0 * math.pi / math.sqrt(self.restoring / self.inertia)

    @property
    def decay_1_s(self) -> float:
        """mu = n / (2 I)."""
        return self.damping / (2.0 * self.inertia)

    def residual(self, theta, theta_t, theta_tt, forcing):
        return self.inertia * theta_tt + self.damping * theta_t + self.restoring * theta - forcing


def linear_response(t, theta0: float, dof: LinearMotionDOF, wave_amplitude: float,
                    wave_period_s: float, phase_rad: float):
    """Eq 3 (roll) / eq 5 (pitch, heave): damped free part + forced part in a regular wave of
    maximum wave slope ``wave_amplitude`` (alpha_0; the forcing is M_b = K alpha_0
    cos(w_b t + eps)). Exact for n = 0; for n > 0 the forced amplitude of eq 3 omits the
    damping (a light-damping approximation, as the paper states it)."""
    mu = dof.decay_1_s
    wx = 2.0 * math.pi / dof.natural_period_s
    wr = math.sqrt(max(wx * wx - mu * mu, 0.0))
    wb = 2.0 * math.pi / wave_period_s
    amp = wave_amplitude / (1.0 - (dof.natural_period_s / wave_period_s) ** 2)
    return theta0 * np.exp(-mu * t) * np.cos(wr * t) + amp * np.cos(wb * t + phase_rad)
