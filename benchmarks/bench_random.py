"""Permissible asymmetry at a risk (issue 10): exceedance rates of the unloading level on
random track for many variants of the 9-DOF coach through their response spectra
(batched, a thread per core), against a per-variant Monte Carlo estimate of the same
rate (time simulation over random profiles), from one run.

Run:  python benchmarks/bench_random.py [--variants N] [--mc-seconds T]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from asymdyn import preset
from asymdyn.vehicle.safety.criteria import RandomUnloading
from asymdyn.vehicle.search.asymmetry import ParameterSpace, evaluate, permissible_range
from asymdyn.vehicle.search.monte_carlo import monte_carlo
from asymdyn.vehicle.track.scenario import scenario_from_dict


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--variants", type=int, default=4096)
    ap.add_argument("--mc-seconds", type=float, default=200.0)
    args = ap.parse_args()
    v = preset("paper-9dof-asymmetric")
    sc = scenario_from_dict({"speed": "160 km/h", "dt": 0.001, "left": {"shape": "ore-b176", "level": "high"}})
    space = ParameterSpace(v, sc)
    crit = RandomUnloading(limit=1e-4, level=0.3)  # a level the MC run reaches often enough to count
    vals = np.linspace(-0.3, 0.3, args.variants)[:, None]
    # warm: the compiled and cached paths, and this machine's slow first touch of fresh memory
    evaluate(space, ["bodies.body.cog.y"], vals, criterion=crit)
    runs = []
    for _ in range(2):
        t0 = time.perf_counter()
        evaluate(space, ["bodies.body.cog.y"], vals, criterion=crit)
        runs.append(time.perf_counter() - t0)
    t_spec = min(runs)
    # the same rate for one variant (the file's own) by Monte Carlo: down-crossings counted
    t0 = time.perf_counter()
    mc = monte_carlo(v, sc.model_copy(update={"left": sc.left.model_copy(update={"points_per_wavelength": 32})}),
                     seeds=range(4), duration=args.mc_seconds / 4 + 5.0, limit=0.3)  # fmt: skip
    t_mc = time.perf_counter() - t0
    own = space.top.params.values[space.top.params.index("bodies.body.cog.y")]  # the file's own variant
    base = evaluate(space, ["bodies.body.cog.y"], np.array([[own]]), criterion=crit)
    j = list(mc.names).index(str(base.worst_wheel[0]))
    km = mc.seconds * sc.speed / 1e3
    mc_rate = mc.exceedances[j] / km
    se = np.sqrt(max(mc.exceedances[j], 1)) / km
    print(f"9-DOF coach, ORE B176 high at 160 km/h, {args.variants:,} variants of bodies.body.cog.y")
    print(
        f"  spectral, batched:  {args.variants / t_spec:10,.0f} variants/s   (goal >= 10,000; the two timed runs:"
        f" {', '.join(f'{args.variants / r:,.0f}' for r in runs)})"
    )
    print(
        f"  Monte Carlo, one variant over {km:,.1f} km: {t_mc:6.2f} s -> ratio {t_mc * args.variants / t_spec:,.0f} x"
    )
    print(
        f"  worst wheel {base.worst_wheel[0]}: exceedances of dQ/Q0 = 0.3 per km, spectral {base.worst_ratio[0]:.3g},"
        f" Monte Carlo {mc_rate:.3g} +- {se:.2g} ({mc.exceedances[j]} events)"
    )
    t0 = time.perf_counter()
    r = permissible_range(space, "bodies.body.cog.y", -0.6, 0.6, RandomUnloading(limit=1e-4))
    print(f"  permissible lateral CoG offset at 1e-4 per km (level 0.6): {r.describe().splitlines()[0]}")
    print(f"    ({time.perf_counter() - t0:.2f} s)")


if __name__ == "__main__":
    main()
