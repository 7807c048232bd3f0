"""1,000 km of ORE B176 (high) track at 180 km/h in bounded memory (issue 12):
``asymdyn.simulate(stream=True)`` over 2e7 steps of 1 ms, end to end (the profiles'
generation included), with its peak memory, against the full histories' size.

Run:  python benchmarks/bench_stream.py [--km 1000]
One run; prints the time, steps per second, the peak resident memory of the process
(ru_maxrss, which includes the interpreter and libraries) and the verdict.
"""

from __future__ import annotations

import argparse
import resource
import time

from asymdyn import preset
from asymdyn.vehicle.analysis.response import simulate
from asymdyn.vehicle.track.scenario import scenario_from_dict


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--km", type=float, default=1000.0)
    args = ap.parse_args()
    v = preset("paper-9dof-asymmetric")
    speed = 50.0  # 180 km/h
    duration = args.km * 1e3 / speed
    doc = {
        "speed": speed,
        "dt": 0.001,
        "duration": duration,
        "left": {"shape": "ore-b176", "level": "high", "seed": 11},
        "output": {"points": [{"body": "body", "at": [0.0, 0.0]}]},
    }
    simulate(v, scenario_from_dict({**doc, "duration": 2.0}), stream=True)  # compiled kernels loaded
    base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    t0 = time.perf_counter()
    r = simulate(v, scenario_from_dict(doc), stream=True)
    wall = time.perf_counter() - t0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    N = r.summary.samples
    full = N * 8 * (len(r.dataset.wheel) + 9 + 1) / 2**20
    print(f"{args.km:g} km of ORE B176 high at 180 km/h, 9-DOF coach, {N:,} steps of 1 ms, streamed")
    print(f"  end to end (profiles generated, run, summary): {wall:7.1f} s   {N / wall:12,.0f} steps/s   (goal >= 5e6)")
    print(f"  peak resident memory: {peak:,.0f} MiB (before the run {base:,.0f} MiB)   (goal < 1,024 MiB)")
    print(f"  the default histories would take {full:,.0f} MiB")
    print(f"  worst dQ/Q0 {r.assessment.max_unloading_ratio:.3f}; {r.assessment.verdict()}")
    print(f"  comfort at the body's centre: {r.comfort[0].to_dict()}")


if __name__ == "__main__":
    main()
