"""Tables 1-4, regimes and reflection tables from synthetic case summaries, checked against the
paper's CSVs (resources/paper)."""
import math

import numpy as np
import pandas as pd
import pytest

from sphflume.analysis import paper
from sphflume.analysis.case import analyse_case
from sphflume.analysis.synthetic import write_synthetic_run
from sphflume.analysis.tables import (TABLES, fmax_formula_table, force_maxima_table,
                                      reflection_table, regimes_table, to_markdown,
                                      write_all_tables)
from sphflume.scene.breakwater import PAPER_GEOMETRY

CASES = [("d0.206_H0.12", 0.206, 0.12, ("depth",), False),
         ("d0.326_H0.12", 0.326, 0.12, ("depth", "height"), False),
         ("d0.326_H0.06", 0.326, 0.06, ("height",), True),
         ("d0.300_H0.12", 0.300, 0.12, ("depth",), False)]   # not a paper case


@pytest.fixture(scope="module")
def summaries(tmp_path_factory):
    out = []
    for i, (cid, d, H, series, single) in enumerate(CASES):
        run = write_synthetic_run(tmp_path_factory.mktemp(cid), case=cid, d=d, H=H,
                                  end_time=10.0, first=250.0, second=150.0, single=single,
                                  seed=i)
        out.append(analyse_case(run.forces, 1.3, (3.0, 10.0), 10.0, geometry=PAPER_GEOMETRY,
                                d=d, H=H, case=cid, series=series).summary)
    return out


def test_table1_relative_differences_against_paper_csv(summaries):
    t1 = force_maxima_table(summaries, "depth")
    assert list(t1["case"].unique()) == ["d0.206_H0.12", "d0.300_H0.12", "d0.326_H0.12"]
    ref = paper.load_force_maxima()
    for row in t1.itertuples():
        p = ref[(ref.series == "depth") & np.isclose(ref.d_m, row.d_m)
                & (ref.maximum == row.maximum)]
        if row.case == "d0.300_H0.12":
            assert len(p) == 0 and math.isnan(row.rel_diff_mean)
            continue
        assert row.paper_mean_N == pytest.approx(float(p.mean_N.iloc[0]))
        assert row.rel_diff_mean == pytest.approx(row.ours_mean_N / float(p.mean_N.iloc[0]) - 1)
        assert row.rel_diff_max == pytest.approx(row.ours_max_N / float(p.max_N.iloc[0]) - 1)
    s = next(s for s in summaries if s["case"]["id"] == "d0.206_H0.12")
    first = t1[(t1.case == "d0.206_H0.12") & (t1.maximum == "first")].iloc[0]
    assert first.ours_mean_N == pytest.approx(s["maxima"]["raw"]["total"]["first"]["mean_N"])
    assert first.lowpass_mean_N == pytest.approx(
        s["maxima"]["lowpass"]["total"]["first"]["mean_N"])
    assert first.lowpass_n_waves == s["maxima"]["lowpass"]["total"]["first"]["n_waves"] > 0
    assert first.dx_m == 0.02 and first.n_particles == 4400 and first.wall_seconds == 123.4


def test_table3_single_maxima(summaries):
    t3 = force_maxima_table(summaries, "height")
    single = t3[t3.case == "d0.326_H0.06"]
    assert list(single.maximum) == ["single"]
    assert single.paper_mean_N.iloc[0] == pytest.approx(169.941)


def test_table2_formulas_and_like_with_like(summaries):
    t2 = fmax_formula_table(summaries, "depth")
    row = t2[t2.case == "d0.326_H0.12"].iloc[0]
    assert row.paper_formula == "goda_takahashi1994"
    assert row.paper_sph_fmax_N == pytest.approx(332.091)
    assert row.rel_diff_sph == pytest.approx(row.sph_fmax_N / 332.091 - 1)
    assert row.ours_formula_wave_N == pytest.approx(row.takahashi_wave_N)
    assert row.rel_diff_formula == pytest.approx(row.takahashi_wave_N / 655.713 - 1)
    assert row.sph_total_over_formula_total == pytest.approx(row.sph_fmax_N /
                                                             row.takahashi_total_N)
    assert row.sph_dyn_over_formula_wave == pytest.approx(
        (row.sph_fmax_N - row.hydrostatic_N) / row.takahashi_wave_N)
    none = t2[t2.case == "d0.206_H0.12"].iloc[0]
    assert none.paper_formula == "none" and pd.isna(none.rel_diff_formula)


def test_regimes_and_reflection_tables(summaries):
    reg = regimes_table(summaries)
    r = reg[reg.case == "d0.326_H0.12"].iloc[0]
    assert r.paper_regime == "impact;quasi_standing"   # the paper names it both ways
    assert r.signal_agrees_with_paper in (True, False)
    assert pd.isna(reg[reg.case == "d0.300_H0.12"].paper_regime.iloc[0])
    refl = reflection_table(summaries)
    assert refl.Kr.to_numpy() == pytest.approx(0.4, abs=0.03)
    assert refl.incident_over_target.to_numpy() == pytest.approx(1.0, abs=0.03)


def test_write_all_tables(tmp_path, summaries):
    written = write_all_tables(summaries, tmp_path)
    assert set(written) == set(TABLES)
    for stem, (csv, md) in written.items():
        assert csv.stat().st_size > 0 and md.stat().st_size > 0
        assert "Force used:" in md.read_text()
    assert "raw signal" in (tmp_path / "table1_force_maxima_depth.md").read_text()
    # an empty series still gives a table saying so
    assert "no cases" in to_markdown(pd.DataFrame(), "t", "n")


def test_a_case_without_waves_keeps_one_empty_row(summaries):
    # no water reached the wall in the window (a case not in the paper, so no paper rows
    # either): one row, n_waves 0, no values, instead of the case missing from the table
    s = next(s for s in summaries if s["case"]["id"] == "d0.300_H0.12")
    dry = {**s, "maxima": {"raw": {"total": {}, "minus_hydrostatic": {}},
                           "lowpass": {"total": {}, "minus_hydrostatic": {}}}}
    t1 = force_maxima_table([dry], "depth")
    assert len(t1) == 1
    row = t1.iloc[0]
    assert row.case == "d0.300_H0.12" and row.maximum == "first" and row.n_waves == 0
    assert pd.isna(row.ours_mean_N) and pd.isna(row.paper_mean_N)


def test_tables_carry_the_flume_level_change_in_mm(summaries):
    import copy
    changed = copy.deepcopy(summaries)
    changed[0]["mean_level"]["flume_level_change_m"] = -0.0042
    table = force_maxima_table(changed, "depth")
    case = changed[0]["case"]["id"]
    assert np.allclose(table[table.case == case].level_change_mm, -4.2)
    # synthetic runs record no flume_level: no number, not a zero
    others = table[table.case != case].level_change_mm
    assert others.isna().all()
