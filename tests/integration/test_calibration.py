"""Calibration recovers a hidden parameter from peaks; prediction uses it without refit."""
import pytest

from flexland.api import load_case, simulate
from flexland.analysis.calibration import Parameter, calibrate, predict
from flexland.analysis.report import model_metrics
from flexland.systems.drop_rig import SYSTEM


def test_calibration_recovers_hidden_orifice_area(repo):
    case = repo / "cases/drop_rig.toml"
    short = {"simulation.end_time_s": 0.3}
    hidden = {"buffer.orifice_area_compression_m2": 2.1e-4, "buffer.precharge_pressure_pa": 1.6e6}
    reference = model_metrics(simulate(load_case(case, {**short, **hidden})), SYSTEM)
    params = [Parameter("buffer.orifice_area_compression_m2", 1.2e-4, 3.0e-4, log=True),
              Parameter("buffer.precharge_pressure_pa", 1.0e6, 2.0e6)]
    cal = calibrate(case, params, reference, overrides=short, starts=1, max_simulations=40,
                    progress=False)
    assert cal.nominal_rms_error > 0.05  # the nominal model is visibly off
    assert cal.rms_error < 0.003
    assert cal.params["buffer.orifice_area_compression_m2"] == pytest.approx(2.1e-4, rel=0.03)
    # prediction at another velocity with the fitted values, no refit
    other = {**short, "drop.touchdown_velocity_m_s": 2.5}
    truth = model_metrics(simulate(load_case(case, {**other, **hidden})), SYSTEM)
    pred, _ = predict(case, cal.params, overrides=other)
    for k in ("peak_accel_g", "max_stroke_m"):
        assert pred[k] == pytest.approx(truth[k], rel=0.01)
