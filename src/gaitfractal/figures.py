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
import matplotlib.transforms as mtransforms  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from numpy.typing import ArrayLike  # noqa: E402

__all__ = [
    "COLORS",
    "MARKERS",
    "STYLE",
    "dfa_holder_figure",
    "fit_diagnostics_figure",
    "holder_histogram_figure",
    "maturation_figure",
    "plot_holder_histogram",
    "plot_stride_series",
    "qc_figure",
    "stride_series_figure",
    "surrogate_width_figure",
    "subject_A_figure",
]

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

#: Marker sizes that make the three paper markers look equally large.
_MARKER_SIZE = {"*": 7.0, "^": 5.0, "o": 4.5}
#: Default h range of the histogram figures (the paper's axes).
_H_RANGE = (-1.2, 0.8)
#: Surrogate kinds of :func:`surrogate_width_figure`: legend text and colour.
_SURROGATES = {
    "fgn": ("fGn, H = h0 + 1", "#7b3294"),
    "phase": ("phase-randomised", "#e08214"),
    "shuffle": ("shuffled", "#7f7f7f"),
}
#: One-sided 5 % critical value of the standard normal.
_Z_CRIT = 1.645
_STAT_LABELS = {
    "h0": "h0 (Gaussian mean of h)",
    "sigma": "σ (Gaussian width of h)",
    "cv": "CV of stride intervals",
    "alpha": "DFA α",
}
_WALKS = ("free", "metronome")
#: Box behind in-axes text, so that data behind it stay visible.
_TEXT_BOX = {"boxstyle": "round,pad=0.3", "fc": "white", "ec": "0.8", "alpha": 0.8}
_LEGEND = {"framealpha": 0.85}


def _stamp(fig, synthetic: bool) -> None:
    if synthetic:
        fig.text(0.5, 0.995, SYNTHETIC_NOTE, ha="center", va="top", color="#b00020",
                 fontsize=8, fontweight="bold")


def _top(synthetic: bool) -> float:
    """Top of the layout rectangle: leave room for the synthetic-data stamp."""
    return 0.97 if synthetic else 1.0


def _check_pace(pace: str) -> str:
    if pace not in MARKERS:
        raise ValueError(f"pace must be one of {PACES}, got {pace!r}.")
    return pace


def _check_columns(table: pd.DataFrame, columns: tuple[str, ...], name: str) -> None:
    if not isinstance(table, pd.DataFrame):
        raise ValueError(f"{name} needs a pandas DataFrame, got {type(table).__name__}.")
    missing = [c for c in columns if c not in table.columns]
    if missing:
        raise ValueError(f"{name}: table lacks columns {missing}; it has "
                         f"{list(table.columns)}.")
    if table.empty:
        raise ValueError(f"{name}: table is empty; pass at least one row.")


def _pearson(x: ArrayLike, y: ArrayLike) -> float:
    """Pearson correlation, NaN when undefined (fewer than 3 points or no spread)."""
    a = np.asarray(x, dtype=float)
    b = np.asarray(y, dtype=float)
    ok = np.isfinite(a) & np.isfinite(b)
    a, b = a[ok], b[ok]
    if a.size < 3 or np.ptp(a) == 0 or np.ptp(b) == 0:
        return float("nan")
    a = a - a.mean()
    b = b - b.mean()
    return float(np.sum(a * b) / np.sqrt(np.sum(a * a) * np.sum(b * b)))


def _gauss_pdf(x: np.ndarray, mu: float, sigma: float) -> np.ndarray:
    return np.exp(-0.5 * ((x - mu) / sigma) ** 2) / (np.sqrt(2.0 * np.pi) * sigma)


def _walk(metronome) -> str:
    return "metronome" if bool(metronome) else "free"


# --------------------------------------------------------------------------------------
# Stride series and QC
# --------------------------------------------------------------------------------------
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
    """Per-record QC: strides kept and removed, and the kept strides' mean and CV.

    Parameters
    ----------
    records : pandas.DataFrame
        One row per record with columns record, database, n_kept, n_warmup, n_outlier,
        mean_s (s) and cv (fraction).
    synthetic : bool
        Stamp the figure as made from synthetic data.

    Returns
    -------
    fig : matplotlib Figure
        Stride counts on top; mean stride and CV (right axis) below.
    """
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
        ax0.legend(loc="upper right", ncols=3, **_LEGEND)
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


# --------------------------------------------------------------------------------------
# Hölder-exponent histograms (Figures 3-6, 9, 10)
# --------------------------------------------------------------------------------------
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
        :class:`gaitfractal.holder.GaussianFit` is accepted in place of the tuple.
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
    with plt.rc_context(STYLE):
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


# --------------------------------------------------------------------------------------
# Multifractality check: observed width vs monofractal surrogates
# --------------------------------------------------------------------------------------
def _order_records(table: pd.DataFrame) -> pd.DataFrame:
    """Free walking first, then metronome; slow, normal, fast within each; otherwise the
    table's own order (the records table's: subjects in numeric order)."""
    pace_rank = {p: i for i, p in enumerate(PACES)}
    key = table.assign(
        _walk=[int(bool(m)) for m in table["metronome"]],
        _pace=[pace_rank.get(p, len(PACES)) for p in table["pace"]],
    )
    key = key.sort_values(["_walk", "_pace"], kind="stable")
    return key.drop(columns=["_walk", "_pace"]).reset_index(drop=True)


def surrogate_width_figure(table: pd.DataFrame, *, synthetic: bool = False):
    """Observed Hölder width per record against same-length monofractal surrogates.

    Parameters
    ----------
    table : pandas.DataFrame
        One row per record with columns record, pace ("slow", "normal", "fast"),
        metronome (bool), sigma (observed Gaussian width) and, for each surrogate kind
        present among "fgn", "phase", "shuffle": ``sigma_<kind>_mean``,
        ``sigma_<kind>_sd``, ``sigma_<kind>_q05``, ``sigma_<kind>_q95``, ``z_<kind>``
        and ``p_<kind>``. Kinds whose columns are absent are skipped. NaN values are
        left out of the plot.
    synthetic : bool
        Stamp the figure as made from synthetic data.

    Returns
    -------
    fig : matplotlib Figure
        Two axes sharing x (records, free walking then metronome, paces in order). Top:
        observed sigma (black, the pace's paper marker, with a thin line across the
        record's slot) and each kind's 5-95 % surrogate band (coloured bar, white tick at
        the surrogate mean). Bottom: z-scores per kind, with the one-sided 5 % line
        z = 1.645; the legend counts the records above it.
    """
    _check_columns(table, ("record", "pace", "metronome", "sigma"), "surrogate_width_figure")
    kinds = [k for k in _SURROGATES
             if all(c in table.columns for c in (f"sigma_{k}_mean", f"sigma_{k}_q05",
                                                 f"sigma_{k}_q95", f"z_{k}"))]
    if not kinds:
        raise ValueError("surrogate_width_figure: no surrogate kind has all of its columns "
                         "sigma_<kind>_mean, _q05, _q95 and z_<kind>; kinds are "
                         f"{tuple(_SURROGATES)}.")
    unknown = sorted(set(table["pace"]) - set(PACES))
    if unknown:
        raise ValueError(f"surrogate_width_figure: unknown paces {unknown}; use {PACES}.")
    rows = _order_records(table)
    n = len(rows)
    walks = [_walk(m) for m in rows["metronome"]]
    # a one-slot gap between free and metronome records
    x = np.arange(n, dtype=float)
    if "free" in walks and "metronome" in walks:
        x += np.array([w == "metronome" for w in walks], dtype=float)
    n_slots = int(x[-1]) + 1
    width = float(np.clip(4.5 + 0.16 * n_slots, 8.0, 18.0))
    slot_pt = (width - 4.0) * 72 / n_slots
    bar_lw = float(np.clip(0.16 * slot_pt, 1.2, 5.0))
    offsets = dict(zip(kinds, np.linspace(-0.25, 0.25, len(kinds)) if len(kinds) > 1
                       else [0.0], strict=True))
    with plt.rc_context(STYLE):
        fig, (ax, axz) = plt.subplots(2, 1, figsize=(width, 5.6), sharex=True,
                                      gridspec_kw={"height_ratios": (2.2, 1.0)})
        observed: list = []
        handles: list = []
        for kind, marker in zip(kinds, ("o", "s", "D"), strict=False):
            name, color = _SURROGATES[kind]
            xk = x + offsets[kind]
            q05 = rows[f"sigma_{kind}_q05"].to_numpy(dtype=float)
            q95 = rows[f"sigma_{kind}_q95"].to_numpy(dtype=float)
            ok = np.isfinite(q05) & np.isfinite(q95)
            ax.vlines(xk[ok], q05[ok], q95[ok], color=color, lw=bar_lw, alpha=0.85,
                      zorder=2)
            mean = rows[f"sigma_{kind}_mean"].to_numpy(dtype=float)
            ax.plot(xk, mean, ls="none", marker="_", ms=bar_lw * 1.4, mew=1.0, color="white",
                    zorder=3)
            handles.append(Line2D([], [], color=color, lw=4, alpha=0.85,
                                  label=f"{name}: 5–95 %"))
            z = rows[f"z_{kind}"].to_numpy(dtype=float)
            valid = np.isfinite(z)
            above = int(np.sum(z[valid] > _Z_CRIT))
            axz.plot(xk, z, ls="none", marker=marker, ms=3.2, color=color, zorder=3,
                     label=f"{name}: z > {_Z_CRIT} in {above}/{int(valid.sum())}")
        sigma = rows["sigma"].to_numpy(dtype=float)
        ax.hlines(sigma, x - 0.4, x + 0.4, color="k", lw=1.0, zorder=4)
        for pace in PACES:
            sel = (rows["pace"] == pace).to_numpy()
            if sel.any():
                ax.plot(x[sel], sigma[sel], ls="none", marker=MARKERS[pace],
                        ms=_MARKER_SIZE[MARKERS[pace]] * 1.25, color="k", mec="white",
                        mew=0.5, zorder=5)
                observed.append(Line2D([], [], ls="none", marker=MARKERS[pace], color="k",
                                       ms=_MARKER_SIZE[MARKERS[pace]] * 1.25,
                                       label=f"observed σ, {pace}"))
        handles = observed + handles
        handles.append(Line2D([], [], ls="none", marker="_", ms=7, mew=1.2, color="0.3",
                              label="white tick: surrogate mean"))
        axz.axhline(_Z_CRIT, color="#b00020", ls="--", lw=0.9,
                    label=f"z = {_Z_CRIT} (one-sided 5 %)")
        axz.axhline(0.0, color="0.6", lw=0.6, zorder=0)
        # group labels and separators
        blend = mtransforms.blended_transform_factory(ax.transData, ax.transAxes)
        for walk in _WALKS:
            sel = np.array([w == walk for w in walks])
            if not sel.any():
                continue
            label = "free walking" if walk == "free" else "metronome-paced walking"
            ax.text(0.5 * (x[sel].min() + x[sel].max()), 1.01, label, transform=blend,
                    ha="center", va="bottom", fontsize=8, fontweight="bold")
        if "free" in walks and "metronome" in walks:
            gap = x[np.array([w == "metronome" for w in walks])].min() - 1.0
            for a in (ax, axz):
                a.axvline(gap, color="0.5", lw=0.8)
        pace_edges = np.flatnonzero((rows["pace"].to_numpy()[1:] != rows["pace"].to_numpy()[:-1])
                                    & (np.diff(x) == 1))
        for i in pace_edges:
            for a in (ax, axz):
                a.axvline(x[i] + 0.5, color="0.85", lw=0.6, zorder=0)
        ax.set_ylabel("Hölder width σ")
        axz.set_ylabel("z = (σ − mean) / SD\nof surrogates")
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0),
                  fontsize=7, **_LEGEND)
        axz.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, **_LEGEND)
        small = n > 24
        axz.set_xticks(x, rows["record"].astype(str), fontsize=6 if small else 7,
                       rotation=90 if small else 45, ha="center" if small else "right",
                       rotation_mode="default" if small else "anchor")
        axz.set_xlim(-0.7, x[-1] + 0.7)
        fig.suptitle("Observed Hölder width vs same-length monofractal surrogates",
                     y=0.96 if synthetic else 0.99)
        fig.tight_layout(rect=(0, 0, 1, _top(synthetic)))
        _stamp(fig, synthetic)
    return fig


# --------------------------------------------------------------------------------------
# Children's database, model fit, DFA cross-check
# --------------------------------------------------------------------------------------
def _scatter_fit(ax, x: np.ndarray, y: np.ndarray, *, color: str, unit: str) -> None:
    ok = np.isfinite(x) & np.isfinite(y)
    x, y = x[ok], y[ok]
    ax.plot(x, y, ls="none", marker="o", ms=4, color=color, alpha=0.8,
            label=f"children (n = {x.size})", zorder=3)
    if x.size >= 2 and np.ptp(x) > 0:
        slope, intercept = np.polyfit(x, y, 1)
        grid = np.linspace(x.min(), x.max(), 2)
        ax.plot(grid, slope * grid + intercept, color="k", lw=1.2, zorder=4,
                label=f"least squares: slope = {slope:+.3f} {unit}, r = {_pearson(x, y):.2f}")


def maturation_figure(table: pd.DataFrame, *, title: str | None = None,
                      synthetic: bool = False):
    """Children's stride series: Hölder h0 and DFA α against age.

    Parameters
    ----------
    table : pandas.DataFrame
        One row per child with columns age_months, h0, alpha (DFA exponent) and,
        optionally, sigma (Gaussian width of the local exponents), drawn as light
        ±σ bars around h0.
    title : str, optional
        Figure title; default names the quantity shown.
    synthetic : bool
        Stamp the figure as made from synthetic data.

    Returns
    -------
    fig : matplotlib Figure
        Two axes: h0 vs age (years) and α vs age, each with its least-squares line; the
        legend gives the slope per year and Pearson's r.
    """
    _check_columns(table, ("age_months", "h0", "alpha"), "maturation_figure")
    age = table["age_months"].to_numpy(dtype=float) / 12.0
    h0 = table["h0"].to_numpy(dtype=float)
    alpha = table["alpha"].to_numpy(dtype=float)
    with plt.rc_context(STYLE):
        fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(8.5, 3.8))
        if "sigma" in table.columns:
            sd = table["sigma"].to_numpy(dtype=float)
            ok = np.isfinite(age) & np.isfinite(h0) & np.isfinite(sd)
            ax0.errorbar(age[ok], h0[ok], yerr=sd[ok], ls="none", color="0.75", lw=0.7,
                         zorder=1, label="±σ of local exponents")
        _scatter_fit(ax0, age, h0, color="#1b6ca8", unit="/ yr")
        _scatter_fit(ax1, age, alpha, color="#c0392b", unit="/ yr")
        ax0.axhline(0.0, color="0.6", lw=0.6, ls=":", zorder=0)
        ax1.axhline(1.0, color="0.6", lw=0.6, ls=":", zorder=0)
        ax0.set_ylabel("Hölder h0 (Gaussian mean of h)")
        ax1.set_ylabel("DFA α")
        ax0.set_title("Local Hölder exponent h0")
        ax1.set_title("DFA exponent α (dotted: α = 1, 1/f noise)")
        for ax in (ax0, ax1):
            ax.set_xlabel("age (years)")
            ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), frameon=False,
                      fontsize=7)
        fig.suptitle(title or "Gait maturation: fractal exponents of children's stride "
                     "series vs age", y=0.96 if synthetic else 0.99)
        fig.tight_layout(rect=(0, 0, 1, _top(synthetic)))
        _stamp(fig, synthetic)
    return fig


def _condition_order(conditions: list[str]) -> list[str]:
    """Known "<pace>-<walk>" conditions in paper order, others after, in given order."""
    def key(item: tuple[int, str]) -> tuple[int, int, int]:
        i, cond = item
        pace, _, walk = cond.partition("-")
        if pace in PACES and walk in _WALKS:
            return (0, _WALKS.index(walk) * len(PACES) + PACES.index(pace), i)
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
    with plt.rc_context(STYLE):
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
        fig.legend(handles, labels, loc="lower center", bbox_to_anchor=(0.5, 0.0), ncols=3,
                   frameon=False)
        fig.suptitle(title or "Model fit: observed vs simulated statistics per condition",
                     y=0.965 if synthetic else 0.99)
        # the figure legend is not part of tight_layout: keep a strip free for it
        legend_h = 0.3 / fig.get_figheight()
        fig.tight_layout(rect=(0, legend_h, 1, _top(synthetic)))
        _stamp(fig, synthetic)
    return fig


def dfa_holder_figure(table: pd.DataFrame, *, synthetic: bool = False):
    """Hölder h0 against DFA α − 1 per record, the two estimates of the same exponent.

    Parameters
    ----------
    table : pandas.DataFrame
        One row per record with columns h0, alpha, pace ("slow", "normal", "fast") and
        metronome (bool).
    synthetic : bool
        Stamp the figure as made from synthetic data.

    Returns
    -------
    fig : matplotlib Figure
        One square axes: markers by pace (the paper's), filled for free walking and
        open for metronome walking, the identity line, and Pearson's r, the number of
        records and the mean difference h0 − (α − 1) in the title.
    """
    _check_columns(table, ("h0", "alpha", "pace", "metronome"), "dfa_holder_figure")
    unknown = sorted(set(table["pace"]) - set(PACES))
    if unknown:
        raise ValueError(f"dfa_holder_figure: unknown paces {unknown}; use {PACES}.")
    x = table["alpha"].to_numpy(dtype=float) - 1.0
    y = table["h0"].to_numpy(dtype=float)
    walks = np.array([_walk(m) for m in table["metronome"]])
    ok = np.isfinite(x) & np.isfinite(y)
    r = _pearson(x, y)
    diff = y[ok] - x[ok]
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(6.2, 4.6))
        for walk in _WALKS:
            for pace in PACES:
                sel = ok & (walks == walk) & (table["pace"] == pace).to_numpy()
                if not sel.any():
                    continue
                m = MARKERS[pace]
                ax.plot(x[sel], y[sel], ls="none", marker=m, ms=_MARKER_SIZE[m] * 1.1,
                        color=COLORS[pace], mew=1.0,
                        mfc=COLORS[pace] if walk == "free" else "white",
                        alpha=0.9, label=f"{pace}, {walk}", zorder=3)
        both = np.concatenate([x[ok], y[ok]])
        lo, hi = float(both.min()), float(both.max())
        pad = 0.08 * max(hi - lo, 0.1)
        lims = (lo - pad, hi + pad)
        ax.plot(lims, lims, color="0.4", lw=0.9, ls="--", zorder=1, label="h0 = α − 1")
        ax.set_xlim(lims)
        ax.set_ylim(lims)
        ax.set_aspect("equal")
        ax.set_xlabel("DFA α − 1")
        ax.set_ylabel("Hölder h0 (Gaussian mean of h)")
        spread = f" ± {diff.std(ddof=1):.3f}" if diff.size > 1 else ""
        ax.set_title(f"Hölder h0 vs DFA α − 1: Pearson r = {r:.3f} (n = {int(ok.sum())})\n"
                     f"mean h0 − (α − 1) = {diff.mean():+.3f}{spread} (SD)")
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), **_LEGEND)
        fig.tight_layout(rect=(0, 0, 1, _top(synthetic)))
        _stamp(fig, synthetic)
    return fig


def subject_A_figure(table: pd.DataFrame, *, synthetic: bool = False):
    """Per-subject fitted forcing amplitude A, free against metronome walking, per pace.

    ``table`` has columns subject, pace, metronome, A, A_low, A_high and optionally
    A_true (synthetic cohort). Each subject is a line from its free to its metronome A;
    the paper's claim is that the metronome raises A.
    """
    _check_columns(table, ("subject", "pace", "metronome", "A"), "table")
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(6.5, 4.2))
        for i, pace in enumerate(PACES):
            sub = table[table.pace == pace]
            wide = sub.pivot_table(index="subject", columns="metronome", values="A")
            for k, (_, row) in enumerate(wide.iterrows()):
                x = i + np.array([-0.18, 0.18]) + 0.012 * (k - len(wide) / 2)
                ax.plot(x, [row.get(False, np.nan), row.get(True, np.nan)], "-",
                        color=COLORS[pace], alpha=0.5, lw=0.8,
                        marker=MARKERS[pace], ms=5)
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
        if "A_true" in table:
            ax.legend(loc="lower right", framealpha=0.85)
        fig.tight_layout(rect=(0, 0, 1, _top(synthetic)))
        _stamp(fig, synthetic)
    return fig
