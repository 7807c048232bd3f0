"""Elementary rotations, the three angle sequences, and the kinematic matrices A, D.

``C1, C2, C3`` rotate by an angle about e1, e2, e3 (columns: the new basis in the old,
``[e^1] = [e^0] C``). Sequences, as in *Equations of Motion of a Carrier Supporting
Dynamically Unbalanced and Asymmetric Flywheels in an Inertial Medium* (Prikl. Mat.
Mekh. 51(5), 1987): ship ``C3(psi) C2(theta) C1(phi)``, aircraft ``C2(psi) C3(theta)
C1(phi)``, Euler ``C3(psi1) C1(phi) C3(psi2)``; the angles are given in that order.
For ``C = Ca(a) Cb(b) Cc(c)`` the angular velocity in the body frame is
``omega = (Cb Cc)^T e_a a' + Cc^T e_b b' + e_c c'`` = G(angles) angles'.
"""

from __future__ import annotations

import numpy as np

from asymdyn.errors import InputError

SEQUENCES = {"ship": (3, 2, 1), "aircraft": (2, 3, 1), "euler": (3, 1, 3)}


def elementary(axis: int, angle) -> np.ndarray:
    """C_axis(angle), axis 1, 2 or 3 (stacks over angle arrays).

    Parameters
    ----------
    axis : {1, 2, 3}
    angle : float or ndarray
        rad.

    Returns
    -------
    ndarray (..., 3, 3)

    Examples
    --------
    >>> np.round(elementary(3, np.pi / 2) @ [1.0, 0.0, 0.0], 12)
    array([0., 1., 0.])
    """
    a = np.asarray(angle)
    a = a.astype(np.result_type(a, float))  # float, or complex for complex-step derivatives
    c, s = np.cos(a), np.sin(a)
    R = np.zeros(a.shape + (3, 3), dtype=a.dtype)
    i, j = {1: (1, 2), 2: (2, 0), 3: (0, 1)}[axis]
    k = axis - 1
    R[..., k, k] = 1.0
    R[..., i, i] = c
    R[..., j, j] = c
    R[..., i, j] = -s
    R[..., j, i] = s
    return R


def sequence(name: str) -> tuple[int, int, int]:
    """The elementary axes of the angle sequence `name` (ship, aircraft, euler).

    Parameters
    ----------
    name : str

    Returns
    -------
    tuple of int
    """
    try:
        return SEQUENCES[name]
    except KeyError:
        raise InputError("angles", f"expected one of {list(SEQUENCES)}, got {name!r}") from None


def orientation(name: str, angles) -> np.ndarray:
    """C of the angle sequence `name` (the body basis in the reference basis).

    Parameters
    ----------
    name : str
        ship, aircraft or euler.
    angles : array_like (..., 3)
        rad.

    Returns
    -------
    ndarray (..., 3, 3)
    """
    a, b, c = sequence(name)
    q = np.asarray(angles)
    return elementary(a, q[..., 0]) @ elementary(b, q[..., 1]) @ elementary(c, q[..., 2])


def angular_velocity_matrix(name: str, angles) -> np.ndarray:
    """G with omega (body frame) = G angles'.

    Parameters
    ----------
    name : str
    angles : array_like (..., 3)

    Returns
    -------
    ndarray (..., 3, 3)
    """
    a, b, c = sequence(name)
    q = np.asarray(angles)
    Cb, Cc = elementary(b, q[..., 1]), elementary(c, q[..., 2])
    e = np.eye(3)
    cols = [
        np.swapaxes(Cb @ Cc, -1, -2) @ e[a - 1],
        np.swapaxes(Cc, -1, -2) @ e[b - 1],
        np.broadcast_to(e[c - 1], q.shape[:-1] + (3,)).astype(Cc.dtype),
    ]
    return np.stack(cols, axis=-1)


def angles_from_matrix(name: str, C: np.ndarray) -> np.ndarray:
    """Angles of sequence `name` for an orientation matrix (the principal branch).

    Parameters
    ----------
    name : str
    C : ndarray (..., 3, 3)

    Returns
    -------
    ndarray (..., 3)
        rad.
    """
    from scipy.spatial.transform import Rotation

    a, b, c = sequence(name)
    # C = Ca Cb Cc: intrinsic rotations about a, then b, then c -> scipy's upper-case sequence
    seq = "".join("xyz"[i - 1] for i in (a, b, c)).upper()
    return Rotation.from_matrix(C).as_euler(seq)


def singular(name: str, angles, tol: float = 1e-6) -> bool:
    """True where G is singular: cos(theta) = 0 (ship, aircraft) or sin(phi) = 0 (Euler).

    Parameters
    ----------
    name : str
    angles : array_like (3,)
    tol : float
        On |det G|.

    Returns
    -------
    bool
    """
    return abs(np.linalg.det(angular_velocity_matrix(name, angles))) < tol


def kinematic_matrices(name: str, q, qd) -> tuple[np.ndarray, np.ndarray]:
    """A and D with V = A q' and V' = A q'' + D q' for q = (O1 in E0, three angles).

    ``A = diag(C^T, G)``; ``D = dA/dt`` (derivative of the body-frame components),
    by forward-mode differentiation along q' (complex step). Stacks over leading axes.

    Parameters
    ----------
    name : str
        Angle sequence.
    q, qd : array_like (..., 6)
        Position and angles, and their rates.

    Returns
    -------
    A, D : ndarray (..., 6, 6)
    """
    q, qd = np.asarray(q, dtype=float), np.asarray(qd, dtype=float)

    def A_of(ang):
        C = orientation(name, ang)
        A = np.zeros(ang.shape[:-1] + (6, 6), dtype=ang.dtype)
        A[..., :3, :3] = np.swapaxes(C, -1, -2)
        A[..., 3:, 3:] = angular_velocity_matrix(name, ang)
        return A

    h = 1e-30
    A = A_of(q[..., 3:].astype(complex)).real
    D = A_of(q[..., 3:] + 1j * h * qd[..., 3:]).imag / h
    return A, D
