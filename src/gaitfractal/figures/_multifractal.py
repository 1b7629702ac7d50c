"""The multifractality check's figure: per record, each estimator against its nulls.

docs/method.md §5. One panel per estimator (wavelet-leader c2, MFDFA delta_h, Struzik
sigma): the surrogates' mean of each null and the observed value, marked by its call
before and after the Benjamini-Hochberg correction (:func:`gaitfractal.estimators.bh_calls`).
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from gaitfractal.conditions import Condition
from gaitfractal.estimators import DIRECTION, ESTIMATOR_LABELS, ESTIMATORS, KIND_LABELS
from gaitfractal.figures._style import STYLE, SYNTHETIC_NOTE

__all__ = ["multifractality_figure"]

#: Marker and colour of each null's surrogate mean.
_NULL_MARKS = {"fgn": ("s", "#7f7f7f"), "phase": ("D", "#1b6ca8"), "shuffle": ("v", "#c9a227")}
_CALLED = "#c0392b"


def multifractality_figure(table: pd.DataFrame, *, kinds: Sequence[str],
                           groups: Sequence[str], database: str,
                           synthetic: bool = False) -> plt.Figure:
    """Each record's three statistics against the means of its surrogate nulls.

    Parameters
    ----------
    table : DataFrame
        :func:`gaitfractal.estimators.multifractality_table`: one row per record with
        the statistics, ``null_<stat>_<kind>`` and the calls ``mf_<e>_raw``, ``mf_<e>``.
    kinds : sequence of str
        The nulls drawn.
    groups : sequence of str
        :func:`gaitfractal.estimators.verdict_groups` of the design: the records are
        ordered by condition (["condition"]: in the table's order; the paper's design: by
        pace and metronome), then record, and each condition is labelled; without
        groups, by record.
    database : str
        Named in the title.
    synthetic : bool
        Stamp the figure as synthetic data.

    Returns
    -------
    matplotlib.figure.Figure
    """
    if list(groups) == ["condition"]:  # conditions in the table's order, then records
        rank = {c: i for i, c in enumerate(dict.fromkeys(table["condition"]))}
        order = table.assign(_c=table["condition"].map(rank)).sort_values(
            ["_c", "record"]).index
    else:
        order = table.sort_values(["pace", "metronome", "record"] if groups
                                  else ["record"]).index
    tab = table.loc[order].reset_index(drop=True)
    with plt.style.context(STYLE):
        fig, axes = plt.subplots(3, 1, figsize=(max(7.0, 0.13 * len(tab) + 2), 8.0),
                                 sharex=True)
        xs = np.arange(len(tab))
        for ax, (est, stat) in zip(axes, ESTIMATORS.items(), strict=True):
            for k in kinds:
                m, c = _NULL_MARKS[k]
                ax.scatter(xs, tab[f"null_{stat}_{k}"], marker=m, s=12, color=c, alpha=0.8,
                           label=f"{KIND_LABELS[k]} surrogates (mean)")
            called = tab[f"mf_{est}"].to_numpy(bool)
            raw = tab[f"mf_{est}_raw"].to_numpy(bool)
            ax.scatter(xs[~raw], tab[stat][~raw], marker="o", s=18, color="k",
                       label="observed: not called")
            ax.scatter(xs[raw & ~called], tab[stat][raw & ~called], marker="o", s=22,
                       facecolor="none", edgecolor=_CALLED, label="called before BH only")
            ax.scatter(xs[called], tab[stat][called], marker="o", s=22, color=_CALLED,
                       label="called after BH")
            if stat == "c2":  # intervals open below (c2_lo = -inf) reach the axis' bottom
                bottom, top = ax.get_ylim()
                lo = np.maximum(tab.c2_lo.to_numpy(float), bottom)
                ax.vlines(xs, lo, tab.c2_hi, color="k", lw=0.6, alpha=0.5,
                          label="c2's 95 % interval (to the bottom: open below)")
                ax.set_ylim(bottom, top)
                ax.axhline(0, color="0.5", lw=0.8, ls=":")
            arrow = "lower = more multifractal" if DIRECTION[stat] < 0 else (
                "higher = more multifractal")
            ax.set_ylabel(f"{ESTIMATOR_LABELS[est]}\n({arrow})")
        axes[0].legend(fontsize=7, ncol=3, loc="upper left", bbox_to_anchor=(0, 1.32))
        if groups:
            by = ["condition"] if list(groups) == ["condition"] else ["pace", "metronome"]
            for cond, grp in tab.groupby(by, sort=False):
                mid = grp.index.to_numpy().mean()
                label = (str(cond[0]) if by == ["condition"]
                         else Condition(cond[0], bool(cond[1])).label)
                axes[-1].annotate(label, (mid, 0.98),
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
    return fig
