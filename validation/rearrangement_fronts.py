"""Surface waves that a still flume makes by itself: the lattice's rearrangement fronts.

A flat flume (h = 0.326 m, 8.225 m long rounded to a multiple of dx: the regular-wave check's
flume with gauges to 4.1 m) in still water, the paddle at rest with its active absorption on (``--no-absorption``: held
still), gauges every 0.2 m over the whole length. Each ``--jitter`` value is one run with
``numerics.lattice_jitter`` set to it (0: the plain square lattice). Reported per run: the
elevation's amplitude at the regular-wave check's frequency (T = 1.3 s) over the last two
periods, fitted per gauge (mean over the gauges and over 0.5-4.1 m, the regular-wave check's
gauges), the rms elevation after 1 s, the flume-mean level's change and the largest elevation
within 1 m of either end at 1.2 s (the fronts' first waves). The figure shows each run's
elevation against x and t: the plain lattice's waves start at both end walls and cross the
flume (validation/README.md, "The lattice's rearrangement fronts").

Usage: python validation/rearrangement_fronts.py [--dx 0.025] [--jitter 0 0.02]
                                                 [--end-time 8.94] [--no-absorption]
                                                 [--physics KEY=VALUE ...]
                                                 [--threads N] [--out validation/out/fronts]
Writes jitter<J>/scene.yaml and forces.nc, fronts.csv, summary.json and fronts.png (and .pdf).
"""
from __future__ import annotations

import argparse
import json
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from sphflume.plots import style
from sphflume.scene import write_scene
from sphflume.scene.breakwater import flat_flume
from sphflume.validation.waves import (add_field_argument, harmonic_amplitudes, key_values,
                                       run_flume)

DEPTH, PERIOD, LENGTH = 0.326, 1.3, 8.225
GAUGES = np.round(np.arange(0.3, 8.1 + 1e-9, 0.2), 6)
NEAR_GAUGES = (0.5, 4.1)  # the regular-wave check's gauges


def flume_length(dx):
    """LENGTH rounded to a multiple of dx, so that the end wall lies on a lattice cell boundary
    as the paddle does (the checks' flumes are sized so too): a wall a quarter dx off the lattice
    starts a wave of its own (10 mm at dx = 20 mm, 1.2 s, with 8.225 m)."""
    return round(LENGTH / dx) * dx


def front_metrics(t, x, eta, level, period=PERIOD, first_wave_time=1.2):
    """Per-run figures of a still flume's gauge records ``eta`` (gauges, t; m).

    Amplitude |Z| at 1/period over the last two periods (least squares per gauge), rms
    elevation after 1 s, level change from the first sample to the last, largest |eta| within
    1 m of either end at ``first_wave_time``.
    """
    window = t >= t[-1] - 2.0 * period
    z = np.abs(harmonic_amplitudes(t[window], eta[:, window], [1.0 / period])[:, 0])
    near = (x >= NEAR_GAUGES[0] - 1e-9) & (x <= NEAR_GAUGES[1] + 1e-9)
    ends = (x < x.min() + 1.0) | (x > x.max() - 1.0)
    i_first = int(np.argmin(np.abs(t - first_wave_time)))
    return {"amplitude_at_omega_mm": 1e3 * float(z.mean()),
            "amplitude_at_omega_0.5_4.1_mm": 1e3 * float(z[near].mean()),
            "rms_elevation_mm": 1e3 * float(eta[:, t > 1.0].std(axis=1).mean()),
            "level_change_mm": 1e3 * float(level[-1] - level[0]),
            "largest_end_elevation_at_1.2s_mm": 1e3 * float(np.abs(eta[ends, i_first]).max())}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.025)
    ap.add_argument("--jitter", type=float, nargs="+", default=[0.0, 0.02])
    ap.add_argument("--end-time", type=float, default=8.94)
    ap.add_argument("--no-absorption", action="store_true")
    add_field_argument(ap, "physics", "a physics field of the scene (YAML value), e.g. "
                                      "settle_time=2; repeatable")
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--out", type=Path, default=Path("validation/out/fronts"))
    args = ap.parse_args(argv)
    physics = key_values(ap, "--physics", args.physics)
    if args.end_time <= 2.0 * PERIOD + 1.0:
        ap.error(f"--end-time: {args.end_time:g} s leaves no two periods after 1 s "
                 f"(allowed: > {2.0 * PERIOD + 1.0:g})")
    args.out.mkdir(parents=True, exist_ok=True)
    # the paddle's 1 um "wave" is still water on purpose: not the loader's H/dx warning
    warnings.filterwarnings("ignore", message=r".*H/dx = .* the wave is resolved by too few")
    rows, records = [], {}
    for jitter in args.jitter:
        run_dir = args.out / f"jitter{jitter:g}"
        scene = flat_flume(DEPTH, 1e-6, PERIOD, args.dx, length=flume_length(args.dx),
                           end_time=args.end_time,
                           absorption=not args.no_absorption,
                           drift_correction=not args.no_absorption, gauge_x=GAUGES.tolist(),
                           numerics={"lattice_jitter": jitter}, physics=physics or None,
                           warn=False)
        path = write_scene(scene, run_dir / "scene.yaml")
        _, result, wall = run_flume(path, run_dir / "forces.nc", args.threads,
                                    label=f"jitter {jitter:g} dx: ")
        with xr.open_dataset(result.forces_path, decode_timedelta=False) as ds:
            t, x = ds.time.values, ds.gauge_x.values
            eta, level = ds.gauge_elevation.values.astype(float), ds.flume_level.values
        row = {"jitter_dx": jitter, **front_metrics(t, x, eta, level), "steps": result.steps,
               "wall_s": wall}
        rows.append(row)
        records[jitter] = (t, x, eta)
        print(", ".join(f"{k} {v:.4g}" for k, v in row.items()), flush=True)
    table = pd.DataFrame(rows)
    table.to_csv(args.out / "fronts.csv", index=False, float_format="%.5g")
    summary = {"dx_m": args.dx, "depth_m": DEPTH, "flume_length_m": flume_length(args.dx),
               "period_s": PERIOD, "absorption": not args.no_absorption,
               "end_time_s": args.end_time, "physics": physics, "runs": rows}
    (args.out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")

    fig, axes = style.figure(1, len(rows), height=4.2, width=4.6 * len(rows), squeeze=False,
                             sharey=True)
    for ax, row in zip(axes[0], rows):
        t, x, eta = records[row["jitter_dx"]]
        mesh = ax.pcolormesh(t, x, 1e3 * eta, cmap="RdBu_r", vmin=-5, vmax=5, shading="auto",
                             rasterized=True)
        ax.set_xlabel("time t (s)")
        ax.set_title(f"lattice jitter {row['jitter_dx']:g} dx: {row['amplitude_at_omega_mm']:.2f}"
                     f" mm at T = {PERIOD:g} s", fontsize=9)
    axes[0][0].set_ylabel("distance from the paddle x (m)")
    fig.colorbar(mesh, ax=axes[0].tolist(), label="elevation (mm)")
    fig.suptitle(f"Still flume h = {DEPTH:g} m, dx = {args.dx * 1e3:g} mm, paddle "
                 f"{'held' if args.no_absorption else 'absorbing'}: the waves the fluid makes "
                 f"by itself", fontsize=10)
    style.save(fig, args.out / "fronts")
    print(f"wrote {args.out / 'fronts.csv'}, summary.json, fronts.png")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
