"""Skew matrices, screw transforms and cross operators, linear part first, in the notation
of *Equations of Motion of a Carrier Supporting Dynamically Unbalanced and Asymmetric
Flywheels in an Inertial Medium* (Prikl. Mat. Mekh. 51(5), 1987) ("the carrier paper").

A motion (twist) is ``V = (v, omega)``, a force or momentum screw ``Z = (p, L)``,
both with components in one frame. ``L = T [C]`` maps a screw of a frame Ek (origin O,
orientation C, given in E1) to E1; a twist of E1 seen in Ek is ``L^T V``.
"""

from __future__ import annotations

import numpy as np


def skew(r) -> np.ndarray:
    """<r>: the matrix with <r> x = r cross x (works on stacks (..., 3)).

    Parameters
    ----------
    r : array_like (..., 3)

    Returns
    -------
    ndarray (..., 3, 3)

    Examples
    --------
    >>> skew([1.0, 2.0, 3.0]) @ np.array([0.0, 0.0, 1.0])
    array([ 2., -1.,  0.])
    """
    r = np.asarray(r, dtype=float)
    out = np.zeros(r.shape[:-1] + (3, 3))
    out[..., 0, 1], out[..., 0, 2] = -r[..., 2], r[..., 1]
    out[..., 1, 0], out[..., 1, 2] = r[..., 2], -r[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -r[..., 1], r[..., 0]
    return out


def screw_transform(origin, C) -> np.ndarray:
    """L = T [C] with T = [[E, 0], [<O>, E]], [C] = diag(C, C) (the paper's eq. 3).

    Parameters
    ----------
    origin : array_like (..., 3)
        O of the frame Ek in E1.
    C : array_like (..., 3, 3)
        Orientation of Ek in E1.

    Returns
    -------
    ndarray (..., 6, 6)

    Examples
    --------
    >>> L = screw_transform([0.0, 1.0, 0.0], np.eye(3))
    >>> L @ np.array([1.0, 0, 0, 0, 0, 0])   # a unit force along x at y = 1: moment -1 about z
    array([ 1.,  0.,  0.,  0.,  0., -1.])
    """
    C = np.asarray(C)
    C = C.astype(np.result_type(C, float))  # float, or complex for complex-step derivatives
    L = np.zeros(C.shape[:-2] + (6, 6), dtype=C.dtype)
    L[..., :3, :3] = C
    L[..., 3:, 3:] = C
    L[..., 3:, :3] = skew(origin) @ C
    return L


def block_skew(e) -> np.ndarray:
    """[<e>] = diag(<e>, <e>).

    Parameters
    ----------
    e : array_like (..., 3)

    Returns
    -------
    ndarray (..., 6, 6)
    """
    S = skew(e)
    out = np.zeros(S.shape[:-2] + (6, 6))
    out[..., :3, :3] = S
    out[..., 3:, 3:] = S
    return out


def force_cross(V) -> np.ndarray:
    """Phi = [[<omega>, 0], [<v>, <omega>]]: the cross product of a twist on a force screw.

    Parameters
    ----------
    V : array_like (..., 6)
        Twist (v, omega).

    Returns
    -------
    ndarray (..., 6, 6)
    """
    V = np.asarray(V, dtype=float)
    out = np.zeros(V.shape[:-1] + (6, 6))
    w, v = skew(V[..., 3:]), skew(V[..., :3])
    out[..., :3, :3] = w
    out[..., 3:, :3] = v
    out[..., 3:, 3:] = w
    return out


def cross(a, b) -> np.ndarray:
    """a x b over broadcast stacks (..., 3); much lighter than numpy.cross on small arrays.

    Parameters
    ----------
    a, b : array_like (..., 3)

    Returns
    -------
    ndarray (..., 3)

    Examples
    --------
    >>> cross([1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    array([0., 0., 1.])
    """
    a, b = np.asarray(a), np.asarray(b)
    dtype = np.result_type(a, b, float)  # float, or complex for complex-step derivatives
    shape = np.broadcast_shapes(a.shape, b.shape)
    out = np.empty(shape, dtype=dtype)
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


def matvec(A: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``A @ x`` over stacks: A (..., n, k), x (..., k) -> (..., n).

    Parameters
    ----------
    A : ndarray (..., n, k)
    x : array_like (..., k)

    Returns
    -------
    ndarray (..., n)

    Examples
    --------
    >>> import numpy as np
    >>> matvec(np.stack([np.eye(2), 2 * np.eye(2)]), np.array([[1.0, 2.0], [1.0, 2.0]])).tolist()
    [[1.0, 2.0], [2.0, 4.0]]
    """
    return (A @ np.asarray(x)[..., None])[..., 0]
