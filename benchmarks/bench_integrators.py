"""Two solver variants measured side by side: two copies of one still tank, one per variant,
stepped in turn (the order swapped every round), so that the machine's drift (up to 1.5x
within minutes on a shared VM) cancels in each round's ratio.

--compare integrator (default): predictor-corrector against Verlet (the same steps; Verlet
evaluates the rates once per step). --compare precision: the pair loop in float64 against
float32 (both with --integrator, default Verlet).
Prints, per size and thread count, the median ms per step of each variant, the median
(min, max) of the per-round ratio (first / second) and the ns per particle-step of each.
Usage: python benchmarks/bench_integrators.py [--compare integrator|precision]
       [--sizes 10000 40000 160000] [--threads 1 2] [--rounds 9] [--steps 8]
"""
from __future__ import annotations

import argparse
import math
import time

import numba
import numpy as np

from sphflume.validation.tanks import still_tank

#: the two variants compared: (label, still_tank keyword arguments)
VARIANTS = {
    "integrator": (("PC", {"integrator": "predictor_corrector"}),
                   ("Verlet", {"integrator": "verlet"})),
    "precision": (("float64", {"pair_precision": "float64"}),
                  ("float32", {"pair_precision": "float32"})),
}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[10_000, 40_000, 160_000])
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--rounds", type=int, default=9)
    ap.add_argument("--steps", type=int, default=8, help="steps per timing")
    ap.add_argument("--compare", choices=tuple(VARIANTS), default="integrator")
    ap.add_argument("--integrator", default="verlet", help="with --compare precision")
    args = ap.parse_args(argv)
    (first, first_kw), (second, second_kw) = VARIANTS[args.compare]
    if args.compare == "precision":
        first_kw = dict(first_kw, integrator=args.integrator)
        second_kw = dict(second_kw, integrator=args.integrator)
    names = (first, second)
    print(f"{'particles':>10} {'threads':>7} {'ms/step ' + first:>16} {'ms/step ' + second:>16} "
          f"{first + '/' + second:>15} {'(min-max)':>11} {'ns/ps ' + first:>13} "
          f"{'ns/ps ' + second:>13}")
    for n in args.sizes:
        depth = 0.4
        width = 2.5 * depth
        dx = math.sqrt(width * depth / n)
        solvers = {name: still_tank(width=width, depth=depth, dx=dx, **kw)
                   for name, kw in ((first, first_kw), (second, second_kw))}
        for threads in args.threads:
            numba.set_num_threads(threads)
            for solver in solvers.values():  # compile and warm
                solver.run(solver.time + 5 * solver.dt)
            times = {name: [] for name in names}
            for r in range(args.rounds):
                for name in (names if r % 2 == 0 else names[::-1]):
                    solver = solvers[name]
                    t0 = time.perf_counter()
                    for _ in range(args.steps):
                        solver.step()
                    times[name].append((time.perf_counter() - t0) / args.steps)
            one, two = (np.array(times[name]) for name in names)
            ratio = one / two
            n_fluid = solvers[second].n
            print(f"{n_fluid:10d} {threads:7d} {1e3 * np.median(one):16.2f} "
                  f"{1e3 * np.median(two):16.2f} {np.median(ratio):15.2f} "
                  f"{ratio.min():5.2f}-{ratio.max():<5.2f} {1e9 * np.median(one) / n_fluid:13.0f} "
                  f"{1e9 * np.median(two) / n_fluid:13.0f}")


if __name__ == "__main__":
    main()
