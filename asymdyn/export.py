"""The vehicle as a state-space model for the tools control engineers use
(``asymdyn export VEHICLE --statespace out.npz``; :func:`to_statespace`).

``x' = A x + B u``, ``y = C x + D u`` with the state ``x = (q, q')`` (from the static
equilibrium), the inputs ``u = (h, h', h'')`` of every ground support (the unsprung
``m_w h''`` enters the wheel loads through D) and the outputs chosen from those of
:mod:`asymdyn.vehicle.outputs` -- as deviations from the static equilibrium: a wheel
load's output is ``Q - Q0``, a spring force's its change. ``M q'' + C q' + K q = B_k h +
B_c h'`` gives A and B; every output is ``G (q, q', q'', h, h', h'')`` with
``q'' = M^-1 (B_k h + B_c h' - C q' - K q)`` substituted.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from asymdyn.errors import InputError
from asymdyn.io import write_atomic
from asymdyn.vehicle.assemble import assemble, wheel_matrices
from asymdyn.vehicle.model import Vehicle
from asymdyn.vehicle.outputs import DIMS, output_maps


@dataclass(frozen=True)
class StateSpaceModel:
    """A, B, C, D with the names of the states, inputs and outputs.

    Attributes
    ----------
    A, B, C, D : ndarray
    states, inputs, outputs : tuple of str
        ``<coordinate>`` and ``<coordinate>.rate``; ``<support>.h``, ``.hd``, ``.hdd``;
        ``<output>[<label>]`` (``wheel_load[1L]``).
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]

    def to_scipy(self):
        """The model as ``scipy.signal.StateSpace`` (no names).

        Returns
        -------
        scipy.signal.StateSpace
        """
        import scipy.signal

        return scipy.signal.StateSpace(self.A, self.B, self.C, self.D)

    def to_control(self):
        """The model as ``control.StateSpace`` with named states, inputs and outputs
        (python-control, the optional extra ``asymdyn[control]``); python-control
        allows no "." in a name, so ``body.w`` is ``body_w`` and ``1L.hd`` is ``1L_hd``.

        Returns
        -------
        control.StateSpace
        """
        try:
            import control
        except ImportError:
            raise InputError(
                "--statespace", "python-control is not installed (pip install 'asymdyn[control]')"
            ) from None
        names = {k: [x.replace(".", "_") for x in getattr(self, k)] for k in ("states", "inputs", "outputs")}
        return control.ss(self.A, self.B, self.C, self.D, **names)

    def save(self, path: str | os.PathLike) -> None:
        """Write A, B, C, D and the names to a NumPy ``.npz`` file, atomically.

        Parameters
        ----------
        path : path-like
        """

        def write(p):
            with open(p, "wb") as fh:
                np.savez(
                    fh,
                    A=self.A,
                    B=self.B,
                    C=self.C,
                    D=self.D,
                    states=np.array(self.states),
                    inputs=np.array(self.inputs),
                    outputs=np.array(self.outputs),
                )

        write_atomic(path, write)


def to_statespace(
    vehicle: Vehicle,
    outputs: Sequence[str] = ("wheel_load",),
    points: Sequence = (),
    unsprung: bool = True,
) -> StateSpaceModel:
    """The vehicle as a linear state-space model (module docstring).

    Parameters
    ----------
    vehicle : Vehicle
    outputs : sequence of str
        Of ``q, qd, qdd, spring_deflection, spring_force, wheel_load, point_displacement,
        point_acceleration`` (and the inputs ``h, hd, hdd`` passed through).
    points : sequence of (body, (X, Y))
        Output points.
    unsprung : bool
        Wheel loads with ``m_w h''``.

    Returns
    -------
    StateSpaceModel

    Examples
    --------
    >>> import asymdyn
    >>> m = to_statespace(asymdyn.preset("paper-9dof"))
    >>> m.A.shape, m.B.shape, m.outputs[0], m.inputs[-1]
    ((18, 18), (18, 24), 'wheel_load[1L]', '3R.hdd')
    """
    from asymdyn.vehicle.static import static_state

    system = assemble(vehicle)
    n, ns = system.n, len(system.supports)
    st = static_state(vehicle, system)
    names, _, _ = wheel_matrices(system)
    Q0 = np.array([st.wheel_load(w) for w in names])
    static_force = np.array([st.spring_forces[s.name] for s in vehicle.springs])
    maps = output_maps(system, list(points), Q0, static_force, unsprung)
    unknown = [o for o in outputs if o not in maps]
    if unknown:
        raise InputError("--output", f"unknown output {unknown[0]!r}; expected some of {list(maps)}")
    Mi = np.linalg.inv(system.M)
    zero_s = np.zeros((n, ns))
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Mi @ system.K, -Mi @ system.C]])
    B = np.block([[zero_s, zero_s, zero_s], [Mi @ system.B_k, Mi @ system.B_c, zero_s]])
    # (q, q', q'', h, h', h'') = T (x, u)
    T = np.zeros((3 * n + 3 * ns, 2 * n + 3 * ns))
    T[: 2 * n, : 2 * n] = np.eye(2 * n)
    T[2 * n : 3 * n] = np.hstack([A[n:], B[n:]])
    T[3 * n :, 2 * n :] = np.eye(3 * ns)
    G = np.vstack([maps[o].coef for o in outputs]) @ T
    labels = {
        "coordinate": list(system.coordinates),
        "support": [s.name for s in system.supports],
        "spring": [s.name for s in vehicle.springs],
        "wheel": names,
        "point": [f"{b}@{a[0]:g},{a[1]:g}" for b, a in points],
    }
    out_names = tuple(f"{o}[{lab}]" for o in outputs for lab in labels[DIMS[o]])
    states = tuple(system.coordinates) + tuple(f"{c}.rate" for c in system.coordinates)
    inputs = tuple(f"{s}.{k}" for k in ("h", "hd", "hdd") for s in labels["support"])
    return StateSpaceModel(A, B, G[:, : 2 * n], G[:, 2 * n :], states, inputs, out_names)
