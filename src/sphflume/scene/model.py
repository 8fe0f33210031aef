"""Typed, immutable scene description (the loader fills every default; SI units).

The solver reads a :class:`Scene` only; it never sees the YAML. Sequences are tuples so that
the whole tree is frozen and hashable. Methods return NumPy arrays where the solver wants them
(wall vertices and fluid normals, fluid particles, probe points of force panels).
docs/scene.md describes every field.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from sphflume.scene import geometry

__all__ = [
    "Numerics", "Physics", "Box", "OpenBox", "Wall", "FluidRectangle", "FluidFill", "Wave",
    "WaveComponents",
    "Paddle", "Gauge", "Probe", "ForcePanel", "Block", "BLOCK_FACES", "SnapshotWindow", "Run",
    "Refinement", "Scene", "DEFAULT_H_FACTOR",
]

#: h = 0.92 sqrt(2) dx (SPHysics 2D; DESIGN section 3)
DEFAULT_H_FACTOR = 0.92 * math.sqrt(2.0)

Point = tuple[float, float]


@dataclass(frozen=True)
class Numerics:
    """Resolution and numerical constants."""

    dx: float
    h_factor: float = DEFAULT_H_FACTOR
    sound_speed_coef: float = 16.0
    reference_depth: float | None = None  # resolved by the loader
    cfl: float = 0.2
    integrator: str = "predictor_corrector"
    verlet_euler_every: int = 10
    verlet_lagged_damping: bool = True
    pair_precision: str = "float64"
    rest_density: float = 1000.0
    gravity: float = 9.81
    wall_clearance: float = 0.5
    lattice_origin: Point = (0.0, 0.0)
    lattice_jitter: float = 0.0
    lattice_seed: int = 0

    @property
    def smoothing_length(self) -> float:
        """h = h_factor * dx (m)."""
        return self.h_factor * self.dx

    @property
    def sound_speed(self) -> float:
        """c0 = coef * sqrt(g * reference_depth) (m/s) (Monaghan 1994; SPHysics 2D)."""
        if self.reference_depth is None:
            raise ValueError("numerics.reference_depth is not resolved")
        return self.sound_speed_coef * math.sqrt(self.gravity * self.reference_depth)

    @property
    def tait_b(self) -> float:
        """Tait EOS stiffness B = c0^2 rho0 / 7 (Pa)."""
        return self.sound_speed**2 * self.rest_density / 7.0

    @property
    def particle_mass(self) -> float:
        """Mass per particle per metre of flume width, rho0 dx^2 (kg/m)."""
        return self.rest_density * self.dx**2


@dataclass(frozen=True)
class Physics:
    """Physics switches; a term that is off costs nothing in the solver."""

    sps: bool = True
    shepard_every: int = 30
    xsph_epsilon: float = 0.0
    viscosity: float = 1.0e-6
    artificial_alpha: float = 0.02
    density_diffusion: float = 0.1
    density_diffusion_form: str = "hydrostatic"
    particle_shifting: float = 0.0
    kernel_correction: bool = True
    kernel_correction_at_surface: bool = False
    wall_model: str = "consistent_corners"
    #: range of the walls' repulsive barrier in dx (None: the wall model's, 0.5 for the ghost
    #: wall models, 2h/dx for monaghan_kos); docs/scene.md
    barrier_range: float | None = None
    #: ghost rows summed over a mirrored lattice's columns (SolverParams.ghost_row_sum)
    ghost_row_sum: bool = False
    #: right-angle concave corners' ghost terms (SolverParams.concave_corner_terms)
    concave_corner_terms: bool = False
    settle_time: float = 0.5
    #: where the SPS stress acts (None: everywhere); an OpenBox (defined below)
    sps_region: "OpenBox | None" = None


@dataclass(frozen=True)
class Box:
    x_min: float
    x_max: float
    z_min: float
    z_max: float

    def contains(self, x, z) -> np.ndarray | bool:
        """True where (x, z) lies inside the closed box."""
        x = np.asarray(x, dtype=float)
        z = np.asarray(z, dtype=float)
        inside = (x >= self.x_min) & (x <= self.x_max) & (z >= self.z_min) & (z <= self.z_max)
        return bool(inside) if inside.ndim == 0 else inside


@dataclass(frozen=True)
class OpenBox:
    """A box whose missing bounds are unbounded (None)."""

    x_min: float | None = None
    x_max: float | None = None
    z_min: float | None = None
    z_max: float | None = None

    def contains(self, x, z) -> np.ndarray | bool:
        x = np.asarray(x, dtype=float)
        z = np.asarray(z, dtype=float)
        inside = np.ones(np.broadcast(x, z).shape, dtype=bool)
        if self.x_min is not None:
            inside &= x >= self.x_min
        if self.x_max is not None:
            inside &= x <= self.x_max
        if self.z_min is not None:
            inside &= z >= self.z_min
        if self.z_max is not None:
            inside &= z <= self.z_max
        return bool(inside) if inside.ndim == 0 else inside


@dataclass(frozen=True)
class Wall:
    """A fixed wall: polyline vertices in order of travel and the side its fluid is on."""

    name: str
    vertices: tuple[Point, ...]
    fluid_side: Literal["left", "right"]
    fluid_point: Point | None = None

    def array(self) -> np.ndarray:
        """Vertices as an (n, 2) float64 array [[x, z], ...]."""
        return np.asarray(self.vertices, dtype=float).reshape(-1, 2)

    def fluid_normals(self) -> np.ndarray:
        """Unit normals (n - 1, 2) of the segments, pointing into the fluid."""
        return geometry.fluid_normals(self.vertices, self.fluid_side)

    @property
    def side_sign(self) -> int:
        """+1 when the fluid is on the left of travel, -1 on the right."""
        return 1 if self.fluid_side == "left" else -1


@dataclass(frozen=True)
class FluidRectangle:
    """Water filling a rectangle (minus the wall clearance); z_max is its free surface."""

    name: str
    x_min: float
    x_max: float
    z_min: float
    z_max: float
    type: Literal["rectangle"] = "rectangle"

    @property
    def surface(self) -> float:
        return self.z_max


@dataclass(frozen=True)
class FluidFill:
    """Water up to ``level`` on the fluid side of the walls, between x_min and x_max."""

    name: str
    level: float
    x_min: float
    x_max: float
    type: Literal["fill"] = "fill"

    @property
    def surface(self) -> float:
        return self.level


@dataclass(frozen=True)
class WaveComponents:
    """Spectral components of a target elevation at the coupling section (resolved from the
    series file): eta(t) = sum a cos(2 pi f t + phase); frequency Hz, amplitude m, phase rad."""

    frequency: tuple[float, ...]
    amplitude: tuple[float, ...]
    phase: tuple[float, ...]

    def elevation(self, t) -> np.ndarray:
        """Target elevation (m) at the coupling section at times t (s)."""
        t = np.asarray(t, dtype=float)
        arg = 2.0 * np.pi * np.multiply.outer(t, np.array(self.frequency)) + np.array(self.phase)
        return np.cos(arg) @ np.array(self.amplitude)

    @property
    def peak_period(self) -> float:
        """Period (s) of the component of largest amplitude."""
        return 1.0 / self.frequency[int(np.argmax(self.amplitude))]

    @property
    def significant_height(self) -> float:
        """Spectral significant height H_m0 = 4 sqrt(m0), m0 = sum a^2/2 (m)."""
        return 4.0 * math.sqrt(0.5 * float(np.sum(np.square(self.amplitude))))


@dataclass(frozen=True)
class Wave:
    """Target wave of the piston: a regular wave (linear, or second order with ``order: 2``)
    or an elevation series at a coupling section (``type: series``); docs/scene.md."""

    type: Literal["regular", "series"] = "regular"
    # regular
    height: float | None = None
    period: float | None = None
    order: int = 1
    # series
    file: str | None = None
    variable: str = "elevation"
    gauge: str | None = None
    window: tuple[float, float] | None = None
    x_coupling: float | None = None  # resolved: paddle x0
    energy_fraction: float = 0.999
    min_frequency: float | None = None
    max_frequency: float | None = None
    components: WaveComponents | None = None  # resolved: from the file
    # both
    ramp_time: float | None = None  # resolved: 2 T (series: 2 peak periods)
    absorption: bool = True
    absorption_gain: Literal["shallow_water", "transfer_function"] = "shallow_water"
    drift_correction: bool = True
    drift_time: float | None = None  # resolved: 2 T (series: 2 peak periods)

    @property
    def target_height(self) -> float:
        """H (m) of a regular wave; H_m0 of the components of a series."""
        return self.height if self.type == "regular" else self.components.significant_height

    @property
    def target_period(self) -> float:
        """T (s) of a regular wave; the peak period of the components of a series."""
        return self.period if self.type == "regular" else self.components.peak_period


@dataclass(frozen=True)
class Paddle:
    """Piston wavemaker: a vertical face at x0 from z_min to z_max, fluid on its +x side."""

    wave: Wave
    x0: float = 0.0
    z_min: float | None = None  # resolved: bed at x0
    z_max: float | None = None  # resolved: domain z_max
    depth: float | None = None  # resolved: water_level - bed at x0

    def face(self, displacement: float = 0.0) -> np.ndarray:
        """Face polyline (2, 2) travelled upwards, fluid on its right (+x), at x0 + displacement."""
        x = self.x0 + displacement
        return np.array([[x, self.z_min], [x, self.z_max]], dtype=float)

    fluid_side = "right"


@dataclass(frozen=True)
class Gauge:
    """Free-surface gauge at x."""

    name: str
    x: float


@dataclass(frozen=True)
class Probe:
    """Pressure probe at a point."""

    name: str
    x: float
    z: float


@dataclass(frozen=True)
class ForcePanel:
    """A straight piece of wall over which pressure is integrated (force per metre of wall).

    ``start``/``end`` lie on a wall; ``normal`` is the unit wall normal into the fluid (taken
    from that wall); probes sit at the centres of ``n_probes`` equal sub-segments, moved
    ``offset`` along the normal into the fluid (midpoint rule).
    """

    name: str
    start: Point
    end: Point
    n_probes: int
    offset: float
    normal: Point
    wall: str

    @property
    def length(self) -> float:
        return math.hypot(self.end[0] - self.start[0], self.end[1] - self.start[1])

    @property
    def spacing(self) -> float:
        return self.length / self.n_probes

    def probe_points(self) -> tuple[np.ndarray, np.ndarray]:
        """x, z (each (n_probes,)) of the probes, offset into the fluid."""
        s = (np.arange(self.n_probes) + 0.5) / self.n_probes
        x = self.start[0] + s * (self.end[0] - self.start[0]) + self.offset * self.normal[0]
        z = self.start[1] + s * (self.end[1] - self.start[1]) + self.offset * self.normal[1]
        return x, z

    def weights(self) -> np.ndarray:
        """Length (m) of panel each probe stands for; force = sum(p * weights) (N/m)."""
        return np.full(self.n_probes, self.spacing)

    def hydrostatic_force(self, water_level: float, rest_density: float, gravity: float) -> float:
        """Still-water force on the panel, int rho0 g (z_swl - z)^+ ds (N/m), exact.

        The pressure is linear in z along a straight panel, so the integral of its positive
        part is the area of a trapezoid or triangle.
        """
        z1, z2 = self.start[1], self.end[1]
        p1 = rest_density * gravity * (water_level - z1)
        p2 = rest_density * gravity * (water_level - z2)
        if p1 <= 0.0 and p2 <= 0.0:
            return 0.0
        if p1 >= 0.0 and p2 >= 0.0:
            return 0.5 * (p1 + p2) * self.length
        # wetted fraction of the panel from the end with positive pressure
        wet = max(p1, p2) / (abs(p1) + abs(p2))
        return 0.5 * max(p1, p2) * wet * self.length


#: faces of a block, named in its own frame (before the rotation), in counter-clockwise order
BLOCK_FACES = ("bottom", "right", "top", "left")


@dataclass(frozen=True)
class Block:
    """A fixed rectangular solid (an armour unit) with the water around it: a closed wall plus
    a force record (Didier et al. 2012b model porous armour as such blocks).

    The block is ``width`` x ``height`` (m) in its own frame, rotated by ``angle`` (degrees,
    counter-clockwise) about ``center``. Each face carries force-panel probes ``spacing`` apart
    (centres of equal sub-segments), ``offset`` into the fluid along the face's outward normal.
    ``wetted`` (resolved by the loader, one flag per probe, faces in BLOCK_FACES order) is
    False where the face lies on another solid (the underlayer, another block) or on a face
    named in ``dry_faces``: no water acts there. The force on the block is
    F = sum_k wetted_k p_k (-n_k) ds_k (N per metre of width); docs/scene.md ("blocks").
    """

    name: str
    center: Point
    width: float
    height: float
    angle: float = 0.0
    spacing: float | None = None  # resolved: dx
    offset: float | None = None  # resolved: dx
    dry_faces: tuple[str, ...] = ()
    wetted: tuple[bool, ...] = ()  # resolved: contact detection and dry_faces

    def _axes(self) -> tuple[np.ndarray, np.ndarray]:
        """Unit vectors of the block's own x and z axes in the flume frame."""
        a = math.radians(self.angle)
        return np.array([math.cos(a), math.sin(a)]), np.array([-math.sin(a), math.cos(a)])

    def corners(self) -> np.ndarray:
        """(4, 2) corners, counter-clockwise from the bottom left (own frame)."""
        ex, ez = self._axes()
        c = np.asarray(self.center, dtype=float)
        hw, hh = 0.5 * self.width, 0.5 * self.height
        return np.array([c - hw * ex - hh * ez, c + hw * ex - hh * ez,
                         c + hw * ex + hh * ez, c - hw * ex + hh * ez])

    def face_segments(self) -> tuple[np.ndarray, np.ndarray]:
        """Start and end points (each (4, 2)) of the faces in BLOCK_FACES order, travelled
        counter-clockwise (the block on the left, the water on the right)."""
        c = self.corners()
        return c, np.roll(c, -1, axis=0)

    def face_normals(self) -> np.ndarray:
        """(4, 2) outward unit normals (out of the block, into the water) of the faces."""
        ex, ez = self._axes()
        return np.array([-ez, ex, ez, -ex])

    def face_lengths(self) -> tuple[float, float, float, float]:
        return (self.width, self.height, self.width, self.height)

    def wall(self) -> Wall:
        """The block's outline as a closed wall polyline, counter-clockwise from the middle of
        the bottom face back to it, water on the right (so every corner is a convex corner
        seen from the water and gets a fan of wall particles; sph.boundary.closed_wall)."""
        a, b = self.face_segments()
        mid = 0.5 * (a[0] + b[0])
        loop = [mid, b[0], b[1], b[2], b[3], mid]
        return Wall(name=self.name, vertices=tuple((float(x), float(z)) for x, z in loop),
                    fluid_side="right")

    def probes_per_face(self) -> tuple[int, ...]:
        """Number of probes on each face: ceil(length / spacing)."""
        spacing = self.spacing
        return tuple(max(1, math.ceil(length / spacing - 1e-9)) for length in self.face_lengths())

    def probe_layout(self):
        """Per probe (all faces, BLOCK_FACES order): face point (n, 2) at the centre of its
        sub-segment, probe point (n, 2) = face point + offset * normal, outward normal (n, 2),
        sub-segment length ds (n,) and face index (n,)."""
        a, b = self.face_segments()
        normals = self.face_normals()
        base, normal, ds, face = [], [], [], []
        for k, n_probes in enumerate(self.probes_per_face()):
            s = (np.arange(n_probes) + 0.5) / n_probes
            base.append(a[k] + s[:, None] * (b[k] - a[k]))
            normal.append(np.repeat(normals[k][None, :], n_probes, axis=0))
            ds.append(np.full(n_probes, self.face_lengths()[k] / n_probes))
            face.append(np.full(n_probes, k, dtype=np.int64))
        base = np.concatenate(base)
        normal = np.concatenate(normal)
        return (base, base + self.offset * normal, normal, np.concatenate(ds),
                np.concatenate(face))

    def contains(self, x, z, margin: float = 0.0) -> np.ndarray:
        """True where (x, z) lies inside the block shrunk by ``margin`` on every side (a
        negative margin grows it)."""
        ex, ez = self._axes()
        rx = np.asarray(x, dtype=float) - self.center[0]
        rz = np.asarray(z, dtype=float) - self.center[1]
        u = rx * ex[0] + rz * ex[1]
        v = rx * ez[0] + rz * ez[1]
        return ((np.abs(u) < 0.5 * self.width - margin)
                & (np.abs(v) < 0.5 * self.height - margin))

    def force_matrix(self) -> np.ndarray:
        """(2, n_probes) M with [Fx, Fz] = M @ p (N/m): column k is -n_k ds_k for a wetted
        probe, 0 for a probe on a face in contact (water pushes a face along -n)."""
        _, _, normal, ds, _ = self.probe_layout()
        wet = np.asarray(self.wetted, dtype=float) if self.wetted else np.ones(ds.size)
        return -(normal * (ds * wet)[:, None]).T

    def hydrostatic_force(self, water_level: float, rest_density: float,
                          gravity: float) -> np.ndarray:
        """Still-water force [Fx, Fz] (N/m) on the wetted probe sub-segments, exact: each
        sub-segment's int rho0 g (z_swl - z)^+ ds (ForcePanel.hydrostatic_force) along -n.
        For a fully submerged block with every face wetted it is [0, rho0 g width height]
        (Archimedes); for a block on the bed, the weight of the water column above it."""
        base, _, normal, ds, face = self.probe_layout()
        wet = np.asarray(self.wetted, dtype=bool) if self.wetted else np.ones(ds.size, bool)
        a, b = self.face_segments()
        total = np.zeros(2)
        for k in np.flatnonzero(wet):
            direction = (b[face[k]] - a[face[k]]) / self.face_lengths()[face[k]]
            start = base[k] - 0.5 * ds[k] * direction
            end = base[k] + 0.5 * ds[k] * direction
            piece = ForcePanel(name="", start=(float(start[0]), float(start[1])),
                               end=(float(end[0]), float(end[1])), n_probes=1, offset=0.0,
                               normal=(float(normal[k, 0]), float(normal[k, 1])), wall="")
            total -= normal[k] * piece.hydrostatic_force(water_level, rest_density, gravity)
        return total


@dataclass(frozen=True)
class SnapshotWindow:
    start: float
    end: float
    interval: float

    def times(self) -> np.ndarray:
        n = int(math.floor((self.end - self.start) / self.interval + 1e-9)) + 1
        return self.start + self.interval * np.arange(n)


@dataclass(frozen=True)
class Run:
    end_time: float
    force_rate: float = 1000.0
    probe_rate: float | None = None  # resolved: force_rate
    gauge_rate: float = 50.0
    snapshot_times: tuple[float, ...] = ()
    snapshot_windows: tuple[SnapshotWindow, ...] = ()
    checkpoint_interval: float | None = None

    def all_snapshot_times(self) -> np.ndarray:
        """Sorted, de-duplicated snapshot times (s) from the list and the windows."""
        parts = [np.asarray(self.snapshot_times, dtype=float)]
        parts += [w.times() for w in self.snapshot_windows]
        times = np.unique(np.round(np.concatenate(parts), 12)) if parts else np.empty(0)
        return times[times <= self.end_time + 1e-12]


@dataclass(frozen=True)
class Sponge:
    """A damping zone (sponge layer) that absorbs the waves reaching it.

    Inside the zone the fluid's velocity is damped as by a force -rho beta(x) v per unit volume
    (Carmigniani & Violeau 2018, Ocean Engineering 163, 169-182: sponge layers with power
    functions), beta(x) = ``strength`` * s^``power``, s = (x - x_start) / (x_end - x_start)
    clipped to [0, 1]: 0 at ``x_start``, the full ``strength`` (1/s) at ``x_end`` and beyond it.
    ``x_end`` > ``x_start`` for a zone at the flume's far end, < for one towards smaller x.
    """

    name: str
    x_start: float
    x_end: float
    strength: float
    power: float = 2.0

    @property
    def length(self) -> float:
        return abs(self.x_end - self.x_start)

    def damping_rate(self, x) -> np.ndarray:
        """beta(x) (1/s) at ``x`` (m): strength * s^power (the solver's sponge_damping)."""
        s = np.clip((np.asarray(x, dtype=float) - self.x_start) / (self.x_end - self.x_start),
                    0.0, 1.0)
        return self.strength * s ** self.power

    def covers(self, x) -> np.ndarray | bool:
        """True where beta(x) > 0: past x_start towards x_end."""
        inside = (np.asarray(x, dtype=float) - self.x_start) * (self.x_end - self.x_start) > 0.0
        return bool(inside) if inside.ndim == 0 else inside


@dataclass(frozen=True)
class Refinement:
    """Particle splitting during the run (Neves et al. 2013; Didier et al., section 2.3).

    At ``split_time`` (s) every fluid particle becomes ``daughters`` particles (2, 3 or 4) and
    the run goes on at the fine spacing dx / sqrt(daughters) (docs/refinement.md).
    """

    split_time: float
    daughters: int = 4
    #: largest CFL number after the split: the fine phase runs at min(numerics.cfl, max_cfl)
    #: (the split state lost particles to the density limits at CFL 0.3 with Verlet, in the
    #: breakwater under waves; at 0.2 it did not; docs/refinement.md)
    max_cfl: float = 0.2
    #: seconds of damped relaxation of the daughters at frozen density right after the split
    #: (0 = off; Solver.relax_at_frozen_density): the daughters of a disordered coarse fluid
    #: are out of equilibrium at the fine scale, and without it their first rearrangement
    #: costs density and the water level (docs/refinement.md: the breakwater under waves,
    #: dx 0.03 -> 0.015 m, raw mean maxima -14 / -9 % against -23 / -17 % in place)
    relax_time: float = 0.03
    #: seconds of interior particle shifting (coefficient ``shift_coefficient``) after the
    #: split, 0 = none (Solver particle_shifting / particle_shifting_until): the daughters sit
    #: on their mothers' disorder, and the fine fluid packs closer than its volume says and
    #: loses level; a short burst of shifting spreads them evenly (docs/refinement.md,
    #: "Shifting after the split": the breakwater under waves, dx 0.03 -> 0.015 m, raw mean
    #: maxima -1 / -1 % of the fine run's with 0.3 s, -2 / -6 % with 0.1 s, -15 / -13 % without;
    #: at H = 0.12 m, 0.3 s: low-passed maxima -13 / +4 %, the level 4-5 mm high)
    shift_time: float = 0.3
    #: D of the burst, dr = -D h^2 grad C per step (equations.shift_particles)
    shift_coefficient: float = 0.2

    def fine_cfl(self, cfl: float) -> float:
        """CFL number of the fine phase for a run at ``cfl``: min(cfl, max_cfl)."""
        return min(cfl, self.max_cfl)

    def fine_dx(self, dx: float) -> float:
        """Particle spacing after the split (m): dx / sqrt(daughters) (dx / 2 for 4)."""
        from sphflume.sph.splitting import fine_spacing

        return fine_spacing(dx, self.daughters)


@dataclass(frozen=True)
class Scene:
    """A fully resolved scene (the loader's output); see docs/scene.md."""

    name: str
    description: str
    water_level: float
    numerics: Numerics
    physics: Physics
    domain: Box
    walls: tuple[Wall, ...]
    fluid: tuple[FluidRectangle | FluidFill, ...]
    run: Run
    paddle: Paddle | None = None
    gauges: tuple[Gauge, ...] = ()
    probes: tuple[Probe, ...] = ()
    force_panels: tuple[ForcePanel, ...] = ()
    shepard_region: OpenBox | None = None
    blocks: tuple[Block, ...] = ()
    refinement: Refinement | None = None
    sponges: tuple[Sponge, ...] = ()
    # non-fatal findings of the loader's cross-field checks (also issued as SceneWarning)
    warnings: tuple[str, ...] = field(default=(), compare=False)

    # --- convenience for the solver --------------------------------------------------
    def wall_segments(self, include_paddle: bool = True):
        """All wall segments: a (m, 2), b (m, 2) end points and side_sign (m,) (+1 left)."""
        a_list, b_list, s_list = [], [], []
        for wall in self.walls:
            a, b = geometry.segments_of(wall.vertices)
            a_list.append(a)
            b_list.append(b)
            s_list.append(np.full(len(a), wall.side_sign, dtype=float))
        if include_paddle and self.paddle is not None:
            face = self.paddle.face()
            a_list.append(face[:1])
            b_list.append(face[1:])
            s_list.append(np.array([-1.0]))
        return np.concatenate(a_list), np.concatenate(b_list), np.concatenate(s_list)

    def in_blocks(self, x, z, clearance: float = 0.0) -> np.ndarray:
        """True where (x, z) lies inside a block or closer than ``clearance`` (m) to one
        (the fluid lattice leaves those nodes empty, as it does within the wall clearance)."""
        x = np.asarray(x, dtype=float).ravel()
        z = np.asarray(z, dtype=float).ravel()
        hit = np.zeros(x.size, dtype=bool)
        tol = 1e-9 * max(clearance, 1e-12)
        for block in self.blocks:
            a, b = block.face_segments()
            dist = geometry.point_segment_distance(x, z, a, b).min(axis=1)
            hit |= block.contains(x, z) | (dist < clearance - tol)
        return hit
    @property
    def measurement_dx(self) -> float:
        """Spacing the gauges, probes and force panels are laid out for (m): the finest dx of
        the run (numerics.dx, or the fine spacing of the refinement)."""
        if self.refinement is None:
            return self.numerics.dx
        return self.refinement.fine_dx(self.numerics.dx)

    def paddle_depth(self) -> float:
        if self.paddle is None or self.paddle.depth is None:
            raise ValueError("scene has no paddle (or its depth is unresolved)")
        return self.paddle.depth

    def fluid_particles(self):
        """Initial fluid particles: see :func:`sphflume.scene.lattice.scene_fluid_particles`."""
        from sphflume.scene.lattice import scene_fluid_particles

        return scene_fluid_particles(self)

    def gauge_x(self) -> np.ndarray:
        return np.array([g.x for g in self.gauges], dtype=float)

    def probe_points(self) -> tuple[np.ndarray, np.ndarray]:
        return (np.array([p.x for p in self.probes], dtype=float),
                np.array([p.z for p in self.probes], dtype=float))

    def shepard_mask(self, x, z) -> np.ndarray:
        """True for positions where the Shepard filter acts (all, when no region is set)."""
        x = np.asarray(x, dtype=float)
        if self.shepard_region is None:
            return np.ones(x.shape, dtype=bool)
        return np.asarray(self.shepard_region.contains(x, z), dtype=bool)

    def make_paddle(self):
        """A fresh :class:`sphflume.waves.paddle.PistonPaddle` for this scene (None if none)."""
        if self.paddle is None:
            return None
        from sphflume.waves.paddle import PistonPaddle

        return PistonPaddle.from_scene(self)
