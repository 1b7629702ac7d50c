"""The calibration figure: coverage per parameter and variant, each cohort's interval."""

import sys
from typing import TYPE_CHECKING

from gaitfractal.figures import calibration_figure, save_figure
from gaitfractal.io import read_table
from gaitfractal.settings import CalibrationSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

s = CalibrationSettings.from_config(snakemake.params.calibration)
save_figure(calibration_figure(read_table(snakemake.input.table),
                               read_table(snakemake.input.rows),
                               band=(s.band_min, s.band_max), floor=s.floor),
            snakemake.output[0])
