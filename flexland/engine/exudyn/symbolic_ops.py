"""The ``xp`` math namespace of flexland.physics, mapped onto exudyn.symbolic, so that the
numpy force laws can be recorded as compiled symbolic user functions."""
from __future__ import annotations

import exudyn

_esym = exudyn.symbolic


class SymbolicOps:
    """Duck-typed subset of numpy used by the force laws (branch-free)."""

    @staticmethod
    def maximum(a, b):
        return _esym.max(a, b)

    @staticmethod
    def minimum(a, b):
        return _esym.min(a, b)

    @staticmethod
    def abs(a):
        return _esym.abs(a)

    @staticmethod
    def sign(a):
        return _esym.sign(a)

    @staticmethod
    def tanh(a):
        return _esym.tanh(a)

    @staticmethod
    def power(a, b):
        return _esym.pow(a, b)

    @staticmethod
    def sqrt(a):
        return _esym.sqrt(a)


SYM = SymbolicOps()


def coordinate_spring_force_function(law, item_type="ObjectConnectorCoordinateSpringDamper",
                                     path="symbolic", mbs=None):
    """Wrap ``law(displacement, velocity, xp) -> force`` as a scalar spring-force user
    function (CoordinateSpringDamper, or any item with the same 8 arguments such as
    SpringDamper). ``path='python'`` gives the readable Python reference; ``'symbolic'`` records it
    with exudyn.symbolic (keep the returned object alive while the system exists)."""
    import numpy as np

    if path == "python":
        def uf_python(mbs, t, itemNumber, displacement, velocity, stiffness, damping, offset):
            return float(law(displacement, velocity, np))

        return uf_python

    def uf_symbolic(mbs, t, itemNumber, displacement, velocity, stiffness, damping, offset):
        return law(displacement, velocity, SYM)

    from exudyn.advancedUtilities import CreateSymbolicUserFunction

    return CreateSymbolicUserFunction(mbs, uf_symbolic, "springForceUserFunction",
                                      itemTypeName=item_type)
