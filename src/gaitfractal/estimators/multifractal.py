"""Is a stride series multifractal? Three estimators against one surrogate null.

docs/method.md §5. Per series:

- **wavelet leaders** (Wendt, Abry & Jaffard): the log-cumulants c1, c2, c3 of the
  wavelet leaders of the series, fractionally integrated by ``gamint`` (a noise needs
  ``gamint >= 1``). The leaders come from ``pymultifracs``; the cumulants, their
  regression over octaves and a block bootstrap of their intervals are computed here,
  vectorised over many series at once (pymultifracs' own ``mfa`` costs about 0.4 s per
  call and its bootstrap a numba compilation per process; :func:`log_cumulants` gives
  the same numbers as ``mfa(..., R=1)``, which the tests check). c2 = 0 for a
  monofractal, c2 < 0 for a multifractal;
- **MFDFA** (the ``MFDFA`` package): generalised Hurst exponents h(q) and their spread
  delta_h = h(min q) - h(max q) (0 for a monofractal, > 0 for a multifractal);
- **Struzik's width** sigma of the local Hölder exponents, as :func:`summarise` has it.

Each statistic is compared with the same surrogates (fGn, phase-randomised, shuffled;
:mod:`~gaitfractal.estimators.surrogates`) in its own multifractal direction
(:data:`DIRECTION`), and the per-record calls are corrected for testing many records by
Benjamini-Hochberg (:func:`bh_calls`).

References
----------
H. Wendt, P. Abry, S. Jaffard, IEEE Signal Process. Mag. 24, 38 (2007); J. W. Kantelhardt
et al., Physica A 316, 87 (2002); E. Bacry, J. Delour, J.-F. Muzy, Phys. Rev. E 64, 026103
(2001) (the multifractal random walk of :func:`mrw_increments`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
from MFDFA import MFDFA
from numpy.typing import ArrayLike, NDArray

from gaitfractal._validation import as_series, check_int, check_rng
from gaitfractal.estimators.dfa import dfa_windows
from gaitfractal.estimators.histogram import gaussian_fit
from gaitfractal.estimators.holder import local_holder_exponents
from gaitfractal.estimators.surrogates import (
    KINDS,
    empirical_test,
    fgn_davies_harte,
    fgn_hurst_for,
    phase_randomized,
    shuffled,
)
from gaitfractal.settings import AnalysisSettings, MultifractalSettings

__all__ = [
    "DIRECTION",
    "ESTIMATORS",
    "LogCumulants",
    "bh_calls",
    "c2_interval",
    "cohort_verdicts",
    "log_cumulants",
    "mfdfa_exponents",
    "mrw_increments",
    "multifractal_null",
    "multifractal_statistics",
    "null_tests",
    "record_statistics",
]

#: The statistic of each estimator.
ESTIMATORS = {"leaders": "c2", "mfdfa": "delta_h", "struzik": "sigma"}
#: +1: a larger value is more multifractal; -1: a smaller one (c2 < 0).
DIRECTION = {"c2": -1.0, "delta_h": 1.0, "sigma": 1.0}


@dataclass(frozen=True, eq=False)
class LogCumulants:
    """Log-cumulants of the wavelet leaders of one or more series.

    Attributes
    ----------
    c : NDArray, shape (n_cumul, n_series)
        c1, c2, ... (rows) of each series (columns).
    octaves : tuple of int
        (j1, j2) of the fit actually used.
    cumulants : NDArray, shape (n_cumul, n_octaves, n_series)
        The cumulants C_m(j) of ln(leaders) per octave (the regression's points).
    """

    c: NDArray[np.float64]
    octaves: tuple[int, int]
    cumulants: NDArray[np.float64]


def _log_leaders(x: NDArray, wavelet: str, gamint: float) -> dict[int, NDArray]:
    """ln(wavelet leaders) per octave, shape (n_j, n_series), NaN where undefined."""
    from pymultifracs import wavelet_analysis

    lead = wavelet_analysis(x, wt_name=wavelet).get_leaders(p_exp=np.inf, gamint=gamint)
    out = {}
    with np.errstate(divide="ignore", invalid="ignore"):
        for j in sorted(lead.values):
            v = np.log(np.abs(np.asarray(lead.values[j], dtype=float)))
            v[~np.isfinite(v)] = np.nan
            out[int(j)] = v.reshape(v.shape[0], -1)
    return out


def _cumulants(logl: NDArray, n_cumul: int) -> NDArray:
    """Sample cumulants (ddof = 0) of each column over finite rows: (n_cumul, n_series)."""
    ok = np.isfinite(logl)
    n = ok.sum(axis=0)
    v = np.where(ok, logl, 0.0)
    m1 = v.sum(axis=0) / n
    d = np.where(ok, logl - m1, 0.0)
    out = [m1]
    if n_cumul >= 2:
        out.append((d**2).sum(axis=0) / n)
    if n_cumul >= 3:
        out.append((d**3).sum(axis=0) / n)
    out = np.array(out)
    out[:, n < 3] = np.nan
    return out


def _slopes(js: NDArray, cum: NDArray) -> NDArray:
    """Unweighted least-squares slope of cum (..., n_octaves, n) against js, over ln 2."""
    jc = js - js.mean()
    return np.tensordot(jc, cum, axes=([0], [-2])) / (jc @ jc) / np.log(2.0)


def _octaves(logl: Mapping[int, NDArray], j1: int, j2: int, min_leaders: int) -> tuple[int, int]:
    """Octaves of the fit: j1 .. the coarsest octave (<= j2) with ``min_leaders`` leaders;
    when fewer than three remain, j1 is lowered (a short series) to keep three."""
    counts = {j: int(np.isfinite(v).sum(axis=0).min()) for j, v in logl.items()}
    top = max((j for j in range(1, j2 + 1) if counts.get(j, 0) >= min_leaders), default=0)
    lo = min(j1, top - 2)
    if lo < 1:
        raise ValueError(
            f"series too short for wavelet leaders: leaders per octave {counts}; a fit "
            f"needs three octaves with {min_leaders} leaders each (lower mf_min_leaders)")
    return lo, top


def log_cumulants(x: ArrayLike, *, j1: int = 3, j2: int = 8, wavelet: str = "db3",
                  gamint: float = 1.0, min_leaders: int = 6, n_cumul: int = 3,
                  octaves: tuple[int, int] | None = None) -> LogCumulants:
    """Wavelet-leader log-cumulants c1..c3 of one series or of the columns of a matrix.

    Parameters
    ----------
    x : array_like, shape (N,) or (N, n_series)
        The series (noises; ``gamint`` integrates them).
    j1, j2 : int
        Octaves of the fit; ``j2`` is lowered to the coarsest octave whose every series
        has at least ``min_leaders`` leaders, and j1 then lowered if fewer than three
        octaves remain (the octaves used are returned).
    wavelet : str
        Daubechies wavelet (pywt name).
    gamint : float
        Fractional integration order (pymultifracs raises for noises with gamint < 1).
    min_leaders : int
        Fewest leaders an octave of the fit may have.
    n_cumul : {1, 2, 3}
        Number of log-cumulants.
    octaves : (int, int), optional
        Use exactly these octaves (e.g. those of the observed series, for its surrogates).

    Returns
    -------
    LogCumulants
        ``c[m - 1]`` is c_m: the least-squares slope of the m-th cumulant of ln(leaders)
        against the octave j, over ln 2 (unweighted, as ``pymultifracs.mfa``'s default).

    Examples
    --------
    >>> from gaitfractal.estimators.surrogates import fgn_davies_harte
    >>> x = fgn_davies_harte(2048, 0.7, np.random.default_rng(0))
    >>> lc = log_cumulants(x)
    >>> lc.octaves, bool(abs(lc.c[0, 0] - 0.7) < 0.1), bool(abs(lc.c[1, 0]) < 0.06)
    ((3, 7), True, True)
    """
    arr = np.asarray(x, dtype=float)
    if arr.ndim not in (1, 2) or not np.isfinite(arr).all():
        raise ValueError("x must be a finite 1-d series or a 2-d matrix of series (columns).")
    n_cumul = check_int("n_cumul", n_cumul)
    if n_cumul > 3:
        raise ValueError(f"n_cumul must be 1, 2 or 3, got {n_cumul}.")
    logl = _log_leaders(arr, wavelet, gamint)
    lo, hi = octaves if octaves is not None else _octaves(logl, j1, j2, min_leaders)
    js = np.arange(lo, hi + 1)
    cum = np.stack([_cumulants(logl[j], n_cumul) for j in js], axis=1)
    return LogCumulants(_slopes(js.astype(float), cum), (int(lo), int(hi)), cum)


def _bootstrap_cumulants(logl: Mapping[int, NDArray], octaves: tuple[int, int], *,
                         n_boot: int, block: int, rng: np.random.Generator,
                         n_cumul: int) -> NDArray:
    """Log-cumulants of ``n_boot`` circular block resamples of one series' leaders.

    Blocks of ``block`` leaders are drawn at the finest octave of the fit; a coarser
    octave j takes the leaders that cover the same times (index // 2^(j - j1)), so the
    dependence between octaves is kept. Returns shape (n_cumul, n_boot).
    """
    lo, hi = octaves
    finite = {j: logl[j][np.isfinite(logl[j][:, 0]), 0] for j in range(lo, hi + 1)}
    n1 = finite[lo].size
    n_blocks = -(-n1 // block)
    starts = rng.integers(0, n1, size=(n_boot, n_blocks))
    idx = ((starts[:, :, None] + np.arange(block)) % n1).reshape(n_boot, -1)[:, :n1]
    cum = []
    for j in range(lo, hi + 1):
        d = 2 ** (j - lo)
        values = finite[j]
        sel = np.minimum(idx[:, ::d] // d, values.size - 1)
        cum.append(_cumulants(values[sel].T, n_cumul))
    return _slopes(np.arange(lo, hi + 1, dtype=float), np.stack(cum, axis=1))


def mfdfa_exponents(x: ArrayLike, *, q: Sequence[float] = (-3, -2, -1, 1, 2, 3),
                    order: int = 1, n_windows: int = 12, min_window: int = 16,
                    max_window: int | None = None) -> NDArray[np.float64]:
    """Generalised Hurst exponents h(q) of a noise by MFDFA.

    Parameters
    ----------
    x : array_like, shape (N,)
        The series (a noise: MFDFA integrates it).
    q : sequence of float
        Moments (q = 0 is avoided: MFDFA's q -> 0 limit is a separate formula).
    order : int
        Detrending polynomial order.
    n_windows, min_window, max_window
        Log-spaced windows, as :func:`~gaitfractal.estimators.dfa.dfa_windows`
        (``max_window`` default N // 8).

    Returns
    -------
    h : NDArray, shape (len(q),)
        Least-squares slopes of ln F_q(n) against ln n (fGn: h(q) = H for every q).

    Examples
    --------
    >>> x = np.random.default_rng(0).standard_normal(3000)
    >>> h = mfdfa_exponents(x)
    >>> bool(np.all(np.abs(h - 0.5) < 0.1))
    True
    """
    arr = as_series(x)
    qs = np.asarray(q, dtype=float)
    if np.any(qs == 0):
        raise ValueError("q = 0 is not supported; leave it out of mf_q.")
    windows = dfa_windows(arr.size, n_windows=n_windows, min_window=min_window,
                          max_window=max_window)
    lag, fluct = MFDFA(arr, lag=windows, q=qs, order=int(order))
    slopes = np.polyfit(np.log(lag), np.log(fluct), 1)[0]
    return np.atleast_1d(slopes).astype(float)


def _sigma(x: NDArray, analysis: AnalysisSettings) -> float:
    return float(gaussian_fit(local_holder_exponents(x, **analysis.holder_kwargs(x.size)).h,
                              bin_width=analysis.bin_width).sigma)


def multifractal_statistics(x: ArrayLike, *, sigma: float | None = None,
                            settings: MultifractalSettings = MultifractalSettings(),
                            analysis: AnalysisSettings = AnalysisSettings(),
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
    >>> row = multifractal_statistics(x, rng=np.random.default_rng(3))
    >>> bool(abs(row["c2"]) < 0.06), bool(abs(row["delta_h"]) < 0.15)
    (True, True)
    """
    arr = as_series(x, min_len=16)
    logl = _log_leaders(arr, settings.wavelet, settings.gamint)
    octaves = _octaves(logl, settings.j1, settings.j2, settings.min_leaders)
    lc = log_cumulants(arr, octaves=octaves, wavelet=settings.wavelet,
                       gamint=settings.gamint)
    row: dict[str, float] = {f"c{m + 1}": float(lc.c[m, 0]) for m in range(3)}
    row.update({"j1": octaves[0], "j2": octaves[1]})
    tail = (1.0 - settings.ci) / 2.0
    if rng is not None:
        boot = _bootstrap_cumulants(logl, octaves, n_boot=settings.n_boot,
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
                      settings: MultifractalSettings = MultifractalSettings(),
                      analysis: AnalysisSettings = AnalysisSettings(),
                      kinds: Sequence[str] | None = None) -> dict[str, dict[str, NDArray]]:
    """The three statistics on same-length surrogates of a series.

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

    Returns
    -------
    dict
        kind -> {"c2": ..., "delta_h": ..., "sigma": ...}, arrays of shape
        (settings.n_surrogates,).

    Examples
    --------
    >>> x = np.random.default_rng(4).standard_normal(1024)
    >>> s = MultifractalSettings(n_surrogates=3)
    >>> null = multifractal_null(x, h0=-0.5, rng=np.random.default_rng(5), settings=s,
    ...                          kinds=("shuffle",))
    >>> sorted(null["shuffle"]), null["shuffle"]["c2"].shape
    (['c2', 'delta_h', 'sigma'], (3,))
    """
    arr = as_series(x, min_len=16)
    rng = check_rng(rng)
    kinds = tuple(settings.kinds if kinds is None else kinds)
    if not kinds or any(k not in KINDS for k in kinds):
        raise ValueError(f"kinds must be a non-empty subset of {KINDS}, got {kinds!r}.")
    n = check_int("n_surrogates", settings.n_surrogates, minimum=2)
    if octaves is None:
        octaves = _octaves(_log_leaders(arr, settings.wavelet, settings.gamint),
                           settings.j1, settings.j2, settings.min_leaders)
    sd = float(arr.std()) or 1.0
    out = {}
    for kind in kinds:
        if kind == "fgn":
            hurst = fgn_hurst_for(h0)
            sur = [fgn_davies_harte(arr.size, hurst, rng, sigma=sd) for _ in range(n)]
        elif kind == "phase":
            sur = [phase_randomized(arr, rng) for _ in range(n)]
        else:
            sur = [shuffled(arr, rng) for _ in range(n)]
        mat = np.column_stack(sur)
        c2 = log_cumulants(mat, octaves=octaves, wavelet=settings.wavelet,
                           gamint=settings.gamint, n_cumul=2).c[1]
        qs = np.asarray(settings.q)
        kw = settings.mfdfa_kwargs(arr.size)
        dh = []
        for s in sur:
            h = mfdfa_exponents(s, **kw)
            dh.append(h[np.argmin(qs)] - h[np.argmax(qs)])
        out[kind] = {"c2": np.asarray(c2, dtype=float), "delta_h": np.array(dh),
                     "sigma": np.array([_sigma(s, analysis) for s in sur])}
    return out


def record_statistics(x: ArrayLike, *, h0: float, sigma: float, rng: np.random.Generator,
                      settings: MultifractalSettings = MultifractalSettings(),
                      analysis: AnalysisSettings = AnalysisSettings()) -> dict[str, float]:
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
    ...                         settings=s)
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
                ci: float = 0.95) -> tuple[float, float, float]:
    """c2's interval: c2 -/+ z * sqrt(bootstrap SD^2 + SD of c2 over fGn surrogates^2).

    The block bootstrap of the leaders alone covers 0 in only 50-70 % of exact fGn series,
    and the fGn spread alone is too narrow for a multifractal (docs/method.md §5); their
    root sum of squares is a conservative combination that covers the truth in the
    tests' ground-truth cases. A NaN ``sd_null`` is ignored.

    Examples
    --------
    >>> [round(v, 3) for v in c2_interval(-0.05, 0.01, 0.02)]
    [-0.094, -0.006, 0.022]
    """
    from scipy.stats import norm

    sd = float(np.hypot(se_boot, 0.0 if np.isnan(sd_null) else sd_null))
    z = float(norm.ppf(0.5 + ci / 2.0))
    return c2 - z * sd, c2 + z * sd, sd


def null_tests(observed: Mapping[str, float],
               null: Mapping[str, Mapping[str, ArrayLike]]) -> dict[str, float]:
    """z-scores and one-sided empirical p-values of each statistic against each null.

    Parameters
    ----------
    observed : mapping
        The observed c2, delta_h and sigma (e.g. :func:`multifractal_statistics`).
    null : mapping
        kind -> statistic -> surrogate values (:func:`multifractal_null`).

    Returns
    -------
    dict
        ``z_<stat>_<kind>`` and ``p_<stat>_<kind>``, in the multifractal direction of
        :data:`DIRECTION`: z > 0 and a small p mean "more multifractal than the null"
        (c2 more negative, delta_h or sigma larger); also ``null_<stat>_<kind>`` (the
        surrogates' mean).

    Examples
    --------
    >>> null = {"phase": {"c2": [0.01, -0.01, 0.0, 0.02], "delta_h": [0.1, 0.2, 0.1, 0.15],
    ...                   "sigma": [0.06, 0.07, 0.065, 0.06]}}
    >>> t = null_tests({"c2": -0.05, "delta_h": 0.1, "sigma": 0.09}, null)
    >>> t["p_c2_phase"], t["p_sigma_phase"], bool(t["z_c2_phase"] > 0)
    (0.2, 0.2, True)
    """
    out = {}
    for kind, stats in null.items():
        for stat, sign in DIRECTION.items():
            values = np.asarray(stats[stat], dtype=float)
            z, p = empirical_test(sign * float(observed[stat]), sign * values)
            out.update({f"null_{stat}_{kind}": float(values.mean()), f"z_{stat}_{kind}": z,
                        f"p_{stat}_{kind}": p})
    return out


def bh_calls(table: pd.DataFrame, kinds: Sequence[str], *,
             alpha: float = 0.05) -> pd.DataFrame:
    """Per-record calls of each estimator, before and after Benjamini-Hochberg.

    A record is called multifractal by an estimator when its statistic beats every null
    in ``kinds`` (an intersection-union test: its p-value is the largest of the
    per-null p-values). The correction runs across all the records of ``table``.

    Parameters
    ----------
    table : DataFrame
        One row per record with the ``p_<stat>_<kind>`` columns of :func:`null_tests`.
    kinds : sequence of str
        The nulls.
    alpha : float
        Level of the raw calls and false-discovery rate of the corrected ones.

    Returns
    -------
    DataFrame
        ``table`` with, per estimator e (:data:`ESTIMATORS`), ``p_<e>`` (the largest
        p), ``q_<e>`` (BH-adjusted), ``mf_<e>_raw`` (p < alpha) and ``mf_<e>``
        (q < alpha).

    Examples
    --------
    >>> t = pd.DataFrame({f"p_{s}_phase": [0.01, 0.5, 0.02] for s in DIRECTION})
    >>> bh_calls(t, ["phase"])["mf_leaders"].tolist()
    [True, False, True]
    """
    from scipy.stats import false_discovery_control  # deferred (package docstring)

    out = table.copy()
    for est, stat in ESTIMATORS.items():
        p = out[[f"p_{stat}_{k}" for k in kinds]].max(axis=1).to_numpy(dtype=float)
        q = false_discovery_control(p, method="bh") if p.size else p
        out[f"p_{est}"] = p
        out[f"q_{est}"] = q
        out[f"mf_{est}_raw"] = p < alpha
        out[f"mf_{est}"] = q < alpha
    return out


def cohort_verdicts(table: pd.DataFrame, groups: Sequence[str]) -> pd.DataFrame:
    """Per condition, the fraction of records each estimator calls multifractal.

    Parameters
    ----------
    table : DataFrame
        :func:`bh_calls` output (with the c2 interval columns ``c2_hi``).
    groups : sequence of str
        Condition columns (e.g. pace, metronome); empty: one row for all records.

    Returns
    -------
    DataFrame
        One row per condition: n, for each estimator ``frac_<e>_raw`` and ``frac_<e>``
        (before / after BH), ``frac_c2_ci`` (c2's own interval below 0), ``agree_raw``
        and ``agree`` (fraction of records on which the three estimators' calls agree),
        and the verdict ``verdict`` ("multifractal" when a majority of records is called
        so by all three estimators after correction, "not multifractal" when no
        estimator calls a majority, else "estimators disagree").

    Examples
    --------
    >>> t = pd.DataFrame({"pace": ["a", "a"], "c2_hi": [-0.01, 0.02],
    ...                   **{f"mf_{e}{s}": [False, False] for e in ESTIMATORS
    ...                      for s in ("", "_raw")}})
    >>> cohort_verdicts(t, ["pace"])[["pace", "n", "frac_c2_ci", "verdict"]].values.tolist()
    [['a', 2, 0.5, 'not multifractal']]
    """
    keys = list(groups)
    grouped = table.groupby(keys, sort=True) if keys else [((), table)]
    rows = []
    for key, grp in grouped:
        key = key if isinstance(key, tuple) else (key,)
        row = dict(zip(keys, key, strict=True))
        row["n"] = len(grp)
        for suffix in ("_raw", ""):
            calls = grp[[f"mf_{e}{suffix}" for e in ESTIMATORS]].to_numpy(dtype=bool)
            for i, est in enumerate(ESTIMATORS):
                row[f"frac_{est}{suffix}"] = float(calls[:, i].mean())
            row[f"agree{suffix}"] = float((calls.all(axis=1) | ~calls.any(axis=1)).mean())
        row["frac_c2_ci"] = float((grp["c2_hi"] < 0).mean())
        fracs = [row[f"frac_{e}"] for e in ESTIMATORS]
        all3 = float(grp[[f"mf_{e}" for e in ESTIMATORS]].all(axis=1).mean())
        row["verdict"] = ("multifractal" if all3 > 0.5 else "not multifractal"
                          if max(fracs) <= 0.5 else "estimators disagree")
        rows.append(row)
    return pd.DataFrame(rows)


def mrw_increments(n: int, lam2: float, rng: np.random.Generator, *, hurst: float = 0.5,
                   integral_scale: int | None = None) -> NDArray[np.float64]:
    """Increments of a multifractal random walk (Bacry, Delour & Muzy), a known multifractal.

    Parameters
    ----------
    n : int
        Number of increments.
    lam2 : float
        Intermittency lambda^2 >= 0: the walk has zeta(q) = (H + lam2) q - lam2 q^2 / 2
        for H = 0.5, hence log-cumulants c1 = H + lam2 and c2 = -lam2 (lam2 = 0: fGn).
    rng : numpy.random.Generator
        Source of randomness.
    hurst : float
        Hurst exponent of the Gaussian factor (fGn; 0.5 = white).
    integral_scale : int, optional
        Correlation length L of the log-volatility (default n).

    Returns
    -------
    x : NDArray, shape (n,)
        eps_k exp(omega_k): eps fGn(H); omega Gaussian with covariance
        lam2 ln(L / (|k| + 1)) for |k| < L (0 beyond) and mean -Var(omega), drawn by
        circulant embedding (negative eigenvalues of the truncated log kernel, small,
        are set to 0).

    Examples
    --------
    >>> x = mrw_increments(4096, 0.08, np.random.default_rng(0))
    >>> bool(log_cumulants(x).c[1, 0] < -0.03)
    True
    """
    n = check_int("n", n, minimum=2)
    if not (np.isfinite(lam2) and lam2 >= 0):
        raise ValueError(f"lam2 must be >= 0, got {lam2!r}.")
    rng = check_rng(rng)
    scale = n if integral_scale is None else check_int("integral_scale", integral_scale)
    eps = fgn_davies_harte(n, hurst, rng)
    if lam2 == 0:
        return eps
    k = np.arange(n + 1, dtype=float)
    cov = np.where(k < scale, lam2 * np.log(scale / (k + 1.0)), 0.0)
    row = np.concatenate([cov, cov[-2:0:-1]])
    lam = np.clip(np.fft.fft(row).real, 0.0, None)
    z = rng.standard_normal(row.size) + 1j * rng.standard_normal(row.size)
    omega = np.fft.fft(np.sqrt(lam / row.size) * z).real[:n]
    return eps * np.exp(omega - cov[0])
