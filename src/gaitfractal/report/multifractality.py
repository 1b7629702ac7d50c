"""The multifractality check of a run, as Markdown: the verdict per condition, the calls
of each estimator beyond each null, and the model's c2 against its phase surrogates
(docs/method.md §5)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from gaitfractal.conditions import Condition
from gaitfractal.estimators import (
    DIRECTION,
    ESTIMATOR_LABELS,
    ESTIMATORS,
    KIND_LABELS,
    min_detectable_fraction,
)
from gaitfractal.settings import MultifractalSettings

__all__ = ["c2_coverage_markdown", "multifractality_markdown"]


def multifractality_markdown(table: pd.DataFrame, verdicts: pd.DataFrame,
                             groups: Sequence[str], *, database: str,
                             settings: MultifractalSettings, synthetic: bool = False,
                             model: pd.DataFrame | None = None) -> str:
    """The multifractality check of a database, as Markdown.

    Parameters
    ----------
    table : DataFrame
        :func:`~gaitfractal.estimators.multifractality_table`: one row per record.
    verdicts : DataFrame
        :func:`~gaitfractal.estimators.cohort_verdicts` of ``table`` by ``groups``.
    groups : sequence of str
        :func:`~gaitfractal.estimators.verdict_groups` of the design.
    database : str
        Named in the first line.
    settings : MultifractalSettings
        The check's settings (surrogates, kinds, level, coverage).
    synthetic : bool
        Say that the cohort is a synthetic stand-in.
    model : DataFrame, optional
        :func:`~gaitfractal.estimators.model_phase_rows` of the model's series (a pace
        database): a closing line on where the model's width comes from.

    Returns
    -------
    str
        A paragraph, the verdict table (one row per condition) and a list of the calls
        beyond each null, newline-terminated.
    """
    kinds = list(settings.kinds)
    alpha = settings.alpha
    lines = []
    if synthetic:
        lines.append("**Synthetic stand-in cohort (model-generated), not PhysioNet data.**\n")
    lines.append(
        f"Multifractality check, `{database}` ({len(table)} records; {settings.n_surrogates} "
        f"surrogates per kind: {', '.join(KIND_LABELS[k] for k in kinds)}). A record is "
        "called multifractal by an estimator when its statistic beats every null (c2 lower, "
        f"Δh or σ higher; largest p < {alpha}); \"after BH\": Benjamini-Hochberg across the "
        f"{len(table)} records at FDR {alpha}. c2 over records: mean "
        f"{table.c2.mean():+.3f}, range {table.c2.min():+.3f} to {table.c2.max():+.3f}; c2's "
        f"{settings.ci:.0%} interval (inverted from each record's fitted multifractal "
        f"random walk) lies below 0 in {int((table.c2_hi < 0).sum())} of {len(table)}. "
        f"With {settings.n_surrogates} surrogates the smallest p is "
        f"1/{settings.n_surrogates + 1}, so BH can call records only once at least "
        f"{min_detectable_fraction(settings.n_surrogates, alpha):.0%} of them beat every "
        "surrogate: \"not detected\" means this check could not see multifractality in "
        "these records, not that they are monofractal.\n")
    lines.append("| condition | n | c2 mean (interval below 0) | leaders c2 | MFDFA Δh | "
                 "Struzik σ | all three agree | verdict (after BH) |")
    lines.append("|---|---|---|---|---|---|---|---|")
    for _, v in verdicts.iterrows():
        if list(groups) == ["condition"]:
            cond, sel = v["condition"], table.condition == v["condition"]
        elif groups:
            cond = Condition(v["pace"], bool(v["metronome"])).label
            sel = (table.pace == v["pace"]) & (table.metronome == v["metronome"])
        else:
            cond, sel = "all records", np.ones(len(table), bool)
        sub = table[sel]
        cells = [f"{v[f'frac_{e}_raw']:.0%} → {v[f'frac_{e}']:.0%}" for e in ESTIMATORS]
        lines.append(
            f"| {cond} | {v['n']} | {sub.c2.mean():+.3f} ({int((sub.c2_hi < 0).sum())} of "
            f"{len(sub)}) | {' | '.join(cells)} | {v['agree_raw']:.0%} → "
            f"{v['agree']:.0%} | {v['verdict']} |")
    lines.append("\nCells: fraction of records called multifractal before → after BH; "
                 "\"agree\": records on which the three estimators' calls coincide.")
    estimator_of = {stat: est for est, stat in ESTIMATORS.items()}
    for stat in DIRECTION:
        per = ", ".join(f"{KIND_LABELS[k]} {int((table[f'p_{stat}_{k}'] < alpha).sum())}"
                        for k in kinds)
        lines.append(f"- {ESTIMATOR_LABELS[estimator_of[stat]]} beyond one null "
                     f"(p < {alpha}), records out of {len(table)}: {per}")
    if model is not None:
        lines.append(_model_line(model, alpha))
    return "\n".join(lines) + "\n"


def _model_line(model: pd.DataFrame, alpha: float) -> str:
    """Where the model's width comes from: its c2 against its phase surrogates."""
    frac = float((model.p_c2_phase < alpha).mean())
    gap = float((model.c2 - model.c2_phase_mean).mean())
    comes = ("from multifractality (c2 below its phase surrogates in most series)"
             if frac > 0.5 else "not from multifractality: its c2 is no lower than that "
             "of phase-randomised copies with the same spectrum (no multiplicative "
             "cascade), so whatever makes σ exceed same-spectrum surrogates is something "
             "else phase randomisation removes: non-stationarity (the drifting frequency, "
             "pauses) or non-Gaussian values; this check does not separate those two")
    return (f"- Model (paper settings, {len(model)} series): c2 = {model.c2.mean():+.3f} "
            f"(range {model.c2.min():+.3f} to {model.c2.max():+.3f}) vs "
            f"{model.c2_phase_mean.mean():+.3f} for its phase-randomised surrogates (mean "
            f"difference {gap:+.3f}; below them at p < {alpha} in {frac:.0%} of "
            f"series); Struzik σ = {model.sigma.mean():.3f}. The SCPG's width comes {comes}.")


def c2_coverage_markdown(table: pd.DataFrame, *, settings: MultifractalSettings) -> str:
    """The coverage of c2's interval on series of known multifractality
    (:func:`~gaitfractal.estimators.c2_coverage`), as a Markdown table and one line.

    Examples
    --------
    >>> t = pd.DataFrame([{"truth": "fGn", "lam2": 0.0, "integral_scale": 500, "h0": -0.2,
    ...                    "N": 500, "n_series": 10, "c2_mean": -0.03, "c2_bias": -0.03,
    ...                    "c2_sd": 0.05, "coverage": 0.9, "coverage_low": 0.6,
    ...                    "coverage_high": 0.98, "open_below": 0.5, "width_median": 0.2,
    ...                    "detected": 0.1}])
    >>> c2_coverage_markdown(t, settings=MultifractalSettings()).splitlines()[4][:28]
    '| fGn | 0 | 500 | 500 | 10 |'
    """
    lines = [f"Coverage of c2's {settings.ci:.0%} interval (each series' fitted multifractal "
             f"random walk inverted over {settings.model_grid} values of lambda^2 up to "
             f"{settings.model_lam2_max:g}, {settings.n_model} series each) on series of "
             "known c2 = -lambda^2 (fGn of h0 = "
             f"{table.h0.iloc[0]:g}; a multifractal random walk of integral scale N is the "
             "interval's own model, a shorter one a walk it does not assume):", "",
             "| truth | lambda^2 | integral scale | N | series | c2 mean (bias) | c2 SD | "
             "coverage [Wilson 95 %] | open below | median width (bounded) | "
             "called multifractal |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in table.itertuples():
        lines.append(f"| {r.truth} | {r.lam2:g} | {r.integral_scale} | {r.N} | {r.n_series} "
                     f"| {r.c2_mean:+.3f} ({r.c2_bias:+.3f}) | {r.c2_sd:.3f} | "
                     f"{r.coverage:.2f} [{r.coverage_low:.2f}, {r.coverage_high:.2f}] | "
                     f"{r.open_below:.2f} | {r.width_median:.3f} | {r.detected:.2f} |")
    lines += ["", "Open below: the interval reaches the grid's largest lambda^2 (the series "
              "cannot bound c2 from below). Bias: the estimator's mean minus the truth, which "
              "the belt carries, so the interval does not inherit it."]
    return "\n".join(lines) + "\n"
