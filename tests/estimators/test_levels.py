"""Level tests of the group comparisons, at the sizes the pipeline uses them (3-20
subjects per condition), on Gaussian and on heavy-tailed data: under the null each test
rejects at most 5 % of the time, within Monte-Carlo error, and about 5 % where the
sizes let it (docs/method.md §2.1). The t intervals of a condition's mean and of a
difference cover 95 % of the time."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from gaitfractal.estimators import fgn_davies_harte, summarise, surrogate_summary
from gaitfractal.estimators.stats import (
    permutation_test,
    sign_flip_test,
    t_interval,
    welch_interval,
)
from gaitfractal.fit import metronome_effect
from gaitfractal.settings import AnalysisSettings, SurrogateSettings

REPS = 2000
ALPHA = 0.05
MC = 3 * np.sqrt(ALPHA * (1 - ALPHA) / REPS)  # three Monte-Carlo standard errors


def _draw(rng, kind, size):
    if kind == "gauss":
        return rng.standard_normal(size)
    return rng.standard_t(3, size)  # heavy tails: infinite fourth moment


def _level(rejected):
    return float(np.mean(rejected))


@pytest.mark.parametrize("kind", ["gauss", "t3"])
@pytest.mark.parametrize("na, nb", [(3, 3), (3, 8), (5, 5), (10, 10), (20, 20)])
def test_the_permutation_test_of_two_groups_holds_its_level(kind, na, nb):
    rng = np.random.default_rng(100 * na + nb)
    results = [permutation_test(_draw(rng, kind, na), _draw(rng, kind, nb), n_perm=199,
                                rng=rng) for _ in range(REPS)]
    level = _level([r.p <= ALPHA for r in results])
    floor = min(r.floor for r in results)
    assert level <= ALPHA + MC, (kind, na, nb, level)
    if floor > ALPHA:  # 3 against 3: 20 arrangements, p >= 0.1, it never rejects
        assert level == 0.0
    elif floor < ALPHA / 5:  # arrangements enough that the level is reached
        assert level >= ALPHA - MC, (kind, na, nb, level)


@pytest.mark.parametrize("kind", ["gauss", "t3"])
@pytest.mark.parametrize("n", [3, 5, 10, 20])
def test_the_sign_flip_test_of_paired_differences_holds_its_level(kind, n):
    rng = np.random.default_rng(7 * n)
    results = [sign_flip_test(_draw(rng, kind, n), n_perm=199, rng=rng) for _ in range(REPS)]
    level = _level([r.p <= ALPHA for r in results])
    floor = min(r.floor for r in results)
    assert level <= ALPHA + MC, (kind, n, level)
    if floor > ALPHA:  # 3 or 4 subjects: 2^n patterns, p >= 0.25 or 0.125
        assert level == 0.0
    elif floor < ALPHA / 5:
        assert level >= ALPHA - MC, (kind, n, level)


def test_the_tests_have_power_against_a_large_shift():
    # two groups of 10, shifted by 1.5 SD: the permutation test finds it most times
    rng = np.random.default_rng(5)
    power = np.mean([permutation_test(rng.standard_normal(10), 1.5 + rng.standard_normal(10),
                                      n_perm=199, rng=rng).p <= ALPHA for _ in range(500)])
    assert power > 0.85  # the t test's power at this shift is 0.93


@pytest.mark.parametrize("n", [3, 5, 10, 20])
def test_the_t_intervals_cover_on_gaussian_data(n):
    rng = np.random.default_rng(11 * n)
    cover = []
    for _ in range(REPS):
        _, lo, hi = t_interval(rng.standard_normal(n), 0.95)
        cover.append(lo <= 0.0 <= hi)
        _, lo, hi = welch_interval(rng.standard_normal(n), 2.0 * rng.standard_normal(n + 2),
                                   0.95)
        cover.append(lo <= 0.0 <= hi)
    coverage = float(np.mean(cover))
    se = np.sqrt(0.95 * 0.05 / len(cover))
    assert abs(coverage - 0.95) <= 3 * se + 0.005, (n, coverage)  # Welch: approximate df


@pytest.mark.parametrize("kind", ["gauss", "t3"])
@pytest.mark.parametrize("n", [5, 10, 20])
def test_the_metronome_effect_tests_hold_their_level(kind, n):
    # no effect: each subject's mean log ratio (metronome / free A) is symmetric about 0
    rng = np.random.default_rng(300 + n)
    sign, wil = [], []
    for _ in range(REPS // 2):
        d = _draw(rng, kind, n)
        fits = pd.DataFrame({"subject": np.tile(np.arange(n), 2), "pace": "normal",
                             "metronome": np.repeat([False, True], n),
                             "A": np.r_[np.ones(n), np.exp(d)]})
        row = metronome_effect(fits).iloc[0]
        sign.append(row.sign_p <= ALPHA)
        wil.append(row.wilcoxon_p <= ALPHA)
    mc = 3 * np.sqrt(ALPHA * (1 - ALPHA) / (REPS // 2))
    assert np.mean(sign) <= ALPHA + mc and np.mean(wil) <= ALPHA + mc, (kind, n)


@pytest.mark.slow
@pytest.mark.parametrize("n", [500, 3000])
def test_the_width_test_against_fgn_surrogates_holds_its_level(n):
    # the headline's surrogate check: sigma of an fGn series above its fGn surrogates'
    rng = np.random.default_rng(n)
    analysis = AnalysisSettings()
    surrogates = SurrogateSettings(n=19, kinds=("fgn",))
    rejected = []
    for _ in range(150):
        x = 1.0 + 0.03 * fgn_davies_harte(n, 0.7, rng)
        _, s = summarise(x, analysis, dfa=False)
        row = surrogate_summary(x, h0=s["h0"], sigma=s["sigma"], rng=rng,
                                surrogates=surrogates, settings=analysis)
        rejected.append(row["p_fgn"] < ALPHA)
    assert np.mean(rejected) <= ALPHA + 3 * np.sqrt(ALPHA * (1 - ALPHA) / 150)
