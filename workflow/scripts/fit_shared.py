"""Optional shared fit, its report: the posterior fit_shared_sample.py sampled (gamma, r0n,
B and C common to the six conditions, A per condition; docs/method.md §4.3), its
predictive check simulated at joint posterior draws on two cores, then a table, its
posterior draws, a Markdown summary (with the emulators' error the sampling job wrote)
and a figure."""

import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

from gaitfractal.figures import save_figure, shared_fit_figure
from gaitfractal.fit import design_simulator, shared_simulated_check, shared_tables
from gaitfractal.io import exit_job, read_handoff, read_table, write_table, write_text
from gaitfractal.report import shared_summary
from gaitfractal.settings import EngineSettings, FitSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
db = snakemake.wildcards.database
settings = FitSettings.from_config(p.fit)
engine = EngineSettings.from_config(p.engine)
sampled = read_handoff(snakemake.input.posterior)
# the predictive check's series, simulated and processed as the designs' are
simulate = design_simulator(db, p.model, p.analysis, p.cleaning, n_jobs=snakemake.threads)
start = time.perf_counter()
try:
    result = shared_simulated_check(sampled["fit"], sampled["conditions"], simulate,
                                    n_draws=settings.predictive_draws, seed=engine.seed,
                                    key=13_000)
except ValueError as err:  # the reason on the console too, not only in the log
    exit_job(f"error in the shared fit's predictive check of {db}", err)
elapsed = time.perf_counter() - start
# a synthetic cohort's true parameters travel with its files
truth = read_table(Path(snakemake.input.manifest).parent / p.truth) if p.truth else None
params, draws = shared_tables(result, truth, seed=engine.seed)
write_table(params, snakemake.output.params)
write_table(draws, snakemake.output.draws)
# no wall time in the summary (it is in the log): a rerun gives byte-identical outputs
write_text(snakemake.output.summary, shared_summary(params, emulator=sampled["emulator"]))
save_figure(shared_fit_figure(params, draws, synthetic=p.synthetic), snakemake.output.figure)
print(f"fit_shared: predictive check of {len(result.conditions)} conditions in "
      f"{elapsed:.1f} s", file=sys.stderr)
print(params.to_string(), file=sys.stderr)
