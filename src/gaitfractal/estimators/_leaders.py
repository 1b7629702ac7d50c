"""Wavelet-leader log-cumulants (Wendt, Abry & Jaffard), vectorised over many series.

The leaders come from ``pymultifracs``; the cumulants, their regression over octaves and
a block bootstrap of their intervals are computed here, vectorised over many series at
once (pymultifracs' own ``mfa`` costs about 0.4 s per call and its bootstrap a numba
compilation per process; :func:`log_cumulants` gives the same numbers as
``mfa(..., R=1)``, which the tests check). c2 = 0 for a monofractal, c2 < 0 for a
multifractal (docs/method.md §5).

References
----------
H. Wendt, P. Abry, S. Jaffard, IEEE Signal Process. Mag. 24, 38 (2007).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pymultifracs import wavelet_analysis

from gaitfractal._validation import check_int

__all__ = ["LogCumulants", "bootstrap_cumulants", "fit_octaves", "log_cumulants",
           "log_leaders"]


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


def log_leaders(x: NDArray, wavelet: str, gamint: float) -> dict[int, NDArray]:
    """ln(wavelet leaders) per octave, shape (n_j, n_series), NaN where undefined."""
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


def fit_octaves(logl: Mapping[int, NDArray], j1: int, j2: int,
                min_leaders: int) -> tuple[int, int]:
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


def log_cumulants(x: ArrayLike, *, wavelet: str, gamint: float, j1: int | None = None,
                  j2: int | None = None, min_leaders: int | None = None, n_cumul: int = 3,
                  octaves: tuple[int, int] | None = None) -> LogCumulants:
    """Wavelet-leader log-cumulants c1..c3 of one series or of the columns of a matrix.

    Parameters
    ----------
    x : array_like, shape (N,) or (N, n_series)
        The series (noises; ``gamint`` integrates them).
    wavelet : str
        Daubechies wavelet (pywt name; config ``mf_wavelet``).
    gamint : float
        Fractional integration order (pymultifracs raises for noises with gamint < 1).
    j1, j2 : int
        Octaves of the fit (without ``octaves``); ``j2`` is lowered to the coarsest octave
        whose every series has at least ``min_leaders`` leaders, and j1 then lowered if
        fewer than three octaves remain (the octaves used are returned).
    min_leaders : int
        Fewest leaders an octave of the fit may have (without ``octaves``).
    n_cumul : {1, 2, 3}
        Number of log-cumulants.
    octaves : (int, int), optional
        Use exactly these octaves (e.g. those of the observed series, for its surrogates)
        instead of choosing them from ``j1``, ``j2`` and ``min_leaders``.

    Returns
    -------
    LogCumulants
        ``c[m - 1]`` is c_m: the least-squares slope of the m-th cumulant of ln(leaders)
        against the octave j, over ln 2 (unweighted, as ``pymultifracs.mfa``'s default).

    Examples
    --------
    >>> from gaitfractal.estimators.surrogates import fgn_davies_harte
    >>> from gaitfractal.settings import MultifractalSettings
    >>> x = fgn_davies_harte(2048, 0.7, np.random.default_rng(0))
    >>> lc = log_cumulants(x, **MultifractalSettings().leader_kwargs())
    >>> lc.octaves, bool(abs(lc.c[0, 0] - 0.7) < 0.1), bool(abs(lc.c[1, 0]) < 0.06)
    ((3, 7), True, True)
    """
    arr = np.asarray(x, dtype=float)
    if arr.ndim not in (1, 2) or not np.isfinite(arr).all():
        raise ValueError("x must be a finite 1-d series or a 2-d matrix of series (columns).")
    n_cumul = check_int("n_cumul", n_cumul)
    if n_cumul > 3:
        raise ValueError(f"n_cumul must be 1, 2 or 3, got {n_cumul}.")
    if octaves is None and None in (j1, j2, min_leaders):
        raise ValueError("give either octaves or all of j1, j2 and min_leaders.")
    logl = log_leaders(arr, wavelet, gamint)
    lo, hi = octaves if octaves is not None else fit_octaves(logl, j1, j2, min_leaders)
    js = np.arange(lo, hi + 1)
    cum = np.stack([_cumulants(logl[j], n_cumul) for j in js], axis=1)
    return LogCumulants(_slopes(js.astype(float), cum), (int(lo), int(hi)), cum)


def bootstrap_cumulants(logl: Mapping[int, NDArray], octaves: tuple[int, int], *,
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
