"""Linear (Airy) dispersion relation for water waves on a flat bed.

    omega**2 = g * k * tanh(k * h)

solved for the wavenumber k given the period T = 2*pi/omega and the depth h. Any textbook on
linear wave theory gives the relation (e.g. Dean & Dalrymple, *Water Wave Mechanics for Engineers
and Scientists*, 1991, ch. 3). The solver starts from the explicit approximation of Guo (2002,
*Coastal Engineering* 45, 71-74), accurate to about 0.75 %, and polishes it with Newton steps on
f(k) = g k tanh(kh) - omega**2, which is convex and increasing in k > 0, so Newton from any
starting point above the root converges monotonically; in practice 3 to 5 steps reach machine
precision. Works element-wise on NumPy arrays (broadcasting period against depth).
"""
from __future__ import annotations

import numpy as np

__all__ = ["wavenumber", "wavelength", "angular_frequency"]

_MAX_NEWTON = 50
_RTOL = 1e-14


def angular_frequency(period):
    """Angular frequency omega = 2*pi/T (rad/s) for a period T in seconds."""
    period = np.asarray(period, dtype=float)
    return 2.0 * np.pi / period


def _validate(period, depth, g):
    period = np.asarray(period, dtype=float)
    depth = np.asarray(depth, dtype=float)
    if np.any(~np.isfinite(period)) or np.any(period <= 0.0):
        raise ValueError(f"period must be finite and > 0 s, got {period.tolist()!r}")
    if np.any(~np.isfinite(depth)) or np.any(depth <= 0.0):
        raise ValueError(f"depth must be finite and > 0 m, got {depth.tolist()!r}")
    if not (np.isfinite(g) and g > 0.0):
        raise ValueError(f"g must be finite and > 0 m/s^2, got {g!r}")
    return period, depth


def wavenumber(period, depth, g: float = 9.81):
    """Wavenumber k (rad/m) of a linear wave of period ``period`` (s) in water of depth ``depth`` (m).

    Solves omega^2 = g k tanh(k h) (linear dispersion). Returns a float for scalar input and an
    array (broadcast of ``period`` and ``depth``) otherwise.
    """
    period, depth = _validate(period, depth, g)
    omega = 2.0 * np.pi / period
    # Guo (2002): k h ~= x^2 (1 - exp(-x^beta))^(-1/beta), x = omega h / sqrt(g h), beta = 2.4908
    x = omega * np.sqrt(depth / g)
    beta = 2.4908
    kh = x**2 * (1.0 - np.exp(-(x**beta))) ** (-1.0 / beta)
    k = np.broadcast_to(kh / depth, np.broadcast(period, depth).shape).astype(float)
    depth_b = np.broadcast_to(depth, k.shape)
    omega2 = np.broadcast_to(omega**2, k.shape)
    # Start above the root: deep-water k0 = omega^2/g is a lower bound, so take the max of the
    # approximation scaled up slightly and iterate Newton (monotone from above for a convex f).
    k = np.maximum(k * 1.01, omega2 / g)
    for _ in range(_MAX_NEWTON):
        t = np.tanh(k * depth_b)
        f = g * k * t - omega2
        df = g * (t + k * depth_b * (1.0 - t**2))
        step = f / df
        k = k - step
        if np.all(np.abs(step) <= _RTOL * np.abs(k)):
            break
    else:  # pragma: no cover - not reached for finite positive inputs
        raise RuntimeError("dispersion solver did not converge")
    return float(k) if k.ndim == 0 else k


def wavelength(period, depth, g: float = 9.81):
    """Wavelength L = 2*pi/k (m) from the linear dispersion relation at depth ``depth`` (m)."""
    k = wavenumber(period, depth, g)
    return 2.0 * np.pi / k
