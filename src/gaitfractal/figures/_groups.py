"""Figures of any design's conditions: the statistics per condition, and the fitted model.

:func:`group_figure` shows, per statistic, each subject's value and the condition's mean
with its t interval over subjects (:func:`~gaitfractal.estimators.condition_summary`);
:func:`fit_groups_figure` shows the fitted SCPG parameters per condition with their
intervals, against a covariate (e.g. the median age of each age band) when one is given.
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import matplotlib.ticker as mticker
import numpy as np
import pandas as pd

from gaitfractal.figures._style import STYLE, _check_columns, _stamp, _top

__all__ = ["STAT_LABELS", "fit_groups_figure", "group_figure"]

#: Axis labels of the statistics of the group figures.
STAT_LABELS = {"h0": "Hölder h0", "sigma": "Hölder width σ", "alpha": "DFA α",
               "cv": "stride CV", "mean_s": "mean stride (s)", "A": "driver amplitude A",
               "r0n": "correlation range r0n", "C": "walker step C"}

_PALETTE = ("#1b6ca8", "#c0392b", "#2a9d3f", "#8e44ad", "#d35400", "#16a085", "#7f8c8d")


def _wrap(label: str) -> str:
    """A long condition label on two lines, split at its first space.

    Examples
    --------
    >>> _wrap("age 3.3-6.7").splitlines(), _wrap("PD")
    (['age', '3.3-6.7'], 'PD')
    """
    return label.replace(" ", "\n", 1) if len(label) > 8 else label


def group_figure(per_subject: pd.DataFrame, summary: pd.DataFrame,
                 stats: Sequence[str] = ("h0", "sigma", "alpha", "cv"), *,
                 by: str = "condition", title: str | None = None, synthetic: bool = False):
    """Per statistic, subjects' values and each condition's mean with its interval.

    Parameters
    ----------
    per_subject : DataFrame
        :func:`~gaitfractal.estimators.subject_means`: one row per (condition, subject).
    summary : DataFrame
        :func:`~gaitfractal.estimators.condition_summary`: ``<stat>``, ``<stat>_low``,
        ``<stat>_high`` per condition.
    stats : sequence of str
    by : str
        The condition column.
    title : str, optional
    synthetic : bool
        Stamp the figure as made from synthetic data.

    Returns
    -------
    matplotlib Figure
        One panel per statistic; conditions along x in the summary's order.

    Examples
    --------
    >>> ps = pd.DataFrame({"condition": ["a", "a", "b", "b"], "subject": list("1234"),
    ...                    "h0": [0.1, 0.2, 0.0, -0.1]})
    >>> sm = pd.DataFrame({"condition": ["a", "b"], "n_subjects": [2, 2], "h0": [0.15, -0.05],
    ...                    "h0_low": [0.1, -0.1], "h0_high": [0.2, 0.0]})
    >>> len(group_figure(ps, sm, ("h0",)).axes)
    1
    """
    _check_columns(summary, (by, "n_subjects", *[f"{s}{e}" for s in stats
                                                 for e in ("", "_low", "_high")]),
                   "group_figure")
    _check_columns(per_subject, (by, *stats), "group_figure")
    conds = list(summary[by])
    rng = np.random.default_rng(0)  # horizontal jitter of the points only
    with plt.style.context(STYLE):
        ncol = min(len(stats), 4)
        nrow = int(np.ceil(len(stats) / ncol))
        width = max(3.0, 0.9 * len(conds) + 1.2)
        fig, axes = plt.subplots(nrow, ncol, figsize=(width * ncol, 3.4 * nrow + 0.6),
                                 squeeze=False)
        for ax, stat in zip(axes.ravel(), stats, strict=False):
            for i, cond in enumerate(conds):
                color = _PALETTE[i % len(_PALETTE)]
                v = per_subject.loc[per_subject[by] == cond, stat].to_numpy(dtype=float)
                ax.plot(i + rng.uniform(-0.18, 0.18, v.size), v, ls="none", marker="o",
                        ms=3.5, color=color, alpha=0.45, zorder=2)
                row = summary.iloc[i]
                ax.errorbar([i], [row[stat]], yerr=[[row[stat] - row[f"{stat}_low"]],
                                                    [row[f"{stat}_high"] - row[stat]]],
                            marker="s", ms=6, color="k", capsize=4, lw=1.4, zorder=3)
            ax.set_xticks(range(len(conds)))
            ax.set_xticklabels([f"{_wrap(c)}\n(n = {n})" for c, n in
                                zip(conds, summary["n_subjects"], strict=True)],
                               rotation=30 if len(conds) > 4 else 0, fontsize=8)
            ax.set_ylabel(STAT_LABELS.get(stat, stat))
            ax.set_xlim(-0.6, len(conds) - 0.4)
        for ax in axes.ravel()[len(stats):]:
            ax.set_visible(False)
        fig.suptitle(title or "Statistics per condition: subjects (dots), mean and 95 % "
                     "t interval over subjects (black)", y=0.97 if synthetic else 0.99)
        fig.tight_layout(rect=(0, 0, 1, _top(synthetic)))
        _stamp(fig, synthetic)
    return fig


def fit_groups_figure(fits: pd.DataFrame, params: Sequence[str] = ("A",), *,
                      covariate: str | None = None, covariate_label: str | None = None,
                      title: str | None = None, synthetic: bool = False):
    """The fitted SCPG parameters per condition, with their intervals.

    Parameters
    ----------
    fits : DataFrame
        The fit's conditions table: ``condition`` and, per parameter p, ``p``,
        ``p_low``, ``p_high`` (and optionally ``at_boundary``); with ``covariate``, that
        column (e.g. the median age of each band) places the conditions along x.
    params : sequence of str
        The fitted parameters, one panel each (log scale).
    covariate, covariate_label : str, optional
    title : str, optional
    synthetic : bool

    Returns
    -------
    matplotlib Figure

    Examples
    --------
    >>> f = pd.DataFrame({"condition": ["a", "b"], "A": [2.0, 4.0], "A_low": [1.0, 3.0],
    ...                   "A_high": [3.0, 6.0], "age_years": [4.0, 9.0]})
    >>> len(fit_groups_figure(f, ("A",), covariate="age_years").axes)
    1
    """
    _check_columns(fits, ("condition", *[f"{p}{e}" for p in params
                                         for e in ("", "_low", "_high")]), "fit_groups_figure")
    if covariate is not None:
        _check_columns(fits, (covariate,), "fit_groups_figure")
        x = fits[covariate].to_numpy(dtype=float)
    else:
        x = np.arange(len(fits), dtype=float)
    with plt.style.context(STYLE):
        fig, axes = plt.subplots(1, len(params), figsize=(3.6 * len(params) + 0.6, 3.6),
                                 squeeze=False)
        for ax, p in zip(axes.ravel(), params, strict=True):
            est = fits[p].to_numpy(dtype=float)
            lo, hi = fits[f"{p}_low"].to_numpy(dtype=float), fits[f"{p}_high"].to_numpy(float)
            ax.errorbar(x, est, yerr=[est - lo, hi - est], ls="-" if covariate else "none",
                        marker="o", ms=6, color="#1b6ca8", capsize=4, lw=1.2)
            if "at_boundary" in fits.columns:
                edge = fits["at_boundary"].astype(str).str.contains(p, regex=False)
                if edge.any():
                    ax.plot(x[edge], est[edge], ls="none", marker="o", ms=11, mfc="none",
                            mec="#c0392b", label="at the grid's edge")
                    ax.legend(fontsize=7, loc="best")
            ax.set_yscale("log")
            ax.yaxis.set_major_formatter(mticker.FormatStrFormatter("%g"))
            ax.yaxis.set_minor_formatter(mticker.FormatStrFormatter("%g"))
            ax.tick_params(axis="y", which="minor", labelsize=7)
            ax.set_ylabel(STAT_LABELS.get(p, p))
            if covariate is not None:
                ax.set_xlabel(covariate_label or covariate)
                for xi, lo_i, label in zip(x, lo, fits["condition"], strict=True):
                    ax.annotate(_wrap(label), (xi, lo_i), xytext=(0, -4),
                                textcoords="offset points", ha="center", va="top",
                                fontsize=7, color="0.4")
                pad = 0.12 * max(float(np.ptp(x)), 1.0)
                ax.set_xlim(x.min() - pad, x.max() + pad)
                ax.set_ylim(bottom=lo.min() / 1.6)
            else:
                ax.set_xticks(x)
                ax.set_xticklabels([_wrap(c) for c in fits["condition"]],
                                   rotation=30 if len(x) > 4 else 0, fontsize=8)
                ax.set_xlim(-0.6, len(x) - 0.4)
        fig.suptitle(title or "SCPG parameters fitted per condition (95 % intervals)",
                     y=0.97 if synthetic else 0.99)
        fig.tight_layout(rect=(0, 0, 1, _top(synthetic)))
        _stamp(fig, synthetic)
    return fig
