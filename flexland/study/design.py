"""Designs of experiments: the table of sample inputs of a study.

A design is plain data: the varied keys (dotted case keys, SI units in their names) and an
``(n_samples, n_keys)`` array of values. Three generators:

- :func:`grid` — full factorial over per-key value lists (``np.linspace`` or explicit);
- :func:`latin_hypercube` — seeded ``scipy.stats.qmc.LatinHypercube``, mapped through each
  variable's inverse CDF (uniform bounds or any of the distributions below);
- :func:`monte_carlo` — seeded ``numpy.random.default_rng`` draws mapped the same way.

Distributions: ``uniform(low, high)``, ``normal(mean, std)``, ``truncnormal(mean, std, low,
high)``. Everything is computed in the calling process, so the executor never changes the
inputs: same seed, same table.
"""
from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from flexland.errors import UserInputError

DISTRIBUTIONS = MappingProxyType({"uniform": ("low", "high"), "normal": ("mean", "std"),
                                  "truncnormal": ("mean", "std", "low", "high")})


@dataclass(frozen=True)
class Distribution:
    """One random variable; ``params`` in the order of ``DISTRIBUTIONS[kind]``."""
    kind: str
    params: tuple[float, ...]

    def __post_init__(self):
        if self.kind not in DISTRIBUTIONS:
            raise UserInputError(f"distribution {self.kind!r}: expected one of "
                                 f"{', '.join(DISTRIBUTIONS)}")
        names = DISTRIBUTIONS[self.kind]
        if len(self.params) != len(names):
            raise UserInputError(f"distribution {self.kind}: expected {len(names)} numbers "
                                 f"({':'.join(n.upper() for n in names)}), got {len(self.params)}")
        p = dict(zip(names, self.params))
        if "std" in p and not p["std"] > 0:
            raise UserInputError(f"distribution {self.kind}: STD = {p['std']:g}: expected > 0")
        if "low" in p and not p["high"] > p["low"]:
            raise UserInputError(f"distribution {self.kind}: HIGH = {p['high']:g}: expected "
                                 f"> LOW = {p['low']:g}")

    def ppf(self, u: np.ndarray) -> np.ndarray:
        """Inverse CDF: maps uniform [0, 1) numbers to this distribution."""
        from scipy import stats

        p = dict(zip(DISTRIBUTIONS[self.kind], self.params))
        if self.kind == "uniform":
            return p["low"] + u * (p["high"] - p["low"])
        if self.kind == "normal":
            return stats.norm.ppf(u, loc=p["mean"], scale=p["std"])
        a = (p["low"] - p["mean"]) / p["std"]
        b = (p["high"] - p["mean"]) / p["std"]
        return stats.truncnorm.ppf(u, a, b, loc=p["mean"], scale=p["std"])

    def bounds(self) -> tuple[float, float]:
        p = dict(zip(DISTRIBUTIONS[self.kind], self.params))
        if "low" in p:
            return p["low"], p["high"]
        return -np.inf, np.inf

    def describe(self) -> str:
        return f"{self.kind}(" + ", ".join(f"{n}={v:g}" for n, v in
                                           zip(DISTRIBUTIONS[self.kind], self.params)) + ")"


@dataclass(frozen=True)
class Design:
    """The inputs of a study. ``values[i, j]`` is key ``keys[j]`` of sample ``i``."""
    method: str                      # "grid", "lhs" or "mc"
    keys: tuple[str, ...]
    values: np.ndarray
    seed: int | None = None
    description: dict = field(default_factory=dict)   # per-key text, for reports

    @property
    def n_samples(self) -> int:
        return int(self.values.shape[0])

    def overrides(self, i: int) -> dict:
        return {k: float(v) for k, v in zip(self.keys, self.values[i])}

    def to_dict(self) -> dict:
        return {"method": self.method, "keys": list(self.keys), "seed": self.seed,
                "description": dict(self.description),
                "values": [[float(v) for v in row] for row in self.values]}

    def fingerprint(self) -> str:
        """sha256 of the design (values exactly, as their float repr)."""
        blob = json.dumps({"method": self.method, "keys": list(self.keys), "seed": self.seed,
                           "values": [[repr(float(v)) for v in row] for row in self.values]},
                          sort_keys=True)
        return hashlib.sha256(blob.encode()).hexdigest()


def grid(axes: dict[str, list[float] | np.ndarray]) -> Design:
    """Full factorial: every combination; the last key varies fastest."""
    if not axes:
        raise UserInputError("a grid needs at least one --vary KEY=START:STOP:NUM")
    keys = tuple(axes)
    levels = [np.asarray(axes[k], dtype=float) for k in keys]
    for k, lv in zip(keys, levels):
        if lv.ndim != 1 or lv.size == 0:
            raise UserInputError(f"--vary {k}: expected at least one value")
    mesh = np.meshgrid(*levels, indexing="ij")
    values = np.column_stack([m.ravel() for m in mesh])
    desc = {k: f"{lv.size} levels {lv.min():g}..{lv.max():g}" for k, lv in zip(keys, levels)}
    return Design("grid", keys, values, None, desc)


def _check_n(n: int, what: str) -> int:
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise UserInputError(f"{what} {n!r}: expected a positive integer number of samples")
    return int(n)


def _check_seed(seed) -> int:
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise UserInputError(f"--seed {seed!r}: expected a non-negative integer")
    return int(seed)


def _map(dists: dict[str, Distribution], unit: np.ndarray) -> np.ndarray:
    cols = [dists[k].ppf(unit[:, j]) for j, k in enumerate(dists)]
    return np.column_stack(cols) if cols else np.zeros((unit.shape[0], 0))


def latin_hypercube(dists: dict[str, Distribution], n: int, seed: int) -> Design:
    """Seeded Latin hypercube: each variable's range is cut into ``n`` equal-probability
    strata and every stratum holds exactly one sample."""
    from scipy.stats import qmc

    n, seed = _check_n(n, "--lhs"), _check_seed(seed)
    if not dists:
        raise UserInputError("--lhs needs at least one --vary KEY=START:STOP or --dist")
    unit = qmc.LatinHypercube(d=len(dists), seed=np.random.default_rng(seed)).random(n)
    return Design("lhs", tuple(dists), _map(dists, unit), seed,
                  {k: d.describe() for k, d in dists.items()})


def monte_carlo(dists: dict[str, Distribution], n: int, seed: int) -> Design:
    """Seeded Monte Carlo: independent draws from each variable's distribution."""
    n, seed = _check_n(n, "--mc"), _check_seed(seed)
    if not dists:
        raise UserInputError("--mc needs at least one --dist KEY=KIND:... or --vary KEY=LOW:HIGH")
    unit = np.random.default_rng(seed).random((n, len(dists)))
    return Design("mc", tuple(dists), _map(dists, unit), seed,
                  {k: d.describe() for k, d in dists.items()})


def sample_seeds(seed: int, n: int) -> np.ndarray:
    """Independent per-sample integer seeds (for cases with their own random input, e.g. a
    deck-motion or runway-roughness seed key): stable for a given study seed."""
    ss = np.random.SeedSequence(_check_seed(seed))
    return np.array([c.generate_state(1, np.uint32)[0] for c in ss.spawn(n)], dtype=float)
