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

from asymdyn import carrier
from asymdyn.carrier import Carrier, CarrierSystem, carrier_from_dict, load_carrier
from asymdyn.errors import InputError
from asymdyn.vehicle.analysis.modal import frequency_sensitivities, modes, uncoupled_groups
from asymdyn.vehicle.analysis.response import simulate
from asymdyn.vehicle.analysis.static import static_state
from asymdyn.vehicle.assemble import System, assemble
from asymdyn.vehicle.files import load_vehicle, vehicle_from_dict, write_vehicle
from asymdyn.vehicle.model import Vehicle
from asymdyn.vehicle.presets import preset, preset_names
from asymdyn.vehicle.track.scenario import Scenario, load_scenario, scenario_from_dict

__all__ = [
    # job A: vehicles
    "Scenario",
    "System",
    "Vehicle",
    "assemble",
    "frequency_sensitivities",
    "load_scenario",
    "load_vehicle",
    "modes",
    "preset",
    "preset_names",
    "scenario_from_dict",
    "simulate",
    "static_state",
    "uncoupled_groups",
    "vehicle_from_dict",
    "write_vehicle",
    # job B: carriers (the rest in asymdyn.carrier)
    "Carrier",
    "CarrierSystem",
    "carrier",
    "carrier_from_dict",
    "load_carrier",
    # both
    "InputError",
]
__version__ = "0.1.0"
