"""One chunk of the shared fit's refinement design: every fit_shared_jobs-th point that
engine_shared_points.py drew around the first shared posterior, simulated and processed
as this database's records are (docs/method.md §4.3), on one core. engine_shared_local.py
joins the chunks."""

import sys
import time
from typing import TYPE_CHECKING

from gaitfractal.fit import design_simulator, refinement_chunk
from gaitfractal.io import read_table, write_table

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
db = snakemake.wildcards.database
chunk = int(snakemake.wildcards.chunk)
simulate = design_simulator(db, p.model, p.analysis, p.cleaning, n_jobs=snakemake.threads)
start = time.perf_counter()
points = read_table(snakemake.input.points)
# no points when there is no refinement anywhere (engine_rounds = 0)
table = points if points.empty else refinement_chunk(points, simulate, chunk, p.jobs)
# exact floats: the join writes the table as one job would have
write_table(table, snakemake.output[0], float_format="%.17g")
print(f"engine: chunk {chunk} of {p.jobs}, {len(table)} shared refinement series in "
      f"{time.perf_counter() - start:.1f} s", file=sys.stderr)
