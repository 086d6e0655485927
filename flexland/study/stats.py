"""Distributions of study metrics: design-limit exceedance probabilities and histograms.

A limit states the acceptable region of a metric, e.g. ``"peak_accel_g < 4"``,
``"max_stroke_m <= 0.185"``, ``"min_stability_margin > 0"``. The probability of exceeding
it is the fraction of ok samples outside that region, with a Wilson 95 % interval; failed
samples are counted apart (and, conservatively, as exceedances in ``p_exceed_if_failed``).
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
from matplotlib.figure import Figure

from flexland.errors import UserInputError

_OPS = MappingProxyType({"<": np.less, "<=": np.less_equal, ">": np.greater,
                         ">=": np.greater_equal})
_LIMIT_RE = re.compile(r"^\s*([A-Za-z_][\w.]*)\s*(<=|>=|<|>)\s*([-+0-9.eE]+)\s*$")


@dataclass(frozen=True)
class Limit:
    metric: str
    op: str
    bound: float

    def ok(self, v: np.ndarray) -> np.ndarray:
        return _OPS[self.op](v, self.bound)

    def text(self) -> str:
        return f"{self.metric} {self.op} {self.bound:g}"


def parse_limit(text: str, where: str = "--limit") -> Limit:
    m = _LIMIT_RE.match(text)
    if not m:
        raise UserInputError(f"{where} {text!r}: expected METRIC<VALUE, METRIC<=VALUE, "
                             "METRIC>VALUE or METRIC>=VALUE (the acceptable region)")
    try:
        bound = float(m.group(3))
    except ValueError:
        raise UserInputError(f"{where} {text!r}: {m.group(3)!r} is not a number") from None
    return Limit(m.group(1), m.group(2), bound)


def wilson(k: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion k/n."""
    if n == 0:
        return float("nan"), float("nan")
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return max(0.0, c - h), min(1.0, c + h)


def exceedance(limit: Limit, values, n_failed: int = 0) -> dict:
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    n = int(v.size)
    k = int(np.sum(~limit.ok(v)))
    lo, hi = wilson(k, n)
    return {"limit": limit.text(), "n_ok": n, "n_exceed": k,
            "p_exceed": k / n if n else float("nan"), "ci95": [lo, hi],
            "p_exceed_if_failed": (k + n_failed) / (n + n_failed) if n + n_failed else
            float("nan")}


def plot_distributions(columns: dict, limits, path, units: dict | None = None,
                       reference: dict | None = None) -> None:
    """One histogram per metric, with its limit (red) and an optional reference value."""
    names = list(columns)
    ncol = min(3, len(names))
    nrow = math.ceil(len(names) / ncol)
    fig = Figure(figsize=(4.2 * ncol, 3.3 * nrow))
    axes = fig.subplots(nrow, ncol, squeeze=False)
    by_metric = {}
    for lim in limits:
        by_metric.setdefault(lim.metric, []).append(lim)
    for ax, name in zip(axes.ravel(), names):
        v = np.asarray(columns[name], float)
        v = v[np.isfinite(v)]
        ax.hist(v, bins=max(5, min(40, int(np.sqrt(max(v.size, 1))) * 2)), color="0.6")
        for lim in by_metric.get(name, []):
            ax.axvline(lim.bound, color="r", lw=1.2, label=f"limit {lim.op} {lim.bound:g}")
        if reference and name in reference:
            ax.axvline(reference[name], color="b", ls="--", lw=1.0, label="reference")
        u = (units or {}).get(name, "")
        ax.set_xlabel(name + (f" [{u}]" if u else ""))
        ax.set_ylabel("samples")
        ax.ticklabel_format(axis="x", style="sci", scilimits=(-3, 4), useOffset=False)
        if by_metric.get(name) or (reference and name in reference):
            ax.legend(fontsize=7)
    for ax in axes.ravel()[len(names):]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
