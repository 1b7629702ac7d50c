"""The test statistics (gaitfractal.estimators.stats), against scipy.stats on this machine."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from gaitfractal.estimators import (
    chi2_quantile,
    hotelling_one_sample,
    joint_chi2,
    normal_quantile,
    rank_predictive,
    rank_predictive_power,
)


def test_joint_chi2_is_the_mahalanobis_distance():
    cov = np.array([[4.0, 0.0], [0.0, 0.25]])
    stat, df, p = joint_chi2([2.0, 0.5], cov)
    assert (stat, df) == (2.0, 2)
    assert p == pytest.approx(np.exp(-1.0))  # chi2(2) survival = exp(-x / 2)
    # correlation matters: the same differences along the correlated direction are likelier
    corr = np.array([[1.0, 0.9], [0.9, 1.0]])
    assert joint_chi2([1.0, 1.0], corr)[0] < joint_chi2([1.0, -1.0], corr)[0]
    with pytest.raises(ValueError, match="covariance"):
        joint_chi2([1.0, 2.0, 3.0], np.eye(2))


@pytest.mark.parametrize("kind", ["gauss", "t3"])
def test_the_rank_predictive_test_is_exact_for_a_new_draw(kind):
    """Under the null (the target is one more draw, from any distribution) p <= 0.05 in
    1/21 of trials with 20 draws; with 10 draws it can never reach 0.05."""
    rng = np.random.default_rng(11)
    cov = np.array([[1.0, 0.6], [0.6, 2.0]])
    chol = np.linalg.cholesky(np.kron(np.eye(3), cov))

    def draw(shape):
        return (rng.standard_normal(shape) if kind == "gauss"
                else rng.standard_t(3, shape) / np.sqrt(3.0))

    pvals = []
    for _ in range(4000):
        z = draw((21, 6)) @ chol.T
        pvals.append(rank_predictive(z[:20], z[20])[3])
    rate = np.mean(np.asarray(pvals) <= 0.05)
    assert abs(rate - 1 / 21) <= 3 * np.sqrt(0.05 * 0.95 / 4000), rate
    # the p-values take the values k / 21, uniformly
    assert set(np.round(np.asarray(pvals) * 21).astype(int)) <= set(range(1, 22))
    # far from the draws: the most extreme of 21; too few draws: no test
    z = rng.standard_normal((20, 6))
    assert rank_predictive(z, np.full(6, 3.0))[1:] == (1, 21, 1 / 21)
    assert np.isnan(rank_predictive(z[:6], np.zeros(6))[3])
    assert rank_predictive(z[:10], np.full(6, 9.0))[3] == 1 / 11 > 0.05
    assert rank_predictive_power(z[:10], 3.0, 0.05) == 0.0


def test_the_rank_predictive_power_matches_its_monte_carlo():
    """The power function simulates the test itself: at no shift it is the level."""
    z = np.random.default_rng(5).standard_normal((20, 6))
    assert abs(rank_predictive_power(z, 0.0, 0.05, n_mc=4000, seed=1) - 1 / 21) < 0.012
    assert rank_predictive_power(z, 3.0, 0.05, seed=1) > rank_predictive_power(
        z, 1.0, 0.05, seed=1)


def test_distributions_are_those_of_scipy_stats():
    """The same numbers as scipy.stats' chi2, f and norm (compared on this machine)."""
    rng = np.random.default_rng(3)
    for _ in range(200):
        d = rng.standard_normal(6)
        cov = np.cov(rng.standard_normal((30, 6)), rowvar=False)
        stat, df, p = joint_chi2(d, cov)
        assert p == float(stats.chi2.sf(stat, df))
        x = rng.standard_normal((int(rng.integers(8, 40)), 6))
        f, df1, df2, p = hotelling_one_sample(x, 0.3 * rng.standard_normal(6))
        assert p == float(stats.f.sf(f, df1, df2))
    for level in (0.5, 0.9, 0.95, 0.99):
        assert normal_quantile(level) == float(stats.norm.ppf(level))
        for df in range(1, 31):
            assert chi2_quantile(level, df) == float(stats.chi2.ppf(level, df))
    # a quadratic form a round-off below 0 is at the bottom of the support: p = 1
    assert joint_chi2([1e-12, 0.0], np.diag([1.0, -1e-30]))[2] == pytest.approx(1.0)
