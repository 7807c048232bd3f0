"""The paper's analytic route (seed 000, eqs. 13-19), kept as an independent reference.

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

    Examples
    --------
    >>> from asymdyn import vehicle_from_dict
    >>> v = vehicle_from_dict({"bodies": {"box": {"mass": 2, "dofs": ["w"]}},
    ...     "springs": [{"upper": "box", "lower": "ground", "at": [0, 0], "k": 50}]})
    >>> cp = characteristic_polynomial(v)
    >>> cp.coefficients, cp.frequencies()[0].tolist()
    ([1, 25], [5.0])
    """
    params = Parameters.of(vehicle)
    values = np.array([exact(x) for x in params.values], dtype=object)
    mats = assemble_batch(vehicle, values[None])
    M = sp.Matrix(mats.M[0])
    K = sp.Matrix(mats.K[0])
    n = M.rows
    D = sp.diag(*[1 / M[i, i] for i in range(n)])
    C_A = (D * M).det(method="bareiss")
    # det(lambda I + M^-1 K) = (-1)^n charpoly_{M^-1 K}(-lambda), monic in lambda
    A = M.LUsolve(K)
    cp = A.charpoly(lam)
    poly = sp.Poly(sp.expand((-1) ** n * cp.as_expr().subs(lam, -lam)), lam)
    return CharacteristicPolynomial(poly, sp.nsimplify(C_A))
