"""Blocks (porous armour as fixed rectangular solids, Didier et al. 2012b): scene fields, loader
checks, wall particles, fluid lattice, the force record and the still-water checks."""
import copy

import numpy as np
import pytest
import xarray as xr

from sphflume.flume.build import build_solver
from sphflume.flume.run import FlumeRun
from sphflume.io import SeriesRecorder
from sphflume.probes import Probes
from sphflume.probes.measure import carried_pressure
from sphflume.scene import SceneError, scene_from_dict, scene_to_dict, write_scene
from sphflume.scene.breakwater import armour_blocks, composite_breakwater
from sphflume.scene.model import BLOCK_FACES
from sphflume.sph.boundary import closed_wall
from sphflume.sph.solver import interpolate

RHO, G = 1000.0, 9.81
DX = 0.025
LEVEL = 0.4
#: fully submerged, clear of the bed (buoyancy rho0 g A), and resting on the bed (the weight of
#: the water column above it, rho0 g (d - z_top) W, downwards); A = 0.02 m^2, W = 0.2 m
FLOAT = {"name": "float", "center": [0.3, 0.2], "width": 0.2, "height": 0.1}
ON_BED = {"name": "bed", "center": [0.75, 0.05], "width": 0.2, "height": 0.1}


def tank(*blocks, dx=DX, **physics):
    return {
        "name": "block_tank",
        "numerics": {"dx": dx},
        "physics": {"sps": False, "shepard_every": 0, **physics},
        "walls": [{"name": "tank", "vertices": [[0, 0.6], [0, 0], [1, 0], [1, 0.6]],
                   "fluid_side": "left"}],
        "fluid": [{"type": "fill", "level": LEVEL}],
        "blocks": [copy.deepcopy(b) for b in blocks],
        "run": {"end_time": 1.0},
    }


def messages(doc):
    with pytest.raises(SceneError) as info:
        scene_from_dict(doc, warn=False)
    return info.value.messages


def buoyancy(block):
    return RHO * G * block["width"] * block["height"]


def column_weight(block):
    top = block["center"][1] + 0.5 * block["height"]
    return RHO * G * (LEVEL - top) * block["width"]


# --- scene fields and loader ----------------------------------------------------------------
def test_blocks_resolve_and_round_trip():
    rotated = {"name": "tilted", "center": [0.5, 0.28], "width": 0.1, "height": 0.05,
               "angle": 30.0, "dry_faces": ["left"], "spacing": 0.01}
    scene = scene_from_dict(tank(FLOAT, ON_BED, rotated), warn=False)
    by_name = {b.name: b for b in scene.blocks}
    assert by_name["float"].spacing == DX and by_name["float"].offset == DX
    assert all(by_name["float"].wetted)
    # the bed block's bottom face lies on the bed: its probes are not wetted, the rest are
    bed = by_name["bed"]
    face = bed.probe_layout()[4]
    assert not any(np.array(bed.wetted)[face == 0]) and all(np.array(bed.wetted)[face != 0])
    tilted = by_name["tilted"]
    face = tilted.probe_layout()[4]
    assert tilted.probes_per_face() == (10, 5, 10, 5)
    assert np.array_equal(np.array(tilted.wetted), face != BLOCK_FACES.index("left"))
    again = scene_from_dict(scene_to_dict(scene), warn=False)
    assert again == scene


def test_contact_is_found_per_probe_on_another_block():
    # a narrow block resting on the middle of the bed block: only the covered part of the
    # bed block's top face is dry, and the narrow block's bottom face
    top = {"name": "top", "center": [0.75, 0.125], "width": 0.1, "height": 0.05}
    scene = scene_from_dict(tank(ON_BED, top), warn=False)
    bed, upper = scene.blocks
    base, _, _, _, face = bed.probe_layout()
    on_top = face == 2
    covered = np.abs(base[:, 0] - 0.75) < 0.05
    assert np.array_equal(~np.array(bed.wetted)[on_top], covered[on_top])
    assert not any(np.array(upper.wetted)[upper.probe_layout()[4] == 0])


def test_scene_without_blocks_pays_nothing():
    doc = tank()
    doc.pop("blocks")
    scene = scene_from_dict(doc, warn=False)
    assert scene.blocks == () and "blocks" not in scene_to_dict(scene)
    rec = SeriesRecorder(1000.0)
    assert "block_force_x" not in rec.specs
    assert "block" not in rec.to_dataset().dims


@pytest.mark.parametrize("change, expected", [
    ({"width": 0.01}, "blocks[0] (float).width: 0.01 m is below numerics.dx"),
    ({"spacing": 0.05}, "blocks[0] (float).spacing: 0.05 m is larger than dx"),
    ({"center": [0.3, 0.04]}, "blocks[0] (float): wall 'tank' (segment [0.0, 0.0] -> [1.0, 0.0]) "
                              "cuts into the block"),
    ({"center": [0.3, -0.2]}, "blocks[0] (float).center: [0.3, -0.2] lies inside a solid "
                              "(behind wall 'tank')"),
    ({"center": [0.3, 0.06]}, "blocks[0] (float).offset: a probe of face 'bottom'"),
    ({"center": [0.75, 0.1]}, "blocks[1] (bed): overlaps blocks[0] (float)"),
    ({"angle": 400}, "blocks[0].angle: 400 is out of range (allowed: <= 360)"),
    ({"dry_faces": ["under"]}, "blocks[0].dry_faces[0]: 'under' is not allowed (allowed: "
                               "'bottom', 'right', 'top', 'left')"),
    ({"colour": "red"}, "blocks[0]: unknown field 'colour'"),
    ({"name": "bed"}, "blocks[1].name: 'bed' is used twice"),
])
def test_bad_blocks_name_the_field(change, expected):
    block = {**FLOAT, **change}
    found = messages(tank(block, ON_BED))
    assert any(m.startswith(expected) for m in found), found
    assert all("allowed" in m or "twice" in m for m in found if m.startswith("blocks")), found


def test_block_outside_the_domain_is_an_error():
    doc = tank({**FLOAT, "center": [0.3, 0.55]})
    doc["domain"] = {"x_min": -0.1, "x_max": 1.1, "z_min": -0.1, "z_max": 0.58}
    found = messages(doc)
    assert any(m.startswith("blocks[0] (float).center: corner [0.4, 0.6] lies outside the "
                            "domain") for m in found), found


def test_missing_block_field_is_named():
    block = {k: v for k, v in FLOAT.items() if k != "height"}
    assert "blocks[0]: missing required field 'height'" in messages(tank(block))


def test_probe_inside_a_block_is_an_error():
    doc = tank(FLOAT)
    doc["probes"] = [{"name": "in", "x": 0.3, "z": 0.2}]
    assert any("lies inside a solid (behind block 'float')" in m for m in messages(doc))


def test_thin_block_warns():
    scene = scene_from_dict(tank({**FLOAT, "height": 0.03}), warn=False)
    assert any("below the kernel support 2h" in w for w in scene.warnings)


# --- geometry: lattice and wall particles -----------------------------------------------------
def test_lattice_leaves_blocks_empty():
    scene = scene_from_dict(tank(FLOAT, ON_BED), warn=False)
    p = scene.fluid_particles()
    clearance = scene.numerics.wall_clearance * DX
    assert not scene.in_blocks(p.x, p.z, clearance * (1 - 1e-6)).any()
    # the rows next to the faces are kept (dx/2 off the face, as at walls)
    assert np.isclose(p.z[(p.x > 0.21) & (p.x < 0.39) & (p.z < 0.15)].max(), 0.15 - 0.5 * DX)


def test_closed_wall_has_fans_at_every_corner_and_no_duplicate():
    scene = scene_from_dict(tank(FLOAT), warn=False)
    wall = scene.blocks[0].wall()
    parts = closed_wall(wall.array(), 0.5 * DX, wall.fluid_side)
    xz = np.round(np.c_[parts.x, parts.z], 12)
    fans = parts.ghost_weight == 0.0
    corners = {tuple(c) for c in np.round(scene.blocks[0].corners(), 12)}
    assert {tuple(c) for c in xz[fans]} == corners
    straight = xz[~fans]
    assert len({tuple(c) for c in straight}) == len(straight)  # the loop's start not twice
    # normals point out of the block: one step along them leaves it
    out = np.c_[parts.x + 1e-3 * parts.normal_x, parts.z + 1e-3 * parts.normal_z]
    assert not scene.blocks[0].contains(out[:, 0], out[:, 1]).any()


def test_closed_wall_fans_carry_the_segment_ends():
    """The first and last particle of each corner fan carry the end of the face they close:
    a unit vector along the face pointing beyond its end, and the face's particle spacing."""
    scene = scene_from_dict(tank(FLOAT), warn=False)
    block = scene.blocks[0]
    parts = closed_wall(block.wall().array(), 0.5 * DX, block.wall().fluid_side)
    ends = parts.end_spacing > 0
    assert ends.sum() == 8 and np.all(parts.ghost_weight[ends] == 0.0)  # two per corner
    ex, ez = parts.end_x[ends], parts.end_z[ends]
    assert np.allclose(np.hypot(ex, ez), 1.0)
    assert np.allclose(ex * parts.normal_x[ends] + ez * parts.normal_z[ends], 0.0, atol=1e-12)
    # back along the face (against e) lies the face, on the block's outline; beyond, outside
    back = np.c_[parts.x[ends] - 1e-3 * ex - 1e-6 * parts.normal_x[ends],
                 parts.z[ends] - 1e-3 * ez - 1e-6 * parts.normal_z[ends]]
    beyond = np.c_[parts.x[ends] + 1e-3 * ex, parts.z[ends] + 1e-3 * ez]
    assert block.contains(back[:, 0], back[:, 1]).all()
    assert not block.contains(beyond[:, 0], beyond[:, 1]).any()
    assert np.allclose(parts.end_spacing[ends], 0.5 * DX)


#: half width and half height of the block the corner and drop tests use, m
BLOCK_HALF = (0.1, 0.05)


def block_walls():
    """The walls of a rectangular block (BLOCK_HALF) with water outside it, spacing dx/2."""
    hw, hh = BLOCK_HALF
    return closed_wall([[0, -hh], [hw, -hh], [hw, hh], [-hw, hh], [-hw, -hh], [0, -hh]],
                       0.5 * DX, "right")


def test_corner_terms_balance_a_lattice_at_rest_round_a_block():
    """A lattice at rest at uniform pressure (p = 1008 Pa) round a block whose faces lie dx/2
    off it: with the corner-aware ghost terms the particles diagonal to the corners are in
    equilibrium (the default terms draw them into the corner at 17 m/s^2); what is left near
    the block is the straight wall's own residual (the ghost rows spread along the wall
    against the fluid's discrete rows, about 1 % of the half-plane term: 0.8 m/s^2 here),
    which the corner terms remove within 2h of a corner."""
    from sphflume.sph.solver import Solver, SolverParams
    from sphflume.validation.tanks import square_lattice

    hw, hh = BLOCK_HALF
    walls = block_walls()
    x, z = square_lattice(-0.25, 0.25, -0.25, 0.25, DX)
    keep = ~((np.abs(x) < hw) & (np.abs(z) < hh))
    x, z = x[keep], z[keep]
    worst = {}
    for corners in (False, True):
        prm = SolverParams(dx=DX, still_water_depth=0.4, still_water_level=1.0, sps=False,
                           shepard_every=0, wall_corner_terms=corners)
        rho = np.full(x.size, 1.001 * prm.rest_density)
        s = Solver(prm, x, z, rho, rho * DX * DX, walls, (-0.3, 0.3, -0.3, 0.3))
        n = s.n_active
        dx_out = np.abs(s.x[:n]) - hw
        dz_out = np.abs(s.z[:n]) - hh
        residual = np.hypot(s.ax[:n], s.az[:n] + prm.gravity)
        diagonal = (dx_out > 0) & (dz_out > 0) & (np.hypot(dx_out, dz_out) < 2 * s._h)
        near = (np.hypot(np.maximum(dx_out, 0), np.maximum(dz_out, 0)) < 2 * s._h)
        worst[corners] = residual[diagonal].max(), residual[near].max()
    assert worst[False][0] > 10.0
    assert worst[True][0] < 0.01 and worst[True][1] < 1.0


def test_walls_do_not_pull_a_drop_into_tension():
    """A lone drop leaving a convex corner along the top face's line reads as receding from
    the other face's ghosts (a drop thrown over a caisson crest lost 5 % of its density per
    step there, went into tension and out of the density range); one leaving a face reads as
    receding from it. The walls' continuity must not take a drop below the rest density, but
    still compresses one that approaches, expands one above rest density, and acts both ways
    on a particle with water round it (the water on a submerged berm edge and in the concave
    corners at the paddle's foot and the wall's toe needs it)."""
    from sphflume.sph.solver import Solver, SolverParams

    hw, hh = BLOCK_HALF
    walls = block_walls()
    prm = SolverParams(dx=DX, still_water_depth=0.4, still_water_level=1.0, sps=False,
                       shepard_every=0, wall_corner_terms=True)
    rho0 = prm.rest_density
    diagonal, in_front = (hw + 0.3 * DX, hh + 0.3 * DX), (hw + 0.3 * DX, hh - 0.6 * DX)

    def wall_rate(position, density, speed, quadrants=0):
        xa, za = [position[0]], [position[1]]
        if quadrants:  # the lattice round it outside the block: 3 quadrants or the one beyond
            for i in range(-4, 5):
                for k in range(-4, 5):
                    if (i, k) != (0, 0) and ((i >= 0 and k >= 0) or (
                            quadrants == 3 and (i >= 0 or k >= 0))):
                        xa.append(position[0] + i * DX)
                        za.append(position[1] + k * DX)
        m = len(xa)
        s = Solver(prm, np.array(xa), np.array(za), np.full(m, density),
                   np.full(m, rho0 * DX * DX), walls, (-0.3, 0.3, -0.3, 0.3),
                   fluid_u=np.full(m, speed), fluid_w=np.zeros(m))
        a = int(np.argmin(np.hypot(s.x[:m] - position[0], s.z[:m] - position[1])))
        return float(s.drho_dt[a])  # moving as one, the fluid pairs add (almost) nothing

    assert wall_rate(diagonal, rho0, 2.5) == 0.0  # kg/m^3/s; without the limit -3.2e4
    assert wall_rate(in_front, rho0, 2.5) == 0.0
    assert wall_rate(diagonal, 1.01 * rho0, 2.5) < -1000.0
    assert wall_rate(in_front, 1.01 * rho0, 2.5) < -100.0
    assert wall_rate(diagonal, rho0, -2.5) > 1000.0
    assert wall_rate(diagonal, rho0, 2.5, quadrants=3) < -1000.0
    # a quarter of a kernel's water (as in a concave corner) is water, not a drop
    assert wall_rate(diagonal, rho0, 2.5, quadrants=1) < -1000.0
    # no switch at rest density: just above it the walls take a drop down to rho0 over the
    # step and no further (the solver's first rates: the nominal step CFL h / c0). A switch
    # let one-row layers in a corner cross rho0 and back every step
    step = prm.cfl * prm.smoothing_length / prm.ref_sound_speed
    assert -1.0 < wall_rate(diagonal, rho0 * (1.0 + 1e-7), 2.5) < 0.0
    assert wall_rate(diagonal, 1.001 * rho0, 2.5) == pytest.approx(-0.001 * rho0 / step,
                                                                    rel=1e-9)


@pytest.mark.parametrize("integrator", ["predictor_corrector", "verlet"])
def test_a_receding_drop_expands_to_rest_density_and_no_further(integrator):
    """Stepped, a lone drop 0.05 % above rest density leaving a block's convex corner at
    2.5 m/s expands to rest density within a step and stays there: each stage's limit uses
    the density its update starts from and the time it spans (PC: y0 over dt/2 and dt;
    Verlet: an Euler step, then leapfrog steps from rho_{n-1} over dt_{n-1} + dt). The switch
    at rest density it replaced held the predictor-corrector's drop above rho0 (its
    predictor overshot, its corrector then saw no expansion) and took Verlet's below it."""
    from sphflume.sph.solver import Solver, SolverParams

    hw, hh = BLOCK_HALF
    walls = block_walls()
    prm = SolverParams(dx=DX, still_water_depth=0.4, still_water_level=1.0, sps=False,
                       shepard_every=0, wall_corner_terms=True, integrator=integrator,
                       verlet_euler_every=5)
    rho0 = prm.rest_density
    s = Solver(prm, np.array([hw + 0.3 * DX]), np.array([hh + 0.3 * DX]),
               np.array([1.0005 * rho0]), np.array([rho0 * DX * DX]), walls,
               (-0.3, 0.3, -0.3, 0.3), fluid_u=np.array([2.5]), fluid_w=np.zeros(1))
    densities = []
    for _ in range(8):  # Verlet: Euler, 4 leapfrog steps, Euler, 2 leapfrog steps
        s.step()
        densities.append(float(s.rho[0]))
    assert s.n_active == 1
    assert np.allclose(densities, rho0, rtol=0.0, atol=1e-9), densities


def test_armour_blocks_lie_on_the_mound():
    scene = composite_breakwater(0.326, 0.12, 1.3, 0.02, end_time=2.0, warn=False,
                                 armour={"n_slope": 3, "n_berm": 1})
    assert [b.name for b in scene.blocks] == ["slope0", "slope1", "slope2", "berm0"]
    for block in scene.blocks:  # the bottom face lies on the mound, the other faces are wet
        face = block.probe_layout()[4]
        wetted = np.array(block.wetted)
        assert not wetted[face == 0].any() and wetted[face != 0].all()
    assert armour_blocks(n_slope=0, n_berm=0) == []


# --- the force record ---------------------------------------------------------------------------
def test_hydrostatic_force_of_blocks_is_exact():
    rotated = {**FLOAT, "name": "tilted", "center": [0.5, 0.22], "angle": 30.0}
    scene = scene_from_dict(tank(rotated, ON_BED), warn=False)
    tilted, bed = scene.blocks
    assert tilted.hydrostatic_force(LEVEL, RHO, G) == pytest.approx([0.0, buoyancy(FLOAT)],
                                                                     abs=1e-9)
    assert bed.hydrostatic_force(LEVEL, RHO, G) == pytest.approx([0.0, -column_weight(ON_BED)])


def test_block_force_of_the_initial_hydrostatic_field():
    """The measurement chain (face probes, contact, carried face pressure, force matrix) on
    the initial particles, whose pressure is exactly hydrostatic at every particle: the
    carried pressure p_b + rho_b g (z_b - z_face) equals rho0 g (d - z_face) up to
    (rho_b - rho0) g |z_b - z_face| (rho_b / rho0 - 1 < 3e-4 here, |z_b - z_face| < 2h + dx), so
    the force is within 0.1 % of the exact one; 0.5 % allows the stretched top rows
    (flume.build.fit_depth). Plain interpolation at the probes would be off by the
    centroid of the one-sided kernel, as the second half shows."""
    rotated = {**FLOAT, "name": "tilted", "center": [0.55, 0.28], "width": 0.15,
               "height": 0.08, "angle": 30.0}
    scene = scene_from_dict(tank(FLOAT, ON_BED, rotated), warn=False)
    solver, _ = build_solver(scene)
    probes = Probes(scene, solver)
    fx, fz = probes.block_forces(solver)
    expected = [buoyancy(FLOAT), -column_weight(ON_BED), RHO * G * 0.15 * 0.08]
    assert fz == pytest.approx(expected, rel=5e-3)
    assert np.all(np.abs(fx) < 5e-3 * np.abs(fz))
    # plain interpolation at the probes, for comparison: the top face reads low, the
    # bottom face high, by rho0 g times the one-sided kernel's centroid offset
    plain, _ = interpolate(solver, probes.block_probe_x, probes.block_probe_z)
    carried, _ = carried_pressure(solver, probes.block_probe_x, probes.block_probe_z,
                                  probes.block_face_z)
    s = probes.block_slices[0]
    face = scene.blocks[0].probe_layout()[4]
    hydro = RHO * G * (LEVEL - probes.block_face_z[s])
    top, bottom = face == 2, face == 0
    assert np.allclose(carried[s], hydro, rtol=2e-3)
    assert np.all(plain[s][top] < hydro[top] - RHO * G * 0.5 * DX)
    assert np.all(plain[s][bottom] > hydro[bottom] + RHO * G * 0.5 * DX)


def test_recorder_state_keeps_blocks():
    coords = {"block_x": [0.3], "block_z": [0.2], "block_width": [0.2], "block_height": [0.1],
              "block_angle": [0.0]}
    rec = SeriesRecorder(1000.0, blocks=["b"], block_coords=coords,
                         block_hydrostatic_force=[[0.0, 196.2]],
                         series=["block_force_x", "block_force_z"])
    rec.append(0.0, {"block_force_x": [1.0], "block_force_z": [195.0]})
    back = SeriesRecorder.from_state(rec.state())
    ds = back.to_dataset()
    assert ds.block_force_z.dims == ("block", "time")
    assert ds.block_force_z.attrs["units"] == "N m-1" and "long_name" in ds.block_force_z.attrs
    assert float(ds.block_hydrostatic_force_z[0]) == 196.2
    assert float(ds.block_x[0]) == 0.3 and list(ds.block.values) == ["b"]


# --- still water in a tank, simulated ------------------------------------------------------------
STILL_WATER_XFAIL = (
    "measured at dx = 0.025 m, 1 s after a 0.5 s settle (means over t > 0.2 s): with "
    "'consistent' walls (straight ghost half-planes; the default until 2026-12-20) the still "
    "water does not stay still round a block (speeds "
    "up to 0.5-0.9 m/s; buoyancy -61 %, the bed block's load -32 %): at a 90-degree convex "
    "corner under water the particles diagonal to it miss the block's quadrant of their kernel "
    "and no wall term replaces it (the corner fan has no ghost weight), they are drawn into "
    "the corner at ~20 m/s^2 at t = 0, while the faces' ghost half-planes over-push the "
    "particles just beside the corner; the flow this pumps never settles. With 'monaghan_kos' "
    "walls the water stays still but the 2h repulsive layer carries part of the load that "
    "the pressure should (buoyancy -22 %, the bed block -13 %; the left tank wall -12 %); "
    "wall_model 'consistent_corners' (the corner-aware ghost terms, the default) passes")


@pytest.mark.parametrize("wall_model", [
    "consistent_corners",
    pytest.param("consistent", marks=pytest.mark.xfail(strict=True, reason=STILL_WATER_XFAIL)),
    pytest.param("monaghan_kos", marks=pytest.mark.xfail(strict=True, reason=STILL_WATER_XFAIL)),
])
def test_still_water_block_forces_are_hydrostatic(tmp_path, wall_model):
    """Means after settling: the submerged block's Fz = rho0 g A within 5 % (its top and
    bottom see the same free-surface pressure offset of WCSPH, which cancels in the
    difference), |Fx| < 2 % of Fz; the bed block's Fz = -rho0 g (d - z_top) W within
    dx / (d - z_top) = 8 % (the offset, about one particle layer of head rho0 g dx at this
    resolution, does not cancel there)."""
    doc = tank(FLOAT, ON_BED, wall_model=wall_model)
    path = tmp_path / "tank.yaml"
    write_scene(scene_from_dict(doc, warn=False), path)
    job = FlumeRun(path, tmp_path / "forces.nc", progress=False)
    job.settle()
    job.run()
    ds = xr.open_dataset(tmp_path / "forces.nc", decode_timedelta=False)
    late = ds.time.values > 0.2
    fx = ds.block_force_x.values[:, late].mean(axis=1)
    fz = ds.block_force_z.values[:, late].mean(axis=1)
    top = ON_BED["center"][1] + 0.5 * ON_BED["height"]
    assert abs(fz[0] - buoyancy(FLOAT)) < 0.05 * buoyancy(FLOAT)
    assert abs(fx[0]) < 0.02 * buoyancy(FLOAT)
    assert abs(fz[1] + column_weight(ON_BED)) < DX / (LEVEL - top) * column_weight(ON_BED)
    assert abs(fx[1]) < 0.02 * column_weight(ON_BED)
