"""Simulation: scenario -> vehicle on track -> integrate -> results (time series, indices, report).

Drives railsim.vehicle; reads input through railsim.config; writes through railsim.results.
"""

from __future__ import annotations

import fnmatch
import functools
import math
import time
from dataclasses import dataclass
from pathlib import Path

import exudyn as exu
import exudyn.itemInterface as ii
import numpy as np
from tqdm import tqdm

from railsim import comfort, results, safety
from railsim.exudyn_settings import solver_settings
from railsim.config import load_variants, to_plain
from railsim.config.schema import ScenarioInput
from railsim.config.tracks import build_geometry, build_irregularities
from railsim.track.geometry import TrackFrames
from railsim.track.rails import RailPositions
from railsim.vehicle.assembly import GRAVITY, Body, VehicleParameters, build_vehicle
from railsim.wheelrail import Layout, WheelsetOnTrack, contact_table, load
from railsim.wheelrail.forces import ContactArrays, ContactParameters
from railsim.wheelrail.kernel import DETAILS

_OVT = exu.OutputVariableType
WHEEL_LIFT_LIMIT = 0.999  # dQ/Q0 beyond this on a wheel for 2 m of track counts as derailment by lift
Y_OVER_Q_DERAILMENT = 1.2  # sustained over 2 m: flange climbing
WHEEL_COLUMNS = [DETAILS.index(name) for name in ("Y", "Q", "normal_force")]  # of the compiled contact's details


def vehicle_parameters(spec) -> VehicleParameters:
    g, s = spec.geometry, spec.secondary
    air = s.air_spring.parameters() if s.air_spring is not None else None
    linear = (tuple(s.linear.stiffness), tuple(s.linear.damping), s.linear.bending_stiffness) if s.linear else None
    return VehicleParameters(
        wheel_radius=g.wheel_radius, semi_wheelbase=g.semi_wheelbase, semi_bogie_distance=g.semi_bogie_distance,
        primary_lateral=g.primary_lateral_semi_spacing, secondary_lateral=g.secondary_lateral_semi_spacing,
        carbody_cg_height=g.carbody_cg_height, bogie_cg_height=g.bogie_cg_height, secondary_height=g.secondary_height,
        carbody=Body(spec.carbody.mass, tuple(spec.carbody.inertia)), bogie=Body(spec.bogie.mass, tuple(spec.bogie.inertia)),
        wheelset=Body(spec.wheelset.mass, tuple(spec.wheelset.inertia)),
        primary_stiffness=tuple(spec.primary.stiffness), primary_damping=tuple(spec.primary.damping),
        air_spring=air, linear_secondary=linear, lateral_damper=s.lateral_damper,
        yaw_damper=(s.yaw_damper.damping, s.yaw_damper.lateral_semi_spacing, s.yaw_damper.series_stiffness)
        if s.yaw_damper else None,
        anti_roll_bar=s.anti_roll_bar, traction_link=s.traction_link,
        bump_stop=(s.bump_stop.displacement, s.bump_stop.force) if s.bump_stop else None)


def contact_arrays(spec) -> ContactArrays:
    """The wheel-rail contact arrays of a vehicle spec: its profile pair, or conical wheels."""
    arrays = profile_contact_arrays(spec)
    if spec.contact.model == "conical":
        return ContactArrays.conical(arrays, spec.contact.conicity, spec.geometry.wheel_radius)
    return arrays


def profile_contact_arrays(spec) -> ContactArrays:
    """The contact arrays of the vehicle's profile pair, whatever its contact model (cached per process)."""
    return _contact_arrays(*_contact_key(spec))


def contact_table_of(spec):
    """The contact geometry table of the vehicle's profile pair (cached per process)."""
    return _contact_table(*_contact_key(spec))


def contact_parameters(spec, creep_law: str | None = None) -> ContactParameters:
    return ContactParameters(friction=spec.contact.friction, creep_law=creep_law or spec.contact.creep_law)


def _contact_key(spec) -> tuple:
    c = spec.contact
    return c.wheel_profile, c.rail_profile, c.gauge, c.flange_back, spec.geometry.wheel_radius, c.rail_inclination


@functools.lru_cache(maxsize=8)
def _contact_table(wheel, rail, gauge, flange_back, radius, inclination):
    """The contact table of a profile pair and layout, built once per process (about a second)."""
    layout = Layout(gauge=gauge, flange_back=flange_back, wheel_radius=radius, rail_inclination=math.atan(inclination))
    pair = WheelsetOnTrack(load(wheel, "wheel"), load(rail, "rail"), layout)
    return contact_table(pair, 0.012, 1e-4)


@functools.lru_cache(maxsize=8)
def _contact_arrays(*key) -> ContactArrays:
    return ContactArrays.from_table(_contact_table(*key))


def rails_function(irregularities, ideal_until: float = 0.0, ramp: float = 50.0):
    """The rails' displacements along the track (railsim.track.rails.RailPositions), or None."""
    if irregularities is None:
        return None
    return RailPositions(irregularities, ideal_until, ramp)


@dataclass
class RunResult:
    channels: dict  # name -> array
    units: dict  # name -> unit
    summary: dict
    complete: bool
    message: str = ""
    model: object = None


def simulate(scenario: ScenarioInput, progress: bool = True) -> RunResult:
    started = time.perf_counter()
    params = vehicle_parameters(scenario.vehicle)
    arrays = contact_arrays(scenario.vehicle)
    contact = contact_parameters(scenario.vehicle)
    irregularities = build_irregularities(scenario.track)
    explicit = scenario.solver.integrator == "RK44"
    half_length = params.semi_bogie_distance + params.semi_wheelbase
    x0 = half_length + 5.0  # the rear wheelset 5 m into the track
    rails_at = rails_function(irregularities, ideal_until=x0 + half_length + 5.0)
    segments = scenario.track.segments or []
    curved = any(segment.type != "tangent" for segment in segments)
    if curved and segments[0].type != "tangent":
        from railsim.config import InputError

        raise InputError("the track must start with a tangent (the car starts settled on straight track)")
    frames = TrackFrames(build_geometry(scenario.track)) if curved else None
    model = build_vehicle(params, arrays, contact, scenario.speed, rails_at, explicit,
                          scenario.comfort_points_lateral_offset, x0, frames=frames)
    mbs = model.mbs
    length_needed = scenario.speed * scenario.run_time + 4 * half_length + 15
    if length_needed > scenario.track.total_length:
        from railsim.config import InputError

        raise InputError(f"track is {scenario.track.total_length:.0f} m long; the run needs {length_needed:.0f} m "
                         "(speed x duration plus the car)")

    rate = scenario.output.sample_rate
    period = 1.0 / rate
    store = dict(storeInternal=True, writeToFile=False)
    sensors = {}
    for name, local in model.comfort_points:
        sensors[f"floor_{name}_acc"] = mbs.AddSensor(ii.SensorBody(bodyNumber=model.carbody["body"], localPosition=list(local),
                                                                   outputVariableType=_OVT.Acceleration, **store))
    sensors["carbody_rot"] = mbs.AddSensor(ii.SensorNode(nodeNumber=model.carbody["node"],
                                                         outputVariableType=_OVT.RotationMatrix, **store))
    for k, ws in enumerate(model.wheelsets):
        sensors[f"wheelset{k + 1}_pos"] = mbs.AddSensor(ii.SensorNode(nodeNumber=ws["node"],
                                                                      outputVariableType=_OVT.Position, **store))
    spring_sensors = [spring.add_sensors(mbs, ii, **store) for spring in model.air_springs]
    for name, item, _ in model.suspension:
        for kind, variable in (("force", _OVT.ForceLocal), ("displacement", _OVT.DisplacementLocal)):
            # only for channels the output asks for (each sensor costs in every sample)
            wanted = [f"{name}_{kind}_{axis}_{'n' if kind == 'force' else 'm'}" for axis in "xyz"]
            if any(fnmatch.fnmatchcase(key, pattern) for key in wanted for pattern in scenario.output.channels):
                sensors[f"{name}:{kind}"] = mbs.AddSensor(ii.SensorObject(objectNumber=item, outputVariableType=variable,
                                                                         **store))

    wheel_records, spring_records = [], []
    compiled_springs = model.compiled is not None and model.compiled.spring_count > 0
    steps = int(round(scenario.run_time / scenario.solver.step))
    bar = tqdm(total=round(scenario.run_time, 3), unit="s sim", disable=None if progress else True, leave=False,
               bar_format="{l_bar}{bar}| {n:.1f}/{total:.1f} s simulated [{elapsed}<{remaining}, {postfix}]")
    state = {"next": 0.0, "stop": "", "lift": np.zeros(8), "climb": np.zeros(8), "shown": 0.0}
    window = max(1, int(round(2.0 / (scenario.speed * period))))

    def pre_step(mbs_, t):
        if t + 1e-12 < state["next"]:
            return True
        state["next"] += period
        q0 = params.static_wheel_load()
        compiled = model.compiled
        if compiled is not None:  # one evaluation serves the air springs' and the wheels' outputs
            states = compiled.evaluate_now(mbs_)
            if compiled_springs:
                spring_records.append(compiled.spring_array(states))
        if compiled is not None and compiled.contact is not None:
            wheels = compiled.details.reshape(-1, len(DETAILS))[:, WHEEL_COLUMNS]
        else:
            wheels = np.array([[d["Y"], d["Q"], d["normal_force"]] for element in model.elements
                               for d in element.details_at(mbs_)])
        # per wheel, front to back, left then right: Y, Q, N
        y, q = wheels[:, 0], wheels[:, 1]
        state["lift"] = np.where((q0 - q) / q0 > WHEEL_LIFT_LIMIT, state["lift"] + 1, 0)
        state["climb"] = np.where(np.abs(y) / np.maximum(q, 1.0) > Y_OVER_Q_DERAILMENT, state["climb"] + 1, 0)
        row = np.concatenate([[t], wheels.ravel()])
        wheel_records.append(row)
        position = mbs_.GetNodeOutput(model.carbody["node"], _OVT.Position)
        if not np.all(np.isfinite(row)) or not np.all(np.isfinite(position)):
            state["stop"] = f"the solution diverged (NaN) at t = {t:.3f} s"
            return False
        if np.any(state["lift"] >= window):
            state["stop"] = f"derailment: a wheel lifted off for 2 m at t = {t:.3f} s"
            return False
        for item, limit in model.bump_stops:
            deflection = mbs_.GetObjectOutput(item, _OVT.DisplacementLocal)[1]
            if abs(deflection) > limit:
                state["stop"] = (f"a lateral bump stop is pressed {abs(deflection) * 1e3:.1f} mm, beyond its last "
                                 f"tabulated point ({limit * 1e3:.0f} mm), at t = {t:.3f} s")
                return False
        if np.any(state["climb"] >= window):
            state["stop"] = f"derailment: Y/Q above {Y_OVER_Q_DERAILMENT} for 2 m (flange climbing) at t = {t:.3f} s"
            return False
        if t - state["shown"] >= 0.1:
            elapsed = time.perf_counter() - started
            bar.update(t - state["shown"])
            bar.set_postfix_str(f"{t / max(elapsed, 1e-9):.2f}x real time")
            state["shown"] = t
        return True

    mbs.SetPreStepUserFunction(pre_step)
    mbs.Assemble()
    settings = solver_settings(scenario.run_time, steps, period)
    settings.timeIntegration.newton.relativeTolerance = 1e-6
    settings.timeIntegration.computeLoadsJacobian = 2
    if model.compiled is not None:  # load (or, the first time ever, compile) the numba kernels untimed
        model.compiled.evaluate_now(mbs)
    solver_start = time.perf_counter()
    solver = exu.DynamicSolverType.RK44 if explicit else exu.DynamicSolverType.GeneralizedAlpha
    try:
        ok = mbs.SolveDynamic(settings, solverType=solver)
    except Exception as error:  # Exudyn raises on solver failure: keep what there is
        ok, state["stop"] = False, state["stop"] or f"solver failure: {error}"
    bar.close()
    wall = time.perf_counter() - solver_start
    if not ok and not state["stop"]:
        state["stop"] = "the solver stopped before the end"
    channels, units = _channels(model, sensors, spring_sensors, wheel_records, spring_records)
    simulated = float(channels["time_s"][-1]) if len(channels["time_s"]) else 0.0
    summary = _summary(scenario, params, channels, simulated, wall, irregularities)
    summary["complete"] = not state["stop"]
    summary["message"] = state["stop"] or "completed"
    return RunResult(channels, units, summary, not state["stop"], state["stop"], model)


def _channels(model, sensors, spring_sensors, wheel_records, spring_records=()):
    mbs = model.mbs
    channels, units = {}, {}
    rot = mbs.GetSensorStoredData(sensors["carbody_rot"])
    n = len(rot)
    channels["time_s"], units["time_s"] = rot[:, 0], "s"
    rotations = rot[:, 1:10].reshape(n, 3, 3)
    gravity = np.array([0.0, 0.0, GRAVITY])
    for name, _ in model.comfort_points:
        acc = mbs.GetSensorStoredData(sensors[f"floor_{name}_acc"])[:n, 1:4]
        # what a floor accelerometer in the carbody frame senses, less the static 1 g
        body = np.einsum("nji,nj->ni", rotations, acc + gravity) - gravity
        for axis, column in zip("xyz", body.T):
            key = f"floor_{name}_a{axis}_mps2"
            channels[key], units[key] = column, "m/s^2"
    for k in range(len(model.wheelsets)):
        pos = mbs.GetSensorStoredData(sensors[f"wheelset{k + 1}_pos"])[:n]
        channels[f"wheelset{k + 1}_lateral_m"], units[f"wheelset{k + 1}_lateral_m"] = pos[:, 2], "m"
    springs = [spring.channels(mbs, sens) for spring, sens in zip(model.air_springs, spring_sensors)]
    if spring_records:  # compiled air springs: sampled with the wheel records
        records = np.full((n,) + spring_records[0].shape, np.nan)
        count = min(len(spring_records), n)
        records[:count] = np.array(spring_records[:count])
        springs = [{key: records[:, j, c] for c, key in enumerate(model.compiled.SPRING_CHANNELS)
                    if key != "air_mass_displacement_m" or model.compiled.has_air_mass(j)}
                   for j in range(records.shape[1])]
    for j, data in enumerate(springs):
        for key, unit in (("force_z_n", "N"), ("compression_z_m", "m"), ("deflection_y_m", "m"), ("z2_z_m", "m"),
                          ("air_mass_displacement_m", "m")):
            if key in data:
                name = f"air_spring{j + 1}_{key}"
                channels[name], units[name] = data[key][:n], unit
    for name, _, axes in model.suspension:
        for kind, unit in (("force", "N"), ("displacement", "m")):
            if f"{name}:{kind}" not in sensors:
                continue
            data = mbs.GetSensorStoredData(sensors[f"{name}:{kind}"])[:n, 1:4]
            # joint component j is sign x bogie component b: channels in the bogie's axes (x forward, y left, z up)
            for j, (b, sign) in enumerate(axes):
                key = f"{name}_{kind}_{'xyz'[b]}_{'n' if unit == 'N' else 'm'}"
                channels[key], units[key] = sign * data[:, j], unit
    if wheel_records:
        records = np.array(wheel_records)
        count = min(len(records), n)
        for k in range(len(model.wheelsets)):
            for s, side in enumerate(("left", "right")):
                base = 1 + 3 * (2 * k + s)
                for offset, label in ((0, "Y"), (1, "Q")):
                    key = f"wheelset{k + 1}_{side}_{label}_n"
                    values = np.full(n, np.nan)
                    values[:count] = records[:count, base + offset]
                    channels[key], units[key] = values, "N"
    return channels, units


def _summary(scenario, params, channels, simulated, wall, irregularities):
    rate = scenario.output.sample_rate
    summary = {
        "simulated_time_s": simulated,
        "wall_time_s": wall,
        "real_time_factor": simulated / wall if wall > 0 else None,
        "speed_mps": scenario.speed,
        "vehicle_weight_n": params.weight,
        "irregularity_seed": irregularities.seed if irregularities is not None else None,
    }
    q_columns = [f"wheelset{k}_{side}_Q_n" for k in range(1, 5) for side in ("left", "right")]
    if all(c in channels for c in q_columns):
        first = [float(channels[c][0]) for c in q_columns]
        summary["static_wheel_loads_n"] = first
    points = {}
    for name in ("front", "centre", "rear"):
        key = f"floor_{name}_a"
        if f"{key}x_mps2" not in channels or simulated < 5.0:
            continue
        ax, ay, az = (channels[f"{key}{axis}_mps2"] for axis in "xyz")
        weighted = comfort.weight_channels(ax, ay, az, rate)
        mean = comfort.mean_comfort_standard(weighted)
        cc = comfort.continuous_comfort(weighted)
        points[name] = {"N_MV": mean["N_MV"], "N_VD": comfort.standing_comfort(weighted),
                        "Cc_x_max": float(np.max(cc["Cc_x"])), "Cc_y_max": float(np.max(cc["Cc_y"])),
                        "Cc_z_max": float(np.max(cc["Cc_z"])),
                        "Wz_lateral": comfort.sperling_spectral(ay, rate, "lateral"),
                        "Wz_vertical": comfort.sperling_spectral(az, rate, "vertical"),
                        "complete_zone": mean["complete_zone"]}
    summary["comfort"] = points
    if all(c in channels for c in q_columns):
        y = np.column_stack([channels[c.replace("_Q_", "_Y_")] for c in q_columns])
        q = np.column_stack([channels[c] for c in q_columns])
        keep = np.all(np.isfinite(q), axis=1)
        if np.count_nonzero(keep) > 2:
            summary["safety"] = safety.running_safety(channels["time_s"][keep], scenario.speed, y[keep], q[keep],
                                                      np.full(8, params.static_wheel_load()))
    return summary


def run_scenario(path, output_dir, overrides=(), progress: bool = True) -> dict:
    (variant,) = load_variants(path, overrides)
    return run_resolved(variant.spec.scenario, to_plain(variant.tree), output_dir, progress)


def run_resolved(scenario: ScenarioInput, resolved: dict, output_dir, progress: bool = True, extra: dict | None = None) -> dict:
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
    for name in ("front", "centre", "rear"):
        if f"floor_{name}_ax_mps2" in floor:
            results.write_csv(output / f"floor_accelerations_{name}.csv", ("time_s", "ax_mps2", "ay_mps2", "az_mps2"),
                              [[float(v) for v in row] for row in zip(floor["time_s"], floor[f"floor_{name}_ax_mps2"],
                                                                      floor[f"floor_{name}_ay_mps2"],
                                                                      floor[f"floor_{name}_az_mps2"])])
    from railsim.report.run import write_report

    write_report(result, summary, output)
    results.write_json(output / "summary.json", summary)  # last: its presence marks a finished folder
    return summary
