"""Gather the per-record multifractality checks: one table row per record with the
Benjamini-Hochberg calls, one verdict per condition (markdown) and the figure."""

import sys
from typing import TYPE_CHECKING

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from gaitfractal.data import preset  # noqa: E402
from gaitfractal.estimators.multifractal import (  # noqa: E402
    DIRECTION,
    ESTIMATORS,
    bh_calls,
    cohort_verdicts,
)
from gaitfractal.figures import STYLE, SYNTHETIC_NOTE, save_figure  # noqa: E402
from gaitfractal.io import read_table, write_table, write_text  # noqa: E402
from gaitfractal.settings import MultifractalSettings  # noqa: E402

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

database = snakemake.wildcards.database
settings = MultifractalSettings.from_config(snakemake.params.multifractal)
kinds = list(settings.kinds)
records = read_table(snakemake.input.records)
rows = pd.concat([read_table(f) for f in snakemake.input.rows], ignore_index=True)
covariate = preset(database).get("covariate")
meta = ["record", "subject", "group", "pace", "metronome", "condition"] + (
    [covariate] if covariate else [])
rows = rows.drop(columns=[c for c in ("subject", "group", "pace", "metronome", "condition",
                                     "band", "database") if c in rows], errors="ignore")
table = records[[c for c in meta if c in records]].merge(rows, on="record", how="left",
                                                         validate="1:1")
table = bh_calls(table, kinds, alpha=settings.alpha)
first = ["record", "subject", "group", "pace", "metronome", "condition",
         *([covariate] if covariate else []),
         "n_strides", "h0", "c1", "c2", "c2_lo", "c2_hi", "c2_sd", "c3", "delta_h", "sigma"]
tests = [f"{zp}_{stat}_{k}" for stat in DIRECTION for k in kinds for zp in ("z", "p")]
calls = [f"{c}_{e}" for e in ESTIMATORS for c in ("p", "q")] + [
    f"mf_{e}{s}" for e in ESTIMATORS for s in ("_raw", "")]
first = [c for c in first if c in table]
rest = [c for c in table.columns if c not in first + tests + calls]
table = table[first + tests + calls + rest]
write_table(table, snakemake.output.table)

# verdicts per condition of the design (paces and walks; groups; bands), or overall
paced = records.condition.nunique() > 1 and set(records.pace) != {"normal"}
groups = (["pace", "metronome"] if paced
          else ["condition"] if records.condition.nunique() > 1 else [])
verdicts = cohort_verdicts(table, groups)
if groups == ["condition"]:  # in the design's order (groups as in the sheet, bands by age)
    order = [c for c in dict.fromkeys(records.condition) if c in set(verdicts.condition)]
    verdicts = verdicts.set_index("condition").loc[order].reset_index()
names = {"leaders": "wavelet-leader c2", "mfdfa": "MFDFA Δh", "struzik": "Struzik σ"}
null_names = {"fgn": "fGn", "phase": "phase-randomised", "shuffle": "shuffled"}
synthetic = bool(preset(database)["synthetic"])
lines = []
if synthetic:
    lines.append("**Synthetic stand-in cohort (model-generated), not PhysioNet data.**\n")
lines.append(
    f"Multifractality check, `{database}` ({len(table)} records; {settings.n_surrogates} "
    f"surrogates per kind: {', '.join(null_names[k] for k in kinds)}). A record is called "
    "multifractal by an estimator when its statistic beats every null (c2 lower, Δh or σ "
    f"higher; largest p < {settings.alpha}); \"after BH\": Benjamini-Hochberg across the "
    f"{len(table)} records at FDR {settings.alpha}. c2 over records: mean "
    f"{table.c2.mean():+.3f}, range {table.c2.min():+.3f} to {table.c2.max():+.3f}; c2's "
    f"{settings.ci:.0%} interval lies below 0 in {int((table.c2_hi < 0).sum())} of "
    f"{len(table)}.\n")
lines.append("| condition | n | c2 mean [mean interval] | leaders c2 | MFDFA Δh | Struzik σ | "
             "all three agree | verdict (after BH) |")
lines.append("|---|---|---|---|---|---|---|---|")
for _, v in verdicts.iterrows():
    if groups == ["condition"]:
        cond, sel = v["condition"], table.condition == v["condition"]
    elif groups:
        cond = f"{v['pace']}-{'metronome' if v['metronome'] else 'free'}"
        sel = (table.pace == v["pace"]) & (table.metronome == v["metronome"])
    else:
        cond, sel = "all records", np.ones(len(table), bool)
    sub = table[sel]
    cells = [f"{v[f'frac_{e}_raw']:.0%} → {v[f'frac_{e}']:.0%}" for e in ESTIMATORS]
    lines.append(
        f"| {cond} | {v['n']} | {sub.c2.mean():+.3f} [{sub.c2_lo.mean():+.3f}, "
        f"{sub.c2_hi.mean():+.3f}] | {' | '.join(cells)} | {v['agree_raw']:.0%} → "
        f"{v['agree']:.0%} | {v['verdict']} |")
lines.append("\nCells: fraction of records called multifractal before → after BH; \"agree\": "
             "records on which the three estimators' calls coincide.")
for stat in DIRECTION:
    per = ", ".join(f"{null_names[k]} {int((table[f'p_{stat}_{k}'] < settings.alpha).sum())}"
                    for k in kinds)
    lines.append(f"- {names[{v: k for k, v in ESTIMATORS.items()}[stat]]} beyond one null "
                 f"(p < {settings.alpha}), records out of {len(table)}: {per}")
if snakemake.input.get("model"):
    model = read_table(snakemake.input.model)
    frac = float((model.p_c2_phase < settings.alpha).mean())
    gap = float((model.c2 - model.c2_phase_mean).mean())
    comes = ("from multifractality (c2 below its phase surrogates in most series)"
             if frac > 0.5 else "not from multifractality: its c2 is no lower than that "
             "of phase-randomised copies with the same spectrum (no multiplicative "
             "cascade), so whatever makes σ exceed same-spectrum surrogates is something "
             "else phase randomisation removes: non-stationarity (the drifting frequency, "
             "pauses) or non-Gaussian values; this check does not separate those two")
    lines.append(
        f"- Model (paper settings, {len(model)} series): c2 = {model.c2.mean():+.3f} "
        f"(range {model.c2.min():+.3f} to {model.c2.max():+.3f}) vs "
        f"{model.c2_phase_mean.mean():+.3f} for its phase-randomised surrogates (mean "
        f"difference {gap:+.3f}; below them at p < {settings.alpha} in {frac:.0%} of "
        f"series); Struzik σ = {model.sigma.mean():.3f}. The SCPG's width comes {comes}.")
write_text(snakemake.output.md, "\n".join(lines) + "\n")
write_table(verdicts, snakemake.output.verdicts)

# Figure: per record, each statistic against its nulls (mean and 5-95 % of surrogates is
# not stored; the nulls' means and the observed value), records in the same order.
order = table.sort_values(["pace", "metronome", "record"] if groups else ["record"]).index
tab = table.loc[order].reset_index(drop=True)
with plt.style.context(STYLE):
    fig, axes = plt.subplots(3, 1, figsize=(max(7.0, 0.13 * len(tab) + 2), 8.0), sharex=True)
    xs = np.arange(len(tab))
    marks = {"fgn": ("s", "#7f7f7f"), "phase": ("D", "#1b6ca8"), "shuffle": ("v", "#c9a227")}
    for ax, (est, stat) in zip(axes, ESTIMATORS.items(), strict=True):
        for k in kinds:
            m, c = marks[k]
            ax.scatter(xs, tab[f"null_{stat}_{k}"], marker=m, s=12, color=c, alpha=0.8,
                       label=f"{null_names[k]} surrogates (mean)")
        called = tab[f"mf_{est}"].to_numpy(bool)
        raw = tab[f"mf_{est}_raw"].to_numpy(bool)
        ax.scatter(xs[~raw], tab[stat][~raw], marker="o", s=18, color="k",
                   label="observed: not called")
        ax.scatter(xs[raw & ~called], tab[stat][raw & ~called], marker="o", s=22,
                   facecolor="none", edgecolor="#c0392b", label="called before BH only")
        ax.scatter(xs[called], tab[stat][called], marker="o", s=22, color="#c0392b",
                   label="called after BH")
        if stat == "c2":
            ax.vlines(xs, tab.c2_lo, tab.c2_hi, color="k", lw=0.6, alpha=0.5)
            ax.axhline(0, color="0.5", lw=0.8, ls=":")
        arrow = "lower = more multifractal" if DIRECTION[stat] < 0 else (
            "higher = more multifractal")
        ax.set_ylabel(f"{names[est]}\n({arrow})")
    axes[0].legend(fontsize=7, ncol=3, loc="upper left", bbox_to_anchor=(0, 1.32))
    if groups:
        for cond, grp in tab.groupby(["pace", "metronome"], sort=False):
            mid = grp.index.to_numpy().mean()
            axes[-1].annotate(f"{cond[0]}-{'metronome' if cond[1] else 'free'}", (mid, 0.98),
                              xycoords=("data", "axes fraction"), ha="center", va="top",
                              fontsize=7, color="0.35")
            for ax in axes:
                ax.axvline(grp.index.min() - 0.5, color="0.85", lw=0.6)
    axes[-1].set_xticks(xs)
    axes[-1].set_xticklabels(tab.record, rotation=90, fontsize=5)
    axes[-1].set_xlabel("record" + (" (by condition)" if groups else ""))
    title = f"{database}: three multifractality estimators against one surrogate null"
    fig.suptitle(SYNTHETIC_NOTE + "\n" + title if synthetic else title, fontsize=9)
    fig.tight_layout()
    save_figure(fig, snakemake.output.figure)
