"""The criterion protocol: dQ/Q0 by hand, the axle reference, the one verdict, and a new
criterion plugged into the batched search without touching the engine."""

from dataclasses import dataclass

import numpy as np
import pytest

from asymdyn import preset, simulate
from asymdyn.vehicle.safety.criteria import CRITERIA, Unloading, is_safe
from asymdyn.vehicle.safety.loads import WheelLoadExtremes
from asymdyn.vehicle.search.asymmetry import ParameterSpace, evaluate, permissible_range
from asymdyn.vehicle.track.scenario import scenario_from_dict

BUMP = {
    "speed": 30.0,
    "dt": 0.001,
    "duration": 2.5,
    "left": {"shape": "cosine-bump", "start": 15.0, "length": 3.0, "height": 0.02},
    "right": {"shape": "flat"},
}


def test_unloading_ratio_by_hand_for_both_references():
    loads = np.array([[50e3, 70e3], [20e3, 75e3], [45e3, 55e3]])  # two wheels of one axle, three samples
    ex = WheelLoadExtremes.from_history(loads, np.array([40e3, 60e3]), ["1L", "1R"], [[5.0, 0.75], [5.0, -0.75]])
    ratio, where = Unloading(reference="wheel").per_wheel(ex)
    np.testing.assert_allclose(ratio, [[(40e3 - 20e3) / 40e3, (60e3 - 55e3) / 60e3]])
    assert where.tolist() == [[1, 2]]
    ratio, _ = Unloading().per_wheel(ex)  # the default, the wheelset mean: Q0 = 50 kN for both (EN 14363)
    np.testing.assert_allclose(ratio, [[0.6, -0.1]])


def test_the_verdict_is_one_rule():
    assert is_safe([0.6, 0.600001, np.nan], 0.6, [False, False, False]).tolist() == [True, False, False]
    assert not is_safe(0.1, 0.6, True)
    assert CRITERIA["unloading"] is Unloading


@dataclass(frozen=True)
class PeakLoad:
    """A criterion the package does not have: Qmax/Q0 (a dynamic overload factor)."""

    limit: float = 1.3
    name: str = "peak-load"
    label: str = "Qmax/Q0"

    def per_wheel(self, extremes):
        return extremes.max_load / extremes.static_load, extremes.argmax


def test_a_new_criterion_runs_through_the_batched_search():
    """Qmax/Q0 of three variants from the batched engine equals the full time response's."""
    vehicle = preset("paper-9dof-asymmetric")
    sc = scenario_from_dict(BUMP)
    space = ParameterSpace(vehicle, sc)
    heights = np.array([0.005, 0.02, 0.04])
    table = evaluate(space, ["left.height"], heights[:, None], criterion=PeakLoad())
    for h, worst, t_worst in zip(heights, table.worst_ratio, table.t_worst_s):
        left = {**BUMP["left"], "height": float(h)}
        ds = simulate(vehicle, scenario_from_dict({**BUMP, "left": left})).dataset
        peak = ds.wheel_load.max("time") / ds.static_wheel_load
        assert worst == pytest.approx(float(peak.max()), rel=1e-8)
        w = str(peak.idxmax().values)
        assert t_worst == pytest.approx(float(ds.time[ds.wheel_load.sel(wheel=w).argmax("time")]))
    res = permissible_range(space, "left.height", 0.0, 0.08, PeakLoad(limit=2.0), points=17)
    assert res.label == "Qmax/Q0" and res.permissible[1] is not None
    at_end = evaluate(space, ["left.height"], [[res.permissible[1]]], criterion=PeakLoad())
    assert at_end.worst_ratio[0] <= 2.0  # safe at the end found
    beyond = evaluate(space, ["left.height"], [[res.critical[1]["first_unsafe_value"]]], criterion=PeakLoad())
    assert beyond.worst_ratio[0] > 2.0
