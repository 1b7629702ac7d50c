"""Tests of gaitfractal.holder: closed forms first, then synthetic ground truth."""

from __future__ import annotations

from functools import cache

import numpy as np
import pytest
import pywt
import scipy.fft
from numpy.testing import assert_allclose, assert_array_equal
from scipy.special import gamma, zeta

from gaitfractal.estimators import (
    cohort_histogram,
    cwt_mexican_hat,
    fgn_davies_harte,
    fit_gaussian_histogram,
    gaussian_fit,
    histogram,
    local_holder_exponents,
    log_scales,
    modulus_maxima,
)
from gaitfractal.settings import AnalysisSettings

#: The pipeline's estimator settings (config holder_*).
ANALYSIS = AnalysisSettings()
BIN = ANALYSIS.bin_width


def holder(x, **kwargs):
    """local_holder_exponents with the configured settings for len(x), some overridden."""
    return local_holder_exponents(x, **{**ANALYSIS.holder_kwargs(len(x)), **kwargs})


# Constant of pywt's 'mexh' wavelet: psi_pywt = PYWT_MEXH * (1 - t^2) exp(-t^2 / 2).
PYWT_MEXH = 2.0 / (np.sqrt(3.0) * np.pi**0.25)


def direct_cwt(x: np.ndarray, scale: float) -> np.ndarray:
    """W(s, b) = (1/s) sum_t x[t] psi((t - b)/s) on the mean-removed, reflected series."""
    n = x.size
    pad = int(np.ceil(12 * scale))
    xp = np.pad(x - x.mean(), pad, mode="symmetric")
    u = (np.arange(-pad, n + pad)[None, :] - np.arange(n)[:, None]) / scale
    return (xp[None, :] * (1 - u**2) * np.exp(-0.5 * u**2)).sum(axis=1) / scale


@cache
def fgn_batch(hurst: float, n: int, reps: int, seed: int) -> tuple[np.ndarray, ...]:
    rng = np.random.default_rng(seed)
    return tuple(fgn_davies_harte(n, hurst, rng) for _ in range(reps))


# --------------------------------------------------------------------------------------
# CWT: closed forms and reference implementations
# --------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("scale", "rtol"),
    [(1.0, 5e-2), (1.5, 5e-4), (2.0, 1e-7), (3.0, 1e-10), (5.0, 1e-10), (13.0, 1e-10)],
)
def test_cwt_matches_direct_sum(scale: float, rtol: float) -> None:
    # FFT with analytic psi_hat vs the direct sum with the sampled wavelet: they differ only
    # by spectral aliasing ~ psi_hat(2 pi s), large at s = 1, < 1e-7 from s = 2 on.
    x = np.random.default_rng(0).standard_normal(300).cumsum()
    W = cwt_mexican_hat(x, [scale, 13.0])[0]
    ref = direct_cwt(x, scale)
    assert_allclose(W, ref, rtol=0, atol=rtol * np.abs(ref).max())


def test_cwt_matches_pywt_conv() -> None:
    # pywt is L2-normalised (factor sqrt(s)), uses the constant PYWT_MEXH, and its
    # coefficient at b sits half a sample to the left (it differentiates the integrated
    # wavelet); compare in the interior, where padding does not matter.
    x = np.random.default_rng(1).standard_normal(1024)
    scales = np.array([4.0, 8.0, 16.0, 32.0])
    coef, _ = pywt.cwt(x, scales, "mexh", method="conv")
    W = cwt_mexican_hat(x, scales)
    w_half = 0.5 * (W[:, 1:] + W[:, :-1])  # W at b - 1/2 for b >= 1
    for i, (s, tol) in enumerate(zip(scales, (3e-2, 1e-2, 5e-3, 5e-3), strict=True)):
        m = int(10 * s)
        ours = PYWT_MEXH * w_half[i, m - 1 : x.size - m - 1]
        theirs = coef[i, m : x.size - m] / np.sqrt(s)
        assert_allclose(theirs, ours, rtol=0, atol=tol * np.abs(ours).max())


@pytest.mark.parametrize("alpha", [0.3, 0.5, 0.7])
def test_cwt_of_cusp_closed_form(alpha: float) -> None:
    # x = |t - t0|^alpha. The integral gives W(s, t0) = c s^alpha with
    # c = -alpha 2^((alpha+1)/2) Gamma((alpha+1)/2); the sampled sum adds the generalised
    # Euler-Maclaurin terms 2 zeta(-alpha) psi(0) / s + zeta(-alpha-2) psi''(0) / s^3,
    # psi(0) = 1, psi''(0) = -3.
    n, t0 = 4097, 2048
    x = np.abs(np.arange(n) - t0) ** alpha
    scales = log_scales(2.0, 64.0, 4)
    W = cwt_mexican_hat(x, scales)[:, t0]
    c = -alpha * 2 ** ((alpha + 1) / 2) * gamma((alpha + 1) / 2)
    ref = c * scales**alpha + 2 * zeta(-alpha) / scales - 3 * zeta(-alpha - 2) / scales**3
    assert_allclose(W, ref, rtol=2e-4)
    # once the discretisation terms are removed, |W| scales as s^alpha
    lead = np.abs(W - 2 * zeta(-alpha) / scales)
    assert np.polyfit(np.log(scales), np.log(lead), 1)[0] == pytest.approx(alpha, abs=1e-3)


def test_cwt_annihilates_linear_trend() -> None:
    n = 512
    x = 3.0 - 0.25 * np.arange(n)
    W = cwt_mexican_hat(x, [2.0, 8.0])
    assert np.abs(W[:, 100:-100]).max() < 1e-9 * np.abs(x).max()


def test_cwt_each_scale_independent_of_others() -> None:
    # the padding follows the largest scale; only the aliasing residue (< 1e-7) may change
    x = np.random.default_rng(2).standard_normal(700)
    scales = log_scales(2.0, 40.0, 4)
    W = cwt_mexican_hat(x, scales)
    assert W.shape == (scales.size, x.size)
    for i in (0, 7, scales.size - 1):
        single = cwt_mexican_hat(x, [scales[i]])[0]
        assert_allclose(W[i], single, rtol=0, atol=1e-7 * np.abs(single).max())


def test_cwt_cached_filter_bank_is_the_bank_computed_afresh() -> None:
    # the transform with its cached bank against the same formula written out here, to
    # the bit, for a first call, a repeated one and another length sharing the scales
    scales = log_scales(2.0, 40.0, 8)
    rng = np.random.default_rng(4)
    for x in (rng.standard_normal(900), rng.standard_normal(900), rng.standard_normal(650)):
        pad = int(np.ceil(8.0 * scales.max()))
        padded = np.pad(x - x.mean(), pad, mode="symmetric")
        length = scipy.fft.next_fast_len(padded.size, real=True)
        spectrum = scipy.fft.rfft(padded, n=length)
        sw = scales[:, None] * (2.0 * np.pi * np.arange(spectrum.size) / length)[None, :]
        bank = np.sqrt(2.0 * np.pi) * sw**2 * np.exp(-0.5 * sw**2)
        ref = scipy.fft.irfft(bank * spectrum[None, :], n=length, axis=-1)[:, pad:pad + x.size]
        assert_array_equal(cwt_mexican_hat(x, scales), ref)


def test_log_scales() -> None:
    s = log_scales(2.0, 64.0, 8)
    assert s.size == 41
    assert s[0] == 2.0
    assert s[-1] == pytest.approx(64.0)
    assert_allclose(s[1:] / s[:-1], 2 ** (1 / 8))
    assert log_scales(2.0, 63.9, 8)[-1] < 63.9
    with pytest.raises(ValueError, match="voices must be a positive integer"):
        log_scales(2.0, 8.0, 0)
    with pytest.raises(ValueError, match="need 0 < s_min <= s_max"):
        log_scales(8.0, 2.0, 8)


def test_modulus_maxima() -> None:
    W = np.array([[0.0, 1.0, -3.0, 0.5, 2.0, 2.0, 0.5, -1.0, 0.0]])
    mask = modulus_maxima(W)
    assert_array_equal(np.flatnonzero(mask[0]), [2, 4, 7])  # plateau: leftmost sample
    assert not modulus_maxima(np.zeros((2, 5))).any()


# --------------------------------------------------------------------------------------
# Estimator: definitions
# --------------------------------------------------------------------------------------
def test_result_follows_definitions() -> None:
    x = fgn_batch(0.8, 2000, 1, 10)[0]
    res = holder(x)
    n = x.size
    assert res.n == n
    assert res.scales[0] == res.s_lo == 2.0
    assert res.scales[-1] <= n / 16 * (1 + 1e-12)
    assert res.fit_range == (2.0, float(res.scales[-1]))
    # positions: maxima at s_lo, outside the cone of influence, sorted
    W = cwt_mexican_hat(x, res.scales)
    assert np.all(modulus_maxima(W)[0, res.positions])
    assert np.all(res.positions >= 3 * 2.0)
    assert np.all(res.positions <= n - 1 - 3 * 2.0)
    assert np.all(np.diff(res.positions) > 0)
    assert res.n_maxima[0] == res.h.size
    # mean-field fit and the local-exponent formula, recomputed independently
    hbar, c = np.polyfit(np.log(res.scales), np.log(res.mean_field), 1)
    assert res.hbar == pytest.approx(hbar, rel=1e-12)
    assert res.intercept == pytest.approx(c, rel=1e-12)
    h = (np.log(np.abs(W[0, res.positions])) - (hbar * np.log(n) + c)) / (np.log(2.0) - np.log(n))
    assert_allclose(res.h, h, rtol=1e-10)
    # M(s_lo) is the RMS of |W| over the surviving maxima at s_lo
    assert res.mean_field[0] == pytest.approx(np.sqrt(np.mean(W[0, res.positions] ** 2)))


def test_bounding_removes_maxima() -> None:
    x = fgn_batch(0.65, 2000, 1, 11)[0]
    free = holder(x, slope_bound=np.inf)
    default = holder(x)
    tight = holder(x, slope_bound=0.5)
    assert np.all(tight.n_maxima <= default.n_maxima)
    assert np.all(default.n_maxima <= free.n_maxima)
    assert default.h.size < 0.9 * free.h.size
    assert set(default.positions) <= set(free.positions)
    # without bounding every non-cone maximum at s_lo is used
    W = cwt_mexican_hat(x, free.scales[:1])[0]
    b = np.flatnonzero(modulus_maxima(W[None, :])[0])
    assert_array_equal(free.positions, b[(b >= 6) & (b <= x.size - 7)])


def test_bounding_matches_naive_linking() -> None:
    # the vectorised searchsorted link equals a plain nearest-neighbour loop
    x = fgn_batch(0.8, 1500, 1, 14)[0]
    res = holder(x)
    W = np.abs(cwt_mexican_hat(x, res.scales))
    mask = modulus_maxima(W)
    pos = [
        b[(b >= 3 * s) & (b <= x.size - 1 - 3 * s)]
        for b, s in zip((np.flatnonzero(m) for m in mask), res.scales, strict=True)
    ]
    ls = np.log(res.scales)
    counts = []
    for i, p in enumerate(pos):
        j = 1 if i == 0 else i - 1
        kept = 0
        for b in p:
            partner = pos[j][np.argmin(np.abs(pos[j] - b))]  # ties: the left one
            slope = (np.log(W[i, b]) - np.log(W[j, partner])) / (ls[i] - ls[j])
            kept += abs(slope) < 2.0
        counts.append(kept)
    assert_array_equal(res.n_maxima, counts)


def test_fit_range_restricts_fit() -> None:
    x = fgn_batch(0.8, 2000, 1, 12)[0]
    res = holder(x, fit_range=(4.0, 32.0))
    sel = (res.scales >= 4.0 * (1 - 1e-9)) & (res.scales <= 32.0 * (1 + 1e-9))
    hbar, _ = np.polyfit(np.log(res.scales[sel]), np.log(res.mean_field[sel]), 1)
    assert res.hbar == pytest.approx(hbar, rel=1e-12)
    assert res.fit_range == (4.0, 32.0)


def test_invariant_under_affine_map() -> None:
    x = fgn_batch(0.8, 3000, 1, 13)[0]
    a = holder(x)
    b = holder(-3.7 * x + 250.0)
    assert_array_equal(a.positions, b.positions)
    assert_allclose(b.h, a.h, rtol=0, atol=1e-9)
    assert b.hbar == pytest.approx(a.hbar, abs=1e-10)
    assert b.intercept == pytest.approx(a.intercept + np.log(3.7), abs=1e-9)


# --------------------------------------------------------------------------------------
# Estimator: synthetic ground truth (exact fGn)
# --------------------------------------------------------------------------------------
@pytest.mark.parametrize("n", [1000, 3000, 4000])
@pytest.mark.parametrize("hurst", [0.5, 0.65, 0.8, 0.95])
def test_fgn_mean_exponent_recovers_h_minus_one(hurst: float, n: int) -> None:
    reps = 36 if n == 1000 else 16  # standard error of the bias about 0.01 in every case
    means = np.array([holder(x).h.mean() for x in fgn_batch(hurst, n, reps, 7)])
    bias = means.mean() - (hurst - 1)
    # method.md: bias about +0.02, per-series spread about 0.04 at N = 3000
    assert abs(bias) < 0.05
    assert bias > -0.02  # the estimator is known to sit above H - 1, not below
    assert 0.01 < means.std(ddof=1) < 0.1


def test_white_noise_near_minus_half() -> None:
    rng = np.random.default_rng(21)
    res = [holder(rng.standard_normal(3000)) for _ in range(12)]
    assert np.mean([r.h.mean() for r in res]) == pytest.approx(-0.5, abs=0.05)
    assert np.mean([r.hbar for r in res]) == pytest.approx(-0.5, abs=0.05)


def test_monofractal_width() -> None:
    # method.md: sigma of a monofractal series of length 3000 is already ~0.06-0.07
    sig = [gaussian_fit(holder(x).h, bin_width=BIN).sigma for x in fgn_batch(0.8, 3000, 16, 7)]
    assert 0.045 < np.mean(sig) < 0.08


def test_persistence_orders_exponents() -> None:
    m = [
        np.mean([holder(x).h.mean() for x in fgn_batch(h, 3000, 16, 7)])
        for h in (0.5, 0.65, 0.8, 0.95)
    ]
    assert_allclose(np.diff(m), 0.15, atol=0.03)


# --------------------------------------------------------------------------------------
# Estimator: input checks
# --------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("x", "kwargs", "match"),
    [
        (np.r_[np.zeros(500), np.nan], {}, "non-finite values"),
        (np.full(1000, 1.1), {}, "x is constant"),
        (np.arange(50.0), {"s_max": 10.0}, "too short.*at least 63 samples"),
        (np.arange(500.0), {"s_max": 100.0}, "too short.*at least 603 samples"),
        (np.ones((20, 20)), {}, "must be 1-D"),
        (np.arange(500.0), {"s_lo": 0.5}, "s_lo must be >= 1"),
        (np.arange(500.0), {"s_lo": -1.0}, "s_lo must be positive"),
        (np.arange(500.0), {"voices": 2.5}, "voices must be a positive integer"),
        (np.arange(500.0), {"slope_bound": 0}, "slope_bound must be positive"),
        (np.arange(500.0), {"coi": -1}, "coi must be non-negative"),
        (np.arange(500.0), {"s_max": 3.0}, r"s_max must be >= 2\*s_lo"),
        (np.arange(500.0), {"fit_range": (10.0, 5.0)}, "low < high"),
        (np.arange(500.0), {"fit_range": (2.0, 2.1)}, "widen it"),
        (np.arange(500.0), {"fit_range": 3.0}, "pair"),
    ],
)
def test_input_errors(x: np.ndarray, kwargs: dict, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        holder(x, **kwargs)


# --------------------------------------------------------------------------------------
# Histograms and Gaussian fits
# --------------------------------------------------------------------------------------
def test_gaussian_fit_recovers_normal_sample() -> None:
    h = np.random.default_rng(3).normal(-0.2, 0.07, 20000)
    fit = gaussian_fit(h, bin_width=BIN)
    assert fit.h0 == pytest.approx(-0.2, abs=0.003)
    assert fit.sigma == pytest.approx(0.07, abs=0.003)
    assert fit.mean == pytest.approx(h.mean())
    assert fit.sd == pytest.approx(h.std(ddof=1))
    assert fit.n == 20000
    assert np.sum(fit.density) * 0.02 == pytest.approx(1.0)
    assert fit.density[0] == fit.density[-1] == 0.0  # the padding bins


def test_gaussian_fit_errors() -> None:
    with pytest.raises(ValueError, match="at least 10"):
        gaussian_fit(np.arange(5.0), bin_width=BIN)
    with pytest.raises(ValueError, match="all 20 values of h equal"):
        gaussian_fit(np.full(20, -0.3), bin_width=BIN)
    with pytest.raises(ValueError, match="non-finite"):
        gaussian_fit(np.r_[np.zeros(20), np.inf], bin_width=BIN)
    with pytest.raises(ValueError, match="bin_width must be positive"):
        gaussian_fit(np.arange(20.0), bin_width=0.0)
    with pytest.raises(ValueError, match="at least 3 bins"):
        fit_gaussian_histogram([0.0, 1.0], [0.5, 0.5])


def test_gaussian_fit_narrow_sample() -> None:
    # all values within one bin: the padding bins still allow a fit
    h = np.random.default_rng(4).normal(0.011, 0.001, 50)
    fit = gaussian_fit(h, bin_width=0.02)
    assert np.isfinite(fit.h0) and 0 < fit.sigma < 0.02


def test_histogram_unit_area_and_aligned_edges() -> None:
    h = np.random.default_rng(5).normal(-0.1, 0.05, 1000)
    centers, density = histogram(h, bin_width=0.02)
    assert np.sum(density) * 0.02 == pytest.approx(1.0)
    assert_allclose((centers - 0.01) / 0.02, np.round((centers - 0.01) / 0.02), atol=1e-9)
    c2, d2 = histogram(h, edges=[-1.0, 0.0, 1.0])
    assert_allclose(c2, [-0.5, 0.5])
    assert_allclose(d2, [np.mean(h < 0), np.mean(h >= 0)])


def test_cohort_histogram_averages_normalised_histograms() -> None:
    rng = np.random.default_rng(6)
    a, b = rng.normal(0.0, 0.05, 300), rng.normal(0.2, 0.05, 3000)
    centers, density = cohort_histogram([a, b], bin_width=0.02)
    assert np.sum(density) * 0.02 == pytest.approx(1.0)
    edges = np.r_[centers - 0.01, centers[-1] + 0.01]
    da = histogram(a, edges=edges)[1]
    db = histogram(b, edges=edges)[1]
    assert_allclose(density, 0.5 * (da + db))  # equal weights despite 10x more values in b
    h0, sigma = fit_gaussian_histogram(*cohort_histogram([a, a + 0.001], bin_width=BIN))
    assert h0 == pytest.approx(0.0, abs=0.01)
    assert sigma == pytest.approx(0.05, abs=0.01)
    with pytest.raises(ValueError, match="hs is empty"):
        cohort_histogram([], bin_width=BIN)
