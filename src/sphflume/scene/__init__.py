"""Scenes: the YAML scene file, its typed model, fluid lattice generation and builders.

Typical use (solver side)::

    from sphflume.scene import load_scene
    scene = load_scene("scene.yaml")
    fluid = scene.fluid_particles()          # x, z, density, region (float64 arrays)
    for wall in scene.walls:                 # fixed walls
        wall.array(), wall.fluid_normals(), wall.fluid_side
    paddle = scene.make_paddle()             # PistonPaddle or None; paddle face: scene.paddle.face(d)
    scene.gauges, scene.probes, scene.force_panels, scene.shepard_mask(x, z)
    scene.blocks                             # fixed blocks: .wall(), .probe_layout(), .wetted
    scene.sponges                            # damping zones: .damping_rate(x)

docs/scene.md describes every field.
"""
from sphflume.scene.loader import (
    SceneError, SceneWarning, dump_scene, load_scene, scene_from_dict, scene_schema,
    scene_to_dict, write_scene,
)
from sphflume.scene.model import (
    Block, Box, FluidFill, FluidRectangle, ForcePanel, Gauge, Numerics, OpenBox, Paddle, Physics,
    Probe, Run, Scene, SnapshotWindow, Sponge, Wall, Wave,
)

__all__ = [
    "SceneError", "SceneWarning", "dump_scene", "load_scene", "scene_from_dict", "scene_schema",
    "scene_to_dict", "write_scene", "Block", "Box", "FluidFill", "FluidRectangle", "ForcePanel", "Gauge",
    "Numerics", "OpenBox", "Paddle", "Physics", "Probe", "Run", "Scene", "SnapshotWindow",
    "Sponge", "Wall", "Wave",
]
