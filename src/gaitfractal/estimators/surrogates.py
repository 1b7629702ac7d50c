"""Monofractal surrogates and the width test for multifractality (docs/method.md §5).

A Gaussian-fit width sigma of the local Hölder exponents is only evidence of
multifractality if it exceeds the width found in same-length monofractal series. This
module makes three kinds of surrogates: exact fractional Gaussian noise (fGn) with the
series' own h0 (Davies-Harte), phase-randomised copies (same amplitude spectrum, hence
same linear correlations) and shuffled copies (same values, no correlations); it measures
their widths; :func:`~gaitfractal.estimators.stats.empirical_test` compares the observed
width with that null distribution.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gaitfractal._validation import as_series, check_int, check_rng
from gaitfractal.estimators.histograms import gaussian_fit
from gaitfractal.estimators.holder import local_holder_exponents
from gaitfractal.settings import AnalysisSettings
from gaitfractal.vocabulary import SURROGATE_KINDS

__all__ = [
    "HURST_CLIP",
    "KIND_LABELS",
    "fgn_autocovariance",
    "fgn_davies_harte",
    "fgn_hurst_for",
    "mrw_increments",
    "phase_randomised",
    "shuffled",
    "surrogate_widths",
]

#: The Hurst exponent of fGn surrogates, h0 + 1, is clipped into this closed interval.
HURST_CLIP = (0.01, 0.99)
#: The name of each kind of surrogate (:data:`gaitfractal.vocabulary.SURROGATE_KINDS`) in
#: tables and figures.
KIND_LABELS = {"fgn": "fGn", "phase": "phase-randomised", "shuffle": "shuffled"}


def fgn_autocovariance(lags: ArrayLike, hurst: float, *, sigma: float = 1.0) -> NDArray:
    """Autocovariance of fractional Gaussian noise.

    Parameters
    ----------
    lags : array_like of int
        Lags k, in samples.
    hurst : float
        Hurst exponent, 0 < H < 1.
    sigma : float, default 1.0
        Standard deviation of the noise.

    Returns
    -------
    gamma : NDArray, same shape as ``lags``
        sigma^2 / 2 (|k+1|^2H - 2|k|^2H + |k-1|^2H).
    """
    k = np.abs(np.asarray(lags, dtype=float))
    two_h = 2.0 * hurst
    return 0.5 * sigma**2 * ((k + 1) ** two_h - 2 * k**two_h + np.abs(k - 1) ** two_h)


def fgn_davies_harte(
    n: int, hurst: float, rng: np.random.Generator, *, sigma: float = 1.0
) -> NDArray[np.float64]:
    """Exact fractional Gaussian noise by circulant embedding (Davies-Harte).

    Parameters
    ----------
    n : int
        Number of samples (>= 1).
    hurst : float
        Hurst exponent, 0 < H < 1 (H = 0.5 is white noise).
    rng : numpy.random.Generator
        Source of randomness.
    sigma : float, default 1.0
        Standard deviation of each sample (> 0).

    Returns
    -------
    x : NDArray, shape (n,)
        Zero-mean stationary Gaussian series with the fGn autocovariance exactly.

    Notes
    -----
    The first row c = (g_0, ..., g_n, g_{n-1}, ..., g_1) of a 2n x 2n circulant matrix
    embeds the autocovariance g_k; its eigenvalues are lambda = FFT(c). With Z complex
    standard normal, Re FFT(sqrt(lambda / 2n) Z)[:n] has covariance exactly g. For fGn
    the eigenvalues are non-negative for every 0 < H < 1; a negative eigenvalue (beyond
    round-off) raises an error rather than being silently clipped.
    """
    n = check_int("n", n)
    if not (isinstance(hurst, int | float | np.floating) and 0.0 < hurst < 1.0):
        raise ValueError(
            f"hurst must satisfy 0 < hurst < 1, got {hurst!r}; "
            "for a noise with exponent h use hurst = h + 1."
        )
    if not (np.isfinite(sigma) and sigma > 0):
        raise ValueError(f"sigma must be positive and finite, got {sigma!r}.")
    rng = check_rng(rng)
    if n == 1:
        return sigma * rng.standard_normal(1)
    g = fgn_autocovariance(np.arange(n + 1), hurst, sigma=sigma)
    row = np.concatenate([g, g[-2:0:-1]])
    m = row.size  # 2n
    lam = np.fft.fft(row).real
    tol = 1e-10 * np.abs(lam).max()
    if lam.min() < -tol:
        raise ValueError(
            f"circulant embedding has a negative eigenvalue {lam.min():.3g} for "
            f"hurst={hurst}, n={n}; the Davies-Harte method does not apply here."
        )
    lam = np.clip(lam, 0.0, None)
    z = rng.standard_normal(m) + 1j * rng.standard_normal(m)
    return np.fft.fft(np.sqrt(lam / m) * z).real[:n]


def phase_randomised(x: ArrayLike, rng: np.random.Generator) -> NDArray[np.float64]:
    """Surrogate with the same amplitude spectrum and random Fourier phases.

    Parameters
    ----------
    x : array_like, shape (N,)
        Series.
    rng : numpy.random.Generator
        Source of randomness.

    Returns
    -------
    y : NDArray, shape (N,)
        |rfft(y)| == |rfft(x)|, with uniform random phases at every frequency except DC
        and (for even N) Nyquist, which stay real and unchanged. So y has the mean,
        variance and periodogram (hence circular autocovariance) of x.
    """
    arr = as_series(x, min_len=2)
    rng = check_rng(rng)
    spec = np.fft.rfft(arr)
    phases = rng.uniform(0.0, 2.0 * np.pi, spec.size)
    phases[0] = 0.0
    if arr.size % 2 == 0:
        phases[-1] = 0.0
    return np.fft.irfft(spec * np.exp(1j * phases), n=arr.size)


def shuffled(x: ArrayLike, rng: np.random.Generator) -> NDArray[np.float64]:
    """Random permutation of the series (same values, correlations destroyed).

    Parameters
    ----------
    x : array_like, shape (N,)
        Series.
    rng : numpy.random.Generator
        Source of randomness.

    Returns
    -------
    y : NDArray, shape (N,)
    """
    return check_rng(rng).permutation(as_series(x, min_len=2))


def fgn_hurst_for(h0: float) -> float:
    """Hurst exponent of the fGn surrogate for a series with exponent h0.

    Returns h0 + 1 clipped into :data:`HURST_CLIP` = [0.01, 0.99]: fGn only exists for
    0 < H < 1, so a series with h0 <= -1 or h0 >= 0 (1/f-like or non-stationary) is
    compared with the nearest admissible fGn, and that surrogate's h0 differs from the
    observed one.
    """
    if not np.isfinite(h0):
        raise ValueError(f"h0 must be finite, got {h0!r}.")
    return float(np.clip(h0 + 1.0, *HURST_CLIP))


def surrogate_widths(
    x: ArrayLike,
    *,
    h0: float,
    n_surrogates: int,
    rng: np.random.Generator,
    kinds: Sequence[str],
    settings: AnalysisSettings,
) -> dict[str, NDArray[np.float64]]:
    """Gaussian-fit widths of the Hölder exponents of same-length surrogates.

    Parameters
    ----------
    x : array_like, shape (N,)
        The observed series.
    h0 : float
        Its fitted h0 (sets the fGn surrogates' Hurst exponent, see :func:`fgn_hurst_for`).
    n_surrogates : int
        Surrogates per kind (config ``surrogates_n``).
    rng : numpy.random.Generator
        Source of randomness (surrogates are drawn kind by kind, in ``kinds`` order).
    kinds : sequence of {"fgn", "phase", "shuffle"}
        "fgn": Davies-Harte fGn with H = clip(h0 + 1, 0.01, 0.99) and the SD of x;
        "phase": :func:`phase_randomised` copies of x; "shuffle": :func:`shuffled` copies.
    settings : AnalysisSettings
        The estimator settings of the observed series (the surrogates are analysed
        exactly as it is).

    Returns
    -------
    widths : dict of str to NDArray
        For each kind k: ``widths[k]`` the fitted sigma, shape (n_surrogates,), and
        ``widths[k + "_h0"]`` the fitted h0, shape (n_surrogates,). With "fgn" also
        ``widths["fgn_hurst"]``, a 0-d array holding the Hurst exponent used.
    """
    arr = as_series(x, min_len=2)
    rng = check_rng(rng)
    n_surrogates = check_int("n_surrogates", n_surrogates)
    kinds = tuple(kinds)
    bad = [k for k in kinds if k not in SURROGATE_KINDS]
    if bad or not kinds:
        raise ValueError(f"kinds must be a non-empty subset of {SURROGATE_KINDS}, "
                         f"got {kinds!r}.")
    hurst = fgn_hurst_for(h0) if "fgn" in kinds else None
    sd = float(arr.std()) or 1.0
    makers = {
        "fgn": lambda: fgn_davies_harte(arr.size, hurst, rng, sigma=sd),
        "phase": lambda: phase_randomised(arr, rng),
        "shuffle": lambda: shuffled(arr, rng),
    }
    out: dict[str, NDArray[np.float64]] = {}
    holder_kwargs = settings.holder_kwargs(arr.size)
    for kind in kinds:
        fits = [
            gaussian_fit(local_holder_exponents(makers[kind](), **holder_kwargs).h,
                         bin_width=settings.bin_width)
            for _ in range(n_surrogates)
        ]
        out[kind] = np.array([f.sigma for f in fits])
        out[kind + "_h0"] = np.array([f.h0 for f in fits])
    if hurst is not None:
        out["fgn_hurst"] = np.array(hurst)
    return out


def mrw_increments(eps: NDArray[np.float64], lam2: float, rng: np.random.Generator, *,
                   integral_scale: int | None = None) -> NDArray[np.float64]:
    """Increments of a multifractal random walk (Bacry, Delour & Muzy), a known multifractal.

    A ground truth of the multifractality check (docs/method.md §5; E. Bacry, J. Delour,
    J.-F. Muzy, Phys. Rev. E 64, 026103 (2001)).

    Parameters
    ----------
    eps : NDArray, shape (n,)
        The Gaussian factor, n >= 2: fGn of Hurst exponent H (e.g.
        :func:`gaitfractal.estimators.fgn_davies_harte`; H = 0.5, white, for the walk
        of the reference).
    lam2 : float
        Intermittency lambda^2 >= 0: for H = 0.5 the walk has zeta(q) = (H + lam2) q -
        lam2 q^2 / 2, hence log-cumulants c1 = H + lam2 and c2 = -lam2 (lam2 = 0: eps).
    rng : numpy.random.Generator
        Source of the log-volatility.
    integral_scale : int, optional
        Correlation length L of the log-volatility (default n).

    Returns
    -------
    x : NDArray, shape (n,)
        eps_k exp(omega_k): omega Gaussian with covariance lam2 ln(L / (|k| + 1)) for
        |k| < L (0 beyond) and mean -Var(omega), drawn by circulant embedding (negative
        eigenvalues of the truncated log kernel, small, are set to 0).

    Examples
    --------
    >>> from gaitfractal.estimators import log_cumulants
    >>> from gaitfractal.settings import MultifractalSettings
    >>> rng = np.random.default_rng(0)
    >>> x = mrw_increments(fgn_davies_harte(4096, 0.5, rng), 0.08, rng)
    >>> bool(log_cumulants(x, **MultifractalSettings().leader_kwargs()).c[1, 0] < -0.03)
    True
    """
    eps = np.asarray(eps, dtype=float)
    if eps.ndim != 1 or eps.size < 2 or not np.isfinite(eps).all():
        raise ValueError(f"eps must be a finite 1-d series of at least 2 values, got shape "
                         f"{eps.shape}.")
    if not (np.isfinite(lam2) and lam2 >= 0):
        raise ValueError(f"lam2 must be >= 0, got {lam2!r}.")
    if not isinstance(rng, np.random.Generator):
        raise ValueError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}.")
    n = eps.size
    scale = n if integral_scale is None else integral_scale
    if isinstance(scale, bool) or not isinstance(scale, int | np.integer) or scale < 1:
        raise ValueError(f"integral_scale must be a positive integer, got {integral_scale!r}.")
    if lam2 == 0:
        return eps
    k = np.arange(n + 1, dtype=float)
    cov = np.where(k < scale, lam2 * np.log(scale / (k + 1.0)), 0.0)
    row = np.concatenate([cov, cov[-2:0:-1]])
    lam = np.clip(np.fft.fft(row).real, 0.0, None)
    z = rng.standard_normal(row.size) + 1j * rng.standard_normal(row.size)
    omega = np.fft.fft(np.sqrt(lam / row.size) * z).real[:n]
    return eps * np.exp(omega - cov[0])
