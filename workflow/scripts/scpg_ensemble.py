"""An ensemble of one pace, free and metronome walks sharing frequency series."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal import rng as streams
from gaitfractal.conditions import PACES
from gaitfractal.io import read_table, write_table
from gaitfractal.model import ensemble_setup, paired_ensemble
from gaitfractal.settings import EnsembleSettings, ModelSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

pace = snakemake.wildcards.pace
ensemble = EnsembleSettings.from_config(snakemake.params.ensemble)
model = ModelSettings.from_config(snakemake.params.model)
fitted = read_table(snakemake.input.fit[0]) if snakemake.input.fit else None
base, A = ensemble_setup(pace, model.overrides(), fitted, f0n_from_data=model.f0n_from_data)
seeds = streams.seeds(ensemble.seed, "ensemble", ensemble.n_seeds, PACES.index(pace))
series = paired_ensemble(base, A, ensemble.lengths(pace), seeds)
frames = [pd.DataFrame({"seed": seed, "walk": walk, "A": A[walk], "f0": base.f0,
                        "stride": range(x.size), "interval_s": x})
          for (seed, walk), x in series.items()]
write_table(pd.concat(frames, ignore_index=True), snakemake.output[0])
print(f"{pace}: f0 {base.f0:.4f} Hz, A {A}, {len(seeds)} seeds", file=sys.stderr)
