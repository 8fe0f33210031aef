"""Per-block force series of a sphflume run with blocks: block_force_x and block_force_z
against time, one row per block, the still-water values as thin lines.

    python examples/plot_block_forces.py forces.nc -o block_forces.png
"""
from __future__ import annotations

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from sphflume.io import read_series  # noqa: E402


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("forces", help="forces.nc of a run with blocks")
    parser.add_argument("-o", "--output", default="block_forces.png")
    args = parser.parse_args(argv)
    ds = read_series(args.forces)
    names = [str(b) for b in ds["block"].values]
    fig, axes = plt.subplots(len(names), 1, figsize=(7.0, 1.6 * len(names) + 0.6),
                             sharex=True, squeeze=False)
    t = ds["time"].values
    for k, (ax, name) in enumerate(zip(axes[:, 0], names)):
        for axis, colour in (("x", "tab:blue"), ("z", "tab:red")):
            ax.plot(t, ds[f"block_force_{axis}"].values[k], color=colour, lw=0.6,
                    label=f"F{axis}")
            ax.axhline(float(ds[f"block_hydrostatic_force_{axis}"].values[k]), color=colour,
                       lw=0.5, ls="--")
        ax.set_ylabel(f"{name}\nN/m")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(loc="upper left", ncol=2, fontsize=8)
    axes[0, 0].set_title(f"{ds.attrs.get('case', '')}: force of the water on each block "
                         f"(dashed: still water)", fontsize=9)
    axes[-1, 0].set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
