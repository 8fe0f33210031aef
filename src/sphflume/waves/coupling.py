"""Coupling: a piston signal from a free-surface elevation series at a coupling section.

The SPH flume is driven by the waves that another model (a Boussinesq or RANS model) or a
laboratory gauge recorded at a coupling section x_c (Didier et al. 2013b; the paper's section
2.3): the periodogram of the record gives the amplitude and phase of each spectral component,
the significant components are kept, and each drives the piston through the linear transfer
function, shifted in phase for the propagation from the paddle to x_c.

Steps (all linear theory, flat bed of the paddle depth h between the paddle and x_c):

1. The record eta(t_j), t_j = t_0 + j dt (j = 0..N-1, uniform; a non-uniform record is first
   interpolated linearly onto a uniform grid of as many points, :func:`uniform_series`).
2. Periodogram (:func:`periodogram`): for n = 1 .. ceil(N/2) - 1, f_n = n / (N dt) and the
   complex amplitude A_n = (2/N) sum_j eta_j exp(-2 pi i n j / N) exp(-2 pi i f_n t_0), so that
   eta(t) = mean + sum_n |A_n| cos(2 pi f_n t + arg A_n) on the record's own clock. The mean
   (n = 0) and, for even N, the Nyquist bin are left out.
3. Significant components (:func:`significant_components`): within the optional band
   [f_min, f_max], the components sorted by energy |A_n|^2 / 2, largest first; the smallest
   such set whose energy reaches ``energy_fraction`` of the energy of the band is kept. The rms
   error of the reconstruction over the record is then at most sqrt(1 - energy_fraction) times
   the rms of the band (Parseval).
4. Paddle (:func:`paddle_phase`, :func:`piston_displacement_amplitude`): a component
   a cos(omega t + theta) at x_c comes from the paddle motion X sin(omega t + psi) with
   X = a / m1(kh) (m1 = H/S, :func:`sphflume.waves.linear.piston_transfer_kh`) and
   psi = theta + k (x_c - x_0): the motion X sin(omega t + psi) generates
   a cos(omega t - k (x - x_0) + psi) (:mod:`sphflume.waves.linear` conventions).

The reconstruction is periodic with the analysed duration N dt, and the SPH clock is the
record's clock (SPH time t reproduces the record at t, or at t plus a multiple of N dt).
Choose the analysed window (``window``) as a whole number of the periods present, after the
wave field at x_c is established, to limit spectral leakage. Components are treated as free
linear waves: bound harmonics or bound long waves in the record are generated as free waves,
as in the linear coupling of the paper.

References
- E. Didier, D. R. C. B. Neves, P. R. F. Teixeira, M. G. Neves, H. Soares, M. Viegas (2013b),
  "Coupling of FLUINCO mesh-based and SPH mesh-free numerical codes for the modelling of wave
  overtopping over a porous breakwater", Proc. 6th SCACR, Lisbon.
- Didier, Rodrigues, Neves & Neves (LNEC), section 2.3 (this study's paper).
- R. G. Dean, R. A. Dalrymple (1991), *Water Wave Mechanics for Engineers and Scientists*,
  section 6.3 (piston transfer function).
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from sphflume.waves.dispersion import wavenumber
from sphflume.waves.linear import piston_transfer_kh

__all__ = [
    "Decomposition", "read_elevation_series", "uniform_series", "periodogram",
    "significant_components", "decompose", "paddle_phase", "piston_displacement_amplitude",
    "harmonic_amplitudes", "progressive_amplitude_at", "section_amplitudes",
    "carried_to_section", "calibrated_drive",
    "same_frequencies", "calibrate_components", "DEFAULT_ENERGY_FRACTION",
]

#: default share of the band's energy kept by :func:`significant_components`
DEFAULT_ENERGY_FRACTION = 0.999
#: relative spread of the sampling steps above which a record is resampled
_UNIFORM_RTOL = 1e-6


@dataclass(frozen=True)
class Decomposition:
    """Significant components of an elevation record (arrays sorted by frequency).

    ``frequency`` (Hz), ``amplitude`` (m), ``phase`` (rad): eta(t) ~ mean + sum a cos(2 pi f t
    + phase), t on the record's clock. ``energy_kept``: their share of the band's energy.
    ``duration`` N dt (s), ``time_step`` dt (s), ``mean`` (m), ``n_bins`` (bins in the band).
    """

    frequency: np.ndarray
    amplitude: np.ndarray
    phase: np.ndarray
    energy_kept: float
    duration: float
    time_step: float
    mean: float
    n_bins: int

    def elevation(self, t) -> np.ndarray:
        """Reconstructed elevation sum a cos(2 pi f t + phase) (m, mean excluded) at times t."""
        t = np.asarray(t, dtype=float)
        arg = 2.0 * np.pi * np.multiply.outer(t, self.frequency) + self.phase
        return np.cos(arg) @ self.amplitude


def read_elevation_series(path, variable: str = "elevation", gauge=None):
    """Read (time s, elevation m) arrays from a CSV or netCDF file.

    CSV (any suffix but ``.nc``/``.nc4``/``.cdf``): a header row naming the columns; columns
    ``time`` and ``variable`` are read. netCDF: ``variable`` on the ``time`` coordinate; when it
    also has a ``gauge`` dimension (sphflume's ``forces.nc``: ``gauge_elevation``), ``gauge``
    names the gauge, or is a list of names: then the elevation is (n_gauges, n_t), in that
    order, from one read of the file. Rows with a non-finite value are errors, not dropped.
    """
    path = Path(path)
    if path.suffix.lower() in (".nc", ".nc4", ".cdf"):
        import xarray as xr

        with xr.open_dataset(path, decode_timedelta=False) as ds:
            if variable not in ds:
                raise ValueError(f"{path}: no variable {variable!r} "
                                 f"(has: {', '.join(sorted(map(str, ds.data_vars)))})")
            da = ds[variable]
            several = gauge is not None and not isinstance(gauge, str)
            if "gauge" in da.dims:
                names = [str(g) for g in da["gauge"].values]
                wanted = list(gauge) if several else [gauge]
                for one in wanted:
                    if one is None or one not in names:
                        raise ValueError(f"{path}: {variable} has a gauge dimension; name one "
                                         f"of {names} (got {one!r})")
                picked = [names.index(one) for one in wanted]
                da = da.isel(gauge=picked).transpose("gauge", ...) if several else \
                    da.isel(gauge=picked[0])
            elif gauge is not None:
                raise ValueError(f"{path}: {variable} has no gauge dimension (gauge={gauge!r})")
            if da.dims != (("gauge", "time") if several else ("time",)):
                raise ValueError(f"{path}: {variable} must depend on time only, has dims "
                                 f"{da.dims}")
            time = np.asarray(da["time"].values, dtype=float)
            eta = np.asarray(da.values, dtype=float)
    else:
        import pandas as pd

        table = pd.read_csv(path, comment="#", skipinitialspace=True)
        table.columns = [str(c).strip() for c in table.columns]
        missing = [c for c in ("time", variable) if c not in table.columns]
        if missing:
            raise ValueError(f"{path}: missing column(s) {missing} (has: "
                             f"{', '.join(table.columns)})")
        time = table["time"].to_numpy(dtype=float)
        eta = table[variable].to_numpy(dtype=float)
    if not (np.all(np.isfinite(time)) and np.all(np.isfinite(eta))):
        raise ValueError(f"{path}: time and {variable} must be finite")
    return time, eta


def uniform_series(time, elevation):
    """(t, eta) on a uniform grid: unchanged if the steps are uniform (relative spread
    <= 1e-6), else linear interpolation onto the N points t_0 + j (t_last - t_0)/(N - 1)."""
    time = np.asarray(time, dtype=float)
    elevation = np.asarray(elevation, dtype=float)
    if time.ndim != 1 or time.shape != elevation.shape:
        raise ValueError("time and elevation must be 1-D arrays of the same length")
    if time.size < 8:
        raise ValueError(f"need at least 8 samples, got {time.size}")
    steps = np.diff(time)
    if np.any(steps <= 0.0):
        raise ValueError("time must increase strictly")
    dt = (time[-1] - time[0]) / (time.size - 1)
    if np.max(np.abs(steps - dt)) <= _UNIFORM_RTOL * dt:
        return time, elevation
    grid = time[0] + dt * np.arange(time.size)
    return grid, np.interp(grid, time, elevation)


def periodogram(time, elevation):
    """(f Hz, A complex m) of a uniform record: A_n = (2/N) DFT_n exp(-2 pi i f_n t_0),
    n = 1 .. ceil(N/2) - 1, so that eta(t) = mean + sum |A_n| cos(2 pi f_n t + arg A_n)
    (DC and Nyquist bins left out). Also returns the mean and the step dt."""
    time = np.asarray(time, dtype=float)
    elevation = np.asarray(elevation, dtype=float)
    n = time.size
    dt = (time[-1] - time[0]) / (n - 1)
    spectrum = np.fft.rfft(elevation)
    bins = np.arange(1, (n + 1) // 2)  # excludes 0 and, for even n, the Nyquist bin n/2
    freq = bins / (n * dt)
    amp = 2.0 / n * spectrum[bins] * np.exp(-2j * np.pi * freq * time[0])
    return freq, amp, float(spectrum[0].real / n), float(dt)


def significant_components(freq, amp, energy_fraction: float = DEFAULT_ENERGY_FRACTION,
                           min_frequency: float | None = None,
                           max_frequency: float | None = None):
    """Indices (sorted by frequency) of the smallest set of components, taken by decreasing
    energy |A|^2/2 within [min_frequency, max_frequency], whose energy reaches
    ``energy_fraction`` of the band's energy; also returns the share kept and the band size."""
    if not 0.0 < energy_fraction <= 1.0:
        raise ValueError(f"energy_fraction must be in (0, 1], got {energy_fraction!r}")
    freq = np.asarray(freq, dtype=float)
    energy = 0.5 * np.abs(np.asarray(amp)) ** 2
    band = np.ones(freq.shape, dtype=bool)
    if min_frequency is not None:
        band &= freq >= min_frequency
    if max_frequency is not None:
        band &= freq <= max_frequency
    candidates = np.flatnonzero(band)
    total = float(energy[candidates].sum()) if candidates.size else 0.0
    if total <= 1e-12 * float(energy.sum()) or total == 0.0:
        raise ValueError("the record has no energy in the frequency band "
                         f"[{min_frequency}, {max_frequency}] Hz")
    order = candidates[np.argsort(-energy[candidates], kind="stable")]
    cumulative = np.cumsum(energy[order])
    # tolerance: a fraction of 1 must not fail on the rounding of the cumulative sum
    count = int(np.searchsorted(cumulative, energy_fraction * total * (1.0 - 1e-12))) + 1
    count = min(count, order.size)
    keep = np.sort(order[:count])
    return keep, float(cumulative[count - 1] / total), int(candidates.size)


def decompose(time, elevation, energy_fraction: float = DEFAULT_ENERGY_FRACTION,
              min_frequency: float | None = None, max_frequency: float | None = None,
              window: tuple[float, float] | None = None) -> Decomposition:
    """Significant spectral components of an elevation record (see the module docstring).

    ``window`` = (t_start, t_end) analyses only the samples with t_start <= t < t_end (s); for
    a record sampled every dt, a window of n periods holds exactly n periods of samples.
    """
    time = np.asarray(time, dtype=float)
    elevation = np.asarray(elevation, dtype=float)
    if window is not None:
        t_start, t_end = float(window[0]), float(window[1])
        if not t_end > t_start:
            raise ValueError(f"window: end {t_end} is not after start {t_start}")
        tol = 1e-6 * float(np.median(np.diff(time))) if time.size > 1 else 0.0
        inside = (time >= t_start - tol) & (time < t_end - tol)
        time, elevation = time[inside], elevation[inside]
    time, elevation = uniform_series(time, elevation)
    freq, amp, mean, dt = periodogram(time, elevation)
    keep, kept, n_band = significant_components(freq, amp, energy_fraction, min_frequency,
                                                max_frequency)
    return Decomposition(frequency=freq[keep], amplitude=np.abs(amp[keep]),
                         phase=np.angle(amp[keep]), energy_kept=kept,
                         duration=float(time.size * dt), time_step=dt, mean=mean,
                         n_bins=n_band)


def paddle_phase(phase_at_coupling, wave_number, x_coupling: float, x0: float):
    """Paddle phase psi = theta + k (x_c - x_0) (rad) of the motion X sin(omega t + psi) that
    gives a cos(omega t + theta) at x_c after linear propagation over x_c - x_0 (flat bed)."""
    return (np.asarray(phase_at_coupling, dtype=float)
            + np.asarray(wave_number, dtype=float) * (x_coupling - x0))


def piston_displacement_amplitude(amplitude, frequency, depth: float, g: float = 9.81):
    """Paddle displacement amplitude X = a / m1(kh) (m) generating the elevation amplitude a
    (m) at frequency f (Hz) in depth h (m): half the piston stroke, S/2 = (H/2)/(H/S)."""
    period = 1.0 / np.asarray(frequency, dtype=float)
    kh = np.asarray(wavenumber(period, depth, g)) * depth
    return np.asarray(amplitude, dtype=float) / np.asarray(piston_transfer_kh(kh))


def harmonic_amplitudes(t, eta, frequencies) -> np.ndarray:
    """Complex amplitudes Z (n_gauges, n_freq) (m) of ``frequencies`` (Hz) in the records.

    Least-squares fit of eta = c + sum (A cos(omega t) + B sin(omega t)) over the samples,
    Z = A - i B (eta = c + Re{Z exp(i omega t)}); ``eta`` is (n_gauges, n_t) or (n_t,).
    """
    t = np.asarray(t, dtype=float)
    eta = np.atleast_2d(np.asarray(eta, dtype=float))
    omega = 2.0 * np.pi * np.asarray(frequencies, dtype=float).ravel()
    columns = [np.ones_like(t)]
    for w in omega:
        columns += [np.cos(w * t), np.sin(w * t)]
    coef, *_ = np.linalg.lstsq(np.column_stack(columns), eta.T, rcond=None)
    return (coef[1::2] - 1j * coef[2::2]).T


def progressive_amplitude_at(x, z, wavenumber_m: float, x0: float) -> complex:
    """Complex amplitude at ``x0`` (m) of one wave travelling +x fitted to the complex
    amplitudes ``z`` of one frequency at gauges ``x`` (m): the least-squares A of
    z_j = A exp(-i k (x_j - x0)), i.e. the mean of z_j exp(i k (x_j - x0)).

    A cluster of gauges around x0 averages the particle-scale noise of single surface readings
    (at dx = 0.025 m a coupling run and its round-off twin read the first harmonic of one
    gauge 5-11 % apart: validation/README.md) where one gauge would give that noise whole.
    """
    x = np.asarray(x, dtype=float)
    z = np.asarray(z, dtype=complex)
    return complex(np.mean(z * np.exp(1j * float(wavenumber_m) * (x - float(x0)))))


def section_amplitudes(time, measured, frequency, gauge_x=None, x_section: float | None = None,
                       depth: float | None = None, window: tuple[float, float] | None = None,
                       g: float = 9.81) -> np.ndarray:
    """Complex amplitudes (n_freq,) (m) of ``frequency`` (Hz) at the coupling section.

    ``measured`` is one gauge record (n_t,) at the section, or the records (n_gauges, n_t) of
    gauges at ``gauge_x`` (m) around ``x_section`` (m): each gauge's amplitudes are fitted over
    ``window`` (s) (:func:`harmonic_amplitudes`), and each frequency's amplitude at the section
    is the one progressive wave that fits them (:func:`progressive_amplitude_at`, wavenumber of
    linear dispersion in ``depth`` (m)). A record without ``gauge_x`` is read as at the
    section.
    """
    time = np.asarray(time, dtype=float)
    measured = np.atleast_2d(np.asarray(measured, dtype=float))
    frequency = np.asarray(frequency, dtype=float).ravel()
    if measured.shape[1] != time.size:
        raise ValueError(f"records have {measured.shape[1]} samples, time has {time.size}")
    if window is not None:
        inside = (time >= window[0]) & (time < window[1])
        time, measured = time[inside], measured[:, inside]
    if time.size < 2 * frequency.size + 1:
        raise ValueError(f"{time.size} samples in the window cannot fit {frequency.size} "
                         f"components (need at least {2 * frequency.size + 1})")
    z_gauges = harmonic_amplitudes(time, measured, frequency)
    if gauge_x is None:
        if measured.shape[0] != 1:
            raise ValueError(f"{measured.shape[0]} records need their gauge positions gauge_x")
        return z_gauges[0]
    if x_section is None or depth is None:
        raise ValueError("gauge positions need the section x_section and the depth")
    return carried_to_section(z_gauges, gauge_x, frequency, x_section, depth, g)


def carried_to_section(z_gauges, gauge_x, frequency, x_section: float, depth: float,
                       g: float = 9.81) -> np.ndarray:
    """Complex amplitudes (n_freq,) (m) at ``x_section`` (m) of the gauges' fitted amplitudes
    ``z_gauges`` (n_gauges, n_freq) at ``gauge_x`` (m): per frequency (Hz) the one wave
    travelling +x that fits them (:func:`progressive_amplitude_at`, wavenumber of linear
    dispersion in ``depth`` (m))."""
    z_gauges = np.atleast_2d(np.asarray(z_gauges, dtype=complex))
    gauge_x = np.asarray(gauge_x, dtype=float).ravel()
    frequency = np.asarray(frequency, dtype=float).ravel()
    if gauge_x.size != z_gauges.shape[0]:
        raise ValueError(f"{gauge_x.size} gauge positions for {z_gauges.shape[0]} records")
    k = np.atleast_1d(wavenumber(1.0 / frequency, depth, g))
    return np.array([progressive_amplitude_at(gauge_x, z_gauges[:, i], k[i], x_section)
                     for i in range(frequency.size)])


def calibrated_drive(frequency, driven, target, time, measured,
                     window: tuple[float, float] | None = None, gauge_x=None,
                     x_section: float | None = None, depth: float | None = None) -> np.ndarray:
    """Complex drive amplitudes Z_d Z_t / Z_m (m) that make the flume give ``target`` at x_c.

    A calibration pass, as a laboratory calibrates its wavemaker: a run driven by the complex
    component amplitudes ``driven`` (Z_d = a exp(i phase), at ``frequency`` Hz) gave at the
    coupling section the amplitudes Z_m, fitted in the gauge record ``measured`` at ``time``
    over ``window`` (s) at those frequencies, or in several gauges' records at ``gauge_x``
    around the section ``x_section`` as one progressive wave (:func:`section_amplitudes`),
    where ``target`` (Z_t) was asked for. Treating the flume as linear per component, the next
    run is driven by Z_d Z_t / Z_m: what the flume does to each component between the paddle
    and x_c (numerical damping, a phase lag, the transfer function's error) is divided out.
    """
    frequency = np.asarray(frequency, dtype=float)
    driven = np.asarray(driven, dtype=complex)
    target = np.asarray(target, dtype=complex)
    if not frequency.shape == driven.shape == target.shape:
        raise ValueError(f"frequency, driven and target amplitudes must have the same shape, "
                         f"got {frequency.shape}, {driven.shape} and {target.shape}")
    z_measured = section_amplitudes(time, measured, frequency, gauge_x=gauge_x,
                                    x_section=x_section, depth=depth, window=window)
    weakest = np.abs(z_measured) / np.maximum(np.abs(driven), 1e-300)
    if np.any(weakest < 1e-3):
        k = int(np.argmin(weakest))
        raise ValueError(f"the component at {frequency[k]:.4g} Hz is absent from the measured "
                         f"record ({abs(z_measured[k]):.3g} m against {abs(driven[k]):.3g} m "
                         f"driven): is the window after its arrival at the gauge?")
    return driven * target / z_measured


def same_frequencies(a, b) -> bool:
    """True when two component sets (``.frequency`` arrays or tuples, Hz) have the same
    frequencies, to 1e-9 relative."""
    fa, fb = np.asarray(a.frequency, dtype=float), np.asarray(b.frequency, dtype=float)
    return fa.shape == fb.shape and bool(np.allclose(fa, fb, rtol=1e-9, atol=0.0))


def calibrate_components(driven, time, measured, target=None,
                         window: tuple[float, float] | None = None, gauge_x=None,
                         x_section: float | None = None, depth: float | None = None):
    """``driven`` with the amplitudes and phases of :func:`calibrated_drive` (a calibration
    pass): the components that make the flume reproduce ``target`` (default ``driven``, i.e.
    after the first run) at x_c, from the gauge record ``measured`` of a run driven by
    ``driven`` (or the records of gauges at ``gauge_x`` around ``x_section``: see
    :func:`section_amplitudes`). Components are a :class:`Decomposition` or a scene's
    ``WaveComponents`` (anything with ``frequency``, ``amplitude``, ``phase``); the result has
    ``driven``'s type
    (tuples of floats where it had tuples). The target's frequencies must be the driven ones."""
    target = driven if target is None else target
    if not same_frequencies(driven, target):
        raise ValueError("target and driven components must have the same frequencies")
    z_driven = np.asarray(driven.amplitude, dtype=float) * np.exp(
        1j * np.asarray(driven.phase, dtype=float))
    z_target = np.asarray(target.amplitude, dtype=float) * np.exp(
        1j * np.asarray(target.phase, dtype=float))
    z_next = calibrated_drive(driven.frequency, z_driven, z_target, time, measured, window,
                              gauge_x=gauge_x, x_section=x_section, depth=depth)
    amplitude, phase = np.abs(z_next), np.angle(z_next)
    if isinstance(driven.amplitude, tuple):
        amplitude, phase = tuple(map(float, amplitude)), tuple(map(float, phase))
    return replace(driven, amplitude=amplitude, phase=phase)
