"""EN 12299, ISO 2631-1 and Sperling indices against hand results."""

import math

import numpy as np
import pytest

from railsim.comfort import indices
from railsim.comfort.weighting import DIGITAL_ERROR_LIMIT, get_weighting

RATE = 200.0


def sine(amplitude, frequency, duration, rate=RATE):
    t = np.arange(int(duration * rate)) / rate
    return amplitude * np.sin(2 * np.pi * frequency * t)


def test_n_mv_of_a_vertical_sinusoid():
    # 0.1 m/s^2 r.m.s. at 8 Hz vertical: every 5 s block has a_ZP = 0.1 |Wb(8 Hz)|, so N_MV = 6 * 0.1 |Wb(8)|
    az = sine(0.1 * math.sqrt(2), 8.0, 60.0)
    zero = np.zeros_like(az)
    weighted = indices.weight_channels(zero, zero, az, RATE)
    result = indices.mean_comfort_standard(weighted)
    assert result["N_MV"] == pytest.approx(6 * 0.1 * get_weighting("Wb").magnitude(8.0), rel=DIGITAL_ERROR_LIMIT)
    assert result["complete_zone"] is False and result["blocks_per_zone"] == [12]


def test_n_vd_of_a_lateral_sinusoid():
    # only y: N_VD = 3 sqrt(4 a^2) + 5 a = 11 a with a the weighted r.m.s. (P50 = P95 = a)
    ay = sine(0.2, 1.5, 60.0)
    zero = np.zeros_like(ay)
    a = 0.2 / math.sqrt(2) * get_weighting("Wd").magnitude(1.5)
    weighted = indices.weight_channels(zero, ay, zero, RATE)
    assert indices.standing_comfort(weighted) == pytest.approx(11 * a, rel=2 * DIGITAL_ERROR_LIMIT)


def test_block_and_percentile_bookkeeping():
    # 60 blocks of 5 s, block k (1..60) a sinusoid of r.m.s. k/100: the block r.m.s. are k/100 and
    # the 95th percentile (linear interpolation at 0.95 * 59 = 56.05) is (57 + 0.05)/100
    blocks = [math.sqrt(2) * k / 100 * np.sin(2 * np.pi * 2.0 * np.arange(1000) / RATE) for k in range(1, 61)]
    samples = np.concatenate(blocks)
    np.testing.assert_allclose(indices.block_rms(samples, RATE), np.arange(1, 61) / 100, rtol=1e-12)
    assert indices.percentile(indices.block_rms(samples, RATE), 95) == pytest.approx(0.5705, rel=1e-12)
    # the same signal on all three axes, taken as already weighted: N_MV = 6 sqrt(3) 0.5705
    channels = indices.WeightedChannels(RATE, samples, samples, samples)
    result = indices.mean_comfort_standard(channels)
    assert result["N_MV"] == pytest.approx(6 * math.sqrt(3) * 0.5705, rel=1e-12)
    assert result["complete_zone"] is True


def test_zones_of_a_long_run():
    samples = np.ones(int(11 * 60 * RATE))  # 11 min: two whole 5 min zones, the last minute left over
    assert len(indices._zones(samples, RATE)) == 2


def test_continuous_comfort_window():
    # zero for 10 s then 1: the 5 s r.m.s. ending at t = 12 s holds 2 s of ones -> sqrt(2/5)
    samples = np.concatenate([np.zeros(int(10 * RATE)), np.ones(int(10 * RATE))])
    times, values = indices.moving_rms(samples, RATE)
    assert times[0] == 5.0 and np.all(np.diff(times) == 1.0)
    assert values[list(times).index(12.0)] == pytest.approx(math.sqrt(2 / 5), rel=1e-12)


def test_iso2631_total_value():
    ax, ay, az = sine(0.3, 1.0, 60.0), sine(0.2, 2.0, 60.0), sine(0.5, 6.3, 60.0)
    result = indices.iso2631_comfort(ax[4000:], ay[4000:], az[4000:], RATE)
    expected = [0.3 / math.sqrt(2) * get_weighting("Wd").magnitude(1.0),
                0.2 / math.sqrt(2) * get_weighting("Wd").magnitude(2.0),
                0.5 / math.sqrt(2) * get_weighting("Wk").magnitude(6.3)]
    # first seconds hold the filter's start transient: 1 % over a 40 s record
    assert result["a_wz"] == pytest.approx(expected[2], rel=0.01)
    assert result["a_v"] == pytest.approx(math.sqrt(sum(e**2 for e in expected)), rel=0.01)


def test_sperling_two_hertz_sinusoid():
    # 1 m/s^2 peak at 2 Hz, vertical: Wz = (B(2) * 100)^0.3 = 3.43, with B(2) = 0.6101 by hand from
    # Garg & Dukkipati's B(f) (railsim.comfort.indices.sperling_weighting)
    assert indices.sperling_weighting(2.0) == pytest.approx(0.6101, rel=1e-3)
    assert indices.sperling_sinusoid(1.0, 2.0) == pytest.approx(3.433, abs=0.005)
    assert indices.sperling_spectral(sine(1.0, 2.0, 120.0), RATE) == pytest.approx(3.433, abs=0.01)


def test_sperling_lateral_is_weighted_higher():
    # lateral B is 1.25 times the vertical one, so Wz rises by 1.25^0.3
    ratio = indices.sperling_sinusoid(1.0, 2.0, "lateral") / indices.sperling_sinusoid(1.0, 2.0)
    assert ratio == pytest.approx(1.25**0.3, rel=1e-12)


def test_scale_words():
    assert indices.scale_word(1.5, indices.N_SCALE) == "comfortable"
    assert indices.scale_word(0.25, indices.CC_SCALE) == "comfortable"
    assert indices.scale_word(float("nan"), indices.N_SCALE) == "n/a"


def _floor_and_seat(duration=40.0):
    rng = np.random.default_rng(19)
    return [rng.normal(0.0, 0.1, int(duration * RATE)) for _ in range(6)]  # ax, ay, az, seat y, seat z, back x


def test_evaluate_point_is_the_separate_functions():
    # one evaluation (run summary and railsim comfort): the same numbers as each index's own function
    ax, ay, az, seat_y, seat_z, back_x = _floor_and_seat()
    point = indices.evaluate_point(ax, ay, az, RATE, wb="Wb_env", seat_y=seat_y, seat_z=seat_z, back_x=back_x,
                                   k=(1.4, 1.4, 1.0))
    weighted = indices.weight_channels(ax, ay, az, RATE, "Wb_env", seat_y, seat_z, back_x)
    mean = indices.mean_comfort_standard(weighted)
    iso = indices.iso2631_comfort(ax, ay, az, RATE, (1.4, 1.4, 1.0))
    values = point.values
    assert values["N_MV"] == mean["N_MV"] and values["N_MV_zones"] == mean["zones"]
    assert values["N_VD"] == indices.standing_comfort(weighted)
    assert values["N_VA"] == indices.seated_comfort(weighted) and values["N_VA"] is not None
    assert values["Cc_z_max"] == float(np.max(indices.continuous_comfort(weighted)["Cc_z"]))
    assert values["Wz_lateral"] == indices.sperling_spectral(ay, RATE, "lateral")
    assert values["a_v_iso2631"] == iso["a_v"] and values["a_wx_iso2631"] == iso["a_wx"]
    assert point.vertical_weighting == "Wb_env" and point.duration_s == pytest.approx(40.0)
    assert point.complete_zone is False and point.blocks_per_zone == [8]
    # every index of the table has its value, and the study's columns are rows of the table
    assert {index.key for index in indices.INDEX_TABLE} <= set(values)
    assert indices.STUDY_INDEX_KEYS == ("N_MV", "N_VD", "Wz_lateral", "Wz_vertical")


def test_evaluate_point_from_a_start_sample():
    # weighted from the first sample, evaluated from ``start`` on (a run's fade-in): not the same as
    # evaluating the tail alone, whose filters would start cold
    ax, ay, az, *_ = _floor_and_seat()
    start = int(7.5 * RATE)
    point = indices.evaluate_point(ax, ay, az, RATE, start=start)
    weighted = indices.weight_channels(ax, ay, az, RATE)
    tail = indices.WeightedChannels(RATE, weighted.floor_x[start:], weighted.floor_y[start:],
                                    weighted.floor_z[start:])
    assert point.values["N_MV"] == indices.mean_comfort_standard(tail)["N_MV"]
    assert point.values["N_VD"] == indices.standing_comfort(tail)
    assert point.values["Wz_vertical"] == indices.sperling_spectral(az[start:], RATE, "vertical")
    assert point.values["a_wz_iso2631"] == indices.rms(indices.apply_weighting(az, RATE, "Wk")[start:])
    assert point.values["N_VA"] is None and point.duration_s == pytest.approx(32.5)
    assert point.values["a_wz_iso2631"] != indices.iso2631_comfort(ax[start:], ay[start:], az[start:], RATE)["a_wz"]
