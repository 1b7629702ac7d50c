"""Histograms of local exponents and their Gaussian fits (docs/method.md §2).

The paper summarises the local Hölder exponents of a series by the Gaussian fitted to
their normalised histogram (mean h0, width sigma); a cohort curve is the average of the
subjects' normalised histograms on a common bin grid, fitted the same way.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gaitfractal._validation import as_finite, check_positive

__all__ = [
    "GaussianFit",
    "cohort_histogram",
    "fit_gaussian_histogram",
    "gaussian_fit",
    "histogram",
]

#: Minimum number of exponents accepted by :func:`gaussian_fit`.
_MIN_VALUES = 10


@dataclass(frozen=True, eq=False)
class GaussianFit:
    """Gaussian fitted to the normalised histogram of exponents.

    Attributes
    ----------
    h0 : float
        Fitted mean of the Gaussian.
    sigma : float
        Fitted standard deviation of the Gaussian (positive).
    mean : float
        Sample mean of the values.
    sd : float
        Sample standard deviation of the values (ddof=1).
    n : int
        Number of values.
    centers : NDArray, shape (n_bins,)
        Bin centres of the histogram that was fitted.
    density : NDArray, shape (n_bins,)
        Histogram normalised to unit area on those bins.
    bin_width : float
        Bin width used.
    """

    h0: float
    sigma: float
    mean: float
    sd: float
    n: int
    centers: NDArray[np.float64]
    density: NDArray[np.float64]
    bin_width: float


def _check_bin_width(bin_width: float) -> float:
    bw = check_positive("bin_width", bin_width, "use 0.01-0.02")
    if not np.isfinite(bw):
        raise ValueError(f"bin_width must be finite, got {bin_width!r}; use 0.01-0.02.")
    return bw


def _aligned_edges(lo: float, hi: float, bin_width: float, extra: int = 0) -> NDArray:
    k_lo = int(np.floor(lo / bin_width)) - extra
    k_hi = int(np.floor(hi / bin_width)) + 1 + extra
    return np.arange(k_lo, k_hi + 1) * bin_width


def histogram(
    h: ArrayLike, *, bin_width: float | None = None, edges: ArrayLike | None = None
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Histogram normalised to unit area.

    Parameters
    ----------
    h : array_like
        Values (flattened).
    bin_width : float, optional
        Bin width: the edges are the multiples of ``bin_width`` covering the data.
    edges : array_like, optional
        Explicit increasing bin edges, instead of ``bin_width`` (give one of the two).
        Values outside are ignored for the counts, and the density is normalised over the
        given bins.

    Returns
    -------
    centers : NDArray, shape (n_bins,)
    density : NDArray, shape (n_bins,)
        Counts / (total counts * bin width); integrates to 1 over the bins.
    """
    arr = as_finite(h, "h")
    if (bin_width is None) == (edges is None):
        raise ValueError("give one of bin_width and edges.")
    if edges is None:
        e = _aligned_edges(arr.min(), arr.max(), _check_bin_width(bin_width))
    else:
        e = np.asarray(edges, dtype=float)
        if e.ndim != 1 or e.size < 2 or np.any(np.diff(e) <= 0):
            raise ValueError("edges must be a 1-D strictly increasing array of >= 2 values.")
    counts, e = np.histogram(arr, bins=e)
    total = counts.sum()
    if total == 0:
        raise ValueError("no values of h fall inside edges; widen the edges.")
    density = counts / (total * np.diff(e))
    return 0.5 * (e[:-1] + e[1:]), density


def cohort_histogram(
    hs: Sequence[ArrayLike], *, bin_width: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Average of per-series normalised histograms on a common bin grid.

    Parameters
    ----------
    hs : sequence of array_like
        One array of exponents per series (subject).
    bin_width : float
        Bin width (config ``holder_bin_width``); the edges are multiples of ``bin_width``
        covering all values.

    Returns
    -------
    centers : NDArray, shape (n_bins,)
    density : NDArray, shape (n_bins,)
        Mean of the per-series unit-area densities (each series weighs equally), so it
        also has unit area.
    """
    bw = _check_bin_width(bin_width)
    arrays = [as_finite(h, f"hs[{i}]") for i, h in enumerate(hs)]
    if not arrays:
        raise ValueError("hs is empty; pass at least one array of exponents.")
    lo = min(a.min() for a in arrays)
    hi = max(a.max() for a in arrays)
    edges = _aligned_edges(lo, hi, bw)
    dens = [histogram(a, edges=edges)[1] for a in arrays]
    return 0.5 * (edges[:-1] + edges[1:]), np.mean(dens, axis=0)


def _gauss(x: NDArray, mu: float, sigma: float) -> NDArray:
    return np.exp(-0.5 * ((x - mu) / sigma) ** 2) / (np.sqrt(2 * np.pi) * np.abs(sigma))


def fit_gaussian_histogram(centers: ArrayLike, density: ArrayLike) -> tuple[float, float]:
    """Least-squares fit of a unit-area Gaussian to a normalised histogram.

    Parameters
    ----------
    centers : array_like, shape (n_bins,)
        Bin centres (>= 3 bins).
    density : array_like, shape (n_bins,)
        Normalised density at the centres (non-negative, not all zero).

    Returns
    -------
    h0 : float
        Fitted mean.
    sigma : float
        Fitted standard deviation (> 0).

    Notes
    -----
    ``scipy.optimize.curve_fit`` of exp(-(x-h0)^2 / (2 sigma^2)) / (sqrt(2 pi) sigma),
    started from the density-weighted mean and SD of the histogram (the SD floored at
    a quarter of the bin spacing).
    """
    c = np.asarray(centers, dtype=float)
    d = np.asarray(density, dtype=float)
    if c.ndim != 1 or c.shape != d.shape:
        raise ValueError(
            f"centers and density must be 1-D of equal length, got {c.shape}, {d.shape}."
        )
    if c.size < 3:
        raise ValueError(
            f"need at least 3 bins to fit a Gaussian, got {c.size}; "
            "use a smaller bin width or pad with empty bins."
        )
    if not (np.all(np.isfinite(c)) and np.all(np.isfinite(d))) or np.any(d < 0) or d.sum() == 0:
        raise ValueError("density must be finite, non-negative and not all zero.")
    w = d / d.sum()
    mu0 = float(np.sum(w * c))
    spacing = float(np.min(np.diff(np.sort(c))))
    sd0 = max(float(np.sqrt(np.sum(w * (c - mu0) ** 2))), spacing / 4)
    # imported here: scipy.optimize costs about half a second, which the jobs that only
    # read histograms (the figures) need not pay
    from scipy.optimize import OptimizeWarning, curve_fit

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", OptimizeWarning)  # covariance is not used
            popt, _ = curve_fit(_gauss, c, d, p0=(mu0, sd0), maxfev=5000)
    except RuntimeError as exc:
        raise RuntimeError(f"Gaussian fit to the histogram did not converge: {exc}") from exc
    return float(popt[0]), float(abs(popt[1]))


def gaussian_fit(h: ArrayLike, *, bin_width: float) -> GaussianFit:
    """Fit a Gaussian to the normalised histogram of exponents.

    Parameters
    ----------
    h : array_like
        Exponents (at least 10 finite values, not all equal).
    bin_width : float
        Histogram bin width (the paper uses 0.01-0.02; config ``holder_bin_width``).

    Returns
    -------
    GaussianFit
        Fitted h0 and sigma, sample mean and SD (ddof=1), n, and the histogram fitted.

    Notes
    -----
    The histogram uses edges at multiples of ``bin_width`` covering the data plus one
    empty bin on each side, which anchors the tails of the fit.
    """
    arr = as_finite(h, "h")
    bw = _check_bin_width(bin_width)
    if arr.size < _MIN_VALUES:
        raise ValueError(
            f"h has {arr.size} values; a Gaussian fit needs at least {_MIN_VALUES} "
            "(use a longer series or a smaller s_lo)."
        )
    if np.ptp(arr) == 0:
        raise ValueError(f"all {arr.size} values of h equal {arr[0]}; no width to fit.")
    edges = _aligned_edges(arr.min(), arr.max(), bw, extra=1)
    centers, density = histogram(arr, edges=edges)
    h0, sigma = fit_gaussian_histogram(centers, density)
    return GaussianFit(
        h0=h0,
        sigma=sigma,
        mean=float(arr.mean()),
        sd=float(arr.std(ddof=1)),
        n=int(arr.size),
        centers=centers,
        density=density,
        bin_width=bw,
    )

