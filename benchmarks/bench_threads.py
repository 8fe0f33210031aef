"""Parallel efficiency measured side by side: one solver stepped with 1 and 2 threads in turn.

The machine's speed drifts by up to 1.5x within minutes (a shared VM), so timing one-thread
and two-thread runs in separate processes measures the drift as much as the code. Here the
same still tank is stepped alternately with 1 and 2 Numba threads (the order swapped every
round), and each round's ratio is kept: prints the median ms per step for each thread count,
the median (min, max) of the per-round speed-up and the parallel efficiency (speed-up / 2).
Usage: python benchmarks/bench_threads.py [--sizes 10000 40000 160000] [--rounds 9] [--steps 8]
       [--integrator predictor_corrector|verlet]
"""
from __future__ import annotations

import argparse
import math
import time

import numba
import numpy as np

from sphflume.sph.solver import INTEGRATORS
from sphflume.validation.tanks import still_tank


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[10_000, 40_000, 160_000])
    ap.add_argument("--rounds", type=int, default=9)
    ap.add_argument("--steps", type=int, default=8, help="steps per timing")
    ap.add_argument("--integrator", choices=INTEGRATORS, default="predictor_corrector")
    args = ap.parse_args(argv)
    if numba.config.NUMBA_NUM_THREADS < 2:
        raise SystemExit("needs at least 2 Numba threads (NUMBA_NUM_THREADS)")
    print(f"{'particles':>10} {'ms/step 1t':>11} {'ms/step 2t':>11} {'speed-up':>9} "
          f"{'(min-max)':>11} {'efficiency':>10}")
    for n in args.sizes:
        depth = 0.4
        width = 2.5 * depth
        solver = still_tank(width=width, depth=depth, dx=math.sqrt(width * depth / n),
                            integrator=args.integrator)
        for threads in (1, 2):  # compile and warm both
            numba.set_num_threads(threads)
            solver.run(solver.time + 5 * solver.dt)
        times = {1: [], 2: []}
        for r in range(args.rounds):
            for threads in ((1, 2) if r % 2 == 0 else (2, 1)):
                numba.set_num_threads(threads)
                t0 = time.perf_counter()
                for _ in range(args.steps):
                    solver.step()
                times[threads].append((time.perf_counter() - t0) / args.steps)
        ratio = np.array(times[1]) / np.array(times[2])
        print(f"{solver.n:10d} {1e3 * np.median(times[1]):11.1f} {1e3 * np.median(times[2]):11.1f} "
              f"{np.median(ratio):9.2f} {ratio.min():5.2f}-{ratio.max():<5.2f} "
              f"{np.median(ratio) / 2:10.0%}")


if __name__ == "__main__":
    main()
