"""Still-water tank and dam break on a dry bed: set-ups and the metrics the tests check."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sphflume.probes.measure import carried_pressure
from sphflume.scene.lattice import jitter_positions
from sphflume.sph.boundary import polyline_wall
from sphflume.sph.eos import hydrostatic_density
from sphflume.sph.solver import Solver, SolverParams, interpolate

GRAVITY = 9.81

#: Martin & Moyce (1952), Table 2, n^2 = 2: dimensionless time T = t sqrt(2 g / a) and surge
#: front position Z = x / a (as quoted in the project's SPH core issue).
MARTIN_MOYCE_1952 = np.array([
    (0.84, 1.22), (1.19, 1.44), (1.43, 1.67), (1.63, 1.89), (1.83, 2.11), (1.98, 2.33),
    (2.20, 2.56), (2.32, 2.78), (2.51, 3.00), (2.65, 3.22), (2.83, 3.44), (2.98, 3.67),
    (3.11, 3.89), (3.33, 4.11),
])


def square_lattice(x0, x1, z0, z1, dx):
    """Cell-centred square lattice filling [x0, x1] x [z0, z1] (particles dx/2 from the edges)."""
    xs = np.arange(x0 + dx / 2, x1 - dx / 4, dx)
    zs = np.arange(z0 + dx / 2, z1 - dx / 4, dx)
    xx, zz = np.meshgrid(xs, zs)
    return xx.ravel(), zz.ravel()


def open_box_walls(width, height, dx, spacing_ratio=0.5):
    """Left wall, bottom and right wall of a box [0, width] x [0, height], fluid inside."""
    return polyline_wall([(0.0, height), (0.0, 0.0), (width, 0.0), (width, height)],
                         spacing_ratio * dx, "left")


def still_tank(width=1.0, depth=0.4, dx=0.02, lattice_jitter=0.0, lattice_seed=0,
               **params) -> Solver:
    """Tank with water at rest; the initial density is hydrostatic with zero pressure at the top
    particle row (depth - dx/2), which is where the SPH free surface sits. ``lattice_jitter``
    (fraction of dx) moves the lattice's nodes as a scene's ``numerics.lattice_jitter`` does
    (:func:`sphflume.scene.lattice.jitter_positions`); ``params`` are SolverParams fields."""
    x, z = square_lattice(0.0, width, 0.0, depth, dx)
    x, z = jitter_positions(x, z, dx, lattice_jitter, lattice_seed)
    prm = SolverParams(dx=dx, still_water_depth=depth, still_water_level=depth, **params)
    rho = hydrostatic_density(z, depth - dx / 2, prm.rest_density, prm.stiffness, prm.gravity)
    walls = open_box_walls(width, 1.5 * depth, dx)
    return Solver(prm, x, z, rho, rho * dx * dx, walls,
                  (-2 * dx, width + 2 * dx, -2 * dx, 1.5 * depth))


def settled_still_tank(width=1.0, depth=0.4, dx=0.02, run_time=2.0, **params):
    """:func:`still_tank` settled for 0.5 s (damping time 0.05 s) and run for ``run_time``
    seconds: (solver, the sorted particle masses at the start), for the still-water checks."""
    solver = still_tank(width=width, depth=depth, dx=dx, **params)
    mass0 = np.sort(solver.mass)
    solver.settle(0.5, damping_time=0.05)
    solver.run(run_time)
    return solver, mass0


def settled_still_tank_metrics(width=1.0, depth=0.4, dx=0.02, run_time=2.0, **params):
    """Issue #3's still-tank check: :func:`settled_still_tank`, then :func:`still_tank_metrics`
    averaged over 0.5 s more (25 samples): (solver, the sorted masses at the start, metrics)."""
    solver, mass0 = settled_still_tank(width=width, depth=depth, dx=dx, run_time=run_time,
                                       **params)
    metrics = still_tank_metrics(solver, width, depth, average_time=0.5, samples=25)
    return solver, mass0, metrics


@dataclass
class StillTankMetrics:
    max_speed: float                 # m/s
    reference_speed: float           # sqrt(g h), m/s
    max_pressure_error: float        # relative, below the top two rows (the probes' carried
                                     # pressure, probes.measure.carried_pressure)
    max_pressure_error_plain: float  # the same with plain Shepard interpolation of P
    surface_level: float             # mean z of the top particle row, m
    zero_pressure_level: float       # fitted level where P = 0, m
    escaped: int
    crossed_walls: int


def still_tank_metrics(solver: Solver, width: float, depth: float, x_probe: float | None = None,
                       average_time: float = 0.0, samples: int = 10):
    """Pressure profile error against rho0 g (h_s - z) and the largest particle speed.

    With ``average_time`` > 0 the solver is advanced by that time and the probe pressures are
    averaged over ``samples`` equally spaced instants (the hydrostatic profile is a mean state;
    WCSPH pressure carries acoustic noise of a few cm of head at coarse resolution).

    The probe pressure is the flume's: each particle's pressure carried hydrostatically to the
    probe's height, Shepard-averaged (probes.measure.carried_pressure). Plain Shepard
    interpolation of P reads the kernel-weighted centroid's pressure, which lies above a probe
    on the bottom row (the kernel sees water on one side only): at dx = 0.02 m about 0.3 dx of
    head low there; its error is reported beside (``max_pressure_error_plain``). A first-order
    (linear moving least squares) interpolation of P, which assumes nothing about the field,
    read within 0.5 % of the carried pressure at the bed probe (a test build, still tank,
    renormalised density diffusion: 2.4 against 1.9 % error, plain Shepard 3.9 %).

    h_s is the level where the SPH pressure vanishes, fitted (slope fixed at rho0 g) as the mean
    of z + P/(rho0 g) over the probes: in SPH that level lies within a fraction of dx of the top
    particle row, whose mean height is reported as ``surface_level``. Probes every dx/2 on a
    vertical line at ``x_probe`` (default: mid tank) from dx/2 above the bottom to 2h below the
    top row (below the top two rows and out of the reach of the top row's truncated kernel).
    """
    st = solver.fluid_state()
    dx = solver.params.dx
    act = st["active"]
    z_top = st["z"][act].max()
    surface = float(st["z"][act & (st["z"] > z_top - 0.5 * dx)].mean())
    x_probe = width / 2 if x_probe is None else x_probe
    pz = np.arange(dx / 2, surface - 2 * solver.params.smoothing_length + 1e-9, dx / 2)
    px = np.full_like(pz, x_probe)
    pressure, plain = np.zeros_like(pz), np.zeros_like(pz)
    n_samples = samples if average_time > 0 else 1
    for _ in range(n_samples):
        if average_time > 0:
            solver.run(solver.time + average_time / samples)
        pressure += carried_pressure(solver, px, pz, pz)[0] / n_samples
        plain += interpolate(solver, px, pz)[0] / n_samples
    st = solver.fluid_state()
    act = st["active"]
    prm = solver.params
    zero_level, error = _hydrostatic_fit(pz, pressure, prm.rest_density * prm.gravity)
    _, error_plain = _hydrostatic_fit(pz, plain, prm.rest_density * prm.gravity)
    speed = np.hypot(st["u"], st["w"])[act]
    crossed = int(np.sum((st["x"] < 0) | (st["x"] > width) | (st["z"] < 0)))
    return StillTankMetrics(float(speed.max()), math.sqrt(prm.gravity * depth),
                            float(error.max()), float(error_plain.max()), surface, zero_level,
                            solver.escaped_total, crossed)


def _hydrostatic_fit(z, pressure, weight_density):
    """(h_s, relative error): the zero-pressure level fitted with the slope rho0 g fixed (the
    mean of z + P/(rho0 g)) and |P - rho0 g (h_s - z)| / (rho0 g (h_s - z)) at each z."""
    zero_level = float(np.mean(z + pressure / weight_density))
    expected = weight_density * (zero_level - z)
    return zero_level, np.abs(pressure - expected) / expected


def dam_break(a=0.2, dx=0.01, tank_length_ratio=5.0, **params) -> Solver:
    """Water column a wide and 2a high (n^2 = 2) at the left end of a dry tank."""
    x, z = square_lattice(0.0, a, 0.0, 2 * a, dx)
    height = 2 * a
    prm = SolverParams(dx=dx, still_water_depth=height, still_water_level=height,
                       **params)
    rho = hydrostatic_density(z, height - dx / 2, prm.rest_density, prm.stiffness, prm.gravity)
    length = tank_length_ratio * a
    walls = open_box_walls(length, 1.5 * height, dx)
    return Solver(prm, x, z, rho, rho * dx * dx, walls,
                  (-2 * dx, length + 2 * dx, -2 * dx, 1.5 * height))


def surge_front(solver: Solver, band: float | None = None) -> float:
    """Surge front: largest x of the active particles within ``band`` (default 2 dx) of the bed."""
    dx = solver.params.dx
    band = 2 * dx if band is None else band
    n = solver.n_active
    near_bed = solver.z[:n] < band
    return float(solver.x[:n][near_bed].max()) + dx / 2


def dam_break_front_history(a=0.2, dx=0.01, t_star_end=3.4, samples=40, **params):
    """(T, Z) of the simulated surge front at `samples` dimensionless times up to t_star_end."""
    solver = dam_break(a=a, dx=dx, **params)
    scale = math.sqrt(2 * GRAVITY / a)
    out = []
    for t_star in np.linspace(0.2, t_star_end, samples):
        solver.run(t_star / scale)
        out.append((t_star, surge_front(solver) / a))
    return np.array(out), solver


def front_rms_error(history: np.ndarray, max_shift: float = 0.3):
    """Relative RMS error of the front against Martin & Moyce (1952), best time shift fitted.

    Returns (rms, shift): shift in [-max_shift, max_shift] minimises the RMS of
    (Z_sim(T + shift) - Z_exp) / Z_exp over the experiment's 0.8 <= T <= 3.3 points.
    """
    t_sim, z_sim = history[:, 0], history[:, 1]
    t_exp, z_exp = MARTIN_MOYCE_1952[:, 0], MARTIN_MOYCE_1952[:, 1]
    best = (math.inf, 0.0)
    for shift in np.linspace(-max_shift, max_shift, 61):
        t_eval = t_exp + shift
        if t_eval.min() < t_sim.min() or t_eval.max() > t_sim.max():
            continue
        rel = (np.interp(t_eval, t_sim, z_sim) - z_exp) / z_exp
        rms = float(np.sqrt(np.mean(rel**2)))
        if rms < best[0]:
            best = (rms, float(shift))
    return best
