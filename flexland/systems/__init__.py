"""One module per mechanism: its case schema (frozen dataclasses) and one ``SYSTEM``
(:class:`flexland.systems.spec.SystemSpec`); :mod:`flexland.systems.registry` lists them."""
from __future__ import annotations

from flexland.systems.registry import get_system


def case_class_for(system, where: str = "<case>"):
    """The case dataclass of ``system`` (one-line error for an unknown name)."""
    return get_system(system, where).case_class
