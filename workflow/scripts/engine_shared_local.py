"""The shared fit's refinement design: the shared fit on the conditions' own emulators,
then, for every condition, model series drawn around that joint posterior and held-out
replicates at its draws, simulated and processed as this database's records are
(docs/method.md §4.3). The shared fit (fit_shared.py) is sampled again on the emulators
of these series, started from the first fit's medians and draws (written beside them)."""

import sys
import time
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal.data import cleaning_for
from gaitfractal.fit import (
    condition_medians,
    first_fit_table,
    first_shared_fit,
    model_base,
    read_design,
    shared_refinement,
    simulate_design,
)
from gaitfractal.io import git_commit, read_table, write_table
from gaitfractal.model import SCPGParams
from gaitfractal.settings import (
    AnalysisSettings,
    CleaningSettings,
    EngineSettings,
    FitSettings,
    ModelSettings,
)

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
db = snakemake.wildcards.database
settings = FitSettings.from_config(p.fit)
engine = EngineSettings.from_config(p.engine)
model = ModelSettings.from_config(p.model)
analysis = AnalysisSettings.from_config(p.analysis)
cleaning = cleaning_for(db, CleaningSettings.from_config(p.cleaning))
series_base = SCPGParams(**model.overrides())


def simulate(points):
    return simulate_design(points, series_base, analysis=analysis, cleaning=cleaning,
                           n_jobs=snakemake.threads)


observed = read_table(snakemake.input.summary)
start = time.perf_counter()
try:
    design = read_design(snakemake.input.design,
                         {**p.design, **p.model, **p.analysis, **p.cleaning}, database=db)
    local = read_table(snakemake.input.local)
    base = model_base(observed, model)
    starts = condition_medians(observed, design, local, engine, base=base, free=settings.free)
    conds, _, first = first_shared_fit(observed, local, design, starts,
                                       settings.shared_sampler(engine), base=base,
                                       B_max=settings.shared_B_max, ci=settings.ci)
    if engine.rounds:
        table = shared_refinement(first, [s for _, s, _ in conds], simulate,
                                  settings.shared_design(engine),
                                  key=20_000)
        table["commit"] = git_commit(snakemake.scriptdir)
    else:  # no refinement anywhere: the shared fit stays on the conditions' emulators
        table = pd.DataFrame(columns=["condition", "round", "role", "point"])
except ValueError as err:  # the reason on the console too, not only in the log
    print(f"error: {err}", file=sys.stderr)
    sys.__stderr__.write(f"\nerror in the shared fit's refinement design of {db}:\n{err}\n")
    sys.exit(1)
write_table(table, snakemake.output.design)
# the first fit's medians and draws, exact (round-tripping floats): the reported shared
# fit starts from them instead of sampling the first fit again
write_table(first_fit_table(first), snakemake.output.first, float_format="%.17g")
print(f"engine: {len(table)} shared refinement series in {time.perf_counter() - start:.1f} s",
      file=sys.stderr)
