"""Helpers for the real workflow runs of tests/workflow/: run Snakemake on the tiny config
in a scratch directory, read the jobs it ran (or would run) and the outputs it declares."""
from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import yaml

from sphflume.analysis.tables import TABLES
from sphflume.plots.plan import FIGURES, figure_plan
from sphflume.study import cases_from_config

ROOT = Path(__file__).resolve().parents[2]
TINY_CONFIG = ROOT / "tests" / "data" / "tiny_config.yaml"
#: files each case directory must hold after analyse (rules simulate and analyse)
CASE_OUTPUTS = ("scene.yaml", "forces.nc", "snapshots.nc", "per_wave.csv", "summary.json",
                "summary.csv")


@dataclass
class Run:
    cmd: list[str]
    returncode: int
    output: str          # stdout and stderr, interleaved
    seconds: float


def workflow_env(extra: dict | None = None) -> dict:
    """The environment of a workflow run: the rules call the `sphflume` command, so the bin
    directory of the Python running the tests goes first on PATH (as `make` does)."""
    env = dict(os.environ)
    env["PATH"] = os.pathsep.join([str(Path(sys.executable).parent), env.get("PATH", "")])
    env.setdefault("NUMBA_CACHE_DIR", str(ROOT / ".numba_cache"))
    env.update(extra or {})
    return env


def snakemake(workdir: Path, *args, env: dict | None = None, timeout: float = 600,
              check: bool = True) -> Run:
    """`snakemake -s Snakefile -d workdir ARGS` (the Snakefile of this checkout)."""
    cmd = [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "-d", str(workdir),
           *map(str, args)]
    t0 = time.perf_counter()
    # own process group, so that a run past the timeout is stopped with the jobs it started
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            env=env or workflow_env(), start_new_session=True)
    try:
        text, _ = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            text, _ = proc.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            text, _ = proc.communicate()
        raise AssertionError(f"{' '.join(cmd)} ran past {timeout} s and was stopped; "
                             f"last output:\n{text[-8000:]}") from None
    run = Run(cmd, proc.returncode, text, time.perf_counter() - t0)
    if check and run.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} failed (exit {run.returncode}):\n"
                             f"{run.output[-12000:]}")
    return run


def jobs(text: str) -> list[tuple[str, str | None]]:
    """(rule, case wildcard or None) for every job a run executed or a dry run lists."""
    found = []
    for block in re.split(r"\n(?=(?:local)?rule \S+:)", text):
        m = re.match(r"(?:local)?rule (\S+):", block.strip())
        if not m:
            continue
        w = re.search(r"wildcards: case=(\S+)", block)
        found.append((m.group(1), w.group(1) if w else None))
    return found


def load_config(path: Path) -> dict:
    return yaml.safe_load(Path(path).read_text())


def expected_final_outputs(config: dict) -> list[str]:
    """What `rule all` must leave, from the package's own lists (tables, figures) and the
    config's cases, independently of the Snakefile."""
    case_ids = sorted(c.id for c in cases_from_config(config))
    files = ["results/study/cases.csv"]
    files += [f"results/cases/{c}/{name}" for c in case_ids for name in CASE_OUTPUTS]
    files += [f"results/tables/{stem}.{ext}" for stem in TABLES for ext in ("csv", "md")]
    files += [f"results/figures/{spec.id}.{ext}" for spec in FIGURES for ext in ("png", "pdf")]
    files += ["results/cost/timing.json", "results/tables/table_cost.csv",
              "results/tables/table_cost.md", "results/figures/cost_projection.png",
              "results/figures/cost_projection.pdf"]
    return files


def figure_rules() -> set[str]:
    """Rule names of every figure (one rule per entry of sphflume.plots.plan.FIGURES)."""
    return {f"figure_{spec.id.split('_')[0]}" for spec in FIGURES}


def figures_showing(config: dict, case_id: str) -> set[str]:
    """Rule names of the figures whose plan includes ``case_id`` (sphflume.plots.plan)."""
    plan = figure_plan(cases_from_config(config))
    return {f"figure_{fid.split('_')[0]}" for fid, entry in plan.items()
            if case_id in entry["cases"]}


def new_workdir(path: Path) -> tuple[Path, Path]:
    """A scratch working directory with a copy of the tiny config; returns (dir, config)."""
    path.mkdir(parents=True, exist_ok=True)
    config = path / "config.yaml"
    shutil.copyfile(TINY_CONFIG, config)
    return path, config


def output_state(workdir: Path, files) -> dict[str, tuple[int, int]]:
    """(mtime_ns, size) of each file, to tell which outputs a run rewrote."""
    out = {}
    for rel in files:
        st = (workdir / rel).stat()
        out[rel] = (st.st_mtime_ns, st.st_size)
    return out
