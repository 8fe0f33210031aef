"""Per-case analysis (sphflume.analysis.case) on synthetic forces.nc files with known maxima,
hydrostatic force and incident/reflected waves."""
import json

import numpy as np
import pytest
import xarray as xr

from sphflume.analysis import empirical, regimes
from sphflume.analysis.case import analyse_case, case_inputs_from_config, flatten, write_case_outputs
from sphflume.analysis.synthetic import write_synthetic_run
from sphflume.scene.breakwater import PAPER_GEOMETRY

T = 1.3
WINDOW = (4.0, 12.0)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    return write_synthetic_run(tmp_path_factory.mktemp("case"), d=0.326, H=0.12, period=T,
                               end_time=12.0, first=300.0, second=180.0, noise=2.0, Kr=0.4)


@pytest.fixture(scope="module")
def result(run):
    return analyse_case(run.forces, T, WINDOW, 10.0, geometry=PAPER_GEOMETRY, d=0.326, H=0.12,
                        case="d0.326_H0.12", series=("depth", "height"))


def test_detected_maxima_match_the_synthetic_ones(run, result):
    raw = result.per_wave[result.per_wave["signal"] == "raw"]
    assert len(raw) == 5  # whole waves in [4, 12] s at T = 1.3 s
    true = run.true_maxima
    for row in raw.itertuples():
        k = int(np.argmin(np.abs(true["t_first"] - row.t_first)))
        assert abs(true["t_first"][k] - row.t_first) < 0.005
        assert abs(true["t_second"][k] - row.t_second) < 0.02
        assert row.F_first == pytest.approx(true["F_first"][k], abs=10.0)   # noise 2 N/m
        assert row.F_second == pytest.approx(true["F_second"][k], abs=10.0)
        assert row.n_maxima == 2


def test_statistics_total_and_minus_hydrostatic(run, result):
    s = result.summary
    f_hs = run.hydrostatic_force
    assert s["hydrostatic_force_N"] == pytest.approx(f_hs)
    assert f_hs == pytest.approx(0.5 * 1000 * 9.81 * (0.326 - 0.181) ** 2)
    for signal in ("raw", "lowpass"):
        tot, dyn = (s["maxima"][signal][k] for k in ("total", "minus_hydrostatic"))
        for m in ("first", "second"):
            assert dyn[m]["mean_N"] == pytest.approx(tot[m]["mean_N"] - f_hs)
            assert dyn[m]["max_N"] == pytest.approx(tot[m]["max_N"] - f_hs)
            assert dyn[m]["std_N"] == pytest.approx(tot[m]["std_N"])
    raw = result.per_wave[result.per_wave["signal"] == "raw"]
    assert s["maxima"]["raw"]["total"]["first"]["mean_N"] == pytest.approx(raw["F_first"].mean())
    assert s["maxima"]["raw"]["total"]["fmax"]["max_N"] == pytest.approx(raw["F_first"].max())
    # the 10 Hz low-pass flattens the 16 ms wide impact peak, hardly the quasi-static one
    lp = s["maxima"]["lowpass"]["total"]
    assert lp["first"]["mean_N"] < 0.9 * s["maxima"]["raw"]["total"]["first"]["mean_N"]
    assert lp["second"]["mean_N"] == pytest.approx(
        s["maxima"]["raw"]["total"]["second"]["mean_N"], rel=0.05)


def test_empirical_regimes_reflection_and_run(result):
    s = result.summary
    kw = empirical.flume_goda_inputs(0.326, 0.12, T, PAPER_GEOMETRY)
    B_M = kw.pop("B_M")
    goda = empirical.goda(**kw).horizontal_force
    taka = empirical.takahashi(B_M=B_M, **kw).horizontal_force
    hs = empirical.hydrostatic_force(kw["h_prime"])
    assert s["empirical"]["goda"]["wave_force_N"] == pytest.approx(goda)
    assert s["empirical"]["takahashi"]["total_force_N"] == pytest.approx(taka + hs)
    cls = regimes.proverbs_for_flume(0.326, 0.12, T, PAPER_GEOMETRY)
    assert s["regime"]["map"] == cls.regime
    assert s["regime"]["signal_raw"] == "impact"   # first/second = 400/280 > 1.2
    r = s["reflection"]
    assert r["gauges"] == ["ref_1", "ref_2", "ref_3"]
    assert r["method"] == "mansard_funke_1980"
    assert r["incident_height_m"] == pytest.approx(0.12, rel=0.02)
    assert r["reflection_coefficient"] == pytest.approx(0.4, abs=0.02)
    run_info = s["run"]
    assert run_info["dx_m"] == 0.02 and run_info["n_particles"] == 4400
    assert run_info["wall_seconds"] == pytest.approx(123.4)
    assert s["case"]["series"] == ["depth", "height"]


def test_outputs_written(tmp_path, result):
    paths = write_case_outputs(result, tmp_path / "out")
    assert json.loads(paths["summary_json"].read_text())["case"]["id"] == "d0.326_H0.12"
    text = paths["summary_csv"].read_text()
    assert "maxima.raw.total.first.mean_N" in text
    assert "maxima.raw.total.first.mean_N" in flatten(result.summary)
    assert paths["per_wave"].read_text().startswith("case,signal,wave")


def test_single_maximum_case(tmp_path):
    r = write_synthetic_run(tmp_path, d=0.326, H=0.06, end_time=12.0, single=True)
    res = analyse_case(r.forces, T, WINDOW, 10.0, geometry=PAPER_GEOMETRY, d=0.326, H=0.06)
    raw = res.per_wave[res.per_wave["signal"] == "raw"]
    assert (raw["n_maxima"] == 1).all()
    assert set(res.summary["maxima"]["raw"]["total"]) == {"single", "fmax"}
    assert res.summary["regime"]["signal_raw"] in ("quasi_standing", "broken")


def test_jittered_time_axis_is_resampled(tmp_path, run):
    ds = xr.open_dataset(run.forces, decode_timedelta=False).load()
    jitter = np.random.default_rng(3).uniform(0, 3e-5, ds.sizes["time"])
    ds = ds.assign_coords(time=ds["time"].values + jitter)
    ds.attrs["sampling_rate_hz"] = 1000.0
    path = tmp_path / "forces.nc"
    ds.to_netcdf(path)
    res = analyse_case(path, T, WINDOW, 10.0, geometry=PAPER_GEOMETRY)
    assert any("resampled" in n for n in res.notes)
    assert res.summary["maxima"]["raw"]["total"]["first"]["n_waves"] == 5


def test_errors_name_the_field(tmp_path, run):
    with pytest.raises(ValueError, match="H = 0.1 m from the config differs"):
        analyse_case(run.forces, T, WINDOW, 10.0, geometry=PAPER_GEOMETRY, d=0.326, H=0.1)
    with pytest.raises(ValueError, match="analysis.window"):
        analyse_case(run.forces, T, (30.0, 40.0), 10.0, geometry=PAPER_GEOMETRY)
    ds = xr.open_dataset(run.forces, decode_timedelta=False).load()
    ds.attrs["complete"] = "false"
    path = tmp_path / "partial.nc"
    ds.to_netcdf(path)
    with pytest.raises(ValueError, match="complete"):
        analyse_case(path, T, WINDOW, 10.0, geometry=PAPER_GEOMETRY)
    assert analyse_case(path, T, WINDOW, 10.0, geometry=PAPER_GEOMETRY,
                        allow_incomplete=True).summary["run"]["complete"] is False
    with pytest.raises(FileNotFoundError):
        analyse_case(tmp_path / "nope.nc", T, WINDOW, 10.0, geometry=PAPER_GEOMETRY)


def test_cli_analyse(tmp_path, run, root):
    from sphflume.cli import main

    out = tmp_path / "cli"
    rc = main(["analyse", str(run.forces), "--config",
               str(root / "config" / "config.yaml"), "--case", "d0.326_H0.12", "-o", str(out),
               "--window", "4", "12"])
    assert rc == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["analysis"]["window_s"] == [4.0, 12.0]
    assert summary["analysis"]["lowpass_hz"] == 10.0
    assert (out / "per_wave.csv").stat().st_size > 0
    assert main(["analyse", str(run.forces), "--config", str(root / "config" / "config.yaml"),
                 "--case", "nope", "-o", str(out)]) == 2


def test_case_inputs_from_config(root):
    import yaml

    config = yaml.safe_load((root / "config" / "config.yaml").read_text())
    kw = case_inputs_from_config(config, "d0.326_H0.14")
    assert kw["d"] == 0.326 and kw["H"] == 0.14 and kw["series"] == ("height",)
    assert kw["window"] == tuple(config["analysis"]["window"]) and kw["period"] == 1.3


def test_mean_level_change_against_the_first_reading():
    """A gauge at rest reading 1 mm (its bias), then a wave on a level raised by 2 mm: the
    change is 2 mm whatever the bias; the gauge past the toe is left out of the offshore max."""
    from sphflume.analysis.case import _mean_levels

    t = np.arange(0.0, 10.0, 0.02)
    wave = 0.05 * np.sin(2 * np.pi * t / T) * (t > 1.0)
    eta = np.vstack([0.001 + wave + 0.002 * (t > 1.0),      # offshore, raised 2 mm
                     -0.003 + wave - 0.0005 * (t > 1.0),    # offshore, lowered 0.5 mm
                     wave + 0.010 * (t > 1.0)])             # on the structure: set-up 10 mm
    # 4 m of surface losing 0.004 m^2 of water from t = 1 s on: the level drops 1 mm
    volume = 1.3 - 0.004 * (t > 1.0) + 0.01 * wave
    ds = xr.Dataset({"gauge_elevation": (("gauge", "time"), eta),
                     "fluid_volume": (("time",), volume)},
                    coords={"time": t, "gauge": ["g_1L", "ref_1", "wall"],
                            "gauge_x": ("gauge", [2.0, 3.0, 4.0])},
                    attrs={"still_water_surface_length_m": 4.0})
    out = _mean_levels(ds, (3.0, 9.5), T, toe_x=3.62)
    assert out["change_m"] == pytest.approx([0.002, -0.0005, 0.010], abs=2e-5)
    assert out["max_abs_offshore_m"] == pytest.approx(0.002, abs=2e-5)
    assert out["volume_change_m"] == pytest.approx(-0.001, abs=1e-6)
