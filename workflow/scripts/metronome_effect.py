"""The metronome's effect on the per-subject A, tested with one paired difference per
subject (not per subject-pace pair)."""

import sys
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal.fit import metronome_effect
from gaitfractal.io import read_table, write_table
from gaitfractal.settings import FitSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

subjects = read_table(snakemake.input.subjects)
effect = (metronome_effect(subjects, ci=FitSettings.from_config(snakemake.params.fit).ci)
          if len(subjects) else pd.DataFrame([{"n_subjects": 0}]))
write_table(effect, snakemake.output[0])
