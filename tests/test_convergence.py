"""Convergence table (issue #7): errors against the finest run and the paper, observed order,
and the config checks of the `convergence` block."""
import copy
import math

import numpy as np
import pytest
import yaml

from sphflume.analysis.convergence import convergence_table, observed_order
from sphflume.study import ConfigError, validate_config


def summary(case, d, H, dx, first, second=None, fmax=None, incident=None, wall=10.0):
    low = {"first": {"mean_N": first}, "fmax": {"max_N": fmax}}
    if second is not None:
        low["second"] = {"mean_N": second}
    return {"case": {"id": case, "d_m": d, "H_m": H},
            "maxima": {"lowpass": {"total": low},
                       "raw": {"total": {"fmax": {"max_N": None if fmax is None else 2 * fmax}}}},
            "reflection": {"incident_height_m": incident},
            "run": {"dx_m": dx, "n_fluid": int(1 / dx**2), "steps": int(10 / dx), "threads": 1,
                    "wall_seconds": wall / dx**3 * 1e-4, "ns_per_interaction": 30.0}}


def test_second_order_data_give_order_two_and_exact_relative_errors():
    dxs = [0.04, 0.03, 0.02, 0.01]
    exact = 400.0
    runs = [summary("d0.326_H0.14", 0.326, 0.14, dx, exact + 5e4 * dx**2,
                    incident=0.14 * (1 - 2 * dx)) for dx in dxs]
    table = convergence_table(runs)
    first = table[table.quantity == "first_mean"].set_index("dx_m")
    finest = exact + 5e4 * 0.01**2
    for dx in dxs:
        assert first.loc[dx, "error_vs_finest"] == pytest.approx(
            (exact + 5e4 * dx**2) / finest - 1, rel=1e-12)
    # error against the finest run is C (dx^2 - dx_f^2): not a pure power, but close to 2
    assert 1.8 < first.observed_order.iloc[0] < 2.6
    # the paper's Table 3 mean first maximum for d = 0.326 m, H = 0.14 m is 456.704 N/m
    assert first.loc[0.01, "error_vs_paper"] == pytest.approx(finest / 456.704 - 1, rel=1e-9)
    inc = table[table.quantity == "incident_height"].set_index("dx_m")
    assert inc.loc[0.04, "error_vs_paper"] == pytest.approx(-0.08, rel=1e-9)  # target H
    # the quasi-standing case has no second maximum here: NaN, not zero
    second = table[table.quantity == "second_mean"]
    assert second.value.isna().all() and second.error_vs_finest.isna().all()


def test_observed_order_is_nan_without_convergence():
    assert math.isnan(observed_order([0.03, 0.02, 0.01], [1.0, 3.0, 2.0]))  # error does not shrink
    assert math.isnan(observed_order([0.02, 0.01], [1.0, 2.0]))  # too few runs
    # errors 0.5, 0.05, 0.2 against the finest: a fit would give p > 0, but they go up at the
    # third refinement (the fine study's impact case looked like this: noise, no order)
    assert math.isnan(observed_order([0.02, 0.014, 0.01, 0.007], [1.5, 1.05, 1.2, 1.0]))
    assert observed_order([0.04, 0.02, 0.01], [1 + 0.04**1 - 0.01, 1 + 0.02 - 0.01, 1.0]) \
        == pytest.approx(np.polyfit(np.log([0.04, 0.02]), np.log([0.03, 0.01]), 1)[0])


@pytest.fixture
def config(root):
    with open(root / "config" / "config.yaml") as fh:
        return yaml.safe_load(fh)


def test_config_convergence_block_is_checked(config):
    good = validate_config(copy.deepcopy(config))
    assert good["convergence"]["cases"] == ["d0.326_H0.14", "d0.326_H0.08", "d0.206_H0.12"]
    bad = copy.deepcopy(config)
    bad["convergence"] = {"cases": ["d0.3_H0.1"], "dx": [0.02, 0.02], "end_time": 5.0}
    with pytest.raises(ConfigError) as err:
        validate_config(bad)
    text = str(err.value)
    assert "convergence.cases[0]: 'd0.3_H0.1' is not a case id" in text
    assert "convergence.dx: [0.02, 0.02] repeats a value" in text
    assert "convergence.end_time: 5 s ends before the convergence runs' window [6" in text
    # a window of their own: checked against their end time (or the study's)
    bad["convergence"] = {"cases": [], "dx": [0.02], "end_time": 12.0, "window": [6.0, 16.0]}
    with pytest.raises(ConfigError, match=r"convergence.end_time: 12 s ends before the "
                       r"convergence runs' window \[6.0, 16.0\] \(allowed: end_time >= 16 s\)"):
        validate_config(copy.deepcopy(bad))
    bad["convergence"] = {"cases": [], "dx": [0.02], "window": [9.0, 7.0]}
    with pytest.raises(ConfigError, match=r"convergence.window: \[9.0, 7.0\] does not start"):
        validate_config(copy.deepcopy(bad))
    bad["convergence"] = {"cases": [], "dx": [0.02], "window": [6.0, 16.0], "end_time": 16.0}
    assert validate_config(bad)["convergence"]["directory"] == "results/convergence"


def test_speed_against_error_figure_is_drawn(tmp_path):
    import matplotlib.image as mpimg

    from sphflume.plots.convergence import speed_against_error

    runs = [summary(c, d, H, dx, 300 + 3e4 * dx**2, fmax=400 + 1e4 * dx, incident=H * (1 - dx))
            for c, d, H in (("d0.326_H0.14", 0.326, 0.14), ("d0.206_H0.12", 0.206, 0.12))
            for dx in (0.03, 0.02, 0.015)]
    png, pdf = speed_against_error(convergence_table(runs), tmp_path / "speed")
    assert png.stat().st_size > 10_000 and pdf.exists()
    image = mpimg.imread(png)
    assert image[..., :3].std() > 0.05  # not a blank canvas
