"""The model's series (paper settings) processed as the database's records are: c2 and
Struzik's sigma of each, against phase-randomised copies of it (same spectrum, Gaussian,
stationary)."""

import sys
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from gaitfractal import rng as streams
from gaitfractal.conditions import PACES
from gaitfractal.data import cleaning_for
from gaitfractal.estimators import process
from gaitfractal.estimators.multifractal import log_cumulants, multifractal_statistics
from gaitfractal.estimators.surrogates import empirical_test, phase_randomized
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
    for (seed, walk), grp in series.groupby(["seed", "walk"], sort=False):
        out = process(grp.sort_values("stride").interval_s.to_numpy(), cleaning, analysis,
                      simulated=True, dfa=False)
        x = out.kept
        obs = multifractal_statistics(x, sigma=out.summary["sigma"], settings=settings,
                                      analysis=analysis, rng=rng)
        sur = np.column_stack([phase_randomized(x, rng) for _ in range(settings.n_surrogates)])
        c2_null = log_cumulants(sur, octaves=(int(obs["j1"]), int(obs["j2"])),
                                wavelet=settings.wavelet, gamint=settings.gamint,
                                n_cumul=2).c[1]
        z, p = empirical_test(-obs["c2"], -c2_null)
        rows.append({"pace": pace, "walk": walk, "seed": seed, "n_strides": x.size,
                     "h0": out.summary["h0"], "sigma": obs["sigma"], "c2": obs["c2"],
                     "c2_lo": obs["c2_lo"], "c2_hi": obs["c2_hi"],
                     "c2_phase_mean": float(c2_null.mean()),
                     "c2_phase_sd": float(c2_null.std(ddof=1)), "z_c2_phase": z,
                     "p_c2_phase": p, "delta_h": obs["delta_h"]})
    print(f"{pace}: {len(rows)} series so far", file=sys.stderr)
write_table(pd.DataFrame(rows), snakemake.output[0])
