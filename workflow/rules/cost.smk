# The cost projection (issue #7): every case's run projected to config `cost` (the paper's
# dx = 3.97 mm and 40 s by default) with the cost per particle-step timed on this machine by
# short runs of one case at that dx (sphflume.analysis.cost, sphflume.flume.timing).
# cost_timing takes the largest timed thread count as its threads, so that on a 2-core machine
# it runs alone (a timing beside a simulation would measure the sharing).
from sphflume.provenance import physics_hash

COST = config["cost"]
COST_FILES = ["results/tables/table_cost.csv", "results/tables/table_cost.md",
              "results/figures/cost_projection.png", "results/figures/cost_projection.pdf"]


rule cost_timing:
    output:
        "results/cost/timing.json",
    params:
        cost=stable(COST),
        geometry=stable(config["geometry"]),
        period=config["waves"]["period"],
        resolution=stable(config["resolution"]),
        physics=stable(config["physics"]),
        code=physics_hash(),
    threads: max(COST["threads"])
    resources:
        mem_mb=config["resources"]["mem_mb"],
        runtime=30,
        cpus_per_task=max(COST["threads"]),
    conda:
        "../../envs/sphflume.yaml"
    log:
        "results/logs/cost_timing.log",
    script:
        "../scripts/cost_timing.py"


rule cost:
    input:
        summaries=expand(f"{CASE_DIR}/{{case}}/summary.json", case=CASE_IDS),
        timing="results/cost/timing.json",
    output:
        table=report("results/tables/table_cost.csv", caption="../report/table_cost.rst",
                     category="Cost"),
        markdown="results/tables/table_cost.md",
        png=report("results/figures/cost_projection.png",
                   caption="../report/cost_projection.rst", category="Cost"),
        pdf="results/figures/cost_projection.pdf",
    params:
        cost=stable(COST),
        geometry=stable(config["geometry"]),
        period=config["waves"]["period"],
        resolution=stable(config["resolution"]),
        physics=stable(config["physics"]),
    conda:
        "../../envs/sphflume.yaml"
    log:
        "results/logs/cost.log",
    script:
        "../scripts/cost.py"
