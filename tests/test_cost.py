"""Cost model (sphflume.analysis.cost): the projection's arithmetic, the particle counts at the
paper's spacing against the paper's, and the config's cost block."""
import pytest

from sphflume.analysis.cost import (PAPER_PARTICLE_RANGE, amdahl_speedup, cost_markdown,
                                    matrix_totals, projected_steps, projection_table,
                                    serial_fraction, speedup_range, study_runs)
from sphflume.study import ConfigError, load_config, validate_config


def test_steps_scale_with_the_spacing_and_the_time():
    # dt ~ dx: half the spacing, twice the steps; twice the time, twice the steps
    base = projected_steps(10.0, 2e-4, 0.02, 0.02)
    assert base == pytest.approx(5e4)
    assert projected_steps(10.0, 2e-4, 0.02, 0.01) == pytest.approx(2 * base)
    assert projected_steps(20.0, 2e-4, 0.02, 0.02) == pytest.approx(2 * base)
    with pytest.raises(ValueError, match="> 0"):
        projected_steps(10.0, 0.0, 0.02, 0.01)


def test_amdahl_reproduces_the_measured_speedup_and_bounds_more_cores():
    s = serial_fraction(1.76, 2)
    assert amdahl_speedup(2, s) == pytest.approx(1.76)
    low, high = speedup_range(2, 1.76, 2)
    assert low == pytest.approx(1.76) and high == pytest.approx(1.76)
    low, high = speedup_range(16, 1.76, 2)
    assert 1.76 < low < high == pytest.approx(16 * 0.88)
    assert serial_fraction(2.0, 2) == 0.0  # perfect scaling: no serial part


def _runs():
    return [{"case": "a", "d_m": 0.3, "H_m": 0.1, "dx_m": 0.02, "n_fluid": 3000, "steps": 50000,
             "end_time_s": 10.0, "wall_seconds": 150.0, "n_fluid_target": 75000},
            {"case": "b", "d_m": 0.2, "H_m": 0.1, "dx_m": 0.02, "n_fluid": 2000, "steps": 40000,
             "end_time_s": 10.0, "wall_seconds": 80.0, "n_fluid_target": 50000}]


def test_projection_hours_are_particle_steps_times_the_measured_cost():
    timing = {"ns_per_particle_step": {"1": 800.0, "2": 500.0}}
    table = projection_table(_runs(), timing, 0.004, 40.0, [16])
    a = table.iloc[0]
    steps = 40.0 / (10.0 / 50000 * 0.004 / 0.02)  # 1e6
    assert a.steps == pytest.approx(steps)
    assert a.particle_steps == pytest.approx(steps * 75000)
    assert a.hours_1_threads == pytest.approx(steps * 75000 * 800e-9 / 3600)
    assert a.hours_2_threads == pytest.approx(a.hours_1_threads * 500 / 800)
    assert a.hours_16_cores_efficiency_held < a.hours_16_cores_amdahl < a.hours_2_threads
    totals = matrix_totals(table, [16])
    assert totals["sequential_hours_1_threads"] == pytest.approx(table.hours_1_threads.sum())
    assert totals["cluster_16_cores_per_case_hours_max"] == pytest.approx(
        table.hours_16_cores_amdahl.max())
    text = cost_markdown(table, totals, timing, [16])
    assert "| a | 0.3 | 0.1 | 75,000 |" in text and "serial fraction" in text
    assert "upper bound" not in text
    # a thread count timed by its longer runs' whole cost (timing.measure's whole_run): said so
    timing.update(whole_run={"2": True},
                  runs=[{"threads": 2, "length": "T", "n_fluid": 9000, "steps": 40},
                        {"threads": 2, "length": "2T", "n_fluid": 9000, "steps": 80}])
    text = cost_markdown(table, totals, timing, [16])
    assert ("2 threads: 500 ns per particle-step (9,000 fluid particles; **an upper bound**: no "
            "difference of the runs of 40 and 80 steps was > 0") in text
    with pytest.raises(ValueError, match="one-thread"):
        projection_table(_runs(), {"ns_per_particle_step": {"2": 500.0}}, 0.004, 40.0, [16])


def test_particle_counts_at_the_papers_spacing_match_the_papers_range(root):
    # the study's geometry at dx = 3.97 mm: the paper's matrix had 47,692 (d = 0.186 m) to
    # 91,742 (d = 0.346 m) particles; ours count fluid particles only
    config = load_config(root / "config" / "config.yaml")
    summaries = [{"case": {"id": f"d{d}", "d_m": d, "H_m": 0.12},
                  "run": {"dx_m": 0.025, "n_fluid": 1, "steps": 1, "wall_seconds": 1.0}}
                 for d in (0.186, 0.346)]
    low, high = (r["n_fluid_target"] for r in study_runs(summaries, config, 0.00397))
    assert low == pytest.approx(PAPER_PARTICLE_RANGE[0], rel=0.05)
    assert high == pytest.approx(PAPER_PARTICLE_RANGE[1], rel=0.05)
    with pytest.raises(ValueError, match="lacks steps"):
        study_runs([{"case": {"id": "x", "d_m": 0.3, "H_m": 0.1},
                     "run": {"dx_m": 0.02, "n_fluid": 1, "wall_seconds": 1.0}}], config, 0.004)


def test_config_cost_block_is_checked(root):
    config = load_config(root / "config" / "config.yaml")
    config["cost"]["threads"] = [2, 4]
    with pytest.raises(ConfigError, match=r"cost\.threads"):
        validate_config(config)
    config = load_config(root / "config" / "config.yaml")
    config["cost"]["case"]["d"] = 0.1  # below the mound: a dry toe
    with pytest.raises(ConfigError, match=r"cost\.case\.d"):
        validate_config(config)


def test_timing_takes_the_difference_of_two_run_lengths_and_the_median_of_passes(monkeypatch):
    # the arithmetic on a machine without noise: each run costs a fixed start-up plus a
    # marginal cost per particle-step; the difference of the runs to T and 2T recovers it
    import dataclasses
    from pathlib import Path

    from sphflume.flume import timing as timing_module
    from sphflume.scene.breakwater import composite_breakwater

    def scene(dx, end):
        s = composite_breakwater(d=0.326, H=0.12, T=1.3, dx=dx, end_time=end, warn=False)
        return dataclasses.replace(s, physics=dataclasses.replace(s.physics, settle_time=0.0))

    marginal = {1: [800e-9, 1000e-9, 900e-9], 2: [500e-9, -1.0, 450e-9]}  # s per particle-step
    calls = []

    def fake_run(path, output, threads):
        import yaml
        end = yaml.safe_load(Path(path).read_text())["run"]["end_time"]
        calls.append((threads, end))
        if end < 0.004:  # the compile run
            return {"threads": threads, "n_fluid": 10, "steps": 1, "loop_seconds": 0.0}
        n, steps = 1000, int(round(end / 1e-4))
        k = sum(1 for t, e in calls if t == threads and e == 0.005) - 1  # this pass
        cost = marginal[threads][k]
        slope = cost if cost > 0 else -1e-6  # a pass whose difference is not > 0
        loop = 2.0 + slope * n * steps  # start and end, then the steps
        return {"threads": threads, "n_fluid": n, "steps": steps, "simulated_s": end,
                "setup_seconds": 0.1, "loop_seconds": loop, "solver_seconds": loop,
                "ns_per_particle_step": 1e9 * loop / (n * steps), "pairs": 1.0, "stages": 1}

    monkeypatch.setattr(timing_module, "time_run", fake_run)
    lines = []
    result = timing_module.measure(scene(0.04, 0.005), scene(0.05, 0.001), [1, 2], repeats=3,
                                   log=lines.append)
    assert [(t, e) for t, e in calls[1:7]] == [(1, 0.005), (1, 0.01), (2, 0.005), (2, 0.01)] \
        + [(1, 0.005), (1, 0.01)]  # T and 2T per count, the counts alternating
    ns = result["ns_per_particle_step"]
    assert ns["1"] == pytest.approx(900.0)  # the median of 800, 1000, 900: the fixed 2 s cancel
    assert ns["2"] == pytest.approx(475.0)  # the non-positive pass dropped: 500, 450
    assert result["ns_per_particle_step_range"]["1"] == pytest.approx([800.0, 1000.0])
    assert any("dropped" in line for line in lines)
    assert result["whole_run"] == {}
    # every pass of a count not > 0 (a loaded machine): the 2T runs' whole cost instead, an
    # upper bound (start and end included: (2 s - 0.1 s) over 1000 particles x 100 steps)
    marginal[2] = [-1.0, -1.0, -1.0]
    calls.clear()
    lines.clear()
    result = timing_module.measure(scene(0.04, 0.005), scene(0.05, 0.001), [1, 2], repeats=3,
                                   log=lines.append)
    assert result["ns_per_particle_step"]["2"] == pytest.approx(1e9 * 1.9 / (1000 * 100))
    assert result["ns_per_particle_step"]["1"] == pytest.approx(900.0)
    assert result["whole_run"] == {"2": True}
    assert any("upper bound" in line for line in lines)
    with pytest.raises(ValueError, match="repeats"):
        timing_module.measure(scene(0.04, 0.005), scene(0.05, 0.001), [1], repeats=0)


def test_timing_runs_the_scene_for_real():
    # one pass on the coarse breakwater, long enough that the difference is well above the
    # machine's noise: every field there, the alternation, the longer run twice as long
    import dataclasses

    from sphflume.flume.timing import measure
    from sphflume.scene.breakwater import composite_breakwater

    def scene(dx, end):
        s = composite_breakwater(d=0.326, H=0.12, T=1.3, dx=dx, end_time=end, warn=False)
        return dataclasses.replace(s, physics=dataclasses.replace(s.physics, settle_time=0.0))

    result = measure(scene(0.04, 0.05), scene(0.05, 0.005), [1], repeats=1, log=lambda m: None)
    short, long_ = result["runs"]
    assert (short["length"], long_["length"]) == ("T", "2T")
    assert short["simulated_s"] == pytest.approx(0.05) and long_["simulated_s"] == pytest.approx(0.1)
    assert long_["steps"] > 1.5 * short["steps"] and short["n_fluid"] == long_["n_fluid"]
    assert short["pairs"] > short["n_fluid"] and result["ns_per_particle_step"]["1"] > 0
