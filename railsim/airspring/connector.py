"""The air spring as an Exudyn connector whose internal states are Exudyn coordinates.

The one place of the air-spring room that knows Exudyn. Must not import railsim.config.

Layout (per air spring)
-----------------------
* ``ObjectConnectorRigidBodySpringDamper`` between a marker on the bogie side (marker 0) and
  one on the carbody side (marker 1). Its user function returns the full 6-D force/torque in
  the joint frame (the bogie-side marker frame): vertical eq. 3, horizontal eq. 4-5, bending
  and torsion, all evaluated by ``law.joint_force`` (the plain functions that model.py and
  kernel.py evaluate too).
* The internal states [z2_x, z2_y, z2_z, u_x, u_y, w_s, w_s']: one ``NodeGenericODE1`` and an
  ``ObjectGenericODE1`` whose right-hand side is ``law.state_rates``: the Haupt & Sedlan and
  Maxwell rates and, for the air mass, w_s' and its acceleration (eq. 3 written as two first-order
  equations; without a reservoir the last two are omitted). Integrated by the solver with the
  bodies, never updated by hand.

So there are two Python callbacks per air spring and solver stage, each on plain floats. (A
``NodeGenericODE2`` for w_s with its own force callback gives the same results to 1e-6 and was
1.4x slower on the rig: benchmarks/bench_connector.py, 9.0x vs 6.5x the built-in spring.)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import exudyn as exu
import numpy as np
from exudyn.itemInterface import NodeGenericODE1, ObjectConnectorRigidBodySpringDamper, ObjectGenericODE1

from railsim.airspring import law, model
from railsim.airspring.parameters import AirSpringParameters

_OVT = exu.OutputVariableType

# index of each internal state in the ODE1 node (law.py's order); the air-mass pair only with a reservoir
Z2_X, Z2_Y, Z2_Z, U_X, U_Y, W_S, W_S_DOT = law.Z2_X, law.Z2_Y, law.Z2_Z, law.U_X, law.U_Y, law.W_S, law.W_S_DOT
STATE_CHANNELS = ("z2_x_m", "z2_y_m", "z2_z_m", "u_x_m", "u_y_m",
                  "air_mass_displacement_m", "air_mass_velocity_mps")


@dataclass
class AirSpringItems:
    """Exudyn item numbers of one air spring."""

    connector: int
    state_node: int  # NodeGenericODE1 with the internal states (indices Z2_X ... W_S_DOT)


class AirSpringConnector:
    """One air spring between a bogie-side and a carbody-side ``MarkerBodyRigid``.

    Parameters
    ----------
    mbs : exudyn MainSystem
    marker_bogie, marker_carbody : marker numbers (MarkerBodyRigid) at the spring's lower and
        upper attachment points. The joint frame is the bogie-side marker frame, whose z axis
        must point from the bogie up to the carbody.
    parameters : lumped parameters (SI)
    height : levelled height of the spring (m), the distance between the markers along z at
        which the static force acts (the levelling valve keeps the spring there on average).
    static_force : (p0 - pa) A_e (N), the load carried at the levelled height.
    """

    def __init__(self, mbs, marker_bogie: int, marker_carbody: int, parameters: AirSpringParameters,
                 height: float, static_force: float, name: str = "airSpring"):
        self.parameters = p = parameters
        self.height = height
        self.static_force = static_force
        self.name = name
        hs = p.haupt_sedlan
        k_h, c_h, zeta = (0.0, 1.0, 0.0) if hs is None else (hs.stiffness, hs.damping, hs.zeta)
        # law.joint_force's and law.state_rates's parameters after the joint quantities and states
        force_parameters = (height, static_force, p.elastic_stiffness_z, p.volume_stiffness_z, p.has_air_mass,
                            p.elastic_stiffness_h, p.tilt_coupling_h, p.has_horizontal_maxwell, p.maxwell_stiffness_h,
                            hs is not None, k_h, p.bending_stiffness, p.torsional_stiffness)
        rate_parameters = (height, p.volume_stiffness_z, p.has_air_mass, p.orifice_damping, p.orifice_exponent,
                           p.air_mass, p.has_horizontal_maxwell, p.maxwell_stiffness_h, p.maxwell_damping_h,
                           hs is not None, k_h, c_h, zeta)

        # first-order states: [z2_x, z2_y, z2_z, u_x, u_y, w_s, w_s'] (the air mass written as two
        # first-order equations, so that one callback serves all internal states)
        count = 7 if p.has_air_mass else 5
        state_node = mbs.AddNode(NodeGenericODE1(
            name=f"{name}_states", referenceCoordinates=[0.0] * count, initialCoordinates=[0.0] * count,
            numberOfODE1Coordinates=count))

        get_node = mbs.GetNodeOutput
        get_object = mbs.GetObjectOutput
        coordinates = _OVT.Coordinates
        displacement_local, velocity_local = _OVT.DisplacementLocal, _OVT.VelocityLocal
        joint_force, state_rates = law.joint_force, law.state_rates

        # Exudyn evaluates the ODE1 right-hand sides just before the ODE2 forces of the same stage;
        # the rates callback leaves the states it is given for the next force evaluation, which then
        # needs no read of its own. Any other force evaluation (sensors, Jacobians) reads the node.
        # tests/test_airspring_connector.py holds the result to scipy.
        seen: dict[str, Any] = {}

        def spring_force(mbs_, t, item, displacement, rotation, velocity, angular_velocity,
                         stiffness, damping, rot_j0, rot_j1, offset):
            s = seen.pop("q", None)
            if s is None:
                s = get_node(state_node, coordinates)
            return list(joint_force(displacement, rotation, s, *force_parameters))

        self.connector = connector = mbs.AddObject(ObjectConnectorRigidBodySpringDamper(
            name=name, markerNumbers=[marker_bogie, marker_carbody],
            stiffness=np.diag([p.elastic_stiffness_h, p.elastic_stiffness_h, p.elastic_stiffness_z,
                               p.bending_stiffness, p.bending_stiffness, p.torsional_stiffness]),  # informative only
            damping=np.zeros((6, 6)), offset=[0.0, 0.0, height, 0.0, 0.0, 0.0],
            springForceTorqueUserFunction=spring_force))

        def first_order_rates(mbs_, t, item, q):
            seen["q"] = q
            # as Python floats (scalar arithmetic on them is faster than on numpy's, and rounds the same)
            rates = state_rates(get_object(connector, displacement_local).tolist(),
                                get_object(connector, velocity_local).tolist(), q, *rate_parameters)
            return list(rates[:count])

        mbs.AddObject(ObjectGenericODE1(name=f"{name}_stateEquations", nodeNumbers=[state_node],
                                        rhsUserFunction=first_order_rates))
        self.items = AirSpringItems(self.connector, state_node)
        # keep the closures alive as long as the connector
        self._callbacks = (spring_force, first_order_rates)

    # --- outputs -------------------------------------------------------------------------
    def add_sensors(self, mbs, sensor_factory, **sensor_options) -> dict:
        """Add stored sensors for every output channel; returns {channel: sensor number}.

        ``sensor_factory`` is ``exudyn.itemInterface`` (passed in so callers choose options once).
        """
        sensors = {
            "force_local": mbs.AddSensor(sensor_factory.SensorObject(
                objectNumber=self.connector, outputVariableType=_OVT.ForceLocal, **sensor_options)),
            "displacement_local": mbs.AddSensor(sensor_factory.SensorObject(
                objectNumber=self.connector, outputVariableType=_OVT.DisplacementLocal, **sensor_options)),
            "states": mbs.AddSensor(sensor_factory.SensorNode(
                nodeNumber=self.items.state_node, outputVariableType=_OVT.Coordinates, **sensor_options)),
        }
        return sensors

    def channels(self, mbs, sensors: dict) -> dict:
        """Named time series (SI) from the sensors of :meth:`add_sensors`.

        Keys: ``time_s``, ``force_x_n``, ``force_y_n`` (restoring, on the carbody side towards -w),
        ``force_z_n`` (compressive), ``deflection_x_m``, ``deflection_y_m``, ``compression_z_m``,
        and the internal states (STATE_CHANNELS; the air mass only with a reservoir).
        """
        force = mbs.GetSensorStoredData(sensors["force_local"])
        displacement = mbs.GetSensorStoredData(sensors["displacement_local"])
        states = mbs.GetSensorStoredData(sensors["states"])
        result = {
            "time_s": force[:, 0],
            "force_x_n": force[:, 1],
            "force_y_n": force[:, 2],
            "force_z_n": -force[:, 3],
            "deflection_x_m": displacement[:, 1],
            "deflection_y_m": displacement[:, 2],
            "compression_z_m": self.height - displacement[:, 3],
        }
        for index, channel in enumerate(STATE_CHANNELS[:states.shape[1] - 1]):
            result[channel] = states[:, 1 + index]
        return result


def vertical_force_from_states(channels: dict, parameters: AirSpringParameters, static_force: float):
    """The compressive force recomputed from the recorded states by model.vertical_force (a check)."""
    w_s = channels.get("air_mass_displacement_m", 0.0)
    return model.vertical_force(channels["compression_z_m"], w_s, channels["z2_z_m"], parameters, static_force)
