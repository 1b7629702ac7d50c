"""The inference engine's parameters per condition and its posterior draws in pairs
(docs/method.md §4.3)."""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import matplotlib.ticker as mticker
import numpy as np
import pandas as pd

from gaitfractal.figures._style import STYLE, _check_columns, _stamp, _top

__all__ = ["PAIRS", "engine_figure", "engine_pairs_figure", "shared_fit_figure"]

#: The panels: the parameters the statistics identify, and what each is.
ENGINE_LABELS = {"A": "driver amplitude A", "gamma": "frequency scale γ (Hz)",
                 "r0/C": "r0 / C (identified; r0 and C alone are not)",
                 "r0": "correlation range r0 (nodes)", "C": "walker step C (nodes)"}


def engine_figure(params: pd.DataFrame, panels: Sequence[str] = ("A", "gamma", "r0/C"), *,
                  title: str | None = None, synthetic: bool = False):
    """Posterior medians and intervals per condition, one panel per parameter (log scale).

    Parameters
    ----------
    params : DataFrame
        The engine's parameters table: condition, param, median, low, high, prior_only,
        predictive_p and, optionally, truth.
    panels : sequence of str
    title : str, optional
    synthetic : bool
        Stamp the figure as made from synthetic data.

    A parameter whose posterior is about its prior is drawn hollow; a condition whose
    predictive p-value is below 0.05 is labelled "does not fit".

    Examples
    --------
    >>> t = pd.DataFrame({"condition": ["a", "a", "b", "b"], "param": ["A", "gamma"] * 2,
    ...                   "median": [2.0, 0.02, 4.0, 0.03], "low": [1.0, 0.01, 3.0, 0.02],
    ...                   "high": [3.0, 0.03, 6.0, 0.04], "prior_only": [False, False, True, False],
    ...                   "predictive_p": [0.5, 0.5, 0.01, 0.01]})
    >>> len(engine_figure(t, ("A", "gamma")).axes)
    2
    """
    _check_columns(params, ("condition", "param", "median", "low", "high", "prior_only",
                            "predictive_p"), "engine_figure")
    conds = list(dict.fromkeys(params["condition"]))
    x = np.arange(len(conds), dtype=float)
    fit_p = params.groupby("condition", sort=False)["predictive_p"].first()
    labels = [c if fit_p[c] >= 0.05 else f"{c}\n(does not fit, p = {fit_p[c]:.2g})"
              for c in conds]
    with plt.style.context(STYLE):
        fig, axes = plt.subplots(1, len(panels), figsize=(3.6 * len(panels) + 0.6, 3.8),
                                 squeeze=False)
        for ax, p in zip(axes.ravel(), panels, strict=True):
            rows = params[params["param"] == p].set_index("condition").reindex(conds)
            est = rows["median"].to_numpy(float)
            lo, hi = rows["low"].to_numpy(float), rows["high"].to_numpy(float)
            prior = rows["prior_only"].fillna(False).to_numpy(bool)
            ax.errorbar(x, est, yerr=[est - lo, hi - est], ls="none", marker="none",
                        color="#1b6ca8", capsize=4, lw=1.2)
            ax.plot(x[~prior], est[~prior], ls="none", marker="o", ms=6, color="#1b6ca8",
                    label="posterior median, 95 % interval")
            if prior.any():
                ax.plot(x[prior], est[prior], ls="none", marker="o", ms=6, mfc="none",
                        mec="#1b6ca8", label="posterior = prior")
            if "truth" in rows.columns and rows["truth"].notna().any():
                ax.plot(x, rows["truth"].to_numpy(float), ls="none", marker="x", ms=7,
                        color="#c0392b", label="truth")
            ax.set_yscale("log")
            _log_ticks(ax.yaxis, *ax.get_ylim())
            ax.set_xticks(x, labels, fontsize=7, rotation=30 if len(conds) > 3 else 0)
            ax.set_xlim(-0.6, len(conds) - 0.4)
            ax.set_title(ENGINE_LABELS.get(p, p), fontsize=9)
        axes.ravel()[0].legend(fontsize=7, loc="best")
        fig.suptitle(title or "Engine fit: the model's parameters per condition (posterior)",
                     fontsize=10, y=0.96 if synthetic else 0.99)
        fig.tight_layout(rect=(0, 0, 1, _top(synthetic) - 0.03))
        _stamp(fig, synthetic)
    return fig


def _log_ticks(axis, lo: float, hi: float) -> None:
    """Labelled ticks on a log axis from ``lo`` to ``hi``: powers of ten over a wide range,
    1-2-5 over a few decades, 1-2-3-5 under about one (where no power of ten may fall
    inside and the axis would carry no number at all)."""
    decades = np.log10(hi / lo) if lo > 0 and hi > lo else 1.0
    subs = (1.0,) if decades > 3 else (1.0, 2.0, 5.0) if decades > 1.2 else (1.0, 2.0, 3.0, 5.0)
    axis.set_major_locator(mticker.LogLocator(subs=subs))
    axis.set_major_formatter(mticker.FormatStrFormatter("%g"))
    axis.set_minor_formatter(mticker.NullFormatter())


#: The pairs of the pair figure: the parameters the statistics identify.
PAIRS = (("A", "gamma"), ("A", "r0/C"), ("gamma", "r0/C"))


def engine_pairs_figure(draws: pd.DataFrame, *, pairs: Sequence[tuple[str, str]] = PAIRS,
                        title: str | None = None, synthetic: bool = False):
    """Posterior draws per condition (rows) for pairs of parameters (columns), log axes.

    Parameters
    ----------
    draws : DataFrame
        :func:`~gaitfractal.fit.posterior_draws`: condition and one column per parameter.
    pairs : sequence of (str, str)
    title : str, optional
    synthetic : bool

    Examples
    --------
    >>> rng = np.random.default_rng(0)
    >>> d = pd.DataFrame({"condition": ["a"] * 50 + ["b"] * 50,
    ...                   "A": rng.lognormal(0, 1, 100), "gamma": rng.lognormal(-4, 0.3, 100),
    ...                   "r0/C": rng.lognormal(0, 0.5, 100)})
    >>> len(engine_pairs_figure(d).axes)
    6
    """
    _check_columns(draws, ("condition", *{p for pair in pairs for p in pair}),
                   "engine_pairs_figure")
    conds = list(dict.fromkeys(draws["condition"]))
    with plt.style.context(STYLE):
        fig, axes = plt.subplots(len(conds), len(pairs), squeeze=False,
                                 figsize=(3.0 * len(pairs) + 0.6, 2.4 * len(conds) + 0.6))
        for row, cond in zip(axes, conds, strict=True):
            sub = draws[draws["condition"] == cond]
            for ax, (px, py) in zip(row, pairs, strict=True):
                ax.plot(sub[px], sub[py], ls="none", marker=".", ms=2, alpha=0.3,
                        color="#1b6ca8", rasterized=True)
                ax.set_xscale("log")
                ax.set_yscale("log")
                for axis in (ax.xaxis, ax.yaxis):  # 1-2-5 ticks: a range under a decade
                    axis.set_major_locator(mticker.LogLocator(subs=(1.0, 2.0, 5.0)))
                    axis.set_major_formatter(mticker.FormatStrFormatter("%g"))
                    axis.set_minor_formatter(mticker.NullFormatter())
                ax.set_xlabel(px, fontsize=8)
                ax.set_ylabel(py, fontsize=8)
                ax.tick_params(labelsize=7)
            row[0].set_title(cond, fontsize=8, loc="left")
        fig.suptitle(title or "Engine fit: posterior draws per condition (log axes)",
                     fontsize=10, y=0.995 if not synthetic else 0.985)
        fig.tight_layout(rect=(0, 0, 1, _top(synthetic) - 0.02))
        _stamp(fig, synthetic)
    return fig


def shared_fit_figure(params: pd.DataFrame, draws: pd.DataFrame, *,
                      title: str | None = None, synthetic: bool = False):
    """The shared fit: A per condition with its interval, then the posterior of each
    shared quantity the statistics identify (gamma, r0n / C, B) as a histogram of draws,
    with the median, the interval and (synthetic cohort) the truth.

    Parameters
    ----------
    params : DataFrame
        The shared fit's table (:func:`~gaitfractal.fit.shared_tables`): param,
        condition, median, low, high, predictive_p, optionally truth.
    draws : DataFrame
        Its posterior draws (columns gamma, r0n/C, B, ...).

    Examples
    --------
    >>> t = pd.DataFrame({"param": ["gamma", "r0n/C", "B", "A", "A"],
    ...                   "condition": ["", "", "", "a", "b"], "median": [0.02, 1, 50, 2, 4],
    ...                   "low": [0.01, 0.5, 10, 1, 3], "high": [0.03, 2, 90, 3, 6],
    ...                   "predictive_p": [np.nan] * 3 + [0.5, 0.2]})
    >>> d = pd.DataFrame({"gamma": [0.02, 0.021], "r0n/C": [1.0, 1.1], "B": [40.0, 60.0]})
    >>> len(shared_fit_figure(t, d).axes)
    4
    """
    _check_columns(params, ("param", "condition", "median", "low", "high", "predictive_p"),
                   "shared_fit_figure")
    A = params[params["param"] == "A"]
    shared = [("gamma", "frequency scale γ (Hz)", True), ("r0n/C", "r0n / C (identified)", True),
              ("B", "pace law B (r0 = r0n [1 + B (f0 - f0n)²])", False)]
    with plt.style.context(STYLE):
        fig, axes = plt.subplots(1, 4, figsize=(14.0, 3.8), width_ratios=(1.6, 1, 1, 1))
        ax = axes[0]
        x = np.arange(len(A), dtype=float)
        # an interval that runs to an end of the prior's box is only a bound there: open
        # marker, dashed bar
        edge = (A["prior_edge"].fillna(False).to_numpy(bool) if "prior_edge" in A.columns
                else np.zeros(len(A), bool))
        for sel, style in ((~edge, {"mfc": "#1b6ca8"}),
                           (edge, {"mfc": "white", "label": "interval reaches the prior's "
                                                           "end (a bound)"})):
            if sel.any():
                a = A[sel]
                bars = ax.errorbar(x[sel], a["median"], yerr=[a["median"] - a["low"],
                                                               a["high"] - a["median"]],
                                   ls="none", marker="o", color="#1b6ca8", capsize=3,
                                   **style)
                if sel is edge:
                    bars[2][0].set_linestyle("--")
        if "truth" in A.columns and A["truth"].notna().any():
            ax.plot(x, A["truth"], "x", color="0.2", ms=7, label="truth (synthetic)")
        if edge.any() or ("truth" in A.columns and A["truth"].notna().any()):
            ax.legend(fontsize=7)
        labels = [c if not (p < 0.05) else f"{c}\n(does not fit, p = {p:.2g})"
                  for c, p in zip(A["condition"], A["predictive_p"], strict=True)]
        ax.set_xticks(x, labels, rotation=30, ha="right", fontsize=7)
        ax.set_yscale("log")
        ax.yaxis.set_major_formatter(mticker.FormatStrFormatter("%g"))
        ax.set_ylabel("driver amplitude A (per condition)")
        rows = params.set_index("param")
        for ax, (name, label, log) in zip(axes[1:], shared, strict=True):
            v = draws[name].to_numpy(float)
            # a log axis only where the draws span more than a factor of 3
            log = bool(log and v.min() > 0 and v.max() / v.min() > 3)
            bins = (np.geomspace(v.min(), v.max(), 40) if log
                    else np.linspace(v.min(), v.max(), 40))
            ax.hist(v, bins=bins, color="#9ecae1", edgecolor="none")
            r = rows.loc[name]
            ax.axvline(r["median"], color="#1b6ca8", lw=1.5)
            for q in (r["low"], r["high"]):
                ax.axvline(q, color="#1b6ca8", lw=0.8, ls="--")
            if "truth" in rows.columns and np.isfinite(r.get("truth", np.nan)):
                ax.axvline(r["truth"], color="0.2", lw=1.2, ls=":", label="truth")
                ax.legend(fontsize=7)
            if log:
                ax.set_xscale("log")
                ax.xaxis.set_major_formatter(mticker.FormatStrFormatter("%g"))
                ax.xaxis.set_minor_formatter(mticker.NullFormatter())
            ax.xaxis.set_major_locator(mticker.MaxNLocator(5) if not log
                                       else mticker.LogLocator(subs=(1.0, 2.0, 5.0)))
            ax.set_xlabel(label)
            ax.set_yticks([])
        fig.suptitle(title or "Shared fit: gamma, r0n, B, C common to every condition, A per "
                     "condition (median, 95 % interval)", fontsize=11,
                     y=0.94 if synthetic else 0.99)
        fig.tight_layout(rect=(0, 0, 1, _top(synthetic) - 0.05))
        _stamp(fig, synthetic)
    return fig
