"""The 30 published numbers beside the reproduction, with uncertainties and verdicts."""

import sys
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from gaitfractal._io import write_table
from gaitfractal.analysis import PACES, cohort_bootstrap, condition_histograms
from gaitfractal.paper import reproduction_table

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
inp = snakemake.input
records = pd.read_csv(inp.records, sep="\t", dtype={"subject": str})
summary = pd.read_csv(inp.summary, sep="\t", dtype={"subject": str}).set_index("record")
subject = pd.read_csv(inp.subject, sep="\t", dtype={"subject": str}).subject[0]
h = {t.record.iloc[0]: t.h.to_numpy() for t in (pd.read_csv(f, sep="\t") for f in inp.h)
     if len(t)}
rows = []


def add(figure, gait, setting, values, uncertainties, kind):
    for q, v, u in zip(("h0", "sigma"), values, uncertainties, strict=True):
        rows.append({"figure": figure, "gait": gait, "quantity": q, "setting": setting,
                     "reproduced": v, "uncertainty": u, "uncertainty_kind": kind})


rng = np.random.default_rng(p.seed)
for metronome, fig_subject, fig_cohort in ((False, 3, 4), (True, 5, 6)):
    single = condition_histograms(h, records, metronome=metronome, subject=subject,
                                  bin_width=p.bin_width)
    cohort = condition_histograms(h, records, metronome=metronome, bin_width=p.bin_width)
    boot = cohort_bootstrap(h, records, metronome=metronome, n_boot=p.n_boot, rng=rng,
                            bin_width=p.bin_width)
    for pace in PACES:
        rec = records[(records.subject == subject) & (records.metronome == metronome)
                      & (records.pace == pace)].record.iloc[0]
        add(fig_subject, pace, "data", single[pace][2:],
            (summary.loc[rec, "h0_fgn_sd"], summary.loc[rec, "sigma_fgn_sd"]),
            f"SD over same-length fGn surrogates (subject {subject})")
        add(fig_cohort, pace, "data", cohort[pace][2:], boot[pace],
            f"bootstrap over subjects ({p.n_boot} resamples)")
for setting, files in (("paper", inp.model_paper), ("fitted", inp.get("model_fitted", []))):
    for pace, path in zip(PACES, files, strict=True):
        s = pd.read_csv(path, sep="\t")
        for walk, figure in (("free", 9), ("metronome", 10)):
            w = s[s.walk == walk]
            add(figure, pace, setting, (w.h0.mean(), w.sigma.mean()),
                (w.h0.std(ddof=1), w.sigma.std(ddof=1)),
                f"SD between {len(w)} seeds (mean over seeds)")
table = reproduction_table(pd.DataFrame(rows), k=p.k)
write_table(table, snakemake.output.table, float_format="%.4g")
