"""One series in, the pipeline's statistics out: the single entry point of the estimators.

:func:`process` is the one path of every series, a real record or a simulated one, from
its raw intervals to its statistics: observed and cleaned as the database's records are
(:func:`~gaitfractal.data.cleaning.clean_series`), then analysed by :func:`summarise` with
one :class:`~gaitfractal.settings.AnalysisSettings` (docs/method.md §1, §2). Surrogates,
already of a processed series, go through :func:`summarise` alone;
:func:`surrogate_summary` adds the width test against monofractal surrogates of the same
length (docs/method.md §5).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gaitfractal._validation import as_series
from gaitfractal.data.cleaning import clean_series
from gaitfractal.estimators.dfa import dfa_alpha
from gaitfractal.estimators.histograms import gaussian_fit
from gaitfractal.estimators.holder import HolderResult, local_holder_exponents
from gaitfractal.estimators.stats import empirical_test
from gaitfractal.estimators.surrogates import surrogate_widths
from gaitfractal.settings import AnalysisSettings, CleaningSettings, SurrogateSettings

__all__ = ["STATISTICS", "Processed", "process", "summarise", "surrogate_summary"]

#: The statistics of one series, as returned by :func:`summarise`.
STATISTICS = ("n_strides", "mean_s", "cv", "h0", "sigma", "h_mean", "h_sd", "n_h", "hbar",
              "alpha")


def summarise(x: ArrayLike, settings: AnalysisSettings, *,
              dfa: bool = True) -> tuple[HolderResult, dict[str, float]]:
    """Local Hölder exponents of a stride series and its summary statistics.

    Parameters
    ----------
    x : array_like, shape (N,)
        Stride intervals (s): finite, with a positive mean.
    settings : AnalysisSettings
        Estimator settings; scale limits are taken relative to N.
    dfa : bool
        Also compute the DFA exponent (``alpha``; NaN when False).

    Returns
    -------
    result : HolderResult
        The exponents and the mean-field fit.
    summary : dict
        :data:`STATISTICS`: n_strides, mean_s, cv (SD with ddof=1 over the mean), h0 and
        sigma (Gaussian fit of the histogram), h_mean and h_sd (sample mean and SD of the
        exponents), n_h, hbar, alpha.

    Examples
    --------
    >>> x = 1.0 + 0.02 * np.random.default_rng(0).standard_normal(2000)
    >>> _, s = summarise(x, AnalysisSettings())
    >>> bool(-0.65 < s["h0"] < -0.35)  # white noise: h0 near -0.5
    True
    """
    x = as_series(x)
    mean = float(x.mean()) if x.size else float("nan")
    if not mean > 0:
        raise ValueError(f"x must have a positive mean (stride intervals), got {mean}.")
    result = local_holder_exponents(x, **settings.holder_kwargs(x.size))
    fit = gaussian_fit(result.h, bin_width=settings.bin_width)
    alpha = dfa_alpha(x, **settings.dfa_kwargs(x.size)) if dfa else float("nan")
    summary = {"n_strides": int(x.size), "mean_s": mean,
               "cv": float(x.std(ddof=1) / x.mean()), "h0": fit.h0, "sigma": fit.sigma,
               "h_mean": fit.mean, "h_sd": fit.sd, "n_h": int(fit.n), "hbar": result.hbar,
               "alpha": float(alpha)}
    return result, summary


@dataclass(frozen=True)
class Processed:
    """A series after :func:`process`: what was kept, its exponents and statistics."""

    kept: NDArray[np.float64]
    reasons: NDArray[np.str_]
    result: HolderResult
    summary: dict[str, float]


def process(interval_s: ArrayLike, cleaning: CleaningSettings, analysis: AnalysisSettings, *,
            time_s: ArrayLike | None = None, simulated: bool = False,
            dfa: bool = True) -> Processed:
    """A raw stride series to its statistics, as the pipeline treats every series.

    Parameters
    ----------
    interval_s : array_like, shape (n,)
        Raw stride intervals (s): a record as read, or a model series as simulated.
    cleaning : CleaningSettings
        The database's recorder rate and cleaning rule.
    analysis : AnalysisSettings
        Estimator settings.
    time_s : array_like, optional
        Heel-strike times of a real record (default: cumulative intervals).
    simulated : bool
        A model series: quantised at ``cleaning.recorder_hz`` before cleaning.
    dfa : bool
        Also compute the DFA exponent.

    Returns
    -------
    Processed
        ``summary`` holds :data:`STATISTICS` of the kept strides plus ``n_raw``.

    Examples
    --------
    >>> x = 1.0 + 0.02 * np.random.default_rng(1).standard_normal(1500)
    >>> out = process(x, CleaningSettings(recorder_hz=300), AnalysisSettings(), simulated=True,
    ...               dfa=False)
    >>> out.summary["n_raw"], out.summary["n_strides"] < 1500
    (1500, True)
    """
    kept, reasons = clean_series(interval_s, cleaning, time_s=time_s, simulated=simulated)
    result, summary = summarise(kept, analysis, dfa=dfa)
    return Processed(kept, reasons, result, {**summary, "n_raw": int(reasons.size)})


def surrogate_summary(x: ArrayLike, *, h0: float, sigma: float, rng: np.random.Generator,
                      surrogates: SurrogateSettings,
                      settings: AnalysisSettings) -> dict[str, float]:
    """The observed width against same-length monofractal surrogates, as one table row.

    Parameters
    ----------
    x : array_like, shape (N,)
        The series (as analysed by :func:`summarise`).
    h0, sigma : float
        Its Gaussian-fit h0 (sets the fGn surrogates' Hurst exponent) and width.
    rng : numpy.random.Generator
        Source of the surrogates.
    surrogates : SurrogateSettings
        Number and kinds of surrogates.
    settings : AnalysisSettings
        The estimator settings of the series.

    Returns
    -------
    dict
        ``fgn_hurst`` and ``h0_fgn_sd`` (the spread of h0 over fGn surrogates: the
        estimator noise of one series) when "fgn" is among the kinds; for each kind k,
        ``sigma_<k>_mean``, ``_sd``, ``_q05``, ``_q95``, ``z_<k>`` and ``p_<k>``
        (:func:`~gaitfractal.estimators.surrogates.empirical_test`).
    """
    null = surrogate_widths(x, h0=h0, n_surrogates=surrogates.n, rng=rng,
                            kinds=surrogates.kinds, settings=settings)
    row: dict[str, float] = {}
    if "fgn_hurst" in null:
        row["fgn_hurst"] = float(null["fgn_hurst"])
    if "fgn_h0" in null:
        row["h0_fgn_sd"] = float(np.std(null["fgn_h0"], ddof=1))
    for kind in surrogates.kinds:
        widths = null[kind]
        z, pval = empirical_test(sigma, widths)
        row.update({f"sigma_{kind}_mean": widths.mean(), f"sigma_{kind}_sd": widths.std(ddof=1),
                    f"sigma_{kind}_q05": np.quantile(widths, 0.05),
                    f"sigma_{kind}_q95": np.quantile(widths, 0.95), f"z_{kind}": z,
                    f"p_{kind}": pval})
    return row
