# Speed against error (issue #7): `snakemake convergence` re-runs config `convergence.cases`
# at each `convergence.dx` (same scene, same analysis; only dx, and optionally end_time,
# change, and the statistics window if `convergence.window` is set), then tabulates cost and
# error (sphflume.analysis.convergence) and draws the speed-against-error figure. Runs live in
# {convergence.directory}/{case}/dx{mm}mm/ (default results/convergence; an overlay config
# with its own directory keeps a second study beside the first); the default study (rule
# all) does not depend on them.
CONV = config["convergence"]
CONV_DIR = CONV["directory"].rstrip("/")  # the schema's default: results/convergence
CONV_TAG = os.path.basename(CONV_DIR)  # logs and benchmarks: results/logs/{CONV_TAG}/...
#: the analysis settings of these runs: the study's, with the convergence window if given
CONV_ANALYSIS = dict(config["analysis"], **({"window": CONV["window"]} if "window" in CONV
                                            else {}))
#: "25" -> 0.025: dx in mm as the wildcard (a string id, no float wildcards)
CONV_DX = {f"{1000 * float(dx):g}": float(dx) for dx in CONV["dx"]}
CONV_RUNS = [(c, mm) for c in CONV["cases"] for mm in CONV_DX]


def convergence_resolution(wildcards):
    """The config's resolution with this run's dx (and the convergence end time if set)."""
    resolution = dict(config["resolution"], dx=CONV_DX[wildcards.dx_mm])
    if "end_time" in CONV:
        resolution["end_time"] = float(CONV["end_time"])
    return stable(resolution)


wildcard_constraints:
    dx_mm="|".join(re.escape(mm) for mm in CONV_DX) or "NONE",


use rule scene as convergence_scene with:
    output:
        f"{CONV_DIR}/{{case}}/dx{{dx_mm}}mm/scene.yaml",
    params:
        case=case_params,
        geometry=stable(config["geometry"]),
        period=config["waves"]["period"],
        resolution=convergence_resolution,
        snapshots=stable(config["snapshots"]),
    log:
        f"results/logs/{CONV_TAG}/scene/{{case}}_dx{{dx_mm}}mm.log",


use rule simulate as convergence_simulate with:
    input:
        f"{CONV_DIR}/{{case}}/dx{{dx_mm}}mm/scene.yaml",
    output:
        forces=f"{CONV_DIR}/{{case}}/dx{{dx_mm}}mm/forces.nc",
        snapshots=f"{CONV_DIR}/{{case}}/dx{{dx_mm}}mm/snapshots.nc",
    log:
        f"results/logs/{CONV_TAG}/simulate/{{case}}_dx{{dx_mm}}mm.log",
    benchmark:
        f"results/benchmarks/{CONV_TAG}/{{case}}_dx{{dx_mm}}mm.tsv"


use rule analyse as convergence_analyse with:
    input:
        forces=f"{CONV_DIR}/{{case}}/dx{{dx_mm}}mm/forces.nc",
    output:
        per_wave=f"{CONV_DIR}/{{case}}/dx{{dx_mm}}mm/per_wave.csv",
        summary=f"{CONV_DIR}/{{case}}/dx{{dx_mm}}mm/summary.json",
        summary_csv=f"{CONV_DIR}/{{case}}/dx{{dx_mm}}mm/summary.csv",
    params:  # merged with analyse's: only the analysis settings differ
        analysis=stable(CONV_ANALYSIS),
    log:
        f"results/logs/{CONV_TAG}/analyse/{{case}}_dx{{dx_mm}}mm.log",


rule convergence:
    input:
        [f"{CONV_DIR}/{case}/dx{mm}mm/summary.json" for case, mm in CONV_RUNS],
    output:
        table=report(f"{CONV_DIR}/convergence.csv", caption="../report/convergence.rst",
                     category="Speed against error"),
        markdown=f"{CONV_DIR}/convergence.md",
        png=report(f"{CONV_DIR}/speed_against_error.png",
                   caption="../report/speed_against_error.rst",
                   category="Speed against error"),
        pdf=f"{CONV_DIR}/speed_against_error.pdf",
    conda:
        "../../envs/sphflume.yaml"
    log:
        f"results/logs/{CONV_TAG}/convergence.log",
    script:
        "../scripts/convergence.py"
