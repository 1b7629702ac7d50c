"""Optional shared fit: gamma, r0n, B and C common to the six conditions of the paper's
design, A per condition, as one joint likelihood on the conditions' emulators
(docs/method.md §4.3); a table, its posterior draws, a Markdown summary and a figure."""

import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal.figures import save_figure, shared_fit_figure
from gaitfractal.fit import (
    check_design,
    design_stamp,
    fit_shared,
    model_base,
    shared_conditions,
    shared_start,
    shared_tables,
)
from gaitfractal.io import read_table, write_table, write_text
from gaitfractal.report import shared_summary
from gaitfractal.settings import EngineSettings, FitSettings, ModelSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
db = snakemake.wildcards.database
engine = EngineSettings.from_config(p.engine)
settings = FitSettings.from_config(p.fit)
observed = read_table(snakemake.input.summary)
base = model_base(observed, ModelSettings.from_config(p.model))
design = pd.concat([read_table(f) for f in snakemake.input.design], ignore_index=True)
start = time.perf_counter()
try:
    check_design(design, design_stamp({**p.design, **p.model, **p.analysis, **p.cleaning},
                                      database=db))
    conds = shared_conditions(observed, read_table(snakemake.input.local), design, engine,
                              base=base)
    labels = [c.label for c, _, _ in conds]
    first = shared_start(read_table(snakemake.input.fit), labels, f0n=base.f0n,
                         B=min(base.B, settings.shared_B_max / 2),
                         r0_max=engine.r0_max)
    result = fit_shared([s for _, s, _ in conds], [e for _, _, e in conds], engine,
                        f0n=base.f0n, start=first, B_max=settings.shared_B_max,
                        ci=settings.ci, key=10_000)
except ValueError as err:  # the reason on the console too, not only in the log
    print(f"error: {err}", file=sys.stderr)
    sys.__stderr__.write(f"\nerror in the shared fit of {db}:\n{err}\n")
    sys.exit(1)
elapsed = time.perf_counter() - start
# a synthetic cohort's true parameters travel with its files
truth = read_table(Path(snakemake.input.manifest).parent / p.truth) if p.truth else None
params, draws = shared_tables(result, truth, seed=engine.seed)
write_table(params, snakemake.output.params)
write_table(draws, snakemake.output.draws)
write_text(snakemake.output.summary, shared_summary(params, wall_time=elapsed))
save_figure(shared_fit_figure(params, draws, synthetic=p.synthetic), snakemake.output.figure)
print(f"fit_shared: {len(labels)} conditions in {elapsed:.1f} s", file=sys.stderr)
print(params.to_string(), file=sys.stderr)
