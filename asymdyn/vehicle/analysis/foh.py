"""The exact first-order-hold integrator (SPEC A.5): the response to input that is
linear between samples.

``M q'' + C q' + K q = B_k h + B_c h'`` is written in first order without h' by the
state ``x = (q, p)``, ``p = M q' - B_c h``:

    q' = M^-1 p + M^-1 B_c h
    p' = -K q - C M^-1 p + (B_k - C M^-1 B_c) h

so an input h that is linear between samples (first-order hold) is integrated
exactly. The state matrix is diagonalised (complex modes: undamped, proportionally
or non-proportionally damped alike) block by block over the groups M, C and K leave
uncoupled, and each complex mode follows the exact one-step recursion

    z[k+1] = e^(lambda dt) z[k] + dt (phi1 - phi2)(lambda dt) r[k] + dt phi2(lambda dt) r[k+1]

run over a chunk of time steps in one compiled pass (numba; :class:`ModalRecursion`):
no Python loop over time steps. Every output is then a matrix product of the modes'
states and the inputs.
"""

from __future__ import annotations

from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np
from scipy.sparse.csgraph import connected_components

from asymdyn.compiled import modal_recursion
from asymdyn.defaults import RESPONSE_CHUNK, SAMPLES_PER_PERIOD
from asymdyn.errors import InputError
from asymdyn.vehicle.assemble import System


def phi_functions(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """phi1 = (e^x - 1)/x and phi2 = (e^x - 1 - x)/x^2, accurate for small |x| too.

    The weights of the exact first-order-hold step (exponential integrators' phi
    functions).

    Parameters
    ----------
    x : array_like (complex)

    Returns
    -------
    phi1, phi2 : ndarray (complex)

    Examples
    --------
    >>> p1, p2 = phi_functions(np.array([1e-9, 1.0]))
    >>> np.round(p1.real, 8).tolist(), round(float(p2[1].real), 12)
    ([1.0, 1.71828183], 0.718281828459)
    """
    x = np.asarray(x, dtype=complex)
    small = np.abs(x) < 0.1
    xs = np.where(small, 0.1, x)
    phi1 = np.expm1(xs) / xs
    phi2 = (np.expm1(xs) - xs) / xs**2
    # Taylor series: phi1 = sum x^k/(k+1)!, phi2 = sum x^k/(k+2)!  (|x| < 0.1: 12 terms ~ 1e-28)
    s1 = np.zeros_like(x)
    s2 = np.zeros_like(x)
    term1 = np.ones_like(x)
    term2 = np.full_like(x, 0.5)
    for k in range(12):
        s1 += term1
        s2 += term2
        term1 = term1 * x / (k + 2)
        term2 = term2 * x / (k + 3)
    return np.where(small, s1, phi1), np.where(small, s2, phi2)


def _blocks(system: System) -> list[np.ndarray]:
    """Index sets of the coordinates that M, C and K leave uncoupled."""
    A = (system.M != 0) | (system.C != 0) | (system.K != 0)
    count, label = connected_components(A, directed=False)
    return [np.nonzero(label == g)[0] for g in range(count)]


@dataclass(frozen=True)
class StateResponse:
    """Coordinates, velocities and accelerations at the sample times, (N, n) each."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray


def foh_response(
    system: System,
    t: np.ndarray,
    h: np.ndarray,
    hd: np.ndarray,
    q0: np.ndarray | None = None,
    qd0: np.ndarray | None = None,
) -> StateResponse:
    """Exact response to support displacements h linear between the samples.

    Parameters
    ----------
    system : System
    t : ndarray (N,)
        Uniformly spaced sample times.
    h, hd : ndarray (N, n_supports)
        Support displacements and velocities at t (hd enters the accelerations only;
        the state recursion needs just h, through the change of variable above).
    q0, qd0 : ndarray (n,), optional
        Initial displacements and velocities (default 0, the static equilibrium).

    Returns
    -------
    StateResponse

    Examples
    --------
    >>> import numpy as np
    >>> from asymdyn import vehicle_from_dict, assemble
    >>> v = vehicle_from_dict({"bodies": {"box": {"mass": 1, "dofs": ["w"]}},
    ...     "springs": [{"upper": "box", "lower": "ground", "at": [0, 0], "k": 1}]})
    >>> t = np.linspace(0, np.pi, 101)
    >>> r = foh_response(assemble(v), t, np.ones((101, 1)), np.zeros((101, 1)))
    >>> round(float(r.q[-1, 0]), 12)           # 1 - cos(pi): a step on a unit oscillator
    2.0
    """
    n, ns = system.n, h.shape[1]
    width = 3 * n + 3 * ns
    maps = {name: (np.eye(n, width, i * n), np.zeros(n)) for i, name in enumerate(("q", "qd", "qdd"))}
    zero = np.zeros((min(len(t), RESPONSE_CHUNK), ns))
    dt = float(t[1] - t[0]) if len(t) > 1 else 1.0
    out = modal_outputs(system, len(t), dt, lambda k0, k1: (h[k0:k1], hd[k0:k1], zero[: k1 - k0]), maps, q0, qd0)
    return StateResponse(t, out["q"], out["qd"], out["qdd"])


def modal_outputs(
    system: System,
    N: int,
    dt: float,
    inputs: Callable[[int, int], tuple[np.ndarray, np.ndarray, np.ndarray]],
    maps: dict[str, tuple[np.ndarray, np.ndarray]],
    q0: np.ndarray | None = None,
    qd0: np.ndarray | None = None,
    sink: Callable[[int, dict[str, np.ndarray]], None] | None = None,
    store: bool = True,
    overlap: bool = False,
) -> dict[str, np.ndarray]:
    """Outputs ``y = G (q, q', q'', h, h', h'') + c`` of the exact response, chunk by chunk.

    The inputs are asked for one chunk of time at a time, each output is one matrix
    product of the modes' states and the inputs per chunk (:class:`ModalRecursion`), and
    nothing of size N is formed but the outputs kept.

    Parameters
    ----------
    system : System
    N : int
        Samples (times ``k dt``, k = 0 .. N - 1).
    dt : float
        s.
    inputs : callable (k0, k1) -> (h, h', h'')
        The support motion at samples k0..k1-1, each (k1 - k0, n_supports).
    maps : dict of str to (G, c)
        G (k, 3 n + 3 n_supports) on ``(q, q', q'', h, h', h'')``, c (k,).
    q0, qd0 : ndarray (n,), optional
        Initial displacements and velocities (default 0).
    sink : callable (k0, chunk outputs), optional
        Called with every chunk's outputs (a streaming consumer).
    store : bool
        Keep the whole histories (False: only the sink sees them).
    overlap : bool
        Form the next chunk's inputs and recursion on a second thread while this one
        forms the outputs (pays when the sink has work of its own and BLAS runs on one
        thread: the streamed runs; measured slower when the products are the work).

    Returns
    -------
    dict of str to ndarray (N, k)
        Empty when not `store`.
    """
    n = system.n
    h0, hd0, hdd0 = inputs(0, min(N, RESPONSE_CHUNK))
    ns = h0.shape[1]
    rec = ModalRecursion(system, dt, h0[0], q0, qd0)
    m2 = 2 * rec.m
    T = rec.state_map()
    width = m2 + 3 * ns + 1  # (Re z, Im z, h, h', h'', 1): the constant rides in the product
    P = np.zeros((3 * n + 3 * ns, width))  # (q, q', q'', h, h', h'') from the engine's state
    P[: 3 * n, : m2 + 3 * ns] = T
    P[3 * n :, m2 : m2 + 3 * ns] = np.eye(3 * ns)
    # each output's map on the engine's state, transposed and contiguous: BLAS with out=
    GT = {}
    for name, (G, c) in maps.items():
        full = G @ P
        full[:, -1] = c
        GT[name] = np.ascontiguousarray(full.T)
    out = {name: np.empty((N, G.shape[1])) for name, G in GT.items()} if store else {}

    def produce(k0: int) -> np.ndarray:
        """The engine's state over the chunk from k0: inputs and the modes' recursion."""
        k1 = min(k0 + RESPONSE_CHUNK, N)
        hc, hdc, hddc = (h0, hd0, hdd0) if k0 == 0 else inputs(k0, k1)
        Sc = np.empty((k1 - k0, width))
        rec.run(hc, Sc[:, :m2])
        Sc[:, m2 : m2 + ns] = hc
        Sc[:, m2 + ns : m2 + 2 * ns] = hdc
        Sc[:, m2 + 2 * ns : m2 + 3 * ns] = hddc
        Sc[:, -1] = 1.0
        return Sc

    def consume(k0: int, Sc: np.ndarray) -> None:
        """The outputs over the chunk from k0: one product each, then the sink."""
        k1 = k0 + len(Sc)
        chunk = {}
        for name, G in GT.items():
            y = out[name][k0:k1] if store else np.empty((k1 - k0, G.shape[1]))
            chunk[name] = np.matmul(Sc, G, out=y)
        if sink is not None:
            sink(k0, chunk)

    starts = list(range(0, N, RESPONSE_CHUNK))  # chunks of time, not time steps: each pass is vectorised
    if not overlap:
        for k0 in starts:
            consume(k0, produce(k0))
        return out
    # two stages on two cores: a thread forms the next chunk's inputs and runs the
    # recursion (compiled, without the GIL) while this one forms the outputs and feeds the
    # sink; the recursion stays in order
    with ThreadPoolExecutor(max_workers=1) as pool:
        pending = pool.submit(produce, 0)
        for i, k0 in enumerate(starts):
            Sc = pending.result()
            if i + 1 < len(starts):
                pending = pool.submit(produce, starts[i + 1])
            consume(k0, Sc)
    return out


class ModalRecursion:
    """x' = A x + B h over all uncoupled groups, h linear between samples, run exactly.

    Each group's state matrix (see the module's docstring) is diagonalised on its own
    (the groups' modes may coincide, their eigenvectors must not mix); complex modes
    come in conjugate pairs and only the upper one of each is run, real ones (overdamped)
    as they are. A mode z follows

        z[k+1] = E z[k] + b_prev r[k] + b_now r[k+1],   r = W B h,

    in one compiled pass per chunk of time (:func:`modal_recursion`), its state carried
    from chunk to chunk. ``z`` is returned as its real and imaginary parts, and every
    output of the vehicle is a linear map of ``(Re z, Im z, h, h', h'')``
    (:meth:`state_map`), so a response is one matrix product per output and chunk.

    Parameters
    ----------
    system : System
    dt : float
        Sample step, s.
    h0 : ndarray (n_supports,)
        The support displacements at the first sample.
    q0, qd0 : ndarray (n,), optional
        Initial displacements and velocities (default 0).
    """

    def __init__(self, system: System, dt: float, h0: np.ndarray, q0=None, qd0=None):
        n = system.n
        q0 = np.zeros(n) if q0 is None else np.asarray(q0, dtype=float)
        qd0 = np.zeros(n) if qd0 is None else np.asarray(qd0, dtype=float)
        lams, WBs, Vq, Vp, z0s = [], [], [], [], []
        for idx in _blocks(system):
            M, C, K = (X[np.ix_(idx, idx)] for X in (system.M, system.C, system.K))
            Bk, Bc = system.B_k[idx], system.B_c[idx]
            m = len(idx)
            Mi = np.linalg.inv(M)
            A = np.block([[np.zeros((m, m)), Mi], [-K, -C @ Mi]])
            B = np.vstack([Mi @ Bc, Bk - C @ Mi @ Bc])
            lam, V = np.linalg.eig(A)
            W = np.linalg.inv(V)
            tol = 1e-9 * np.abs(lam).max()
            keep = np.nonzero(lam.imag > tol)[0]
            real = np.nonzero(np.abs(lam.imag) <= tol)[0]
            sel = np.concatenate([keep, real])
            weight = np.concatenate([np.full(len(keep), 2.0), np.ones(len(real))])  # x = 2 Re(V z) for a pair
            x0 = np.concatenate([q0[idx], M @ qd0[idx] - Bc @ h0])
            Vb = V[:, sel] * weight
            vq, vp = np.zeros((n, len(sel)), complex), np.zeros((n, len(sel)), complex)
            vq[idx], vp[idx] = Vb[:m], Vb[m:]
            lams.append(lam[sel])
            WBs.append((W @ B)[sel])
            Vq.append(vq)
            Vp.append(vp)
            z0s.append((W @ x0)[sel])
        lam = np.concatenate(lams)
        WB = np.concatenate(WBs)
        self.m = len(lam)
        self.system = system
        self.Vq, self.Vp = np.hstack(Vq), np.hstack(Vp)
        E = np.exp(lam * dt)
        p1, p2 = phi_functions(lam * dt)
        self.E, self.b_now, self.b_prev = E, dt * p2, dt * (p1 - p2)
        # r = W B h as one real product: [Re r, Im r] = h @ WBt
        self.WBt = np.ascontiguousarray(np.hstack([WB.real.T, WB.imag.T]))
        z0 = np.concatenate(z0s)
        r0 = WB @ h0
        # the state before the first sample, inputs at rest: one step of the recursion gives z0
        self.z = (z0 - self.b_now * r0) / E
        self.r_prev = np.zeros(self.m, complex)

    def run(self, hc: np.ndarray, out: np.ndarray) -> None:
        """Advance over one chunk of inputs.

        Parameters
        ----------
        hc : ndarray (L, n_supports)
            Support displacements at the chunk's samples.
        out : ndarray (L, 2 m)
            Receives (Re z, Im z) at those samples.
        """
        R = hc @ self.WBt
        modal_recursion(self.E, self.b_now, self.b_prev, R, self.z, self.r_prev, out)

    def state_map(self) -> np.ndarray:
        """(3 n, 2 m + 3 n_supports): q, q' and q'' from (Re z, Im z, h, h', h'').

        Returns
        -------
        ndarray
            Rows: q, then q', then q''.
        """
        s = self.system
        n, ns = s.n, s.B_k.shape[1]
        Minv = np.linalg.inv(s.M)
        zero = np.zeros((n, ns))
        q = np.hstack([self.Vq.real, -self.Vq.imag, zero, zero, zero])
        p = np.hstack([self.Vp.real, -self.Vp.imag, zero, zero, zero])
        qd = Minv @ (p + np.hstack([np.zeros((n, 2 * self.m)), s.B_c, zero, zero]))
        forces = np.hstack([np.zeros((n, 2 * self.m)), s.B_k, s.B_c, zero]) - s.C @ qd - s.K @ q
        return np.vstack([q, qd, Minv @ forces])


def check_time_step(system: System, dt: float, samples_per_period: int = SAMPLES_PER_PERIOD) -> None:
    """Refuse an output step too coarse for the highest natural frequency.

    Parameters
    ----------
    system : System
    dt : float
        Output step, s.
    samples_per_period : int
        Samples a period of the highest natural frequency must have.

    Raises
    ------
    InputError
        Naming ``dt`` and the step needed.
    """
    import scipy.linalg

    if not dt > 0:
        raise InputError("dt", f"must be > 0 s, got {dt!r}")
    w2 = scipy.linalg.eigh(system.K, system.M, eigvals_only=True)
    f_max = float(np.sqrt(w2.max()) / (2 * np.pi))
    limit = 1.0 / (samples_per_period * f_max)
    if dt > limit:
        raise InputError(
            "dt",
            f"{dt:g} s does not resolve the highest natural frequency {f_max:.3g} Hz "
            f"({samples_per_period} samples a period need dt <= {limit:.3g} s)",
        )
