"""Thin wrapper: time the breakwater at the projection's dx on this machine
(sphflume.flume.timing.measure) -> JSON."""
import json
import sys

from sphflume.commands.info import collect
from sphflume.flume.timing import COMPILE_DX, measure
from sphflume.scene.breakwater import breakwater_from_config

with open(snakemake.log[0], "w") as log:  # noqa: F821 (snakemake object)
    sys.stderr = sys.stdout = log
    p = snakemake.params  # noqa: F821
    cost = p.cost
    config = {"geometry": p.geometry, "waves": {"period": p.period},
              "resolution": p.resolution, "physics": dict(p.physics, settle_time=0.0)}
    d, H = cost["case"]["d"], cost["case"]["H"]

    def scene_at(dx):
        return breakwater_from_config(config, d, H, dx=dx, end_time=cost["timing_time"],
                                      name=f"timing_d{d:g}_H{H:g}", warn=False)

    scene = scene_at(cost["dx"])
    timing = measure(scene, scene_at(COMPILE_DX), list(cost["threads"]),
                     repeats=cost["repeats"], log=print)
    n = scene.numerics
    timing["numerics"] = (f"{n.integrator}, CFL {n.cfl:g}, pair terms in {n.pair_precision}")
    timing.update(case=f"d = {d:g} m, H = {H:g} m", dx_m=cost["dx"], machine=collect())
    with open(snakemake.output[0], "w") as f:  # noqa: F821
        json.dump(timing, f, indent=2)
