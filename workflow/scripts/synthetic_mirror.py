"""Simulate the synthetic cohort and lay it out as a PhysioNet mirror (files + SHA256SUMS)."""

import sys
from pathlib import Path
from typing import TYPE_CHECKING

from gaitfractal import rng as streams
from gaitfractal.data import cleaning_for, format_sha256sums, sha256_file
from gaitfractal.io import write_table, write_text
from gaitfractal.model import cohort_truth, render_two_column, simulate_cohort, synthetic_file
from gaitfractal.settings import CleaningSettings, ModelSettings, SyntheticSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

s = SyntheticSettings.from_config(snakemake.params.synthetic)
model = ModelSettings.from_config(snakemake.params.model)
root = Path(snakemake.output.sums).parent
# the generator times heel strikes as the recorder it stands in for (recorder_hz)
rate = cleaning_for(snakemake.wildcards.database,
                    CleaningSettings(recorder_hz=snakemake.params.recorder_hz)).recorder_hz
rng = streams.generator(s.seed, "synthetic")
truth = cohort_truth(s.subjects, rng, jitter_A=s.jitter_A, jitter_f0=s.jitter_f0,
                     overrides=model.overrides())
series = simulate_cohort(truth, rng)
files = []
for row in truth.itertuples():
    rel = synthetic_file(row.subject, row.pace, row.metronome)
    write_text(root / rel, render_two_column(series[row.record], rng, pauses=s.pauses,
                                                rate_hz=rate))
    files.append(rel)
write_table(truth, root / "truth.tsv")
write_text(root / "README.txt",
           "Synthetic stand-in for PhysioNet umwdb, simulated by gaitfractal's SCPG model.\n"
           "truth.tsv holds the parameters of every record. Not real data.\n")
files += ["truth.tsv", "README.txt"]
write_text(snakemake.output.sums,
           format_sha256sums({rel: sha256_file(root / rel) for rel in files}))
print(f"{len(series)} synthetic records written to {root}", file=sys.stderr)
