"""Simulate the synthetic cohort and lay it out as a PhysioNet mirror (files + SHA256SUMS)."""

import hashlib
import sys
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from gaitfractal._io import write_table, write_text
from gaitfractal.physionet import format_sha256sums
from gaitfractal.synthetic import cohort_truth, render_two_column, simulate_cohort

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
root = Path(snakemake.output.sums).parent
rng = np.random.default_rng(p.seed)
truth = cohort_truth(p.subjects, rng, jitter_A=p.jitter_A, jitter_f0=p.jitter_f0,
                     overrides=p.overrides)
series = simulate_cohort(truth, rng)
files = {}
for row in truth.itertuples():
    rel = f"data/{row.subject}{'m' if row.metronome else ''}{row.pace[0]}.txt"
    write_text(root / rel, render_two_column(series[row.record], rng, pauses=p.pauses))
    files[rel] = root / rel
write_table(truth, root / "truth.tsv")
write_text(root / "README.txt",
           "Synthetic stand-in for PhysioNet umwdb, simulated by gaitfractal's SCPG model.\n"
           "truth.tsv holds the parameters of every record. Not real data.\n")
files["truth.tsv"], files["README.txt"] = root / "truth.tsv", root / "README.txt"
digests = {rel: hashlib.sha256(path.read_bytes()).hexdigest() for rel, path in files.items()}
write_text(snakemake.output.sums, format_sha256sums(digests))
print(f"{len(series)} synthetic records written to {root}", file=sys.stderr)
