"""Local effective Hölder exponents by Struzik's mean-field wavelet estimator.

Implements docs/method.md §2: an L1-normalised Mexican-hat continuous wavelet transform
(CWT), its modulus maxima, the bounding of the maxima, the mean-field scaling fit and the
local effective exponents at a small scale. The Gaussian fit of their histogram is in
:mod:`gaitfractal.estimators.histograms`.

Notation: for a noise with Hurst exponent H the exponents sit near h = H - 1 (white noise
h = -0.5, 1/f noise h = 0). The transform is applied to the series itself, not to its
integral.

References
----------
Z. R. Struzik, Fractals 8, 163 (2000); N. Scafetta, L. Griffin and B. J. West, Physica A
328, 561 (2003); B. J. West and N. Scafetta, Phys. Rev. E 67, 051917 (2003).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import scipy.fft
from numpy.typing import ArrayLike, NDArray

from gaitfractal._validation import as_series, check_positive

__all__ = [
    "HolderResult",
    "cwt_mexican_hat",
    "local_holder_exponents",
    "log_scales",
    "modulus_maxima",
]

#: Reflection padding on each side, in units of the largest scale. The Mexican hat has
#: decayed to |psi(8)| ~ 8e-13 there, so the padded FFT equals the padded direct sum.
_PAD_FACTOR = 8.0
#: Relative tolerance used when matching scales to s_lo and to the fit range.
_SCALE_RTOL = 1e-9


@dataclass(frozen=True, eq=False)
class HolderResult:
    """Local effective Hölder exponents of one series.

    Attributes
    ----------
    h : NDArray, shape (n_h,)
        Local effective exponents, one per surviving modulus maximum at scale ``s_lo``,
        ordered by position.
    positions : NDArray of int, shape (n_h,)
        Sample indices (0-based) of those maxima.
    hbar : float
        Mean-field exponent: slope of ln M(s) against ln s over ``fit_range``.
    intercept : float
        Intercept C of that fit (natural logarithms).
    scales : NDArray, shape (n_scales,)
        Scales of the transform, in samples; ``scales[0] == s_lo``.
    mean_field : NDArray, shape (n_scales,)
        M(s) = sqrt(Z(s, 2) / Z(s, 0)); NaN where no maximum survived.
    n_maxima : NDArray of int, shape (n_scales,)
        Number of surviving (bounded, outside the cone of influence) maxima per scale.
    n : int
        Length of the series, in samples (the reference scale N).
    s_lo : float
        Small scale at which the local exponents are evaluated, in samples.
    fit_range : tuple of float
        (low, high) scale range of the mean-field fit, in samples.
    voices : int
        Scales per octave.
    slope_bound : float
        Bound on |d ln|W| / d ln s| used to keep a maximum.
    coi : float
        Cone-of-influence factor: maxima within ``coi * s`` samples of an end were dropped.
    """

    h: NDArray[np.float64]
    positions: NDArray[np.intp]
    hbar: float
    intercept: float
    scales: NDArray[np.float64]
    mean_field: NDArray[np.float64]
    n_maxima: NDArray[np.intp]
    n: int
    s_lo: float
    fit_range: tuple[float, float]
    voices: int
    slope_bound: float
    coi: float


# --------------------------------------------------------------------------------------
# Wavelet transform
# --------------------------------------------------------------------------------------


def _as_scales(scales: ArrayLike) -> NDArray[np.float64]:
    s = np.atleast_1d(np.asarray(scales, dtype=float))
    if s.ndim != 1 or s.size == 0:
        raise ValueError(f"scales must be a non-empty 1-D sequence, got shape {s.shape}.")
    if not np.all(np.isfinite(s)) or np.any(s <= 0):
        raise ValueError(f"scales must be finite and positive, got {s}; use e.g. log_scales().")
    return s


@functools.lru_cache(maxsize=16)
def _filter_bank(scales: tuple[float, ...], length: int) -> NDArray[np.float64]:
    """The Mexican hat's filter bank psi_hat(s w) on an FFT of ``length`` (read-only).

    Cached: a record's surrogates and a design's series of one length share it, and it
    costs more than the transform it multiplies (about 3 of 6 ms at N = 3000).
    """
    s = np.asarray(scales)
    sw = s[:, None] * (2.0 * np.pi * np.arange(length // 2 + 1) / length)[None, :]
    bank = np.sqrt(2.0 * np.pi) * sw**2 * np.exp(-0.5 * sw**2)
    bank.setflags(write=False)
    return bank


def cwt_mexican_hat(x: ArrayLike, scales: ArrayLike) -> NDArray[np.float64]:
    """L1-normalised Mexican-hat continuous wavelet transform, computed by FFT.

    Parameters
    ----------
    x : array_like, shape (N,)
        Evenly sampled series. Its mean is removed before the transform.
    scales : array_like, shape (n_scales,)
        Positive scales, in samples.

    Returns
    -------
    W : NDArray, shape (n_scales, N)
        ``W[i, b]`` = (1/s_i) sum_t x[t] psi((t - b) / s_i), with
        psi(t) = (1 - t^2) exp(-t^2 / 2).

    Notes
    -----
    The mean-removed series is reflected (``numpy.pad`` mode ``"symmetric"``) by
    ``ceil(8 * max(scales))`` samples on each side and zero-filled to a fast FFT length.
    One real FFT of the padded series is multiplied by the filter bank
    psi_hat(s w) = sqrt(2 pi) (s w)^2 exp(-(s w)^2 / 2), w = 2 pi k / L, and inverted.
    Because psi_hat is sampled rather than the sampled wavelet transformed, the result
    differs from the direct sum by spectral aliasing of order psi_hat(2 pi s): about
    1e-7 of max|W| at s = 2, but several per cent at s = 1.

    Compared with ``pywt.cwt(x, scales, "mexh")`` (L2-normalised, wavelet
    2 / (sqrt(3) pi^(1/4)) (1 - t^2) exp(-t^2/2)):
    ``pywt_coef / sqrt(s) ~= 2 / (sqrt(3) pi^(1/4)) * W`` (constant 0.8673, same sign) away
    from the ends, up to pywt's discretisation of the integrated wavelet.

    Example
    -------
    >>> W = cwt_mexican_hat(np.random.default_rng(0).standard_normal(512), [2.0, 4.0])
    >>> W.shape
    (2, 512)
    """
    arr = as_series(x)
    s = _as_scales(scales)
    n = arr.size
    pad = int(np.ceil(_PAD_FACTOR * s.max()))
    padded = np.pad(arr - arr.mean(), pad, mode="symmetric")
    length = scipy.fft.next_fast_len(padded.size, real=True)
    spectrum = scipy.fft.rfft(padded, n=length)
    bank = _filter_bank(tuple(s.tolist()), length)
    out = scipy.fft.irfft(bank * spectrum[None, :], n=length, axis=-1)
    return np.ascontiguousarray(out[:, pad : pad + n])


def log_scales(s_min: float, s_max: float, voices: int) -> NDArray[np.float64]:
    """Logarithmically spaced scales with ``voices`` scales per octave.

    Parameters
    ----------
    s_min, s_max : float
        Smallest and largest scale, in samples (0 < s_min <= s_max).
    voices : int
        Scales per octave (>= 1).

    Returns
    -------
    scales : NDArray, shape (n_scales,)
        ``s_min * 2 ** (k / voices)`` for k = 0, 1, ... while the value is <= s_max
        (within a relative 1e-9). ``s_max`` itself appears only if it lies on that grid.
    """
    if isinstance(voices, bool) or not isinstance(voices, int | np.integer) or voices < 1:
        raise ValueError(f"voices must be a positive integer, got {voices!r}; try voices=8.")
    if not (np.isfinite(s_min) and np.isfinite(s_max)) or not 0 < s_min <= s_max:
        raise ValueError(
            f"need 0 < s_min <= s_max, got s_min={s_min!r}, s_max={s_max!r}; "
            "pass the smallest scale first."
        )
    n_oct = np.log2(s_max / s_min)
    k = np.arange(int(np.floor(voices * n_oct + _SCALE_RTOL)) + 1)
    return s_min * 2.0 ** (k / voices)


def modulus_maxima(W: ArrayLike) -> NDArray[np.bool_]:
    """Local maxima of |W| along the position axis, for each scale.

    Parameters
    ----------
    W : array_like, shape (n_scales, N)
        Wavelet transform.

    Returns
    -------
    mask : NDArray of bool, shape (n_scales, N)
        True where |W[i, b-1]| < |W[i, b]| >= |W[i, b+1]|, for 1 <= b <= N - 2. The first
        and last samples are never maxima; on a flat top the leftmost sample is marked.
    """
    a = np.abs(np.asarray(W, dtype=float))
    if a.ndim != 2:
        raise ValueError(f"W must be 2-D (n_scales, N), got shape {a.shape}.")
    mask = np.zeros(a.shape, dtype=bool)
    if a.shape[1] >= 3:
        mid = a[:, 1:-1]
        mask[:, 1:-1] = (mid > a[:, :-2]) & (mid >= a[:, 2:])
    return mask


# --------------------------------------------------------------------------------------
# Struzik's estimator
# --------------------------------------------------------------------------------------


def _bounded(
    log_a: NDArray[np.float64],
    rows: NDArray[np.intp],
    cols: NDArray[np.intp],
    log_s: NDArray[np.float64],
    n: int,
    slope_bound: float,
) -> NDArray[np.bool_]:
    """Keep-mask for maxima (rows, cols), sorted row-major, from the slope criterion.

    Each maximum at scale index i >= 1 is linked to the nearest maximum (in position) at
    index i - 1; the maxima at index 0 are linked to the nearest maximum at index 1 (ties
    in distance go to the left neighbour). A maximum with no partner row, or whose slope
    |Δ ln|W| / Δ ln s| >= slope_bound, is dropped.
    """
    if rows.size == 0 or log_s.size < 2:
        return np.zeros(rows.size, dtype=bool)
    stride = 3 * n  # rows are separated by more than any in-row distance
    keys = rows * stride + cols
    partner_row = np.where(rows == 0, 1, rows - 1)
    query = partner_row * stride + cols
    idx = np.searchsorted(keys, query)
    left = np.clip(idx - 1, 0, keys.size - 1)
    right = np.clip(idx, 0, keys.size - 1)
    d_left = np.abs(keys[left] - query)
    d_right = np.abs(keys[right] - query)
    best = np.where(d_right < d_left, right, left)
    linked = np.minimum(d_left, d_right) < n
    slope = (log_a - log_a[best]) / (log_s[rows] - log_s[partner_row])
    return linked & (np.abs(slope) < slope_bound)


def local_holder_exponents(
    x: ArrayLike,
    *,
    s_lo: float,
    voices: int,
    s_max: float,
    slope_bound: float,
    coi: float,
    fit_range: tuple[float, float] | None = None,
) -> HolderResult:
    """Struzik's mean-field local effective Hölder exponents of a series.

    :meth:`~gaitfractal.settings.AnalysisSettings.holder_kwargs` gives the pipeline's
    values of every keyword for a series of length N (config ``holder_*``).

    Parameters
    ----------
    x : array_like, shape (N,)
        Evenly sampled series (e.g. stride intervals in s; the unit cancels).
    s_lo : float
        Small scale, in samples (>= 1), at which the local exponents are evaluated. It is
        the finest scale of the transform.
    voices : int
        Scales per octave.
    s_max : float
        Largest scale, in samples. Must be >= 2 * s_lo.
    slope_bound : float
        A maximum is kept only if |d ln|W| / d ln s| to its linked maximum is below this
        (``numpy.inf`` disables bounding).
    coi : float
        Cone-of-influence factor: maxima with position b < coi*s or b > N-1-coi*s are
        dropped.
    fit_range : (float, float), optional
        Scale range (low, high), in samples, of the mean-field fit; default (s_lo, s_max).
        Must contain at least two scales of the grid.

    Returns
    -------
    HolderResult
        Exponents ``h`` with their ``positions``, the mean-field fit (``hbar``,
        ``intercept``), ``scales``, ``mean_field`` M(s), counts and the settings used.

    Notes
    -----
    1. W = :func:`cwt_mexican_hat` on ``log_scales(s_lo, s_max, voices)``.
    2. Modulus maxima of |W| in b (:func:`modulus_maxima`); maxima inside the cone of
       influence are dropped.
    3. Bounding: each maximum at scale s_i (i >= 1) is linked to the nearest maximum in
       position at the next finer scale s_{i-1}, and kept if
       |ln|W_i| - ln|W_{i-1}|| / (ln s_i - ln s_{i-1}) < slope_bound. The finest scale
       s_lo has no finer neighbour, so its maxima are linked to the nearest maximum at the
       next coarser scale s_1 with the same criterion. Links use the cone-filtered maxima
       of the neighbour row, whether or not those survive bounding themselves.
    4. Z(s, q) = sum of |W|^q over the surviving maxima at s, M(s) = sqrt(Z(s,2)/Z(s,0))
       (the RMS of |W| at the maxima); ordinary least squares of ln M = hbar ln s + C over
       the scales of the grid inside ``fit_range`` that have maxima.
    5. For each surviving maximum x0 at s_lo:
       h = [ln|W(x0, s_lo)| - (hbar ln N + C)] / [ln s_lo - ln N].

    The exponents are invariant under x -> a x + b (a != 0).

    Example
    -------
    >>> from gaitfractal.settings import AnalysisSettings
    >>> x = np.random.default_rng(1).standard_normal(3000)
    >>> res = local_holder_exponents(x, **AnalysisSettings().holder_kwargs(x.size))
    >>> bool(abs(np.mean(res.h) + 0.5) < 0.1)  # white noise: h near -0.5
    True
    """
    arr = as_series(x)
    n = arr.size
    s_lo = check_positive("s_lo", s_lo, "use 2.0 samples")
    if s_lo < 1.0:
        raise ValueError(f"s_lo must be >= 1 sample, got {s_lo!r}; use 2.0.")
    if isinstance(voices, bool) or not isinstance(voices, int | np.integer) or voices < 1:
        raise ValueError(f"voices must be a positive integer, got {voices!r}; try voices=8.")
    slope_bound = check_positive("slope_bound", slope_bound, "use 2.0, or numpy.inf to disable")
    coi = check_positive("coi", coi, "use 3.0, or 0 to keep all maxima", allow_zero=True)
    if not np.isfinite(coi):
        raise ValueError(f"coi must be finite, got {coi!r}; use 3.0.")
    if n < 3 or np.ptp(arr) == 0:
        raise ValueError(
            f"x is constant (length {n}, value {arr[0] if n else 'n/a'}); "
            "exponents need a fluctuating series."
        )

    s_max = check_positive("s_max", s_max, "use N/16")
    if s_max < 2 * s_lo:
        raise ValueError(
            f"s_max must be >= 2*s_lo = {2 * s_lo:g} (one octave), got {s_max:g}; "
            "increase s_max or decrease s_lo."
        )
    need = int(np.floor(2 * coi * s_max)) + 3
    if n < need:
        raise ValueError(
            f"x is too short: length {n}, but s_max={s_max:g} with coi={coi:g} needs at "
            f"least {need} samples; pass a smaller s_max."
        )

    scales = log_scales(s_lo, s_max, voices)
    log_s = np.log(scales)
    if fit_range is None:
        fit_range = (s_lo, float(scales[-1]))
    else:
        try:
            lo, hi = (float(v) for v in fit_range)
        except (TypeError, ValueError):
            raise ValueError(
                f"fit_range must be a pair (low, high) of scales, got {fit_range!r}."
            ) from None
        if not (np.isfinite(lo) and np.isfinite(hi)) or lo >= hi:
            raise ValueError(f"fit_range must satisfy low < high, got {fit_range!r}.")
        fit_range = (lo, hi)
    in_fit = (scales >= fit_range[0] * (1 - _SCALE_RTOL)) & (
        scales <= fit_range[1] * (1 + _SCALE_RTOL)
    )
    if in_fit.sum() < 2:
        raise ValueError(
            f"fit_range={fit_range} contains {int(in_fit.sum())} of the scales "
            f"{scales[0]:g}..{scales[-1]:g}; widen it to span at least two scales."
        )

    W = cwt_mexican_hat(arr, scales)
    mask = modulus_maxima(W)
    b = np.arange(n)
    edge = coi * scales[:, None]
    mask &= (b[None, :] >= edge) & (b[None, :] <= (n - 1) - edge)
    rows, cols = np.nonzero(mask)
    log_a = np.log(np.abs(W[rows, cols]))
    keep = _bounded(log_a, rows, cols, log_s, n, slope_bound)
    rows, cols, log_a = rows[keep], cols[keep], log_a[keep]

    n_scales = scales.size
    counts = np.bincount(rows, minlength=n_scales)
    z2 = np.bincount(rows, weights=np.exp(2 * log_a), minlength=n_scales)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean_field = np.sqrt(z2 / counts)
    use = in_fit & (counts > 0)
    if use.sum() < 2:
        raise ValueError(
            f"only {int(use.sum())} scales in fit_range={fit_range} kept any modulus maxima; "
            "the series is too short or too regular for these settings (try a larger "
            "slope_bound or smaller coi)."
        )
    hbar, intercept = np.polyfit(log_s[use], np.log(mean_field[use]), 1)

    at_lo = rows == 0
    ln_n = np.log(n)
    h = (log_a[at_lo] - (hbar * ln_n + intercept)) / (log_s[0] - ln_n)
    return HolderResult(
        h=h,
        positions=cols[at_lo].astype(np.intp),
        hbar=float(hbar),
        intercept=float(intercept),
        scales=scales,
        mean_field=mean_field,
        n_maxima=counts.astype(np.intp),
        n=n,
        s_lo=s_lo,
        fit_range=(float(fit_range[0]), float(fit_range[1])),
        voices=int(voices),
        slope_bound=slope_bound,
        coi=coi,
    )


