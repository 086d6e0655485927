"""Case sections shared by systems: a measured reference (labelled, never a result) and
design limits."""
from __future__ import annotations

from dataclasses import dataclass

from flexland.case import quantity


@dataclass(frozen=True, kw_only=True)
class Reference:
    """Measured peaks to compare against (e.g. a paper's drop test), with their source."""

    source: str = quantity(doc="where the numbers come from (paper, table, run)")
    peak_accel_g: float | None = quantity(None, gt=0)
    peak_strut_force_n: float | None = quantity(None, gt=0)
    max_stroke_m: float | None = quantity(None, gt=0)
    note: str = quantity("")


@dataclass(frozen=True, kw_only=True)
class Limits:
    """Design limits checked in reports (seed 000: < 4 g, < 1.8e5 N, <= 185 mm)."""

    peak_accel_g: float | None = quantity(None, gt=0)
    peak_strut_force_n: float | None = quantity(None, gt=0)
    max_stroke_m: float | None = quantity(None, gt=0)

    def as_dict(self) -> dict:
        return {k: v for k, v in (("peak_accel_g", self.peak_accel_g),
                                  ("peak_strut_force_n", self.peak_strut_force_n),
                                  ("max_stroke_m", self.max_stroke_m)) if v is not None}
