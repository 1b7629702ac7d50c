"""The test statistics (gaitfractal.estimators.stats), against scipy.stats on this machine."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from gaitfractal.estimators import (
    chi2_quantile,
    joint_chi2,
    joint_predictive,
    normal_quantile,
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


def test_joint_predictive_holds_its_level_for_a_new_draw():
    """Under the null (the target is one more draw), p < 0.05 in 5 % of trials."""
    rng = np.random.default_rng(11)
    cov = np.array([[1.0, 0.6], [0.6, 2.0]])
    chol = np.linalg.cholesky(np.kron(np.eye(3), cov))
    pvals = []
    for _ in range(2000):
        z = rng.standard_normal((21, 6)) @ chol.T
        pvals.append(joint_predictive(z[:20], z[20])[3])
    rate = np.mean(np.asarray(pvals) < 0.05)
    assert 0.035 < rate < 0.065
    # far from the draws: rejected; too few draws: no test
    z = rng.standard_normal((20, 6))
    assert joint_predictive(z, np.full(6, 3.0))[3] < 0.01
    assert np.isnan(joint_predictive(z[:6], np.zeros(6))[3])


def test_distributions_are_those_of_scipy_stats():
    """The same numbers as scipy.stats' chi2, f and norm (compared on this machine)."""
    rng = np.random.default_rng(3)
    for _ in range(200):
        d = rng.standard_normal(6)
        cov = np.cov(rng.standard_normal((30, 6)), rowvar=False)
        stat, df, p = joint_chi2(d, cov)
        assert p == float(stats.chi2.sf(stat, df))
        x = rng.standard_normal((int(rng.integers(8, 40)), 6))
        f, df1, df2, p = joint_predictive(x, 2 * rng.standard_normal(6))
        assert p == float(stats.f.sf(f, df1, df2))
    for level in (0.5, 0.9, 0.95, 0.99):
        assert normal_quantile(level) == float(stats.norm.ppf(level))
        for df in range(1, 31):
            assert chi2_quantile(level, df) == float(stats.chi2.ppf(level, df))
    # a quadratic form a round-off below 0 is at the bottom of the support: p = 1
    assert joint_chi2([1e-12, 0.0], np.diag([1.0, -1e-30]))[2] == pytest.approx(1.0)
