"""flexland benchmark suite: ``python -m benchmarks [--smoke] --out DIR``.

Each ``bench_*.py`` module exposes ``run(smoke: bool) -> list[dict]``; a figure is
``{"name", "value", "unit", "definition", "target"}`` plus optional ``"kind"``
("speed" or "accuracy") and ``"limit"`` ({"max": x} / {"min": x}) for accuracy figures,
which the runner checks. Speed figures are ratios measured within one run and are never
asserted (the machine is shared and noisy).
"""
