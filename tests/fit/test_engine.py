"""The inference engine on ground truth: an emulator on a function of known mean and noise,
the sampler on a posterior known in closed form, the synthetic likelihood's interval
coverage on cohorts of known truth, and the design on the real model (small)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd
import pytest

from gaitfractal.fit._emulator import (
    design_points,
    emulator_inputs,
    fit_emulator,
    input_box,
    simulate_design,
    stat_columns,
)
from gaitfractal.fit._engine import fit_condition_engine, posterior_points
from gaitfractal.fit._posterior import (
    Problem,
    condition_loglik,
    condition_stats,
    emulator_error,
    prior_sd,
    sample_posterior,
)
from gaitfractal.fit._predictive import (
    cohort_points,
    predictive_check,
    simulated_checks,
    simulated_predictive_check,
)
from gaitfractal.model import SCPGParams
from gaitfractal.settings import AnalysisSettings, CleaningSettings, EngineSettings
from gaitfractal.vocabulary import ENGINE_INPUTS, ENGINE_PARAMS, ENGINE_STATS

from conftest import toy_simulate

BOUNDS = {"A": (0.5, 8.0), "gamma": (0.005, 0.08), "r0": (5.0, 100.0), "C": (5.0, 100.0),
          "n_strides": (300.0, 300.0), "f0": (0.9, 1.1)}


def _truth(x):
    """A smooth mean (2 statistics) and heteroscedastic correlated noise of known law."""
    mean = np.c_[0.3 * x[:, 0] - 0.2 * x[:, 1] ** 2 + 0.1 * x[:, 0] * x[:, 1],
                 np.sin(x[:, 1]) + 0.05 * x[:, 2]]
    sd = np.c_[0.1 * np.exp(0.3 * x[:, 0]), 0.05 + 0.0 * x[:, 0]]
    return mean, sd, 0.6


def _draw(x, rng):
    mean, sd, rho = _truth(x)
    z1 = rng.standard_normal(x.shape[0])
    z2 = rho * z1 + np.sqrt(1 - rho ** 2) * rng.standard_normal(x.shape[0])
    return mean + sd * np.c_[z1, z2]


def test_emulator_recovers_a_known_mean_noise_and_correlation():
    rng = np.random.default_rng(3)
    lo, hi = -np.ones(3), np.ones(3)
    x = rng.uniform(lo, hi, (2000, 3))
    em = fit_emulator(x, _draw(x, rng), lo, hi, degree=3)
    test = rng.uniform(-0.8, 0.8, (200, 3))
    mean, cov = em.predict(test)
    true_mean, true_sd, rho = _truth(test)
    # mean error well below the noise (a cubic fits this smooth mean closely)
    assert np.max(np.abs(mean - true_mean) / true_sd) < 0.25
    sd = np.sqrt(np.diagonal(cov, axis1=1, axis2=2))
    assert np.median(np.abs(sd / true_sd - 1)) < 0.1
    assert em.corr[0, 1] == pytest.approx(rho, abs=0.05)
    assert np.all(np.abs(em.loo_rmse - 1) < 0.1)


def test_emulator_error_is_noise_free_for_a_good_emulator_and_sees_a_biased_one():
    rng = np.random.default_rng(4)
    lo, hi = -np.ones(3), np.ones(3)
    x = rng.uniform(lo, hi, (2000, 3))
    em = fit_emulator(x, _draw(x, rng), lo, hi, degree=3)
    pts = rng.uniform(-0.8, 0.8, (60, 3))
    xr = np.repeat(pts, 20, axis=0)
    groups = np.repeat(np.arange(60), 20)
    err, table = emulator_error(em, xr, _draw(xr, rng), groups)
    assert np.all(table.error_sd < 0.2)
    # a linear emulator misses the curvature: its measured error is large
    lin = fit_emulator(x, _draw(x, rng), lo, hi, degree=1)
    _, table_lin = emulator_error(lin, xr, _draw(xr, rng), groups)
    assert table_lin.error_sd.iloc[0] > max(0.3, 2 * table.error_sd.iloc[0])


def test_sampler_matches_a_closed_form_gaussian_posterior():
    cov = np.array([[1.0, 0.8], [0.8, 1.0]]) * 0.04
    inv = np.linalg.inv(cov)
    centre = np.array([0.5, -0.2])

    def loglik(t):
        d = t - centre
        return -0.5 * np.einsum("pi,ij,pj->p", d, inv, d)

    prob = Problem(("a", "b"), np.array([-3.0, -3.0]), np.array([3.0, 3.0]), loglik)
    post = sample_posterior(prob, n_walkers=24, n_steps=1500, burn=300, seed=5)
    ess = post.diagnostics["ess"]
    se = 0.2 / np.sqrt(ess)
    assert np.allclose(post.samples.mean(axis=0), centre, atol=5 * se)
    assert np.allclose(np.cov(post.samples, rowvar=False), cov, atol=0.006)
    assert post.diagnostics["rhat"] < 1.05 and ess > 500
    assert 0.2 < post.diagnostics["acceptance"] < 0.9
    s = post.summary()
    assert list(s.param) == ["a", "b"] and not s.prior_only.any()


def test_sampler_is_reproducible_and_seeded():
    prob = Problem(("a",), np.array([-1.0]), np.array([1.0]), lambda t: -t[:, 0] ** 2)
    a = sample_posterior(prob, n_walkers=8, n_steps=100, burn=10, seed=2).samples
    b = sample_posterior(prob, n_walkers=8, n_steps=100, burn=10, seed=2).samples
    c = sample_posterior(prob, n_walkers=8, n_steps=100, burn=10, seed=3).samples
    assert np.array_equal(a, b) and not np.array_equal(a, c)


def test_the_sampler_starts_in_a_support_too_small_for_prior_draws():
    """A likelihood whose support is a tiny part of the box (a local emulator's region):
    the 1024 prior draws miss it, the problem's candidate points do not."""
    centre = np.array([0.3, -0.2])

    def loglik(t):
        r = np.linalg.norm(t - centre, axis=1)
        return np.where(r < 0.01, -np.sum(t ** 2, axis=1), -np.inf)

    lo, hi = -np.ones(2), np.ones(2)
    with pytest.raises(ValueError, match="no finite log density"):
        sample_posterior(Problem(("a", "b"), lo, hi, loglik), n_walkers=4, n_steps=20,
                         burn=5, seed=1)
    near = centre + 0.004 * np.random.default_rng(0).uniform(-1, 1, (8, 2))
    post = sample_posterior(Problem(("a", "b"), lo, hi, loglik, near), n_walkers=4,
                            n_steps=20, burn=5, seed=1)
    assert np.all(np.linalg.norm(post.samples - centre, axis=1) < 0.01)


def test_a_flat_likelihood_is_reported_as_prior_only():
    prob = Problem(("a",), np.array([0.0]), np.array([1.0]), lambda t: np.zeros(len(t)))
    post = sample_posterior(prob, n_walkers=8, n_steps=800, burn=100, seed=1)
    assert bool(post.summary().prior_only.iloc[0])


def test_a_likelihood_open_towards_one_end_is_reported_at_the_prior_edge():
    """Data that bound a parameter from above only (the free walks' A): the interval
    reaches the prior's lower end and is flagged as a bound, not prior-only; a bounded
    one is not flagged."""
    open_low = Problem(("a",), np.array([0.0]), np.array([10.0]),
                       lambda t: np.where(t[:, 0] < 3.0, 0.0, -0.5 * (t[:, 0] - 3.0) ** 2 / 0.1))
    s = sample_posterior(open_low, n_walkers=8, n_steps=1500, burn=300, seed=2).summary()
    assert bool(s.prior_edge.iloc[0]) and not bool(s.prior_only.iloc[0])
    assert s.low.iloc[0] == 0.0  # the interval runs to the end it cannot exclude
    bounded = Problem(("a",), np.array([0.0]), np.array([10.0]),
                      lambda t: -0.5 * (t[:, 0] - 5.0) ** 2 / 0.25)
    s = sample_posterior(bounded, n_walkers=8, n_steps=1500, burn=300, seed=2).summary()
    assert not bool(s.prior_edge.iloc[0])


def test_a_prior_uniform_in_the_parameter_weights_the_log_scale_by_exp():
    """A flat likelihood on log x in [0, 2] with the prior uniform in x: the draws of log
    x follow exp(t) / (e^2 - 1), whose median is log((1 + e^2) / 2); the flat likelihood
    leaves the lower end open (a bound) whichever the prior, and the prior's own SD is
    the truncated exponential's."""
    prob = Problem(("x",), np.array([0.0]), np.array([2.0]), lambda t: np.zeros(len(t)),
                   linear=(True,))
    post = sample_posterior(prob, n_walkers=16, n_steps=3000, burn=500, seed=3)
    assert post.linear == (True,)
    med = float(np.median(post.samples[:, 0]))
    assert abs(med - np.log((1 + np.e ** 2) / 2)) < 0.05
    s = post.summary()
    assert bool(s.prior_edge.iloc[0]) and s.low.iloc[0] == 0.0 and s.high.iloc[0] == 2.0
    t = np.linspace(0, 2, 200001)
    w = np.exp(t) / np.trapezoid(np.exp(t), t)
    m = np.trapezoid(t * w, t)
    assert np.isclose(prior_sd(0.0, 2.0, True), np.sqrt(np.trapezoid((t - m) ** 2 * w, t)),
                      rtol=1e-6)
    assert abs(float(s.sd_over_prior.iloc[0]) - 1.0) < 0.1


class _LinearEmulator:
    """A known linear model of two statistics in one parameter, for coverage on cohorts."""

    def __init__(self, slope, cov):
        self.slope, self.cov = np.asarray(slope), np.asarray(cov)

    def mean(self, x):
        return np.atleast_2d(x)[:, :1] * self.slope[None, :]

    def predict(self, x):
        x = np.atleast_2d(x)
        return self.mean(x), np.broadcast_to(self.cov, (x.shape[0], *self.cov.shape))


@pytest.mark.parametrize("covariance", ["data", "model"])
def test_likelihood_intervals_cover_at_their_level(covariance):
    """95 % posterior intervals of theta (grid posterior, flat prior) on 400 cohorts of
    10 subjects drawn at a known theta, one parameter and 3 statistics: coverage within
    Monte-Carlo error (SD 0.011) of 0.95."""
    rng = np.random.default_rng(11)
    cov = np.array([[1.0, 0.9, 0.3], [0.9, 1.0, 0.2], [0.3, 0.2, 1.0]])
    em = _LinearEmulator([1.0, 0.5, -0.3], cov)
    grid = np.linspace(-4, 4, 801)
    phi = np.c_[grid, np.zeros((grid.size, 3))]
    hits = []
    for _ in range(400):
        y = 0.7 * em.slope + rng.multivariate_normal(np.zeros(3), cov, size=10)
        cond = condition_stats("c", y, np.full(10, 1.0), 1.0)
        ll = condition_loglik(em, phi, cond, np.zeros((3, 3)), covariance=covariance,
                              n_free=1)
        w = np.exp(ll - ll.max())
        cdf = np.cumsum(w) / w.sum()
        lo, hi = np.interp([0.025, 0.975], cdf, grid)
        hits.append(lo <= 0.7 <= hi)
    assert 0.93 <= np.mean(hits) <= 0.975


@pytest.mark.parametrize("covariance", ["data", "model"])
def test_the_global_emulators_error_scale_is_that_share_of_the_model_covariance(covariance):
    """error_scale s adds s^2 times the model's one-series covariance: the same likelihood
    as a fixed error of that covariance (up to the data kernel's log determinant, which
    a fixed error leaves out as a constant), and a flatter one than s = 0."""
    from gaitfractal.fit._posterior import model_moments

    cov = np.array([[1.0, 0.9, 0.3], [0.9, 1.0, 0.2], [0.3, 0.2, 1.0]])
    em = _LinearEmulator([1.0, 0.5, -0.3], cov)
    rng = np.random.default_rng(5)
    y = 0.7 * em.slope + rng.multivariate_normal(np.zeros(3), cov, size=10)
    cond = condition_stats("c", y, np.full(10, 1.0), 1.0)
    phi = np.c_[np.linspace(-1, 2, 7), np.zeros((7, 3))]
    s = 0.5
    sigma = model_moments(em, phi[:1], cond)[1][0]
    scaled = condition_loglik(em, phi, cond, np.zeros((3, 3)), covariance=covariance,
                              error_scale=s)
    fixed = condition_loglik(em, phi, cond, s ** 2 * sigma, covariance=covariance)
    if covariance == "data":
        fixed = fixed - 0.5 * np.linalg.slogdet(cond.mean_cov + s ** 2 * sigma)[1]
    assert np.allclose(scaled, fixed)
    plain = condition_loglik(em, phi, cond, np.zeros((3, 3)), covariance=covariance)
    assert np.ptp(scaled) < np.ptp(plain)


@pytest.mark.parametrize("covariance, n", [("model", 2), ("model", 5), ("data", 6),
                                           ("data", 10), ("data", 20)])
def test_predictive_check_p_is_not_anticonservative(covariance, n):
    """Under the model, the predictive p-value falls below 0.05 at most about 5 % of the
    time (it is conservative), at the pipeline's sizes: the four statistics, 2-5 subjects
    (the model's covariance) and 6-20 (the data's), correlated statistics; a shifted
    cohort is rejected. 300 cohorts: the bound 0.08 is 5 % plus 2.4 Monte-Carlo SDs."""
    rng = np.random.default_rng(12)
    cov = np.array([[1.0, 0.0, 0.9, 0.3], [0.0, 1.0, 0.0, 0.2], [0.9, 0.0, 1.0, 0.3],
                    [0.3, 0.2, 0.3, 1.0]])
    em = _LinearEmulator([1.0, 0.0, 0.0, 0.0], cov)
    phi = np.c_[np.full(50, 0.0), np.zeros((50, 3))]
    ps = []
    for _ in range(300):
        y = rng.multivariate_normal(np.zeros(4), cov, size=n)
        cond = condition_stats("c", y, np.full(n, 1.0), 1.0)
        ps.append(predictive_check(em, phi, cond, np.zeros((4, 4)), covariance=covariance))
    assert np.mean(np.array(ps) < 0.05) <= 0.08
    if n < 5:
        return  # too few subjects to demand power
    y = rng.multivariate_normal([0.0, 3.0, 0.0, 0.0], cov, size=max(n, 10))
    n = max(n, 10)
    shifted = predictive_check(em, phi, condition_stats("c", y, np.full(n, 1.0), 1.0),
                               np.zeros((4, 4)), covariance=covariance)
    assert shifted < 0.05


@pytest.mark.parametrize("covariance, n", [("model", 2), ("model", 5), ("data", 6),
                                           ("data", 10), ("data", 20)])
def test_simulated_predictive_check_p_is_not_anticonservative(covariance, n):
    """The simulated check at the pipeline's sizes (20 posterior draws, each a cohort of n
    series; 2-5 subjects with the model's covariance, 6-20 with the data's; four
    correlated statistics, one of them moved by the parameter): under the model its p
    falls below 0.05 at most about 5 % of the time, and a cohort the model cannot make is
    rejected. The draws come from the parameter's posterior given the cohort. 300
    cohorts: the bound 0.08 is 5 % plus 2.4 Monte-Carlo SDs."""
    rng = np.random.default_rng(13)
    cov = np.array([[1.0, 0.0, 0.9, 0.3], [0.0, 1.0, 0.0, 0.2], [0.9, 0.0, 1.0, 0.3],
                    [0.3, 0.2, 0.3, 1.0]])
    draws = 20

    def p_value(y):
        cond = condition_stats("c", y, np.full(len(y), 1.0), 1.0)
        scale = (cond.mean_cov[0, 0] if cond.covariance(covariance) == "data"
                 else cov[0, 0] / len(y))
        theta = cond.mean[0] + np.sqrt(scale) * rng.standard_normal(draws)
        mean = np.zeros((draws, 4))
        mean[:, 0] = theta
        sim = mean[:, None, :] + rng.multivariate_normal(np.zeros(4), cov, size=(draws, len(y)))
        return simulated_predictive_check(cond, sim, covariance=covariance)

    ps = np.array([p_value(rng.multivariate_normal(np.zeros(4), cov, size=n))
                   for _ in range(300)])
    assert np.all((ps >= 0) & (ps <= 1)) and np.mean(ps < 0.05) <= 0.08
    if n < 5:
        return  # too few subjects to demand power
    m = max(n, 10)
    assert p_value(rng.multivariate_normal([0.0, 3.0, 0.0, 0.0], cov, size=m)) < 0.05


def test_simulated_predictive_check_leaves_out_failed_cohorts_and_needs_enough():
    rng = np.random.default_rng(2)
    cond = condition_stats("c", rng.normal(size=(8, 4)), np.full(8, 500.0), 1.0)
    sim = rng.normal(size=(20, 8, 4))
    p = simulated_predictive_check(cond, sim)
    broken = sim.copy()
    broken[3, 2, 1] = np.nan  # draw 3 has a failed series: left out
    assert simulated_predictive_check(cond, broken) == pytest.approx(
        simulated_predictive_check(cond, np.delete(sim, 3, axis=0)))
    assert p != simulated_predictive_check(cond, np.delete(sim, 3, axis=0))
    assert np.isnan(simulated_predictive_check(cond, sim[:1]))  # one cohort: no check
    with pytest.raises(ValueError, match=r"shape \(draws, 8, 4\)"):
        simulated_predictive_check(cond, sim[:, :5])


def test_data_covariance_needs_enough_subjects():
    cond = condition_stats("c", np.zeros((3, 4)), np.full(3, 500.0), 1.0)
    assert cond.covariance() == "model"
    with pytest.raises(ValueError, match="at least 6 subjects"):
        cond.covariance("data")


def test_design_points_fill_the_box_and_are_seeded():
    d = design_points(BOUNDS, 64, 3)
    assert list(d.columns) == [*ENGINE_INPUTS, "seed"]
    for k in ("A", "gamma", "r0", "C"):
        lo, hi = BOUNDS[k]
        assert d[k].between(lo, hi).all() and d[k].max() / d[k].min() > (hi / lo) ** 0.9
    assert design_points(BOUNDS, 64, 3).equals(d)
    assert not design_points(BOUNDS, 64, 3, stream_key=1).equals(d)
    with pytest.raises(ValueError, match="bounds lacks"):
        design_points({"A": (1, 2)}, 8, 0)


def test_design_on_the_real_model_is_chunk_invariant():
    """Simulated in one piece or in two chunks, every point's statistics are the same."""
    d = design_points(BOUNDS, 8, 1)
    analysis, cleaning = AnalysisSettings(), CleaningSettings()
    base = SCPGParams(transient=20)
    whole = simulate_design(d, base, analysis=analysis, cleaning=cleaning)
    parts = [simulate_design(d.iloc[i:i + 4], base, analysis=analysis, cleaning=cleaning)
             for i in (0, 4)]
    joined = np.vstack([stat_columns(p) for p in parts])
    assert np.array_equal(stat_columns(whole), joined, equal_nan=True)
    assert list(whole.columns[-5:]) == [*ENGINE_STATS, "ok"]
    assert whole.ok.sum() >= 6
    x = emulator_inputs(whole)
    lo, hi = input_box(BOUNDS)
    assert np.all((x >= lo - 1e-9) & (x <= hi + 1e-9))


def test_engine_path_recovers_known_parameters_of_a_toy_model():
    truth = {"A": 2.0, "gamma": 0.02, "r0": 40.0, "C": 20.0}
    bounds = {**BOUNDS, "n_strides": (500.0, 500.0), "f0": (1.0, 1.0)}
    obs = toy_simulate(pd.DataFrame([{**truth, "n_strides": 500, "f0": 1.0, "seed": s}
                                      for s in range(10)]))
    cond = condition_stats("toy", obs[list(ENGINE_STATS)].to_numpy(), obs.n_strides, 1.0)
    table = toy_simulate(design_points(bounds, 512, 1))
    settings = EngineSettings(A_min=0.5, A_max=8.0, gamma_min=0.005, gamma_max=0.08,
                              r0_min=5.0, r0_max=100.0, C_min=5.0, C_max=100.0, degree=2,
                              local_degree=2, rounds=1, local_points=256, check_points=16,
                              check_replicates=8, walkers=16, steps=800, burn=300, seed=3)
    assert all(settings.bounds()[p] == BOUNDS[p] for p in ENGINE_PARAMS)
    fit = fit_condition_engine(cond, table, toy_simulate, settings, key=0)
    s = fit.summary.set_index("param")
    for p, v in {**truth, "r0/C": 2.0}.items():
        assert s.loc[p, "low"] <= v <= s.loc[p, "high"], (p, s.loc[p].to_dict())
    # the statistics see r0 / C, not r0 and C: C is flagged, the ratio is not
    assert not s.loc["r0/C", "prior_only"] and not s.loc["A", "prior_only"]
    assert fit.emulator_check.error_sd.max() < 0.3  # the toy is quadratic-exact
    # the round-0 rows measure the global emulator at the same held-out points
    assert sorted(set(fit.emulator_check["round"])) == [0, 1]
    # the posterior never leaves the region of the local design it was sampled on
    assert fit.region.contains(fit.posterior.samples).all()
    far = np.log([[8.0, 0.08, 5.0, 100.0]])  # a corner of the box far from the truth
    assert not fit.region.contains(far).all()
    assert 0.05 < fit.predictive_p <= 1 and fit.covariance == "data"
    # the local points lie inside the prior box, at the condition's pace
    pts = posterior_points(fit.posterior, cond, 20, spread=1.5, seed=1, key=0, replicates=3)
    assert len(pts) == 60 and pts.point.nunique() == 20 and (pts.f0 == 1.0).all()
    assert pts.A.between(*BOUNDS["A"]).all() and pts.seed.nunique() == 60
    # the predictive check simulated at 20 posterior draws: the model fits its own cohort,
    # and a cohort whose sigma is 3 times the model's is rejected by the same draws
    checked = simulated_checks([(fit, cond, 0)], toy_simulate, n_draws=20, seed=3)[0]
    assert checked.predictive == "simulated" and fit.predictive == "emulator"
    assert 0.05 < checked.predictive_p <= 1
    assert checked.predictive_p_emulator == fit.predictive_p
    again = simulated_checks([(fit, cond, 0)], toy_simulate, n_draws=20, seed=3)[0]
    assert again.predictive_p == checked.predictive_p
    wide = dataclasses.replace(cond, y=cond.y + np.array([0.0, np.log(3.0), 0.0, 0.0]))
    assert simulated_checks([(fit, wide, 0)], toy_simulate, n_draws=20,
                            seed=3)[0].predictive_p < 0.05
    assert simulated_checks([(fit, cond, 0)], toy_simulate, n_draws=0, seed=3)[0] is fit


def test_cohort_points_are_one_series_per_subject_and_draw_with_own_seeds():
    cond = condition_stats("c", np.zeros((3, 4)), [300.4, 500.0, 701.6], 1.2)
    phi = np.log([[1.0, 0.02, 30.0, 20.0], [2.0, 0.03, 40.0, 25.0]])
    pts = cohort_points(phi, cond, seed=5, key=7)
    assert len(pts) == 6 and list(pts["draw"]) == [0, 0, 0, 1, 1, 1]
    assert list(pts["n_strides"]) == [300, 500, 702] * 2 and (pts.f0 == 1.2).all()
    assert np.allclose(pts[list(ENGINE_PARAMS)].to_numpy(), np.exp(np.repeat(phi, 3, axis=0)))
    assert pts.seed.nunique() == 6
    assert pts.seed.tolist() == cohort_points(phi, cond, seed=5, key=7).seed.tolist()
    assert pts.seed.tolist() != cohort_points(phi, cond, seed=5, key=8).seed.tolist()


def test_design_stamp_names_its_settings_and_refuses_mixed_chunks():
    from gaitfractal.fit import check_design, design_stamp

    config = {"engine_seed": 1, "engine_steps": 100, "scpg_mu": 1.0}
    stamp = design_stamp(config, database="umwdb")
    # a sampler key is not the design's: same stamp; a design key or the database: another
    assert design_stamp({**config, "engine_steps": 9}, database="umwdb") == stamp
    assert design_stamp({**config, "engine_seed": 2}, database="umwdb") != stamp
    assert design_stamp(config, database="gaitdb") != stamp
    keys = {EngineSettings.config_key(f.name) for f in dataclasses.fields(EngineSettings)}
    assert set(EngineSettings.DESIGN_KEYS) <= keys
    good = pd.DataFrame({"settings_hash": [stamp] * 2, "commit": ["abc"] * 2})
    check_design(good, stamp)
    with pytest.raises(ValueError, match="other settings"):
        check_design(good.assign(settings_hash=["x", stamp]), stamp)
    with pytest.raises(ValueError, match="different code"):
        check_design(good.assign(commit=["abc", "def"]), stamp)


def test_fixed_parameters_the_split_path_and_each_subjects_A():
    """A fit of A alone (gamma, r0, C held at their truths) holds the truth; the pipeline's
    two steps (refinement design, then the fit from it) equal the one-call path; each
    subject's A interval (one series' likelihood on a grid) holds the truth for most of
    ten subjects and is flagged at the prior's edge only there."""
    from gaitfractal.fit._engine import fit_from_design, local_design, subject_fits

    truth = {"A": 2.0, "gamma": 0.02, "r0": 40.0, "C": 20.0}
    bounds = {**BOUNDS, "n_strides": (500.0, 500.0), "f0": (1.0, 1.0)}
    obs = toy_simulate(pd.DataFrame([{**truth, "n_strides": 500, "f0": 1.0, "seed": 50 + s}
                                      for s in range(10)]))
    cond = condition_stats("toy", obs[list(ENGINE_STATS)].to_numpy(), obs.n_strides, 1.0)
    table = toy_simulate(design_points(bounds, 512, 1))
    settings = EngineSettings(A_min=0.5, A_max=8.0, gamma_min=0.005, gamma_max=0.08,
                              r0_min=5.0, r0_max=100.0, C_min=5.0, C_max=100.0, degree=2,
                              local_degree=2, rounds=1, local_points=128, check_points=8,
                              check_replicates=4, walkers=8, steps=600, burn=200, seed=3)
    fixed = {k: v for k, v in truth.items() if k != "A"}
    one = fit_condition_engine(cond, table, toy_simulate, settings, key=0, free=("A",),
                               fixed=fixed)
    local = local_design(cond, table, toy_simulate, settings, key=0, free=("A",),
                         fixed=fixed)
    two = fit_from_design(cond, table, local, settings, key=0, free=("A",), fixed=fixed)
    assert np.array_equal(one.posterior.samples, two.posterior.samples)
    assert one.posterior.names == ("A",) and (local.gamma == 0.02).all()
    assert set(local.role) == {"train", "check"} and (local["round"] == 1).all()
    s = one.summary.set_index("param")
    assert s.loc["A", "low"] <= 2.0 <= s.loc["A", "high"]
    assert s.loc["gamma", "fixed"] and s.loc["gamma", "median"] == pytest.approx(0.02)
    assert s.loc["r0/C", "fixed"] and s.loc["r0/C", "median"] == pytest.approx(2.0)
    subj = subject_fits(one, cond)
    assert len(subj) == 10 and (subj.A_low <= subj.A).all() and (subj.A <= subj.A_high).all()
    held = ((subj.A_low <= 2.0) & (2.0 <= subj.A_high)).sum()
    assert held >= 8, subj
    assert set(subj.at_boundary) <= {"", "lower", "upper"}
    # each subject's grid is kept to the fit's region along A (within its radius of the
    # local design's training points)
    a = np.log(local.loc[local.role == "train", "A"].to_numpy())
    reach = one.region.radius * a.std(ddof=1)
    assert (np.log(subj.A_low) >= a.min() - reach - 1e-9).all()
    assert (np.log(subj.A_high) <= a.max() + reach + 1e-9).all()


def test_refinement_designs_in_one_batch_or_in_workers_equal_one_condition_at_a_time():
    """The pipeline simulates every condition's refinement series in one call: the tables
    are those of each condition alone (two rounds, so the second round's posterior is
    sampled on the first round's local emulator)."""
    from gaitfractal.fit._engine import local_design, refinement_designs

    bounds = {**BOUNDS, "n_strides": (500.0, 500.0), "f0": (1.0, 1.0)}
    table = toy_simulate(design_points(bounds, 256, 2))
    settings = EngineSettings(A_min=0.5, A_max=8.0, gamma_min=0.005, gamma_max=0.08,
                              r0_min=5.0, r0_max=100.0, C_min=5.0, C_max=100.0, degree=2,
                              local_degree=2, rounds=2, local_points=64, check_points=4,
                              check_replicates=3, walkers=8, steps=200, burn=50, seed=5)
    tasks = []
    for i, A in enumerate((1.0, 4.0)):
        obs = toy_simulate(pd.DataFrame([{"A": A, "gamma": 0.02, "r0": 40.0, "C": 20.0,
                                          "n_strides": 500, "f0": 1.0, "seed": 10 * i + s}
                                         for s in range(8)]))
        cond = condition_stats(f"c{i}", obs[list(ENGINE_STATS)].to_numpy(), obs.n_strides,
                               1.0)
        tasks.append((cond, 100 * (i + 1), {}))
    calls = []

    def counted(points):
        calls.append(len(points))
        return toy_simulate(points)

    both = refinement_designs(tasks, table, counted, settings)
    assert calls == [2 * (64 + 4 * 3)] * 2  # one call per round for both conditions
    for (cond, key, _), batch in zip(tasks, both, strict=True):
        alone = local_design(cond, table, toy_simulate, settings, key=key)
        pd.testing.assert_frame_equal(batch.reset_index(drop=True), alone)
        assert list(batch["round"].unique()) == [1, 2]
    # the first posteriors sampled in two worker processes: the same tables, bit for bit
    pooled = refinement_designs(tasks, table, toy_simulate, settings, n_jobs=2)
    for batch, other in zip(both, pooled, strict=True):
        pd.testing.assert_frame_equal(batch, other, check_exact=True)
