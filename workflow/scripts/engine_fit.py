"""Every condition of the data through the inference engine: all four parameters of a
model series per condition, with diagnostics and the emulator's measured error
(docs/method.md §4.3)."""

import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal.data import cleaning_for
from gaitfractal.figures import engine_figure, engine_pairs_figure, save_figure
from gaitfractal.fit import (
    check_design,
    design_stamp,
    engine_tables,
    fit_data_engine,
    posterior_draws,
    simulate_design,
)
from gaitfractal.io import read_table, write_table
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
engine = EngineSettings.from_config(p.engine)
base = SCPGParams(**ModelSettings.from_config(p.model).overrides())
analysis = AnalysisSettings.from_config(p.analysis)
cleaning = cleaning_for(snakemake.wildcards.database, CleaningSettings.from_config(p.cleaning))


def simulate(points):
    return simulate_design(points, base, analysis=analysis, cleaning=cleaning,
                           n_jobs=snakemake.threads)


design = pd.concat([read_table(f) for f in snakemake.input.design], ignore_index=True)
start = time.perf_counter()
try:
    check_design(design, design_stamp({**p.engine, **p.model, **p.analysis, **p.cleaning},
                                      database=snakemake.wildcards.database))
    fits = fit_data_engine(read_table(snakemake.input.summary), design, engine, simulate,
                           by=tuple(p.by.split(",")), ci=FitSettings.from_config(p.fit).ci,
                           log=lambda line: print(line, file=sys.stderr, flush=True))
except ValueError as err:  # the reason on the console too, not only in the log
    print(f"error: {err}", file=sys.stderr)
    sys.__stderr__.write(f"\nerror in the engine's fit of {snakemake.wildcards.database}:\n"
                         f"{err}\n")
    sys.exit(1)
truth = (read_table(Path(snakemake.input.manifest).parent / p.truth) if p.truth else None)
params, diagnostics, check = engine_tables(fits, truth)
write_table(params, snakemake.output.params)
write_table(diagnostics, snakemake.output.diagnostics)
write_table(check, snakemake.output.emulator)
save_figure(engine_figure(params, synthetic=bool(p.truth)), snakemake.output.figure)
draws = posterior_draws(fits, n_draws=2000, seed=engine.seed)
write_table(draws, snakemake.output.draws)
save_figure(engine_pairs_figure(draws, synthetic=bool(p.truth)), snakemake.output.pairs)
print(f"engine: {len(fits)} conditions in {time.perf_counter() - start:.1f} s",
      file=sys.stderr)
