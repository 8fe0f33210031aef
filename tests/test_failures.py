"""Loud failures: each guard provoked by a setup built for it. The run stops with a message
naming time, step and particles, `sphflume run` exits 3, a diagnostic file is written with
complete = "false", and no output that looks like a result is left behind."""
import dataclasses
import re
import subprocess
import sys

import pytest

from sphflume.flume.build import build_solver
from sphflume.io import read_series
from sphflume.io.netcdf import IncompleteOutputError
from sphflume.scene import write_scene
from sphflume.scene.breakwater import still_tank
from sphflume.scene.loader import scene_from_dict
from sphflume.sph.solver import SimulationError, Solver


def _spill_scene(path):
    """A water column on a 0.3 m shelf with nothing beyond it: the water runs off the shelf
    and leaves the domain box (x_max = 0.4 m) within 0.3 s."""
    doc = {"name": "spill", "water_level": 0.2, "numerics": {"dx": 0.02},
           "physics": {"sps": False, "shepard_every": 0, "settle_time": 0.0},
           "walls": [{"name": "shelf", "vertices": [[0.0, 0.4], [0.0, 0.0], [0.3, 0.0]],
                      "fluid_side": "left"}],
           "fluid": [{"type": "rectangle", "name": "column", "x_min": 0.0, "x_max": 0.2,
                      "z_min": 0.0, "z_max": 0.2}],
           "domain": {"x_min": -0.1, "x_max": 0.4, "z_min": -0.1, "z_max": 0.6},
           "run": {"end_time": 2.0}}
    write_scene(scene_from_dict(doc), path)
    return path


def test_escapes_past_the_limit_stop_the_run_loudly(tmp_path):
    scene = _spill_scene(tmp_path / "spill.yaml")
    out = tmp_path / "case" / "forces.nc"
    proc = subprocess.run([sys.executable, "-m", "sphflume", "run", str(scene), "-o", str(out),
                           "--quiet"], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 3, proc.stderr
    assert "Traceback" not in proc.stderr
    m = re.search(r"t = ([0-9.]+) s, step (\d+): (\d+) fluid particles escaped in all "
                  r"\(limit (\d+)\); \d+ left the domain through its x_max end "
                  r"\(x > [0-9.]+ m\) now: #(\d+) at \(([-0-9.]+), ", proc.stderr)
    assert m, proc.stderr
    assert 0.0 < float(m.group(1)) < 2.0 and int(m.group(3)) > int(m.group(4))
    named_id, named_x = int(m.group(5)), float(m.group(6))
    assert named_x > 0.4  # the position named is really outside the domain
    assert not out.exists()  # nothing that looks like a result
    failure = tmp_path / "case" / "forces_failure.nc"
    assert str(failure) in proc.stderr
    with pytest.raises(IncompleteOutputError):
        read_series(failure)
    ds = read_series(failure, allow_incomplete=True)
    assert ds.attrs["complete"] == "false" and "left the domain" in ds.attrs["failure"]
    assert ds.attrs["failure_step"] == int(m.group(2))
    assert ds.particle_named.values[named_id] == 1
    assert ds.particle_active.values[named_id] == 0
    assert ds.particle_x.values[named_id] == pytest.approx(named_x, abs=1e-3)
    # the series recorded up to the failure are kept
    assert ds.time.size > 10 and float(ds.time.values[-1]) <= float(m.group(1))


@pytest.fixture()
def small_tank():
    scene = still_tank(width=0.3, depth=0.16, dx=0.02, end_time=1.0,
                       physics={"settle_time": 0.0})
    return scene


def _solver(scene, **param_changes):
    solver, _ = build_solver(scene, threads=1)
    if param_changes:
        params = dataclasses.replace(solver.params, **param_changes)
        st = solver.fluid_state()
        solver = Solver(params, st["x"], st["z"], st["rho"], st["mass"], solver.walls,
                        solver.domain, threads=1)
    return solver


def test_non_finite_state_names_the_particles(small_tank):
    solver = _solver(small_tank)
    # two particles on the same spot: the kernel gradient of a zero-length pair is undefined
    solver.x[7], solver.z[7] = solver.x[8], solver.z[8]
    ids = {int(solver.particle_id[7]), int(solver.particle_id[8])}
    with pytest.raises(SimulationError, match=r"non-finite state") as info:
        for _ in range(3):
            solver.step()
    assert ids <= set(info.value.diagnostic["particles"])
    assert info.value.diagnostic["step"] >= 1


def test_collapsing_time_step_stops_the_run(small_tank):
    # a floor at 95 % of the initial acoustic step: the first strong velocity of the
    # spreading water reduces dt below it
    scene = still_tank(width=0.6, depth=0.3, dx=0.02, end_time=1.0,
                       physics={"settle_time": 0.0})
    solver = _solver(scene, dt_collapse_ratio=0.95)
    # a dam break: take the right half of the water away by moving it above the left half
    solver.w[:] = 0.0
    solver.u[solver.x > 0.3] = -2.0
    with pytest.raises(SimulationError, match=r"time step collapsed to .* largest acceleration "
                       r"at particle #\d+ at \(") as info:
        solver.run(0.5)
    assert info.value.diagnostic["dt"] < 0.95 * 0.2 * solver.params.smoothing_length / \
        solver.params.ref_sound_speed


def test_mass_drift_is_detected(small_tank):
    solver = _solver(small_tank)
    solver.step()
    solver.mass[3] *= 1.001  # what a wrong permutation or a lost particle would do
    with pytest.raises(SimulationError, match="fluid mass drift"):
        solver.step()


def test_particle_count_drift_is_detected(small_tank):
    solver = _solver(small_tank)
    solver.step()
    solver.active[5] = False  # a particle switched off without being counted as escaped
    with pytest.raises(SimulationError, match="particle count drift"):
        solver.step()


def test_an_escape_under_the_limit_is_logged_with_its_reason(tmp_path, small_tank):
    # the run goes on (limit: 0.1 % of the particles, at least 1), but says what escaped
    from sphflume.flume.run import FlumeRun

    path = write_scene(dataclasses.replace(
        small_tank, run=dataclasses.replace(small_tank.run, end_time=0.02)), tmp_path / "t.yaml")
    messages = []
    job = FlumeRun(path, tmp_path / "forces.nc", progress=False, log=messages.append)
    particle = int(job.solver.particle_id[0])
    job.solver.x[0] = 100.0  # out of the domain: excluded at the next sort
    job.run()
    lines = [m for m in messages if "escaped in all" in m]
    assert len(lines) == 1, messages
    assert re.search(rf"step 0: 1 fluid particle\(s\) left the domain through its x_max end "
                     rf"\(x > [0-9.]+ m\): #{particle} at \(100, "
                     r".*; 1 escaped in all \(limit 1\)", lines[0]), lines[0]
    attrs = read_series(tmp_path / "forces.nc").attrs
    assert (attrs["escaped_total"], attrs["escaped_x_max"], attrs["escaped_top"],
            attrs["escaped_density"]) == (1, 1, 0, 0)
