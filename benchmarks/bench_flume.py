"""The wave flume's cost against the core's (issue #4: within 15 % of the core benchmark).

The paper's composite breakwater (d = 0.326 m, H = 0.12 m) at --dx with everything a workflow
case has: the paddle with absorption and drift correction, the gauges, the wall pressure probes
and the force panel recorded at 1 kHz, the Shepard region. It runs ``FlumeRun`` from t = 0
(no settling) for --time simulated seconds; the whole loop is timed (solver, paddle, probes,
recording, output file). The reference is the core benchmark's still tank (full physics, no
probes) with about as many fluid particles, timed in the same process over the same number of
steps. Both in core-ns per interaction (ordered fluid pairs within 2h, two stages per step):
medians of --repeats interleaved runs.

Usage: python benchmarks/bench_flume.py [--dx 0.0125] [--time 0.2] [--repeats 3] [--threads 1]
"""
from __future__ import annotations

import argparse
import dataclasses
import statistics
import tempfile
import time
from pathlib import Path

import numba

from sphflume.flume.run import FlumeRun
from sphflume.scene import write_scene
from sphflume.scene.breakwater import composite_breakwater

from bench_core import tank_for


def flume_run(scene_path: Path, out: Path, threads: int):
    """(whole-loop s, solver-only s, ordered pair count, steps) of one FlumeRun."""
    t0 = time.perf_counter()
    job = FlumeRun(scene_path, out, threads=threads, progress=False)
    job.run()
    wall = time.perf_counter() - t0
    s = job.solver
    pairs = job.mean_neighbour_pairs()
    return wall, s.stats.compute_seconds, pairs, s.stats.steps, s.n


def tank_run(n_particles: int, steps: int):
    solver, _ = tank_for(n_particles)
    solver.run(solver.time + 5 * solver.dt)  # warm
    pairs = solver.neighbour_pairs()
    t0 = time.perf_counter()
    for _ in range(steps):
        solver.step()
    return time.perf_counter() - t0, pairs, solver.n


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.0125)
    ap.add_argument("--time", type=float, default=0.2, help="simulated seconds per run")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args(argv)
    numba.set_num_threads(args.threads)
    scene = composite_breakwater(d=0.326, H=0.12, T=1.3, dx=args.dx, end_time=args.time,
                                 warn=False)
    scene = dataclasses.replace(scene, physics=dataclasses.replace(scene.physics, settle_time=0.0))
    with tempfile.TemporaryDirectory() as tmp:
        path = write_scene(scene, Path(tmp) / "scene.yaml")
        flume_run(path, Path(tmp) / "warm.nc", args.threads)  # compile / cache load
        rows = {"flume, whole loop": [], "flume, solver only": [], "still tank (core)": []}
        for k in range(args.repeats):
            wall, solver_s, pairs, steps, n = flume_run(path, Path(tmp) / f"f{k}.nc", args.threads)
            inter = 2.0 * pairs * steps
            rows["flume, whole loop"].append(1e9 * wall * args.threads / inter)
            rows["flume, solver only"].append(1e9 * solver_s * args.threads / inter)
            t_wall, t_pairs, t_n = tank_run(n, steps)
            rows["still tank (core)"].append(1e9 * t_wall * args.threads / (2.0 * t_pairs * steps))
    print(f"breakwater d = 0.326 m, H = 0.12 m, dx = {args.dx:g} m: {n} fluid particles, "
          f"{pairs / n:.1f} neighbours each, {steps} steps ({args.time:g} s) per run; still tank "
          f"{t_n} particles, {t_pairs / t_n:.1f} neighbours; threads {args.threads}; medians of "
          f"{args.repeats}")
    core = statistics.median(rows["still tank (core)"])
    print(f"{'':22s} {'core-ns/int':>11s} {'vs core':>8s}")
    for name, values in rows.items():
        med = statistics.median(values)
        print(f"{name:22s} {med:11.1f} {med / core:8.3f}")


if __name__ == "__main__":
    main()
