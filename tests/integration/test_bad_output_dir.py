"""An unusable --out is refused before any computation (one line, exit 2, nothing written)."""
from __future__ import annotations

import time

import pytest

from flexland.cli import main as cli

CAMPAIGN = "cases/results/lslg_hysteresis/campaigns/null_00"


@pytest.mark.parametrize("argv", [
    ["run", "drop_rig"], ["compare", "rlv_all_legs"], ["diagnose", CAMPAIGN],
    ["sweep", "cases/drop_rig.toml", "--vary", "carriage.mass_kg=1000:1600:3"]],
    ids=["run", "compare", "diagnose", "sweep"])
@pytest.mark.parametrize("where", ["file", "under_file"])
def test_bad_out_fails_fast_with_one_line(tmp_path, capsys, argv, where):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder")
    out = blocker if where == "file" else blocker / "sub"
    t0 = time.perf_counter()
    rc = cli([*argv, "--out", str(out)])
    elapsed = time.perf_counter() - t0
    err = capsys.readouterr().err.strip()
    assert rc == 2 and "\n" not in err and "is not a directory" in err, err
    assert elapsed < 5.0  # refused before the (minutes of) computation
    assert blocker.read_text() == "not a folder" and sorted(p.name for p in tmp_path.iterdir()) == ["a_file"]
