"""The figure record every benchmark returns (see benchmarks/__init__.py)."""
from __future__ import annotations


def fig(name, value, unit, definition, target=None, kind="speed", limit=None) -> dict:
    """One benchmark figure; ``limit`` ({"max": x} / {"min": x}) is checked for accuracy
    figures only."""
    d = {"name": name, "value": None if value is None else float(value), "unit": unit,
         "definition": definition, "target": target, "kind": kind}
    if limit:
        d["limit"] = limit
    return d
