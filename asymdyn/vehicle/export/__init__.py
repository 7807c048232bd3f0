"""The vehicle where other tools work: a state-space model (scipy, python-control, .npz)
and an FMI co-simulation unit (FMU)."""

from asymdyn.vehicle.export.fmu import FMU_OUTPUTS, to_fmu
from asymdyn.vehicle.export.statespace import StateSpaceModel, fmi_name, to_statespace

__all__ = ["FMU_OUTPUTS", "StateSpaceModel", "fmi_name", "to_fmu", "to_statespace"]
