"""asymdyn: dynamics of asymmetric rigid-body systems.

Vehicles, after *Analytic Solution of the Motion Equations of the Rolling Stock Chassis
Incorporating the Effect of Asymmetry and Kinematics Excitation*: :func:`load_vehicle`
-> :func:`assemble` -> :func:`modes`, :func:`static_state`; :func:`load_scenario` ->
:func:`simulate` (``.dataset``, ``.wheel_loads``, ``.assessment``). Carriers, after
*Equations of Motion of a Carrier Supporting Dynamically Unbalanced and Asymmetric
Flywheels in an Inertial Medium* (Prikl. Mat. Mekh. 51(5), 1987): :mod:`asymdyn.carrier`,
:func:`load_carrier` -> ``carrier.assemble`` -> ``carrier.simulate``,
``carrier.programmed_rotation``. Every result has ``to_dict()``, the JSON of the
command line. See ``asymdyn --help`` and the ``docs/`` folder of the project.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from asymdyn import lazy

__version__ = "0.1.0"

#: Public name -> the module that defines it: loaded on first use, so ``import asymdyn``
#: and the command line's parser stay light (the vehicle and the carrier load apart).
SOURCES = {
    "Scenario": "asymdyn.vehicle.track.scenario",
    "load_scenario": "asymdyn.vehicle.track.scenario",
    "scenario_from_dict": "asymdyn.vehicle.track.scenario",
    "System": "asymdyn.vehicle.assemble",
    "assemble": "asymdyn.vehicle.assemble",
    "Vehicle": "asymdyn.vehicle.model",
    "load_vehicle": "asymdyn.vehicle.files",
    "vehicle_from_dict": "asymdyn.vehicle.files",
    "write_vehicle": "asymdyn.vehicle.files",
    "frequency_sensitivities": "asymdyn.vehicle.analysis.modal",
    "modes": "asymdyn.vehicle.analysis.modal",
    "uncoupled_groups": "asymdyn.vehicle.analysis.modal",
    "preset": "asymdyn.vehicle.presets",
    "preset_names": "asymdyn.vehicle.presets",
    "simulate": "asymdyn.vehicle.analysis.response",
    "static_state": "asymdyn.vehicle.analysis.static",
    "Carrier": "asymdyn.carrier.model",
    "carrier_from_dict": "asymdyn.carrier.model",
    "load_carrier": "asymdyn.carrier.model",
    "CarrierSystem": "asymdyn.carrier.equations",
    "carrier": "asymdyn.carrier",
    "vehicle": "asymdyn.vehicle",
    "InputError": "asymdyn.errors",
}

__all__ = [
    "Carrier",
    "CarrierSystem",
    "InputError",
    "Scenario",
    "System",
    "Vehicle",
    "assemble",
    "carrier",
    "carrier_from_dict",
    "frequency_sensitivities",
    "load_carrier",
    "load_scenario",
    "load_vehicle",
    "modes",
    "preset",
    "preset_names",
    "scenario_from_dict",
    "simulate",
    "static_state",
    "uncoupled_groups",
    "vehicle",
    "vehicle_from_dict",
    "write_vehicle",
]

__getattr__, __dir__ = lazy.exports(__name__, SOURCES)

if TYPE_CHECKING:  # the same names, for type checkers and editors
    from asymdyn import carrier, vehicle
    from asymdyn.carrier.equations import CarrierSystem
    from asymdyn.carrier.model import Carrier, carrier_from_dict, load_carrier
    from asymdyn.errors import InputError
    from asymdyn.vehicle.analysis.modal import frequency_sensitivities, modes, uncoupled_groups
    from asymdyn.vehicle.analysis.response import simulate
    from asymdyn.vehicle.analysis.static import static_state
    from asymdyn.vehicle.assemble import System, assemble
    from asymdyn.vehicle.files import load_vehicle, vehicle_from_dict, write_vehicle
    from asymdyn.vehicle.model import Vehicle
    from asymdyn.vehicle.presets import preset, preset_names
    from asymdyn.vehicle.track.scenario import Scenario, load_scenario, scenario_from_dict
