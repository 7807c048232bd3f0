"""Compiled inner loops (numba): the few loops that run once per sample and cannot be
written as whole-array operations -- recursions whose every step needs the last one.

Each is compiled on its first call and cached on disk (``cache=True``), so the command
line starts without importing numba and later processes load the machine code. Arrays
in, arrays out, no Python objects: every caller does its own checking.
"""

from __future__ import annotations

import functools

import numpy as np

# FMA contraction and reassociation only: NaN and inf keep their meaning
FASTMATH = {"contract", "reassoc", "nsz", "arcp"}


def modal_recursion(E, b_now, b_prev, R, z, r_prev, out) -> None:
    """The modes' exact one-step recursion over a chunk of samples.

    ``z[k] = E z[k-1] + b_prev r[k-1] + b_now r[k]`` for every mode, with
    ``r = R[:, :m] + i R[:, m:]``; `z` and `r_prev` (complex, m) carry the state in and
    out, `out` (L, 2 m) receives (Re z, Im z).

    Parameters
    ----------
    E, b_now, b_prev : ndarray (m,) complex
    R : ndarray (L, 2 m)
    z, r_prev : ndarray (m,) complex
        Updated in place.
    out : ndarray (L, 2 m)

    Examples
    --------
    >>> z, rp, out = np.zeros(1, complex), np.zeros(1, complex), np.empty((3, 2))
    >>> modal_recursion(np.array([0.5 + 0j]), np.ones(1, complex), np.zeros(1, complex),
    ...                 np.array([[1.0, 0.0], [0.0, 0.0], [0.0, 0.0]]), z, rp, out)
    >>> out[:, 0].tolist()
    [1.0, 0.5, 0.25]
    """
    _modal_kernel()(E, b_now, b_prev, R, z, r_prev, out)


@functools.cache
def _modal_kernel():
    import numba

    @numba.njit(cache=True, nogil=True, fastmath=FASTMATH)
    def kernel(E, b_now, b_prev, R, z, r_prev, out):  # pragma: no cover - compiled
        L, m = R.shape[0], E.shape[0]
        er, ei = E.real.copy(), E.imag.copy()
        nr, ni = b_now.real.copy(), b_now.imag.copy()
        pr, pi = b_prev.real.copy(), b_prev.imag.copy()
        zr, zi = z.real.copy(), z.imag.copy()
        rr, ri = r_prev.real.copy(), r_prev.imag.copy()
        for k in range(L):  # the modes' chains are independent: the inner loop overlaps them
            for i in range(m):
                a, b = R[k, i], R[k, m + i]
                ur = pr[i] * rr[i] - pi[i] * ri[i] + nr[i] * a - ni[i] * b
                ui = pr[i] * ri[i] + pi[i] * rr[i] + nr[i] * b + ni[i] * a
                x = er[i] * zr[i] - ei[i] * zi[i] + ur
                y = er[i] * zi[i] + ei[i] * zr[i] + ui
                zr[i], zi[i], rr[i], ri[i] = x, y, a, b
                out[k, i] = x
                out[k, m + i] = y
        for i in range(m):
            z[i] = zr[i] + 1j * zi[i]
            r_prev[i] = rr[i] + 1j * ri[i]

    return kernel


def add_profile_motion(xs, zs, gs, ks, dks, t, v, X, w, wg, wc, z, g, c) -> None:
    """Add a sampled profile's height, slope and curvature under moving points.

    Point j is at ``s = v t[k] + X[j]`` at sample k; ``z[k, j] += w[j] z(s)``,
    ``g[k, j] += wg[j] z'(s)``, ``c[k, j] += wc[j] z''(s)`` for every column with
    ``w[j] != 0``. The interval of each s is found by walking from the last one's (a
    point moving along the track: usually one step), with a binary search for long
    jumps, so it is ``searchsorted(xs, s, "right") - 1`` clipped to ``0 .. P - 2`` in any
    case. Outside ``xs[0] .. xs[-1]`` the profile is flat at its end values; the slope is
    that of ``[xs[i], xs[i+1])``; the curvature interpolates ``ks`` and is 0 outside.

    Parameters
    ----------
    xs, zs : ndarray (P,)
        The points, xs increasing, P >= 2.
    gs : ndarray (P - 1,)
        Slopes of the intervals.
    ks, dks : ndarray (P,), (P - 1,)
        Curvature at the points and its slopes (zeros for a profile that has none).
    t : ndarray (L,)
    v : float
    X, w, wg, wc : ndarray (C,)
    z, g, c : ndarray (L, C)
        Added to.

    Examples
    --------
    >>> xs = np.array([0.0, 1.0, 2.0]); zs = np.array([0.0, 1.0, 3.0])
    >>> t = np.array([-1.0, 0.5, 1.5, 2.0]); z, g, c = (np.zeros((4, 1)) for _ in range(3))
    >>> one = np.ones(1)
    >>> add_profile_motion(xs, zs, np.diff(zs), np.zeros(3), np.zeros(2), t, 1.0, np.zeros(1), one, one, one, z, g, c)
    >>> z[:, 0].tolist(), g[:, 0].tolist()
    ([0.0, 0.5, 2.0, 3.0], [0.0, 1.0, 2.0, 0.0])
    """
    _profile_kernel()(xs, zs, gs, ks, dks, t, float(v), X, w, wg, wc, z, g, c)


@functools.cache
def _profile_kernel():
    import numba

    @numba.njit(cache=True, nogil=True)
    def kernel(xs, zs, gs, ks, dks, t, v, X, w, wg, wc, z, g, c):  # pragma: no cover - compiled
        P = xs.shape[0]
        L, C = z.shape
        x0, x1 = xs[0], xs[P - 1]
        idx = np.zeros(C, dtype=np.int64)
        for k in range(L):  # row by row: the outputs are written in their memory order
            for j in range(C):
                if w[j] == 0.0:
                    continue
                s = v * t[k] + X[j]
                i = idx[j]
                steps = 0
                while i < P - 2 and xs[i + 1] <= s and steps < 16:
                    i += 1
                    steps += 1
                while i > 0 and xs[i] > s and steps < 16:
                    i -= 1
                    steps += 1
                if steps == 16:  # a long jump: search
                    lo, hi = 0, P - 1
                    while hi - lo > 1:
                        mid = (lo + hi) // 2
                        if xs[mid] <= s:
                            lo = mid
                        else:
                            hi = mid
                    i = min(lo, P - 2)
                idx[j] = i
                if s < x0:
                    z[k, j] += w[j] * zs[0]
                elif s >= x1:
                    z[k, j] += w[j] * zs[P - 1]
                    if s == x1:
                        c[k, j] += wc[j] * ks[P - 1]
                else:
                    d = s - xs[i]
                    z[k, j] += w[j] * (zs[i] + d * gs[i])
                    g[k, j] += wg[j] * gs[i]
                    c[k, j] += wc[j] * (ks[i] + d * dks[i])

    return kernel
