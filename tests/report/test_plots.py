"""The matplotlib plots in python-control's manner: they draw what they are given into
the axes (or figure) you pass, make nothing else, return the Figure, and with a path
write the PNG and leave no figure open."""

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.figure import Figure

from asymdyn import assemble, modes, preset
from asymdyn.report.asymmetry_plot import plot_range, plot_ranges
from asymdyn.report.modes_plot import plot_modes
from asymdyn.report.twist_plot import plot_twist
from asymdyn.vehicle.analysis.twist import twist_test
from asymdyn.vehicle.search.asymmetry import ParameterSpace, permissible_range
from asymdyn.vehicle.track.scenarios import builtin_scenario

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def range_result():
    space = ParameterSpace(preset("paper-9dof-asymmetric"), builtin_scenario("bump-left"))
    return permissible_range(space, "bodies.body.cog.y", -0.6, 0.6, points=5)


@pytest.fixture(scope="module")
def twist():
    return twist_test(preset("paper-9dof-asymmetric"))


@pytest.fixture(scope="module")
def coach_modes():
    system = assemble(preset("paper-9dof"))
    return modes(system), system


@pytest.fixture(autouse=True)
def no_figures_left():
    plt.close("all")
    yield
    plt.close("all")


def test_range_draws_into_the_given_axes(range_result):
    fig, (left, right) = plt.subplots(1, 2)
    before = plt.get_fignums()
    assert plot_range(range_result, ax=right) is fig
    assert plt.get_fignums() == before  # nothing new made
    assert not left.lines and len(fig.axes) == 2  # the other panel untouched
    curve = right.lines[0]  # the worst-ratio curve, then the limit and the current value
    np.testing.assert_array_equal(curve.get_xdata(), range_result.scan.values[:, 0])
    np.testing.assert_array_equal(curve.get_ydata(), range_result.scan.worst_ratio)
    assert right.lines[1].get_ydata()[0] == range_result.limit
    assert right.lines[2].get_xdata()[0] == range_result.value
    assert right.get_xlabel() == range_result.param


def test_twist_draws_its_bars_into_the_given_axes(twist):
    fig, ax = plt.subplots()
    before = plt.get_fignums()
    assert plot_twist(twist, ax=ax) is fig
    assert plt.get_fignums() == before
    static, twisted = ax.containers
    np.testing.assert_allclose([b.get_height() for b in static], [w.static_load_n / 1e3 for w in twist.wheels])
    np.testing.assert_allclose([b.get_height() for b in twisted], [w.twisted_load_n / 1e3 for w in twist.wheels])
    assert [t.get_text() for t in ax.texts] == [f"{w.unloading_ratio:.2f}" for w in twist.wheels]


def test_modes_fill_the_given_subfigure(coach_modes):
    m, system = coach_modes
    fig = plt.figure(figsize=(16, 14))
    top, bottom = fig.subfigures(2, 1, height_ratios=[3, 1])
    before = plt.get_fignums()
    assert plot_modes(m, system, fig=top) is fig  # the top-level figure comes back
    assert plt.get_fignums() == before
    assert len(top.axes) == len(m.omega) and not bottom.axes
    titles = [ax.get_title() for ax in top.axes]
    assert titles == [f"{i + 1}: {f:.3g} Hz, {n}" for i, (f, n) in enumerate(zip(m.frequencies_hz, m.names))]


def test_without_a_path_the_open_figure_is_returned(twist):
    fig = plot_twist(twist)
    assert isinstance(fig, Figure) and plt.get_fignums() == [fig.number]
    assert tuple(fig.get_size_inches()) == (9, 4)


@pytest.mark.parametrize("which", ["range", "ranges", "twist", "modes"])
def test_a_path_writes_the_png_and_leaves_no_figure_open(which, tmp_path, range_result, twist, coach_modes):
    target = tmp_path / f"{which}.png"
    draw = {
        "range": lambda: plot_range(range_result, target),
        "ranges": lambda: plot_ranges([range_result, range_result], path=target),
        "twist": lambda: plot_twist(twist, path=target),
        "modes": lambda: plot_modes(*coach_modes, target),
    }[which]
    fig = draw()
    assert isinstance(fig, Figure)
    assert plt.get_fignums() == []  # the figure it made is closed
    assert target.read_bytes()[:8] == PNG and target.stat().st_size > 10_000
    assert list(tmp_path.iterdir()) == [target]  # written atomically: no temporary left


def test_a_path_with_given_axes_writes_their_figure_and_keeps_it_open(range_result, tmp_path):
    fig, ax = plt.subplots()
    target = tmp_path / "mine.png"
    assert plot_range(range_result, target, ax=ax) is fig
    assert plt.get_fignums() == [fig.number]  # the user's figure stays theirs
    assert target.read_bytes()[:8] == PNG
