"""The reference drop rig in exudyn: 1-D masses on coordinate nodes, buffer and ground
contact as CoordinateSpringDamper user functions (compiled symbolic by default, the Python
law as the readable reference), gravity as coordinate loads."""
from __future__ import annotations

import exudyn as exu
import exudyn.itemInterface as ei

from flexland.engine.exudyn import runner
from flexland.engine.exudyn.drop_rig_flexible import build_model as build_flexible
from flexland.engine.exudyn.symbolic_ops import coordinate_spring_force_function
from flexland.physics import contact, oleo
from flexland.results import Result
from flexland.systems import drop_rig

DIVERGENCE_HINT = ("likely cause: a stiffness or step size out of range (end stop / ground "
                   "stiffness too high for simulation.step_s) or a stroke beyond the gas column")


def _add_mass(mbs, mass_kg: float, v0: float, gravity: float):
    node = mbs.AddNode(ei.Node1D(referenceCoordinates=[0.0], initialCoordinates=[0.0],
                                 initialVelocities=[v0]))
    mbs.AddObject(ei.ObjectMass1D(nodeNumber=node, mass=mass_kg))
    marker = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=node, coordinate=0))
    mbs.AddLoad(ei.LoadCoordinate(markerNumber=marker, load=mass_kg * gravity))
    return node, marker


def build(case: drop_rig.DropRigCase):
    """Return (SystemContainer, mbs, nodes dict, keep-alive list)."""
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    g, v0 = case.drop.gravity_m_s2, case.drop.touchdown_velocity_m_s
    bp, gp = case.buffer.params(), case.ground.params()
    path = case.simulation.force_path
    keep = []

    n_car, m_car = _add_mass(mbs, case.carriage.mass_kg, v0, g)
    n_pad, m_pad = _add_mass(mbs, case.footpad.mass_kg, v0, g)
    nodes = {"carriage": n_car, "footpad": n_pad, "structure": n_car}
    m_top = m_car
    if case.structure.compliance_m_n > 0:
        n_str, m_str = _add_mass(mbs, case.structure.modal_mass_kg, v0, g)
        nodes["structure"] = n_str
        k, c = drop_rig.series_stiffness_damping(case)
        # markers [structure, carriage]: displacement x1 - x3 = series spring compression
        mbs.AddObject(ei.CoordinateSpringDamper(markerNumbers=[m_str, m_car], stiffness=k,
                                                damping=c))
        m_top = m_str

    # buffer: markers [footpad, top] -> displacement = x_top - x_pad = stroke s
    buffer_uf = coordinate_spring_force_function(
        lambda s, v, xp: oleo.buffer_force_n(s, v, bp, xp), path=path, mbs=mbs)
    keep.append(buffer_uf)
    mbs.AddObject(ei.CoordinateSpringDamper(markerNumbers=[m_pad, m_top],
                                            springForceUserFunction=buffer_uf))

    # ground contact: markers [ground, footpad] -> displacement = x_pad = penetration g
    n_gnd = mbs.AddNode(ei.NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
    m_gnd = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=n_gnd, coordinate=0))
    ground_uf = coordinate_spring_force_function(
        lambda x, v, xp: contact.impact_force_n(x, v, gp, xp), path=path, mbs=mbs)
    keep.append(ground_uf)
    mbs.AddObject(ei.CoordinateSpringDamper(markerNumbers=[m_gnd, m_pad],
                                            springForceUserFunction=ground_uf))
    return sc, mbs, nodes, keep


def _add_state_sensors(mbs, node):
    return [mbs.AddSensor(ei.SensorNode(nodeNumber=node, storeInternal=True, outputVariableType=ov))
            for ov in (exu.OutputVariableType.Coordinates, exu.OutputVariableType.Coordinates_t)]


def build_model(case: drop_rig.DropRigCase) -> runner.BuiltModel:
    """The rigid rig (2 DOF, or 3 with the lumped series structure) with its sensors."""
    sc, mbs, nodes, keep = build(case)
    sensors = {name: _add_state_sensors(mbs, n) for name, n in nodes.items()
               if name != "structure" or n != nodes["carriage"]}

    def states(name):
        t, x = runner.sensor_values(mbs, sensors[name][0])
        _, v = runner.sensor_values(mbs, sensors[name][1])
        return t, x[:, 0], v[:, 0]

    def read_channels():
        t, x1, v1 = states("carriage")
        _, x2, v2 = states("footpad")
        x3, v3 = (states("structure")[1:] if "structure" in sensors else (x1, v1))
        runner.check_finite("stroke", t, x3 - x2, case.buffer.air_height_m, DIVERGENCE_HINT)
        return t, drop_rig.channels_from_states(case, t, x1, v1, x3, v3, x2, v2)

    return runner.BuiltModel(sc, mbs, read_channels, DIVERGENCE_HINT, keep=keep)


def simulate(case: drop_rig.DropRigCase, model: str = "rigid", progress: bool = False,
             options: dict | None = None) -> Result:
    """``model``: "rigid" (1-D masses) or "flexible" (CB/FFRF structure part)."""
    if model == "flexible":
        built = build_flexible(case, (options or {}).get("body"))
    else:
        built = build_model(case)
    return runner.run(built, case, model, progress)
