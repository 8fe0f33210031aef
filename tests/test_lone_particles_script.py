"""validation/lone_particles.py's event table, on a synthetic step record."""
import numpy as np
import pandas as pd
import pytest


@pytest.fixture(scope="module")
def script(validation_script):
    return validation_script("lone_particles")


def test_an_event_of_either_probe_reading_is_listed_with_its_peak_and_impulse(script, tmp_path):
    t = np.arange(0.0, 1.0, 1e-3)
    face = np.full(t.size, 50.0)
    one_dx = face.copy()
    spike = (t >= 0.500) & (t < 0.510)           # 10 ms at 1.2 kN/m, on the 1 dx probes only
    one_dx[spike] = 1200.0
    pd.DataFrame({"time_s": t, "step": np.arange(t.size), "probe_force_N_per_m": face,
                  "probe_1dx_force_N_per_m": one_dx, "ghost_reaction_N_per_m": 0.5 * face,
                  "lone_particles": spike.astype(int),
                  "max_pressure_near_panel_Pa": np.where(spike, 25e3, 1e3)}
                 ).to_csv(tmp_path / "steps.csv", index=False)
    table = script.tabulate(tmp_path)
    assert len(table) == 2                            # the event and the whole window
    event = table.iloc[0]
    assert event.event == "0.500-0.509 s" and event.ms_above_threshold == pytest.approx(9.0)
    assert event.probes_1dx_peak_N_per_m == 1200.0 and event.face_probes_peak_N_per_m == 50.0
    # 30 ms either side at 50 N/m plus the spike's 10 ms at 1,200 (trapezoid edges)
    assert event.probes_1dx_impulse_N_s_per_m == pytest.approx(50.0 * 0.069 + 1150.0 * 0.010,
                                                               rel=0.02)
    assert event.lone_particle_steps == 10 and event.max_pressure_near_panel_kPa == 25.0
    assert (tmp_path / "lone_particles.md").read_text().count("|") > 10
