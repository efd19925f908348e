"""The connector carrying a free body (as in a vehicle), under implicit and explicit solvers; its glue to law.py."""

from dataclasses import replace

import exudyn as exu
import exudyn.itemInterface as items
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from railsim.airspring import kernel as air
from railsim.airspring import model
from railsim.airspring.connector import AirSpringConnector
from railsim.exudyn_settings import solver_settings

GRAVITY = 9.81
HEIGHT = 0.3  # m, levelled height
DURATION, STEPS = 2.0, 2000  # s; h = 1 ms as in the vehicle


def exudyn_bounce(parameters, mass, initial_velocity, solver):
    """A body of ``mass`` resting on the spring under gravity, released moving down at ``initial_velocity``."""
    system = exu.SystemContainer()
    mbs = system.AddSystem()
    ground = mbs.AddObject(items.ObjectGround())
    marker_bogie = mbs.AddMarker(items.MarkerBodyRigid(bodyNumber=ground, localPosition=[0, 0, 0]))
    explicit = solver == exu.DynamicSolverType.RK44
    # explicit solvers need rotation-vector (Lie group) nodes, implicit ones take Euler parameters
    if explicit:
        node = mbs.AddNode(items.NodeRigidBodyRotVecLG(referenceCoordinates=[0, 0, HEIGHT, 0, 0, 0],
                                                       initialVelocities=[0, 0, -initial_velocity, 0, 0, 0]))
    else:
        node = mbs.AddNode(items.NodeRigidBodyEP(referenceCoordinates=[0, 0, HEIGHT, 1, 0, 0, 0],
                                                 initialVelocities=[0, 0, -initial_velocity, 0, 0, 0, 0]))
    body = mbs.AddObject(items.ObjectRigidBody(nodeNumber=node, mass=mass, inertia=[5e3, 5e3, 5e3, 0, 0, 0]))
    marker_body = mbs.AddMarker(items.MarkerBodyRigid(bodyNumber=body, localPosition=[0, 0, 0]))
    mbs.AddLoad(items.LoadMassProportional(markerNumber=mbs.AddMarker(items.MarkerBodyMass(bodyNumber=body)),
                                           loadVector=[0, 0, -GRAVITY]))
    # the levelling valve holds the static load m g at the levelled height
    spring = AirSpringConnector(mbs, marker_bogie, marker_body, parameters, HEIGHT, static_force=mass * GRAVITY)
    sensors = spring.add_sensors(mbs, items, storeInternal=True, writeToFile=False)
    mbs.Assemble()
    settings = solver_settings(DURATION, STEPS, DURATION / STEPS / 2)
    settings.timeIntegration.newton.relativeTolerance = 1e-8
    mbs.SolveDynamic(settings, solverType=solver)
    channels = spring.channels(mbs, sensors)
    return channels["time_s"], channels["compression_z_m"], channels


def scipy_bounce(parameters, mass, initial_velocity, time):
    """The same system from model.py alone: m z'' = m g - F_z, z the compression."""
    hs = parameters.haupt_sedlan

    def rates(t, y):
        z, z_dot, w_s, w_s_dot, z2 = y
        force = model.vertical_force(z, w_s, z2, parameters, mass * GRAVITY)
        return [z_dot, GRAVITY - force / mass, w_s_dot,
                model.air_mass_acceleration(z, w_s, w_s_dot, parameters),
                model.haupt_sedlan_rate(z, z_dot, z2, hs)]

    solution = solve_ivp(rates, (0, time[-1]), [0, initial_velocity, 0, 0, 0], method="LSODA", t_eval=time,
                         rtol=1e-10, atol=1e-12, max_step=1e-3)
    return solution.y[0]


@pytest.mark.parametrize("solver", [exu.DynamicSolverType.GeneralizedAlpha, exu.DynamicSolverType.RK44],
                         ids=["generalised-alpha", "RK44"])
def test_body_on_air_spring_matches_scipy(identified, solver):
    mass = 109.8e3 / GRAVITY  # the test load of the paper as a sprung mass, 11.2 t
    time, compression, channels = exudyn_bounce(identified, mass, 0.05, solver)
    expected = scipy_bounce(identified, mass, 0.05, time)
    amplitude = np.max(np.abs(expected))
    assert amplitude > 2e-3  # the body really bounces (about 1.4 Hz, a few mm)
    # 0.1 % of the amplitude (h = 1 ms is 1/700 of the bounce period); measured 4e-5 with
    # generalised-alpha (second order) and 1e-7 with RK44
    assert np.max(np.abs(compression - expected)) < 1e-3 * amplitude
    # it moves only vertically: no spurious horizontal force from the 6-D connector
    assert np.max(np.abs(channels["force_y_n"])) < 1e-6


def _connector_at(parameters, offset, angles, velocity, states, static_force):
    """A connector from the ground to a body held at a joint state: what Exudyn and its callbacks give there.

    Returns the joint displacement, rotation and velocity Exudyn reports, the joint force and torque it
    applies (ForceLocal, TorqueLocal) and the connector's state rates (its ODE1 callback).
    """
    system = exu.SystemContainer()
    mbs = system.AddSystem()
    ground = mbs.AddObject(items.ObjectGround())
    marker_bogie = mbs.AddMarker(items.MarkerBodyRigid(bodyNumber=ground, localPosition=[0, 0, 0]))
    node = mbs.AddNode(items.NodeRigidBodyRxyz(referenceCoordinates=[0, 0, HEIGHT, 0, 0, 0],
                                               initialCoordinates=[*offset, *angles],
                                               initialVelocities=[*velocity, 0, 0, 0]))
    body = mbs.AddObject(items.ObjectRigidBody(nodeNumber=node, mass=1.0, inertia=[1, 1, 1, 0, 0, 0]))
    marker_body = mbs.AddMarker(items.MarkerBodyRigid(bodyNumber=body, localPosition=[0, 0, 0]))
    spring = AirSpringConnector(mbs, marker_bogie, marker_body, parameters, HEIGHT, static_force)
    count = 7 if parameters.has_air_mass else 5
    mbs.SetNodeParameter(spring.items.state_node, "initialCoordinates", list(states[:count]))
    mbs.Assemble()
    output = exu.OutputVariableType
    joint = {name: np.array(mbs.GetObjectOutput(spring.connector, kind)) for name, kind in (
        ("d", output.DisplacementLocal), ("rotation", output.Rotation), ("velocity", output.VelocityLocal),
        ("force", output.ForceLocal), ("torque", output.TorqueLocal))}
    first_order_rates = spring._callbacks[1]
    joint["rates"] = np.array(first_order_rates(mbs, 0.0, 0, list(states[:count])))
    return joint


def test_connector_and_kernel_evaluate_the_law_of_model(identified):
    # the glue around law.py: the connector (Exudyn's own joint quantities, ForceLocal, its rates callback)
    # and the compiled kernel give model.py's force law and rates, with tilt coupling, bending and torsion,
    # with and without Haupt & Sedlan, and without an air mass
    tilted = replace(identified, tilt_coupling_h=3.0e4, bending_stiffness=2.5e3, torsional_stiffness=1.5e3)
    rng = np.random.default_rng(19)
    static_force = 109.8e3
    for p in (tilted, tilted.without_haupt_sedlan(), replace(tilted, air_mass=0.0, volume_stiffness_z=0.0)):
        assert p.has_horizontal_maxwell and p.tilt_coupling_h > 0
        v = air.pack(p, HEIGHT, static_force)
        for _ in range(4):
            states = rng.normal(0, 0.005, 7)
            joint = _connector_at(p, rng.normal(0, 0.01, 3), rng.normal(0, 0.01, 3), rng.normal(0, 0.1, 3), states,
                                  static_force)
            d, (roll, pitch, yaw), velocity = joint["d"], joint["rotation"], joint["velocity"]
            x, y, z = d[0], d[1], HEIGHT - d[2]
            w_s = states[5] if p.has_air_mass else 0.0
            force = [model.horizontal_force(x, states[3], states[0], pitch, p),
                     model.horizontal_force(y, states[4], states[1], -roll, p),
                     -model.vertical_force(z, w_s, states[2], p, static_force),
                     p.bending_stiffness * roll - p.tilt_coupling_h * y,
                     p.bending_stiffness * pitch + p.tilt_coupling_h * x,
                     p.torsional_stiffness * yaw]
            hs = p.haupt_sedlan
            rates = ([model.haupt_sedlan_rate(a, b, c, hs) for a, b, c in zip((x, y, z), velocity, states[:3])]
                     if hs is not None else [0.0, 0.0, 0.0])
            rates += [model.maxwell_rate(x, states[3], p), model.maxwell_rate(y, states[4], p)]
            if p.has_air_mass:
                rates += [states[6], model.air_mass_acceleration(z, states[5], states[6], p)]
            assert np.concatenate([joint["force"], joint["torque"]]) == pytest.approx(force, rel=1e-12, abs=1e-9)
            assert joint["rates"] == pytest.approx(rates, rel=1e-12, abs=1e-15)
            compiled_force, compiled_rates = np.zeros(6), np.zeros(7)
            air.joint_force(v, d, joint["rotation"], states, compiled_force)
            air.state_rates(v, d, velocity, states, compiled_rates)
            assert compiled_force == pytest.approx(force, rel=1e-12, abs=1e-9)
            assert compiled_rates == pytest.approx(rates + [0.0] * (7 - len(rates)), rel=1e-12, abs=1e-15)
            assert np.any(np.abs(force[3:5]) > 1.0)  # the tilt coupling and bending really act
