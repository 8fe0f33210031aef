"""Thin wrapper: sphflume.analysis.convergence table + sphflume.plots.convergence figure."""
import json
import sys

from sphflume.analysis.convergence import convergence_table
from sphflume.analysis.tables import to_markdown
from sphflume.plots.convergence import speed_against_error

with open(snakemake.log[0], "w") as log:  # noqa: F821 (snakemake object)
    sys.stderr = sys.stdout = log
    out = snakemake.output  # noqa: F821
    summaries = [json.loads(open(path).read()) for path in snakemake.input]  # noqa: F821
    table = convergence_table(summaries)
    table.to_csv(out.table, index=False)
    with open(out.markdown, "w") as fh:
        fh.write(to_markdown(table) + "\n")
    speed_against_error(table, out.png[:-len(".png")])
    print(f"wrote {out.table}, {out.markdown}, {out.png}, {out.pdf}: {len(summaries)} runs")
