"""Gauss collocation for implicit second-order equations over a whole horizon.

The inverse problem of the carrier (:mod:`asymdyn.carrier.inverse`) asks for the
flywheel angles phi(t) that satisfy ``R(t, phi, phi', phi'') = 0`` (six equations)
on [0, T]. Its own dynamics are violently unstable (eigenvalues of hundreds to
thousands per second, from the rotating imbalances), so it cannot be marched from
t = 0: it is solved as a boundary-value problem, all samples at once.

The discretisation is collocation at the s Gauss-Legendre points of every interval
(an implicit Runge-Kutta-Nystrom method, as in COLSYS): on interval k the
acceleration is the polynomial through its stage values ``a_kj``; its integrals give
phi and phi' at the stages and at the next node. Order 2s at the nodes, stage order s,
no parasitic modes (a one-step method), A-stable, so the stiff stable modes (thousands
per second) cost nothing and the unstable ones are held by the boundary conditions.

Unknowns: (phi, phi') at every node and the stage accelerations; equations: R at every
stage, continuity at every node, and the boundary rows the caller gives. The Newton
step solves, by sparse LU, the optimality conditions of

    minimise   1/2 sum_k h sum_j b_j |a_kj|^2 * effort  +  1/2 |soft rows|^2
    subject to the hard rows (continuity, boundary, and R where it is to hold exactly)

which is the exact solve when the equations determine phi, the least-effort programme
when they leave freedom (more flywheels than equations, or free initial rates), and
the least-squares programme when they cannot all hold (fewer flywheels).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Protocol

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.polynomial import Polynomial
from numpy.polynomial.legendre import leggauss

#: RMS of the scaled constraints a Newton step may reach while it improves the objective
#: (Newton restores feasibility quadratically from there; 0 would cut such steps to 1/64).
STEP_ALLOWANCE = 1e-7
#: A windowed solve is a guess: only a relative residual above this means the march ran away.
RUNAWAY = 1e-6
#: A window's correction of the march's end (rad) above which the march is shortened, and
#: below which it is lengthened again.
CORRECTION_LARGE, CORRECTION_SMALL = 1e-7, 1e-9


class StageEquations(Protocol):
    """The equations at the stage points, in order (interval-major, N s of them)."""

    def residual(self, phi: np.ndarray, phid: np.ndarray, phidd: np.ndarray) -> np.ndarray:
        """R at every point, (n, p)."""
        ...

    def linearised(
        self, phi: np.ndarray, phid: np.ndarray, phidd: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """R (n, p) and dR/dphi, dR/dphi', dR/dphi'' (n, p, m)."""
        ...


@functools.lru_cache(maxsize=8)
def _basis(c: tuple[float, ...]) -> tuple[tuple[Polynomial, Polynomial, Polynomial], ...]:
    """Each stage's Lagrange polynomial and its first and second integrals from 0."""
    out = []
    for j in range(len(c)):
        lj = _lagrange(np.array(c), j)
        out.append((lj, lj.integ(), lj.integ(2)))
    return tuple(out)


def _lagrange(c: np.ndarray, j: int) -> Polynomial:
    """The Lagrange polynomial of node j of the nodes c (1 at c_j, 0 at the others)."""
    if len(c) == 1:
        return Polynomial([1.0])
    lj = Polynomial.fromroots(np.delete(c, j))
    return lj / lj(c[j])


@dataclass(frozen=True)
class GaussTableau:
    """Weights of s-stage Gauss collocation for ``phi'' = a`` on a unit interval.

    Attributes
    ----------
    c : ndarray (s,)
        The Gauss-Legendre points in (0, 1).
    A, Abar : ndarray (s, s)
        phi' and phi at stage i: ``phi'_k + h A a``, ``phi_k + c h phi'_k + h^2 Abar a``.
    b, bbar : ndarray (s,)
        The same at the interval's end.
    """

    c: np.ndarray
    A: np.ndarray
    Abar: np.ndarray
    b: np.ndarray
    bbar: np.ndarray

    @classmethod
    def legendre(cls, s: int) -> GaussTableau:
        """The s-stage tableau (order 2s at the nodes).

        Parameters
        ----------
        s : int

        Returns
        -------
        GaussTableau

        Examples
        --------
        >>> tab = GaussTableau.legendre(2)
        >>> tab.b.round(12).tolist(), tab.bbar.sum().round(12)   # weights 1/2; int_0^1 (1 - t) dt
        ([0.5, 0.5], np.float64(0.5))
        """
        x, _ = leggauss(s)
        c = (x + 1) / 2
        A, Abar = np.zeros((s, s)), np.zeros((s, s))
        b, bbar = np.zeros(s), np.zeros(s)
        for j in range(s):
            lj = _lagrange(c, j)
            L1 = lj.integ()  # int_0^x l_j
            L2 = L1.integ()  # int_0^x (x - t) l_j(t) dt
            A[:, j], Abar[:, j] = L1(c), L2(c)
            b[j], bbar[j] = L1(1.0), L2(1.0)
        return cls(c, A, Abar, b, bbar)

    def at(self, tau: float | np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Weights of phi, phi' and phi'' at fractions `tau` of the interval.

        ``phi = phi_k + tau h phi'_k + h^2 W0 a``, ``phi' = phi'_k + h W1 a``, ``phi'' = W2 a``.

        Parameters
        ----------
        tau : float or ndarray (n,)

        Returns
        -------
        W0, W1, W2 : ndarray (n, s)
        """
        tau = np.atleast_1d(np.asarray(tau, dtype=float))
        s = len(self.c)
        W = np.zeros((3, len(tau), s))
        for j, (lj, L1, L2) in enumerate(_basis(tuple(self.c))):
            W[0, :, j], W[1, :, j], W[2, :, j] = L2(tau), L1(tau), lj(tau)
        return W[0], W[1], W[2]


@dataclass(frozen=True)
class Solution:
    """Nodes, stage accelerations and how the solve went.

    Attributes
    ----------
    phi, phid : ndarray (N + 1, m)
        Angles and rates at the nodes.
    a : ndarray (N, s, m)
        Stage accelerations.
    residual : ndarray (N, s)
        |R| at every stage.
    iterations : int
    converged : bool
    """

    phi: np.ndarray
    phid: np.ndarray
    a: np.ndarray
    residual: np.ndarray
    iterations: int
    converged: bool


def stage_times(t: np.ndarray, stages: int) -> np.ndarray:
    """The Gauss points of every interval of the nodes `t`, interval-major, (N s,).

    Parameters
    ----------
    t : ndarray (N + 1,)
    stages : int

    Returns
    -------
    ndarray (N s,)

    Examples
    --------
    >>> stage_times(np.array([0.0, 1.0]), 1).tolist()   # one point: the midpoint
    [0.5]
    """
    t = np.asarray(t, dtype=float)
    c = GaussTableau.legendre(stages).c
    return (t[:-1, None] + c[None, :] * np.diff(t)[:, None]).ravel()


class Collocation:
    """The discretised problem on the nodes ``t`` with s Gauss points per interval.

    Unknowns, in blocks per interval (for a banded Jacobian): (phi_k, phi'_k), then the
    stage accelerations a_k1..a_ks; the last node's (phi_N, phi'_N) at the end.

    Parameters
    ----------
    t : ndarray (N + 1,)
        Nodes, increasing.
    m, p : int
        Unknown functions (flywheels) and equations per point.
    equations : StageEquations
        R at the points :func:`stage_times` ``(t, stages)``.
    stages : int
        Gauss points per interval.
    """

    def __init__(self, t: np.ndarray, m: int, p: int, equations: StageEquations, stages: int = 4):
        self.t = np.asarray(t, dtype=float)
        self.h = np.diff(self.t)
        self.N, self.m, self.p = len(self.t) - 1, m, p
        self.eq = equations
        self.tab = GaussTableau.legendre(stages)
        self.s = stages
        self.block = 2 * m + stages * m
        self.n_unknowns = self.N * self.block + 2 * m

    # -- layout ----------------------------------------------------------------------
    def pack(self, phi: np.ndarray, phid: np.ndarray, a: np.ndarray) -> np.ndarray:
        """The unknown vector from nodes (N + 1, m) x 2 and stage accelerations (N, s, m).

        Parameters
        ----------
        phi, phid : ndarray (N + 1, m)
        a : ndarray (N, s, m)

        Returns
        -------
        ndarray (n_unknowns,)
        """
        x = np.zeros(self.n_unknowns)
        body = x[: self.N * self.block].reshape(self.N, self.block)
        body[:, : self.m], body[:, self.m : 2 * self.m] = phi[:-1], phid[:-1]
        body[:, 2 * self.m :] = a.reshape(self.N, -1)
        x[-2 * self.m : -self.m], x[-self.m :] = phi[-1], phid[-1]
        return x

    def unpack(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Nodes and stage accelerations from the unknown vector (inverse of :meth:`pack`).

        Parameters
        ----------
        x : ndarray (n_unknowns,)

        Returns
        -------
        phi, phid : ndarray (N + 1, m)
        a : ndarray (N, s, m)
        """
        m = self.m
        body = x[: self.N * self.block].reshape(self.N, self.block)
        phi = np.vstack([body[:, :m], x[-2 * m : -m]])
        phid = np.vstack([body[:, m : 2 * m], x[-m:]])
        return phi, phid, body[:, 2 * m :].reshape(self.N, self.s, m)

    # -- the discrete equations -------------------------------------------------------
    def stages_of(self, phi, phid, a) -> tuple[np.ndarray, np.ndarray]:
        """phi and phi' at every stage point, (N, s, m) each.

        Parameters
        ----------
        phi, phid : ndarray (N + 1, m)
        a : ndarray (N, s, m)

        Returns
        -------
        ndarray, ndarray
        """
        h = self.h[:, None, None]
        tab = self.tab
        ps = phi[:-1, None] + tab.c[None, :, None] * h * phid[:-1, None] + h**2 * np.einsum("ij,kjm->kim", tab.Abar, a)
        vs = phid[:-1, None] + h * np.einsum("ij,kjm->kim", tab.A, a)
        return ps, vs

    def continuity(self, phi, phid, a) -> np.ndarray:
        """(N, 2m): each next node minus what its interval's polynomial gives there.

        Parameters
        ----------
        phi, phid : ndarray (N + 1, m)
        a : ndarray (N, s, m)

        Returns
        -------
        ndarray (N, 2m)
        """
        h = self.h[:, None]
        tab = self.tab
        e_phi = phi[1:] - (phi[:-1] + h * phid[:-1] + h**2 * np.einsum("j,kjm->km", tab.bbar, a))
        e_rate = phid[1:] - (phid[:-1] + h * np.einsum("j,kjm->km", tab.b, a))
        return np.concatenate([e_phi, e_rate], axis=1)

    def stage_residual(self, x: np.ndarray) -> np.ndarray:
        """R at every stage point, (N, s, p).

        Parameters
        ----------
        x : ndarray (n_unknowns,)

        Returns
        -------
        ndarray (N, s, p)
        """
        phi, phid, a = self.unpack(x)
        ps, vs = self.stages_of(phi, phid, a)
        m = self.m
        return self.eq.residual(ps.reshape(-1, m), vs.reshape(-1, m), a.reshape(-1, m)).reshape(self.N, self.s, -1)

    def jacobians(self, x: np.ndarray, scale: float) -> tuple[np.ndarray, sp.csr_matrix, sp.csr_matrix]:
        """The scaled stage residual (N s p,) and the sparse Jacobians of the stage
        equations (N s p rows) and of continuity (N 2m rows).

        Parameters
        ----------
        x : ndarray (n_unknowns,)
        scale : float
            The stage equations are divided by it.

        Returns
        -------
        fs : ndarray (N s p,)
        Js, Jc : scipy.sparse.csr_matrix
        """
        N, s, m, p = self.N, self.s, self.m, self.p
        phi, phid, a = self.unpack(x)
        ps, vs = self.stages_of(phi, phid, a)
        r, dR_dp, dR_dv, dR_da = self.eq.linearised(ps.reshape(-1, m), vs.reshape(-1, m), a.reshape(-1, m))
        dR_dp, dR_dv, dR_da = (np.asarray(d).reshape(N, s, p, m) for d in (dR_dp, dR_dv, dR_da))
        h = self.h[:, None, None, None]
        tab = self.tab
        base = np.arange(N) * self.block
        r_idx = (np.arange(N) * s * p)[:, None, None, None] + (np.arange(s) * p)[None, :, None, None]
        r_idx = r_idx + np.arange(p)[None, None, :, None]  # (N, s, p, 1)
        mm = np.arange(m)[None, None, None, :]
        blocks = [
            (dR_dp, base[:, None, None, None] + mm),  # phi_k
            (dR_dp * (tab.c[None, :, None, None] * h) + dR_dv, base[:, None, None, None] + m + mm),  # phi'_k
        ]
        for j in range(s):  # a_kj: dR/dphi h^2 Abar_ij + dR/dphi' h A_ij + dR/dphi'' delta_ij
            blk = (
                dR_dp * (h**2 * tab.Abar[None, :, j, None, None])
                + dR_dv * (h * tab.A[None, :, j, None, None])
                + dR_da * (np.arange(s) == j)[None, :, None, None]
            )
            blocks.append((blk, base[:, None, None, None] + 2 * m + j * m + mm))
        rows = np.concatenate([np.broadcast_to(r_idx, b.shape).ravel() for b, _ in blocks])
        cols = np.concatenate([np.broadcast_to(c, b.shape).ravel() for b, c in blocks])
        vals = np.concatenate([b.ravel() for b, _ in blocks]) / scale
        Js = sp.csr_matrix((vals, (rows, cols)), shape=(N * s * p, self.n_unknowns))
        # continuity: phi_{k+1} - phi_k - h phi'_k - h^2 bbar.a = 0, phi'_{k+1} - phi'_k - h b.a = 0
        k = np.arange(N)[:, None]
        rk, hk = k * 2 * m, self.h[:, None]
        mm2 = np.arange(m)[None, :]
        nxt = (k + 1) * self.block  # the last node sits at N * block as well
        one = np.ones((N, m))
        entries = [
            (rk + mm2, nxt + mm2, one),
            (rk + mm2, base[:, None] + mm2, -one),
            (rk + mm2, base[:, None] + m + mm2, -hk * one),
            (rk + m + mm2, nxt + m + mm2, one),
            (rk + m + mm2, base[:, None] + m + mm2, -one),
        ]
        for j in range(s):
            col = base[:, None] + 2 * m + j * m + mm2
            entries.append((rk + mm2, col, -(hk**2) * tab.bbar[j] * one))
            entries.append((rk + m + mm2, col, -hk * tab.b[j] * one))
        Jc = sp.csr_matrix(
            (
                np.concatenate([v.ravel() for _, _, v in entries]),
                (
                    np.concatenate([np.broadcast_to(r_, v.shape).ravel() for r_, _, v in entries]),
                    np.concatenate([np.broadcast_to(c_, v.shape).ravel() for _, c_, v in entries]),
                ),
            ),
            shape=(N * 2 * m, self.n_unknowns),
        )
        return r.ravel() / scale, Js, Jc

    def constraints(self, x: np.ndarray, B, c, scale: float, equations_hard: bool) -> np.ndarray:
        """The hard rows' values at x, in the order of the Newton system: the scaled stage
        equations (when hard), continuity, the boundary rows ``B x - c``.

        Parameters
        ----------
        x : ndarray (n_unknowns,)
        B, c
            The boundary rows.
        scale : float
        equations_hard : bool

        Returns
        -------
        ndarray
        """
        phi, phid, a = self.unpack(x)
        parts = [self.continuity(phi, phid, a).ravel(), B @ x - c]
        if equations_hard:
            parts.insert(0, self.stage_residual(x).ravel() / scale)
        return np.concatenate(parts)

    def effort_weights(self) -> np.ndarray:
        """Diagonal of the effort norm ``sum_k h sum_j b_j |a_kj|^2`` on the unknown vector.

        Returns
        -------
        ndarray (n_unknowns,)
        """
        w = np.zeros(self.n_unknowns)
        body = w[: self.N * self.block].reshape(self.N, self.block)
        body[:, 2 * self.m :] = np.repeat(self.h[:, None] * self.tab.b[None, :], self.m, axis=1)
        return w

    def solve(
        self,
        guess: np.ndarray,
        hard: tuple[sp.spmatrix, np.ndarray],
        soft: tuple[sp.spmatrix, np.ndarray] | None = None,
        effort: float = 0.0,
        equations_hard: bool = True,
        scale: float = 1.0,
        rtol: float = 1e-10,
        max_iterations: int = 30,
        xtol: float = 1e-8,
    ) -> Solution:
        """Damped Newton on the optimality conditions (see the module's docstring).

        Parameters
        ----------
        guess : ndarray (n_unknowns,)
        hard : (B, c)
            Linear boundary rows that must hold, ``B x = c``.
        soft : (S, d), optional
            Linear rows held in the least-squares sense (``|S x - d|^2`` in the objective).
        effort : float
            Weight of the effort norm.
        equations_hard : bool
            R = 0 at every stage as a constraint (else in the least-squares objective).
        scale : float
            The equations are divided by it (a typical |R| term).
        rtol : float
            Converged when the constraints hold to ``rtol`` (the equations scaled) ...
        max_iterations : int
        xtol : float
            ... and a full step changes no angle by more than ``xtol`` rad. (Where the
            objective chooses among exact solutions, this is how closely the choice is
            converged; every iterate near the end is an exact solution to ``rtol``.)

        Returns
        -------
        Solution
        """
        x = guess.copy()
        B, c = hard
        W = self.effort_weights() * effort
        converged, iterations = False, 0
        for _ in range(max_iterations):
            iterations += 1
            fs, Js, Jc = self.jacobians(x, scale)
            phi, phid, a = self.unpack(x)
            fc = self.continuity(phi, phid, a).ravel()
            fb = B @ x - c
            if equations_hard:
                H, hv = sp.vstack([Js, Jc, B]).tocsc(), np.concatenate([fs, fc, fb])
                G, g = sp.diags(W), W * x
            else:
                H, hv = sp.vstack([Jc, B]).tocsc(), np.concatenate([fc, fb])
                G, g = Js.T @ Js + sp.diags(W), Js.T @ fs + W * x
            if soft is not None:
                S, d = soft
                G, g = G + S.T @ S, g + S.T @ (S @ x - d)
            step_of = _kkt(G, H)
            dx = step_of(g, hv)
            allowed = max(rtol, STEP_ALLOWANCE) ** 2 * (len(hv) + len(fs))
            lam = _damping(self, x, dx, B, c, scale, equations_hard, allowed)
            if lam < 1.0:
                # The full step breaks the constraints more than the linearisation says (their
                # curvature). A second-order correction -- the least-norm step (same matrix)
                # back onto the constraints at x + dx -- often restores it; without it the
                # damping crawls along a curved constraint at 1/64 of a step per iteration.
                trial = x + dx
                dc = step_of(np.zeros_like(g), self.constraints(trial, B, c, scale, equations_hard))
                m0 = max(_merit(self, x, B, c, scale, equations_hard), allowed)
                if _merit(self, trial + dc, B, c, scale, equations_hard) <= m0:
                    dx, lam = dx + dc, 1.0
            x = x + lam * dx
            step = np.abs(lam * self.unpack(dx)[0]).max()
            feas = max(np.abs(fc).max(initial=0.0), np.abs(fb).max(initial=0.0))
            if equations_hard:
                feas = max(feas, np.abs(fs).max(initial=0.0))
            if lam == 1.0 and step < xtol and feas < rtol:
                # and still within tolerance after the step (one taken for the objective may
                # have given some feasibility up within the damping's allowance)
                if np.abs(self.constraints(x, B, c, scale, equations_hard)).max(initial=0.0) < rtol:
                    converged = True
                    break
        phi, phid, a = self.unpack(x)
        r = self.stage_residual(x)
        return Solution(phi, phid, a, np.linalg.norm(r, axis=2), iterations, converged)


def _merit(col: Collocation, x, B, c, scale, equations_hard) -> float:
    """Squared infeasibility (the damping's measure)."""
    phi, phid, a = col.unpack(x)
    r = col.stage_residual(x).ravel() / scale
    terms = [col.continuity(phi, phid, a).ravel(), B @ x - c]
    if equations_hard:
        terms.append(r)
    return float(sum(np.sum(t * t) for t in terms))


def _damping(col: Collocation, x, dx, B, c, scale, equations_hard, allowed: float) -> float:
    """The full step unless it makes the infeasibility worse than it was and than
    `allowed` (a step that keeps the equations within tolerance while it improves the
    objective is taken whole); then halve, down to 1/64."""
    m0 = max(_merit(col, x, B, c, scale, equations_hard), allowed)
    lam = 1.0
    while lam > 1 / 64:
        m1 = _merit(col, x + lam * dx, B, c, scale, equations_hard)
        if np.isfinite(m1) and m1 <= m0:
            return lam
        lam /= 2
    return lam


class SolveFailed(RuntimeError):
    """The Newton step could not be computed (a singular or non-finite system)."""


def _kkt(G: sp.spmatrix, H: sp.spmatrix):
    """Factor the optimality conditions once (sparse LU); the returned function gives the
    step of min 1/2 dx' G dx + g' dx subject to H dx = -hv for any (g, hv)."""
    n, k = G.shape[0], H.shape[0]

    def finite(g, hv):
        if not (np.all(np.isfinite(hv)) and np.all(np.isfinite(g))):
            raise SolveFailed("the equations are no longer finite")

    try:
        if k == n:  # the hard rows determine the step: plain Newton
            lu = spla.splu(sp.csc_matrix(H))

            def plain(g, hv):
                finite(g, hv)
                return lu.solve(-hv)

            return plain
        lu = spla.splu(sp.bmat([[G, H.T], [H, None]], format="csc"))
    except RuntimeError as exc:  # SuperLU: singular factor
        raise SolveFailed(str(exc)) from None

    def step(g, hv):
        finite(g, hv)
        return lu.solve(np.concatenate([-g, -hv]))[:n]

    return step


class Windowed(Protocol):
    """StageEquations that can be cut to a window of intervals."""

    def residual(self, phi: np.ndarray, phid: np.ndarray, phidd: np.ndarray) -> np.ndarray:
        """R at every point, (n, p)."""
        ...

    def linearised(
        self, phi: np.ndarray, phid: np.ndarray, phidd: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """R (n, p) and dR/dphi, dR/dphi', dR/dphi'' (n, p, m)."""
        ...

    def subset(self, idx: slice) -> Windowed:
        """The equations at some of the points."""
        ...


@dataclass(frozen=True)
class HorizonSettings:
    """How :func:`solve_horizon` works its way along the horizon.

    Attributes
    ----------
    block : int
        Intervals per marching step (an initial-value solve from the step's start).
    restart : int
        Intervals marched between two windowed solves, at most: halved (down to 4)
        where a window corrects the march's end by more than ``CORRECTION_LARGE``,
        doubled back where by less than ``CORRECTION_SMALL``; with the programme's
        largest unstable rate lambda, marching amplifies errors by ~exp(lambda * restart * h).
    window : int
        Intervals of a windowed solve (it ends where marching reached).
    rate_weight, effort : float
        Weights of the initial-rate term and of the effort norm.
    stages : int
        Gauss points per interval.
    """

    block: int = 8
    restart: int = 40
    window: int = 160
    rate_weight: float = 1.0
    effort: float = 1e-16
    stages: int = 4


def initial_rate_rows(col: Collocation, phi_a, rate_a, weight: float):
    """phi at the first node held, phi' there pulled towards `rate_a` (weight), as rows.

    Parameters
    ----------
    col : Collocation
    phi_a, rate_a : ndarray (m,)
    weight : float

    Returns
    -------
    hard : (B, c)
        ``phi_0 = phi_a``.
    soft : (S, d)
        ``weight (phi'_0 - rate_a)`` in the least-squares objective.
    """
    m, n = col.m, col.n_unknowns
    B = sp.csr_matrix((np.ones(m), (np.arange(m), np.arange(m))), shape=(m, n))
    S = sp.csr_matrix((np.full(m, weight), (np.arange(m), m + np.arange(m))), shape=(m, n))
    return (B, np.asarray(phi_a, dtype=float)), (S, weight * np.asarray(rate_a, dtype=float))


def _initial_value(col: Collocation, phi_a, rate_a):
    """phi and phi' at the first node held: an initial-value problem."""
    m, n = col.m, col.n_unknowns
    B = sp.csr_matrix((np.ones(2 * m), (np.arange(2 * m), np.arange(2 * m))), shape=(2 * m, n))
    return B, np.concatenate([phi_a, rate_a])


def _acceleration_jump(tab: GaussTableau, a_prev: np.ndarray, a: np.ndarray) -> float:
    """The largest jump of the acceleration polynomials at the nodes of a block, relative
    to the block's largest acceleration: `a_prev` (s, m) is the interval before it, `a`
    (n, s, m) its own."""
    _, _, W_start = tab.at(0.0)
    _, _, W_end = tab.at(1.0)
    starts = np.einsum("j,njm->nm", W_start[0], a)
    ends = np.einsum("j,njm->nm", W_end[0], np.concatenate([a_prev[None], a[:-1]]))
    return float(np.abs(starts - ends).max() / max(float(np.abs(a).max()), 1e-300))


def _extrapolate(t_new: np.ndarray, t0: float, phi, rate, acc):
    """phi, phi', phi'' continued from one node by its Taylor polynomial (constant phi'')."""
    d = (t_new - t0)[:, None]
    return phi + d * rate + 0.5 * d * d * acc, rate + d * acc, np.broadcast_to(acc, (len(t_new), len(acc)))


def solve_horizon(
    t: np.ndarray,
    m: int,
    p: int,
    equations: Windowed,
    phi0: np.ndarray,
    rate0: np.ndarray,
    scale: float,
    equations_hard: bool = True,
    settings: HorizonSettings | None = None,
    rtol: float = 1e-10,
    max_iterations: int = 30,
    progress=None,
) -> tuple[Collocation, Solution]:
    """Solve R(phi, phi', phi'') = 0 over the whole horizon from a neutral start.

    The rates ``rate0`` at t = 0 start a march (initial-value solves of ``block``
    intervals, each from the Taylor continuation of the last); every ``restart``
    intervals a windowed solve over the last ``window`` intervals (phi held at its
    start, phi' pulled towards the value there, least effort) takes out what the
    programme's unstable modes made of the march's errors, and the march goes on from
    inside that window. The result is the guess of one solve over the whole horizon:
    phi(0) held, phi'(0) pulled towards ``rate0`` with weight ``rate_weight``, the effort
    norm with weight ``effort`` -- which, where the horizon lets an unstable mode grow
    by more than ``rate_weight / effort``, lets phi'(0) move rather than the programme
    blow up.

    Parameters
    ----------
    t : ndarray (N + 1,)
        Nodes.
    m, p : int
        Unknown functions and equations per point.
    equations : Windowed
        The equations at :func:`stage_times` ``(t, settings.stages)``.
    phi0, rate0 : ndarray (m,)
        phi(0) (held) and the initial rates (pulled towards).
    scale : float
        Typical size of the equations' terms.
    equations_hard : bool
        False for least squares (fewer unknowns than equations).
    settings : HorizonSettings, optional
    rtol : float
    max_iterations : int
        Of the final solve.
    progress : callable (fraction done), optional

    Returns
    -------
    Collocation, Solution
        The whole-horizon problem and its solution -- or, where the march diverged (an
        unstable mode outgrew the windowed solves), the problem and solution up to the
        last node a windowed solve confirmed, marked not converged.
    """
    st = settings or HorizonSettings()
    s = st.stages
    N = len(t) - 1
    phi = np.zeros((N + 1, m))
    rate = np.zeros((N + 1, m))
    acc = np.zeros((N, s, m))
    phi[0], rate[0] = phi0, rate0
    k = 0  # the march has reached node k
    last_acc = np.zeros(m)
    since = 0
    restart = st.restart  # intervals marched between windowed solves, adapted on the way

    def window_problem(k0: int, k1: int) -> Collocation:
        return Collocation(t[k0 : k1 + 1], m, p, equations.subset(slice(k0 * s, k1 * s)), s)

    def windowed(k0: int, k1: int, iterations: int, xtol: float) -> tuple[Collocation, Solution]:
        """Nodes k0..k1 at once: phi held at k0, phi' pulled towards its value there, least effort."""
        col = window_problem(k0, k1)
        hard, soft = initial_rate_rows(col, phi[k0], rate[k0], st.rate_weight)
        guess = col.pack(phi[k0 : k1 + 1], rate[k0 : k1 + 1], acc[k0:k1])
        sol = col.solve(guess, hard, soft, st.effort, equations_hard, scale, rtol, max_iterations=iterations, xtol=xtol)
        return col, sol

    moves: list[float] = []  # recent block moves per interval (Newton's correction of the guess)
    jumps: list[float] = []  # recent relative jumps of phi'' at the nodes

    def march(k: int, n: int, acc_guess: np.ndarray) -> Solution:
        """An initial-value solve of n intervals from node k; halved where it fails."""
        k1 = min(N, k + n)
        col = window_problem(k, k1)
        g_phi, g_rate, g_acc = _extrapolate(t[k : k1 + 1], t[k], phi[k], rate[k], acc_guess)
        sol = col.solve(
            col.pack(g_phi, g_rate, np.repeat(g_acc[:-1, None, :], s, axis=1)),
            _initial_value(col, phi[k], rate[k]),
            effort=st.effort,
            equations_hard=equations_hard,
            scale=scale,
            rtol=rtol,
            max_iterations=8 if k1 - k > 1 else 20,  # one interval cannot be halved: more Newton
        )
        move = float(np.abs(sol.phi[-1] - g_phi[-1]).max())
        # A Newton that lands on another branch of the discrete equations (near a singular
        # I they have several) shows it in the acceleration: phi'' of a smooth programme
        # is continuous, the collocation polynomials meet to O(h^s) at the nodes; a branch
        # jump breaks that by orders of magnitude. A shorter step from a closer guess decides.
        a_prev = acc[k - 1] if k > 0 else sol.a[0]
        jump = _acceleration_jump(col.tab, a_prev, sol.a)
        plausible = move <= max(1e-3, 20 * float(np.median(moves))) if moves else True
        plausible = plausible and (jump <= max(1e-9, 50 * float(np.median(jumps))) if len(jumps) > 4 else True)
        if sol.converged and plausible or k1 - k == 1:
            moves.append(move / max(1, k1 - k))
            jumps.append(jump)
            del moves[:-50], jumps[:-50]
            return sol
        half = march(k, (k1 - k) // 2, acc_guess)  # a shorter step from a closer guess
        km = k + (k1 - k) // 2
        phi[k : km + 1], rate[k : km + 1], acc[k:km] = half.phi, half.phid, half.a
        rest = march(km, k1 - km, half.a[-1].mean(axis=0))
        return Solution(
            np.vstack([half.phi, rest.phi[1:]]),
            np.vstack([half.phid, rest.phid[1:]]),
            np.concatenate([half.a, rest.a]),
            np.concatenate([half.residual, rest.residual]),
            half.iterations + rest.iterations,
            half.converged and rest.converged,
        )

    reached = N  # the last node the march got to before it diverged
    good = 0  # the last node a windowed solve confirmed
    while k < N:
        k1 = min(N, k + st.block)
        try:
            sol = march(k, k1 - k, last_acc)
        except SolveFailed:
            reached = good
            break
        phi[k : k1 + 1], rate[k : k1 + 1], acc[k:k1] = sol.phi, sol.phid, sol.a
        last_acc = sol.a[-1].mean(axis=0)
        since += k1 - k
        k = k1
        if since >= restart and k < N:
            k0 = max(0, k - st.window)
            try:  # a guess for the final solve: the choice among exact solutions need not be converged
                _, sol = windowed(k0, k, 16, 1e-6)
            except SolveFailed:
                reached = good
                break
            if (
                equations_hard and not sol.residual.max() <= RUNAWAY * scale
            ):  # the march ran away (a guess need not converge)
                reached = good
                break
            # where the window had to correct the march's end by much, the programme's modes
            # grow fast here: march less between windows (and more again where they calm)
            correction = float(np.abs(sol.phi[-1] - phi[k]).max())
            if correction > CORRECTION_LARGE:
                restart = max(4, restart // 2)
            elif correction < CORRECTION_SMALL:
                restart = min(st.restart, 2 * restart)
            keep = max(k0 + 1, k - restart // 2)  # march on from inside the window, off its end
            good = keep
            phi[k0 : keep + 1], rate[k0 : keep + 1], acc[k0:keep] = (
                sol.phi[: keep - k0 + 1],
                sol.phid[: keep - k0 + 1],
                sol.a[: keep - k0],
            )
            k, since = keep, 0
            last_acc = acc[k - 1].mean(axis=0)
        if progress:
            progress(0.8 * k / N)
    reached = max(reached, min(N, 2))
    col = window_problem(0, reached)
    try:
        col, sol = windowed(0, reached, max_iterations, 1e-8)
    except SolveFailed:
        sol = Solution(
            phi[: reached + 1], rate[: reached + 1], acc[:reached], np.full((reached, st.stages), np.inf), 0, False
        )
    if reached < N:  # only part of the horizon: not a solution of the problem asked
        sol = Solution(sol.phi, sol.phid, sol.a, sol.residual, sol.iterations, False)
    if progress:
        progress(1.0)
    return col, sol
