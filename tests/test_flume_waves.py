"""The run loop with the new paddle targets: a coupled series and second-order generation
(short and coarse: the plumbing, metadata and checkpoint/resume, not the wave quality; that is
`make validate`). One thread: on a loaded 2-core machine two Numba threads made these tiny
runs 30 times slower (43 s instead of 1.4 s for 559 steps of 240 particles)."""
import numpy as np
import pytest
import xarray as xr

from sphflume.flume.run import FlumeRun
from sphflume.scene import load_scene, write_scene
from sphflume.scene.breakwater import flat_flume

D = 0.326


@pytest.fixture
def series_scene(tmp_path):
    t = np.arange(260) / 50.0
    eta = (0.03 * np.cos(2 * np.pi * t / 1.3 + 0.7)
           + 0.02 * np.cos(2 * np.pi * t / (1.3 * 2 / 3) - 2.1))
    (tmp_path / "target.csv").write_text("time,elevation\n" + "".join(
        f"{a!r},{b!r}\n" for a, b in zip(t.tolist(), eta.tolist())))
    scene = flat_flume(D, 0.1, 1.3, 0.04, length=1.2, end_time=0.3, gauge_x=[0.6],
                       physics={"settle_time": 0.0},
                       run={"checkpoint_interval": 0.1},
                       wave={"type": "series", "file": "target.csv", "x_coupling": 0.6,
                             "absorption": False, "ramp_time": 0.2},
                       base_dir=tmp_path, warn=False)
    return write_scene(scene, tmp_path / "series.yaml")


def test_series_paddle_in_the_run_loop_and_resume(series_scene, tmp_path):
    full = FlumeRun(series_scene, tmp_path / "full" / "forces.nc", progress=False,
                    threads=1).run()
    ds = xr.open_dataset(full.forces_path, decode_timedelta=False)
    scene = load_scene(series_scene, warn=False)
    paddle = scene.make_paddle()
    expected = [paddle.position_at(t) for t in ds.time.values]  # no absorption: x = x0 + x_t
    assert np.allclose(ds.paddle_position.values, expected, rtol=0, atol=1e-12)
    # the absorption's reference is recorded beside what its gauge reads (off here: both are
    # recorded all the same), at 2 dx in front of the face
    assert ds.attrs["paddle_gauge_distance_m"] == pytest.approx(2 * 0.04)
    assert paddle.gauge_distance == pytest.approx(2 * 0.04)
    target = [paddle.gauge_target_elevation(t) for t in ds.time.values]
    assert np.allclose(ds.paddle_gauge_target.values, target, rtol=0, atol=1e-15)
    assert ds.paddle_gauge_elevation.attrs["units"] == "m"
    assert np.all(np.isfinite(ds.paddle_gauge_elevation.values))
    assert float(ds.attrs["wave_height_m"]) == pytest.approx(
        4 * np.sqrt(0.5 * (0.03**2 + 0.02**2)), rel=1e-6)
    assert float(ds.attrs["wave_period_s"]) == pytest.approx(1.3, rel=1e-9)
    assert "type: series" in ds.attrs["scene_yaml"] and "components:" in ds.attrs["scene_yaml"]
    cut = FlumeRun(series_scene, tmp_path / "cut" / "forces.nc", progress=False, threads=1)
    assert cut.run(stop_at=0.15) is None
    resumed = FlumeRun(series_scene, tmp_path / "cut" / "forces.nc", progress=False, threads=1)
    assert resumed.restore() and resumed.paddle == cut.paddle
    resumed.run()
    again = xr.open_dataset(tmp_path / "cut" / "forces.nc", decode_timedelta=False)
    assert np.array_equal(ds.paddle_position.values, again.paddle_position.values)
    assert np.array_equal(ds.gauge_elevation.values, again.gauge_elevation.values)


def test_second_order_paddle_in_the_run_loop(tmp_path):
    scene = flat_flume(D, 0.12, 1.3, 0.04, length=1.2, end_time=0.2, gauge_x=[0.6],
                       physics={"settle_time": 0.0}, wave={"order": 2, "ramp_time": 0.1},
                       absorption=False, warn=False)
    path = write_scene(scene, tmp_path / "o2.yaml")
    result = FlumeRun(path, tmp_path / "forces.nc", progress=False, threads=1).run()
    ds = xr.open_dataset(result.forces_path, decode_timedelta=False)
    paddle = scene.make_paddle()
    assert paddle.second_order_amplitude > 0
    t = ds.time.values
    assert np.allclose(ds.paddle_position.values, [paddle.position_at(s) for s in t],
                       rtol=0, atol=1e-12)
    omega = 2 * np.pi / 1.3
    late = t > 0.1
    second = ds.paddle_position.values[late] - 0.5 * paddle.stroke * np.sin(omega * t[late])
    assert np.allclose(second, paddle.second_order_amplitude * np.sin(2 * omega * t[late]),
                       atol=1e-12)
