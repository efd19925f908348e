"""EN 14363 running-safety and track-loading assessment of simulated wheel-rail forces; console verdicts.

Plain functions on numpy arrays (N, m, s). Must not import Exudyn, railsim.config or the physics rooms.
The processing chain, the limits and the JSON shape are described in docs/safety.md.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from railsim.safety import filters, limits, processing

# A wheel whose 20 Hz filtered Q falls to or below this fraction of its static load Q0 counts as
# lifted (railsim's choice, not a number of the standard). Y/Q is then formed with Q held at this
# floor (never Y/0, never 0), any 2 m window holding a lifted sample counts as |(Y/Q)2m| of at least
# LIFTED_Y_OVER_Q, and the lift itself fails the assessment ("wheel_lift").
LIFT_FRACTION = 0.05
# Stands for the unbounded Y/Q of a wheel without load (Q -> 0): far over the 0.8 limit, and finite
# so that the result stays plain JSON (railsim's choice; any value over the limit gives the same verdict).
LIFTED_Y_OVER_Q = 10.0

QUANTITY_ORDER = ("y_over_q_2m_p99_85", "sum_y_2m_p99_85_n", "q_p99_85_n", "sum_y_rms_max_n",
                  "y_qst_n", "q_qst_n", "wheel_lift", "delta_q_over_q_p99_85")


def default_wheel_names(wheel_count: int) -> list[str]:
    """Default wheel names: wheelset1_left, wheelset1_right, wheelset2_left, ...

    Left is +y and wheelsets are numbered from the front (DESIGN.md, conventions).

    Parameters
    ----------
    wheel_count : int
        Number of wheels (two per wheelset).

    Returns
    -------
    list of str
    """
    return [f"wheelset{k // 2 + 1}_{'left' if k % 2 == 0 else 'right'}" for k in range(wheel_count)]


def default_wheelset_names(wheelset_count: int) -> list[str]:
    """Default wheelset names: wheelset1, wheelset2, ...

    Parameters
    ----------
    wheelset_count : int
        Number of wheelsets.

    Returns
    -------
    list of str
    """
    return [f"wheelset{k + 1}" for k in range(wheelset_count)]


def _two_sided(low, high, names, limit=None):
    """Worst of two-sided percentiles: the larger of |P0.15| and |P99.85| over the items."""
    magnitude = np.maximum(np.abs(low), np.abs(high))
    scale = magnitude / limit if limit is not None else magnitude
    k = int(np.argmax(scale))
    return k, {"value": float(magnitude[k]), "where": names[k],
               "tail": "p99_85" if abs(high[k]) >= abs(low[k]) else "p0_15",
               "p0_15": float(low[k]), "p99_85": float(high[k])}


def _one_sided(values, names, limit=None):
    scale = values / limit if limit is not None else values
    k = int(np.argmax(scale))
    return k, {"value": float(values[k]), "where": names[k]}


def en14363(time_s, distance_m, y_n, q_n, static_wheel_loads_n, wheel_names=None, wheelset_names=None, *,
            zone_start_m=None, zone_end_m=None, curve_mask=None, hunting_frequency_hz=None,
            vehicle_kind: str = "passenger", speed_kmh=None, series: dict | None = None) -> dict:
    """EN 14363 assessment (normal measuring method) of wheel-rail forces Y and Q from a run.

    Parameters
    ----------
    time_s : (samples,) array
        Instants at the output rate, >= 100 Hz; uneven steps are interpolated onto an even grid.
        Forces at a lower rate than the solver's must have been decimated with
        :func:`railsim.safety.anti_alias_decimate`, not by point sampling.
    distance_m : (samples,) array
        Position of the vehicle along the track, strictly increasing.
    y_n, q_n : (samples, wheels) arrays
        Lateral force Y and vertical force Q per wheel in N, wheels ordered wheelset 1 left,
        wheelset 1 right, wheelset 2 left, ...; Y of both wheels in the track's lateral axis, so that
        the track-shift force of a wheelset is Y_left + Y_right.
    static_wheel_loads_n : float or (wheels,) array
        Static vertical wheel force Q0 per wheel, N.
    wheel_names, wheelset_names : lists of str, optional
        Names used in the "where" fields; default wheelset1_left, ... and wheelset1, ...
    zone_start_m, zone_end_m : float, optional
        The evaluated zone [start, end] of track; default the whole record. Pass the end of the
        fade-in (initial transient, ramped irregularities) as ``zone_start_m``. The filters run over
        the whole record, so their own start transient is over before the zone begins.
    curve_mask : (samples,) bool array, optional
        True where the vehicle is in the circular curve; gives the quasi-static values Yqst, Qqst
        (P50) over the curve part of the zone.
    hunting_frequency_hz : float, optional
        f0 of the instability band pass f0 +- 2 Hz. If None it is estimated as the peak of the
        Welch spectrum of sum Y (all wheelsets, 0.5-15 Hz) in the zone.
    vehicle_kind : {"passenger", "locomotive", "multiple_unit", "freight"}
        Selects alpha of (sum Y)_lim.
    speed_kmh : float, optional
        Speed class for Q_lim; default the mean speed over the zone.

    Returns
    -------
    dict, JSON-serialisable (plain floats, bools, strings, lists, None); see docs/safety.md.
    Each quantity is {"value": worst over wheels or wheelsets, "where": its name, ...}; ``limits`` and
    ``within_limits`` are keyed by the same quantity names. Over a zone shorter than the section the
    standard's verdicts rest on (:func:`railsim.safety.limits.minimum_section_length`) there is no
    verdict: ``within_limits`` and ``passed`` are None and ``verdict_withheld`` gives the reason
    (see :func:`withhold_verdicts`); otherwise ``verdict_withheld`` is None.

    References
    ----------
    EN 14363:2016, 7.5 (assessment quantities and processing, normal measuring method) and 7.6
    (limit values); UIC 518:2009. Processing table checked against the GENSYS course page
    gensys.se/course/UIC518_tests.html. See :mod:`railsim.safety.limits` for each limit.
    """
    y = np.asarray(y_n, dtype=float)
    q = np.asarray(q_n, dtype=float)
    if y.ndim != 2 or y.shape != q.shape:
        raise ValueError(f"y_n {y.shape} and q_n {q.shape}: expected two arrays of the same shape (samples, wheels)")
    samples, wheel_count = y.shape
    if wheel_count % 2:
        raise ValueError(f"{wheel_count} wheels: expected pairs (left, right) per wheelset")
    wheelset_count = wheel_count // 2
    q0 = np.broadcast_to(np.asarray(static_wheel_loads_n, dtype=float), (wheel_count,)).copy()
    if np.any(q0 <= 0):
        raise ValueError("static_wheel_loads_n: expected positive static wheel forces")
    wheel_names = list(wheel_names) if wheel_names is not None else default_wheel_names(wheel_count)
    wheelset_names = list(wheelset_names) if wheelset_names is not None else default_wheelset_names(wheelset_count)
    if len(wheel_names) != wheel_count or len(wheelset_names) != wheelset_count:
        raise ValueError(f"expected {wheel_count} wheel names and {wheelset_count} wheelset names")
    distance = np.asarray(distance_m, dtype=float)
    time = np.asarray(time_s, dtype=float)
    if distance.shape != (samples,) or time.shape != (samples,):
        raise ValueError(f"time_s {time.shape} and distance_m {distance.shape}: expected ({samples},)")
    if not (np.all(np.isfinite(y)) and np.all(np.isfinite(q)) and np.all(np.isfinite(distance))):
        raise ValueError("y_n, q_n, distance_m: expected finite values")
    if np.any(np.diff(distance) <= 0):
        raise ValueError("distance_m: expected a strictly increasing position (speed > 0)")
    alpha = limits.track_shift_alpha(vehicle_kind)
    columns = [y, q, distance[:, None]]
    if curve_mask is not None:
        curve = np.asarray(curve_mask, dtype=bool)
        if curve.shape != (samples,):
            raise ValueError(f"curve_mask {curve.shape}: expected ({samples},)")
        columns.append(curve[:, None].astype(float))
    time, stacked, rate = filters.uniform_time(time, np.hstack(columns))
    distance = stacked[:, 2 * wheel_count]

    # 1. Y and Q: 20 Hz low pass at >= 1000 Hz (independent of the output rate)
    forces, fine_rate, factor = filters.assessment_lowpass(stacked[:, :2 * wheel_count], rate)
    fine_count = (samples - 1) * factor + 1  # the fine samples inside the record
    forces = forces[:fine_count]
    fine_time = time[0] + np.arange(fine_count) / fine_rate
    fine_distance = np.interp(fine_time, time, distance)
    y_f, q_f = forces[:, :wheel_count], forces[:, wheel_count:]
    spacing = float(np.median(np.diff(fine_distance)))

    start = float(fine_distance[0]) if zone_start_m is None else float(zone_start_m)
    end = float(fine_distance[-1]) if zone_end_m is None else float(zone_end_m)
    if start < fine_distance[0] - 1e-9 or end > fine_distance[-1] + 1e-9:
        raise ValueError(f"zone {start:.1f}..{end:.1f} m: outside the record "
                         f"{fine_distance[0]:.1f}..{fine_distance[-1]:.1f} m")
    if end - start < processing.SLIDING_MEAN_LENGTH_M:
        raise ValueError(f"zone {start:.1f}..{end:.1f} m: shorter than one 2 m window")
    in_zone = (fine_distance >= start - 1e-9) & (fine_distance <= end + 1e-9)
    if speed_kmh is None:
        zone_time = fine_time[in_zone]
        speed_kmh = 3.6 * (end - start) / (zone_time[-1] - zone_time[0])

    # 2. Y/Q per wheel, Q floored for lifted wheels, and (sum Y) per wheelset: 2 m means every 0.5 m
    q_floor = LIFT_FRACTION * q0
    lifted = q_f <= q_floor
    ratio = y_f / np.maximum(q_f, q_floor)
    _, ratio_2m = processing.sliding_mean(fine_distance, ratio, start, end)
    _, lift_2m = processing.sliding_mean(fine_distance, lifted.astype(float), start, end)
    lifted_window = lift_2m > 0
    ratio_2m = np.where(lifted_window, np.where(ratio_2m < 0, -1.0, 1.0)
                        * np.maximum(np.abs(ratio_2m), LIFTED_Y_OVER_Q), ratio_2m)
    sum_y = y_f[:, 0::2] + y_f[:, 1::2]
    _, sum_y_2m = processing.sliding_mean(fine_distance, sum_y, start, end)
    ratio_low, ratio_high = (processing.percentile(ratio_2m, p) for p in (processing.PERCENTILE_LOW,
                                                                           processing.PERCENTILE_HIGH))
    sum_low, sum_high = (processing.percentile(sum_y_2m, p) for p in (processing.PERCENTILE_LOW,
                                                                       processing.PERCENTILE_HIGH))

    # 3. Q and dQ/Q0 as sample values, weighted by track length
    grid, q_grid = processing.on_distance_grid(fine_distance, q_f, start, end, spacing)
    q_high = processing.percentile(q_grid, processing.PERCENTILE_HIGH)
    unloading_high = processing.percentile((q0 - q_grid) / q0, processing.PERCENTILE_HIGH)
    lifted_length = np.count_nonzero(q_grid <= q_floor, axis=0) * (grid[1] - grid[0])

    # 4. instability: sum Y band-passed at f0 +- 2 Hz, sliding r.m.s. over 100 m
    if hunting_frequency_hz is None:
        f0 = processing.hunting_frequency(sum_y[in_zone], fine_rate)
        f0_source = "spectrum"
    else:
        f0, f0_source = float(hunting_frequency_hz), "given"
    band = filters.hunting_band(f0)
    hunting = filters.bandpass(sum_y, fine_rate, *band)
    rms_window = min(processing.SLIDING_RMS_LENGTH_M, end - start)
    rms_ends, rms = processing.sliding_rms(fine_distance, hunting, start, end, rms_window)
    rms_max = rms.max(axis=0)

    # 5. limits per item; the worst item is the one nearest to (or furthest over) its limit
    wheelset_q0 = 0.5 * (q0[0::2] + q0[1::2])
    sum_y_limit = np.array([limits.track_shift_limit(v, vehicle_kind) for v in wheelset_q0])
    rms_limit = np.array([limits.instability_limit(v, vehicle_kind) for v in wheelset_q0])
    q_limit = np.array([limits.vertical_force_limit(v, speed_kmh) for v in q0])

    result: dict[str, Any] = {
        "standard": "EN 14363:2016 normal measuring method (on-track test processing) applied to simulation"}
    k, result["y_over_q_2m_p99_85"] = _two_sided(ratio_low, ratio_high, wheel_names)
    lim, ok = {"y_over_q_2m_p99_85": limits.Y_OVER_Q_LIMIT}, {}
    k, result["sum_y_2m_p99_85_n"] = _two_sided(sum_low, sum_high, wheelset_names, sum_y_limit)
    lim["sum_y_2m_p99_85_n"] = float(sum_y_limit[k])
    k, result["q_p99_85_n"] = _one_sided(q_high, wheel_names, q_limit)
    lim["q_p99_85_n"] = float(q_limit[k])
    k, result["sum_y_rms_max_n"] = _one_sided(rms_max, wheelset_names, rms_limit)
    result["sum_y_rms_max_n"].update({
        "at_m": float(rms_ends[np.argmax(rms[:, k])]), "window_m": float(rms_window),
        "hunting_frequency_hz": float(f0), "hunting_frequency_source": f0_source,
        "band_hz": [float(band[0]), float(band[1])]})
    lim["sum_y_rms_max_n"] = float(rms_limit[k])
    per_wheel = {name: {"y_over_q_2m_p0_15": float(ratio_low[i]), "y_over_q_2m_p99_85": float(ratio_high[i]),
                        "q_p99_85_n": float(q_high[i]), "delta_q_over_q_p99_85": float(unloading_high[i]),
                        "lifted_length_m": float(lifted_length[i]), "static_wheel_load_n": float(q0[i])}
                 for i, name in enumerate(wheel_names)}
    per_wheelset = {name: {"sum_y_2m_p0_15_n": float(sum_low[j]), "sum_y_2m_p99_85_n": float(sum_high[j]),
                           "sum_y_rms_max_n": float(rms_max[j])} for j, name in enumerate(wheelset_names)}

    curve_length = None
    if curve_mask is not None:
        fine_curve = np.interp(fine_time, time, stacked[:, 2 * wheel_count + 1]) > 0.5
        _, curve_grid = processing.on_distance_grid(fine_distance, fine_curve.astype(float), start, end, spacing)
        in_curve = curve_grid > 0.5
        if np.count_nonzero(in_curve) < 2:
            raise ValueError("curve_mask: no curve inside the evaluated zone")
        curve_length = float(np.count_nonzero(in_curve) * (grid[1] - grid[0]))
        _, y_grid = processing.on_distance_grid(fine_distance, y_f, start, end, spacing)
        y_qst = processing.percentile(y_grid[in_curve], processing.PERCENTILE_QUASI_STATIC)
        q_qst = processing.percentile(q_grid[in_curve], processing.PERCENTILE_QUASI_STATIC)
        # (Y/Q)qst: the P50 of the filtered Y/Q itself (Q floored as above), information only here
        _, ratio_grid = processing.on_distance_grid(fine_distance, ratio, start, end, spacing)
        ratio_qst = processing.percentile(ratio_grid[in_curve], processing.PERCENTILE_QUASI_STATIC)
        _, result["y_qst_n"] = _one_sided(np.abs(y_qst), wheel_names)
        _, result["q_qst_n"] = _one_sided(q_qst, wheel_names)
        k = int(np.argmax(np.abs(ratio_qst)))
        result["y_over_q_qst"] = {"value": float(np.abs(ratio_qst[k])), "where": wheel_names[k],
                                  "information_only": True}
        lim["y_qst_n"], lim["q_qst_n"] = limits.Y_QST_LIMIT_N, limits.Q_QST_LIMIT_N
        for i, name in enumerate(wheel_names):
            per_wheel[name].update({"y_qst_n": float(y_qst[i]), "q_qst_n": float(q_qst[i]),
                                    "y_over_q_qst": float(ratio_qst[i])})
    else:
        result["y_qst_n"] = result["q_qst_n"] = result["y_over_q_qst"] = None

    k = int(np.argmax(lifted_length))
    result["wheel_lift"] = {"value": float(lifted_length[k]), "where": wheel_names[k] if lifted_length[k] > 0 else None,
                            "wheels": [name for name, length in zip(wheel_names, lifted_length) if length > 0],
                            "threshold_fraction_of_q0": LIFT_FRACTION}
    lim["wheel_lift"] = 0.0
    _, result["delta_q_over_q_p99_85"] = _one_sided(unloading_high, wheel_names)
    result["delta_q_over_q_p99_85"]["information_only"] = True

    for key, limit in lim.items():
        ok[key] = bool(result[key]["value"] <= limit)
    result["limits"] = lim
    result["within_limits"] = ok
    result["passed"] = bool(all(ok.values()))
    result["verdict_withheld"] = None
    minimum = limits.minimum_section_length(speed_kmh)
    if end - start < minimum - 1e-9:
        withhold_verdicts(result, f"the assessed zone is {end - start:.0f} m long, shorter than the {minimum:.0f} m "
                                  f"section EN 14363 verdicts rest on at {speed_kmh:.0f} km/h "
                                  f"({limits.MIN_SECTION_SOURCE})")
    result["limit_sources"] = {key: limits.SOURCES[key] for key in QUANTITY_ORDER if key in lim or
                               key == "delta_q_over_q_p99_85"}
    result["per_wheel"] = per_wheel
    result["per_wheelset"] = per_wheelset
    result["zone"] = {"start_m": start, "end_m": end, "length_m": end - start, "start_given": zone_start_m is not None,
                      "curve_length_m": curve_length}
    if series is not None:  # the processed signals themselves, for plots (kept out of the result)
        ends, _ = processing.sliding_mean(fine_distance, ratio, start, end)
        series.update({"window_end_m": ends, "y_over_q_2m": ratio_2m, "sum_y_2m_n": sum_y_2m,
                       "grid_m": grid, "q_n": q_grid, "wheel_names": list(wheel_names),
                       "wheelset_names": list(wheelset_names), "y_over_q_limit": limits.Y_OVER_Q_LIMIT,
                       "sum_y_limit_n": sum_y_limit, "q_limit_n": q_limit, "q0_n": q0})
    result["speed_kmh"] = float(speed_kmh)
    result["vehicle_kind"] = vehicle_kind
    result["track_shift_alpha"] = alpha
    result["processing"] = {
        "input_rate_hz": float(rate), "internal_rate_hz": float(fine_rate),
        "lowpass": f"Butterworth order {filters.LOWPASS_ORDER}, {filters.LOWPASS_CUTOFF_HZ:g} Hz, causal",
        "sliding_mean_length_m": processing.SLIDING_MEAN_LENGTH_M, "sliding_step_m": processing.SLIDING_STEP_M,
        "windows_2m": int(ratio_2m.shape[0]),
        "percentiles": [processing.PERCENTILE_LOW, processing.PERCENTILE_HIGH],
        "percentile_method": "linear interpolation between order statistics (Hyndman-Fan type 7)",
        "rms_window_m": float(rms_window), "rms_window_complete": bool(rms_window >= processing.SLIDING_RMS_LENGTH_M),
        "bandpass": f"Butterworth {2 * filters.BANDPASS_PROTOTYPE_ORDER} poles, f0 +- "
                    f"{filters.BANDPASS_HALF_WIDTH_HZ:g} Hz, causal",
    }
    return result


def withhold_verdicts(result: dict, reason: str) -> dict:
    """Take the verdicts out of an :func:`en14363` result where the standard gives none.

    The values and limits stay; ``within_limits`` and ``passed`` become None and
    ``verdict_withheld`` says why (a zone shorter than the standard's section, a run that stopped
    early). A second reason is appended to the first.

    Parameters
    ----------
    result : dict
        What :func:`en14363` returned; changed in place.
    reason : str
        Why there is no verdict, one sentence for the console and the report.

    Returns
    -------
    dict
        ``result``.
    """
    earlier = result.get("verdict_withheld")
    result["within_limits"] = None
    result["passed"] = None
    result["verdict_withheld"] = reason if not earlier else f"{earlier}; {reason}"
    return result


_LABELS = {
    "y_over_q_2m_p99_85": ("(Y/Q)2m P0.15/P99.85", 1.0, "", "{:8.3f}"),
    "sum_y_2m_p99_85_n": ("(sum Y)2m P0.15/P99.85", 1e-3, " kN", "{:8.1f}"),
    "q_p99_85_n": ("Q P99.85", 1e-3, " kN", "{:8.1f}"),
    "sum_y_rms_max_n": ("(sum Y)rms 100 m max", 1e-3, " kN", "{:8.1f}"),
    "y_qst_n": ("Yqst P50 in curve", 1e-3, " kN", "{:8.1f}"),
    "q_qst_n": ("Qqst P50 in curve", 1e-3, " kN", "{:8.1f}"),
    "wheel_lift": ("wheel lift (Q <= 5 % Q0)", 1.0, " m", "{:8.2f}"),
    "delta_q_over_q_p99_85": ("dQ/Q0 P99.85", 1.0, "", "{:8.3f}"),
}


def format_verdicts(result: dict) -> tuple[list[str], list[str]]:
    """Console lines "quantity  value  limit  PASS/FAIL  where" of an :func:`en14363` result.

    dQ/Q0 is shown as information, without a verdict. Where the result's verdicts are withheld
    (``within_limits`` None) each line says "no verdict" and nothing is failing.

    Parameters
    ----------
    result : dict
        What :func:`en14363` returned.

    Returns
    -------
    lines : list of str
        One line per quantity, in :data:`QUANTITY_ORDER`.
    failing : list of str
        The keys of the quantities over their limits.
    """
    lines, failing = [], []
    judged = result.get("within_limits") is not None
    for key in QUANTITY_ORDER:
        quantity = result.get(key)
        if quantity is None:
            continue
        label, scale, unit, number = _LABELS[key]
        value = number.format(quantity["value"] * scale)
        where = quantity.get("where") or "-"
        if key in result.get("limits", {}):
            limit = number.format(result["limits"][key] * scale)
            if not judged:  # result["verdict_withheld"] says why
                lines.append(f"  {label:<24}{value}{unit:<3}  limit {limit}{unit:<3}  no verdict  {where}")
                continue
            verdict = "PASS" if result["within_limits"][key] else "FAIL"
            if verdict == "FAIL":
                failing.append(key)
            lines.append(f"  {label:<24}{value}{unit:<3}  limit {limit}{unit:<3}  {verdict}  {where}")
        else:
            lines.append(f"  {label:<24}{value}{unit:<3}  {'(information, no running limit)':<22}  {where}")
    return lines, failing


def flat_verdicts(result: dict | None) -> dict:
    """One table row of an :func:`en14363` result (the study's comparison table).

    Parameters
    ----------
    result : dict or None
        What :func:`en14363` returned; None where there was no assessment.

    Returns
    -------
    dict
        Each quantity's value and, where it has a limit, ``<key>_ok`` (True/False), plus
        ``safety_passed``; NaN and None where ``result`` is None.
    """
    row = {}
    for key in QUANTITY_ORDER:
        quantity = (result or {}).get(key)
        row[key] = quantity["value"] if quantity else float("nan")
        if key in (result or {}).get("limits", {}) or result is None:
            row[f"{key}_ok"] = (result.get("within_limits") or {}).get(key) if result else None
    row["safety_passed"] = result.get("passed") if result else None
    return row


