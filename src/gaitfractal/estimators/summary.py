"""One series in, the pipeline's statistics out: the single entry point of the estimators.

Real records, simulated series and surrogates all go through :func:`summarise`, with one
:class:`~gaitfractal.settings.AnalysisSettings`, so that they are analysed the same way
(docs/method.md §2). :func:`surrogate_summary` adds the width test against monofractal
surrogates of the same length (docs/method.md §5).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from gaitfractal._validation import as_series
from gaitfractal.estimators.dfa import dfa_alpha
from gaitfractal.estimators.histogram import gaussian_fit
from gaitfractal.estimators.holder import HolderResult, local_holder_exponents
from gaitfractal.estimators.surrogates import empirical_test, surrogate_widths
from gaitfractal.settings import AnalysisSettings, SurrogateSettings

__all__ = ["STATISTICS", "summarise", "surrogate_summary"]

#: The statistics of one series, as returned by :func:`summarise`.
STATISTICS = ("n_strides", "mean_s", "cv", "h0", "sigma", "h_mean", "h_sd", "n_h", "hbar",
              "alpha")


def summarise(x: ArrayLike, settings: AnalysisSettings = AnalysisSettings(), *,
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
    >>> _, s = summarise(x)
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


def surrogate_summary(x: ArrayLike, *, h0: float, sigma: float, rng: np.random.Generator,
                      surrogates: SurrogateSettings = SurrogateSettings(),
                      settings: AnalysisSettings = AnalysisSettings()) -> dict[str, float]:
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
