"""asymdyn: dynamics of asymmetric rigid-body systems.

Vehicles (seed 000): :func:`load_vehicle` -> :func:`assemble` -> :func:`modes`,
:func:`static_state`; :func:`load_scenario` -> :func:`simulate` (``.dataset``,
``.wheel_loads``, ``.assessment``). Carriers (seed 001): :mod:`asymdyn.carrier`.
See ``asymdyn --help`` for the command line.
"""

from asymdyn.errors import InputError
from asymdyn.vehicle.files import load_vehicle, vehicle_from_dict, write_vehicle
from asymdyn.vehicle.model import Vehicle
from asymdyn.vehicle.presets import preset, preset_names
from asymdyn.vehicle.assemble import assemble, System
from asymdyn.vehicle.static import static_state
from asymdyn.vehicle.modal import modes, uncoupled_groups, frequency_sensitivities
from asymdyn.vehicle.excitation import load_scenario, scenario_from_dict
from asymdyn.vehicle.response import simulate

__all__ = [
    "InputError", "Vehicle", "System", "load_vehicle", "vehicle_from_dict", "write_vehicle",
    "preset", "preset_names", "assemble", "static_state", "modes", "uncoupled_groups",
    "frequency_sensitivities", "load_scenario", "scenario_from_dict", "simulate",
]
__version__ = "0.1.0"
