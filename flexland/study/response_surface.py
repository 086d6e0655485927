"""Polynomial response surfaces over study inputs, with R², k-fold hold-out error and a figure.

Forms (``d`` input variables):

- ``"nsf"`` — seed 004's nonlinear surface fit: a constant plus a cubic in each variable,
  no cross terms: ``y = C + Σ_i (a_i x_i + b_i x_i² + c_i x_i³)`` (1 + 3d terms);
- ``"quadratic"`` / ``"cubic"`` — full polynomials with all cross terms up to total degree 2 / 3
  (the response surface over two friction coefficients of seed 002).

Fitting is least squares in centred, scaled variables ``u = (x − c) / h`` (well conditioned
even for x ≈ 1300 kg); :meth:`SurfaceFit.physical_coefficients` expands back to monomials of
the physical inputs.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass
from math import comb

import numpy as np

from flexland.errors import UserInputError

FORMS = ("nsf", "quadratic", "cubic")


def exponents(form: str, d: int) -> list[tuple[int, ...]]:
    """The monomials of ``form`` in ``d`` variables, as exponent tuples (constant first)."""
    if form not in FORMS:
        raise UserInputError(f"surface form {form!r}: expected one of {', '.join(FORMS)}")
    if form == "nsf":
        out = [(0,) * d]
        for i in range(d):
            for p in (1, 2, 3):
                e = [0] * d
                e[i] = p
                out.append(tuple(e))
        return out
    deg = 2 if form == "quadratic" else 3
    out = [e for total in range(deg + 1)
           for e in itertools.product(range(total + 1), repeat=d) if sum(e) == total]
    return sorted(set(out), key=lambda e: (sum(e), tuple(-x for x in e)))


def _design_matrix(u: np.ndarray, exps) -> np.ndarray:
    return np.column_stack([np.prod(u ** np.array(e), axis=1) for e in exps])


@dataclass
class SurfaceFit:
    form: str
    keys: tuple[str, ...]
    response: str
    exps: list
    center: np.ndarray
    scale: np.ndarray
    coef: np.ndarray          # on the scaled variables
    n: int
    r2: float
    rmse: float
    cv_rmse: float            # k-fold hold-out root-mean-square error (nan if too few samples)
    cv_r2: float              # 1 - PRESS / TSS over the held-out predictions
    folds: int

    def predict(self, x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, float)
        u = ((x[:, None] if x.ndim == 1 else x) - self.center) / self.scale
        return _design_matrix(u, self.exps) @ self.coef

    def physical_coefficients(self) -> dict[tuple[int, ...], float]:
        """Coefficients of the monomials of the unscaled inputs (expanded binomially)."""
        out: dict[tuple[int, ...], float] = {}
        for e, a in zip(self.exps, self.coef):
            per_var = []
            for i, p in enumerate(e):  # ((x - c)/h)^p = h^-p Σ_k C(p,k) x^k (-c)^(p-k)
                per_var.append([(k, comb(p, k) * (-self.center[i]) ** (p - k) / self.scale[i] ** p)
                                for k in range(p + 1)])
            for combo in itertools.product(*per_var):
                key = tuple(k for k, _ in combo)
                out[key] = out.get(key, 0.0) + a * float(np.prod([c for _, c in combo]))
        return out

    def equation(self, digits: int = 5) -> str:
        names = [k.split(".")[-1] for k in self.keys]
        if len(set(names)) < len(names):     # e.g. pad.dynamic_coefficient, adapters.dynamic_...
            names = list(self.keys)
        terms = []
        for e, a in sorted(self.physical_coefficients().items(), key=lambda t: (sum(t[0]), t[0])):
            mono = "·".join(f"{n}^{p}" if p > 1 else n for n, p in zip(names, e) if p)
            terms.append(f"{a:+.{digits}g}" + (f"·{mono}" if mono else ""))
        return f"{self.response} = " + " ".join(terms)

    def summary(self) -> dict:
        return {"form": self.form, "keys": list(self.keys), "response": self.response,
                "n_samples": self.n, "n_terms": len(self.exps), "r2": self.r2,
                "rmse": self.rmse, "cv_rmse": self.cv_rmse, "cv_r2": self.cv_r2,
                "folds": self.folds, "equation": self.equation()}


def _lstsq(u, y, exps):
    return np.linalg.lstsq(_design_matrix(u, exps), y, rcond=None)[0]


def fit_surface(x, y, form: str = "nsf", keys=None, response: str = "y", folds: int = 5,
                seed: int = 0) -> SurfaceFit:
    """Least-squares fit of ``form`` to samples ``x`` (n, d) → ``y`` (n); NaN rows dropped."""
    x = np.asarray(x, float)
    x = x[:, None] if x.ndim == 1 else x
    y = np.asarray(y, float).ravel()
    good = np.isfinite(y) & np.all(np.isfinite(x), axis=1)
    x, y = x[good], y[good]
    n, d = x.shape
    keys = tuple(keys) if keys is not None else tuple(f"x{i}" for i in range(d))
    exps = exponents(form, d)
    if n < len(exps):
        raise UserInputError(f"surface {form} over {d} variables needs >= {len(exps)} ok "
                             f"samples, have {n}")
    center = 0.5 * (x.min(axis=0) + x.max(axis=0))
    scale = 0.5 * (x.max(axis=0) - x.min(axis=0))
    if np.any(scale == 0):
        raise UserInputError(f"surface: key '{keys[int(np.argmin(scale))]}' does not vary")
    u = (x - center) / scale
    coef = _lstsq(u, y, exps)
    resid = y - _design_matrix(u, exps) @ coef
    tss = float(np.sum((y - y.mean()) ** 2))
    rss = float(np.sum(resid ** 2))
    r2 = 1.0 - rss / tss if tss > 0 else 1.0
    cv_rmse, cv_r2, k = _kfold(u, y, exps, folds, seed, tss)
    return SurfaceFit(form, keys, response, exps, center, scale, coef, n, r2,
                      float(np.sqrt(rss / n)), cv_rmse, cv_r2, k)


def _kfold(u, y, exps, folds, seed, tss):
    """k-fold cross-validation on shuffled samples; nan when a training fold is too small."""
    n = len(y)
    k = min(int(folds), n)
    if k < 2 or n - int(np.ceil(n / k)) < len(exps):
        return float("nan"), float("nan"), 0
    idx = np.random.default_rng(seed).permutation(n)
    press = 0.0
    for part in np.array_split(idx, k):
        train = np.setdiff1d(idx, part)
        c = _lstsq(u[train], y[train], exps)
        press += float(np.sum((y[part] - _design_matrix(u[part], exps) @ c) ** 2))
    return float(np.sqrt(press / n)), (1.0 - press / tss if tss > 0 else float("nan")), k


def plot_surface(fit: SurfaceFit, x, y, path, pair=(0, 1), unit: str = "") -> None:
    """Contour of the fit over two inputs (others at their centre) with the samples, and a
    predicted-vs-simulated panel. One input: the curve instead of the contour."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    x = np.asarray(x, float)
    x = x[:, None] if x.ndim == 1 else x
    y = np.asarray(y, float)
    good = np.isfinite(y) & np.all(np.isfinite(x), axis=1)
    x, y = x[good], y[good]
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 4.5))
    lab = f"{fit.response}" + (f" [{unit}]" if unit else "")
    if len(fit.keys) == 1:
        g = np.linspace(x[:, 0].min(), x[:, 0].max(), 200)
        ax.plot(g, fit.predict(g[:, None]), "-", label=f"{fit.form} fit")
        ax.plot(x[:, 0], y, "o", ms=4, label="samples")
        ax.set_xlabel(fit.keys[0])
        ax.set_ylabel(lab)
        ax.legend()
    else:
        i, j = pair
        gi = np.linspace(x[:, i].min(), x[:, i].max(), 80)
        gj = np.linspace(x[:, j].min(), x[:, j].max(), 80)
        A, B = np.meshgrid(gi, gj)
        pts = np.tile(fit.center, (A.size, 1))
        pts[:, i], pts[:, j] = A.ravel(), B.ravel()
        Z = fit.predict(pts).reshape(A.shape)
        cs = ax.contourf(A, B, Z, levels=20, cmap="viridis")
        ax.contour(A, B, Z, levels=10, colors="k", linewidths=0.4)
        fig.colorbar(cs, ax=ax, label=lab)
        ax.scatter(x[:, i], x[:, j], c="w", edgecolors="k", s=14, label="samples", clip_on=False,
                   zorder=3)
        ax.set_xlabel(fit.keys[i])
        ax.set_ylabel(fit.keys[j])
        ax.legend(loc="upper left", fontsize=8)
    ax.set_title(f"{fit.form} response surface, R² = {fit.r2:.4f}")
    pred = fit.predict(x)
    ax2.plot(y, pred, "o", ms=4)
    lo, hi = float(min(y.min(), pred.min())), float(max(y.max(), pred.max()))
    ax2.plot([lo, hi], [lo, hi], "k--", lw=0.8)
    ax2.set_xlabel(f"simulated {lab}")
    ax2.set_ylabel(f"fitted {lab}")
    cv = f"{fit.folds}-fold hold-out RMSE {fit.cv_rmse:.4g}" if fit.folds else "no hold-out"
    ax2.set_title(cv)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
