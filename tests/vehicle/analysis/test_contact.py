"""Unilateral contact: lift-off and landing against solve_ivp with event location, for
massless wheels and for wheels that fly as bodies of their own."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from asymdyn import assemble, vehicle_from_dict
from asymdyn.vehicle.analysis.response import simulate
from asymdyn.vehicle.track.scenario import scenario_from_dict

M_PLATE, J_PLATE, K_WHEEL, C_WHEEL = 800.0, 600.0, 1.2e5, 2.0e3
X_WHEELS = np.array([1.0, 0.0, -1.0])


def _plate(wheel_mass: float | None = None):
    """A plate (heave, pitch) on three wheels W0, W1, W2 in a row under its CoG, each on a
    spring and a damper; with ``wheel_mass`` the wheels have that mass."""
    doc = {
        "bodies": {"plate": {"mass": M_PLATE, "Jy": J_PLATE, "dofs": ["w", "phiy"]}},
        "springs": [
            {"upper": "plate", "lower": "ground", "at": [x, 0], "k": K_WHEEL, "wheel": f"W{i}"}
            for i, x in enumerate(X_WHEELS)
        ],
        "dampers": [
            {"upper": "plate", "lower": "ground", "at": [x, 0], "c": C_WHEEL, "wheel": f"W{i}"}
            for i, x in enumerate(X_WHEELS)
        ],
    }
    if wheel_mass is not None:
        doc["wheels"] = [{"name": f"W{i}", "mass": wheel_mass} for i in range(3)]
    return vehicle_from_dict(doc)


def test_unilateral_contact_against_solve_ivp_with_events():
    """A plate (heave, pitch) on three massless wheels in a row; a bump throws its front
    wheel off the road and it lands again while the other two hold. The exact
    regime-switching response against solve_ivp with event location on the same model
    written out by hand (Q0 = m g / 3 on each of three equal springs under the CoG) and
    the same input, linear between the samples: switching times to 1e-9 s, the state
    after landing to 1e-6."""
    m, J, k, c, g, X = M_PLATE, J_PLATE, K_WHEEL, C_WHEEL, 9.80665, X_WHEELS
    v = _plate()
    sc = scenario_from_dict(
        {
            "speed": 15.0,
            "dt": 2.5e-4,
            "duration": 1.2,
            "left": {"shape": "cosine-bump", "start": 3.0, "length": 0.8, "height": 0.07},
        }
    )
    r = simulate(v, sc, contact="unilateral", outputs="all")
    ds, a = r.dataset, r.assessment
    t = ds.time.values
    H = ds.h.values  # (N, 3): the supports in the order of the wheels W0, W1, W2
    assert list(ds.support.values) == ["W0", "W1", "W2"]
    slope = np.diff(H, axis=0) / np.diff(t)[:, None]
    Q0 = m * g / 3

    def inputs(x):
        i = min(int(x / 2.5e-4), len(slope) - 1)
        return np.array([np.interp(x, t, H[:, j]) for j in range(3)]), slope[i]

    def rhs(x, y, on):
        h, hd = inputs(x)
        u, ud = y[0] + X * y[1], y[2] + X * y[3]
        F = np.where(on, Q0 + k * (h - u) + c * (hd - ud), 0.0) - Q0  # a flying wheel's preload is gone
        return [y[2], y[3], F.sum() / m, (X * F).sum() / J]

    def springs(x, y, j):
        return Q0 + k * (inputs(x)[0][j] - (y[0] + X[j] * y[1]))

    y, x0, on, switches = np.zeros(4), 0.0, np.ones(3, bool), []
    while x0 < t[-1] - 1e-12:
        events = []
        for j in range(3):
            ev = lambda x, yy, _on, j=j: springs(x, yy, j)  # noqa: E731  (events get the args too)
            ev.terminal, ev.direction = True, (-1 if on[j] else 1)
            events.append(ev)
        sol = solve_ivp(
            rhs,
            (x0, t[-1]),
            y,
            args=(on.copy(),),
            method="DOP853",
            rtol=1e-12,
            atol=1e-14,
            events=events,
            max_step=2.5e-4,
        )
        if sol.status == 1:
            j = next(i for i, te in enumerate(sol.t_events) if len(te))
            x0, y = float(sol.t_events[j][0]), sol.y_events[j][0]
            switches.append((x0, f"W{j}"))
            on[j] = not on[j]
        else:
            x0, y = t[-1], sol.y[:, -1]
    assert len(switches) >= 2, "the case must lift off and land"
    events_found = sorted([(f.t_off_s, f.wheel) for f in a.flights] + [(f.t_on_s, f.wheel) for f in a.flights])
    assert [w for _, w in events_found] == [w for _, w in switches]
    assert [x for x, _ in events_found] == pytest.approx([x for x, _ in switches], abs=1e-9)
    q_end, qd_end = ds.q.values[-1], ds.qd.values[-1]
    np.testing.assert_allclose(np.concatenate([q_end, qd_end]), y, rtol=1e-6, atol=1e-6 * np.abs(y).max())
    doc = r.to_dict()
    assert doc["contact"] == "unilateral" and doc["valid_until_s"] is None and doc["contact_lost"]
    front = next(w for w in doc["wheels"] if w["name"] == "W0")
    assert front["max_lift_m"] > 0 and len(front["lift_offs"]) >= 1


def test_the_matrix_exponential_route_of_a_free_regime_equals_the_modal_route(asym, monkeypatch):
    """A regime with a free rigid-body motion goes through scipy.signal.lsim (the modes
    cannot carry it); on a restrained system both routes give the same response."""
    import asymdyn.vehicle.analysis.contact as contact

    s = assemble(asym)
    t = np.arange(400) * 1e-3
    rng = np.random.default_rng(1)
    h = np.cumsum(rng.normal(0, 1e-4, (400, len(s.supports))), axis=0)
    hd = np.gradient(h, t, axis=0)
    q0, qd0 = rng.normal(0, 1e-3, s.n), rng.normal(0, 1e-2, s.n)
    modal = contact.regime_response(s, t, h, hd, q0, qd0)
    monkeypatch.setattr(contact, "_singular", lambda system: True)
    expm = contact.regime_response(s, t, h, hd, q0, qd0)
    np.testing.assert_allclose(expm.q, modal.q, rtol=0, atol=1e-9 * np.abs(modal.q).max())
    np.testing.assert_allclose(expm.qd, modal.qd, rtol=0, atol=1e-9 * np.abs(modal.qd).max())


def test_wheels_with_mass_fly_and_land_against_solve_ivp_with_events():
    """The same plate on three wheels of 40 kg each: a wheel leaves the road when its
    whole load (springs, dampers and its own inertia m_w h'') reaches zero, flies as a
    body of its own on its spring and damper, and lands inelastically on the road.
    Against solve_ivp with events on the model written out by hand (a coordinate z per
    flying wheel, its weight and its spring's preload Q0 = m g / 3 + m_w g pulling it
    down): switching times to 1e-9 s, landing speeds to 1e-6 relative, the final state
    to 1e-6; and all three wheels must really fly."""
    m, J, k, c, g, X, mw = M_PLATE, J_PLATE, K_WHEEL, C_WHEEL, 9.80665, X_WHEELS, 40.0
    v = _plate(mw)
    dt = 2.5e-4
    sc = scenario_from_dict(
        {
            "speed": 15.0,
            "dt": dt,
            "duration": 0.6,
            "left": {"shape": "cosine-bump", "start": 3.0, "length": 0.8, "height": 0.03},
        }
    )
    r = simulate(v, sc, contact="unilateral", outputs="all")
    ds, a = r.dataset, r.assessment
    t = ds.time.values
    H, HD, HDD = ds.h.values, ds.hd.values, ds.hdd.values
    slope = np.diff(H, axis=0) / dt
    Q0w = m * g / 3 + mw * g

    def inputs(x):  # the model's input: h linear between samples (its slope drives the state),
        i = min(int(x / dt), len(slope) - 1)  # h' and h'' of the load interpolated linearly

        def lin(A):
            return np.array([np.interp(x, t, A[:, j]) for j in range(3)])

        return lin(H), slope[i], lin(HD), lin(HDD)

    def rhs(x, y, on):
        h, hs, _, _ = inputs(x)
        u, ud = y[0] + X * y[1], y[2] + X * y[3]
        z, zd = y[4:7], y[7:10]
        F = np.where(on, k * (h - u) + c * (hs - ud), k * (z - u) + c * (zd - ud))
        zdd = np.where(on, 0.0, (-Q0w - k * (z - u) - c * (zd - ud)) / mw)
        return [y[2], y[3], F.sum() / m, (X * F).sum() / J, *np.where(on, 0.0, zd), *zdd]

    def measure(x, y, j, on):  # the load while in contact, the gap while flying
        h, _, hd, hdd = inputs(x)
        if on[j]:
            u, ud = y[0] + X[j] * y[1], y[2] + X[j] * y[3]
            return Q0w + k * (h[j] - u) + c * (hd[j] - ud) + mw * hdd[j]
        return y[4 + j] - h[j]

    y, x0, on, switches, landings = np.zeros(10), 0.0, np.ones(3, bool), [], []
    while x0 < t[-1] - 1e-12:
        events = []
        for j in range(3):
            ev = lambda x, yy, _on, j=j: measure(x, yy, j, _on)  # noqa: E731  (events get the args too)
            ev.terminal, ev.direction = True, -1
            events.append(ev)
        sol = solve_ivp(
            rhs, (x0, t[-1]), y, args=(on.copy(),), method="DOP853", rtol=1e-12, atol=1e-14, events=events, max_step=dt
        )
        if sol.status != 1:
            x0, y = t[-1], sol.y[:, -1]
            continue
        j = next(i for i, te in enumerate(sol.t_events) if len(te))
        x0, y = float(sol.t_events[j][0]), sol.y_events[j][0].copy()
        switches.append((x0, f"W{j}"))
        h, _, hd, _ = inputs(x0)
        if on[j]:  # lift-off: the wheel starts where and as fast as the road
            y[4 + j], y[7 + j] = h[j], hd[j]
        else:  # landing: it takes the road's velocity
            landings.append(y[7 + j] - hd[j])
        on[j] = not on[j]
    assert sorted(w for _, w in switches) == ["W0", "W0", "W1", "W1", "W2", "W2"]
    assert len(a.flights) == 3 and all(f.max_lift_m > 5e-3 for f in a.flights)
    found = sorted([(f.t_off_s, f.wheel) for f in a.flights] + [(f.t_on_s, f.wheel) for f in a.flights])
    assert [w for _, w in found] == [w for _, w in switches]
    assert [x for x, _ in found] == pytest.approx([x for x, _ in switches], abs=1e-9)
    assert [f.landing_speed_m_s for f in a.flights] == pytest.approx(landings, rel=1e-6)
    end = np.concatenate([ds.q.values[-1], ds.qd.values[-1]])
    np.testing.assert_allclose(end, y[:4], rtol=1e-6, atol=1e-6 * np.abs(y[:4]).max())
    flying = ds.lift.values.max(axis=0)
    assert flying == pytest.approx([f.max_lift_m for f in a.flights], rel=1e-12)
    assert (ds.wheel_load.values[~(ds.lift.values == 0)] == 0).all()  # no load in the air
    doc = r.to_dict()
    assert doc["flights"][0]["landing_speed_m_s"] == pytest.approx(landings[0], rel=1e-6)


def test_the_batched_search_with_unilateral_contact_against_simulate():
    """The batched search takes the bilateral extremes with loads held at zero or above.
    Against the regime-switching simulation of every variant (bump heights from no
    lift-off to three flights): the same worst dQ/Q0 to 1e-9 (1 for a variant that
    lifts off); and the permissible range is the bilateral one, since dQ/Q0 = 0.6 comes
    before any lift-off."""
    from asymdyn.vehicle.search.asymmetry import ParameterSpace, evaluate, permissible_range

    v = _plate(40.0)

    def bump(height):
        return scenario_from_dict(
            {
                "speed": 15.0,
                "dt": 2.5e-4,
                "duration": 0.6,
                "left": {"shape": "cosine-bump", "start": 3.0, "length": 0.8, "height": height},
                "right": {"shape": "flat"},  # the wheels on the centre line see half the bump
            }
        )

    sc = bump(0.004)  # safe as it stands
    heights = np.array([0.004, 0.008, 0.02, 0.06])
    table = evaluate(ParameterSpace(v, sc, contact="unilateral"), ["left.height"], heights[:, None])
    direct = [simulate(v, bump(float(H)), contact="unilateral").assessment.max_unloading_ratio for H in heights]
    assert min(direct) < 0.6 and max(direct) == pytest.approx(1.0)
    np.testing.assert_allclose(table.worst_ratio, direct, rtol=1e-9, atol=1e-12)
    assert list(table.contact_lost) == [r >= 1.0 - 1e-12 for r in direct]
    ranges = [
        permissible_range(ParameterSpace(v, sc, contact=contact), "left.height", 0.0, 0.06, points=13)
        for contact in ("bilateral", "unilateral")
    ]
    assert ranges[0].permissible == ranges[1].permissible and ranges[0].permissible[1] is not None
    assert ranges[1].to_dict()["contact"] == "unilateral" and "contact" not in ranges[0].to_dict()
