"""Cost projection (issue #7): projected hours per case at the paper's resolution.

One row per case, log hour axis: a bar per measured thread count, and the cluster range (the
measured efficiency held .. Amdahl's law, ``sphflume.analysis.cost``) as a line with end
marks; the paper's 143 h on one core as a dashed line. Input:
:func:`sphflume.analysis.cost.projection_table`.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from sphflume.analysis.cost import PAPER_HOURS
from sphflume.plots import style


def cost_projection(table: pd.DataFrame, cores: list[int], stem, note: str | None = None):
    """Draw the figure; writes stem.png and stem.pdf."""
    threads = sorted(int(c.split("_")[1]) for c in table.columns
                     if c.startswith("hours_") and c.endswith("_threads"))
    clusters = [c for c in cores if f"hours_{c}_cores_amdahl" in table]
    table = table.sort_values(["d_m", "H_m"], ignore_index=True)
    n = len(table)
    fig, ax = style.figure(height=1.5 + 0.28 * n)
    y = np.arange(n)
    bars = len(threads)
    width = 0.8 / max(bars + len(clusters), 1)
    colours = [style.COLORS[c] for c in ("blue", "sky", "green", "purple", "orange")]
    for i, k in enumerate(threads):
        ax.barh(y - 0.4 + (i + 0.5) * width, table[f"hours_{k}_threads"], height=width,
                color=colours[i % len(colours)],
                label=f"{k} thread{'s' if k > 1 else ''} (measured cost per particle-step)")
    for j, c in enumerate(clusters):
        yy = y - 0.4 + (bars + j + 0.5) * width
        low = table[f"hours_{c}_cores_efficiency_held"].to_numpy(dtype=float)
        high = table[f"hours_{c}_cores_amdahl"].to_numpy(dtype=float)
        colour = style.COLORS["red"] if j == 0 else style.COLORS["orange"]
        ax.hlines(yy, low, high, color=colour, lw=2.0,
                  label=f"{c} cores (projected: efficiency held .. Amdahl)")
        ax.plot(low, yy, "|", color=colour, ms=6)
        ax.plot(high, yy, "|", color=colour, ms=6)
    ax.axvline(PAPER_HOURS, color=style.PAPER, ls="--", lw=1.0,
               label=f"the paper: {PAPER_HOURS:g} h on one core (86,236 particles)")
    ax.set_yticks(y, [f"d = {d:.3f} m, H = {h:.2f} m" for d, h in zip(table.d_m, table.H_m)])
    ax.invert_yaxis()
    ax.set_xscale("log")
    dx = float(table.target_dx_m.iloc[0])
    end = float(table.target_end_time_s.iloc[0])
    ax.set_xlabel(f"hours to simulate {end:g} s at dx = {dx * 1e3:g} mm (projected)")
    fig.legend(loc="outside upper center", ncol=2, fontsize=6.5)
    style.note(fig, note)
    return style.save(fig, stem)
