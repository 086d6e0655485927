"""leg.flexible_newton_max_iterations (issue 16): the Newton limit of --model flexible is case
data, bounded, and reaches exudyn's settings."""
from __future__ import annotations

import exudyn as exu
import pytest

from flexland.case import load_case
from flexland.engine.exudyn.rlv_lander import configure_flexible_solver
from flexland.errors import UserInputError


def test_newton_limit_reaches_the_solver_settings(repo):
    case = load_case(repo / "cases" / "rlv_sea_1_2_1.toml", ["leg.flexible_newton_max_iterations=12"])
    assert case.leg.flexible_newton_max_iterations == 12
    assert load_case(repo / "cases" / "rlv_all_legs.toml").leg.flexible_newton_max_iterations == 12  # perf4
    s = exu.SimulationSettings()
    configure_flexible_solver(s, case.leg.flexible_newton_max_iterations)
    assert s.timeIntegration.newton.maxIterations == 12
    assert s.timeIntegration.adaptiveStep  # a failing step still halves (the limit only says when)


@pytest.mark.parametrize("value", [2, 1000])
def test_newton_limit_out_of_range_is_one_line(repo, value):
    with pytest.raises(UserInputError) as err:
        load_case(repo / "cases" / "rlv_all_legs.toml", [f"leg.flexible_newton_max_iterations={value}"])
    msg = str(err.value)
    assert "leg.flexible_newton_max_iterations" in msg and str(value) in msg and "\n" not in msg
