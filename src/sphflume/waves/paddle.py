"""Piston wavemaker motion: target signal, ramp, active absorption, drift correction.

The solver owns one :class:`PistonPaddle`, calls :meth:`PistonPaddle.velocity` /
:meth:`PistonPaddle.position_at` at its stages and :meth:`PistonPaddle.update` once per
completed time step with the free-surface elevation it measured at the paddle face. The class
holds only scalars and short tuples, so it is checkpointed with :meth:`to_dict` /
:meth:`from_dict`; recording the paddle history is the solver's job.

Model (all displacements relative to the rest position ``x0``):

* Target, regular wave (linear piston theory, DESIGN section 4): x_t(t) = r(t) (S/2) sin(omega t),
  with the stroke S = H/(H/S) from :func:`sphflume.waves.linear.stroke_for_height` and the ramp
  r(t) = (1 - cos(pi t / t_ramp))/2 for t < t_ramp, 1 after. u_t = dx_t/dt exactly (ramp
  derivative included). The target elevation at the paddle is the propagating mode,
  eta_t(t) = r(t) (H/2) cos(omega t), in phase with the paddle velocity.
* ``order=2`` (regular wave only): Madsen's (1971) second-order correction
  r(t)^2 X_2 sin(2 omega t) is added to x_t (:func:`sphflume.waves.second_order.
  madsen_second_order_amplitude`; r^2 because the term is quadratic in the wave amplitude), and
  the target elevation gains the Stokes bound harmonic r(t)^2 a_2 cos(2 omega t)
  (:func:`sphflume.waves.second_order.stokes_second_harmonic_amplitude`), which the absorption
  must not treat as a reflected wave.
* The absorption's reference (``gauge_distance`` x_g, m: where the elevation is measured, in
  front of the face; the flume measures ABSORPTION_GAUGE_DX dx from it): linear theory there,
  each component X sin(omega t + psi) giving X [m_0 cos(omega t + psi - k x_g)
  + E(x_g) sin(omega t + psi)] with the evanescent near field E
  (:func:`sphflume.waves.linear.piston_near_field`), the bound harmonic shifted by -2 k x_g.
  Without it (``gauge_distance=None``) the reference is eta_t, the progressive wave at the face:
  at x_g = 2 dx = 5 cm (dx = 25 mm, h = 0.326 m) that reads the 0.87 s component of a
  coupled record 16 degrees late for the propagation and misses a near field of 0.14 of it in
  quadrature, errors the absorption then "corrects" by shifting the paddle's phase (+21 degrees
  at dx = 40 mm, validation/coupling_bichromatic.py).
* Target from an elevation series (coupling, :mod:`sphflume.waves.coupling`): components
  a_n cos(2 pi f_n t + theta_n) at the coupling section x_c give
  x_t(t) = r(t) sum_n X_n sin(omega_n t + psi_n), X_n = a_n/m1(k_n h),
  psi_n = theta_n + k_n (x_c - x0), and eta_t(t) = r(t) sum_n a_n cos(omega_n t + psi_n) at the
  paddle. The ramp time, the drift time and the ``transfer_function`` gain then use the period
  of the most energetic component (:attr:`PistonPaddle.reference_period`).
* Active absorption (Didier & Neves 2012; the same family as Schaffer & Klopman 2000 and the
  AWAS of DualSPHysics): the paddle adds the velocity that would absorb the wave reflected back
  to it, u_a = -G (e - e_mean), with the elevation error e = eta_measured - eta_t at the paddle
  face and the gain G = sqrt(g/h) (shallow-water, as in the paper) or, with
  ``absorption_gain="transfer_function"``, G = omega/(H/S)(kh) evaluated at the target period
  (exact linear gain for a piston at that frequency).
* Drift correction (our choice, documented here): the absorption displacement
  D = x_p - x_t obeys dD/dt = u_a - D/tau, and the error is high-passed by subtracting its
  running mean e_mean (de_mean/dt = (e - e_mean)/tau). Both use the time constant
  tau = ``drift_time`` (default 2 wave periods; 10 let the paddle drift by a third of its
  stroke in a closed flume, validation/absorption.py). A constant elevation bias then produces a
  displacement that peaks at G*E*tau/e (e = 2.718...) after tau and decays back to zero, so the
  mean paddle position returns to its origin; components with omega*tau >> 1 (the waves) pass
  almost unchanged (gain error about 1/(omega tau) in phase, 1/(omega tau)^2 in amplitude).

Without absorption x_p = x_t exactly. Without drift correction (``drift_time=None``) the
absorption displacement is the plain integral of u_a.

References
- M. Didier, M. G. Neves (2012), "A semi-infinite numerical wave flume using smoothed particle
  hydrodynamics", Int. J. Offshore Polar Eng. 22(3), 193-199.
- H. A. Schaffer, G. Klopman (2000), "Review of multidirectional active wave absorption
  methods", J. Waterway, Port, Coastal, Ocean Eng. 126(2), 88-97.
- R. G. Dean, R. A. Dalrymple (1991), *Water Wave Mechanics for Engineers and Scientists*,
  section 6.3 (piston wavemaker).
- O. S. Madsen (1971), "On the generation of long waves", J. Geophys. Res. 76(36), 8672-8683.
- E. Didier et al. (2013b), coupling of FLUINCO and SPH (see :mod:`sphflume.waves.coupling`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from sphflume.waves.coupling import paddle_phase, piston_displacement_amplitude
from sphflume.waves.dispersion import wavenumber
from sphflume.waves.linear import piston_near_field, piston_transfer_kh
from sphflume.waves.second_order import (madsen_second_order_amplitude,
                                         stokes_second_harmonic_amplitude)

__all__ = ["PistonPaddle", "ABSORPTION_GAINS", "DEFAULT_RAMP_PERIODS", "DEFAULT_DRIFT_PERIODS",
           "GENERATION_ORDERS", "ABSORPTION_GAUGE_DX"]

#: accepted values of ``absorption_gain``
ABSORPTION_GAINS = ("shallow_water", "transfer_function")
#: accepted values of ``order`` (1: linear; 2: Madsen 1971 second-order correction)
GENERATION_ORDERS = (1, 2)
#: default ramp duration, in wave periods
DEFAULT_RAMP_PERIODS = 2.0
#: default drift-correction time constant, in wave periods
DEFAULT_DRIFT_PERIODS = 2.0
#: the flume measures the absorption's elevation this many dx in front of the paddle face
ABSORPTION_GAUGE_DX = 2.0


def _ramp(t: float, ramp_time: float) -> tuple[float, float]:
    """Ramp r(t) = (1 - cos(pi t/t_ramp))/2 on [0, t_ramp] (1 after, 0 before) and dr/dt."""
    if ramp_time <= 0.0 or t >= ramp_time:
        return 1.0, 0.0
    if t <= 0.0:
        return 0.0, 0.0
    phase = math.pi * t / ramp_time
    return 0.5 * (1.0 - math.cos(phase)), 0.5 * math.pi / ramp_time * math.sin(phase)


def _float_tuple(values) -> tuple[float, ...] | None:
    return None if values is None else tuple(float(v) for v in values)


@dataclass
class PistonPaddle:
    """State and motion law of a piston wavemaker (see the module docstring).

    Regular wave: ``height`` H (m), ``period`` T (s) and ``order`` (1, or 2 for Madsen's
    second-order correction). Elevation series (coupling): instead of H and T, the components
    at the coupling section, ``component_frequency`` (Hz), ``component_amplitude`` (m) and
    ``component_phase`` (rad; eta = a cos(2 pi f t + phase)), and ``x_coupling`` (m, default
    x0). Common: ``depth`` h at the paddle (m), ``x0`` rest position of the paddle face (m),
    ``gauge_distance`` (m, or None) where the absorption's elevation is measured in front of
    the face,
    ``ramp_time`` (s, default 2 reference periods), ``absorption`` (bool), ``drift_time`` tau
    (s, default 2 reference periods; ``drift_correction=False`` turns the correction off),
    ``absorption_gain`` ("shallow_water" or "transfer_function"), ``gravity`` g (m/s^2).
    State: ``time`` (s), ``offset`` D (m), ``error_mean`` (m).
    """

    height: float | None = None
    period: float | None = None
    depth: float | None = None
    x0: float = 0.0
    ramp_time: float | None = None
    absorption: bool = True
    drift_correction: bool = True
    drift_time: float | None = None
    absorption_gain: str = "shallow_water"
    gravity: float = 9.81
    order: int = 1
    component_frequency: tuple[float, ...] | None = None
    component_amplitude: tuple[float, ...] | None = None
    component_phase: tuple[float, ...] | None = None
    x_coupling: float | None = None
    gauge_distance: float | None = None
    # state
    time: float = 0.0
    offset: float = 0.0
    error_mean: float = 0.0
    # derived (not part of the state)
    stroke: float = field(init=False, repr=False)
    omega: float = field(init=False, repr=False)
    wavenumber: float = field(init=False, repr=False)
    transfer: float = field(init=False, repr=False)
    gain: float = field(init=False, repr=False)
    reference_period: float = field(init=False, repr=False)
    second_order_amplitude: float = field(init=False, repr=False)
    bound_harmonic_amplitude: float = field(init=False, repr=False)
    _omegas: np.ndarray = field(init=False, repr=False, compare=False)
    _displacement_amplitudes: np.ndarray = field(init=False, repr=False, compare=False)
    _phases: np.ndarray = field(init=False, repr=False, compare=False)
    _elevation_amplitudes: np.ndarray = field(init=False, repr=False, compare=False)
    #: (omega, phase, X, a) per component as floats, and the last (t, _linear_terms(t))
    _components: tuple = field(init=False, repr=False, compare=False)
    #: (c, s) per component: linear theory at the absorption gauge is
    #: r(t) sum (c cos(omega t + psi) + s sin(omega t + psi)); and the bound harmonic's phase
    #: lag 2 k x_g there
    _gauge_terms: tuple = field(init=False, repr=False, compare=False)
    _gauge_harmonic_lag: float = field(init=False, repr=False, compare=False, default=0.0)
    _linear_cache: tuple | None = field(init=False, repr=False, compare=False, default=None)

    @property
    def is_series(self) -> bool:
        """True when the target comes from an elevation series (coupling)."""
        return self.component_frequency is not None

    def __post_init__(self) -> None:
        if not (self.depth is not None and math.isfinite(self.depth) and self.depth > 0.0):
            raise ValueError(f"PistonPaddle.depth must be finite and > 0, got {self.depth!r}")
        if not (math.isfinite(self.gravity) and self.gravity > 0.0):
            raise ValueError(f"PistonPaddle.gravity must be finite and > 0, got {self.gravity!r}")
        if self.absorption_gain not in ABSORPTION_GAINS:
            raise ValueError(
                f"PistonPaddle.absorption_gain must be one of {ABSORPTION_GAINS}, "
                f"got {self.absorption_gain!r}"
            )
        if self.order not in GENERATION_ORDERS:
            raise ValueError(f"PistonPaddle.order must be one of {GENERATION_ORDERS}, "
                             f"got {self.order!r}")
        self.component_frequency = _float_tuple(self.component_frequency)
        self.component_amplitude = _float_tuple(self.component_amplitude)
        self.component_phase = _float_tuple(self.component_phase)
        g, h = self.gravity, self.depth
        if self.is_series:
            self._init_series()
        else:
            self._init_regular()
        self._components = tuple(zip(self._omegas.tolist(), self._phases.tolist(),
                                     self._displacement_amplitudes.tolist(),
                                     self._elevation_amplitudes.tolist()))
        self._init_gauge_terms()
        if self.ramp_time is None:
            self.ramp_time = DEFAULT_RAMP_PERIODS * self.reference_period
        if self.ramp_time < 0.0:
            raise ValueError(f"PistonPaddle.ramp_time must be >= 0 s, got {self.ramp_time!r}")
        if self.drift_time is None:
            self.drift_time = DEFAULT_DRIFT_PERIODS * self.reference_period
        if self.drift_correction and not self.drift_time > 0.0:
            raise ValueError(f"PistonPaddle.drift_time must be > 0 s, got {self.drift_time!r}")
        if self.absorption_gain == "shallow_water":
            self.gain = math.sqrt(g / h)
        else:
            self.gain = self.omega / self.transfer

    def _init_regular(self) -> None:
        for name in ("height", "period"):
            value = getattr(self, name)
            if not (value is not None and math.isfinite(value) and value > 0.0):
                raise ValueError(f"PistonPaddle.{name} must be finite and > 0, got {value!r}")
        if self.component_amplitude is not None or self.component_phase is not None \
                or self.x_coupling is not None:
            raise ValueError("PistonPaddle: component_* and x_coupling belong to a series "
                             "target (give component_frequency too, and no height/period)")
        g, h = self.gravity, self.depth
        self.reference_period = self.period
        self.omega = 2.0 * math.pi / self.period
        self.wavenumber = float(wavenumber(self.period, h, g))
        self.transfer = float(piston_transfer_kh(self.wavenumber * h))
        self.stroke = self.height / self.transfer
        self._omegas = np.array([self.omega])
        self._displacement_amplitudes = np.array([0.5 * self.stroke])
        self._phases = np.zeros(1)
        self._elevation_amplitudes = np.array([0.5 * self.height])
        if self.order == 2:
            self.second_order_amplitude = float(
                madsen_second_order_amplitude(self.height, self.period, h, g))
            self.bound_harmonic_amplitude = float(
                stokes_second_harmonic_amplitude(self.height, self.period, h, g))
        else:
            self.second_order_amplitude = 0.0
            self.bound_harmonic_amplitude = 0.0

    def _init_series(self) -> None:
        if self.height is not None or self.period is not None:
            raise ValueError("PistonPaddle: a series target (component_*) takes no height or "
                             "period")
        if self.order != 1:
            raise ValueError("PistonPaddle: second-order generation (order=2) is for a regular "
                             "wave only")
        f, a, phase = self.component_frequency, self.component_amplitude, self.component_phase
        if a is None or phase is None or not (len(f) == len(a) == len(phase) >= 1):
            raise ValueError("PistonPaddle: component_frequency, component_amplitude and "
                             "component_phase must be given together, of equal length >= 1")
        f, a, phase = np.array(f), np.array(a), np.array(phase)
        if not (np.all(np.isfinite(f)) and np.all(f > 0.0)):
            raise ValueError("PistonPaddle.component_frequency must be finite and > 0 Hz")
        if not (np.all(np.isfinite(a)) and np.all(a >= 0.0) and np.all(np.isfinite(phase))):
            raise ValueError("PistonPaddle.component_amplitude must be finite and >= 0, "
                             "component_phase finite")
        if self.x_coupling is None:
            self.x_coupling = self.x0
        g, h = self.gravity, self.depth
        k = np.asarray(wavenumber(1.0 / f, h, g), dtype=float).reshape(f.shape)
        self._omegas = 2.0 * np.pi * f
        self._displacement_amplitudes = np.asarray(
            piston_displacement_amplitude(a, f, h, g), dtype=float).reshape(f.shape)
        self._phases = np.asarray(paddle_phase(phase, k, self.x_coupling, self.x0),
                                  dtype=float).reshape(f.shape)
        self._elevation_amplitudes = a
        peak = int(np.argmax(a))
        self.reference_period = float(1.0 / f[peak])
        self.omega = float(self._omegas[peak])
        self.wavenumber = float(k[peak])
        self.transfer = float(piston_transfer_kh(self.wavenumber * h))
        self.stroke = 2.0 * float(np.sum(self._displacement_amplitudes))
        self.second_order_amplitude = 0.0
        self.bound_harmonic_amplitude = 0.0

    def _init_gauge_terms(self) -> None:
        """Linear-theory terms of the absorption's reference at ``gauge_distance`` (None: the
        progressive wave at the face, the former reference)."""
        distance = self.gauge_distance
        if distance is not None and not (math.isfinite(distance) and distance >= 0.0):
            raise ValueError(f"PistonPaddle.gauge_distance must be finite and >= 0 m or None, "
                             f"got {distance!r}")
        self.gauge_distance = None if distance is None else float(distance)
        terms = []
        for omega, _, amp_x, amp_eta in self._components:
            if self.gauge_distance is None:
                terms.append((amp_eta, 0.0))
                continue
            period = 2.0 * math.pi / omega
            k = float(wavenumber(period, self.depth, self.gravity))
            lag = k * self.gauge_distance
            near = piston_near_field(period, self.depth, self.gauge_distance, g=self.gravity)
            # cos(arg - lag) = cos(arg) cos(lag) + sin(arg) sin(lag)
            terms.append((amp_eta * math.cos(lag), amp_eta * math.sin(lag) + amp_x * near))
        self._gauge_terms = tuple(terms)
        self._gauge_harmonic_lag = (0.0 if self.gauge_distance is None
                                    else 2.0 * self.wavenumber * self.gauge_distance)

    # --- target ---------------------------------------------------------------------------
    @property
    def amplitude(self) -> float:
        """Paddle displacement amplitude S/2 (m); for a series, the sum of the components'."""
        return 0.5 * self.stroke

    @property
    def max_displacement(self) -> float:
        """Upper bound of |x_t| (m): the components' amplitudes plus |X_2| (order 2)."""
        return float(np.sum(self._displacement_amplitudes)) + abs(self.second_order_amplitude)

    def _linear_terms(self, t: float):
        """(sum X sin, sum X omega cos, sum a cos, linear theory at the absorption gauge) of
        the linear components at time t.

        Plain floats (a solver stage asks for the motion several times at one t, and numpy's
        per-call cost on arrays of a few components is 20 us); the last result is kept."""
        cached = self._linear_cache
        if cached is not None and cached[0] == t:
            return cached[1]
        x = u = eta = eta_gauge = 0.0
        for (omega, phase, amp_x, amp_eta), (c_g, s_g) in zip(self._components,
                                                             self._gauge_terms):
            arg = omega * t + phase
            sin, cos = math.sin(arg), math.cos(arg)
            x += amp_x * sin
            u += amp_x * omega * cos
            eta += amp_eta * cos
            eta_gauge += c_g * cos + s_g * sin
        self._linear_cache = (t, (x, u, eta, eta_gauge))
        return x, u, eta, eta_gauge

    def target_displacement(self, t: float) -> float:
        """Target displacement x_t(t) (m) from the rest position: r(t) (S/2) sin(omega t) for a
        regular wave, plus r(t)^2 X_2 sin(2 omega t) at order 2; r(t) sum X_n sin(omega_n t +
        psi_n) for a series."""
        r, _ = _ramp(t, self.ramp_time)
        x, _, _, _ = self._linear_terms(t)
        out = r * x
        if self.second_order_amplitude:
            out += r * r * self.second_order_amplitude * math.sin(2.0 * self.omega * t)
        return out

    def target_velocity(self, t: float) -> float:
        """Target velocity u_t = dx_t/dt (m/s), ramp derivative included."""
        r, dr = _ramp(t, self.ramp_time)
        x, u, _, _ = self._linear_terms(t)
        out = dr * x + r * u
        if self.second_order_amplitude:
            two_omega = 2.0 * self.omega
            x2 = self.second_order_amplitude
            out += (2.0 * r * dr * x2 * math.sin(two_omega * t)
                    + r * r * x2 * two_omega * math.cos(two_omega * t))
        return out

    def target_elevation(self, t: float) -> float:
        """Target elevation at the paddle (m), linear theory: r(t) (H/2) cos(omega t) (plus
        r(t)^2 a_2 cos(2 omega t) at order 2), or r(t) sum a_n cos(omega_n t + psi_n)."""
        r, _ = _ramp(t, self.ramp_time)
        _, _, eta, _ = self._linear_terms(t)
        out = r * eta
        if self.bound_harmonic_amplitude:
            out += r * r * self.bound_harmonic_amplitude * math.cos(2.0 * self.omega * t)
        return out

    def gauge_target_elevation(self, t: float) -> float:
        """The absorption's reference (m): linear theory at the gauge ``gauge_distance`` in
        front of the face, near field included (module docstring); target_elevation(t) when
        gauge_distance is None."""
        r, _ = _ramp(t, self.ramp_time)
        _, _, _, eta = self._linear_terms(t)
        out = r * eta
        if self.bound_harmonic_amplitude:
            out += r * r * self.bound_harmonic_amplitude * math.cos(
                2.0 * self.omega * t - self._gauge_harmonic_lag)
        return out

    # --- corrected motion ---------------------------------------------------------------
    def _correction_velocity(self, t: float, eta_measured: float) -> float:
        """u_a - D/tau: absorption velocity plus drift restoring term (m/s)."""
        u = 0.0
        if self.absorption:
            error = eta_measured - self.gauge_target_elevation(t)
            if self.drift_correction:
                error -= self.error_mean
            u -= self.gain * error
        if self.drift_correction:
            u -= self.offset / self.drift_time
        return u

    def velocity(self, t: float, eta_measured: float) -> float:
        """Paddle velocity u_p (m/s) at time t for the elevation measured at the paddle face.

        u_p = u_t(t) - G (eta_measured - eta_t(t) - e_mean) - D/tau (see module docstring);
        with absorption off, eta_measured is ignored.
        """
        return self.target_velocity(t) + self._correction_velocity(t, eta_measured)

    def displacement_at(self, t: float) -> float:
        """Displacement (m) from x0 at time t within the current step (offset D held fixed)."""
        return self.target_displacement(t) + self.offset

    def position_at(self, t: float) -> float:
        """Absolute x (m) of the paddle face at time t within the current step."""
        return self.x0 + self.displacement_at(t)

    @property
    def displacement(self) -> float:
        """Current displacement of the paddle face from x0 (m)."""
        return self.displacement_at(self.time)

    @property
    def position(self) -> float:
        """Current absolute x of the paddle face (m)."""
        return self.position_at(self.time)

    def update(self, t: float, dt: float, eta_measured: float) -> None:
        """Advance the paddle state from t to t + dt (explicit Euler on D and e_mean).

        ``t`` must equal the paddle's current ``time`` (guards against skipped or repeated
        calls); ``eta_measured`` is the elevation at the paddle face at time t (m).
        """
        if not abs(t - self.time) <= 1e-9 * max(1.0, abs(t)):
            raise ValueError(
                f"PistonPaddle.update called at t={t!r} but the paddle state is at "
                f"time={self.time!r}"
            )
        if not (math.isfinite(dt) and dt > 0.0):
            raise ValueError(f"PistonPaddle.update: dt must be finite and > 0 s, got {dt!r}")
        if not math.isfinite(eta_measured):
            raise ValueError(f"PistonPaddle.update: eta_measured is not finite ({eta_measured!r})")
        d_offset = self._correction_velocity(t, eta_measured)
        if self.absorption and self.drift_correction:
            error = eta_measured - self.gauge_target_elevation(t)
            self.error_mean += dt * (error - self.error_mean) / self.drift_time
        self.offset += dt * d_offset
        self.time = t + dt

    # --- checkpointing ------------------------------------------------------------------
    _FIELDS = (
        "height", "period", "depth", "x0", "ramp_time", "absorption", "drift_correction",
        "drift_time", "absorption_gain", "gravity", "order", "component_frequency",
        "component_amplitude", "component_phase", "x_coupling", "gauge_distance", "time",
        "offset", "error_mean",
    )

    def to_dict(self) -> dict:
        """Parameters and state as a plain dict (floats, bools, str, lists) for checkpoints."""
        out = {}
        for name in self._FIELDS:
            value = getattr(self, name)
            out[name] = list(value) if isinstance(value, tuple) else value
        return out

    @classmethod
    def from_dict(cls, data: dict) -> "PistonPaddle":
        """Rebuild a paddle (parameters and state) from :meth:`to_dict` output."""
        unknown = set(data) - set(cls._FIELDS)
        if unknown:
            raise ValueError(f"PistonPaddle.from_dict: unknown keys {sorted(unknown)}")
        return cls(**data)

    @classmethod
    def from_wave(cls, wave, depth: float, x0: float = 0.0, gravity: float = 9.81,
                  gauge_distance: float | None = None) -> "PistonPaddle":
        """A fresh paddle for a resolved :class:`sphflume.scene.model.Wave` at depth h (m),
        its absorption gauge ``gauge_distance`` (m) in front of the face."""
        series = {}
        if wave.type == "series":
            c = wave.components
            series = dict(component_frequency=c.frequency, component_amplitude=c.amplitude,
                          component_phase=c.phase, x_coupling=wave.x_coupling)
        return cls(
            height=wave.height,
            period=wave.period,
            order=wave.order,
            **series,
            depth=depth,
            x0=x0,
            ramp_time=wave.ramp_time,
            absorption=wave.absorption,
            drift_correction=wave.drift_correction,
            drift_time=wave.drift_time,
            absorption_gain=wave.absorption_gain,
            gravity=gravity,
            gauge_distance=gauge_distance,
        )

    @classmethod
    def from_scene(cls, scene) -> "PistonPaddle":
        """Build the paddle of a loaded :class:`sphflume.scene.Scene` (its ``paddle`` block),
        with the absorption gauge where the flume measures: ABSORPTION_GAUGE_DX dx from the
        face."""
        p = scene.paddle
        if p is None:
            raise ValueError("scene has no paddle")
        return cls.from_wave(p.wave, depth=scene.paddle_depth(), x0=p.x0,
                             gravity=scene.numerics.gravity,
                             gauge_distance=ABSORPTION_GAUGE_DX * scene.numerics.dx)
