"""Split-versus-fine comparison of the breakwater wall force (docs/refinement.md).

    python benchmarks/refinement_compare.py --period 1.3 --window 9.6 14 \
        split=split/forces.nc fine=fine/forces.nc coarse=coarse/forces.nc

Per run: wall seconds (the run's own count), mean/std of the per-wave 1st and 2nd maxima of
the panel force (sphflume.analysis.peaks, raw and 10 Hz low-passed) over the window, and the
relative difference of each mean from the run named ``fine`` (or the last one). With
``--windows START END STEP``, per window of that length: the mean wall force, the flume level
(`flume_level`), the mean of the gauges' mean elevations, the wave height (largest minus
smallest elevation) at the gauges ``toe`` and ``wall``, and the mean paddle position.
"""
from __future__ import annotations

import argparse

import numpy as np
import xarray as xr

from sphflume.analysis.case import uniform_series
from sphflume.analysis.peaks import case_statistics, wave_maxima


def statistics(path, period, window, lowpass_hz):
    ds = xr.open_dataset(path, decode_timedelta=False)
    t, f = uniform_series(ds.time.values, ds.wall_force.isel(panel=0).values.astype(float),
                          ds.attrs.get("sampling_rate_hz"))
    out = {"wall_seconds": float(ds.attrs["wall_seconds"]), "n_fluid": int(ds.attrs["n_fluid"]),
           "steps": int(ds.attrs["steps"])}
    for label, cut in (("raw", None), (f"lp{lowpass_hz:g}", lowpass_hz)):
        per_wave = wave_maxima(t, f, period, tuple(window), lowpass_hz=cut)
        stats = case_statistics(per_wave).set_index("maximum")
        for name in ("first", "second"):
            if name in stats.index:
                out[f"{label}_{name}_mean"] = float(stats.loc[name, "mean_N"])
                out[f"{label}_{name}_std"] = float(stats.loc[name, "std_N"])
                out[f"{label}_{name}_n"] = int(stats.loc[name, "n_waves"])
    return out


def window_table(path, start, end, step):
    """Rows of per-window means (see the module docstring) for one run."""
    with xr.open_dataset(path, decode_timedelta=False) as ds:  # each series read once
        t = ds.time.values
        gauges = [str(g) for g in ds.gauge.values]
        elevation = ds.gauge_elevation.values
        force = ds.wall_force.values[0]
        level = ds.flume_level.values
        paddle = ds.paddle_position.values
    rows = []
    for a in np.arange(start, end - 1e-9, step):
        sel = (t >= a) & (t < a + step)
        if not sel.any():
            continue
        eta = elevation[:, sel]
        row = {"window": f"{a:.1f}-{a + step:.1f}",
               "force_N": float(np.mean(force[sel])),
               "level_mm": 1e3 * float(np.mean(level[sel])),
               "gauge_mean_mm": 1e3 * float(np.mean(np.nanmean(eta, axis=1))),
               "paddle_mm": 1e3 * float(np.mean(paddle[sel]))}
        for name in ("toe", "wall"):
            if name in gauges:
                e = eta[gauges.index(name)]
                row[f"H_{name}_mm"] = 1e3 * float(np.nanmax(e) - np.nanmin(e))
        rows.append(row)
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--period", type=float, default=1.3)
    ap.add_argument("--window", type=float, nargs=2, required=True)
    ap.add_argument("--lowpass", type=float, default=10.0)
    ap.add_argument("--per-wave", action="store_true", help="also print every wave's maxima")
    ap.add_argument("--windows", type=float, nargs=3, metavar=("START", "END", "STEP"),
                    help="also print per-window means (force, level, gauges, wave heights)")
    ap.add_argument("runs", nargs="+", help="name=forces.nc")
    args = ap.parse_args(argv)
    runs = dict(r.split("=", 1) for r in args.runs)
    stats = {name: statistics(path, args.period, args.window, args.lowpass)
             for name, path in runs.items()}
    ref = stats.get("fine", list(stats.values())[-1])
    keys = [k for k in ref if k.endswith("_mean")]
    for name, s in stats.items():
        print(f"{name}: wall {s['wall_seconds']:.1f} s ({ref['wall_seconds'] / s['wall_seconds']:.2f}x"
              f" less than fine), {s['n_fluid']} fluid particles at the end, {s['steps']} steps")
        for k in keys:
            if k in s:
                std = s[k.replace('_mean', '_std')]
                n = s[k.replace('_mean', '_n')]
                diff = 100.0 * (s[k] - ref[k]) / ref[k]
                print(f"    {k:>16s} {s[k]:8.1f} N/m (std {std:6.1f}, {n} waves)  {diff:+6.1f} %")
        if args.per_wave:
            for label, cut in (("raw", None), ("lp", args.lowpass)):
                ds = xr.open_dataset(runs[name], decode_timedelta=False)
                t, f = uniform_series(ds.time.values,
                                      ds.wall_force.isel(panel=0).values.astype(float),
                                      ds.attrs.get("sampling_rate_hz"))
                pw = wave_maxima(t, f, args.period, tuple(args.window), lowpass_hz=cut)
                for _, row in pw.iterrows():
                    print(f"      {label:3s} wave at {row.t_start:6.2f} s: 1st {row.F_first:7.1f} "
                          f"at {row.t_first:6.3f} s, 2nd {row.F_second:7.1f} at {row.t_second:6.3f} s")
        if args.windows:
            for row in window_table(runs[name], *args.windows):
                print("      " + "  ".join(f"{k} {v:.1f}" if isinstance(v, float) else f"{k} {v}"
                                         for k, v in row.items()))


if __name__ == "__main__":
    main()
