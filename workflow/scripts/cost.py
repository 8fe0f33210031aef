"""Thin wrapper: the study's runs projected to the cost config's dx and end time
(sphflume.analysis.cost) -> table (CSV + Markdown) and figure (PNG + PDF)."""
import json
import sys
from pathlib import Path

from sphflume.analysis.cost import cost_markdown, matrix_totals, projection_table, study_runs
from sphflume.analysis.tables import load_summaries
from sphflume.plots.cost import cost_projection

with open(snakemake.log[0], "w") as log:  # noqa: F821 (snakemake object)
    sys.stderr = sys.stdout = log
    p = snakemake.params  # noqa: F821
    cost = p.cost
    config = {"geometry": p.geometry, "waves": {"period": p.period},
              "resolution": p.resolution, "physics": p.physics}
    timing = json.loads(Path(snakemake.input.timing).read_text())  # noqa: F821
    runs = study_runs(load_summaries(snakemake.input.summaries), config, cost["dx"])  # noqa: F821
    table = projection_table(runs, timing, cost["dx"], cost["end_time"], list(cost["cores"]))
    totals = matrix_totals(table, list(cost["cores"]))
    out = snakemake.output  # noqa: F821
    table.to_csv(out.table, index=False)
    Path(out.markdown).write_text(cost_markdown(table, totals, timing, list(cost["cores"])))
    machine = timing.get("machine", {})
    cost_projection(table, list(cost["cores"]), out.png,
                    note=f"Numerics: {timing.get('numerics', 'the study config')}. "
                         f"Cost per particle-step timed on {machine.get('cpu', 'this machine')} "
                         f"({machine.get('cpus', '?')} CPUs); steps from each case's run at "
                         f"dx = {table.run_dx_m.iloc[0] * 1e3:g} mm.")
    print(f"wrote {out.table}, {out.markdown}, {out.png}; totals {totals}")
