"""Time response of the damped 9-DOF coach over 500,000 time steps: asymdyn's exact
first-order-hold modal response against scipy.signal.lsim (same state-space model, same
piecewise-linear input) and scipy.integrate.solve_ivp.

Run:  python benchmarks/bench_response.py [--steps N]
One run; prints times, ratios and the accuracy against lsim. solve_ivp is timed on
the first 1 % of the steps (its cost is linear in the number of steps) and scaled.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import scipy.signal
from scipy.integrate import solve_ivp

from asymdyn import assemble, preset
from asymdyn.vehicle.analysis.foh import foh_response
from asymdyn.vehicle.track.inputs import support_inputs
from asymdyn.vehicle.track.scenario import scenario_from_dict, with_extent


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=500_000)
    args = ap.parse_args()
    v = preset("paper-9dof-asymmetric")
    s = assemble(v)
    dt = 1e-3
    t = np.arange(args.steps) * dt
    sc = scenario_from_dict(
        {"speed": 30.0, "dt": dt, "duration": t[-1], "left": {"shape": "ore-b176", "level": "high", "seed": 1}}
    )
    X = np.array([x.at[0] for x in s.supports])
    sc = with_extent(sc, X.min() - 1, 30.0 * t[-1] + X.max() + 1)
    h, hd, _ = support_inputs(sc, s.supports, t)

    foh_response(s, t, h, hd)  # untimed: loads the compiled kernel and touches the memory
    t0 = time.perf_counter()
    r = foh_response(s, t, h, hd)
    t_ours = time.perf_counter() - t0

    # the same state (q, p = M q' - B_c h), input h only, so lsim's first-order hold is exact too
    n = s.n
    Mi = np.linalg.inv(s.M)
    A = np.block([[np.zeros((n, n)), Mi], [-s.K, -s.C @ Mi]])
    B = np.vstack([Mi @ s.B_c, s.B_k - s.C @ Mi @ s.B_c])
    sys = scipy.signal.StateSpace(A, B, np.hstack([np.eye(n), np.zeros((n, n))]), np.zeros((n, B.shape[1])))
    t0 = time.perf_counter()
    x0 = np.concatenate([np.zeros(n), -s.B_c @ h[0]])  # the same initial state: at rest, q' = 0
    _, y, _ = scipy.signal.lsim(sys, h, t, X0=x0, interp=True)
    t_lsim = time.perf_counter() - t0
    err = np.abs(y - r.q).max() / np.abs(y).max()

    m = max(len(t) // 100, 10)
    slope = np.diff(h[:m], axis=0) / dt

    def f(tt, x):
        k = min(int(tt / dt), m - 2)
        return A @ x + B @ (h[k] + (tt - t[k]) * slope[k])

    t0 = time.perf_counter()
    sol = solve_ivp(f, (0, t[m - 1]), x0, t_eval=t[:m], method="DOP853", rtol=1e-10, atol=1e-13, max_step=dt)
    t_ivp = (time.perf_counter() - t0) * (len(t) / m)
    err_ivp = np.abs(sol.y[:n].T - r.q[:m]).max() / np.abs(r.q[:m]).max()

    N = len(t)
    print(f"damped 9-DOF coach, {N:,} time steps of {dt * 1e3:g} ms, {len(s.supports)} support inputs")
    print(f"  asymdyn exact FOH (compiled modal): {t_ours:8.3f} s  {N / t_ours:14,.0f} steps/s")
    print(
        f"  scipy.signal.lsim (FOH):           {t_lsim:8.3f} s  {N / t_lsim:14,.0f} steps/s   ratio {t_lsim / t_ours:6.1f} x"
    )
    print(
        f"  solve_ivp DOP853 (scaled from {m:,}): {t_ivp:8.1f} s  {N / t_ivp:14,.0f} steps/s   ratio {t_ivp / t_ours:6.0f} x"
    )
    print(f"  max |q_asymdyn - q_lsim| / max |q|  = {err:.1e}")
    print(f"  max |q_asymdyn - q_ivp| / max |q| (first {m:,} steps) = {err_ivp:.1e}")


if __name__ == "__main__":
    main()
