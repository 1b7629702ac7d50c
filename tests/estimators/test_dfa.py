"""Tests of gaitfractal.dfa (wrapper around MFDFA)."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_array_equal

from gaitfractal.estimators import dfa_alpha, dfa_windows, fgn_davies_harte
from gaitfractal.settings import AnalysisSettings

#: The pipeline's DFA settings (config dfa_*).
ANALYSIS = AnalysisSettings()


def dfa(x, **kwargs):
    """dfa_alpha with the configured settings for len(x), some overridden."""
    return dfa_alpha(x, **{**ANALYSIS.dfa_kwargs(len(x)), **kwargs})


def windows(n):
    """The configured DFA windows of a series of length n."""
    kw = ANALYSIS.dfa_kwargs(n)
    return dfa_windows(n, n_windows=kw["n_windows"], min_window=kw["min_window"],
                       max_window=kw["max_window"])


def reference_dfa1(x: np.ndarray, windows: np.ndarray) -> float:
    """DFA-1 written out: profile, non-overlapping segments from both ends, linear fits."""
    y = np.cumsum(x - x.mean())
    n = y.size
    f = []
    for w in windows:
        m = n // w
        segs = np.concatenate([y[: m * w].reshape(m, w), y[n - m * w :].reshape(m, w)])
        t = np.arange(w)
        resid = [seg - np.polyval(np.polyfit(t, seg, 1), t) for seg in segs]
        f.append(np.sqrt(np.mean(np.square(resid))))
    return float(np.polyfit(np.log(windows), np.log(f), 1)[0])


def test_windows_default() -> None:
    w = windows(3000)
    assert w[0] == 10 and w[-1] == 375
    assert w.size == 16
    assert np.all(np.diff(w) > 0)


def test_matches_written_out_dfa() -> None:
    x = fgn_davies_harte(2000, 0.7, np.random.default_rng(30))
    assert dfa(x) == pytest.approx(reference_dfa1(x, windows(2000)), rel=1e-10)


def test_white_noise_half() -> None:
    rng = np.random.default_rng(31)
    alphas = [dfa(rng.standard_normal(3000)) for _ in range(10)]
    assert np.mean(alphas) == pytest.approx(0.5, abs=0.03)


@pytest.mark.parametrize("hurst", [0.65, 0.8, 0.95])
def test_fgn_recovers_hurst(hurst: float) -> None:
    rng = np.random.default_rng(32)
    alphas = [dfa(fgn_davies_harte(3000, hurst, rng)) for _ in range(10)]
    assert np.mean(alphas) == pytest.approx(hurst, abs=0.04)
    assert np.std(alphas) < 0.08


def test_invariant_under_affine_map() -> None:
    x = fgn_davies_harte(1000, 0.8, np.random.default_rng(33))
    assert dfa(5.0 * x - 2.0) == pytest.approx(dfa(x), abs=1e-10)


def test_order_two_runs() -> None:
    x = fgn_davies_harte(3000, 0.8, np.random.default_rng(34))
    assert dfa(x, order=2) == pytest.approx(0.8, abs=0.12)


@pytest.mark.parametrize(
    ("n", "kwargs", "match"),
    [
        (60, {}, "too short.*at least 88 samples"),
        (3000, {"max_window": 1000}, "exceeds N//4"),
        (3000, {"min_window": 2}, "must exceed order"),
        (3000, {"order": 0}, "order must be a positive integer"),
        (3000, {"n_windows": 1}, "n_windows must be >= 2"),
    ],
)
def test_errors(n: int, kwargs: dict, match: str) -> None:
    x = np.random.default_rng(35).standard_normal(n)
    with pytest.raises(ValueError, match=match):
        dfa(x, **kwargs)


def test_errors_on_bad_values() -> None:
    with pytest.raises(ValueError, match="non-finite"):
        dfa(np.r_[np.zeros(500), np.nan])
    with pytest.raises(ValueError, match="constant"):
        dfa(np.ones(500))
    assert_array_equal(dfa_windows(100, min_window=4, max_window=12, n_windows=3), [4, 7, 12])
