"""Case inheritance (``extends``), its one-line errors, and the resolved-case TOML round trip."""
import dataclasses
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from flexland.case import (load_case, merge_tables, read_toml, resolve_case_raw,
                           resolved_case_toml, write_resolved_case)
from flexland.errors import UserInputError

REPO = Path(__file__).resolve().parents[2]
CASE_FILES = sorted(p.name for p in (REPO / "cases").glob("*.toml"))
BEFORE = REPO / "tests" / "data" / "cases_before_inheritance"
SHORT_CASES = ("rlv_1_2_1", "rlv_2_2", "rlv_sea_1_2_1")


def _write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def _rig_parent(tmp_path: Path) -> Path:
    """A copy of the reference rig whose relative part path still resolves (absolute)."""
    text = (REPO / "cases" / "drop_rig.toml").read_text().replace(
        '"../fem_meshes/rig_strut.toml"', f'"{REPO / "fem_meshes" / "rig_strut.toml"}"')
    return _write(tmp_path / "rig.toml", text)


def _error(source, overrides=()) -> str:
    with pytest.raises(UserInputError) as exc:
        load_case(source, overrides)
    msg = str(exc.value)
    assert "\n" not in msg and "Traceback" not in msg
    return msg


# --- merge semantics ----------------------------------------------------------------------

def test_merge_tables_semantics():
    parent = {"a": 1, "t": {"x": 1, "y": [1, 2], "sub": {"p": 1, "q": 2}}, "arr": [1, 2, 3],
              "s": {"k": 1}}
    child = {"b": 2, "t": {"y": [9], "sub": {"q": 20}, "new": 3}, "arr": [7], "s": 5}
    merged = merge_tables(parent, child)
    assert merged == {"a": 1, "b": 2, "arr": [7], "s": 5,
                      "t": {"x": 1, "y": [9], "sub": {"p": 1, "q": 20}, "new": 3}}
    # inputs untouched, result shares nothing with them
    assert parent["t"]["sub"] == {"p": 1, "q": 2} and child["t"]["sub"] == {"q": 20}
    merged["t"]["sub"]["p"] = 99
    assert parent["t"]["sub"]["p"] == 1


def test_child_overrides_parent_keys(tmp_path):
    _rig_parent(tmp_path)
    child = _write(tmp_path / "child.toml", 'extends = "rig.toml"\nname = "child"\n'
                   "[carriage]\nmass_kg = 1000.0\n[buffer]\nseal_friction_n = 123.0\n")
    case, parent = load_case(child), load_case(tmp_path / "rig.toml")
    assert case.name == "child" and case.carriage.mass_kg == 1000.0
    assert case.buffer.seal_friction_n == 123.0
    # the rest of [buffer] is inherited: only the two keys (and name) differ
    assert dataclasses.replace(case.buffer, seal_friction_n=parent.buffer.seal_friction_n) == parent.buffer
    assert dataclasses.replace(case, name=parent.name, carriage=parent.carriage,
                               buffer=parent.buffer) == parent
    raw, where, base_dir = resolve_case_raw(child)
    assert "extends" not in raw and where == str(child) and base_dir == tmp_path.resolve()


def test_three_level_chain_and_subdirectories(tmp_path):
    _rig_parent(tmp_path)
    _write(tmp_path / "mid" / "b.toml", 'extends = "../rig.toml"\n[drop]\ntouchdown_velocity_m_s = 2.5\n'
           "[buffer]\nseal_friction_n = 200.0\n")
    c = _write(tmp_path / "deep" / "c.toml", 'extends = "../mid/b.toml"\n[buffer]\nseal_friction_n = 250.0\n')
    case = load_case(c)
    assert case.drop.touchdown_velocity_m_s == 2.5          # from b
    assert case.buffer.seal_friction_n == 250.0             # c over b over rig
    assert case.carriage.mass_kg == 1300.0                  # from rig
    assert case.source_dir == str((tmp_path / "deep").resolve())


def test_parent_part_path_resolves_from_the_parent(tmp_path):
    """A relative part path set in a parent means what it says there, wherever the child is;
    one the child sets itself still resolves from the child's folder."""
    part = (REPO / "fem_meshes" / "rig_strut.toml").resolve()
    child = _write(tmp_path / "deep" / "c.toml",
                   f'extends = "{REPO / "cases" / "drop_rig.toml"}"\n[carriage]\nmass_kg = 1000.0\n')
    case = load_case(child)
    assert (Path(case.source_dir) / case.structure.part).resolve() == part
    own = _write(tmp_path / "deep" / "own.toml", f'extends = "{REPO / "cases" / "drop_rig.toml"}"\n'
                 '[structure]\npart = "my_part.toml"\n')
    assert load_case(own).structure.part == "my_part.toml"
    # the same folder: the path text is unchanged
    sibling = load_case(REPO / "cases" / "rlv_1_2_1.toml")
    assert sibling.leg.strut_part == load_case(REPO / "cases" / "rlv_all_legs.toml").leg.strut_part


def test_extends_by_case_name(tmp_path, monkeypatch):
    monkeypatch.chdir(REPO)               # a case name resolves like resolve_case_path
    c = _write(tmp_path / "c.toml", 'extends = "rlv_all_legs"\nname = "c"\n[touchdown]\nvertical_velocity_m_s = 1.5\n')
    case = load_case(c, ["simulation.end_time_s=0.1"])
    assert case.touchdown.vertical_velocity_m_s == 1.5 and case.name == "c"
    assert case.vehicle == load_case(REPO / "cases" / "rlv_all_legs.toml").vehicle


def test_overrides_apply_after_merge(tmp_path):
    _rig_parent(tmp_path)
    child = _write(tmp_path / "child.toml", 'extends = "rig.toml"\n[carriage]\nmass_kg = 1000.0\n')
    case = load_case(child, ["carriage.mass_kg=900", "buffer.seal_friction_n=111"])
    assert case.carriage.mass_kg == 900.0 and case.buffer.seal_friction_n == 111.0
    assert load_case(child, {"carriage.mass_kg": 800.0}).carriage.mass_kg == 800.0


def test_raw_dict_extends_relative_to_cwd(tmp_path, monkeypatch):
    _rig_parent(tmp_path)
    monkeypatch.chdir(tmp_path)
    case = load_case({"extends": "rig.toml", "footpad": {"mass_kg": 25.0}}, ["drop.gravity_m_s2=9.8"])
    assert case.footpad.mass_kg == 25.0 and case.drop.gravity_m_s2 == 9.8
    assert case.carriage.mass_kg == 1300.0 and case.source_dir == str(tmp_path)
    source = {"extends": "rig.toml"}
    resolve_case_raw(source)
    assert source == {"extends": "rig.toml"}                # the caller's dict is not modified


# --- errors: one line, naming file, key, value and expectation ----------------------------

def test_missing_parent(tmp_path):
    c = _write(tmp_path / "c.toml", 'extends = "nope.toml"\n')
    msg = _error(c)
    assert msg.startswith(f"{c}: key 'extends' = 'nope.toml': no such file")
    assert str(tmp_path / "nope.toml") in msg and "expected" in msg


def test_missing_parent_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    c = _write(tmp_path / "c.toml", 'extends = "nope"\n')
    assert "key 'extends' = 'nope': no such file or case name" in _error(c)


@pytest.mark.parametrize("value", ["3", "[\"a.toml\"]", "true", "\"\"", "{ file = \"a.toml\" }"])
def test_non_string_extends(tmp_path, value):
    c = _write(tmp_path / "c.toml", f"extends = {value}\n")
    msg = _error(c)
    shown = repr(tomllib.loads(f"v = {value}")["v"])
    assert msg.startswith(f"{c}: key 'extends' = {shown}: expected a case file path")


def test_cycle_is_named(tmp_path):
    a = _write(tmp_path / "a.toml", 'extends = "b.toml"\n')
    _write(tmp_path / "b.toml", 'extends = "a.toml"\n')
    msg = _error(a)
    assert msg.startswith(f"{tmp_path / 'b.toml'}: key 'extends' = 'a.toml': cycle ")
    assert "a.toml -> b.toml -> a.toml" in msg


def test_self_and_longer_cycles(tmp_path):
    s = _write(tmp_path / "s.toml", 'extends = "s.toml"\n')
    assert "cycle s.toml -> s.toml" in _error(s)
    _write(tmp_path / "x" / "p.toml", 'extends = "../q.toml"\n')
    _write(tmp_path / "q.toml", 'extends = "r"\n')                 # a name beside the file
    _write(tmp_path / "r.toml", 'extends = "x/p.toml"\n')
    msg = _error(tmp_path / "q.toml")
    assert "cycle q.toml -> r.toml -> x/p.toml -> q.toml" in msg


def test_cycle_from_raw_dict(tmp_path, monkeypatch):
    _write(tmp_path / "a.toml", 'extends = "b.toml"\n')
    _write(tmp_path / "b.toml", 'extends = "a.toml"\n')
    monkeypatch.chdir(tmp_path)
    assert "cycle a.toml -> b.toml -> a.toml" in _error({"extends": "a.toml"})


def test_bad_parent_toml_names_the_parent(tmp_path):
    _write(tmp_path / "p.toml", "system = [\n")
    c = _write(tmp_path / "c.toml", 'extends = "p.toml"\n')
    assert _error(c).startswith(f"{(tmp_path / 'p.toml').resolve()}: not valid TOML")


def test_read_toml_binary_and_non_utf8(tmp_path):
    p = tmp_path / "bin.toml"
    p.write_bytes(b"system = \"drop_rig\"\n\xff\xfe\x00\x01")
    with pytest.raises(UserInputError) as exc:
        read_toml(p)
    msg = str(exc.value)
    assert msg.startswith(f"{p}: byte 0xff at offset 20: expected a UTF-8 text") and "\n" not in msg
    p.write_bytes("\ufeffsystem = \"drop_rig\"\n".encode("utf-8"))  # a BOM is accepted
    assert read_toml(p) == {"system": "drop_rig"}


def test_cli_error_is_one_line(tmp_path):
    a = _write(tmp_path / "a.toml", 'extends = "b.toml"\n')
    _write(tmp_path / "b.toml", 'extends = "a.toml"\n')
    r = subprocess.run([sys.executable, "-m", "flexland.cli", "run", str(a), "--out", str(tmp_path / "o")],
                       capture_output=True, text=True, timeout=120, cwd=REPO)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in r.stderr
    assert "key 'extends' = 'a.toml': cycle a.toml -> b.toml -> a.toml" in lines[0]
    assert not (tmp_path / "o").exists()


# --- the resolved case --------------------------------------------------------------------

@pytest.mark.parametrize("name", CASE_FILES)
def test_resolved_round_trip(name, tmp_path):
    case = load_case(REPO / "cases" / name)
    text = resolved_case_toml(case)
    assert text.startswith("# Resolved case ") and not text.splitlines()[1].startswith("#")
    doc = tomllib.loads(text)
    assert "source_dir" not in doc and "extends" not in doc and doc["system"] == case.system
    out = write_resolved_case(case, tmp_path)
    assert out == tmp_path / "case.resolved.toml" and out.read_text() == text
    assert not list(tmp_path.glob("*.partial"))
    # loaded from another directory only the loader-set source_dir differs; placed in the
    # case's own directory (where its relative part paths resolve) the case is equal
    again = load_case(out)
    assert again.source_dir == str(tmp_path.resolve())
    assert dataclasses.replace(again, source_dir=case.source_dir) == case


def test_resolved_has_every_key_and_no_none(tmp_path):
    case = load_case(REPO / "cases" / "drop_rig.toml")       # omits [reference] and defaults
    doc = tomllib.loads(resolved_case_toml(case))
    assert "reference" not in doc                            # None: omitted
    assert doc["simulation"]["solver"] == case.simulation.solver  # a default, written out
    assert "peak_accel_g" not in doc["limits"]               # a None inside a table

    def count(obj):
        return sum(count(getattr(obj, f.name)) if dataclasses.is_dataclass(getattr(obj, f.name))
                   else getattr(obj, f.name) is not None for f in dataclasses.fields(obj))

    def count_doc(d):
        return sum(count_doc(v) if isinstance(v, dict) else 1 for v in d.values())

    assert count_doc(doc) == count(case) - 1                 # all but source_dir


def test_short_cases_equal_the_long_ones():
    """The shortened lander cases (``extends``) load to the same dataclasses as the long files
    they replaced: ``tests/data/cases_before_inheritance`` holds those long files' resolved TOML
    (written by ``resolved_case_toml`` from the files at commit f29b6c1), loaded here with the
    source directory of the new files (their relative part paths resolve from ``cases/``)."""
    # deliberate changes since (issue 14): provenance labels, the Adams default modal damping,
    # conditions 2-3 realised by a leg step instead of a 3 deg tilt, and the footpad part the
    # meshed-pad option reads (the cases keep footpad.model = "rigid")
    # and (session 5) the flexible legs' numerical settings: 12 modes per part (converged once
    # the legs carry their axial-force terms) and the flexible Newton limit 12 (issue 16)
    issue14 = {"leg.damping_scheme": "adams_default",
               "footpad.part": "../fem_meshes/rlv_footpad.toml",
               "leg.n_modes": 12, "leg.flexible_newton_max_iterations": 12}
    for name in SHORT_CASES:
        new = load_case(REPO / "cases" / f"{name}.toml")
        changes = dict(issue14)
        if name in ("rlv_1_2_1", "rlv_2_2"):
            changes.update({"touchdown.pitch_deg": 0.0, "touchdown.leg_height_step_m": 0.02})
        if name == "rlv_sea_1_2_1":  # issue 18: the sea run ends at its outcome (<= 20 s)
            changes["simulation.end_time_s"] = 20.0
        old = load_case(BEFORE / f"{name}.resolved.toml", changes)
        old = dataclasses.replace(old, source_dir=new.source_dir, provenance=new.provenance,
                                  description=new.description)
        assert old == new, name
        assert new.source_dir == str((REPO / "cases").resolve())
