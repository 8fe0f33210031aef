"""SeriesRecorder and forces.nc: contract, attributes, round trips, append speed."""
import time

import numpy as np
import pytest

from sphflume.io import (EXPECTED_ATTRS, IncompleteOutputError, SeriesRecorder, SeriesSpec,
                         read_series, write_series)
from sphflume.io.series import SAMPLING_RULE


def make_recorder(**kw):
    args = dict(panels=["wall", "crown"], hydrostatic_force=[95.2, 0.0],
                probe_x=[4.0, 4.0, 4.0], probe_z=[0.19, 0.2, 0.21],
                probe_panel=["wall", "wall", ""], gauges=["g_paddle", "g_wall"],
                gauge_x=[0.05, 3.9])
    args.update(kw)
    return SeriesRecorder(1000.0, **args)


def sample(rng, t):
    return {"wall_force": rng.normal(100, 10, 2), "probe_pressure": rng.normal(500, 50, 3),
            "probe_dry": (rng.random(3) < 0.3).astype(np.int8),
            "gauge_elevation": rng.normal(0, 0.05, 2),
            "paddle_position": 0.01 * np.sin(t), "paddle_velocity": 0.01 * np.cos(t),
            "paddle_gauge_elevation": 0.02 * np.cos(t), "paddle_gauge_target": 0.021 * np.cos(t),
            "escaped_particles": int(t * 10), "fluid_volume": 1.3 + 1e-4 * np.sin(t),
            "flume_level": 1e-3 * np.sin(t)}


def full_metadata(complete=True):
    meta = {k: "x" for k in EXPECTED_ATTRS}
    meta.update(title="test case", source="sphflume 0.1.0", dx_m=0.004, n_fluid=50000,
                n_wall=2000, steps=12345, threads=2, wall_seconds=12.5,
                ns_per_interaction=20.0, ns_per_particle_step=800.0,
                still_water_level_m=0.326, wave_height_m=0.12, wave_period_s=1.3,
                depth_m=0.326, scene_yaml="name: test\nnumerics:\n  dx: 0.004\n",
                complete=complete)
    return meta


def filled(n=50, seed=0, **kw):
    rng = np.random.default_rng(seed)
    rec = make_recorder(**kw)
    for i in range(n):
        t = i * 1e-3 + 1e-5 * rng.random()
        rec.append(t, sample(rng, t))
    return rec


def test_sampling_clock_first_step_at_or_after_each_output_time():
    rec = SeriesRecorder(100.0, series=["paddle_position"])
    dt = 0.0033
    recorded = []
    for k in range(100):
        t = k * dt
        if rec.is_due(t):
            rec.append(t, {"paddle_position": t})
            recorded.append(t)
    recorded = np.array(recorded)
    # each output time j/100 is answered by the first step at or after it
    for j in range(int(recorded[-1] * 100) + 1):
        target = j / 100
        first = np.ceil(target / dt - 1e-9) * dt
        assert np.any(np.isclose(recorded, first)), target
    assert np.all(np.diff(recorded) > 0)
    # a step spanning several output times records once
    rec2 = SeriesRecorder(1000.0, series=["paddle_position"])
    rec2.append(0.0, {"paddle_position": 0.0})
    assert rec2.is_due(0.0105)
    rec2.append(0.0105, {"paddle_position": 0.0})
    assert rec2.next_output_time == pytest.approx(0.011)
    assert not rec2.is_due(0.0108)


def test_netcdf_contract_units_long_names_and_attrs(tmp_path):
    rec = filled()
    path = write_series(tmp_path / "forces.nc", rec.to_dataset(full_metadata()))
    ds = read_series(path)
    assert set(ds.dims) == {"time", "panel", "probe", "gauge"}
    for name in ["wall_force", "hydrostatic_force", "probe_pressure", "probe_dry",
                 "gauge_elevation", "paddle_position", "paddle_velocity", "paddle_gauge_elevation",
                 "paddle_gauge_target", "escaped_particles",
                 "fluid_volume", "time", "probe_x", "probe_z", "probe_panel", "gauge_x", "panel", "probe",
                 "gauge"]:
        assert name in ds.variables, name
    for name, var in ds.variables.items():
        assert var.attrs.get("units"), f"{name} has no units"
        assert var.attrs.get("long_name"), f"{name} has no long_name"
    assert ds.wall_force.dims == ("panel", "time")
    assert ds.probe_pressure.dims == ("probe", "time")
    assert ds.gauge_elevation.dims == ("gauge", "time")
    assert ds.hydrostatic_force.dims == ("panel",)
    assert ds.wall_force.attrs["units"] == "N m-1"
    assert ds.probe_pressure.attrs["units"] == "Pa"
    assert ds.gauge_elevation.attrs["units"] == "m"
    assert ds.paddle_velocity.attrs["units"] == "m s-1"
    assert ds.time.attrs["units"] == "s" and ds.time.attrs["standard_name"] == "time"
    assert ds.time.dtype == np.float64
    assert ds.probe_dry.dtype == np.int8
    assert list(ds.probe_dry.attrs["flag_values"]) == [0, 1]
    assert ds.probe_dry.attrs["flag_meanings"] == "wet dry"
    assert list(ds.panel.values) == ["wall", "crown"]
    assert list(ds.gauge.values) == ["g_paddle", "g_wall"]
    assert list(ds.probe_panel.values) == ["wall", "wall", ""]
    for key in EXPECTED_ATTRS:
        assert key in ds.attrs, key
    assert ds.attrs["Conventions"] == "CF-1.8"
    assert ds.attrs["complete"] == "true"
    assert ds.attrs["sampling_rate_hz"] == 1000.0
    assert ds.attrs["sampling"] == SAMPLING_RULE
    assert "float32" in ds.attrs["storage"]
    assert ds.attrs["scene_yaml"].startswith("name: test")
    assert ds.attrs["n_fluid"] == 50000
    enc = ds.probe_pressure.encoding
    assert enc["zlib"] and enc["dtype"] == np.float32 and enc["chunksizes"] is not None


def test_values_round_trip(tmp_path):
    rec = filled(n=3000)
    ds = read_series(write_series(tmp_path / "f.nc", rec.to_dataset(full_metadata())))
    np.testing.assert_array_equal(ds.time.values, rec.time)  # float64, exact
    np.testing.assert_allclose(ds.wall_force.values, rec.series("wall_force").T, rtol=1e-7)
    np.testing.assert_array_equal(ds.wall_force.values,
                                  rec.series("wall_force").T.astype(np.float32))
    np.testing.assert_array_equal(ds.probe_dry.values, rec.series("probe_dry").T)
    np.testing.assert_array_equal(ds.paddle_position.values, rec.series("paddle_position"))
    np.testing.assert_array_equal(ds.escaped_particles.values, rec.series("escaped_particles"))
    np.testing.assert_array_equal(ds.hydrostatic_force.values, [95.2, 0.0])


def test_incomplete_file_is_refused_with_its_name(tmp_path):
    path = write_series(tmp_path / "partial.nc", filled().to_dataset(full_metadata(False)))
    with pytest.raises(IncompleteOutputError, match="partial.nc"):
        read_series(path)
    assert read_series(path, allow_incomplete=True).attrs["complete"] == "false"
    # no metadata at all: also not complete
    path2 = write_series(tmp_path / "bare.nc", filled().to_dataset())
    with pytest.raises(IncompleteOutputError, match="bare.nc"):
        read_series(path2)
    with pytest.raises(FileNotFoundError, match="missing.nc"):
        read_series(tmp_path / "missing.nc")


def test_state_round_trip_is_exact_and_continues():
    rng = np.random.default_rng(3)
    extra = SeriesSpec("shepard_calls", None, "1", "Shepard filter applications",
                       dtype="int64", store_dtype="int64")
    rec = make_recorder(extra_series=[extra], probe_name=["a", "b", "c"])
    for i in range(20):
        rec.append(i * 1e-3, {**sample(rng, i * 1e-3), "shepard_calls": i})
    state = rec.state()
    assert all(isinstance(v, np.ndarray) and not v.dtype.hasobject for v in state.values())
    back = SeriesRecorder.from_state({**state, "solver.x": np.zeros(3)})
    np.testing.assert_array_equal(back.time, rec.time)
    for name in rec.specs:
        np.testing.assert_array_equal(back.series(name), rec.series(name))
        assert back.series(name).dtype == rec.series(name).dtype
    assert back.next_output_time == rec.next_output_time
    assert list(back.specs) == list(rec.specs)
    # both continue identically
    for r in (rec, back):
        r.append(0.0205, {**sample(np.random.default_rng(9), 0.0205), "shepard_calls": 99})
    np.testing.assert_array_equal(back.series("probe_pressure"), rec.series("probe_pressure"))
    ds = back.to_dataset()
    assert list(ds.probe_name.values) == ["a", "b", "c"]
    assert ds.shepard_calls.attrs["units"] == "1"


def test_append_errors_are_clear_and_leave_recorder_unchanged():
    rng = np.random.default_rng(0)
    rec = make_recorder()
    rec.append(0.0, sample(rng, 0.0))
    bad = sample(rng, 0.001)
    del bad["gauge_elevation"]
    with pytest.raises(KeyError, match="gauge_elevation"):
        rec.append(0.001, bad)
    bad = sample(rng, 0.001)
    bad["probe_pressure"] = np.zeros(4)
    with pytest.raises(ValueError, match="probe_pressure"):
        rec.append(0.001, bad)
    bad = sample(rng, 0.001)
    bad["probe_pressure"] = 1.0  # a scalar must not broadcast over the probes
    with pytest.raises(ValueError, match="probe_pressure"):
        rec.append(0.001, bad)
    with pytest.raises(ValueError, match="increase"):
        rec.append(0.0, sample(rng, 0.0))
    assert rec.n_samples == 1


def test_constructor_validation():
    with pytest.raises(ValueError, match="sampling_rate_hz"):
        SeriesRecorder(0.0)
    with pytest.raises(ValueError, match="probe_z"):
        SeriesRecorder(10.0, probe_x=[1.0, 2.0], probe_z=[0.0])
    with pytest.raises(ValueError, match="do not exist"):
        SeriesRecorder(10.0, panels=["a"], probe_x=[1.0], probe_z=[0.0], probe_panel=["b"])
    with pytest.raises(ValueError, match="unique"):
        SeriesRecorder(10.0, gauges=["g", "g"], gauge_x=[1.0, 2.0])
    with pytest.raises(ValueError, match="needs at least one gauge"):
        SeriesRecorder(10.0, series=["gauge_elevation"])


def test_no_entities_and_no_samples_still_write(tmp_path):
    rec = SeriesRecorder(50.0, series=["paddle_position", "paddle_velocity"])
    ds = rec.to_dataset({"complete": True})
    assert set(ds.dims) == {"time"} and ds.sizes["time"] == 0
    back = read_series(write_series(tmp_path / "empty.nc", ds))
    assert back.sizes["time"] == 0 and "paddle_position" in back


def test_bad_attribute_type_is_named():
    with pytest.raises(TypeError, match="case"):
        filled(n=2).to_dataset({"case": {"nested": 1}})


def test_append_speed_1e5_samples_of_100_probes():
    n_probe, n = 100, 100_000
    rec = SeriesRecorder(1000.0, panels=["wall"], probe_x=np.linspace(4.0, 4.1, n_probe),
                         probe_z=np.linspace(0.18, 0.56, n_probe),
                         probe_panel=["wall"] * n_probe, gauges=["g1", "g2"],
                         gauge_x=[1.0, 2.0], initial_capacity=1024)
    p = np.random.default_rng(0).random(n_probe)
    dry = np.zeros(n_probe, dtype=np.int8)
    force = np.zeros(1)
    eta = np.zeros(2)
    start = time.perf_counter()
    for i in range(n):
        rec.append(i * 1e-3, {"wall_force": force, "probe_pressure": p, "probe_dry": dry,
                              "gauge_elevation": eta, "paddle_position": 0.0,
                              "paddle_velocity": 0.0, "paddle_gauge_elevation": 0.0,
                              "paddle_gauge_target": 0.0, "escaped_particles": 0,
                              "fluid_volume": 1.3, "flume_level": 0.0})
    elapsed = time.perf_counter() - start
    print(f"\nSeriesRecorder: {n} appends of 10 series ({n_probe} probes) in {elapsed:.2f} s "
          f"= {elapsed / n * 1e6:.1f} us per sample")
    assert rec.n_samples == n
    assert rec.series("probe_pressure").shape == (n, n_probe)
    assert elapsed < 30.0  # loose: shared CI machines; typical is ~1 s
