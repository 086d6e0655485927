"""Geometry -> gmsh mesh -> FE matrices -> Craig-Bampton :class:`ReducedBody` (cached).

Public API::

    from flexland.fem import build_reduced_body, load_part
    body = build_reduced_body("fem_meshes/tube_slender.toml", n_modes=8)

No exudyn import anywhere in this package.
"""
from flexland.fem.cache import build_reduced_body
from flexland.fem.part import Material, Part, load_part
from flexland.fem.reduced_body import Interface, ReducedBody

__all__ = ["build_reduced_body", "load_part", "Part", "Material", "ReducedBody", "Interface"]
