"""One chunk of the shared fit's refinement design: every fit_shared_jobs-th point that
engine_shared_points.py drew around the first shared posterior, simulated and processed
as this database's records are (docs/method.md §4.3), on one core. engine_shared_local.py
joins the chunks."""

import sys
import time
from typing import TYPE_CHECKING

from gaitfractal.data import cleaning_for
from gaitfractal.fit import refinement_chunk, simulate_design
from gaitfractal.io import read_table, write_table
from gaitfractal.model import SCPGParams
from gaitfractal.settings import AnalysisSettings, CleaningSettings, ModelSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
db = snakemake.wildcards.database
chunk = int(snakemake.wildcards.chunk)
model = ModelSettings.from_config(p.model)
analysis = AnalysisSettings.from_config(p.analysis)
cleaning = cleaning_for(db, CleaningSettings.from_config(p.cleaning))
base = SCPGParams(**model.overrides())


def simulate(points):
    return simulate_design(points, base, analysis=analysis, cleaning=cleaning,
                           n_jobs=snakemake.threads)


start = time.perf_counter()
points = read_table(snakemake.input.points)
# no points when there is no refinement anywhere (engine_rounds = 0)
table = points if points.empty else refinement_chunk(points, simulate, chunk, p.jobs)
# exact floats: the join writes the table as one job would have
write_table(table, snakemake.output[0], float_format="%.17g")
print(f"engine: chunk {chunk} of {p.jobs}, {len(table)} shared refinement series in "
      f"{time.perf_counter() - start:.1f} s", file=sys.stderr)
