"""Cost of each physics term on the breakwater scene (issue #8: a term that is off costs nothing).

The paper's composite breakwater (d = 0.326 m, H = 0.12 m) at --dx, started from the settled
still-water lattice; each variant turns one term off (SPS, density diffusion, artificial
viscosity, kernel gradient correction, Shepard filter, pressure-consistent walls) or changes
it (the renormalised density diffusion, SPS limited to the structure's end); the solver
alone (no paddle motion, probes or output). The variants are timed in turn,
--repeats times each (interleaved, so that a change of machine load hits them alike), over
--steps steps from the same state; reported: median ms per step and the median (and range)
of each round's ratio to the same round's full model.
Usage: python benchmarks/bench_terms.py [--dx 0.0125] [--steps 100] [--repeats 3] [--threads 1]
"""
from __future__ import annotations

import argparse
import copy
import dataclasses
import statistics
import time

import numba

from sphflume.flume.build import build_solver
from sphflume.scene.breakwater import composite_breakwater
from sphflume.scene.model import OpenBox

VARIANTS = {
    "full": {},
    "no_sps": {"sps": False},
    # SPS only from 0.22 m seaward of the mound's toe (3.62 m) to the wall (physics.sps_region)
    "sps_from_x_3.4": {"sps_region": OpenBox(x_min=3.4)},
    "no_density_diffusion": {"density_diffusion": 0.0},
    "renormalized_diffusion": {"density_diffusion_form": "renormalized"},
    "no_artificial_viscosity": {"artificial_alpha": 0.0},
    "no_kernel_correction": {"kernel_correction": False},
    "no_shepard": {"shepard_every": 0},
    "classic_walls": {"wall_model": "monaghan_kos"},
}


def solver_for(scene, physics: dict, threads: int):
    variant = dataclasses.replace(scene, physics=dataclasses.replace(scene.physics, **physics))
    solver, _ = build_solver(variant, threads=threads)
    return solver


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.0125)
    ap.add_argument("--steps", type=int, default=100)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--pair-precision", choices=("float64", "float32"), default="float64")
    args = ap.parse_args(argv)
    numba.set_num_threads(args.threads)
    scene = composite_breakwater(d=0.326, H=0.12, T=1.3, dx=args.dx, end_time=10.0, warn=False,
                                 numerics={"pair_precision": args.pair_precision})
    solvers = {}
    for name, physics in VARIANTS.items():
        s = solver_for(scene, physics, args.threads)
        s.run(s.time + 20 * s.dt)  # compile / warm
        solvers[name] = s
    states = {name: copy.deepcopy(s) for name, s in solvers.items()}
    times = {name: [] for name in VARIANTS}
    for _ in range(args.repeats):
        for name in VARIANTS:
            s = copy.deepcopy(states[name])
            t0 = time.perf_counter()
            for _ in range(args.steps):
                s.step()
            times[name].append((time.perf_counter() - t0) / args.steps)
    n = solvers["full"].n
    print(f"breakwater d = 0.326 m, dx = {args.dx:g} m: {n} fluid particles, "
          f"{solvers['full'].walls.size} wall particles; threads {args.threads}; "
          f"{args.steps} steps x {args.repeats}; pair precision {args.pair_precision}")
    # each round's ratio to the same round's full model: the machine's drift cancels
    print(f"{'variant':26s} {'ms/step':>8s} {'vs full':>8s}  {'round ratios (range)':>20s}")
    for name in VARIANTS:
        med = statistics.median(times[name])
        ratios = [t / f for t, f in zip(times[name], times["full"])]
        print(f"{name:26s} {1e3 * med:8.2f} {statistics.median(ratios):8.3f}  "
              f"{min(ratios):9.3f}-{max(ratios):.3f}")


if __name__ == "__main__":
    main()
