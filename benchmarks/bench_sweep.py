"""Bump-response sweep of the damped 9-DOF coach (4 s at 1 ms, 4001 samples per variant):
variants per second batched in one process, on a local 2-worker Dask cluster, and a
per-variant scipy.signal.lsim loop on the same inputs, with the ratio, from one run.

Run:  python benchmarks/bench_sweep.py [--variants N]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import scipy.signal

from asymdyn import preset
from asymdyn.vehicle.analysis.batch import Topology
from asymdyn.vehicle.search.asymmetry import ParameterSpace, map_grid
from asymdyn.vehicle.search.sweep import run_sweep
from asymdyn.vehicle.track.inputs import support_inputs
from asymdyn.vehicle.track.scenario import with_extent
from asymdyn.vehicle.track.scenarios import builtin_scenario

PATHS = ["bodies.body.cog.y", "secondary.lr_ratio"]


def lsim_loop(space, values, t, h, hd, paths=PATHS):
    """The obvious alternative: one state-space model and one lsim call per variant, the same
    model (state q, p = M q' - B_c h; inputs h and h') and the same first-order hold;
    `values` are those of `paths` (bench_scaling.py reuses it)."""
    from asymdyn.vehicle.assemble import assemble_batch

    top = space.top
    vv = space.vehicle_values(paths, values)
    out = np.empty((len(values), len(top.wheels)))
    for b in range(len(values)):
        m = assemble_batch(space.vehicle, vv[b], top.layout)
        M, C, K = m.M[0], m.C[0], m.K[0]
        A_s, k, A_d, c = m.spring_rows[0], m.k[0], m.damper_rows[0], m.c[0]
        Bk, Bc = A_s.T @ (k[:, None] * top.S), A_d.T @ (c[:, None] * top.Sd)
        n, ns = len(M), Bk.shape[1]
        Mi = np.linalg.inv(M)
        A = np.block([[np.zeros((n, n)), Mi], [-K, -C @ Mi]])
        B = np.hstack([np.vstack([Mi @ Bc, Bk - C @ Mi @ Bc]), np.zeros((2 * n, ns))])
        Gk, Gc = top.Ws * k, top.Wd * c
        Cm = np.hstack([-Gk @ A_s, -Gc @ A_d @ Mi])
        Dm = np.hstack([Gk @ top.S - Gc @ A_d @ Mi @ Bc, Gc @ top.Sd])
        sys = scipy.signal.StateSpace(A, B, Cm, Dm)
        x0 = np.concatenate([np.zeros(n), -Bc @ h[0]])  # at rest in the static equilibrium
        _, y, _ = scipy.signal.lsim(sys, np.hstack([h, hd]), t, X0=x0)
        out[b] = y.min(axis=0)
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--variants", type=int, default=2025)
    args = ap.parse_args()
    sc = builtin_scenario("bump-left").model_copy(update={"duration": 4.0})
    v = preset("paper-9dof-asymmetric")
    space = ParameterSpace(v, sc)
    g = int(round(np.sqrt(args.variants)))
    values = map_grid((-0.4, 0.4), (0.5, 2.0), g)
    N = len(values)

    run_sweep(space, PATHS, values[:64], progress=False)  # loads the compiled kernels, touches the memory
    t0 = time.perf_counter()
    serial = run_sweep(space, PATHS, values, progress=False)  # one process, a thread per core
    t_serial = time.perf_counter() - t0

    from distributed import LocalCluster

    t0 = time.perf_counter()
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    t_start = time.perf_counter() - t0
    address = cluster.scheduler_address
    run_sweep(space, PATHS, values[:64], scheduler=address, progress=False)  # warm the workers
    t0 = time.perf_counter()
    dask = run_sweep(space, PATHS, values, scheduler=address, progress=False)
    t_dask = time.perf_counter() - t0
    cluster.close()
    same = np.array_equal(serial.worst_ratio, dask.worst_ratio)

    m = 20
    top = Topology(v)
    t = np.arange(int(round(4.0 / sc.dt)) + 1) * sc.dt
    X = np.array([s.at[0] for s in top.supports])
    h, hd, _ = support_inputs(with_extent(sc, X.min() - 1, sc.speed * t[-1] + X.max() + 1), top.supports, t)
    t0 = time.perf_counter()
    mins = lsim_loop(space, values[:m], t, h, hd)
    t_lsim = (time.perf_counter() - t0) / m
    from asymdyn.vehicle.analysis.batch import wheel_load_extremes

    ex = wheel_load_extremes(top, space.vehicle_values(PATHS, values[:m]), h[None], hd[None], sc.dt)
    dyn = ex.min_load - ex.static_load
    err = np.abs(mins - dyn).max() / np.abs(dyn).max()
    print(f"9-DOF damped coach, bump at 120 km/h, {len(t)} samples per variant, {N} variants")
    print(f"  asymdyn batched, 1 process:        {N / t_serial:10,.0f} variants/s   (goal >= 3,000 on 2 cores)")
    print(
        f"  asymdyn, Dask 2 workers (steady):  {N / t_dask:10,.0f} variants/s   (cluster start {t_start:.1f} s,"
        f" identical results: {same})"
    )
    print(f"  per-variant scipy.signal.lsim:     {1 / t_lsim:10,.0f} variants/s")
    print(
        f"  ratio batched / lsim loop: 1 process {t_lsim * N / t_serial:.0f} x, 2 workers {t_lsim * N / t_dask:.0f} x"
    )
    print(f"  max |dQmin_asymdyn - dQmin_lsim| / max |dQmin| over {m} variants = {err:.1e}")


if __name__ == "__main__":
    main()
