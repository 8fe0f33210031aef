"""The paper's case at the paper's resolution, run for a short time: measured cost, projected run.

Issue #7 asks for the paper's case (dx = 3.97 mm, 40 s) to project at <= 5 h on this machine.
The README's projection was made from the still-tank benchmark's ns per particle-step; this
script measures the breakwater itself at that resolution: the scene of a workflow case (paddle
with absorption, gauges, wall probes and force panel at 1 kHz, output file), built and run with
``FlumeRun`` from t = 0 for --time simulated seconds, first once to compile (or load the cache),
then --repeats times. It prints the set-up (scene, particles, solver construction), the steps,
their mean time step, the cost (wall s, ns per particle-step, core-ns per interaction), the
memory (the resident memory after the compile run, and the peak of the measured runs above it
per fluid particle: ``rss.py``), and the projection to --end-time with the mean time step of
the run times --dt-ratio
(the mean time step of a whole run over that of its first --time seconds: the time step shrinks
once the waves reach the wall; ``sphflume`` run summaries give both).

Usage: python benchmarks/bench_paper_case.py [--dx 0.00397] [--d 0.326] [--H 0.12]
       [--time 0.02] [--threads 2] [--numerics default|fast] [--dt-ratio 1.0] [--repeats 2]
       [--sps-x-min X]
With --sps-x-min the SPS turbulence acts only at x >= X (the scene's physics.sps_region; README
"Cost": SPS only at the structure).
"""
from __future__ import annotations

import argparse
import dataclasses
import statistics
import tempfile
import time
from pathlib import Path

import numba
from rss import PeakAbove

from sphflume.flume.timing import COMPILE_DX, time_run
from sphflume.scene import write_scene
from sphflume.scene.breakwater import composite_breakwater
from sphflume.scene.model import OpenBox

#: config/fast.yaml's numerics
FAST = {"integrator": "verlet", "cfl": 0.3, "verlet_euler_every": 10, "pair_precision": "float32"}


def bench_scene(args, dx: float):
    """The benchmarked breakwater at particle spacing ``dx``: no settling, --time long, with
    the chosen numerics and SPS region."""
    scene = composite_breakwater(d=args.d, H=args.H, T=1.3, dx=dx, end_time=args.time,
                                 warn=False)
    physics = {"settle_time": 0.0}
    if args.sps_x_min is not None:
        physics["sps_region"] = OpenBox(x_min=args.sps_x_min)
    scene = dataclasses.replace(scene, physics=dataclasses.replace(scene.physics, **physics))
    if args.numerics == "fast":
        scene = dataclasses.replace(scene, numerics=dataclasses.replace(scene.numerics, **FAST))
    return scene


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.00397)
    ap.add_argument("--d", type=float, default=0.326)
    ap.add_argument("--H", type=float, default=0.12)
    ap.add_argument("--time", type=float, default=0.02, help="simulated seconds per run")
    ap.add_argument("--end-time", type=float, default=40.0, help="run length projected to, s")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--numerics", choices=["default", "fast"], default="fast")
    ap.add_argument("--dt-ratio", type=float, default=1.0,
                    help="mean time step of a whole run over that of its first seconds")
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--sps-x-min", type=float, default=None,
                    help="SPS only at x >= this, m (physics.sps_region; default: everywhere)")
    args = ap.parse_args(argv)
    numba.set_num_threads(args.threads)
    t0 = time.perf_counter()
    scene = bench_scene(args, args.dx)
    scene_s = time.perf_counter() - t0
    with tempfile.TemporaryDirectory() as tmp:
        # compile or load the cache on a coarse copy of the scene (the same kernels and types):
        # a full-size first run would leave its freed arrays in the heap, under the baseline
        path = write_scene(bench_scene(args, COMPILE_DX), Path(tmp) / "coarse.yaml")
        t0 = time.perf_counter()
        time_run(path, Path(tmp) / "warm.nc", args.threads)
        first_wall = time.perf_counter() - t0
        path = write_scene(scene, Path(tmp) / "scene.yaml")
        with PeakAbove() as memory:
            runs = [time_run(path, Path(tmp) / f"r{k}.nc", args.threads)
                    for k in range(args.repeats)]
    n, steps = runs[0]["n_fluid"], runs[0]["steps"]
    pairs = runs[0]["pairs"]
    loop = statistics.median(r["loop_seconds"] for r in runs)
    solver = statistics.median(r["solver_seconds"] for r in runs)
    setup = statistics.median(r["setup_seconds"] for r in runs)
    wall = loop + setup
    mean_dt = runs[0]["simulated_s"] / steps
    ns_ps = 1e9 * loop / (n * steps)
    core_ns = statistics.median(r["ns_per_interaction"] for r in runs)
    steps_total = args.end_time / (mean_dt * args.dt_ratio)
    hours = steps_total * n * ns_ps * 1e-9 / 3600.0
    print(f"breakwater d = {args.d:g} m, H = {args.H:g} m, dx = {args.dx:g} m, numerics "
          f"{args.numerics} ({scene.numerics.integrator}, CFL {scene.numerics.cfl:g}, "
          f"{scene.numerics.pair_precision}), threads {args.threads}"
          + ("" if args.sps_x_min is None else f", SPS only at x >= {args.sps_x_min:g} m"))
    print(f"  scene built in {scene_s:.1f} s; {n} fluid particles, {pairs / n:.1f} neighbours "
          f"each; first run (compile or cache load, at dx = {COMPILE_DX:g} m) {first_wall:.1f} s, set-up of a "
          f"run {setup:.1f} s")
    print(f"  {steps} steps to {args.time:g} s (mean dt {mean_dt:.3e} s); medians of "
          f"{args.repeats}: whole run {wall:.2f} s, its loop {loop:.2f} s, the solver in it "
          f"{solver:.2f} s")
    print(f"  {ns_ps:.0f} ns per particle-step (the loop: solver, paddle, probes, output), "
          f"{core_ns:.1f} core-ns per interaction (solver); memory: {memory.base / 1e6:.0f} MB "
          f"resident after the compile run (interpreter, libraries, kernels), the measured "
          f"runs' peak {memory.per(n):.0f} B per fluid particle above it")
    print(f"  projected to {args.end_time:g} s at dt x {args.dt_ratio:g}: {steps_total:.3g} "
          f"steps, {steps_total * n:.3g} particle-steps, {hours:.1f} h on {args.threads} "
          f"thread(s)")


if __name__ == "__main__":
    main()
