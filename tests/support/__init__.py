"""Test-only models shared by the tests and ``benchmarks/`` (never imported by ``flexland``):
``fem_testing`` (small scikit-fem Craig-Bampton beams, full static reference solves) and
``ffrf_testmodels`` (small exudyn models around one flexible body). Import them as
``tests.support.<module>`` from the repository root (pytest's ``pythonpath = ["."]``)."""
