import json

import meshio
import numpy as np

from flexland.cli import main as cli_main
from flexland.fem.modes import write_modes

PART = """shape = "tube"
length_m = 0.3
outer_radius_m = 0.02
wall_thickness_m = 0.005
mesh_size_m = 0.02
[material]
youngs_modulus_pa = 2.1e11
poisson_ratio = 0.3
density_kg_m3 = 7850
"""


def test_write_modes_outputs(tmp_path):
    part = tmp_path / "small.toml"
    part.write_text(PART)
    summary = write_modes(part, 4, tmp_path / "out", cache_dir=tmp_path / "cache")
    data = json.loads((tmp_path / "out" / "modes.json").read_text())
    assert data == json.loads(json.dumps(summary))
    for key in ("free_free_frequencies_hz", "fixed_interface_frequencies_hz", "mass_kg",
                "n_nodes", "n_elements", "n_dof", "timings_s"):
        assert key in data
    assert len(data["free_free_frequencies_hz"]) == 4 and min(data["free_free_frequencies_hz"]) > 100.0
    assert data["n_dof"] == 3 * data["n_nodes"]
    mesh = meshio.read(tmp_path / "out" / "modes.vtu")
    assert mesh.points.shape == (data["n_nodes"], 3)
    assert len([k for k in mesh.point_data if k.startswith("free_free_")]) == 4
    first = next(k for k in mesh.point_data if k.startswith("free_free_01"))
    assert np.abs(mesh.point_data[first]).max() > 0


def test_cli_modes_and_bad_input(tmp_path, capsys):
    part = tmp_path / "small.toml"
    part.write_text(PART)
    rc = cli_main(["modes", str(part), "--modes", "3", "--out", str(tmp_path / "o"),
                   "--cache-dir", str(tmp_path / "c")])
    assert rc == 0 and (tmp_path / "o" / "modes.vtu").exists()
    assert "flexland: CB:" in capsys.readouterr().err  # progress lines on long steps
    bad = tmp_path / "bad.toml"
    bad.write_text(PART.replace("wall_thickness_m = 0.005", "wall_thickness_m = 0.05"))
    rc = cli_main(["modes", str(bad), "--out", str(tmp_path / "o2")])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and "wall_thickness_m' = 0.05" in err[0]


def test_modes_reads_the_meshed_footpad_part(tmp_path, capsys):
    """``flexland modes`` on the footpad part (shape = "footpad"), coarse: the FE mass is the
    part's analytic mass (faceted revolution surfaces: within 1 %), and the axisymmetric pad's
    first free-free modes come as a degenerate pair (within 1 %); a mesh size the pad's rules
    refuse names --mesh-size-m, exit 2, nothing written."""
    from pathlib import Path

    from flexland.fem.footpad import load_footpad

    part = Path(__file__).resolve().parents[2] / "fem_meshes" / "rlv_footpad.toml"
    out = tmp_path / "pad"
    assert cli_main(["modes", str(part), "--mesh-size-m", "0.05", "--modes", "2", "--out", str(out),
                     "--cache-dir", str(tmp_path / "cache")]) == 0
    data = json.loads((out / "modes.json").read_text())
    assert data["interfaces"] == ["joint", "sole"]
    assert abs(data["mass_kg"] / load_footpad(part).mass_kg - 1) < 0.01
    f1, f2 = data["free_free_frequencies_hz"][:2]
    assert f1 > 100.0 and abs(f2 / f1 - 1) < 0.01
    capsys.readouterr()
    assert cli_main(["modes", str(part), "--mesh-size-m", "0.2", "--out", str(tmp_path / "bad")]) == 2
    err = capsys.readouterr().err
    assert "--mesh-size-m" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "bad").exists()
