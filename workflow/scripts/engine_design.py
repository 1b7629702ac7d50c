"""One chunk of the engine's global design: its points' model series, simulated and
processed as this database's records are (docs/method.md §4.3). Every row carries the
settings hash of what the design depends on and the commit that simulated it."""

import sys
from typing import TYPE_CHECKING

from gaitfractal.data import cleaning_for
from gaitfractal.fit import design_points, design_stamp, simulate_design
from gaitfractal.io import git_commit, write_table
from gaitfractal.model import SCPGParams
from gaitfractal.settings import AnalysisSettings, CleaningSettings, EngineSettings, ModelSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
engine = EngineSettings.from_config(p.engine)
i = int(snakemake.wildcards.chunk)
points = design_points(engine.bounds(), engine.design_points, engine.seed)
points = points.iloc[i * engine.chunk:(i + 1) * engine.chunk]
table = simulate_design(
    points, SCPGParams(**ModelSettings.from_config(p.model).overrides()),
    analysis=AnalysisSettings.from_config(p.analysis),
    cleaning=cleaning_for(snakemake.wildcards.database, CleaningSettings.from_config(p.cleaning)),
    n_jobs=snakemake.threads)
table["settings_hash"] = design_stamp({**p.engine, **p.model, **p.analysis, **p.cleaning},
                                      database=snakemake.wildcards.database)
table["commit"] = git_commit(snakemake.scriptdir)
write_table(table, snakemake.output[0])
print(f"chunk {i}: {len(table)} points, {int((~table.ok).sum())} failed or degenerate",
      file=sys.stderr)
