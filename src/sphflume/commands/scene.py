"""`sphflume scene ...`: build scene files and check them.

    sphflume scene breakwater --d 0.326 --H 0.12 --T 1.3 --dx 0.01 -o scene.yaml
    sphflume scene breakwater --d 0.326 --H 0.12 --dx 0.04 --split-time 8 -o split.yaml
    sphflume scene flat --depth 0.326 --H 0.06 --T 1.3 --dx 0.01 -o flume.yaml
    sphflume scene tank --width 1 --depth 0.5 --dx 0.02 -o tank.yaml
    sphflume scene check scene.yaml
    sphflume scene calibrate coupled.yaml run1/forces.nc --gauge g0 --window 4.2 6.8 -o cal.yaml
"""
from __future__ import annotations

import math
import sys


def register(sub) -> None:
    p = sub.add_parser("scene", help="build or check scene files (YAML)")
    scene_sub = p.add_subparsers(dest="scene_command", metavar="SCENE_COMMAND")
    p.set_defaults(func=lambda args: (p.print_help(), 0)[1])

    b = scene_sub.add_parser("breakwater", help="the paper's composite breakwater scene")
    b.add_argument("--d", type=float, required=True, help="still-water depth at the paddle, m")
    b.add_argument("--H", type=float, required=True, help="target wave height, m")
    b.add_argument("--T", type=float, default=None, help="wave period, s (default: config or 1.3)")
    b.add_argument("--dx", type=float, default=None,
                   help="particle spacing, m (default: config resolution.dx)")
    b.add_argument("--end-time", type=float, default=None,
                   help="simulated time, s (default: config resolution.end_time, its schema "
                        "default 20 when the config has none; 40 without --config)")
    b.add_argument("--config", default=None,
                   help="study config YAML whose geometry/waves/resolution keys are used")
    b.add_argument("--no-absorption", action="store_true", help="turn active absorption off")
    b.add_argument("--split-time", type=float, default=None,
                   help="split every fluid particle at this time, s (refinement; "
                        "docs/refinement.md)")
    b.add_argument("--daughters", type=int, default=4, choices=(2, 3, 4),
                   help="daughters per particle at the split (default 4: dx/2)")
    b.add_argument("--name", default=None, help="scene name")
    b.add_argument("-o", "--output", required=True, help="scene YAML to write")
    b.set_defaults(func=_breakwater)

    f = scene_sub.add_parser("flat", help="flat flume with a paddle and a vertical end wall")
    f.add_argument("--depth", type=float, required=True, help="still-water depth, m")
    f.add_argument("--H", type=float, required=True, help="target wave height, m")
    f.add_argument("--T", type=float, required=True, help="wave period, s")
    f.add_argument("--dx", type=float, required=True, help="particle spacing, m")
    f.add_argument("--length", type=float, default=None, help="flume length, m (default 4 L)")
    f.add_argument("--end-time", type=float, default=20.0, help="simulated time, s")
    f.add_argument("--no-absorption", action="store_true", help="turn active absorption off")
    f.add_argument("--sponge", type=float, default=None, metavar="WAVELENGTHS",
                   help="end the flume in a damping zone this many wavelengths long (1 "
                        "reflects 1-2 %% of the wave; validation/README.md)")
    f.add_argument("-o", "--output", required=True, help="scene YAML to write")
    f.set_defaults(func=_flat)

    t = scene_sub.add_parser("tank", help="closed tank of still water")
    t.add_argument("--width", type=float, default=1.0, help="tank width, m")
    t.add_argument("--depth", type=float, default=0.5, help="water depth, m")
    t.add_argument("--dx", type=float, default=0.02, help="particle spacing, m")
    t.add_argument("--end-time", type=float, default=1.0, help="simulated time, s")
    t.add_argument("-o", "--output", required=True, help="scene YAML to write")
    t.set_defaults(func=_tank)

    k = scene_sub.add_parser(
        "calibrate", help="correct a coupled scene's components from a run's gauge at x_c",
        description="One calibration pass of a scene driven by an elevation series "
        "(paddle.wave.type: series): the components its run delivered at the coupling "
        "section (a gauge there, over a window) are compared with the target and the drive "
        "is corrected per component, Z_next = Z_driven Z_target / Z_measured "
        "(sphflume.waves.coupling.calibrated_drive). Writes the scene with the new "
        "paddle.wave.components; run it from the start.")
    k.add_argument("scene", help="the scene YAML that was run")
    k.add_argument("forces", help="its forces.nc")
    which = k.add_mutually_exclusive_group(required=True)
    which.add_argument("--gauge", nargs="+", metavar="NAME",
                       help="the gauge at the coupling section, or several around it (fitted "
                       "as one progressive wave at x_coupling: averages the surface "
                       "reading's particle-scale noise); give it after SCENE and FORCES, "
                       "since it takes the names that follow it")
    which.add_argument("--near", type=float, metavar="DISTANCE",
                       help="instead of --gauge: every gauge within DISTANCE (m) of "
                       "x_coupling")
    k.add_argument("--window", type=float, nargs=2, required=True, metavar=("T0", "T1"),
                   help="analysis window, s: after every component has reached the gauge, "
                   "before reflections come back")
    k.add_argument("--target", default=None,
                   help="scene whose components are the target (default: the scene itself, "
                   "i.e. the first pass; give the original scene for a second pass)")
    k.add_argument("-o", "--output", required=True, help="calibrated scene YAML to write")
    k.set_defaults(func=_calibrate)

    c = scene_sub.add_parser("check", help="validate a scene file and print a summary")
    c.add_argument("scene", help="scene YAML")
    c.set_defaults(func=_check)


def _write(scene, path) -> int:
    from sphflume import __version__
    from sphflume.scene import write_scene

    write_scene(scene, path, header=f"sphflume {__version__} scene (resolved; every default "
                                    f"filled). docs/scene.md explains the fields.")
    _summary(scene, path)
    return 0


def _summary(scene, path) -> None:
    n = scene.fluid_particles().x.size
    print(f"{path}: scene {scene.name!r}, dx = {scene.numerics.dx:g} m, {n} fluid particles, "
          f"{len(scene.walls)} wall(s), {len(scene.gauges)} gauge(s), {len(scene.probes)} "
          f"probe(s), {len(scene.force_panels)} force panel(s)"
          + (f", paddle stroke {scene.make_paddle().stroke:.4g} m" if scene.paddle else "")
          + "".join(f", sponge {z.name!r} {z.x_start:.4g}-{z.x_end:.4g} m at up to "
                    f"{z.strength:.3g}/s" for z in scene.sponges)
          + (f"; split into {scene.refinement.daughters} at t = {scene.refinement.split_time:g} s"
             f" (dx -> {scene.measurement_dx:.4g} m)" if scene.refinement else ""))
    for w in scene.warnings:
        print(f"warning: {w}", file=sys.stderr)


def _breakwater(args) -> int:

    from sphflume.commands import input_error
    from sphflume.scene import SceneError
    from sphflume.scene.breakwater import breakwater_from_config
    from sphflume.study import ConfigError, read_config, validate_config

    prog = "sphflume scene breakwater"
    config = {}
    if args.config:
        try:
            # the file as a study: the schema's defaults fill what it leaves out, so the scene
            # is the one the workflow would write for the same config
            config = validate_config(read_config(args.config), source=args.config)
        except ConfigError as exc:
            return input_error(prog, exc)
    if args.T is not None:
        config.setdefault("waves", {})["period"] = args.T
    resolution = config.setdefault("resolution", {})
    if args.dx is not None:
        resolution["dx"] = args.dx
    if args.end_time is not None:
        resolution["end_time"] = args.end_time
    if "dx" not in resolution:
        print(f"{prog}: give --dx or --config with resolution.dx", file=sys.stderr)
        return 2
    try:
        refinement = (None if args.split_time is None else
                      {"split_time": args.split_time, "daughters": args.daughters})
        scene = breakwater_from_config(config, args.d, args.H, name=args.name,
                                       absorption=not args.no_absorption,
                                       refinement=refinement, warn=False)
    except (SceneError, ValueError) as exc:
        return input_error(prog, exc)
    return _write(scene, args.output)


def _build(prog, func, *args, **kwargs):
    """A builder's scene, or None after printing its input errors (warnings go to _summary)."""
    from sphflume.commands import input_error
    from sphflume.scene import SceneError

    try:
        return func(*args, warn=False, **kwargs)
    except (SceneError, ValueError) as exc:
        input_error(prog, exc)
        return None


def _flat(args) -> int:
    from sphflume.scene.breakwater import flat_flume

    scene = _build("sphflume scene flat", flat_flume, args.depth, args.H, args.T, args.dx,
                   length=args.length, end_time=args.end_time,
                   absorption=not args.no_absorption, end_sponge=args.sponge)
    return 2 if scene is None else _write(scene, args.output)


def _tank(args) -> int:
    from sphflume.scene.breakwater import still_tank

    scene = _build("sphflume scene tank", still_tank, args.width, args.depth, args.dx,
                   end_time=args.end_time)
    return 2 if scene is None else _write(scene, args.output)


def _calibrate(args) -> int:
    import dataclasses

    import numpy as np

    from sphflume.commands import input_error
    from sphflume.scene import SceneError, load_scene
    from sphflume.waves.coupling import (calibrate_components, read_elevation_series,
                                         same_frequencies)

    prog = "sphflume scene calibrate"
    try:
        scene = load_scene(args.scene, warn=False)
        target_scene = scene if args.target is None else load_scene(args.target, warn=False)
    except SceneError as exc:
        return input_error(prog, exc)
    components = []
    for path, sc in ((args.scene, scene), (args.target or args.scene, target_scene)):
        wave = None if sc.paddle is None else sc.paddle.wave
        if wave is None or wave.type != "series":
            return input_error(prog, f"{path}: paddle.wave.type must be 'series' (a coupled "
                                     f"scene), got "
                                     f"{'no paddle' if wave is None else repr(wave.type)}")
        components.append(wave.components)
    driven, target = components
    if not same_frequencies(driven, target):
        return input_error(prog, f"{args.target}: paddle.wave.components.frequency differs "
                                 f"from {args.scene}'s (the target must have the driven "
                                 f"frequencies)")
    gauge_x = {g.name: g.x for g in scene.gauges}
    x_section = scene.paddle.wave.x_coupling
    if args.near is not None:
        if not args.near >= 0.0:
            return input_error(prog, f"--near: must be >= 0 m, got {args.near:g}")
        args.gauge = [g for g, x in gauge_x.items() if abs(x - x_section) <= args.near + 1e-9]
        if not args.gauge:
            closest = min(gauge_x.items(), key=lambda item: abs(item[1] - x_section),
                          default=None)
            where = ("no gauges" if closest is None else
                     f"the closest, {closest[0]!r}, is {abs(closest[1] - x_section):.3g} m away")
            return input_error(prog, f"--near {args.near:g}: no gauge of {args.scene} within "
                                     f"{args.near:g} m of x_coupling = {x_section:g} m ({where})")
    for name in args.gauge:
        if name not in gauge_x:
            return input_error(prog, f"--gauge: {name!r} is not a gauge of {args.scene} "
                                     f"(has: {', '.join(gauge_x) or 'none'})")
    if len(set(args.gauge)) != len(args.gauge):
        return input_error(prog, f"--gauge: a gauge is named twice ({' '.join(args.gauge)})")
    t0, t1 = args.window
    if not t1 > t0:
        return input_error(prog, f"--window: end {t1:g} s is not after start {t0:g} s")
    xs = [gauge_x[name] for name in args.gauge]
    try:
        time, eta = read_elevation_series(args.forces, "gauge_elevation", args.gauge)
        step = float(np.median(np.diff(time))) if time.size > 1 else 0.0
        if time.size and (t0 < time[0] or t1 > time[-1] + 1.5 * step):
            raise ValueError(f"--window {t0:g}-{t1:g} s is outside the record "
                             f"({time[0]:g}-{time[-1]:g} s)")
        # the gauges' amplitudes carried to x_coupling as one progressive wave (one gauge
        # there: its own amplitudes)
        new = calibrate_components(driven, time, eta, target=target, window=(t0, t1),
                                   gauge_x=xs, x_section=x_section, depth=scene.paddle_depth())
    except (OSError, ValueError) as exc:
        return input_error(prog, f"{args.forces}: {exc}")
    where = (f"1 gauge at x = {xs[0]:g} m" if len(xs) == 1 else
             f"{len(xs)} gauges at x = {min(xs):g}-{max(xs):g} m")
    print(f"{prog}: {where}, coupling section x_c = {x_section:g} m, window {t0:g}-{t1:g} s")
    wave = dataclasses.replace(scene.paddle.wave, components=new)
    calibrated = dataclasses.replace(scene, paddle=dataclasses.replace(scene.paddle, wave=wave))
    for k in np.argsort(target.amplitude)[::-1][:5]:
        gain = new.amplitude[k] / target.amplitude[k]
        shift = math.degrees((new.phase[k] - target.phase[k] + math.pi) % (2 * math.pi) - math.pi)
        print(f"{prog}: {new.frequency[k]:.4g} Hz: drive {new.amplitude[k] * 1e3:.2f} mm for a "
              f"target of {target.amplitude[k] * 1e3:.2f} mm ({gain:.3f}x), phase "
              f"{shift:+.1f} deg")
    code = _write(calibrated, args.output)
    try:
        load_scene(args.output, warn=False)  # the larger drive must still fit the flume
    except SceneError as exc:
        return input_error(prog, exc)
    return code


def _check(args) -> int:
    from sphflume.commands import input_error
    from sphflume.scene import SceneError, load_scene

    try:
        scene = load_scene(args.scene, warn=False)
    except SceneError as exc:
        return input_error("sphflume scene check", exc)
    _summary(scene, args.scene)
    return 0
