"""Simulation: scenario -> vehicle on track -> integrate -> results (time series, indices, report).

Drives railsim.vehicle; reads input through railsim.config; writes through railsim.results.
"""

from __future__ import annotations

import fnmatch
import logging
import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import exudyn as exu
import exudyn.itemInterface as ii
import numpy as np
from tqdm.auto import tqdm

from railsim import _native as native
from railsim import channels as catalogue
from railsim import comfort, interrupt, results, safety, stops
from railsim.channels import put
from railsim.config import load_variants, to_plain
from railsim.config.build import (
    build_geometry,
    build_irregularities,
    contact_model,
    contact_parameters,
    flange_contact_shift_of,
    rails_function,
    vehicle_parameters,
)
from railsim.config.schema import ScenarioInput
from railsim.exudyn_settings import solver_settings
from railsim.track.geometry import TrackFrames
from railsim.vehicle import elements as el
from railsim.vehicle import kernel as vk
from railsim.vehicle import stepping
from railsim.vehicle.assembly import build_vehicle
from railsim.vehicle.compiled import first_compilation, kernel_stop
from railsim.vehicle.kernel import speed_holder_force
from railsim.vehicle.parameters import GRAVITY, VehicleParameters
from railsim.wheelrail.elastic import ContactModel
from railsim.wheelrail.forces import ContactParameters
from railsim.wheelrail.kernel import DETAILS
from railsim.wheelrail.kernel import rotation_matrices as _rotation_matrices

_OVT = exu.OutputVariableType
Y_OVER_Q_DERAILMENT = 1.2  # sustained over 2 m: flange climbing
# a suspension element's channels: (the sensor's kind, the catalogue pattern); the moment and rotation only for
# the elements that list them (assembly.Element.rotation_channels)
ELEMENT_PATTERNS = (("force", "{element}_force_{axis}_n"), ("displacement", "{element}_displacement_{axis}_m"),
                    ("moment", "{element}_moment_{axis}_nm"), ("rotation", "{element}_rotation_{axis}_rad"))
# per kind: the readable path's sensor variable, the compiled kernel's output columns (vehicle/elements.py OUTPUTS)
ELEMENT_OUTPUTS = {"force": (_OVT.ForceLocal, slice(0, 3)), "displacement": (_OVT.DisplacementLocal, slice(6, 9)),
                   "moment": (_OVT.TorqueLocal, slice(3, 6)), "rotation": (_OVT.Rotation, slice(9, 12))}


def element_patterns(element) -> list:
    """(kind, pattern) of the joint channels a suspension element records: force and displacement, and the
    rotation channels it lists."""
    return [(kind, pattern) for kind, pattern in ELEMENT_PATTERNS
            if pattern not in catalogue.ROTATION_PATTERNS or pattern in element.rotation_channels]
# an air spring's channels air_spring{spring}_<key>, in the catalogue's order
SPRING_KEYS = tuple(c.pattern.removeprefix("air_spring{spring}_") for c in catalogue.CHANNELS
                    if c.pattern.startswith("air_spring{spring}_"))
# s of simulated time between the compiled path's Python calls (drain the records, progress, Ctrl-C): at
# the reference run's 12x real time about 20 ms of wall time; the ring buffers hold 16384 steps
DRAIN_PERIOD = 0.25
FADE_IN_LENGTH = 50.0  # m: the irregularities fade in over this length (railsim.track.RailPositions)
SPEED_HOLD_DAMPING = 2e6  # N s/m: the speed holder's rate (speed error = resistance / this)
DIVERGED_FORCE = 50e6  # N: a wheel-rail normal force beyond this is a blown-up solution, not a running car
log = logging.getLogger("railsim")


@dataclass
class RunResult:
    channels: dict  # name -> array
    units: dict  # name -> unit
    summary: dict
    complete: bool
    message: str = ""
    model: object = None
    # the processed signals behind the verdicts, for plots: EN 14363's (safety.en14363 series) and EN 12299's
    # continuous comfort per floor point
    plot_series: dict | None = None
    stop: stops.Stop | None = None  # what stopped the run early (None: complete)


def step_choice(scenario: ScenarioInput, params: VehicleParameters, model_contact: ContactModel,
                contact: ContactParameters, track) -> dict:
    """The RK44 step a run takes: the requested one, or lower where that is past the stability limit."""
    centre = model_contact.centred_tread()
    if model_contact.conicity >= 0.0:
        hertz_k, a1, b1, kalker = (model_contact.cone_hertz_k, model_contact.cone_a1, model_contact.cone_b1,
                                   model_contact.cone_kalker)
    else:
        hertz_k, a1, b1, kalker = centre["hertz_k"], centre["a1"], centre["b1"], centre["kalker"]
    # each kind of wheelset at its heaviest wheel's load: the lightest wheelset under the heaviest load has the
    # fastest contact modes (the lowest limit)
    loads: dict = {}
    for bogie, q0 in zip([b for b in params.unit_bogies() for _ in b.axles], params.static_wheel_loads()):
        key = (bogie.kind.wheelset.mass, bogie.kind.wheelset.inertia[1])
        loads[key] = max(loads.get(key, 0.0), q0)
    limit, mode = min(stepping.step_limit(stepping.fastest_modes(
        scenario.speed, mass, pitch_inertia, params.wheel_radius, q0, (q0 / hertz_k) ** (2 / 3), (a1, b1),
        kalker[:2], model_contact.shear_modulus, contact.hunt_crossley, track))
        for (mass, pitch_inertia), q0 in loads.items())
    requested = scenario.solver.step
    period = 1.0 / scenario.output.sample_rate
    explicit = scenario.solver.integrator == "RK44"
    step = stepping.step_for_output(requested, limit if explicit else math.inf, period)
    return {"requested_step_s": requested, "step_s": step, "stability_limit_s": limit, "limiting_mode": mode,
            "lowered": step < requested * (1 - 1e-9) and explicit and requested > stepping.SAFETY * limit,
            "divides_output_period": step < requested * (1 - 1e-9)
            and not (explicit and requested > stepping.SAFETY * limit)}


def check_output_channels(scenario: ScenarioInput) -> None:
    """Raise railsim.outputs.ChannelPatternError if a pattern of scenario.output.channels matches no channel
    of the scenario's car (the car is built, not run: about a second), e.g. before a study starts."""
    from railsim.outputs import check_channel_patterns

    if all(pattern == "*" for pattern in scenario.output.channels):
        return
    params = vehicle_parameters(scenario.vehicle)
    model = build_vehicle(params, contact_model(scenario.vehicle), contact_parameters(scenario.vehicle),
                          scenario.speed, None, scenario.solver.integrator == "RK44",
                          scenario.comfort_points_lateral_offset, 0.0, track=scenario.track.structure.lumped(),
                          speed_hold=SPEED_HOLD_DAMPING)
    check_channel_patterns(scenario.output.channels, model)


def simulate(scenario: ScenarioInput, progress: bool = True) -> RunResult:
    started = time.perf_counter()
    params = vehicle_parameters(scenario.vehicle)
    model_contact = contact_model(scenario.vehicle)
    contact = contact_parameters(scenario.vehicle)
    irregularities = build_irregularities(scenario.track)
    explicit = scenario.solver.integrator == "RK44"
    axles = params.unit_wheelset_positions  # from (car 1's) carbody's centre, front to back
    front, rear = axles[0], -axles[-1]  # how far the front and the rear wheelset lie from it
    x0 = rear + 5.0  # the rear wheelset 5 m into the track
    fade_start = x0 + front + 5.0  # the irregularities fade in over 50 m from here
    rails_at = rails_function(irregularities, ideal_until=fade_start, ramp=FADE_IN_LENGTH)
    segments = scenario.track.segments or []
    curved = any(segment.type != "tangent" for segment in segments)
    if curved and segments[0].type != "tangent":
        from railsim.config import InputError

        raise InputError("the track must start with a tangent (the car starts settled on straight track)")
    frames = TrackFrames(build_geometry(scenario.track)) if curved else None
    track = scenario.track.structure.lumped()
    if explicit and first_compilation():
        log.info("compiling the vehicle kernel for this machine (the first run after an install; 30-60 s, then "
                 "cached)")
    model = build_vehicle(params, model_contact, contact, scenario.speed, rails_at, explicit,
                          scenario.comfort_points_lateral_offset, x0, frames=frames, track=track,
                          speed_hold=SPEED_HOLD_DAMPING)
    mbs = model.mbs
    from railsim.outputs import check_channel_patterns  # a pattern matching no channel: bad input, before the solve
    check_channel_patterns(scenario.output.channels, model)
    length_needed = scenario.speed * scenario.run_time + 2 * (front + rear) + 15
    if length_needed > scenario.track.total_length:
        from railsim.config import InputError

        raise InputError(f"track is {scenario.track.total_length:.0f} m long; the run needs {length_needed:.0f} m "
                         "(speed x duration plus the car)")
    stepping_info = step_choice(scenario, params, model_contact, contact, model.track)
    step = stepping_info["step_s"]
    if stepping_info["lowered"]:
        log.info("step lowered from %.3g ms to %.3g ms: RK44's stability limit at %.0f km/h is %.3g ms (%s)",
                    scenario.solver.step * 1e3, step * 1e3, scenario.speed * 3.6,
                    stepping_info["stability_limit_s"] * 1e3,
                    stepping_info["limiting_mode"])

    rate = scenario.output.sample_rate
    period = 1.0 / rate
    store = dict(storeInternal=True, writeToFile=False)
    sensors = {}
    for (name, local), body in zip(model.comfort_points, model.comfort_bodies):
        sensors[f"floor_{name}_acc"] = mbs.AddSensor(ii.SensorBody(bodyNumber=body["body"],
                                                                   localPosition=list(local),
                                                                   outputVariableType=_OVT.Acceleration, **store))
    sensors["carbody_rot"] = mbs.AddSensor(ii.SensorNode(nodeNumber=model.carbody["node"],
                                                         outputVariableType=_OVT.RotationMatrix, **store))
    for c, body in enumerate(model.carbodies[1:]):  # a unit's other carbodies (their floor points' frames)
        sensors[f"carbody{c + 2}_rot"] = mbs.AddSensor(ii.SensorNode(nodeNumber=body["node"],
                                                                     outputVariableType=_OVT.RotationMatrix, **store))
    if model.flex_node is not None:
        sensors["carbody_modes_acc"] = mbs.AddSensor(ii.SensorNode(nodeNumber=model.flex_node,
                                                                   outputVariableType=_OVT.Coordinates_tt, **store))
    kernel = model.compiled  # the compiled kernel records the bodies, elements and (on its contact) the wheels
    spring_sensors = []
    if kernel is None:
        for body in body_list(model):
            for kind, variable in (("pos", _OVT.Position), ("vel", _OVT.Velocity), ("rot", _OVT.RotationMatrix)):
                sensors[f"{body[0]}_{kind}"] = mbs.AddSensor(ii.SensorNode(nodeNumber=body[1]["node"],
                                                                           outputVariableType=variable, **store))
        spring_sensors = [spring.add_sensors(mbs, ii, **store) for spring in model.air_springs]
        for name, item in model.items.items():
            element = next(e for e in model.suspension if e.name == name)
            for kind, family_pattern in element_patterns(element):
                # only for channels the output asks for (each sensor costs in every sample)
                variable, family = ELEMENT_OUTPUTS[kind][0], catalogue.channel(family_pattern)
                wanted = [family.name(element=name, axis=axis) for axis in "xyz"]
                if any(fnmatch.fnmatchcase(key, pattern) for key in wanted for pattern in scenario.output.channels):
                    sensors[f"{name}:{kind}"] = mbs.AddSensor(ii.SensorObject(objectNumber=item,
                                                                             outputVariableType=variable, **store))

    wheel_records: Any = []  # the readable contact's wheels at every step (rows; the kernel's array at the end)
    compiled_contact = kernel is not None and kernel.contact is not None
    steps = int(round(scenario.run_time / step))
    bar = tqdm(total=round(scenario.run_time, 3), unit="s sim", disable=None if progress else True, leave=False,
               bar_format="{l_bar}{bar}| {n:.1f}/{total:.1f} s simulated [{elapsed}<{remaining}, {postfix}]")
    wheels_count = 2 * len(model.wheelsets)
    state: dict[str, Any] = {"next": 0.0, "stop": None, "shown": 0.0}  # stop: a stops.Stop, or None
    window = max(1, int(round(2.0 / (scenario.speed * step))))  # steps over 2 m of track
    if kernel is not None:
        kernel.prepare(0.0, step, period, steps, window, Y_OVER_Q_DERAILMENT, DIVERGED_FORCE, ring=True)

    def record(mbs_, t):
        """The readable elements' wheel quantities at the current state (one row: t, traction, DETAILS per wheel)."""
        wheels = np.array([[d[name] for name in DETAILS] for element in model.elements
                           for d in element.details_at(mbs_)])
        vx, vy, _ = mbs_.GetNodeOutput(model.carbody["node"], _OVT.Velocity)
        traction = speed_holder_force(vx, vy, scenario.speed, SPEED_HOLD_DAMPING, np.zeros(2), 0)
        row = np.concatenate([[t, traction], wheels.ravel()])
        if wheel_records and t <= wheel_records[-1][0] + 1e-12:  # the same instant again (a repeated pre-step)
            wheel_records[-1] = row
        else:
            wheel_records.append(row)
        return wheels

    checks = {"counters": np.zeros(2 * wheels_count), "status": np.zeros(vk.STATUS_SIZE)}

    element_names = [element.name for element in model.suspension]  # the kernel's elements, in its order
    item_names = {item: name for name, item in model.items.items()}  # the readable path's connectors

    def readable_checks(mbs_, t) -> stops.Stop | None:
        """The readable path's running checks: the wheels' (the kernel's own wheel_checks) every step, the
        carbody and the bump stops (as the kernel's) at the output instants."""
        record(mbs_, t)
        vk.wheel_checks(wheel_records[-1], checks["counters"], checks["status"], t, window, Y_OVER_Q_DERAILMENT,
                        DIVERGED_FORCE)
        if checks["status"][vk.CODE]:
            return kernel_stop(checks["status"], {vk.Y_OVER_Q_LIMIT: Y_OVER_Q_DERAILMENT,
                                                  vk.DIVERGED_FORCE: DIVERGED_FORCE})
        if t + 1e-12 < state["next"]:
            return None
        state["next"] += period
        if not np.all(np.isfinite(mbs_.GetNodeOutput(model.carbody["node"], _OVT.Position))):
            return stops.Stop("not_finite", t, "carbody")
        for item, limit, axis in model.bump_stops:
            deflection = float(mbs_.GetObjectOutput(item, _OVT.DisplacementLocal)[axis])
            if not math.isfinite(deflection) or abs(deflection) > 1.0:  # a blown-up state, not a pressed stop
                return stops.Stop("deflection_diverged", t, item_names.get(item),
                                  deflection if math.isfinite(deflection) else None)
            if abs(deflection) > limit:
                return stops.Stop("bump_stop_beyond", t, item_names.get(item), deflection, limit)
        return None

    def progress_and_interrupt(t) -> bool:
        """Every DRAIN_PERIOD of simulated time (or every step on the readable path): the kernel's records,
        progress, Ctrl-C."""
        if kernel is not None:
            kernel.drain()
        if interrupt.requested():
            state["stop"] = stops.Stop("interrupted", t, None, interrupt.signal_name())
            return False
        if t - state["shown"] >= 0.1:
            elapsed = time.perf_counter() - started
            bar.update(t - state["shown"])
            bar.set_postfix_str(f"{t / max(elapsed, 1e-9):.2f}x real time")
            state["shown"] = t
        return True

    def pre_step(mbs_, t):
        # Exudyn passes the time the step will reach; the state is still that of t - step
        if kernel is not None and kernel.status[0]:
            return False
        state["stop"] = readable_checks(mbs_, t - step)
        return state["stop"] is None and progress_and_interrupt(t)

    if compiled_contact:  # no Python on the steps between: the kernel's flag, and a callback every DRAIN_PERIOD
        assert kernel is not None
        pre = native.pre_step_function(kernel.status, progress_and_interrupt, DRAIN_PERIOD)
        mbs.SetPreStepUserFunction(pre.function)
    else:
        mbs.SetPreStepUserFunction(pre_step)
    mbs.Assemble()
    settings = solver_settings(scenario.run_time, steps, period)
    settings.timeIntegration.newton.relativeTolerance = 1e-6
    settings.timeIntegration.computeLoadsJacobian = 2
    # the mass matrix is block diagonal (bodies, track masses, the unit-mass state node): a sparse LU
    # makes the explicit solver's per-stage solve cheaper than the dense default
    settings.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    if kernel is not None:  # load (or, the first time ever, compile) the numba kernels untimed
        kernel.evaluate_now(mbs)
    solver_start = time.perf_counter()
    solver = exu.DynamicSolverType.RK44 if explicit else exu.DynamicSolverType.GeneralizedAlpha
    try:
        with interrupt.polled():  # a first Ctrl-C or SIGTERM only asks the pre-step to stop the solver
            ok = mbs.SolveDynamic(settings, solverType=solver)
    except Exception as error:  # Exudyn raises on solver failure: keep what there is
        ok = False
        if state["stop"] is None:
            state["stop"] = stops.Stop("solver_failure", float(mbs.systemData.GetTime()), None, str(error))
    bar.close()
    wall = time.perf_counter() - solver_start
    end = float(mbs.systemData.GetTime())
    if kernel is not None and state["stop"] is None:
        state["stop"] = kernel.stop(element_names)
    if not ok and state["stop"] is None:
        state["stop"] = stops.Stop("solver_stopped", end)
    stop: stops.Stop | None = state["stop"]
    if stop is not None and stop.code != "solver_failure":
        # the pre-step refused the step to `end`: the state is still that of the step before
        end -= step
    if kernel is not None:  # the state itself at the end time (the solver's last evaluation there was a prediction)
        kernel.evaluate_now(mbs, record=True, time=end)
        kernel.drain(final=True)
        if compiled_contact:
            wheel_records = kernel.recorded_wheels(end)
    elif stop is None and (not wheel_records or end > wheel_records[-1][0] + 0.5 * step):
        record(mbs, end)
    channels, units, solver_rate = _channels(model, sensors, spring_sensors, wheel_records, rate, frames, step,
                                             flange_contact_shift_of(scenario.vehicle))
    simulated = float(channels["time_s"][-1]) if len(channels["time_s"]) else 0.0
    plot_series: dict = {}
    summary = _summary(scenario, params, channels, simulated, wall, irregularities, solver_rate,
                       zone_start_m=fade_start + FADE_IN_LENGTH - (x0 - rear), plot_series=plot_series)
    summary["solver"] = stepping_info
    summary["track_model"] = _track_summary(model, scenario)
    assessment = (summary.get("safety") or {}).get("en14363")
    if assessment and stop is not None:  # EN 14363 judges whole test runs: no verdict on a part of one
        safety.withhold_verdicts(assessment, f"the run stopped early ({stops.message(stop)}); verdicts need "
                                             "the whole run")
    summary["complete"] = stop is None
    summary["message"] = stops.message(stop)  # the line for people (and for folders before ``stop``)
    summary["stop"] = None if stop is None else stop.as_summary()
    return RunResult(channels, units, summary, stop is None, "" if stop is None else stop.message(), model,
                     plot_series or None, stop)


def _track_summary(model, scenario) -> dict:
    if model.track is None:
        why = "as asked" if scenario.track.structure.model == "rigid" else (
            "the readable contact path (an implicit solver, or a creep law without a compiled form) has no track "
            "masses yet")
        return {"model": "rigid", "why": why}
    return {"model": "lumped", "source": scenario.track.structure.source, "mass_kg": model.track.mass,
            "vertical_stiffness_n_per_m": model.track.vertical_stiffness,
            "vertical_damping_n_s_per_m": model.track.vertical_damping,
            "lateral_stiffness_n_per_m": model.track.lateral_stiffness,
            "lateral_damping_n_s_per_m": model.track.lateral_damping}


def body_list(model) -> list:
    """(name, body) of every body, carbodies first, as the channels name them (assembly.body_names)."""
    return list(model.bodies)


def _body_states(model, sensors, n) -> dict:
    """name -> (position, velocity, rotation matrix) per output sample, from the kernel's records or sensors."""
    mbs, kernel = model.mbs, model.compiled
    states = {}
    if kernel is not None:
        outputs = kernel.outputs_of(kernel.recorded_outputs()[:n])
        for name, body in body_list(model):
            j = kernel.slot_indices[body["slot"]]
            q, v = outputs["q"][:, j:j + 6], outputs["v"][:, j:j + 3]
            reference = np.asarray(mbs.GetNodeParameter(body["node"], "referenceCoordinates"))[:3]
            states[name] = (reference + q[:, :3], v, rotation_matrices(q[:, 3:6]))
        return states
    for name, _ in body_list(model):
        states[name] = (mbs.GetSensorStoredData(sensors[f"{name}_pos"])[:n, 1:4],
                        mbs.GetSensorStoredData(sensors[f"{name}_vel"])[:n, 1:4],
                        mbs.GetSensorStoredData(sensors[f"{name}_rot"])[:n, 1:10].reshape(-1, 3, 3))
    return states


def rotation_matrices(vectors: np.ndarray) -> np.ndarray:
    """(n, 3, 3) rotation matrices of (n, 3) rotation vectors: the Lie-group nodes' Rodrigues formula, the
    one the compiled kernel uses (wheelrail.kernel.rotation_into)."""
    return _rotation_matrices(np.ascontiguousarray(vectors, dtype=float))


def _element_channels(model, sensors, n) -> tuple:
    """(suspension element channels, air-spring channel dicts) per output sample."""
    mbs, kernel = model.mbs, model.compiled
    channels: dict = {}
    units: dict = {}
    if kernel is None:
        springs = [spring.channels(mbs, sens) for spring, sens in zip(model.air_springs, sensors["springs"])]
        for name in model.items:
            element = next(e for e in model.suspension if e.name == name)
            for kind, pattern in element_patterns(element):
                if f"{name}:{kind}" not in sensors:
                    continue
                data = mbs.GetSensorStoredData(sensors[f"{name}:{kind}"])[:n, 1:4]
                for j, (b, sign) in enumerate(element.axes):
                    put(channels, units, pattern, sign * data[:, j], element=name, axis="xyz"[b])
        return channels, units, springs
    outputs = kernel.outputs_of(kernel.recorded_outputs()[:n])
    joints = outputs["elements"]
    states = outputs["v"][:, kernel.slot_indices[-1]:] if kernel.state_count else None
    springs = []
    circuit = air_circuit_channels(kernel, states) if kernel.circuit is not None else None
    for e, element in enumerate(model.suspension):
        if element.kind == el.AIR_SPRING:
            first = int(kernel.rows[e, el.STATE])
            assert states is not None  # an air spring has internal states
            data = {"force_z_n": -joints[:, e, 2], "compression_z_m": element.air[1] - joints[:, e, 8],
                    "deflection_y_m": joints[:, e, 7], "z2_z_m": states[:, first + 2]}
            if element.air[0].has_air_mass:
                data["air_mass_displacement_m"] = states[:, first + 5]
            if circuit is not None:
                data.update(circuit[len(springs)])
            springs.append(data)
            continue
        # joint component j is sign x bogie component b: channels in the bogie's axes (x forward, y left, z up)
        for kind, pattern in element_patterns(element):
            data = joints[:, e, ELEMENT_OUTPUTS[kind][1]]
            for j, (b, sign) in enumerate(element.axes):
                put(channels, units, pattern, sign * data[:, j], element=element.name, axis="xyz"[b])
    return channels, units, springs


def air_circuit_channels(kernel, states) -> list:
    """Per air spring of the circuit: the air mass in its bag (kg) and its static gauge pressure (Pa),
    p = m R T / V (airspring/circuit.py), from the recorded states."""
    from railsim.airspring import circuit as pneumatics

    params = kernel.circuit[0]
    out = []
    for k in range(len(kernel.circuit[2])):
        o = pneumatics.HEADER + k * pneumatics.SPRING_SIZE
        mass = states[:, kernel.circuit_offset + pneumatics.STATES_PER_SPRING * k + pneumatics.MASS_STATE]
        pressure = (pneumatics.gas_pressure(mass, params[pneumatics.GAS_RT], params[o + pneumatics.S_VOLUME])
                    - params[o + pneumatics.S_P_ATM])
        out.append({"air_mass_kg": mass, "static_gauge_pressure_pa": pressure})
    return out


def _channels(model, sensors, spring_sensors, wheel_records, rate, frames, step, flange_shift=None):
    """Output channels at the output rate, and the solver-rate wheel forces for the safety assessment.
    ``flange_shift``: the flangeway clearance of the centred wheelset, m (None: no flange, conical wheels)."""
    mbs = model.mbs
    channels, units = {}, {}
    rot = mbs.GetSensorStoredData(sensors["carbody_rot"])
    n = len(rot)
    if model.compiled is not None:
        n = min(n, len(model.compiled.recorded_outputs()))
    times = rot[:n, 0]
    put(channels, units, "time_s", times)
    frames_of = {id(model.carbody): rot[:n, 1:10].reshape(n, 3, 3)}
    for c, body in enumerate(model.carbodies[1:]):
        frames_of[id(body)] = mbs.GetSensorStoredData(sensors[f"carbody{c + 2}_rot"])[:n, 1:10].reshape(n, 3, 3)
    gravity = np.array([0.0, 0.0, GRAVITY])
    modal = mbs.GetSensorStoredData(sensors["carbody_modes_acc"])[:n, 1:] if "carbody_modes_acc" in sensors else None
    bodies = model.comfort_bodies or [model.carbody] * len(model.comfort_points)
    for p, ((name, _), carbody) in enumerate(zip(model.comfort_points, bodies)):
        rotations = frames_of[id(carbody)]
        acc = mbs.GetSensorStoredData(sensors[f"floor_{name}_acc"])[:n, 1:4]
        # what a floor accelerometer in the carbody frame senses, less the static 1 g
        body = np.einsum("nji,nj->ni", rotations, acc + gravity) - gravity
        if modal is not None:  # plus the carbody's elastic modes at the point (vehicle/flexible.py)
            body = body + modal @ model.comfort_shapes[p, :, :3]
        for axis, column in zip("xyz", body.T):
            put(channels, units, "floor_{point}_a{axis}_mps2", column, point=name, axis=axis)
    arc = None
    lead = body_list(model)[0][0]  # the (front) carbody: the speed and arc length
    for name, (pos, vel, rotation) in _body_states(model, sensors, n).items():
        relative = track_relative(pos, rotation, frames)
        put(channels, units, "{body}_lateral_rel_m", relative["lateral"], body=name)
        put(channels, units, "{body}_vertical_rel_m", relative["vertical"], body=name)
        put(channels, units, "{body}_roll_rel_rad", relative["roll"], body=name)
        if not name.startswith("wheelset"):
            put(channels, units, "{rigid_body}_pitch_rel_rad", relative["pitch"], rigid_body=name)
        put(channels, units, "{body}_yaw_rel_rad", relative["yaw"], body=name)
        if name == lead:
            arc = relative["arc"]
            put(channels, units, "carbody_speed_mps", np.hypot(vel[:, 0], vel[:, 1]))
    put(channels, units, "track_arc_length_m", arc)
    element_channels, element_units, springs = _element_channels(model, dict(sensors, springs=spring_sensors), n)
    for j, data in enumerate(springs):
        for key in SPRING_KEYS:  # the air spring's channels air_spring{spring}_<key>, in the catalogue's order
            if key in data:
                put(channels, units, f"air_spring{{spring}}_{key}", data[key][:n], spring=j + 1)
    channels.update(element_channels)
    units.update(element_units)
    solver_rate = None
    if len(wheel_records):
        records = on_step_grid(np.array(wheel_records), step)
        solver_time = records[:, 0]
        wheels = records[:, 2:].reshape(len(records), -1, len(DETAILS))
        solver_rate = {"time_s": solver_time, "Y": wheels[:, :, DETAILS.index("Y")],
                       "Q": wheels[:, :, DETAILS.index("Q")]}
        _, decimated = safety.anti_alias_decimate(solver_time, records[:, 1:], rate)
        if len(decimated) < n:  # output times past the last whole decimation period: the raw values there
            tail = np.column_stack([np.interp(times[len(decimated):], solver_time, column)
                                    for column in records[:, 1:].T])
            decimated = np.vstack([decimated, tail])
        decimated = decimated[:n]
        traction = decimated[:, 0]
        if np.all(np.isfinite(traction)):
            put(channels, units, "traction_force_n", traction)
        per_wheel = decimated[:, 1:].reshape(n, -1, len(DETAILS))
        for k in range(len(model.wheelsets)):
            for s, side in enumerate(("left", "right")):
                for entry in catalogue.WHEEL_CHANNELS:
                    put(channels, units, entry.pattern, per_wheel[:, 2 * k + s, DETAILS.index(entry.detail)],
                        wheelset=k + 1, side=side)
        shifts = per_wheel[:, :, DETAILS.index("rail_shift_m")]  # each wheel's towards its flange
        for k in range(len(model.wheelsets)):
            put(channels, units, "wheelset{wheelset}_lateral_to_rails_m",
                0.5 * (shifts[:, 2 * k] - shifts[:, 2 * k + 1]), wheelset=k + 1)
            for s, side in enumerate(("left", "right")) if flange_shift is not None else ():
                put(channels, units, "wheelset{wheelset}_{side}_flangeway_clearance_m",
                    flange_shift - shifts[:, 2 * k + s], wheelset=k + 1, side=side)
    return channels, units, solver_rate


def on_step_grid(records: np.ndarray, step: float) -> np.ndarray:
    """Rows (time first) taken once per solver step, on exact instants t0 + k step.

    The solver's own times carry round-off over a long run, and it may end with a sliver of a step
    to reach the end time: a row is assigned to its nearest step, the last one wins, and a step
    without a row (none is expected) is interpolated.
    """
    t0 = records[0, 0]
    index = np.rint((records[:, 0] - t0) / step).astype(np.int64)
    last = len(index) - 1 - np.unique(index[::-1], return_index=True)[1]  # the last row of each step
    index, rows = index[last], records[last]
    grid = np.arange(index[-1] + 1)
    if len(index) != len(grid):
        rows = np.column_stack([np.interp(grid, index, column) for column in rows.T])
    rows[:, 0] = t0 + step * grid
    return rows


def track_relative(position, rotation, frames) -> dict:
    """Positions and angles of a body relative to the track frame at its arc length, per sample.

    Straight track: the frame is the global one, x the arc length. Curves: the frame of
    railsim.track.TrackFrames at the point of the centre line nearest the body. The vertical is
    counted from the first sample (the settled start). Roll and yaw are those of the body's y axis
    (for a wheelset its axle, so that its spin does not enter), pitch that of its x axis (for a
    wheelset the spin angle, which is not written).
    """
    n = len(position)
    if frames is None:
        arc = position[:, 0].copy()
        origins = np.column_stack([arc, np.zeros(n), np.zeros(n)])
        axes = np.broadcast_to(np.eye(3), (n, 3, 3))
    else:
        arc, origins, axes = np.zeros(n), np.zeros((n, 3)), np.zeros((n, 3, 3))
        s = float(position[0, 0])
        for i in range(n):
            s = frames.locate(position[i, 0], position[i, 1], s)
            origin, frame_axes, _ = frames.frame(s)
            arc[i], origins[i], axes[i] = s, origin, frame_axes
    local = np.einsum("nji,nj->ni", axes, position - origins)
    relative = np.einsum("nji,njk->nik", axes, rotation)
    side, forward = relative[:, :, 1], relative[:, :, 0]  # the body's y axis (a wheelset's axle) and x axis
    return {"arc": arc, "lateral": local[:, 1], "vertical": local[:, 2] - local[0, 2],
            "roll": np.arctan2(side[:, 2], side[:, 1]), "yaw": np.arctan2(-side[:, 0], side[:, 1]),
            "pitch": np.arctan2(-forward[:, 2], forward[:, 0])}


def _summary(scenario, params, channels, simulated, wall, irregularities, solver_rate=None, zone_start_m=0.0,
             plot_series=None):
    """The run's indices. ``zone_start_m``: distance travelled when the rear wheelset has passed the
    irregularities' fade-in; comfort and safety are evaluated from there on (EN 12299, EN 14363 zones)."""
    rate = scenario.output.sample_rate
    summary = {
        "simulated_time_s": simulated,
        "wall_time_s": wall,
        "real_time_factor": simulated / wall if wall > 0 else None,
        "speed_mps": scenario.speed,
        "vehicle_weight_n": params.unit_weight,
        "irregularity_seed": irregularities.seed if irregularities is not None else None,
        # the one zone comfort is evaluated over, here and by `railsim comfort RUN` (jobs/comfort.py)
        "evaluation_zone": {"start_m": zone_start_m, "start_s": zone_start_m / scenario.speed,
                            "rule": "from where the rear wheelset has passed the end of the irregularities' "
                                    f"{FADE_IN_LENGTH:g} m fade-in"},
    }
    q_columns = [f"wheelset{k}_{side}_Q_n" for k in range(1, len(params.unit_wheelset_positions) + 1)
                 for side in ("left", "right")]
    if all(c in channels for c in q_columns):
        summary["static_wheel_loads_n"] = [float(channels[c][0]) for c in q_columns]
    if "carbody_speed_mps" in channels:
        speed = channels["carbody_speed_mps"]
        summary["speed_held"] = {"min_mps": float(np.min(speed)), "max_mps": float(np.max(speed)),
                                 "max_traction_force_n": float(np.max(np.abs(channels.get("traction_force_n", [0.0]))))}
    points = {}
    for name in floor_points(channels):
        key = f"floor_{name}_a"
        if f"{key}x_mps2" not in channels:
            continue
        first = comfort.zone_first_sample(zone_start_m / scenario.speed, rate, len(channels[f"{key}x_mps2"]))
        if (len(channels[f"{key}x_mps2"]) - first) / rate < comfort.BLOCK_S:
            summary["comfort_note"] = (f"comfort not evaluated: {(len(channels[f'{key}x_mps2']) - first) / rate:.1f} s "
                                       f"after the fade-in, less than one {comfort.BLOCK_S:g} s block")
            continue
        ax, ay, az = (channels[f"{key}{axis}_mps2"] for axis in "xyz")
        # weighted from the start, evaluated after the fade-in (railsim.comfort.evaluate_point, as railsim comfort)
        point = comfort.evaluate_point(ax, ay, az, rate, start=first)
        if plot_series is not None:  # the continuous comfort itself, for the report's plot
            cc = point.continuous
            plot_series.setdefault("continuous_comfort", {})[name] = dict(
                cc, time_s=np.asarray(cc["time_s"]) + first / rate)
        points[name] = {**point.values, "vertical_weighting": point.vertical_weighting,
                        "complete_zone": point.complete_zone, "zones": len(point.values["N_MV_zones"]),
                        "evaluated_from_s": first / rate, "evaluated_s": point.duration_s}
    summary["comfort"] = points
    if solver_rate is not None and len(solver_rate["time_s"]) > 10:
        q = solver_rate["Q"]
        wheels = q.shape[1]
        distance = scenario.speed * (solver_rate["time_s"] - solver_rate["time_s"][0])
        names = [f"wheelset{k // 2 + 1}_{'left' if k % 2 == 0 else 'right'}" for k in range(wheels)]
        bodies = curve_bodies(build_geometry(scenario.track)) if scenario.track.segments else []  # [] on tangents
        curve = None
        if bodies and "track_arc_length_m" in channels:  # the quasi-static values over the curve body alone
            arc = np.interp(solver_rate["time_s"], channels["time_s"], channels["track_arc_length_m"])
            curve = curve_body_mask(bodies, arc, params.unit_wheelset_positions)
            if not np.any(curve):
                summary["quasi_static_note"] = "no quasi-static values: the car never ran wholly in the curve body"
                curve = None
        try:
            result = safety.en14363(solver_rate["time_s"], distance, solver_rate["Y"], q,
                                    np.repeat(params.static_wheel_loads(), 2), names,
                                    [f"wheelset{k + 1}" for k in range(wheels // 2)],
                                    zone_start_m=min(zone_start_m, 0.5 * float(distance[-1])),
                                    curve_mask=curve, speed_kmh=scenario.speed * 3.6, series=plot_series)
            if curve is not None:
                result["zone"]["curve_bodies"] = [{"start_m": a, "end_m": b} for a, b in bodies]
            summary["safety"] = {"en14363": result, "raw_q_min_n": float(np.min(q)),
                                 "raw_q_max_n": float(np.max(q))}
        except ValueError as error:
            summary["safety"] = {"en14363": None, "error": str(error)}
    return summary


def curve_bodies(geometry) -> list:
    """(start, end) arc lengths, m, of the constant-radius parts of a track (its "curve" segments; the
    transitions are not part of them)."""
    return [(float(start), float(start + segment.length)) for start, segment in zip(geometry.start, geometry.segments)
            if segment.kind == "curve"]


def curve_body_mask(bodies, carbody_arc_m, wheelset_offsets_m) -> np.ndarray:
    """True where every wheelset of the car is inside one constant-radius curve body.

    Parameters
    ----------
    bodies : list of (float, float)
        Start and end arc length of each curve body, m (:func:`curve_bodies`).
    carbody_arc_m : (samples,) array
        Arc length of the (front) carbody's centre, m.
    wheelset_offsets_m : sequence of float
        Wheelset positions along the track from that centre, m (front positive).

    Returns
    -------
    (samples,) bool array
        The samples over which EN 14363's quasi-static values are taken.
    """
    arc = np.asarray(carbody_arc_m, dtype=float)
    rear, front = arc + min(wheelset_offsets_m), arc + max(wheelset_offsets_m)
    mask = np.zeros(arc.shape, dtype=bool)
    for start, end in bodies:
        mask |= (rear >= start) & (front <= end)
    return mask


def floor_points(channels) -> list:
    """The floor measuring points of a run's channels, in the model's order: front, centre, rear; in a
    unit car1_front .. carN_rear (the points of floor_<point>_ax_mps2)."""
    return [key[len("floor_"):-len("_ax_mps2")] for key in channels
            if key.startswith("floor_") and key.endswith("_ax_mps2")]


def run_scenario(path, output_dir, overrides=(), progress: bool = True) -> dict:
    (variant,) = load_variants(path, overrides)
    return run_resolved(variant.spec.scenario, to_plain(variant.tree), output_dir, progress)


def run_resolved(scenario: ScenarioInput, resolved: dict, output_dir, progress: bool = True,
                 extra: dict | None = None) -> dict:
    """Simulate a validated scenario and write its results folder; ``resolved`` is written beside them."""
    result = simulate(scenario, progress)
    output = Path(output_dir)
    patterns = scenario.output.channels
    kept = {name: values for name, values in result.channels.items()
            if name == "time_s" or any(fnmatch.fnmatchcase(name, pattern) for pattern in patterns)}
    results.write_timeseries(output / "timeseries.h5", kept, result.units,
                             {"complete": result.complete, "message": result.message})
    summary = dict(result.summary)
    summary.update(extra or {})
    summary["software"] = results.software_versions()
    results.write_yaml(output / "scenario.resolved.yaml", resolved)
    floor = result.channels
    for name in floor_points(floor):
        if f"floor_{name}_ax_mps2" in floor:
            results.write_csv(output / f"floor_accelerations_{name}.csv", ("time_s", "ax_mps2", "ay_mps2", "az_mps2"),
                              [[float(v) for v in row] for row in zip(floor["time_s"], floor[f"floor_{name}_ax_mps2"],
                                                                      floor[f"floor_{name}_ay_mps2"],
                                                                      floor[f"floor_{name}_az_mps2"])])
    from railsim.report.run import write_report

    write_report(result, summary, output, scenario.output.plots)
    results.write_json(output / "summary.json", summary)  # last: its presence marks a finished folder
    return summary
