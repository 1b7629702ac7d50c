"""The sensitivity figure: how each one-at-a-time variant moves the cohort h0 and sigma,
and which of the paper's verdicts it flips (docs/method.md §6)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.ticker import MaxNLocator

from gaitfractal.conditions import PACES, WALKS
from gaitfractal.figures._style import _LEGEND, COLORS, STYLE, _check_columns, _stamp

__all__ = ["sensitivity_figure"]

#: Marker of each walk type.
_WALK_MARKERS = {"free": "o", "metronome": "s"}


def _conditions(table: pd.DataFrame) -> list[tuple[str, str]]:
    seen = set(zip(table.pace, table.walk, strict=True))
    return [(p, w) for w in WALKS for p in PACES if (p, w) in seen]


def sensitivity_figure(table: pd.DataFrame, *, title: str = "", synthetic: bool = False):
    """Shifts of the cohort h0 and sigma per variant and condition, and verdict flips.

    Parameters
    ----------
    table : DataFrame
        :func:`gaitfractal.report.sensitivity.sensitivity_table`.
    title : str
        Shown above the panels (e.g. the database).
    synthetic : bool
        Stamp the figure as made from synthetic data.

    Returns
    -------
    fig : matplotlib Figure
        One row per variant (the default left out). Left, middle: the shift of the
        cohort mean of h0 and of sigma from the default, per condition (colour: pace;
        marker: walk; filled: data; open: the paper-setting model), in units of the
        default's between-subject SE of the data mean in that condition (the model's
        shifts too, so that data and model share a scale); grey: +-1 SE. Right
        (paced databases): how many published numbers each variant reproduces, with the
        default's count as a line and the flips written beside.
    """
    _check_columns(table, ("variant", "statistic", "source", "pace", "walk", "quantity",
                           "shift", "default_uncertainty"), "table")
    names = [n for n in dict.fromkeys(table.variant) if n != "default"]
    cohort = table[table.statistic == "cohort mean"]
    figures = table[table.statistic != "cohort mean"]
    has_verdicts = len(figures) > 0 and "flipped" in table.columns
    conds = _conditions(cohort[cohort.source == "data"])
    step = 0.8 / max(len(conds), 1)
    offset = {c: 0.4 - step * (i + 0.5) for i, c in enumerate(conds)}
    y = {n: len(names) - 1 - i for i, n in enumerate(names)}
    ncols = 3 if has_verdicts else 2
    height = 1.6 + 0.3 * max(len(names), 3) * max(1.0, len(conds) / 6)
    with plt.style.context(STYLE):
        fig, axes = plt.subplots(1, ncols, figsize=(3.3 * ncols + 1.2, height), sharey=True,
                                 gridspec_kw={"width_ratios": [1, 1, 0.8][:ncols]})
        for ax, q in zip(axes, ("h0", "sigma"), strict=False):
            d = cohort[cohort.quantity == q]
            ax.axvspan(-1, 1, color="0.88", zorder=0, lw=0)
            for (pace, walk), off in offset.items():
                ref = d[(d.variant == "default") & (d.source == "data") & (d.pace == pace)
                        & (d.walk == walk)].default_uncertainty
                se = float(ref.iloc[0]) if len(ref) else np.nan
                for name in names:
                    for source, face in (("data", COLORS[pace]), ("model", "none")):
                        r = d[(d.variant == name) & (d.source == source) & (d.pace == pace)
                              & (d.walk == walk)]
                        if len(r) and np.isfinite(r["shift"].iloc[0] / se):
                            ax.plot(r["shift"].iloc[0] / se, y[name] + off,
                                    _WALK_MARKERS.get(walk, "o"),
                                    ms=4.2 if source == "data" else 5.0, mfc=face,
                                    mec=COLORS[pace], mew=0.9, zorder=3 if source == "data"
                                    else 2, ls="none")
            ax.axvline(0, color="k", lw=0.8, zorder=1)
            ax.xaxis.set_major_locator(MaxNLocator(nbins=6, integer=True))
            for i in range(1, len(names)):
                ax.axhline(i - 0.5, color="0.85", lw=0.6, zorder=0)
            ax.set_xlabel(f"shift of cohort {q} / between-subject SE")
            ax.set_title({"h0": "h0 (mean exponent)", "sigma": "sigma (width)"}[q])
        axes[0].set_yticks([y[n] for n in names], names, fontsize=7)
        axes[0].set_ylim(-0.6, len(names) - 0.4)
        if has_verdicts:
            ax = axes[2]
            main = next(c for c in table.columns if str(c).startswith("verdict"))

            def count(rows):
                return int(rows[main].astype(str).str.startswith("reproduced").sum())

            ref = figures[figures.variant == "default"]
            total, base = len(ref), count(ref)
            for name in names:
                f = figures[figures.variant == name]
                n_ok = count(f)
                flips = f[f.flipped.fillna(False).astype(bool)]
                won = int((flips[main].astype(str).str.startswith("reproduced")).sum())
                lost = len(flips) - won
                color = "#c0392b" if n_ok < base else "#2a9d3f" if n_ok > base else "0.6"
                ax.barh(y[name], n_ok, color=color, height=0.6)
                if len(flips):
                    ax.text(max(n_ok, base) + 0.4, y[name], f"+{won} / -{lost}", va="center",
                            fontsize=7)
            ax.axvline(base, color="k", lw=0.9, ls="--")
            ax.set_xlim(0, total + 4)
            ax.set_xlabel(f"reproduced (of {total}); default {base}")
            ax.set_title("verdicts (flips: +won / -lost)")
        handles = [Line2D([], [], marker="o", ls="none", color=COLORS[p], label=p)
                   for p in PACES if any(c[0] == p for c in conds)]
        handles += [Line2D([], [], marker=_WALK_MARKERS[w], ls="none", color="0.3",
                           label=w)
                    for w in WALKS if any(c[1] == w for c in conds)]
        handles += [Line2D([], [], marker="o", ls="none", color="0.3", label="data"),
                    Line2D([], [], marker="o", ls="none", color="0.3", mfc="none",
                           label="model (paper settings)")]
        if len(conds) == 1:  # one condition (no pace design): no pace or walk legend
            pace, walk = conds[0]
            handles = [Line2D([], [], marker=_WALK_MARKERS.get(walk, "o"), ls="none",
                              color=COLORS[pace], label="all records")]
        handles.append(Patch(color="0.88", label="+-1 SE (default, between subjects)"))
        if not (cohort.source == "model").any():
            handles = [h for h in handles if h.get_label() != "model (paper settings)"]
        fig.legend(handles=handles, loc="lower center", ncols=min(len(handles), 5),
                   fontsize=7, **_LEGEND)
        top = 1 - (0.2 * bool(title) + 0.16 * synthetic) / height
        if title:
            fig.suptitle(f"{title}: one choice changed at a time",
                         y=1 - (0.2 * synthetic + 0.03) / height, va="top")
        rows = int(np.ceil(len(handles) / 5))
        fig.tight_layout(rect=(0, (0.2 * rows + 0.02) / height, 1, top))
        _stamp(fig, synthetic)
    return fig
