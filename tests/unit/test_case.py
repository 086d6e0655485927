"""Case loading: one-line errors naming key, value and expectation; overrides."""
import pytest

from flexland.case import load_case, parse_override
from flexland.errors import UserInputError


def test_load_reference_rig(repo):
    case = load_case(repo / "cases/drop_rig.toml")
    assert case.carriage.mass_kg == 1300.0
    assert case.buffer.params().max_stroke_m == 0.185


def test_embedded_default_by_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # no cases/ here: the packaged default is used
    assert load_case("drop_rig").footpad.mass_kg == 20.0


@pytest.mark.parametrize("override, fragment", [
    ("carriage.mass_kg=-1", "key 'carriage.mass_kg' = -1.0: expected > 0"),
    ("carriage.mass_kg=0", "key 'carriage.mass_kg' = 0.0: expected > 0"),
    ("buffer.air_heigth_m=0.3", "unknown key 'buffer.air_heigth_m' (did you mean 'air_height_m'?)"),
    ("buffer.air_height_m=0.1", "expected > buffer.max_stroke_m"),
    ("buffer.air_area_m2=-0.01", "key 'buffer.air_area_m2' = -0.01: expected > 0"),
    ("drop.touchdown_velocity_m_s=nan", "expected a finite number"),
    ("drop.touchdown_velocity_m_s=\"fast\"", "expected a number"),
    ("simulation.solver=\"euler\"", "expected one of"),
    ("buffer.discharge_coefficient=1.5", "expected > 0 and <= 1"),
])
def test_bad_values_one_line(repo, override, fragment):
    with pytest.raises(UserInputError) as exc:
        load_case(repo / "cases/drop_rig.toml", [override])
    msg = str(exc.value)
    assert fragment in msg and "\n" not in msg


def test_missing_key(tmp_path, repo):
    text = (repo / "cases/drop_rig.toml").read_text().replace("max_stroke_m = 0.185", "")
    p = tmp_path / "c.toml"
    p.write_text(text)
    with pytest.raises(UserInputError, match="missing key 'buffer.max_stroke_m'"):
        load_case(p)


def test_override_parsing_and_application(repo):
    assert parse_override("a.b=2.5") == ("a.b", 2.5)
    assert parse_override("a.b=word") == ("a.b", "word")
    case = load_case(repo / "cases/drop_rig.toml", {"drop.touchdown_velocity_m_s": 2.5})
    assert case.drop.touchdown_velocity_m_s == 2.5
    with pytest.raises(UserInputError, match="expected dotted.key=value"):
        parse_override("novalue")


def test_unknown_system_and_bad_toml(tmp_path):
    p = tmp_path / "c.toml"
    p.write_text('system = "drop_rigg"\n')
    with pytest.raises(UserInputError, match="did you mean 'drop_rig'"):
        load_case(p)
    p.write_text("system = [\n")
    with pytest.raises(UserInputError, match="not valid TOML"):
        load_case(p)
