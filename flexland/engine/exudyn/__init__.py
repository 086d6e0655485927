"""exudyn backend: the only package of flexland that imports exudyn.

One builder module per system, named like the system (``drop_rig.py``, ``rlv_lander.py``),
each exposing ``simulate(case, model, progress, options)`` built on the shared run
skeleton :func:`flexland.engine.exudyn.runner.run`."""
