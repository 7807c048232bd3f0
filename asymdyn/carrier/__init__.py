"""Job B: a carrier driven by unbalanced flywheels, optionally in an ideal fluid, after
*Equations of Motion of a Carrier Supporting Dynamically Unbalanced and Asymmetric
Flywheels in an Inertial Medium* (Prikl. Mat. Mekh. 51(5), 1987; "the carrier paper").

Description -> assembled system -> analysis -> result, as for vehicles:
:func:`load_carrier` (or :func:`carrier_from_dict`) gives a :class:`Carrier`, and
:func:`load_motion` a prescribed :class:`Motion` beside it; :func:`assemble` the
carrier's :class:`CarrierSystem`; :func:`initial_equations` the paper's matrices at the
initial state; :func:`simulate` a :class:`CarrierResponse`; :func:`programmed_rotation`
(the inverse problem, for a :class:`Motion`) an :class:`InverseSolution`. Every result
has ``to_dict()``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from asymdyn import lazy

#: Public name -> the module that defines it (loaded on first use).
SOURCES = {
    "CarrierSystem": "asymdyn.carrier.equations",
    "Equations": "asymdyn.carrier.equations",
    "GeneralizedForm": "asymdyn.carrier.equations",
    "StateEquations": "asymdyn.carrier.equations",
    "assemble": "asymdyn.carrier.equations",
    "generalized_form": "asymdyn.carrier.equations",
    "initial_equations": "asymdyn.carrier.equations",
    "screw_equations": "asymdyn.carrier.equations",
    "static_equilibrium": "asymdyn.carrier.equations",
    "CarrierResponse": "asymdyn.carrier.forward",
    "simulate": "asymdyn.carrier.forward",
    "InverseSolution": "asymdyn.carrier.inverse",
    "programmed_rotation": "asymdyn.carrier.inverse",
    "Carrier": "asymdyn.carrier.model",
    "carrier_from_dict": "asymdyn.carrier.model",
    "load_carrier": "asymdyn.carrier.model",
    "Motion": "asymdyn.carrier.motion",
    "load_motion": "asymdyn.carrier.motion",
}

__all__ = [
    "Carrier",
    "CarrierResponse",
    "CarrierSystem",
    "Equations",
    "GeneralizedForm",
    "InverseSolution",
    "Motion",
    "StateEquations",
    "assemble",
    "carrier_from_dict",
    "generalized_form",
    "initial_equations",
    "load_carrier",
    "load_motion",
    "programmed_rotation",
    "screw_equations",
    "simulate",
    "static_equilibrium",
]

__getattr__, __dir__ = lazy.exports(__name__, SOURCES)

if TYPE_CHECKING:  # the same names, for type checkers and editors
    from asymdyn.carrier.equations import (
        CarrierSystem,
        Equations,
        GeneralizedForm,
        StateEquations,
        assemble,
        generalized_form,
        initial_equations,
        screw_equations,
        static_equilibrium,
    )
    from asymdyn.carrier.forward import CarrierResponse, simulate
    from asymdyn.carrier.inverse import InverseSolution, programmed_rotation
    from asymdyn.carrier.model import Carrier, carrier_from_dict, load_carrier
    from asymdyn.carrier.motion import Motion, load_motion
