"""The SCPG parameters fitted per condition, against the band covariate where there is one."""

import sys
from typing import TYPE_CHECKING

from gaitfractal.figures import fit_groups_figure, save_figure
from gaitfractal.fit import identified
from gaitfractal.io import read_table
from gaitfractal.settings import FitSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
fits = read_table(snakemake.input.fit)
covariate = p.covariate or None
label = {"age_years": "age (years): median of the band's children"}.get(covariate, covariate)
params = identified(FitSettings.from_config(p.fit).free)
save_figure(fit_groups_figure(fits, params, covariate=covariate, covariate_label=label,
                              synthetic=p.synthetic), snakemake.output[0])
