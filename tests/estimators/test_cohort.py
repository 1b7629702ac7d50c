"""Cohort views: the histogram panels of the figures, the cohort bootstrap, the
fit-diagnostics table and covariate trends."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from gaitfractal.estimators import (
    cohort_bootstrap,
    cohort_histogram,
    condition_histograms,
    covariate_trends,
    diagnostics_table,
    ensemble_histograms,
    fit_gaussian_histogram,
    gaussian_fit,
)

PACES = ("slow", "normal", "fast")
#: Centre of the synthetic exponents of each condition: far apart, so a mix-up shows.
CENTRE = {("slow", False): 0.10, ("normal", False): -0.10, ("fast", False): 0.00,
          ("slow", True): -0.75, ("normal", True): -0.20, ("fast", True): -0.45}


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
        condition_histograms(h, gone, metronome=True, subject="2", bin_width=0.02)
    # the cohort curve still has subjects 1 and 3
    panels = condition_histograms(h, gone, metronome=True, bin_width=0.02)
    centers, density = cohort_histogram([h["1-fast-metronome"], h["3-fast-metronome"]],
                                        bin_width=0.02)
    np.testing.assert_array_equal(panels["fast"][1], density)
    no_normal = records[~((records.pace == "normal") & ~records.metronome)]
    with pytest.raises(ValueError, match=r"^no normal free record$"):
        condition_histograms(h, no_normal, metronome=False, bin_width=0.02)


def test_condition_histograms_unknown_subject_raises():
    h, records = make_cohort()
    with pytest.raises(ValueError, match=r"no slow free record for subject 9"):
        condition_histograms(h, records, metronome=False, subject="9", bin_width=0.02)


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
    panels = ensemble_histograms(h, walk="free", index=1, bin_width=0.02)
    assert panels["slow"][2] == pytest.approx(0.1, abs=0.02)


# --------------------------------------------------------------------------------------
# cohort_bootstrap
# --------------------------------------------------------------------------------------
@pytest.mark.parametrize("n_boot", [1, 0, -3])
def test_cohort_bootstrap_needs_two_draws(n_boot):
    h, records = make_cohort()
    with pytest.raises(ValueError, match=rf"n_boot must be at least 2, got {n_boot}"):
        cohort_bootstrap(h, records, metronome=False, n_boot=n_boot,
                         rng=np.random.default_rng(0), bin_width=0.02)


def test_cohort_bootstrap_identical_subjects_have_zero_spread():
    h, records = make_cohort()
    # every subject's metronome walk at a pace is the same array; free walks differ
    for pace in PACES:
        for k in (2, 3):
            h[f"{k}-{pace}-metronome"] = h[f"1-{pace}-metronome"].copy()
    rng = np.random.default_rng(1)
    metro = cohort_bootstrap(h, records, metronome=True, n_boot=6, rng=rng, bin_width=0.02)
    free = cohort_bootstrap(h, records, metronome=False, n_boot=6, rng=rng, bin_width=0.02)
    for pace in PACES:
        assert metro[pace] == pytest.approx((0.0, 0.0), abs=1e-12)
        # subjects 0.02 apart: the resampled centre moves by about 0.02 / sqrt(3 * 3/2)
        assert 1e-3 < free[pace][0] < 0.05


def test_cohort_bootstrap_is_deterministic_for_a_seed():
    h, records = make_cohort()
    a = cohort_bootstrap(h, records, metronome=False, n_boot=8, rng=np.random.default_rng(4),
                         bin_width=0.02)
    b = cohort_bootstrap(h, records, metronome=False, n_boot=8, rng=np.random.default_rng(4),
                         bin_width=0.02)
    c = cohort_bootstrap(h, records, metronome=False, n_boot=8, rng=np.random.default_rng(5),
                         bin_width=0.02)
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


def test_covariate_trends_recovers_a_line():
    age = np.arange(36.0, 168.0, 6.0)
    table = pd.DataFrame({"age_months": age, "h0": 0.1 - 0.02 * age / 12,
                          "cv": 0.05 + 0.0 * age})
    t = covariate_trends(table, "age_months", ["h0"], scale=12.0, unit="year")
    row = t.iloc[0]
    assert list(t.columns) == ["statistic", "slope_per_year", "intercept", "pearson_r", "n"]
    assert row.slope_per_year == pytest.approx(-0.02) and row.intercept == pytest.approx(0.1)
    assert row.pearson_r == pytest.approx(-1.0) and row.n == len(age)
