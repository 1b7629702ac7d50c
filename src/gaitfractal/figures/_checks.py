"""The pipeline's check figures: QC of the records, the width test against surrogates,
DFA against Hölder h0, exponents against a covariate (the children's age), the largest
Lyapunov exponent of the model's oscillator, and the estimator on exact fGn of known H.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import matplotlib.transforms as mtransforms
import numpy as np
import pandas as pd
from matplotlib.lines import Line2D

from gaitfractal.conditions import PACES, WALKS, pace_rank, walk_name
from gaitfractal.estimators.cohort import covariate_trends
from gaitfractal.figures._style import (
    _LEGEND,
    _MARKER_SIZE,
    COLORS,
    MARKERS,
    STYLE,
    _check_columns,
    _pearson,
    _stamp,
    _top,
)

__all__ = ["dfa_holder_figure", "estimator_fgn_figure", "lyapunov_figure",
           "maturation_figure", "qc_figure", "surrogate_width_figure"]

#: Surrogate kinds of :func:`surrogate_width_figure`: legend text and colour.
_SURROGATES = {
    "fgn": ("fGn, H = h0 + 1", "#7b3294"),
    "phase": ("phase-randomised", "#e08214"),
    "shuffle": ("shuffled", "#7f7f7f"),
}


#: One-sided 5 % critical value of the standard normal.
_Z_CRIT = 1.645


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
    with plt.style.context(STYLE):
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


def _order_records(table: pd.DataFrame) -> pd.DataFrame:
    """Free walking first, then metronome; slow, normal, fast within each; otherwise the
    table's own order (the records table's: subjects in numeric order)."""
    key = table.assign(
        _walk=[int(bool(m)) for m in table["metronome"]],
        _pace=[pace_rank(p) for p in table["pace"]],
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
    walks = [walk_name(m) for m in rows["metronome"]]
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
    with plt.style.context(STYLE):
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
        for walk in WALKS:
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


def _scatter_trend(ax, x: np.ndarray, y: np.ndarray, trend, *, color: str,
                   unit: str) -> None:
    """Points and the least-squares line of ``trend`` (a row of covariate_trends)."""
    ok = np.isfinite(x) & np.isfinite(y)
    x, y = x[ok], y[ok]
    ax.plot(x, y, ls="none", marker="o", ms=4, color=color, alpha=0.8,
            label=f"children (n = {x.size})", zorder=3)
    if x.size >= 2 and np.ptp(x) > 0:
        slope, intercept = float(trend.slope_per_year), float(trend.intercept)
        grid = np.linspace(x.min(), x.max(), 2)
        ax.plot(grid, slope * grid + intercept, color="k", lw=1.2, zorder=4,
                label=f"least squares: slope = {slope:+.3f} {unit}, "
                      f"r = {float(trend.pearson_r):.2f}")


def maturation_figure(table: pd.DataFrame, trends: pd.DataFrame | None = None, *,
                      title: str | None = None, synthetic: bool = False):
    """Children's stride series: Hölder h0 and DFA α against age.

    Parameters
    ----------
    table : pandas.DataFrame
        One row per child with columns age_months, h0, alpha (DFA exponent) and,
        optionally, sigma (Gaussian width of the local exponents), drawn as light
        ±σ bars around h0.
    trends : pandas.DataFrame, optional
        :func:`~gaitfractal.estimators.covariate_trends` of the table against age in
        years (statistic, slope_per_year, intercept, pearson_r); computed when None.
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
    if trends is None:
        trends = covariate_trends(table, "age_months", ("h0", "alpha"), scale=12.0,
                                  unit="year")
    trend = trends.set_index("statistic")
    with plt.style.context(STYLE):
        fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(8.5, 3.8))
        if "sigma" in table.columns:
            sd = table["sigma"].to_numpy(dtype=float)
            ok = np.isfinite(age) & np.isfinite(h0) & np.isfinite(sd)
            ax0.errorbar(age[ok], h0[ok], yerr=sd[ok], ls="none", color="0.75", lw=0.7,
                         zorder=1, label="±σ of local exponents")
        _scatter_trend(ax0, age, h0, trend.loc["h0"], color="#1b6ca8", unit="/ yr")
        _scatter_trend(ax1, age, alpha, trend.loc["alpha"], color="#c0392b", unit="/ yr")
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
    walks = np.array([walk_name(m) for m in table["metronome"]])
    ok = np.isfinite(x) & np.isfinite(y)
    r = _pearson(x, y)
    diff = y[ok] - x[ok]
    with plt.style.context(STYLE):
        fig, ax = plt.subplots(figsize=(6.2, 4.6))
        for walk in WALKS:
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



#: Line styles of the mu values of :func:`lyapunov_figure`, in increasing mu.
_MU_STYLES = ("-", "--", ":", "-.")


def lyapunov_figure(table: pd.DataFrame):
    """The largest Lyapunov exponent of the forced oscillator against A.

    Parameters
    ----------
    table : pandas.DataFrame
        The grid of :func:`gaitfractal.model.lyapunov_grid`: columns pace,
        forcing, A, mu, paper, lambda_mean, lambda_low, lambda_high, resolution.

    Returns
    -------
    fig : matplotlib Figure
        Rows: deterministic and stochastic forcing; columns: paces. One line per mu (line
        style), in the pace's colour, error bars the interval of the mean; the zero line,
        the band counted as zero (grey) and the paper's settings (the pace's marker,
        filled free, open metronome). Symmetric-log y axis.
    """
    cols = ("pace", "forcing", "A", "mu", "paper", "lambda_mean", "lambda_low",
            "lambda_high", "resolution")
    _check_columns(table, cols, "lyapunov_figure")
    paces = [p for p in PACES if p in set(table["pace"])]
    forcings = [f for f in ("deterministic", "stochastic") if f in set(table["forcing"])]
    mus = sorted(set(table["mu"]))
    if len(mus) > len(_MU_STYLES):
        raise ValueError(f"lyapunov_figure draws at most {len(_MU_STYLES)} mu values, got "
                         f"{len(mus)}")
    table = table.assign(paper=table["paper"].fillna("").astype(str))  # "" reads as NaN
    res = float(table["resolution"].iloc[0])
    low = float(table["lambda_low"].min())
    with plt.style.context(STYLE):
        fig, axes = plt.subplots(len(forcings), len(paces), sharex=True, sharey=True,
                                 figsize=(3.0 * len(paces) + 1.0, 2.9 * len(forcings)),
                                 squeeze=False)
        for i, forcing in enumerate(forcings):
            for j, pace in enumerate(paces):
                ax = axes[i, j]
                ax.axhspan(-res, res, color="0.88", zorder=0, lw=0)
                ax.axhline(0.0, color="k", lw=0.8, zorder=1)
                cell = table[(table["forcing"] == forcing) & (table["pace"] == pace)]
                for mu, ls in zip(mus, _MU_STYLES, strict=False):
                    d = cell[cell["mu"] == mu].sort_values("A")
                    y = d["lambda_mean"].to_numpy()
                    err = np.vstack([y - d["lambda_low"].to_numpy(),
                                     d["lambda_high"].to_numpy() - y])
                    ax.errorbar(d["A"], y, yerr=err, color=COLORS[pace], ls=ls, lw=1.2,
                                marker=".", ms=3, capsize=2, elinewidth=0.8,
                                label=f"mu = {mu:g}", zorder=2)
                    for row in d[d["paper"] != ""].itertuples():
                        m = MARKERS[pace]
                        free = row.paper.endswith("free")
                        ax.plot(row.A, row.lambda_mean, ls="none", marker=m,
                                ms=_MARKER_SIZE[m] * 1.6, color=COLORS[pace], mec="k",
                                mew=0.8, mfc=COLORS[pace] if free else "white", zorder=4,
                                label="paper, free" if free else "paper, metronome")
                ax.set_xscale("log", base=2)
                ticks = sorted(set(table["A"]) - {0.0})
                ax.set_xticks(ticks, [f"{a:g}" for a in ticks], fontsize=7)
                ax.minorticks_off()
                ax.set_yscale("symlog", linthresh=0.01, linscale=1.0)
                ax.set_ylim(min(1.3 * low, -0.02), 0.02)
                if i == 0:
                    ax.set_title(f"{pace} (f0 = {cell['f0'].iloc[0]:.3f} Hz)"
                                 if "f0" in cell and len(cell) else pace)
                if i == len(forcings) - 1:
                    ax.set_xlabel("driver amplitude A")
                if j == 0:
                    what = "f_j = f0" if forcing == "deterministic" else "stochastic f_j"
                    ax.set_ylabel(f"{forcing} ({what})\nlargest exponent λ (1/s)")
        handles, labels = axes[0, 0].get_legend_handles_labels()
        uniq = dict(zip(labels, handles, strict=False))
        for mu, ls in zip(mus, _MU_STYLES, strict=False):  # styles, not colours
            uniq[f"mu = {mu:g}"] = Line2D([], [], color="0.3", ls=ls, lw=1.2)
        uniq[f"|λ| < {res:g} (zero)"] = plt.Rectangle((0, 0), 1, 1, color="0.88")
        fig.legend(uniq.values(), uniq.keys(), loc="lower center", ncols=len(uniq),
                   bbox_to_anchor=(0.5, 0.0), **_LEGEND)
        fig.suptitle("Largest Lyapunov exponent of the forced Van der Pol oscillator "
                     "(mean and 95 % interval)")
        fig.tight_layout(rect=(0, 0.07, 1, 1))
    return fig


def estimator_fgn_figure(table: pd.DataFrame):
    """Bias of h0, width sigma and bias of DFA alpha on exact fGn, against H.

    Parameters
    ----------
    table : pandas.DataFrame
        The table of :func:`gaitfractal.estimators.fgn_check`: one row per
        (H, N) with columns H, N, n_series, h0_bias, h0_bias_se, sigma_mean, sigma_sd,
        alpha_bias and alpha_bias_se.

    Returns
    -------
    fig : matplotlib Figure
        Three panels against H, one line per length N (offset slightly in H so the bars
        do not overlap): mean h0 - (H - 1) with its standard error, the mean width sigma
        with its SD over series (the spread of one series' width), and mean alpha - H
        with its standard error; zero bias is a dashed line.
    """
    _check_columns(table, ("H", "N", "n_series", "h0_bias", "h0_bias_se", "sigma_mean",
                           "sigma_sd", "alpha_bias", "alpha_bias_se"), "estimator_fgn_figure")
    lengths = sorted(int(n) for n in table["N"].unique())
    hs = np.sort(table["H"].unique())
    step = float(np.diff(hs).min()) if hs.size > 1 else 0.1
    offsets = (np.arange(len(lengths)) - (len(lengths) - 1) / 2) * 0.12 * step
    cmap = plt.get_cmap("viridis")
    panels = (("h0_bias", "h0_bias_se", "mean h0 − (H − 1)  (± SE)", True),
              ("sigma_mean", "sigma_sd", "Hölder width σ  (mean ± SD)", False),
              ("alpha_bias", "alpha_bias_se", "DFA: mean α − H  (± SE)", True))
    with plt.style.context(STYLE):
        fig, axes = plt.subplots(1, 3, figsize=(11.0, 3.9))
        for ax, (col, err, label, zero) in zip(axes, panels, strict=True):
            for i, n in enumerate(lengths):
                rows = table[table["N"] == n].sort_values("H")
                color = cmap(0.85 * i / max(len(lengths) - 1, 1))
                ax.errorbar(rows["H"] + offsets[i], rows[col], yerr=rows[err], marker="o",
                            ms=4, lw=1.2, capsize=2.5, color=color, label=f"N = {n}")
            if zero:
                ax.axhline(0.0, color="0.4", lw=0.9, ls="--", zorder=1)
            ax.set_xlabel("Hurst exponent H of the fGn")
            ax.set_ylabel(label)
            ax.set_xticks(hs)
        axes[0].legend(loc="best", **_LEGEND)
        n_series = table["n_series"]
        per = (f"{int(n_series.iloc[0])}" if n_series.nunique() == 1
               else f"{int(n_series.min())}-{int(n_series.max())}")
        fig.suptitle(f"The estimators on exact fGn of known H ({per} series per point)")
        fig.tight_layout()
    return fig
