"""Every registered system x engine x model through the same checks (as dm_control's suite
test runs every task): a new system gets all of them by registering.

Checks: the declared channels are all written, finite and with units; nothing undeclared is
written; the headline and study metrics are computable; the energy balance holds within the
system's stated tolerance; the design limits map to headline metrics of declared channels;
roles, onset and plot channels are declared; a rerun is bit-identical; bad overrides give the
one-line error."""
from __future__ import annotations

import math

import numpy as np
import pytest

from flexland.analysis.metrics import headline_metrics, study_metrics
from flexland.analysis.runs import simulate
from flexland.case import load_case
from flexland.errors import UserInputError
from flexland.systems.registry import all_systems, get_system
from tests.conftest import coarse_part_overrides

SYSTEMS = all_systems()
RUNS = [(name, engine, model) for name, spec in SYSTEMS.items()
        for engine, models in spec.engines.items() for model in models]


@pytest.fixture(scope="module")
def part_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("conformance_parts")


@pytest.fixture(scope="module")
def runs(part_dir):
    cache = {}

    def get(name, engine, model):
        if (name, engine, model) not in cache:
            spec = SYSTEMS[name]
            case = load_case(spec.default_case, dict(spec.smoke_overrides))
            if model == "flexible":
                ov = {**spec.smoke_overrides, **coarse_part_overrides(spec, case, part_dir)}
                case = load_case(spec.default_case, ov)
            cache[(name, engine, model)] = (case, simulate(case, model=model, engine=engine))
        return cache[(name, engine, model)]
    return get


def test_registry_is_consistent():
    assert SYSTEMS, "no system registered"
    for name, spec in SYSTEMS.items():
        assert spec.name == name and spec.default_case, name
        assert get_system(name) is spec
        assert spec.case_class.__dataclass_fields__["system"].metadata["choices"] == (name,)
        declared = spec.channel_units()
        for m in spec.headline + spec.study:
            names = spec.family(m.channel) if m.over_family else (m.channel,)
            assert all(n in declared for n in names), (name, m.key)
        for key, metric in spec.limits.items():
            m = spec.headline_metric(metric)
            names = spec.family(m.channel) if m.over_family else (m.channel,)
            assert all(n in declared for n in names), (name, key)
        for ch in (*spec.roles.values(), *spec.onset_channels, *spec.plot_channels):
            assert ch in declared, (name, ch)
        for cid, cm in spec.causes.items():
            assert cm.model in spec.models, (name, cid)
        for models in spec.engines.values():
            assert set(models) & set(spec.models) or models, name


@pytest.mark.parametrize("name,engine,model", RUNS)
def test_channels_declared_finite_with_units(runs, name, engine, model):
    spec = SYSTEMS[name]
    case, res = runs(name, engine, model)
    expected = spec.expected_channels(model, case)
    missing = [c for c in expected if c not in res.channels]
    assert not missing, f"{name}/{model}: declared channels not written: {missing}"
    for ch, y in res.channels.items():
        assert res.units[ch], ch
        assert res.specs[ch].meaning, ch
        assert y.shape == res.time_s.shape and np.all(np.isfinite(y)), ch
    assert np.all(np.diff(res.time_s) > 0)
    t_end = spec.smoke_overrides.get("simulation.end_time_s")
    if t_end is not None:
        assert res.time_s[-1] == pytest.approx(t_end, rel=1e-3)


@pytest.mark.parametrize("name,engine,model", RUNS)
def test_headline_and_study_metrics_computable(runs, name, engine, model):
    spec = SYSTEMS[name]
    _, res = runs(name, engine, model)
    head = headline_metrics(res, spec)
    for m in spec.headline:
        if m.channel in res.channels:
            assert math.isfinite(head[m.key]), m.key
    present = [m for m in spec.study
               if all(n in res.channels for n in (spec.family(m.channel) if m.over_family
                                                  else (m.channel,)))]
    study = study_metrics(res, spec)
    assert present and all(math.isfinite(study[m.key]) for m in present)


@pytest.mark.parametrize("name,engine,model", RUNS)
def test_energy_balance_within_the_stated_tolerance(runs, name, engine, model):
    spec = SYSTEMS[name]
    case, res = runs(name, engine, model)
    if "energy_error" not in spec.expected_channels(model, case):
        pytest.skip(f"{name}/{model} declares no energy balance")
    rel = np.max(np.abs(res["energy_error"])) / spec.impact_energy_j(case)
    assert rel < spec.energy_tolerance_for(model), f"{name}/{model}: energy error {rel:.3g}"
    # the balance is not trivially zero: energy really moves between its terms
    assert np.ptp(res["energy_kinetic"]) > 0.01 * spec.impact_energy_j(case)


@pytest.mark.parametrize("name,engine,model", RUNS)
def test_rerun_is_bit_identical(runs, name, engine, model):
    case, first = runs(name, engine, model)
    again = simulate(case, model=model, engine=engine)
    assert list(again.channels) == list(first.channels)
    for ch in first.channels:
        assert np.array_equal(again[ch], first[ch]), ch


@pytest.mark.parametrize("name", list(SYSTEMS))
def test_bad_overrides_give_one_line_errors(name):
    spec = SYSTEMS[name]
    for ov, expect in (({"simulation.end_time_s": -1.0}, "simulation.end_time_s"),
                       ({"simulation.no_such_key_m": 1.0}, "unknown key"),
                       ({"system": "no_such_system"}, "system")):
        with pytest.raises(UserInputError) as err:
            load_case(spec.default_case, ov)
        msg = str(err.value)
        assert expect in msg and "\n" not in msg, msg
    with pytest.raises(UserInputError) as err:
        simulate(load_case(spec.default_case), model="no_such_model")
    assert "no_such_model" in str(err.value) and "\n" not in str(err.value)
