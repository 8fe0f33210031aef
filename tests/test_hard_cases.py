"""The study's two hard cases, shortened for CI (issue #9), at the quick profile's dx = 25 mm:

- d = 0.326 m, H = 0.16 m: the steepest wave (H/d = 0.49), breaking near the paddle and on the
  structure;
- d = 0.186 m, H = 0.12 m: the toe almost dry (0.005 m of water over the mound, less than dx).

Each runs long enough for the full-height waves to reach the structure (the ramp is 2 T =
2.6 s; the front reaches the toe at 3.62 m about 3 s later; H = 0.16 m breaks near the paddle
as soon as it is at full height) and must finish with no blow-up, every escape counted and
below 0.1 % of the fluid (the run's own limit stops it otherwise), mass conserved and finite
forces. The mean water level (issue #9: within 1 mm) needs whole periods at full height, so it
is checked on the full-length (10 s) runs and a finer resolution, recorded in the README.
"""
import numba
import numpy as np
import pytest
import xarray as xr

from sphflume.flume.run import FlumeRun
from sphflume.scene import write_scene
from sphflume.scene.breakwater import composite_breakwater

CASES = {"d0.326_H0.16": (0.326, 0.16, 5.5), "d0.186_H0.12": (0.186, 0.12, 6.0)}


@pytest.fixture(scope="module", params=sorted(CASES))
def hard_run(request, tmp_path_factory):
    d, H, end_time = CASES[request.param]
    tmp = tmp_path_factory.mktemp(request.param)
    scene = composite_breakwater(d=d, H=H, T=1.3, dx=0.025, end_time=end_time, warn=False)
    path = write_scene(scene, tmp / "scene.yaml")
    # all the cores Numba may use (it runs alone in CI; other tests may have set fewer)
    job = FlumeRun(path, tmp / "forces.nc", threads=numba.config.NUMBA_NUM_THREADS,
                   progress=False)
    mass0 = job.solver.total_mass()
    job.settle()
    result = job.run()
    ds = xr.open_dataset(result.forces_path, decode_timedelta=False)
    return request.param, job, mass0, ds


def test_hard_case_runs_to_the_end(hard_run):
    name, job, mass0, ds = hard_run
    assert ds.attrs["complete"] in ("true", True)
    assert ds.time.values[-1] == pytest.approx(CASES[name][2], abs=0.01)
    escaped = int(ds.attrs["escaped_total"])
    assert escaped <= 0.001 * job.solver.n, f"{name}: {escaped} of {job.solver.n} escaped"
    assert job.solver.total_mass() == pytest.approx(mass0, rel=1e-12)


def test_hard_case_series_are_finite_and_waves_reach_the_wall(hard_run):
    name, job, _, ds = hard_run
    force = ds.wall_force.isel(panel=0).values
    assert np.all(np.isfinite(force))
    hydro = float(ds.hydrostatic_force.values[0])
    late = ds.time.values > CASES[name][2] - 1.3
    # the last period carries waves at the wall: the force swings well above hydrostatics
    assert force[late].max() > hydro + 0.5 * 1000 * 9.81 * CASES[name][1] ** 2 / 4
    assert np.all(np.isfinite(ds.gauge_elevation.values))

