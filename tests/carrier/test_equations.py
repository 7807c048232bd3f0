"""The screw equations against Pinocchio (free-flyer + revolute flywheels), conservation laws."""

import numpy as np
import pytest

from asymdyn.carrier.equations import assemble, generalized_form, screw_equations, static_equilibrium
from asymdyn.carrier.forward import simulate
from asymdyn.carrier.model import carrier_from_dict
from asymdyn.rigid.rotation import kinematic_matrices, orientation

pin = pytest.importorskip("pinocchio")
from scipy.spatial.transform import Rotation  # noqa: E402

from tests.carrier.pinocchio_carrier import pinocchio_model  # noqa: E402


def _inertia(rng, scale):
    R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    p = rng.uniform(0.5, 1.0, 3) * scale
    return (R @ np.diag(p) @ R.T).tolist()


def _random_system(rng, angles, m=4):
    return carrier_from_dict(
        {
            "angles": angles,
            "gravity": rng.normal(size=3).tolist(),
            "carrier": {"mass": 300.0, "cog": rng.normal(size=3).tolist(), "inertia": _inertia(rng, 30)},
            "instruments": [
                {
                    "at": rng.normal(size=3).tolist(),
                    "orientation": rng.normal(size=3).tolist(),
                    "mass": 10.0,
                    "cog": (0.1 * rng.normal(size=3)).tolist(),
                    "inertia": _inertia(rng, 0.2),
                }
            ],
            "flywheels": [
                {
                    "at": rng.normal(size=3).tolist(),
                    "axis": rng.normal(size=2).tolist(),
                    "mass": 5.0,
                    "cog": (0.01 * rng.normal(size=3)).tolist(),
                    "inertia": _inertia(rng, 0.1),
                }
                for _ in range(m)
            ],
        }
    )


def _pinocchio_acceleration(system, pos, C1, V, phi, phid, phidd):
    model = pinocchio_model(system)
    data = model.createData()
    q = np.concatenate([pos, Rotation.from_matrix(C1).as_quat(), phi])
    v = np.concatenate([V, phid])
    M = pin.crba(model, data, q)
    M = np.triu(M) + np.triu(M, 1).T  # crba fills the upper triangle
    b = pin.rnea(model, data, q, v, np.zeros(model.nv))
    return np.linalg.solve(M[:6, :6], -(b[:6] + M[:6, 6:] @ phidd))


@pytest.mark.parametrize("angles", ["ship", "aircraft", "euler"])
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_accelerations_equal_pinocchio(angles, seed):
    rng = np.random.default_rng(seed)
    s = _random_system(rng, angles)
    asm = assemble(s)
    pos, ang, V = rng.normal(size=3), rng.normal(size=3), rng.normal(size=6)
    phi, phid, phidd = rng.normal(size=4), 80 * rng.normal(size=4), 20 * rng.normal(size=4)
    C1 = orientation(angles, ang)
    ours = screw_equations(asm, pos, C1, V, phi, phid).acceleration(phidd, phid)
    ref = _pinocchio_acceleration(s, pos, C1, V, phi, phid, phidd)
    np.testing.assert_allclose(ours, ref, rtol=1e-11, atol=1e-11 * np.abs(ref).max())


@pytest.mark.parametrize("seed", [1, 2])
def test_compiled_right_hand_side_equals_pinocchio_and_the_numpy_equations(seed):
    """The fused compiled pass (every flywheel programmed) against Pinocchio on the free
    flyer, and against the NumPy equations with what Pinocchio's model lacks: mounts,
    buoyancy and added masses."""
    from asymdyn.carrier.forward import accelerations, programmed_rhs, quat_rate
    from asymdyn.carrier.programme import Programme

    rng = np.random.default_rng(seed)
    s = _random_system(rng, "ship")
    phi, phid, phidd = rng.normal(size=4), 80 * rng.normal(size=4), 20 * rng.normal(size=4)
    pos, V = rng.normal(size=3), rng.normal(size=6)
    quat = Rotation.from_euler("xyz", rng.normal(size=3)).as_quat()
    y = np.concatenate([pos, quat, V])
    asm = assemble(s)
    prog = Programme(s, [lambda t, i=i: (phi[i], phid[i], phidd[i]) for i in range(4)])
    ours = programmed_rhs(asm, prog)(0.0, y)
    ref = _pinocchio_acceleration(s, pos, Rotation.from_quat(quat).as_matrix(), V, phi, phid, phidd)
    np.testing.assert_allclose(ours[7:], ref, rtol=1e-11, atol=1e-11 * np.abs(ref).max())
    wet = s.model_copy(
        update={
            "fluid": carrier_from_dict(
                {
                    "carrier": {"mass": 1, "inertia": np.eye(3).tolist()},
                    "fluid": {"shape": "spheroid", "semi_axes": [2, 1, 1], "center": [0.1, 0, 0]},
                }
            ).fluid,
            "mounts": carrier_from_dict(
                {
                    "carrier": {"mass": 1, "inertia": np.eye(3).tolist()},
                    "mounts": [{"at": [1, 0.5, 0], "k": [1e5, 2e5, 3e5], "c": [10, 20, 30]}],
                }
            ).mounts,
        }
    )
    asm = assemble(wet)
    prog = Programme(wet, [lambda t, i=i: (phi[i], phid[i], phidd[i]) for i in range(4)])
    C1, _, _, _, _, Vd = accelerations(asm, prog, 0.0, y)
    ref = np.concatenate([C1 @ V[:3], quat_rate(quat, V[3:]), Vd])
    np.testing.assert_allclose(programmed_rhs(asm, prog)(0.0, y), ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())


def test_generalized_form_equals_quasi_velocity_form():
    rng = np.random.default_rng(4)
    s = _random_system(rng, "aircraft")
    asm = assemble(s)
    q, qd = rng.normal(size=6), rng.normal(size=6)
    phi, phid, phidd = rng.normal(size=4), 50 * rng.normal(size=4), rng.normal(size=4)
    gf = generalized_form(asm, q, qd, phi, phid)
    eq = gf.equations
    Vd = eq.acceleration(phidd, phid)
    # q'' from V' = A q'' + D q'; then eq. 11 must hold
    qdd = np.linalg.solve(gf.A, Vd - gf.D @ qd)
    lhs = gf.I1 @ qdd + gf.J1 @ qd + eq.I @ phidd + eq.J @ phid
    np.testing.assert_allclose(lhs, eq.F1, rtol=1e-10, atol=1e-10 * np.abs(eq.F1).max())
    # and D is the time derivative of A along the motion
    h = 1e-6
    A1, _ = kinematic_matrices("aircraft", q + h * qd, qd)
    A0, _ = kinematic_matrices("aircraft", q - h * qd, qd)
    np.testing.assert_allclose((A1 - A0) / (2 * h), gf.D, atol=1e-7)


FREE = {
    "angles": "ship",
    "gravity": [0, 0, 0],
    "carrier": {"mass": 400.0, "cog": [0, 0, 0.05], "inertia": [[30, 0, 0], [0, 35, 0], [0, 0, 50]]},
    "flywheels": [
        {
            "at": [0.3, 0, 0.1],
            "axis": [0.2, 0.4],
            "mass": 8.0,
            "cog": [0, 0.004, 0],
            "inertia": [[0.2, 0, 0], [0, 0.11, 0.002], [0, 0.002, 0.1]],
            "spin": {"kind": "free", "torque": 0.0, "rate": 150.0},
        },
        {
            "at": [-0.3, 0.1, 0.1],
            "axis": [1.0, -0.3],
            "mass": 8.0,
            "cog": [0, 0, 0.003],
            "inertia": [[0.2, 0, 0], [0, 0.1, 0], [0, 0, 0.12]],
            "spin": {"kind": "accelerating", "rate": 100.0, "acceleration": 30.0},
        },
    ],
    "initial": {"velocity": [0.1, 0, 0, 0, 0.2, 0.1]},
}


def test_momentum_screw_is_conserved_without_external_forces():
    ds = simulate(carrier_from_dict(FREE), 1.0, 2e-3).dataset
    Z = ds.momentum_E0.values
    assert np.abs(Z - Z[0]).max() <= 1e-8 * np.abs(Z[0]).max()
    assert np.ptp(ds.position.values, axis=0).max() > 1e-3  # it did move


def test_energy_is_conserved_with_free_flywheels():
    doc = {
        **FREE,
        "flywheels": [FREE["flywheels"][0], {**FREE["flywheels"][1], "spin": {"kind": "free", "rate": 90.0}}],
    }
    ds = simulate(carrier_from_dict(doc), 1.0, 2e-3).dataset
    E = ds.kinetic_energy.values
    assert np.abs(E - E[0]).max() <= 1e-10 * E[0]
    Z = ds.momentum_E0.values
    assert np.abs(Z - Z[0]).max() <= 1e-8 * np.abs(Z[0]).max()


def test_static_equilibrium_on_mounts():
    s = carrier_from_dict(
        {
            "carrier": {"mass": 100.0, "cog": [0.0, 0.0, 0.0], "inertia": [[5, 0, 0], [0, 5, 0], [0, 0, 5]]},
            "mounts": [{"at": [x, y, -0.1], "k": [1e4, 1e4, 2.5e4]} for x in (-1, 1) for y in (-1, 1)],
        }
    )
    q = static_equilibrium(assemble(s))
    # no gravity in the file: standard gravity, the vehicle job's too (issue "One house")
    np.testing.assert_allclose(q, [0, 0, -100 * 9.80665 / 1e5, 0, 0, 0], atol=1e-12)
