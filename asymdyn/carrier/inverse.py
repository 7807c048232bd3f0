"""Programmed rotation: the flywheel programme phi_s(t) that makes the carrier move as
prescribed, eqs. 12-13 of *Equations of Motion of a Carrier Supporting Dynamically
Unbalanced and Asymmetric Flywheels in an Inertial Medium* (Prikl. Mat. Mekh. 51(5),
1987), "the carrier paper". The prescribed motion itself: :mod:`asymdyn.carrier.motion`.

With the carrier's motion q1(t) given, the paper's eq. 11 is an equation for the
flywheel angles alone (:mod:`asymdyn.carrier.prescribed`), ``R(phi, phi', phi'') = 0``:
six equations, linear in the accelerations phi'' but with violently unstable dynamics
of its own -- the rotating imbalances give it modes growing at hundreds of rad/s
(+300/s on the vibrating table at 100-120 rad/s). Marched from t = 0 it would amplify rounding by
exp(300 T); so it is solved over the whole horizon at once, by Gauss collocation
(:mod:`asymdyn.carrier.collocation`: 4 points per output step, order 8 at the samples),
from a neutral start -- the file's spin programmes are not used as a guess.

**What fixes the solution.** phi(0) is the file's ``initial.spin_angle``. The initial
rates phi'(0) are given (``initial_rates``, ``--initial-rates``) or else taken from the
file's programmes at t = 0 -- and they are *pulled towards*, not imposed: a rate
imposed at t = 0 would fix the programme's unstable modes too, which no double-precision
solve can hold over more than ~30 / 300 s. Where the horizon lets an unstable mode grow
by more than 10^8, the least-effort term (``sum h |phi''|^2``, weight 1e-16 against 1
per (rad/s)^2 on the rates) decides it instead: the programme that stays bounded. On
the cases of the tests this reproduces the programme that made the motion to 1e-8 rad,
and its initial rates to 1e-10 rad/s. So "the solution" is: the exact solution for the
given initial rates where they can decide it, the bounded one where they cannot.

- exactly 6 flywheels: R = 0 holds at every collocation point (``"exact"``);
- fewer than 6: no solution in general -- the least-squares programme and its residual
  (``"least-squares"``);
- more than 6: R = 0 and the least effort (``"least-effort"``).

**Singular I.** det I changes sign where the flywheels' configuration cannot produce
some screw by accelerating; the collocation never evaluates at such an instant and
passes through it (the accelerations stay finite where the motion is reachable). Every
sign change of det I between samples is located by bisection on the collocation
polynomial and reported in ``singular_times``.

Every solution is run forward (:func:`simulate`) and its error against the prescribed
motion reported.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr
from scipy.interpolate import BPoly, PPoly

from asymdyn.budget import check_memory
from asymdyn.carrier.collocation import (
    GaussTableau,
    HorizonSettings,
    Solution,
    SolveFailed,
    solve_horizon,
    stage_times,
)
from asymdyn.carrier.equations import assemble, static_equilibrium
from asymdyn.carrier.forward import CarrierResponse, simulate
from asymdyn.carrier.model import Carrier
from asymdyn.carrier.motion import Motion
from asymdyn.carrier.prescribed import PrescribedMotion
from asymdyn.carrier.programme import Programme
from asymdyn.defaults import CARRIER_ATOL, INVERSE_RTOL
from asymdyn.errors import InputError
from asymdyn.io import write_atomic
from asymdyn.rigid.rotation import kinematic_matrices, singular

RTOL_FLOOR = 1e-12  # the smallest rtol: the equations' residual reaches ~1e-15 of max |P| at best


@dataclass(frozen=True, eq=False)
class InverseSolution:
    """The flywheel programme found, its residual and its check by a forward run.

    Attributes
    ----------
    t : ndarray (N,)
    phi, phi_rate, phi_acc : ndarray (N, m)
        The programme: angles, rates, accelerations at the samples.
    residual, P_norm : ndarray (N,)
        ``|R|`` at the samples and ``|P|`` (the screw the flywheels must produce).
    kind : {"exact", "least-squares", "least-effort"}
    singular_times : ndarray
        Where det I changes sign (located between samples).
    forward_error_position_m, forward_error_angles_rad : float
        Largest deviation of the forward run from the prescribed motion.
    forward : CarrierResponse or None
        The forward run (None when not verified).
    converged : bool
        Whether the solve met its tolerances.
    rtol : float
        The tolerance on the relative residual.
    stage_residual : float
        Largest |R| / max |P| at the collocation points (the equations solved).
    initial_rates : ndarray (m,)
        The rates pulled towards at t = 0, and ``initial_rates_source`` where they came from.
    prescribed : ndarray (N, 6) or None
        q1 at the forward run's times.
    """

    t: np.ndarray
    phi: np.ndarray
    phi_rate: np.ndarray
    phi_acc: np.ndarray
    residual: np.ndarray
    P_norm: np.ndarray
    kind: str
    singular_times: np.ndarray
    forward_error_position_m: float
    forward_error_angles_rad: float
    forward: CarrierResponse | None
    converged: bool = True
    rtol: float = INVERSE_RTOL
    stage_residual: float = 0.0
    initial_rates: np.ndarray | None = None
    initial_rates_source: str = "file"
    iterations: int = 0
    motion_derivative_error: float = 0.0
    prescribed: np.ndarray | None = None
    horizon_s: float | None = None  # the duration asked for (t[-1] is as far as the solve got)

    def unreachable_motion(self) -> dict | None:
        """The part of the prescribed motion the programme does not produce: the largest
        deviation of its forward run from the prescription, per axis (for least squares,
        what fewer flywheels cannot do; for an exact programme, the numerical error).

        Returns
        -------
        dict or None
            ``{"position_m": [x, y, z], "angles_rad": [a1, a2, a3]}``; None when not verified.
        """
        if self.forward is None or self.prescribed is None:
            return None
        ds = self.forward.dataset
        return {
            "position_m": np.abs(ds.position.values - self.prescribed[:, :3]).max(axis=0).tolist(),
            "angles_rad": np.abs(ds.angles.values - self.prescribed[:, 3:]).max(axis=0).tolist(),
        }

    @property
    def relative_residual(self) -> np.ndarray:
        """|R| / max |P| at every sample."""
        return self.residual / max(float(self.P_norm.max()), 1e-300)

    @property
    def solved(self) -> bool:
        """Converged, with the relative residual at the collocation points (the equations
        solved) within ``rtol``. The residual at the samples, with phi'' there from the
        collocation polynomial (4th order), is reported beside it: it measures how well
        the written-out table represents the programme between its collocation points."""
        return bool(self.converged and self.stage_residual <= self.rtol)

    def describe(self) -> str:
        """What was solved, how well, and how the forward run agrees, in lines.

        Returns
        -------
        str
        """
        doc = self.to_dict()
        note = {
            "exact": "6 flywheels: the exact programme for these initial rates (the bounded one where they cannot decide)",
            "least-squares": "fewer than 6 flywheels: no exact solution in general; least-squares programme",
            "least-effort": "more than 6 flywheels: least control effort",
        }
        lines = [
            f"{note[self.kind]}; initial rates from the {self.initial_rates_source}",
            f"relative residual {self.stage_residual:.3g} at the collocation points (tolerance {self.rtol:g}), "
            f"{doc['sample_relative_residual']:.3g} at the samples (worst at t = {doc['worst_residual_at_s']:.6g} s)",
            f"forward check: position error {doc['forward_error_position_m']:.3g} m, "
            f"angle error {doc['forward_error_angles_rad']:.3g} rad",
        ]
        if doc["singular_times"]:
            lines.append(
                f"det I changes sign at t = {[round(x, 6) for x in doc['singular_times'][:5]]} s (passed through)"
            )
        if self.kind == "least-squares" and doc["unreachable_motion"] is not None:
            u = doc["unreachable_motion"]
            lines.append(
                f"unreachable part of the motion (forward run against the prescription): position up to "
                f"{[float(f'{x:.3g}') for x in u['position_m']]} m, angles up to "
                f"{[float(f'{x:.3g}') for x in u['angles_rad']]} rad"
            )
        if not self.solved:
            lines.append("NOT SOLVED: " + (doc["stopped_because"] or "the residual is above the tolerance"))
        return "\n".join(lines)

    def to_dict(self) -> dict:
        """The ``carrier inverse --json`` document.

        Returns
        -------
        dict
        """
        rel = self.relative_residual
        worst = int(np.argmax(rel))
        stop = None
        if self.horizon_s is not None and self.t[-1] < self.horizon_s - 1e-12:
            stop = (
                f"the march diverged after t = {self.t[-1]:g} s of {self.horizon_s:g} s (an unstable mode of the "
                "programme outgrew the windowed solves; a shorter `window` may pass)"
            )
        elif self.kind == "least-squares" and self.stage_residual > self.rtol:
            stop = (
                f"{self.phi.shape[1]} flywheels cannot make this motion: the least-squares residual is "
                f"{self.stage_residual:.3g} of |P| (unreachable_motion gives what the programme leaves out)"
            )
        elif not self.converged:
            stop = f"the collocation did not converge in {self.iterations} Newton iterations"
        elif not self.solved:
            stop = f"the relative residual {self.stage_residual:.3g} is above the tolerance {self.rtol:g}"
        return {
            "kind": self.kind,
            "flywheels": self.phi.shape[1],
            "duration": float(self.horizon_s if self.horizon_s is not None else self.t[-1]),
            "solved": self.solved,
            "converged": self.converged,
            "rtol": self.rtol,
            "max_residual": float(self.residual.max()),
            "max_relative_residual": self.stage_residual,
            "sample_relative_residual": float(rel.max()),
            "worst_residual_at_s": float(self.t[worst]),
            "initial_rates": None if self.initial_rates is None else self.initial_rates.tolist(),
            "initial_rates_source": self.initial_rates_source,
            "found_initial_rates": self.phi_rate[0].tolist(),
            "singular_times": self.singular_times.tolist()[:50],
            "max_rate_rad_s": np.abs(self.phi_rate).max(axis=0).tolist(),
            "max_acceleration_rad_s2": np.abs(self.phi_acc).max(axis=0).tolist(),
            "forward_error_position_m": self.forward_error_position_m,
            "forward_error_angles_rad": self.forward_error_angles_rad,
            "unreachable_motion": self.unreachable_motion(),
            "motion_derivative_error": self.motion_derivative_error,
            "solved_until_s": float(self.t[-1]),
            "stopped_because": stop,
            "programme": {
                "t": self.t.tolist(),
                "phi": self.phi.T.tolist(),
                "rate": self.phi_rate.T.tolist(),
                "acceleration": self.phi_acc.T.tolist(),
            },
        }

    @property
    def dataset(self) -> xr.Dataset:
        """The programme as an xarray Dataset (time x flywheel) with the solve's attributes."""
        return xr.Dataset(
            {
                "phi": (("time", "flywheel"), self.phi, {"units": "rad"}),
                "phi_rate": (("time", "flywheel"), self.phi_rate, {"units": "rad/s"}),
                "phi_acc": (("time", "flywheel"), self.phi_acc, {"units": "rad/s^2"}),
                "residual": (("time",), self.residual, {"units": "N or N m", "long_name": "|I phi'' + J phi' - P|"}),
                "relative_residual": (("time",), self.relative_residual, {"long_name": "|R| / max |P|"}),
            },
            coords={"time": ("time", self.t, {"units": "s"}), "flywheel": np.arange(self.phi.shape[1])},
            attrs={
                "kind": self.kind,
                "solved": int(self.solved),
                "rtol": self.rtol,
                "initial_rates_source": self.initial_rates_source,
                "singular_times": np.asarray(self.singular_times, dtype=float),
                "forward_error_position_m": self.forward_error_position_m,
                "forward_error_angles_rad": self.forward_error_angles_rad,
            },
        )

    def to_netcdf(self, path: str | os.PathLike) -> None:
        """Write the programme to netCDF, atomically.

        Parameters
        ----------
        path : path-like
        """
        write_atomic(path, self.dataset.to_netcdf)

    def write_tables(self, folder: str | os.PathLike) -> list[Path]:
        """One CSV per flywheel, ``t,phi,rate,acceleration`` (phi from its value at t = 0),
        which ``spin = {kind = "table", path = "..."}`` reads back.

        Parameters
        ----------
        folder : path-like

        Returns
        -------
        list of Path
        """
        out = []
        for s in range(self.phi.shape[1]):
            rows = np.column_stack([self.t, self.phi[:, s] - self.phi[0, s], self.phi_rate[:, s], self.phi_acc[:, s]])
            text = "t,phi,rate,acceleration\n" + "\n".join(",".join(f"{x:.17g}" for x in r) for r in rows) + "\n"
            out.append(write_atomic(Path(folder) / f"flywheel_{s}.csv", text))
        return out


def programmed_rotation(
    carrier: Carrier,
    motion: Motion,
    rtol: float = INVERSE_RTOL,
    atol: float = CARRIER_ATOL,
    verify: bool = True,
    functions=None,
    initial_rates=None,
    max_iterations: int = 30,
    window: int | None = None,
    progress=None,
) -> InverseSolution:
    """Find the flywheel programme for a prescribed motion, then check it forward.

    Parameters
    ----------
    carrier : Carrier
        The description (:func:`asymdyn.carrier.load_carrier`).
    motion : Motion
        The prescribed motion q1(t), sampled every ``motion.dt``.
    rtol : float
        Tolerance on the relative residual |R| / max |P| (and the forward check's rtol),
        from ``RTOL_FLOOR`` to 1; default :data:`asymdyn.defaults.INVERSE_RTOL`.
    atol : float
        Absolute tolerance of the forward check (:data:`asymdyn.defaults.CARRIER_ATOL`).
    verify : bool
        Run the programme forward and compare.
    functions : (callable, callable, callable), optional
        q1(t), q1'(t), q1''(t) instead of the motion's own.
    initial_rates : array_like (m,), optional
        phi'(0); default the file's programmes at t = 0.
    max_iterations : int
        Newton iterations of the final solve.
    window : int, optional
        Samples marched between two windowed solves (default 40; shorter for faster
        flywheels: the march amplifies errors by ~exp(300/s * window * dt) on the table).
    progress : callable (fraction), optional

    Returns
    -------
    InverseSolution

    Examples
    --------
    >>> from asymdyn.carrier import load_carrier, load_motion
    >>> sol = programmed_rotation(load_carrier("examples/vibrating_table/table.toml"),
    ...     load_motion("examples/vibrating_table/motion.toml"), verify=False)
    >>> sol.solved, sol.kind
    (True, 'exact')
    """
    system = assemble(carrier)
    m = system.m
    if m == 0:
        raise InputError("flywheels", "the inverse problem needs at least one flywheel")
    if not (RTOL_FLOOR <= rtol < 1):
        # below the floor the residual is rounding: the Newton steps (to 1e-3 rtol) cannot meet it
        raise InputError("rtol", f"expected a tolerance from {RTOL_FLOOR:g} to 1, got {rtol!r}")
    base = static_equilibrium(system) if motion.relative_to == "equilibrium" else None
    q, qd, qdd = functions or motion.functions(base, carrier.angles)
    kind = "exact" if m == 6 else ("least-squares" if m < 6 else "least-effort")
    N = int(round(motion.duration / motion.dt))
    if N < 2:
        raise InputError("dt", f"the motion needs at least 2 steps of dt in its duration, got {N}")
    st = HorizonSettings(restart=window or 40, window=4 * (window or 40), block=4)
    check_memory("duration", N * (st.stages * 6 * m * 8 * 40 + 4000), f"{N:,} steps of the inverse problem")
    t = np.arange(N + 1) * motion.dt
    ts = stage_times(t, st.stages)
    if any(singular(carrier.angles, q(x)[3:]) for x in t[:: max(1, N // 200)]):
        raise InputError("motion", f"the prescribed angles reach the singularity of the {carrier.angles} sequence")
    if initial_rates is None:
        rate0, source = Programme(carrier)(0.0)[1], "file"
    else:
        rate0, source = np.asarray(initial_rates, dtype=float), "given"
        if rate0.shape != (m,) or not np.all(np.isfinite(rate0)):
            raise InputError("initial_rates", f"expected {m} finite rates (one per flywheel), got {initial_rates!r}")
    phi0 = np.asarray(carrier.spin_angle0, dtype=float)
    eqs = PrescribedMotion(system, q(ts), qd(ts), qdd(ts))
    rho, _ = eqs.terms(phi0 + np.outer(ts, rate0), np.tile(rate0, (len(ts), 1)), np.zeros((len(ts), m)))
    scale = max(1.0, float(np.abs(rho).max()), float(np.abs(eqs.R0).max()))
    with np.errstate(all="ignore"):  # a march that runs away is detected and reported, not warned about
        col, sol = _solve(t, m, eqs, phi0, rate0, scale, m >= 6, st, rtol, max_iterations, progress)
    horizon = float(t[-1])
    t = col.t  # the whole horizon, or as far as the march got
    phi, rate, acc = sol.phi, sol.phid, _node_accelerations(col, sol)
    nodes = PrescribedMotion(system, q(t), qd(t), qdd(t))
    R = nodes.residual(phi, rate, acc)
    P_norm = np.linalg.norm(nodes.flywheel_screw(phi, rate, acc), axis=1)
    stage_rel = float(sol.residual.max() / max(P_norm.max(), 1e-300))
    sing = _sign_changes(col, sol, eqs) if m == 6 else np.zeros(0)
    fwd, ep, ea, Qp = None, float("nan"), float("nan"), None
    if verify:
        fwd, ep, ea, Qp = _forward_check(carrier, t, phi, rate, acc, q, qd, rtol, atol)
    return InverseSolution(
        t,
        phi,
        rate,
        acc,
        np.linalg.norm(R, axis=1),
        P_norm,
        kind,
        sing,
        ep,
        ea,
        fwd,
        sol.converged,
        rtol,
        stage_rel,
        rate0,
        source,
        sol.iterations,
        motion.derivative_error(carrier.angles) if functions is None else 0.0,
        Qp,
        horizon,
    )


def _solve(t, m, eqs, phi0, rate0, scale, hard, st, rtol, max_iterations, progress) -> tuple:
    """The straight line at the initial rates first (constant programmes converge at
    once); else the march with windowed solves of :func:`solve_horizon`."""
    from asymdyn.carrier.collocation import Collocation, initial_rate_rows

    col = Collocation(t, m, 6, eqs, st.stages)
    N = len(t) - 1
    guess = col.pack(phi0 + np.outer(t, rate0), np.tile(rate0, (N + 1, 1)), np.zeros((N, st.stages, m)))
    hard_rows, soft = initial_rate_rows(col, phi0, rate0, st.rate_weight)
    try:
        quick = col.solve(
            guess,
            hard_rows,
            soft,
            effort=st.effort,
            equations_hard=hard,
            scale=scale,
            rtol=1e-3 * rtol,
            max_iterations=6,
        )
        if quick.converged:
            return col, quick
    except SolveFailed:
        pass
    return solve_horizon(
        t,
        m,
        6,
        eqs,
        phi0,
        rate0,
        scale,
        equations_hard=hard,
        settings=st,
        rtol=1e-3 * rtol,
        max_iterations=max_iterations,
        progress=progress,
    )


def _node_accelerations(col, sol: Solution) -> np.ndarray:
    """phi'' at the samples: each interval's acceleration polynomial at its start (the
    last sample: at the end of the last interval)."""
    _, _, W0 = col.tab.at(0.0)
    _, _, W1 = col.tab.at(1.0)
    acc = np.einsum("j,kjm->km", W0[0], sol.a)
    last = np.einsum("j,jm->m", W1[0], sol.a[-1])
    return np.vstack([acc, last])


def _sign_changes(col, sol: Solution, eqs: PrescribedMotion) -> np.ndarray:
    """Times where det I changes sign: det I (which depends on phi alone) along every
    interval at its start, its Gauss points and its end, then every bracket bisected on
    the interval's collocation polynomial -- all brackets at once, 40 halvings (the
    interval / 1e12)."""
    tab: GaussTableau = col.tab
    N = col.N
    taus = np.concatenate([[0.0], tab.c, [1.0]])
    W0 = tab.at(taus)[0]  # (s + 2, s)

    def det_at(k: np.ndarray, tau: np.ndarray, W: np.ndarray) -> np.ndarray:
        h = col.h[k][:, None]
        phi = sol.phi[k] + tau[:, None] * h * sol.phid[k] + h * h * np.einsum("nj,njm->nm", W, sol.a[k])
        sub = eqs.subset(np.minimum(k * col.s, len(eqs.V) - 1))  # I does not depend on the motion
        Is = sub.terms(phi, np.zeros_like(phi), np.zeros_like(phi))[1]
        return np.linalg.det(np.swapaxes(Is, -1, -2))

    kk = np.repeat(np.arange(N), len(taus))
    tt = np.tile(taus, N)
    WW = np.tile(W0, (N, 1))
    det = det_at(kk, tt, WW).reshape(N, len(taus))
    k, j = np.nonzero(np.sign(det[:, 1:]) != np.sign(det[:, :-1]))
    if not len(k):
        return np.zeros(0)
    lo, hi, f_lo = taus[j], taus[j + 1], det[k, j]
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        d = det_at(k, mid, tab.at(mid)[0])
        same = np.sign(d) == np.sign(f_lo)
        lo, f_lo, hi = np.where(same, mid, lo), np.where(same, d, f_lo), np.where(same, hi, mid)
    return np.unique(np.round(col.t[k] + 0.5 * (lo + hi) * col.h[k], 9))


class _HermiteProgramme:
    """All flywheels' quintic Hermite interpolants as one piecewise polynomial, evaluated
    once per time for all of them (the forward run asks each flywheel in turn)."""

    def __init__(self, t, phi, rate, acc):
        polys = [
            PPoly.from_bernstein_basis(BPoly.from_derivatives(t, np.column_stack([phi[:, s], rate[:, s], acc[:, s]])))
            for s in range(phi.shape[1])
        ]
        self.p = PPoly(np.stack([p.c for p in polys], axis=-1), polys[0].x)
        self.d1, self.d2 = self.p.derivative(1), self.p.derivative(2)
        self.last: tuple = (None, None)

    def at(self, x):
        key = np.asarray(x, dtype=float).tobytes()
        if self.last[0] != key:
            self.last = (key, (self.p(x), self.d1(x), self.d2(x)))
        return self.last[1]

    def callables(self):
        m = self.p.c.shape[-1]
        return [(lambda x, s=s: tuple(v[..., s] for v in self.at(x))) for s in range(m)]


def _forward_check(carrier, t, phi, rate, acc, q, qd, rtol, atol):
    """Run the programme (quintic Hermite through phi, phi', phi'' at the samples) forward."""
    progs = _HermiteProgramme(t, phi, rate, acc).callables()
    A0, _ = kinematic_matrices(carrier.angles, q(0.0), qd(0.0))
    dt = float(t[1] - t[0])
    fwd = simulate(
        carrier,
        float(t[-1]),
        dt,
        programmes=progs,
        q0=q(0.0),
        V0=A0 @ qd(0.0),
        rtol=max(min(1e-3 * rtol, 1e-11), 1e-13),
        atol=atol,
    )
    Qp = np.asarray(q(fwd.dataset.time.values))
    ep = float(np.abs(fwd.dataset.position.values - Qp[:, :3]).max())
    ea = float(np.abs(fwd.dataset.angles.values - Qp[:, 3:]).max())
    return fwd, ep, ea, Qp
