"""The workflow through a real SLURM: a private one-node cluster on localhost
(tests/workflow/slurm_localhost.sh: munged, slurmctld, slurmd in a temporary directory), the
repository's SLURM profile (workflow/profiles/slurm, snakemake-executor-plugin-slurm), the tiny
config. Checks the outputs and that every non-local job went through SLURM: a SLURM job id
per job in Snakemake's output, a completed job with exit status 0 in slurmctld's log and the
job's own log naming its rule. The daemons are stopped by PID at the end.

Skipped, with the reason, where SLURM cannot run (slurm-wlm/munge not installed; neither root
nor password-less sudo). With SPHFLUME_REQUIRE_SLURM=1 (set by .ci/run) it fails instead.

Targets: cases.csv, the tables (scene, simulate, analyse of both cases) and two figures (one
from a case's forces, one from its particle snapshots): every rule kind of the workflow, in
10 SLURM jobs: 140 s on a 2-core machine (start, run, stop), 4.7-7.7 min when other work kept
it at load 8-12. SPHFLUME_SLURM_TARGETS=all runs every target (29 jobs, 312 s).
"""
from __future__ import annotations

import os
import re
import shutil
import socket
import subprocess
import tempfile
from pathlib import Path

import pytest

import smk

SCRIPT = Path(__file__).with_name("slurm_localhost.sh")
CANNOT_RUN = 77  # slurm_localhost.sh: SLURM cannot run on this machine
TARGETS = ["results/study/cases.csv", "results/tables/table1_force_maxima_depth.csv",
           "results/figures/fig02_force_series_d0.206.png",
           "results/figures/fig09_snapshots_d0.326.png"]
# Without accounting (no slurmdbd) `sacct` reports nothing: poll with squeue (the plugin
# honours it when MinJobAge >= 3 x the initial delay; the cluster has MinJobAge = 300 s).
NO_ACCOUNTING_FLAGS = ["--slurm-status-command", "squeue",
                       "--slurm-init-seconds-before-status-checks", "5"]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _as_root() -> list[str] | None:
    """Prefix that runs the helper as root: [] when root, sudo -n when that works."""
    if os.geteuid() == 0:
        return []
    if shutil.which("sudo") and subprocess.run(["sudo", "-n", "true"],
                                               capture_output=True).returncode == 0:
        return ["sudo", "-n"]
    return None


def _cannot(reason: str):
    if os.environ.get("SPHFLUME_REQUIRE_SLURM") == "1":
        pytest.fail(f"SPHFLUME_REQUIRE_SLURM=1 but {reason}")
    pytest.skip(reason)


@pytest.fixture(scope="module")
def cluster():
    prefix = _as_root()
    if prefix is None:
        _cannot("SLURM test: not root and no password-less sudo (slurmd must run as root)")
    # outside pytest's tmp_path: munged wants every directory above its socket searchable
    state = Path(tempfile.mkdtemp(prefix="sphflume-slurm-"))
    ports = {"SLURMCTLD_PORT": str(_free_port()), "SLURMD_PORT": str(_free_port())}
    env_args = [f"{k}={v}" for k, v in ports.items()]
    pids = {}
    try:
        # the helper gives up after 30 s and stops what it started
        start = subprocess.run([*prefix, "env", *env_args, "bash", str(SCRIPT), "start",
                                str(state)], capture_output=True, text=True, timeout=180)
        if start.returncode == CANNOT_RUN:
            _cannot("SLURM test: " + start.stderr.strip().splitlines()[-1])
        assert start.returncode == 0, f"SLURM did not start:\n{start.stdout}\n{start.stderr}"
        pids = {p.stem: int(p.read_text()) for p in (state / "pid").glob("*.pid")}
        assert set(pids) == {"munged", "slurmctld", "slurmd"}, pids
        yield {"dir": state, "conf": state / "slurm.conf", "bin": state / "bin"}
    finally:
        stop = subprocess.run([*prefix, "bash", str(SCRIPT), "stop", str(state)],
                              capture_output=True, text=True, timeout=120)
        alive = [name for name, pid in pids.items() if _alive(pid)]
        logs = {p.name: p.read_text(errors="replace")[-3000:]
                for p in (state / "log").glob("*.log")} if alive else {}
        subprocess.run([*prefix, "rm", "-rf", str(state)], timeout=60)
        assert stop.returncode == 0, stop.stderr
        assert not alive, f"daemons still running after stop: {alive}; logs: {logs}"


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # exists, owned by root (sudo case)
        return True
    return True


def test_workflow_runs_through_slurm(cluster, tmp_path):
    workdir, config = smk.new_workdir(tmp_path / "wf")
    env = smk.workflow_env({"SLURM_CONF": str(cluster["conf"])})
    env["PATH"] = os.pathsep.join([str(cluster["bin"]), env["PATH"]])
    every = os.environ.get("SPHFLUME_SLURM_TARGETS") == "all"
    targets = [] if every else TARGETS
    run = smk.snakemake(workdir, "--profile", smk.ROOT / "workflow" / "profiles" / "slurm",
                        "--configfile", config, *NO_ACCOUNTING_FLAGS,
                        "--slurm-keep-successful-logs", *targets, env=env, timeout=900)
    print(f"\nslurm: {run.seconds:.0f} s")

    # outputs
    cfg = smk.load_config(config)
    if every:
        wanted = smk.expected_final_outputs(cfg)
    else:
        wanted = TARGETS + [f"results/cases/{c['id']}/{name}" for c in cfg["cases"]
                            for name in smk.CASE_OUTPUTS]
    empty = [f for f in wanted if not (workdir / f).is_file() or (workdir / f).stat().st_size == 0]
    assert not empty, f"missing or empty: {empty}"

    # every job but the target rule went to SLURM, and SLURM ran it to exit status 0
    ran = smk.jobs(run.output)
    remote = [(r, c) for r, c in ran if r != "all"]
    rules = {r for r, _ in remote}
    assert {"scene", "simulate", "analyse", "case_table", "tables"} <= rules, rules
    assert any(r.startswith("figure_") for r in rules)
    submitted = re.findall(r"has been submitted with SLURM jobid (\d+)", run.output)
    assert len(submitted) == len(set(submitted)) == len(remote), (submitted, remote)
    assert "Provided remote nodes" in run.output  # the slurm executor, not local

    ctld = (cluster["dir"] / "log" / "slurmctld.log").read_text(errors="replace")
    done = set(re.findall(r"_job_complete: JobId=(\d+) WEXITSTATUS 0", ctld))
    assert set(submitted) <= done, f"not completed with status 0: {set(submitted) - done}"

    logs = {p.stem: p for p in (workdir / ".snakemake" / "slurm_logs").rglob("*.log")}
    assert set(submitted) <= set(logs), f"no SLURM log for {set(submitted) - set(logs)}"
    job_rules = sorted(re.search(r"(?m)^rule (\S+):", logs[j].read_text()).group(1)
                       for j in submitted)
    assert job_rules == sorted(r for r, _ in remote)
