"""The inverse problem against an independent engine: motions made by Pinocchio from a
known flywheel programme, handed to the inverse from a neutral start (the carrier file's
programme is not used, only its rates at t = 0), the programme recovered and run forward."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from asymdyn.carrier.inverse import programmed_rotation
from asymdyn.carrier.model import carrier_from_dict
from asymdyn.carrier.motion import Motion
from asymdyn.carrier.programme import Programme
from asymdyn.rigid.rotation import angles_from_matrix, kinematic_matrices, orientation

pin = pytest.importorskip("pinocchio")
from scipy.spatial.transform import Rotation  # noqa: E402

from tests.carrier.pinocchio_carrier import pinocchio_model  # noqa: E402


def carrier(m: int, kind: str = "constant", seed: int = 5):
    """A 400 kg free-flying carrier (in gravity) with m unbalanced flywheels on random axes."""
    rng = np.random.default_rng(seed)
    fws = []
    for _ in range(m):
        rate = float(rng.choice([-1, 1]) * rng.uniform(60, 120))
        spin = {"kind": "constant", "rate": rate}
        if kind == "accelerating":
            spin = {"kind": "accelerating", "rate": rate, "acceleration": float(rng.uniform(-50, 50))}
        elif kind == "harmonic":
            spin = {
                "kind": "harmonic",
                "amplitude": float(rng.uniform(2, 5)),
                "frequency": float(rng.uniform(3, 8)),
                "phase": float(rng.uniform(0, 6)),
            }
        fws.append(
            {
                "at": rng.uniform(-0.3, 0.3, 3).tolist(),
                "axis": rng.uniform(-1.5, 1.5, 2).tolist(),
                "mass": 8.0,
                "cog": (0.01 * rng.normal(size=3)).tolist(),
                "inertia": [[0.2, 0, 0], [0, 0.11, 0], [0, 0, 0.12]],
                "spin": spin,
            }
        )
    return carrier_from_dict(
        {
            "carrier": {"mass": 400.0, "cog": [0, 0, 0.05], "inertia": [[30, 0, 0], [0, 35, 0], [0, 0, 50]]},
            "flywheels": fws,
        }
    )


class PinocchioMotion:
    """The carrier's motion under its file's programme, integrated with Pinocchio (CRBA +
    RNEA for the free flyer with rheonomic flywheel joints) and dense output; q1, q1',
    q1'' at any time, q1'' from Pinocchio's accelerations at that state."""

    def __init__(self, system, T: float):
        self.system, self.prog = system, Programme(system)
        model = pinocchio_model(system)
        self.model, self.data = model, model.createData()
        init = system.initial
        quat = Rotation.from_matrix(orientation(system.angles, init.angles)).as_quat()
        y0 = np.concatenate([init.position, quat, init.velocity])
        self.sol = solve_ivp(self.rhs, (0, T), y0, method="DOP853", rtol=1e-13, atol=1e-15, dense_output=True)

    def accel(self, t, y):
        phi, phid, phidd = self.prog(t)
        q = np.concatenate([y[:3], y[3:7] / np.linalg.norm(y[3:7]), phi])
        v = np.concatenate([y[7:13], phid])
        M = pin.crba(self.model, self.data, q)
        M = np.triu(M) + np.triu(M, 1).T
        b = pin.rnea(self.model, self.data, q, v, np.zeros(self.model.nv))
        return np.linalg.solve(M[:6, :6], -(b[:6] + M[:6, 6:] @ phidd))

    def rhs(self, t, y):
        x, yq, z, w = y[3:7] / np.linalg.norm(y[3:7])
        C = Rotation.from_quat([x, yq, z, w]).as_matrix()
        om = y[10:13]
        qd = 0.5 * np.array(
            [
                w * om[0] + yq * om[2] - z * om[1],
                w * om[1] + z * om[0] - x * om[2],
                w * om[2] + x * om[1] - yq * om[0],
                -(x * om[0] + yq * om[1] + z * om[2]),
            ]
        )
        return np.concatenate([C @ y[7:10], qd, self.accel(t, y)])

    def q(self, t):
        t = np.atleast_1d(t)
        out = np.zeros((len(t), 3, 6))
        name = self.system.angles
        for k, tk in enumerate(t):
            y = self.sol.sol(tk)
            C = Rotation.from_quat(y[3:7] / np.linalg.norm(y[3:7])).as_matrix()
            Q = np.concatenate([y[:3], angles_from_matrix(name, C)])
            A, _ = kinematic_matrices(name, Q, np.zeros(6))
            Qd = np.linalg.solve(A, y[7:13])
            _, D = kinematic_matrices(name, Q, Qd)
            out[k] = Q, Qd, np.linalg.solve(A, self.accel(tk, y) - D @ Qd)
        return out

    def functions(self):
        cache = {}

        def get(t, i):
            key = np.asarray(t, dtype=float).tobytes()
            if key not in cache:
                cache[key] = self.q(t)
            r = cache[key][:, i]
            return r[0] if np.ndim(t) == 0 else r

        return (lambda t: get(t, 0), lambda t: get(t, 1), lambda t: get(t, 2))


def neutral(system):
    """The carrier file with every programme replaced by its rate at t = 0 as a constant:
    the inverse sees the initial rates, nothing of the programme."""
    rates = Programme(system)(0.0)[1]
    doc = system.model_dump(mode="json")
    for f, r in zip(doc["flywheels"], rates):
        f["spin"] = {"kind": "constant", "rate": float(r)}
    return carrier_from_dict(doc)


@pytest.mark.parametrize(
    "kind, T",
    [("constant", 0.3), ("accelerating", 0.3), pytest.param("harmonic", 0.25, marks=pytest.mark.slow)],
)
def test_six_flywheels_recover_the_programme_pinocchio_made(kind, T):
    s = carrier(6, kind)
    ref = PinocchioMotion(s, T)
    r = programmed_rotation(neutral(s), Motion(duration=T, dt=1e-3), functions=ref.functions())
    true = Programme(s)(r.t)
    assert r.kind == "exact" and r.solved, r.describe()
    np.testing.assert_allclose(r.phi, true[0], rtol=0, atol=1e-6)
    np.testing.assert_allclose(r.phi_rate[0], true[1][0], rtol=0, atol=1e-6)
    assert r.forward_error_position_m < 1e-9 and r.forward_error_angles_rad < 1e-9


@pytest.mark.slow
def test_six_harmonic_flywheels_over_a_whole_second():
    """Harmonic spins (2-5 rad at 3-8 Hz: the rates pass through zero) over 1 s, the
    case that lost the solution at 0.3 s: the march met branch jumps of the discrete
    equations near singular I (caught by the acceleration's continuity) and fast growth
    between windowed solves (the restart interval now adapts). Measured: phi within
    6e-10 rad, the forward re-run within 3e-9 m over the second."""
    s = carrier(6, "harmonic")
    ref = PinocchioMotion(s, 1.0)
    r = programmed_rotation(neutral(s), Motion(duration=1.0, dt=1e-3), functions=ref.functions())
    true = Programme(s)(r.t)
    assert r.solved and r.t[-1] == pytest.approx(1.0), r.describe()
    np.testing.assert_allclose(r.phi, true[0], rtol=0, atol=1e-6)
    np.testing.assert_allclose(r.phi_rate, true[1], rtol=0, atol=1e-4)
    assert r.forward_error_position_m < 1e-8 and r.forward_error_angles_rad < 1e-8


def test_fewer_flywheels_least_squares_recovers_a_reachable_motion():
    """Three flywheels cannot make every motion, but the one they made is reachable: the
    least-squares programme has (almost) no residual and is the one that made it."""
    s = carrier(3, "constant", seed=7)
    ref = PinocchioMotion(s, 0.1)
    r = programmed_rotation(neutral(s), Motion(duration=0.1, dt=1e-3), functions=ref.functions())
    assert r.kind == "least-squares"
    np.testing.assert_allclose(r.phi, Programme(s)(r.t)[0], rtol=0, atol=1e-6)
    assert r.forward_error_position_m < 1e-9
    assert max(r.unreachable_motion()["position_m"]) < 1e-9  # nothing of it out of reach


def test_an_unreachable_motion_is_reported_as_what_the_programme_leaves_out():
    """The same three flywheels asked for the motion with a 1 mm heave at 10 Hz added: no
    programme makes that, the least-squares one leaves a residual and exit 3, and the
    unreachable part is the forward run's deviation -- of the order of the heave added."""
    s = carrier(3, "constant", seed=7)
    ref = PinocchioMotion(s, 0.1)
    q, qd, qdd = ref.functions()
    w = 2 * np.pi * 10.0

    def add(f, k):
        def g(t):
            out = np.array(f(t), dtype=float)
            out[..., 2] += 1e-3 * w**k * np.sin(w * np.asarray(t) + k * np.pi / 2)
            return out

        return g

    r = programmed_rotation(neutral(s), Motion(duration=0.1, dt=1e-3), functions=(add(q, 0), add(qd, 1), add(qdd, 2)))
    assert r.kind == "least-squares" and not r.solved
    assert "cannot make this motion" in r.to_dict()["stopped_because"]
    u = r.unreachable_motion()
    assert 1e-4 < u["position_m"][2] < 1e-2  # of the order of the 1 mm added
    assert "unreachable part of the motion" in r.describe()


def test_more_flywheels_least_effort_reproduces_the_motion_with_less_effort():
    """Eight flywheels leave freedom: the found programme need not be the one that made the
    motion, but it must make the same motion and cost no more effort."""
    s = carrier(8, "constant", seed=8)
    ref = PinocchioMotion(s, 0.1)
    r = programmed_rotation(neutral(s), Motion(duration=0.1, dt=1e-3), functions=ref.functions())
    assert r.kind == "least-effort" and r.solved, r.describe()
    assert r.forward_error_position_m < 1e-9 and r.forward_error_angles_rad < 1e-9
    true_acc = Programme(s)(r.t)[2]
    assert (r.phi_acc**2).sum() <= (true_acc**2).sum() + 1e-9


def test_singularities_of_I_are_located_between_samples_and_passed():
    """On the vibrating table det I changes sign several times in 0.1 s; each reported time
    brackets a sign change of det I along the programme, and the programme is recovered
    through them (its constant rates, to 1e-6 rad/s)."""
    from asymdyn.carrier import load_carrier, load_motion
    from asymdyn.carrier.equations import generalized_form

    system = load_carrier("examples/vibrating_table/table.toml")
    r = programmed_rotation(system, load_motion("examples/vibrating_table/motion.toml"))
    assert r.solved and len(r.singular_times) >= 5
    rates = np.array([120.0, -120.0, 110.0, -110.0, 100.0, -100.0])
    np.testing.assert_allclose(r.phi_rate, np.broadcast_to(rates, r.phi_rate.shape), rtol=0, atol=1e-6)
    from asymdyn.carrier.equations import assemble

    asm = assemble(system)
    for ts in r.singular_times:
        dets = []
        for x in (ts - 2e-6, ts + 2e-6):
            phi = system.spin_angle0 + rates * x  # the constant programme
            I = generalized_form(asm, np.zeros(6), np.zeros(6), phi, rates).equations.I
            dets.append(np.linalg.det(I))
        assert np.sign(dets[0]) != np.sign(dets[1]), ts


def test_a_table_programme_is_recovered(tmp_path):
    """Spin tables (t, phi, rate, acceleration: quintic Hermite) sampled from accelerating
    programmes; the motion Pinocchio makes with them gives those tables back."""
    s = carrier(6, "accelerating", seed=11)
    t = np.arange(0, 0.1 + 1e-9, 1e-3)
    phi, rate, acc = Programme(s)(t)
    doc = s.model_dump(mode="json")
    for k, f in enumerate(doc["flywheels"]):
        rows = np.column_stack([t, phi[:, k] - phi[0, k], rate[:, k], acc[:, k]])
        np.savetxt(tmp_path / f"w{k}.csv", rows, delimiter=",", header="t,phi,rate,acceleration", comments="")
        f["spin"] = {"kind": "table", "path": f"w{k}.csv"}
    tabled = carrier_from_dict(doc, base=tmp_path)
    assert tabled.flywheels[0].spin.kind == "table"
    ref = PinocchioMotion(tabled, 0.1)
    r = programmed_rotation(neutral(tabled), Motion(duration=0.1, dt=1e-3), functions=ref.functions())
    assert r.solved, r.describe()
    np.testing.assert_allclose(r.phi, Programme(tabled)(r.t)[0], rtol=0, atol=1e-6)
    assert r.forward_error_position_m < 1e-9
