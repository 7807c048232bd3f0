"""The vehicle paper's analytic route (eqs. 13-27), kept as an independent reference.

The paper: *Analytic Solution of the Motion Equations of the Rolling Stock Chassis
Incorporating the Effect of Asymmetry and Kinematics Excitation* (``docs/references.md``).

With zero initial conditions the Laplace transform turns the normalised equations
``(E + S) q'' + K q = F`` into ``[(E + S) p^2 + K] y(p) = F(p)`` (eq. 13). The
determinant ``D(p) = det((E + S) p^2 + K)`` is a polynomial in ``p^2`` (eq. 15),
``D = C_A sum_i A_2(n-i) p^2(n-i)`` with ``C_A = det(E + S)`` (``1 - s12 s21`` for the
9-DOF vehicle) and ``A_2n = 1``; its roots ``p^2 = -omega_k^2`` give the natural
frequencies (the frequency equation, eq. 19).

Here the coefficients are computed exactly (SymPy, rational arithmetic on the
decimal values of the vehicle's numbers) and the roots with a square-free
factorisation first, so that repeated frequencies -- the symmetric vehicle's two
chassis pitches -- come out to full precision with their multiplicity.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from asymdyn.vehicle.assemble import assemble_batch
from asymdyn.vehicle.lagrange import exact
from asymdyn.vehicle.model import Vehicle
from asymdyn.vehicle.parameters import Parameters

lam = sp.Symbol("lambda")  # lambda = p^2


@dataclass(frozen=True, eq=False)
class CharacteristicPolynomial:
    """``D(p) / C_A`` as an exact monic polynomial in ``lambda = p^2``.

    Attributes
    ----------
    poly : sympy.Poly
        ``sum_i A_2(n-i) lambda^(n-i)``, rational coefficients, ``A_2n = 1``.
    C_A : sympy.Rational
        ``det(E + S)``.
    """

    poly: sp.Poly
    C_A: sp.Rational

    @property
    def coefficients(self) -> list[sp.Rational]:
        """``[A_2n, A_2(n-1), ..., A_0]``, highest power first (paper eq. 16)."""
        return self.poly.all_coeffs()

    def frequencies(self, digits: int = 30) -> tuple[np.ndarray, np.ndarray]:
        """Natural angular frequencies (rad/s), ascending, and their multiplicities.

        Each frequency is listed as often as its multiplicity, so the result lines up
        with the eigen-solution.

        Parameters
        ----------
        digits : int
            Working precision of the root finder.

        Returns
        -------
        omega : ndarray
            Distinct natural frequencies, rad/s.
        multiplicity : ndarray of int
        """
        omega, mult = [], []
        _, factors = sp.sqf_list(self.poly)
        for factor, m in factors:
            for root in sp.Poly(factor, lam).nroots(n=digits, maxsteps=500):
                w = sp.sqrt(-sp.re(root)).evalf(digits)
                omega += [float(w)] * m
                mult += [m] * m
        order = np.argsort(omega, kind="stable")
        return np.array(omega)[order], np.array(mult)[order]


def characteristic_polynomial(vehicle: Vehicle) -> CharacteristicPolynomial:
    """The paper's determinant D(p) for an (undamped) vehicle, exactly.

    M and K are assembled in rational arithmetic from the decimal values of the file,
    so the coefficients are exact for those numbers.

    Parameters
    ----------
    vehicle : Vehicle
        Undamped (dampers are ignored).

    Returns
    -------
    CharacteristicPolynomial

    Examples
    --------
    >>> from asymdyn import vehicle_from_dict
    >>> v = vehicle_from_dict({"bodies": {"box": {"mass": 2, "dofs": ["w"]}},
    ...     "springs": [{"upper": "box", "lower": "ground", "at": [0, 0], "k": 50}]})
    >>> cp = characteristic_polynomial(v)
    >>> cp.coefficients, cp.frequencies()[0].tolist()
    ([1, 25], [5.0])
    """
    M, K = _exact_matrices(vehicle)
    n = M.rows
    D = sp.diag(*[1 / M[i, i] for i in range(n)])
    C_A = (D * M).det(method="bareiss")
    # det(lambda I + M^-1 K) = (-1)^n charpoly_{M^-1 K}(-lambda), monic in lambda
    A = M.LUsolve(K)
    cp = A.charpoly(lam)
    poly = sp.Poly(sp.expand((-1) ** n * cp.as_expr().subs(lam, -lam)), lam)
    return CharacteristicPolynomial(poly, sp.nsimplify(C_A))


def _exact_matrices(vehicle: Vehicle) -> tuple[sp.Matrix, sp.Matrix]:
    params = Parameters.of(vehicle)
    values = np.array([exact(x) for x in params.values], dtype=object)
    mats = assemble_batch(vehicle, values[None])
    return sp.Matrix(mats.M[0]), sp.Matrix(mats.K[0])


def adjugate_polynomial(X: sp.Matrix) -> tuple[list[sp.Matrix], list]:
    """``adj(lambda I + X) = sum_k B_k lambda^(n-1-k)`` and ``det(lambda I + X)`` coefficients,
    exactly, by the Faddeev-LeVerrier recurrence (n matrix products, no determinants).

    Returns ``(B, c)`` with ``B[0] = I`` (highest power first) and ``c`` the
    coefficients of the monic determinant, highest power first.

    Parameters
    ----------
    X : sympy.Matrix (n, n)

    Returns
    -------
    B : list of sympy.Matrix
        Coefficients of adj(lambda E - X), highest power first.
    c : list
        Coefficients of det(lambda E - X).
    """
    n = X.rows
    Y = -X  # det(lambda I - Y) with Y = -X
    I = sp.eye(n)
    B, c = [], [sp.Integer(1)]
    Mk = sp.zeros(n, n)
    for k in range(1, n + 1):
        Mk = Y * Mk + c[-1] * I
        B.append(Mk)
        c.append(-(Y * Mk).trace() / k)
    return B, c


@dataclass(frozen=True, eq=False)
class PartialFractions:
    """The paper's partial fractions (eqs. 20-26) of the transfer matrix.

    ``[(E + S) p^2 + K]^-1 = sum_k L[k] / (p^2 + omega_k^2)``, so that
    ``D_ji(p)/D(p) = sum_k L[k, j, i] / (p^2 + omega_k^2)`` (the cofactor sign of
    eq. 14 is inside). A repeated frequency (multiplicity m) is one simple pole of the
    transfer matrix -- its cofactors share the factor (p^2 + omega^2)^(m-1) -- so it has
    one L term: ``L = m D_ji^(m-1)(lambda_k) / D^(m)(lambda_k)`` (derivatives in lambda = p^2).

    Attributes
    ----------
    coordinates : tuple of str
    omega : ndarray (K,)
        Distinct natural frequencies, rad/s, ascending.
    multiplicity : ndarray (K,)
    L : ndarray (K, n, n)
    D : ndarray (n,)
        Diagonal of the paper's normalising matrix, ``F = D Q``.
    """

    coordinates: tuple[str, ...]
    omega: np.ndarray
    multiplicity: np.ndarray
    L: np.ndarray
    D: np.ndarray

    def table(self, tol: float = 1e-12) -> list[tuple[str, str, int, float, float]]:
        """Rows (j, i, k, omega_k, L_ji,k) for the non-zero coefficients."""
        rows = []
        scale = np.abs(self.L).max()
        for k in range(len(self.omega)):
            for j, i in zip(*np.nonzero(np.abs(self.L[k]) > tol * scale)):
                rows.append(
                    (self.coordinates[j], self.coordinates[i], k + 1, float(self.omega[k]), float(self.L[k, j, i]))
                )
        return rows


def partial_fractions(vehicle: Vehicle, digits: int = 40) -> PartialFractions:
    """Partial fractions of the undamped vehicle's transfer matrix, exact coefficients,
    evaluated at the roots in `digits`-digit arithmetic.

    Parameters
    ----------
    vehicle : Vehicle
    digits : int
        Precision of the evaluation at the roots.

    Returns
    -------
    PartialFractions

    Examples
    --------
    >>> from asymdyn import vehicle_from_dict
    >>> v = vehicle_from_dict({"bodies": {"box": {"mass": 2, "dofs": ["w"]}},
    ...     "springs": [{"upper": "box", "lower": "ground", "at": [0, 0], "k": 50}]})
    >>> pf = partial_fractions(v)
    >>> pf.omega.tolist(), pf.L[:, 0, 0].tolist()      # 1/(p^2 + 25)
    ([5.0], [1.0])
    """
    import mpmath

    M, K = _exact_matrices(vehicle.undamped())
    n = M.rows
    Dn = [1 / M[i, i] for i in range(n)]
    Minv = M.inv()
    B, c = adjugate_polynomial(Minv * K)
    # [(E+S) lambda + K_n]^-1 = (M lambda + K)^-1 D^-1 = adj(lambda I + M^-1 K) M^-1 D^-1 / det(...)
    Z = Minv * sp.diag(*[M[i, i] for i in range(n)])
    N = [Bk * Z for Bk in B]  # numerator coefficients, highest power first (degree n-1)
    poly = sp.Poly(c, lam)
    omegas, mults, Ls = [], [], []
    with mpmath.workdps(digits):
        Nmp = [mpmath.matrix(Nk.tolist()) for Nk in N]
        for factor, m in sp.sqf_list(poly)[1]:
            for root in sp.Poly(factor, lam).nroots(n=digits, maxsteps=500):
                lk = mpmath.mpf(str(sp.re(root)))
                num = mpmath.matrix(n, n)
                for idx, Nk in enumerate(Nmp):  # (m-1)-th derivative of the numerator at lambda_k
                    power = n - 1 - idx
                    if power >= m - 1:
                        num += mpmath.ff(power, m - 1) * lk ** (power - (m - 1)) * Nk
                den = sum(
                    mpmath.ff(n - i, m) * lk ** (n - i - m) * mpmath.mpf(str(ci))
                    for i, ci in enumerate(c)
                    if n - i >= m
                )
                omegas.append(float(mpmath.sqrt(-lk)))
                mults.append(m)
                Ls.append(np.array((m * num / den).tolist(), dtype=float))
    order = np.argsort(omegas)
    return PartialFractions(
        coordinates=vehicle.coordinates,
        omega=np.array(omegas)[order],
        multiplicity=np.array(mults)[order],
        L=np.array(Ls)[order],
        D=np.array([float(x) for x in Dn]),
    )


def convolution_response(pf: PartialFractions, t: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """The paper's eq. (27): q_j(t) = sum_i sum_k L_ji,k / omega_k int_0^t F_i(tau) sin omega_k (t - tau) dtau.

    ``F = D Q``, taken linear between the samples; each integral is evaluated in closed
    form segment by segment and accumulated with a cumulative sum (zero initial
    conditions, as in the paper's Laplace transform).

    Parameters
    ----------
    pf : PartialFractions
    t : ndarray (N,), uniformly spaced from 0
    Q : ndarray (N, n)
        Generalized forces at t.

    Returns
    -------
    ndarray (N, n)
    """
    from asymdyn.vehicle.analysis.foh import phi_functions

    F = Q * pf.D
    dt = float(t[1] - t[0])
    q = np.zeros_like(F)
    for k, w in enumerate(pf.omega):
        y = F @ pf.L[k].T  # the forcing of partial fraction k, still linear between samples
        x = -1j * w * dt
        p1, p2 = phi_functions(np.array([x]))
        seg = np.exp(-1j * w * t[:-1])[:, None] * dt * (y[:-1] * p2[0] + y[1:] * (p1[0] - p2[0]))
        J = np.vstack([np.zeros((1, y.shape[1])), np.cumsum(seg, axis=0)])
        q += (np.exp(1j * w * t)[:, None] * J).imag / w
    return q


@dataclass(frozen=True, eq=False)
class LaplaceRoute:
    """The paper's analytic route for one undamped vehicle: D(p) and its partial fractions.

    Attributes
    ----------
    polynomial : CharacteristicPolynomial
    fractions : PartialFractions
    """

    polynomial: CharacteristicPolynomial
    fractions: PartialFractions

    def to_dict(self) -> dict:
        """The ``laplace --json`` document: exact coefficients (as text), frequencies with
        multiplicity, and the non-zero L_ji,k.

        Returns
        -------
        dict
        """
        cp, pf = self.polynomial, self.fractions
        return {
            "coordinates": list(pf.coordinates),
            "C_A": str(cp.C_A),
            "coefficients_p2": [str(c) for c in cp.coefficients],
            "omega_rad_s": pf.omega.tolist(),
            "multiplicity": pf.multiplicity.tolist(),
            "L": [{"j": j, "i": i, "k": k, "omega_rad_s": w, "L": L} for j, i, k, w, L in pf.table()],
        }


def laplace_route(vehicle: Vehicle) -> LaplaceRoute:
    """D(p) and the partial fractions of the vehicle without its dampers (eqs. 15-26).

    Parameters
    ----------
    vehicle : Vehicle

    Returns
    -------
    LaplaceRoute
    """
    v = vehicle.undamped()
    return LaplaceRoute(characteristic_polynomial(v), partial_fractions(v))
