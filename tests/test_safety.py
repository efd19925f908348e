"""EN 14363 processing on signals whose answer is known by hand: filter gains, sliding means,
percentiles, rate independence, limits, instability r.m.s., lifted wheels, zones."""

import json
import math

import numpy as np
import pytest

from railsim import safety
from railsim.safety import limits

Q0 = 60e3


def amplitude(x, t, frequency):
    """Amplitude of the ``frequency`` component by least squares on sin and cos (exact for a pure sine)."""
    basis = np.column_stack([np.sin(2 * np.pi * frequency * t), np.cos(2 * np.pi * frequency * t)])
    (a, b), *_ = np.linalg.lstsq(basis, x, rcond=None)
    return math.hypot(a, b)


def run(rate, seconds, speed):
    t = np.arange(0.0, seconds, 1.0 / rate)
    return t, speed * t


@pytest.mark.parametrize("rate", [100.0, 200.0, 1000.0])
def test_20hz_lowpass_gain_at_5_25_and_60_hz(rate):
    # the 4th-order Butterworth has |H| = 1/sqrt(1 + (f/20)^8): 5 Hz 0.99998, 25 Hz 0.3790, 60 Hz 0.0123.
    # It runs at >= 1000 Hz, where the bilinear warping moves 25 Hz to 25.02 Hz (0.25 % in |H|), and the
    # polyphase interpolator of a 100 Hz input adds < 0.2 %: tolerance 1 %. At 60 Hz the warping is
    # 4 % of an already tiny gain: there the test only asks that the sine is gone (< 1.3 %).
    t = np.arange(0.0, 10.0, 1.0 / rate)
    steady = t > 2.0  # the filter's own transient (time constant ~ 1/(2 pi 20 Hz)) long gone
    gains = {}
    for frequency in (5.0, 25.0, 60.0):
        if frequency >= rate / 2:
            continue
        filtered, internal, factor = safety.assessment_lowpass(np.sin(2 * np.pi * frequency * t), rate)
        assert internal >= 1000.0
        gains[frequency] = amplitude(filtered[::factor][:len(t)][steady], t[steady], frequency)
    assert gains[5.0] == pytest.approx(float(safety.lowpass_gain(5.0)), rel=1e-2)
    assert gains[25.0] == pytest.approx(float(safety.lowpass_gain(25.0)), rel=1e-2)
    assert safety.lowpass_gain(5.0) > 0.9999
    assert gains[25.0] < 0.385  # 25 Hz comes out at 38 % of its amplitude...
    if 60.0 in gains:
        assert gains[60.0] < 0.013  # ...and 60 Hz is gone


def test_sliding_mean_of_a_step_is_a_2m_ramp():
    # Q steps from 60 to 80 kN between the samples at 99.99 m and 100.00 m. Taken as piecewise linear, that
    # is the same integral as a sharp step at 99.995 m, so the mean over [x - 2, x] is
    # 60 + 20 * clip((x - 99.995) / 2, 0, 1) kN exactly.
    distance = np.arange(0.0, 200.0 + 1e-9, 0.01)
    q = np.where(distance < 99.995, 60e3, 80e3)
    ends, means = safety.sliding_mean(distance, q, 90.0, 110.0)
    assert ends[0] == pytest.approx(92.0) and np.allclose(np.diff(ends), 0.5)  # 2 m windows every 0.5 m
    expected = 60e3 + 20e3 * np.clip((ends - 99.995) / 2.0, 0.0, 1.0)
    assert np.max(np.abs(means - expected)) < 1e-6
    assert means[ends == 101.0][0] == pytest.approx(60e3 + 20e3 * 1.005 / 2)


def test_percentile_of_a_ramp_is_exact():
    # type-7 percentile of n evenly spaced values from a to b: a + (b - a) p/100 exactly, in any order
    values = np.random.default_rng(3).permutation(np.linspace(0.0, 1.0, 10001))
    assert safety.percentile(values, 99.85) == pytest.approx(0.9985, abs=1e-12)
    assert safety.percentile(values, 0.15) == pytest.approx(0.0015, abs=1e-12)
    # and a large uniform sample: P99.85 within 5 standard errors sqrt(p (1 - p) / n) = 3.9e-5
    uniform = np.random.default_rng(4).uniform(0.0, 1.0, 1_000_000)
    assert safety.percentile(uniform, 99.85) == pytest.approx(0.9985, abs=2e-4)


def test_q_percentiles_of_a_ramp_through_the_whole_chain():
    # Q rises linearly with distance, 20 kN per 1000 m, through 50 kN at 100 m (the zone 100..1100 m); at
    # 40 m/s that is 800 N/s. The causal 20 Hz Butterworth passes a ramp delayed by its DC group delay
    # tau0 = 2.6131 / (2 pi 20 Hz) = 20.8 ms (2.6131: the s^1 coefficient of the 4th-order Butterworth
    # polynomial), i.e. 16.6 N lower. By track length Q is then evenly spread over the zone, so
    # P99.85 = 50 + 20 x 0.9985 kN - 16.6 N and dQ/Q0 P99.85 = (Q0 - (50 + 20 x 0.0015 kN - 16.6 N)) / Q0.
    t, d = run(200.0, 28.0, 40.0)
    start, end = 100.0, 1100.0
    q = np.repeat((50e3 + 20.0 * (d - start))[:, None], 4, axis=1)
    lag = 800.0 * 2.6131 / (2 * np.pi * 20.0)
    result = safety.en14363(t, d, np.zeros_like(q), q, Q0, zone_start_m=start, zone_end_m=end,
                            hunting_frequency_hz=5.0)
    assert result["q_p99_85_n"]["value"] == pytest.approx(50e3 + 20e3 * 0.9985 - lag, abs=0.5)
    assert result["delta_q_over_q_p99_85"]["value"] == pytest.approx(
        (Q0 - (50e3 + 20e3 * 0.0015 - lag)) / Q0, abs=1e-5)
    assert result["delta_q_over_q_p99_85"]["information_only"] is True
    assert "delta_q_over_q_p99_85" not in result["limits"]  # information, not a running limit


def _synthetic_forces(t, seed=7):
    """Y, Q for 2 wheelsets with content from 0.7 Hz to 290 Hz: the 185 Hz and 290 Hz parts alias into
    15 Hz and 90 Hz at 200 Hz if point-sampled."""
    rng = np.random.default_rng(seed)
    frequencies = np.array([0.7, 3.1, 5.0, 13.0, 27.0, 45.0, 85.0, 185.0, 290.0])
    y_amp = np.array([4e3, 3e3, 6e3, 2e3, 2e3, 1.5e3, 1.5e3, 5e3, 4e3])
    q_amp = np.array([3e3, 2e3, 1e3, 3e3, 3e3, 2e3, 2e3, 8e3, 6e3])
    y = np.zeros((len(t), 4))
    q = np.zeros((len(t), 4))
    for wheel in range(4):
        phase_y, phase_q = rng.uniform(0, 2 * np.pi, (2, len(frequencies)))
        y[:, wheel] = (y_amp * np.sin(2 * np.pi * np.outer(t, frequencies) + phase_y)).sum(axis=1)
        q[:, wheel] = Q0 + (q_amp * np.sin(2 * np.pi * np.outer(t, frequencies) + phase_q)).sum(axis=1)
    return y, q


KEYS = ("y_over_q_2m_p99_85", "sum_y_2m_p99_85_n", "q_p99_85_n", "sum_y_rms_max_n", "delta_q_over_q_p99_85")


def test_whole_chain_same_at_200hz_and_1khz_but_not_when_point_sampled():
    solver_rate, speed = 5000.0, 40.0
    t = np.arange(0.0, 20.0, 1.0 / solver_rate)
    y, q = _synthetic_forces(t)
    answers = {}
    for rate in (1000.0, 200.0, 100.0):
        t_out, forces = safety.anti_alias_decimate(t, np.hstack([y, q]), rate)
        answers[rate] = safety.en14363(t_out, speed * t_out, forces[:, :4], forces[:, 4:], Q0, zone_start_m=60.0)
    for key in KEYS:
        reference = answers[1000.0][key]["value"]
        assert answers[200.0][key]["value"] == pytest.approx(reference, rel=0.02), key
        assert answers[100.0][key]["value"] == pytest.approx(reference, rel=0.02), key
        assert answers[200.0][key]["where"] == answers[1000.0][key]["where"]
    assert answers[200.0]["sum_y_rms_max_n"]["hunting_frequency_hz"] == pytest.approx(5.0, abs=0.1)
    # point sampling at 200 Hz folds 185 Hz onto 15 Hz, inside the 20 Hz band: the answer moves by > 2 %
    step = int(solver_rate / 200.0)
    aliased = safety.en14363(t[::step], speed * t[::step], y[::step], q[::step], Q0, zone_start_m=60.0)
    moved = [abs(aliased[key]["value"] / answers[1000.0][key]["value"] - 1) for key in KEYS]
    assert max(moved) > 0.02


def test_limit_formulas():
    assert safety.track_shift_limit(60e3) == pytest.approx(50e3)  # 10 + 2 x 60 / 3 kN
    assert safety.track_shift_limit(60e3, "freight") == pytest.approx(0.85 * 50e3)
    assert safety.instability_limit(60e3) == pytest.approx(25e3)  # half of (sum Y)lim
    assert safety.vertical_force_limit(60e3, 160.0) == pytest.approx(150e3)  # 90 + 60 kN under the 200 kN cap
    assert safety.vertical_force_limit(115e3, 160.0) == pytest.approx(200e3)  # capped
    assert safety.vertical_force_limit(115e3, 200.0) == pytest.approx(190e3)
    assert safety.vertical_force_limit(115e3, 250.0) == pytest.approx(180e3)
    assert safety.vertical_force_limit(115e3, 300.0) == pytest.approx(170e3)
    assert safety.vertical_force_limit(115e3, 320.0) == pytest.approx(160e3)
    assert safety.Y_OVER_Q_LIMIT == 0.8
    assert limits.Y_QST_LIMIT_N == 60e3 and limits.Q_QST_LIMIT_N == 145e3
    with pytest.raises(ValueError, match="vehicle_kind"):
        safety.track_shift_limit(60e3, "tram")


@pytest.mark.parametrize("given", [5.0, None])
def test_instability_rms_of_a_sine_is_amplitude_over_root_2(given):
    # sum Y = A sin(2 pi 5 t) at 50 m/s: a 100 m window is 2 s, ten whole periods, so the sliding r.m.s.
    # after the 3..7 Hz band pass is A |H(5 Hz)| / sqrt(2), |H| = 0.9992 (analogue prototype; at the
    # 1000 Hz internal rate the digital one differs by < 0.01 %).
    amplitude_n, f0 = 20e3, 5.0
    t, d = run(200.0, 30.0, 50.0)
    y = np.zeros((len(t), 4))
    y[:, 0] = amplitude_n * np.sin(2 * np.pi * f0 * t)
    q = np.full_like(y, Q0)
    result = safety.en14363(t, d, y, q, Q0, zone_start_m=100.0, hunting_frequency_hz=given)
    rms = result["sum_y_rms_max_n"]
    gain = float(safety.bandpass_gain(f0, 3.0, 7.0))
    assert gain == pytest.approx(0.9992, abs=1e-4)
    assert rms["value"] == pytest.approx(amplitude_n * gain / math.sqrt(2), rel=2e-3)
    assert rms["value"] == pytest.approx(amplitude_n / math.sqrt(2), rel=2e-3)
    assert rms["where"] == "wheelset1" and rms["window_m"] == 100.0
    assert rms["hunting_frequency_source"] == ("given" if given else "spectrum")
    assert rms["hunting_frequency_hz"] == pytest.approx(f0, abs=0.05)
    assert result["limits"]["sum_y_rms_max_n"] == pytest.approx(25e3)
    # the 2 m mean spans T = 0.04 s of the sine: amplitude A sin(pi f T)/(pi f T) = 0.9355 A; its P99.85
    # (arcsine distribution) is that amplitude times sin(pi (0.9985 - 0.5)) = 0.99989
    x = np.pi * f0 * 0.04
    expected = amplitude_n * np.sin(x) / x * np.sin(np.pi * 0.4985) * float(safety.lowpass_gain(f0))
    assert result["sum_y_2m_p99_85_n"]["value"] == pytest.approx(expected, rel=1e-3)


def _lift_case():
    t, d = run(200.0, 12.0, 20.0)  # 240 m
    q = np.full((len(t), 4), Q0)
    y = np.zeros_like(q)
    y[:, 0] = 10e3
    lifted = (d > 150.0) & (d < 153.0)  # wheel 1 off the rail for 3 m, carrying neither Q nor Y
    q[lifted, 0] = 0.0
    y[lifted, 0] = 0.0
    return t, d, y, q


def test_lifted_wheel_does_not_give_y_over_q_zero():
    t, d, y, q = _lift_case()
    result = safety.en14363(t, d, y, q, Q0, zone_start_m=20.0)
    ratio = result["y_over_q_2m_p99_85"]
    # the old code counted the lifted wheel's Y/Q as 0; here every 2 m window touching the lift counts as
    # |Y/Q| = 10 (LIFTED_Y_OVER_Q); about 9 of 436 windows (2 %) do, more than the 0.15 % tail
    assert ratio["value"] == pytest.approx(safety.LIFTED_Y_OVER_Q) and ratio["where"] == "wheelset1_left"
    assert result["within_limits"]["y_over_q_2m_p99_85"] is False
    lift = result["wheel_lift"]
    # Q below 5 % of Q0 after the 20 Hz filter: 3 m less the filter's fall and rise (~0.6 m at 20 m/s)
    assert lift["where"] == "wheelset1_left" and lift["wheels"] == ["wheelset1_left"]
    assert 2.0 < lift["value"] < 3.2
    assert result["within_limits"]["wheel_lift"] is False and result["passed"] is False
    assert result["per_wheel"]["wheelset1_right"]["lifted_length_m"] == 0.0


def test_format_verdicts_lists_failures_and_result_is_plain_json():
    t, d, y, q = _lift_case()
    result = safety.en14363(t, d, y, q, Q0, zone_start_m=20.0)
    lines, failing = safety.format_verdicts(result)
    assert set(failing) == {"y_over_q_2m_p99_85", "wheel_lift"}
    assert any("FAIL" in line and "Y/Q" in line for line in lines)
    assert any("PASS" in line and "Q P99.85" in line for line in lines)
    assert any("dQ/Q0" in line and "information" in line for line in lines)
    text = json.dumps(result, allow_nan=False)  # plain floats, bools, strings, None

    def plain(node):
        if isinstance(node, dict):
            return all(isinstance(k, str) and plain(v) for k, v in node.items())
        if isinstance(node, list):
            return all(plain(v) for v in node)
        return node is None or type(node) in (float, int, bool, str)

    assert plain(json.loads(text)) and plain(result)


def test_fade_in_is_left_out_by_the_zone_start():
    # a 40 kN lateral force on wheel 1 during the first 30 m (a fade-in transient), nothing after
    t, d = run(200.0, 15.0, 20.0)
    q = np.full((len(t), 4), Q0)
    y = np.zeros_like(q)
    y[d < 30.0, 0] = 40e3
    whole = safety.en14363(t, d, y, q, Q0)
    zoned = safety.en14363(t, d, y, q, Q0, zone_start_m=40.0)
    assert whole["y_over_q_2m_p99_85"]["value"] == pytest.approx(40e3 / Q0, rel=1e-3)
    assert zoned["y_over_q_2m_p99_85"]["value"] < 1e-6
    assert zoned["zone"]["start_m"] == 40.0 and zoned["zone"]["start_given"] is True
    assert whole["zone"]["start_given"] is False


def test_quasi_static_values_in_the_curve_zone():
    # in the curve (300..700 m) the outer wheel carries Y = -30 kN and Q = 75 kN with a +-5 kN 8 Hz ripple;
    # P50 of the ripple is its centre, so Yqst = 30 kN and Qqst = 75 kN. The 20 Hz filter's step responses
    # at the two curve ends put at most ~1 m each of samples on one side of the median (0.5 % of 400 m);
    # the ripple's density at its centre is 1/(pi 5 kN), so the median can move by 0.005 pi 5 kN = 79 N:
    # tolerance 100 N
    t, d = run(200.0, 40.0, 25.0)
    curve = (d >= 300.0) & (d <= 700.0)
    ripple = 5e3 * np.sin(2 * np.pi * 8.0 * t)
    q = np.full((len(t), 4), Q0)
    y = np.zeros_like(q)
    q[curve, 1] = 75e3 + ripple[curve]
    y[curve, 1] = -30e3 + ripple[curve]
    result = safety.en14363(t, d, y, q, Q0, zone_start_m=50.0, curve_mask=curve, hunting_frequency_hz=5.0)
    assert result["y_qst_n"]["where"] == "wheelset1_right"
    assert result["y_qst_n"]["value"] == pytest.approx(30e3, abs=100.0)
    assert result["per_wheel"]["wheelset1_right"]["y_qst_n"] == pytest.approx(-30e3, abs=100.0)
    assert result["q_qst_n"]["value"] == pytest.approx(75e3, abs=100.0)
    assert result["limits"]["y_qst_n"] == 60e3 and result["limits"]["q_qst_n"] == 145e3
    assert result["zone"]["curve_length_m"] == pytest.approx(400.0, abs=0.5)


def test_input_below_100hz_is_refused():
    t, d = run(50.0, 10.0, 20.0)
    q = np.full((len(t), 2), Q0)
    with pytest.raises(ValueError, match="at least 100 Hz"):
        safety.en14363(t, d, np.zeros_like(q), q, Q0)



def test_quasi_static_y_over_q_is_the_median_of_the_ratio():
    # the curve case above: Y/Q = (-30 kN + r)/(75 kN + r) is monotone in the ripple r, so its P50 is that of
    # r = 0, -0.4. The median of r may move by 79 N (above); d(Y/Q)/dr = 105 kN / (75 kN)^2 = 0.0187 per kN
    # turns that into 0.0015: tolerance 0.002
    t, d = run(200.0, 40.0, 25.0)
    curve = (d >= 300.0) & (d <= 700.0)
    ripple = 5e3 * np.sin(2 * np.pi * 8.0 * t)
    q = np.full((len(t), 4), Q0)
    y = np.zeros_like(q)
    q[curve, 1] = 75e3 + ripple[curve]
    y[curve, 1] = -30e3 + ripple[curve]
    result = safety.en14363(t, d, y, q, Q0, zone_start_m=50.0, curve_mask=curve, hunting_frequency_hz=5.0)
    assert result["per_wheel"]["wheelset1_right"]["y_over_q_qst"] == pytest.approx(-0.4, abs=0.002)
    assert result["per_wheel"]["wheelset1_left"]["y_over_q_qst"] == pytest.approx(0.0, abs=1e-9)
    assert result["y_over_q_qst"]["where"] == "wheelset1_right" and result["y_over_q_qst"]["information_only"]
    assert "y_over_q_qst" not in result["limits"]  # no running limit on R >= 250 m
    assert result["verdict_withheld"] is None and result["passed"] is True


@pytest.mark.parametrize("speed_kmh, length_m", [(80.0, 100.0), (139.9, 100.0), (140.0, 250.0), (220.0, 250.0),
                                                 (220.1, 500.0), (300.0, 500.0)])
def test_minimum_section_length_by_speed_class(speed_kmh, length_m):
    # 100 m below 140 km/h, 250 m for 140-220 km/h, 500 m above (limits.MIN_SECTION_LENGTHS_M and its source)
    assert limits.minimum_section_length(speed_kmh) == length_m


def _over_the_limit(length_m):
    """Y/Q 0.87 on one wheel over a zone of ``length_m`` from 40 m, at 120 km/h (over the 0.8 limit)."""
    speed = 120 / 3.6
    t, d = run(200.0, (40.0 + length_m + 5.0) / speed, speed)
    q = np.full((len(t), 4), Q0)
    y = np.zeros_like(q)
    y[:, 0] = 0.87 * Q0
    return safety.en14363(t, d, y, q, Q0, zone_start_m=40.0, zone_end_m=40.0 + length_m, hunting_frequency_hz=5.0)


def test_a_zone_shorter_than_the_section_gives_no_verdict():
    # the tracker's case: 83 m assessed at 120 km/h, under the 100 m section of that speed class. The values and
    # limits stay; there is no PASS and no FAIL, and the reason names both lengths
    short = _over_the_limit(83.0)
    assert short["within_limits"] is None and short["passed"] is None
    assert "83 m" in short["verdict_withheld"] and "100 m" in short["verdict_withheld"]
    assert short["y_over_q_2m_p99_85"]["value"] == pytest.approx(0.87, rel=1e-3)
    assert short["limits"]["y_over_q_2m_p99_85"] == 0.8
    lines, failing = safety.format_verdicts(short)
    assert not failing and not any("PASS" in line or "FAIL" in line for line in lines)
    assert sum("no verdict" in line for line in lines) == len(short["limits"])
    row = safety.flat_verdicts(short)
    assert row["safety_passed"] is None and row["y_over_q_2m_p99_85_ok"] is None
    json.dumps(short, allow_nan=False)
    # the same signal over a whole 100 m section: the verdict, FAIL, as before
    whole = _over_the_limit(100.0)
    assert whole["verdict_withheld"] is None and whole["passed"] is False
    assert whole["within_limits"]["y_over_q_2m_p99_85"] is False


def test_withheld_reasons_add_up():
    result = safety.withhold_verdicts(_over_the_limit(83.0), "the run stopped early")
    assert result["verdict_withheld"].startswith("the assessed zone is 83 m long")
    assert result["verdict_withheld"].endswith("; the run stopped early") and result["within_limits"] is None
