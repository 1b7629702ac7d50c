"""The sensitivity table and its Markdown summary, from every variant's summaries and
reproduction table; the default variant is checked against the run's Hölder summary."""

import sys
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from gaitfractal.io import read_table, write_table, write_text
from gaitfractal.report import DEFAULT, Variant
from gaitfractal.report.sensitivity import (
    cohort_shifts,
    sensitivity_markdown,
    sensitivity_table,
    verdict_shifts,
)

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

inp, out = snakemake.input, snakemake.output
variants = [Variant(**v) for v in snakemake.params.variants]
summaries = pd.concat([read_table(f) for f in inp.summaries], ignore_index=True)
reps = {v.name: read_table(f) for v, f in zip(variants, inp.reproductions, strict=True)}

# The default variant is the run itself: its records must give the run's h0 and sigma.
run = read_table(inp.default_summary).set_index("record")
mine = summaries[(summaries.variant == DEFAULT) & (summaries.source == "data")]
mine = mine.set_index("series").loc[run.index]
worst = float(np.nanmax(np.abs(mine[["h0", "sigma"]].to_numpy()
                               - run[["h0", "sigma"]].to_numpy())))
if not worst < 1e-9:
    sys.exit(f"the default variant differs from tables/holder_summary.tsv by {worst:.3g}")
notes = [f"Check: the default variant reproduces the run's per-record h0 and sigma "
         f"(tables/holder_summary.tsv) to {worst:.1e}."]
if not snakemake.params.paced:
    notes.append("This database has no pace design: all its records form one condition, "
                 "labelled normal-free as in the records table; there are no model "
                 "ensembles and no paper verdicts.")
for name, rep in reps.items():
    if "note" in rep.columns and snakemake.params.paced:
        notes.append(f"`{name}`: {rep.note.iloc[0]}.")
dropped = summaries[summaries.h0.isna()] if "note" in summaries else summaries.iloc[:0]
for r in dropped.itertuples(index=False):
    notes.append(f"`{r.variant}` drops record {r.series}: {r.note}")
good = {n: r for n, r in reps.items() if "note" not in r.columns}
verdicts = verdict_shifts(good) if DEFAULT in good else None
table = sensitivity_table(variants, cohort_shifts(summaries, variants), verdicts)
write_table(table, out.table, float_format="%.6g")
write_text(out.md, sensitivity_markdown(table, database=snakemake.wildcards.database,
                                        notes=notes))
print(f"{len(variants)} variants, {len(table)} rows; default check {worst:.1e}",
      file=sys.stderr)
