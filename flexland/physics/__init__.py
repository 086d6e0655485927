"""Pure force laws (numpy, no exudyn). Every law takes an optional ``xp`` math namespace
(default :mod:`numpy`) so that the same branch-free expression can be evaluated on numpy
arrays or recorded as an exudyn symbolic expression (see ``flexland.engine.exudyn.symbolic_ops``).
"""
