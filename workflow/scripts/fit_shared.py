"""Optional shared fit: gamma, r0n, B and C common to the six conditions of the paper's
design, A per condition, as one joint likelihood on the conditions' emulators refined
around the first shared posterior (engine_shared_points.py, which also gives that fit's
medians and draws as the start, and engine_shared_local.py; docs/method.md §4.3); a table,
its posterior draws, the emulators' error there, the predictive check simulated at joint
posterior draws, a Markdown summary and a figure."""

import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal.figures import save_figure, shared_fit_figure
from gaitfractal.fit import (
    condition_medians,
    design_simulator,
    first_shared_fit,
    fit_shared,
    model_base,
    read_design,
    read_first_fit,
    shared_conditions,
    shared_emulators,
    shared_simulated_check,
    shared_tables,
)
from gaitfractal.io import exit_job, read_table, write_table, write_text
from gaitfractal.report import shared_summary
from gaitfractal.settings import EngineSettings, FitSettings, ModelSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
db = snakemake.wildcards.database
settings = FitSettings.from_config(p.fit)
engine = EngineSettings.from_config(p.engine)
observed = read_table(snakemake.input.summary)
base = model_base(observed, ModelSettings.from_config(p.model))
# the predictive check's series, simulated and processed as the designs' are
simulate = design_simulator(db, p.model, p.analysis, p.cleaning, n_jobs=snakemake.threads)
start = time.perf_counter()
try:
    design = read_design(snakemake.input.design,
                         {**p.design, **p.model, **p.analysis, **p.cleaning}, database=db)
    local = read_table(snakemake.input.local)
    sampler = settings.shared_sampler(engine)
    refinement = read_table(snakemake.input.shared_local)
    check = pd.DataFrame()
    if len(refinement):
        # the first shared fit (engine_shared_points.py) gives the start and candidates
        conds = shared_conditions(observed, local, design, engine, base=base)
        first_start, candidates = read_first_fit(read_table(snakemake.input.shared_first))
        stats = [s for _, s, _ in conds]
        emulators, regions, check = shared_emulators(stats, refinement, design, engine,
                                                     before=[e for _, _, e in conds])
        result = fit_shared(stats, emulators, sampler, f0n=base.f0n, start=first_start,
                            B_max=settings.shared_B_max, ci=settings.ci, key=12_000,
                            regions=regions, candidates=candidates)
    else:  # no refinement (engine_rounds=0): the first shared fit is the reported one
        starts = condition_medians(observed, design, local, engine, base=base,
                                   free=settings.free)
        conds, _, result = first_shared_fit(observed, local, design, starts, sampler,
                                            base=base, B_max=settings.shared_B_max,
                                            ci=settings.ci)
    labels = [c.label for c, _, _ in conds]
    result = shared_simulated_check(result, [s for _, s, _ in conds], simulate,
                                    n_draws=settings.predictive_draws, seed=engine.seed,
                                    key=13_000)
except ValueError as err:  # the reason on the console too, not only in the log
    exit_job(f"error in the shared fit of {db}", err)
elapsed = time.perf_counter() - start
# a synthetic cohort's true parameters travel with its files
truth = read_table(Path(snakemake.input.manifest).parent / p.truth) if p.truth else None
params, draws = shared_tables(result, truth, seed=engine.seed)
write_table(params, snakemake.output.params)
write_table(draws, snakemake.output.draws)
write_table(check, snakemake.output.emulator)
# no wall time in the summary (it is in the log): a rerun gives byte-identical outputs
write_text(snakemake.output.summary, shared_summary(params, emulator=check))
save_figure(shared_fit_figure(params, draws, synthetic=p.synthetic), snakemake.output.figure)
print(f"fit_shared: {len(labels)} conditions in {elapsed:.1f} s", file=sys.stderr)
print(params.to_string(), file=sys.stderr)
