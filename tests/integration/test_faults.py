"""Faults (issue 17 items 5 and 6): the real exit codes of the installed command, SIGKILL
during a run and during a sweep, reruns that replace what they supersede, corrupt caches.

A killed run leaves its folder marked ``running`` (manifest.json) and every reader refuses
it; the next run replaces it. A killed sweep resumes."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from flexland.cli import main as cli
from flexland.errors import UserInputError
from flexland.results import MANIFEST, Result, check_complete

REPO = Path(__file__).resolve().parents[2]
CASE = str(REPO / "cases" / "drop_rig.toml")
QUICK = ["--set", "simulation.end_time_s=0.02"]


def _flexland(args, cwd, code_prefix: str = "", **kw):
    env = dict(os.environ, PYTHONPATH=str(REPO), MPLBACKEND="Agg")
    cmd = ([sys.executable, "-c", code_prefix + "from flexland.cli import main; "
            "raise SystemExit(main())", *args] if code_prefix else
           [sys.executable, "-m", "flexland", *args])
    return subprocess.Popen(cmd, cwd=cwd, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True, **kw)


def _manifest(out: Path) -> dict:
    return json.loads((out / MANIFEST).read_text())


@pytest.mark.parametrize("args, code, first", [
    (["run", CASE, "--set", "carriage.mass_kg=-1"], 2, "flexland: error:"),
    (["run", CASE, "--set", "buffer.air_area_m2=1e29", *QUICK], 3, "flexland: simulation diverged"),
    (["run", CASE, "--set", "simulation.step_s=1e-2", "--set", "simulation.output_step_s=1e-2",
      *QUICK, "--strict"], 4, "flexland: warning:"),
    (["run", CASE, *QUICK], 1, "flexland: bug: ZeroDivisionError"),
], ids=["bad_input", "diverged", "strict", "bug"])
def test_real_exit_codes_and_one_line(tmp_path, args, code, first):
    prefix = ("import flexland.commands.run as r; r.main = lambda a: 1 / 0; "
              if code == 1 else "")
    p = _flexland([*args, "--out", str(tmp_path / "out")], tmp_path, prefix)
    _, err = p.communicate(timeout=120)
    lines = err.strip().splitlines()
    assert p.returncode == code, err
    assert lines[0].startswith(first) and "Traceback" not in err, err
    assert len(lines) == (2 if code == 4 else 1), err   # --strict: the warning, then the error
    if code == 1:
        assert (tmp_path / "out" / "flexland-error.log").read_text().count("ZeroDivisionError")
        assert _manifest(tmp_path / "out")["status"] == "failed"
    if code == 2:
        assert not (tmp_path / "out").exists()


def test_sigkill_during_a_run_marks_the_folder_and_the_rerun_replaces_it(tmp_path):
    out = tmp_path / "out"
    assert cli(["run", CASE, *QUICK, "--out", str(out)]) == 0
    first = _manifest(out)
    assert first["status"] == "complete" and "result.csv" in first["files"]
    Result.load(out)                                              # readable
    (out / "stale_extra.csv").write_text("x")                     # a file an older run listed
    first["files"]["stale_extra.csv"] = 1
    (out / MANIFEST).write_text(json.dumps(first))
    (out / "notes.txt").write_text("mine")                        # the user's: never listed
    # a long run (~3 s of solving), killed while it computes
    p = _flexland(["run", CASE, "--set", "simulation.step_s=2e-6", "--set",
                   "simulation.output_step_s=1e-4", "--out", str(out)], tmp_path)
    deadline = time.monotonic() + 60
    while _manifest(out).get("status") != "running" and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(1.0)
    os.killpg(p.pid, signal.SIGKILL)
    p.communicate()
    assert _manifest(out)["status"] == "running"                  # marked, not mistaken
    with pytest.raises(UserInputError, match="incomplete flexland output"):
        Result.load(out)
    with pytest.raises(UserInputError, match="status 'running'"):
        check_complete(out)
    assert cli(["run", CASE, *QUICK, "--out", str(out)]) == 0   # the rerun replaces it
    doc = _manifest(out)
    assert doc["status"] == "complete" and "stale_extra.csv" not in doc["files"]
    assert not (out / "stale_extra.csv").exists() and (out / "notes.txt").read_text() == "mine"
    assert Result.load(out).time_s[-1] == pytest.approx(0.02, abs=1e-4)


def test_sigkill_during_a_sweep_then_resume(tmp_path):
    out = tmp_path / "sweep"
    args = ["sweep", CASE, "--vary", "carriage.mass_kg=1000:1600:6", "--set",
            "simulation.end_time_s=0.3", "--workers", "0", "--no-progress", "--out", str(out)]
    p = _flexland(args, tmp_path)
    journal = out / "journal.jsonl"
    deadline = time.monotonic() + 90
    while time.monotonic() < deadline and p.poll() is None:
        if journal.exists() and journal.read_bytes().count(b"\n") >= 1:
            break
        time.sleep(0.02)
    os.killpg(p.pid, signal.SIGKILL)
    p.communicate()
    done = journal.read_bytes().count(b"\n")
    assert 1 <= done < 6, "the sweep finished before it could be killed"
    assert _manifest(out)["status"] == "running"
    q = _flexland(args, tmp_path)
    stdout, err = q.communicate(timeout=180)
    assert q.returncode == 0, err
    assert f"{6 - done} computed, {done} resumed" in stdout, stdout
    assert _manifest(out)["status"] == "complete"
    rows = (out / "summary.csv").read_text().splitlines()
    assert len(rows) == 7 and all(",ok," in r for r in rows[1:])


def test_bad_input_on_a_complete_folder_leaves_it_as_it_was(tmp_path, capsys):
    out = tmp_path / "out"
    assert cli(["run", CASE, *QUICK, "--out", str(out)]) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    capsys.readouterr()
    assert cli(["run", CASE, "--set", "carriage.mass_kg=x", "--out", str(out)]) == 2
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


@pytest.mark.parametrize("meta", ["[1, 2, 3]", '{"key": 5}', '"text"', "\xff\xfe",
                                  '{"key": "K", "name": "n", "n_static_modes": 6, "mass_kg": 1, '
                                  '"volume_m3": 1, "n_elements": 1, "interfaces": [1], '
                                  '"meta": {}, "npz_bytes": 1, "arrays": {}}'])
def test_cache_metadata_of_the_wrong_shape_is_corrupt_not_a_crash(tmp_path, meta):
    from flexland.fem import cache

    npz, js = tmp_path / "p-0.npz", tmp_path / "p-0.json"
    npz.write_bytes(b"PK\x03\x04junk")
    js.write_bytes(meta.encode("latin-1"))
    with pytest.raises(cache._Corrupt):
        cache.load_cached((npz, js), "K")


def test_part_names_never_leave_the_cache_folder(tmp_path):
    from dataclasses import replace

    from flexland.fem import cache
    from flexland.fem.part import load_part

    part = load_part(REPO / "fem_meshes" / "rig_strut.toml")
    for name in ("../x", "/abs/x", "..", ".hidden", "a/b\\c"):
        npz, js = cache.cache_paths(replace(part, name=name), "0" * 64, tmp_path)
        assert npz.parent == tmp_path and js.parent == tmp_path and not npz.name.startswith(".")


def test_compare_warns_on_an_energy_error_beyond_tolerance(tmp_path, capsys):
    """compare checks each model's energy balance like run does: the warning is in
    comparison.json, the report and stderr, and --strict turns it into exit 4."""
    coarse = ["--set", "simulation.step_s=1e-2", "--set", "simulation.output_step_s=1e-2", *QUICK]
    args = ["compare", CASE, "--models", "rigid", "--lowpass-hz", "0", *coarse]
    assert cli([*args, "--out", str(tmp_path / "a"), "--strict"]) == 4
    doc = json.loads((tmp_path / "a" / "comparison.json").read_text())
    assert doc["energy_relative_error"]["rigid"] > 0.05 and len(doc["warnings"]) == 1
    assert "energy-balance error" in (tmp_path / "a" / "report.md").read_text()
    assert "flexland: warning:" in capsys.readouterr().err
    assert cli(["compare", CASE, "--models", "rigid", "--lowpass-hz", "0", *QUICK,
                "--out", str(tmp_path / "b")]) == 0
    fine = json.loads((tmp_path / "b" / "comparison.json").read_text())
    assert fine["warnings"] == [] and fine["energy_relative_error"]["rigid"] < 0.01
