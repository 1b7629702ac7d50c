"""The calibration figure: coverage of the fit's intervals per condition, and bias of A."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from gaitfractal.figures._style import COLORS, STYLE, _check_columns

__all__ = ["calibration_figure"]

_TARGET_LABELS = {"condition": "A_condition", "gmean": "subjects' geometric mean",
                  "mean": "subjects' arithmetic mean"}


def calibration_figure(table: pd.DataFrame, rows: pd.DataFrame, *,
                       band: tuple[float, float], nominal: float = 0.95):
    """Coverage per condition with its binomial interval, and the fitted A against truth.

    Parameters
    ----------
    table : DataFrame
        :func:`~gaitfractal.fit.calibration_table` (condition, target,
        intervals, n, coverage, coverage_low, coverage_high).
    rows : DataFrame
        The calibration rows (condition, pace, A_hat, A_low, A_high, A_condition,
        covered_condition).
    band : (float, float)
        Acceptable coverage, shaded.
    nominal : float
        Nominal level, a dashed line.

    Returns
    -------
    fig : matplotlib Figure
        Left: coverage per condition (raw intervals; widened ones on the odd cohorts when
        the table has them) for A_condition and the subjects' geometric mean. Right:
        ln(A_hat / A_condition) per cohort and condition with each raw interval (black
        where it misses A_condition) and the median.
    """
    _check_columns(table, ("condition", "target", "intervals", "n", "coverage",
                           "coverage_low", "coverage_high"), "calibration_figure")
    _check_columns(rows, ("condition", "pace", "A_hat", "A_low", "A_high", "A_condition",
                          "covered_condition"), "calibration_figure")
    conds = list(pd.unique(table["condition"]))
    series = [(t, i) for i in ("raw", "inflated") for t in ("condition", "gmean")
              if ((table.target == t) & (table.intervals == i)).any()]
    with plt.style.context(STYLE):
        fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.6), width_ratios=(1, 1.3))
        ax.axhspan(*band, color="0.9", zorder=0, label=f"band [{band[0]:.2f}, {band[1]:.2f}]")
        ax.axhline(nominal, color="0.4", ls="--", lw=1, label=f"nominal {nominal:.2f}")
        x = np.arange(len(conds))
        offsets = np.linspace(-0.25, 0.25, len(series)) if len(series) > 1 else [0.0]
        markers = {"condition": "o", "gmean": "s"}
        for (target, intervals), dx in zip(series, offsets, strict=True):
            sel = table[(table.target == target) & (table.intervals == intervals)]
            sel = sel.set_index("condition").loc[conds]
            y = sel["coverage"].to_numpy(float)
            # clipped: a Wilson bound can sit a rounding error inside the point at 0 or 1
            err = np.clip(np.vstack([y - sel["coverage_low"], sel["coverage_high"] - y]),
                          0, None)
            n = int(sel["n"].iloc[0])
            ax.errorbar(x + dx, y, yerr=err, fmt=markers[target], capsize=3,
                        mfc="white" if intervals == "inflated" else None,
                        color="k" if target == "condition" else "#7a5195",
                        label=f"{_TARGET_LABELS[target]}, {intervals} (n = {n})")
        ax.set_xticks(x, conds, rotation=30, ha="right")
        ax.set_ylim(min(0.5, float(table["coverage_low"].min()) - 0.05), 1.02)
        ax.set_ylabel("coverage of the intervals")
        ax.set_title("Coverage (Wilson 95 % intervals)")
        ax.legend(fontsize=7, loc="lower left")

        for i, cond in enumerate(conds):
            r = rows[rows.condition == cond].sort_values("k" if "k" in rows else "A_hat")
            a0 = r["A_condition"].to_numpy(float)
            y = np.log(r["A_hat"].to_numpy(float) / a0)
            lo = np.log(r["A_low"].to_numpy(float) / a0)
            hi = np.log(r["A_high"].to_numpy(float) / a0)
            xs = i + np.linspace(-0.35, 0.35, len(r)) if len(r) > 1 else np.array([i])
            miss = ~r["covered_condition"].astype(bool).to_numpy()
            color = COLORS.get(str(r["pace"].iloc[0]), "k")
            bx.vlines(xs[~miss], lo[~miss], hi[~miss], color=color, alpha=0.35, lw=1)
            bx.vlines(xs[miss], lo[miss], hi[miss], color="k", lw=1.8)
            bx.plot(xs, y, ".", color=color, ms=3)
            bx.plot([i - 0.4, i + 0.4], [np.median(y)] * 2, color="k", lw=1.5)
        bx.axhline(0, color="0.4", ls="--", lw=1)
        bx.set_xticks(np.arange(len(conds)), conds, rotation=30, ha="right")
        bx.set_ylabel("ln(A_hat / A_condition)")
        bx.set_title("Fitted A vs truth per cohort (bars: raw intervals, black where they "
                     "miss; line: median)", fontsize=9)
        fig.tight_layout()
    return fig
