"""The shared fit's refinement design, simulated: every point engine_shared_points.py drew
around the first shared posterior, simulated and processed as this database's records are
(docs/method.md §4.3), on every core of the job."""

import sys
import time
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal.data import cleaning_for
from gaitfractal.fit import refinement_table, simulate_design
from gaitfractal.io import git_commit, read_table, write_table
from gaitfractal.model import SCPGParams
from gaitfractal.settings import AnalysisSettings, CleaningSettings, ModelSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
db = snakemake.wildcards.database
model = ModelSettings.from_config(p.model)
analysis = AnalysisSettings.from_config(p.analysis)
cleaning = cleaning_for(db, CleaningSettings.from_config(p.cleaning))
series_base = SCPGParams(**model.overrides())


def simulate(points):
    return simulate_design(points, series_base, analysis=analysis, cleaning=cleaning,
                           n_jobs=snakemake.threads)


start = time.perf_counter()
points = read_table(snakemake.input.points)
if points.empty:  # no refinement anywhere (engine_rounds = 0)
    table = pd.DataFrame(columns=["condition", "round", "role", "point"])
else:
    table = refinement_table(points, simulate)
    table["commit"] = git_commit(snakemake.scriptdir)
write_table(table, snakemake.output.design)
print(f"engine: {len(table)} shared refinement series in {time.perf_counter() - start:.1f} s",
      file=sys.stderr)
