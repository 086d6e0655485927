"""Independent reference solvers (scipy ``solve_ivp``), registered as engine ``"scipy"``.

They share only the force laws and the equations of motion with the exudyn models, not the
engine: the drop rig's DOPRI reference (model ``"rigid"``, tight tolerances) and a model
variant the diagnosis catalog does not parameterise (``"rate_dependent_gas"``), the truth
model of hidden-effect tests. One module per system, as in every engine."""
