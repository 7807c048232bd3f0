"""The defaults hold their sources' values."""

import scipy.constants

from asymdyn import defaults


def test_gravity_is_standard_gravity():
    """3rd CGPM (1901): 9.80665 m/s^2 exactly, as scipy.constants.g has it."""
    assert defaults.GRAVITY == scipy.constants.g == 9.80665


def test_the_built_in_defaults_exist():
    from asymdyn.vehicle.presets import preset_names
    from asymdyn.vehicle.track.scenarios import scenario_names

    assert defaults.DEFAULT_PRESET in preset_names() and defaults.DEFAULT_SCENARIO in scenario_names()
