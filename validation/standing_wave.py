"""Wall probes on the face against 1 dx into the fluid under a standing wave (issue #7, honest
numbers): which reading of the dynamic wall force agrees with linear theory, and with itself
as dx shrinks.

A flat flume (h = 0.326 m, T = 1.3 s, H = 0.06 m, first-order piston with active absorption)
ends in a vertical wall 2.5 m from the paddle, which reflects the wave: in front of the wall
a standing wave (antinode at the wall). Two force panels on the end wall read one particle
field: `wall` (probes on the face, the default) and `wall_1dx` (the same probes 1 dx into the
fluid, the default before 2026-12-24). Over a window of whole periods, per run and panel:

- F1, the amplitude of the wall force at omega (least-squares harmonic fit), against linear
  theory from the measured elevation at the wall: F1 = rho0 g |eta_w| tanh(k h) / k (the
  pressure of linear waves, p = rho0 g eta cosh k(z + h) / cosh k h, integrated over the
  depth; Dean & Dalrymple 1991, ch. 4). |eta_w| comes from gauges 2 dx ... 0.3 m in front of
  the wall, separated into an incident and a reflected wave (Mansard & Funke 1980,
  waves.reflection.separate) whose envelope is evaluated at the wall: it holds whatever the
  wave lost on its way, so the ratio tests the pressure reading, not the wave making;
- the mean force over the window and before the wave reaches the wall (0.3-1.2 s) against the
  hydrostatic force (a standing wave raises the mean force by a second-order amount:
  reported, not judged);
- the mean of the per-period maxima of the low-passed (10 Hz) force.

And the same flume in still water (``still_dx*``, paddle amplitude 1e-6 m, 6 s): the mean wall
force over 0.3-6 s (two periods of the flume's seiche, 2 L / sqrt(g h) = 2.8 s) against the
hydrostatic force, the mean elevation at the gauges, and the mean probe pressure against
rho0 g (h - z) at the lowest probe, near the bed, and at mid-depth: what the still water
itself reads on a full-depth wall.

    python validation/standing_wave.py --run [--dx 0.03 0.02 0.014 0.01] [--jobs 2]
    python validation/standing_wave.py             # tabulate what --out holds

Writes under --out (default validation/out/standing_wave) two directories per dx (dx*/ and
still_dx*/: scene.yaml, forces.nc, run.log) and standing_wave.csv, still_wall.csv,
standing_wave.md / .png.
"""
from __future__ import annotations

import argparse
import math
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr
import yaml

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from face_probes import PANELS, add_1dx_panel  # noqa: E402  (the face panel and its 1 dx copy)
from time_step import run_scene  # noqa: E402  (sphflume run, one thread, --resume, run.log)

DEPTH, HEIGHT, PERIOD = 0.326, 0.06, 1.3
LENGTH = 2.5                       #: m, paddle rest position to the end wall
END_TIME = 13.0
PERIODS_IN_WINDOW = 4              #: the window: the last 4 periods of the run
WALL_GAUGES = (0.05, 0.1, 0.15, 0.2, 0.25, 0.3)   #: m from the wall (and 2 dx)
DX = (0.03, 0.02, 0.014, 0.01)
LOWPASS_HZ = 10.0
#: s: before anything the paddle makes reaches the wall (2.5 m at sqrt(g h) = 1.79 m/s: 1.4 s)
STILL_WINDOW = (0.3, 1.2)
STILL_END_TIME = 6.0     #: s: the still flume's run
STILL_AVERAGE = (0.3, 6.0)
FACE_TOLERANCE = 0.05   #: exit code: F1 of the face panel at the finest dx within 5 % of theory


def window() -> tuple[float, float]:
    return END_TIME - PERIODS_IN_WINDOW * PERIOD, END_TIME


def run_dir(out: Path, dx: float, still: bool = False) -> Path:
    return out / f"{'still_' if still else ''}dx{dx:g}"


def write_case(where: Path, dx: float, still: bool = False) -> Path:
    """The flume's scene with gauges in front of the end wall and its two panels (``still``:
    a paddle amplitude of 1e-6 m, run for STILL_END_TIME)."""
    from sphflume.scene import write_scene
    from sphflume.scene.breakwater import flat_flume

    length = round(LENGTH / dx) * dx
    gauges = [length - s for s in (2.0 * dx,) + WALL_GAUGES]
    scene = flat_flume(DEPTH, 1e-6 if still else HEIGHT, PERIOD, dx, length=length,
                       end_time=STILL_END_TIME if still else END_TIME, gauge_x=gauges,
                       name=f"{'still_flume' if still else 'standing_wave'}_dx{dx:g}",
                       warn=False)
    path = where / "scene.yaml"
    write_scene(scene, path)
    doc = yaml.safe_load(path.read_text())
    crest = max(z for _, z in doc["walls"][0]["vertices"])
    panel = {"name": "wall", "start": [length, 0.0], "end": [length, crest], "offset": 0.0}
    doc["force_panels"] = [panel]
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    add_1dx_panel(path, dx)
    return path


def run_case(out: Path, dx: float, still: bool = False) -> Path:
    where = run_dir(out, dx, still)
    where.mkdir(parents=True, exist_ok=True)
    if (where / "forces.nc").exists():
        return where
    if run_scene(where, write_case(where, dx, still)) != 0:
        raise RuntimeError(f"{where}: the run failed (see {where / 'run.log'})")
    return where


def linear_force_amplitude(elevation_amplitude: float, k: float, depth: float,
                           rest_density: float = 1000.0, g: float = 9.81) -> float:
    """Dynamic wall force amplitude of linear waves, rho0 g |eta_w| tanh(k h) / k (N/m).

    The linear wave pressure rho0 g eta cosh k(z + h) / cosh k h (Dean & Dalrymple 1991,
    eq. 4.20) integrated from the bed to the still-water level.
    """
    return rest_density * g * elevation_amplitude * math.tanh(k * depth) / k


def case_rows(where: Path, dx: float) -> list[dict]:
    from sphflume.analysis.case import uniform_series
    from sphflume.analysis.peaks import lowpass
    from sphflume.waves.coupling import harmonic_amplitudes
    from sphflume.waves.dispersion import wavenumber
    from sphflume.waves.reflection import complex_amplitudes, separate

    k = float(wavenumber(PERIOD, DEPTH))
    lo, hi = window()
    with xr.open_dataset(where / "forces.nc", decode_timedelta=False) as ds:
        t = ds.time.values
        inside = (t >= lo) & (t < hi)   # whole periods: half open
        still = (t >= STILL_WINDOW[0]) & (t < STILL_WINDOW[1])
        x_gauges = ds.gauge_x.values
        length = float(x_gauges.max() + 2.0 * dx)
        eta = ds.gauge_elevation.values[:, inside]
        eta_wall = 0.5 * separate(eta, x_gauges, t[inside], PERIOD, DEPTH).envelope_height_at(
            length)
        gauge_2dx = float(abs(complex_amplitudes(eta, t[inside], PERIOD))[np.argmax(x_gauges)])
        harmonics = [n / PERIOD for n in (1, 2, 3)]   # fitted together: each its own amplitude
        theory = linear_force_amplitude(eta_wall, k, DEPTH)
        names = [str(p) for p in ds.panel.values]
        hydro = float(ds.hydrostatic_force.values[names.index("wall")])
        rows = []
        for panel in PANELS:
            force = ds.wall_force.values[names.index(panel)].astype(float)
            f1, f2, _ = np.abs(harmonic_amplitudes(t[inside], force[inside], harmonics)[0])
            tu, fu = uniform_series(t, force)   # the solver's sampling is uniform to a step
            smooth = lowpass(fu, tu, LOWPASS_HZ)
            tw = tu[(tu >= lo) & (tu < hi)]
            smooth = smooth[(tu >= lo) & (tu < hi)]
            maxima = [smooth[(tw >= lo + n * PERIOD) & (tw < lo + (n + 1) * PERIOD)].max()
                      for n in range(PERIODS_IN_WINDOW)]
            rows.append({
                "dx_m": dx, "panel": panel,
                "eta_wall_m": eta_wall,
                "gauge_2dx_amplitude_m": gauge_2dx,
                "mean_elevation_m": float(eta.mean()),
                "force_amplitude_N_per_m": f1,
                "linear_theory_N_per_m": theory,
                "force_amplitude_vs_theory": f1 / theory,
                "second_harmonic_N_per_m": f2,
                "mean_force_N_per_m": float(force[inside].mean()),
                "hydrostatic_N_per_m": hydro,
                "mean_force_vs_hydrostatic_pct": 100.0 * (force[inside].mean() / hydro - 1.0),
                "still_mean_force_vs_hydrostatic_pct": 100.0 * (force[still].mean() / hydro - 1.0),
                "lowpass_max_mean_N_per_m": float(np.mean(maxima)),
                "fluid_particles": int(ds.attrs["n_fluid"]),
                "steps": int(ds.attrs["steps"]),
                "wall_seconds": float(ds.attrs["wall_seconds"]),
            })
    return rows


def still_rows(where: Path, dx: float) -> list[dict]:
    """The still flume's mean wall force and probe pressures against hydrostatics."""
    lo, hi = STILL_AVERAGE
    with xr.open_dataset(where / "forces.nc", decode_timedelta=False) as ds:
        t = ds.time.values
        inside = (t >= lo) & (t < hi)
        names = [str(p) for p in ds.panel.values]
        hydro = float(ds.hydrostatic_force.values[names.index("wall")])
        pressure = ds.probe_pressure.values[:, inside].mean(axis=1)
        owner = ds.probe_panel.values.astype(str)
        z = ds.probe_z.values
        rows = []
        for panel in PANELS:
            force = ds.wall_force.values[names.index(panel), inside].astype(float)
            mine = owner == panel
            deficit = pressure[mine] - 1000.0 * 9.81 * (DEPTH - z[mine])
            zp = z[mine]
            lowest, middle = np.argmin(zp), np.argmin(np.abs(zp - 0.5 * DEPTH))
            rows.append({"dx_m": dx, "panel": panel, "hydrostatic_N_per_m": hydro,
                         "mean_force_N_per_m": float(force.mean()),
                         "mean_force_vs_hydrostatic_pct": 100.0 * (force.mean() / hydro - 1.0),
                         "mean_elevation_m": float(ds.gauge_elevation.values[:, inside].mean()),
                         "lowest_probe_z_m": float(zp[lowest]),
                         "lowest_probe_vs_hydrostatic_Pa": float(deficit[lowest]),
                         "mid_depth_probe_vs_hydrostatic_Pa": float(deficit[middle])})
    return rows


def tabulate(out: Path, dxs) -> pd.DataFrame:
    rows = [r for dx in dxs if (run_dir(out, dx) / "forces.nc").exists()
            for r in case_rows(run_dir(out, dx), dx)]
    return pd.DataFrame(rows)


def tabulate_still(out: Path, dxs) -> pd.DataFrame:
    rows = [r for dx in dxs if (run_dir(out, dx, True) / "forces.nc").exists()
            for r in still_rows(run_dir(out, dx, True), dx)]
    return pd.DataFrame(rows)


def still_markdown(table: pd.DataFrame) -> str:
    lo, hi = STILL_AVERAGE
    lines = ["", f"The same flume in still water, means over {lo:g}-{hi:g} s: the wall force "
             "against hydrostatic, the gauges' mean elevation, and the probe pressure against "
             "rho0 g (h - z) at the lowest probe and at mid-depth.", "",
             "| dx (mm) | panel | mean force vs hydrostatic | mean elevation (mm) | "
             "lowest probe (z, Pa off) | mid-depth probe (Pa off) |", "|---|---|---|---|---|---|"]
    for r in table.itertuples():
        lines.append(f"| {r.dx_m * 1000:g} | {r.panel} | {r.mean_force_vs_hydrostatic_pct:+.2f} % "
                     f"| {r.mean_elevation_m * 1000:+.1f} | {r.lowest_probe_z_m * 1000:.0f} mm, "
                     f"{r.lowest_probe_vs_hydrostatic_Pa:+.0f} | "
                     f"{r.mid_depth_probe_vs_hydrostatic_Pa:+.0f} |")
    return "\n".join(lines) + "\n"


def markdown(table: pd.DataFrame) -> str:
    lo, hi = window()
    lines = [f"Standing wave on a vertical wall (validation/standing_wave.py): h = {DEPTH:g} m, "
             f"T = {PERIOD:g} s, H = {HEIGHT:g} m, window {lo:g}-{hi:g} s ({PERIODS_IN_WINDOW} "
             "periods). F1: the wall force's amplitude at omega; theory: rho0 g |eta_w| tanh(kh)/k "
             "from the elevation fitted at the wall.", "",
             "| dx (mm) | panel | \\|eta_w\\| (mm) | F1 (N/m) | theory (N/m) | F1 / theory | "
             "F2 (N/m) | mean force vs hydrostatic (before the wave) | mean elevation at the wall gauges (mm) | "
             "low-passed max (N/m) | particles | steps | wall (s) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in table.itertuples():
        lines.append(f"| {r.dx_m * 1000:g} | {r.panel} | {r.eta_wall_m * 1000:.1f} | "
                     f"{r.force_amplitude_N_per_m:.1f} | {r.linear_theory_N_per_m:.1f} | "
                     f"{r.force_amplitude_vs_theory:.3f} | {r.second_harmonic_N_per_m:.1f} | "
                     f"{r.mean_force_vs_hydrostatic_pct:+.2f} % "
                     f"({r.still_mean_force_vs_hydrostatic_pct:+.2f} %) | "
                     f"{r.mean_elevation_m * 1000:+.1f} | {r.lowpass_max_mean_N_per_m:.1f} | "
                     f"{r.fluid_particles:,} | {r.steps:,} | {r.wall_seconds:.0f} |")
    return "\n".join(lines) + "\n"


def figure(table: pd.DataFrame, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from sphflume.plots import style

    style.apply()
    fig, ax = plt.subplots(figsize=(5.5, 3.6))
    for panel, label in zip(PANELS, ("on the face (default)", "1 dx into the fluid")):
        part = table[table.panel == panel].sort_values("dx_m")
        ax.plot(part.dx_m * 1000, part.force_amplitude_vs_theory, "o-", label=label)
    ax.axhline(1.0, color="0.4", lw=0.8, ls="--")
    ax.set_xlabel("dx (mm)")
    ax.set_ylabel("F1 / linear theory from eta at the wall")
    ax.set_title("Standing wave: wall force amplitude", fontsize=10)
    ax.legend(frameon=False)
    fig.tight_layout()
    for ext in ("png", "pdf"):
        fig.savefig(path.with_suffix(f".{ext}"), dpi=150)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--run", action="store_true", help="run the missing cases first")
    ap.add_argument("--dx", type=float, nargs="+", default=list(DX), help="m")
    ap.add_argument("--jobs", type=int, default=2, help="runs side by side (one thread each)")
    ap.add_argument("--out", type=Path, default=HERE / "out" / "standing_wave")
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    if args.run:
        # the finest first: it takes longest
        with ThreadPoolExecutor(args.jobs) as pool:
            jobs = [(dx, still) for still in (False, True) for dx in sorted(args.dx)]
            list(pool.map(lambda job: run_case(args.out, *job), jobs))
    table = tabulate(args.out, args.dx)
    if table.empty:
        print(f"no runs under {args.out}: run with --run first", file=sys.stderr)
        return 1
    table.to_csv(args.out / "standing_wave.csv", index=False)
    still = tabulate_still(args.out, args.dx)
    text = markdown(table)
    if not still.empty:
        still.to_csv(args.out / "still_wall.csv", index=False)
        text += still_markdown(still)
    (args.out / "standing_wave.md").write_text(text)
    figure(table, args.out / "standing_wave.png")
    print(text)
    finest = table[(table.panel == "wall") & (table.dx_m == table.dx_m.min())]
    ratio = float(finest.force_amplitude_vs_theory.iloc[0])
    ok = abs(ratio - 1.0) <= FACE_TOLERANCE
    print(f"face panel at dx = {finest.dx_m.iloc[0]:g} m: F1 / theory = {ratio:.3f} "
          f"({'within' if ok else 'NOT within'} {FACE_TOLERANCE:.0%})")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
