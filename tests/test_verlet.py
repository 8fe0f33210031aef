"""Verlet time integration (one rate evaluation per step): the scheme itself and the SPH checks
of the core with it (a resumed Verlet run: tests/test_flume.py; across a split:
tests/test_splitting.py)."""
import numpy as np
import pytest

from sphflume.scene import SceneError, scene_from_dict
from sphflume.sph.integrator import verlet_step
from sphflume.validation import tanks


def test_verlet_step_is_exact_for_a_constant_acceleration_with_uneven_steps():
    # r_{n+1} = r_n + dt v_n + dt^2/2 a and v_{n+1} = v_{n-1} + (dt_{n-1} + dt_n) a are exact
    # for constant a whatever the steps; with 2 dt for the sum (SPHysics 2D, DualSPHysics) the
    # short step below would throw the velocity back by about a * dt
    n = 3
    x0, v0, acc, drho = np.array([0.0, 1.0, -2.0]), np.array([0.5, -1.0, 0.0]), -9.81, 40.0
    x, z = x0.copy(), np.zeros(n)
    u, w, rho = v0.copy(), np.zeros(n), np.full(n, 1000.0)
    u_prev, w_prev, rho_prev = np.zeros(n), np.zeros(n), np.zeros(n)
    ax, az, drho_dt = np.full(n, acc), np.zeros(n), np.full(n, drho)
    t, dt_prev = 0.0, 0.0
    for k, dt in enumerate([1e-3, 1.2e-3, 0.9e-3, 1.1e-5, 1e-3, 1.3e-3]):
        verlet_step(n, dt, dt_prev, k == 0, x, z, u, w, rho, u_prev, w_prev, rho_prev,
                    u, w, ax, az, drho_dt)
        t += dt
        dt_prev = dt
        np.testing.assert_allclose(x, x0 + v0 * t + 0.5 * acc * t * t, rtol=0, atol=1e-13)
        np.testing.assert_allclose(u, v0 + acc * t, rtol=0, atol=1e-13)
        np.testing.assert_allclose(rho, 1000.0 + drho * t, rtol=0, atol=1e-10)


@pytest.mark.parametrize("euler_every, lagged, grows", [
    (40, False, True), (10, False, False), (10, True, False), (40, True, False),
    (1000, True, False)])
def test_verlet_damping_flip_mode(euler_every, lagged, grows):
    # a velocity-dependent force F = -k v (the wall barrier's: stronger approaching, weaker
    # receding) in the leapfrog v_{n+1} = v_{n-1} + 2 dt F(v_n) has a second root near
    # -(1 + k dt): a mode that flips sign every step. Each Euler step leaves only a trace of
    # it; between them it grows as (1 + k dt)^N. k dt = 0.2 (a particle deep in a barrier at
    # CFL 0.3): every 40 steps (SPHysics 2D) it outgrows the decay, every 10 it does not.
    # With the force of t_{n-1} in the leapfrog step (``lagged``, as Solver._rates(lagged=True)
    # takes its damping terms; the Euler step takes F(v_n)): v_{n+1} = v_{n-1} (1 - 2 k dt),
    # both roots at +-sqrt(1 - 2 k dt), so no mode grows, with or without Euler steps
    n, dt, k = 1, 1e-4, 2000.0
    x, z, w = np.zeros(n), np.zeros(n), np.zeros(n)
    u, rho = np.ones(n), np.full(n, 1000.0)
    u_prev, w_prev, rho_prev = np.zeros(n), np.zeros(n), np.zeros(n)
    history = []
    for step in range(200):
        euler = step % euler_every == 0
        force = -k * (u_prev if lagged and not euler else u)
        verlet_step(n, dt, dt if step else 0.0, euler, x, z, u, w, rho,
                    u_prev, w_prev, rho_prev, u, w, force, np.zeros(n), np.zeros(n))
        history.append(abs(u[0]))
    if grows:  # from 1 m/s, where the true motion has decayed to exp(-40)
        assert max(history[-40:]) > 1.0
    else:
        assert max(history[-40:]) < 1e-3 and max(history) <= 1.0


def test_verlet_still_tank_stays_at_rest():
    # measured (1.0 m x 0.4 m, dx = 0.02 m, 2 s after the settle): max speed 0.018 m/s (0.9 %
    # of sqrt(g h)), pressure error 5.4 % with the damping terms lagged and the Euler step
    # every 10 steps (t_n damping: 0.029 m/s and 5.2 %; 3.7 % every 40, 6.8 % every 20: the
    # largest error of a few rows moves that much with the step sequence; predictor-corrector
    # 5.3 %: the xfail in test_sph_core), in 15,430 steps as the predictor-corrector's
    # 15,430, at half the rates
    solver, mass0, metrics = tanks.settled_still_tank_metrics(integrator="verlet")
    print(f"still tank, Verlet: max speed {metrics.max_speed:.4f} m/s, pressure error "
          f"{metrics.max_pressure_error:.3f}, zero-pressure level "
          f"{metrics.zero_pressure_level:.4f} m")
    assert metrics.max_speed < 0.02 * metrics.reference_speed
    assert metrics.max_pressure_error < 0.10
    assert metrics.escaped == 0 and metrics.crossed_walls == 0
    assert np.array_equal(np.sort(solver.mass), mass0)


@pytest.mark.parametrize("precision", ["float64", "float32"])
def test_verlet_dam_break_front_follows_martin_and_moyce(precision):
    # measured: RMS 0.013, shift -0.28 in both precisions (the predictor-corrector: the same)
    history, solver = tanks.dam_break_front_history(a=0.2, dx=0.01, samples=35,
                                                    integrator="verlet",
                                                    pair_precision=precision)
    rms, shift = tanks.front_rms_error(history, max_shift=0.3)
    print(f"dam break, Verlet, {precision} pairs: RMS {rms:.3f}, fitted shift {shift:+.2f}")
    assert rms < 0.10
    assert solver.escaped_total == 0
    assert solver.stages_per_step == 1


def test_unknown_integrator_is_refused():
    with pytest.raises(ValueError, match="integrator must be one of"):
        tanks.still_tank(width=0.4, depth=0.2, dx=0.02, integrator="rk4")
    with pytest.raises(ValueError, match="pair_precision must be one of"):
        tanks.still_tank(width=0.4, depth=0.2, dx=0.02, pair_precision="float16")
    with pytest.raises(ValueError, match="verlet_euler_every must be >= 1"):
        tanks.still_tank(width=0.4, depth=0.2, dx=0.02, integrator="verlet",
                         verlet_euler_every=0)


def test_scene_names_a_bad_integrator():
    doc = {"numerics": {"dx": 0.02, "integrator": "leapfrog"},
           "walls": [{"name": "tank", "vertices": [[0.0, 0.5], [0.0, 0.0], [0.5, 0.0],
                                                   [0.5, 0.5]], "fluid_side": "left"}],
           "fluid": [{"type": "fill", "name": "water", "level": 0.2}],
           "run": {"end_time": 1.0}}
    with pytest.raises(SceneError, match=r"numerics\.integrator.*leapfrog"):
        scene_from_dict(doc)


def test_study_config_chooses_the_integrator_of_every_case():
    from sphflume.scene.breakwater import breakwater_from_config
    from sphflume.study import validate_config

    def config(**resolution):
        return validate_config({"cases": [{"id": "d0.326_H0.12", "d": 0.326, "H": 0.12}],
                                "analysis": {"window": [1.0, 2.0]},
                                "resolution": {"dx": 0.05, "end_time": 2.0, **resolution}})

    default = breakwater_from_config(config(), 0.326, 0.12, warn=False)
    assert default.numerics.integrator == "predictor_corrector"
    assert (default.numerics.cfl, default.numerics.pair_precision) == (0.2, "float64")
    chosen = config(integrator="verlet")
    assert breakwater_from_config(chosen, 0.326, 0.12, warn=False).numerics.integrator == "verlet"
    # the fast overlay of the paper profile (config/fast.yaml)
    import yaml
    from pathlib import Path
    fast = yaml.safe_load((Path(__file__).parents[1] / "config" / "fast.yaml").read_text())
    scene = breakwater_from_config(config(**fast["resolution"]), 0.326, 0.12, warn=False)
    assert (scene.numerics.integrator, scene.numerics.cfl, scene.numerics.pair_precision) == (
        "verlet", 0.3, "float32")
