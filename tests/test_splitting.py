"""Particle splitting (refinement, Neves et al. 2013): the split formula, daughters near walls,
a still tank split during the run, checkpoint/resume across the split, scene fields."""
import math

import numpy as np
import pytest
import xarray as xr

from sphflume.flume.refine import push_off_walls, wall_segments_now
from sphflume.flume.run import FlumeRun, run_scene
from sphflume.scene import SceneError, geometry, scene_from_dict, scene_to_dict, write_scene
from sphflume.scene.breakwater import flat_flume, still_tank
from sphflume.scene.lattice import lattice_indices, lattice_positions
from sphflume.scene.loader import dump_scene
from sphflume.sph.splitting import DAUGHTER_OFFSETS, fine_spacing, split_particles


def _mothers(n=500, seed=1):
    rng = np.random.default_rng(seed)
    return dict(x=rng.uniform(0, 2, n), z=rng.uniform(0, 0.5, n), u=rng.normal(0, 0.3, n),
                w=rng.normal(0, 0.3, n), rho=rng.uniform(995, 1010, n),
                mass=1000 * 0.02**2 * rng.uniform(0.98, 1.02, n))


@pytest.mark.parametrize("k", [2, 3, 4])
def test_split_conserves_mass_momentum_and_volume(k):
    m = _mothers()
    d = split_particles(m["x"], m["z"], m["u"], m["w"], m["rho"], m["mass"], 0.02, k)
    n = m["x"].size
    assert d["x"].size == k * n and np.array_equal(d["mother"], np.repeat(np.arange(n), k))
    family_mass = d["mass"].reshape(n, k)
    # every family's mass adds up to its mother's to the last bit (exact sum of the floats)
    assert all(math.fsum(row) == mass for row, mass in zip(family_mass, m["mass"]))
    assert math.fsum(d["mass"]) == math.fsum(m["mass"])
    assert np.array_equal(d["u"], np.repeat(m["u"], k)) and np.array_equal(
        d["rho"], np.repeat(m["rho"], k))
    rel = 0.0 if k in (2, 4) else 1e-15  # m/3 is rounded; m/2 and m/4 are exact
    for name, value in (("momentum x", "u"), ("momentum z", "w")):
        total = math.fsum(d["mass"] * d[value])
        assert total == pytest.approx(math.fsum(m["mass"] * m[value]), rel=rel, abs=0), name
    volume = math.fsum(d["mass"] / d["rho"])
    assert volume == pytest.approx(math.fsum(m["mass"] / m["rho"]), rel=rel, abs=0)
    # the daughters' centre of mass is the mother's position
    cx = (family_mass * d["x"].reshape(n, k)).sum(axis=1) / family_mass.sum(axis=1)
    assert np.allclose(cx, m["x"], rtol=0, atol=1e-12)


@pytest.mark.parametrize("k", [2, 3, 4])
def test_daughters_stay_in_the_mothers_cell(k):
    offsets = DAUGHTER_OFFSETS[k]
    assert np.all(np.abs(offsets) < 0.5)  # inside the mother's dx cell, on both axes
    assert np.allclose(offsets.mean(axis=0), 0.0, atol=1e-15)
    # the family's nearest-neighbour distance is the fine spacing dx / sqrt(k)
    gaps = [np.hypot(*(a - b)) for i, a in enumerate(offsets) for b in offsets[i + 1:]]
    assert min(gaps) == pytest.approx(fine_spacing(1.0, k) if k != 3 else 1 / math.sqrt(3))


def test_four_daughters_of_a_lattice_are_the_half_spacing_lattice():
    dx = 0.04
    i, j = lattice_indices(0.0, 0.4, 0.0, 0.2, dx)
    x, z = lattice_positions(i, j, dx)
    one = np.ones_like(x)
    d = split_particles(x, z, 0 * one, 0 * one, 1000 * one, 1000 * dx**2 * one, dx, 4)
    fi, fj = lattice_indices(0.0, 0.4, 0.0, 0.2, dx / 2)
    fx, fz = lattice_positions(fi, fj, dx / 2)
    got = sorted(zip(np.round(d["x"], 12), np.round(d["z"], 12)))
    assert got == sorted(zip(np.round(fx, 12), np.round(fz, 12)))
    assert np.all(d["mass"] == 1000 * dx**2 / 4)


def test_bad_number_of_daughters():
    with pytest.raises(ValueError, match="daughters must be one of"):
        split_particles([0.0], [0.0], [0.0], [0.0], [1000.0], [1.0], 0.02, 5)


def test_daughters_of_mothers_next_to_walls_stay_out_of_the_walls():
    scene = still_tank(1.0, 0.3, 0.04, end_time=1.0, refinement={"split_time": 0.5},
                       warn=False)
    dx = 0.04
    # mothers hugging the bed, the walls and the corners, some nearer than dx/4 to a wall
    xs = [0.5, 0.3, 0.005, 0.995, 0.008, 0.992, 0.03, 0.5]
    zs = [0.004, 0.009, 0.15, 0.2, 0.006, 0.007, 0.03, 0.15]
    one = np.ones(len(xs))
    d = split_particles(xs, zs, one, 0 * one, 1000 * one, 0.4 * one, dx, 4)
    segments = wall_segments_now(scene)
    clearance = scene.numerics.wall_clearance * fine_spacing(dx, 4)
    x, z, moved = push_off_walls(d["x"], d["z"], d["mother"], segments, clearance)
    a, b, side = segments
    assert np.all(geometry.on_fluid_side(x, z, a, b, side, min_distance=clearance * (1 - 1e-6)))
    assert moved == 6  # all but the mother in the middle and the one 3 dx/4 off the corner
    # families keep their shape (each moved as a whole)
    shift_x = (x - d["x"]).reshape(-1, 4)
    shift_z = (z - d["z"]).reshape(-1, 4)
    assert np.allclose(shift_x, shift_x[:, :1]) and np.allclose(shift_z, shift_z[:, :1])
    assert np.all(shift_x[[6, 7]] == 0) and np.all(shift_z[[6, 7]] == 0)
    assert np.all(shift_z[[0, 1]] > 0) and np.all(shift_x[[0, 1]] == 0)  # up, off the bed
    assert np.all(shift_x[4] > 0) and np.all(shift_z[4] > 0)  # out of the corner


# --------------------------------------------------------------------- still tank, in the run
TANK = dict(width=0.4, depth=0.3, end_time=0.9, settle_time=0.3)
SPLIT_TIME = 0.45
WINDOW = (0.65, 0.9)


def _run_tank(tmp, name, dx, refinement):
    scene = still_tank(TANK["width"], TANK["depth"], dx, end_time=TANK["end_time"],
                       refinement=refinement, physics={"settle_time": TANK["settle_time"]},
                       warn=False)
    path = write_scene(scene, tmp / f"{name}.yaml")
    result = run_scene(path, tmp / name / "forces.nc", threads=1, progress=False)
    return result, xr.open_dataset(result.forces_path, decode_timedelta=False)


@pytest.fixture(scope="module")
def tanks(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("tanks")
    split = _run_tank(tmp, "split", 0.04, {"split_time": SPLIT_TIME, "daughters": 4})
    fine = _run_tank(tmp, "fine", 0.02, None)
    return split, fine


def _errors(ds, window):
    """(probe pressure error, wall force error, wall force std) relative to hydrostatics."""
    t = ds.time.values
    m = (t >= window[0]) & (t <= window[1])
    z = float(ds.probe_z.values[0])
    p_hydro = 1000 * 9.81 * (TANK["depth"] - z)
    f_hydro = float(ds.hydrostatic_force.values[0])
    p = ds.probe_pressure.values[0, m]
    f = ds.wall_force.values[0, m]
    return (p.mean() - p_hydro) / p_hydro, (f.mean() - f_hydro) / f_hydro, f.std() / f_hydro


def test_still_tank_split_continues_stably_near_the_fine_run(tanks):
    (res_s, split), (res_f, fine) = tanks
    assert split.attrs["complete"] == "true" and res_s.escaped == 0
    assert split.attrs["refinement_split_time_s"] == SPLIT_TIME
    assert split.attrs["refinement_dx_coarse_m"] == 0.04
    assert split.attrs["refinement_dx_fine_m"] == 0.02
    assert split.attrs["refinement_done"] == "true"
    assert split.attrs["n_fluid"] == 4 * split.attrs["refinement_n_fluid_coarse"]
    # the same probes and panel in both runs (laid out for the fine dx from the start)
    assert np.array_equal(split.probe_z.values, fine.probe_z.values)
    assert np.all(np.isfinite(split.wall_force.values))
    p_split, f_split, f_std_split = _errors(split, WINDOW)
    p_fine, f_fine, _ = _errors(fine, WINDOW)
    # Tolerance: the unsplit run at dx = 0.02 m itself reads the bed probe 7.5 % and the wall
    # force 12 % below hydrostatics (the pressure of a WCSPH still water column with these
    # walls is zero about 0.8 dx below the top of the particle volume; the coarse run's 14 %
    # and 24 %). Split in place (relax_time 0) the column rings (acoustic mode, 4 d / c0 =
    # 0.045 s): force std 27 % of hydrostatics over the first 0.1 s, 8 % at the end; with the
    # default relaxation at frozen density 3.2 % and 2.0 % (2026-12-24: 2.7 % and 1.4 %; with
    # physics.barrier_range 0.3 3.0 % and 2.6 %, which fails the last check: docs/scene.md).
    # The window's mean is within 3 % of the fine run's: measured 0.5 % (force) / 0.3 %
    # (probe) in place, 1.9 % / 1.4 % relaxed (2026-12-24: 1.6 % / 0.7 %).
    assert abs(p_split - p_fine) < 0.03, (p_split, p_fine)
    assert abs(f_split - f_fine) < 0.03, (f_split, f_fine)
    # the ringing decays
    _, _, std_early = _errors(split, (SPLIT_TIME, SPLIT_TIME + 0.1))
    assert f_std_split < std_early
    _, _, std_late = _errors(split, (WINDOW[1] - 0.1, WINDOW[1]))
    print(f"split: probe {100 * p_split:+.1f} %, force {100 * f_split:+.1f} % (std "
          f"{100 * f_std_split:.1f} %); fine: probe {100 * p_fine:+.1f} %, force "
          f"{100 * f_fine:+.1f} %; force std just after the split {100 * std_early:.1f} %, "
          f"at the end {100 * std_late:.1f} %; wall {res_s.wall_seconds:.1f} s split, "
          f"{res_f.wall_seconds:.1f} s fine")
    assert std_late < 0.7 * std_early


def test_split_daughters_are_in_the_fluid_and_the_snapshot_ids(tmp_path):
    scene = still_tank(TANK["width"], TANK["depth"], 0.04, end_time=0.2,
                       refinement={"split_time": 0.1}, run={"snapshot_times": [0.05, 0.15]},
                       physics={"settle_time": 0.1}, warn=False)
    path = write_scene(scene, tmp_path / "tank.yaml")
    job = FlumeRun(path, tmp_path / "out" / "forces.nc", progress=False)
    job.settle()
    coarse = job.solver
    n_coarse = coarse.n
    mass_before = math.fsum(coarse.mass)
    job.run()
    fine = job.solver
    assert fine.n == 4 * n_coarse and fine.params.dx == 0.02
    assert fine.params.ref_sound_speed == coarse.params.ref_sound_speed  # c0 unchanged
    assert fine.params.smoothing_length == pytest.approx(coarse.params.smoothing_length / 2)
    assert fine.walls.size > coarse.walls.size
    info = job.refine_info
    assert info["n_coarse"] == n_coarse and info["dx_fine"] == 0.02
    a, b, side = wall_segments_now(scene)
    assert np.all(geometry.on_fluid_side(fine.x, fine.z, a, b, side))
    # the mass at the split is the mass before it (the split itself conserves it exactly;
    # the fine solver guards it to 1e-12 from there on)
    assert math.fsum(fine.mass) == pytest.approx(mass_before, rel=1e-13)
    snaps = xr.open_dataset(tmp_path / "out" / "snapshots.nc", decode_timedelta=False)
    assert snaps.sizes["particle"] == 4 * n_coarse
    before, after = snaps.active.values
    assert before.sum() == n_coarse and np.all(before[::4] == 1)  # mother i at index 4 i
    assert after.sum() == 4 * n_coarse
    # the flume-mean level keeps the coarse columns across the split (fewer particles per
    # column would read a rough surface lower): no step at the split
    assert job.level_column_width == pytest.approx(2 * 0.04)
    forces = xr.open_dataset(tmp_path / "out" / "forces.nc", decode_timedelta=False)
    level = forces.flume_level.values
    t = forces.time.values
    step = level[t > 0.1][0] - level[t <= 0.1][-1]
    assert abs(step) < 0.25 * 0.02, step


# --------------------------------------------------------------------- checkpoint / resume
def _flume_with_refinement(tmp_path, split_time, end_time=0.3, checkpoint=0.1,
                           integrator="predictor_corrector", cfl=None, shift_time=0.0):
    doc = scene_to_dict(flat_flume(0.2, 0.04, 1.0, 0.04, length=1.2, end_time=end_time,
                                   warn=False))
    doc["refinement"] = {"split_time": split_time, "daughters": 4, "shift_time": shift_time}
    doc["physics"]["settle_time"] = 0.0
    doc["run"]["checkpoint_interval"] = checkpoint
    doc["numerics"]["integrator"] = integrator
    if cfl is not None:
        doc["numerics"]["cfl"] = cfl
    scene = scene_from_dict(doc, warn=False)
    return write_scene(scene, tmp_path / "flume.yaml")


@pytest.mark.parametrize("split_time, stop_at, refined, integrator, shift_time", [
    (0.15, 0.15, True, "predictor_corrector", 0.0),
    (0.15, 0.05, False, "predictor_corrector", 0.0),
    (0.15, 0.15, True, "verlet", 0.0),  # Verlet's n-1 state and last step cross the split too
    (0.15, 0.15, True, "predictor_corrector", 0.1)],  # the checkpoint at 0.2 s in the burst
    ids=["checkpoint-after-split", "checkpoint-before-split", "checkpoint-after-split-verlet",
         "checkpoint-in-the-shifting-after-the-split"])
def test_resume_across_the_split_gives_the_same_series(tmp_path, split_time, stop_at, refined,
                                                       integrator, shift_time):
    path = _flume_with_refinement(tmp_path, split_time, integrator=integrator,
                                  shift_time=shift_time)
    full = FlumeRun(path, tmp_path / "full" / "forces.nc", progress=False).run()
    cut = FlumeRun(path, tmp_path / "cut" / "forces.nc", progress=False)
    assert cut.run(stop_at=stop_at) is None
    assert cut.refined == refined  # checkpoints every 0.1 s: at 0.2 s, or at 0.1 s
    resumed = FlumeRun(path, tmp_path / "cut" / "forces.nc", progress=False)
    assert resumed.restore()
    assert resumed.refined == cut.refined
    if resumed.refined:  # a checkpoint after the split resumes at the fine resolution
        assert resumed.solver.params.dx == 0.02 and resumed.solver.n == cut.solver.n
        # and with the shifting after the split where it was (on until 0.25 s)
        assert resumed.solver.params.particle_shifting == (0.2 if shift_time else 0.0)
        assert resumed.solver.params.particle_shifting_until == (
            split_time + shift_time if shift_time else math.inf)
    assert resumed.solver.params.integrator == integrator
    resumed.run()
    a = xr.open_dataset(full.forces_path, decode_timedelta=False)
    b = xr.open_dataset(tmp_path / "cut" / "forces.nc", decode_timedelta=False)
    assert np.array_equal(a.time.values, b.time.values)
    assert np.array_equal(a.gauge_elevation.values, b.gauge_elevation.values)
    assert np.array_equal(a.paddle_position.values, b.paddle_position.values)
    assert np.array_equal(a.paddle_velocity.values, b.paddle_velocity.values)
    for key in ("refinement_split_time_s", "refinement_n_fluid_fine", "n_fluid", "steps"):
        assert a.attrs[key] == b.attrs[key], key
    # the paddle moves on smoothly through the split: no jump in its velocity
    t = a.time.values
    i = int(np.searchsorted(t, split_time))
    v = a.paddle_velocity.values
    assert abs(v[i + 1] - v[i]) < 5 * np.max(np.abs(np.diff(v[: i])))


@pytest.mark.parametrize("cfl, fine_cfl", [(0.3, 0.2), (0.15, 0.15)])
def test_the_fine_phase_runs_at_most_at_the_refinement_cfl(tmp_path, cfl, fine_cfl):
    # the split state lost particles to the density limits at CFL 0.3 with Verlet (the
    # breakwater under waves, docs/refinement.md): after the split the CFL number is capped
    path = _flume_with_refinement(tmp_path, 0.05, end_time=0.08, integrator="verlet", cfl=cfl)
    job = FlumeRun(path, tmp_path / "run" / "forces.nc", progress=False)
    assert job.solver.params.cfl == cfl
    job.run()
    assert job.refined and job.solver.params.cfl == fine_cfl and job.solver.params.dx == 0.02
    ds = xr.open_dataset(tmp_path / "run" / "forces.nc", decode_timedelta=False)
    assert ds.attrs["refinement_cfl_fine"] == fine_cfl


# --------------------------------------------------------------------- scene fields
def _tank_doc(**refinement):
    # probes and panel laid out for the fine dx (a coarse panel fails the fine spacing check)
    doc = scene_to_dict(still_tank(1.0, 0.3, 0.04, end_time=1.0,
                                   refinement={"split_time": 0.5, "daughters": 4}, warn=False))
    doc["refinement"] = refinement
    return doc


@pytest.mark.parametrize("refinement, field, allowed", [
    ({"split_time": 1.0}, "refinement.split_time", "split_time < end_time"),
    ({"split_time": 2.0, "daughters": 4}, "refinement.split_time", "split_time < end_time"),
    ({"split_time": 0.5, "daughters": 5}, "refinement.daughters", "allowed: 2, 3, 4"),
    ({"split_time": -0.5}, "refinement.split_time", "> 0"),
    ({"daughters": 4}, "refinement", "split_time"),
    ({"split_time": 0.5, "factor": 2}, "refinement", "factor"),
    ({"split_time": 0.5, "max_cfl": 0.0}, "refinement.max_cfl", "> 0"),
    ({"split_time": 0.5, "max_cfl": 1.5}, "refinement.max_cfl", "<= 1"),
    ({"split_time": 0.5, "relax_time": -0.01}, "refinement.relax_time", ">= 0"),
    ({"split_time": 0.5, "relax_time": 2.0}, "refinement.relax_time", "<= 1"),
    ({"split_time": 0.5, "shift_time": -0.1}, "refinement.shift_time", ">= 0"),
    ({"split_time": 0.5, "shift_coefficient": 0.0}, "refinement.shift_coefficient", "> 0"),
])
def test_bad_refinement_fields_are_named(refinement, field, allowed):
    with pytest.raises(SceneError) as info:
        scene_from_dict(_tank_doc(**refinement), warn=False)
    text = "\n".join(info.value.messages)
    assert field in text and allowed in text, text


def test_refinement_round_trips_and_sets_the_measurement_spacing():
    scene = scene_from_dict(_tank_doc(split_time=0.5, daughters=4.0), warn=False)
    assert scene.refinement.daughters == 4 and isinstance(scene.refinement.daughters, int)
    assert scene.measurement_dx == 0.02
    again = scene_from_dict(scene_to_dict(scene), warn=False)
    assert again == scene
    assert scene.refinement.relax_time == 0.03  # the default
    in_place = scene_from_dict(_tank_doc(split_time=0.5, relax_time=0.0), warn=False)
    assert in_place.refinement.relax_time == 0.0
    assert scene_from_dict(scene_to_dict(in_place), warn=False) == in_place  # 0 survives
    burst = scene_from_dict(_tank_doc(split_time=0.5, shift_time=0.3, shift_coefficient=0.1),
                            warn=False)
    assert (burst.refinement.shift_time, burst.refinement.shift_coefficient) == (0.3, 0.1)
    assert scene_from_dict(scene_to_dict(burst), warn=False) == burst
    # a scene without refinement dumps as before (no refinement key) and pays nothing
    plain = still_tank(1.0, 0.3, 0.04, end_time=1.0, warn=False)
    assert plain.refinement is None and "refinement" not in dump_scene(plain)
    assert plain.measurement_dx == 0.04
    three = scene_from_dict(_tank_doc(split_time=0.5, daughters=3), warn=False)
    assert three.measurement_dx == pytest.approx(0.04 / math.sqrt(3))
    assert three.force_panels[0].spacing <= three.measurement_dx


def test_a_run_without_refinement_has_no_refinement_attributes(tmp_path):
    scene = still_tank(0.4, 0.2, 0.04, end_time=0.02, physics={"settle_time": 0.0}, warn=False)
    path = write_scene(scene, tmp_path / "plain.yaml")
    job = FlumeRun(path, tmp_path / "plain" / "forces.nc", progress=False)
    assert job.refinement is None and np.array_equal(job.snapshot_ids, np.arange(job.solver.n))
    job.run()
    ds = xr.open_dataset(tmp_path / "plain" / "forces.nc", decode_timedelta=False)
    assert not any(k.startswith("refinement") for k in ds.attrs)


def test_cli_breakwater_with_a_split(tmp_path):
    from sphflume.cli import main
    from sphflume.scene import load_scene

    out = tmp_path / "split.yaml"
    assert main(["scene", "breakwater", "--d", "0.326", "--H", "0.12", "--dx", "0.04",
                 "--end-time", "3", "--split-time", "1.5", "-o", str(out)]) == 0
    scene = load_scene(out, warn=False)
    assert scene.refinement.split_time == 1.5 and scene.refinement.daughters == 4
    assert scene.numerics.dx == 0.04 and scene.measurement_dx == 0.02
    panel = scene.force_panels[0]
    assert panel.offset == 0.0 and panel.spacing <= 0.02  # on the face, fine spacing
    assert main(["scene", "breakwater", "--d", "0.326", "--H", "0.12", "--dx", "0.04",
                 "--end-time", "3", "--split-time", "3", "-o", str(out)]) == 2


# ------------------------------------------------- relaxation at frozen density after the split
def test_relaxation_at_frozen_density_moves_only_positions_and_calms_the_daughters(tmp_path):
    # a still tank whose coarse lattice is shaken by +-0.15 dx (a disordered coarse fluid, as
    # under waves), split twice from the same state: in place, and relaxed for 0.03 s at
    # frozen density. Measured: the daughters' median acceleration 16.6 m/s^2 in place and
    # 4.2 m/s^2 relaxed (moves: median 2.1 mm, largest 14.8 mm; the breakwater under waves:
    # 14.7 in place, 0.81 in a fine run); mass, density and velocity of every particle, and so
    # momentum and sum m/rho, unchanged
    from sphflume.flume.refine import split_solver

    def fine_of(relax):
        scene = still_tank(0.6, 0.3, 0.04, end_time=1.0, warn=False,
                           physics={"settle_time": 0},
                           refinement={"split_time": 0.5, "relax_time": relax})
        job = FlumeRun(write_scene(scene, tmp_path / f"tank_{relax}.yaml"),
                       tmp_path / f"out_{relax}" / "forces.nc", threads=1, progress=False)
        s = job.solver
        rng = np.random.default_rng(7)
        n = s.n
        s.x[:n] += rng.uniform(-0.15, 0.15, n) * 0.04
        s.z[:n] += rng.uniform(-0.15, 0.15, n) * 0.04
        s.u[:n] = rng.normal(0, 0.01, n)
        s.w[:n] = rng.normal(0, 0.01, n)
        s._sort()
        s._rates()
        return split_solver(scene, s, {})

    def by_id(solver, name):
        n = solver.n
        out = np.empty(n)
        out[solver.particle_id[:n]] = getattr(solver, name)[:n]
        return out

    (plain, info0), (relaxed, info1) = fine_of(0.0), fine_of(0.03)
    assert info0["relaxed_max_move"] == 0.0 and 0.0 < info1["relaxed_max_move"] < 0.02
    for name in ("mass", "rho", "u", "w"):
        assert np.array_equal(by_id(plain, name), by_id(relaxed, name)), name
    assert relaxed.time == plain.time and relaxed.step_count == plain.step_count
    moved = np.hypot(by_id(relaxed, "x") - by_id(plain, "x"),
                     by_id(relaxed, "z") - by_id(plain, "z"))
    assert moved.max() > 0.0
    acc = {k: float(np.median(np.hypot(s.ax[:s.n], s.az[:s.n])))
           for k, s in (("plain", plain), ("relaxed", relaxed))}
    print(f"daughters' median acceleration: in place {acc['plain']:.2f} m/s^2, relaxed "
          f"{acc['relaxed']:.2f} m/s^2; largest move {1000 * info1['relaxed_max_move']:.1f} mm")
    assert acc["relaxed"] < 0.35 * acc["plain"]


def test_shifting_after_the_split_runs_for_shift_time_only(tmp_path, monkeypatch):
    # steps that start in [split_time, split_time + shift_time) shift the daughters; neither
    # the coarse phase, nor the relaxation at frozen density, nor the steps after do
    import inspect

    import sphflume.sph.equations as equations

    calls = []  # (clock, frozen density) of the solver that shifts
    original = equations.shift_particles

    def counting(*args):
        solver = inspect.currentframe().f_back.f_locals["self"]
        calls.append((solver.time, solver._frozen_density, solver.params.dx))
        return original(*args)

    monkeypatch.setattr(equations, "shift_particles", counting)
    path = _flume_with_refinement(tmp_path, 0.05, end_time=0.12, shift_time=0.03)
    job = FlumeRun(path, tmp_path / "run" / "forces.nc", progress=False)
    job.run()
    assert job.refined and job.solver.time == pytest.approx(0.12)
    times = np.array([c[0] for c in calls])
    assert times.size > 10 and not any(c[1] for c in calls)   # none in the relaxation
    assert all(c[2] == 0.02 for c in calls)                    # fine steps only
    assert times.min() == pytest.approx(0.05, abs=1e-12) and times.max() < 0.08
    assert np.all(np.diff(times) > 0)                          # one call per step
    ds = xr.open_dataset(tmp_path / "run" / "forces.nc", decode_timedelta=False)
    assert ds.attrs["refinement_shift_time_s"] == 0.03
    assert ds.attrs["refinement_shift_coefficient"] == 0.2
