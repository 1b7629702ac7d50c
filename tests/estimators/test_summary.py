"""One series' summary (the single path from a series to its statistics)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gaitfractal.estimators import (
    dfa_alpha,
    fgn_davies_harte,
    gaussian_fit,
    local_holder_exponents,
    summarise,
)
from gaitfractal.settings import AnalysisSettings

ANALYSIS = AnalysisSettings()


# --------------------------------------------------------------------------------------
# summarise
# --------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def strides():
    """fGn strides standardised exactly to mean 1.1 s and SD 0.033 s (so cv = 0.03)."""
    z = fgn_davies_harte(2048, 0.8, np.random.default_rng(11))
    z = (z - z.mean()) / z.std(ddof=1)
    return 1.1 + 0.033 * z


SUMMARY_KEYS = {"n_strides", "mean_s", "cv", "h0", "sigma", "h_mean", "h_sd", "n_h", "hbar",
                "alpha"}


def test_summarise_matches_direct_calls(strides):
    result, summary = summarise(strides, ANALYSIS)
    assert set(summary) == SUMMARY_KEYS
    # default settings spelled out by hand: s_max = 2048 / 16, DFA windows up to 2048 / 8
    direct = local_holder_exponents(strides, s_lo=2.0, voices=8, s_max=128.0,
                                    slope_bound=2.0, coi=3.0)
    np.testing.assert_array_equal(result.h, direct.h)
    fit = gaussian_fit(direct.h, bin_width=0.02)
    alpha = dfa_alpha(strides, order=1, n_windows=16, min_window=10, max_window=256)
    assert summary["n_strides"] == 2048
    assert summary["mean_s"] == pytest.approx(1.1, rel=1e-14)
    assert summary["cv"] == pytest.approx(0.03, rel=1e-12)
    assert summary["h0"] == fit.h0 and summary["sigma"] == fit.sigma
    assert summary["h_mean"] == fit.mean and summary["h_sd"] == fit.sd
    assert summary["n_h"] == fit.n == direct.h.size
    assert summary["hbar"] == direct.hbar
    assert summary["alpha"] == alpha


def test_summarise_uses_its_settings(strides):
    s = AnalysisSettings(s_lo=3.0, voices=6, bin_width=0.01, fit_min=4.0, dfa_order=2,
                         dfa_windows=10, dfa_min_window=12)
    result, summary = summarise(strides, s)
    direct = local_holder_exponents(strides, s_lo=3.0, voices=6, s_max=128.0,
                                    slope_bound=2.0, coi=3.0, fit_range=(4.0, 128.0))
    np.testing.assert_array_equal(result.h, direct.h)
    assert summary["hbar"] == direct.hbar
    fit = gaussian_fit(direct.h, bin_width=0.01)
    assert (summary["h0"], summary["sigma"]) == (fit.h0, fit.sigma)
    assert summary["alpha"] == dfa_alpha(strides, order=2, n_windows=10, min_window=12,
                                         max_window=256)
    # and the settings matter: the defaults give other exponents
    assert summary["h0"] != summarise(strides, ANALYSIS)[1]["h0"]


def test_summarise_without_dfa(strides):
    _, with_dfa = summarise(strides, ANALYSIS)
    _, without = summarise(strides, ANALYSIS, dfa=False)
    assert math.isnan(without["alpha"])
    assert {k: v for k, v in without.items() if k != "alpha"} == \
        {k: v for k, v in with_dfa.items() if k != "alpha"}


def test_summarise_of_a_list_and_a_rescaled_series(strides):
    # a list is accepted; doubling the series doubles the mean and leaves cv and the
    # exponents (differences of ln|W|, in which the unit cancels) unchanged
    _, base = summarise(strides, ANALYSIS)
    _, listed = summarise(list(strides), ANALYSIS)
    assert listed == base
    _, doubled = summarise(2 * strides, ANALYSIS)
    assert doubled["mean_s"] == pytest.approx(2.2, rel=1e-14)
    assert doubled["cv"] == pytest.approx(0.03, rel=1e-12)
    assert doubled["n_h"] == base["n_h"]
    for key in ("h0", "sigma", "h_mean", "h_sd", "hbar", "alpha"):
        assert doubled[key] == pytest.approx(base[key], rel=1e-9, abs=1e-12), key




# process: the one path of every series
# --------------------------------------------------------------------------------------
def test_process_is_clean_series_then_summarise():
    from gaitfractal.data import clean_series
    from gaitfractal.estimators import process
    from gaitfractal.settings import CleaningSettings

    rng = np.random.default_rng(8)
    x = 1.0 + 0.03 * rng.standard_normal(1200)
    x[700] = 5.0
    cleaning = CleaningSettings(recorder_hz=300)
    out = process(x, cleaning, ANALYSIS, simulated=True, dfa=False)
    kept, reasons = clean_series(x, cleaning, simulated=True)
    _, expected = summarise(kept, ANALYSIS, dfa=False)
    np.testing.assert_array_equal(out.kept, kept)
    np.testing.assert_array_equal(out.reasons, reasons)
    got = dict(out.summary)
    assert got.pop("n_raw") == 1200
    assert math.isnan(got.pop("alpha")) and math.isnan(expected.pop("alpha"))  # dfa=False
    assert got == expected
    assert out.summary["n_strides"] < 1200 - 50  # warm-up and the pause are gone
