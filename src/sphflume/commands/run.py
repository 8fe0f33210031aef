"""`sphflume run SCENE.yaml -o OUT.nc`: run one scene (see sphflume.flume.run)."""
from __future__ import annotations

import os
import sys
import time
from pathlib import Path


def register(sub) -> None:
    p = sub.add_parser("run", help="run one scene file; writes forces.nc (and snapshots.nc)")
    p.add_argument("scene", type=Path, help="scene YAML (see docs/scene.md)")
    p.add_argument("-o", "--output", type=Path, required=True, help="output netCDF (forces)")
    p.add_argument("--threads", type=int, default=None, help="Numba threads (default: all)")
    p.add_argument("--resume", action="store_true",
                   help="continue from the newest valid checkpoint next to the output "
                        "(written by this scene and code; SIGTERM and Ctrl-C write one)")
    p.add_argument("--quiet", action="store_true", help="no progress line")
    p.set_defaults(func=run)


def runnable_besides_this(samples: int = 3, interval: float = 0.05) -> int:
    """Tasks (processes or threads) running or waiting for a CPU now, other than this process:
    the fourth field of /proc/loadavg, which counts this one too, less one; the least of a few
    samples (a passing command is not a load). 0 where /proc is not there."""
    counts = []
    for k in range(samples):
        try:
            with open("/proc/loadavg") as f:
                counts.append(int(f.read().split()[3].split("/")[0]) - 1)
        except (OSError, IndexError, ValueError):
            return 0
        if k + 1 < samples:
            time.sleep(interval)
    return max(0, min(counts))


def sharing_warning(threads: int, cpus: int, others: int) -> str | None:
    """The warning for a run of ``threads`` threads on ``cpus`` CPUs that ``others`` busy tasks
    share, or None. Numba's OpenMP threads spin while they wait for each other, so a multi-
    thread run that does not get all its CPUs slows down far more than its share: two runs of
    2 threads each on 2 cores did not finish in 6 min where one alone took 18.3 s and two of
    1 thread each 22-23 s (README "One scene by hand")."""
    if threads <= 1 or others <= 0 or threads + others <= cpus:
        return None
    return (f"{others} other task(s) are using the CPUs ({cpus} here) and this run asks for "
            f"{threads} threads: OpenMP threads that wait spin, so a shared multi-thread run "
            f"can be many times slower; give each run --threads so that together they fit the "
            f"CPUs (e.g. --threads {max(1, cpus - others)})")


def run(args) -> int:
    from sphflume.commands import input_error
    from sphflume.scene import SceneError, load_scene

    if args.threads is not None and args.threads < 1:
        print(f"sphflume run: --threads must be >= 1, got {args.threads}", file=sys.stderr)
        return 2
    if not args.scene.is_file():
        print(f"sphflume run: scene file not found: {args.scene}", file=sys.stderr)
        return 2
    try:
        load_scene(args.scene, warn=False)  # every input check before Numba starts
    except SceneError as exc:
        return input_error("sphflume run", exc)
    if args.output.is_dir():  # found only at the final rename otherwise, after the whole run
        print(f"sphflume run: -o {args.output} is a directory; give the output file, e.g. "
              f"-o {args.output / 'forces.nc'}", file=sys.stderr)
        return 2
    try:
        args.output.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        print(f"sphflume run: cannot create the output directory: {exc}", file=sys.stderr)
        return 2
    import numba

    if args.threads is not None and args.threads > numba.config.NUMBA_NUM_THREADS:
        print(f"sphflume run: --threads must be <= {numba.config.NUMBA_NUM_THREADS} "
              f"(NUMBA_NUM_THREADS), got {args.threads}", file=sys.stderr)
        return 2
    from sphflume.flume.run import RunInterrupted, run_scene
    from sphflume.sph.solver import SimulationError

    def log(msg):
        print(f"sphflume run: {msg}", file=sys.stderr, flush=True)

    threads = args.threads if args.threads is not None else numba.config.NUMBA_NUM_THREADS
    if threads > 1:  # a one-thread run (every workflow case) is never warned: no sampling
        cpus = (len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity")
                else os.cpu_count())
        warning = sharing_warning(threads, cpus or 1, runnable_besides_this())
        if warning:
            log(f"warning: {warning}")

    try:
        result = run_scene(args.scene, args.output, threads=args.threads, resume=args.resume,
                           progress=not args.quiet, log=log, handle_signals=True)
    except SceneError as exc:
        return input_error("sphflume run", exc)
    except RunInterrupted as exc:
        import signal

        log(f"{exc}; run the same command with --resume to go on")
        return 128 + int(getattr(signal, exc.reason, signal.SIGTERM))
    except KeyboardInterrupt:  # a second Ctrl-C: out at once, without a checkpoint of this step
        log("interrupted; --resume goes on from the last checkpoint, if the run wrote one")
        return 130
    except SimulationError as exc:
        print(f"sphflume run: simulation failed: {exc}", file=sys.stderr)
        if "failure_file" in exc.diagnostic:
            print(f"sphflume run: diagnostic (last particle state, series so far): "
                  f"{exc.diagnostic['failure_file']}", file=sys.stderr)
        return 3
    log(f"wrote {result.forces_path} ({result.steps} steps, {result.wall_seconds:.1f} s wall, "
        f"{result.ns_per_interaction:.1f} core-ns per interaction, "
        f"{result.escaped} escaped particles)")
    return 0
