"""Comfort weightings against the published ISO 2631-1 table; Sperling against its formula."""

import numpy as np
import pytest

from asymdyn.vehicle.analysis.comfort import WEIGHTINGS, sperling_index, weighted_rms

F = [
    0.5,
    0.63,
    0.8,
    1.0,
    1.25,
    1.6,
    2.0,
    2.5,
    3.15,
    4.0,
    5.0,
    6.3,
    8.0,
    10.0,
    12.5,
    16.0,
    20.0,
    25.0,
    31.5,
    40.0,
    50.0,
    63.0,
    80.0,
]
# ISO 2631-1:1997 Table 3, weighting factors (x 1000): Wk (vertical) and Wd (horizontal)
WK = [
    418,
    459,
    477,
    482,
    484,
    494,
    531,
    631,
    804,
    967,
    1039,
    1054,
    1036,
    988,
    902,
    768,
    636,
    513,
    405,
    314,
    246,
    186,
    132,
]
WD = [
    853,
    944,
    992,
    1011,
    1008,
    968,
    890,
    776,
    642,
    512,
    409,
    323,
    253,
    202,
    161,
    125,
    100,
    80,
    63.2,
    49.4,
    38.8,
    29.5,
    21.1,
]


@pytest.mark.parametrize("name, table", [("Wk", WK), ("Wd", WD)])
def test_weightings_match_the_iso_2631_table(name, table):
    got = np.abs(WEIGHTINGS[name].response(np.array(F)))
    # the table is rounded to three digits; allow one unit of the last digit (and 1 % at the small values)
    np.testing.assert_allclose(got, np.array(table) / 1000, rtol=0.01, atol=0.0015)


def test_weighted_rms_of_a_sine_is_weight_times_rms():
    dt, f = 1e-3, 6.3
    t = np.arange(0, 200, dt)
    a = 0.5 * np.sin(2 * np.pi * f * t)
    assert weighted_rms(a, dt, "Wk") == pytest.approx(1.054 * 0.5 / np.sqrt(2), rel=2e-3)
    assert weighted_rms(a, dt, "Wb") == pytest.approx(
        abs(WEIGHTINGS["Wb"].response(np.array([f]))[0]) * 0.5 / np.sqrt(2), rel=1e-6
    )


def test_sperling_index_of_two_tones():
    # Wz = (sum of 0.896^10 b^3 F(f) / f)^(1/10), b in cm/s^2; F = 0.325 f^2 below 5.9 Hz, 400/f^2 to 20 Hz
    dt = 1e-3
    t = np.arange(0, 20, dt)
    a = 0.1 * np.sin(2 * np.pi * 1.0 * t) + 0.2 * np.sin(2 * np.pi * 8.0 * t)
    by_hand = (0.896**10 * (10.0**3 * 0.325 * 1.0**2 / 1.0 + 20.0**3 * (400 / 8.0**2) / 8.0)) ** 0.1
    assert sperling_index(a, dt) == pytest.approx(by_hand, rel=1e-9)
