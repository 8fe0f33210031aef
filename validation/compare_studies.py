"""Two runs of the whole study compared case by case (e.g. the quick profile with the
predictor-corrector and with Verlet: `resolution.integrator` in a copy of config/config.yaml).

    python validation/compare_studies.py RESULTS_A RESULTS_B [--labels PC Verlet] [-o OUT.md]

Reads each directory's cases/*/summary.json and forces.nc (as `make results` writes them) and
tabulates, per case present in both, the low-passed mean first and second maxima, the largest
raw force and the incident wave height at the toe (sphflume.analysis.convergence.QUANTITIES),
B against A, with each run's flume-mean level change over the window (summary.json
mean_level.flume_level_change_m; NaN where not recorded), wall time and escaped particles; then the median and largest
absolute changes. Wall times are only comparable when both studies ran on an equally loaded
machine. Prints Markdown; with -o also writes it, and a CSV beside it.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from sphflume.analysis.convergence import QUANTITIES, run_quantities


def case_row(summary: Path) -> dict:
    s = json.loads(summary.read_text())
    with xr.open_dataset(summary.parent / "forces.nc", decode_timedelta=False) as ds:
        escaped = int(ds.attrs.get("escaped_total", 0))
        integrator = str(ds.attrs.get("integrator", "predictor_corrector"))
    level = (s.get("mean_level") or {}).get("flume_level_change_m")
    return {**run_quantities(s), "wall_seconds": float(s["run"]["wall_seconds"]),
            "escaped": escaped, "n_fluid": int(s["run"]["n_fluid"]), "integrator": integrator,
            "level_mm": np.nan if level is None else 1000.0 * float(level)}


def compare(a: Path, b: Path) -> pd.DataFrame:
    rows = []
    for summary in sorted(a.glob("cases/*/summary.json")):
        case = summary.parent.name
        other = b / "cases" / case / "summary.json"
        if not other.exists():
            continue
        ra, rb = case_row(summary), case_row(other)
        row = {"case": case}
        for q in QUANTITIES:
            va, vb = ra[q], rb[q]
            row[f"{q}_a"], row[f"{q}_b"] = va, vb
            row[f"{q}_change"] = (vb / va - 1.0) if va and vb is not None else np.nan
        for k in ("wall_seconds", "escaped", "n_fluid", "integrator", "level_mm"):
            row[f"{k}_a"], row[f"{k}_b"] = ra[k], rb[k]
        rows.append(row)
    return pd.DataFrame(rows)


def markdown(df: pd.DataFrame, labels: tuple[str, str]) -> str:
    la, lb = labels
    shown = ("first_mean", "second_mean", "fmax_raw", "incident_height")
    head = (f"| case | 1st max {la} (N/m) | {lb} | " + " | ".join(f"Δ {q}" for q in shown)
            + f" | level {la} / {lb} (mm) | wall {la} (s) | {lb} | escaped {la} / {lb} |")
    lines = [head, "|" + "---|" * (7 + len(shown))]
    for _, r in df.iterrows():
        cells = [("–" if not np.isfinite(r[f"{q}_change"]) else f"{100 * r[f'{q}_change']:+.0f} %")
                 for q in shown]
        lines.append(f"| {r.case} | {r.first_mean_a:.0f} | {r.first_mean_b:.0f} | "
                     + " | ".join(cells) + f" | {r.level_mm_a:+.1f} / {r.level_mm_b:+.1f} | "
                     f"{r.wall_seconds_a:.0f} | {r.wall_seconds_b:.0f} | "
                     f"{r.escaped_a} / {r.escaped_b} |")
    lines.append("")
    for q in shown:
        ch = 100 * df[f"{q}_change"].abs()
        lines.append(f"- {q}: median |Δ| {np.nanmedian(ch):.1f} %, largest {np.nanmax(ch):.0f} %")
    lines.append(f"- flume-mean level change over the window (median): {la} "
                 f"{np.nanmedian(df.level_mm_a):+.1f} mm, {lb} {np.nanmedian(df.level_mm_b):+.1f} mm")
    lines.append(f"- wall time in all: {la} {df.wall_seconds_a.sum():.0f} s, "
                 f"{lb} {df.wall_seconds_b.sum():.0f} s")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a", type=Path, help="results directory A (the reference)")
    ap.add_argument("b", type=Path, help="results directory B")
    ap.add_argument("--labels", nargs=2, default=("A", "B"))
    ap.add_argument("-o", "--output", type=Path, default=None, help="Markdown file to write")
    args = ap.parse_args(argv)
    df = compare(args.a, args.b)
    if df.empty:
        print(f"no case has a summary.json under both {args.a}/cases and {args.b}/cases",
              file=sys.stderr)
        return 1
    md = markdown(df, tuple(args.labels))
    print(md)
    if args.output:
        args.output.parent.mkdir(parents=True, exist_ok=True)
        args.output.write_text(md)
        df.to_csv(args.output.with_suffix(".csv"), index=False)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
