"""The carrier's main job (``asymdyn carrier run FILE [MOTION]``): the description and
its equations at the initial state, the forward motion of the file's flywheel
programmes, and -- when a motion is given -- the programme the inverse problem finds
for it, checked forward. The report of it: :mod:`asymdyn.report.carrier_html`."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from asymdyn.carrier.equations import StateEquations, initial_equations
from asymdyn.carrier.forward import CarrierResponse, simulate
from asymdyn.carrier.inverse import InverseSolution, programmed_rotation
from asymdyn.carrier.model import Carrier
from asymdyn.carrier.motion import Motion
from asymdyn.defaults import INVERSE_RTOL

DEFAULT_DURATION = 1.0  # s of forward motion when no motion file sets the horizon


@dataclass(frozen=True, eq=False)
class CarrierJob:
    """Everything ``asymdyn carrier run`` computed.

    Attributes
    ----------
    carrier : Carrier
    equations : StateEquations
        K1, M1, I, J, F1 at the initial state.
    forward : CarrierResponse
        The file's programmes run forward.
    motion : Motion or None
    inverse : InverseSolution or None
        The programme found for `motion`, with its own forward check.
    """

    carrier: Carrier
    equations: StateEquations
    forward: CarrierResponse
    motion: Motion | None = None
    inverse: InverseSolution | None = None

    @property
    def solved(self) -> bool:
        """True unless an inverse was asked for and missed its tolerance."""
        return self.inverse is None or self.inverse.solved

    def summary(self) -> dict:
        """Mass properties and the figures the report leads with.

        Returns
        -------
        dict
            ``total_mass_kg``, ``flywheels``, ``mounts``, ``max_position_m``,
            ``max_angle_rad``, ``max_mount_force_n``, ``inverse`` (its ``to_dict()``
            without the programme's series, or None).
        """
        c = self.carrier
        doc = self.forward.to_dict()
        inv = None
        if self.inverse is not None:
            inv = {k: v for k, v in self.inverse.to_dict().items() if k != "programme"}
        return {
            "total_mass_kg": c.carrier.mass + sum(f.mass for f in c.flywheels) + sum(i.mass for i in c.instruments),
            "flywheels": len(c.flywheels),
            "mounts": len(c.mounts),
            "max_position_m": float(np.max(doc["max_abs"]["position"])),
            "max_angle_rad": float(np.max(doc["max_abs"]["angles"])),
            "max_mount_force_n": float(np.max(doc["max_abs"]["mount_force"])),
            "inverse": inv,
        }


def carrier_job(
    carrier: Carrier,
    motion: Motion | None = None,
    duration: float | None = None,
    dt: float | None = None,
    rtol: float = INVERSE_RTOL,
    initial_rates=None,
    progress=None,
) -> CarrierJob:
    """Run the carrier's study.

    Parameters
    ----------
    carrier : Carrier
    motion : Motion, optional
        A prescribed motion: its programme is found (:func:`programmed_rotation`).
    duration, dt : float, optional
        Of the forward run, s; default the motion's, else ``DEFAULT_DURATION`` and 1 ms.
    rtol : float
        Tolerance of the inverse's relative residual (:data:`asymdyn.defaults.INVERSE_RTOL`).
    initial_rates : array_like, optional
        phi'(0) for the inverse (default: the file's programmes at t = 0).
    progress : callable (fraction done), optional

    Returns
    -------
    CarrierJob

    Examples
    --------
    >>> from asymdyn.carrier import carrier_from_dict
    >>> c = carrier_from_dict({"carrier": {"mass": 10.0, "inertia": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]},
    ...                        "gravity": [0, 0, 0]})
    >>> job = carrier_job(c, duration=0.1)
    >>> job.summary()["total_mass_kg"], job.inverse is None
    (10.0, True)
    """
    T = duration if duration is not None else (motion.duration if motion is not None else DEFAULT_DURATION)
    h = dt if dt is not None else (motion.dt if motion is not None else 1e-3)
    eq = initial_equations(carrier)
    forward = simulate(carrier, T, h)
    inverse = None
    if motion is not None:
        inverse = programmed_rotation(carrier, motion, rtol=rtol, initial_rates=initial_rates, progress=progress)
    if progress:
        progress(1.0)
    return CarrierJob(carrier, eq, forward, motion, inverse)
