"""The small math namespace force laws are written against.

A law calls only ``xp.maximum, xp.minimum, xp.abs, xp.sign, xp.tanh, xp.power, xp.sqrt``
and arithmetic, never Python ``if`` on values, so that it can be evaluated by numpy or
recorded symbolically (exudyn's symbolic functions drop Python branches silently).
"""
from __future__ import annotations

import numpy as np


def clip01(u, xp=np):
    return xp.minimum(xp.maximum(u, 0.0), 1.0)


def step_cubic(x, x0, h0, x1, h1, xp=np):
    """ADAMS STEP: h0 for x <= x0, h1 for x >= x1, cubic h0 + (h1-h0) u^2 (3 - 2u) between."""
    u = clip01((x - x0) / (x1 - x0), xp)
    return h0 + (h1 - h0) * u * u * (3.0 - 2.0 * u)
