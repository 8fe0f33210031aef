"""The run loop: solver + paddle + probes + recorders + checkpoints + progress.

One call of :func:`run_scene` turns a scene file into ``forces.nc`` (series) and, when the
scene asks for snapshots, ``snapshots.nc`` plus VTK files. Outputs are written atomically at
the end (a killed run never leaves a file that looks complete); with a checkpoint interval the
state is saved every K simulated seconds next to the output and ``resume=True`` continues from
the newest valid checkpoint with the same force series as an uninterrupted run (bitwise: the
solver's loops are per-particle gathers, so results do not depend on the thread count either).
"""
from __future__ import annotations

import math
import sys
import time as _time
import weakref
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np
import xarray as xr

from sphflume import __version__
from sphflume.flume.build import PADDLE_GROUP, build_solver
from sphflume.io import (SeriesRecorder, SnapshotRecorder, load_latest_checkpoint,
                         remove_stale_temporaries, save_checkpoint, write_series)
from sphflume.probes import Probes
from sphflume.probes.measure import flume_level
from sphflume.provenance import git_revision, physics_hash
from sphflume.scene import load_scene
from sphflume.scene.loader import dump_scene, scene_to_dict
from sphflume.sph.solver import ESCAPE_KINDS, SimulationError, particles_text
from sphflume.waves.paddle import ABSORPTION_GAUGE_DX

#: solver arrays saved in a checkpoint (current, cell-sorted order)
_STATE_ARRAYS = ("x", "z", "u", "w", "rho", "mass", "tau_xx", "tau_xz", "tau_zz",
                 "diffusion_gradient_x", "diffusion_gradient_z", "u_previous", "w_previous",
                 "rho_previous", "particle_id", "active")
#: how often (steps) the neighbour count is sampled for the cost figures
_PAIR_SAMPLE_EVERY = 200


@dataclass
class RunResult:
    forces_path: Path
    snapshots_path: Path | None
    steps: int
    wall_seconds: float
    ns_per_interaction: float
    ns_per_particle_step: float
    escaped: int


class RunInterrupted(Exception):
    """The run stopped at a step boundary because it was asked to (``FlumeRun.stop_requested``,
    set by a signal handler of :func:`run_scene`): its state is in a checkpoint next to the
    output, from which ``resume`` goes on with the series an uninterrupted run would write."""

    def __init__(self, reason: str, time: float, step: int, checkpoint_dir: Path):
        self.reason, self.time, self.step, self.checkpoint_dir = reason, time, step, checkpoint_dir
        super().__init__(f"stopped by {reason} at t = {time:.6g} s (step {step}); the state is "
                         f"saved in {checkpoint_dir}")


class Progress:
    """Progress to stderr: a live line on a terminal, a log line every `every` s otherwise."""

    def __init__(self, end_time: float, every: float = 30.0, stream=None):
        self.end_time = end_time
        self.stream = stream or sys.stderr
        self.tty = self.stream.isatty()
        self.every = 1.0 if self.tty else every
        self.t0 = _time.perf_counter()
        self.last = -math.inf
        self.t_sim0 = None

    def update(self, solver, force: bool = False):
        now = _time.perf_counter()
        if not force and now - self.last < self.every:
            return
        self.last = now
        if self.t_sim0 is None:
            self.t_sim0 = solver.time
        done = solver.time - self.t_sim0
        rate = done / max(now - self.t0, 1e-9)
        eta = (self.end_time - solver.time) / rate if rate > 0 else math.inf
        line = (f"t = {solver.time:8.4f} / {self.end_time:g} s  step {solver.step_count:8d}  "
                f"dt = {solver.dt:.2e} s  particles {solver.n_active}"
                f"{f' (+{solver.escaped_total} escaped)' if solver.escaped_total else ''}  "
                f"ETA {_fmt_seconds(eta)}")
        if self.tty:
            self.stream.write("\r" + line)
            if force:
                self.stream.write("\n")
        else:
            self.stream.write(line + "\n")
        self.stream.flush()


def _fmt_seconds(s: float) -> str:
    if not math.isfinite(s):
        return "?"
    s = int(s)
    return f"{s // 3600:d}:{s % 3600 // 60:02d}:{s % 60:02d}"


class FlumeRun:
    """State of one scene run; see :func:`run_scene`."""

    def __init__(self, scene_path, output, threads=None, progress=True, log=None):
        self.scene_path = Path(scene_path)
        self.scene = load_scene(self.scene_path)
        self.output = Path(output)
        self.snapshots_path = self.output.with_name(self.output.stem + "_snapshots.nc") \
            if self.output.name != "forces.nc" else self.output.with_name("snapshots.nc")
        self.checkpoint_dir = self.output.with_name(self.output.name + ".checkpoint")
        self.solver, self.paddle = build_solver(self.scene, threads=threads)
        self.probes = Probes(self.scene, self.solver)
        run = self.scene.run
        self.recorder = SeriesRecorder(
            run.force_rate, panels=self.probes.panel_names,
            hydrostatic_force=self.probes.hydrostatic_force,
            probe_x=self.probes.probe_x, probe_z=self.probes.probe_z,
            probe_panel=self.probes.probe_panel, probe_name=self.probes.probe_name,
            gauges=[g.name for g in self.scene.gauges], gauge_x=self.probes.gauge_x,
            blocks=self.probes.block_names, block_coords=self.probes.block_coords,
            block_hydrostatic_force=self.probes.block_hydrostatic_force,
            series=self._series_names())
        # refinement (docs/refinement.md): k daughters per particle at the split time; the
        # snapshot particle dimension has room for them (mother i before: i k, daughter a: i k + a)
        self.refinement = self.scene.refinement
        self._k = 1 if self.refinement is None else self.refinement.daughters
        self.refined = False
        self.refine_info = {}
        self.snapshot_ids = np.arange(self.solver.n, dtype=np.int64) * self._k
        times = run.all_snapshot_times()
        self.snapshots = SnapshotRecorder(times, self.solver.n * self._k,
                                          vtk_directory=self._vtk_dir()) if times.size else None
        self.eta_paddle = 0.0
        self.paddle_datum = 0.0
        #: (solver, step, time, reading): the absorption gauge's last raw reading, so that a
        #: record and the next step's absorption read the same state once
        self._gauge_reading = None
        # length of the still-water surface (m): the top particle row of the initial lattice,
        # one dx per particle; a change of fluid_volume over it is a mean water level change
        dx = self.scene.numerics.dx
        top_row = self.solver.z[: self.solver.n] > self.scene.water_level - dx
        self.surface_length = float(np.count_nonzero(top_row) * dx)
        # columns of the flume-mean level (probes.measure.flume_level): the initial fluid's
        # extent, less the paddle's forward half stroke and 2 dx in front of it
        fluid_x = self.solver.x[: self.solver.n]
        reach = 0.5 * self.paddle.stroke + 2.0 * dx if self.paddle is not None else 0.0
        self.level_x = (float(fluid_x.min()) - 0.5 * dx + reach, float(fluid_x.max()) + 0.5 * dx)
        self.level_column_width = 2.0 * dx  # the scene's dx: kept across a split
        self.pair_samples = []
        self.wall_seconds_before = 0.0
        self.progress = Progress(run.end_time) if progress else None
        self.log = log
        #: set (to what asked, e.g. "SIGTERM") to stop after the current step with a checkpoint
        #: (RunInterrupted); run_scene's signal handlers set it
        self.stop_requested: str | None = None
        if self.paddle is not None:
            self.solver.set_motion(PADDLE_GROUP, self._motions()[PADDLE_GROUP])

    def _vtk_dir(self):
        return self.output.with_name(self.output.stem + "_vtk")

    def _series_names(self):
        names = ["escaped_particles", "fluid_volume", "flume_level"]
        if self.probes.panel_names:
            names.append("wall_force")
        if self.probes.probe_x.size:
            names += ["probe_pressure", "probe_dry"]
        if self.probes.n_gauges:
            names.append("gauge_elevation")
        if self.probes.block_names:
            names += ["block_force_x", "block_force_z"]
        if self.scene.paddle is not None:
            names += ["paddle_position", "paddle_velocity", "paddle_gauge_elevation",
                      "paddle_gauge_target"]
        return names

    # ------------------------------------------------------------------ paddle
    def _motions(self) -> dict:
        """The solver's wall motions: the paddle's, through a weak reference to this run. A
        bound method would make a cycle (run -> solver -> motion -> run) that only the garbage
        collector frees, so a loop of runs held several runs' arrays at once (three
        84,667-particle runs in a row peaked at 1.6 kB per particle, one at 0.4 kB)."""
        if self.paddle is None:
            return {}
        method = weakref.WeakMethod(self._paddle_motion)

        def paddle_motion(t):
            bound = method()
            if bound is None:
                raise RuntimeError("the FlumeRun that drives this solver's paddle is gone: "
                                   "keep a reference to the run while its solver steps")
            return bound(t)
        return {PADDLE_GROUP: paddle_motion}

    def _paddle_motion(self, t):
        p = self.paddle
        return p.displacement_at(t), 0.0, p.velocity(t, self.eta_paddle), 0.0

    def _paddle_gauge_distance(self) -> float:
        """Distance (m) of the absorption's elevation gauge in front of the paddle face:
        ABSORPTION_GAUGE_DX dx (the scene's dx: after a split too)."""
        return ABSORPTION_GAUGE_DX * self.scene.numerics.dx

    def _paddle_gauge_x(self) -> float:
        """x (m) of the absorption's elevation gauge."""
        return self.paddle.position + self._paddle_gauge_distance()

    def _paddle_gauge_reading(self) -> float:
        """Raw SPH surface elevation at the absorption gauge for the solver's current state
        (m, datum not removed), read once per state."""
        s = self.solver
        cached = self._gauge_reading
        if cached is not None and cached[0] is s and cached[1] == s.step_count \
                and cached[2] == s.time:
            return cached[3]
        value = float(self.probes.gauge_elevation(s, x=[self._paddle_gauge_x()])[0])
        self._gauge_reading = (s, s.step_count, s.time, value)
        return value

    def _measure_paddle_elevation(self):
        """Elevation just in front of the paddle face (2 dx into the fluid), relative to the
        reading there at t = 0 (so that the representation offset of the SPH surface, a
        fraction of dx, does not drive the absorption)."""
        self.eta_paddle = self._paddle_gauge_reading() - self.paddle_datum

    # ------------------------------------------------------------------ records
    def _record(self):
        s = self.solver
        n = s.n_active
        values = {"escaped_particles": s.escaped_total + self.refine_info.get("dropped", 0),
                  "fluid_volume": float(np.sum(s.mass[:n] / s.rho[:n])),
                  "flume_level": flume_level(s, *self.level_x, self.level_column_width)}
        if self.probes.probe_x.size:
            p, dry = self.probes.pressures(s)
            values["probe_pressure"] = p
            values["probe_dry"] = dry
            if self.probes.panel_names:
                values["wall_force"] = self.probes.panel_forces(p)
        if self.probes.n_gauges:
            values["gauge_elevation"] = self.probes.gauge_elevation(s)
        if self.probes.block_names:
            values["block_force_x"], values["block_force_z"] = self.probes.block_forces(s)
        if self.paddle is not None:
            values["paddle_position"] = self.paddle.displacement
            values["paddle_velocity"] = self.paddle.velocity(s.time, self.eta_paddle)
            # the absorption gauge now (the next step's absorption reuses the reading) and
            # its reference
            values["paddle_gauge_elevation"] = self._paddle_gauge_reading() - self.paddle_datum
            values["paddle_gauge_target"] = self.paddle.gauge_target_elevation(s.time)
        self.recorder.append(s.time, values)

    def _snapshot(self):
        s = self.solver
        st = s.fluid_state()
        self.snapshots.capture(s.time, x=st["x"], z=st["z"], u=st["u"], w=st["w"], p=st["p"],
                               rho=st["rho"], particle_id=self.snapshot_ids, active=st["active"])

    # ------------------------------------------------------------------ checkpoints
    def _checkpoint_arrays(self):
        s = self.solver
        arrays = {f"solver.{k}": getattr(s, k).copy() for k in _STATE_ARRAYS}
        arrays.update(self.recorder.state())
        if self.snapshots is not None:
            arrays.update(self.snapshots.state())
        arrays["run.pair_samples"] = np.asarray(self.pair_samples, dtype=np.int64)
        if self.refined:
            arrays["run.snapshot_ids"] = self.snapshot_ids.copy()
        return arrays

    @cached_property
    def scene_hash(self) -> str:
        """SHA-256 of the resolved scene without the fields a resumed run may change (name,
        description, run.end_time, run.checkpoint_interval): a checkpoint is resumed only by
        the scene that wrote it (with another fluid, paddle or wave it would go on silently
        from a state of another case)."""
        import hashlib
        import json

        doc = scene_to_dict(self.scene)
        for key in ("name", "description"):
            doc.pop(key, None)
        for key in ("end_time", "checkpoint_interval"):
            doc.get("run", {}).pop(key, None)
        text = json.dumps(doc, sort_keys=True, default=repr)
        return hashlib.sha256(text.encode()).hexdigest()

    def save_checkpoint(self):
        s = self.solver
        meta = {"time": s.time, "step": s.step_count, "dt": s.dt, "scene_hash": self.scene_hash,
                "escaped_total": s.escaped_total, "escaped_by_kind": dict(s.escaped_by_kind),
                "stat_steps": s.stats.steps,
                "verlet_restart": s.verlet_restart, "dt_previous": s.dt_previous,
                "wall_seconds": self.wall_seconds_before + s.stats.compute_seconds,
                "paddle": self.paddle.to_dict() if self.paddle is not None else None,
                "eta_paddle": self.eta_paddle, "paddle_datum": self.paddle_datum, "scene": str(self.scene_path)}
        if self.refined:
            meta["refinement"] = self.refine_info
        self.checkpoint_dir.mkdir(parents=True, exist_ok=True)
        save_checkpoint(self.checkpoint_dir / "checkpoint.npz", self._checkpoint_arrays(), meta)

    def restore(self) -> bool:
        """Continue from the newest valid checkpoint; False if there is none."""
        if not self.checkpoint_dir.is_dir():
            return False
        found = load_latest_checkpoint(self.checkpoint_dir, physics_hash=physics_hash(),
                                       scene_hash=self.scene_hash, skipped=self.log or None)
        if found is None:
            if self.log:
                self.log(f"no checkpoint of this scene and code in {self.checkpoint_dir}: "
                         f"starting at t = 0")
            return False
        path, arrays, meta = found
        if "refinement" in meta:  # a checkpoint after the split: go on at the fine spacing
            self._restore_fine(arrays, meta["refinement"])
        s = self.solver
        for k in _STATE_ARRAYS:
            getattr(s, k)[:] = arrays[f"solver.{k}"]
        s.time, s.step_count, s.dt = float(meta["time"]), int(meta["step"]), float(meta["dt"])
        s.escaped_total = int(meta["escaped_total"])
        s.escaped_by_kind.update({k: int(v) for k, v in meta.get("escaped_by_kind", {}).items()})
        s.verlet_restart = bool(meta.get("verlet_restart", True))
        s.dt_previous = float(meta.get("dt_previous", 0.0))
        self._gauge_reading = None  # the state was replaced in place
        s.stats.steps = int(meta["stat_steps"])
        self.wall_seconds_before = float(meta["wall_seconds"])
        self.eta_paddle = float(meta["eta_paddle"])
        self.paddle_datum = float(meta["paddle_datum"])
        if self.paddle is not None:
            from sphflume.waves.paddle import PistonPaddle
            self.paddle = PistonPaddle.from_dict(meta["paddle"])
        self.recorder = SeriesRecorder.from_state(arrays)
        if self.snapshots is not None:
            self.snapshots = SnapshotRecorder.from_state(arrays, vtk_directory=self._vtk_dir())
        self.pair_samples = arrays["run.pair_samples"].tolist()
        s.n_active = int(s.active.sum())
        if self.log:
            self.log(f"resumed from {path} at t = {s.time:.6g} s, step {s.step_count}")
        return True

    # ------------------------------------------------------------------ loop
    def settle(self):
        t = self.scene.physics.settle_time
        if t > 0:
            if self.log:
                self.log(f"settling the initial lattice for {t:g} s (damped, walls at rest)")
            self.solver.settle(t)
        if self.paddle is not None:
            self._gauge_reading = None  # the settle moved the particles at the same step and t
            self.paddle_datum = self._paddle_gauge_reading()

    def run(self, stop_at: float | None = None) -> RunResult | None:
        """Run to the scene's end time and write the outputs. With ``stop_at`` (tests: a run
        cut short) stop after the first checkpoint at or after that time, writing nothing."""
        s = self.solver
        run = self.scene.run
        end = run.end_time
        interval = run.checkpoint_interval
        next_checkpoint = (math.floor(s.time / interval + 1e-9) + 1) * interval if interval else math.inf
        if s.step_count == 0 and not self.recorder.n_samples:
            self._record_due()
        while s.time < end - 1e-12:
            if self.paddle is not None:
                self._measure_paddle_elevation()
            t_old = s.time
            if s.time + s.dt > end:
                s.dt = end - s.time
            split_due = self._split_due(s)
            s.step()
            if s.escape_log:
                self._report_escapes(s)
            if self.paddle is not None:
                self.paddle.update(t_old, s.time - t_old, self.eta_paddle)
            if s.step_count % _PAIR_SAMPLE_EVERY == 1:
                self.pair_samples.append(s.neighbour_pairs())
            self._record_due()
            if split_due and s.time >= self.refinement.split_time - 1e-12:
                s = self.split()
            if s.time >= next_checkpoint - 1e-12:
                self.save_checkpoint()
                next_checkpoint += interval
                if stop_at is not None and s.time >= stop_at:
                    return None
            if self.stop_requested is not None:
                self.save_checkpoint()
                if self.progress:
                    self.progress.update(s, force=True)
                raise RunInterrupted(self.stop_requested, s.time, s.step_count,
                                     self.checkpoint_dir)
            if self.progress:
                self.progress.update(s)
        if self.progress:
            self.progress.update(s, force=True)
        return self.finish()

    def _report_escapes(self, s):
        """One log line per escape the solver recorded since the last report, which takes
        them from its log (an escape under the limit is tolerated, never silent)."""
        events, s.escape_log = s.escape_log, []
        if not self.log:
            return
        limit = s.params.max_escaped
        for event in events:
            self.log(f"t = {event['time']:.6g} s, step {event['step']}: "
                     f"{len(event['particles'])} fluid particle(s) {event['reason']}: "
                     f"{particles_text(event)}; {s.escaped_total} escaped in all "
                     f"(limit {'none' if limit < 0 else limit})")

    # ------------------------------------------------------------------ refinement
    def _split_due(self, s) -> bool:
        """True when the coming step reaches the split time (its dt is cut to land on it)."""
        if self.refinement is None or self.refined:
            return False
        t_split = self.refinement.split_time
        if s.time + s.dt >= t_split - 1e-12:
            s.dt = t_split - s.time
            return True
        return False

    def split(self):
        """Split the fluid particles now (docs/refinement.md); returns the fine solver."""
        from sphflume.flume.refine import split_solver

        old = self.solver
        x_gauge = None
        if self.paddle is not None:  # the absorption gauge, before and after, at the same x
            x_gauge = self._paddle_gauge_x()
            before = float(self.probes.gauge_elevation(old, x=[x_gauge])[0])
        motions = self._motions()
        disp = self.paddle.displacement if self.paddle is not None else 0.0
        fine, info = split_solver(self.scene, old, motions, paddle_displacement=disp)
        k = self._k
        self.snapshot_ids = info.pop("mother") * k + info.pop("daughter")
        info.update(time=float(old.time), step=int(old.step_count), dx_coarse=float(old.params.dx),
                    dx_fine=float(fine.params.dx), n_coarse=int(old.n), n_fine=int(fine.n),
                    escaped_coarse=int(old.escaped_total), daughters=int(k))
        # cost counters of the coarse phase (the neighbour samples restart at the fine dx)
        info["interactions_coarse"] = (old.stages_per_step * float(np.mean(self.pair_samples))
                                       * old.stats.steps if self.pair_samples else 0.0)
        info["particle_steps_coarse"] = float(old.n) * old.stats.steps
        info["stat_steps_coarse"] = int(old.stats.steps)
        self.pair_samples = []
        if x_gauge is not None:
            # the SPH surface's offset from the particle volume changes with h: shift the
            # absorption datum by the jump, so that eta at the paddle is continuous
            after = float(self.probes.gauge_elevation(fine, x=[x_gauge])[0])
            info["paddle_datum_shift"] = after - before
            self.paddle_datum += after - before
        info["dropped"] = int(info["dropped"])
        # the coarse phase's escapes by kind (its escaped particles are the ones dropped)
        info["escaped_by_kind"] = dict(old.escaped_by_kind)
        self.refine_info = info
        self.refined = True
        self.solver = fine
        if self.log:
            self.log(f"split {info['n_coarse'] - info['dropped']} particles into {k} at t = "
                     f"{fine.time:.6g} s: dx {info['dx_coarse']:g} -> {info['dx_fine']:.6g} m, "
                     f"{fine.n} fluid and {fine.walls.size} wall particles"
                     + (f", {info['pushed']} families moved off a wall" if info["pushed"] else "")
                     + (f", {info['dropped']} escaped particles dropped" if info["dropped"] else "")
                     + (f", relaxed {self.refinement.relax_time:g} s at frozen density (largest "
                        f"move {1000 * info['relaxed_max_move']:.1f} mm)"
                        if self.refinement.relax_time > 0 else "")
                     + (f", particle shifting D = {fine.params.particle_shifting:g} until t = "
                        f"{fine.params.particle_shifting_until:g} s"
                        if math.isfinite(fine.params.particle_shifting_until) else ""))
        return fine

    def _restore_fine(self, arrays, info):
        """Replace the coarse solver by a fine one sized for a checkpoint taken after the split;
        :meth:`restore` then overwrites its state with the checkpoint's."""
        from sphflume.flume.refine import fine_solver

        box = self.scene.domain
        fluid = {f: arrays[f"solver.{f}"] for f in ("u", "w", "rho", "mass")}
        # escaped particles may sit outside the box; the state is overwritten right after
        fluid["x"] = np.clip(arrays["solver.x"], box.x_min, box.x_max)
        fluid["z"] = np.clip(arrays["solver.z"], box.z_min, box.z_max)
        motions = self._motions()
        coarse = self.solver
        fine = fine_solver(self.scene, coarse.params, fluid, motions, coarse.threads,
                           coarse.time)
        fine.stats = coarse.stats
        self.solver = fine
        self.refined = True
        self.refine_info = dict(info)
        self.snapshot_ids = np.asarray(arrays["run.snapshot_ids"], dtype=np.int64)

    def _record_due(self):
        s = self.solver
        if self.recorder.is_due(s.time):
            self._record()
        if self.snapshots is not None and self.snapshots.is_due(s.time):
            self._snapshot()

    def metadata(self, wall_seconds, ns_inter, ns_ps):
        s = self.solver
        sc = self.scene
        meta = {
            "title": f"sphflume wave flume run: {sc.name}",
            "history": f"{_time.strftime('%Y-%m-%dT%H:%M:%SZ', _time.gmtime())} sphflume run "
                       f"{self.scene_path.name}",
            "source": f"sphflume {__version__}",
            "scene_yaml": dump_scene(sc), "case": sc.name, "dx_m": sc.numerics.dx,
            "n_fluid": s.n, "n_wall": s.walls.size, "steps": s.step_count,
            "threads": s.threads, "wall_seconds": wall_seconds,
            "integrator": s.params.integrator, "rate_evaluations_per_step": s.stages_per_step,
            "ns_per_interaction": ns_inter, "ns_per_particle_step": ns_ps,
            "sphflume_version": __version__, "git_revision": git_revision(),
            "physics_hash": physics_hash(), "still_water_level_m": sc.water_level,
            "escaped_total": s.escaped_total, "complete": True,
            **self._escaped_by_kind(),
            "still_water_surface_length_m": self.surface_length,
            "paddle_gauge_datum_m": self.paddle_datum,
        }
        if self.paddle is not None:
            meta["paddle_gauge_distance_m"] = self._paddle_gauge_distance()
            meta["paddle_rest_x_m"] = float(sc.paddle.x0)
        if self.refinement is not None:
            meta.update(self._refinement_metadata())
        if sc.paddle is not None:
            meta.update(wave_height_m=sc.paddle.wave.target_height,
                        wave_period_s=sc.paddle.wave.target_period, depth_m=sc.paddle_depth())
        return meta

    def _escaped_by_kind(self) -> dict:
        """netCDF attributes escaped_<kind>: both phases of a refined run (the coarse phase's
        escapes are dropped at the split, as in the escaped_particles series)."""
        s = self.solver
        coarse = self.refine_info.get("escaped_by_kind", {})
        return {f"escaped_{kind}": s.escaped_by_kind[kind] + int(coarse.get(kind, 0))
                for kind in ESCAPE_KINDS}

    def _refinement_metadata(self) -> dict:
        """netCDF attributes of the refinement: split time, both resolutions, counts."""
        ref = self.refinement
        info = self.refine_info
        out = {"refinement_split_time_s": ref.split_time, "refinement_daughters": ref.daughters,
               "refinement_dx_coarse_m": self.scene.numerics.dx,
               "refinement_dx_fine_m": ref.fine_dx(self.scene.numerics.dx),
               "refinement_cfl_fine": ref.fine_cfl(self.scene.numerics.cfl),
               "refinement_relax_time_s": ref.relax_time,
               "refinement_shift_time_s": ref.shift_time,
               "refinement_shift_coefficient": ref.shift_coefficient,
               "refinement_done": self.refined}
        if self.refined:
            out.update(refinement_time_s=info["time"], refinement_step=info["step"],
                       refinement_n_fluid_coarse=info["n_coarse"],
                       refinement_n_fluid_fine=info["n_fine"],
                       refinement_families_moved_off_walls=info["pushed"],
                       refinement_escaped_dropped=info["dropped"],
                       refinement_paddle_datum_shift_m=info.get("paddle_datum_shift", 0.0),
                       refinement_relax_max_move_m=info.get("relaxed_max_move", 0.0))
        return out

    @property
    def failure_path(self) -> Path:
        """Diagnostic file written when the run stops on a SimulationError."""
        return self.output.with_name(self.output.stem + "_failure.nc")

    def write_failure(self, exc: SimulationError) -> Path:
        """Write the diagnostic of a failed run: every particle's last state (by particle id,
        inactive ones flagged, the particles the message names flagged) and the series
        recorded so far, with the message, time and step as attributes and ``complete`` =
        "false" (so nothing downstream takes it for a result). Returns the path."""
        s = self.solver
        state = s.fluid_state()
        n = state["x"].size
        named = np.zeros(n, dtype=np.int8)
        ids = np.asarray(exc.diagnostic.get("particles", []), dtype=np.int64)
        named[ids[(ids >= 0) & (ids < n)]] = 1
        units = {"x": ("m", "particle x position"), "z": ("m", "particle z position (up)"),
                 "u": ("m s-1", "particle velocity, x component"),
                 "w": ("m s-1", "particle velocity, z component (up)"),
                 "rho": ("kg m-3", "particle density"), "mass": ("kg m-1", "particle mass"),
                 "p": ("Pa", "particle pressure (equation of state, gauge)")}
        wall = self.wall_seconds_before + s.stats.compute_seconds
        ds = self.recorder.to_dataset(self.metadata(wall, math.nan, math.nan))
        for name, (unit, long_name) in units.items():
            ds[f"particle_{name}"] = xr.Variable("particle", state[name],
                                                 {"units": unit, "long_name": long_name})
        ds["particle_active"] = xr.Variable("particle", state["active"].astype(np.int8), {
            "units": "1", "long_name": "1: particle in the interactions, 0: escaped/excluded"})
        ds["particle_named"] = xr.Variable("particle", named, {
            "units": "1", "long_name": "1: particle named in the failure message"})
        ds.attrs.update(complete="false", failure=str(exc), failure_time_s=float(s.time),
                        failure_step=int(s.step_count))
        write_series(self.failure_path, ds)
        return self.failure_path

    def mean_neighbour_pairs(self) -> float:
        """Ordered fluid pairs within 2h, the mean of the run's samples (the solver's count now
        where there is none yet): the denominator of the run's ns per interaction."""
        if self.pair_samples:
            return float(np.mean(self.pair_samples))
        return float(self.solver.neighbour_pairs())

    def finish(self) -> RunResult:
        s = self.solver
        wall = self.wall_seconds_before + s.stats.compute_seconds
        mean_pairs = self.mean_neighbour_pairs()
        interactions = s.stages_per_step * mean_pairs * max(s.stats.steps, 1)
        particle_steps = s.n * max(s.stats.steps, 1)
        if self.refined:  # the coarse phase at its own particle count and neighbours
            info = self.refine_info
            fine_steps = max(s.stats.steps - info["stat_steps_coarse"], 1)
            interactions = info["interactions_coarse"] + s.stages_per_step * mean_pairs * fine_steps
            particle_steps = info["particle_steps_coarse"] + s.n * fine_steps
        ns_inter = 1e9 * wall * s.threads / interactions if interactions else math.nan
        ns_ps = 1e9 * wall / particle_steps
        meta = self.metadata(wall, ns_inter, ns_ps)
        self.output.parent.mkdir(parents=True, exist_ok=True)
        write_series(self.output, self.recorder.to_dataset(meta))
        snap_path = None
        if self.snapshots is not None:
            self.snapshots.write_netcdf(self.snapshots_path, meta)
            snap_path = self.snapshots_path
        if self.checkpoint_dir.is_dir():
            for f in self.checkpoint_dir.glob("*"):
                f.unlink()
            self.checkpoint_dir.rmdir()
        return RunResult(self.output, snap_path, s.step_count, wall, ns_inter, ns_ps,
                         s.escaped_total)


def _stop_on_signals(job: FlumeRun):
    """Handlers for SIGTERM (a batch system's time limit, ``kill``) and SIGINT (Ctrl-C) that ask
    ``job`` to stop after its current step with a checkpoint; a second SIGINT interrupts at
    once. A signal ignored at the start stays ignored. Returns the handlers they replace (for
    :func:`_restore_signals`)."""
    import signal

    def ask_to_stop(signum, frame):
        name = signal.Signals(signum).name
        if job.stop_requested is not None and signum == signal.SIGINT:
            raise KeyboardInterrupt
        job.stop_requested = name
        if job.log:
            job.log(f"{name}: stopping after this step with a checkpoint "
                    f"(Ctrl-C again to stop at once)")

    # a signal the process was started ignoring (nohup, a background job of a script) stays
    # ignored, as Python itself leaves SIGINT then
    return {sig: signal.signal(sig, ask_to_stop) for sig in (signal.SIGTERM, signal.SIGINT)
            if signal.getsignal(sig) is not signal.SIG_IGN}


def _restore_signals(previous: dict):
    import signal

    for sig, handler in previous.items():
        signal.signal(sig, handler)


def run_scene(scene_path, output, threads=None, resume=False, progress=True, log=None,
              handle_signals=False):
    """Run a scene file to ``output`` (forces.nc; snapshots.nc beside it). See module docs.
    With ``handle_signals`` (the ``sphflume run`` command; main thread only) SIGTERM and
    SIGINT stop the run after the current step with a checkpoint: :class:`RunInterrupted`."""
    import threading

    Path(output).parent.mkdir(parents=True, exist_ok=True)
    remove_stale_temporaries(Path(output).parent)
    job = FlumeRun(scene_path, output, threads=threads, progress=progress, log=log)
    previous = ({} if not handle_signals or threading.current_thread() is not threading.main_thread()
                else _stop_on_signals(job))
    try:
        if not (resume and job.restore()):
            job.settle()
            if log and job.paddle is not None:
                log(f"paddle gauge datum {job.paddle_datum * 1e3:+.1f} mm "
                    "(subtracted for absorption)")
        return job.run()
    except SimulationError as exc:
        exc.diagnostic["failure_file"] = str(job.write_failure(exc))
        raise
    finally:
        _restore_signals(previous)
