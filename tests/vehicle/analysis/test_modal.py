"""Modes against closed forms, the paper's analytic route, scipy and finite differences."""

import numpy as np
import pytest
import scipy.linalg

from asymdyn import assemble, frequency_sensitivities, modes, preset, preset_names, vehicle_from_dict
from asymdyn.vehicle.analysis.laplace import characteristic_polynomial
from asymdyn.vehicle.analysis.modal import group_coupling, natural_frequencies_batch, uncoupled_groups
from asymdyn.vehicle.parameters import Parameters


def test_symmetric_vehicle_has_the_papers_block_pattern(coach):
    groups = uncoupled_groups(assemble(coach))
    got = sorted(sorted(g.coordinates) for g in groups)
    want = sorted(
        sorted(x)
        for x in (
            ["body.phix", "bogie1.phix", "bogie2.phix"],
            ["body.phiy", "body.w", "bogie1.w", "bogie2.w"],
            ["bogie1.phiy"],
            ["bogie2.phiy"],
        )
    )
    assert got == want
    # paper eq. (11): K's zero pattern in the paper order
    K = assemble(coach).K
    nonzero = {(i + 1, j + 1) for i, j in zip(*np.nonzero(K)) if i < j}
    assert nonzero == {(1, 6), (1, 8), (2, 4), (2, 5), (3, 4), (3, 5)}


def test_chassis_pitch_is_a_single_oscillator_with_closed_form(coach):
    m = modes(assemble(coach))
    k, x, J = 1.22e6, 1.28, 1476.0
    pitch = [w for w, name in zip(m.omega, m.names) if name.endswith("chassis pitch")]
    np.testing.assert_allclose(pitch, [np.sqrt(4 * k * x**2 / J)] * 2, rtol=1e-14)  # paper eq. (12)


def test_preset_frequencies_near_the_benchmark_coach_estimates(coach):
    """REFERENCE.md: body bounce 1.07, pitch 1.30, bogie bounce 7.5, pitch 11.7 Hz (rigid track)."""
    m = modes(assemble(coach))
    f = dict(zip(m.names, m.frequencies_hz))
    assert f["body bounce"] == pytest.approx(1.07, rel=0.01)
    assert f["body pitch"] == pytest.approx(1.30, rel=0.01)
    assert f["front chassis pitch"] == pytest.approx(11.7, rel=0.01)
    bounce = [v for k, v in f.items() if "chassis bounce" in k]
    assert bounce == pytest.approx([7.5, 7.5], rel=0.01)


@pytest.mark.parametrize("name", preset_names())
def test_modes_agree_with_scipy_and_are_mass_normalised(name):
    s = assemble(preset(name))
    m = modes(s)
    w2 = scipy.linalg.eigh(s.K, s.M, eigvals_only=True)
    np.testing.assert_allclose(m.omega**2, w2, rtol=1e-11)
    np.testing.assert_allclose(m.shapes.T @ s.M @ m.shapes, np.eye(s.n), atol=1e-12)
    np.testing.assert_allclose(s.K @ m.shapes, s.M @ m.shapes * m.omega**2, rtol=1e-9, atol=1e-7 * abs(s.K).max())
    np.testing.assert_allclose(m.frequencies_hz, m.omega / (2 * np.pi), rtol=1e-15)


@pytest.mark.parametrize("name", preset_names())
def test_characteristic_polynomial_roots_equal_eigenvalues(name):
    """The paper's D(p) route, exact in rationals, against the eigen-solution (1e-9)."""
    v = preset(name).undamped()
    omega, mult = characteristic_polynomial(v).frequencies()
    eig = modes(assemble(v)).omega
    np.testing.assert_allclose(omega, eig, rtol=1e-9)
    if name == "paper-9dof":  # the two chassis pitches: one double root
        assert mult.tolist() == [1] * 7 + [2, 2]


def test_characteristic_polynomial_coefficients_two_dof_closed_form():
    # two masses in series: det(lambda I + M^-1 K) = lambda^2 + (k1+k2)/m1 + k2/m2) lambda + k1 k2/(m1 m2)
    v = vehicle_from_dict(
        {
            "bodies": {"a": {"mass": 2, "dofs": ["w"]}, "b": {"mass": 5, "dofs": ["w"]}},
            "springs": [
                {"upper": "a", "lower": "ground", "at": [0, 0], "k": 30},
                {"upper": "b", "lower": "a", "at": [0, 0], "k": 7},
            ],
        }
    )
    cp = characteristic_polynomial(v)
    from sympy import Rational as R

    assert cp.coefficients == [1, R(37, 2) + R(7, 5), R(30 * 7, 10)]
    assert cp.C_A == 1


def test_c_a_is_one_minus_s12_s21(asym):
    b = asym.body("body")
    assert float(characteristic_polynomial(asym).C_A) == pytest.approx(1 - b.Dxy**2 / (b.Jx * b.Jy), rel=1e-15)


def test_sensitivities_match_finite_differences(asym):
    sens = frequency_sensitivities(asym)
    p = Parameters.of(asym)
    rel = 1e-5
    batch = np.repeat(p.values[None], 2 * len(p.paths), axis=0)
    step = rel * np.maximum(np.abs(p.values), 1.0)
    idx = np.arange(len(p.paths))
    batch[2 * idx, idx] += step
    batch[2 * idx + 1, idx] -= step
    w = natural_frequencies_batch(asym, batch)
    fd = (w[0::2] - w[1::2]).T / (2 * step)
    # per parameter, relative to its largest effect (central differences: O(step^2))
    scale = np.abs(sens.d_omega).max(axis=0) + 1e-300
    assert (np.abs(sens.d_omega - fd).max(axis=0) / scale).max() < 1e-5
    assert sens.of("bodies.body.cog.y").shape == (9,)


def test_batch_frequencies_equal_a_scipy_loop(asym):
    p = Parameters.of(asym)
    rng = np.random.default_rng(7)
    batch = p.values * rng.uniform(0.8, 1.2, size=(20, len(p.paths)))
    batch[:, p.index("bodies.body.Dxy")] = 0.0
    w = natural_frequencies_batch(asym, batch)
    from asymdyn.vehicle.assemble import assemble_batch

    for i in range(20):
        mats = assemble_batch(asym, batch[i])
        ref = np.sqrt(scipy.linalg.eigh(mats.K[0], mats.M[0], eigvals_only=True))
        np.testing.assert_allclose(w[i], ref, rtol=1e-11)


def test_damped_single_dof_closed_form():
    m, k, c = 200.0, 8.0e4, 1.6e3
    v = vehicle_from_dict(
        {
            "bodies": {"box": {"mass": m, "dofs": ["w"]}},
            "springs": [{"upper": "box", "lower": "ground", "at": [0, 0], "k": k}],
            "dampers": [{"upper": "box", "lower": "ground", "at": [0, 0], "c": c}],
        }
    )
    d = modes(assemble(v)).damped
    wn = np.sqrt(k / m)
    zeta = c / (2 * np.sqrt(k * m))
    assert d.omega_n[0] == pytest.approx(wn, rel=1e-12)
    assert d.damping_ratio[0] == pytest.approx(zeta, rel=1e-12)
    assert d.damped_frequencies_hz[0] == pytest.approx(wn * np.sqrt(1 - zeta**2) / (2 * np.pi), rel=1e-12)


def test_proportional_damping_keeps_the_undamped_shapes(coach):
    """C = a K: complex eigenvalues -zeta wn +- i wd with zeta = a wn / 2 for every mode."""
    s = assemble(coach.undamped())
    from dataclasses import replace

    a = 2e-3
    m = modes(replace(s, C=a * s.K))
    np.testing.assert_allclose(m.damped.omega_n, m.omega, rtol=1e-9)
    np.testing.assert_allclose(m.damped.damping_ratio, a * m.omega / 2, rtol=1e-9)


def test_which_asymmetry_couples_which_groups(coach):
    c = group_coupling(coach)
    assert c["bodies.body.cog.y"] == [("roll", "bounce-pitch")]
    assert c["bodies.body.Dxy"] == [("roll", "bounce-pitch")]
    assert "bodies.body.cog.x" not in c  # e_x stays inside bounce-pitch
    assert ("roll", "bounce-pitch") in c["springs.B011.k"]  # left/right secondary stiffness
    assert ("bounce-pitch", "front chassis pitch") in c["springs.A111.k"]  # front/rear primary stiffness
    # and the couplings are real: the asymmetric coach has merged groups
    asym = preset("paper-9dof-asymmetric")
    assert len(uncoupled_groups(assemble(asym))) < 4


def test_mode_names(coach):
    names = modes(assemble(coach)).names
    assert names[:3] == ("body roll", "body bounce", "body pitch")
    assert set(names[-2:]) == {"front chassis pitch", "rear chassis pitch"}
