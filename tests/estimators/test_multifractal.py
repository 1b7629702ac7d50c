"""Ground truth for the multifractality check (docs/method.md §5): exact fGn (monofractal)
and a multifractal random walk of known intermittency, both of N = 3000 points.

Each case draws N_SERIES series; the fractions are asserted, and printed with -s.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from gaitfractal import estimators as mf
from gaitfractal.estimators import fgn_davies_harte, mrw_increments
from gaitfractal.settings import AnalysisSettings, MultifractalSettings

N = 3000
N_SERIES = 24
N_NULL = 40
SETTINGS = MultifractalSettings(n_boot=200, n_model=40, model_grid=11)
ANALYSIS = AnalysisSettings()
LEADERS = {"wavelet": SETTINGS.wavelet, "gamint": SETTINGS.gamint}
#: "Delta h small": below this (the multifractal random walk below has mean ~0.3)
DELTA_H_SMALL = 0.1
#: intermittency and integral scale of the multifractal random walk: c2 = -LAM2
LAM2, INTEGRAL_SCALE = 0.12, 256


def _c2_with_interval(x, rng):
    """c2, its interval (parametric bootstrap of the fitted model, as record_statistics
    does, with h0 = c1 - 1), delta_h and the p-value of c2 against same-length fGn with
    H = c1."""
    row = mf.multifractal_statistics(x, sigma=0.0, settings=SETTINGS, analysis=ANALYSIS,
                                     rng=rng)
    octaves = (int(row["j1"]), int(row["j2"]))
    hurst = float(np.clip(row["c1"], 0.05, 0.95))
    null = mf.log_cumulants(np.column_stack([fgn_davies_harte(x.size, hurst, rng)
                                             for _ in range(N_NULL)]),
                            octaves=octaves, n_cumul=2, **LEADERS).c[1]
    ci = mf.c2_model_interval(row["c2"], n=x.size, h0=hurst - 1.0, octaves=octaves,
                              settings=SETTINGS, rng=rng)
    lo, hi = ci["c2_lo"], ci["c2_hi"]
    p = (np.count_nonzero(null <= row["c2"]) + 1) / (N_NULL + 1)
    return row["c2"], lo, hi, row["delta_h"], p


@pytest.fixture(scope="module")
def fgn_rows():
    rng = np.random.default_rng(20260)
    hursts = np.linspace(0.55, 0.95, N_SERIES)
    return np.array([_c2_with_interval(fgn_davies_harte(N, float(h), rng), rng)
                     for h in hursts])


@pytest.fixture(scope="module")
def mrw_rows():
    rng = np.random.default_rng(20261)
    return np.array([_c2_with_interval(
        mrw_increments(fgn_davies_harte(N, 0.5, rng), LAM2, rng,
                       integral_scale=INTEGRAL_SCALE), rng)
        for _ in range(N_SERIES)])


def test_log_cumulants_equal_pymultifracs():
    from pymultifracs import mfa, wavelet_analysis

    x = np.column_stack([fgn_davies_harte(1500, 0.7, np.random.default_rng(k))
                         for k in range(3)])
    ours = mf.log_cumulants(x, j1=2, j2=6, min_leaders=SETTINGS.min_leaders, **LEADERS)
    lead = wavelet_analysis(x, wt_name="db3").get_leaders(p_exp=np.inf, gamint=1)
    theirs = mfa(lead, scaling_ranges=[ours.octaves], n_cumul=3, estimates="c", R=1)
    np.testing.assert_allclose(ours.c, theirs.cumulants.log_cumulants.values[:, 0, :],
                               rtol=1e-9, atol=1e-12)


@pytest.mark.slow
def test_fgn_is_monofractal(fgn_rows):
    c2, lo, hi, dh, p = fgn_rows.T
    covered = np.mean((lo <= 0) & (0 <= hi))
    small = np.mean(dh < DELTA_H_SMALL)
    print(f"\nfGn, {N_SERIES} series: c2 interval (a coarse belt) contains 0 in "
          f"{covered:.2f}, delta_h < {DELTA_H_SMALL} in {small:.2f}, c2 below its fGn null "
          f"in {np.mean(p < 0.05):.2f}; mean c2 {c2.mean():+.3f}")
    assert covered >= 0.75  # the coarse belt of this test; the default's: below
    assert small >= 0.9


@pytest.mark.slow
def test_c2_interval_covers_at_the_default_settings():
    # one belt per cell (c2_coverage): 150 series of fGn and of the interval's own MRW
    table = mf.c2_coverage([("fGn", 0.0, None), ("MRW", 0.04, None)], [3000], h0=-0.2,
                           n_series=150, settings=MultifractalSettings(),
                           rng=np.random.default_rng(77))
    print("\n" + table[["truth", "N", "coverage", "coverage_low", "coverage_high",
                        "c2_bias", "detected"]].to_string())
    assert (table.coverage_high >= 0.90).all() and (table.coverage_low <= 0.99).all()
    assert table.coverage.min() >= 0.85


@pytest.mark.slow
def test_mrw_is_multifractal(mrw_rows):
    c2, lo, hi, dh, p = mrw_rows.T
    covered = np.mean((lo <= -LAM2) & (-LAM2 <= hi))
    detected_null = np.mean(p < 0.05)
    detected_ci = np.mean(hi < 0)
    detected_dh = np.mean(dh >= DELTA_H_SMALL)
    print(f"\nMRW lambda^2 = {LAM2}, {N_SERIES} series: c2 = {c2.mean():+.3f} "
          f"(SD {c2.std():.3f}); interval contains -lambda^2 in {covered:.2f}; "
          f"detected by c2 vs fGn in {detected_null:.2f}, by c2's interval in "
          f"{detected_ci:.2f}, by delta_h >= {DELTA_H_SMALL} in {detected_dh:.2f}")
    assert covered >= 0.9
    assert max(detected_null, detected_dh) >= 0.9
    assert abs(c2.mean() + LAM2) < 0.03


def test_bh_calls_and_verdicts():
    p = {f"p_{s}_{k}": [0.01, 0.02, 0.6, 0.01] for s in mf.DIRECTION
         for k in ("fgn", "phase")}
    p["p_c2_phase"] = [0.01, 0.2, 0.6, 0.01]
    t = mf.bh_calls(pd.DataFrame({"pace": ["a", "a", "b", "b"], "c2_hi": [-1, 1, 1, -1],
                                  **p}), ["fgn", "phase"], alpha=0.05)
    assert t["mf_leaders_raw"].tolist() == [True, False, False, True]
    assert t["mf_struzik"].tolist() == [True, True, False, True]
    v = mf.cohort_verdicts(t, ["pace"]).set_index("pace")
    assert v.loc["a", "frac_mfdfa"] == 1.0
    assert v.loc["a", "agree"] == 0.5
    assert v.loc["b", "verdict"] == "not detected"  # no estimator calls a majority
    assert v.loc["a", "verdict"] == "estimators disagree"


def test_null_direction():
    null = {"fgn": {"c2": [0.0, 0.01, -0.01], "delta_h": [0.1, 0.1, 0.2],
                    "sigma": [0.06, 0.06, 0.07]}}
    t = mf.null_tests({"c2": 0.05, "delta_h": 0.5, "sigma": 0.01}, null)
    assert t["p_c2_fgn"] == 1.0 and t["z_c2_fgn"] < 0
    assert t["p_delta_h_fgn"] == 0.25 and t["z_delta_h_fgn"] > 0
    assert t["p_sigma_fgn"] == 1.0


def test_short_series_is_an_error():
    with pytest.raises(ValueError, match="too short"):
        mf.log_cumulants(np.random.default_rng(0).standard_normal(40), j1=3, j2=8,
                         min_leaders=6, **LEADERS)
    short = mf.log_cumulants(np.random.default_rng(0).standard_normal(300), j1=3, j2=8,
                             min_leaders=6, **LEADERS)
    assert short.octaves[1] - short.octaves[0] == 2  # j1 lowered to keep three octaves


def test_log_cumulants_needs_octaves_or_their_settings():
    with pytest.raises(ValueError, match="octaves"):
        mf.log_cumulants(np.random.default_rng(0).standard_normal(300), **LEADERS)


def test_null_of_some_statistics_draws_the_same_surrogates():
    x = 1 + 0.03 * np.random.default_rng(8).standard_normal(800)
    s = MultifractalSettings(n_surrogates=4)
    full = mf.multifractal_null(x, h0=-0.5, rng=np.random.default_rng(9), settings=s,
                                analysis=ANALYSIS, kinds=("phase", "shuffle"))
    c2 = mf.multifractal_null(x, h0=-0.5, rng=np.random.default_rng(9), settings=s,
                              analysis=ANALYSIS, kinds=("phase", "shuffle"),
                              statistics=("c2",))
    for kind in ("phase", "shuffle"):
        assert list(c2[kind]) == ["c2"]
        np.testing.assert_array_equal(c2[kind]["c2"], full[kind]["c2"])
    tests = mf.null_tests({"c2": -0.1, "delta_h": 0.0, "sigma": 0.0}, c2)
    assert sorted(tests) == sorted(f"{a}_c2_{k}" for a in ("null", "z", "p")
                                   for k in ("phase", "shuffle"))
    with pytest.raises(ValueError, match="statistics"):
        mf.multifractal_null(x, h0=-0.5, rng=np.random.default_rng(9), settings=s,
                             analysis=ANALYSIS, statistics=("alpha",))


def test_verdict_groups_and_condition_order():
    paced = pd.DataFrame({"condition": ["slow-free", "fast-free"], "pace": ["slow", "fast"]})
    assert mf.verdict_groups(paced) == ["pace", "metronome"]
    assert mf.verdict_groups(paced.iloc[:1]) == []
    t = pd.DataFrame({"condition": ["young", "old", "young"], "c2_hi": [1, -1, 1],
                      **{f"mf_{e}{s}": [True, False, True] for e in mf.ESTIMATORS
                         for s in ("", "_raw")}})
    v = mf.cohort_verdicts(t, ["condition"], order=["young", "middle", "old"])
    assert v.condition.tolist() == ["young", "old"]
    assert v.verdict.tolist() == ["multifractal", "not detected"]


def test_mrw_rejects_bad_input():
    rng = np.random.default_rng(0)
    with pytest.raises(ValueError, match="lam2"):
        mrw_increments(np.ones(8), -0.1, rng)
    with pytest.raises(ValueError, match="integral_scale"):
        mrw_increments(np.ones(8), 0.1, rng, integral_scale=0)
    with pytest.raises(ValueError, match="eps"):
        mrw_increments(np.ones(1), 0.1, rng)
    np.testing.assert_array_equal(mrw_increments(np.arange(4.0), 0.0, rng), np.arange(4.0))


@pytest.mark.slow
@pytest.mark.parametrize("n, h0", [(500, -0.3), (3000, -0.3), (1500, 0.2)])
def test_the_fgn_null_of_c2_holds_its_level(n, h0):
    # monofractal series of the null's own kind (fGn, or fBm-like where h0 >= 0): c2 is
    # called below its fGn null (p < 0.05) at most 5 % of the time, within Monte-Carlo
    # error, at the records' lengths (the children's ~500 strides, umwdb's ~3000)
    rng = np.random.default_rng(n)
    settings = MultifractalSettings(n_surrogates=39)
    rejected = []
    for _ in range(300):
        x = 1.0 + 0.03 * mf.record_model(n, h0=h0, lam2=0.0, rng=rng)
        null = mf.multifractal_null(x, h0=h0, rng=rng, settings=settings, analysis=ANALYSIS,
                                    kinds=("fgn",), statistics=("c2",))
        row = mf.multifractal_statistics(x, sigma=0.0, settings=settings, analysis=ANALYSIS)
        rejected.append(mf.null_tests(row, null)["p_c2_fgn"] < 0.05)
    level = float(np.mean(rejected))
    assert level <= 0.05 + 3 * np.sqrt(0.05 * 0.95 / 300), (n, h0, level)
