"""Smoke test: the whole workflow really runs (no dry run) on the tiny config
(tests/data/tiny_config.yaml: 2 cases, dx = 0.04 m, 5 s simulated, window 2.5-5 s) with the local
profile, as `make results` runs it.

One module-scoped run feeds every test here: the final targets exist and are well-formed,
forces.nc carries CF metadata, a second run does nothing, and changing one case's H reruns
exactly that case's scene/simulate/analyse plus the aggregates that show it (the dry-run job
list first, then a real rerun that must execute the same jobs). Measured on a 2-core machine
with a warm Numba cache (.numba_cache; the solver tests before this one fill it): first run
114 s (29 jobs, of which the 20 figure jobs take about half), rerun 57 s (13 jobs), 175 s in
all and 175 CPU-seconds; 7.7 min when other work kept the machine at load 8.
"""
from __future__ import annotations

import json
import math
from collections import Counter

import netCDF4
import pandas as pd
import pytest
import yaml

import smk

CHANGED_CASE = "d0.206_H0.12"
NEW_H = 0.10


@pytest.fixture(scope="module")
def smoke(tmp_path_factory):
    workdir, config = smk.new_workdir(tmp_path_factory.mktemp("smoke"))
    run = smk.snakemake(workdir, "--profile", smk.ROOT / "workflow" / "profiles" / "local",
                        "--cores", "2", "--configfile", config)
    print(f"\nsmoke: first run {run.seconds:.0f} s ({len(smk.jobs(run.output))} jobs)")
    return {"workdir": workdir, "config": config, "first": run}


def _run(smoke, *args, **kw):
    return smk.snakemake(smoke["workdir"], "--profile",
                         smk.ROOT / "workflow" / "profiles" / "local", "--cores", "2",
                         "--configfile", smoke["config"], *args, **kw)


def test_first_run_executes_every_job(smoke):
    config = smk.load_config(smoke["config"])
    case_ids = {c["id"] for c in config["cases"]}
    ran = smk.jobs(smoke["first"].output)
    counts = Counter(rule for rule, _ in ran)
    for rule in ("scene", "simulate", "analyse"):
        assert {c for r, c in ran if r == rule} == case_ids, (rule, ran)
        assert counts[rule] == len(case_ids)
    assert counts["case_table"] == counts["tables"] == counts["all"] == 1
    assert counts["cost_timing"] == counts["cost"] == 1
    assert {r for r in counts if r.startswith("figure_")} == smk.figure_rules()
    assert "steps (100%) done" in smoke["first"].output


def test_final_targets_exist_and_are_well_formed(smoke):
    wd = smoke["workdir"]
    config = smk.load_config(smoke["config"])
    expected = smk.expected_final_outputs(config)
    empty = [f for f in expected if not (wd / f).is_file() or (wd / f).stat().st_size == 0]
    assert not empty, f"missing or empty: {empty}"
    for f in expected:
        head = (wd / f).read_bytes()[:8]
        if f.endswith(".png"):
            assert head.startswith(b"\x89PNG\r\n\x1a\n"), f
        elif f.endswith(".pdf"):
            assert head.startswith(b"%PDF-"), f
    # the case table and the tables of both series have a row per case of the series
    cases = pd.read_csv(wd / "results/study/cases.csv")
    assert sorted(cases["case"]) == sorted(c["id"] for c in config["cases"])
    for stem, series in (("table1_force_maxima_depth", "depth"),
                         ("table3_force_maxima_height", "height")):
        table = pd.read_csv(wd / f"results/tables/{stem}.csv")
        want = {c["id"] for c in config["cases"] if series in c.get("series", [])}
        assert set(table["case"]) == want, stem
        # values where waves were found, none where not (see the next test)
        found = table["n_waves"] > 0
        assert table.loc[found, "ours_mean_N"].notna().all(), stem
        assert (table.loc[found, "ours_mean_N"] > 0).all(), stem
        assert table.loc[~found, "ours_mean_N"].isna().all(), stem
        assert set(table.loc[found, "case"]) >= {"d0.326_H0.12"}, stem
        assert (table["dx_m"] == config["resolution"]["dx"]).all()


def test_case_summaries_match_the_config(smoke):
    wd = smoke["workdir"]
    config = smk.load_config(smoke["config"])
    for case in config["cases"]:
        s = json.loads((wd / f"results/cases/{case['id']}/summary.json").read_text())
        assert s["case"]["id"] == case["id"]
        assert s["case"]["d_m"] == pytest.approx(case["d"])
        assert s["case"]["H_m"] == pytest.approx(case["H"])
        assert s["analysis"]["window_s"] == pytest.approx(config["analysis"]["window"])
        assert s["run"]["dx_m"] == pytest.approx(config["resolution"]["dx"])
        assert s["hydrostatic_force_N"] > 0
        per_wave = pd.read_csv(wd / f"results/cases/{case['id']}/per_wave.csv")
        assert len(per_wave) >= 1
        if case["d"] > 0.3:
            # a wave found in the window. (No physics here: at dx = 0.04 m = H/3 the wave is
            # damped to about 0.02 m at the toe; the first one reaches the wall at about 3.5 s,
            # where the force peaks at 120-145 N/m against 103 N/m still water.)
            fmax = s["maxima"]["raw"]["total"]["fmax"]
            assert fmax["n_waves"] >= 1
            assert math.isfinite(fmax["max_N"]) and fmax["max_N"] > 0
        else:
            # d = 0.206 m: 25 mm of water over the berm, less than one particle at dx = 0.04 m;
            # no water reaches the wall (measured: the force is 0 throughout, to 5 s), so no
            # wave, and the summary says so instead of failing
            assert "fmax" not in s["maxima"]["raw"]["total"]
            raw = per_wave[per_wave.signal == "raw"]
            assert (raw["n_maxima"] == 0).all() and (raw["F_max"] == 0).all()
            # the low-passed zero signal may carry the filter's round-off (1e-9 N/m seen with
            # the window to 5 s), which the peak finder can take for a maximum
            assert (per_wave["F_max"].abs() < 1e-6).all()


def test_cost_projection_counts_the_finer_lattice_and_times_it(smoke):
    # each case projected from its run at 0.04 m to the config's 0.02 m: the particles counted
    # at 0.02 m are about 4x the run's (N ~ dx^-2, the generator's own lattice), the steps 2x
    # (dt ~ dx), and the hours follow from the timing the workflow measured at 0.02 m
    wd = smoke["workdir"]
    config = smk.load_config(smoke["config"])
    table = pd.read_csv(wd / "results/tables/table_cost.csv")
    timing = json.loads((wd / "results/cost/timing.json").read_text())
    assert sorted(table["case"]) == sorted(c["id"] for c in config["cases"])
    ratio = table["n_fluid"] / table["run_n_fluid"]
    assert ((ratio > 3.4) & (ratio < 4.6)).all(), ratio.tolist()
    steps = table["steps"] / (table["run_steps"] * config["cost"]["end_time"]
                              / config["resolution"]["end_time"])
    assert steps.to_numpy() == pytest.approx(2.0)
    ns = timing["ns_per_particle_step"]
    assert set(ns) == {"1", "2"} and all(v > 0 for v in ns.values())
    hours = table["particle_steps"] * ns["1"] * 1e-9 / 3600
    assert table["hours_1_threads"].to_numpy() == pytest.approx(hours.to_numpy())
    assert timing["runs"][0]["n_fluid"] > 0 and timing["dx_m"] == config["cost"]["dx"]
    assert "the paper's matrix" in (wd / "results/tables/table_cost.md").read_text()


def test_forces_nc_has_units_and_long_names(smoke):
    wd = smoke["workdir"]
    config = smk.load_config(smoke["config"])
    end = config["resolution"]["end_time"]
    for case in config["cases"]:
        with netCDF4.Dataset(wd / f"results/cases/{case['id']}/forces.nc") as nc:
            assert nc.getncattr("Conventions").startswith("CF-")
            assert nc.getncattr("case") == case["id"]
            assert nc.getncattr("dx_m") == pytest.approx(config["resolution"]["dx"])
            missing = [name for name, var in nc.variables.items()
                       if not {"units", "long_name"} <= set(var.ncattrs())]
            assert not missing, f"{case['id']}: variables without units/long_name: {missing}"
            assert nc["time"].units == "s"
            assert nc["wall_force"].units == "N m-1"
            t = nc["time"][:]
            assert t[0] == pytest.approx(0.0) and t[-1] == pytest.approx(end, abs=2e-3)
            force = nc["wall_force"][:]
            assert all(math.isfinite(v) for v in force.ravel()), case["id"]
            assert int(nc["escaped_particles"][-1]) == 0, f"{case['id']}: particles escaped"


def test_second_run_is_a_no_op(smoke):
    wd = smoke["workdir"]
    files = smk.expected_final_outputs(smk.load_config(smoke["config"]))
    before = smk.output_state(wd, files)
    run = _run(smoke)
    assert "Nothing to be done" in run.output, run.output[-3000:]
    assert smk.jobs(run.output) == []
    assert smk.output_state(wd, files) == before


def test_changing_one_case_reruns_only_that_case_and_aggregates(smoke):
    """Last in this module on purpose: it changes the config (the earlier tests read it)."""
    wd, config_path = smoke["workdir"], smoke["config"]
    data = smk.load_config(config_path)
    other = [c["id"] for c in data["cases"] if c["id"] != CHANGED_CASE]
    for case in data["cases"]:
        if case["id"] == CHANGED_CASE:
            case["H"] = NEW_H
    config_path.write_text(yaml.safe_dump(data, sort_keys=False))

    expected_per_case = {(rule, CHANGED_CASE) for rule in ("scene", "simulate", "analyse")}
    expected_rules = ({"scene", "simulate", "analyse", "case_table", "tables", "all", "cost"}
                      | smk.figures_showing(data, CHANGED_CASE))
    planned = smk.jobs(_run(smoke, "-n").output)
    assert {(r, c) for r, c in planned if c is not None} == expected_per_case
    assert {r for r, _ in planned} == expected_rules
    assert len(planned) == len(expected_rules)  # one job each

    files = smk.expected_final_outputs(data)
    untouched = [f for f in files if any(f"/{c}/" in f for c in other)]
    before = smk.output_state(wd, untouched)
    run = _run(smoke)
    print(f"\nsmoke: rerun after changing H of {CHANGED_CASE}: {run.seconds:.0f} s")
    assert sorted(smk.jobs(run.output), key=str) == sorted(planned, key=str)
    assert smk.output_state(wd, untouched) == before  # the other case was not rerun
    summary = json.loads((wd / f"results/cases/{CHANGED_CASE}/summary.json").read_text())
    assert summary["case"]["H_m"] == pytest.approx(NEW_H)
    scene = yaml.safe_load((wd / f"results/cases/{CHANGED_CASE}/scene.yaml").read_text())
    assert scene["paddle"]["wave"]["height"] == pytest.approx(NEW_H)
    table = pd.read_csv(wd / "results/tables/table1_force_maxima_depth.csv")
    assert set(table.loc[table["case"] == CHANGED_CASE, "H_m"]) == {NEW_H}
    assert "Nothing to be done" in _run(smoke, "-n").output
