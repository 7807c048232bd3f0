"""Cost as the model grows (issue 25): trains of k coaches, 9 coordinates each.

Each train copies the damped ``paper-9dof-asymmetric`` coach k times (names suffixed
``_1`` ... ``_k``, every X shifted back 26 m per coach, car bodies joined by a 50 MN/m
coupler spring) and runs the built-in ``bump-left`` scenario with one fixed duration
for every train (long enough for the longest to pass the bump), so only the model grows.
From one timed run each (after one untimed warm-up on the single coach), against the
tool a user would otherwise use:

- modes: ``asymdyn.modes(assemble(v))`` (undamped and damped modes, names) against
  ``scipy.linalg.eigh(K, M)`` on the same matrices (undamped eigenpairs only);
- simulate: ``asymdyn.simulate`` end to end (default outputs) against
  ``scipy.signal.lsim`` on the same first-order system (states q, p = M q' - B_c h),
  from inputs computed beforehand, its time not counting them (as bench_simulate.py);
- search: ``evaluate`` of VARIANTS values of coach 1's car-body CoG offset (batched,
  wheel-load extremes of every wheel) against a per-variant loop of assembly and
  ``lsim`` with the wheel-load outputs (as bench_sweep.py), timed on LSIM_VARIANTS
  variants and scaled to VARIANTS.

The table gives each time, the log-log slope ``p`` of time against the number of
coordinates n between successive sizes, and the ratio reference / asymdyn; the end
prints the exponent fitted over the three largest trains.

Run:  python benchmarks/bench_scaling.py [--coaches 1 2 4 8]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import scipy.linalg
import scipy.signal
from bench_sweep import lsim_loop  # the same per-variant loop as the sweep benchmark

import asymdyn
from asymdyn import assemble, preset
from asymdyn.vehicle.model import GROUND, Spring, Vehicle
from asymdyn.vehicle.search.routes import evaluate
from asymdyn.vehicle.search.variants import ParameterSpace
from asymdyn.vehicle.track.inputs import support_inputs
from asymdyn.vehicle.track.scenario import with_extent
from asymdyn.vehicle.track.scenarios import builtin_scenario, fitted_to

GAP = 26.0  # m between coaches
COUPLER = 5e7  # N/m, car body to car body
VARIANTS = 64
LSIM_VARIANTS = 2
PATH = "bodies.body_1.cog.y"


def train(k: int) -> Vehicle:
    """k copies of the coach, names suffixed per coach, X shifted by -GAP per coach."""
    coach = preset("paper-9dof-asymmetric")
    bodies, springs, dampers, wheels, order = [], [], [], [], []
    for c in range(k):
        dx, sfx = -GAP * c, f"_{c + 1}"

        def moved(link, dx=dx, sfx=sfx):
            return link.model_copy(
                update={
                    "name": link.name + sfx,
                    "upper": link.upper + sfx,
                    "lower": link.lower if link.lower == GROUND else link.lower + sfx,
                    "at": (link.at[0] + dx, link.at[1]),
                    "wheel": link.wheel and link.wheel + sfx,
                }
            )

        bodies += [
            b.model_copy(
                update={
                    "name": b.name + sfx,
                    "cog": (b.cog[0] + dx, b.cog[1]),
                    "label": b.readable + sfx,
                    "symbol": None,
                }
            )
            for b in coach.bodies
        ]
        springs += [moved(x) for x in coach.springs]
        dampers += [moved(x) for x in coach.dampers]
        wheels += [w.model_copy(update={"name": w.name + sfx}) for w in coach.wheels]
        order += [body + sfx + "." + dof for body, dof in (q.split(".") for q in coach.coordinates)]
    springs += [
        Spring(name=f"coupler_{c}", upper=f"body_{c + 1}", lower=f"body_{c}", at=(GAP / 2 - GAP * c, 0.0), k=COUPLER)
        for c in range(1, k)
    ]
    return Vehicle(
        name=f"train-{k}", bodies=bodies, springs=springs, dampers=dampers, wheels=wheels, order=tuple(order)
    )


def lsim_reference(s, t, h):
    """scipy.signal.lsim on the first-order system of bench_simulate.py, states only."""
    n = s.n
    Mi = np.linalg.inv(s.M)
    A = np.block([[np.zeros((n, n)), Mi], [-s.K, -s.C @ Mi]])
    B = np.vstack([Mi @ s.B_c, s.B_k - s.C @ Mi @ s.B_c])
    sys = scipy.signal.StateSpace(A, B, np.hstack([np.eye(n), np.zeros((n, n))]), np.zeros((n, B.shape[1])))
    x0 = np.concatenate([np.zeros(n), -s.B_c @ h[0]])
    t0 = time.perf_counter()
    scipy.signal.lsim(sys, h, t, X0=x0, interp=True)
    return time.perf_counter() - t0


def measure(k: int, base, duration: float) -> dict:
    v = train(k)
    sc = fitted_to(base, v).model_copy(update={"duration": duration})
    s = assemble(v)
    row = {"k": k, "n": s.n, "states": 2 * s.n}

    t0 = time.perf_counter()
    asymdyn.modes(assemble(v))
    row["modes"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    scipy.linalg.eigh(s.K, s.M)
    row["modes_ref"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    r = asymdyn.simulate(v, sc)
    row["simulate"] = time.perf_counter() - t0
    row["steps"] = r.dataset.sizes["time"]
    t = r.dataset.time.values
    X = np.array([x.at[0] for x in s.supports])
    h, hd, _ = support_inputs(with_extent(sc, X.min() - 1, sc.speed * t[-1] + X.max() + 1), s.supports, t)
    row["simulate_ref"] = lsim_reference(s, t, h)

    space = ParameterSpace(v, sc)
    values = np.linspace(-0.3, 0.3, VARIANTS)[:, None]
    t0 = time.perf_counter()
    evaluate(space, [PATH], values)
    row["search"] = time.perf_counter() - t0
    top = space.top
    Xs = np.array([x.at[0] for x in top.supports])
    h, hd, _ = support_inputs(with_extent(sc, Xs.min() - 1, sc.speed * t[-1] + Xs.max() + 1), top.supports, t)
    t0 = time.perf_counter()
    lsim_loop(space, values[:LSIM_VARIANTS], t, h, hd, paths=[PATH])
    row["search_ref"] = (time.perf_counter() - t0) * VARIANTS / LSIM_VARIANTS
    return row


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--coaches", type=int, nargs="+", default=[1, 2, 4, 8])
    args = ap.parse_args()
    base = builtin_scenario("bump-left")
    # the longest train's last wheel passes the bump end, plus 1 s
    duration = round((base.left.start + base.left.length + GAP * max(args.coaches)) / base.speed + 1.0, 1)

    one = train(1)  # untimed warm-up: compiled kernels, first touch of the memory
    sc1 = fitted_to(base, one).model_copy(update={"duration": duration})
    asymdyn.simulate(one, sc1)
    evaluate(ParameterSpace(one, sc1), [PATH], np.zeros((4, 1)))

    rows = [measure(k, base, duration) for k in args.coaches]
    measures = ("modes", "simulate", "search")
    print(
        f"Trains of k damped 9-DOF coaches (coupled), bump-left at 120 km/h, {rows[0]['steps']:,} steps of 1 ms,"
        f" search over {VARIANTS} variants of {PATH}"
    )
    print("  t: asymdyn time, s;  p: log-log slope of t against n from the previous size;  x: reference / asymdyn")
    print("  references: modes = scipy.linalg.eigh(K, M); simulate = scipy.signal.lsim (states only);")
    print(f"              search = per-variant assembly + lsim with wheel loads (timed on {LSIM_VARIANTS}, scaled)")
    head = f"{'k':>3} {'n':>4} {'states':>6} |"
    for m in measures:
        head += f" {m + ' t':>11} {'p':>5} {'x':>7} |"
    print(head + f" {'variants/s':>10}")
    for i, r in enumerate(rows):
        line = f"{r['k']:>3} {r['n']:>4} {r['states']:>6} |"
        for m in measures:
            p = np.log(r[m] / rows[i - 1][m]) / np.log(r["n"] / rows[i - 1]["n"]) if i else float("nan")
            ps = f"{p:5.2f}" if i else f"{'-':>5}"
            line += f" {r[m]:11.4f} {ps} {r[m + '_ref'] / r[m]:7.3g} |"
        print(line + f" {VARIANTS / r['search']:10,.0f}")
    last = rows[-3:] if len(rows) >= 3 else rows
    n = np.log([r["n"] for r in last])
    fits = []
    for m in measures:
        fits.append(f"{m} ~ n^{np.polyfit(n, np.log([r[m] for r in last]), 1)[0]:.2f}")
        fits.append(f"{m} reference ~ n^{np.polyfit(n, np.log([r[m + '_ref'] for r in last]), 1)[0]:.2f}")
    print(f"fitted over n = {', '.join(str(r['n']) for r in last)}: " + "; ".join(fits))


if __name__ == "__main__":
    main()
