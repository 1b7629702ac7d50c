"""The calibration figure: coverage of the engine's intervals per parameter and variant,
and each cohort's interval against its truth (docs/method.md §4.4)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from gaitfractal.figures._style import STYLE, _check_columns

__all__ = ["calibration_figure"]


def calibration_figure(table: pd.DataFrame, rows: pd.DataFrame, *,
                       band: tuple[float, float], floor: float, nominal: float = 0.95):
    """Coverage per parameter (and variant) with its Wilson interval, then, for A, gamma
    and r0 / C, every cohort's 95 % interval of log(estimate / truth).

    Parameters
    ----------
    table : DataFrame
        :func:`~gaitfractal.fit.coverage_table` (variant, param, n, coverage,
        coverage_low, coverage_high).
    rows : DataFrame
        The calibration rows (variant, param, status, truth, median, low, high, covered).
    band : (float, float)
        The band the Wilson interval must overlap, shaded.
    floor : float
        The lowest acceptable coverage, a dotted line.
    nominal : float
        Nominal level, a dashed line.

    Examples
    --------
    >>> t = pd.DataFrame({"variant": ["none"] * 2, "param": ["A", "gamma"], "n": [10, 10],
    ...                   "coverage": [0.9, 1.0], "coverage_low": [0.6, 0.7],
    ...                   "coverage_high": [0.98, 1.0]})
    >>> r = pd.DataFrame({"variant": ["none"] * 2, "param": ["A", "gamma"], "status": "ok",
    ...                   "truth": [1.0, 0.02], "median": [1.1, 0.021], "low": [0.5, 0.01],
    ...                   "high": [2.0, 0.03], "covered": [True, True]})
    >>> len(calibration_figure(t, r, band=(0.93, 0.97), floor=0.9).axes)
    4
    """
    _check_columns(table, ("variant", "param", "n", "coverage", "coverage_low",
                           "coverage_high"), "calibration table")
    _check_columns(rows, ("variant", "param", "status", "truth", "median", "low", "high",
                          "covered"), "calibration rows")
    with plt.style.context(STYLE):
        fig, axes = plt.subplots(1, 4, figsize=(14.0, 3.9), width_ratios=(1.5, 1, 1, 1))
        ax = axes[0]
        labels = [f"{r.param}" + ("" if r.variant == "none" else f"\n{r.variant}")
                  for r in table.itertuples()]
        x = np.arange(len(table), dtype=float)
        ax.axhspan(*band, color="#d9ead3", zorder=0, label=f"band {band[0]:g}-{band[1]:g}")
        ax.axhline(nominal, color="0.3", ls="--", lw=0.8, label=f"nominal {nominal:g}")
        ax.axhline(floor, color="#b00020", ls=":", lw=0.8, label=f"floor {floor:g}")
        ax.errorbar(x, table["coverage"], yerr=[table["coverage"] - table["coverage_low"],
                                                table["coverage_high"] - table["coverage"]],
                    ls="none", marker="o", color="#1b6ca8", capsize=3)
        ax.set_xticks(x, labels, fontsize=7, rotation=0)
        ax.set_ylim(min(0.6, float(table["coverage_low"].min()) - 0.02), 1.01)
        ax.set_ylabel("coverage of the 95 % intervals (Wilson)")
        ax.legend(fontsize=7, loc="lower left")
        good = rows[(rows["status"] == "ok") & (rows["variant"] == "none")]
        for ax, p in zip(axes[1:], ("A", "gamma", "r0/C"), strict=True):
            g = good[good["param"] == p].reset_index(drop=True)
            if g.empty:
                ax.set_axis_off()
                continue
            order = np.argsort(g["truth"].to_numpy())
            g = g.iloc[order].reset_index(drop=True)
            y = np.arange(len(g))
            est = np.log(g["median"] / g["truth"])
            lo, hi = np.log(g["low"] / g["truth"]), np.log(g["high"] / g["truth"])
            colors = np.where(g["covered"], "#9ecae1", "#b00020")
            ax.hlines(y, lo, hi, colors=colors, lw=1.0)
            ax.plot(est, y, "o", ms=2, color="0.2")
            ax.axvline(0, color="0.3", lw=0.8)
            ax.set_yticks([])
            ax.set_xlabel(f"log({p} estimate / truth)")
            ax.set_title(f"{p}: {int(g['covered'].sum())} of {len(g)} hold the truth",
                         fontsize=9)
        fig.suptitle("Calibration of the engine's 95 % intervals (cohorts drawn from the "
                     "prior; red: misses, sorted by truth)", y=0.99)
        fig.tight_layout()
    return fig
