import re
from pathlib import Path

import pytest

from flexland.errors import UserInputError
from flexland.fem.part import load_part, part_from_dict

ROOT = Path(__file__).resolve().parents[2]
BASE = {"shape": "tube", "length_m": 2.0, "outer_radius_m": 0.04, "wall_thickness_m": 0.005,
        "material": {"youngs_modulus_pa": 2.1e11, "poisson_ratio": 0.3, "density_kg_m3": 7850}}


def _err(data) -> str:
    with pytest.raises(UserInputError) as info:
        part_from_dict(data, label="tube.toml")
    msg = str(info.value)
    assert "\n" not in msg and msg.startswith("tube.toml: ")
    return msg


@pytest.mark.parametrize("name", ["tube_slender", "box_beam", "rlv_main_strut", "rlv_aux_beam"])
def test_shipped_part_files_load(name):
    part = load_part(ROOT / "fem_meshes" / f"{name}.toml")
    assert part.name == name and part.length_m > 0 and part.mesh_size_m > 0
    assert part.interfaces[:2] == ("end_a", "end_b")


def test_slender_tube_matches_design_example():
    p = load_part(ROOT / "fem_meshes" / "tube_slender.toml")
    assert (p.length_m, p.outer_radius_m, p.wall_thickness_m) == (2.0, 0.04, 0.005)
    assert p.material.youngs_modulus_pa == 2.1e11 and p.material.density_kg_m3 == 7850


def test_wall_thicker_than_radius_names_key_value_and_limit():
    msg = _err({**BASE, "wall_thickness_m": 0.05})
    assert msg == ("tube.toml: key 'wall_thickness_m' = 0.05: expected "
                   "0 < wall_thickness_m < outer_radius_m (0.04)")


def test_unknown_key_suggests_closest():
    msg = _err({**BASE, "lenght_m": 2.0})
    assert "unknown key 'lenght_m'" in msg and "did you mean 'length_m'" in msg


def test_unknown_material_key_suggests_closest():
    msg = _err({**BASE, "material": {**BASE["material"], "youngs_modulus": 1.0}})
    assert "material.youngs_modulus" in msg and "did you mean 'youngs_modulus_pa'" in msg


@pytest.mark.parametrize("key, value, pattern", [
    ("length_m", -1.0, r"key 'length_m' = -1.0: expected length_m > 0"),
    ("length_m", "2", r"key 'length_m' = '2': expected a finite number"),
    ("shape", "tub", r"key 'shape' = 'tub'.*did you mean 'tube'"),
    ("interfaces", ["end_a", "ends_b"], r"'ends_b'.*did you mean 'end_b'"),
    ("mesh_size_m", 1.0, r"key 'mesh_size_m' = 1.0: expected 0 < mesh_size_m <= length_m/4"),
])
def test_bad_values_give_one_line_error(key, value, pattern):
    assert re.search(pattern, _err({**BASE, key: value}))


def test_bad_poisson_ratio_and_missing_key():
    assert "material.poisson_ratio' = 0.5" in _err({**BASE, "material": {**BASE["material"], "poisson_ratio": 0.5}})
    data = dict(BASE)
    del data["outer_radius_m"]
    assert "missing key 'outer_radius_m'" in _err(data)


def test_box_wall_limit():
    data = {"shape": "box_beam", "length_m": 1.0, "width_m": 0.06, "height_m": 0.04,
            "wall_thickness_m": 0.03, "material": BASE["material"]}
    with pytest.raises(UserInputError, match=r"wall_thickness_m' = 0.03: expected .*\(0.02\)"):
        part_from_dict(data, label="box.toml")


def test_missing_file_and_bad_toml(tmp_path):
    with pytest.raises(UserInputError, match="not found"):
        load_part(tmp_path / "nope.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("shape = \n")
    with pytest.raises(UserInputError, match="bad.toml: not valid TOML"):
        load_part(bad)
