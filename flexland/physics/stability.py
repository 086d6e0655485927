"""Landing stability criterion of seed 000 §4.3 (eqs 19-20): the distance D from the
horizontal projection of the centre of mass to the boundary lines through adjacent footpad
centres, D = min(D1..D4). Positive inside the footprint, negative outside (tipped)."""
from __future__ import annotations

import numpy as np


def heron_distance_m(a1: float, a2: float, c: float) -> float:
    """Eqs 19-20: height of the triangle (CG, pad i, pad i+1) over the pad-to-pad side c."""
    ld = 0.5 * (a1 + a2 + c)
    return 2.0 * np.sqrt(max(ld * (ld - a1) * (ld - a2) * (ld - c), 0.0)) / c


def stability_margin_m(cg_xy, pads_xy) -> np.ndarray:
    """Signed distances from the CG projection to each edge of the pad polygon, and their
    minimum last. ``pads_xy``: (n, 2) pad centres in order around the polygon (either sense);
    ``cg_xy``: (2,) or (k, 2). Returns (k, n + 1) (or (n + 1,) for one CG point)."""
    pads = np.asarray(pads_xy, dtype=float)
    cg = np.atleast_2d(np.asarray(cg_xy, dtype=float))
    area2 = np.sum(pads[:, 0] * np.roll(pads[:, 1], -1) - np.roll(pads[:, 0], -1) * pads[:, 1])
    orient = np.sign(area2) or 1.0
    p0, p1 = pads, np.roll(pads, -1, axis=0)
    edge = p1 - p0
    length = np.linalg.norm(edge, axis=1)
    rel = cg[:, None, :] - p0[None, :, :]
    cross = edge[None, :, 0] * rel[..., 1] - edge[None, :, 1] * rel[..., 0]
    d = orient * cross / length[None, :]
    out = np.concatenate([d, d.min(axis=1, keepdims=True)], axis=1)
    return out[0] if np.ndim(cg_xy) == 1 else out
