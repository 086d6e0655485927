"""Response surfaces recover known polynomials exactly; hold-out error and figure."""
import numpy as np
import pytest

from flexland.errors import UserInputError
from flexland.study.response_surface import exponents, fit_surface, plot_surface


def test_term_counts():
    assert len(exponents("nsf", 2)) == 7 and len(exponents("nsf", 3)) == 10
    assert len(exponents("quadratic", 2)) == 6 and len(exponents("cubic", 2)) == 10
    assert (1, 1) in exponents("quadratic", 2) and (1, 1) not in exponents("nsf", 2)


def test_nsf_recovers_seed004_form_exactly():
    # seed 004 eq 22 shape: F = A·[W, W², W³] + B·[v, v², v³] + C (W in t, v in m/s)
    A, B, C = (42.77, -6.846, 0.2634), (0.3938, 4.281, 0.07878), 118.93
    W, V = np.meshgrid(np.linspace(5.0, 7.5, 6), np.linspace(1.5, 3.5, 5), indexing="ij")
    x = np.column_stack([W.ravel(), V.ravel()])
    y = C + sum(A[p] * x[:, 0] ** (p + 1) + B[p] * x[:, 1] ** (p + 1) for p in range(3))
    fit = fit_surface(x, y, "nsf", ("W", "v"), "F")
    pc = fit.physical_coefficients()
    assert fit.r2 == pytest.approx(1.0, abs=1e-12)
    assert fit.cv_rmse < 1e-8 * np.abs(y).max()
    assert pc[(0, 0)] == pytest.approx(C, rel=1e-8)
    for p in range(3):
        assert pc[(p + 1, 0)] == pytest.approx(A[p], rel=1e-8)
        assert pc[(0, p + 1)] == pytest.approx(B[p], rel=1e-8)


def test_full_cubic_recovers_cross_terms_and_nsf_cannot():
    rng = np.random.default_rng(1)
    x = np.column_stack([rng.uniform(0.05, 0.7, 60), rng.uniform(0.05, 0.4, 60)])  # seed 002 μ1, μ2
    y = 0.3 - 1.2 * x[:, 0] + 2.0 * x[:, 0] * x[:, 1] + 0.7 * x[:, 0] ** 2 * x[:, 1] - 0.4 * x[:, 1] ** 3
    full = fit_surface(x, y, "cubic", ("mu1", "mu2"), "roll")
    pc = full.physical_coefficients()
    assert full.r2 == pytest.approx(1.0, abs=1e-12)
    assert pc[(1, 1)] == pytest.approx(2.0, rel=1e-7) and pc[(2, 1)] == pytest.approx(0.7, rel=1e-7)
    assert abs(pc.get((1, 2), 0.0)) < 1e-7
    assert fit_surface(x, y, "nsf", ("mu1", "mu2"), "roll").r2 < 0.9999   # no cross terms
    quad = fit_surface(x, y, "quadratic", ("mu1", "mu2"), "roll")
    assert quad.r2 < 1 - 1e-9 and quad.cv_rmse > full.cv_rmse


def test_noisy_fit_r2_and_holdout_then_figure(tmp_path):
    rng = np.random.default_rng(2)
    x = rng.uniform(-1, 1, (50, 2))
    y = 1 + x[:, 0] ** 3 - x[:, 1] + rng.normal(0, 0.05, 50)
    fit = fit_surface(x, y, "nsf", ("a", "b"), "y")
    assert 0.98 < fit.r2 < 1.0 and fit.folds == 5
    assert 0.03 < fit.cv_rmse < 0.1 and fit.cv_rmse > fit.rmse   # held out is worse than in-sample
    plot_surface(fit, x, y, tmp_path / "s.png")
    assert (tmp_path / "s.png").stat().st_size > 10_000


def test_too_few_samples_is_a_clear_error():
    with pytest.raises(UserInputError, match="needs >= 7"):
        fit_surface(np.random.default_rng(0).random((5, 2)), np.arange(5.0), "nsf")
