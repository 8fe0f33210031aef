"""Scene -> solver: parameters, wall particles (the paddle face as a moving group), fluid."""
from __future__ import annotations

import math

import numpy as np

from sphflume.sph.eos import hydrostatic_density
from sphflume.sph.boundary import WallParticles, closed_wall, polyline_wall
from sphflume.sph.kernel import SUPPORT
from sphflume.sph.solver import Solver, SolverParams

#: wall group of the piston paddle face
PADDLE_GROUP = 1
#: wall particle spacing in units of dx
WALL_SPACING_RATIO = 0.5


def box_bounds(region) -> tuple[float, float, float, float]:
    """(x_lo, x_hi, z_lo, z_hi) of a scene OpenBox, missing bounds infinite (None: all)."""
    if region is None:
        return (-math.inf, math.inf, -math.inf, math.inf)
    return tuple(math.inf * sign if v is None else float(v) for v, sign in (
        (region.x_min, -1), (region.x_max, 1), (region.z_min, -1), (region.z_max, 1)))


def solver_params(scene, max_escaped: int | None = None) -> SolverParams:
    """SolverParams from a resolved scene's numerics and physics."""
    num, phy = scene.numerics, scene.physics
    classic = phy.wall_model == "monaghan_kos"
    kwargs = dict(
        dx=num.dx, still_water_depth=num.reference_depth, still_water_level=scene.water_level,
        h_factor=num.h_factor, rest_density=num.rest_density, gravity=num.gravity,
        sound_speed_coef=num.sound_speed_coef, cfl=num.cfl, integrator=num.integrator,
        verlet_euler_every=num.verlet_euler_every, lagged_damping=num.verlet_lagged_damping,
        pair_precision=num.pair_precision,
        laminar_viscosity=phy.viscosity,
        sps=phy.sps, artificial_alpha=phy.artificial_alpha, xsph_epsilon=phy.xsph_epsilon,
        kernel_correction=phy.kernel_correction,
        kernel_correction_at_surface=phy.kernel_correction_at_surface,
        density_diffusion=phy.density_diffusion,
        density_diffusion_form=phy.density_diffusion_form,
        particle_shifting=phy.particle_shifting,
        shepard_every=phy.shepard_every, shepard_region=box_bounds(scene.shepard_region),
        sps_region=box_bounds(phy.sps_region),
        sponges=tuple((z.x_start, z.x_end, z.strength, z.power) for z in scene.sponges),
        wall_ghost_terms=not classic,
        wall_corner_terms=phy.wall_model == "consistent_corners",
        ghost_row_sum=phy.ghost_row_sum,
        concave_corner_terms=phy.concave_corner_terms,
        barrier_range_dx=(phy.barrier_range if phy.barrier_range is not None
                          else SUPPORT * num.h_factor if classic else 0.5),
    )
    if max_escaped is not None:
        kwargs["max_escaped"] = max_escaped
    return SolverParams(**kwargs)


def scene_walls(scene, dx: float | None = None) -> WallParticles:
    """Wall particles of every fixed wall and block (group 0) and of the paddle face
    (PADDLE_GROUP), spaced for particle spacing ``dx`` (default numerics.dx; the refinement
    passes its fine dx)."""
    spacing = WALL_SPACING_RATIO * (scene.numerics.dx if dx is None else dx)
    parts = [polyline_wall(w.array(), spacing, w.fluid_side, group=0) for w in scene.walls]
    for block in scene.blocks:  # fixed blocks: closed outlines, water outside
        wall = block.wall()
        parts.append(closed_wall(wall.array(), spacing, wall.fluid_side, group=0))
    if scene.paddle is not None:
        face = scene.paddle.face()  # [[x0, z_min], [x0, z_max]], fluid on +x
        bottom, top = face[0], face[1]
        # travelling up the face, +x is on the right
        parts.append(polyline_wall([bottom, top], spacing, "right", group=PADDLE_GROUP))
    return WallParticles.concatenate(parts)


def fit_depth(scene, x, z):
    """Stretch the fluid lattice vertically so that the water column has the scene's depth.

    The lattice puts particle centres at (j + 1/2) dx above the bed, so the particle volume of
    a column (n dx) can fall up to dx short of the still-water depth (at dx = 0.02 m and
    d = 0.326 m: 0.32 m). In equilibrium the pressure carries the weight of every particle,
    so the SPH still-water level is the top of the particle volume: the wall force is that of
    a 2 % shallower flume (-8 % on the berm). Here the rows are spread so that the top of the
    volume is at the still-water level: z' = bed + (z - bed) * s, s = (level - bed) /
    (z_top + dx/2 - bed) (applied within 0.8 <= s <= 1.25), and masses use the cell area
    dx * dz with dz = s dx. Returns (z, dz).
    """
    dx = scene.numerics.dx
    bed = float(min(np.min(w.array()[:, 1]) for w in scene.walls))
    level = scene.water_level
    below = z <= level + 1e-9
    if not below.any():
        return z, dx
    z_top = float(z[below].max())
    stretch = (level - bed) / (z_top + 0.5 * dx - bed)
    if not 0.8 <= stretch <= 1.25:
        return z, dx
    z_new = np.where(below, bed + (z - bed) * stretch, z)
    return z_new, dx * stretch


def build_solver(scene, threads: int | None = None, max_escaped: int | None = None):
    """(solver, paddle) for a resolved scene; paddle is a PistonPaddle or None.

    The escape limit defaults to 0.1 % of the fluid particles (the reliability target).
    """
    fluid = scene.fluid_particles()
    n = fluid.x.size
    if max_escaped is None:
        max_escaped = max(1, int(0.001 * n))
    params = solver_params(scene, max_escaped=max_escaped)
    walls = scene_walls(scene)
    paddle = scene.make_paddle()
    box = scene.domain
    num = scene.numerics
    z, dz = fit_depth(scene, fluid.x, fluid.z)
    density = hydrostatic_density(z, scene.water_level, num.rest_density, params.stiffness,
                                  num.gravity)
    # volume-consistent masses: each particle fills dx * dz at its initial density
    mass = density * num.dx * dz
    solver = Solver(params, fluid.x, z, density, mass, walls,
                    (box.x_min, box.x_max, box.z_min, box.z_max), threads=threads)
    return solver, paddle
