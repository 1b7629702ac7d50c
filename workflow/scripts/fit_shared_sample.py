"""Optional shared fit, its sampling: gamma, r0n, B and C common to the six conditions of
the paper's design, A per condition, as one joint likelihood on the conditions' emulators
refined around the first shared posterior (engine_shared_points.py, which also gives that
fit's medians and draws as the start, and engine_shared_local.py; docs/method.md §4.3).
On one core (the sampler is serial; the run's other jobs use the second): writes the
emulators' error at the shared posterior and hands the posterior to fit_shared.py, whose
predictive check simulates on two."""

import sys
import time
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal.fit import (
    condition_medians,
    first_shared_fit,
    fit_shared,
    model_base,
    read_design,
    read_first_fit,
    shared_conditions,
    shared_emulators,
)
from gaitfractal.io import exit_job, read_table, write_handoff, write_table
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
except ValueError as err:  # the reason on the console too, not only in the log
    exit_job(f"error in the shared fit of {db}", err)
write_table(check, snakemake.output.emulator)
write_handoff({"fit": result, "conditions": [s for _, s, _ in conds], "emulator": check},
              snakemake.output.posterior)
print(f"fit_shared: {len(conds)} conditions sampled in {time.perf_counter() - start:.1f} s",
      file=sys.stderr)
