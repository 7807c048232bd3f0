"""Forward simulation of a carrier with 6 unbalanced flywheels: asymdyn's screw equations
against a Pinocchio-based right-hand side (free-flyer + 6 revolute joints, CRBA + RNEA),
both integrated by the same solve_ivp (DOP853, same tolerances) from one run.

Run:  python benchmarks/bench_carrier.py [--duration T]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
import pinocchio as pin
from scipy.integrate import solve_ivp

from asymdyn.carrier.equations import assemble
from asymdyn.carrier.forward import programmed_rhs, quat_rate, quat_to_matrix, simulate
from asymdyn.carrier.model import load_carrier
from asymdyn.carrier.programme import Programme

TABLE = Path(__file__).parents[1] / "examples" / "vibrating_table" / "table.toml"
sys.path.insert(0, str(Path(__file__).parents[1]))  # the tests' Pinocchio model of a carrier
from tests.carrier.pinocchio_carrier import pinocchio_model  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=1.0)
    args = ap.parse_args()
    system = load_carrier(TABLE)
    system = system.model_copy(update={"mounts": ()})  # free flyer: Pinocchio's model has no mounts
    asm = assemble(system)
    prog = Programme(system)
    y0 = np.concatenate([system.initial.position, [0, 0, 0, 1.0], system.initial.velocity])

    rhs_ours = programmed_rhs(asm, prog)  # what simulate integrates when every flywheel is programmed
    rhs_ours(0.0, y0)  # compiled (or loaded from the cache) before the clock starts

    model = pinocchio_model(system)
    data = model.createData()

    def rhs_pin(t, y):
        p = prog(t)
        q = np.concatenate([y[:3], y[3:7] / np.linalg.norm(y[3:7]), p[0]])
        v = np.concatenate([y[7:13], p[1]])
        M = pin.crba(model, data, q)
        b = pin.rnea(model, data, q, v, np.zeros(model.nv))
        Mf = np.triu(M[:6, :6]) + np.triu(M[:6, :6], 1).T
        Vd = np.linalg.solve(Mf, -(b[:6] + M[:6, 6:] @ p[2]))
        return np.concatenate([quat_to_matrix(y[3:7]) @ y[7:10], quat_rate(y[3:7], y[10:13]), Vd])

    res = {}
    for name, f in (("asymdyn screw equations", rhs_ours), ("Pinocchio CRBA + RNEA", rhs_pin)):
        t0 = time.perf_counter()
        sol = solve_ivp(f, (0, args.duration), y0, method="DOP853", rtol=1e-9, atol=1e-12)
        res[name] = (time.perf_counter() - t0, sol.nfev, sol.y[:, -1], len(sol.t))
    (t_a, n_a, y_a, s_a), (t_p, n_p, y_p, s_p) = res.values()
    print(f"carrier + 6 unbalanced flywheels, {args.duration:g} s, DOP853 rtol 1e-9")
    print(
        f"  asymdyn:   {t_a:6.3f} s, {n_a} right-hand sides ({n_a / t_a:8,.0f}/s), {s_a - 1} steps ({(s_a - 1) / t_a:7,.0f} steps/s)"
    )
    print(
        f"  Pinocchio: {t_p:6.3f} s, {n_p} right-hand sides ({n_p / t_p:8,.0f}/s), {s_p - 1} steps ({(s_p - 1) / t_p:7,.0f} steps/s)"
    )
    print(f"  ratio (Pinocchio time / asymdyn time): {t_p / t_a:.2f}   (goal >= 1.5)")
    print(f"  max |state difference| at the end: {np.abs(y_a - y_p).max():.1e}")
    t0 = time.perf_counter()
    simulate(system, args.duration, 1e-3)
    print(f"  asymdyn simulate with outputs every 1 ms: {time.perf_counter() - t0:.3f} s")


if __name__ == "__main__":
    main()
