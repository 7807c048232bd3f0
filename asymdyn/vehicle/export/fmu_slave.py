"""The co-simulation slave inside an FMU that ``asymdyn export --fmu`` writes.

This file is copied into the FMU's resources and runs there, under ``pythonfmu``'s
FMI 2 wrapper, with NumPy and SciPy only (no asymdyn at run time). The model is the
linear state space of :func:`asymdyn.vehicle.export.to_statespace`, read from
``resources/statespace.npz``.

Between communication points the inputs are continued by their Taylor polynomial from
the point's values, ``h(t + s) = h + h' s + h'' s^2 / 2`` with ``h'(t + s)`` its
derivative, so a step is one exact product ``expm(F dt) (x, h, h', h'')`` (cached per
step size): exact for track that is quadratic over a step, second order in the step
otherwise. The outputs are evaluated when read, ``y = C x + D u + y0`` with the inputs
set last (direct feed-through, as FMI 2 intends), and after a step the inputs are
continued to the new time until the master sets them again.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from pythonfmu import Fmi2Causality, Fmi2Slave, Real

STEP_CACHE = 16  # distinct step sizes kept (a master with a fixed step uses one)


class AsymdynVehicle(Fmi2Slave):
    """A vehicle exported by asymdyn: support heights, rates and accelerations in,
    wheel loads and accelerations out (SI units; loads total, static included)."""

    author = "asymdyn"
    description = "asymdyn vehicle: linear vertical dynamics from the static equilibrium"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        z = np.load(Path(self.resources) / "statespace.npz")
        self.A, self.B, self.C, self.D, self.y0 = (np.asarray(z[k], dtype=float) for k in ("A", "B", "C", "D", "y0"))
        n2, nu = self.B.shape
        ns = nu // 3
        # z' = F z on z = (x, h, h', h''): x' = A x + B (h, h', h''), h' = h', h''' = 0
        self.F = np.zeros((n2 + nu, n2 + nu))
        self.F[:n2, :n2], self.F[:n2, n2:] = self.A, self.B
        self.F[n2 : n2 + 2 * ns, n2 + ns :] = np.eye(2 * ns)
        self.x = np.zeros(n2)
        self.u = np.zeros(nu)
        self.steps: dict[float, np.ndarray] = {}
        for k, name in enumerate(z["fmi_inputs"]):
            self.register_variable(
                Real(
                    str(name),
                    causality=Fmi2Causality.input,
                    start=0.0,
                    getter=lambda k=k: float(self.u[k]),
                    setter=lambda v, k=k: self.u.__setitem__(k, v),
                )
            )
        for k, name in enumerate(z["fmi_outputs"]):
            self.register_variable(Real(str(name), causality=Fmi2Causality.output, getter=lambda k=k: self.output(k)))

    def output(self, k: int) -> float:
        """Output ``k`` now: ``C x + D u + y0``."""
        return float(self.C[k] @ self.x + self.D[k] @ self.u + self.y0[k])

    def step_matrix(self, dt: float) -> np.ndarray:
        """``expm(F dt)``, cached for the last few step sizes."""
        E = self.steps.get(dt)
        if E is None:
            from scipy.linalg import expm

            if len(self.steps) >= STEP_CACHE:
                self.steps.pop(next(iter(self.steps)))
            E = self.steps[dt] = expm(self.F * dt)
        return E

    def do_step(self, current_time, step_size):
        """One communication step (FMI 2 ``fmi2DoStep``): the state and the inputs'
        Taylor continuation carried over `step_size` at once.

        Parameters
        ----------
        current_time, step_size : float

        Returns
        -------
        bool
            True: the step is taken.
        """
        zz = self.step_matrix(float(step_size)) @ np.concatenate([self.x, self.u])
        n2 = len(self.x)
        self.x, self.u = zz[:n2], zz[n2:]
        return True
