"""The SPH solver: state arrays, one predictor-corrector or Verlet step, guards, and the run loop.

The solver knows nothing about files or scenes: it takes fluid particles, wall particles and
parameters, advances them, and calls back observers (probes, writers, progress) after each step.
Moving walls (a piston paddle) are groups of wall particles whose displacement and velocity a
caller-provided function gives at any time.
"""
from __future__ import annotations

import math
import time as _time
from dataclasses import dataclass
from typing import Callable, Protocol

import numba
import numpy as np

from sphflume.sph import eos, equations, integrator, neighbours
from sphflume.sph.boundary import WallParticles
from sphflume.sph.kernel import (DEFAULT_H_FACTOR, SUPPORT, wall_end_integral_table,
                                 wall_line_integral, wall_line_integral_table)


class SimulationError(RuntimeError):
    """A run that cannot go on (non-finite state, collapsing time step, too many escapes).

    ``diagnostic`` holds what the message names (time, step, particles, positions) for writers.
    """

    def __init__(self, message: str, diagnostic: dict | None = None):
        super().__init__(message)
        self.diagnostic = diagnostic or {}


#: largest particle shift per step, in h (equations.shift_particles)
SHIFT_MAX_H = 0.01
#: particles with |grad C| above this fraction of Lambda(dx/2) (the kernel truncation by a
#: free surface dx/2 away) are not shifted: the free-surface band
SHIFT_SURFACE_FRACTION = 0.2


@dataclass(frozen=True)
class SolverParams:
    """Numerical model parameters (SI units); defaults are the paper's / SPHysics 2D's."""

    dx: float
    still_water_depth: float            #: h_swl used for c0 and the wall-force depth factor, m
    still_water_level: float            #: z of the still water surface, m
    h_factor: float = DEFAULT_H_FACTOR  #: h = h_factor * dx (paper: 0.92 sqrt 2)
    rest_density: float = 1000.0        #: rho0, kg/m^3
    gravity: float = 9.81               #: m/s^2 (acts along -z)
    sound_speed_coef: float = 16.0      #: c0 = coef sqrt(g h_swl)
    cfl: float = 0.2                    #: Courant number of the Monaghan & Kos (1999) step
    laminar_viscosity: float = 1.0e-6   #: nu0, m^2/s (Morris et al. 1997)
    sps: bool = True                    #: sub-particle-scale turbulence (Gotoh et al. 2001)
    smagorinsky_cs: float = 0.12        #: Cs
    isotropic_ci: float = 0.0066        #: C_I
    artificial_alpha: float = 0.02      #: Monaghan (1992) alpha; 0 in the paper's model
    xsph_epsilon: float = 0.0           #: XSPH epsilon (Monaghan 1989); 0 in the paper
    kernel_correction: bool = True      #: kernel gradient correction of the pressure term
    #: apply it at the free surface too (SPHysics 2D, the paper); False: blended out where the
    #: kernel support is truncated by the free surface rather than by walls (needs the ghost
    #: wall terms, which tell the two apart; without them the correction applies everywhere)
    kernel_correction_at_surface: bool = False
    density_diffusion: float = 0.1      #: delta of delta-SPH (0: off, the paper's model)
    #: what the density diffusion takes from rho_b - rho_a: "hydrostatic" (Fourtakas et al.
    #: 2019) or "renormalized" (the linear part, from renormalised density gradients lagged by
    #: one stage: Antuono et al. 2010); equations.fluid_fluid_rates
    density_diffusion_form: str = "hydrostatic"
    #: interior particle shifting per step, dr = -D h^2 grad C (0: off; equations.shift_particles)
    particle_shifting: float = 0.0
    #: the shifting applies to the steps that start before this time (s; a refinement's burst
    #: after the split, Refinement.shift_time)
    particle_shifting_until: float = math.inf
    wall_ghost_terms: bool = True       #: pressure-consistent walls (equations.fluid_wall_forces)
    wall_corner_terms: bool = False     #: corner-aware ghost terms at convex corners (with ghosts)
    barrier_range_dx: float = 0.5       #: range of the repulsive barrier in dx (SPHysics: 2h/dx)
    #: ghost rows summed over the columns of a lattice mirrored about the wall instead of
    #: integrated along it (kernel.wall_line_integral_table): a lattice at rest is balanced
    ghost_row_sum: bool = False
    #: right-angle concave corners carry both segments' ghost terms, their shared quadrant
    #: once (equations.fluid_wall_forces, 2c; with wall_corner_terms); off: the vertex's
    #: ghost half-plane along the bisector
    concave_corner_terms: bool = False
    shepard_every: int = 30             #: Shepard filter period in steps (0: off)
    #: time integration: "predictor_corrector" (Monaghan 1989; the paper) or "verlet" (one rate
    #: evaluation per step; integrator.verlet_step)
    integrator: str = "predictor_corrector"
    lagged_damping: bool = True        #: Verlet: damping terms of a leapfrog step at t_{n-1}
    #: (integrator module docstring)
    verlet_euler_every: int = 10        #: Verlet: an Euler step every N steps (SPHysics 2D: 40;
    #: integrator module docstring)
    #: arithmetic of the fluid-fluid pair terms: "float64" or "float32" (positions and r_ab
    #: stay float64; equations.fluid_fluid_rates)
    pair_precision: str = "float64"
    shepard_region: tuple[float, float, float, float] = (-math.inf, math.inf, -math.inf, math.inf)
    #: (x_lo, x_hi, z_lo, z_hi) of the box where the SPS stress acts (sps_cells); infinite
    #: bounds: everywhere (the paper). Outside it tau = 0 and its pair terms are not computed
    sps_region: tuple[float, float, float, float] = (-math.inf, math.inf, -math.inf, math.inf)
    #: damping zones (sponge layers), each (x_start, x_end, strength 1/s, power):
    #: integrator.sponge_damping; () none
    sponges: tuple[tuple[float, float, float, float], ...] = ()
    max_escaped: int = 0                #: escapes tolerated before the run stops (-1: any number)
    #: particles above the domain fly on (the neighbour search takes them in its top row of
    #: cells) instead of escaping: splashes and jets come back down; through the sides and the
    #: bottom they escape
    open_top: bool = True
    dt_collapse_ratio: float = 1.0e-3   #: stop when dt < ratio * initial acoustic dt
    density_limits: tuple[float, float] = (0.7, 1.3)  #: rho/rho0 outside: particle excluded

    @classmethod
    def paper_model(cls, **kwargs) -> "SolverParams":
        """The paper's model as printed (SPHyCE / SPHysics 2D): laminar + SPS viscosity, no
        artificial viscosity, no density diffusion, classic Monaghan & Kos walls of range 2h,
        no ghost wall terms; kernel gradient correction kept (the paper's "kernel correction")."""
        defaults = dict(artificial_alpha=0.0, density_diffusion=0.0, wall_ghost_terms=False,
                        kernel_correction_at_surface=True,
                        barrier_range_dx=SUPPORT * kwargs.get("h_factor", DEFAULT_H_FACTOR))
        defaults.update(kwargs)
        return cls(**defaults)

    @property
    def smoothing_length(self) -> float:
        return self.h_factor * self.dx

    @property
    def ref_sound_speed(self) -> float:
        return eos.reference_sound_speed(self.sound_speed_coef, self.gravity, self.still_water_depth)

    @property
    def stiffness(self) -> float:
        return eos.tait_stiffness(self.ref_sound_speed, self.rest_density)


#: time integration schemes of SolverParams.integrator
INTEGRATORS = ("predictor_corrector", "verlet")
#: why particles escape (Solver.escaped_by_kind): the side of the domain they left through
#: (splashes and jets through the top, overtopping water through an end behind a wall are
#: water the model has no room for; a blow-up also ends here), or a density outside
#: SolverParams.density_limits (a particle the pressure no longer holds)
ESCAPE_KINDS = ("top", "x_max", "x_min", "bottom", "density")

#: forms of the density diffusion (SolverParams.density_diffusion_form)
DIFFUSION_FORMS = ("hydrostatic", "renormalized")

#: working precisions of the pair loop (SolverParams.pair_precision)
PAIR_PRECISIONS = {"float64": np.float64, "float32": np.float32}


def sps_cells(grid, region) -> np.ndarray:
    """uint8 flag per cell of ``grid``: 1 where the cell meets ``region`` (x_lo, x_hi, z_lo,
    z_hi) grown by one cell (2h) on every side, so that every neighbour of a particle inside
    the region lies in a flagged cell (equations.fluid_fluid_rates computes the SPS terms of
    the pairs met from those cells only)."""
    x_lo, x_hi, z_lo, z_hi = region
    if not (x_lo <= x_hi and z_lo <= z_hi):
        raise ValueError(f"sps_region {region!r}: each lower bound must be <= its upper bound")
    edges_x = grid.x_min + grid.size * np.arange(grid.nx + 1)
    edges_z = grid.z_min + grid.size * np.arange(grid.nz + 1)
    # cell [e_k, e_k+1] meets [lo - size, hi + size]
    in_x = (edges_x[1:] >= x_lo - grid.size) & (edges_x[:-1] <= x_hi + grid.size)
    in_z = (edges_z[1:] >= z_lo - grid.size) & (edges_z[:-1] <= z_hi + grid.size)
    return (in_z[:, None] & in_x[None, :]).astype(np.uint8).ravel()  # row-major, z slow


class WallMotion(Protocol):
    """Kinematics of a moving wall group: (offset_x, offset_z, velocity_x, velocity_z) at t."""

    def __call__(self, t: float) -> tuple[float, float, float, float]: ...


@dataclass
class StepStats:
    steps: int = 0
    interactions: int = 0       # ordered fluid-fluid pairs within 2h, summed over stages
    compute_seconds: float = 0.0


class Solver:
    """2D WCSPH solver (paper section 2). Fluid arrays are kept cell-sorted; ``particle_id``
    maps each slot to the particle's index at construction."""

    #: the last three: Verlet's n-1; diffusion_gradient_*: the renormalised diffusion's lagged
    #: density gradient, less the hydrostatic one (equations.renormalised_density_gradient)
    FLUID_FIELDS = ("x", "z", "u", "w", "rho", "mass", "tau_xx", "tau_xz", "tau_zz",
                    "diffusion_gradient_x", "diffusion_gradient_z",
                    "u_previous", "w_previous", "rho_previous")

    def __init__(self, params: SolverParams, fluid_x, fluid_z, fluid_rho, fluid_mass,
                 walls: WallParticles, domain: tuple[float, float, float, float],
                 motions: dict[int, WallMotion] | None = None, threads: int | None = None,
                 fluid_u=None, fluid_w=None, time: float = 0.0, fluid_tau=None):
        self.params = params
        # derived constants, computed once (properties of params otherwise)
        self._h = params.smoothing_length
        self._c0 = params.ref_sound_speed
        self._stiffness = params.stiffness
        if threads is not None:
            numba.set_num_threads(int(threads))
        self.threads = numba.get_num_threads()
        n = int(np.asarray(fluid_x).size)
        if n == 0:
            raise ValueError("no fluid particles")
        # the per-particle state lives in the rows of one array (FLUID_FIELDS order), so that a
        # sort permutes it in one call; self.x etc. are views of the rows
        self._fluid = np.zeros((len(self.FLUID_FIELDS), n))
        for name, row in zip(self.FLUID_FIELDS, self._fluid):
            setattr(self, name, row)
        self.x[:], self.z[:] = fluid_x, fluid_z
        if fluid_u is not None:
            self.u[:] = fluid_u
        if fluid_w is not None:
            self.w[:] = fluid_w
        self.rho[:], self.mass[:] = fluid_rho, fluid_mass
        if fluid_tau is not None:  # SPS stress (xx, xz, zz) of a state carried over (splitting)
            self.tau_xx[:], self.tau_xz[:], self.tau_zz[:] = fluid_tau
        self._ids = np.zeros((2, n), dtype=np.int64)
        self.particle_id, self.cell = self._ids[0], self._ids[1]
        self.particle_id[:] = np.arange(n)
        self.active = np.ones(n, dtype=np.bool_)
        self.n = n
        self.n_active = n
        self.time = float(time)
        self.step_count = 0
        self.dt = 0.0
        self.stats = StepStats()
        # walls
        self.walls = walls
        self.wall_x0, self.wall_z0 = walls.x.copy(), walls.z.copy()
        self.wall_x, self.wall_z = walls.x.copy(), walls.z.copy()
        self.wall_u, self.wall_w = np.zeros(walls.size), np.zeros(walls.size)
        self.wall_mass = params.rest_density * params.dx * float(np.mean(walls.spacing)) if walls.size else 0.0
        self.motions = dict(motions or {})
        self._group_index = {g: _index_or_slice(np.flatnonzero(walls.group == g))
                             for g in self.motions}
        # grid
        x_min, x_max, z_min, z_max = domain
        self.domain = (float(x_min), float(x_max), float(z_min), float(z_max))
        h = params.smoothing_length
        self.grid = neighbours.CellGrid.covering(x_min, x_max, z_min, z_max, SUPPORT * h)
        g = self.grid
        # work arrays
        self.p, self.c = np.zeros(n), np.zeros(n)
        self.drho_dt, self.ax, self.az = np.zeros(n), np.zeros(n), np.zeros(n)
        self.pax, self.paz = np.zeros(n), np.zeros(n)
        self.p_over_rho2, self.volume = np.zeros(n), np.zeros(n)
        self.txx_r2, self.txz_r2, self.tzz_r2 = np.zeros(n), np.zeros(n), np.zeros(n)
        self.m_xx, self.m_xz, self.m_zz = np.zeros(n), np.zeros(n), np.zeros(n)
        self.gamma_x, self.gamma_z = np.zeros(n), np.zeros(n)
        if params.density_diffusion_form not in DIFFUSION_FORMS:
            raise ValueError(f"density_diffusion_form must be one of {DIFFUSION_FORMS}, got "
                             f"{params.density_diffusion_form!r}")
        self._renormalized = (params.density_diffusion_form != "hydrostatic"
                              and params.density_diffusion > 0.0)
        # the pair loop's raw density-gradient sums (written only for the renormalised form)
        n_raw = n if self._renormalized else 0
        self._raw_grad_x, self._raw_grad_z = np.zeros(n_raw), np.zeros(n_raw)
        self._ghost_table = wall_line_integral_table(params.h_factor,
                                                     row_sum=params.ghost_row_sum)
        # reference truncation of a flat free surface dx/2 above a particle (the blend of the
        # kernel gradient correction, equations.fluid_wall_forces); 0: correction everywhere
        blended = (params.kernel_correction and params.wall_ghost_terms
                   and not params.kernel_correction_at_surface)
        surface_truncation = wall_line_integral(0.5 * params.dx, h, self._ghost_table)
        self._surface_ref = surface_truncation if blended else 0.0
        # |grad C| above which a particle is in the free-surface band and not shifted (1/m)
        self._shift_surface_limit = SHIFT_SURFACE_FRACTION * surface_truncation
        if params.integrator not in INTEGRATORS:
            raise ValueError(f"integrator must be one of {INTEGRATORS}, got {params.integrator!r}")
        if params.pair_precision not in PAIR_PRECISIONS:
            raise ValueError(f"pair_precision must be one of {tuple(PAIR_PRECISIONS)}, got "
                             f"{params.pair_precision!r}")
        # its dtype selects the compiled version of the pair loop
        self._pair_precision = np.empty(0, dtype=PAIR_PRECISIONS[params.pair_precision])
        if params.verlet_euler_every < 1:
            raise ValueError(f"verlet_euler_every must be >= 1, got {params.verlet_euler_every!r}")
        self._verlet = params.integrator == "verlet"
        # rows of _fluid the sort permutes: Verlet's n-1 rows only when they are used
        self._sorted_rows = len(self.FLUID_FIELDS) - (0 if self._verlet else 3)
        #: the next Verlet step is an Euler step (no n-1 state yet, or one it does not know)
        self.verlet_restart = True
        self._frozen_density = False  # relax_at_frozen_density only
        self.dt_previous = 0.0  # Verlet: the last step taken (s), for dt_{n-1} + dt_n
        if params.particle_shifting < 0.0:
            raise ValueError(f"particle_shifting must be >= 0, got {params.particle_shifting!r}")
        self._sponges = np.array(params.sponges, dtype=np.float64).reshape(-1, 4)
        for zone in self._sponges:
            if not (np.all(np.isfinite(zone)) and zone[0] != zone[1] and zone[2] > 0.0
                    and zone[3] >= 0.0):
                raise ValueError(f"sponges: zone {tuple(float(v) for v in zone)} (x_start, "
                                 f"x_end, strength, power) needs finite values, x_start != "
                                 f"x_end, strength > 0 and power >= 0")
        corners = params.wall_ghost_terms and params.wall_corner_terms
        self._wall_ghost_weight = (walls.ghost_weight.astype(np.float64) if params.wall_ghost_terms
                                   else np.zeros(walls.size))
        concave = corners and params.concave_corner_terms
        # a right-angle concave vertex (boundary module) marked by a negative end spacing:
        # without concave_corner_terms it stands for a piece of wall along its bisector, as at
        # any other concave vertex
        concave_vertex = walls.end_spacing < 0.0
        if params.wall_ghost_terms and not concave:
            self._wall_ghost_weight[concave_vertex] = 1.0
        self._end_table = (wall_end_integral_table(params.h_factor) if corners
                           else np.zeros((2, 2)))
        self._wall_end = tuple(np.array(getattr(walls, f), dtype=np.float64)  # a copy
                               if corners else np.zeros(walls.size)
                               for f in ("end_x", "end_z", "end_spacing"))
        if corners and not concave:
            self._wall_end[2][concave_vertex] = 0.0
        self.dudx, self.dudz, self.dwdx, self.dwdz = (np.zeros(n) for _ in range(4))
        self._sps_cells = sps_cells(g, params.sps_region)
        # XSPH's sums and the advection velocity u + XSPH: only with xsph_epsilon > 0 (the
        # pair loop leaves them alone otherwise, and the particles move with u, w)
        n_xsph = n if params.xsph_epsilon > 0.0 else 0
        self.xsph_u, self.xsph_w = np.zeros(n_xsph), np.zeros(n_xsph)
        self.adv_u, self.adv_w = np.zeros(n_xsph), np.zeros(n_xsph)
        self.visc_max = np.zeros(n)
        self.order = np.zeros(n, dtype=np.int64)
        self.cell_start = np.zeros(g.n_cells + 1, dtype=np.int64)
        #: counting_sort's per-chunk counts: one chunk per thread for the fluid (reallocated if
        #: the thread count changes), one for the few wall particles
        self._sort_counts = np.zeros((g.n_cells + 1, 0), dtype=np.int64)
        self._wall_sort_counts = np.zeros((g.n_cells + 1, 1), dtype=np.int64)
        self._scratch_fluid = np.zeros((self._sorted_rows, n))  # the sort's gather
        self._scratch_ids = np.zeros_like(self._ids)
        # start-of-step copy of x, z, u, w, rho (the first rows of _fluid): the
        # predictor-corrector's y_n; Verlet keeps only x, z (for the guard's message)
        self._y0_rows = np.zeros((2 if self._verlet else 5, n))
        self._y0 = dict(zip(("x", "z", "u", "w", "rho"), self._y0_rows))
        self.w_cell = np.zeros(walls.size, dtype=np.int64)
        self.w_order = np.zeros(walls.size, dtype=np.int64)
        self.w_cell_start = np.zeros(g.n_cells + 1, dtype=np.int64)
        self._w_active = np.ones(walls.size, dtype=np.bool_)
        self._shepard_out = np.zeros(n)
        self._near_wall = np.zeros(n, dtype=np.uint8)  # a wall particle within 2h
        self.escaped_total = 0
        #: escapes so far by kind (ESCAPE_KINDS): which side of the domain a particle left
        #: through, or the density range; they add up to escaped_total
        self.escaped_by_kind = dict.fromkeys(ESCAPE_KINDS, 0)
        #: escapes not yet taken by a caller, in order: dicts of time, step, reason, particles
        #: (ids), x, z; a caller that reports them empties the list (the solver only stops
        #: past params.max_escaped)
        self.escape_log: list[dict] = []
        self.observers: list[Callable[["Solver"], None]] = []
        self._dt_floor = params.dt_collapse_ratio * params.cfl * h / params.ref_sound_speed
        self._check_inside_domain_at_start()
        self._initial_mass = float(np.sum(self.mass))
        # first rates give the first time step
        self._sort()
        self._set_walls(self.time)
        self._sort_walls()
        self._rates()
        self.dt = self._next_dt()

    def set_motion(self, group: int, motion: WallMotion) -> None:
        """Move wall group ``group`` with ``motion`` from the next stage on."""
        idx = np.flatnonzero(self.walls.group == group)
        if idx.size == 0:
            raise ValueError(f"no wall particles in group {group}")
        self.motions[group] = motion
        self._group_index[group] = _index_or_slice(idx)

    # ------------------------------------------------------------------ structure
    def _check_inside_domain_at_start(self):
        x_min, x_max, z_min, z_max = self.domain
        # above an open top is inside (a splash in flight when a split builds a fine solver)
        above = (self.z > z_max) & (not self.params.open_top)
        outside = (self.x < x_min) | (self.x > x_max) | (self.z < z_min) | above
        if outside.any():
            i = int(np.flatnonzero(outside)[0])
            raise ValueError(f"{int(outside.sum())} fluid particles start outside the domain "
                             f"{self.domain}, e.g. particle {i} at ({self.x[i]:.4g}, {self.z[i]:.4g})")

    def _sort(self):
        """Counting-sort fluid particles by cell and permute every per-particle array."""
        g = self.grid
        neighbours.cell_ids(self.x, self.z, self.active, g.x_min, g.z_min, g.size, g.nx, g.nz,
                            self.cell, self.params.open_top)
        newly_out = (self.cell == neighbours.INACTIVE) & self.active
        if newly_out.any():
            self._escape_from_grid(np.flatnonzero(newly_out))
        threads = numba.get_num_threads()
        if self._sort_counts.shape[1] != threads:
            self._sort_counts = np.zeros((g.n_cells + 1, threads), dtype=np.int64)
        self.n_active = neighbours.counting_sort(self.cell, g.n_cells, self.order,
                                                 self.cell_start, self._sort_counts)
        rows = self._sorted_rows
        neighbours.permute_rows(self.order, self._fluid[:rows], self._scratch_fluid[:rows])
        neighbours.permute_rows(self.order, self._ids, self._scratch_ids)
        self.active[:] = False
        self.active[: self.n_active] = True
        if self.n - self.n_active != self.escaped_total:
            raise SimulationError(
                f"t = {self.time:.6g} s, step {self.step_count}: particle count drift: "
                f"{self.n_active} active + {self.escaped_total} escaped != {self.n} fluid particles",
                {"time": self.time, "step": self.step_count})

    def _escape_from_grid(self, idx: np.ndarray):
        """Escape particles that left the cell grid (the domain and a one-cell margin), one
        event per side they left through: the top (splashes, jets; only when it is closed), an
        end (overtopping water behind a wall) or the bottom."""
        g = self.grid
        # the cell indices as neighbours.cell_ids computes them
        cx = np.floor((self.x[idx] - g.x_min) * (1.0 / g.size))
        cz = np.floor((self.z[idx] - g.z_min) * (1.0 / g.size))
        # past a corner a particle counts by its height, except above an open top: it is out
        # only by its x there (a jet that flew over the domain's end)
        top, bottom = (cz >= g.nz) & (not self.params.open_top), cz < 0
        beside = ~(top | bottom)
        sides = (("top", top, f"z > {g.z_max:.4g} m"), ("bottom", bottom, f"z < {g.z_min:.4g} m"),
                 ("x_max", beside & (cx >= g.nx), f"x > {g.x_max:.4g} m"),
                 ("x_min", beside & (cx < 0), f"x < {g.x_min:.4g} m"))
        counted = np.zeros(idx.size, dtype=bool)
        for kind, where, bound in sides:
            if where.any():
                counted |= where
                side = f"its {kind}" if kind in ("top", "bottom") else f"its {kind} end"
                self._escape(idx[where], reason=f"left the domain through {side} ({bound})",
                             kind=kind)
        if not counted.all():  # a non-finite position (the guard names it)
            self._escape(idx[~counted], reason="left the domain (position not finite)",
                         kind="top")

    def _escape(self, idx: np.ndarray, reason: str, kind: str):
        """Count particles as escaped: excluded from interactions, frozen, never dropped.
        ``kind``: one of ESCAPE_KINDS (escaped_by_kind)."""
        self.active[idx] = False
        self.u[idx] = 0.0
        self.w[idx] = 0.0
        self.u_previous[idx] = 0.0
        self.w_previous[idx] = 0.0
        self.escaped_total += int(idx.size)
        self.escaped_by_kind[kind] += int(idx.size)
        event = {"time": self.time, "step": self.step_count, "reason": reason, "kind": kind,
                 "particles": self.particle_id[idx].tolist(),
                 "x": self.x[idx].tolist(), "z": self.z[idx].tolist()}
        self.escape_log.append(event)
        limit = self.params.max_escaped
        if limit >= 0 and self.escaped_total > limit:
            raise SimulationError(
                f"t = {self.time:.6g} s, step {self.step_count}: {self.escaped_total} fluid "
                f"particles escaped in all (limit {limit}); {idx.size} {reason} now: "
                f"{particles_text(event)}", event)

    def _set_walls(self, t: float):
        for group, motion in self.motions.items():
            idx = self._group_index[group]
            ox, oz, vx, vz = motion(t)
            self.wall_x[idx] = self.wall_x0[idx] + ox
            self.wall_z[idx] = self.wall_z0[idx] + oz
            self.wall_u[idx] = vx
            self.wall_w[idx] = vz

    def _sort_walls(self):
        g = self.grid
        if self.walls.size == 0:
            self.w_cell_start[:] = 0
            return
        neighbours.cell_ids(self.wall_x, self.wall_z, self._w_active, g.x_min, g.z_min, g.size,
                            g.nx, g.nz, self.w_cell, False)
        neighbours.counting_sort(self.w_cell, g.n_cells, self.w_order, self.w_cell_start,
                                 self._wall_sort_counts)

    # ------------------------------------------------------------------ physics
    def _rates(self, lagged: bool = False, drop_base_rho=None, drop_span: float = 0.0):
        """Rates at the current state; with ``lagged`` (Verlet's leapfrog step) the damping
        terms (viscosity, density diffusion, the barrier's velocity terms) take the t_{n-1}
        velocities and densities. ``drop_base_rho`` and ``drop_span``: the densities the
        integrator's update starts from and the time it adds these rates over
        (equations.drop_expansion_limit); by default the current densities and the nominal
        step CFL h / c0 (rates taken outside a step, for its size)."""
        prm = self.params
        if drop_base_rho is None:
            drop_base_rho = self.rho
        if not drop_span > 0.0:
            drop_span = prm.cfl * self._h / self._c0
        lagged = lagged and prm.lagged_damping
        if lagged:
            damp_u, damp_w, damp_rho = self.u_previous, self.w_previous, self.rho_previous
        else:
            damp_u, damp_w, damp_rho = self.u, self.w, self.rho
        n = self.n_active
        h = self._h
        c0 = self._c0
        g = self.grid
        eos.update_pressure(n, self.rho, prm.rest_density, self._stiffness, c0,
                            self.p, self.c)
        equations.particle_terms(n, self.rho, self.mass, self.p, self.tau_xx, self.tau_xz,
                                 self.tau_zz, self.p_over_rho2, self.volume, self.txx_r2,
                                 self.txz_r2, self.tzz_r2)
        equations.fluid_fluid_rates(
            n, self.x, self.z, self.u, self.w, self.rho, self.c, self.mass, self.p_over_rho2,
            self.volume, self.txx_r2, self.txz_r2, self.tzz_r2, self.cell, self.cell_start,
            g.nx, g.nz,
            h, prm.laminar_viscosity, prm.artificial_alpha, prm.xsph_epsilon, prm.sps,
            prm.density_diffusion, c0, prm.rest_density, prm.gravity, self._renormalized,
            self.diffusion_gradient_x, self.diffusion_gradient_z,
            self.drho_dt, self.ax, self.az, self.pax, self.paz, self.m_xx, self.m_xz, self.m_zz,
            self.gamma_x, self.gamma_z, self.dudx, self.dudz, self.dwdx, self.dwdz,
            self.xsph_u, self.xsph_w, self.visc_max, self._raw_grad_x, self._raw_grad_z,
            self._pair_precision, self._sps_cells, numba.get_num_threads(),
            lagged, damp_u, damp_w, damp_rho)
        if self._renormalized:  # the next stage's gradients (M_a is the fluid particles')
            equations.renormalised_density_gradient(
                n, self._raw_grad_x, self._raw_grad_z, self.m_xx, self.m_xz, self.m_zz,
                prm.rest_density * prm.gravity / (c0 * c0),
                self.diffusion_gradient_x, self.diffusion_gradient_z)
        equations.fluid_wall_forces(
            n, self.x, self.z, self.u, self.w, self.rho, self.p, self.c,
            self.wall_x, self.wall_z, self.wall_u, self.wall_w, self.walls.normal_x,
            self.walls.normal_z, self.walls.spacing, self._wall_ghost_weight, *self._wall_end,
            self.w_order, self.w_cell_start, g.nx, g.nz, g.x_min, g.z_min, g.size,
            h, prm.laminar_viscosity, self.wall_mass, prm.rest_density, c0,
            prm.sound_speed_coef / 10.0, prm.gravity, prm.still_water_level,
            prm.still_water_depth, prm.barrier_range_dx * prm.dx, self._ghost_table,
            self._end_table, prm.kernel_correction, self._surface_ref, self.ax, self.az,
            self.pax, self.paz, self.m_xx, self.m_xz, self.m_zz, self.gamma_x, self.gamma_z,
            self.drho_dt, self._near_wall, damp_u, damp_w, drop_base_rho, 1.0 / drop_span)
        if self._frozen_density:  # relax_at_frozen_density: positions move, densities do not
            self.drho_dt[:n] = 0.0
        if prm.sps:
            delta2 = prm.dx * prm.dx
            equations.sps_stress(n, self.x, self.z, self.rho, self.dudx, self.dudz, self.dwdx,
                                 self.dwdz, (prm.smagorinsky_cs**2) * delta2,
                                 prm.isotropic_ci * delta2, *prm.sps_region,
                                 self.tau_xx, self.tau_xz, self.tau_zz)
        if prm.xsph_epsilon > 0.0:
            integrator.add_arrays(n, self.u, self.xsph_u, self.adv_u)
            integrator.add_arrays(n, self.w, self.xsph_w, self.adv_w)
            return self.adv_u, self.adv_w
        return self.u, self.w

    def _next_dt(self) -> float:
        """dt = CFL min(min_a sqrt(h/|f_a|), min_a h/(c_a + max_b |h v.r/(r^2+eta^2)|))
        (Monaghan & Kos 1999)."""
        prm = self.params
        dt_f, dt_cv = equations.acceleration_magnitude_min_dt(
            self.n_active, self.ax, self.az, self.c, self.visc_max, self._h)
        return prm.cfl * min(dt_f, dt_cv)

    def neighbour_pairs(self) -> int:
        """Ordered fluid-fluid pairs within 2h at the current state (for cost figures)."""
        return int(_count_pairs(self.n_active, self.x, self.z, self.cell, self.cell_start,
                                self.grid.nx, self.grid.nz, self.params.smoothing_length))

    # ------------------------------------------------------------------ stepping
    def step(self):
        """One step of size self.dt (predictor-corrector or Verlet: params.integrator); then the
        next dt."""
        prm = self.params
        t0 = _time.perf_counter()
        dt = self.dt
        self._sort()
        self._sort_walls()
        shepard_now = (prm.shepard_every > 0 and self.step_count > 0
                       and self.step_count % prm.shepard_every == 0
                       and not self._frozen_density)
        if shepard_now:
            x_lo, x_hi, z_lo, z_hi = prm.shepard_region
            equations.shepard_density(self.n_active, self.x, self.z, self.rho, self.mass,
                                      self.cell, self.cell_start, self.grid.nx, self.grid.nz,
                                      prm.smoothing_length, x_lo, x_hi, z_lo, z_hi,
                                      self._shepard_out)
            self.rho[: self.n_active] = self._shepard_out[: self.n_active]
        n = self.n_active
        y0 = self._y0
        self._y0_rows[:, :n] = self._fluid[: self._y0_rows.shape[0], :n]
        if self._verlet:
            self._verlet_advance(dt, shepard_now)
        else:
            # predictor: rates at t_n
            self._set_walls(self.time)
            adv_u, adv_w = self._rates(drop_base_rho=y0["rho"], drop_span=0.5 * dt)
            integrator.advance(n, 0.5 * dt, y0["x"], y0["z"], y0["u"], y0["w"], y0["rho"],
                               adv_u, adv_w, self.ax, self.az, self.drho_dt,
                               self.x, self.z, self.u, self.w, self.rho)
            # corrector: rates at t_n + dt/2, then y_{n+1} = y_n + dt R(y_half)
            self._set_walls(self.time + 0.5 * dt)
            adv_u, adv_w = self._rates(drop_base_rho=y0["rho"], drop_span=dt)
            integrator.advance(n, dt, y0["x"], y0["z"], y0["u"], y0["w"], y0["rho"],
                               adv_u, adv_w, self.ax, self.az, self.drho_dt,
                               self.x, self.z, self.u, self.w, self.rho)
        if (prm.particle_shifting > 0.0 and self.time < prm.particle_shifting_until
                and not self._frozen_density):  # not in relax_at_frozen_density's pseudo-time
            # the kernel-sum gradients of the last stage (positions of t_n + dt/2; Verlet: t_n)
            h = self._h
            equations.shift_particles(n, self.x, self.z, self.gamma_x, self.gamma_z,
                                      self._near_wall, prm.particle_shifting * h * h,
                                      self._shift_surface_limit, SHIFT_MAX_H * h)
        if self._sponges.shape[0]:
            integrator.sponge_damping(n, self.x, self.u, self.w, self.u_previous,
                                      self.w_previous, self._sponges, dt)
        self.time += dt
        self.step_count += 1
        self._set_walls(self.time)
        self._guard()
        self.dt = self._next_dt()
        if not self.dt >= self._dt_floor:
            raise SimulationError(
                f"t = {self.time:.6g} s, step {self.step_count}: time step collapsed to "
                f"{self.dt:.3g} s (floor {self._dt_floor:.3g} s = {prm.dt_collapse_ratio:g} x "
                f"acoustic dt); largest acceleration at particle "
                f"{self._worst_particle_text()}",
                {"time": self.time, "step": self.step_count, "dt": self.dt})
        self.stats.steps += 1
        self.stats.compute_seconds += _time.perf_counter() - t0
        for obs in self.observers:
            obs(self)

    def _verlet_advance(self, dt: float, filtered: bool):
        """Verlet: rates at t_n, then r, v, rho at t_n+1 (integrator.verlet_step); an Euler
        step every verlet_euler_every steps, after a Shepard filter and on a restart."""
        prm = self.params
        self._set_walls(self.time)
        euler = (self.verlet_restart or filtered
                 or self.step_count % prm.verlet_euler_every == 0)
        if euler:
            adv_u, adv_w = self._rates(drop_base_rho=self.rho, drop_span=dt)
        else:
            adv_u, adv_w = self._rates(lagged=True, drop_base_rho=self.rho_previous,
                                       drop_span=self.dt_previous + dt)
        integrator.verlet_step(self.n_active, dt, self.dt_previous, euler, self.x, self.z,
                               self.u, self.w, self.rho, self.u_previous, self.w_previous,
                               self.rho_previous, adv_u, adv_w, self.ax, self.az, self.drho_dt)
        self.dt_previous = dt
        self.verlet_restart = False

    @property
    def stages_per_step(self) -> int:
        """Rate evaluations (pair-loop passes) per step: 2 (predictor-corrector) or 1 (Verlet)."""
        return 1 if self._verlet else 2

    def _worst_particle_text(self) -> str:
        n = self.n_active
        acc = np.hypot(self.ax[:n], self.az[:n])
        i = int(np.argmax(acc))
        return (f"#{int(self.particle_id[i])} at ({self.x[i]:.4g}, {self.z[i]:.4g}), "
                f"|a| = {acc[i]:.3g} m/s^2")

    def _guard(self):
        n = self.n_active
        prm = self.params
        lo, hi = prm.density_limits
        outside, bad = integrator.state_flags(n, self.x, self.z, self.u, self.w, self.rho,
                                              lo * prm.rest_density, hi * prm.rest_density)
        if outside:
            out = np.flatnonzero((self.rho[:n] < lo * prm.rest_density)
                                 | (self.rho[:n] > hi * prm.rest_density))
            # as DualSPHysics does with its density limits: the particle is taken out of the
            # interactions, counted as escaped (the escape limit applies), never dropped silently
            self._escape(out, reason=f"left the density range [{lo:g}, {hi:g}] rho0",
                         kind="density")
        total_mass = float(np.sum(self.mass))
        if not abs(total_mass - self._initial_mass) <= 1e-12 * self._initial_mass:
            raise SimulationError(
                f"t = {self.time:.6g} s, step {self.step_count}: fluid mass drift: "
                f"{total_mass:.12g} kg/m now, {self._initial_mass:.12g} kg/m at the start",
                {"time": self.time, "step": self.step_count})
        if not bad:
            return
        # looked at again: the density escape above zeroes the velocities it takes out
        finite = np.isfinite(self.x[:n]) & np.isfinite(self.z[:n]) & np.isfinite(
            self.u[:n]) & np.isfinite(self.w[:n]) & np.isfinite(self.rho[:n]) & (
            self.rho[:n] > 0)
        idx = np.flatnonzero(~finite)
        if idx.size:
            pts = ", ".join(f"#{int(self.particle_id[i])} from ({self._y0['x'][i]:.4g}, "
                            f"{self._y0['z'][i]:.4g})" for i in idx[:5])
            raise SimulationError(
                f"t = {self.time:.6g} s, step {self.step_count}: non-finite state or density <= 0 in "
                f"{idx.size} fluid particles: {pts}",
                {"time": self.time, "step": self.step_count,
                 "particles": self.particle_id[idx].tolist(),
                 "x": self._y0["x"][idx].tolist(), "z": self._y0["z"][idx].tolist()})

    def relax_at_frozen_density(self, duration: float, damping_time: float):
        """Let the particles rearrange at fixed densities, then give them back their velocities.

        :meth:`settle` for ``duration`` seconds of pseudo-time (velocities damped with
        ``damping_time``, walls at rest, the clock reset after it) with every density rate set
        to 0 and no Shepard filter, so each particle keeps its mass, density and, afterwards,
        its velocity: mass, momentum and sum m/rho are exactly those before. Only positions
        change. The pressure term moves a disordered arrangement towards one consistent with
        its densities; with the density free, that first rearrangement changes the densities
        instead (the kernel sum falls as the particles spread, the continuity density with it)
        and the fluid then compacts under its own weight (after a particle split:
        docs/refinement.md). Returns the largest displacement (m).
        """
        n = self.n
        before = np.empty((4, n))  # u, w, x, z by particle id (the sort permutes the arrays)
        before[:, self.particle_id[:n]] = (self.u[:n], self.w[:n], self.x[:n], self.z[:n])
        self._frozen_density = True
        try:
            self.settle(duration, damping_time=damping_time)
        finally:
            self._frozen_density = False
        u, w, x, z = before[:, self.particle_id[:n]]
        self.u[:n] = u
        self.w[:n] = w
        self._rates()  # settle's last rates had the velocities at 0
        self.dt = self._next_dt()
        return float(np.max(np.hypot(self.x[:n] - x, self.z[:n] - z)))

    def settle(self, duration: float, damping_time: float = 0.02):
        """Relax the initial lattice towards equilibrium before a run.

        Steps for ``duration`` seconds of pseudo-time with the velocities damped after each step
        by exp(-dt / damping_time), walls held at their t = 0 position, then resets the clock
        to where it was. A lattice cut from a square grid is not in SPH equilibrium next to a
        repulsive wall (the wall force reaches 2h into the fluid) nor at the free surface; without
        this the start-up transient rings on, because the paper's model (laminar + SPS viscosity)
        has almost no dissipation of acoustic waves.
        """
        if duration <= 0:
            return
        t_start, steps_start = self.time, self.step_count
        motions, self.motions = self.motions, {}
        try:
            end = self.time + duration
            while self.time < end - 1e-12:
                self.step()
                factor = math.exp(-self.dt / damping_time)
                n = self.n_active
                self.u[:n] *= factor
                self.w[:n] *= factor
                self.u_previous[:n] *= factor
                self.w_previous[:n] *= factor
        finally:
            self.motions = motions
        self.time, self.step_count = t_start, steps_start
        self.tau_xx[:] = 0.0
        self.tau_xz[:] = 0.0
        self.tau_zz[:] = 0.0
        self.u[: self.n_active] = 0.0
        self.w[: self.n_active] = 0.0
        self.verlet_restart = True
        self._set_walls(self.time)
        self._sort_walls()
        self._rates()
        self.dt = self._next_dt()

    def run(self, end_time: float, max_steps: int | None = None):
        """Step until ``end_time`` (the last step is shortened to land on it)."""
        steps = 0
        while self.time < end_time - 1e-12:
            if self.time + self.dt > end_time:
                self.dt = end_time - self.time
            self.step()
            steps += 1
            if max_steps is not None and steps >= max_steps:
                break

    # ------------------------------------------------------------------ views
    def fluid_state(self) -> dict[str, np.ndarray]:
        """Copies of the active fluid state, in original particle order (for output/tests)."""
        n = self.n
        order = np.argsort(self.particle_id[:n])
        eos.update_pressure(self.n, self.rho, self.params.rest_density, self.params.stiffness,
                            self.params.ref_sound_speed, self.p, self.c)
        return {k: getattr(self, k)[order].copy() for k in ("x", "z", "u", "w", "rho", "mass",
                                                            "p", "active")}

    def total_mass(self) -> float:
        return float(self.mass.sum())


def particles_text(event: dict, most: int = 5) -> str:
    """'#id at (x, z), ...' for the first ``most`` particles of an escape event."""
    return ", ".join(f"#{i} at ({x:.4g}, {z:.4g})" for i, x, z in
                     zip(event["particles"][:most], event["x"][:most], event["z"][:most]))


def _index_or_slice(idx: np.ndarray):
    """A slice for a contiguous run of indices (views, no fancy-indexing cost), else idx."""
    if idx.size and idx[-1] - idx[0] == idx.size - 1:
        return slice(int(idx[0]), int(idx[-1]) + 1)
    return idx


@numba.njit(cache=True, parallel=True)
def _count_pairs(n, x, z, cell, cell_start, nx, nz, h):
    support2 = 4.0 * h * h
    total = 0
    for a in numba.prange(n):
        c = cell[a]
        cx = c % nx
        cz = c // nx
        k = 0
        for jz in range(max(cz - 1, 0), min(cz + 2, nz)):
            start, end = neighbours.row_span(cell_start, jz * nx, cx, nx)
            for b in range(start, end):
                if b != a:
                    rx = x[a] - x[b]
                    rz = z[a] - z[b]
                    if rx * rx + rz * rz < support2:
                        k += 1
        total += k
    return total


def interpolate(solver: "Solver", px, pz, field: str = "p"):
    """Shepard-normalised interpolation of a fluid field ('p', 'u', 'w', 'rho') at points.

    Returns (values, volume_fraction); uses the cell list of the current step, so call it from
    an observer (after a step) or after construction.
    """
    from sphflume.sph.interpolation import shepard_interpolate

    px = np.ascontiguousarray(px, dtype=np.float64)
    pz = np.ascontiguousarray(pz, dtype=np.float64)
    if field == "p":
        prm = solver.params
        eos.update_pressure(solver.n_active, solver.rho, prm.rest_density, prm.stiffness,
                            prm.ref_sound_speed, solver.p, solver.c)
    values = np.zeros(px.size)
    fraction = np.zeros(px.size)
    g = solver.grid
    shepard_interpolate(px, pz, solver.x, solver.z, solver.rho, solver.mass, getattr(solver, field),
                        solver.cell_start, g.x_min, g.z_min, g.size, g.nx, g.nz,
                        solver.params.smoothing_length, values, fraction)
    return values, fraction
