"""Design-limit exceedance, Wilson interval, channel extrema metrics."""
import numpy as np
import pytest

from flexland.errors import UserInputError
from flexland.results import Result
from flexland.study.executors import channel_extrema
from flexland.study.spec import parse_metric
from flexland.study.stats import exceedance, parse_limit, wilson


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


def test_channel_extrema_over_legs_and_auto_stability_margin():
    t = np.linspace(0, 1, 11)
    r = Result(t, {"strut_force_1": np.sin(3 * t), "strut_force_2": 2 * np.sin(3 * t),
                   "stability_margin": 2.4 + t * (t - 0.8), "strut_force_rate": 9 + t},
               {"strut_force_1": "N", "stability_margin": "m"})
    vals, units = channel_extrema(r, (("max", "strut_force"), ("min", "accel")))
    assert vals["max_strut_force"] == pytest.approx(2.0 * np.sin(3 * t).max())   # envelope, no _rate
    assert np.isnan(vals["min_accel"])                                            # asked, absent
    assert vals["min_stability_margin"] == pytest.approx(2.4 - 0.16)              # automatic
    assert units == {"max_strut_force": "N", "min_stability_margin": "m"}
    assert parse_metric("absmax:accel") == ("absmax", "accel")
    with pytest.raises(UserInputError):
        parse_metric("mean:accel")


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
