"""Tests of gaitfractal.surrogates."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from gaitfractal.estimators import (
    empirical_test,
    fgn_autocovariance,
    fgn_davies_harte,
    fgn_hurst_for,
    phase_randomised,
    shuffled,
    surrogate_widths,
)
from gaitfractal.settings import AnalysisSettings
from gaitfractal.vocabulary import SURROGATE_KINDS as KINDS

ANALYSIS = AnalysisSettings()


def test_fgn_autocovariance_closed_form() -> None:
    assert_allclose(fgn_autocovariance([0, 1, 2], 0.5), [1.0, 0.0, 0.0], atol=1e-15)
    # gamma(1) = (2^(2H) - 2) / 2
    assert fgn_autocovariance(1, 0.8, sigma=2.0) == pytest.approx(4 * (2**1.6 - 2) / 2)
    # long-lag asymptote H(2H-1) k^(2H-2)
    assert fgn_autocovariance(1000, 0.8) == pytest.approx(0.8 * 0.6 * 1000**-0.4, rel=1e-4)


@pytest.mark.parametrize("hurst", [0.2, 0.5, 0.8, 0.95])
def test_davies_harte_autocovariance(hurst: float) -> None:
    # Sample autocovariance (known zero mean) over independent series must match the fGn
    # autocovariance at lags 0..5 within 4 standard errors. For persistent noise the
    # estimate is dominated by the random level of each series, so the variogram
    # gamma(0) - gamma(k) (level-free, far less noisy) is also checked, tightly.
    rng = np.random.default_rng(100)
    n, reps, sigma = 128, 3000, 1.5
    x = np.stack([fgn_davies_harte(n, hurst, rng, sigma=sigma) for _ in range(reps)])
    lags = np.arange(6)
    true = fgn_autocovariance(lags, hurst, sigma=sigma)
    acov = np.array([np.mean(x[:, : n - k] * x[:, k:], axis=1) for k in lags])
    vario = np.array([0.5 * np.mean((x[:, k:] - x[:, : n - k]) ** 2, axis=1) for k in lags])
    for per_series, target in ((acov, true), (vario, true[0] - true)):
        est = per_series.mean(axis=1)
        se = per_series.std(axis=1, ddof=1) / np.sqrt(reps)
        assert np.all(se < 0.04 * sigma**2)  # the check has power
        assert np.all(np.abs(est - target) <= 4 * se + 1e-12)
    assert_allclose(vario.mean(axis=1)[1:], (true[0] - true)[1:], rtol=0.02)


def test_davies_harte_white_noise_and_shape() -> None:
    rng = np.random.default_rng(101)
    x = fgn_davies_harte(20000, 0.5, rng, sigma=2.0)
    assert x.shape == (20000,)
    assert x.var() == pytest.approx(4.0, rel=0.03)
    assert abs(np.corrcoef(x[:-1], x[1:])[0, 1]) < 0.03
    assert fgn_davies_harte(1, 0.7, rng).shape == (1,)
    a = fgn_davies_harte(100, 0.7, np.random.default_rng(5))
    assert_array_equal(a, fgn_davies_harte(100, 0.7, np.random.default_rng(5)))


@pytest.mark.parametrize(
    ("args", "match"),
    [
        ((100, 0.0), "0 < hurst < 1"),
        ((100, 1.0), "0 < hurst < 1"),
        ((100, -0.2), "hurst = h \\+ 1"),
        ((0, 0.5), "n must be a positive integer"),
        ((10.5, 0.5), "n must be a positive integer"),
    ],
)
def test_davies_harte_errors(args: tuple, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        fgn_davies_harte(*args, np.random.default_rng(0))


def test_davies_harte_needs_generator() -> None:
    with pytest.raises(ValueError, match="numpy.random.Generator"):
        fgn_davies_harte(10, 0.5, 42)
    with pytest.raises(ValueError, match="sigma must be positive"):
        fgn_davies_harte(10, 0.5, np.random.default_rng(0), sigma=0.0)


@pytest.mark.parametrize("n", [511, 512])
def test_phase_randomised_keeps_amplitude_spectrum(n: int) -> None:
    rng = np.random.default_rng(102)
    x = 1.1 + 0.05 * fgn_davies_harte(n, 0.8, rng)
    y = phase_randomised(x, rng)
    fx, fy = np.fft.rfft(x), np.fft.rfft(y)
    assert_allclose(np.abs(fy), np.abs(fx), rtol=1e-9, atol=1e-12)
    assert fy[0] == pytest.approx(fx[0])  # DC (mean) kept
    if n % 2 == 0:
        assert fy[-1] == pytest.approx(fx[-1])  # Nyquist kept, real
    assert y.mean() == pytest.approx(x.mean())
    assert y.var() == pytest.approx(x.var())
    assert np.max(np.abs(y - x)) > 0.01  # it is a different series
    assert np.isrealobj(y)


def test_shuffled_keeps_values() -> None:
    rng = np.random.default_rng(103)
    x = rng.standard_normal(300)
    y = shuffled(x, rng)
    assert_array_equal(np.sort(y), np.sort(x))
    assert not np.array_equal(x, y)
    with pytest.raises(ValueError, match="numpy.random.Generator"):
        shuffled(x, None)


def test_fgn_hurst_for_clips() -> None:
    assert fgn_hurst_for(-0.3) == pytest.approx(0.7)
    assert fgn_hurst_for(0.2) == 0.99
    assert fgn_hurst_for(-1.5) == 0.01


def test_surrogate_widths() -> None:
    x = fgn_davies_harte(1000, 0.8, np.random.default_rng(104))
    out = surrogate_widths(x, h0=-0.2, n_surrogates=4, rng=np.random.default_rng(1),
                           kinds=KINDS, settings=ANALYSIS)
    assert set(out) == {"fgn", "fgn_h0", "phase", "phase_h0", "shuffle", "shuffle_h0", "fgn_hurst"}
    assert float(out["fgn_hurst"]) == pytest.approx(0.8)
    for kind in ("fgn", "phase", "shuffle"):
        assert out[kind].shape == (4,)
        assert np.all((out[kind] > 0.02) & (out[kind] < 0.2))
    # correlated surrogates keep h0 near H - 1; shuffling sends it towards -0.5
    assert np.mean(out["fgn_h0"]) == pytest.approx(-0.2, abs=0.1)
    assert np.mean(out["phase_h0"]) == pytest.approx(-0.2, abs=0.1)
    assert np.mean(out["shuffle_h0"]) == pytest.approx(-0.5, abs=0.1)
    again = surrogate_widths(x, h0=-0.2, n_surrogates=4, rng=np.random.default_rng(1),
                             kinds=KINDS, settings=ANALYSIS)
    assert_array_equal(again["phase"], out["phase"])
    one = surrogate_widths(
        x, h0=0.4, n_surrogates=2, rng=np.random.default_rng(2), kinds=("fgn",),
        settings=AnalysisSettings(s_lo=3.0),
    )
    assert set(one) == {"fgn", "fgn_h0", "fgn_hurst"}
    assert float(one["fgn_hurst"]) == 0.99
    with pytest.raises(ValueError, match="kinds must be"):
        surrogate_widths(x, h0=-0.2, n_surrogates=4, rng=np.random.default_rng(0),
                         kinds=("iaaft",), settings=ANALYSIS)
    with pytest.raises(ValueError, match="n_surrogates must be"):
        surrogate_widths(x, h0=-0.2, rng=np.random.default_rng(0), n_surrogates=0,
                         kinds=KINDS, settings=ANALYSIS)


def test_empirical_test() -> None:
    null = np.array([1.0, 2.0, 3.0, 4.0, 5.0])
    z, p = empirical_test(4.5, null)
    assert z == pytest.approx(1.5 / np.std(null, ddof=1))
    assert p == pytest.approx(2 / 6)
    assert empirical_test(9.0, null)[1] == pytest.approx(1 / 6)
    assert empirical_test(0.0, null)[1] == pytest.approx(1.0)
    assert empirical_test(3.0, null)[1] == pytest.approx(4 / 6)  # ties count as >=
    with pytest.raises(ValueError, match="zero spread"):
        empirical_test(1.0, np.ones(5))
    with pytest.raises(ValueError, match="at least 2 values"):
        empirical_test(1.0, [1.0])
    with pytest.raises(ValueError, match="observed must be finite"):
        empirical_test(np.nan, null)
