"""The carrier's inverse problem on the vibrating table over 1 s: the motion recorded from
the rotors' forward run (with its rates, 0.25 ms rows), the programme found from a neutral
start, its residual and the error of its forward re-run -- timed from one run.

Issue 14's goal: 1 s of motion solved in at most 5 s.

Run:  python benchmarks/bench_inverse.py [--duration T]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

from asymdyn.carrier import load_carrier
from asymdyn.carrier.forward import simulate
from asymdyn.carrier.inverse import programmed_rotation
from asymdyn.carrier.motion import Motion
from asymdyn.rigid.rotation import kinematic_matrices

TABLE = Path(__file__).parents[1] / "examples" / "vibrating_table" / "table.toml"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=1.0)
    args = ap.parse_args()
    system = load_carrier(TABLE)
    ds = simulate(system, args.duration, 2.5e-4, rtol=1e-13, atol=1e-15).dataset
    Q = np.column_stack([ds.position.values, ds.angles.values])
    A, _ = kinematic_matrices(system.angles, Q, np.zeros_like(Q))
    Qd = np.linalg.solve(A, ds.V.values[..., None])[..., 0]
    folder = Path(tempfile.mkdtemp())
    np.savetxt(
        folder / "motion.csv",
        np.column_stack([ds.time.values, Q, Qd]),
        delimiter=",",
        header="t,x,y,z,psi,theta,phi,vx,vy,vz,w1,w2,w3",
        comments="",
        fmt="%.17g",
    )
    motion = Motion(kind="table", path="motion.csv", duration=args.duration, dt=1e-3, base=str(folder))
    t0 = time.perf_counter()
    sol = programmed_rotation(system, motion, verify=False)
    solve = time.perf_counter() - t0
    t0 = time.perf_counter()
    checked = programmed_rotation(system, motion)
    total = time.perf_counter() - t0
    rates = np.array([120.0, -120.0, 110.0, -110.0, 100.0, -100.0])
    print(f"inverse over {args.duration:g} s of the vibrating table ({len(sol.t) - 1} steps of 1 ms, 6 flywheels)")
    print(f"  solve: {solve:.2f} s ({'within' if solve <= 5 * args.duration else 'over'} the goal of 5 s per s)")
    print(f"  solve + forward re-run: {total:.2f} s")
    print(
        f"  relative residual at the collocation points {sol.stage_residual:.2e}, at the samples "
        f"{sol.relative_residual.max():.2e}; solved: {sol.solved}"
    )
    print(f"  rates against the true 120/-120/110/-110/100/-100: {np.abs(sol.phi_rate - rates).max():.2e} rad/s")
    print(
        f"  forward re-run: position {checked.forward_error_position_m:.2e} m, "
        f"angles {checked.forward_error_angles_rad:.2e} rad; det I changes sign {len(sol.singular_times)} times"
    )


if __name__ == "__main__":
    main()
