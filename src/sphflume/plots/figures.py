"""One function per figure kind (see :mod:`sphflume.plots.plan` for the figure list).

Every function reads netCDF / CSV / JSON files, writes ``out.png`` and ``out.pdf`` and returns
their paths. Missing cases never raise: the figure is drawn with what exists and a note at the
bottom names what was skipped.

Snapshots at the force maxima (Figs 6-9, 15-17). The instants of the maxima are known only after
a run, so the scene asks the solver for a dense snapshot window over the last period(s) of the
run (config ``snapshots``: every 0.02 s over the final period by default; the workflow's scene
rule sets it). :func:`snapshots_at_maxima` takes the last wave of the per-wave table whose
1st maximum lies inside that window and shows, for its 1st and 2nd maxima, the snapshot nearest
in time, printing the time offset (at most half the snapshot interval when the maximum lies in
the window). A rerun from a checkpoint at the exact instants would be sharper but needs a second
solver job per case; the dense window costs only disk space (N_particles x 6 x 8 bytes per
snapshot).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

from sphflume.plots import style

__all__ = ["domain_sketch", "force_series", "maxima_vs", "one_period", "snapshots_at_maxima",
           "formulas_vs", "proverbs_map", "reflection_heights", "draw", "read_case_inputs"]


# --------------------------------------------------------------------------- helpers
def _exists(path) -> bool:
    return path is not None and Path(path).is_file() and Path(path).stat().st_size > 0


def _open(path):
    from sphflume.analysis.case import open_forces

    return open_forces(path)


def _load_scene(path):
    from sphflume.scene import load_scene

    return load_scene(path, warn=False)


def _summaries(paths) -> list[dict]:
    from sphflume.analysis.tables import load_summaries

    return load_summaries([p for p in paths if _exists(p)])


def _label(s: dict) -> str:
    c = s["case"]
    return f"d = {c['d_m']:.3f} m, H = {c['H_m']:.2f} m"


def _get(d, *keys):
    for k in keys:
        if not isinstance(d, dict) or d.get(k) is None:
            return float("nan")
        d = d[k]
    return d


def _wall_force(path, panel=None):
    ds = _open(path)
    names = [str(p) for p in np.atleast_1d(ds["panel"].values)]
    panel = panel or ("wall" if "wall" in names else names[0])
    from sphflume.analysis.case import uniform_series

    rate = ds.attrs.get("sampling_rate_hz")
    t, f = uniform_series(ds["time"].values, ds["wall_force"].sel(panel=panel).values,
                          float(rate) if rate is not None else None)
    f_hs = float(ds["hydrostatic_force"].sel(panel=panel).values) \
        if "hydrostatic_force" in ds else float("nan")
    attrs = dict(ds.attrs)
    return t, f, f_hs, attrs


def _lowpass(t, f, cutoff):
    from sphflume.analysis.peaks import lowpass

    if cutoff is None:
        return None
    try:
        return lowpass(f, t, cutoff)
    except ValueError:
        return None


def _per_wave(path, signal="raw") -> pd.DataFrame:
    if not _exists(path):
        return pd.DataFrame()
    df = pd.read_csv(path)
    return df[df["signal"] == signal] if "signal" in df else df


def _empty(ax, text):
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes,
            color=style.COLORS["grey"])
    ax.set_xticks([])
    ax.set_yticks([])


# --------------------------------------------------------------------------- Fig 1
def _fluid_polygon(scene):
    """Still-water polygon from the paddle to where the wall rises above the still water."""
    swl = scene.water_level
    x0 = scene.paddle.x0 if scene.paddle else scene.fluid[0].x_min
    pts = [(x0, 0.0)]
    verts = np.vstack([w.array() for w in scene.walls])
    for (xa, za), (xb, zb) in zip(verts[:-1], verts[1:]):
        if xb < x0:
            continue
        if zb >= swl > za:
            frac = (swl - za) / (zb - za)
            pts.append((xa + frac * (xb - xa), swl))
            break
        if xb >= x0:
            pts.append((max(xb, x0), zb))
    pts.append((x0, swl))
    pts[0] = (x0, float(np.interp(x0, verts[:, 0], verts[:, 1])))
    return np.array(pts)


def _dim(ax, a, b, text, offset=(0, 0), color="k", fontsize=7):
    ax.annotate("", xy=b, xytext=a, arrowprops=dict(arrowstyle="<->", lw=0.7, color=color,
                                                   shrinkA=0, shrinkB=0))
    ax.text(0.5 * (a[0] + b[0]) + offset[0], 0.5 * (a[1] + b[1]) + offset[1], text,
            ha="center", va="center", fontsize=fontsize, color=color,
            bbox=dict(fc="white", ec="none", pad=0.5, alpha=0.8))


def domain_sketch(scene_yaml, out, *, title="Numerical flume", note_text=None):
    """Fig 1: walls, still water, paddle, gauges, probes, force panel, Shepard region and the
    main dimensions, all read from a resolved scene YAML."""
    fig, ax = style.figure(height=3.4)
    if not _exists(scene_yaml):
        _empty(ax, "scene file missing")
        style.note(fig, note_text)
        return style.save(fig, out)
    scene = _load_scene(scene_yaml)
    swl = scene.water_level
    walls = [w.array() for w in scene.walls]
    z_base = -0.04 * max(v[:, 1].max() for v in walls)
    water = _fluid_polygon(scene)
    ax.fill(water[:, 0], water[:, 1], color=style.COLORS["sky"], alpha=0.35, lw=0,
            label="water at rest")
    for v in walls:
        poly = np.vstack([v, [v[-1, 0], z_base], [v[0, 0], z_base]])
        ax.fill(poly[:, 0], poly[:, 1], color="0.8", lw=0, zorder=1)
        ax.plot(v[:, 0], v[:, 1], color="k", lw=1.5, zorder=3)
    x_end = max(v[:, 0].max() for v in walls)
    ax.plot([water[:, 0].min(), water[:, 0].max()], [swl, swl], color=style.COLORS["blue"],
            lw=0.8, ls="--", label="still-water level")
    ztop = max(v[:, 1].max() for v in walls)
    if scene.shepard_region is not None:
        r = scene.shepard_region
        xa = r.x_min if r.x_min is not None else walls[0][:, 0].min()
        xb = r.x_max if r.x_max is not None else x_end
        ax.axvspan(xa, xb, color=style.COLORS["yellow"], alpha=0.25, lw=0,
                   label=f"Shepard filter region (x > {xa:.3f} m)")
    if scene.paddle is not None:
        p = scene.paddle
        ax.plot([p.x0, p.x0], [p.z_min, p.z_max], color=style.COLORS["red"], lw=3,
                solid_capstyle="butt", label="piston paddle", zorder=4)
        try:
            stroke = scene.make_paddle().stroke
            _dim(ax, (p.x0 - stroke / 2, p.z_max + 0.03 * ztop),
                 (p.x0 + stroke / 2, p.z_max + 0.03 * ztop), f"S = {stroke:.3f} m",
                 offset=(0.35, 0), color=style.COLORS["red"])
        except Exception:  # noqa: BLE001 - the stroke is decoration only
            pass
    for i, gg in enumerate(scene.gauges):
        refl = gg.name.startswith("ref")
        color = style.COLORS["purple"] if refl else style.COLORS["green"]
        ax.plot([gg.x, gg.x], [swl - 0.35 * swl, swl + 0.3 * (ztop - swl)], color=color,
                lw=0.9, label=None)
        ax.text(gg.x, swl + 0.32 * (ztop - swl) + (0.06 * ztop if i % 2 else 0), gg.name,
                rotation=90, ha="center", va="bottom", fontsize=6, color=color)
    ax.plot([], [], color=style.COLORS["green"], lw=0.9, label="free-surface gauges")
    if any(gg.name.startswith("ref") for gg in scene.gauges):
        ax.plot([], [], color=style.COLORS["purple"], lw=0.9, label="reflection gauges")
    if scene.probes:
        ax.plot([p.x for p in scene.probes], [p.z for p in scene.probes], "o", ms=3,
                color=style.COLORS["orange"], label="pressure probes", zorder=5)
    for fp in scene.force_panels:
        ax.plot([fp.start[0], fp.end[0]], [fp.start[1], fp.end[1]], color=style.COLORS["red"],
                lw=3, alpha=0.7, zorder=4, label=f"force panel '{fp.name}'")
    # dimensions: still-water depth, toe distance, mound, berm, wall crest
    bed = walls[0]
    x_toe = next((x for (x, z), (_, z2) in zip(bed[:-1], bed[1:]) if z == 0 and z2 > 0), None)
    x_paddle = scene.paddle.x0 if scene.paddle else 0.0
    _dim(ax, (x_paddle + 0.25, 0), (x_paddle + 0.25, swl), f"d = {swl:.3f} m", offset=(0.28, 0))
    if x_toe is not None:
        _dim(ax, (x_paddle, 0.18 * swl), (x_toe, 0.18 * swl),
             f"toe at {x_toe - x_paddle:.2f} m from the paddle")
    if scene.force_panels:
        fp = scene.force_panels[0]
        xw, zb, zc = fp.start[0], min(fp.start[1], fp.end[1]), max(fp.start[1], fp.end[1])
        if x_toe is not None:
            _dim(ax, (x_toe - 0.12, 0), (x_toe - 0.12, zb), f"mound\n{zb:.3f} m",
                 offset=(-0.17, 0))
        _dim(ax, (xw + 0.1, 0), (xw + 0.1, zc), f"crest\n{zc:.3f} m", offset=(0.0, 0.1 * zc))
        if x_toe is not None:
            x_top = next((x for (x, z) in bed if abs(z - zb) < 1e-9), None)
            if x_top is not None and x_top < xw:
                _dim(ax, (x_top, zb - 0.06 * ztop), (xw, zb - 0.06 * ztop),
                     f"berm {xw - x_top:.2f} m", offset=(0, -0.05 * ztop))
                ax.text(0.5 * (x_toe + x_top) - 0.1, 0.5 * zb, f"1:{(x_top - x_toe) / zb:.0f}",
                        fontsize=7, ha="right")
        ax.text(xw - 0.02, zc + 0.02 * ztop, f"wall x = {xw:.3f} m", ha="right",
                va="bottom", fontsize=7)
    ax.set_xlim(min(v[:, 0].min() for v in walls) - 0.05, x_end + 0.05)
    ax.set_ylim(z_base, ztop * 1.45)
    ax.set_xlabel("x (m; the paddle rests within dx/2 of 0)")
    ax.set_ylabel("z above the flume bed (m)")
    ax.set_title(f"{title}: {scene.name}, dx = {scene.numerics.dx:g} m "
                 f"(vertical scale exaggerated)")
    ax.legend(loc="upper left", ncol=3, fontsize=6.5)
    ax.grid(False)
    style.note(fig, note_text)
    return style.save(fig, out)


# --------------------------------------------------------------------------- Figs 2-3, 11-12
def force_series(items, out, *, title, lowpass_hz=None, window=None, periods_zoom=3,
                 period=None, missing=()):
    """Figs 2, 3, 11, 12: the wall force of one (or more) cases over the whole run, and a zoom on
    the last ``periods_zoom`` periods of the analysis window with the detected 1st (triangle)
    and 2nd (circle) maxima. ``items``: list of (label, forces_nc, per_wave_csv)."""
    items = [it for it in items if _exists(it[1])]
    fig, axes = style.figure(2, 1, height=4.6)
    if not items:
        for ax in axes:
            _empty(ax, "case not in this run")
        axes[0].set_title(title)
        style.note(fig, style.missing_note(missing))
        return style.save(fig, out)
    for k, (label, forces, per_wave) in enumerate(items):
        t, f, f_hs, attrs = _wall_force(forces)
        color = style.CYCLE[k % len(style.CYCLE)]
        lp = _lowpass(t, f, lowpass_hz)
        T = period or float(attrs.get("wave_period_s", 1.3))
        t_end = min(window[1], t[-1]) if window else t[-1]
        t0 = max(t_end - periods_zoom * T, t[0])
        zoom = (t >= t0) & (t <= t_end)
        for ax, sel in ((axes[0], slice(None)), (axes[1], zoom)):
            ax.plot(t[sel], f[sel], color=color, lw=0.5, alpha=0.55,
                    label=f"{label}: raw" if ax is axes[0] else None)
            if lp is not None:
                ax.plot(t[sel], lp[sel], color=color, lw=1.2,
                        label=f"{label}: low-pass {lowpass_hz:g} Hz" if ax is axes[0] else None)
        if math.isfinite(f_hs):
            for ax in axes:
                ax.axhline(f_hs, color=style.HYDRO, lw=0.8, ls=":")
            axes[0].text(t[0], f_hs, " still-water hydrostatic", va="bottom", fontsize=6.5,
                         color=style.HYDRO)
        pw = _per_wave(per_wave)
        if len(pw):
            pw = pw[(pw["t_first"] >= t0) | (pw["t_second"] >= t0)]
            axes[1].plot(pw["t_first"], pw["F_first"], "^", color=style.COLORS["red"],
                         label="1st maximum (raw)" if k == 0 else None)
            axes[1].plot(pw["t_second"], pw["F_second"], "o", mfc="none",
                         color=style.COLORS["black"], label="2nd maximum (raw)" if k == 0
                         else None)
    if window:
        axes[0].axvspan(window[0], min(window[1], t[-1]), color="0.9", zorder=0,
                        label="analysis window")
    axes[0].set_title(title)
    axes[0].legend(loc="upper left", ncol=2)
    axes[1].legend(loc="upper left", ncol=2)
    axes[1].set_title(f"last {periods_zoom} periods of the analysis window")
    for ax in axes:
        ax.set_xlabel("time t (s)")
        ax.set_ylabel("horizontal wall force F (N/m)")
    style.note(fig, style.missing_note(missing))
    return style.save(fig, out)


# --------------------------------------------------------------------------- Figs 4, 13
def _paper_series(series, paper_dir=None):
    from sphflume.analysis import paper

    df = paper.load_force_maxima(paper_dir)
    return df[df["series"] == series]


def maxima_vs(summary_paths, out, *, variable, series, title, missing=(), paper_dir=None):
    """Figs 4, 13: the 1st and 2nd force maxima (total force) against d or H.

    Top row, the comparison with the paper: maxima of the low-passed force (the config's
    ``lowpass_hz``), mean +- std (thick bar), min-max (thin line); single maxima (waves with no
    2nd maximum) as diamonds in the 1st panel; the paper's Table 1/3 values as open black
    markers (mean +- std, min and max as ticks), slightly offset. Bottom row: the same
    statistics of the raw force (every sample), whose maxima include the short impact spikes
    that a coarse SPH lattice overshoots; the paper's values again for scale.
    """
    key = "d_m" if variable == "d" else "H_m"
    summaries = _summaries(summary_paths)
    paper = _paper_series(series, paper_dir)
    fig, axes = style.figure(2, 2, height=5.6, sharex=True)
    xs = [s["case"][key] for s in summaries] + list(paper[key])
    span = (max(xs) - min(xs)) if len(xs) > 1 else 0.1
    off = 0.012 * (span or 0.1)
    rows = (("lowpass", style.OURS, "low-passed force"), ("raw", style.OURS_ALT, "raw force"))
    for r, (sig, color, sig_text) in enumerate(rows):
        for c, which in enumerate(("first", "second")):
            ax = axes[r, c]
            names = (which, "single") if which == "first" else (which,)
            for name in names:
                marker = "D" if name == "single" else ("^" if name == "first" else "o")
                pts = []
                for s in summaries:
                    b = s.get("maxima", {}).get(sig, {}).get("total", {}).get(name)
                    if b:
                        pts.append((s["case"][key], b["mean_N"], b.get("std_N") or 0.0,
                                    b["min_N"], b["max_N"]))
                if pts:
                    x, m, sd, lo, hi = (np.array(v, dtype=float) for v in zip(*sorted(pts)))
                    ax.vlines(x, lo, hi, color=color, lw=0.8, alpha=0.6)
                    ax.errorbar(x, m, yerr=np.nan_to_num(sd), fmt=marker + ("" if name == "single"
                                                                             else "-"),
                                color=color, lw=1.0, elinewidth=2.2, capsize=0, ms=4,
                                label=f"SPH {name}: mean ± std, min–max")
                p = paper[paper["maximum"] == name].sort_values(key)
                if len(p):
                    ax.errorbar(p[key] - off, p["mean_N"], yerr=p["std_N"], fmt=marker,
                                mfc="white", color=style.PAPER, lw=0.8, capsize=2, ls=":",
                                label=f"paper {name}: mean ± std, min/max")
                    ax.plot(p[key] - off, p["max_N"], "_", color=style.PAPER, ms=6)
                    ax.plot(p[key] - off, p["min_N"], "_", color=style.PAPER, ms=6)
            ax.set_title(f"{'1st' if which == 'first' else '2nd'} maximum, {sig_text}"
                         + (" (single maxima: diamonds)" if which == "first" else ""),
                         fontsize=8)
            if r == 1:
                ax.set_xlabel("still-water depth d (m)" if variable == "d"
                              else "wave height H (m)")
            if c == 0:
                ax.set_ylabel("wall force F (N/m), total")
            ax.legend(loc="upper left", fontsize=6.5)
    fig.suptitle(title)
    style.note(fig, style.missing_note(missing) or
               ("no case of this series in the run" if not summaries else None))
    return style.save(fig, out)


# --------------------------------------------------------------------------- Figs 5, 14
def one_period(items, out, *, title, lowpass_hz=None, period=None, missing=()):
    """Figs 5, 14: the wall force over one period, from the start of the last whole wave of the
    analysis window (raw thin, low-passed thick). ``items``: list of (label, forces, per_wave)."""
    fig, ax = style.figure(height=3.2)
    drawn = 0
    for k, (label, forces, per_wave) in enumerate(items):
        pw = _per_wave(per_wave)
        if not (_exists(forces) and len(pw)):
            continue
        t, f, f_hs, attrs = _wall_force(forces)
        T = period or float(attrs.get("wave_period_s", 1.3))
        a = float(pw["t_start"].iloc[-1])
        sel = (t >= a) & (t <= a + T)
        color = style.CYCLE[k % len(style.CYCLE)]
        ax.plot((t[sel] - a) / T, f[sel], color=color, lw=0.5, alpha=0.5)
        lp = _lowpass(t, f, lowpass_hz)
        ax.plot((t[sel] - a) / T, (lp if lp is not None else f)[sel], color=color, lw=1.4,
                label=f"{label} (wave from t = {a:.2f} s)")
        drawn += 1
    if not drawn:
        _empty(ax, "no case of this figure in the run")
    ax.set_xlabel("(t − t_wave start) / T (-)")
    ax.set_ylabel("horizontal wall force F (N/m)")
    ax.set_title(title + (f"; thick: low-pass {lowpass_hz:g} Hz, thin: raw" if lowpass_hz
                          else ""))
    if drawn:
        ax.legend(loc="upper right")
    style.note(fig, style.missing_note(missing))
    return style.save(fig, out)


# --------------------------------------------------------------------------- Figs 6-9, 15-17
def _snapshot_times(ds) -> np.ndarray:
    if "time" in ds.coords or "time" in ds:
        return np.asarray(ds["time"].values, dtype=float)
    return np.asarray(ds["snapshot"].values, dtype=float)


def _pick_wave(pw: pd.DataFrame, t_min: float, t_max: float):
    inside = pw[(pw["t_first"] >= t_min) & (pw["t_first"] <= t_max)]
    return (inside.iloc[-1], True) if len(inside) else ((pw.iloc[-1], False) if len(pw)
                                                        else (None, False))


def snapshots_at_maxima(snapshots_nc, per_wave_csv, scene_yaml, out, *, title, missing=()):
    """Figs 6-9, 15-17: particles coloured by pressure at the snapshots nearest the 1st and 2nd
    force maxima of the last wave in the snapshot window (module docstring: design)."""
    ok = _exists(snapshots_nc) and _exists(per_wave_csv) and _exists(scene_yaml)
    fig, axes = style.figure(1, 2, height=2.9)
    if not ok:
        for ax in axes:
            _empty(ax, "case (or its snapshots) not in this run")
        fig.suptitle(title)
        style.note(fig, style.missing_note(missing))
        return style.save(fig, out)
    ds = _open(snapshots_nc)
    scene = _load_scene(scene_yaml)
    times = _snapshot_times(ds)
    pw = _per_wave(per_wave_csv)
    wave, inside = _pick_wave(pw, times.min(), times.max())
    notes = [] if inside else ["no detected maximum inside the snapshot window: nearest "
                               "snapshots to the last wave's maxima shown"]
    instants = []
    if wave is not None:
        instants.append(("1st maximum" if wave["n_maxima"] >= 2 else "single maximum",
                         wave["t_first"], wave["F_first"]))
        if wave["n_maxima"] >= 2:
            instants.append(("2nd maximum", wave["t_second"], wave["F_second"]))
    if scene.force_panels:
        xw = scene.force_panels[0].start[0]
        xlim = (xw - 0.9, xw + 0.25)
    else:
        xlim = (scene.domain.x_min, scene.domain.x_max)
    zmax = max(w.array()[:, 1].max() for w in scene.walls)
    frames = []
    for name, t_max, F in instants:
        i = int(np.argmin(np.abs(times - t_max)))
        x = np.asarray(ds["x"].isel(snapshot=i).values, dtype=float)
        z = np.asarray(ds["z"].isel(snapshot=i).values, dtype=float)
        p = np.asarray(ds["p"].isel(snapshot=i).values, dtype=float)
        sel = (x >= xlim[0]) & (x <= xlim[1]) & np.isfinite(p)
        frames.append((name, t_max, F, times[i], x[sel], z[sel], p[sel]))
    if frames:
        allp = np.concatenate([fr[6] for fr in frames]) / 1000.0
        vmin, vmax = 0.0, float(np.nanpercentile(allp, 99.5)) if allp.size else 1.0
    dxp = scene.numerics.dx
    sc = None
    for ax, fr in zip(axes, frames):
        name, t_max, F, ts, x, z, p = fr
        # marker size ~ particle spacing at this axis scale
        pts_per_m = 0.45 * style.WIDTH * 72.0 / (xlim[1] - xlim[0])
        s = max((0.9 * dxp * pts_per_m) ** 2, 0.5)
        sc = ax.scatter(x, z, c=p / 1000.0, s=s, cmap="viridis", vmin=vmin, vmax=vmax,
                        linewidths=0, rasterized=True)
        for w in scene.walls:
            v = w.array()
            ax.plot(v[:, 0], v[:, 1], color="k", lw=1.2)
        ax.axhline(scene.water_level, color=style.COLORS["grey"], lw=0.6, ls="--")
        ax.set_title(f"{name}: t = {t_max:.3f} s, F = {F:.0f} N/m\nsnapshot t = {ts:.3f} s "
                     f"(Δt = {1000 * (ts - t_max):+.0f} ms)", fontsize=8)
        ax.set_xlim(*xlim)
        ax.set_ylim(0.0, zmax * 1.25)
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.grid(False)
    for ax in axes[len(frames):]:
        ax.axis("off")
        ax.text(0.5, 0.5, "single maximum per wave" if frames else "no maxima detected",
                ha="center", va="center", transform=ax.transAxes, color=style.COLORS["grey"])
    axes[0].set_ylabel("z (m)")
    if sc is not None:
        fig.colorbar(sc, ax=list(axes), shrink=0.85, label="pressure p (kPa)")
    fig.suptitle(title)
    style.note(fig, "; ".join(notes + [style.missing_note(missing) or ""]).strip("; "))
    return style.save(fig, out)


# --------------------------------------------------------------------------- Figs 10, 18
def formulas_vs(summary_paths, out, *, variable, series, title, missing=(), paper_dir=None):
    """Figs 10, 18: F_max of SPH against Goda (1974) and Goda-Takahashi (1994), like with like:
    left, total force (formulas + still-water hydrostatic force; the paper's SPH and formula
    values beside); right, wave force (SPH minus hydrostatic, formulas alone)."""
    from sphflume.analysis import paper as paper_tables

    key = "d_m" if variable == "d" else "H_m"
    summaries = sorted(_summaries(summary_paths), key=lambda s: s["case"][key])
    paper = paper_tables.load_fmax_vs_formulas(paper_dir)
    paper = paper[paper["series"] == series].sort_values(key)
    fig, axes = style.figure(1, 2, height=3.2)
    x = np.array([s["case"][key] for s in summaries], dtype=float)

    def col(*keys):
        return np.array([_get(s, *keys) for s in summaries], dtype=float)

    ax = axes[0]
    if len(x):
        ax.plot(x, col("maxima", "raw", "total", "fmax", "max_N"), "o-", color=style.OURS,
                label="SPH F_max (raw)")
        ax.plot(x, col("maxima", "lowpass", "total", "fmax", "max_N"), "o", mfc="none",
                color=style.OURS_ALT, label="SPH F_max (low-pass)")
        ax.plot(x, col("empirical", "goda", "total_force_N"), "s--", color=style.GODA, ms=4,
                label="Goda 1974 + hydrostatic")
        ax.plot(x, col("empirical", "takahashi", "total_force_N"), "D--", color=style.TAKAHASHI,
                ms=4, label="Goda–Takahashi 1994 + hydrostatic")
    ax.plot(paper[key], paper["fmax_sphyce_N"], "o:", mfc="white", color=style.PAPER,
            label="paper: SPHyCE F_max")
    ax.plot(paper[key], paper["fmax_formula_N"], "s", mfc="white", color=style.COLORS["purple"],
            label="paper: formula it applied")
    ax.set_title("total force (hydrostatic included)")
    ax = axes[1]
    if len(x):
        ax.plot(x, col("maxima", "raw", "minus_hydrostatic", "fmax", "max_N"), "o-",
                color=style.OURS, label="SPH F_max − hydrostatic (raw)")
        ax.plot(x, col("maxima", "lowpass", "minus_hydrostatic", "fmax", "max_N"), "o",
                mfc="none", color=style.OURS_ALT, label="SPH F_max − hydrostatic (low-pass)")
        ax.plot(x, col("empirical", "goda", "wave_force_N"), "s--", color=style.GODA, ms=4,
                label="Goda 1974 (wave force)")
        ax.plot(x, col("empirical", "takahashi", "wave_force_N"), "D--", color=style.TAKAHASHI,
                ms=4, label="Goda–Takahashi 1994 (wave force)")
    ax.set_title("wave force (still-water hydrostatic removed)")
    for ax in axes:
        ax.set_xlabel("still-water depth d (m)" if variable == "d" else "wave height H (m)")
        ax.set_ylabel("maximum horizontal force (N/m)")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="upper left", fontsize=6.5)
    fig.suptitle(title)
    style.note(fig, style.missing_note(missing) or
               ("no case of this series in the run" if not summaries else None))
    return style.save(fig, out)


# --------------------------------------------------------------------------- PROVERBS map
def proverbs_map(summary_paths, out, *, title, missing=()):
    """The PROVERBS parameter map (h_b* vs H_s*, Kortenhaus & Oumeraci 1998) with every case:
    marker colour = regime seen in the SPH force (raw), shape = series; the map's regime per
    region is written on it (high mound and large waves split further by B*, printed)."""
    from sphflume.analysis.regimes import PROVERBS_THRESHOLDS as th

    summaries = _summaries(summary_paths)
    fig, ax = style.figure(height=3.6, width=5.6)
    ymax = max([0.8] + [1.15 * _get(s, "regime", "H_s_star") for s in summaries
                        if math.isfinite(_get(s, "regime", "H_s_star"))])
    for xb in (th["hb_vertical"], th["hb_low_mound"], th["hb_high_mound"]):
        ax.axvline(xb, color="k", lw=0.8)
    ax.plot([0, th["hb_low_mound"]], [th["Hs_low_mound"]] * 2, color="k", lw=0.8)
    ax.plot([th["hb_low_mound"], th["hb_high_mound"]], [th["Hs_high_mound"]] * 2, color="k",
            lw=0.8)
    txt = dict(fontsize=6.5, color=style.COLORS["grey"], ha="center")
    for xa, xb, lim, name in ((0, th["hb_vertical"], th["Hs_vertical"], "vertical"),
                              (th["hb_vertical"], th["hb_low_mound"], th["Hs_low_mound"],
                               "composite, low mound"),
                              (th["hb_low_mound"], th["hb_high_mound"], th["Hs_high_mound"],
                               "composite, high mound")):
        xm = 0.5 * (xa + xb)
        ax.text(xm, 0.5 * lim, f"{name}\nquasi-standing", va="center", **txt)
        upper = "impact" if name != "composite, high mound" else \
            f"B* < {th['B_narrow']}: slightly breaking\nB* < {th['B_moderate']}: impact\nelse broken"
        ax.text(xm, 0.5 * (lim + ymax), upper, va="center", **txt)
    ax.text(0.5 * (th["hb_high_mound"] + 1.0), 0.5 * ymax, "mound\nbreakwater\n(outside\nmap)",
            va="center", **txt)
    series_marker = {"depth": "o", "height": "s"}
    seen = set()
    for s in summaries:
        r = s.get("regime", {})
        reg = r.get("signal_raw")
        ser = (s["case"].get("series") or ["extra"])[0]
        lab = f"SPH signal: {reg}" if reg not in seen else None
        seen.add(reg)
        ax.plot(r.get("h_b_star"), r.get("H_s_star"), series_marker.get(ser, "D"),
                color=style.REGIME_COLORS.get(reg, style.COLORS["grey"]), mec="k", mew=0.5,
                label=lab, zorder=5)
        ax.annotate(s["case"]["id"], (r.get("h_b_star"), r.get("H_s_star")),
                    xytext=(4, 2), textcoords="offset points", fontsize=5.5)
    for ser, m in series_marker.items():
        ax.plot([], [], m, color="w", mec="k", label=f"{ser} series")
    ax.set_xlim(0, 1.0)
    ax.set_ylim(0, ymax)
    ax.set_xlabel("relative mound height h_b* = h_b / h_s (-)")
    ax.set_ylabel("relative wave height H_s* = H / h_s (-)")
    ax.set_title(title)
    if summaries:
        ax.legend(loc="upper left", fontsize=6.5)
    ax.grid(False)
    style.note(fig, style.missing_note(missing) or
               ("no case in the run" if not summaries else None))
    return style.save(fig, out)


# --------------------------------------------------------------------------- reflection
def reflection_heights(summary_paths, out, *, title, missing=()):
    """Target, incident and reflected wave heights per case (bars) and Kr (right axis)."""
    summaries = sorted(_summaries(summary_paths),
                       key=lambda s: (s["case"]["d_m"], s["case"]["H_m"]))
    fig, ax = style.figure(height=3.2)
    if not summaries:
        _empty(ax, "no case in the run")
        style.note(fig, style.missing_note(missing))
        return style.save(fig, out)
    n = len(summaries)
    i = np.arange(n)
    target = np.array([s["case"]["H_m"] for s in summaries])
    hi = np.array([_get(s, "reflection", "incident_height_m") for s in summaries], dtype=float)
    hr = np.array([_get(s, "reflection", "reflected_height_m") for s in summaries], dtype=float)
    kr = np.array([_get(s, "reflection", "reflection_coefficient") for s in summaries],
                  dtype=float)
    w = 0.27
    ax.bar(i - w, target, w, color="white", edgecolor="k", label="target H")
    ax.bar(i, hi, w, color=style.OURS, label="incident H_I")
    ax.bar(i + w, hr, w, color=style.COLORS["orange"], label="reflected H_R")
    ax.set_xticks(i, [s["case"]["id"] for s in summaries], rotation=45, ha="right",
                  fontsize=7)
    ax.set_ylabel("wave height (m)")
    ax2 = ax.twinx()
    ax2.plot(i, kr, "k^", ms=4, label="K_r = H_R / H_I")
    ax2.set_ylabel("reflection coefficient K_r (-)")
    ax2.set_ylim(0, max(1.0, np.nanmax(kr) * 1.1 if np.isfinite(kr).any() else 1.0))
    ax2.grid(False)
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, loc="upper left", ncol=4)
    ax.set_title(title)
    style.note(fig, style.missing_note(missing))
    return style.save(fig, out)


# --------------------------------------------------------------------------- dispatch
def read_case_inputs(entry: dict, case_dir="results/cases") -> dict[str, list[str]]:
    from sphflume.plots.plan import figure_inputs

    return figure_inputs(entry, case_dir)


def draw(entry: dict, out, *, cases: dict, files: dict[str, list[str]] | None = None,
         lowpass_hz=None, window=None, period=None, paper_dir=None):
    """Draw one planned figure (an entry of :func:`sphflume.plots.plan.figure_plan`).

    ``cases``: id -> {d, H} (for labels); ``files``: per file kind the per-case paths in the
    entry's case order (default results/cases/{case}/...).
    """
    spec = entry["spec"]
    files = files or read_case_inputs(entry)
    ids = entry["cases"]
    missing = entry["missing"]
    title = spec.title + (f" (paper Fig. {spec.paper_figure})" if spec.paper_figure else "")

    def label(cid):
        c = cases.get(cid, {})
        if spec.series == "height":
            return f"H = {c.get('H', float('nan')):.2f} m"
        if spec.series == "depth":
            return f"d = {c.get('d', float('nan')):.3f} m"
        return cid

    if spec.kind == "domain":
        note_text = None
        if ids and spec.values and abs(cases.get(ids[0], {}).get("d", -1) - spec.values[0]) > 1e-6:
            note_text = f"Drawn for case {ids[0]} (d = {spec.values[0]:g} m not in this run)."
        return domain_sketch(files["scene"][0] if ids else None, out, title=spec.title,
                             note_text=note_text)
    if spec.kind == "series":
        items = [(label(c), f, p) for c, f, p in zip(ids, files["forces"], files["per_wave"])]
        return force_series(items, out, title=title, lowpass_hz=lowpass_hz, window=window,
                            period=period, missing=missing)
    if spec.kind == "one_period":
        items = [(label(c), f, p) for c, f, p in zip(ids, files["forces"], files["per_wave"])]
        return one_period(items, out, title=title, lowpass_hz=lowpass_hz, period=period,
                          missing=missing)
    if spec.kind == "maxima":
        return maxima_vs(files["summary"], out, variable=spec.variable, series=spec.series,
                         title=title, missing=missing, paper_dir=paper_dir)
    if spec.kind == "formulas":
        return formulas_vs(files["summary"], out, variable=spec.variable, series=spec.series,
                           title=title, missing=missing, paper_dir=paper_dir)
    if spec.kind == "snapshots":
        if not ids:
            return snapshots_at_maxima(None, None, None, out, title=title, missing=missing)
        return snapshots_at_maxima(files["snapshots"][0], files["per_wave"][0],
                                   files["scene"][0], out, title=title, missing=missing)
    if spec.kind == "proverbs":
        return proverbs_map(files["summary"], out, title=title, missing=missing)
    if spec.kind == "reflection":
        return reflection_heights(files["summary"], out, title=title, missing=missing)
    raise ValueError(f"unknown figure kind {spec.kind!r} of figure {spec.id!r}")
