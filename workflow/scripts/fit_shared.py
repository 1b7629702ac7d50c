"""Optional global fit of the shared SCPG parameters (gamma, r0n, B, C), A profiled out."""

import sys
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from gaitfractal._io import write_table
from gaitfractal.analysis import AnalysisSettings
from gaitfractal.fit import default_A_grid, fit_shared
from gaitfractal.scpg import SCPGParams

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
cfg = p.fit
settings = AnalysisSettings.from_config(p.analysis)
observed = pd.read_csv(snakemake.input.summary, sep="\t", dtype={"subject": str})
seeds = [int(s) for s in
         np.random.SeedSequence([cfg["seed"], 11]).generate_state(cfg["shared_n_seeds"])]
result = fit_shared(
    observed, seeds=seeds, base_params=SCPGParams(**p.overrides),
    A_grid=default_A_grid(cfg["A_min"], cfg["A_max"], cfg["A_per_octave"]),
    stats=cfg["stats"], maxfev=cfg["shared_maxfev"], holder_kwargs=settings.holder_kwargs,
    bin_width=settings.bin_width, dfa_kwargs=settings.dfa_kwargs, n_jobs=snakemake.threads,
    rng=np.random.default_rng([cfg["seed"], 11]))
params = pd.DataFrame([{"parameter": k, "value": v, "start": p.overrides[k]}
                       for k, v in result.params.items()])
params["objective"] = result.objective
params["initial_objective"] = result.initial_objective
params["converged"] = result.converged
params["n_evaluations"] = result.n_evaluations
write_table(params, snakemake.output.params)
write_table(result.history, snakemake.output.history)
