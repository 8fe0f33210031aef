"""Scene schema, loader, lattice generation and builders (composite breakwater, flume, tank)."""
import math
import warnings
from dataclasses import fields

import numpy as np
import pytest
import yaml

from sphflume.cli import main as cli_main
from sphflume.scene import (
    SceneError, SceneWarning, dump_scene, load_scene, scene_from_dict, scene_schema,
    scene_to_dict, write_scene,
)
from sphflume.scene import model
from sphflume.scene.breakwater import (
    breakwater_dimensions, breakwater_from_config, composite_breakwater, flat_flume, still_tank,
)
from sphflume.scene.geometry import point_segment_distance
from sphflume.scene.lattice import hydrostatic_density
from sphflume.waves.dispersion import wavelength


def tank_dict(**changes):
    d = {
        "numerics": {"dx": 0.02},
        "walls": [{"name": "tank", "vertices": [[0, 0.75], [0, 0], [1, 0], [1, 0.75]],
                   "fluid_side": "left"}],
        "fluid": [{"type": "fill", "level": 0.5}],
        "run": {"end_time": 1.0},
    }
    d.update(changes)
    return d


def errors_of(data):
    with pytest.raises(SceneError) as info:
        scene_from_dict(data, warn=False)
    return "\n".join(info.value.messages)


def min_wall_distance(scene, x, z):
    a, b, _ = scene.wall_segments(include_paddle=True)
    return point_segment_distance(x, z, a, b).min(axis=1)


# --- breakwater -------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def breakwater():
    return composite_breakwater(0.326, 0.12, 1.3, 0.01, warn=False)


def test_breakwater_dimensions(breakwater):
    dims = breakwater_dimensions()
    assert dims["x_slope_top"] == pytest.approx(3.62 + 3 * 0.181)  # 4.163
    assert dims["x_wall"] == pytest.approx(4.363)
    # the paper's "middle of the slope" at 3.886 m: ours 3.8915, 5.5 mm off
    assert dims["x_shepard"] == pytest.approx(3.8915, abs=1e-12)
    assert dims["x_shepard"] == pytest.approx(3.886, abs=0.006)
    v = breakwater.walls[0].array()
    for point in ([3.62, 0.0], [4.163, 0.181], [4.363, 0.181], [4.363, 0.566]):
        assert np.min(np.hypot(v[:, 0] - point[0], v[:, 1] - point[1])) < 1e-12, point
    assert v[0, 0] < -0.5 * breakwater.make_paddle().stroke  # bed runs behind the paddle
    assert breakwater.shepard_region.x_min == pytest.approx(3.8915)
    # the paddle rests on the lattice line nearest x = 0 that has the caisson face on one too
    assert breakwater.paddle.x0 == pytest.approx(0.003, abs=1e-12)
    assert breakwater.paddle.depth == pytest.approx(0.326)
    assert breakwater.water_level == pytest.approx(0.326)
    assert breakwater.numerics.reference_depth == pytest.approx(0.326)
    assert breakwater.numerics.sound_speed == pytest.approx(16 * math.sqrt(9.81 * 0.326))


def test_breakwater_normals_point_into_the_fluid(breakwater):
    normals = breakwater.walls[0].fluid_normals()
    assert normals[0] == pytest.approx([0.0, 1.0])  # bed
    assert normals[1] == pytest.approx(np.array([-1.0, 3.0]) / math.sqrt(10.0))  # 1:3 slope
    assert normals[2] == pytest.approx([0.0, 1.0])  # berm
    assert normals[3] == pytest.approx([-1.0, 0.0])  # seaward wall face


def test_breakwater_force_panel_and_gauges(breakwater):
    (panel,) = breakwater.force_panels
    assert panel.start == pytest.approx((4.363, 0.181)) and panel.end == pytest.approx((4.363, 0.566))
    assert panel.normal == pytest.approx((-1.0, 0.0))
    assert panel.spacing <= 0.01 and panel.n_probes == 39
    x, z = panel.probe_points()
    # on the wall's face (offset 0): the carried pressure there is the wall's
    assert panel.offset == 0.0
    assert np.allclose(x, 4.363) and z.min() > 0.181 and z.max() < 0.566
    assert panel.weights().sum() == pytest.approx(0.566 - 0.181)
    # still-water force on the wall: rho g dp^2 / 2, dp = d - mound height = 0.145 m
    assert panel.hydrostatic_force(0.326, 1000.0, 9.81) == pytest.approx(
        1000 * 9.81 * 0.145**2 / 2, rel=1e-12)
    names = {g.name: g.x for g in breakwater.gauges}
    L = wavelength(1.3, 0.326)
    x0 = breakwater.paddle.x0  # one wavelength from the paddle; 2L = 4.05 m > toe
    assert names["g_1L"] == pytest.approx(x0 + L) and "g_2L" not in names
    assert names["toe"] == pytest.approx(3.62)
    assert names["ref_2"] - names["ref_1"] == pytest.approx(L / 10)
    assert names["ref_3"] - names["ref_1"] == pytest.approx(L / 4)
    assert names["ref_3"] < 3.62


def test_breakwater_fluid_lattice(breakwater):
    p = breakwater.fluid_particles()
    dx = 0.01
    dist = min_wall_distance(breakwater, p.x, p.z)
    # the lattice and the paddle are shifted in x so that the caisson face (x = 4.363 m) lies
    # on a boundary between the lattice's cells: 3 mm at dx = 0.01 m
    x0, z0 = breakwater.numerics.lattice_origin
    assert (x0, z0) == (pytest.approx(0.003, abs=1e-12), 0.0)
    assert breakwater.paddle.x0 == x0
    # cell-centred lattice: x, z are x0 + (i + 1/2) dx, (j + 1/2) dx, except the nodes that
    # were nearer than dx/2 to a wall off the lattice lines (slope, berm) and were pushed out
    # to dx/2 from it
    on_lattice = (np.isclose(np.round((p.x - x0) / dx - 0.5), (p.x - x0) / dx - 0.5, atol=1e-9)
                  & np.isclose(np.round(p.z / dx - 0.5), p.z / dx - 0.5, atol=1e-9))
    pushed = ~on_lattice
    assert 0 < pushed.sum() < 40
    assert np.allclose(dist[pushed], 0.5 * dx, rtol=1e-6)
    assert np.all(p.x[pushed] > 3.62)  # only on the mound: the bed, the paddle face and the
    # caisson face are lattice lines
    assert p.x.min() == pytest.approx(x0 + 0.005) and p.z.min() == pytest.approx(0.005)
    assert p.z.max() == pytest.approx(0.325)  # cell [0.32, 0.33] has its centre below 0.326
    assert p.x.max() == pytest.approx(4.363 - 0.5 * dx)  # dx/2 from the face, not pushed
    # nothing inside the mound, everything at least dx/2 from every wall and the paddle face
    assert dist.min() >= 0.5 * dx * (1 - 1e-6)
    assert np.any(np.abs(dist - 0.5 * dx) < 1e-12)
    on_slope = (p.x > 3.62) & (p.x < 4.163)
    assert np.all(p.z[on_slope] > (p.x[on_slope] - 3.62) / 3.0)
    assert np.all(p.z[p.x > 4.163] > 0.181)
    # no two particles closer than PUSHED_MIN_SPACING dx
    from scipy.spatial import cKDTree
    gap, _ = cKDTree(np.column_stack([p.x, p.z])).query(np.column_stack([p.x, p.z]), k=2)
    assert gap[:, 1].min() >= 0.5 * dx * (1 - 1e-9)
    # count against the area of the filled cells (up to z = 0.33 m): d x_wall - slope
    # triangle - berm block, over dx^2; dropping the nodes within dx/2 of the mound instead of
    # pushing them out left 38 fewer (0.36 % short, the strip along the mound)
    area = 0.33 * 4.363 - 0.5 * 0.543 * 0.181 - 0.2 * 0.181
    assert p.x.size == 13533
    assert p.x.size == pytest.approx(area / dx**2, rel=0.002)
    # hydrostatic density under the Tait EOS
    b = breakwater.numerics.tait_b
    pressure = b * ((p.density / 1000.0) ** 7 - 1.0)
    assert np.allclose(pressure, 1000 * 9.81 * (0.326 - p.z), rtol=1e-10)


def test_breakwater_round_trip_yaml(tmp_path, breakwater):
    text = dump_scene(breakwater)
    path = write_scene(breakwater, tmp_path / "case" / "scene.yaml", header="test header")
    assert path.read_text().startswith("# test header\n")
    again = load_scene(path, warn=False)
    assert again == breakwater
    assert dump_scene(again) == text
    assert scene_to_dict(again) == yaml.safe_load(text)
    assert not list(tmp_path.joinpath("case").glob("*.tmp"))


def test_breakwater_from_config(root):
    config = yaml.safe_load((root / "config" / "config.yaml").read_text())
    scene = breakwater_from_config(config, 0.246, 0.12, warn=False)
    assert scene.numerics.dx == config["resolution"]["dx"]
    assert scene.run.end_time == config["resolution"]["end_time"]
    assert scene.paddle.wave.period == config["waves"]["period"]
    x_wall = config["geometry"]["toe_x"] + 3.0 * 0.181 + 0.2
    assert scene.force_panels[0].start[0] == pytest.approx(x_wall)
    assert scene.force_panels[0].hydrostatic_force(0.246, 1000, 9.81) == pytest.approx(
        1000 * 9.81 * 0.065**2 / 2)


def test_breakwater_rejects_dry_wall_toe():
    with pytest.raises(ValueError, match="mound_height"):
        composite_breakwater(0.17, 0.12, 1.3, 0.01)


# --- lattice and geometry ------------------------------------------------------------------
def test_tank_lattice_count_spacing_and_clearance():
    scene = still_tank(1.0, 0.5, 0.02, warn=False)
    p = scene.fluid_particles()
    assert p.x.size == 50 * 25
    xs, zs = np.unique(np.round(p.x, 12)), np.unique(np.round(p.z, 12))
    assert np.allclose(np.diff(xs), 0.02) and np.allclose(np.diff(zs), 0.02)
    assert xs[0] == pytest.approx(0.01) and xs[-1] == pytest.approx(0.99)
    assert zs[0] == pytest.approx(0.01) and zs[-1] == pytest.approx(0.49)
    assert min_wall_distance(scene, p.x, p.z).min() == pytest.approx(0.01)
    (panel,) = scene.force_panels
    assert panel.normal == pytest.approx((1.0, 0.0))
    assert panel.hydrostatic_force(0.5, 1000.0, 9.81) == pytest.approx(1000 * 9.81 * 0.25 / 2)


def test_wall_clearance_is_configurable():
    scene = scene_from_dict(tank_dict(numerics={"dx": 0.02, "wall_clearance": 1.0}), warn=False)
    p = scene.fluid_particles()
    assert min_wall_distance(scene, p.x, p.z).min() >= 0.02 - 1e-12
    assert p.x.size == 48 * 24  # the column at each side wall and the bed row are dropped


def test_lattice_jitter_moves_nodes_within_bounds_reproducibly():
    plain = scene_from_dict(tank_dict(), warn=False).fluid_particles()
    jitter = {"dx": 0.02, "lattice_jitter": 0.05}
    a = scene_from_dict(tank_dict(numerics=jitter), warn=False)
    pa = a.fluid_particles()
    pb = scene_from_dict(tank_dict(numerics=jitter), warn=False).fluid_particles()
    pc = scene_from_dict(tank_dict(numerics={**jitter, "lattice_seed": 7}),
                         warn=False).fluid_particles()
    dx_off, dz_off = pa.x - plain.x, pa.z - plain.z
    assert pa.x.size == plain.x.size
    assert np.abs(dx_off).max() <= 0.05 * 0.02 and np.abs(dz_off).max() <= 0.05 * 0.02
    # uniform in [-0.05 dx, 0.05 dx]: the largest offset near the bound, the mean near 0
    assert np.abs(dx_off).max() > 0.9 * 0.05 * 0.02
    assert abs(dz_off.mean()) < 0.1 * 0.05 * 0.02
    assert np.array_equal(pa.x, pb.x) and np.array_equal(pa.z, pb.z)  # seeded
    assert not np.array_equal(pa.x, pc.x)  # another seed, other offsets
    # the hydrostatic density follows the moved heights
    num = a.numerics
    assert np.allclose(pa.density, hydrostatic_density(pa.z, 0.5, num.rest_density,
                                                       num.sound_speed, num.gravity), rtol=1e-14)
    assert min_wall_distance(a, pa.x, pa.z).min() >= 0.01 - 0.05 * 0.02 - 1e-12
    # zero jitter is the lattice itself
    p0 = scene_from_dict(tank_dict(numerics={"dx": 0.02, "lattice_jitter": 0.0}),
                         warn=False).fluid_particles()
    assert np.array_equal(p0.x, plain.x) and np.array_equal(p0.z, plain.z)


def test_lattice_jitter_must_leave_the_wall_clearance():
    text = errors_of(tank_dict(numerics={"dx": 0.02, "lattice_jitter": 0.1,
                                         "wall_clearance": 0.1}))
    assert "numerics.lattice_jitter: 0.1" in text and "wall_clearance = 0.1" in text
    assert "allowed: lattice_jitter < wall_clearance / sqrt(2) = 0.0707" in text
    assert "allowed: lattice_jitter < wall_clearance / sqrt(2) = 0)" in errors_of(
        tank_dict(numerics={"dx": 0.02, "lattice_jitter": 0.01, "wall_clearance": 0.0}))
    scene_from_dict(tank_dict(numerics={"dx": 0.02, "wall_clearance": 0.0}), warn=False)
    assert "numerics.lattice_jitter: 0.3 is out of range" in errors_of(
        tank_dict(numerics={"dx": 0.02, "lattice_jitter": 0.3}))


def test_sloped_wall_clearance_and_side():
    # a 1:2 beach; fluid above it (left of travel towards +x)
    data = tank_dict(walls=[{"name": "beach", "vertices": [[0, 0.6], [0, 0], [0.4, 0], [1.4, 0.5],
                                                           [1.4, 0.6]], "fluid_side": "left"}],
                     fluid=[{"type": "fill", "level": 0.3}])
    scene = scene_from_dict(data, warn=False)
    p = scene.fluid_particles()
    assert min_wall_distance(scene, p.x, p.z).min() >= 0.01 - 1e-12
    assert np.all(p.z > (p.x - 0.4) / 2.0)
    assert p.x.max() < 0.4 + 2 * 0.3  # shoreline at x = 1.0


def test_hydrostatic_density_formula():
    c0, rho0, g = 30.0, 1000.0, 9.81
    b = c0**2 * rho0 / 7
    rho = hydrostatic_density(np.array([0.0, 0.2, 0.5]), 0.5, rho0, c0, g)
    assert rho[-1] == pytest.approx(rho0)
    assert rho[0] == pytest.approx(rho0 * (1 + rho0 * g * 0.5 / b) ** (1 / 7), rel=1e-14)
    assert rho[0] > rho[1] > rho[2]


def test_fluid_rectangles_share_the_lattice_and_do_not_overlap():
    data = tank_dict(fluid=[{"type": "rectangle", "x_min": 0, "x_max": 0.5, "z_min": 0, "z_max": 0.4},
                            {"type": "rectangle", "x_min": 0.3, "x_max": 1.0, "z_min": 0, "z_max": 0.2}])
    scene = scene_from_dict(data, warn=False)
    p = scene.fluid_particles()
    assert p.x.size == 25 * 20 + 25 * 10  # the overlap x in [0.3, 0.5], z < 0.2 is taken once
    pairs = set(zip(np.round(p.x, 9), np.round(p.z, 9)))
    assert len(pairs) == p.x.size
    assert scene.water_level == pytest.approx(0.4)
    # each region's own surface for its hydrostatic density
    right = p.region == 1
    assert np.all(p.density[right] < hydrostatic_density(0.0, 0.4, 1000, scene.numerics.sound_speed, 9.81))


def test_fluid_point_resolves_the_fluid_side():
    walls = [{"vertices": [[0, 0.75], [0, 0], [1, 0], [1, 0.75]], "fluid_point": [0.5, 0.3]}]
    scene = scene_from_dict(tank_dict(walls=walls), warn=False)
    assert scene.walls[0].fluid_side == "left"
    reverse = [{"vertices": [[1, 0.75], [1, 0], [0, 0], [0, 0.75]], "fluid_point": [0.5, 0.3]}]
    scene2 = scene_from_dict(tank_dict(walls=reverse), warn=False)
    assert scene2.walls[0].fluid_side == "right"
    assert scene2.fluid_particles().x.size == scene.fluid_particles().x.size
    bad = [{**walls[0], "fluid_side": "right"}]
    assert "fluid_point [0.5, 0.3] is on the left" in errors_of(tank_dict(walls=bad))


# --- error messages -------------------------------------------------------------------------
def test_error_names_field_value_and_allowed():
    msg = errors_of(tank_dict(numerics={"dx": -0.01}))
    assert "numerics.dx: -0.01 is out of range (allowed: > 0)" in msg
    msg = errors_of(tank_dict(numerics={"dx": "fine"}))
    assert "numerics.dx: 'fine' has the wrong type (allowed: a number)" in msg
    walls = [{"vertices": [[0, 1], [0, 0]], "fluid_side": "up"}]
    assert "walls[0].fluid_side: 'up' is not allowed (allowed: 'left', 'right')" in errors_of(
        tank_dict(walls=walls))
    walls = [{"vertices": [[0, 1], [0, 0]], "fluidside": "left"}]
    msg = errors_of(tank_dict(walls=walls))
    assert "walls[0]: unknown field 'fluidside'" in msg and "fluid_side" in msg
    assert "run: missing required field 'end_time'" in errors_of(tank_dict(run={}))
    assert "fluid[0].type: 'lake' is not allowed" in errors_of(tank_dict(fluid=[{"type": "lake"}]))
    msg = errors_of(tank_dict(fluid=[{"type": "fill", "level": 0.3, "z_max": 1}]))
    assert "fluid[0]: unknown field 'z_max'" in msg
    assert "run.force_rate: 500 is out of range (allowed: >= 1000)" in errors_of(
        tank_dict(run={"end_time": 1, "force_rate": 500}))
    assert "run.gauge_rate: 10 is out of range (allowed: >= 50)" in errors_of(
        tank_dict(run={"end_time": 1, "gauge_rate": 10}))
    msg = errors_of(tank_dict(walls=[{"vertices": [[0, 1]], "fluid_side": "left"}]))
    assert "walls[0].vertices: has 1 item(s) (allowed: at least 2)" in msg


def test_several_errors_are_reported_together():
    data = tank_dict(numerics={"dx": 0}, run={"end_time": -1})
    with pytest.raises(SceneError) as info:
        scene_from_dict(data)
    assert len(info.value.messages) == 2
    assert "2 problems" in str(info.value)


def test_cross_field_errors():
    assert "gauges[0] (g0).x: 3 lies outside the domain" in errors_of(
        tank_dict(gauges=[{"x": 3.0}]))
    assert "probes[0] (deep): [0.5, -2.0] lies outside the domain" in errors_of(
        tank_dict(probes=[{"name": "deep", "x": 0.5, "z": -2.0}]))
    domain = {"x_min": 0, "x_max": 0.8, "z_min": -0.1, "z_max": 1.0}
    assert "walls[0] (tank).vertices[2]: [1.0, 0.0] lies outside the domain" in errors_of(
        tank_dict(domain=domain))
    msg = errors_of(tank_dict(force_panels=[{"start": [0.5, 0.0], "end": [0.5, 0.5]}]))
    assert "force_panels[0] (panel0): start [0.5, 0.0] and end [0.5, 0.5] do not lie on one " \
           "segment of any wall" in msg
    msg = errors_of(tank_dict(force_panels=[{"start": [0, 0], "end": [0, 0.5], "spacing": 0.05}]))
    assert "force_panels[0] (panel0).spacing: 0.05 m is larger than dx = 0.02 m" in msg
    msg = errors_of(tank_dict(force_panels=[{"start": [0, 0], "end": [0, 0.5], "n_probes": 5}]))
    assert "force_panels[0] (panel0).n_probes: 5 probes over 0.5 m" in msg
    assert "gauges[1].name: 'a' is used twice" in errors_of(
        tank_dict(gauges=[{"name": "a", "x": 0.2}, {"name": "a", "x": 0.4}]))
    walls = [{"vertices": [[0, 1], [0, 0], [0, 0]], "fluid_side": "left"}]
    assert "walls[0] (wall0).vertices[2]: repeats the previous vertex" in errors_of(
        tank_dict(walls=walls))
    msg = errors_of(tank_dict(fluid=[{"type": "fill", "level": 0.5, "x_min": 2.0, "x_max": 3.0}]))
    assert "fluid[0] (fluid0)" in msg


def test_paddle_stroke_must_fit():
    flume = flat_flume(0.326, 0.12, 1.3, 0.01, warn=False)
    data = scene_to_dict(flume)
    data["walls"][0]["vertices"][0][0] = -0.02  # bed ends just behind the paddle
    data["domain"] = None
    msg = errors_of(data)
    assert "paddle: the stroke S = 0.1208 m moves the face back to x = -0.06041 m" in msg
    data = scene_to_dict(flume)
    data["domain"]["x_min"] = -0.03
    data["walls"][0]["vertices"][0][0] = -0.03
    msg = errors_of(data)
    assert "does not fit the domain" in msg


def test_warnings_for_coarse_and_breaking_waves():
    with pytest.warns(SceneWarning, match=r"H/dx = 3 < 4"):
        scene = composite_breakwater(0.326, 0.06, 1.3, 0.02)
    assert any("H/dx" in w for w in scene.warnings)
    with pytest.warns(SceneWarning, match=r"H/h = 0.85 > 0.78"):
        flat_flume(0.2, 0.17, 3.0, 0.01)
    with pytest.warns(SceneWarning, match="Miche limit"):
        flat_flume(0.5, 0.1, 0.6, 0.01)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        composite_breakwater(0.326, 0.12, 1.3, 0.01)  # the paper's case: no warning


def test_a_refinement_warns_when_its_coarse_phase_under_resolves_the_water_at_a_panel():
    # the wall panel starts on the berm, 0.326 - 0.181 = 0.145 m below still water
    split = {"split_time": 5.0, "daughters": 4}
    with pytest.warns(SceneWarning, match=r"leaves 3.6 particle rows .* 'wall' .* a coarse "
                                          r"dx <= 0.0322 m"):
        composite_breakwater(0.326, 0.16, 1.3, 0.04, refinement=split)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        composite_breakwater(0.326, 0.16, 1.3, 0.03, refinement=split)  # 4.8 rows
        composite_breakwater(0.326, 0.16, 1.3, 0.04)  # no refinement: no such warning


def test_yaml_12_floats_and_defaults(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(
        "numerics: {dx: 2e-2}\n"
        "physics: {viscosity: 1e-6}\n"
        "walls:\n  - {vertices: [[0, 0.75], [0, 0], [1, 0], [1, 0.75]], fluid_side: left}\n"
        "fluid: [{type: fill, level: 0.5}]\n"
        "run: {end_time: 1}\n")
    scene = load_scene(path, warn=False)
    assert scene.physics.viscosity == 1e-6 and scene.numerics.dx == 0.02
    assert scene.numerics.h_factor == pytest.approx(0.92 * math.sqrt(2))
    assert scene.numerics.cfl == 0.2 and scene.numerics.rest_density == 1000.0
    assert scene.physics.shepard_every == 30 and scene.physics.xsph_epsilon == 0.0
    assert scene.run.force_rate == 1000.0 and scene.run.probe_rate == 1000.0
    assert scene.run.gauge_rate == 50.0
    bad = tmp_path / "bad.yaml"
    bad.write_text("numerics: {dx: [\n")
    with pytest.raises(SceneError, match="YAML syntax error"):
        load_scene(bad)


def _schema_defaults(schema, name):
    return {k: v["default"] for k, v in schema["properties"][name]["properties"].items()
            if "default" in v}


def test_schema_defaults_match_the_model():
    schema = scene_schema()
    for block, cls in (("numerics", model.Numerics), ("physics", model.Physics)):
        defaults = {f.name: f.default for f in fields(cls) if f.name != "dx"}
        for key, value in _schema_defaults(schema, block).items():
            assert defaults[key] == pytest.approx(value) or list(defaults[key]) == value, key
    run_defaults = _schema_defaults(schema, "run")
    assert run_defaults["force_rate"] == model.Run.force_rate
    assert run_defaults["gauge_rate"] == model.Run.gauge_rate


def test_paddle_from_scene_and_fill_default_x_min():
    scene = flat_flume(0.326, 0.06, 1.3, 0.01, warn=False)
    paddle = scene.make_paddle()
    assert paddle.stroke == pytest.approx(0.06 / 0.99315, rel=1e-4)
    assert paddle.ramp_time == pytest.approx(2.6) and paddle.drift_time == pytest.approx(2.6)
    data = scene_to_dict(scene)
    del data["fluid"][0]["x_min"]
    again = scene_from_dict(data, warn=False)
    assert again.fluid[0].x_min == 0.0  # defaults to the paddle rest position
    assert again.fluid_particles().x.min() == pytest.approx(0.005)
    face = scene.paddle.face(0.01)
    assert face[:, 0] == pytest.approx([0.01, 0.01]) and face[0, 1] == 0.0
    L = wavelength(1.3, 0.326)
    assert [g.x for g in scene.gauges][:2] == pytest.approx([0.5 * L, L])


def test_shepard_mask_and_snapshots(breakwater):
    mask = breakwater.shepard_mask(np.array([3.0, 3.9, 4.2]), np.array([0.1, 0.1, 0.3]))
    assert mask.tolist() == [False, True, True]
    times = breakwater.run.all_snapshot_times()
    assert times[0] == pytest.approx(40.0 - 1.3) and times[-1] == pytest.approx(40.0)
    assert len(times) == 21


def test_cli_scene_breakwater(tmp_path, capsys):
    out = tmp_path / "scene.yaml"
    rc = cli_main(["scene", "breakwater", "--d", "0.326", "--H", "0.12", "--T", "1.3",
                   "--dx", "0.01", "-o", str(out)])
    assert rc == 0
    scene = load_scene(out, warn=False)
    assert scene == composite_breakwater(0.326, 0.12, 1.3, 0.01, warn=False)
    assert "13533 fluid particles" in capsys.readouterr().out
    assert cli_main(["scene", "check", str(out)]) == 0
    bad = tmp_path / "bad.yaml"
    bad.write_text("numerics: {dx: -1}\nwalls: []\nfluid: []\nrun: {end_time: 1}\n")
    assert cli_main(["scene", "check", str(bad)]) == 2
    assert "numerics.dx" in capsys.readouterr().err


def test_docs_example_loads(root):
    text = (root / "docs" / "scene.md").read_text()
    block = text.split("## Example")[1].split("```yaml\n")[1].split("```")[0]
    scene = scene_from_dict(yaml.safe_load(block), source="docs/scene.md")
    p = scene.fluid_particles()
    assert p.x.min() == pytest.approx(0.005) and p.x.max() < 2.0 + 3 * 0.3
    assert scene.paddle.depth == pytest.approx(0.3) and scene.walls[0].fluid_side == "left"


def test_greedy_spacing_keeps_what_comparing_with_every_kept_point_keeps():
    from sphflume.scene.lattice import _greedy_spaced

    rng = np.random.default_rng(7)
    x, z = rng.uniform(-0.3, 0.2, 600), rng.uniform(0.0, 0.1, 600)
    spacing = 0.012
    kept: list[int] = []
    for k in range(x.size):  # the definition: each point against every point kept before it
        if all(math.hypot(x[k] - x[m], z[k] - z[m]) >= spacing for m in kept):
            kept.append(k)
    keep = _greedy_spaced(x, z, spacing)
    assert np.flatnonzero(keep).tolist() == kept
    assert 0 < keep.sum() < x.size  # the draw exercises both outcomes
