"""validation/still_tank_spread.py's table, on synthetic run records."""
import json

import pytest


@pytest.fixture(scope="module")
def script(validation_script):
    return validation_script("still_tank_spread")


def test_the_medians_and_the_counts_within_the_targets(script, tmp_path):
    errors = (0.010, 0.020, 0.025, 0.031, 0.040, 0.060)   # median 0.028, 3 within 3 %
    speeds = (0.010, 0.012, 0.019, 0.021, 0.030, 0.005)   # ratios; 4 under 2 %
    for k, ((width, run_time), e, s) in enumerate(zip(script.SETUPS, errors, speeds)):
        (tmp_path / f"r{k}.json").write_text(json.dumps({
            "model": "m", "width_m": width, "run_time_s": run_time, "max_pressure_error": e,
            "max_pressure_error_plain": 2 * e, "max_speed_m_per_s": s * 1.98,
            "speed_ratio": s, "zero_pressure_level_m": 0.393, "escaped": 0,
            "crossed_walls": 0}))
    df = script.tabulate(tmp_path)
    assert len(df) == 6 and int(df.pressure_ok.sum()) == 3 and int(df.speed_ok.sum()) == 4
    summary = (tmp_path / "still_tank_spread.md").read_text().splitlines()[-1]
    assert "2.8 % (1.0–6.0)" in summary and "| 3 of 6 |" in summary and "4 of 6" in summary
    assert summary.endswith("| 3 of 6 |")  # both: the first three set-ups
    script.plot(df, tmp_path)
    assert (tmp_path / "still_tank_spread.png").stat().st_size > 10_000


def test_no_runs_names_the_folder(script, tmp_path):
    with pytest.raises(SystemExit, match="no runs under"):
        script.tabulate(tmp_path)
