"""Figures of the model fit: observed against simulated statistics, per-subject A."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from gaitfractal.conditions import PACES, WALKS
from gaitfractal.figures._style import (
    COLORS,
    MARKERS,
    STYLE,
    _check_columns,
    _stamp,
    _top,
)

__all__ = ["fit_diagnostics_figure", "subject_A_figure"]

_STAT_LABELS = {
    "h0": "h0 (Gaussian mean of h)",
    "sigma": "σ (Gaussian width of h)",
    "cv": "CV of stride intervals",
    "alpha": "DFA α",
}


def _condition_order(conditions: list[str]) -> list[str]:
    """Known "<pace>-<walk>" conditions in paper order, others after, in given order."""
    def key(item: tuple[int, str]) -> tuple[int, int, int]:
        i, cond = item
        pace, _, walk = cond.partition("-")
        if pace in PACES and walk in WALKS:
            return (0, WALKS.index(walk) * len(PACES) + PACES.index(pace), i)
        return (1, 0, i)
    return [c for _, c in sorted(enumerate(conditions), key=key)]


def fit_diagnostics_figure(table: pd.DataFrame, *, title: str | None = None,
                           synthetic: bool = False):
    """Observed against simulated statistics per condition, at paper and fitted settings.

    Parameters
    ----------
    table : pandas.DataFrame
        Columns condition (e.g. "slow-free"), stat (e.g. "h0", "sigma", "cv", "alpha"),
        observed, observed_sd, simulated, simulated_sd and setting ("paper" or
        "fitted"). The observed values are read from the first row of each
        (condition, stat).
    title : str, optional
        Figure title.
    synthetic : bool
        Stamp the figure as made from synthetic data.

    Returns
    -------
    fig : matplotlib Figure
        One axes per stat (h0, sigma, cv, alpha first, in a grid of two columns), x =
        conditions (free then metronome, slow to fast): observed ± SD in black,
        simulated ± SD at the paper's settings (open circles) and fitted (filled).
    """
    cols = ("condition", "stat", "observed", "observed_sd", "simulated", "simulated_sd",
            "setting")
    _check_columns(table, cols, "fit_diagnostics_figure")
    bad = sorted(set(table["setting"]) - {"paper", "fitted"})
    if bad:
        raise ValueError(f"setting must be 'paper' or 'fitted', got {bad}.")
    present = list(dict.fromkeys(table["stat"]))
    stats = [s for s in _STAT_LABELS if s in present] + [s for s in present
                                                           if s not in _STAT_LABELS]
    conditions = _condition_order(list(dict.fromkeys(table["condition"].astype(str))))
    pos = {c: i for i, c in enumerate(conditions)}
    n_rows = (len(stats) + 1) // 2
    n_cols = 1 if len(stats) == 1 else 2
    styles = {
        "observed": ("observed (mean ± s.e. over subjects)", -0.2, {"marker": "s", "color": "k"}),
        "paper": ("simulated, paper settings (± SD between seeds)", 0.0,
                  {"marker": "o", "color": "#d95f02", "mfc": "white"}),
        "fitted": ("simulated, fitted settings (± SD between seeds)", 0.2,
                   {"marker": "o", "color": "#1b9e77"}),
    }
    with plt.style.context(STYLE):
        fig, axes = plt.subplots(n_rows, n_cols, figsize=(4.2 * n_cols, 2.6 * n_rows + 0.8),
                                 sharex=True, squeeze=False)
        flat = axes.ravel()
        for ax, stat in zip(flat, stats, strict=False):
            sub = table[table["stat"] == stat]
            first = sub.drop_duplicates("condition")
            xo = np.array([pos[str(c)] for c in first["condition"]], dtype=float)
            label, dx, kw = styles["observed"]
            ax.errorbar(xo + dx, first["observed"].to_numpy(dtype=float),
                        yerr=first["observed_sd"].to_numpy(dtype=float), ls="none", ms=4.5,
                        capsize=2, lw=0.9, label=label, **kw)
            for setting in ("paper", "fitted"):
                rows = sub[sub["setting"] == setting].drop_duplicates("condition")
                if rows.empty:
                    continue
                label, dx, kw = styles[setting]
                xs = np.array([pos[str(c)] for c in rows["condition"]], dtype=float)
                ax.errorbar(xs + dx, rows["simulated"].to_numpy(dtype=float),
                            yerr=rows["simulated_sd"].to_numpy(dtype=float), ls="none",
                            ms=4.5, capsize=2, lw=0.9, mew=1.0, label=label, **kw)
            ax.set_ylabel(_STAT_LABELS.get(stat, stat))
            ax.set_title(_STAT_LABELS.get(stat, stat).split(" (")[0])
            for edge in np.arange(len(conditions) - 1) + 0.5:
                ax.axvline(edge, color="0.92", lw=0.6, zorder=0)
        for ax in flat[len(stats):]:
            fig.delaxes(ax)
        for i, ax in enumerate(flat[:len(stats)]):
            ax.set_xticks(range(len(conditions)), conditions, rotation=30, ha="right",
                          rotation_mode="anchor", fontsize=7)
            # tick labels where no visible axes sits below (last row, or above a gap)
            ax.tick_params(axis="x", labelbottom=i + n_cols >= len(stats))
        handles, labels = flat[0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="lower center", bbox_to_anchor=(0.5, 0.0), ncols=2,
                   frameon=False)
        fig.suptitle(title or "Model fit: observed vs simulated statistics per condition",
                     y=0.965 if synthetic else 0.99)
        # the figure legend is not part of tight_layout: keep a strip free for it
        legend_h = 0.5 / fig.get_figheight()  # two rows
        fig.tight_layout(rect=(0, legend_h, 1, _top(synthetic)))
        _stamp(fig, synthetic)
    return fig


def subject_A_figure(table: pd.DataFrame, *, synthetic: bool = False):
    """Per-subject fitted forcing amplitude A, free against metronome walking, per pace.

    ``table`` has columns subject, pace, metronome, A, A_low, A_high and optionally
    A_true (synthetic cohort) and at_boundary ("lower"/"upper" for a fit at an end of
    the A grid, whose value is only a bound; drawn as a red ring). Each subject is a line
    from its free to its metronome A; the paper's claim is that the metronome raises A.
    """
    _check_columns(table, ("subject", "pace", "metronome", "A"), "table")
    with plt.style.context(STYLE):
        fig, ax = plt.subplots(figsize=(6.5, 4.2))
        for i, pace in enumerate(PACES):
            sub = table[table.pace == pace]
            wide = sub.pivot_table(index="subject", columns="metronome", values="A")
            edge = (sub.assign(_edge=sub["at_boundary"].isin(("lower", "upper")))
                    .pivot_table(index="subject", columns="metronome", values="_edge",
                                 aggfunc="any")
                    if "at_boundary" in sub else None)
            for k, (subject, row) in enumerate(wide.iterrows()):
                x = i + np.array([-0.18, 0.18]) + 0.012 * (k - len(wide) / 2)
                y = [row.get(False, np.nan), row.get(True, np.nan)]
                ax.plot(x, y, "-", color=COLORS[pace], alpha=0.5, lw=0.8,
                        marker=MARKERS[pace], ms=5)
                for j, metro in enumerate((False, True)):
                    if edge is not None and bool(edge.loc[subject].get(metro, False)):
                        ax.plot(x[j], y[j], "o", ms=9, mfc="none", mec="#b00020", mew=1.2,
                                zorder=4, label="_edge")
            if "A_true" in sub:
                for metro, dx in ((False, -0.3), (True, 0.3)):
                    ax.plot(np.full(int((sub.metronome == metro).sum()), i + dx),
                            sub.loc[sub.metronome == metro, "A_true"], "x", color="0.3",
                            ms=4, label="true A (synthetic)" if (i, metro) == (0, False)
                            else None)
            up = int((wide.get(True) > wide.get(False)).sum()) if wide.shape[1] == 2 else 0
            ax.text(i, 0.98, f"{pace}: metronome > free in {up}/{len(wide)}", ha="center",
                    va="top", transform=ax.get_xaxis_transform(), fontsize=7)
        ax.set_yscale("log")
        ax.set_xticks(range(3), [f"{p}\nfree → metronome" for p in PACES])
        ax.set_ylabel("fitted forcing amplitude A (per subject)")
        ax.set_title("Does the metronome raise A? Per-subject fits")
        handles, labels = ax.get_legend_handles_labels()
        rings = [line for line in ax.get_lines() if line.get_label() == "_edge"]
        if rings:
            n_edge = len(rings)
            rings[0].set_label(f"fit at the edge of the A grid ({n_edge}): only a bound")
            handles, labels = ax.get_legend_handles_labels()
        if handles:
            ax.legend(handles, labels, loc="lower right", framealpha=0.85)
        fig.tight_layout(rect=(0, 0, 1, _top(synthetic)))
        _stamp(fig, synthetic)
    return fig
