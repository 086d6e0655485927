"""The lander benchmark's reference path (benchmarks/reference_paths.json) is tied to the model
data, not to solver settings (issue 16 perf4): a solver key may change (that is what the
reference check is for), a model key may not."""
from __future__ import annotations

from benchmarks.bench_lander import CASE, model_fingerprint


def test_fingerprint_ignores_solver_keys_and_comments_but_not_model_data():
    text = CASE.read_text()
    base = model_fingerprint(text)
    solver = text.replace("step_s = 1.0e-4", "step_s = 2.0e-4").replace(
        "flexible_newton_max_iterations = 12", "flexible_newton_max_iterations = 25") + "\n# note\n"
    assert solver != text
    assert model_fingerprint(solver) == base
    model = text.replace("static_coefficient = 0.6", "static_coefficient = 0.5")
    assert model != text
    assert model_fingerprint(model) != base

