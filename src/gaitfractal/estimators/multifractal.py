"""Is a stride series multifractal? Three estimators against one surrogate null.

docs/method.md §5. Per series:

- **wavelet leaders** (Wendt, Abry & Jaffard): the log-cumulants c1, c2, c3 of the
  wavelet leaders of the series, fractionally integrated by ``gamint`` (a noise needs
  ``gamint >= 1``): :func:`~gaitfractal.estimators.log_cumulants`. c2 = 0 for a
  monofractal, c2 < 0 for a multifractal;
- **MFDFA** (the ``MFDFA`` package): generalised Hurst exponents h(q) and their spread
  delta_h = h(min q) - h(max q) (0 for a monofractal, > 0 for a multifractal):
  :func:`~gaitfractal.estimators.mfdfa_exponents`;
- **Struzik's width** sigma of the local Hölder exponents, as
  :func:`~gaitfractal.estimators.summarise` has it.

Each statistic is compared with the same surrogates (fGn, phase-randomised, shuffled;
:mod:`~gaitfractal.estimators.surrogates`) in its own multifractal direction
(:func:`~gaitfractal.estimators.null_tests`); the calls over many records and the
verdict per condition are :func:`~gaitfractal.estimators.bh_calls` and
:func:`~gaitfractal.estimators.cohort_verdicts`.

Every function takes the configured :class:`~gaitfractal.settings.MultifractalSettings`
and :class:`~gaitfractal.settings.AnalysisSettings`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

from gaitfractal._validation import as_series, check_int, check_rng
from gaitfractal.estimators._leaders import (
    bootstrap_cumulants,
    fit_octaves,
    log_cumulants,
    log_leaders,
)
from gaitfractal.estimators._mfdfa import mfdfa_exponents
from gaitfractal.estimators._nulltests import DIRECTION, null_tests
from gaitfractal.estimators.histograms import gaussian_fit
from gaitfractal.estimators.holder import local_holder_exponents
from gaitfractal.estimators.stats import normal_quantile
from gaitfractal.estimators.summary import process
from gaitfractal.estimators.surrogates import (
    fgn_davies_harte,
    fgn_hurst_for,
    phase_randomised,
    shuffled,
)
from gaitfractal.settings import AnalysisSettings, CleaningSettings, MultifractalSettings
from gaitfractal.vocabulary import SURROGATE_KINDS

__all__ = [
    "MODEL_COLUMNS",
    "c2_interval",
    "model_phase_rows",
    "multifractal_null",
    "multifractal_statistics",
    "record_statistics",
]


def _sigma(x: NDArray, analysis: AnalysisSettings) -> float:
    return float(gaussian_fit(local_holder_exponents(x, **analysis.holder_kwargs(x.size)).h,
                              bin_width=analysis.bin_width).sigma)


def multifractal_statistics(x: ArrayLike, *, sigma: float | None = None,
                            settings: MultifractalSettings, analysis: AnalysisSettings,
                            rng: np.random.Generator | None = None) -> dict[str, float]:
    """The three estimators' statistics of one (processed) series, as one table row.

    Parameters
    ----------
    x : array_like, shape (N,)
        The series, as :func:`~gaitfractal.estimators.summary.process` kept it.
    sigma : float, optional
        Its Struzik width, if already known (``process(...).summary["sigma"]``);
        otherwise computed with ``analysis``.
    settings : MultifractalSettings
        Octaves, bootstrap, MFDFA moments and windows.
    analysis : AnalysisSettings
        Struzik's estimator settings.
    rng : numpy.random.Generator, optional
        Source of the bootstrap; without it no intervals are computed (NaN).

    Returns
    -------
    dict
        c1, c2, c3; c<m>_lo, c<m>_hi (percentile block-bootstrap intervals of coverage
        ``settings.ci``; blocks of 2^(j2 - j1) leaders at octave j1) and c<m>_se (their
        SD); j1, j2 (octaves used); the bootstrap alone is too narrow on exact fGn
        (:func:`record_statistics` widens c2's);
        h_q<q> for each moment; delta_h = h(min q) - h(max q); sigma.

    Examples
    --------
    >>> x = 1 + 0.03 * np.random.default_rng(2).standard_normal(2000)
    >>> row = multifractal_statistics(x, settings=MultifractalSettings(),
    ...                               analysis=AnalysisSettings(), rng=np.random.default_rng(3))
    >>> bool(abs(row["c2"]) < 0.06), bool(abs(row["delta_h"]) < 0.15)
    (True, True)
    """
    arr = as_series(x, min_len=16)
    logl = log_leaders(arr, settings.wavelet, settings.gamint)
    octaves = fit_octaves(logl, settings.j1, settings.j2, settings.min_leaders)
    lc = log_cumulants(arr, octaves=octaves, wavelet=settings.wavelet,
                       gamint=settings.gamint)
    row: dict[str, float] = {f"c{m + 1}": float(lc.c[m, 0]) for m in range(3)}
    row.update({"j1": octaves[0], "j2": octaves[1]})
    tail = (1.0 - settings.ci) / 2.0
    if rng is not None:
        boot = bootstrap_cumulants(logl, octaves, n_boot=settings.n_boot,
                                   block=2 ** (octaves[1] - octaves[0]),
                                   rng=check_rng(rng), n_cumul=3)
        for m in (1, 2, 3):
            lo, hi = np.nanquantile(boot[m - 1], [tail, 1.0 - tail])
            row.update({f"c{m}_lo": float(lo), f"c{m}_hi": float(hi),
                        f"c{m}_se": float(np.nanstd(boot[m - 1], ddof=1))})
    else:
        row.update({f"c{m}_{k}": float("nan") for m in (1, 2, 3) for k in ("lo", "hi", "se")})
    h = mfdfa_exponents(arr, **settings.mfdfa_kwargs(arr.size))
    row.update({f"h_q{q:g}": float(v) for q, v in zip(settings.q, h, strict=True)})
    qs = np.asarray(settings.q)
    row["delta_h"] = float(h[np.argmin(qs)] - h[np.argmax(qs)])
    row["sigma"] = float(sigma) if sigma is not None else _sigma(arr, analysis)
    return row


def multifractal_null(x: ArrayLike, *, h0: float, rng: np.random.Generator,
                      octaves: tuple[int, int] | None = None,
                      settings: MultifractalSettings, analysis: AnalysisSettings,
                      kinds: Sequence[str] | None = None,
                      statistics: Sequence[str] = tuple(DIRECTION),
                      ) -> dict[str, dict[str, NDArray]]:
    """The three statistics (or some of them) on same-length surrogates of a series.

    Parameters
    ----------
    x : array_like, shape (N,)
        The observed (processed) series.
    h0 : float
        Its Struzik h0 (the fGn surrogates take H = clip(h0 + 1); see
        :func:`~gaitfractal.estimators.surrogates.fgn_hurst_for`).
    rng : numpy.random.Generator
        Source of the surrogates (drawn kind by kind, in ``kinds`` order).
    octaves : (int, int), optional
        Octaves of the leader fit (default: those of x under ``settings``).
    settings, analysis
        As for :func:`multifractal_statistics`.
    kinds : sequence of str, optional
        Surrogate kinds (default ``settings.kinds``).
    statistics : sequence of {"c2", "delta_h", "sigma"}
        The statistics computed on the surrogates (all three by default); the
        surrogates drawn do not depend on it.

    Returns
    -------
    dict
        kind -> {"c2": ..., "delta_h": ..., "sigma": ...} (those of ``statistics``),
        arrays of shape (settings.n_surrogates,).

    Examples
    --------
    >>> x = np.random.default_rng(4).standard_normal(1024)
    >>> s = MultifractalSettings(n_surrogates=3)
    >>> null = multifractal_null(x, h0=-0.5, rng=np.random.default_rng(5), settings=s,
    ...                          analysis=AnalysisSettings(), kinds=("shuffle",))
    >>> sorted(null["shuffle"]), null["shuffle"]["c2"].shape
    (['c2', 'delta_h', 'sigma'], (3,))
    """
    arr = as_series(x, min_len=16)
    rng = check_rng(rng)
    kinds = tuple(settings.kinds if kinds is None else kinds)
    if not kinds or any(k not in SURROGATE_KINDS for k in kinds):
        raise ValueError(f"kinds must be a non-empty subset of {SURROGATE_KINDS}, "
                         f"got {kinds!r}.")
    n = check_int("n_surrogates", settings.n_surrogates, minimum=2)
    statistics = tuple(statistics)
    if not statistics or any(s not in DIRECTION for s in statistics):
        raise ValueError(f"statistics must be a non-empty subset of {tuple(DIRECTION)}, "
                         f"got {statistics!r}.")
    if octaves is None:
        octaves = fit_octaves(log_leaders(arr, settings.wavelet, settings.gamint),
                              settings.j1, settings.j2, settings.min_leaders)
    sd = float(arr.std()) or 1.0
    out = {}
    for kind in kinds:
        if kind == "fgn":
            hurst = fgn_hurst_for(h0)
            sur = [fgn_davies_harte(arr.size, hurst, rng, sigma=sd) for _ in range(n)]
        elif kind == "phase":
            sur = [phase_randomised(arr, rng) for _ in range(n)]
        else:
            sur = [shuffled(arr, rng) for _ in range(n)]
        values = {}
        if "c2" in statistics:
            c2 = log_cumulants(np.column_stack(sur), octaves=octaves,
                               wavelet=settings.wavelet, gamint=settings.gamint,
                               n_cumul=2).c[1]
            values["c2"] = np.asarray(c2, dtype=float)
        if "delta_h" in statistics:
            qs = np.asarray(settings.q)
            kw = settings.mfdfa_kwargs(arr.size)
            dh = []
            for s in sur:
                h = mfdfa_exponents(s, **kw)
                dh.append(h[np.argmin(qs)] - h[np.argmax(qs)])
            values["delta_h"] = np.array(dh)
        if "sigma" in statistics:
            values["sigma"] = np.array([_sigma(s, analysis) for s in sur])
        out[kind] = values
    return out


def record_statistics(x: ArrayLike, *, h0: float, sigma: float, rng: np.random.Generator,
                      settings: MultifractalSettings,
                      analysis: AnalysisSettings) -> dict[str, float]:
    """One record's row: the three statistics, c2's interval, and the tests on every null.

    Parameters
    ----------
    x : array_like, shape (N,)
        The processed series.
    h0, sigma : float
        Its Struzik h0 (sets the fGn surrogates) and width.
    rng : numpy.random.Generator
        Source of the bootstrap, then of the surrogates.
    settings, analysis
        As for :func:`multifractal_statistics`.

    Returns
    -------
    dict
        :func:`multifractal_statistics` and :func:`null_tests`, with c2's interval
        ``c2_lo``, ``c2_hi`` = c2 -/+ z * ``c2_sd`` (:func:`c2_interval`), ``c2_sd`` the
        root sum of squares of the bootstrap SD (``c2_se``) and the SD of c2 over the
        record's fGn surrogates (``c2_sd_fgn``: the sampling spread of c2 for a
        monofractal of this length and h0); z is the normal quantile of coverage
        ``settings.ci``. Without "fgn" among the kinds, the bootstrap SD alone.

    Examples
    --------
    >>> x = 1 + 0.03 * np.random.default_rng(6).standard_normal(1024)
    >>> s = MultifractalSettings(n_surrogates=5, n_boot=50)
    >>> row = record_statistics(x, h0=-0.5, sigma=0.07, rng=np.random.default_rng(7),
    ...                         settings=s, analysis=AnalysisSettings())
    >>> bool(row["c2_lo"] < row["c2"] < row["c2_hi"]), "p_sigma_shuffle" in row
    (True, True)
    """
    row = multifractal_statistics(x, sigma=sigma, settings=settings, analysis=analysis,
                                  rng=rng)
    null = multifractal_null(x, h0=h0, rng=rng, octaves=(int(row["j1"]), int(row["j2"])),
                             settings=settings, analysis=analysis)
    row.update(null_tests(row, null))
    sd_fgn = float(np.std(null["fgn"]["c2"], ddof=1)) if "fgn" in null else float("nan")
    lo, hi, sd = c2_interval(row["c2"], row["c2_se"], sd_fgn, ci=settings.ci)
    row.update({"c2_sd_fgn": sd_fgn, "c2_sd": sd, "c2_lo": lo, "c2_hi": hi})
    return row


def c2_interval(c2: float, se_boot: float, sd_null: float, *,
                ci: float) -> tuple[float, float, float]:
    """c2's interval: c2 -/+ z * sqrt(bootstrap SD^2 + SD of c2 over fGn surrogates^2).

    The block bootstrap of the leaders alone covers 0 in only 50-70 % of exact fGn series,
    and the fGn spread alone is too narrow for a multifractal (docs/method.md §5); their
    root sum of squares is a conservative combination that covers the truth in the
    tests' ground-truth cases. A NaN ``sd_null`` is ignored.

    Examples
    --------
    >>> [round(v, 3) for v in c2_interval(-0.05, 0.01, 0.02, ci=0.95)]
    [-0.094, -0.006, 0.022]
    """
    sd = float(np.hypot(se_boot, 0.0 if np.isnan(sd_null) else sd_null))
    z = normal_quantile(0.5 + ci / 2.0)
    return c2 - z * sd, c2 + z * sd, sd


#: Columns of :func:`model_phase_rows` after the series' own (pace, walk, seed).
MODEL_COLUMNS = ("n_strides", "h0", "sigma", "c2", "c2_lo", "c2_hi", "c2_phase_mean",
                 "c2_phase_sd", "z_c2_phase", "p_c2_phase", "delta_h")


def model_phase_rows(series: pd.DataFrame, *, pace: str, rng: np.random.Generator,
                     cleaning: CleaningSettings, analysis: AnalysisSettings,
                     settings: MultifractalSettings) -> list[dict[str, float]]:
    """The model's series of one pace against phase-randomised copies of each (c2 only).

    Each series (a (seed, walk) of ``series``, strides in order) is processed as the
    database's records are (:func:`~gaitfractal.estimators.process`, as simulated),
    then its statistics (:func:`multifractal_statistics`, bootstrap included) and c2 of
    ``settings.n_surrogates`` phase-randomised copies (same spectrum, Gaussian,
    stationary) are drawn from ``rng``, in that order.

    Returns
    -------
    list of dict
        One row per series, in order of appearance: pace, walk, seed and
        :data:`MODEL_COLUMNS` (``c2_phase_mean``, ``c2_phase_sd``: the copies' c2;
        ``z_c2_phase``, ``p_c2_phase``: :func:`null_tests` of c2).
    """
    rows = []
    for (seed, walk), grp in series.groupby(["seed", "walk"], sort=False):
        out = process(grp.sort_values("stride").interval_s.to_numpy(), cleaning, analysis,
                      simulated=True, dfa=False)
        x = out.kept
        obs = multifractal_statistics(x, sigma=out.summary["sigma"], settings=settings,
                                      analysis=analysis, rng=rng)
        null = multifractal_null(x, h0=out.summary["h0"], rng=rng,
                                 octaves=(int(obs["j1"]), int(obs["j2"])), settings=settings,
                                 analysis=analysis, kinds=("phase",), statistics=("c2",))
        c2_null = null["phase"]["c2"]
        tests = null_tests(obs, null)
        rows.append({"pace": pace, "walk": walk, "seed": seed, "n_strides": x.size,
                     "h0": out.summary["h0"], "sigma": obs["sigma"], "c2": obs["c2"],
                     "c2_lo": obs["c2_lo"], "c2_hi": obs["c2_hi"],
                     "c2_phase_mean": tests["null_c2_phase"],
                     "c2_phase_sd": float(c2_null.std(ddof=1)),
                     "z_c2_phase": tests["z_c2_phase"], "p_c2_phase": tests["p_c2_phase"],
                     "delta_h": obs["delta_h"]})
    return rows
