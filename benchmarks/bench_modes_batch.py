"""Assembly + natural frequencies of 10,000 variants of the 9-DOF coach, batched,
against a plain per-variant loop over scipy.linalg.eigh; and the symbolic derivation time.

Run:  python benchmarks/bench_modes_batch.py [--variants N]
Prints the figures and their ratios from one run (no assertion: speed is measured here,
never in the test suite).
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import scipy.linalg

from asymdyn import preset
from asymdyn.vehicle.analysis.modal import eigh_generalized, natural_frequencies_batch
from asymdyn.vehicle.assemble import assemble_batch
from asymdyn.vehicle.lagrange import derive
from asymdyn.vehicle.parameters import Layout, Parameters


def variants(vehicle, n: int, seed: int = 0) -> np.ndarray:
    """Random asymmetric variants: every stiffness, mass and inertia +-10 %, CoG offsets, Dxy."""
    p = Parameters.of(vehicle)
    rng = np.random.default_rng(seed)
    batch = np.repeat(p.values[None], n, axis=0)
    for i, path in enumerate(p.paths):
        if path.endswith((".k", ".mass", ".Jx", ".Jy", ".c")):
            batch[:, i] *= rng.uniform(0.9, 1.1, n)
    batch[:, p.index("bodies.body.cog.x")] = rng.uniform(-1.0, 1.0, n)
    batch[:, p.index("bodies.body.cog.y")] = rng.uniform(-0.2, 0.2, n)
    Jx, Jy = batch[:, p.index("bodies.body.Jx")], batch[:, p.index("bodies.body.Jy")]
    batch[:, p.index("bodies.body.Dxy")] = rng.uniform(-0.05, 0.05, n) * np.sqrt(Jx * Jy)
    return batch


def best_of(fn, repeat=3):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--variants", type=int, default=10_000)
    args = ap.parse_args()
    v = preset("paper-9dof-asymmetric")
    batch = variants(v, args.variants)
    layout = Layout.of(v, Parameters.of(v))

    t_batch, w_batch = best_of(lambda: natural_frequencies_batch(v, batch))

    def loop():
        out = np.empty((len(batch), 9))
        for i, row in enumerate(batch):
            m = assemble_batch(v, row, layout)
            out[i] = np.sqrt(scipy.linalg.eigh(m.K[0], m.M[0], eigvals_only=True))
        return out

    t_loop, w_loop = best_of(loop, repeat=1)
    mats = assemble_batch(v, batch, layout)
    t_eig_batch, (w2, _) = best_of(lambda: eigh_generalized(mats.K, mats.M))

    def eig_loop():
        return np.array([scipy.linalg.eigh(K, M, eigvals_only=True) for K, M in zip(mats.K, mats.M)])

    t_eig_loop, _ = best_of(eig_loop, repeat=1)
    err = np.abs(w_batch - w_loop).max() / w_loop.max()
    n = len(batch)
    print(f"9-DOF coach, {n} parameter variants (assembly + natural frequencies)")
    print(f"  batched (asymdyn):              {t_batch:8.3f} s  {n / t_batch:12,.0f} variants/s")
    print(f"  loop, assemble + scipy eigh:    {t_loop:8.3f} s  {n / t_loop:12,.0f} variants/s")
    print(f"  ratio loop / batched:           {t_loop / t_batch:8.1f} x")
    print(
        f"  eigen-solution only: batched {t_eig_batch:.3f} s, scipy.linalg.eigh loop {t_eig_loop:.3f} s, "
        f"ratio {t_eig_loop / t_eig_batch:.1f} x (batched also returns mode shapes)"
    )
    print(f"  max |omega_batched - omega_loop| / max omega = {err:.1e}")
    for notation in ("paper", "paths"):
        t0 = time.perf_counter()
        derive(v, "all", notation=notation)
        print(
            f"symbolic derivation, 9-DOF, every number a symbol ({notation} notation, with dampers): "
            f"{time.perf_counter() - t0:.2f} s"
        )


if __name__ == "__main__":
    main()
