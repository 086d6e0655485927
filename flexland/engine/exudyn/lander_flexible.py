"""Flexible legs of the rocket lander (``--model flexible``): the main strut and the auxiliary
beam of every leg become Craig-Bampton/FFRF bodies (``ffrf.add_flexible_body``) built from the
part files ``leg.strut_part`` / ``leg.aux_beam_part`` with ``leg.n_modes`` fixed-interface
modes; piston rod and footpad stay rigid. A part's interfaces ``end_a`` / ``end_b`` are
mapped onto the joint points of the rigid model (strut: hinge A / buffer end C; aux beam:
rocket B / footpad F) and offer the same marker names, so the joints of ``rlv_lander.build``
are unchanged. The part length must match the leg geometry (1 %), else a one-line error.

Energy channels are not produced for this model (modal kinetic and strain energy of the FFRF
parts are not reconstructed from sensors yet).
"""
from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from flexland.engine.exudyn.ffrf import add_flexible_body, prepare_flexible_body
from flexland.engine.exudyn.lander_parts import Part, frame_from_axis
from flexland.errors import UserInputError
from flexland.fem.cache import build_reduced_body
from flexland.fem.part import load_part

LENGTH_TOLERANCE = 1e-4  # the joints at both ends must close: a length error is a gap


def _part_path(case, key: str) -> Path:
    value = getattr(case.leg, key)
    if not value:
        raise UserInputError(f"key 'leg.{key}' is empty: --model flexible needs a part file")
    p = Path(value)
    if not p.is_absolute():
        p = Path(case.source_dir or ".") / p
    if not p.exists():
        raise UserInputError(f"key 'leg.{key}' = {value!r}: file {p} not found")
    return p


def _check_length(key: str, part_name: str, part_len: float, leg_len: float) -> None:
    if abs(part_len / leg_len - 1.0) > LENGTH_TOLERANCE:
        raise UserInputError(
            f"key 'leg.{key}': part {part_name} is {part_len:.6g} m between end_a and end_b, "
            f"the leg geometry needs {leg_len:.6g} m (within {100 * LENGTH_TOLERANCE:g} %)")


@dataclasses.dataclass
class FlexibleLegFactory:
    """Builds one leg's parts; reduces each part file once for the four legs."""

    case: object
    _prepared: dict = dataclasses.field(default_factory=dict)

    def _prepared_body(self, key: str, leg_length_m: float):
        if key not in self._prepared:
            path = _part_path(self.case, key)
            _check_length(key, path.name, load_part(path).length_m, leg_length_m)  # before meshing
            body = build_reduced_body(path, n_modes=self.case.leg.n_modes)
            names = [i.name for i in body.interfaces]
            if names[:2] != ["end_a", "end_b"]:
                raise UserInputError(f"key 'leg.{key}': part {path.name} interfaces must start "
                                     f"with end_a, end_b (got {names})")
            prep = prepare_flexible_body(body, damping_ratio=self.case.leg.damping_ratio,
                                         interface_names=["end_a", "end_b"])
            self._prepared[key] = (body, prep)
        return self._prepared[key]

    def _flexible(self, mbs, key, name, point_a, point_b, hint, velocity, gravity, names):
        leg_len = float(np.linalg.norm(point_b - point_a))
        body, prep = self._prepared_body(key, leg_len)
        p_a = body.interface("end_a").reference_point_m
        p_b = body.interface("end_b").reference_point_m
        _check_length(key, body.name, float(np.linalg.norm(p_b - p_a)), leg_len)
        rot = frame_from_axis(point_b - point_a, hint) @ frame_from_axis(p_b - p_a).T
        origin = np.asarray(point_a) - rot @ p_a
        h = add_flexible_body(mbs, prep, position_m=origin, rotation_matrix=rot,
                              velocity_m_s=velocity, gravity_m_s2=gravity, name=name)
        markers = {names[0]: h.marker("end_a"), names[1]: h.marker("end_b")}
        return Part(name, markers, float(prep.invariants.mass_kg), node=h.rigid_node,
                    body=h.object_number, inertia_local_kg_m2=None, extra={"handle": h})

    def __call__(self, mbs, case, lay, velocity, gravity, i: int) -> dict[str, Part]:
        from flexland.engine.exudyn.rlv_lander import rigid_footpad, rigid_piston

        n = i + 1
        return {
            "strut": self._flexible(mbs, "strut_part", f"strut_{n}", lay["A"], lay["C"],
                                    lay["e_r"], velocity, gravity, ("hinge", "buffer")),
            "piston": rigid_piston(mbs, case, lay, velocity, gravity, i),
            "aux_beam": self._flexible(mbs, "aux_beam_part", f"aux_beam_{n}", lay["B"], lay["F"],
                                       lay["e_z"], velocity, gravity, ("rocket", "pad")),
            "footpad": rigid_footpad(mbs, case, lay, velocity, gravity, i),
        }
