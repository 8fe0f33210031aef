"""Measured cost of a scene on this machine: a short run as a workflow case runs it.

Used by the workflow's cost projection (``sphflume.analysis.cost``; rule ``cost_timing``):
the scene is run from t = 0 to its (short) end time and to twice that with each thread
count in turn, after a run of a coarse copy that compiles the kernels or loads them from the
cache; the difference of the two runs is the cost of a step once a run is going (see
:func:`measure`). With repeats the thread counts alternate (1, 2, 1, 2, ...) and each keeps
the median of its passes.
"""
from __future__ import annotations

import dataclasses
import statistics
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
    ns_per_interaction (the run's own, ``RunResult``: solver core-ns per ordered pair) and
    pairs (the run's mean ordered fluid pairs within 2h)."""
    start = time.perf_counter()
    job = FlumeRun(path, output, threads=threads, progress=False)
    setup = time.perf_counter() - start
    result = job.run()
    loop = time.perf_counter() - start - setup
    s = job.solver
    steps = s.stats.steps
    return {"threads": threads, "n_fluid": int(s.n), "steps": int(steps),
            "simulated_s": float(s.time), "setup_seconds": setup, "loop_seconds": loop,
            "solver_seconds": float(s.stats.compute_seconds),
            "ns_per_particle_step": 1e9 * loop / (s.n * steps),
            "ns_per_interaction": float(result.ns_per_interaction),
            "pairs": job.mean_neighbour_pairs()}


def measure(scene: Scene, coarse: Scene, threads: list[int], repeats: int = 1,
            log=print) -> dict:
    """The marginal cost of a step of ``scene`` on this machine, per thread count.

    After one run of ``coarse`` (the same scene generated at COMPILE_DX: the compile or cache
    load), ``scene`` is run to its end time T and to 2T, for each entry of ``threads`` in turn,
    ``repeats`` times. The cost per particle-step is the difference of the two runs' loop
    times over the difference of their particle-steps: what a step costs once the run is
    going, without the start (the first steps' allocations and page faults, the first
    records) and the end (the output file), which a 40 s run pays once. Measured on the
    paper's case at 2 threads, fast numerics: 95 steps alone read 397-411 ns per
    particle-step, 378 steps 323 ns, their difference 301 ns. Each thread count keeps the
    median of its passes: a difference of two noisy times is noisier than either (two passes
    on this host gave 196 and 307 ns at 2 threads), so the smallest would be biased low.

    Returns {"runs": [per run: time_run's fields, "pass": repeat index, "length": "T" or
    "2T"], "marginal": [per (repeat, thread count): threads, ns_per_particle_step],
    "ns_per_particle_step": {threads (str): the median marginal cost},
    "ns_per_particle_step_range": {threads (str): [smallest, largest]},
    "whole_run": {threads (str): True where no difference was > 0 (a loaded machine) and the
    figures are the 2T runs' whole cost per particle-step instead: an upper bound}}.
    """
    if not threads or min(threads) < 1:
        raise ValueError(f"threads must be a non-empty list of counts >= 1, got {threads!r}")
    if repeats < 1:
        raise ValueError(f"repeats must be >= 1, got {repeats!r}")
    end = scene.run.end_time
    longer = dataclasses.replace(scene, run=dataclasses.replace(scene.run, end_time=2.0 * end))
    runs, marginal = [], []
    with tempfile.TemporaryDirectory(prefix="sphflume-timing-") as tmp:
        tmp = Path(tmp)
        start = time.perf_counter()
        time_run(write_scene(coarse, tmp / "coarse.yaml"), tmp / "coarse.nc", max(threads))
        log(f"compile or cache-load run (dx = {coarse.numerics.dx:g} m): "
            f"{time.perf_counter() - start:.1f} s")
        paths = {"T": write_scene(scene, tmp / "short.yaml"),
                 "2T": write_scene(longer, tmp / "long.yaml")}
        for rep in range(repeats):
            for k in threads:
                pair = {}
                for length, path in paths.items():
                    run = time_run(path, tmp / f"run{k}_{length}.nc", k)
                    run.update({"pass": rep, "length": length})
                    runs.append(run)
                    pair[length] = run
                short, long_ = pair["T"], pair["2T"]
                extra_steps = long_["steps"] - short["steps"]
                if extra_steps <= 0:
                    raise ValueError(f"the run to {2 * end:g} s took no more steps than the "
                                     f"run to {end:g} s: timing_time too short")
                ns = (1e9 * (long_["loop_seconds"] - short["loop_seconds"])
                      / (short["n_fluid"] * extra_steps))
                log(f"{k} thread(s): {short['n_fluid']} fluid particles; {short['steps']} "
                    f"steps to {short['simulated_s']:g} s in {short['loop_seconds']:.2f} s, "
                    f"{long_['steps']} to {long_['simulated_s']:g} s in "
                    f"{long_['loop_seconds']:.2f} s: {ns:.0f} ns per particle-step"
                    + ("" if ns > 0 else " (not > 0: the machine's noise, dropped)"))
                if ns > 0:
                    marginal.append({"threads": k, "ns_per_particle_step": ns})
    by_threads = {}
    for m in marginal:
        by_threads.setdefault(str(m["threads"]), []).append(m["ns_per_particle_step"])
    whole_run = {}
    for k in sorted(set(threads) - {m["threads"] for m in marginal}):
        # every difference was <= 0 (a loaded machine): the longer runs' whole cost per
        # particle-step instead, start and end included, so an upper bound, and said so
        whole = [r["ns_per_particle_step"] for r in runs
                 if r["threads"] == k and r["length"] == "2T"]
        by_threads[str(k)] = whole
        whole_run[str(k)] = True
        log(f"{k} thread(s): no positive difference of the runs to {end:g} and {2 * end:g} s "
            f"(the machine's noise; a longer timing_time helps): the runs to {2 * end:g} s' "
            f"whole cost instead, {statistics.median(whole):.0f} ns per particle-step (an "
            f"upper bound: start and end included)")
    return {"runs": runs, "marginal": marginal,
            "ns_per_particle_step": {k: statistics.median(v) for k, v in by_threads.items()},
            "ns_per_particle_step_range": {k: [min(v), max(v)] for k, v in by_threads.items()},
            "whole_run": whole_run}
