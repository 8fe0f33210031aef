"""Workflow dry runs on the tiny config (tests/data/tiny_config.yaml): the expected jobs, and
that changing one case's H reruns only that case's scene/simulate/analyse and the aggregates.

The "completed run" is faked: placeholder files for every output, then `snakemake --touch
--forceall`, which records the current params in .snakemake/metadata as a real run would.
"""
import re
import subprocess
import sys
from collections import Counter

import pytest
import yaml

N_FIGURES = 20
N_TABLES = 6


def _snakemake(root, workdir, *args, check=True):
    cmd = [sys.executable, "-m", "snakemake", "-s", str(root / "Snakefile"), "-d",
           str(workdir), "--cores", "1", *args]
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    if check and out.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} failed:\n{out.stdout}\n{out.stderr}")
    return out.stdout + out.stderr


def _jobs(text: str) -> list[tuple[str, str | None]]:
    """(rule, case wildcard or None) for every job of a dry run."""
    jobs = []
    for block in re.split(r"\n(?=(?:local)?rule \S+:)", text):
        m = re.match(r"(?:local)?rule (\S+):", block.strip())
        if not m:
            continue
        w = re.search(r"wildcards: case=(\S+)", block)
        jobs.append((m.group(1), w.group(1) if w else None))
    return jobs


@pytest.fixture()
def workdir(tmp_path, root):
    config = tmp_path / "config.yaml"
    config.write_text((root / "tests" / "data" / "tiny_config.yaml").read_text())
    return tmp_path, config


def test_dry_run_lists_expected_jobs(root, workdir):
    wd, config = workdir
    jobs = _jobs(_snakemake(root, wd, "-n", "--configfile", str(config)))
    counts = Counter(rule for rule, _ in jobs)
    for rule in ("scene", "simulate", "analyse"):
        assert counts[rule] == 2, counts
        assert {c for r, c in jobs if r == rule} == {"d0.326_H0.12", "d0.206_H0.12"}
    assert counts["tables"] == 1 and counts["all"] == 1 and counts["case_table"] == 1
    assert counts["cost_timing"] == 1 and counts["cost"] == 1
    assert sum(v for k, v in counts.items() if k.startswith("figure_")) == N_FIGURES
    assert len(jobs) == 2 * 3 + 1 + 1 + 1 + N_FIGURES + 2


def test_changing_one_case_reruns_only_that_case_and_aggregates(root, workdir):
    wd, config = workdir
    summary = _snakemake(root, wd, "--summary", "--configfile", str(config))
    outputs = [line.split("\t")[0] for line in summary.splitlines()
               if line.startswith("results/")]
    # + the cost projection: timing JSON, table (CSV, Markdown), figure (PNG, PDF)
    assert len(outputs) == 2 * 6 + 2 * N_TABLES + 2 * N_FIGURES + 1 + 5
    for rel in outputs:
        path = wd / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text("placeholder\n")
    # --forceall: touch every job, also those without input files (scene, case_table), so
    # that all of them get their params recorded
    _snakemake(root, wd, "--touch", "--forceall", "--configfile", str(config))
    assert "Nothing to be done" in _snakemake(root, wd, "-n", "--configfile", str(config))

    data = yaml.safe_load(config.read_text())
    for case in data["cases"]:
        if case["id"] == "d0.206_H0.12":
            case["H"] = 0.10
    config.write_text(yaml.safe_dump(data))
    text = _snakemake(root, wd, "-n", "--rerun-triggers", "params", "--configfile",
                      str(config))
    jobs = _jobs(text)
    per_case = {(r, c) for r, c in jobs if c is not None}
    assert per_case == {("scene", "d0.206_H0.12"), ("simulate", "d0.206_H0.12"),
                        ("analyse", "d0.206_H0.12")}
    rules = {r for r, _ in jobs}
    assert {"tables", "all", "case_table"} <= rules
    # the projection redone from the new summary, the machine's timing (no case in it) not
    assert "cost" in rules and "cost_timing" not in rules
    # figures that show the changed case rerun; the others (e.g. the d = 0.326 m snapshots,
    # the figures of the height series) do not
    assert "figure_fig02" in rules and "figure_fig04" in rules
    assert "figure_fig09" not in rules and "figure_fig13" not in rules
    # (`--list-changes params` is not used: in Snakemake 9.27 it lists files of unchanged
    # jobs too, even right after a run, while the dry run's job list is exact.)

    # a physics override changes every case's scene, so every simulation reruns
    data["physics"] = {"density_diffusion": 0.02}
    config.write_text(yaml.safe_dump(data))
    jobs = _jobs(_snakemake(root, wd, "-n", "--rerun-triggers", "params", "--configfile",
                            str(config)))
    assert {(r, c) for r, c in jobs if r in ("scene", "simulate")} == {
        (r, c) for r in ("scene", "simulate") for c in ("d0.206_H0.12", "d0.326_H0.12")}


def test_a_second_convergence_study_lives_beside_the_first(root, workdir):
    # config/convergence_fine.yaml's keys on the tiny config: its own directory (runs, logs,
    # benchmarks) and its own window, passed to the analysis of its runs only
    wd, config = workdir
    overlay = wd / "fine.yaml"
    overlay.write_text(yaml.safe_dump({"convergence": {
        "cases": ["d0.326_H0.12"], "dx": [0.02, 0.014], "end_time": 16.0,
        "window": [6.0, 16.0], "directory": "results/convergence_fine"}}))
    text = _snakemake(root, wd, "-n", "-p", "convergence", "--configfile", str(config),
                      str(overlay))
    jobs = Counter(rule for rule, _ in _jobs(text))
    assert jobs["convergence_simulate"] == 2 and jobs["convergence"] == 1, jobs
    outputs = set(re.findall(r"results/\S+", text))
    assert "results/convergence_fine/d0.326_H0.12/dx14mm/forces.nc" in outputs
    assert "results/logs/convergence_fine/simulate/d0.326_H0.12_dx14mm.log" in outputs
    assert not any(p.startswith("results/convergence/") for p in outputs)
