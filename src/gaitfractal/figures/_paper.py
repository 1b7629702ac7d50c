"""The paper's figures: stride series (Figures 1, 2, 7, 8) and Hölder-exponent histograms
(Figures 3-6, 9, 10). Each figure function returns a matplotlib Figure; nothing here
reads or writes files.
"""

from __future__ import annotations

from collections.abc import Mapping

import matplotlib.pyplot as plt
import numpy as np
from numpy.typing import ArrayLike

from gaitfractal.conditions import PACES
from gaitfractal.figures._style import (
    _MARKER_SIZE,
    _TEXT_BOX,
    COLORS,
    MARKERS,
    STYLE,
    _check_pace,
    _gauss_pdf,
    _stamp,
    _top,
)

__all__ = ["holder_histogram_figure", "plot_holder_histogram", "plot_stride_series",
           "stride_series_figure"]

#: Default h range of the histogram figures (the paper's axes).
_H_RANGE = (-1.2, 0.8)


def plot_stride_series(intervals: ArrayLike, *, ax=None, label: str | None = None,
                       color: str = "k"):
    """Plot one stride-interval series against stride number.

    Parameters
    ----------
    intervals : array_like, shape (n,)
        Stride intervals (s).
    ax : matplotlib Axes, optional
        Axes to draw on; a new figure is made when None.
    label : str, optional
        Text written in the upper-left corner, on a semi-transparent white box.
    color : str, default "k"
        Line colour.

    Returns
    -------
    ax : matplotlib Axes
    """
    if ax is None:
        ax = plt.figure().add_subplot()
    y = np.asarray(intervals, dtype=float)
    ax.plot(np.arange(1, y.size + 1), y, lw=0.5, color=color)
    if label:
        ax.text(0.01, 0.95, label, transform=ax.transAxes, va="top", ha="left",
                bbox=_TEXT_BOX, zorder=5)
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

    Returns
    -------
    fig : matplotlib Figure
        Three axes, slow on top.
    """
    with plt.style.context(STYLE):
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


def _histogram_arrays(centers: ArrayLike, density: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    c = np.asarray(centers, dtype=float)
    d = np.asarray(density, dtype=float)
    if c.ndim != 1 or c.shape != d.shape or c.size == 0:
        raise ValueError(f"centers and density must be 1-D of equal, non-zero length, got "
                         f"shapes {c.shape} and {d.shape}.")
    return c, d


def _check_fit(h0: float, sigma: float) -> tuple[float, float]:
    h0, sigma = float(h0), float(sigma)
    if not (np.isfinite(h0) and np.isfinite(sigma) and sigma > 0):
        raise ValueError(f"need finite h0 and sigma > 0, got h0={h0!r}, sigma={sigma!r}.")
    return h0, sigma


def _trim_empty(c: np.ndarray, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Drop the empty bins before the first and after the last occupied bin."""
    occupied = np.flatnonzero(d > 0)
    if occupied.size == 0:
        return c, d
    sl = slice(occupied[0], occupied[-1] + 1)
    return c[sl], d[sl]


def plot_holder_histogram(centers: ArrayLike, density: ArrayLike, h0: float, sigma: float,
                          *, pace: str, ax=None, label: str | None = None):
    """Plot a histogram of local Hölder exponents and its fitted Gaussian.

    Parameters
    ----------
    centers : array_like, shape (n_bins,)
        Bin centres of the normalised histogram.
    density : array_like, shape (n_bins,)
        Probability density at the centres (unit area). Empty bins before the first and
        after the last occupied bin are not drawn.
    h0, sigma : float
        Mean and standard deviation (> 0) of the fitted Gaussian.
    pace : {"slow", "normal", "fast"}
        Gait; sets the paper's marker (slow star, normal triangle, fast circle) and the
        colour ``COLORS[pace]``.
    ax : matplotlib Axes, optional
        Axes to draw on; a new figure is made when None.
    label : str, optional
        Legend label of the points; default ``"<pace>: h0 = 0.105, σ = 0.060"``. The
        Gaussian curve is labelled ``"_<label> fit"`` (hidden from automatic legends;
        :func:`holder_histogram_figure` pairs points and curve in one legend entry).

    Returns
    -------
    ax : matplotlib Axes
        With two new lines: the points (marker ``MARKERS[pace]``, no line) and the
        Gaussian probability density, in that order.
    """
    _check_pace(pace)
    c, d = _histogram_arrays(centers, density)
    h0, sigma = _check_fit(h0, sigma)
    if ax is None:
        ax = plt.figure().add_subplot()
    if label is None:
        label = f"{pace}: h0 = {h0:.3f}, σ = {sigma:.3f}"
    color, marker = COLORS[pace], MARKERS[pace]
    cp, dp = _trim_empty(c, d)
    ax.plot(cp, dp, ls="none", marker=marker, ms=_MARKER_SIZE[marker], color=color,
            mec=color, mew=0.6, alpha=0.9, label=label, zorder=3)
    lo = min(float(c.min()), h0 - 4 * sigma)
    hi = max(float(c.max()), h0 + 4 * sigma)
    grid = np.linspace(lo, hi, 601)
    ax.plot(grid, _gauss_pdf(grid, h0, sigma), color=color, lw=1.4, label=f"_{label} fit",
            zorder=2)
    ax.set_xlabel("local Hölder exponent h")
    ax.set_ylabel("probability density")
    return ax


def _panel_tuple(value) -> tuple[np.ndarray, np.ndarray, float, float]:
    if hasattr(value, "h0") and hasattr(value, "centers"):  # a holder.GaussianFit
        return value.centers, value.density, value.h0, value.sigma
    try:
        centers, density, h0, sigma = value
    except (TypeError, ValueError):
        raise ValueError("each panel must be (centers, density, h0, sigma) or a "
                         f"GaussianFit, got {type(value).__name__}.") from None
    return centers, density, h0, sigma


def _emptier_corner(ax, xlo: float, xhi: float) -> str:
    """'left' or 'right': the upper corner with less drawn density under it."""
    span = xhi - xlo
    peak = {"left": 0.0, "right": 0.0}
    for line in ax.get_lines():
        x, y = (np.asarray(a, dtype=float) for a in line.get_data())
        if x.size == 0:
            continue
        peak["left"] = max(peak["left"], float(np.max(y[x <= xlo + 0.4 * span], initial=0)))
        peak["right"] = max(peak["right"], float(np.max(y[x >= xhi - 0.4 * span], initial=0)))
    return "left" if peak["left"] <= peak["right"] else "right"


def holder_histogram_figure(panels: Mapping[str, tuple], *, title: str,
                            synthetic: bool = False, note: str | None = None,
                            paper: Mapping[str, tuple[float, float]] | None = None):
    """Figures 3, 4, 5, 6, 9, 10: Hölder-exponent histograms of the three gaits together.

    Parameters
    ----------
    panels : mapping pace -> (centers, density, h0, sigma)
        For any of "slow", "normal", "fast": the normalised histogram (bin centres and
        density) and its fitted Gaussian mean and SD. A
        :class:`gaitfractal.estimators.GaussianFit` is accepted in place of the tuple.
    title : str
        Axes title.
    synthetic : bool
        Stamp the figure as made from synthetic data.
    note : str, optional
        Multi-line text shown in the upper corner that covers less data, on a
        semi-transparent box (e.g. the ensemble mean ± SD over seeds, or which subject
        is shown and why).
    paper : mapping pace -> (h0, sigma), optional
        Published values; drawn as thin dashed Gaussians in the gait's colour and listed
        in the legend as ``"paper <pace>: h0 = ..., σ = ..."``.

    Returns
    -------
    fig : matplotlib Figure
        One axes; legend below it (reproduction in the first column, paper in the
        second). Grey dotted guides mark h = -0.5 (white noise) and h = 0 (1/f noise),
        named on the top axis.
    """
    unknown = sorted(set(panels) - set(PACES) | set(paper or {}) - set(PACES))
    if unknown:
        raise ValueError(f"unknown pace keys {unknown}; use {PACES}.")
    if not panels:
        raise ValueError("panels is empty; pass at least one pace.")
    with plt.style.context(STYLE):
        fig, ax = plt.subplots(figsize=(6.0, 4.8))
        handles: list = []
        labels: list[str] = []
        xs: list[float] = list(_H_RANGE)
        for pace in PACES:
            if pace not in panels:
                continue
            centers, density, h0, sigma = _panel_tuple(panels[pace])
            plot_holder_histogram(centers, density, h0, sigma, pace=pace, ax=ax)
            points, curve = ax.get_lines()[-2:]
            handles.append((points, curve))
            labels.append(points.get_label())
            cp, _ = _trim_empty(*_histogram_arrays(centers, density))
            xs += [float(cp.min()) - 0.05, float(cp.max()) + 0.05]
        xlo, xhi = min(xs), max(xs)
        grid = np.linspace(xlo, xhi, 801)
        for pace in PACES:
            if paper is None or pace not in paper:
                continue
            ph0, psigma = _check_fit(*paper[pace])
            (line,) = ax.plot(grid, _gauss_pdf(grid, ph0, psigma), ls="--", lw=0.9,
                              color=COLORS[pace], alpha=0.8, zorder=1,
                              label=f"paper {pace}: h0 = {ph0:.3f}, σ = {psigma:.3f}")
            handles.append(line)
            labels.append(line.get_label())
        ax.set_xlim(xlo, xhi)
        ymax = max(float(np.max(line.get_ydata())) for line in ax.get_lines())
        ax.set_ylim(0, 1.15 * ymax)
        side = _emptier_corner(ax, xlo, xhi)  # before the guides are drawn
        for h in (-0.5, 0.0):
            ax.axvline(h, color="0.6", lw=0.6, ls=":", zorder=0)
        top = ax.secondary_xaxis("top")
        top.set_xticks([-0.5, 0.0], ["white noise", "1/f"])
        top.tick_params(labelsize=7, colors="0.4", length=2)
        ax.set_title(title)
        ax.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, -0.13),
                  ncols=2 if paper else 1, frameon=False,
                  handlelength=2.5)
        if note:
            ax.text(0.02 if side == "left" else 0.98, 0.97, note, transform=ax.transAxes,
                    ha=side, va="top", fontsize=7, bbox=_TEXT_BOX, zorder=5)
        fig.tight_layout(rect=(0, 0, 1, _top(synthetic)))
        _stamp(fig, synthetic)
    return fig

