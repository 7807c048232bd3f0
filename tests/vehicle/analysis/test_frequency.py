"""Frequency response against the time response, statics and random-response statistics."""

import numpy as np
import pytest

from asymdyn import assemble
from asymdyn.vehicle.analysis.frequency import frf, outputs, profile_frf, response_psd, rms_from_psd
from asymdyn.vehicle.analysis.response import simulate
from asymdyn.vehicle.track.scenario import scenario_from_dict


def test_rigid_lift_at_zero_frequency(asym):
    """Lifting every support by 1 lifts every body by 1 and leaves the wheel loads unchanged."""
    s = assemble(asym)
    H = frf(s, np.array([0.0]))[0].real.sum(axis=1)
    out = outputs(s)
    for name, value in zip(out.names, H):
        expected = 1.0 if name.endswith(".w") else 0.0
        assert value == pytest.approx(expected, abs=1e-9 if not name.startswith("wheel") else 1e-3)


def test_harmonic_steady_state_amplitude_equals_time_response(asym):
    speed, wavelength, amp = 25.0, 12.5, 0.003
    sc = scenario_from_dict(
        {
            "speed": speed,
            "dt": 0.002,
            "duration": 40.0,
            "left": {"shape": "harmonic", "amplitude": amp, "wavelength": wavelength, "start": -50.0},
            "right": {"shape": "flat"},
            "output": {"points": [{"body": "body", "at": [9.0, 1.0]}]},
        }
    )
    r = simulate(asym, sc)
    s = r.system
    out = outputs(s, points=[("body", (9.0, 1.0))])
    H = profile_frf(s, speed, np.array([2 * np.pi / wavelength]), out)[0, :, 0]  # left side
    ds = r.dataset
    late = ds.time.values > 30.0
    w = 2 * np.pi * speed / wavelength
    for name, series in (
        ("body@9,1", ds.point_displacement.values[:, 0]),
        ("wheel 1L", (ds.wheel_load - ds.static_wheel_load).sel(wheel="1L").values),
        ("bogie1.phix", ds.q.sel(coordinate="bogie1.phix").values),
    ):
        i = out.names.index(name)
        # fit the late signal to a sinusoid at the forcing frequency
        t = ds.time.values[late]
        A = np.column_stack([np.cos(w * t), np.sin(w * t)])
        c, *_ = np.linalg.lstsq(A, series[late], rcond=None)
        assert np.hypot(*c) == pytest.approx(abs(H[i]) * amp, rel=2e-3), name


def test_random_response_rms_matches_psd_integral(road):
    sc = scenario_from_dict(
        {"speed": 20.0, "dt": 0.002, "duration": 400.0, "left": {"shape": "iso8608", "class": "C", "seed": 4}}
    )
    r = simulate(road, sc)
    s = r.system
    out = outputs(s)
    f = np.linspace(0.02, 40.0, 4000)
    S = response_psd(s, 20.0, f, sc.left.cross_spectrum, out)
    rms = rms_from_psd(f, S)
    ds = r.dataset
    late = ds.time.values > 20.0
    for name in ("body.w", "axle1.phix", "wheel 1L"):
        i = out.names.index(name)
        series = (
            ds.q.sel(coordinate=name).values
            if not name.startswith("wheel")
            else (ds.wheel_load - ds.static_wheel_load).sel(wheel=name.split()[1]).values
        )
        assert series[late].std() == pytest.approx(rms[i], rel=0.12), name
