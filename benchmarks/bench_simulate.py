"""The public ``asymdyn.simulate`` end to end against ``scipy.signal.lsim`` (issue 12).

The damped 9-DOF coach runs 500,000 steps of 1 ms at 30 m/s over two measured profiles
(CSV, 0.25 m spacing, different left and right): asymdyn from the scenario to the
``Response`` (support inputs, exact modal response, deflections, forces, wheel loads,
points, the assessment and the Dataset), against ``lsim`` computing only the 18 states
from inputs interpolated beforehand (its time not counting the interpolation).

Run:  python benchmarks/bench_simulate.py [--steps N]
One run; prints both times, the ratio and the agreement of the wheel loads.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np
import scipy.signal

import asymdyn
from asymdyn import assemble, preset
from asymdyn.vehicle.track.scenario import scenario_from_dict


def write_profiles(folder: Path, length: float) -> None:
    """Two smooth random-looking profiles (sums of sines), 0.25 m spacing."""
    rng = np.random.default_rng(7)
    s = np.arange(-50.0, length + 50.0, 0.25)
    for side in ("left", "right"):
        lam = rng.uniform(3.0, 80.0, 40)
        amp = 2e-4 * (lam / 10.0) ** 1.2
        ph = rng.uniform(0, 2 * np.pi, 40)
        z = (amp[:, None] * np.sin(2 * np.pi * s[None, :] / lam[:, None] + ph[:, None])).sum(axis=0)
        np.savetxt(folder / f"{side}.csv", np.column_stack([s, z]), delimiter=",", header="s,z", comments="")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=500_000)
    args = ap.parse_args()
    dt, speed = 1e-3, 30.0
    duration = (args.steps - 1) * dt
    v = preset("paper-9dof-asymmetric")
    s = assemble(v)
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        write_profiles(folder, speed * duration + 30.0)
        sc = scenario_from_dict(
            {
                "speed": speed,
                "dt": dt,
                "duration": duration,
                "left": {"shape": "file", "path": "left.csv"},
                "right": {"shape": "file", "path": "right.csv"},
            },
            base=folder,
        )
        # one untimed run first: reads the files (cached), compiles the kernel, and touches the
        # memory both tools then use (a fresh VM's first touch of a page costs ~10x a later one)
        asymdyn.simulate(v, sc, outputs="all")
        t0 = time.perf_counter()
        r = asymdyn.simulate(v, sc)  # the default outputs: coordinates, wheel loads, points
        t_ours = time.perf_counter() - t0
        t0 = time.perf_counter()
        full = asymdyn.simulate(v, sc, outputs="all")
        t_all = time.perf_counter() - t0
        t = full.dataset.time.values
        h = full.dataset.h.values

    n = s.n
    Mi = np.linalg.inv(s.M)
    A = np.block([[np.zeros((n, n)), Mi], [-s.K, -s.C @ Mi]])
    B = np.vstack([Mi @ s.B_c, s.B_k - s.C @ Mi @ s.B_c])
    sys = scipy.signal.StateSpace(A, B, np.hstack([np.eye(n), np.zeros((n, n))]), np.zeros((n, B.shape[1])))
    x0 = np.concatenate([np.zeros(n), -s.B_c @ h[0]])
    t0 = time.perf_counter()
    _, y, _ = scipy.signal.lsim(sys, h, t, X0=x0, interp=True)
    t_lsim = time.perf_counter() - t0
    err = np.abs(y - r.dataset.q.values).max() / np.abs(y).max()
    same = np.array_equal(r.dataset.wheel_load.values, full.dataset.wheel_load.values)

    N = len(t)
    print(f"asymdyn.simulate end to end, damped 9-DOF coach, {N:,} steps of 1 ms over two CSV profiles")
    print(f"  asymdyn.simulate, default outputs:    {t_ours:7.3f} s  {N / t_ours:12,.0f} steps/s")
    print(f"    ({', '.join(r.dataset.attrs['outputs'].split())}; {r.dataset.nbytes / 1e6:.0f} MB)")
    print(f"  asymdyn.simulate, outputs='all':      {t_all:7.3f} s  {N / t_all:12,.0f} steps/s")
    print(f"    ({len(full.dataset.data_vars)} variables; {full.dataset.nbytes / 1e6:.0f} MB)")
    print(f"  scipy.signal.lsim, 18 states only:    {t_lsim:7.3f} s  {N / t_lsim:12,.0f} steps/s")
    print(f"  ratio lsim / asymdyn (default outputs): {t_lsim / t_ours:.1f} x   (goal >= 20 x)")
    print(f"  ratio lsim / asymdyn (all outputs):     {t_lsim / t_all:.1f} x")
    print(f"  max |q - q_lsim| / max |q| = {err:.1e}; wheel loads default == all: {same}")


if __name__ == "__main__":
    main()
