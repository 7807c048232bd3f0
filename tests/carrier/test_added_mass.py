"""Added masses against Lamb's closed forms and published values."""

import math

import numpy as np
import pytest

from asymdyn.carrier.added_mass import added_mass_matrix, ellipsoid_added_mass, lamb_coefficients, spheroid_coefficients
from asymdyn.carrier.model import Fluid


def test_sphere_added_mass_is_half_the_displaced_mass():
    L = added_mass_matrix(Fluid(shape="sphere", semi_axes=(0.6, 0.6, 0.6), density=1000.0))
    rhoV = 1000.0 * 4 / 3 * math.pi * 0.6**3
    np.testing.assert_allclose(np.diag(L), [rhoV / 2] * 3 + [0.0] * 3, rtol=1e-12, atol=1e-12)


def test_prolate_spheroid_published_values():
    # a/b = 5: alpha0 = 0.111642, beta0 = 0.944179, k1 = 0.05912, k2 = 0.89426 (REFERENCE.md)
    a0, b0 = spheroid_coefficients(5.0, 1.0)
    assert (a0, b0) == pytest.approx((0.111642, 0.944179), abs=1e-6)
    assert a0 / (2 - a0) == pytest.approx(0.05912, abs=1e-5) and b0 / (2 - b0) == pytest.approx(0.89426, abs=1e-5)


@pytest.mark.parametrize("axes", [(5.0, 1.0, 1.0), (1.0, 3.0, 3.0), (0.2, 1.0, 1.0)])
def test_quadrature_equals_spheroid_closed_forms(axes):
    k = lamb_coefficients(axes)
    a0, b0 = spheroid_coefficients(axes[0], axes[1])
    np.testing.assert_allclose(k, [a0, b0, b0], rtol=1e-10)


def test_ellipsoid_coefficients_sum_to_two_and_shift():
    axes = (1.0, 0.6, 0.3)
    assert lamb_coefficients(axes).sum() == pytest.approx(2.0, rel=1e-12)
    L = ellipsoid_added_mass(axes, 1000.0)
    assert np.all(np.diag(L) > 0)
    # moved off O1, the matrix transforms as a spatial inertia: the translational block stays
    shifted = added_mass_matrix(Fluid(shape="ellipsoid", semi_axes=axes, center=(0.2, 0.0, 0.0), density=1000.0))
    np.testing.assert_allclose(shifted[:3, :3], L[:3, :3], rtol=1e-12)
    # moment block <c> Lambda_t: a translation along z at x = 0.2 has momentum moment -0.2 m_z about y
    assert shifted[4, 2] == pytest.approx(-0.2 * L[2, 2], rel=1e-12)
    assert shifted[5, 1] == pytest.approx(0.2 * L[1, 1], rel=1e-12)
    assert np.allclose(shifted, shifted.T) and np.linalg.eigvalsh(shifted).min() > -1e-9
