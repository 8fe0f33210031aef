"""Physically inconsistent scenes and configs: each document provokes one check, whose error or
warning must name the field and the value (docs/scene.md, "Checks", says which is which)."""
import copy
import subprocess
import sys
import warnings

import pytest
import yaml

from sphflume.scene import SceneError, SceneWarning, scene_from_dict
from sphflume.study import ConfigError, load_config, validate_config


def flume(**changes):
    """A flat flume 3 m long, h = 0.3 m, H = 0.1 m, T = 1.3 s, dx = 0.02 m: no warnings."""
    doc = {
        "numerics": {"dx": 0.02},
        "walls": [{"name": "flume", "vertices": [[-0.3, 0.0], [3.0, 0.0], [3.0, 0.6]],
                   "fluid_side": "left"}],
        "fluid": [{"type": "fill", "name": "water", "level": 0.3}],
        "paddle": {"x0": 0.0, "wave": {"height": 0.1, "period": 1.3}},
        "gauges": [{"name": "g1", "x": 1.0}],
        "probes": [{"name": "bed", "x": 1.0, "z": 0.02}],
        "force_panels": [{"name": "end", "start": [3.0, 0.0], "end": [3.0, 0.4]}],
        "run": {"end_time": 5.0, "snapshot_times": [1.0]},
    }
    for key, value in changes.items():
        doc[key] = value
    return doc


def with_(doc, path, value):
    doc = copy.deepcopy(doc)
    target = doc
    for part in path[:-1]:
        target = target[part]
    target[path[-1]] = value
    return doc


def error(doc) -> str:
    with pytest.raises(SceneError) as info:
        scene_from_dict(doc, warn=False)
    return "\n".join(info.value.messages)


def warned(doc) -> str:
    with pytest.warns(SceneWarning) as record:
        scene = scene_from_dict(doc)
    text = "\n".join(str(w.message) for w in record)
    assert all(note in text for note in scene.warnings)
    return "\n".join(scene.warnings)


def test_the_base_flume_loads_without_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        scene = scene_from_dict(flume())
    assert scene.warnings == () and scene.paddle.depth == pytest.approx(0.3)


def test_an_integer_written_as_a_float_is_an_int():
    scene = scene_from_dict(flume(physics={"shepard_every": 30.0}), warn=False)
    assert scene.physics.shepard_every == 30 and isinstance(scene.physics.shepard_every, int)
    assert "physics.shepard_every: 2.5 has the wrong type (allowed: an integer)" in error(
        flume(physics={"shepard_every": 2.5}))


# --- warnings: the run is possible, the result doubtful ---------------------------------------
def test_too_few_particles_per_wave_height_warns():
    msg = warned(with_(flume(), ["numerics", "dx"], 0.03))
    assert "paddle.wave.height: H/dx = 3.33 < 4" in msg


def test_wave_beyond_the_miche_limit_warns():
    # T = 0.5 s at h = 0.3 m: deep water, L = 0.39 m, H_max = 0.142 L = 0.055 m < H = 0.1 m
    msg = warned(with_(flume(), ["paddle", "wave", "period"], 0.5))
    assert "paddle.wave.height: H/L = 0.256 exceeds the Miche limit 0.142 tanh(kh) = 0.142" \
        in msg


def test_depth_limited_breaking_warns():
    msg = warned(with_(flume(), ["paddle", "wave", "height"], 0.25))
    assert "paddle.wave.height: H/h = 0.833 > 0.78" in msg


def test_gauge_over_a_structure_above_the_still_water_level_warns():
    walls = [{"name": "flume", "vertices": [[-0.3, 0], [2.0, 0], [2.0, 0.5], [2.4, 0.5],
                                            [2.4, 0], [3.0, 0], [3.0, 0.6]],
              "fluid_side": "left"}]
    doc = flume(walls=walls, gauges=[{"name": "on_block", "x": 2.2}],
                fluid=[{"type": "fill", "name": "water", "level": 0.3, "x_max": 2.0}],
                force_panels=[])
    msg = warned(doc)
    assert "gauges[0] (on_block).x: 2.2 stands in a solid (wall 'flume') at the still-water " \
           "level 0.3 m" in msg


def test_depths_that_disagree_with_the_water_warn():
    msg = warned(with_(flume(), ["paddle", "depth"], 0.5))
    assert "paddle.depth: 0.5 m differs from water_level - bed at x0 = 0.3 m" in msg
    msg = warned(flume(water_level=0.4))
    assert "water_level: 0.4 m is above the highest fluid surface 0.3 m" in msg


# --- errors: the scene asks for something that cannot happen ---------------------------------
def test_paddle_stroke_behind_the_paddle_must_fit():
    msg = error(with_(flume(), ["walls", 0, "vertices", 0, 0], -0.05))
    assert "paddle: the stroke S = 0.1058 m moves the face back to x = -0.05292 m, but the " \
           "walls start at x = -0.05 m" in msg


def test_paddle_stroke_must_fit_in_front_of_the_structure():
    # a step 0.08 m in front of the paddle: the face travels to S/2 = 0.053 m, plus 2h
    walls = [{"name": "flume", "vertices": [[-0.3, 0], [0.08, 0], [0.08, 0.1], [3.0, 0.1],
                                            [3.0, 0.6]], "fluid_side": "left"}]
    msg = error(flume(walls=walls, force_panels=[], probes=[]))
    assert "paddle: the face sweeps x = -0.05292..0.05292 m (x0 +- S/2, S = 0.1058 m" in msg
    assert "wall 'flume' enters that band (segment [0.08, 0.0] -> [0.08, 0.1])" in msg
    walls[0]["vertices"][1:3] = [[0.2, 0], [0.2, 0.1]]  # 0.2 m away: fits
    scene_from_dict(flume(walls=walls, force_panels=[], probes=[]), warn=False)


def test_paddle_face_below_the_water_level():
    msg = error(with_(flume(), ["paddle", "z_max"], 0.25))
    assert "paddle.z_max: 0.25 is not above water_level = 0.3" in msg


def test_structure_outside_the_domain():
    domain = {"x_min": -0.4, "x_max": 2.5, "z_min": -0.1, "z_max": 1.0}
    msg = error(flume(domain=domain, force_panels=[]))
    assert "walls[0] (flume).vertices[1]: [3.0, 0.0] lies outside the domain " \
           "(x -0.4..2.5, z -0.1..1)" in msg


def test_probe_outside_the_domain_or_inside_a_solid():
    msg = error(with_(flume(), ["probes", 0, "z"], -1.0))
    assert "probes[0] (bed): [1.0, -1.0] lies outside the domain" in msg
    msg = error(with_(flume(), ["probes", 0, "z"], -0.01))
    assert "probes[0] (bed): [1.0, -0.01] lies inside a solid (behind wall 'flume')" in msg
    msg = error(with_(flume(), ["probes", 0], {"name": "back", "x": -0.2, "z": 0.1}))
    assert "probes[0] (back): [-0.2, 0.1] is behind the paddle's rearmost position " \
           "x0 - S/2 = -0.05292 m" in msg
    scene_from_dict(with_(flume(), ["probes", 0, "z"], 0.0), warn=False)  # on the bed: allowed


def test_gauge_outside_the_domain_or_behind_the_paddle():
    assert "gauges[0] (g1).x: 5 lies outside the domain" in error(
        with_(flume(), ["gauges", 0, "x"], 5.0))
    assert "gauges[0] (g1).x: -0.1 is behind the paddle (allowed: x > paddle.x0 = 0)" in error(
        with_(flume(), ["gauges", 0, "x"], -0.1))


def test_force_panel_probes_outside_the_domain_or_inside_a_solid():
    domain = {"x_min": -0.4, "x_max": 3.1, "z_min": -0.1, "z_max": 1.0}
    msg = error(flume(domain=domain, force_panels=[
        {"name": "bed", "start": [1.0, 0.0], "end": [1.2, 0.0], "offset": 1.5}]))
    assert "force_panels[0] (bed).offset: probe 0 at [1.01, 1.5], 1.5 m from the wall, lies " \
           "outside the domain" in msg
    # a block 0.1 m wide at x = 2: a panel on its rear face offset 1 m crosses the end wall
    walls = [{"name": "flume", "vertices": [[-0.3, 0], [2.0, 0], [2.0, 0.5], [2.1, 0.5],
                                            [2.1, 0], [3.0, 0], [3.0, 0.6]],
              "fluid_side": "left"}]
    panel = {"name": "rear", "start": [2.1, 0.0], "end": [2.1, 0.4], "offset": 1.0}
    msg = error(flume(walls=walls, force_panels=[panel]))
    assert "force_panels[0] (rear).offset: probe 0 at [3.1, 0.01], 1 m from the wall, lies " \
           "inside a solid (behind wall 'flume')" in msg
    panel["offset"] = 0.02
    scene = scene_from_dict(flume(walls=walls, force_panels=[panel]), warn=False)
    assert scene.force_panels[0].normal == pytest.approx((1.0, 0.0))


def test_snapshots_after_the_end_of_the_run():
    msg = error(with_(flume(), ["run", "snapshot_times"], [1.0, 6.0]))
    assert "run.snapshot_times: [6.0] are after run.end_time = 5 s (allowed: times <= " \
           "end_time)" in msg
    msg = error(with_(flume(), ["run", "snapshot_windows"],
                      [{"start": 4.0, "end": 7.0, "interval": 0.5}]))
    assert "run.snapshot_windows[0]: end = 7 s is after run.end_time = 5 s" in msg


# --- study config ------------------------------------------------------------------------
def tiny_config(root):
    return yaml.safe_load((root / "tests" / "data" / "tiny_config.yaml").read_text())


def config_error(config) -> str:
    with pytest.raises(ConfigError) as info:
        validate_config(config)
    return "\n".join(info.value.messages)


def test_analysis_window_longer_than_the_run(root):
    config = tiny_config(root)
    end_time = config["resolution"]["end_time"]
    config["analysis"]["window"] = [1.0, end_time + 0.5]
    assert (f"analysis.window: [1.0, {end_time + 0.5}] ends after resolution.end_time = "
            f"{end_time:g} s (allowed: end <= {end_time:g}") in config_error(config)
    config["analysis"]["window"] = [2.5, 2.0]
    assert "analysis.window: [2.5, 2.0] does not start before it ends" in config_error(config)
    # the defaults count too: end_time 10 s with the default window [8, 20]
    assert "analysis.window: [8.0, 20.0] ends after resolution.end_time = 10 s" in config_error(
        {"cases": [{"id": "a", "d": 0.3, "H": 0.1}], "resolution": {"end_time": 10.0}})


def test_case_depth_outside_the_breakwater(root):
    config = tiny_config(root)
    config["cases"][1]["d"] = 0.15
    assert "cases[1].d: 0.15 m is outside the breakwater's range (allowed: " \
           "geometry.mound_height = 0.181 < d < geometry.wall_crest = 0.566 m" in config_error(
               config)
    config = tiny_config(root)
    config["grid"] = {"enabled": True, "d": [0.3, 0.6], "H": [0.1]}
    assert "grid.d[1]: 0.6 m is outside" in config_error(config)


def test_config_duplicate_ids_and_no_cases(root):
    config = tiny_config(root)
    config["cases"][1]["id"] = config["cases"][0]["id"]
    assert "cases[1]: case id 'd0.326_H0.12' (d=0.206, H=0.12) is already used by cases[0]" \
        in config_error(config)
    assert "cases: no cases" in config_error({"study": "empty"})


def test_load_config_fills_defaults_and_names_bad_keys(root, tmp_path):
    config = load_config(root / "tests" / "data" / "tiny_config.yaml")
    assert config["geometry"]["toe_x"] == pytest.approx(3.62)
    # the tiny config's first case belongs to both series (tests/data/tiny_config.yaml)
    assert config["cases"][0]["series"] == ["depth", "height"]
    assert config["snapshots"]["periods"] == 2.0
    bad = tmp_path / "bad.yaml"
    bad.write_text("cases: [{id: a, d: 0.3, H: 0.1}]\nresolution: {dx: 4e-3}\n")
    with pytest.raises(ConfigError) as info:
        load_config(bad)
    (line,) = info.value.lines()
    assert line.startswith(f"{bad}: resolution.dx: '4e-3' has the wrong type (allowed: a "
                           f"number; YAML 1.1 readers")


# --- command line ----------------------------------------------------------------------------
def _cli(*args, cwd):
    return subprocess.run([sys.executable, "-m", "sphflume", *args], capture_output=True,
                          text=True, cwd=cwd, timeout=120)


def test_cli_run_bad_scene_exits_2_with_one_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(with_(flume(), ["numerics", "dx"], -0.01)))
    out = _cli("run", str(bad), "-o", str(tmp_path / "x.nc"), cwd=tmp_path)
    assert out.returncode == 2
    assert out.stderr.strip().splitlines() == [
        f"sphflume run: {bad}: numerics.dx: -0.01 is out of range (allowed: > 0)"]
    assert "Traceback" not in out.stderr and not (tmp_path / "x.nc").exists()
    # a cross-field error (the stroke) the same way
    bad.write_text(yaml.safe_dump(with_(flume(), ["walls", 0, "vertices", 0, 0], -0.05)))
    out = _cli("run", str(bad), "-o", str(tmp_path / "x.nc"), cwd=tmp_path)
    assert out.returncode == 2 and len(out.stderr.strip().splitlines()) == 1
    assert out.stderr.startswith(f"sphflume run: {bad}: paddle: the stroke S = 0.1058 m")


def test_cli_run_unreadable_scene_and_bad_threads(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("numerics: {dx: [\n")
    out = _cli("run", str(bad), "-o", "x.nc", cwd=tmp_path)
    assert out.returncode == 2 and "Traceback" not in out.stderr
    assert out.stderr.startswith(f"sphflume run: {bad}: YAML syntax error")
    good = tmp_path / "good.yaml"
    good.write_text(yaml.safe_dump(flume()))
    out = _cli("run", str(good), "-o", "x.nc", "--threads", "0", cwd=tmp_path)
    assert out.returncode == 2 and out.stderr.strip() == \
        "sphflume run: --threads must be >= 1, got 0"
    out = _cli("run", str(tmp_path / "missing.yaml"), "-o", "x.nc", cwd=tmp_path)
    assert out.returncode == 2 and "scene file not found" in out.stderr


def test_cli_scene_check_and_config_errors(tmp_path, root):
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(with_(flume(), ["probes", 0, "z"], -0.01)))
    out = _cli("scene", "check", str(bad), cwd=tmp_path)
    assert out.returncode == 2 and "Traceback" not in out.stderr
    assert out.stderr.strip() == (f"sphflume scene check: {bad}: probes[0] (bed): [1.0, -0.01] "
                                  f"lies inside a solid (behind wall 'flume') (allowed: a point "
                                  f"in the fluid or on a wall)")
    config = tmp_path / "config.yaml"
    config.write_text("cases: [{id: a, d: 0.3, H: 0.1}]\nresolution: {end_time: 5.0}\n")
    out = _cli("scene", "breakwater", "--d", "0.3", "--H", "0.1", "--dx", "0.04", "--config",
               str(config), "-o", str(tmp_path / "s.yaml"), cwd=tmp_path)
    assert out.returncode == 2 and "Traceback" not in out.stderr
    assert out.stderr.strip() == (f"sphflume scene breakwater: {config}: analysis.window: "
                                  f"[8.0, 20.0] ends after resolution.end_time = 5 s (allowed: "
                                  f"end <= 5; the run has no data after it)")


def test_cli_run_into_a_directory_stops_before_the_run(tmp_path):
    # it used to run the whole scene and then fail at the output's final rename
    scene = tmp_path / "tank.yaml"
    assert _cli("scene", "tank", "--dx", "0.05", "-o", str(scene), cwd=tmp_path).returncode == 0
    out = _cli("run", str(scene), "-o", str(tmp_path), cwd=tmp_path)
    assert out.returncode == 2 and "Traceback" not in out.stderr
    assert out.stderr.strip() == (f"sphflume run: -o {tmp_path} is a directory; give the output "
                                  f"file, e.g. -o {tmp_path / 'forces.nc'}")


def test_cli_analyse_a_file_that_is_not_netcdf(tmp_path, root):
    bad = tmp_path / "forces.nc"
    bad.write_text("not a netCDF file\n")
    out = _cli("analyse", str(bad), "--config", str(root / "config" / "config.yaml"), "--case",
               "d0.326_H0.12", "-o", str(tmp_path / "out"), cwd=tmp_path)
    assert out.returncode == 2 and "Traceback" not in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1
    assert out.stderr.startswith(f"sphflume analyse: error: cannot read {bad} as netCDF")


@pytest.mark.parametrize("command, args, message", [
    ("breakwater", ["--d", "0.326", "--H", "0.12", "--dx", "0"],
     "composite_breakwater: dx = 0.0 is out of range (allowed: a finite number > 0)"),
    ("breakwater", ["--d", "0.326", "--H", "0.12", "--dx", "nan"],
     "composite_breakwater: dx = nan is out of range (allowed: a finite number > 0)"),
    ("breakwater", ["--d", "0.326", "--H", "0.12", "--dx", "0.02", "--T", "0"],
     "composite_breakwater: T = 0.0 is out of range (allowed: a finite number > 0)"),
    ("flat", ["--depth", "0.3", "--H", "0.05", "--T", "1.3", "--dx", "0.02", "--length", "-1"],
     "flat_flume: length = -1.0 is out of range (allowed: a finite number > 0)"),
    ("tank", ["--width", "0", "--dx", "0.02"],
     "still_tank: width = 0.0 is out of range (allowed: a finite number > 0)"),
])
def test_cli_scene_generators_name_a_bad_size(tmp_path, command, args, message):
    # a zero spacing used to end in a ZeroDivisionError traceback, a NaN in "cannot convert
    # float NaN to integer": the generators check their sizes first and name the argument
    out = _cli("scene", command, *args, "-o", str(tmp_path / "s.yaml"), cwd=tmp_path)
    assert out.returncode == 2 and "Traceback" not in out.stderr
    assert out.stderr.strip() == f"sphflume scene {command}: {message}"
    assert not (tmp_path / "s.yaml").exists()


def test_a_shared_multi_thread_run_is_warned_about():
    # numba's OpenMP threads spin while they wait: two 2-thread runs on 2 cores were > 20x
    # slower than one alone; one thread per run, or a machine to itself, is not warned about
    from sphflume.commands.run import runnable_besides_this, sharing_warning
    message = sharing_warning(threads=2, cpus=2, others=2)
    assert message and "--threads 1" in message and "2 other task(s)" in message
    assert sharing_warning(threads=1, cpus=2, others=3) is None
    assert sharing_warning(threads=2, cpus=2, others=0) is None
    assert sharing_warning(threads=2, cpus=4, others=2) is None
    assert runnable_besides_this(samples=1) >= 0
