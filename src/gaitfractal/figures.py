"""Figures of the paper and of the pipeline's checks; each function returns a Figure.

Plot functions draw on an ``ax`` (created when None) and return it; figure functions
compose them. Nothing here reads or writes files: the workflow scripts save the figures
with :func:`gaitfractal._io.save_figure`.
"""

from __future__ import annotations

from collections.abc import Mapping

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from numpy.typing import ArrayLike  # noqa: E402

__all__ = ["MARKERS", "STYLE", "plot_stride_series", "qc_figure", "stride_series_figure"]

PACES = ("slow", "normal", "fast")
#: Markers of the paper's histogram figures.
MARKERS = {"slow": "*", "normal": "^", "fast": "o"}
COLORS = {"slow": "#1b6ca8", "normal": "#2a9d3f", "fast": "#c0392b"}
STYLE = {
    "figure.dpi": 100, "savefig.dpi": 150, "font.size": 9, "axes.titlesize": 9,
    "axes.labelsize": 9, "legend.fontsize": 8, "svg.hashsalt": "gaitfractal",
    "pdf.compression": 6, "path.simplify": False,
}
SYNTHETIC_NOTE = "SYNTHETIC DATA (model-generated stand-in, not PhysioNet umwdb)"


def _stamp(fig, synthetic: bool) -> None:
    if synthetic:
        fig.text(0.5, 0.995, SYNTHETIC_NOTE, ha="center", va="top", color="#b00020",
                 fontsize=8, fontweight="bold")


def plot_stride_series(intervals: ArrayLike, *, ax=None, label: str | None = None,
                       color: str = "k"):
    """Plot one stride-interval series against stride number; return the axes."""
    if ax is None:
        ax = plt.figure().add_subplot()
    y = np.asarray(intervals, dtype=float)
    ax.plot(np.arange(1, y.size + 1), y, lw=0.5, color=color)
    if label:
        ax.text(0.01, 0.95, label, transform=ax.transAxes, va="top", ha="left")
    ax.set_ylabel("stride interval (s)")
    return ax


def stride_series_figure(series: Mapping[str, ArrayLike], *, title: str,
                         synthetic: bool = False):
    """Figures 1, 2, 7, 8: slow / normal / fast stride series in three stacked panels.

    Parameters
    ----------
    series : mapping pace -> array_like
        Stride intervals (s) for "slow", "normal" and "fast".
    title : str
        Figure title (subject, walk type).
    synthetic : bool
        Stamp the figure as made from synthetic data.
    """
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(3, 1, figsize=(6.5, 6.5), sharex=True)
        for ax, pace in zip(axes, PACES, strict=True):
            y = np.asarray(series[pace], dtype=float)
            plot_stride_series(y, ax=ax, color=COLORS[pace],
                               label=f"{pace}: {y.size} strides, mean {y.mean():.3f} s, "
                                     f"CV {100 * y.std() / y.mean():.1f} %")
        axes[-1].set_xlabel("stride number")
        axes[0].set_title(title)
        fig.tight_layout(rect=(0, 0, 1, 0.98))
        _stamp(fig, synthetic)
    return fig


def qc_figure(records: pd.DataFrame, *, synthetic: bool = False):
    """Per-record QC: strides kept and removed, and the kept strides' mean and CV."""
    with plt.rc_context(STYLE):
        fig, (ax0, ax1) = plt.subplots(2, 1, figsize=(7.5, 5.5), sharex=True)
        x = np.arange(len(records))
        bottom = np.zeros(len(records))
        for col, color in (("n_kept", "#2a9d3f"), ("n_warmup", "#999999"),
                           ("n_outlier", "#c0392b")):
            ax0.bar(x, records[col], bottom=bottom, color=color, width=0.8,
                    label=col.removeprefix("n_"))
            bottom += records[col].to_numpy()
        ax0.set_ylabel("strides")
        ax0.legend(loc="upper right", ncols=3)
        ax1.plot(x, records["mean_s"], "o", ms=3, color="k", label="mean (s)")
        ax1.set_ylabel("mean stride (s)")
        ax2 = ax1.twinx()
        ax2.plot(x, 100 * records["cv"], "s", ms=3, color="#1b6ca8", label="CV (%)")
        ax2.set_ylabel("CV (%)", color="#1b6ca8")
        ax1.set_xticks(x, records["record"], rotation=90, fontsize=6)
        ax0.set_title(f"{records['database'].iloc[0]}: {len(records)} records after cleaning")
        fig.tight_layout(rect=(0, 0, 1, 0.98))
        _stamp(fig, synthetic)
    return fig
