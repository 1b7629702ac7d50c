"""The analysis layer: settings from the flat config, one series' summary, the histogram panels
of the figures, the cohort bootstrap and the fit-diagnostics table."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from gaitfractal.analysis import (
    AnalysisSettings,
    analyse_series,
    cohort_bootstrap,
    condition_histograms,
    diagnostics_table,
    ensemble_histograms,
)
from gaitfractal.dfa import dfa_alpha
from gaitfractal.holder import (
    cohort_histogram,
    fit_gaussian_histogram,
    gaussian_fit,
    local_holder_exponents,
)
from gaitfractal.surrogates import fgn_davies_harte

PACES = ("slow", "normal", "fast")
#: Centre of the synthetic exponents of each condition: far apart, so a mix-up shows.
CENTRE = {("slow", False): 0.10, ("normal", False): -0.10, ("fast", False): 0.00,
          ("slow", True): -0.75, ("normal", True): -0.20, ("fast", True): -0.45}


# --------------------------------------------------------------------------------------
# AnalysisSettings
# --------------------------------------------------------------------------------------
def test_from_config_empty_gives_defaults():
    assert AnalysisSettings.from_config({}) == AnalysisSettings()


def test_from_config_reads_prefixed_keys_and_casts_types():
    cfg = {"holder_s_lo": "3", "holder_voices": 12.0, "holder_bin_width": "0.01",
           "holder_fit_min": 4, "dfa_order": 2.0, "dfa_windows": "20",
           "dfa_max_window_fraction": 0.25}
    s = AnalysisSettings.from_config(cfg)
    assert (s.s_lo, s.voices, s.bin_width, s.fit_min) == (3.0, 12, 0.01, 4.0)
    assert (s.dfa_order, s.dfa_windows, s.dfa_max_window_fraction) == (2, 20, 0.25)
    for name in ("s_lo", "bin_width", "fit_min", "dfa_max_window_fraction"):
        assert type(getattr(s, name)) is float, name
    for name in ("voices", "dfa_order", "dfa_windows"):
        assert type(getattr(s, name)) is int, name
    # untouched fields keep their defaults
    assert (s.coi, s.slope_bound, s.s_max_fraction, s.dfa_min_window) == (3.0, 2.0, 1 / 16, 10)


def test_from_config_ignores_unprefixed_and_foreign_keys():
    cfg = {"s_lo": 9, "voices": 3, "holder_dfa_order": 5, "dfa_s_lo": 7, "coi": 1.0,
           "mirror": "/somewhere", "holder_unknown": 1}
    assert AnalysisSettings.from_config(cfg) == AnalysisSettings()


def test_holder_kwargs_default_scale_range():
    kw = AnalysisSettings().holder_kwargs(3200)
    assert kw == {"s_lo": 2.0, "voices": 8, "s_max": 200.0, "fit_range": None,
                  "slope_bound": 2.0, "coi": 3.0}


def test_holder_kwargs_s_max_is_floored_at_twice_s_lo():
    # 40 / 16 = 2.5 < 2 * 2 = 4
    assert AnalysisSettings().holder_kwargs(40)["s_max"] == 4.0
    assert AnalysisSettings(s_lo=3.0).holder_kwargs(80)["s_max"] == 6.0
    # exactly at the floor and just above it
    assert AnalysisSettings().holder_kwargs(64)["s_max"] == 4.0
    assert AnalysisSettings().holder_kwargs(80)["s_max"] == 5.0


@pytest.mark.parametrize("settings, expected", [
    (AnalysisSettings(fit_min=4.0), (4.0, 200.0)),
    (AnalysisSettings(fit_max_fraction=1 / 32), (2.0, 100.0)),
    (AnalysisSettings(fit_min=8.0, fit_max_fraction=1 / 64), (8.0, 50.0)),
    (AnalysisSettings(fit_min=2.0), None),  # = s_lo: the default range, nothing set
])
def test_holder_kwargs_fit_range_only_when_set(settings, expected):
    assert settings.holder_kwargs(3200)["fit_range"] == expected


def test_dfa_kwargs():
    assert AnalysisSettings().dfa_kwargs(3000) == {"order": 1, "n_windows": 16,
                                                   "min_window": 10, "max_window": 375}
    # int() truncates: 1001 / 8 = 125.125
    assert AnalysisSettings().dfa_kwargs(1001)["max_window"] == 125
    s = AnalysisSettings(dfa_order=2, dfa_windows=12, dfa_min_window=16,
                         dfa_max_window_fraction=0.25)
    assert s.dfa_kwargs(1000) == {"order": 2, "n_windows": 12, "min_window": 16,
                                  "max_window": 250}


# --------------------------------------------------------------------------------------
# analyse_series
# --------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def strides():
    """fGn strides standardised exactly to mean 1.1 s and SD 0.033 s (so cv = 0.03)."""
    z = fgn_davies_harte(2048, 0.8, np.random.default_rng(11))
    z = (z - z.mean()) / z.std(ddof=1)
    return 1.1 + 0.033 * z


SUMMARY_KEYS = {"n_strides", "mean_s", "cv", "h0", "sigma", "h_mean", "h_sd", "n_h", "hbar",
                "alpha"}


def test_analyse_series_matches_direct_calls(strides):
    result, summary = analyse_series(strides)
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


def test_analyse_series_uses_its_settings(strides):
    s = AnalysisSettings(s_lo=3.0, voices=6, bin_width=0.01, fit_min=4.0, dfa_order=2,
                         dfa_windows=10, dfa_min_window=12)
    result, summary = analyse_series(strides, s)
    direct = local_holder_exponents(strides, s_lo=3.0, voices=6, s_max=128.0,
                                    fit_range=(4.0, 128.0))
    np.testing.assert_array_equal(result.h, direct.h)
    assert summary["hbar"] == direct.hbar
    fit = gaussian_fit(direct.h, bin_width=0.01)
    assert (summary["h0"], summary["sigma"]) == (fit.h0, fit.sigma)
    assert summary["alpha"] == dfa_alpha(strides, order=2, n_windows=10, min_window=12,
                                         max_window=256)
    # and the settings matter: the defaults give other exponents
    assert summary["h0"] != analyse_series(strides)[1]["h0"]


def test_analyse_series_without_dfa(strides):
    _, with_dfa = analyse_series(strides)
    _, without = analyse_series(strides, dfa=False)
    assert math.isnan(without["alpha"])
    assert {k: v for k, v in without.items() if k != "alpha"} == \
        {k: v for k, v in with_dfa.items() if k != "alpha"}


def test_analyse_series_of_a_list_and_a_rescaled_series(strides):
    # a list is accepted; doubling the series doubles the mean and leaves cv and the
    # exponents (differences of ln|W|, in which the unit cancels) unchanged
    _, base = analyse_series(strides)
    _, listed = analyse_series(list(strides))
    assert listed == base
    _, doubled = analyse_series(2 * strides)
    assert doubled["mean_s"] == pytest.approx(2.2, rel=1e-14)
    assert doubled["cv"] == pytest.approx(0.03, rel=1e-12)
    assert doubled["n_h"] == base["n_h"]
    for key in ("h0", "sigma", "h_mean", "h_sd", "hbar", "alpha"):
        assert doubled[key] == pytest.approx(base[key], rel=1e-9, abs=1e-12), key


# --------------------------------------------------------------------------------------
# condition_histograms
# --------------------------------------------------------------------------------------
def make_cohort(n_subjects=3, seed=5, n=400):
    """Records table and exponents per record, centred at CENTRE plus 0.02 per subject."""
    rng = np.random.default_rng(seed)
    rows, h = [], {}
    for k in range(1, n_subjects + 1):
        for metronome in (False, True):
            for pace in PACES:
                rec = f"{k}-{pace}-{'metronome' if metronome else 'free'}"
                rows.append({"record": rec, "subject": str(k), "pace": pace,
                             "metronome": metronome})
                h[rec] = CENTRE[(pace, metronome)] + 0.02 * k + 0.06 * rng.standard_normal(n)
    return h, pd.DataFrame(rows)


@pytest.mark.parametrize("metronome, bin_width", [(False, 0.02), (True, 0.02), (False, 0.01)])
def test_condition_histograms_subject_is_that_record(metronome, bin_width):
    h, records = make_cohort()
    panels = condition_histograms(h, records, metronome=metronome, subject="2",
                                  bin_width=bin_width)
    assert list(panels) == list(PACES)
    for pace in PACES:
        rec = f"2-{pace}-{'metronome' if metronome else 'free'}"
        fit = gaussian_fit(h[rec], bin_width=bin_width)
        assert np.diff(panels[pace][0]) == pytest.approx(bin_width)
        centers, density, h0, sigma = panels[pace]
        np.testing.assert_array_equal(centers, fit.centers)
        np.testing.assert_array_equal(density, fit.density)
        assert (h0, sigma) == (fit.h0, fit.sigma)
        # the Gaussian of 0.06 SD around the record's centre
        assert h0 == pytest.approx(CENTRE[(pace, metronome)] + 0.04, abs=0.02)


@pytest.mark.parametrize("metronome", [False, True])
def test_condition_histograms_cohort_averages_the_right_records(metronome):
    h, records = make_cohort()
    walk = "metronome" if metronome else "free"
    panels = condition_histograms(h, records, metronome=metronome, bin_width=0.01)
    for pace in PACES:
        centers, density = cohort_histogram([h[f"{k}-{pace}-{walk}"] for k in (1, 2, 3)],
                                            bin_width=0.01)
        np.testing.assert_array_equal(panels[pace][0], centers)
        np.testing.assert_array_equal(panels[pace][1], density)
        assert panels[pace][2:] == fit_gaussian_histogram(centers, density)
        # subjects at +0.02, +0.04, +0.06: cohort centre +0.04
        assert panels[pace][2] == pytest.approx(CENTRE[(pace, metronome)] + 0.04, abs=0.02)


def test_condition_histograms_missing_pace_raises():
    h, records = make_cohort()
    gone = records[records.record != "2-fast-metronome"]
    with pytest.raises(ValueError, match=r"^no fast metronome record for subject 2$"):
        condition_histograms(h, gone, metronome=True, subject="2")
    # the cohort curve still has subjects 1 and 3
    panels = condition_histograms(h, gone, metronome=True)
    centers, density = cohort_histogram([h["1-fast-metronome"], h["3-fast-metronome"]])
    np.testing.assert_array_equal(panels["fast"][1], density)
    no_normal = records[~((records.pace == "normal") & ~records.metronome)]
    with pytest.raises(ValueError, match=r"^no normal free record$"):
        condition_histograms(h, no_normal, metronome=False)


def test_condition_histograms_unknown_subject_raises():
    h, records = make_cohort()
    with pytest.raises(ValueError, match=r"no slow free record for subject 9"):
        condition_histograms(h, records, metronome=False, subject="9")


# --------------------------------------------------------------------------------------
# ensemble_histograms
# --------------------------------------------------------------------------------------
def test_ensemble_histograms_picks_the_index_th_seed_in_order_of_appearance():
    rng = np.random.default_rng(8)
    seeds = [50, 30, 90]  # not sorted: index 1 is seed 30, not 50
    h = {}
    for p, pace in enumerate(PACES):
        parts = []
        for s, seed in enumerate(seeds):
            for walk, shift in (("free", 0.0), ("metronome", -0.5)):
                vals = 0.1 * s + shift + 0.01 * p + 0.05 * rng.standard_normal(300)
                parts.append(pd.DataFrame({"seed": seed, "walk": walk, "h": vals}))
        h[pace] = pd.concat(parts, ignore_index=True)
    for index, seed in enumerate(seeds):
        for walk in ("free", "metronome"):
            panels = ensemble_histograms(h, walk=walk, index=index, bin_width=0.01)
            for pace in PACES:
                t = h[pace]
                fit = gaussian_fit(t.h[(t.seed == seed) & (t.walk == walk)], bin_width=0.01)
                np.testing.assert_array_equal(panels[pace][1], fit.density)
                assert panels[pace][2:] == (fit.h0, fit.sigma)
    # index 1, free, slow: the second seed's free values are centred at 0.1
    assert ensemble_histograms(h, walk="free", index=1)["slow"][2] == pytest.approx(0.1,
                                                                                      abs=0.02)


# --------------------------------------------------------------------------------------
# cohort_bootstrap
# --------------------------------------------------------------------------------------
@pytest.mark.parametrize("n_boot", [1, 0, -3])
def test_cohort_bootstrap_needs_two_draws(n_boot):
    h, records = make_cohort()
    with pytest.raises(ValueError, match=rf"n_boot must be at least 2, got {n_boot}"):
        cohort_bootstrap(h, records, metronome=False, n_boot=n_boot,
                         rng=np.random.default_rng(0))


def test_cohort_bootstrap_identical_subjects_have_zero_spread():
    h, records = make_cohort()
    # every subject's metronome walk at a pace is the same array; free walks differ
    for pace in PACES:
        for k in (2, 3):
            h[f"{k}-{pace}-metronome"] = h[f"1-{pace}-metronome"].copy()
    rng = np.random.default_rng(1)
    metro = cohort_bootstrap(h, records, metronome=True, n_boot=6, rng=rng)
    free = cohort_bootstrap(h, records, metronome=False, n_boot=6, rng=rng)
    for pace in PACES:
        assert metro[pace] == pytest.approx((0.0, 0.0), abs=1e-12)
        # subjects 0.02 apart: the resampled centre moves by about 0.02 / sqrt(3 * 3/2)
        assert 1e-3 < free[pace][0] < 0.05


def test_cohort_bootstrap_is_deterministic_for_a_seed():
    h, records = make_cohort()
    a = cohort_bootstrap(h, records, metronome=False, n_boot=8, rng=np.random.default_rng(4))
    b = cohort_bootstrap(h, records, metronome=False, n_boot=8, rng=np.random.default_rng(4))
    c = cohort_bootstrap(h, records, metronome=False, n_boot=8, rng=np.random.default_rng(5))
    assert list(a) == list(PACES)
    assert a == b
    assert a != c


# --------------------------------------------------------------------------------------
# diagnostics_table
# --------------------------------------------------------------------------------------
def test_diagnostics_table_means_and_standard_errors():
    obs_rows, sim_rows = [], []
    for p, pace in enumerate(PACES):
        for metronome in (0, 1):  # 0/1, as read from a TSV
            base = 0.1 * p + metronome
            # two subjects base +- 0.1: mean base, SE = |difference| / 2 = 0.1
            for d in (-0.1, 0.1):
                obs_rows.append({"pace": pace, "metronome": metronome, "h0": base + d,
                                 "cv": 0.02 + d / 10})
            # three seeds base + (1, 2, 3): mean base + 2, SD 1
            for d in (1.0, 2.0, 3.0):
                sim_rows.append({"pace": pace, "walk": "metronome" if metronome else "free",
                                 "h0": base + d, "cv": 0.05 * d})
    observed, sim = pd.DataFrame(obs_rows), pd.DataFrame(sim_rows)
    table = diagnostics_table(observed, {"paper": sim, "fitted": sim.assign(h0=sim.h0 * 2)},
                              stats=("h0", "cv"))
    assert list(table.columns) == ["setting", "condition", "stat", "observed", "observed_sd",
                                   "simulated", "simulated_sd"]
    assert len(table) == 2 * 6 * 2
    assert table.setting.tolist()[:12] == ["paper"] * 12
    assert table.condition.tolist()[:4] == ["slow-free", "slow-free", "slow-metronome",
                                            "slow-metronome"]
    t = table.set_index(["setting", "condition", "stat"])
    for p, pace in enumerate(PACES):
        for metronome, walk in ((0, "free"), (1, "metronome")):
            base = 0.1 * p + metronome
            r = t.loc[("paper", f"{pace}-{walk}", "h0")]
            assert r.observed == pytest.approx(base, abs=1e-12)
            assert r.observed_sd == pytest.approx(0.1, rel=1e-9)
            assert r.simulated == pytest.approx(base + 2, rel=1e-12)
            assert r.simulated_sd == pytest.approx(1.0, rel=1e-12)
            r = t.loc[("paper", f"{pace}-{walk}", "cv")]
            assert (r.observed, r.observed_sd) == pytest.approx((0.02, 0.01), rel=1e-9)
            assert (r.simulated, r.simulated_sd) == pytest.approx((0.1, 0.05), rel=1e-12)
            r = t.loc[("fitted", f"{pace}-{walk}", "h0")]
            assert (r.simulated, r.simulated_sd) == pytest.approx((2 * base + 4, 2.0),
                                                                  rel=1e-12)
