# sphflume: the paper's d x H matrix as independent solver jobs, then tables, figures, report.
# The default target (rule all) lives here, in the top-level file, on purpose: a Snakefile that
# only includes another would lose it.
#
#   scene (per case) -> simulate (per case) -> analyse (per case) -> tables, figure_*, cost -> all
#   cost_timing (short runs at the paper's dx) -> cost
#
# `snakemake --report results/report.html` collects the tables and figures with their captions.
from snakemake.utils import min_version

min_version("9.0")


configfile: "config/config.yaml"


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/cases.smk"
include: "workflow/rules/scene.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/analyse.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/convergence.smk"
include: "workflow/rules/cost.smk"


rule all:
    default_target: True
    input:
        "results/study/cases.csv",
        TABLE_FILES,
        FIGURE_FILES,
        COST_FILES,
