"""Monte Carlo over random-profile seeds: the independent route to the random-track
statistics of :mod:`asymdyn.vehicle.analysis.spectral` -- one full time simulation per
seed, serially or one seed a Dask task, the figures averaged with their standard errors."""

from __future__ import annotations

import numpy as np

from asymdyn.defaults import MONTE_CARLO_SETTLE_S
from asymdyn.parallel import dask_session
from asymdyn.vehicle.analysis.spectral import QUANTILE, MonteCarloEstimate, check_random
from asymdyn.vehicle.safety.criteria import get_criterion


def monte_carlo(
    vehicle,
    scenario,
    seeds,
    duration: float,
    settle: float = MONTE_CARLO_SETTLE_S,
    limit: float | None = None,
    reference: str | None = None,
    unsprung: bool = True,
    workers: int | None = None,
    scheduler: str | None = None,
) -> MonteCarloEstimate:
    """Wheel-load statistics from time simulations over random-profile seeds, the
    independent route to :func:`wheel_load_statistics`.

    Each seed draws both rails anew (the same spectra, on at least 32 points per shortest
    wavelength); the first `settle` seconds of each run (the start from rest) are left out; sigma and the mean up-crossings are
    taken about each wheel's static load. The seeds run one after another, or on Dask
    (`workers` local processes, or a `scheduler`'s cluster), one seed a task.

    Parameters
    ----------
    vehicle : Vehicle
    scenario : Scenario
        Random profiles; their seeds are replaced.
    seeds : sequence of int
    duration : float
        s per seed.
    settle : float
        s left out at the start of each run.
    limit, reference, unsprung
        As :func:`wheel_load_statistics`.
    workers : int, optional
    scheduler : str, optional

    Returns
    -------
    MonteCarloEstimate
    """
    check_random(scenario)
    seeds = [int(s) for s in seeds]  # a generator would be spent by the first use
    crit = get_criterion("unloading", limit=limit, reference=reference)
    args = (vehicle, scenario, duration, settle, crit.limit, crit.reference, unsprung)
    if workers or scheduler:
        with dask_session(workers, scheduler) as client:
            runs = client.gather(client.map(seed_figures, seeds, *[[a] * len(seeds) for a in args]))
    else:
        runs = [seed_figures(seed, *args) for seed in seeds]
    seconds = sum(r["seconds"] for r in runs)
    n = sum(r["samples"] for r in runs)
    return MonteCarloEstimate(
        runs[0]["names"],
        np.sqrt(sum(r["sum_sq"] for r in runs) / n),
        sum(r["ups"] for r in runs) / seconds,
        np.quantile(np.concatenate([r["loads"] for r in runs]), QUANTILE, axis=0),
        np.asarray(sum(r["exceedances"] for r in runs)),
        float(seconds),
    )


def seed_figures(seed, vehicle, scenario, duration, settle, limit, reference, unsprung) -> dict:
    """One seed's run for :func:`monte_carlo` (top level: a Dask task).

    Parameters
    ----------
    seed : int
    vehicle, scenario, duration, settle, limit, reference, unsprung
        As :func:`monte_carlo`.

    Returns
    -------
    dict
        ``names, sum_sq, samples, ups, exceedances, seconds, loads``.
    """
    from asymdyn.vehicle.analysis.response import simulate

    # at least 32 points per shortest wavelength: on fewer, the profile's linear
    # interpolation between them takes a bias of its own off sigma (1.7 % at 8)
    fine = {"seed": int(seed), "points_per_wavelength": max(32, scenario.left.points_per_wavelength)}
    sc = scenario.model_copy(
        update={
            "duration": duration,
            "left": scenario.left.model_copy(update=fine),
            "right": scenario.right.model_copy(update=fine),
        }
    )
    r = simulate(vehicle, sc, outputs=["wheel_load"], limit=limit, reference=reference, unsprung=unsprung)
    ds = r.dataset
    Q = ds.wheel_load.values[int(round(settle / sc.dt)) :]
    x = Q - ds.static_wheel_load.values
    level = np.array([(1 - limit) * w.reference_load_n for w in r.assessment.wheels])
    return {
        "names": tuple(str(w) for w in ds.wheel.values),
        "sum_sq": (x**2).sum(axis=0),
        "samples": len(x),
        "ups": ((x[:-1] < 0) & (x[1:] >= 0)).sum(axis=0),
        "exceedances": ((Q[:-1] >= level) & (Q[1:] < level)).sum(axis=0),
        "seconds": (len(Q) - 1) * sc.dt,
        "loads": Q,
    }
