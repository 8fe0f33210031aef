"""The level and packing measures of sphflume.validation.level, and the continuity equation
against the summation density it integrates (validation/level_drift.py, docs/scene.md)."""
import numpy as np
import pytest
import xarray as xr
import yaml

from sphflume.flume.run import FlumeRun
from sphflume.scene import write_scene
from sphflume.scene.breakwater import composite_breakwater
from sphflume.sph.kernel import kernel_values
from sphflume.validation import tanks
from sphflume.validation.level import (bed_row_fill, flume_mean_level, interior,
                                       summation_density)


def _lattice(dx=0.02, width=1.0, depth=0.3):
    x, z = tanks.square_lattice(0.0, width, 0.0, depth, dx)
    return x, z


def test_flume_mean_level_is_the_top_row_and_follows_a_lift():
    x, z = _lattice()
    top = z.max()
    assert flume_mean_level(x, z, 0.0, 1.0, 0.04) == pytest.approx(top, abs=1e-12)
    assert flume_mean_level(x, z + 0.005, 0.0, 1.0, 0.04) == pytest.approx(top + 0.005,
                                                                          abs=1e-12)
    # a wave moves water along the flume without changing its area: a linear tilt of the
    # surface about the middle leaves the mean level where it was, with one particle per
    # column; with two the highest of each pair lifts it by slope x dx / 2 (a constant
    # offset for a given wave, gone from a change of level)
    slope = 0.02
    tilted = z + np.where(z == top, slope * (x - 0.5), 0.0)
    assert flume_mean_level(x, tilted, 0.0, 1.0, 0.02) == pytest.approx(top, abs=1e-12)
    assert flume_mean_level(x, tilted, 0.0, 1.0, 0.04) == pytest.approx(
        top + slope * 0.02 / 2, abs=1e-12)


def test_flume_mean_level_ignores_inactive_particles_and_empty_columns():
    x, z = _lattice()
    x, z = x.copy(), z.copy()
    gone = (x > 0.4) & (x < 0.6)
    x[gone] = np.nan                       # inactive: NaN positions
    assert flume_mean_level(x, z, 0.0, 1.0, 0.04) == pytest.approx(np.nanmax(z), abs=1e-12)
    assert np.isnan(flume_mean_level(x, z, 2.0, 3.0, 0.04))
    with pytest.raises(ValueError, match="bin_width"):
        flume_mean_level(x, z, 0.0, 1.0, 0.0)


def test_summation_density_of_a_lattice_is_rho0_times_the_lattice_kernel_sum():
    dx, h = 0.02, 1.3 * 0.02
    x, z = _lattice(dx)
    mass = 1000.0 * dx * dx
    inner = interior(x, z, 0.3, 0.7, 0.1, 0.2)
    sums = summation_density(x, z, mass, h, inner)
    # every interior particle sees the same full lattice: one value, rho0 times the lattice
    # sum of the kernel, counted here over the lattice offsets (5 % above 1 at h = 1.3 dx: the
    # kernel's cusp at r = 0 puts a large self term on a coarse quadrature)
    offsets = np.arange(-3, 4) * dx
    r = np.hypot(*np.meshgrid(offsets, offsets)).ravel()
    lattice_sum = float(np.sum(kernel_values(r, h))) * dx * dx
    assert np.ptp(sums) < 1e-9 * sums.mean()
    assert sums.mean() == pytest.approx(1000.0 * lattice_sum, rel=1e-12)
    assert lattice_sum == pytest.approx(1.05, abs=0.01)
    # a lattice squeezed by 2 % along x packs 2 % more mass per area: the sum follows within
    # the lattice quadrature's error
    squeezed = summation_density(0.98 * x, z, mass, h, inner)
    assert squeezed.mean() / sums.mean() == pytest.approx(1 / 0.98, rel=0.01)


def test_continuity_density_tracks_the_summation_density_where_the_support_is_full():
    # paper eq. 10 is the time derivative of sum_b m_b W_ab: with no density diffusion and no
    # Shepard filter an interior particle's rho - sum m W stays constant while the fluid
    # moves (here an expansion set going in a tank, an acoustic oscillation over 100 steps);
    # a continuity rate a few percent off would leave a difference of that order of dS
    solver = tanks.still_tank(width=0.6, depth=0.3, dx=0.02, density_diffusion=0.0,
                              shepard_every=0)
    solver.u[: solver.n] = 0.5 * (solver.x[: solver.n] - 0.3)
    h = solver.params.smoothing_length
    before = solver.fluid_state()
    ids = interior(before["x"], before["z"], 0.15, 0.45, 0.07, 0.2)
    s0 = summation_density(before["x"], before["z"], before["mass"], h, ids)
    for _ in range(100):
        solver.step()
    after = solver.fluid_state()
    s1 = summation_density(after["x"], after["z"], after["mass"], h, ids)
    change = s1 - s0
    mismatch = (after["rho"][ids] - before["rho"][ids]) - change
    assert ids.size > 50 and np.abs(change).max() > 1.0      # kg/m^3: the particles moved
    assert np.abs(mismatch).max() < 1e-3 * np.abs(change).max()


def test_bed_row_fill_counts_the_bottom_row_per_spacing():
    dx = 0.04
    xs = np.arange(dx / 2, 2.0, dx)
    x = np.concatenate([xs, xs, [np.nan]])
    z = np.concatenate([np.full(xs.size, dx / 2), np.full(xs.size, 1.5 * dx), [0.01]])
    assert bed_row_fill(x, z, 0.0, 2.0, 0.0, dx) == pytest.approx(1.0)
    # a particle of the second row that drops into the bed row: one more per 2 m
    z[3 * xs.size // 2] = 0.9 * dx
    assert bed_row_fill(x, z, 0.0, 2.0, 0.0, dx) == pytest.approx(1.0 + dx / 2.0)
    with pytest.raises(ValueError, match="spacing > 0"):
        bed_row_fill(x, z, 0.0, 2.0, 0.0, 0.0)


@pytest.mark.slow
def test_default_walls_keep_the_breakwater_level_under_waves(tmp_path, root):
    # validation/level_drift.py's run at dx = 0.04 m (H = 0.08 m, 20 s, config/fast.yaml's
    # numerics): the level falls 4.9 mm with the default corner-aware walls and 18.4 mm with
    # wall_model 'consistent' (straight ghost half-planes at the berm edge; noise of this
    # measure: a few mm); the bed row stays near the lattice's (1.05 against 1.19). A corner
    # term that stopped working would lose the level
    fast = yaml.safe_load((root / "config" / "fast.yaml").read_text())["resolution"]
    dx, end = 0.04, 19.5  # 15 periods: both snapshots at the same phase of the wave
    scene = composite_breakwater(0.326, 0.08, 1.3, dx, end_time=end, warn=False,
                                 numerics=fast,
                                 run={"snapshot_times": [0.0, end], "snapshot_windows": []})
    path = write_scene(scene, tmp_path / "scene.yaml")
    job = FlumeRun(path, tmp_path / "forces.nc", threads=1, progress=False)
    job.settle()
    job.run()
    snaps = xr.open_dataset(tmp_path / "snapshots.nc")
    x, z = snaps.x.values, snaps.z.values
    change = flume_mean_level(x[1], z[1], 0.3, 4.3, 2 * dx) - flume_mean_level(
        x[0], z[0], 0.3, 4.3, 2 * dx)
    fill = bed_row_fill(x[1], z[1], 0.5, 3.4, 0.0, dx)
    print(f"{scene.physics.wall_model}, dx {dx}: level {1000 * change:+.1f} mm in {end} s, "
          f"bed row {fill:.2f}")
    assert change > -0.008
    assert fill < 1.12
