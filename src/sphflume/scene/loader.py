"""Scene files: YAML -> validated, resolved :class:`Scene`, and back to YAML.

``load_scene(path)`` parses the file (YAML 1.2 numbers, so ``1e-6`` is a float), validates it
against ``sphflume/schemas/scene.schema.yaml`` (every error names the field, the value and what
is allowed), fills defaults, derives the null fields (water level, domain, paddle depth and
face, reference depth for c0, ramp and drift times, force-panel probes) and runs cross-field
checks. Fatal problems raise :class:`SceneError` with every message at once; doubtful but
runnable choices (coarse resolution, breaking waves, ...) are issued as :class:`SceneWarning`
and kept in ``Scene.warnings``. ``dump_scene`` writes the resolved scene so that loading it
again gives an equal Scene.
"""
from __future__ import annotations

import math
import os
import re
import tempfile
import warnings
from dataclasses import fields
from functools import lru_cache
from importlib import resources
from pathlib import Path

import numpy as np
import yaml

from sphflume.scene import geometry
from sphflume.schema import InputError, schema_errors, short_repr
from sphflume.scene.model import (
    BLOCK_FACES, Block, Box, FluidFill, FluidRectangle, ForcePanel, Gauge, Numerics, OpenBox, Paddle, Physics,
    Probe, Refinement, Run, Scene, SnapshotWindow, Sponge, Wall, Wave, WaveComponents,
)

__all__ = [
    "SceneError", "SceneWarning", "load_scene", "scene_from_dict", "scene_to_dict",
    "dump_scene", "write_scene", "scene_schema", "read_yaml",
]

#: limits for warnings (DESIGN sections 3, 4)
MIN_HEIGHT_OVER_DX = 4.0
#: a refinement's coarse phase should have at least this many particle rows of still water over
#: the lowest point of each force panel (docs/refinement.md: the breakwater's berm, still water,
#: 3.6 rows at dx = 0.04 m put 22 % too much force on the wall, 4.8 rows at 0.03 m 3 % too little)
MIN_COARSE_ROWS_AT_PANEL = 4.5
SOUND_SPEED_COEF_RANGE = (10.0, 40.0)

#: size limits (errors): beyond them the lattice, the neighbour grid, the wall particles or
#: the output series would not fit in memory; the paper's finest case is far below each
#: (domain about 3e5 dx^2, 3,500 dx of wall, 4e4 samples per series, 21 snapshots)
MAX_DOMAIN_CELLS = 2.0e7      # domain area / dx^2
MAX_DOMAIN_SIDE_CELLS = 1.0e6  # domain width or height / dx
MAX_WALL_CELLS = 1.0e7        # total wall length / dx
MAX_SAMPLES = 1.0e8           # end_time * output rate, per series
MAX_SNAPSHOTS = 100_000
PANEL_PROBES_PER_DX = 100      # force-panel probes: spacing at least dx / 100
MAX_BLOCK_PROBES = 1_000_000   # block face probes in all
#: a block face point closer than this (times dx) to another solid lies on it (no water)
BLOCK_CONTACT_DX = 0.01


class SceneError(InputError):
    """Invalid scene: ``messages`` lists every problem, each naming the field."""

    what = "scene"

    def __init__(self, messages, source: str = "scene"):
        super().__init__(messages, source)


class SceneWarning(UserWarning):
    """A scene that runs but is probably not what was meant."""


# --- YAML -------------------------------------------------------------------------------
class _Yaml12Resolver(yaml.resolver.BaseResolver):
    """Plain scalars as the YAML 1.2 core schema reads them: ``1e-6`` is a float, ``017`` is
    17; ``1:30``, ``1_000`` and ``2024-01-01`` are text, not numbers or dates; ``yes``, ``no``,
    ``on``, ``off`` are text, not booleans (PyYAML reads YAML 1.1: 1:30 = 90, 017 = 15)."""


for _tag, _pattern, _first in (
        ("bool", r"^(?:true|True|TRUE|false|False|FALSE)$", "tTfF"),
        ("int", r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$", "-+0123456789"),
        ("float", r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
                  r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$", "-+0123456789."),
        ("null", r"^(?:~|null|Null|NULL|)$", ["~", "n", "N", ""]),
        ("merge", r"^(?:<<)$", "<")):
    _Yaml12Resolver.add_implicit_resolver(f"tag:yaml.org,2002:{_tag}", re.compile(_pattern),
                                          list(_first))


class _Yaml12Loader(yaml.reader.Reader, yaml.scanner.Scanner, yaml.parser.Parser,
                    yaml.composer.Composer, yaml.constructor.SafeConstructor, _Yaml12Resolver):
    """Safe loading with the YAML 1.2 core schema; a key given twice in a mapping is an error
    (PyYAML would keep the last one silently)."""

    def __init__(self, stream):
        yaml.reader.Reader.__init__(self, stream)
        yaml.scanner.Scanner.__init__(self)
        yaml.parser.Parser.__init__(self)
        yaml.composer.Composer.__init__(self)
        yaml.constructor.SafeConstructor.__init__(self)
        _Yaml12Resolver.__init__(self)

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in getattr(node, "value", []):
            merge = key_node.tag == "tag:yaml.org,2002:merge"
            if isinstance(key_node, yaml.ScalarNode) and not merge:
                key = (key_node.tag, key_node.value)
                if key in seen:
                    raise yaml.constructor.ConstructorError(
                        "while constructing a mapping", node.start_mark,
                        f"found the key {key_node.value!r} twice", key_node.start_mark)
                seen.add(key)
        return super().construct_mapping(node, deep)

    def construct_yaml_int(self, node):
        text = self.construct_scalar(node)
        sign = -1 if text.startswith("-") else 1
        body = text.lstrip("+-")
        base = {"0o": 8, "0x": 16}.get(body[:2], 10)
        return sign * int(body[2:] if base != 10 else body, base)


_Yaml12Loader.add_constructor("tag:yaml.org,2002:int", _Yaml12Loader.construct_yaml_int)


def read_yaml(text: str, source: str = "scene"):
    """Parse YAML text (safe, YAML 1.2 core schema); a syntax error becomes a SceneError."""
    try:
        return yaml.load(text, Loader=_Yaml12Loader)
    except yaml.YAMLError as exc:
        raise SceneError([f"YAML syntax error: {' '.join(str(exc).split())}"], source) from None
    except (ValueError, RecursionError) as exc:  # e.g. an integer of more than 4300 digits
        raise SceneError([f"YAML: cannot read a value: {exc}"], source) from None


@lru_cache(maxsize=1)
def scene_schema() -> dict:
    """The scene JSON schema (dict) shipped as package data."""
    text = resources.files("sphflume").joinpath("schemas/scene.schema.yaml").read_text()
    return yaml.safe_load(text)


# --- schema validation with readable messages ----------------------------------------------
_short = short_repr


def _schema_errors(data) -> list[str]:
    return schema_errors(data, scene_schema())


# --- resolution -------------------------------------------------------------------------------
def _build(cls, data: dict | None, **extra):
    """cls(**data) with dataclass defaults for missing keys; only known fields are passed."""
    names = {f.name for f in fields(cls)}
    kwargs = {k: v for k, v in (data or {}).items() if k in names}
    kwargs.update(extra)
    return cls(**kwargs)


def _resolve_open_box(name: str, raw: dict | None, errors: list[str]) -> OpenBox | None:
    """An OpenBox from its scene mapping (None stays None); a lower bound not below its upper
    one is an error naming the field."""
    if raw is None:
        return None
    box = _build(OpenBox, raw)
    for axis in ("x", "z"):
        a, b = getattr(box, f"{axis}_min"), getattr(box, f"{axis}_max")
        if a is not None and b is not None and not a < b:
            errors.append(f"{name}: {axis}_min = {a:g} is not below {axis}_max = {b:g} "
                          f"(allowed: {axis}_min < {axis}_max)")
    return box


def _open_box_dict(box: OpenBox | None) -> dict | None:
    return None if box is None else {f.name: getattr(box, f.name) for f in fields(OpenBox)}


def _plain(value):
    """A scene field's value as YAML writes it (a box as its mapping)."""
    return _open_box_dict(value) if isinstance(value, OpenBox) else value


def _as_point(p) -> tuple[float, float]:
    return (float(p[0]), float(p[1]))


def _bed_level(walls: tuple[Wall, ...], x: float, below: float) -> float | None:
    """Highest z <= ``below`` where a non-vertical wall segment crosses the vertical at x."""
    best = None
    for wall in walls:
        v = wall.array()
        for (ax, az), (bx, bz) in zip(v[:-1], v[1:]):
            if ax == bx or not (min(ax, bx) <= x <= max(ax, bx)):
                continue
            z = az + (bz - az) * (x - ax) / (bx - ax)
            if z <= below + 1e-12 and (best is None or z > best):
                best = float(z)
    return best


def _names(items, prefix: str) -> list[str]:
    """Each item's name, or ``prefix{n}`` for item n without one, skipping names in use (so a
    default never collides with a name the file gives)."""
    taken = {item["name"] for item in items if "name" in item}
    names = []
    for n, item in enumerate(items):
        if "name" in item:
            names.append(item["name"])
            continue
        k = n
        while f"{prefix}{k}" in taken:
            k += 1
        names.append(f"{prefix}{k}")
        taken.add(names[-1])
    return names


def _resolve_walls(raw_walls, errors) -> tuple[Wall, ...]:
    walls = []
    for n, (raw, name) in enumerate(zip(raw_walls, _names(raw_walls, "wall"))):
        where = f"walls[{n}] ({name})"
        vertices = tuple(_as_point(p) for p in raw["vertices"])
        bad = [k for k in range(1, len(vertices)) if vertices[k] == vertices[k - 1]]
        if bad:
            errors.append(f"{where}.vertices[{bad[0]}]: repeats the previous vertex "
                          f"{list(vertices[bad[0]])} (zero-length segment)")
            continue
        side = raw.get("fluid_side")
        point = raw.get("fluid_point")
        if side is None and point is None:
            errors.append(f"{where}: give fluid_side ('left' or 'right' of the direction of "
                          f"travel) or fluid_point ([x, z] inside the fluid)")
            continue
        if point is not None:
            point = _as_point(point)
            a, b = geometry.segments_of(vertices)
            j, dist = geometry.nearest_segment([point[0]], [point[1]], a, b)
            cross = geometry.side_of_segments([point[0]], [point[1]], a[j], b[j])[0, 0]
            if dist[0] <= 1e-12 or cross == 0.0:
                errors.append(f"{where}.fluid_point: {list(point)} lies on the wall line; "
                              f"pick a point clearly inside the fluid")
                continue
            point_side = "left" if cross > 0 else "right"
            if side is not None and side != point_side:
                errors.append(f"{where}: fluid_point {list(point)} is on the {point_side} of "
                              f"the wall but fluid_side says {side!r}")
                continue
            side = point_side
        walls.append(Wall(name=name, vertices=vertices, fluid_side=side, fluid_point=point))
    _unique([w.name for w in walls], "walls", errors)
    return tuple(walls)


def _unique(names, what, errors) -> None:
    seen = set()
    for n, name in enumerate(names):
        if name in seen:
            errors.append(f"{what}[{n}].name: {name!r} is used twice (names must be unique)")
        seen.add(name)


def _check_size(domain: Box, walls, dx: float, derived: bool, errors) -> None:
    """Errors when the domain or the walls hold more particle spacings than memory allows."""
    width = (domain.x_max - domain.x_min) / dx
    height = (domain.z_max - domain.z_min) / dx
    what = "domain (derived from the walls, fluid and paddle)" if derived else "domain"
    if not (width <= MAX_DOMAIN_SIDE_CELLS and height <= MAX_DOMAIN_SIDE_CELLS
            and width * height <= MAX_DOMAIN_CELLS):
        errors.append(f"{what}: {_box(domain)} is {width:.3g} x {height:.3g} particle spacings "
                      f"at numerics.dx = {dx:g} m (allowed: at most {MAX_DOMAIN_SIDE_CELLS:.0e} "
                      f"a side and {MAX_DOMAIN_CELLS:.0e} in all; use a coarser dx or a smaller "
                      f"domain)")
    length = sum(float(np.hypot(*np.diff(w.array(), axis=0).T).sum()) for w in walls)
    if not length / dx <= MAX_WALL_CELLS:
        errors.append(f"walls: {length:.4g} m of wall is {length / dx:.3g} particle spacings "
                      f"at numerics.dx = {dx:g} m (allowed: at most {MAX_WALL_CELLS:.0e})")


def _default_domain(walls, raw_fluid, paddle_raw, h: float) -> Box:
    """Bounding box of walls, paddle face and rectangles, padded by 4 h, top raised by 50 %."""
    xs, zs = [], []
    for wall in walls:
        v = wall.array()
        xs += v[:, 0].tolist()
        zs += v[:, 1].tolist()
    for r in raw_fluid:
        if r.get("type") == "rectangle":
            xs += [r["x_min"], r["x_max"]]
            zs += [r["z_min"], r["z_max"]]
        else:
            zs.append(r["level"])
            xs += [x for x in (r.get("x_min"), r.get("x_max")) if x is not None]
    if paddle_raw is not None:
        xs.append(paddle_raw.get("x0", 0.0))
        zs += [z for z in (paddle_raw.get("z_min"), paddle_raw.get("z_max")) if z is not None]
    pad = 4.0 * h
    x_min, x_max, z_min, z_max = min(xs), max(xs), min(zs), max(zs)
    return Box(x_min=float(x_min - pad), x_max=float(x_max + pad), z_min=float(z_min - pad),
               z_max=float(z_max + pad + 0.5 * (z_max - z_min)))


def scene_from_dict(data, source: str = "scene", warn: bool = True,
                    base_dir=None) -> Scene:
    """Validate and resolve a scene given as a dict (as parsed from YAML).

    ``base_dir``: directory against which relative file names in the scene (the paddle's
    elevation series) are read; default the current directory (``load_scene`` passes the
    scene file's directory).
    """
    if not isinstance(data, dict):
        raise SceneError([f"(top level): expected a mapping of scene fields, got {_short(data)}"],
                         source)
    messages = _schema_errors(data)
    if messages:
        raise SceneError(messages, source)
    errors: list[str] = []
    notes: list[str] = []

    numerics = _build(Numerics, data["numerics"],
                      lattice_origin=_as_point(data["numerics"].get("lattice_origin", (0, 0))))
    dx = numerics.dx
    h = numerics.smoothing_length
    physics = _build(Physics, data.get("physics"))
    physics = _replace(physics, shepard_every=int(physics.shepard_every),  # 30.0 is an integer
                       sps_region=_resolve_open_box("physics.sps_region",
                                                    physics.sps_region, errors))
    if physics.concave_corner_terms and physics.wall_model != "consistent_corners":
        errors.append(f"physics.concave_corner_terms: true needs physics.wall_model "
                      f"consistent_corners, got {physics.wall_model!r} (allowed: false with it)")
    if physics.ghost_row_sum and physics.wall_model == "monaghan_kos":
        errors.append("physics.ghost_row_sum: true has no ghost terms to sum with "
                      "physics.wall_model 'monaghan_kos' (allowed: false with it)")
    walls = _resolve_walls(data["walls"], errors)
    blocks = _resolve_blocks(data.get("blocks", []), dx, h, errors, notes)
    if errors:
        raise SceneError(errors, source)
    block_walls = tuple(b.wall() for b in blocks)

    paddle_raw = data.get("paddle")
    raw_fluid = data["fluid"]
    domain = (_build(Box, data["domain"]) if data.get("domain") is not None
              else _default_domain(walls + block_walls, raw_fluid, paddle_raw, h))
    jitter_reach = numerics.lattice_jitter * math.sqrt(2.0)  # a node's largest move, in dx
    if numerics.lattice_jitter > 0.0 and jitter_reach >= numerics.wall_clearance:
        errors.append(f"numerics.lattice_jitter: {numerics.lattice_jitter:g} moves a node up to "
                      f"{jitter_reach:.3g} dx, not less than "
                      f"numerics.wall_clearance = {numerics.wall_clearance:g} dx, so a particle "
                      f"could start on or behind a wall (allowed: lattice_jitter < "
                      f"wall_clearance / sqrt(2) = {numerics.wall_clearance / math.sqrt(2.0):.3g})")
    if not math.isfinite(h):
        errors.append(f"numerics.h_factor: h = h_factor * dx = {numerics.h_factor:g} * {dx:g} "
                      f"is not a finite length (allowed: a finite h)")
    elif not (domain.x_min < domain.x_max and domain.z_min < domain.z_max):
        errors.append(f"domain: {_box(domain)} is empty (allowed: x_min < x_max and "
                      f"z_min < z_max)")
    else:
        _check_size(domain, walls + block_walls, dx, data.get("domain") is None, errors)
    refinement = _resolve_refinement(data.get("refinement"), data["run"], errors)
    if refinement is not None and not errors:
        _check_size(domain, walls + block_walls, refinement.fine_dx(dx),
                    data.get("domain") is None, errors)
    if errors:
        raise SceneError(errors, source)

    # fluid regions
    surfaces = [r["z_max"] if r["type"] == "rectangle" else r["level"] for r in raw_fluid]
    water_level = data.get("water_level")
    water_level = float(max(surfaces) if water_level is None else water_level)
    if water_level > max(surfaces) + 0.5 * dx:
        notes.append(f"water_level: {water_level:g} m is above the highest fluid surface "
                     f"{max(surfaces):g} m; the paddle depth, c0 and the gauge datum use it")
    fluid = []
    for n, (raw, name) in enumerate(zip(raw_fluid, _names(raw_fluid, "fluid"))):
        where = f"fluid[{n}] ({name})"
        if raw["type"] == "rectangle":
            region = _build(FluidRectangle, raw, name=name)
            if not (region.x_min < region.x_max and region.z_min < region.z_max):
                errors.append(f"{where}: rectangle is empty (allowed: x_min < x_max, "
                              f"z_min < z_max)")
            corners = [(region.x_min, region.z_min), (region.x_max, region.z_max)]
        else:
            x_min = raw.get("x_min")
            if x_min is None:
                x_min = paddle_raw.get("x0", 0.0) if paddle_raw is not None else domain.x_min
            x_max = raw.get("x_max")
            x_max = domain.x_max if x_max is None else x_max
            region = FluidFill(name=name, level=float(raw["level"]), x_min=float(x_min),
                               x_max=float(x_max))
            if not region.x_min < region.x_max:
                errors.append(f"{where}: x_min = {region.x_min:g} is not below x_max = "
                              f"{region.x_max:g} (allowed: x_min < x_max)")
            corners = [(region.x_min, region.level), (region.x_max, region.level)]
        for cx, cz in corners:
            if not domain.contains(cx, cz):
                errors.append(f"{where}: corner {[cx, cz]} lies outside the domain {_box(domain)}")
                break
        fluid.append(region)
    _unique([r.name for r in fluid], "fluid", errors)

    # walls inside the domain ("structure outside the flume")
    for n, wall in enumerate(walls):
        for k, (vx, vz) in enumerate(wall.vertices):
            if not domain.contains(vx, vz):
                errors.append(f"walls[{n}] ({wall.name}).vertices[{k}]: {[vx, vz]} lies outside "
                              f"the domain {_box(domain)}")
                break

    z_floor = min(float(w.array()[:, 1].min()) for w in walls)
    reference_depth = numerics.reference_depth
    if reference_depth is None:
        reference_depth = water_level - z_floor
        if not reference_depth > 0.0:
            errors.append(f"numerics.reference_depth: water_level - lowest wall z = "
                          f"{reference_depth:g} m is not > 0 (allowed: > 0; set "
                          f"numerics.reference_depth)")
            reference_depth = 1.0
    elif reference_depth < dx:
        errors.append(f"numerics.reference_depth: {reference_depth:g} m is below numerics.dx = "
                      f"{dx:g} m (allowed: >= dx; it sets c0 = coef * sqrt(g * depth))")
    numerics = _replace(numerics, reference_depth=float(reference_depth))
    if not 0.0 < numerics.tait_b < math.inf:
        errors.append(f"numerics: the Tait stiffness B = c0^2 rho0 / 7 = {numerics.tait_b:g} Pa "
                      f"(c0 = {numerics.sound_speed:g} m/s from sound_speed_coef, gravity and "
                      f"reference_depth; rest_density = {numerics.rest_density:g}) is not a "
                      f"positive finite pressure (allowed: 0 < B < inf)")
    lo, hi = SOUND_SPEED_COEF_RANGE
    if not lo <= numerics.sound_speed_coef <= hi:
        notes.append(f"numerics.sound_speed_coef: {numerics.sound_speed_coef:g} is outside the "
                     f"usual {lo:g}..{hi:g}")

    paddle = None
    if paddle_raw is not None:
        paddle = _resolve_paddle(paddle_raw, walls, water_level, domain, numerics, errors, notes,
                                 Path(base_dir) if base_dir is not None else Path.cwd())
    if physics.sps_region is not None and not physics.sps:
        notes.append("physics.sps_region is set but physics.sps is false: there is no SPS "
                     "stress to limit (the region is ignored)")
    if physics.particle_shifting > 0 and paddle is not None:
        notes.append(f"physics.particle_shifting: {physics.particle_shifting:g} with a paddle: "
                     f"measured in still water only; under waves in the breakwater (dx = 0.02 "
                     f"m, H = 0.08 m, D = 0.05) the fluid kept expanding (mean level +39 mm in "
                     f"10 s) and the run stopped (docs/scene.md)")

    # with a refinement, probes and panels are laid out for (and checked against) the fine dx
    measured = numerics if refinement is None else _replace(
        numerics, dx=refinement.fine_dx(dx))
    gauges, probes, panels = _resolve_measurements(data, walls, paddle, domain, measured,
                                                   water_level, errors, notes, blocks)
    if blocks:
        blocks = _resolve_block_faces(blocks, walls, paddle, domain, numerics, errors, notes)
    if refinement is not None:
        _note_coarse_rows_at_panels(panels, water_level, dx, notes)

    shepard = _resolve_open_box("shepard_region", data.get("shepard_region"), errors)
    sponges = _resolve_sponges(data.get("sponges", []), domain, paddle,
                               (*gauges, *probes, *panels), errors, notes)

    run = _resolve_run(data["run"], errors)

    if errors:
        raise SceneError(errors, source)
    scene = Scene(
        name=data.get("name", "scene"), description=data.get("description", ""),
        water_level=water_level, numerics=numerics, physics=physics, domain=domain,
        walls=walls, fluid=tuple(fluid), run=run, paddle=paddle, gauges=gauges, probes=probes,
        force_panels=panels, shepard_region=shepard, blocks=blocks, refinement=refinement,
        sponges=sponges,
    )
    # every region must produce particles
    from sphflume.scene.lattice import scene_fluid_particles

    with np.errstate(all="ignore"):
        particles = scene_fluid_particles(scene)
    if not np.all(np.isfinite(particles.density)):
        raise SceneError([f"numerics: the initial hydrostatic density is not finite (B = "
                          f"{numerics.tait_b:g} Pa, rest_density = {numerics.rest_density:g}, "
                          f"gravity = {numerics.gravity:g}); check these fields"], source)
    outside = ~np.asarray(domain.contains(particles.x, particles.z))
    if outside.any():
        k = int(np.flatnonzero(outside)[0])
        r = int(particles.region[k])
        raise SceneError([f"fluid[{r}] ({scene.fluid[r].name}): {int(outside.sum())} particles "
                          f"start outside the domain {_box(domain)}, e.g. at "
                          f"{[float(particles.x[k]), float(particles.z[k])]} (check the walls "
                          f"below the region and the domain)"], source)
    counts = np.bincount(particles.region, minlength=len(scene.fluid))
    empty = [f"fluid[{n}] ({r.name}): no lattice node lies inside it on the fluid side of the "
             f"walls (check its bounds, the level and the walls' fluid_side)"
             for n, r in enumerate(scene.fluid) if counts[n] == 0]
    if empty:
        raise SceneError(empty, source)
    if warn:
        for note in notes:
            warnings.warn(f"{source}: {note}", SceneWarning, stacklevel=3)
    return _replace(scene, warnings=tuple(notes))


def _replace(obj, **changes):
    from dataclasses import replace

    return replace(obj, **changes)


def _box(box: Box) -> str:
    return f"(x {box.x_min:g}..{box.x_max:g}, z {box.z_min:g}..{box.z_max:g})"


def _resolve_measurements(data, walls, paddle, domain, numerics, water_level, errors, notes,
                          blocks=()):
    """Gauges, probes and force panels: in the domain, not inside a solid, not behind the
    paddle's rearmost position x0 - S/2 (always dry). A probe or panel probe there is an
    error (solids are fixed: it would never see water); a gauge whose still-water point is
    inside a solid is a warning (water may reach its vertical line, as on a dry beach)."""
    dx = numerics.dx
    solid = _SolidTest(walls, dx, blocks)
    rear = None if paddle is None else paddle.x0 - 0.5 * _stroke(paddle, numerics.gravity)

    def behind_paddle(x, z):
        x, z = np.asarray(x, dtype=float), np.asarray(z, dtype=float)
        if rear is None:
            return np.zeros(x.shape, dtype=bool)
        return (x < rear) & (z >= paddle.z_min) & (z <= paddle.z_max)

    raw_gauges = data.get("gauges", [])
    gauges = tuple(Gauge(name=name, x=float(g["x"]))
                   for g, name in zip(raw_gauges, _names(raw_gauges, "g")))
    _unique([g.name for g in gauges], "gauges", errors)
    for n, g in enumerate(gauges):
        where = f"gauges[{n}] ({g.name}).x"
        if not domain.x_min <= g.x <= domain.x_max:
            errors.append(f"{where}: {g.x:g} lies outside the domain "
                          f"(allowed: {domain.x_min:g} <= x <= {domain.x_max:g})")
        elif paddle is not None and g.x <= paddle.x0:
            errors.append(f"{where}: {g.x:g} is behind the paddle "
                          f"(allowed: x > paddle.x0 = {paddle.x0:g})")
        else:
            inside, owner = solid.inside([g.x], [water_level])
            if inside[0]:
                notes.append(f"{where}: {g.x:g} stands in a solid ({owner[0]}) at the "
                             f"still-water level {water_level:g} m; the gauge reads the bottom "
                             f"of its line until water covers it")

    raw_probes = data.get("probes", [])
    probes = tuple(Probe(name=name, x=float(p["x"]), z=float(p["z"]))
                   for p, name in zip(raw_probes, _names(raw_probes, "p")))
    _unique([p.name for p in probes], "probes", errors)
    for n, p in enumerate(probes):
        where = f"probes[{n}] ({p.name}): {[p.x, p.z]}"
        inside, owner = solid.inside([p.x], [p.z])
        if not domain.contains(p.x, p.z):
            errors.append(f"{where} lies outside the domain {_box(domain)}")
        elif inside[0]:
            errors.append(f"{where} lies inside a solid (behind {owner[0]}) (allowed: a point "
                          f"in the fluid or on a wall)")
        elif behind_paddle(p.x, p.z):
            errors.append(f"{where} is behind the paddle's rearmost position x0 - S/2 = "
                          f"{rear:.4g} m, where there is never water (allowed: x >= {rear:.4g})")

    raw_panels = data.get("force_panels", [])
    panels = tuple(_resolve_panel(n, raw, name, walls, dx, errors) for n, (raw, name)
                   in enumerate(zip(raw_panels, _names(raw_panels, "panel"))))
    panels = tuple(p for p in panels if p is not None)
    _unique([p.name for p in panels], "force_panels", errors)
    for n, panel in enumerate(panels):
        px, pz = panel.probe_points()
        inside, owner = solid.inside(px, pz)
        checks = [(~np.asarray(domain.contains(px, pz)),
                   lambda k: f"outside the domain {_box(domain)}"),
                  (inside, lambda k: f"inside a solid (behind {owner[k]})"),
                  (behind_paddle(px, pz),
                   lambda k: f"behind the paddle's rearmost position x0 - S/2 = {rear:.4g} m")]
        for bad, what in checks:
            if bad.any():
                k = int(np.flatnonzero(bad)[0])
                errors.append(f"force_panels[{n}] ({panel.name}).offset: probe {k} at "
                              f"{[round(float(px[k]), 9), round(float(pz[k]), 9)]}, "
                              f"{panel.offset:g} m from the "
                              f"wall, lies {what(k)} (allowed: an offset that keeps every "
                              f"probe in the fluid)")
                break
    return gauges, probes, panels


def _stroke(paddle: Paddle, gravity: float) -> float:
    """Peak-to-peak travel of the paddle's target motion (regular or series wave), m."""
    from sphflume.waves.paddle import PistonPaddle

    motion = PistonPaddle.from_wave(paddle.wave, depth=paddle.depth, x0=paddle.x0,
                                    gravity=gravity)
    return 2.0 * float(motion.max_displacement)


class _SolidTest:
    """Which points lie strictly inside a solid: on the solid side of their nearest wall
    segment, not on the wall itself (the fixed walls; the paddle is checked apart)."""

    def __init__(self, walls, dx, blocks=()):
        self.blocks = tuple(blocks)
        a_list, b_list, s_list, self.owner = [], [], [], []
        for wall in walls:
            a, b = geometry.segments_of(wall.vertices)
            a_list.append(a)
            b_list.append(b)
            s_list.append(np.full(len(a), wall.side_sign, dtype=float))
            self.owner += [f"wall {wall.name!r}"] * len(a)
        self.a, self.b = np.concatenate(a_list), np.concatenate(b_list)
        self.side = np.concatenate(s_list)
        self.tol = 1e-9 * dx

    def inside(self, x, z):
        """(mask, owner name per point): True where the point is inside a solid."""
        x = np.asarray(x, dtype=float).ravel()
        z = np.asarray(z, dtype=float).ravel()
        j, dist = geometry.nearest_segment(x, z, self.a, self.b)
        a, b = self.a[j], self.b[j]
        cross = (b[:, 0] - a[:, 0]) * (z - a[:, 1]) - (b[:, 1] - a[:, 1]) * (x - a[:, 0])
        inside = (cross * self.side[j] < 0.0) & (dist > self.tol)
        owner = [self.owner[k] for k in j]
        for block in self.blocks:  # blocks apart: a face on the bed would tie with the bed
            hit = block.contains(x, z, margin=self.tol) & ~inside
            for k in np.flatnonzero(hit):
                owner[k] = f"block {block.name!r}"
            inside |= hit
        return inside, owner


#: wave fields of each type (the others are errors); ramp, absorption and drift are common
_REGULAR_WAVE_FIELDS = ("height", "period", "order")
_SERIES_WAVE_FIELDS = ("file", "variable", "gauge", "window", "x_coupling", "energy_fraction",
                       "min_frequency", "max_frequency", "components")


def _resolve_regular_wave(wave_raw, errors) -> dict | None:
    wrong = [k for k in _SERIES_WAVE_FIELDS if k in wave_raw]
    if wrong:
        errors.append(f"paddle.wave: {', '.join(repr(k) for k in wrong)} only apply to "
                      f"type: series (this wave is regular)")
        return None
    return {"type": "regular", "height": float(wave_raw["height"]),
            "period": float(wave_raw["period"]), "order": int(wave_raw.get("order", 1))}


def _resolve_series_wave(wave_raw, x0, depth, g, base_dir, errors) -> dict | None:
    from sphflume.waves.coupling import decompose, read_elevation_series

    wrong = [k for k in _REGULAR_WAVE_FIELDS if k in wave_raw]
    if wrong:
        errors.append(f"paddle.wave: {', '.join(repr(k) for k in wrong)} only apply to "
                      f"type: regular (a series takes its heights and periods from the record)")
        return None
    window = wave_raw.get("window")
    window = (float(window[0]), float(window[1])) if window is not None else None
    out = {
        "type": "series", "file": wave_raw.get("file"),
        "variable": wave_raw.get("variable", "elevation"), "gauge": wave_raw.get("gauge"),
        "window": window,
        "x_coupling": float(wave_raw["x_coupling"]) if wave_raw.get("x_coupling") is not None
        else x0,
        "energy_fraction": float(wave_raw.get("energy_fraction", 0.999)),
        "min_frequency": (float(wave_raw["min_frequency"])
                          if wave_raw.get("min_frequency") is not None else None),
        "max_frequency": (float(wave_raw["max_frequency"])
                          if wave_raw.get("max_frequency") is not None else None),
    }
    raw_components = wave_raw.get("components")
    if raw_components is not None:
        f, a, phase = (tuple(float(v) for v in raw_components[k])
                       for k in ("frequency", "amplitude", "phase"))
        if not len(f) == len(a) == len(phase):
            errors.append(f"paddle.wave.components: frequency, amplitude and phase have "
                          f"{len(f)}, {len(a)} and {len(phase)} entries (must be equal)")
            return None
        out["components"] = WaveComponents(frequency=f, amplitude=a, phase=phase)
        return out
    if out["file"] is None:
        errors.append("paddle.wave: a series needs 'file' (the elevation record) or the "
                      "resolved 'components'")
        return None
    path = Path(out["file"])
    if not path.is_absolute():
        path = base_dir / path
    try:
        time, eta = read_elevation_series(path, out["variable"], out["gauge"])
        parts = decompose(time, eta, out["energy_fraction"], out["min_frequency"],
                          out["max_frequency"], window)
    except (OSError, ValueError) as exc:
        errors.append(f"paddle.wave.file: {out['file']!r}: {exc}")
        return None
    out["components"] = WaveComponents(frequency=tuple(map(float, parts.frequency)),
                                       amplitude=tuple(map(float, parts.amplitude)),
                                       phase=tuple(map(float, parts.phase)))
    return out


def _resolve_paddle(raw, walls, water_level, domain, numerics, errors, notes,
                    base_dir) -> Paddle | None:
    from sphflume.waves.dispersion import wavelength
    from sphflume.waves.linear import mccowan_limit_height, miche_limit_height
    from sphflume.waves.paddle import PistonPaddle
    from sphflume.waves.second_order import MADSEN_URSELL_LIMIT, ursell_number

    wave_raw = raw["wave"]
    x0 = float(raw.get("x0", 0.0))
    bed = _bed_level(walls, x0, water_level)
    z_min = raw.get("z_min")
    if z_min is None:
        if bed is None:
            errors.append(f"paddle.z_min: no wall below the paddle at x0 = {x0:g} (below the "
                          f"water level {water_level:g}); give paddle.z_min and paddle.depth")
            return None
        z_min = bed
    z_max = raw.get("z_max")
    z_max = domain.z_max if z_max is None else z_max
    if not z_min < z_max:
        errors.append(f"paddle: z_min = {z_min:g} is not below z_max = {z_max:g}")
        return None
    if not (domain.contains(x0, z_min) and domain.contains(x0, min(z_max, domain.z_max))):
        errors.append(f"paddle: the face x0 = {x0:g}, z {z_min:g}..{z_max:g} m does not lie in "
                      f"the domain {_box(domain)}")
        return None
    if not z_max > water_level:
        errors.append(f"paddle.z_max: {z_max:g} is not above water_level = {water_level:g} "
                      f"(allowed: z_max > water_level; the still water would flow over the "
                      f"paddle)")
        return None
    depth = raw.get("depth")
    if depth is None:
        depth = water_level - (bed if bed is not None else z_min)
        if not depth > 0.0:
            errors.append(f"paddle.depth: water_level - bed at x0 = {depth:g} m is not > 0 "
                          f"(allowed: a paddle standing in water)")
            return None
    elif bed is not None and abs(depth - (water_level - bed)) > 0.5 * numerics.dx:
        notes.append(f"paddle.depth: {depth:g} m differs from water_level - bed at x0 = "
                     f"{water_level - bed:g} m; the stroke and the absorption use {depth:g} m")
    depth = float(depth)
    g = numerics.gravity
    if wave_raw.get("type", "regular") == "regular":
        target = _resolve_regular_wave(wave_raw, errors)
    else:
        target = _resolve_series_wave(wave_raw, x0, depth, g, base_dir, errors)
    if target is None:
        return None
    if target["type"] == "regular":
        reference_period = target["period"]
    else:
        reference_period = target["components"].peak_period
    wave = Wave(
        **target,
        ramp_time=float(wave_raw["ramp_time"]) if wave_raw.get("ramp_time") is not None
        else 2.0 * reference_period,
        absorption=bool(wave_raw.get("absorption", True)),
        absorption_gain=wave_raw.get("absorption_gain", "shallow_water"),
        drift_correction=bool(wave_raw.get("drift_correction", True)),
        drift_time=float(wave_raw["drift_time"]) if wave_raw.get("drift_time") is not None
        else 10.0 * reference_period,
    )
    paddle = Paddle(wave=wave, x0=x0, z_min=float(z_min), z_max=float(z_max), depth=depth)
    try:
        with np.errstate(all="ignore"):  # non-finite strokes are reported below
            motion = PistonPaddle.from_wave(wave, depth=depth, x0=x0, gravity=g)
    except ValueError as exc:
        errors.append(f"paddle.wave: {exc}")
        return None
    except (RuntimeError, OverflowError, ZeroDivisionError):
        motion = None

    dx = numerics.dx
    h = numerics.smoothing_length
    height, period = wave.target_height, wave.target_period
    try:
        with np.errstate(all="ignore"):
            # peak-to-peak bound of the target motion
            stroke = 2.0 * float(motion.max_displacement) if motion is not None else math.nan
            length = float(wavelength(period, depth, g))
            h_miche = float(miche_limit_height(period, depth, g))
    except (ValueError, RuntimeError, OverflowError, ZeroDivisionError):
        stroke = length = h_miche = math.nan
    if not all(math.isfinite(v) and v > 0.0 for v in (stroke, length, h_miche)):
        errors.append(f"paddle.wave: linear piston theory gives no finite stroke for H = "
                      f"{height:g} m, T = {period:g} s at paddle.depth = {depth:g} m and "
                      f"numerics.gravity = {g:g} (allowed: a wave whose stroke and wavelength "
                      f"are finite)")
        return None
    back = x0 - 0.5 * stroke
    walls_x_min = min(float(w.array()[:, 0].min()) for w in walls)
    if back - 2.0 * h < walls_x_min - 1e-12:
        errors.append(f"paddle: the stroke S = {stroke:.4g} m moves the face back to "
                      f"x = {back:.4g} m, but the walls start at x = {walls_x_min:.4g} m; extend "
                      f"the bed behind the paddle to x <= {back - 2.0 * h:.4g} m (S/2 + 2h)")
    if back < domain.x_min or x0 + 0.5 * stroke + 2.0 * h > domain.x_max:
        errors.append(f"paddle: the travel x0 +- S/2 = {back:.4g}..{x0 + 0.5 * stroke:.4g} m "
                      f"(S = {stroke:.4g} m) does not fit the domain x "
                      f"{domain.x_min:g}..{domain.x_max:g}")
    hit = _wall_in_band(walls, back, x0 + 0.5 * stroke + 2.0 * h, z_min, z_max)
    if hit is not None:
        name, (a, b) = hit
        errors.append(f"paddle: the face sweeps x = {back:.4g}..{x0 + 0.5 * stroke:.4g} m "
                      f"(x0 +- S/2, S = {stroke:.4g} m; 2h = {2 * h:.3g} m kept in front) "
                      f"from z = {z_min:g} to {z_max:g} m, but wall {name!r} enters that band "
                      f"(segment {list(a)} -> {list(b)}); the stroke does not fit in front of "
                      f"the structure (allowed: no wall in the band above the paddle bottom)")
    if bed is not None and z_min > bed + numerics.wall_clearance * dx + 1e-12:
        notes.append(f"paddle.z_min: {z_min:g} leaves a gap above the bed (z = {bed:g}) that "
                     f"fluid can pass under")
    height, period = wave.target_height, wave.target_period
    label = "paddle.wave.height: H" if wave.type == "regular" else \
        "paddle.wave: the series' H_m0"
    if z_max < water_level + height:
        notes.append(f"paddle.z_max: {z_max:g} is below water_level + H = "
                     f"{water_level + height:g}; waves may overtop the paddle")
    if height / dx < MIN_HEIGHT_OVER_DX:
        notes.append(f"{label}/dx = {height / dx:.3g} < {MIN_HEIGHT_OVER_DX:g}; "
                     f"the wave is resolved by too few particles")
    if height > mccowan_limit_height(depth):
        notes.append(f"{label}/h = {height / depth:.3g} > 0.78 at the paddle "
                     f"depth h = {depth:g} m (depth-limited breaking, McCowan 1894)")
    if height > h_miche:
        notes.append(f"{label}/L = {height / length:.3g} exceeds the Miche limit "
                     f"0.142 tanh(kh) = {h_miche / length:.3g} at the paddle (H_max = "
                     f"{h_miche:.3g} m)")
    if wave.order == 2:
        ursell = float(ursell_number(height, period, depth, g))
        if ursell > MADSEN_URSELL_LIMIT:
            notes.append(f"paddle.wave.order: the Ursell number H L^2/h^3 = {ursell:.3g} "
                         f"exceeds 8 pi^2/3 = {MADSEN_URSELL_LIMIT:.3g}; second-order "
                         f"(Madsen 1971) generation is outside the range of Stokes "
                         f"second-order theory")
    if wave.type == "series" and not x0 <= wave.x_coupling <= domain.x_max:
        notes.append(f"paddle.wave.x_coupling: {wave.x_coupling:g} is not between the paddle "
                     f"x0 = {x0:g} and the end of the domain; the phases are propagated over "
                     f"x_coupling - x0 = {wave.x_coupling - x0:g} m")
    return paddle


def _wall_in_band(walls, x_lo, x_hi, z_lo, z_hi):
    """(wall name, segment) of the first wall segment entering the open box above z_lo.

    The box is x_lo < x < x_hi, z_lo < z < z_hi, with z_lo raised by a tiny tolerance so that
    the bed on which the paddle stands does not count.
    """
    z_lo = z_lo + 1e-9 * max(1.0, abs(z_lo))
    for wall in walls:
        v = wall.array()
        for a, b in zip(v[:-1], v[1:]):
            with np.errstate(all="ignore"):  # q / p may be +-inf: the clipping handles it
                hit = _segment_enters_box(a, b, x_lo, x_hi, z_lo, z_hi)
            if hit:
                return wall.name, (a.tolist(), b.tolist())
    return None


def _segment_enters_box(a, b, x_lo, x_hi, z_lo, z_hi) -> bool:
    """Whether segment a-b has a point strictly inside the box (Liang-Barsky clipping)."""
    t0, t1 = 0.0, 1.0
    d = b - a
    for p, q in ((-d[0], a[0] - x_lo), (d[0], x_hi - a[0]), (-d[1], a[1] - z_lo),
                 (d[1], z_hi - a[1])):
        if p == 0.0:
            if q <= 0.0:
                return False
            continue
        t = q / p
        if p < 0.0:
            t0 = max(t0, t)
        else:
            t1 = min(t1, t)
        if t0 >= t1:
            return False
    return True


def _resolve_panel(n, raw, name, walls, dx, errors) -> ForcePanel | None:
    where = f"force_panels[{n}] ({name})"
    start = _as_point(raw["start"])
    end = _as_point(raw["end"])
    length = math.hypot(end[0] - start[0], end[1] - start[1])
    if length <= 0.0:
        errors.append(f"{where}: start and end are the same point {list(start)}")
        return None
    tol = max(1e-9, 1e-6 * dx)
    host = None
    best = (math.inf, None)
    for wall in walls:
        a, b = geometry.segments_of(wall.vertices)
        d = geometry.point_segment_distance([start[0], end[0]], [start[1], end[1]], a, b)
        both = np.maximum(d[0], d[1])
        j = int(np.argmin(both))
        if both[j] < best[0]:
            best = (float(both[j]), wall.name)
        if both[j] <= tol:
            host = (wall, j)
            break
    if host is None:
        errors.append(f"{where}: start {list(start)} and end {list(end)} do not lie on one "
                      f"segment of any wall (nearest: wall {best[1]!r}, {best[0]:.3g} m off)")
        return None
    wall, j = host
    normal = wall.fluid_normals()[j]
    n_probes = raw.get("n_probes")
    spacing = raw.get("spacing")
    if n_probes is not None and spacing is not None:
        errors.append(f"{where}: give n_probes or spacing, not both")
        return None
    fewest = math.ceil(length / dx - 1e-9)
    most = math.ceil(length / dx * PANEL_PROBES_PER_DX)
    if n_probes is None:
        spacing = _probe_spacing(spacing, dx, where, errors)
        if spacing is None:
            return None
        n_probes = max(1, math.ceil(length / spacing - 1e-9))
    elif not fewest <= n_probes <= max(1, most):
        errors.append(f"{where}.n_probes: {n_probes} probes over {length:.4g} m are "
                      f"{length / n_probes:.3g} m apart (allowed: {max(1, fewest)} to "
                      f"{max(1, most)}, spacing dx/{PANEL_PROBES_PER_DX} to dx = {dx:g} m)")
        return None
    offset = raw.get("offset")
    offset = 0.0 if offset is None else float(offset)  # on the wall's face
    return ForcePanel(name=name, start=start, end=end, n_probes=int(n_probes), offset=offset,
                      normal=(float(normal[0]), float(normal[1])), wall=wall.name)


def _probe_spacing(raw_spacing, dx: float, where: str, errors) -> float | None:
    """Probe spacing along a panel or a block face (default dx), or None with an error when it
    is outside dx / PANEL_PROBES_PER_DX .. dx."""
    spacing = dx if raw_spacing is None else float(raw_spacing)
    finest = dx / PANEL_PROBES_PER_DX
    if not finest <= spacing <= dx * (1 + 1e-9):
        what = (f"larger than dx = {dx:g} m" if spacing > dx else
                f"smaller than dx/{PANEL_PROBES_PER_DX} = {finest:g} m")
        errors.append(f"{where}.spacing: {spacing:g} m is {what} (allowed: dx/"
                      f"{PANEL_PROBES_PER_DX} <= spacing <= dx)")
        return None
    return spacing


# --- sponges --------------------------------------------------------------------------------
def _resolve_sponges(raw_sponges, domain, paddle, measurements, errors, notes):
    """Damping zones: finite bounds inside the domain's x range, a ramp of non-zero length,
    not over the paddle (it would absorb the waves as they are made); a note for each gauge,
    probe or force panel in a zone (it reads damped water)."""
    sponges = []
    for n, (raw, name) in enumerate(zip(raw_sponges, _names(raw_sponges, "sponge"))):
        where = f"sponges[{n}] ({name})"
        sponge = _build(Sponge, raw, name=name)
        bad = [f for f in ("x_start", "x_end", "strength", "power")
               if not math.isfinite(getattr(sponge, f))]
        if bad:
            errors.append(f"{where}.{bad[0]}: {getattr(sponge, bad[0])!r} is not a finite "
                          f"number (allowed: finite)")
            continue
        if sponge.x_start == sponge.x_end:
            errors.append(f"{where}: x_start = x_end = {sponge.x_start:g} m (allowed: x_start != "
                          f"x_end; the damping ramps up from x_start to x_end)")
            continue
        for key in ("x_start", "x_end"):
            value = getattr(sponge, key)
            if not domain.x_min <= value <= domain.x_max:
                errors.append(f"{where}.{key}: {value:g} m lies outside the domain's x range "
                              f"{domain.x_min:g}..{domain.x_max:g} m (allowed: inside it)")
        if paddle is not None and sponge.covers(paddle.x0):
            errors.append(f"{where}: the paddle (x0 = {paddle.x0:g} m) lies in the zone from "
                          f"x_start = {sponge.x_start:g} m towards x_end = {sponge.x_end:g} m, "
                          f"which would damp the waves as they are made (allowed: a zone that "
                          f"starts beyond the paddle)")
        for item in measurements:
            xs = [item.x] if hasattr(item, "x") else [item.start[0], item.end[0]]
            inside = [x for x in xs if sponge.covers(x)]
            if inside:
                kind = {"ForcePanel": "force panel"}.get(type(item).__name__,
                                                         type(item).__name__.lower())
                notes.append(f"{where}: {kind} {item.name!r} at x = {inside[0]:g} m lies in "
                             f"the zone: it reads damped water")
        sponges.append(sponge)
    _unique([s.name for s in sponges], "sponges", errors)
    return tuple(sponges)


# --- blocks ---------------------------------------------------------------------------------
def _resolve_blocks(raw_blocks, dx, h, errors, notes) -> tuple[Block, ...]:
    """Blocks from the file: names, sides at least dx, probe spacing and offset (the faces'
    contacts come later, in :func:`_resolve_block_faces`)."""
    blocks = []
    total_probes = 0
    for n, (raw, name) in enumerate(zip(raw_blocks, _names(raw_blocks, "block"))):
        where = f"blocks[{n}] ({name})"
        width, height = float(raw["width"]), float(raw["height"])
        bad = False
        for key, side in (("width", width), ("height", height)):
            if not side >= dx * (1 - 1e-9):
                errors.append(f"{where}.{key}: {side:g} m is below numerics.dx = {dx:g} m "
                              f"(allowed: >= dx; a thinner block has no wall particles across "
                              f"it)")
                bad = True
        spacing = _probe_spacing(raw.get("spacing"), dx, where, errors)
        if bad or spacing is None:
            continue
        offset = raw.get("offset")
        dry = set(raw.get("dry_faces", []))
        block = Block(name=name, center=_as_point(raw["center"]), width=width, height=height,
                      angle=float(raw.get("angle", 0.0)), spacing=spacing,
                      offset=dx if offset is None else float(offset),
                      dry_faces=tuple(f for f in BLOCK_FACES if f in dry))
        total_probes += 2.0 * (width + height) / spacing
        if min(width, height) < 2.0 * h:
            notes.append(f"{where}: its smaller side {min(width, height):g} m is below the "
                         f"kernel support 2h = {2.0 * h:.3g} m; the probes of one face also "
                         f"see the water beyond the opposite face")
        blocks.append(block)
    if total_probes > MAX_BLOCK_PROBES:
        errors.append(f"blocks: {total_probes:.3g} face probes in all (allowed: at most "
                      f"{MAX_BLOCK_PROBES:.0e}; use a larger spacing)")
    _unique([b.name for b in blocks], "blocks", errors)
    return tuple(blocks)


def _block_local(block: Block, points) -> np.ndarray:
    """Points (m, 2) in the block's own frame, its centre at the origin."""
    a = math.radians(block.angle)
    r = np.asarray(points, dtype=float).reshape(-1, 2) - np.asarray(block.center)
    return np.column_stack([r[:, 0] * math.cos(a) + r[:, 1] * math.sin(a),
                            -r[:, 0] * math.sin(a) + r[:, 1] * math.cos(a)])


def _enters_block(block: Block, a, b, tol: float) -> bool:
    """Whether segment a-b has a point inside the block shrunk by tol on every side."""
    p, q = _block_local(block, [a, b])
    hw, hh = 0.5 * block.width - tol, 0.5 * block.height - tol
    if hw <= 0.0 or hh <= 0.0:
        return False
    with np.errstate(all="ignore"):
        return _segment_enters_box(p, q, -hw, hw, -hh, hh)


def _resolve_block_faces(blocks, walls, paddle, domain, numerics, errors, notes):
    """Cross-field checks of the blocks and their wetted probes.

    A block must lie in the domain, not cut into a wall or another block (touching is
    allowed), and not stand inside a solid or in the band the paddle face sweeps. A face
    probe whose face point lies within BLOCK_CONTACT_DX * dx of another solid (a wall
    segment or another block's face) is in contact: no water acts there, it is not wetted;
    so are the probes of ``dry_faces``. Every wetted probe point (after the offset) must lie
    in the domain and not inside a solid.
    """
    dx = numerics.dx
    tol = BLOCK_CONTACT_DX * dx
    solid = _SolidTest(walls, dx, blocks)
    wall_a, wall_b = [], []
    for wall in walls:
        a, b = geometry.segments_of(wall.vertices)
        wall_a.append(a)
        wall_b.append(b)
    wall_a, wall_b = np.concatenate(wall_a), np.concatenate(wall_b)
    band = None
    if paddle is not None:
        stroke = _stroke(paddle, numerics.gravity)
        band = (paddle.x0 - 0.5 * stroke,
                paddle.x0 + 0.5 * stroke + 2.0 * numerics.smoothing_length)
    resolved = []
    for n, block in enumerate(blocks):
        where = f"blocks[{n}] ({block.name})"
        corners = block.corners()
        outside = [k for k, (cx, cz) in enumerate(corners) if not domain.contains(cx, cz)]
        if outside:
            errors.append(f"{where}.center: corner {_short(corners[outside[0]].round(9).tolist())} "
                          f"lies outside the domain {_box(domain)} (allowed: a block inside "
                          f"the domain)")
            continue
        problem = None
        for wall in walls:
            v = wall.array()
            hit = next(((a, b) for a, b in zip(v[:-1], v[1:]) if _enters_block(block, a, b, tol)),
                       None)
            if hit is not None:
                problem = (f"{where}: wall {wall.name!r} (segment {hit[0].tolist()} -> "
                           f"{hit[1].tolist()}) cuts into the block (allowed: a block resting "
                           f"on a wall or clear of it)")
                break
        if problem is None:
            inside, owner = _SolidTest(walls, dx).inside([block.center[0]], [block.center[1]])
            if inside[0]:
                problem = (f"{where}.center: {list(block.center)} lies inside a solid (behind "
                           f"{owner[0]}) (allowed: a block in the water or resting on a wall)")
        if problem is None:
            for m, other in enumerate(blocks[:n]):
                a, b = other.face_segments()
                a2, b2 = block.face_segments()
                if (any(_enters_block(block, p, q, tol) for p, q in zip(a, b))
                        or any(_enters_block(other, p, q, tol) for p, q in zip(a2, b2))
                        or other.contains(*block.center, margin=tol)
                        or block.contains(*other.center, margin=tol)):
                    problem = (f"{where}: overlaps blocks[{m}] ({other.name}) (allowed: blocks "
                               f"that touch or stand apart)")
                    break
        if problem is None and band is not None:
            hit = _wall_in_band([block.wall()], band[0], band[1], paddle.z_min, paddle.z_max)
            if hit is not None:
                problem = (f"{where}: the block enters the band the paddle face sweeps, x = "
                           f"{band[0]:.4g}..{band[1]:.4g} m (x0 +- S/2, 2h kept in front) "
                           f"(allowed: a block clear of the paddle's travel)")
        if problem is not None:
            errors.append(problem)
            continue
        base, points, _, _, face = block.probe_layout()
        # contact: the face point lies on a wall segment or on another block's face
        near = geometry.nearest_segment(base[:, 0], base[:, 1], wall_a, wall_b)[1] <= tol
        for other in blocks:
            if other is not block:
                a, b = other.face_segments()
                near |= geometry.point_segment_distance(base[:, 0], base[:, 1], a, b).min(
                    axis=1) <= tol
        wetted = ~near & ~np.isin(face, [BLOCK_FACES.index(f) for f in block.dry_faces])
        block = _replace(block, wetted=tuple(bool(w) for w in wetted))
        wet = np.flatnonzero(wetted)
        if wet.size == 0:
            notes.append(f"{where}: no face is wetted (every face lies on another solid or is "
                         f"in dry_faces); its force is always 0")
        px, pz = points[wet, 0], points[wet, 1]
        inside, owner = solid.inside(px, pz)
        checks = [(~np.asarray(domain.contains(px, pz)),
                   lambda k: f"outside the domain {_box(domain)}"),
                  (inside, lambda k: f"inside a solid ({owner[k]})")]
        if band is not None:
            checks.append(((px < band[0]) & (pz >= paddle.z_min) & (pz <= paddle.z_max),
                           lambda k: "behind the paddle's rearmost position"))
        for bad, what in checks:
            if bad.any():
                k = int(np.flatnonzero(bad)[0])
                face_name = BLOCK_FACES[face[wet[k]]]
                errors.append(f"{where}.offset: a probe of face {face_name!r} at "
                              f"{[round(float(px[k]), 9), round(float(pz[k]), 9)]}, "
                              f"{block.offset:g} m from the face, lies {what(k)}: a gap "
                              f"narrower than the offset (allowed: the face resting on the "
                              f"solid, a gap of at least the offset, or the face in dry_faces)")
                break
        resolved.append(block)
    return tuple(resolved)


def _note_coarse_rows_at_panels(panels, water_level, dx, notes):
    """Warn where the coarse phase of a refinement resolves the still water at a force panel's
    foot with fewer than MIN_COARSE_ROWS_AT_PANEL particle rows: the split inherits the coarse
    phase's water there (docs/refinement.md)."""
    for panel in panels:
        depth = water_level - min(panel.start[1], panel.end[1])
        if depth > 0 and depth / dx < MIN_COARSE_ROWS_AT_PANEL:
            notes.append(
                f"refinement: numerics.dx = {dx:g} m leaves {depth / dx:.2g} particle rows of "
                f"still water ({depth:.3g} m) at the foot of force panel {panel.name!r} during "
                f"the coarse phase (fewer than {MIN_COARSE_ROWS_AT_PANEL:g}); the split inherits "
                f"its water there (breakwater berm, still water: 3.6 rows +22 % on the wall, "
                f"4.8 rows -3 %; docs/refinement.md): a coarse dx <= "
                f"{depth / MIN_COARSE_ROWS_AT_PANEL:.3g} m")


def _resolve_refinement(raw, raw_run, errors) -> Refinement | None:
    """The ``refinement`` block (schema-checked): the split must fall inside the run."""
    if raw is None:
        return None
    refinement = Refinement(split_time=float(raw["split_time"]),
                            daughters=int(raw.get("daughters", 4)),  # 4.0 is an integer
                            max_cfl=float(raw.get("max_cfl", Refinement.max_cfl)),
                            relax_time=float(raw.get("relax_time", Refinement.relax_time)),
                            shift_time=float(raw.get("shift_time", Refinement.shift_time)),
                            shift_coefficient=float(raw.get("shift_coefficient",
                                                            Refinement.shift_coefficient)))
    end_time = float(raw_run["end_time"])
    if not refinement.split_time < end_time:
        errors.append(f"refinement.split_time: {refinement.split_time:g} s is not before "
                      f"run.end_time = {end_time:g} s (allowed: 0 < split_time < end_time)")
    return refinement


def _resolve_run(raw, errors) -> Run:
    end_time = float(raw["end_time"])
    windows = []
    n_snapshots = len(raw.get("snapshot_times", []))
    for n, w in enumerate(raw.get("snapshot_windows", [])):
        window = _build(SnapshotWindow, w)
        where = f"run.snapshot_windows[{n}]"
        if window.end < window.start:
            errors.append(f"{where}: end = {window.end:g} is before start = {window.start:g} "
                          f"(allowed: start <= end)")
        elif window.end > end_time:
            errors.append(f"{where}: end = {window.end:g} s is after run.end_time = "
                          f"{end_time:g} s (allowed: end <= end_time)")
        else:
            n_snapshots += (window.end - window.start) / window.interval + 1
        windows.append(window)
    if n_snapshots > MAX_SNAPSHOTS:
        errors.append(f"run.snapshot_windows: {n_snapshots:.3g} snapshots in all (allowed: at "
                      f"most {MAX_SNAPSHOTS}; use longer intervals)")
    force_rate = float(raw.get("force_rate", 1000.0))
    run = Run(
        end_time=end_time,
        force_rate=force_rate,
        probe_rate=float(raw["probe_rate"]) if raw.get("probe_rate") is not None
        else force_rate,
        gauge_rate=float(raw.get("gauge_rate", 50.0)),
        snapshot_times=tuple(float(t) for t in raw.get("snapshot_times", [])),
        snapshot_windows=tuple(windows),
        checkpoint_interval=(float(raw["checkpoint_interval"])
                             if raw.get("checkpoint_interval") is not None else None),
    )
    late = [t for t in run.snapshot_times if t > run.end_time]
    if late:
        errors.append(f"run.snapshot_times: {_short(late)} are after run.end_time = "
                      f"{run.end_time:g} s (allowed: times <= end_time)")
    for key in ("force_rate", "probe_rate", "gauge_rate"):
        samples = getattr(run, key) * run.end_time
        if samples > MAX_SAMPLES:
            errors.append(f"run.{key}: {getattr(run, key):g} Hz over run.end_time = "
                          f"{run.end_time:g} s is {samples:.3g} samples per series (allowed: "
                          f"at most {MAX_SAMPLES:.0e})")
    return run


# --- files ----------------------------------------------------------------------------------
def load_scene(path, warn: bool = True) -> Scene:
    """Read, validate and resolve a scene YAML file."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise SceneError([f"cannot read the scene file: {exc}"], str(path)) from None
    return scene_from_dict(read_yaml(text, str(path)), source=str(path), warn=warn,
                           base_dir=path.parent)


def scene_to_dict(scene: Scene) -> dict:
    """The resolved scene as a plain dict that validates against the schema."""
    n = scene.numerics
    out = {
        "name": scene.name,
        "description": scene.description,
        "water_level": scene.water_level,
        "numerics": {f.name: getattr(n, f.name) for f in fields(Numerics)},
        "physics": {f.name: _plain(getattr(scene.physics, f.name)) for f in fields(Physics)},
        "domain": {f.name: getattr(scene.domain, f.name) for f in fields(Box)},
        "walls": [],
        "fluid": [],
        "paddle": None,
        "gauges": [{"name": g.name, "x": g.x} for g in scene.gauges],
        "probes": [{"name": p.name, "x": p.x, "z": p.z} for p in scene.probes],
        "force_panels": [{"name": p.name, "start": p.start, "end": p.end,
                          "n_probes": p.n_probes, "offset": p.offset}
                         for p in scene.force_panels],
        "shepard_region": None,
        "run": None,
    }
    for wall in scene.walls:
        entry = {"name": wall.name, "vertices": wall.vertices, "fluid_side": wall.fluid_side}
        if wall.fluid_point is not None:
            entry["fluid_point"] = wall.fluid_point
        out["walls"].append(entry)
    for region in scene.fluid:
        if region.type == "rectangle":
            out["fluid"].append({"type": "rectangle", "name": region.name,
                                 "x_min": region.x_min, "x_max": region.x_max,
                                 "z_min": region.z_min, "z_max": region.z_max})
        else:
            out["fluid"].append({"type": "fill", "name": region.name, "level": region.level,
                                 "x_min": region.x_min, "x_max": region.x_max})
    if scene.paddle is not None:
        p = scene.paddle
        out["paddle"] = {"x0": p.x0, "z_min": p.z_min, "z_max": p.z_max, "depth": p.depth,
                         "wave": _wave_to_dict(p.wave)}
    if scene.blocks:  # written only when there are blocks (other scenes stay as they were)
        out["blocks"] = [{"name": b.name, "center": b.center, "width": b.width,
                          "height": b.height, "angle": b.angle, "dry_faces": b.dry_faces,
                          "spacing": b.spacing, "offset": b.offset} for b in scene.blocks]
    if scene.shepard_region is not None:
        out["shepard_region"] = _open_box_dict(scene.shepard_region)
    if scene.sponges:  # written only when there are sponges (other scenes dump as before)
        out["sponges"] = [{"name": z.name, "x_start": z.x_start, "x_end": z.x_end,
                           "strength": z.strength, "power": z.power} for z in scene.sponges]
    if scene.refinement is not None:  # absent (not null) without one: old scenes dump as before
        out["refinement"] = {"split_time": scene.refinement.split_time,
                             "daughters": scene.refinement.daughters,
                             "max_cfl": scene.refinement.max_cfl,
                             "relax_time": scene.refinement.relax_time,
                             "shift_time": scene.refinement.shift_time,
                             "shift_coefficient": scene.refinement.shift_coefficient}
    r = scene.run
    out["run"] = {
        "end_time": r.end_time, "force_rate": r.force_rate, "probe_rate": r.probe_rate,
        "gauge_rate": r.gauge_rate, "snapshot_times": r.snapshot_times,
        "snapshot_windows": [{"start": w.start, "end": w.end, "interval": w.interval}
                             for w in r.snapshot_windows],
        "checkpoint_interval": r.checkpoint_interval,
    }
    return _clean_tree(out)


def _wave_to_dict(wave: Wave) -> dict:
    """The fields of the wave's type (regular or series) and the common ones."""
    other = _SERIES_WAVE_FIELDS if wave.type == "regular" else _REGULAR_WAVE_FIELDS
    out = {f.name: getattr(wave, f.name) for f in fields(Wave) if f.name not in other}
    if wave.components is not None:
        c = wave.components
        out["components"] = {"frequency": c.frequency, "amplitude": c.amplitude,
                             "phase": c.phase}
    return out


def _clean_tree(value):
    """Tuples to lists and NumPy scalars to Python scalars, recursively (for YAML)."""
    if isinstance(value, dict):
        return {k: _clean_tree(v) for k, v in value.items()}
    if isinstance(value, (tuple, list)):
        return [_clean_tree(v) for v in value]
    if isinstance(value, np.floating):
        return float(value)
    if isinstance(value, np.integer):
        return int(value)
    return value


class _Dumper(yaml.SafeDumper):
    pass


def _represent_list(dumper, data):
    # short lists of scalars ([x, z] points, snapshot times) inline; the rest block style
    flow = all(not isinstance(v, (list, dict)) for v in data) and len(data) <= 16
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


_Dumper.add_representer(list, _represent_list)


def dump_scene(scene: Scene, header: str | None = None) -> str:
    """YAML text of the resolved scene (optionally preceded by ``# header`` comment lines)."""
    text = yaml.dump(scene_to_dict(scene), Dumper=_Dumper, sort_keys=False,
                     default_flow_style=False, width=100)
    if header:
        text = "".join(f"# {line}\n" for line in header.splitlines()) + text
    return text


def write_scene(scene: Scene, path, header: str | None = None) -> Path:
    """Write the resolved scene YAML atomically (temporary file, then rename)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(dump_scene(scene, header))
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path
