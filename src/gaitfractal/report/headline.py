"""The headline summary of a run, as Markdown (for the report and docs/results.md)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from gaitfractal.conditions import pace_rank
from gaitfractal.estimators.reproduction import REPRODUCTION_SETTINGS
from gaitfractal.estimators.stats import chi2_quantile
from gaitfractal.report.groups import adequacy_line
from gaitfractal.report.shared_fit import shared_summary

__all__ = ["chaos_markdown", "data_stamp_markdown", "headline_markdown",
           "maturation_markdown", "paper_model_markdown"]


def data_stamp_markdown(stamp: dict) -> str:
    """The line that says which data a headline describes (the records table's
    ``data_stamp``: the sheet's and the files' sha256, first 12 hex digits).

    Examples
    --------
    >>> data_stamp_markdown({"sheet": "s.tsv", "sheet_sha256": "ab" * 32, "records": 8,
    ...                      "files_sha256": "cd" * 32})[:61]
    '\\n*Data: 8 records of s.tsv (sha256 abababababab), their files'
    """
    return (f"\n*Data: {stamp['records']} records of {stamp['sheet']} (sha256 "
            f"{stamp['sheet_sha256'][:12]}), their files' sha256 {stamp['files_sha256'][:12]}"
            " (data_stamp.yaml).*\n")



def _fmt(value: float, unc: float | None = None) -> str:
    if unc is None or not np.isfinite(unc):
        return f"{value:.3f}"
    return f"{value:.3f} ± {unc:.3f}"


def _reproduction_section(rep: pd.DataFrame) -> list[str]:
    lines = ["| figure | what | setting | gait | h0 paper | h0 here | σ paper | σ here | "
             "reproduced (h0, σ) |", "|---|---|---|---|---|---|---|---|---|"]
    rep = rep.assign(_s=rep.setting.map(REPRODUCTION_SETTINGS.index), _g=rep.gait.map(pace_rank))
    wide = rep.pivot_table(index=["figure", "_s", "_g", "what", "setting", "gait"],
                           columns="quantity",
                           values=["paper", "reproduced", "uncertainty", "verdict"],
                           aggfunc="first")
    for (fig, _, _, what, setting, gait), r in wide.sort_index().iterrows():
        ok = ["yes" if str(r[("verdict", q)]).startswith("reproduced") else "no"
              for q in ("h0", "sigma")]
        lines.append(
            f"| {fig} | {what} | {setting} | {gait} | {r[('paper', 'h0')]:.3f} | "
            f"{_fmt(r[('reproduced', 'h0')], r[('uncertainty', 'h0')])} | "
            f"{r[('paper', 'sigma')]:.3f} | "
            f"{_fmt(r[('reproduced', 'sigma')], r[('uncertainty', 'sigma')])} | "
            f"{ok[0]}, {ok[1]} |")
    n_ok = rep.verdict.str.startswith("reproduced")
    counted = {s: rep.setting == s for s in REPRODUCTION_SETTINGS if (rep.setting == s).any()}
    lines += ["", "Per number, within k uncertainties: " + "; ".join(
        f"{n_ok[m].sum()} of {m.sum()} ({s})" for s, m in counted.items()) + "."]
    if "joint_verdict" in rep.columns:
        lines += ["", "**Joint verdict per figure** (all its numbers together, with their "
                  "covariance; docs/method.md §6):", "",
                  "| figure | what | setting | test | statistic (df) | p | power (shift) | "
                  "verdict |",
                  "|---|---|---|---|---|---|---|---|"]
        joint = rep.drop_duplicates(["figure", "setting"]).sort_values(["figure", "_s"])
        for r in joint.itertuples():
            df2 = getattr(r, "joint_df2", np.nan)
            dfs = f"{int(r.joint_df)}, {int(df2)}" if np.isfinite(df2) else f"{int(r.joint_df)}"
            stat = (f"{r.joint_statistic:.2f} ({dfs})"
                    if np.isfinite(r.joint_statistic) else "–")
            pval = f"{r.joint_p:.2g}" if np.isfinite(r.joint_p) else "–"
            power = getattr(r, "joint_power", np.nan)
            shift = getattr(r, "joint_power_shift", "")
            pw = f"{power:.2f} ({shift})" if np.isfinite(power) else "–"
            lines.append(f"| {r.figure} | {r.what} | {r.setting} | {r.joint_method} | "
                         f"{stat} | {pval} | {pw} | {r.joint_verdict} |")
        lines += ["", "Power: the chance that the test rejects at level 0.05 when the "
                  "paper's numbers differ by the stated shift; a test of low power that does "
                  "not reject says little (\"not rejected\", not \"consistent\")."]
    if "selected" in rep.columns and rep.selected.fillna(False).astype(bool).any():
        lines += ["", "The subject of Figures 3 and 5 (setting `data`) was chosen as the one "
                  "closest to the paper (`figure_subject: auto`), so those rows show a "
                  "likeness, not a test; the `all subjects` rows test whether the paper's "
                  "subject is typical of the cohort."]
    if "percentile" in rep.columns:
        allsub = rep[rep.setting == "all subjects"].dropna(subset=["percentile"])
        if len(allsub):
            lines += ["", "Where the paper's single-subject values fall among all subjects "
                      "(percentile; subjects within k estimator-noise SDs of it):", ""]
            for (fig, gait), g in allsub.groupby(["figure", "gait"], sort=False):
                parts = [f"{r.quantity} {r.percentile:.0f} % ({int(r.n_within)} of "
                         f"{int(r.n_subjects)})" for r in g.itertuples()]
                lines.append(f"- Figure {fig}, {gait}: " + "; ".join(parts))
    return lines


def _param_interval(r: object, p: str, fmt: str = ".3g") -> str:
    v, lo, hi = (getattr(r, f"{p}{e}", np.nan) for e in ("", "_low", "_high"))
    if not np.isfinite(lo):
        return f"{v:{fmt}} (fixed)"
    note = (" (prior edge)" if p in str(getattr(r, "at_boundary", "") or "").split(",")
            else " (prior only)" if bool(getattr(r, f"{p}_prior_only", False)) else "")
    return f"{v:{fmt}} [{lo:{fmt}}, {hi:{fmt}}]{note}"


def _fit_section(fit: pd.DataFrame) -> list[str]:
    truth = "A_true" in fit.columns
    realised = "A_true_subject_mean" in fit.columns
    lines = [adequacy_line(fit), ""] if "predictive_p" in fit.columns else []
    lines += ["| condition | f0 (Hz) | A [95 % interval] | A paper | gamma | r0/C |"
              + (" A true |" if truth else "")
              + (" A subject mean (realised) | within 20 % | in interval |" if realised else ""),
              "|---|---|---|---|---|---|" + ("---|" if truth else "")
              + ("---|---|---|" if realised else "")]
    hits = []
    for r in fit.itertuples():
        line = (f"| {r.condition} | {r.f0:.3f} | {_param_interval(r, 'A', '.2f')} | "
                f"{r.paper_A:g} | "
                f"{_param_interval(r, 'gamma')} | {_param_interval(r, 'r0_C')} |"
                + (f" {r.A_true:g} |" if truth else ""))
        if realised:
            m = r.A_true_subject_mean
            close, inside = abs(r.A / m - 1) <= 0.2, r.A_low <= m <= r.A_high
            hits.append((close, inside))
            line += f" {m:.2f} | {'yes' if close else 'no'} | {'yes' if inside else 'no'} |"
        lines.append(line)
    if hits:
        lines += ["", f"Against the realised subject-mean A: within 20 % in "
                  f"{sum(h[0] for h in hits)} of {len(hits)} conditions; the 95 % interval "
                  f"contains it in {sum(h[1] for h in hits)} of {len(hits)}."]
    if truth and {"gamma_true", "r0_C_true"} <= set(fit.columns):
        held = {p: int(((fit[f"{p}_low"] <= fit[f"{p}_true"])
                        & (fit[f"{p}_true"] <= fit[f"{p}_high"])).sum())
                for p in ("gamma", "r0_C")}
        lines += ["", f"True gamma (subjects' mean) inside the 95 % interval in "
                  f"{held['gamma']} of {len(fit)} conditions; true r0/C in "
                  f"{held['r0_C']} of {len(fit)}."]
    return lines


def _subject_section(effect: pd.DataFrame) -> list[str]:
    r = effect.iloc[0]
    if not r.get("n_subjects", 0):
        return []
    return [f"Per-subject fits: the metronome raises the subject's mean log A (over paces) "
            f"in {int(r.n_up)} of {int(r.n_subjects)} subjects (sign test p = "
            f"{r.sign_p:.2g}, Wilcoxon signed-rank p = {r.wilcoxon_p:.2g}; one difference "
            f"per subject, from {int(r.n_pairs)} subject-pace pairs); geometric-mean ratio "
            f"metronome / free A = {r.ratio:.2f} [{r.ratio_low:.2f}, {r.ratio_high:.2f}] "
            f"({100 * r.ci:.0f} % t interval over subjects)."]


def _surrogate_section(summary: pd.DataFrame) -> list[str]:
    lines = []
    for kind, name in (("fgn", "exact fGn with H = h0 + 1"), ("phase", "phase-randomised"),
                       ("shuffle", "shuffled")):
        if f"z_{kind}" not in summary:
            continue
        z, p = summary[f"z_{kind}"], summary[f"p_{kind}"]
        lines.append(f"- against {name} surrogates: observed σ above their 95th percentile "
                     f"(p < 0.05) in {(p < 0.05).sum()} of {len(p)} records; median z = "
                     f"{z.median():.2f}")
    return lines


def headline_markdown(reproduction: pd.DataFrame, fit: pd.DataFrame,
                      paper_model: pd.DataFrame, summary: pd.DataFrame,
                      records: pd.DataFrame, *, database: str,
                      effect: pd.DataFrame | None = None,
                      shared: pd.DataFrame | None = None) -> str:
    """Render the headline results of a run.

    Parameters
    ----------
    reproduction, fit, paper_model, summary, records : DataFrame
        reproduction.tsv, fit_parameters.tsv, paper_model_fit.tsv, holder_summary.tsv
        and records.tsv of the run.
    database : str
        The database the run analysed (a synthetic run says so).
    effect : DataFrame, optional
        metronome_effect.tsv (:func:`gaitfractal.fit.metronome_effect` of the per-subject
        fits); absent or empty, the section is left out.
    shared : DataFrame, optional
        fit_shared.tsv (:func:`gaitfractal.fit.shared_tables`, ``fit_shared=true``).
    """
    lines = []
    if database == "synthetic":
        lines += ["**These numbers come from the synthetic stand-in cohort (`make demo`), not "
                  "from PhysioNet's umwdb: they test the pipeline, not the paper.**", ""]
    lines += [f"Data: `{database}`, {len(records)} records, {records.n_raw.sum()} strides, "
              f"{records.n_kept.sum()} kept after cleaning.", "",
              "### Paper vs reproduction (h0 / σ of the Hölder exponent histograms)", ""]
    lines += _reproduction_section(reproduction)
    lines += ["", "Uncertainties: single subject, SD of h0 and σ over same-length fGn "
              "surrogates (the estimator's noise for one series); all subjects, SD over the "
              "subjects' records; cohort, bootstrap over subjects; model, SD between seeds "
              "(the paper shows one realisation).", "",
              "### The model fitted per condition (every parameter; method §4.3)", ""]
    lines += _fit_section(fit)
    if effect is not None and len(effect):
        lines += [""] + _subject_section(effect)
    if shared is not None and len(shared):
        lines += ["", "### Shared fit: gamma, r0n, B, C common to the six conditions, A per "
                  "condition", "", shared_summary(shared).rstrip()]
    lines += ["", "### Multifractality check (observed width σ vs monofractal surrogates)", ""]
    lines += _surrogate_section(summary)
    alpha = summary.alpha - 1
    r = np.corrcoef(summary.h0, alpha)[0, 1]
    lines += [f"- DFA cross-check: Pearson r(h0, α − 1) = {r:.2f} over {len(summary)} records; "
              f"mean h0 − (α − 1) = {(summary.h0 - alpha).mean():+.3f}", "",
              "### Which reading of the model reproduces the paper's own Figures 9-10?", ""]
    allfit = paper_model[paper_model.subset == "all"].sort_values(
        ["quantities", "standardize"], ascending=[False, False])
    for row in allfit.itertuples():
        reading = "standardised X" if row.standardize else "literal unit-innovation X"
        lines.append(f"- {reading}: best gamma {row.gamma:.4g} [{row.gamma_low:.4g}, "
                     f"{row.gamma_high:.4g}], objective (sum of z²) {row.objective:.1f} over "
                     f"{row.n_numbers} numbers ({row.quantities}), max |z| "
                     f"{row.max_abs_z:.2f}; at gamma 0.02: {row.objective_at_paper_gamma:.1f}")
    return "\n".join(lines) + "\n"


def maturation_markdown(summary: pd.DataFrame, trends: pd.DataFrame,
                        records: pd.DataFrame) -> str:
    """Render the children's-database results (real PhysioNet data, no paper numbers).

    Parameters
    ----------
    summary : DataFrame
        holder_summary.tsv of gait-maturation-db (with age_months).
    trends : DataFrame
        age_trends.tsv: statistic, slope_per_year, intercept, pearson_r, n.
    records : DataFrame
        records.tsv of the database.
    """
    t = trends.set_index("statistic")
    alpha = summary.alpha - 1
    lines = [f"Data: `gait-maturation-db` (real PhysioNet data), {len(records)} children aged "
             f"{summary.age_months.min() / 12:.1f}-{summary.age_months.max() / 12:.1f} years, "
             f"{records.n_raw.sum()} strides, {records.n_kept.sum()} kept after cleaning.", "",
             "| statistic | mean ± SD over children | slope per year of age | Pearson r with age |",
             "|---|---|---|---|"]
    for stat, name in (("h0", "Hölder h0"), ("sigma", "Hölder width σ"), ("alpha", "DFA α"),
                       ("cv", "stride CV")):
        lines.append(f"| {name} | {summary[stat].mean():.3f} ± {summary[stat].std():.3f} | "
                     f"{t.loc[stat, 'slope_per_year']:+.4f} | {t.loc[stat, 'pearson_r']:+.2f} |")
    lines += ["", f"- DFA cross-check: r(h0, α − 1) = {np.corrcoef(summary.h0, alpha)[0, 1]:.2f}"
              f"; mean h0 − (α − 1) = {(summary.h0 - alpha).mean():+.3f}"]
    lines += _surrogate_section(summary)
    return "\n".join(lines) + "\n"


def _interval(row) -> str:
    return f"{row.lambda_mean:+.4f} [{row.lambda_low:+.4f}, {row.lambda_high:+.4f}]"


def chaos_markdown(table: pd.DataFrame, *, transient_cycles: int | None = None) -> str:
    """Render the chaos check (``results/model/lyapunov.tsv``) as a bullet of docs/results.md.

    Parameters
    ----------
    table : DataFrame
        The grid of :func:`gaitfractal.model.lyapunov.lyapunov_grid` (columns pace,
        forcing, A, mu, paper, lambda_mean, lambda_low, lambda_high, lambda_cycle_mean,
        sign, resolution, memory_s, n_init, duration_s, transient_s).
    transient_cycles : int, optional
        The model's transient (``scpg_transient``): how much of the initial state it
        removes at the paper's normal free setting is added to the text.

    Returns
    -------
    str
        A Markdown list item: the verdict over the grid, a table of the paper's six
        settings and the memory of the initial state.

    Examples
    --------
    >>> from gaitfractal.model.lyapunov import lyapunov_grid
    >>> t = lyapunov_grid([1.0], [1.0], paces=["normal"], n_init=2, duration=100.0,
    ...                   transient=20.0, seed=0, memory_after=100, resolution=0.002)
    >>> print(chaos_markdown(t).splitlines()[0])
    - **The forced Van der Pol oscillator is not chaotic anywhere on the grid.** ...
    """
    table = table.assign(paper=table.paper.fillna("").astype(str))  # "" reads as NaN
    n_pos = int((table.sign == "positive").sum())
    n_zero = int((table.sign == "zero").sum())
    n_neg = int((table.sign == "negative").sum())
    res = float(table.resolution.iloc[0])
    first = table.iloc[0]
    if n_pos == 0:
        head = ("- **The forced Van der Pol oscillator is not chaotic anywhere on the grid.** "
                "Its largest Lyapunov exponent is negative (entrained) or indistinguishable "
                "from zero (quasi-periodic), never positive, so the stride variability "
                "comes from the stochastic chain of inner frequencies, not from chaos.")
    else:
        cells = table[table.sign == "positive"]
        shown = "; ".join(f"{r.pace}, {r.forcing}, A = {r.A:g}, mu = {r.mu:g}: "
                          f"{_interval(r)} 1/s" for r in cells.head(5).itertuples())
        head = (f"- **The forced Van der Pol oscillator has a positive largest Lyapunov "
                f"exponent in {n_pos} of {len(table)} grid cells** ({shown}"
                f"{'; ...' if n_pos > 5 else ''}).")
    lines = [head,
             f"  Grid: paces {', '.join(dict.fromkeys(table.pace))} (the paper's f0) × "
             f"A = {', '.join(f'{a:g}' for a in sorted(set(table.A)))} × "
             f"mu = {', '.join(f'{m:g}' for m in sorted(set(table.mu)))} × deterministic "
             "(f_j = f0) and stochastic (the SCPG chain's f_j) forcing; per cell "
             f"{int(first.n_init)} runs of {first.duration_s:g} s ({first.transient_s:g} s "
             f"discarded) from independent initial states and frequency series. Largest "
             f"exponent: {n_neg} cells negative, {n_zero} within ±{res:g} 1/s of zero, "
             f"{n_pos} positive (95 % interval of the mean entirely beyond ±{res:g}); "
             f"highest upper bound {table.lambda_high.max():+.4f} 1/s.", "",
             "  | paper's setting (mu = 1) | A | λ deterministic (1/s) | λ stochastic (1/s) "
             "| λ per stride, stochastic | memory after "
             f"{_memory_after(table)} cycles (s) |",
             "  |---|---|---|---|---|---|"]
    paper = table[table.paper != ""]
    for label in dict.fromkeys(paper.paper):
        rows = paper[paper.paper == label].set_index("forcing")
        det = _interval(rows.loc["deterministic"]) if "deterministic" in rows.index else "-"
        if "stochastic" in rows.index:
            sto = rows.loc["stochastic"]
            sto_text, cyc, mem = (_interval(sto), f"{sto.lambda_cycle_mean:+.4f}",
                                  f"{sto.memory_s:.1e}")
        else:
            sto_text = cyc = mem = "-"
        lines.append(f"  | {label} | {rows.A.iloc[0]:g} | {det} | {sto_text} | {cyc} | "
                     f"{mem} |")
    normal = paper[(paper.paper == "normal free") & (paper.forcing == "stochastic")]
    if len(normal):
        row = normal.iloc[0]
        efold = -1.0 / row.lambda_mean if row.lambda_mean < 0 else float("nan")
        text = (f"  The memory is the mean |difference| of the strides of two starts, (x, x') "
                f"= (0.001, 0) and (1.5, -2), driven by the same frequencies. At the normal "
                f"free setting (A = {row.A:g}) the initial state fades with an e-folding time "
                f"of {efold:.0f} s ({efold / row.mean_cycle_s:.0f} strides)")
        if transient_cycles is not None:
            kept = np.exp(row.lambda_mean * transient_cycles * row.mean_cycle_s)
            text += (f"; the model's {transient_cycles}-cycle transient leaves "
                     f"{100 * kept:.0f} % of it")
        lines += ["", text + "."]
    return "\n".join(lines) + "\n"


def _memory_after(table: pd.DataFrame) -> str:
    return str(int(table.memory_after.iloc[0])) if "memory_after" in table else "?"


def paper_model_markdown(fits: pd.DataFrame, summary: pd.DataFrame, *,
                         level: float = 0.95) -> str:
    """Render the fit of the paper's own model figures as a finding of docs/results.md.

    Parameters
    ----------
    fits : DataFrame
        ``results/model/paper_model_fit.tsv``: one row per (reading, subset, quantities).
    summary : DataFrame
        ``results/model/paper_model_summary.tsv``: per (reading, setting, number) the
        paper's value, the ensemble mean and SD.
    level : float
        An objective (sum of z^2 over n numbers) counts as a match when below the
        chi-square(n) quantile of this level.
    """
    lines = []
    at = summary[(summary.setting == "paper") & summary.standardize.astype(bool)]
    if len(at):
        gamma = at.gamma.iloc[0]
        parts = []
        for met, fig in ((False, 9), (True, 10)):
            h = at[(at.metronome.astype(bool) == met) & (at.quantity == "h0")]
            d = h.model_mean - h.paper
            parts.append(f"Figure {fig}'s h0 by {d.min():+.2f} to {d.max():+.2f}")
        sig = at[at.quantity == "sigma"]
        lines.append(
            f"- At the paper's stated settings (gamma {gamma:g}, standardised chain), the "
            f"model's ensemble means (model minus paper) miss " + " and ".join(parts)
            + f"; its widths sigma are {sig.model_mean.min():.3f}-{sig.model_mean.max():.3f} "
            f"against the published {sig.paper.min():.3f}-{sig.paper.max():.3f}.")
    allfit = fits[fits.subset == "all"].sort_values(["quantities", "standardize"],
                                                    ascending=[True, False])
    for r in allfit.itertuples():
        reading = "standardised X" if r.standardize else "literal unit-innovation X"
        limit = chi2_quantile(level, r.n_numbers)
        verdict = "matches" if r.objective <= limit else "does not match"
        lines.append(
            f"- Fitting gamma to the {r.n_numbers} numbers ({r.quantities}), {reading}: "
            f"gamma {r.gamma:.3g} [{r.gamma_low:.3g}, {r.gamma_high:.3g}], objective "
            f"(sum of z²) {r.objective:.1f}, {verdict} (chi-square({r.n_numbers}) "
            f"{100 * level:.0f} % point {limit:.1f}); {r.objective_at_paper_gamma:.1f} at "
            f"the paper's gamma.")
    return "\n".join(lines) + "\n"
