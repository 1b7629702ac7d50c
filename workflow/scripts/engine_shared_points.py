"""The shared fit's refinement design, drawn: the shared fit on the conditions' own
emulators, then, for every condition, the design points around that joint posterior and
the held-out replicates at its draws (docs/method.md §4.3). engine_shared_local.py
simulates them on every core; the shared fit (fit_shared_sample.py) is sampled again on their
emulators, started from the first fit's medians and draws (written beside them). This
job is serial, so the scheduler runs another beside it."""

import sys
import time
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal.fit import (
    condition_medians,
    first_fit_table,
    first_shared_fit,
    model_base,
    read_design,
    shared_points,
)
from gaitfractal.io import exit_job, read_table, write_table
from gaitfractal.settings import EngineSettings, FitSettings, ModelSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
db = snakemake.wildcards.database
settings = FitSettings.from_config(p.fit)
engine = EngineSettings.from_config(p.engine)
model = ModelSettings.from_config(p.model)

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
        points = shared_points(first, [s for _, s, _ in conds],
                               settings.shared_design(engine), key=20_000)
    else:  # no refinement anywhere: the shared fit stays on the conditions' emulators
        points = pd.DataFrame(columns=["condition", "role", "point"])
except ValueError as err:  # the reason on the console too, not only in the log
    exit_job(f"error in the shared fit's refinement design of {db}", err)
# exact floats (round-tripping): the simulation job reads the points as drawn, and the
# reported shared fit starts from the first fit's medians and draws instead of sampling
# the first fit again
write_table(points, snakemake.output.points, float_format="%.17g")
write_table(first_fit_table(first), snakemake.output.first, float_format="%.17g")
print(f"engine: {len(points)} shared refinement points drawn in "
      f"{time.perf_counter() - start:.1f} s", file=sys.stderr)
