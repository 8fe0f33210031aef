"""Speed against error (issue #7): error of each quantity against the cost of the run, per case.

The cost axis is the work, particle-steps (fluid particles x time steps), which does not depend
on the machine's load; wall time = particle-steps x the ns per particle-step of the machine
(README "Cost"). The measured wall times are in the table.

Left: relative error against the finest run of the same case; right: against the paper's
SPHyCE value (dx = 3.97 mm). Log-log; one colour per case, one marker per quantity; each point
is labelled with its dx in mm. Input: :func:`sphflume.analysis.convergence.convergence_table`.
"""
from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.ticker import NullFormatter

from sphflume.plots import style

MARKERS = {"first_mean": "o", "second_mean": "s", "fmax_raw": "^", "fmax_lowpass": "v",
           "incident_height": "D"}
LABELS = {"first_mean": "mean 1st max", "second_mean": "mean 2nd max", "fmax_raw": "F_max raw",
          "fmax_lowpass": "F_max low-passed", "incident_height": "incident H at toe"}


def speed_against_error(table: pd.DataFrame, stem):
    """Draw the figure from a convergence table; writes stem.png and stem.pdf."""
    fig, axes = style.figure(1, 2, height=3.6, sharey=True)
    table = table.assign(cost=table.particle_steps.astype(float))
    cases = sorted(table.case.unique())
    colours = {c: style.CYCLE[i % len(style.CYCLE)] for i, c in enumerate(cases)}
    for ax, column, title in ((axes[0], "error_vs_finest", "against the finest run"),
                              (axes[1], "error_vs_paper", "against the paper (SPHyCE)")):
        for (case, quantity), g in table.groupby(["case", "quantity"]):
            g = g.sort_values("cost")
            err = np.abs(g[column].to_numpy(dtype=float))
            ok = np.isfinite(err) & (err > 0)
            if not ok.any():
                continue
            ax.plot(g.cost[ok], 100 * err[ok], marker=MARKERS[quantity],
                    color=colours[case], lw=0.8, alpha=0.85)
            if quantity == "first_mean":
                for t, e, dx in zip(g.cost[ok], 100 * err[ok], g.dx_m[ok]):
                    ax.annotate(f"{1e3 * dx:g}", (t, e), textcoords="offset points",
                                xytext=(3, 3), fontsize=6, color=colours[case])
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.xaxis.set_minor_formatter(NullFormatter())  # minor labels of a short decade overlap
        ax.set_xlabel("cost of the run (particle-steps)")
        ax.set_title(title)
    axes[0].set_ylabel("|relative error| (%)")
    handles = [axes[0].plot([], [], color=colours[c], lw=2)[0] for c in cases]
    handles += [axes[0].plot([], [], ls="", marker=m, color="k")[0] for m in MARKERS.values()]
    axes[1].legend(handles, cases + [LABELS[q] for q in MARKERS], fontsize=6.5,
                   loc="upper left", bbox_to_anchor=(1.02, 1.0))
    threads = sorted(set(table.threads.dropna().astype(int)))
    style.note(fig, f"Labels: dx in mm (mean 1st max). Threads per run: {threads}. The finest "
                    "run's own error is not shown (zero by construction).")
    return style.save(fig, stem)
