"""Thin wrapper: the case's breakwater scene (sphflume.scene.breakwater) -> scene.yaml.

The snapshot window covers the last `snapshots.periods` periods at `snapshots.interval`
(figures at the force maxima pick the nearest snapshot; sphflume.plots.figures explains why).
"""
import sys

from sphflume import __version__
from sphflume.scene import write_scene
from sphflume.scene.breakwater import breakwater_from_config

with open(snakemake.log[0], "w") as log:  # noqa: F821 (snakemake object)
    sys.stderr = sys.stdout = log
    p = snakemake.params  # noqa: F821
    config = {"geometry": p.geometry, "waves": {"period": p.period},
              "resolution": p.resolution, "physics": p.physics}
    end = float(p.resolution["end_time"])
    start = max(0.0, end - float(p.snapshots["periods"]) * float(p.period))
    run = {"snapshot_windows": [{"start": start, "end": end,
                                 "interval": float(p.snapshots["interval"])}]}
    scene = breakwater_from_config(config, p.case["d"], p.case["H"], run=run,
                                   name=snakemake.wildcards.case, warn=False)  # noqa: F821
    for warning in scene.warnings:
        print(f"scene warning: {warning}")
    write_scene(scene, snakemake.output[0],  # noqa: F821
                header=f"sphflume {__version__} scene for case {snakemake.wildcards.case} "  # noqa: F821
                       "(resolved; docs/scene.md explains the fields)")
    print(f"wrote {snakemake.output[0]}: {scene.fluid_particles().x.size} fluid particles")  # noqa: F821
