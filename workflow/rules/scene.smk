# Scene of one case: the resolved breakwater scene (sphflume.scene.breakwater), written as YAML.
# Params hold exactly what the scene depends on, so changing one case's d or H, the geometry,
# the period, the resolution, the physics overrides or the snapshot settings reruns the scenes concerned (and from
# there the simulations) with --rerun-triggers params.


rule scene:
    output:
        f"{CASE_DIR}/{{case}}/scene.yaml",
    params:
        case=case_params,
        geometry=stable(config["geometry"]),
        period=config["waves"]["period"],
        resolution=stable(config["resolution"]),
        snapshots=stable(config["snapshots"]),
        physics=stable(config["physics"]),
    conda:
        "../../envs/sphflume.yaml"
    log:
        "results/logs/scene/{case}.log",
    script:
        "../scripts/scene.py"
