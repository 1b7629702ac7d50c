"""The model's series (paper settings) processed as the database's records are: c2 and
Struzik's sigma of each, against phase-randomised copies of it (same spectrum, Gaussian,
stationary)."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal import rng as streams
from gaitfractal.conditions import PACES
from gaitfractal.data import cleaning_for
from gaitfractal.estimators import model_phase_rows
from gaitfractal.io import read_table, write_table
from gaitfractal.settings import AnalysisSettings, CleaningSettings, MultifractalSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

analysis = AnalysisSettings.from_config(snakemake.params.analysis)
settings = MultifractalSettings.from_config(snakemake.params.multifractal)
cleaning = cleaning_for(snakemake.wildcards.database,
                        CleaningSettings.from_config(snakemake.params.cleaning))
rows = []
for path in snakemake.input.series:
    series = read_table(path)
    pace = str(series.pace.iloc[0]) if "pace" in series else path.rsplit("/", 1)[-1][:-4]
    rng = streams.generator(settings.seed, "multifractal", PACES.index(pace))
    rows += model_phase_rows(series, pace=pace, rng=rng, cleaning=cleaning, analysis=analysis,
                             settings=settings)
    print(f"{pace}: {len(rows)} series so far", file=sys.stderr)
write_table(pd.DataFrame(rows), snakemake.output[0])
