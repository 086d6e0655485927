"""Campaign reader: valid campaigns load; bad ones fail with one line naming file/line/column."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from flexland.cli import main as cli_main
from flexland.errors import UserInputError
from flexland.systems.registry import get_system
from flexland.validation.campaign import load_campaign, parse_peak_key

TOML = """case = "drop_rig"
[[run]]
file = "run_01.csv"
role = "calibrate"
[run.condition]
"drop.touchdown_velocity_m_s" = 2.0
"""


def _write(d: Path, csv_text: str, toml: str = TOML) -> Path:
    d.mkdir(parents=True, exist_ok=True)
    (d / "campaign.toml").write_text(toml)
    (d / "run_01.csv").write_text(csv_text)
    return d


def _good_csv(n: int = 50) -> str:
    t = np.arange(n) * 5e-4
    rows = "\n".join(f"{a:.6f},{np.sin(a * 50):.6f},{a:.6f}" for a in t)
    return "time,accel,stroke\n" + rows + "\n"


def test_valid_campaign_loads(tmp_path):
    c = load_campaign(_write(tmp_path / "c", _good_csv()))
    (run,) = c.runs
    assert run.role == "calibrate" and run.condition == {"drop.touchdown_velocity_m_s": 2.0}
    assert set(run.channels) == {"accel", "stroke"} and len(run.time_s) == 50


def _rows(csv_text: str) -> list:
    return csv_text.strip().split("\n")


@pytest.mark.parametrize("mutate, expect", [
    (lambda r: ["t,accel,stroke"] + r[1:], ["run_01.csv", "line 1", "time"]),
    (lambda r: [r[0].replace("accel", "acceleration")] + r[1:], ["run_01.csv", "column 2", "acceleration"]),
    (lambda r: r[:6] + [r[5]] + r[7:], ["run_01.csv", "line 7", "duplicated time"]),
    (lambda r: r[:6] + [r[4]] + r[7:], ["run_01.csv", "line 7", "non-monotonic"]),
    (lambda r: r[:9] + [r[9].split(",")[0] + ",nan," + r[9].split(",")[2]] + r[10:],
     ["run_01.csv", "line 10", "accel", "NaN"]),
    (lambda r: r[:9] + [r[9].split(",")[0] + ",abc," + r[9].split(",")[2]] + r[10:],
     ["run_01.csv", "line 10", "accel", "not a number"]),
    (lambda r: [], ["run_01.csv", "empty file"]),
])
def test_bad_csv_one_line_error(tmp_path, mutate, expect):
    rows = mutate(_rows(_good_csv()))
    d = _write(tmp_path / "c", "\n".join(rows) + ("\n" if rows else ""))
    with pytest.raises(UserInputError) as exc:
        load_campaign(d)
    msg = str(exc.value)
    assert "\n" not in msg
    for word in expect:
        assert word in msg, msg


@pytest.mark.parametrize("toml, expect", [
    (TOML.replace('"drop.touchdown_velocity_m_s"', '"drop.touchdown_speed"'),
     ["campaign.toml", "run 1", "drop.touchdown_speed"]),
    (TOML.replace('role = "calibrate"', 'role = "training"'), ["campaign.toml", "run 1", "training"]),
    (TOML.replace('case = "drop_rig"', 'case = "no_such_case"'), ["campaign.toml", "no_such_case"]),
    (TOML.replace('= 2.0', '= -3.0'), ["campaign.toml", "run 1", "touchdown_velocity_m_s"]),
    (TOML.replace('file = "run_01.csv"', 'file = "missing.csv"'), ["missing.csv", "not found"]),
    (TOML + '[sensors]\nforce = {lowpass_hz = 300}\n', ["campaign.toml", "sensors", "force"]),
])
def test_bad_toml_one_line_error(tmp_path, toml, expect):
    d = _write(tmp_path / "c", _good_csv(), toml)
    with pytest.raises(UserInputError) as exc:
        load_campaign(d)
    msg = str(exc.value)
    assert "\n" not in msg
    for word in expect:
        assert word in msg, msg


def test_cli_bad_campaign_exit_2_one_line(tmp_path, capsys):
    d = _write(tmp_path / "c", _good_csv().replace("time,", "zeit,"))
    assert cli_main(["diagnose", str(d), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "run_01.csv" in err and "time" in err


def test_peaks_campaign_inline_and_table(tmp_path):
    d = tmp_path / "p"
    d.mkdir()
    (d / "campaign.toml").write_text(
        'case = "drop_rig"\npeaks_file = "peaks.csv"\n[[run]]\nname = "a"\nrole = "calibrate"\n'
        'peaks = {peak_accel_g = 3.1, max_stroke_m = 0.133}\n')
    (d / "peaks.csv").write_text("name,role,peak_accel_g,peak_strut_force_n,drop.touchdown_velocity_m_s\n"
                                 "b,validate,2.5,45000,1.5\n")
    c = load_campaign(d)
    a, b = c.runs
    assert a.is_peaks and a.peaks == {"peak_accel_g": 3.1, "max_stroke_m": 0.133}
    assert b.role == "validate" and b.condition == {"drop.touchdown_velocity_m_s": 1.5}
    assert b.peaks["peak_strut_force_n"] == 45000.0
    (d / "peaks.csv").write_text("name,role,peak_accel_gee\nb,validate,2.5\n")
    with pytest.raises(UserInputError, match="peaks.csv: line 1, column 3: unknown peak key"):
        load_campaign(d)


def _peak(key, system="drop_rig"):
    m = parse_peak_key(key, get_system(system))
    return None if m is None else (m.channel, m.reduce, 1.0 / m.scale)


def test_peak_keys():
    assert _peak("peak_accel_g") == ("accel", "max", 9.80665)
    assert _peak("peak_strut_force_1_n", "rlv_lander") == ("strut_force_1", "max", 1.0)
    assert _peak("max_stroke_m")[0] == "stroke"
    assert _peak("peak_speed_m") is None
    # resolved against the system's declarations: the rig has no legs, units must match
    assert _peak("peak_strut_force_1_n") is None
    assert _peak("peak_stroke_n") is None
    assert _peak("peak_strut_force_n", "rlv_lander")[0] == "strut_force_1"  # headline: leg No. 1
    assert _peak("max_ground_force_3_n", "rlv_lander") == ("ground_force_3", "max", 1.0)


def test_undeclared_peak_key_and_channel_name_file_key_and_expectation(tmp_path):
    d = _write(tmp_path / "c", _good_csv().replace("accel,stroke", "accel,stroke_1"))
    with pytest.raises(UserInputError) as exc:
        load_campaign(d)
    msg = str(exc.value)
    assert "run_01.csv" in msg and "'stroke_1'" in msg and "system drop_rig declares" in msg
    assert "\n" not in msg
    (d / "campaign.toml").write_text('case = "drop_rig"\n[[run]]\nname = "a"\n'
                                     'peaks = {peak_strut_force_2_n = 5e4}\n')
    with pytest.raises(UserInputError) as exc:
        load_campaign(d)
    msg = str(exc.value)
    assert "campaign.toml: run 1" in msg and "peak_strut_force_2_n" in msg
    assert "peak_accel_g" in msg and "\n" not in msg


def test_seed000_table2_campaign_loads():
    root = Path(__file__).resolve().parents[2]
    c = load_campaign(root / "cases" / "campaigns" / "seed000_table2")
    peaks = {r.name: r.peaks for r in c.runs}
    assert peaks["all_legs"]["peak_accel_g"] == 2.91 and peaks["2_2"]["max_stroke_m"] == 0.1199
    assert {r.role for r in c.runs} == {"calibrate", "validate"}
