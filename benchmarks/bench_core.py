"""Core benchmark: still tank lattices of ~10k, 40k, 160k particles with full physics.

Prints particles, neighbours per particle, steps, wall seconds, particle-steps per second,
ns per particle-step, core-ns per neighbour interaction (ordered fluid pairs within 2h, in each
rate evaluation: two per step with the predictor-corrector, one with Verlet), threads, compile
time (first call, separately), and memory: the resident memory of the interpreter, libraries and
compiled kernels after the first call, and per size the peak resident memory of building and
stepping the tank above it, per particle (``rss.py``; issue #3's target: under 1 KB).
Usage: python benchmarks/bench_core.py [--sizes 10000 40000 160000] [--steps 200] [--threads N]
       [--integrator predictor_corrector|verlet] [--pair-precision float64|float32]
"""
from __future__ import annotations

import argparse
import math
import time

import numba
from rss import PeakAbove, current_bytes

from sphflume.sph.solver import INTEGRATORS, PAIR_PRECISIONS
from sphflume.validation.tanks import still_tank


def tank_for(n_particles: int, depth: float = 0.4, **params):
    """Tank 2.5 x depth wide with about n_particles at dx chosen accordingly; ``params`` are
    SolverParams fields (integrator, pair_precision)."""
    width = 2.5 * depth
    dx = math.sqrt(width * depth / n_particles)
    return still_tank(width=width, depth=depth, dx=dx, **params), dx


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[10_000, 40_000, 160_000])
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--integrator", choices=INTEGRATORS, default="predictor_corrector")
    ap.add_argument("--pair-precision", choices=tuple(PAIR_PRECISIONS), default="float64")
    args = ap.parse_args(argv)
    if args.threads:
        numba.set_num_threads(args.threads)
    threads = numba.get_num_threads()
    t0 = time.perf_counter()
    params = dict(integrator=args.integrator, pair_precision=args.pair_precision)
    small, _ = tank_for(500, **params)
    small.run(small.time + 10 * small.dt)
    compile_s = time.perf_counter() - t0
    del small
    print(f"integrator {args.integrator}, pairs in {args.pair_precision}; threads {threads}; "
          f"first call (compile or cache load) {compile_s:.1f} s; resident memory after it "
          f"{current_bytes() / 1e6:.0f} MB")
    print(f"{'particles':>10} {'dx_mm':>6} {'neigh':>6} {'steps':>6} {'wall_s':>7} "
          f"{'Mps/s':>7} {'ns/ps':>7} {'core-ns/int':>11} {'B/part':>7}")
    for n in args.sizes:
        with PeakAbove() as memory:
            solver, dx = tank_for(n, **params)
            solver.run(solver.time + 5 * solver.dt)  # warm
            pairs = solver.neighbour_pairs()
            steps0 = solver.stats.steps
            t0 = time.perf_counter()
            for _ in range(args.steps):
                solver.step()
            wall = time.perf_counter() - t0
        steps = solver.stats.steps - steps0
        ps = solver.n * steps
        inter = solver.stages_per_step * pairs * steps
        print(f"{solver.n:10d} {dx * 1e3:6.2f} {pairs / solver.n:6.1f} {steps:6d} {wall:7.2f} "
              f"{ps / wall / 1e6:7.2f} {1e9 * wall / ps:7.1f} {1e9 * wall * threads / inter:11.1f} "
              f"{memory.per(solver.n):7.0f}")
        del solver


if __name__ == "__main__":
    main()
