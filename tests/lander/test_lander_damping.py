"""Per-mode modal damping of the flexible lander parts (leg.damping_scheme)."""
from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla

from flexland.case import load_case
from flexland.errors import UserInputError
from flexland.physics.modal_damping import adams_default_ratio, damping_ratios


def test_adams_default_bands():
    f = np.array([10.0, 99.9, 100.0, 999.0, 1000.0, 5000.0])
    assert np.allclose(adams_default_ratio(f), [0.01, 0.01, 0.10, 0.10, 1.0, 1.0])
    assert np.allclose(damping_ratios("constant", f, 0.03), 0.03)
    with pytest.raises(ValueError):
        damping_ratios("per_mode", f, per_mode=[0.1, 0.2])


def test_per_mode_list_must_match_the_mode_count(repo):
    with pytest.raises(UserInputError, match="leg.damping_ratios"):
        load_case(repo / "cases" / "rlv_all_legs.toml",
                  ["leg.damping_scheme=per_mode", "leg.n_modes=2", "leg.damping_ratios=[0.01, 0.02]"])


@pytest.mark.parametrize("scheme", ["adams_default", "per_mode"])
def test_damping_matrix_gives_each_mode_its_ratio(repo, coarse_parts, scheme):
    """The damping matrix the FFRF body carries is diagonal in the part's free-free elastic modes
    (their modal parts) with 2 zeta_k omega_k, zeta_k the scheme's value at the k-th free-free
    frequency (ffrfconv: the frame-fixed modes made the dissipation depend on the frame
    placement); the reduced free-free frequencies match the full FE model's (computed
    independently)."""
    from flexland.engine.exudyn.lander_flexible import prepared_leg_body

    n = 4
    ratios = [0.005 * (k + 1) for k in range(n + 6)]
    over = coarse_parts + [f"leg.n_modes={n}", "leg.reduction_modes=8",
                           f"leg.damping_scheme={scheme}", f"leg.damping_ratios={ratios}"
                           if scheme == "per_mode" else "leg.damping_ratios=[]"]
    case = load_case(repo / "cases" / "rlv_all_legs.toml", over)
    data = prepared_leg_body(case, "aux_beam_part", 2.96621)
    prep, damp = data["prepared"], data["damping"]
    f_ff = np.array(damp["free_free_frequencies_hz"])
    want = adams_default_ratio(f_ff) if scheme == "adams_default" else np.array(ratios)
    assert np.allclose(damp["ratios"], want)
    if scheme == "adams_default":  # the parts' modes straddle the bands: the scheme is not flat
        assert len(set(np.round(want, 3))) >= 2
    k_r = prep.invariants.stiffness_reduced
    m = k_r.shape[0]
    k_ext = np.zeros((6 + m, 6 + m))
    k_ext[6:, 6:] = k_r
    lam, x = sla.eigh(k_ext, data["energy_operator"][:6 + m, :6 + m])
    phi = x[6:, 6:]  # modal parts of the elastic free-free modes
    lam = lam[6:]
    modal_d = phi.T @ prep.damping_reduced @ phi
    omega = np.sqrt(lam)
    assert np.allclose(omega / (2 * np.pi), f_ff, rtol=1e-6)
    assert np.allclose(np.diag(modal_d), 2 * want * omega, rtol=1e-6)
    assert np.abs(modal_d - np.diag(np.diag(modal_d))).max() < 1e-8 * np.abs(modal_d).max()
    # a single mode's free decay: x'' + 2 zeta w x' + w^2 x = 0 decays as exp(-zeta w t)
    k = 0
    c, w = modal_d[k, k], omega[k]
    decay = 0.5 * c  # per unit modal mass
    assert decay == pytest.approx(want[k] * w, rel=1e-6)
    # free-free frequencies of the reduced body vs the full FE model of the same part
    from flexland.engine.exudyn.lander_flexible import leg_part
    from flexland.fem.cache import build_reduced_body

    ref = build_reduced_body(leg_part(case, "aux_beam_part", 2.96621), n_modes=8, n_free_free=2)
    assert np.allclose(f_ff[:2], ref.free_free_frequencies_hz[:2], rtol=0.02), (
        f_ff[:2], ref.free_free_frequencies_hz[:2])
