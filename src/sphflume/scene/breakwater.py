"""Scene builders: the paper's composite breakwater, a flat flume and a still-water tank.

Each builder assembles a plain scene dict (the same fields as a scene file) and passes it
through :func:`sphflume.scene.loader.scene_from_dict`, so a built scene is validated and
resolved exactly like a loaded one; ``numerics``, ``physics`` and ``run`` dicts given to a
builder override its choices field by field. Write the result with
:func:`sphflume.scene.write_scene`.

Composite breakwater (Didier et al., section 3.1; DESIGN section 1), x from the paddle rest
position, z from the flat bed, every dimension an argument (config ``geometry``)::

    bed from behind the paddle to the mound toe at toe_x,
    seaward slope 1:slope up to mound_height, reached at x_crest = toe_x + slope * mound_height,
    berm of berm_width, vertical wall at x_wall = x_crest + berm_width up to wall_crest,
    caisson crest of caisson_width, rear face down to the bed, a rear tank of rear_tank_length
    (catches overtopping) closed by a vertical end wall rear_wall_height above the bed
    (default 1.5 wall_crest: water thrown over the caisson stays in the tank instead of
    flying past the domain's end and counting as escaped).

The Shepard region starts at the middle of the slope, x = toe_x + slope * mound_height / 2
(3.8915 m with the paper's numbers; the paper quotes 3.886 m).
"""
from __future__ import annotations

import math

from sphflume.scene.loader import scene_from_dict
from sphflume.scene.model import DEFAULT_H_FACTOR, Scene
from sphflume.waves.dispersion import wavelength
from sphflume.waves.linear import stroke_for_height
from sphflume.waves.paddle import DEFAULT_DRIFT_PERIODS

__all__ = [
    "PAPER_GEOMETRY",
    "composite_breakwater",
    "breakwater_from_config",
    "breakwater_dimensions",
    "flat_flume",
    "still_tank",
    "armour_blocks",
]

#: the paper's breakwater (section 3.1), also config/config.yaml ``geometry``
PAPER_GEOMETRY = {
    "toe_x": 3.62,
    "mound_height": 0.181,
    "slope": 3.0,
    "berm_width": 0.2,
    "wall_crest": 0.566,
}


def _merge(base: dict, override: dict | None) -> dict:
    out = dict(base)
    out.update(override or {})
    return out


def _require_positive(where: str, **sizes) -> None:
    """ValueError naming the first of ``sizes`` (argument name = value, SI units) that is not a
    finite number > 0: a generator's own check of its arguments, before anything divides by
    them or counts lattice nodes with them."""
    for name, value in sizes.items():
        try:
            ok = math.isfinite(float(value)) and float(value) > 0.0
        except (TypeError, ValueError):
            ok = False
        if not ok:
            raise ValueError(f"{where}: {name} = {value!r} is out of range "
                             f"(allowed: a finite number > 0)")


def face_on_lattice_offset(x_face: float, dx: float) -> float:
    """x of the fluid lattice's origin (m, within dx/2 of 0) that puts a vertical wall at
    ``x_face`` on a boundary between lattice cells, so that the column beside it starts dx/2
    from it, like the rows over the bed. The breakwater rests its paddle there too.

    Off the cell boundaries the column nearest the face is pushed out to the clearance (dx/2,
    ``scene.lattice``), closer than dx to its neighbour: at dx = 0.02 m the caisson face
    (x = 4.363 m) is 0.15 dx off, and the still-water wall force read +3.5 % of hydrostatic
    over 0.3-2 s against +0.06 % with the face and the paddle on cell boundaries (docs/scene.md,
    ``lattice_origin``).
    """
    offset = x_face - dx * round(x_face / dx)
    return round(offset, 12) + 0.0


def _behind_paddle(height, period, depth, dx, h_factor, g=9.81) -> float:
    """Bed length behind the paddle rest position: one full stroke S plus 4 h (m).

    The face moves back by S/2 in the target motion; the absorption correction can add to it,
    hence a full stroke, and 4 h keep the kernel support of the face over the bed.
    """
    stroke = float(stroke_for_height(height, period, depth, g))
    return stroke + 4.0 * h_factor * dx


def _measurement_dx(dx: float, refinement: dict | None) -> float:
    """dx, or the fine spacing after the split of ``refinement`` (probes are laid out for it)."""
    if refinement is None:
        return dx
    from sphflume.sph.splitting import fine_spacing

    return fine_spacing(dx, int(refinement.get("daughters", 4)))


def breakwater_dimensions(toe_x=3.62, mound_height=0.181, slope=3.0, berm_width=0.2,
                          wall_crest=0.566) -> dict:
    """Derived x positions of the composite breakwater (m): crest of the slope, wall, Shepard."""
    x_crest = toe_x + slope * mound_height
    return {
        "x_toe": toe_x,
        "x_slope_top": x_crest,
        "x_wall": x_crest + berm_width,
        "x_shepard": toe_x + 0.5 * slope * mound_height,
        "wall_crest": wall_crest,
        "mound_height": mound_height,
    }


def composite_breakwater(
    d: float,
    H: float,
    T: float,
    dx: float,
    *,
    toe_x: float = 3.62,
    mound_height: float = 0.181,
    slope: float = 3.0,
    berm_width: float = 0.2,
    wall_crest: float = 0.566,
    caisson_width: float = 0.2,
    rear_tank_length: float = 0.3,
    rear_wall_height: float | None = None,
    end_time: float = 40.0,
    name: str | None = None,
    absorption: bool = True,
    reflection_offset: float = 0.5,
    armour: dict | None = None,
    numerics: dict | None = None,
    physics: dict | None = None,
    run: dict | None = None,
    refinement: dict | None = None,
    warn: bool = True,
) -> Scene:
    """The paper's composite breakwater for still-water depth ``d`` (m) at the paddle, regular
    waves of height ``H`` (m) and period ``T`` (s), particle spacing ``dx`` (m).

    Gauges: ``g_1L`` (and ``g_2L`` when it lies before the toe) one and two wavelengths from
    the paddle; ``ref_1..3`` for reflection analysis at x_r, x_r + L/10, x_r + L/4 with
    x_r + L/4 = toe_x - reflection_offset (Mansard & Funke 1980 spacing rules: x12 = L/10,
    L/6 < x13 < L/3, x13 != L/5, 3L/10); ``toe`` at the mound toe; ``wall`` 2 dx in front of the
    wall. Force panel ``wall`` on the seaward face from the berm top to the crest, probes
    spaced <= dx, on the wall's face (offset 0). Probes ``wall_berm`` and ``wall_swl`` dx in front
    of the wall at the berm top + dx and at the still-water level (when below the crest).
    ``armour``: keyword arguments of :func:`armour_blocks` (e.g. ``{"n_slope": 3, "n_berm":
    1}``) to lay fixed rectangular blocks on the slope and the berm (none by default).
    ``refinement`` (e.g. ``{"split_time": 5.0, "daughters": 4}``) splits the particles during
    the run; the gauges, probes and panel above are then laid out for the fine spacing.
    The paddle's rest position and the fluid lattice's origin are moved together (by less than
    dx/2 in x, :func:`face_on_lattice_offset`) so that both the paddle face and the caisson face
    lie on boundaries between lattice cells, dx/2 from the first and last columns of water,
    unless ``numerics`` gives ``lattice_origin`` (the paddle then rests at x = 0). The gauges
    one and two wavelengths from the paddle move with it; the structure does not.
    """
    _require_positive("composite_breakwater", d=d, H=H, T=T, dx=dx)
    dims = breakwater_dimensions(toe_x, mound_height, slope, berm_width, wall_crest)
    x_wall = dims["x_wall"]
    if not d > mound_height:
        raise ValueError(f"d = {d} m must exceed mound_height = {mound_height} m "
                         f"(the wall toe would be dry)")
    if not wall_crest > d:
        raise ValueError(f"wall_crest = {wall_crest} m must be above d = {d} m")
    num = _merge({"dx": dx, "h_factor": DEFAULT_H_FACTOR}, numerics)
    x_paddle = 0.0  # the paddle's rest position
    if "lattice_origin" not in num:
        x_paddle = face_on_lattice_offset(x_wall, float(num["dx"]))
        num["lattice_origin"] = [x_paddle, 0.0]
    g = float(num.get("gravity", 9.81))
    length = float(wavelength(T, d, g))
    x_back = x_paddle - _behind_paddle(H, T, d, num["dx"], num["h_factor"], g)
    dm = _measurement_dx(num["dx"], refinement)  # spacing the measurements are laid out for
    x_rear = x_wall + caisson_width
    vertices = [[x_back, 0.0], [toe_x, 0.0], [dims["x_slope_top"], mound_height],
                [x_wall, mound_height], [x_wall, wall_crest]]
    if rear_tank_length > 0.0:
        x_end = x_rear + rear_tank_length
        rear_top = 1.5 * wall_crest if rear_wall_height is None else rear_wall_height
        if not rear_top > 0.0:
            raise ValueError(f"rear_wall_height = {rear_wall_height} m must be > 0")
        vertices += [[x_rear, wall_crest], [x_rear, 0.0], [x_end, 0.0], [x_end, rear_top]]
    else:
        vertices += [[x_rear, wall_crest]]

    gauges = [{"name": "g_1L", "x": x_paddle + length}]
    if x_paddle + 2.0 * length < toe_x:
        gauges.append({"name": "g_2L", "x": x_paddle + 2.0 * length})
    x13 = toe_x - reflection_offset
    x_r = x13 - 0.25 * length
    if x_r > 0.5 * length:
        gauges += [{"name": "ref_1", "x": x_r}, {"name": "ref_2", "x": x_r + 0.1 * length},
                   {"name": "ref_3", "x": x13}]
    gauges += [{"name": "toe", "x": toe_x}, {"name": "wall", "x": x_wall - 2.0 * dm}]
    gauges.sort(key=lambda g_: g_["x"])

    probes = [{"name": "wall_berm", "x": x_wall - dm, "z": mound_height + dm}]
    if d < wall_crest:
        probes.append({"name": "wall_swl", "x": x_wall - dm, "z": d})
    panel_height = wall_crest - mound_height
    scene = {
        "name": name or f"breakwater_d{d:g}_H{H:g}_T{T:g}",
        "description": (
            f"Composite breakwater (Didier et al., LNEC): d = {d:g} m, H = {H:g} m, "
            f"T = {T:g} s, dx = {dx:g} m; toe at {toe_x:g} m, mound {mound_height:g} m at 1:"
            f"{slope:g}, berm {berm_width:g} m, wall at x = {x_wall:.4g} m up to {wall_crest:g} m"
        ),
        "water_level": d,
        "numerics": num,
        "physics": _merge({"sps": True, "shepard_every": 30, "xsph_epsilon": 0.0,
                           "viscosity": 1.0e-6}, physics),
        "walls": [{"name": "breakwater", "vertices": vertices, "fluid_side": "left"}],
        "fluid": [{"type": "fill", "name": "water", "level": d, "x_min": x_paddle,
                   "x_max": x_wall}],
        "paddle": {"x0": x_paddle, "z_min": 0.0, "z_max": max(wall_crest, d + 2.0 * H),
                   "wave": {"height": H, "period": T, "ramp_time": 2.0 * T,
                            "absorption": absorption, "drift_time": DEFAULT_DRIFT_PERIODS * T}},
        "gauges": gauges,
        "probes": probes,
        "force_panels": [{"name": "wall", "start": [x_wall, mound_height],
                          "end": [x_wall, wall_crest],
                          "n_probes": max(1, math.ceil(panel_height / dm - 1e-9)),
                          "offset": 0.0}],
        "shepard_region": {"x_min": dims["x_shepard"]},
        "blocks": (armour_blocks(toe_x=toe_x, mound_height=mound_height, slope=slope,
                                 berm_width=berm_width, **armour) if armour else []),
        "run": _merge({"end_time": end_time, "force_rate": 1000.0, "gauge_rate": 50.0,
                       "snapshot_windows": [{"start": max(0.0, end_time - T), "end": end_time,
                                             "interval": T / 20.0}],
                       "checkpoint_interval": 5.0}, run),
    }
    if refinement is not None:
        scene["refinement"] = dict(refinement)
    return scene_from_dict(scene, source=f"composite_breakwater(d={d:g}, H={H:g})", warn=warn)


def armour_blocks(*, toe_x: float = 3.62, mound_height: float = 0.181, slope: float = 3.0,
                  berm_width: float = 0.2, n_slope: int = 3, n_berm: int = 1,
                  width: float = 0.1, height: float = 0.06, gap: float = 0.04,
                  berm_gap: float = 0.05) -> list[dict]:
    """Scene ``blocks`` for an armour layer on the mound (the impermeable underlayer): porous
    armour as fixed rectangular blocks (Didier et al. 2012b).

    ``n_slope`` blocks of ``width`` x ``height`` (m) lie on the seaward slope, rotated to it
    (angle atan(1/slope)), their bottom faces on it, ``gap`` (m, along the slope) apart and
    centred on the middle of the slope; ``n_berm`` blocks stand on the berm, the first
    ``berm_gap`` from the slope-berm edge, ``gap`` apart. Names ``slope0..``, ``berm0..``.
    """
    angle = math.atan2(1.0, slope)
    along = (math.cos(angle), math.sin(angle))
    normal = (-math.sin(angle), math.cos(angle))
    slope_length = mound_height * math.hypot(1.0, slope)
    first = 0.5 * slope_length - 0.5 * (n_slope * width + (n_slope - 1) * gap)
    blocks = []
    for k in range(n_slope):
        s = first + k * (width + gap) + 0.5 * width
        blocks.append({"name": f"slope{k}",
                       "center": [toe_x + s * along[0] + 0.5 * height * normal[0],
                                  s * along[1] + 0.5 * height * normal[1]],
                       "width": width, "height": height, "angle": math.degrees(angle)})
    x_edge = toe_x + slope * mound_height
    for k in range(n_berm):
        x = x_edge + berm_gap + k * (width + gap) + 0.5 * width
        if x + 0.5 * width > x_edge + berm_width:
            raise ValueError(f"armour: berm block {k} does not fit on the {berm_width:g} m berm")
        blocks.append({"name": f"berm{k}", "center": [x, mound_height + 0.5 * height],
                       "width": width, "height": height})
    return blocks


def breakwater_from_config(config: dict, d: float, H: float, **overrides) -> Scene:
    """:func:`composite_breakwater` from a study config (keys ``geometry``, ``waves.period``,
    ``resolution.dx``, ``resolution.end_time``, the numerics ``resolution.integrator``,
    ``resolution.cfl``, ``resolution.verlet_euler_every``, ``resolution.verlet_lagged_damping``,
    ``resolution.pair_precision``, ``resolution.lattice_jitter``, ``resolution.lattice_seed`` and
    the scene ``physics`` fields of ``physics``; missing keys take the paper's values, or the
    scene's defaults)."""
    geometry = _merge(PAPER_GEOMETRY, config.get("geometry"))
    period = config.get("waves", {}).get("period", 1.3)
    resolution = config.get("resolution", {})
    kwargs = dict(geometry)
    kwargs["end_time"] = resolution.get("end_time", 40.0)
    numerics = {k: resolution[k] for k in ("integrator", "cfl", "verlet_euler_every",
                                           "verlet_lagged_damping", "pair_precision",
                                           "lattice_jitter", "lattice_seed")
                if k in resolution}
    if numerics:
        kwargs["numerics"] = numerics
    if config.get("physics"):
        kwargs["physics"] = dict(config["physics"])
    kwargs.update(overrides)
    dx = kwargs.pop("dx", resolution.get("dx", 3.97e-3))
    return composite_breakwater(d, H, period, dx, **kwargs)


#: flat_flume's end_sponge strength over the wave's angular frequency: the least reflection of a
#: one-wavelength s^2 zone at h = 0.326 m, T = 1.3 s (Kr 0.013 at dx = 40 mm, 0.021 at 20 mm;
#: validation/sponge_reflection.py)
END_SPONGE_STRENGTH_OVER_OMEGA = 1.66


def flat_flume(
    depth: float,
    H: float,
    T: float,
    dx: float,
    *,
    length: float | None = None,
    end_time: float = 20.0,
    absorption: bool = True,
    drift_correction: bool = True,
    gauge_x: list[float] | None = None,
    name: str | None = None,
    numerics: dict | None = None,
    physics: dict | None = None,
    run: dict | None = None,
    wave: dict | None = None,
    sponges: list[dict] | None = None,
    end_sponge: float | None = None,
    base_dir=None,
    warn: bool = True,
) -> Scene:
    """Flat-bed flume with a piston at x = 0 and a vertical end wall at ``length`` (m).

    ``length`` defaults to 4 wavelengths (rounded up to a multiple of dx). Gauges default to
    x = L/2, L, 5L/4, 3L/2, 7L/4, 2L and then every L/2 up to half a wavelength from the end
    wall. The Shepard filter is off (``physics`` may turn it on). Used by the solver tests.
    ``wave`` overrides fields of the paddle's wave (e.g. ``{"order": 2}``, or a series:
    ``{"type": "series", "file": ..., "x_coupling": ...}``, which drops H and T from the wave;
    H and T still size the flume, the bed behind the paddle, the default gauges and the ramp
    and drift times 2 T and DEFAULT_DRIFT_PERIODS T), and
    ``base_dir`` is where a relative series file is read from. ``sponges``: the scene's damping
    zones (``{"x_start": ..., "x_end": ..., "strength": ...}``; docs/scene.md), e.g. one that
    ramps up over the last wavelength before the end wall. ``end_sponge``: a zone that many
    wavelengths long ending at the end wall, at END_SPONGE_STRENGTH_OVER_OMEGA times the
    wave's angular frequency (validation/README.md, "What a sponge reflects"); the default
    gauges then stop before it.
    """
    _require_positive("flat_flume", depth=depth, H=H, T=T, dx=dx,
                      **({} if length is None else {"length": length}))
    num = _merge({"dx": dx, "h_factor": DEFAULT_H_FACTOR}, numerics)
    g = float(num.get("gravity", 9.81))
    wave_length = float(wavelength(T, depth, g))
    if length is None:
        length = math.ceil(4.0 * wave_length / dx) * dx
    zones = [dict(z) for z in sponges or ()]
    if end_sponge is not None:
        _require_positive("flat_flume", end_sponge=end_sponge)
        zone_length = round(end_sponge * wave_length / num["dx"]) * num["dx"]
        if not zone_length < length:
            raise ValueError(f"flat_flume: end_sponge = {end_sponge:g} wavelengths "
                             f"({zone_length:.4g} m) is not shorter than the flume ({length:.4g} "
                             f"m) (allowed: < {length / wave_length:.3g} wavelengths)")
        x_start = round(length - zone_length, 9)
        zones.append({"name": "end_sponge", "x_start": x_start, "x_end": float(length),
                      "strength": END_SPONGE_STRENGTH_OVER_OMEGA * 2.0 * math.pi / T})
    x_back = -_behind_paddle(H, T, depth, num["dx"], num["h_factor"], g)
    crest = depth + max(3.0 * H, 0.5 * depth)
    if gauge_x is None:
        gauge_x = [f * wave_length for f in (0.5, 1.0, 1.25, 1.5, 1.75, 2.0)]
        x = 2.5 * wave_length
        while x <= length - 0.5 * wave_length + 1e-9:
            gauge_x.append(x)
            x += 0.5 * wave_length
        gauge_x = [x for x in gauge_x if x < min([length] + [z["x_start"] for z in zones
                                                              if z["x_end"] > z["x_start"]])]
    scene = {
        "name": name or f"flat_flume_h{depth:g}_H{H:g}_T{T:g}",
        "description": f"Flat flume, h = {depth:g} m, H = {H:g} m, T = {T:g} s, end wall at "
                       f"x = {length:.4g} m",
        "water_level": depth,
        "numerics": num,
        "physics": _merge({"sps": True, "shepard_every": 0}, physics),
        "walls": [{"name": "flume", "vertices": [[x_back, 0.0], [length, 0.0], [length, crest]],
                   "fluid_side": "left"}],
        "fluid": [{"type": "fill", "name": "water", "level": depth, "x_min": 0.0,
                   "x_max": length}],
        "paddle": {"x0": 0.0, "z_min": 0.0, "z_max": crest,
                   "wave": {"height": H, "period": T, "ramp_time": 2.0 * T,
                            "absorption": absorption, "drift_correction": drift_correction,
                            "drift_time": DEFAULT_DRIFT_PERIODS * T}},
        "gauges": [{"name": f"g{n}", "x": x} for n, x in enumerate(gauge_x)],
        "run": _merge({"end_time": end_time}, run),
    }
    if zones:
        scene["sponges"] = zones
    if wave:
        scene["paddle"]["wave"] = _merge(scene["paddle"]["wave"], wave)
        if wave.get("type") == "series":
            for key in ("height", "period"):
                scene["paddle"]["wave"].pop(key)
    return scene_from_dict(scene, source=f"flat_flume(h={depth:g}, H={H:g})", warn=warn,
                           base_dir=base_dir)


def still_tank(
    width: float = 1.0,
    depth: float = 0.5,
    dx: float = 0.02,
    *,
    height: float | None = None,
    end_time: float = 1.0,
    name: str | None = None,
    numerics: dict | None = None,
    physics: dict | None = None,
    run: dict | None = None,
    refinement: dict | None = None,
    warn: bool = True,
) -> Scene:
    """Closed rectangular tank (walls up to ``height``, default 1.5 depth) of still water.

    One gauge at mid-width, a pressure probe at mid-width dx above the bed, and a force panel
    on the left wall from the bed to the top (its hydrostatic force is rho0 g depth^2 / 2).
    ``refinement`` splits the particles during the run (probe and panel at the fine dx).
    """
    _require_positive("still_tank", width=width, depth=depth, dx=dx,
                      **({} if height is None else {"height": height}))
    height = 1.5 * depth if height is None else height
    num = _merge({"dx": dx}, numerics)
    dm = _measurement_dx(num["dx"], refinement)
    scene = {
        "name": name or f"still_tank_{width:g}x{depth:g}",
        "description": f"Closed tank {width:g} m wide, still water {depth:g} m deep",
        "water_level": depth,
        "numerics": num,
        "physics": _merge({"sps": False, "shepard_every": 0}, physics),
        "walls": [{"name": "tank", "vertices": [[0.0, height], [0.0, 0.0], [width, 0.0],
                                                [width, height]],
                   "fluid_side": "left"}],
        "fluid": [{"type": "fill", "name": "water", "level": depth, "x_min": 0.0,
                   "x_max": width}],
        "gauges": [{"name": "centre", "x": 0.5 * width}],
        "probes": [{"name": "bed_centre", "x": 0.5 * width, "z": dm}],
        "force_panels": [{"name": "left_wall", "start": [0.0, 0.0], "end": [0.0, height],
                          "offset": 0.0}],
        "run": _merge({"end_time": end_time}, run),
    }
    if refinement is not None:
        scene["refinement"] = dict(refinement)
    return scene_from_dict(scene, source=f"still_tank({width:g}x{depth:g})", warn=warn)
