"""Statistics per condition of the design with t intervals over subjects, every pair of
conditions compared by permutation over subjects, and their figure."""

import sys
from typing import TYPE_CHECKING

from gaitfractal import rng as streams
from gaitfractal.estimators import (
    GROUP_STATS,
    condition_summary,
    group_differences,
    subject_means,
)
from gaitfractal.figures import group_figure, save_figure
from gaitfractal.io import read_table, write_table
from gaitfractal.settings import GroupSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

s = GroupSettings.from_config(snakemake.params.groups)
table = read_table(snakemake.input.summary)
rng = streams.generator(s.seed, "groups")
conditions = condition_summary(table, GROUP_STATS, ci=s.ci, alpha=s.alpha)
comparison = group_differences(table, GROUP_STATS, n_perm=s.n_perm, ci=s.ci, rng=rng,
                               min_subjects=s.min_subjects)
write_table(conditions, snakemake.output.conditions)
write_table(comparison, snakemake.output.comparison)
save_figure(group_figure(subject_means(table, GROUP_STATS), conditions,
                         synthetic=snakemake.params.synthetic), snakemake.output.figure)
print(conditions[["condition", "n_subjects", "h0", "sigma", "alpha", "cv"]].to_string(),
      file=sys.stderr)
