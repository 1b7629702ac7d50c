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
from gaitfractal.estimators.stats import wilson_interval
from gaitfractal.estimators.summary import process
from gaitfractal.estimators.surrogates import (
    fgn_davies_harte,
    fgn_hurst_for,
    mrw_increments,
    phase_randomised,
    shuffled,
)
from gaitfractal.settings import AnalysisSettings, CleaningSettings, MultifractalSettings
from gaitfractal.vocabulary import SURROGATE_KINDS

__all__ = [
    "C2_COVERAGE_CELLS",
    "C2_COVERAGE_COLUMNS",
    "C2_COVERAGE_H0",
    "MODEL_COLUMNS",
    "c2_belt",
    "c2_coverage",
    "c2_from_belt",
    "c2_model_interval",
    "model_phase_rows",
    "multifractal_null",
    "multifractal_statistics",
    "record_model",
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
        if kind == "fgn":  # fGn of the record's h0, or fBm where h0 >= 0 (record_model)
            sur = [sd * record_model(arr.size, h0=h0, lam2=0.0, rng=rng) for _ in range(n)]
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
        ``c2_lo``, ``c2_hi`` from a parametric bootstrap of the record's fitted model
        (:func:`c2_model_interval`; ``c2_sd``, ``c2_bias``, ``c2_model_lam2``) and
        ``c2_sd_fgn``, the SD of c2 over the record's fGn surrogates.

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
    row["c2_sd_fgn"] = sd_fgn
    row.update(c2_model_interval(row["c2"], n=np.asarray(x).size, h0=h0,
                                 octaves=(int(row["j1"]), int(row["j2"])), settings=settings,
                                 rng=rng))
    return row


def record_model(n: int, *, h0: float, lam2: float, rng: np.random.Generator
                 ) -> NDArray[np.float64]:
    """A series of a record's parametric model: a multifractal random walk
    (:func:`~gaitfractal.estimators.mrw_increments`, intermittency ``lam2``, c2 = -lam2)
    whose Gaussian factor has the record's h0, unit variance.

    For h0 < 0 (a stationary noise) the factor is fGn of Hurst h0 + 1; for h0 >= 0, where
    no fGn has that exponent, it is the running sum of fGn of Hurst h0 (an fBm-like path,
    whose exponent as a noise is h0), so that the model, and the fGn null built from it
    with lam2 = 0, stay valid for 1/f-like and non-stationary records (Hurst exponents
    clipped into :data:`~gaitfractal.estimators.HURST_CLIP`).

    Examples
    --------
    >>> x = record_model(2048, h0=0.2, lam2=0.0, rng=np.random.default_rng(0))
    >>> x.shape, round(float(x.std()), 6)
    ((2048,), 1.0)
    """
    if not np.isfinite(h0):
        raise ValueError(f"h0 must be finite, got {h0!r}.")
    if h0 < 0:
        x = mrw_increments(fgn_davies_harte(n, fgn_hurst_for(h0), rng), lam2, rng)
    else:
        x = np.cumsum(mrw_increments(fgn_davies_harte(n, fgn_hurst_for(h0 - 1.0), rng), lam2,
                                     rng))
    x = x - x.mean()
    return x / (float(x.std()) or 1.0)


def c2_belt(*, n: int, h0: float, octaves: tuple[int, int], settings: MultifractalSettings,
            rng: np.random.Generator) -> pd.DataFrame:
    """The confidence belt of c2 for series of length ``n`` and exponent ``h0``.

    For each lam2 on a grid (``settings.model_grid`` values from 0 to
    ``settings.model_lam2_max``), ``settings.n_model`` series of the record's model
    (:func:`record_model`: a multifractal random walk with c2 = -lam2) are analysed at
    ``octaves``; the belt holds the central ``settings.ci`` range of their estimates c2*,
    and their mean bias and SD. :func:`c2_from_belt` inverts it.

    Returns
    -------
    DataFrame
        lam2, low, high (the range of c2*), bias (mean c2* + lam2), sd.
    """
    n_model = check_int("n_model", settings.n_model, minimum=2)
    grid = np.linspace(0.0, settings.model_lam2_max,
                       check_int("model_grid", settings.model_grid, minimum=2))
    tail = (1.0 - settings.ci) / 2.0
    rows = []
    for lam2 in grid:
        reps = np.column_stack([record_model(n, h0=h0, lam2=float(lam2), rng=rng)
                                for _ in range(n_model)])
        c2s = np.asarray(log_cumulants(reps, octaves=octaves, wavelet=settings.wavelet,
                                       gamint=settings.gamint, n_cumul=2).c[1], dtype=float)
        c2s = c2s[np.isfinite(c2s)]
        if c2s.size < 2:
            raise ValueError(f"octaves {octaves} leave no finite c2 for series of {n} "
                             "points; take them from fit_octaves for this length")
        lo, hi = np.quantile(c2s, [tail, 1.0 - tail])
        rows.append({"lam2": float(lam2), "low": float(lo), "high": float(hi),
                     "bias": float(c2s.mean()) + float(lam2), "sd": float(c2s.std(ddof=1))})
    return pd.DataFrame(rows)


def c2_from_belt(c2: float, belt: pd.DataFrame) -> dict[str, float]:
    """c2's interval from its belt (:func:`c2_belt`): every -lam2 whose range holds c2.

    Within the model c2 <= 0: a c2 above every range gets [0, 0] (consistent with no
    multifractality only); a belt that holds c2 up to the grid's largest lam2 is open
    there (c2_lo = -inf: the data do not bound c2 from below).

    Examples
    --------
    >>> belt = pd.DataFrame({"lam2": [0.0, 0.05, 0.1], "low": [-0.04, -0.09, -0.14],
    ...                      "high": [0.03, -0.02, -0.07], "bias": [-0.005] * 3,
    ...                      "sd": [0.02] * 3})
    >>> c2_from_belt(-0.03, belt)["c2_lo"], c2_from_belt(-0.03, belt)["c2_hi"]
    (-0.05, -0.0)
    >>> c2_from_belt(0.1, belt)["c2_hi"], c2_from_belt(-0.1, belt)["c2_lo"]
    (0.0, -inf)
    """
    grid, lo_r, hi_r = (belt[c].to_numpy(float) for c in ("lam2", "low", "high"))
    inside = (lo_r <= c2) & (c2 <= hi_r)
    if inside.any():
        lo = -float("inf") if inside[-1] else -float(grid[inside].max())
        hi = -float(grid[inside].min())
    elif c2 > hi_r.max():
        lo = hi = 0.0
    else:  # below every range: beyond the grid's largest lam2
        lo, hi = -float("inf"), -float(grid[-1])
    nearest = int(np.argmin(np.abs(-grid - c2)))
    return {"c2_lo": lo, "c2_hi": hi, "c2_bias": float(belt["bias"].iloc[nearest]),
            "c2_sd": float(belt["sd"].iloc[nearest])}


def c2_model_interval(c2: float, *, n: int, h0: float, octaves: tuple[int, int],
                      settings: MultifractalSettings, rng: np.random.Generator
                      ) -> dict[str, float]:
    """c2's confidence interval by inverting the record's parametric model: its belt
    (:func:`c2_belt`, of the record's length, h0 and octaves) inverted at its c2
    (:func:`c2_from_belt`). A Neyman belt: its coverage does not rest on the estimate
    being near the truth, and it carries the estimator's bias (c2 on exact fGn is biased
    low, more so in short series; docs/method.md §5). Its coverage at N = 500 and 3000 on
    fGn and on multifractal random walks is a generated table
    (``results/model/c2_coverage.md``).

    Returns
    -------
    dict
        c2_lo, c2_hi; c2_bias and c2_sd, of c2* at the grid value nearest the estimate.

    Examples
    --------
    >>> r = c2_model_interval(-0.01, n=1024, h0=-0.3, octaves=(3, 6),
    ...                       settings=MultifractalSettings(n_model=40, model_grid=6),
    ...                       rng=np.random.default_rng(1))
    >>> bool(r["c2_lo"] <= -0.01 <= r["c2_hi"] <= 0)
    True
    """
    belt = c2_belt(n=n, h0=h0, octaves=octaves, settings=settings, rng=rng)
    return c2_from_belt(c2, belt)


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


#: The truths of the check of c2's interval: fGn, a multifractal random walk of the
#: interval's own model (integral scale = the length) and one it does not assume (a
#: shorter integral scale, stronger intermittency); their Gaussian factor's exponent.
C2_COVERAGE_CELLS = (("fGn", 0.0, None), ("MRW", 0.04, None), ("MRW", 0.12, 256))
C2_COVERAGE_H0 = -0.2

#: Columns of :func:`c2_coverage`.
C2_COVERAGE_COLUMNS = ("truth", "lam2", "integral_scale", "h0", "N", "n_series", "c2_mean",
                       "c2_bias", "c2_sd", "coverage", "coverage_low", "coverage_high",
                       "open_below", "width_median", "detected")


def c2_coverage(cells: Sequence[tuple[str, float, int | None]], lengths: Sequence[int], *,
                h0: float, n_series: int, settings: MultifractalSettings,
                rng: np.random.Generator) -> pd.DataFrame:
    """How often c2's interval (:func:`c2_model_interval`) holds the true c2, on series of
    known multifractality: the check behind ``results/model/c2_coverage.md``. The belt of
    a length and octaves is simulated once and shared by that cell's series (a record
    simulates its own).

    Parameters
    ----------
    cells : sequence of (truth, lam2, integral_scale)
        "fGn" with lam2 = 0, or "MRW" with its intermittency; ``integral_scale`` None is
        the series' length (the interval's own model), a smaller value a multifractal
        random walk the model does not assume.
    lengths : sequence of int
    h0 : float
        The Gaussian factor's exponent (fGn of Hurst h0 + 1).
    n_series : int
        Series per cell and length.
    settings : MultifractalSettings
    rng : numpy.random.Generator

    Returns
    -------
    DataFrame
        :data:`C2_COVERAGE_COLUMNS`: per cell and length, the estimate's mean, bias (mean
        + lam2) and SD, the interval's coverage with its Wilson interval, its median
        width among those bounded below, the fraction open below (c2_lo = -inf: the series
        cannot bound c2 from below) and the fraction of series it calls multifractal
        (c2_hi < 0).

    Examples
    --------
    >>> t = c2_coverage([("fGn", 0.0, None)], [512], h0=-0.3, n_series=3,
    ...                 settings=MultifractalSettings(n_model=20, model_grid=3),
    ...                 rng=np.random.default_rng(0))
    >>> t.loc[0, "truth"], int(t.loc[0, "N"]), int(t.loc[0, "n_series"])
    ('fGn', 512, 3)
    """
    n_series = check_int("n_series", n_series, minimum=1)
    rows = []
    belts: dict[tuple[int, tuple[int, int]], pd.DataFrame] = {}
    for truth, lam2, scale in cells:
        for n in lengths:
            c2s, hits, widths, detected = [], 0, [], 0
            for _ in range(n_series):
                eps = fgn_davies_harte(int(n), fgn_hurst_for(h0), rng)
                x = mrw_increments(eps, float(lam2), rng, integral_scale=scale)
                logl = log_leaders(x, settings.wavelet, settings.gamint)
                octaves = fit_octaves(logl, settings.j1, settings.j2, settings.min_leaders)
                c2 = float(log_cumulants(x, octaves=octaves, wavelet=settings.wavelet,
                                         gamint=settings.gamint, n_cumul=2).c[1, 0])
                key = (int(n), (int(octaves[0]), int(octaves[1])))
                if key not in belts:  # one belt per length and octaves, as a record's
                    belts[key] = c2_belt(n=int(n), h0=h0, octaves=key[1], settings=settings,
                                         rng=rng)
                ci = c2_from_belt(c2, belts[key])
                c2s.append(c2)
                hits += int(ci["c2_lo"] <= -lam2 <= ci["c2_hi"])
                widths.append(ci["c2_hi"] - ci["c2_lo"])  # inf when open below
                detected += int(ci["c2_hi"] < 0)
            c2s_arr = np.asarray(c2s)
            lo, hi = wilson_interval(hits, n_series)
            rows.append({"truth": truth, "lam2": float(lam2),
                         "integral_scale": int(scale) if scale else int(n), "h0": float(h0),
                         "N": int(n), "n_series": n_series, "c2_mean": float(c2s_arr.mean()),
                         "c2_bias": float(c2s_arr.mean() + lam2),
                         "c2_sd": float(c2s_arr.std(ddof=1)) if n_series > 1 else np.nan,
                         "coverage": hits / n_series, "coverage_low": lo, "coverage_high": hi,
                         "open_below": float(np.mean(np.isinf(widths))),
                         "width_median": (float(np.median(np.asarray(widths)[
                             np.isfinite(widths)])) if np.isfinite(widths).any() else np.nan),
                         "detected": detected / n_series})
    return pd.DataFrame(rows, columns=list(C2_COVERAGE_COLUMNS))
