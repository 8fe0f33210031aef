"""Measured cost of a scene on this machine: a short run as a workflow case runs it.

Used by the workflow's cost projection (``sphflume.analysis.cost``; rule ``cost_timing``):
the scene is run for its (short) end time from t = 0 with each thread count in turn, after a
run of a coarse copy that compiles the kernels or loads them from the cache, so that neither
the compile nor a first run's page faults are in the figures. With repeats the thread counts
alternate (1, 2, 1, 2, ...) and each keeps its fastest run: on a shared machine noise only
adds time, so the minimum is the machine's figure.
"""
from __future__ import annotations

import tempfile
import time
from pathlib import Path

from sphflume.flume.run import FlumeRun
from sphflume.scene.loader import write_scene
from sphflume.scene.model import Scene

#: particle spacing of the compile run (m): the same kernels and types at a few hundred
#: particles
COMPILE_DX = 0.03


def time_run(path: Path, output: Path, threads: int) -> dict:
    """Build and run the scene at ``path`` once (``FlumeRun``, output to ``output``) and return
    threads, n_fluid, steps, simulated_s, setup_seconds, loop_seconds (the run after set-up:
    solver, paddle, probes, output), solver_seconds, ns_per_particle_step (the loop's),
    pairs (mean ordered fluid pairs within 2h over the run's samples) and stages (rate
    evaluations per step)."""
    start = time.perf_counter()
    job = FlumeRun(path, output, threads=threads, progress=False)
    setup = time.perf_counter() - start
    job.run()
    loop = time.perf_counter() - start - setup
    s = job.solver
    steps = s.stats.steps
    pairs = (float(sum(job.pair_samples) / len(job.pair_samples)) if job.pair_samples
             else float(s.neighbour_pairs()))
    return {"threads": threads, "n_fluid": int(s.n), "steps": int(steps),
            "simulated_s": float(s.time), "setup_seconds": setup, "loop_seconds": loop,
            "solver_seconds": float(s.stats.compute_seconds),
            "ns_per_particle_step": 1e9 * loop / (s.n * steps), "pairs": pairs,
            "stages": int(s.stages_per_step)}


def measure(scene: Scene, coarse: Scene, threads: list[int], repeats: int = 1,
            log=print) -> dict:
    """Run ``scene`` ``repeats`` times per entry of ``threads``, the counts alternating (after
    one run of ``coarse``, the same scene generated at COMPILE_DX), and return {"runs": [per
    run: threads, n_fluid, steps, simulated_s, setup_seconds, loop_seconds, solver_seconds,
    ns_per_particle_step], "ns_per_particle_step": {threads: the fastest run's loop wall ns
    per particle-step}}; the loop is the whole run after set-up (solver, paddle, probes,
    output)."""
    if not threads or min(threads) < 1:
        raise ValueError(f"threads must be a non-empty list of counts >= 1, got {threads!r}")
    if repeats < 1:
        raise ValueError(f"repeats must be >= 1, got {repeats!r}")
    runs = []
    with tempfile.TemporaryDirectory(prefix="sphflume-timing-") as tmp:
        tmp = Path(tmp)
        start = time.perf_counter()
        time_run(write_scene(coarse, tmp / "coarse.yaml"), tmp / "coarse.nc", max(threads))
        log(f"compile or cache-load run (dx = {coarse.numerics.dx:g} m): "
            f"{time.perf_counter() - start:.1f} s")
        path = write_scene(scene, tmp / "scene.yaml")
        for k in [k for _ in range(repeats) for k in threads]:
            run = time_run(path, tmp / f"run{k}.nc", k)
            log(f"{k} thread(s): {run['n_fluid']} fluid particles, {run['steps']} steps to "
                f"{run['simulated_s']:g} s, loop {run['loop_seconds']:.1f} s, "
                f"{run['ns_per_particle_step']:.0f} ns per particle-step")
            runs.append(run)
    fastest = {}
    for r in runs:
        key = str(r["threads"])
        fastest[key] = min(fastest.get(key, r["ns_per_particle_step"]), r["ns_per_particle_step"])
    return {"runs": runs, "ns_per_particle_step": fastest}

