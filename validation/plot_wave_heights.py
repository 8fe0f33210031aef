"""Wave height along the flume from several regular-wave checks, on one figure.

    python validation/plot_wave_heights.py A_gauges.csv B_gauges.csv ... --labels A B ...
        [--target 0.06] [--band 2.1 4.0] [--paired] -o heights.png

Each CSV is a `regular_wave.py` gauges table (x_m, height_m, ...); the target height and the
judged band (issue #4: 1-2 wavelengths from the paddle) are drawn with them. Writes the PNG
and a PDF beside it.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import pandas as pd

from sphflume.plots import style


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("gauges", nargs="+", type=Path, help="regular_wave.py gauges CSVs")
    ap.add_argument("--labels", nargs="+", default=None, help="one per CSV (default: names)")
    ap.add_argument("--target", type=float, default=0.06, help="target height H, m")
    ap.add_argument("--band", type=float, nargs=2, default=None, metavar=("X0", "X1"),
                    help="the judged band, m (shaded)")
    ap.add_argument("--tolerance", type=float, default=0.07, help="relative, shaded about H")
    ap.add_argument("--paired", action="store_true",
                    help="consecutive CSVs in pairs: one colour per pair, the second dashed")
    ap.add_argument("--title", default=None)
    ap.add_argument("-o", "--output", type=Path, required=True, help="PNG to write")
    args = ap.parse_args(argv)
    labels = args.labels or [p.stem for p in args.gauges]
    if len(labels) != len(args.gauges):
        ap.error(f"--labels: {len(labels)} labels for {len(args.gauges)} CSVs")
    tables = []
    for path in args.gauges:
        try:
            table = pd.read_csv(path)
        except (OSError, pd.errors.ParserError) as exc:
            ap.error(f"{path}: {exc}")
        if not {"x_m", "height_m"} <= set(table.columns):
            ap.error(f"{path}: needs columns x_m and height_m (has: {', '.join(table.columns)})")
        tables.append(table)

    fig, ax = style.figure(height=3.6)
    h = 1e3 * args.target
    ax.axhspan(h * (1 - args.tolerance), h * (1 + args.tolerance), color="0.9", zorder=0,
               label=f"H ± {100 * args.tolerance:g} %")
    ax.axhline(h, color="k", ls="--", lw=1, label=f"target H = {h:g} mm")
    if args.band is not None:
        ax.axvspan(*args.band, color="tab:orange", alpha=0.12, lw=0, label="judged band")
    colors = style.CYCLE
    for i, (table, label) in enumerate(zip(tables, labels)):
        color = colors[(i // 2 if args.paired else i) % len(colors)]
        dashed = args.paired and i % 2 == 1
        ax.plot(table.x_m, 1e3 * table.height_m, marker="s" if dashed else "o", ms=3, lw=1.2,
                ls="--" if dashed else "-", color=color, label=label)
    ax.set_xlabel("distance from the paddle x (m)")
    ax.set_ylabel("wave height 2|Z| (mm)")
    if args.title:
        ax.set_title(args.title)
    ax.legend(fontsize=8, ncol=2)
    png, pdf = style.save(fig, args.output)
    print(f"wrote {png} and {pdf}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
