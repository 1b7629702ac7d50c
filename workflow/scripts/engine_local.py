"""The engine's refinement designs: for every condition of the data, model series drawn
around its posterior on the global emulator, simulated and processed as this database's
records are, with held-out replicates that measure the local emulator's error
(docs/method.md §4.3). A fit key that leaves these untouched reuses them."""

import sys
import time
from typing import TYPE_CHECKING

from gaitfractal.fit import design_simulator, local_designs, model_base, read_design
from gaitfractal.io import exit_job, git_commit, read_table, write_table
from gaitfractal.settings import EngineSettings, FitSettings, ModelSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
db = snakemake.wildcards.database
engine = EngineSettings.from_config(p.engine)
model = ModelSettings.from_config(p.model)
by = tuple(p.by.split(","))
free = FitSettings.from_config(p.fit).free
simulate = design_simulator(db, p.model, p.analysis, p.cleaning, n_jobs=snakemake.threads)
observed = read_table(snakemake.input.summary)
start = time.perf_counter()
try:
    design = read_design(snakemake.input.design,
                         {**p.design, **p.model, **p.analysis, **p.cleaning}, database=db)
    table = local_designs(observed, design, engine, simulate, by=by, free=free,
                          base=model_base(observed, model, by), n_jobs=snakemake.threads,
                          log=lambda line: print(line, file=sys.stderr, flush=True))
except ValueError as err:  # the reason on the console too, not only in the log
    exit_job(f"error in the engine's refinement design of {db}", err)
table["commit"] = git_commit(snakemake.scriptdir)
write_table(table, snakemake.output[0])
print(f"engine: {len(table)} refinement series in {time.perf_counter() - start:.1f} s",
      file=sys.stderr)
