"""The registry, channel families and the result sidecar."""
from __future__ import annotations

import numpy as np
import pytest

from flexland.errors import UserInputError
from flexland.results import ChannelSpec, Result, member_name
from flexland.systems.registry import all_systems, get_system
from flexland.systems.spec import Metric, SystemSpec, replace_dotted


def test_unknown_system_is_a_one_line_error_with_a_suggestion():
    with pytest.raises(UserInputError) as err:
        get_system("drop_rg", "case.toml")
    msg = str(err.value)
    assert "key 'system' = 'drop_rg'" in msg and "did you mean 'drop_rig'" in msg and "\n" not in msg
    with pytest.raises(UserInputError):
        get_system(["drop_rig"])  # unhashable: still one line


def test_family_members_and_lookup():
    fam = ChannelSpec("adapter_force", "N", "adapter i normal force", count=12)
    assert fam.members()[0] == member_name("adapter_force", 1) and len(fam.members()) == 12
    spec = get_system("rlv_lander")
    assert spec.family("strut_force") == tuple(member_name("strut_force", i) for i in (1, 2, 3, 4))
    assert spec.family("accel") == ("accel",)
    assert spec.channel_spec(member_name("stroke", 3)).count == 4
    with pytest.raises(KeyError):
        spec.channel_spec("no_such_channel")


def test_expected_channels_follow_model_and_condition():
    spec = get_system("rlv_lander")
    from flexland.case import load_case

    land = load_case("rlv_all_legs")
    rigid, flexible = spec.expected_channels("rigid", land), spec.expected_channels("flexible", land)
    gauge = member_name("strut_gauge_force", 1)
    assert gauge not in rigid and gauge in flexible
    assert "deck_heave" not in flexible
    assert "deck_heave" in spec.expected_channels("rigid", load_case("rlv_sea_1_2_1"))


def test_result_sidecar_round_trip_keeps_units_meanings_and_families(tmp_path):
    fam = ChannelSpec("leg_rotation", "rad", "rotation of leg i", count=3)
    acc = ChannelSpec("accel", "m/s^2", "body acceleration")
    t = np.linspace(0, 1, 11)
    chans = {"accel": np.sin(t), **{n: (i + 1) * t for i, n in enumerate(fam.members())}}
    specs = {"accel": acc, **{n: fam for n in fam.members()}}
    res = Result(t, chans, {n: s.unit for n, s in specs.items()}, {"engine": "x"}, specs)
    res.save(tmp_path, case_hash="abc")
    back = Result.load(tmp_path)
    assert back.units == res.units and back.meta["engine"] == "x"
    assert back.family("leg_rotation") == list(fam.members())
    assert back.meaning(fam.members()[1]) == "rotation of leg i"
    np.testing.assert_allclose(back[fam.members()[2]], chans[fam.members()[2]], rtol=1e-8)
    (tmp_path / "result.json").write_text("[]")
    with pytest.raises(UserInputError):
        Result.load(tmp_path)


def test_spec_rejects_duplicate_channels_and_bad_reductions():
    with pytest.raises(ValueError):
        Metric("x", "accel", "x", "g", reduce="median")
    c = ChannelSpec("accel", "m/s^2", "a")
    with pytest.raises(ValueError):
        SystemSpec(name="x", case_class=object, models=("rigid",), channels=(c, c), headline=(),
                   impact_energy_j=lambda case: 1.0, gravity_key="g")


def test_every_registered_system_declares_energy_and_a_default_case():
    for spec in all_systems().values():
        assert "energy_error" in spec.channel_units(), spec.name
        assert spec.default_case and spec.headline, spec.name


def test_replace_dotted_builds_a_new_frozen_case():
    from flexland.case import load_case

    case = load_case("drop_rig")
    new = replace_dotted(case, "buffer.polytropic_exponent", 1.3)
    assert new.buffer.polytropic_exponent == 1.3 and case.buffer.polytropic_exponent != 1.3
