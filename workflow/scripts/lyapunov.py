"""Is the model's forced Van der Pol oscillator chaotic? Its largest Lyapunov exponent
over a grid of A and mu, with deterministic and stochastic inner frequencies."""

import sys
import time
from typing import TYPE_CHECKING

from gaitfractal.figures import lyapunov_figure, save_figure
from gaitfractal.io import write_table, write_text
from gaitfractal.model import SCPGParams, lyapunov_grid
from gaitfractal.report import chaos_markdown
from gaitfractal.settings import LyapunovSettings, ModelSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
model = ModelSettings.from_config(p.model)
settings = LyapunovSettings.from_config(p.lyapunov)
t0 = time.perf_counter()
table = lyapunov_grid(base=SCPGParams(**model.overrides()), **settings.grid_kwargs())
print(f"{len(table)} cells, {settings.n_init} runs each, in "
      f"{time.perf_counter() - t0:.1f} s; signs: {table.sign.value_counts().to_dict()}",
      file=sys.stderr)
write_table(table, snakemake.output.table)
save_figure(lyapunov_figure(table), snakemake.output.figure)
write_text(snakemake.output.md, chaos_markdown(table, transient_cycles=model.transient))
