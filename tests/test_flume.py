"""Wave flume: still water on the breakwater, outputs, checkpoint/resume (coarse, short)."""
import numpy as np
import pytest
import xarray as xr

from sphflume.cli import main
from sphflume.flume.run import FlumeRun
from sphflume.scene import write_scene
from sphflume.scene.breakwater import composite_breakwater


def _scene(tmp_path, name, end_time, height=0.12, numerics=None, **run):
    scene = composite_breakwater(d=0.326, H=height, T=1.3, dx=0.02, end_time=end_time,
                                 numerics=numerics)
    path = tmp_path / f"{name}.yaml"
    write_scene(scene, path)
    if run:
        import yaml
        doc = yaml.safe_load(path.read_text())
        doc["physics"]["settle_time"] = run.pop("settle_time", doc["physics"]["settle_time"])
        doc["physics"].update(run.pop("physics", {}))
        doc["run"].update(run)
        path.write_text(yaml.safe_dump(doc))
    return path


def _assert_same_series(path_a, path_b, *names):
    """The two forces files have bitwise the same time axis and the named series."""
    with xr.open_dataset(path_a, decode_timedelta=False) as a, \
            xr.open_dataset(path_b, decode_timedelta=False) as b:
        assert np.array_equal(a.time.values, b.time.values)
        for name in names:
            assert np.array_equal(a[name].values, b[name].values), name
        return dict(b.attrs)


@pytest.fixture(scope="module")
def still_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("still")
    path = _scene(tmp, "still", end_time=2.0, height=1e-6)
    out = tmp / "forces.nc"
    assert main(["run", str(path), "-o", str(out), "--quiet"]) == 0
    return xr.open_dataset(out, decode_timedelta=False)


def test_still_water_wall_force_is_hydrostatic(still_run):
    # dx = 0.02 m (7 particles over the berm), the mean over 0.3-2 s. The still flume rings
    # with a seiche of a few mm after the settle (the lattice's last relaxation; period about
    # 2 L / sqrt(g d) = 4.9 s), so a shorter window measures the seiche, not the walls. Measured
    # (0.2 s windows, 4 s runs): the corner-aware walls (default) swing +6.5 ... -4.9 % with the
    # seiche, +5.9 % over 0.3-1 s, +2.9 % over 0.3-2 s and -0.1 % over 0.3-4 s (probes 1 dx
    # into the fluid; on the face, the default since 2026-12-24: +5.4 / +3.5 / -0.15 %), the wall
    # gauge's mean following the force (+6.0 mm over 0.3-1 s); with the paddle and the caisson
    # face on the lattice's cell boundaries (the generator's default since 2026-12-24; the face
    # was 0.15 dx off) +0.15 / +0.06 / -3.2 %; the straight-wall ghost terms
    # ('consistent') +0.3 / -1.6 / -6.1 % and -13.6 % over 3.2-3.4 s: their berm edge (a convex
    # corner) pushes the water off the berm (-27 Pa below hydrostatics there after the
    # settle). History of the 0.3-1 s mean: -14 % with the kernel gradient correction applied
    # at the free surface too and plain Shepard probes; blended out at the surface +6.2 %,
    # probes' pressure carried hydrostatically +1.6 %, not below 0 above the surface +3.2 %;
    # without the correction anywhere +13 % (plain), +10 % (carried).
    ds = still_run
    t = ds.time.values
    force = ds.wall_force.isel(panel=0).values[t > 0.3]
    hydro = float(ds.hydrostatic_force.values[0])
    assert hydro == pytest.approx(1000 * 9.81 * 0.145**2 / 2, rel=1e-6)
    assert abs(force.mean() - hydro) / hydro < 0.05


def test_still_water_gauges_do_not_move(still_run):
    # with the lattice nodes near the mound pushed out to the wall clearance instead of dropped
    # the standard deviations are 0.4-1.1 mm over 0.3-1 s (dropped: 1.2-3.5 mm, the surface
    # over the mound 2-5 mm low after settling and then sloshing); over 0.3-2 s up to 2.6 mm,
    # the seiche (above), so this target is for the first second
    ds = still_run
    t = ds.time.values
    eta = ds.gauge_elevation.values[:, (t > 0.3) & (t <= 1.0)]
    # motion about each gauge's mean level; the mean itself is within dx of still water (the
    # gauge 2 dx in front of the wall reads +12 mm: truncated kernel next to the wall)
    assert np.all(np.abs(eta.mean(axis=1)) < 0.02)
    assert np.all(eta.std(axis=1) < 0.002)


def test_still_water_volume_gives_the_mean_level(still_run):
    """fluid_volume (sum m/rho) over the still-water surface: a level that stays within 1 mm
    (issue #9), and a surface as long as the water between the paddle and the wall."""
    ds = still_run
    length = ds.attrs["still_water_surface_length_m"]
    assert 4.2 < length < 4.5  # paddle at x = 0 to the wall face at 4.363 m, in steps of dx
    volume = ds.fluid_volume.values
    assert ds.fluid_volume.attrs["units"] == "m2"
    assert np.all(np.abs(volume - volume[0]) / length < 1e-3)


def test_still_water_flume_level_reads_still_water_and_stays(still_run):
    # the highest particle per 2 dx column plus dx/2: the still water's level within a
    # fraction of dx, and no drift at rest (under waves it falls: validation/level_drift.py)
    ds = still_run
    level = ds.flume_level.values
    assert ds.flume_level.attrs["units"] == "m" and np.all(np.isfinite(level))
    assert abs(level[0]) < 0.25 * 0.02
    assert np.all(np.abs(level - level[0]) < 1e-3)


def test_still_water_paddle_gauge_reads_zero(still_run):
    # the absorption gauge 2 dx in front of the paddle, less its reading after the settle:
    # still water reads 0 there (the datum is subtracted) and its reference is 0 (H = 1e-6 m)
    ds = still_run
    assert ds.attrs["paddle_gauge_distance_m"] == pytest.approx(2 * ds.attrs["dx_m"])
    # the paddle rests on the lattice's cell boundary nearest x = 0 (3 mm at dx = 0.02 m)
    assert ds.attrs["paddle_rest_x_m"] == pytest.approx(0.003, abs=1e-12)
    eta = ds.paddle_gauge_elevation.values
    assert abs(eta[0]) < 1e-12  # the first sample is the settled state the datum was read on
    assert np.all(np.abs(eta) < 0.003)
    assert np.all(np.abs(ds.paddle_gauge_target.values) < 1e-6)


def test_still_water_gauges_guard(still_run):
    # a guard against gross errors (e.g. a drifting paddle), not the 2 mm target above
    eta = still_run.gauge_elevation.values[:, still_run.time.values > 0.3]
    assert np.all(eta.std(axis=1) < 0.005) and np.all(np.abs(eta.mean(axis=1)) < 0.02)


def test_output_is_cf_style_and_complete(still_run):
    ds = still_run
    for name, var in ds.data_vars.items():
        assert "units" in var.attrs and "long_name" in var.attrs, name
    assert ds.attrs["complete"] == "true"
    for key in ("scene_yaml", "dx_m", "n_fluid", "steps", "threads", "wall_seconds",
                "ns_per_interaction", "sphflume_version", "git_revision", "physics_hash"):
        assert key in ds.attrs, key
    assert ds.attrs["dx_m"] == 0.02
    # force sampled at >= 1 kHz
    assert np.median(np.diff(ds.time.values)) <= 1.0e-3 + 2e-4


@pytest.mark.parametrize("integrator, diffusion_form", [
    ("predictor_corrector", "hydrostatic"), ("verlet", "hydrostatic"),
    ("predictor_corrector", "renormalized")])
def test_resume_gives_the_same_force_series(tmp_path, integrator, diffusion_form):
    # with Verlet the n-1 state and the last step travel in the checkpoint too; with the
    # renormalised diffusion its lagged density gradients
    path = _scene(tmp_path, "ckpt", end_time=0.3, numerics={"integrator": integrator},
                  checkpoint_interval=0.1, settle_time=0.0,
                  physics={"density_diffusion_form": diffusion_form})
    full = FlumeRun(path, tmp_path / "full" / "forces.nc", progress=False).run()
    cut = FlumeRun(path, tmp_path / "cut" / "forces.nc", progress=False)
    assert cut.run(stop_at=0.15) is None
    assert not (tmp_path / "cut" / "forces.nc").exists()  # nothing that looks complete
    resumed = FlumeRun(path, tmp_path / "cut" / "forces.nc", progress=False)
    assert resumed.restore()
    assert resumed.solver.time >= 0.15
    if integrator == "verlet":
        assert not resumed.solver.verlet_restart  # goes on with the leapfrog, no Euler step
    resumed.run()
    _assert_same_series(full.forces_path, tmp_path / "cut" / "forces.nc", "wall_force",
                        "paddle_position")


def test_sigkill_mid_run_then_resume_gives_the_same_force_series(tmp_path):
    """A run killed with SIGKILL leaves no forces.nc; `--resume` continues from the last
    checkpoint and ends with the force series of an uninterrupted run, bit for bit."""
    import os
    import signal
    import subprocess
    import sys
    import time

    path = _scene(tmp_path, "kill", end_time=0.3, checkpoint_interval=0.1, settle_time=0.0)
    out = tmp_path / "killed" / "forces.nc"
    cmd = [sys.executable, "-m", "sphflume", "run", str(path), "-o", str(out), "--quiet"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    checkpoint = out.with_name("forces.nc.checkpoint") / "checkpoint.npz"
    deadline = time.monotonic() + 240
    while not checkpoint.exists() and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    assert proc.poll() is None, "the run ended before its first checkpoint"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    assert not out.exists()  # a killed run never looks complete
    resumed = subprocess.run(cmd + ["--resume"], capture_output=True, text=True, timeout=900)
    assert resumed.returncode == 0, resumed.stderr
    assert "resumed from" in resumed.stderr
    job = FlumeRun(path, tmp_path / "full" / "forces.nc", progress=False)
    job.settle()  # as run_scene does (sets the paddle's gauge datum)
    full = job.run()
    attrs = _assert_same_series(full.forces_path, out, "wall_force", "gauge_elevation",
                                "paddle_position")
    assert attrs["complete"] == "true"


def test_a_requested_stop_checkpoints_and_resume_gives_the_same_force_series(tmp_path):
    # what SIGTERM / Ctrl-C do through run_scene's handlers: stop after the current step with a
    # checkpoint (no checkpoint interval in the scene), nothing that looks complete; the resumed
    # run ends with the uninterrupted run's series, bit for bit
    from sphflume.flume.run import RunInterrupted

    path = _scene(tmp_path, "stop", end_time=0.2, settle_time=0.0)
    full = FlumeRun(path, tmp_path / "full" / "forces.nc", progress=False).run()
    cut = FlumeRun(path, tmp_path / "cut" / "forces.nc", progress=False)

    def stop_at_step_40(solver):
        if solver.step_count == 40:
            cut.stop_requested = "SIGTERM"

    cut.solver.observers.append(stop_at_step_40)
    with pytest.raises(RunInterrupted, match=r"stopped by SIGTERM at t = .* \(step 40\)"):
        cut.run()
    assert not (tmp_path / "cut" / "forces.nc").exists()
    resumed = FlumeRun(path, tmp_path / "cut" / "forces.nc", progress=False)
    assert resumed.restore() and resumed.solver.step_count == 40
    resumed.run()
    _assert_same_series(full.forces_path, tmp_path / "cut" / "forces.nc", "wall_force",
                        "gauge_elevation")


def test_a_checkpoint_is_resumed_only_by_its_own_scene(tmp_path):
    # the workflow always passes --resume: after a killed run and an edited case (here H, which
    # keeps the particle count) the old checkpoint would have been resumed silently, a state of
    # another case; another fluid crashed on the array shapes. A longer run.end_time resumes
    from sphflume.flume.run import RunInterrupted

    path = _scene(tmp_path, "own", end_time=0.2, settle_time=0.0)
    out = tmp_path / "run" / "forces.nc"
    cut = FlumeRun(path, out, progress=False)
    cut.solver.observers.append(
        lambda solver: setattr(cut, "stop_requested", "SIGTERM") if solver.step_count == 20
        else None)
    with pytest.raises(RunInterrupted):
        cut.run()
    other = _scene(tmp_path, "own", end_time=0.2, height=0.10, settle_time=0.0)  # same file
    assert other == path
    logged = []
    assert not FlumeRun(path, out, progress=False, log=logged.append).restore()
    assert any("was written for another scene" in line for line in logged), logged
    assert any("starting at t = 0" in line for line in logged), logged
    import yaml

    _scene(tmp_path, "own", end_time=0.2, settle_time=0.0)  # the first scene, run longer:
    doc = yaml.safe_load(path.read_text())
    doc["run"]["end_time"] = 0.5  # (the generator would also move its snapshot window)
    path.write_text(yaml.safe_dump(doc))
    longer = FlumeRun(path, out, progress=False)
    assert longer.restore() and longer.solver.step_count == 20


def test_sigterm_stops_the_command_with_a_checkpoint(tmp_path):
    # a batch system's time limit (SLURM sends SIGTERM, then SIGKILL after KillWait) or a kill:
    # the run saves its state and says how to go on; exit status 128 + 15
    import signal
    import subprocess
    import sys

    path = _scene(tmp_path, "term", end_time=0.3, settle_time=0.05)
    out = tmp_path / "run" / "forces.nc"
    cmd = [sys.executable, "-m", "sphflume", "run", str(path), "-o", str(out), "--quiet"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    lines = []
    for line in proc.stderr:  # the handlers are in place before the settle is logged
        lines.append(line)
        if "settling the initial lattice" in line:
            proc.send_signal(signal.SIGTERM)
            break
    rest = proc.communicate(timeout=300)[1]
    assert proc.returncode == 128 + signal.SIGTERM, "".join(lines) + rest
    assert "Traceback" not in rest
    assert "SIGTERM: stopping after this step with a checkpoint" in rest
    assert "run the same command with --resume to go on" in rest
    assert not out.exists()
    assert (out.with_name("forces.nc.checkpoint") / "checkpoint.npz").exists()
    resumed = subprocess.run(cmd + ["--resume"], capture_output=True, text=True, timeout=600)
    assert resumed.returncode == 0, resumed.stderr
    assert xr.open_dataset(out, decode_timedelta=False).attrs["complete"] == "true"


def test_ctrl_c_asks_to_stop_then_interrupts_and_an_ignored_signal_stays_ignored():
    # run_scene's handlers (in this process: a child started from a script's background job
    # inherits SIGINT ignored, so a subprocess test could not rely on it)
    import os
    import signal
    from types import SimpleNamespace

    from sphflume.flume.run import _restore_signals, _stop_on_signals

    job = SimpleNamespace(stop_requested=None, log=None)
    before = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        previous = _stop_on_signals(job)
        os.kill(os.getpid(), signal.SIGINT)
        assert job.stop_requested == "SIGINT"
        with pytest.raises(KeyboardInterrupt):
            os.kill(os.getpid(), signal.SIGINT)
        _restore_signals(previous)
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        previous = _stop_on_signals(job)
        assert signal.SIGINT not in previous
        assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
        _restore_signals(previous)
    finally:
        signal.signal(signal.SIGINT, before)


def test_two_ctrl_c_stop_the_command_at_once_without_a_traceback(tmp_path):
    # SIGINT reset to its default in the child (a script's background job would ignore it)
    import signal
    import subprocess
    import sys
    import time

    path = _scene(tmp_path, "int", end_time=0.3, settle_time=0.5)  # both signals in the settle
    cmd = [sys.executable, "-m", "sphflume", "run", str(path), "-o",
           str(tmp_path / "run" / "forces.nc"), "--quiet"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    for line in proc.stderr:
        if "settling the initial lattice" in line:
            proc.send_signal(signal.SIGINT)
            time.sleep(0.05)
            proc.send_signal(signal.SIGINT)
            break
    rest = proc.communicate(timeout=300)[1]
    assert proc.returncode == 130, rest
    assert "Traceback" not in rest and "SIGINT: stopping after this step" in rest
    assert "interrupted; --resume goes on from the last checkpoint" in rest


def test_run_rejects_bad_arguments(tmp_path, capsys):
    assert main(["run", str(tmp_path / "missing.yaml"), "-o", str(tmp_path / "x.nc")]) == 2
    assert "not found" in capsys.readouterr().err


def test_a_finished_run_is_freed_without_the_garbage_collector(tmp_path):
    # the solver holds the paddle's motion: a bound method of the run there made a reference
    # cycle, so a loop of runs (a script, a benchmark) held every run's arrays until the
    # collector ran (three paper-size runs in a row peaked at 1.6 kB per particle, one 0.4)
    import gc
    import weakref
    path = _scene(tmp_path, "freed", end_time=0.005, settle_time=0.0)
    job = FlumeRun(path, tmp_path / "forces.nc", progress=False)
    job.run()
    assert job.solver.motions  # the paddle drives its wall group
    refs = weakref.ref(job), weakref.ref(job.solver)
    gc.disable()
    try:
        del job
        assert refs[0]() is None and refs[1]() is None
    finally:
        gc.enable()
    # a solver kept without its run cannot move the paddle: it says so
    job = FlumeRun(path, tmp_path / "again.nc", progress=False)
    solver = job.solver
    del job
    with pytest.raises(RuntimeError, match="keep a reference to the run"):
        solver.step()
