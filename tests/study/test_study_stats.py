"""Design-limit exceedance, Wilson interval, channel extrema metrics."""
import numpy as np
import pytest

from flexland.errors import UserInputError
from flexland.results import ChannelSpec, Result
from flexland.study import build_spec
from flexland.study.executors import channel_extrema, metrics_from_summary
from flexland.study.spec import parse_metric
from flexland.study.stats import exceedance, parse_limit, wilson
from flexland.study.store import metric_names, metric_units, study_columns
from flexland.systems.registry import get_system

from study_helpers import CASE


def test_parse_limit_and_exceedance():
    lim = parse_limit("max_stroke_m<=0.185")
    assert (lim.metric, lim.op, lim.bound) == ("max_stroke_m", "<=", 0.185)
    e = exceedance(lim, [0.1, 0.185, 0.19, np.nan, 0.2], n_failed=1)
    assert e["n_ok"] == 4 and e["n_exceed"] == 2 and e["p_exceed"] == 0.5
    assert e["p_exceed_if_failed"] == pytest.approx(3 / 5)
    assert exceedance(parse_limit("min_stability_margin > 0"), [1.0, -0.1, 2.0])["n_exceed"] == 1
    for bad in ("peak_accel_g", "peak_accel_g=4", "<4", "peak_accel_g<four"):
        with pytest.raises(UserInputError):
            parse_limit(bad)


def test_wilson_interval_known_values():
    lo, hi = wilson(0, 24)
    assert lo == 0 and hi == pytest.approx(0.1380, abs=1e-4)
    lo, hi = wilson(5, 10)
    assert lo == pytest.approx(0.2366, abs=1e-4) and hi == pytest.approx(0.7634, abs=1e-4)


def test_channel_extrema_over_family_members():
    t = np.linspace(0, 1, 11)
    leg = ChannelSpec("strut_force", "N", "buffer force of leg i", count=2)
    r = Result(t, {"strut_force_1": np.sin(3 * t), "strut_force_2": 2 * np.sin(3 * t),
                   "stability_margin": 2.4 + t * (t - 0.8), "strut_force_rate": 9 + t},
               {"strut_force_1": "N", "stability_margin": "m"},
               specs={"strut_force_1": leg, "strut_force_2": leg,
                      "stability_margin": ChannelSpec("stability_margin", "m", "D")})
    vals, units = channel_extrema(r, (("max", "strut_force"), ("min", "accel"),
                                      ("min", "stability_margin")))
    assert vals["max_strut_force"] == pytest.approx(2.0 * np.sin(3 * t).max())   # envelope, no _rate
    assert np.isnan(vals["min_accel"])                                            # asked, absent
    assert vals["min_stability_margin"] == pytest.approx(2.4 - 0.16)              # requested
    assert units == {"max_strut_force": "N", "min_stability_margin": "m"}
    assert channel_extrema(r, ()) == ({}, {})                                     # nothing automatic
    assert parse_metric("absmax:accel") == ("absmax", "accel")
    with pytest.raises(UserInputError):
        parse_metric("mean:accel")


def test_study_metrics_and_columns_come_from_the_system_spec():
    summary = {"peaks": {"strut_force_2": {"value": 1.0}},
               "study_metrics": {"peak_accel_g": 2.5, "peak_strut_force_n": 1.2e5,
                                 "max_stroke_m": 0.1, "peak_ground_force_n": 1.3e5,
                                 "min_stability_margin": 2.4},
               "energy": {"relative_error": 1e-3}, "wall_time_s": 7.0}
    m = metrics_from_summary(summary)
    assert m == {**summary["study_metrics"], "energy_error": 1e-3}
    lead, further = study_columns(get_system("rlv_lander"))
    assert list(lead) == ["peak_accel_g", "peak_strut_force_n", "max_stroke_m",
                          "peak_ground_force_n", "energy_error"]
    assert further == {"min_stability_margin": "m"} and lead["peak_accel_g"] == "g"
    rig = study_columns(get_system("drop_rig"))
    assert rig == ({"peak_accel_g": "g", "peak_strut_force_n": "N", "max_stroke_m": "m",
                    "peak_ground_force_n": "N", "energy_error": "1 (of impact energy)"}, {})
    recs = [{"metrics": {**m, "max_stroke": 1.0}, "units": {"max_stroke": "m"}}]
    # further study metrics sort among the requested channel extrema (as before the spec)
    assert metric_names(recs, lead, further) == [*lead, "max_stroke", "min_stability_margin",
                                                 "wall_time_s"]
    assert metric_names([], *rig) == [*rig[0], "wall_time_s"]
    units = metric_units(recs, lead, further)
    assert units["max_stroke"] == "m" and units["min_stability_margin"] == "m"


def test_requested_channel_must_be_declared():
    with pytest.raises(UserInputError) as exc:
        build_spec(str(CASE), vary=["carriage.mass_kg=1200:1400:2"],
                   metrics=["min:stability_margin"])
    msg = str(exc.value)
    assert "stability_margin" in msg and "system drop_rig declares no channel" in msg
    assert "\n" not in msg
    spec = build_spec(str(CASE), vary=["carriage.mass_kg=1200:1400:2"], metrics=["max:stroke"])
    assert spec.known_metrics()[-2:] == ["wall_time_s", "max_stroke"]


def test_journal_line_cut_by_a_kill_is_dropped_and_appends_stay_clean(tmp_path):
    import json

    from flexland.study.store import JOURNAL, StudyStore

    st = StudyStore(tmp_path)
    (tmp_path / JOURNAL).write_text(json.dumps({"sample": 0, "status": "ok"}) + "\n"
                                    + '{"sample": 1, "sta')          # SIGKILL mid-write
    done = st.load_journal(3)
    assert list(done) == [0]
    with st:
        st.append({"sample": 2, "status": "failed", "reason": "x"})
    assert sorted(StudyStore(tmp_path).load_journal(3)) == [0, 2]
    assert (tmp_path / JOURNAL).read_text().count("\n") == 2


def test_two_sweeps_never_share_a_directory(tmp_path):
    from flexland.errors import UserInputError
    from flexland.study import build_spec
    from flexland.study.store import StudyStore

    from study_helpers import CASE

    spec = build_spec(str(CASE), vary=["carriage.mass_kg=1200:1400:2"])
    first = StudyStore(tmp_path)
    first.open(spec)
    with pytest.raises(UserInputError, match="another sweep is running"):
        StudyStore(tmp_path).open(spec)
    first.release()
    StudyStore(tmp_path).open(spec)          # free again


def test_channel_extremum_times_envelope_over_members():
    """tmax/tmin/tabsmax: the time of the envelope's extreme sample (where a peak lies in the
    window; the flexible sea study checks its impact windows with it)."""
    t = np.linspace(0.0, 1.0, 101)
    leg = ChannelSpec("stroke", "m", "stroke of leg i", count=2)
    r = Result(t, {"stroke_1": np.exp(-((t - 0.2) / 0.05) ** 2),           # peak 1.0 at 0.2 s
                   "stroke_2": 1.5 * np.exp(-((t - 0.7) / 0.05) ** 2)},    # peak 1.5 at 0.7 s
               {"stroke_1": "m"}, specs={"stroke_1": leg, "stroke_2": leg})
    vals, units = channel_extrema(r, (("tmax", "stroke"), ("tmin", "stroke"), ("max", "stroke"),
                                      ("tabsmax", "stroke_1")))
    assert vals["tmax_stroke"] == pytest.approx(0.7)       # the later, larger leg wins
    assert vals["max_stroke"] == pytest.approx(1.5)
    assert vals["tabsmax_stroke_1"] == pytest.approx(0.2)
    assert units["tmax_stroke"] == "s"
    assert parse_metric("tmax:stroke") == ("tmax", "stroke")
