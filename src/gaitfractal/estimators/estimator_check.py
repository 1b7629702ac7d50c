"""The estimator on series of known exponent: exact fractional Gaussian noise.

:func:`fgn_check` runs :func:`~gaitfractal.estimators.summary.summarise`, exactly as the
pipeline runs it on a record, on many exact fGn series (Davies-Harte) of known Hurst
exponent H and length N, and tabulates how far the Hölder h0 and the DFA alpha fall from
their true values (h0 -> H - 1, alpha -> H) and how wide the histogram of a monofractal
series already is (sigma); :func:`gaitfractal.report.fgn_check_markdown` states the
result in a few lines (docs/method.md §2).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from gaitfractal._validation import check_int, check_rng, is_int, is_real
from gaitfractal.estimators.summary import summarise
from gaitfractal.estimators.surrogates import fgn_davies_harte
from gaitfractal.settings import AnalysisSettings

__all__ = ["FGN_CHECK_COLUMNS", "MIN_LENGTH", "fgn_check"]

#: Columns of the table returned by :func:`fgn_check`, in order.
FGN_CHECK_COLUMNS = ("H", "N", "n_series", "n_fit", "h0_mean", "h0_bias", "h0_bias_se",
                     "sigma_mean", "sigma_sd", "alpha_mean", "alpha_bias", "alpha_bias_se")

#: Shortest series :func:`fgn_check` accepts (the DFA needs windows from 10 to N/8).
MIN_LENGTH = 256

#: Mean and relative amplitude of the stride-like series: x = MEAN + AMPLITUDE * fGn.
MEAN, AMPLITUDE = 1.0, 0.03


def _values(name: str, values: Sequence, check, what: str) -> list:
    try:
        out = list(values)
    except TypeError:
        raise ValueError(f"{name} must be a sequence of {what}, got {values!r}") from None
    if not out:
        raise ValueError(f"{name} must not be empty; give at least one of {what}")
    bad = [v for v in out if not check(v)]
    if bad:
        raise ValueError(f"{name} must hold {what}, got {bad}")
    if len(set(out)) != len(out):
        raise ValueError(f"{name} must not repeat a value, got {out}")
    return out


def _se(values: np.ndarray) -> float:
    return float(values.std(ddof=1) / np.sqrt(values.size)) if values.size > 1 else np.nan


def fgn_check(H_values: Sequence[float], lengths: Sequence[int], n_series: int,
              settings: AnalysisSettings, *, rng: np.random.Generator) -> pd.DataFrame:
    """Bias and spread of the pipeline's statistics on exact fGn of known H.

    For every pair (H, N), ``n_series`` exact fGn series (Davies-Harte) are drawn,
    turned into stride-like series ``1 + 0.03 * fgn`` (the estimators expect a positive
    mean; the exponents do not depend on the mean or the amplitude) and analysed by
    :func:`~gaitfractal.estimators.summary.summarise` with the DFA.

    Parameters
    ----------
    H_values : sequence of float
        Hurst exponents, each 0 < H < 1 (0.5 is white noise); distinct.
    lengths : sequence of int
        Series lengths N, each >= :data:`MIN_LENGTH`; distinct.
    n_series : int
        Series per (H, N) cell (>= 2, so that the spreads are defined).
    settings : AnalysisSettings
        Estimator settings, as for a record.
    rng : numpy.random.Generator
        Source of every series; the cells draw from it in turn (H outer, N inner), so
        the same generator state gives the same table.

    Returns
    -------
    pandas.DataFrame
        One row per (H, N) in the order given, with :data:`FGN_CHECK_COLUMNS`: ``n_fit``
        series whose Gaussian fit gave a finite h0 (the statistics are over those);
        ``h0_mean``; ``h0_bias`` = mean h0 - (H - 1) and its standard error
        ``h0_bias_se``; ``sigma_mean`` and ``sigma_sd`` (SD over series of the width of
        one series); ``alpha_mean``, ``alpha_bias`` = mean alpha - H and its SE.

    Raises
    ------
    ValueError
        An H outside (0, 1), a length below :data:`MIN_LENGTH`, a repeated value,
        ``n_series`` < 2 or ``rng`` not a Generator.

    Examples
    --------
    >>> t = fgn_check([0.5], [512], 8, AnalysisSettings(), rng=np.random.default_rng(1))
    >>> t[["H", "N", "n_series"]].to_dict("records")
    [{'H': 0.5, 'N': 512, 'n_series': 8}]
    >>> bool(abs(t.h0_bias.iloc[0]) < 0.1)  # white noise: h0 near -0.5
    True
    """
    H_values = [float(h) for h in _values(
        "H_values", H_values, lambda h: is_real(h) and 0.0 < float(h) < 1.0,
        "Hurst exponents 0 < H < 1")]
    lengths = [int(n) for n in _values(
        "lengths", lengths, lambda n: is_int(n) and int(n) >= MIN_LENGTH,
        f"integer lengths >= {MIN_LENGTH}")]
    n_series = check_int("n_series", n_series, minimum=2)
    rng = check_rng(rng)
    rows = []
    for hurst in H_values:
        for n in lengths:
            stats = np.array([
                [s["h0"], s["sigma"], s["alpha"]] for s in (
                    summarise(MEAN + AMPLITUDE * fgn_davies_harte(n, hurst, rng),
                              settings, dfa=True)[1] for _ in range(n_series))])
            ok = np.isfinite(stats[:, 0]) & np.isfinite(stats[:, 1])
            h0, sigma = stats[ok, 0], stats[ok, 1]
            alpha = stats[np.isfinite(stats[:, 2]), 2]
            rows.append({
                "H": hurst, "N": n, "n_series": n_series, "n_fit": int(ok.sum()),
                "h0_mean": float(h0.mean()) if h0.size else np.nan,
                "h0_bias": float(h0.mean()) - (hurst - 1.0) if h0.size else np.nan,
                "h0_bias_se": _se(h0),
                "sigma_mean": float(sigma.mean()) if sigma.size else np.nan,
                "sigma_sd": float(sigma.std(ddof=1)) if sigma.size > 1 else np.nan,
                "alpha_mean": float(alpha.mean()) if alpha.size else np.nan,
                "alpha_bias": float(alpha.mean()) - hurst if alpha.size else np.nan,
                "alpha_bias_se": _se(alpha)})
    return pd.DataFrame(rows, columns=list(FGN_CHECK_COLUMNS))
