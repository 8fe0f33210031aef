"""Regular-wave generation check in a flat flume (issue #4): height and wavelength of the
generated wave against linear wavemaker theory.

The paper's flume depth and period (h = 0.326 m, T = 1.3 s) with H = 0.06 m, first-order piston
with active absorption; gauges every 0.1 m from 0.5 m to 2.5 m (beyond two water depths from the
paddle: out of its evanescent near field; ``--gauges-to 4.1`` reaches the issue's band of 1-2
wavelengths, 2.02-4.05 m, and reports its mean height too). Each record is fitted at omega over two periods
after the front (group velocity) has passed the farthest gauge and before the end-wall
reflection is back, giving a complex amplitude Z(x). Reported: the generated height 2 |Z|
(mean and spread over the gauges) against the target H, and the wavenumber from a
least-squares fit Z(x) = A exp(-i k x) (the phase slope) against linear dispersion.
Acceptance (issue #4): height within 7 %, wavelength within 3 %.

Usage: python validation/regular_wave.py [--dx 0.02] [--alpha A] [--delta D] [--surface-correction]
                                          [--physics KEY=VALUE ...] [--numerics KEY=VALUE ...]
                                          [--period T] [--height H] [--gauges-to X]
                                          [--threads N] [--out validation/out/regular_wave]
``--alpha`` / ``--delta`` override the artificial viscosity and the density diffusion,
``--physics KEY=VALUE`` any other physics field (e.g. ``sps=false``) and ``--numerics
KEY=VALUE`` a numerics field (e.g. ``cfl=0.4``, ``sound_speed_coef=10``: the time-step study
of issue #7); the scene's defaults otherwise. Also reported: the phase of each gauge against
linear theory from the paddle's measured velocity (a progressive wave's elevation is in
phase with the piston velocity at x = 0 and lags it by k x), as its mean over the gauges.
Writes scene.yaml, forces.nc, gauges.csv, summary.json and regular_wave.png into --out, and
prints the numbers.
"""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np
import xarray as xr

from sphflume.plots import style
from sphflume.scene import write_scene
from sphflume.validation.waves import (add_field_argument, add_margin_argument, clean_window,
                                       harmonic_amplitudes, harmonic_flume, key_values,
                                       reflection_margin, run_flume, wavelength_band)
from sphflume.waves.dispersion import wavenumber

DEPTH, HEIGHT, PERIOD = 0.326, 0.06, 1.3
GAUGE_SPACING = 0.1   # m; gauges from 0.5 m (beyond 1.5 h: out of the paddle's near field)
HEIGHT_TOLERANCE, WAVELENGTH_TOLERANCE = 0.07, 0.03


def fitted_wavenumber(x, z) -> float:
    """k (rad/m) of the least-squares fit of unwrapped phases: arg Z(x) = phi0 - k x."""
    phase = np.unwrap(np.angle(z))
    slope, _ = np.polyfit(x, phase, 1)
    return float(-slope)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.02)
    ap.add_argument("--alpha", type=float, default=None)
    ap.add_argument("--delta", type=float, default=None)
    ap.add_argument("--surface-correction", action="store_true",
                    help="kernel gradient correction at the free surface too (the former model)")
    add_field_argument(ap, "physics", "any other physics field of the scene (YAML value), "
                                      "e.g. sps=false; repeatable")
    add_field_argument(ap, "numerics", "a numerics field of the scene (YAML value), e.g. "
                                       "cfl=0.4; repeatable")
    ap.add_argument("--period", type=float, default=PERIOD, help="wave period T (s)")
    ap.add_argument("--height", type=float, default=HEIGHT, help="target wave height H (m)")
    ap.add_argument("--gauges-to", type=float, default=2.5, metavar="X",
                    help="farthest gauge (m from the paddle; default 2.5). The issue's band is "
                         "1-2 wavelengths (2.02-4.05 m): --gauges-to 4.1 lengthens the flume "
                         "and the run (about 1.35x at dx = 0.012 m)")
    ap.add_argument("--gauges-from", type=float, default=0.5, metavar="X0",
                    help="nearest gauge (m from the paddle; default 0.5, beyond 1.5 h). A "
                         "diagnostic nearer the paddle reads its evanescent near field too, "
                         "and the means over all gauges then include it")
    ap.add_argument("--no-absorption", action="store_true",
                    help="turn the paddle's active absorption off (diagnostic)")
    add_margin_argument(ap, default=1.0)
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--out", type=Path, default=Path("validation/out/regular_wave"))
    args = ap.parse_args(argv)
    if not 0.0 < args.gauges_from < args.gauges_to:
        ap.error(f"--gauges-from must be > 0 and below --gauges-to ({args.gauges_to:g} m), "
                 f"got {args.gauges_from:g}")
    out = args.out
    period, height = args.period, args.height
    out.mkdir(parents=True, exist_ok=True)
    ramp = 2.0 * period
    gauges = np.round(np.arange(args.gauges_from, args.gauges_to + 1e-9, GAUGE_SPACING), 6)
    t0, t1, _ = clean_window([period], DEPTH, gauges.max(), 1.0, ramp, duration=2 * period)
    physics = {}
    if args.alpha is not None:
        physics["artificial_alpha"] = args.alpha
    if args.delta is not None:
        physics["density_diffusion"] = args.delta
    if args.surface_correction:
        physics["kernel_correction_at_surface"] = True
    physics.update(key_values(ap, "--physics", args.physics))
    numerics = key_values(ap, "--numerics", args.numerics)
    # the front of the ramped wave train travels from t = 0, not from half the ramp: the
    # margin keeps the end-wall reflection out of the window (a first try without it had the
    # reflection at the far gauges in the second half of the window: heights modulated +-25 %
    # with half a wavelength along the flume, a partly standing wave)
    scene = harmonic_flume(height, period, DEPTH, args.dx, 1, gauges.tolist(), t1,
                           ramp_time=ramp,
                           margin_time=reflection_margin(ramp, period, args.margin_periods),
                           physics=physics or None, numerics=numerics or None,
                           absorption=not args.no_absorption, warn=False)
    path = write_scene(scene, out / "scene.yaml")
    print(f"H = {height:g} m, T = {period:g} s, dx = {args.dx:g} m, window {t0:.2f}-{t1:.2f} s, "
          f"physics {physics or 'scene defaults'}, numerics {numerics or 'scene defaults'}",
          flush=True)
    job, result, wall = run_flume(path, out / "forces.nc", args.threads)
    ds = xr.open_dataset(result.forces_path, decode_timedelta=False)
    t = ds.time.values
    inside = (t >= t0) & (t < t1)
    z = harmonic_amplitudes(t[inside], ds.gauge_elevation.values[:, inside], [1 / period])[:, 0]
    heights = 2.0 * np.abs(z)
    # phase against linear theory from the paddle: eta(x) = |Z| cos(omega t + arg U - k x)
    # with U the complex amplitude of the piston velocity (i omega times its displacement's)
    z_paddle = harmonic_amplitudes(t[inside], ds.paddle_position.values[None, inside],
                                   [1 / period])[0, 0]
    k_lin = float(wavenumber(period, DEPTH))
    phase_error = np.angle(z * np.exp(1j * k_lin * gauges) / (1j * z_paddle))
    k_fit = fitted_wavenumber(gauges, z)
    wavelength = 2.0 * math.pi / k_lin
    # the band: 1-2 linear wavelengths from the paddle, where the gauges reach it
    band = wavelength_band(gauges, wavelength)
    band_height = float(heights[band].mean()) if band.any() else None
    band_error = None if band_height is None else band_height / height - 1.0
    height_error = float(heights.mean() / height - 1.0)
    wavelength_error = float(k_lin / k_fit - 1.0)
    # the criterion's height: the band's mean where it has gauges, else all gauges' mean
    judged_error = height_error if band_error is None else band_error
    passed = abs(judged_error) <= HEIGHT_TOLERANCE and abs(wavelength_error) <= WAVELENGTH_TOLERANCE
    summary = {
        "dx_m": args.dx, "period_s": period, "height_target_m": height,
        "absorption": not args.no_absorption,
        "particles": int(job.solver.n), "physics": physics, "numerics": numerics,
        "window_s": [t0, t1], "margin_periods": args.margin_periods, "gauges_m": gauges.tolist(),
        "height_mean_m": float(heights.mean()), "height_min_m": float(heights.min()),
        "height_max_m": float(heights.max()), "height_error": height_error,
        "height_slope_per_m": float(np.polyfit(gauges, heights, 1)[0]),
        "band_1_2_wavelengths_m": [float(gauges[band].min()), float(gauges[band].max())]
        if band.any() else None,
        "band_height_mean_m": band_height,
        "band_height_error": band_error,
        "wavelength_fit_m": 2 * math.pi / k_fit, "wavelength_linear_m": wavelength,
        "wavelength_error": wavelength_error,
        "phase_error_mean_deg": float(np.degrees(np.angle(np.mean(np.exp(1j * phase_error))))),
        "phase_error_range_deg": [float(np.degrees(phase_error.min())),
                                  float(np.degrees(phase_error.max()))],
        "passed": bool(passed),
        "wall_seconds": wall, "steps": int(result.steps)}
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    lines = ["x_m,height_m,phase_rad,phase_error_vs_linear_deg"]
    lines += [f"{x:.3f},{hgt:.6g},{ph:.6g},{np.degrees(e):.2f}" for x, hgt, ph, e in
              zip(gauges, heights, np.unwrap(np.angle(z)), phase_error)]
    (out / "gauges.csv").write_text("\n".join(lines) + "\n")
    print(f"height {heights.mean() * 1e3:.2f} mm (target {height * 1e3:.0f} mm, "
          f"{100 * height_error:+.1f} %; {heights.min() * 1e3:.2f}-{heights.max() * 1e3:.2f} mm "
          f"over the gauges, slope {1e3 * summary['height_slope_per_m']:+.2f} mm/m); "
          f"wavelength {2 * math.pi / k_fit:.3f} m (linear {wavelength:.3f} m, "
          f"{100 * wavelength_error:+.1f} %): {'PASS' if passed else 'FAIL'}; wall {wall:.0f} s")
    if band_height is not None:
        print(f"1-2 wavelengths from the paddle ({band.sum()} gauges, "
              f"{gauges[band].min():.1f}-{gauges[band].max():.1f} m): height "
              f"{band_height * 1e3:.2f} mm ({100 * band_error:+.1f} %)")
    print(f"phase against linear theory from the paddle velocity: mean "
          f"{summary['phase_error_mean_deg']:+.1f} deg, {np.degrees(phase_error[0]):+.1f} deg at "
          f"{gauges[0]:.1f} m to {np.degrees(phase_error[-1]):+.1f} deg at {gauges[-1]:.1f} m")
    plot(gauges, heights, z, k_lin, summary, out / "regular_wave")
    return 0 if passed else 1


def plot(x, heights, z, k_lin, summary, stem: Path):
    import matplotlib.pyplot as plt
    style.apply()
    target_mm = 1e3 * summary["height_target_m"]
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(6.5, 5.0), sharex=True)
    ax1.plot(x, 1e3 * heights, "o-", label="SPH, 2|Z|")
    ax1.axhline(target_mm, color="k", ls="--", label="target H")
    ax1.axhspan(target_mm * (1 - HEIGHT_TOLERANCE), target_mm * (1 + HEIGHT_TOLERANCE),
                color="0.9", label="±7 %")
    band = summary.get("band_1_2_wavelengths_m")
    if band:
        ax1.axvspan(band[0], band[1], color="tab:orange", alpha=0.12,
                    label="1-2 wavelengths (criterion)")
        ax1.hlines(1e3 * summary["band_height_mean_m"], band[0], band[1], colors="tab:orange",
                   label=f"band mean ({100 * summary['band_height_error']:+.1f} %)")
    ax1.set_ylabel("wave height (mm)")
    ax1.legend(fontsize=7, loc="lower left", ncol=2)
    phase = np.unwrap(np.angle(z))
    ax2.plot(x, phase - phase[0], "o", label="SPH phase")
    ax2.plot(x, -k_lin * (x - x[0]), "k--", label="linear dispersion")
    ax2.set_xlabel("distance from the paddle x (m)")
    ax2.set_ylabel("phase - phase at first gauge (rad)")
    ax2.legend(fontsize=8)
    fig.suptitle(f"Regular wave H = {summary['height_target_m']:g} m, "
                 f"T = {summary['period_s']:g} s, h = {DEPTH} m, dx = {summary['dx_m']:g} m",
                 fontsize=10)
    fig.tight_layout()
    for ext in ("png", "pdf"):
        fig.savefig(f"{stem}.{ext}", dpi=150)
    plt.close(fig)


if __name__ == "__main__":
    raise SystemExit(main())
