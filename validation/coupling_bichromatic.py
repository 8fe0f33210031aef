"""Coupling check: a bichromatic record at a coupling section reproduced by the SPH flume.

A synthetic record at x_c = 1.0 m (periods 1.3 s and 1.3*2/3 s, amplitudes 0.04 m and
0.025 m, phases 0.7 and -2.1 rad; as a Boussinesq model or a gauge would give it) drives the
piston through `paddle.wave.type: series` (sphflume.waves.coupling). Five gauges at x_c - 0.1
... x_c + 0.1 m are analysed over a window of two common periods (``--window-periods``) after
both components have arrived and before the end-wall reflection (with its dispersed front:
``--margin-periods``) comes back; each component's amplitude and phase at x_c are fitted as
one progressive wave over the five (sphflume.waves.coupling.carried_to_section: one gauge's
surface reading carries particle-scale noise) and must be within 10 % and 15 degrees of the
target (issue #8); the gauge at x_c alone is reported beside. ``--numerics cfl=0.2001`` makes
a round-off twin, the run's own noise.

With ``--calibrate`` a second pass follows, as a laboratory calibrates its wavemaker: the
components the first run delivered at x_c are compared with the target and the record that
drives the paddle is corrected per component (``sphflume.waves.coupling.calibrate_components``:
Z_next = Z_target^2 / Z_measured, Z_measured from the same five gauges as the judgement; one
gauge at x_c before 2026-12-25), then the flume is run again from the start and judged
against the same target.

Usage: python validation/coupling_bichromatic.py [--dx 0.025] [--threads N]
           [--amplitude-scale 1.0] [--calibrate [--passes 1]] [--margin-periods 3]
           [--window-periods 2] [--numerics KEY=VALUE ...] [--physics KEY=VALUE ...] [--profile]
           [--out validation/out/coupling]
Writes target.csv (the record), scene.yaml, forces.nc, components.csv, summary.json and
coupling.png (with --profile also profile.csv) into --out (calibration pass n: the same in
--out/calibrated, --out/calibrated2, ..., with its driving record as drive.csv), and prints
the numbers.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import xarray as xr

from sphflume.plots import style
from sphflume.scene import write_scene
from sphflume.validation.waves import (add_margin_argument, clean_window, coupling_flume,
                                       harmonic_amplitudes, key_values, reflection_margin,
                                       run_flume)
from sphflume.waves.coupling import calibrate_components, carried_to_section, decompose
from sphflume.waves.dispersion import wavenumber

DEPTH = 0.326
PERIODS = np.array([1.3, 1.3 * 2.0 / 3.0])  # common period 2.6 s
AMPLITUDES = np.array([0.04, 0.025])  # m, times --amplitude-scale
PHASES = np.array([0.7, -2.1])
X_COUPLING = 1.0
COMMON_PERIOD = 2.6  # s, of the two components
# gauges around x_c (m): each component's amplitude at x_c is fitted as one progressive wave
# over them (waves.coupling.carried_to_section); the gauge at x_c alone is reported too
CLUSTER_OFFSETS = np.array([-0.1, -0.05, 0.0, 0.05, 0.1])
AMPLITUDE_TOLERANCE = 0.10
PHASE_TOLERANCE_DEG = 15.0


def target(t, amplitudes):
    """The bichromatic target elevation (m) at x_c at times t (s)."""
    t = np.asarray(t, dtype=float)
    return sum(a * np.cos(2 * np.pi * t / T + ph) for a, T, ph in zip(amplitudes, PERIODS,
                                                                       PHASES))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.025)
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--out", type=Path, default=Path("validation/out/coupling"))
    ap.add_argument("--amplitude-scale", type=float, default=1.0,
                    help="multiply the target amplitudes (smaller: closer to linear theory)")
    ap.add_argument("--no-absorption", action="store_true",
                    help="turn the paddle's active absorption off (diagnostic)")
    ap.add_argument("--calibrate", action="store_true",
                    help="then correct the driving record per component and run again")
    ap.add_argument("--passes", type=int, default=1,
                    help="with --calibrate: calibration passes, each from the run before "
                         "(the target stays the record's components)")
    ap.add_argument("--window-periods", type=int, default=2,
                    help="common periods (2.6 s) in the analysis window (1 before 2026-12-24)")
    ap.add_argument("--numerics", nargs="*", default=[], metavar="KEY=VALUE",
                    help="scene numerics fields, e.g. cfl=0.2001 for a round-off twin")
    ap.add_argument("--profile", action="store_true",
                    help="gauges every 0.1 m from 0.2 m to x_c + 0.2 m as well: each "
                         "component's amplitude and phase along the flume (profile.csv)")
    ap.add_argument("--physics", nargs="*", default=[], metavar="KEY=VALUE",
                    help="scene physics fields, e.g. artificial_alpha=0 (diagnostic)")
    add_margin_argument(ap)
    args = ap.parse_args(argv)
    if args.passes < 1:
        ap.error(f"--passes must be >= 1, got {args.passes}")
    if args.window_periods < 1:
        ap.error(f"--window-periods must be >= 1, got {args.window_periods}")
    args.numerics = key_values(ap, "--numerics", args.numerics)
    args.physics = key_values(ap, "--physics", args.physics)
    amplitudes = AMPLITUDES * args.amplitude_scale
    args.out.mkdir(parents=True, exist_ok=True)
    t_rec = np.arange(260) / 50.0  # two common periods (5.2 s) at 50 Hz
    record = write_record(args.out / "target.csv", t_rec, target(t_rec, amplitudes),
                          "synthetic bichromatic elevation at the coupling section x_c = 1.0 m")
    first = run_pass(args, record, args.out, amplitudes, "")
    if not args.calibrate:
        return 0 if first["pass"] else 1
    wanted = decompose(t_rec, target(t_rec, amplitudes))
    driven, result, out = wanted, first, args.out
    for n in range(1, args.passes + 1):
        # the same five gauges as the judgement, carried to x_c as one progressive wave
        t0, t1 = result["window_s"]
        with xr.open_dataset(out / "forces.nc", decode_timedelta=False) as ds:
            x_all = ds.gauge_x.values.astype(float)
            near = _in_cluster(x_all)
            drive = calibrate_components(driven, ds.time.values,
                                         ds.gauge_elevation.values[near].astype(float),
                                         target=wanted, window=(t0, t1), gauge_x=x_all[near],
                                         x_section=X_COUPLING, depth=DEPTH)
        gain = drive.amplitude / wanted.amplitude
        shift = np.degrees((drive.phase - wanted.phase + np.pi) % (2 * np.pi) - np.pi)
        print(f"calibration pass {n}: amplitude gain " + ", ".join(f"{g:.3f}" for g in gain)
              + "; phase shift " + ", ".join(f"{p:+.1f}" for p in shift) + " deg", flush=True)
        out = args.out / ("calibrated" if n == 1 else f"calibrated{n}")
        out.mkdir(exist_ok=True)
        drive_path = write_record(out / "drive.csv", t_rec, drive.elevation(t_rec),
                                  f"driving record after {n} calibration pass(es) "
                                  "(coupling_bichromatic.py)")
        label = " (calibrated)" if n == 1 else f" (calibrated x{n})"
        result = run_pass(args, drive_path, out, amplitudes, label,
                          extra={"calibration_passes": n,
                                 "calibration_gain": gain.tolist(),
                                 "calibration_phase_shift_deg": shift.tolist(),
                                 "first_pass_amplitude_ratio": first["amplitude_ratio"],
                                 "first_pass_phase_error_deg": first["phase_error_deg"]})
        driven = drive
    return 0 if result["pass"] else 1


def write_record(path: Path, t, eta, title: str) -> Path:
    """Write an elevation record (time, elevation) as CSV with a comment line; its path."""
    path.write_text(f"# {title}\n" "time,elevation\n"
                    + "".join(f"{a!r},{b!r}\n" for a, b in zip(np.asarray(t).tolist(),
                                                               np.asarray(eta).tolist())))
    return path


def _phase_error_deg(z) -> np.ndarray:
    """Phase of the complex amplitudes ``z`` at x_c minus the target's, wrapped to +-180 deg."""
    return np.degrees((np.angle(z) - PHASES + np.pi) % (2 * np.pi) - np.pi)


def _in_cluster(x) -> np.ndarray:
    """Mask of the gauge positions x (m) in the cluster around x_c (CLUSTER_OFFSETS)."""
    return np.abs(np.asarray(x, dtype=float) - X_COUPLING) <= CLUSTER_OFFSETS.max() + 1e-9


def _gauge_at(ds, x: float) -> np.ndarray:
    """The elevation record (m) of the gauge at x (m) in a forces file."""
    i = int(np.argmin(np.abs(ds.gauge_x.values - x)))
    return ds.gauge_elevation.isel(gauge=i).values.astype(float)


def run_pass(args, record: Path, out: Path, amplitudes, label: str, extra=None) -> dict:
    """Run the flume driven by ``record``, judge the gauges around x_c against the target."""
    ramp = 2.0 * PERIODS.max()
    duration = args.window_periods * COMMON_PERIOD
    cluster = X_COUPLING + CLUSTER_OFFSETS
    profile = (np.round(np.arange(0.2, X_COUPLING + 0.2 + 1e-9, 0.1), 6) if args.profile
               else np.array([]))
    x_far = max(cluster.max(), profile.max(initial=0.0))
    t0, t1, _ = clean_window(PERIODS, DEPTH, x_far, 1.0, ramp, duration=duration)
    margin = reflection_margin(ramp, PERIODS.max(), args.margin_periods)
    scene = coupling_flume(record.resolve(), PERIODS, X_COUPLING, t1, args.dx, depth=DEPTH,
                           height=2 * amplitudes.sum(), ramp_time=ramp, margin_time=margin,
                           extra_gauges=sorted({*cluster.tolist(), *profile.tolist()}),
                           absorption=not args.no_absorption, numerics=args.numerics or None,
                           physics=args.physics or None,
                           warn=False)
    length = scene.walls[0].vertices[1][0]
    t_refl = clean_window(PERIODS, DEPTH, x_far, length, ramp, duration=duration)[2]
    scene_path = write_scene(scene, out / "scene.yaml")
    print(f"flume {length:.3f} m, dx = {args.dx:g} m, window {t0:.3f}-{t1:.3f} s "
          f"(end-wall reflection back at x_c at {t_refl:.3f} s), ramp {ramp:g} s", flush=True)

    job, result, wall = run_flume(scene_path, out / "forces.nc", args.threads)

    ds = xr.open_dataset(result.forces_path, decode_timedelta=False)
    t = ds.time.values
    eta = _gauge_at(ds, X_COUPLING)
    inside = (t >= t0) & (t < t1)
    z_all = harmonic_amplitudes(t[inside], ds.gauge_elevation.values[:, inside], 1.0 / PERIODS)
    x_all = ds.gauge_x.values.astype(float)
    z_single = z_all[int(np.argmin(np.abs(x_all - X_COUPLING)))]
    near = _in_cluster(x_all)
    x_gauges = x_all[near]
    z = carried_to_section(z_all[near], x_gauges, 1.0 / PERIODS, X_COUPLING, DEPTH)
    if args.profile:
        # each gauge against the target carried there as a linear progressive wave
        lines = ["x_m," + ",".join(f"amplitude_ratio_T{T:.4f},phase_error_deg_T{T:.4f}"
                                   for T in PERIODS)]
        k = np.array([float(wavenumber(T, DEPTH)) for T in PERIODS])
        for x, zx in zip(x_all, z_all):
            expected = amplitudes * np.exp(1j * (PHASES - k * (x - X_COUPLING)))
            err = np.degrees(np.angle(zx / expected))
            lines.append(f"{x:.3f}," + ",".join(f"{abs(a) / abs(b):.4f},{e:.2f}" for a, b, e
                                                 in zip(zx, expected, err)))
        (out / "profile.csv").write_text("\n".join(lines) + "\n")
        print("profile along the flume (amplitude ratio per component):\n  " + "\n  ".join(
            f"{x:.2f} m: " + ", ".join(f"{abs(a) / abs(b):.3f}" for a, b in zip(
                zx, amplitudes)) for x, zx in zip(x_all, z_all)), flush=True)
    single_ratio = np.abs(z_single) / amplitudes
    single_phase = _phase_error_deg(z_single)
    print("the gauge at x_c alone: amplitude ratios "
          + ", ".join(f"{r:.3f}" for r in single_ratio) + "; phase errors "
          + ", ".join(f"{e:+.1f}" for e in single_phase) + " deg", flush=True)
    ratio = np.abs(z) / amplitudes
    phase_error = _phase_error_deg(z)
    ok = bool(np.all(np.abs(ratio - 1) <= AMPLITUDE_TOLERANCE)
              and np.all(np.abs(phase_error) <= PHASE_TOLERANCE_DEG))
    rms = float(np.sqrt(np.mean((eta[inside] - eta[inside].mean()
                                 - target(t[inside], amplitudes)) ** 2)))
    rows = ["period_s,target_amplitude_m,measured_amplitude_m,amplitude_ratio,"
            "target_phase_rad,measured_phase_rad,phase_error_deg"]
    for T, a, ph, zz, r, e in zip(PERIODS, amplitudes, PHASES, z, ratio, phase_error):
        rows.append(f"{T:.6g},{a:.6g},{abs(zz):.6g},{r:.4f},{ph:.4f},{np.angle(zz):.4f},{e:.2f}")
        print(f"{label.strip() + ' ' if label else ''}T = {T:.4f} s: amplitude "
              f"{abs(zz) * 1e3:.2f} mm vs {a * 1e3:.1f} mm (ratio {r:.3f}), phase error "
              f"{e:+.1f} deg")
    print(f"rms of (measured - target) in the window: {rms * 1e3:.2f} mm; "
          f"{'PASS' if ok else 'FAIL'} (10 %, 15 deg); wall {wall:.0f} s, "
          f"{result.steps} steps")
    (out / "components.csv").write_text("\n".join(rows) + "\n")
    # what the absorption saw: its gauge 2 dx in front of the face against its reference
    # (linear theory of the commanded motion there), per component over the same window
    eta_g = ds.paddle_gauge_elevation.values.astype(float)
    ref_g = ds.paddle_gauge_target.values.astype(float)
    z_g, z_ref = harmonic_amplitudes(t[inside], np.vstack([eta_g[inside], ref_g[inside]]),
                                     1.0 / PERIODS)
    gauge_ratio = np.abs(z_g) / np.abs(z_ref)
    gauge_phase = np.degrees(np.angle(z_g / z_ref))
    for T, r, e in zip(PERIODS, gauge_ratio, gauge_phase):
        print(f"paddle gauge ({ds.attrs['paddle_gauge_distance_m']:.3g} m in front of the face), "
              f"T = {T:.4f} s: measured / reference {r:.3f}, phase {e:+.1f} deg")
    summary = {"record": record.name, "dx_m": args.dx, "absorption": not args.no_absorption,
               "flume_length_m": length, "x_coupling_m": X_COUPLING,
               "window_s": [t0, t1], "reflection_back_s": t_refl, "margin_time_s": margin,
               "gauge_x_m": x_gauges.tolist(), "numerics": args.numerics,
               "physics": args.physics,
               "single_gauge_amplitude_ratio": single_ratio.tolist(),
               "single_gauge_phase_error_deg": single_phase.tolist(),
               "n_fluid": int(job.solver.n), "steps": result.steps, "wall_seconds": wall,
               "periods_s": PERIODS.tolist(), "amplitudes_m": amplitudes.tolist(),
               "amplitude_ratio": ratio.tolist(),
               "phase_error_deg": phase_error.tolist(), "rms_error_m": rms, "pass": ok,
               "paddle_gauge_ratio": gauge_ratio.tolist(),
               "paddle_gauge_phase_deg": gauge_phase.tolist(),
               "tolerances": {"amplitude": AMPLITUDE_TOLERANCE,
                              "phase_deg": PHASE_TOLERANCE_DEG}, **(extra or {})}
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")

    style.apply()
    fig, (ax, ax_g) = style.figure(nrows=2, height=4.6, sharex=True)
    ax_g.axvspan(t0, t1, color=style.COLORS["grey"], alpha=0.15, lw=0)
    ax_g.plot(t, 1e3 * ref_g, color=style.COLORS["black"], ls="--",
              label="absorption reference (linear theory at its gauge)")
    ax_g.plot(t, 1e3 * eta_g, color=style.OURS, label="SPH at the absorption gauge")
    ax_g.set_xlabel("t (s)")
    ax_g.set_ylabel("elevation (mm)")
    ax_g.set_title(f"At the paddle ({ds.attrs['paddle_gauge_distance_m']:.3g} m in front): "
                   f"measured / reference {gauge_ratio[0]:.2f}, {gauge_ratio[1]:.2f}; "
                   f"phase {gauge_phase[0]:+.0f}, {gauge_phase[1]:+.0f} deg")
    ax_g.legend(loc="lower left")
    ax.axvspan(t0, t1, color=style.COLORS["grey"], alpha=0.15, lw=0, label="analysis window")
    ax.plot(t, 1e3 * target(t, amplitudes), color=style.COLORS["black"], ls="--",
            label="target at x_c")
    ax.plot(t, 1e3 * eta, color=style.OURS, label=f"SPH gauge at x_c (dx = {args.dx:g} m)")
    ax.set_ylabel("elevation (mm)")
    ax.set_title(f"Coupling{label}, bichromatic target at x_c = {X_COUPLING:g} m: amplitude ratios "
                 f"{ratio[0]:.2f}, {ratio[1]:.2f}; phase errors {phase_error[0]:+.0f}, "
                 f"{phase_error[1]:+.0f} deg")
    ax.legend(loc="lower left")
    style.save(fig, out / "coupling")
    return summary


if __name__ == "__main__":
    sys.exit(main())
