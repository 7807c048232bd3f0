"""Permissible asymmetry against brute force, symmetry, and bad input."""

import numpy as np
import pytest

from asymdyn import preset
from asymdyn.errors import InputError
from asymdyn.vehicle.safety.criteria import Unloading
from asymdyn.vehicle.search.asymmetry import ParameterSpace, asymmetry_map, evaluate, permissible_range
from asymdyn.vehicle.track.scenario import scenario_from_dict

BUMP = {
    "speed": 33.0,
    "dt": 0.001,
    "duration": 2.5,
    "left": {"shape": "cosine-bump", "start": 15.0, "length": 3.0, "height": 0.02},
    "right": {"shape": "flat"},
}


@pytest.fixture(scope="module")
def space():
    return ParameterSpace(preset("paper-9dof-asymmetric"), scenario_from_dict(BUMP))


def test_permissible_bound_agrees_with_a_brute_force_scan(space):
    path, lo, hi = "left.height", 0.0, 0.08
    res = permissible_range(space, path, lo, hi)
    x = np.linspace(lo, hi, 801)
    scan = evaluate(space, [path], x[:, None])
    unsafe = (scan.worst_ratio > 0.6) | scan.contact_lost
    first = x[np.argmax(unsafe & (x > res.value))]
    assert res.permissible[0] is None
    assert res.permissible[1] == pytest.approx(first, abs=(hi - lo) / 800 + 1e-6)
    assert res.permissible[1] < first <= res.critical[1]["first_unsafe_value"] + (hi - lo) / 800
    assert res.critical[1]["max_unloading_ratio"] <= 0.6


def test_symmetric_vehicle_gives_a_symmetric_cog_interval():
    bump = {**BUMP["left"], "length": 6.0}  # the same bump under both sides
    sc = scenario_from_dict({**BUMP, "left": bump, "right": bump})
    sp = ParameterSpace(preset("paper-9dof"), sc)
    res = permissible_range(sp, "bodies.body.cog.y", -0.8, 0.8, Unloading(reference="axle"), points=41)
    lo, hi = res.permissible
    assert lo is not None and hi is not None
    assert lo == pytest.approx(-hi, abs=1e-3)


def test_ratios_and_scenario_paths(space):
    t = evaluate(
        space,
        ["secondary.lr_ratio", "excitation.lr_ratio", "speed"],
        np.array([[1.0, 0.0, 33.0], [1.0, 1.0, 33.0], [2.0, 0.0, 20.0]]),
    )
    base = evaluate(space, ["speed"], np.array([[33.0]]))
    assert t.worst_ratio[0] == pytest.approx(base.worst_ratio[0], rel=1e-12)  # ratio 1, lr 0: the files
    assert t.worst_ratio[1] != pytest.approx(t.worst_ratio[0], rel=1e-3)


def test_physically_invalid_variants_are_reported_not_raised(space):
    t = evaluate(space, ["springs.A111.k"], np.array([[1.2e6], [-1.0e5], [0.0]]))
    assert list(t.invalid) == ["", "springs.A111.k <= 0", "springs.A111.k <= 0"]
    assert np.isfinite(t.worst_ratio[0]) and np.isnan(t.worst_ratio[1:]).all()


def test_bad_paths_and_ranges(space):
    with pytest.raises(InputError, match="valid paths are: bodies.body.mass"):
        evaluate(space, ["bodies.body.cog.z"], np.array([[0.0]]))
    with pytest.raises(InputError, match="does not contain the current value"):
        permissible_range(space, "bodies.body.cog.y", 0.5, 0.9)
    with pytest.raises(InputError, match="must be >= 2"):
        asymmetry_map(space, "bodies.body.cog.y", (-0.1, 0.1), "left.height", (0, 0.02), 1)


def test_map_marks_the_unsafe_corner(space):
    m = asymmetry_map(
        space, "bodies.body.cog.y", (-0.5, 0.5), "left.height", (0.0, 0.08), 5, Unloading(reference="axle")
    )
    assert m.worst_ratio.shape == (5, 5)
    assert m.worst_ratio[0].max() < m.worst_ratio[-1].min()  # a higher bump unloads more, whatever the offset


def test_an_omitted_right_profile_follows_the_left_in_a_search():
    """SPEC: an omitted [right] is "the same as left" -- so varying left.height varies both
    rails (the worst dQ/Q0 equals that of a file giving the same bump under both); a
    file that gives its right keeps it; excitation.lr_ratio scales the variant's own left."""
    bump = {"shape": "cosine-bump", "start": 20.0, "length": 3.0, "height": 0.01}
    v = preset("paper-9dof-asymmetric")
    omitted = ParameterSpace(v, scenario_from_dict({"speed": "120 km/h", "left": bump}))
    assert omitted.scenario.right_follows_left
    sc = omitted.scenario_for(["left.height"], [0.03])
    assert sc.left.height == sc.right.height == 0.03
    both = {**bump, "height": 0.03}
    given = ParameterSpace(v, scenario_from_dict({"speed": "120 km/h", "left": both, "right": both}))
    a = evaluate(omitted, ["left.height"], np.array([[0.03]]))
    b = evaluate(given, ["left.height"], np.array([[0.03]]))
    assert a.worst_ratio[0] == pytest.approx(b.worst_ratio[0], rel=1e-12)
    explicit = ParameterSpace(v, scenario_from_dict({"speed": "120 km/h", "left": bump, "right": bump}))
    assert not explicit.scenario.right_follows_left
    assert explicit.scenario_for(["left.height"], [0.03]).right.height == 0.01
    sc = omitted.scenario_for(["left.height", "excitation.lr_ratio"], [0.02, 0.5])
    assert (sc.left.height, sc.right.height) == (0.02, 0.01)
