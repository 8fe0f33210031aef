"""Predictor-corrector against Verlet measured side by side: two copies of one still tank, one
per integrator, stepped in turn (the order swapped every round), so that the machine's drift
(up to 1.5x within minutes on a shared VM) cancels in each round's ratio.

Prints, per size and thread count, the median ms per step of each integrator, the median
(min, max) of the per-round ratio and the ns per particle-step of each. Both take the same
steps (the time step comes from the same bound); Verlet evaluates the rates once per step.
Usage: python benchmarks/bench_integrators.py [--sizes 10000 40000 160000] [--threads 1 2]
       [--rounds 9] [--steps 8]
"""
from __future__ import annotations

import argparse
import math
import time

import numba
import numpy as np

from sphflume.validation.tanks import still_tank

INTEGRATORS = ("predictor_corrector", "verlet")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[10_000, 40_000, 160_000])
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--rounds", type=int, default=9)
    ap.add_argument("--steps", type=int, default=8, help="steps per timing")
    args = ap.parse_args(argv)
    print(f"{'particles':>10} {'threads':>7} {'ms/step PC':>11} {'ms/step Verlet':>14} "
          f"{'PC/Verlet':>9} {'(min-max)':>11} {'ns/ps PC':>9} {'ns/ps Verlet':>12}")
    for n in args.sizes:
        depth = 0.4
        width = 2.5 * depth
        dx = math.sqrt(width * depth / n)
        solvers = {name: still_tank(width=width, depth=depth, dx=dx, integrator=name)
                   for name in INTEGRATORS}
        for threads in args.threads:
            numba.set_num_threads(threads)
            for solver in solvers.values():  # compile and warm
                solver.run(solver.time + 5 * solver.dt)
            times = {name: [] for name in INTEGRATORS}
            for r in range(args.rounds):
                for name in (INTEGRATORS if r % 2 == 0 else INTEGRATORS[::-1]):
                    solver = solvers[name]
                    t0 = time.perf_counter()
                    for _ in range(args.steps):
                        solver.step()
                    times[name].append((time.perf_counter() - t0) / args.steps)
            pc, verlet = (np.array(times[name]) for name in INTEGRATORS)
            ratio = pc / verlet
            n_fluid = solvers["verlet"].n
            print(f"{n_fluid:10d} {threads:7d} {1e3 * np.median(pc):11.2f} "
                  f"{1e3 * np.median(verlet):14.2f} {np.median(ratio):9.2f} "
                  f"{ratio.min():5.2f}-{ratio.max():<5.2f} {1e9 * np.median(pc) / n_fluid:9.0f} "
                  f"{1e9 * np.median(verlet) / n_fluid:12.0f}")


if __name__ == "__main__":
    main()
