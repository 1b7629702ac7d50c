"""Tests of gaitfractal.fit: exact toy tables first, then parameter recovery on a
synthetic SCPG cohort with known amplitudes."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from gaitfractal import fit
from gaitfractal.data import clean_series
from gaitfractal.estimators import dfa_alpha, gaussian_fit, local_holder_exponents
from gaitfractal.fit import (
    DEFAULT_STATS,
    STATS,
    default_A_grid,
    fit_cohort,
    fit_condition,
    fit_paper_model,
    fit_subjects,
    objective_curve,
    paper_model_table,
    refine_grid,
    series_statistics,
    simulated_means,
    simulation_table,
)
from gaitfractal.fit._design import data_f0n, model_base
from gaitfractal.model import SCPGParams, paper_params, simulate
from gaitfractal.paper import PACE_F0, PAPER_A, PUBLISHED
from gaitfractal.settings import AnalysisSettings, CleaningSettings, ModelSettings

# statistic k of the toy tables = INTERCEPT[k] + SLOPE[k] * ln A  (+ zero-mean seed noise)
INTERCEPT = {"h0": -0.2, "sigma": 0.08, "cv": 0.02, "alpha": 0.8, "mean_s": 1.1}
SLOPE = {"h0": -0.15, "sigma": 0.001, "cv": -0.002, "alpha": -0.12, "mean_s": 0.0}
GRID = default_A_grid(0.25, 32.0, 2)


def linear_stats(A: float) -> dict[str, float]:
    return {k: INTERCEPT[k] + SLOPE[k] * math.log(A) for k in STATS}


def toy_table(grid=GRID, n_seeds: int = 6, noise: float = 0.05) -> pd.DataFrame:
    """Exact table: per-seed deviations come in +/- pairs, so seed means are exactly linear."""
    assert n_seeds % 2 == 0
    rng = np.random.default_rng(11)
    dev = rng.standard_normal((len(grid), n_seeds // 2, len(STATS))) * noise
    dev = np.concatenate([dev, -dev], axis=1)
    rows = []
    for i, A in enumerate(grid):
        base = linear_stats(A)
        for s in range(n_seeds):
            rows.append({"A": float(A), "seed": s, "n_strides": 1000,
                         **{k: base[k] + dev[i, s, j] * abs(base[k])
                            for j, k in enumerate(STATS)},
                         "ok": True})
    return pd.DataFrame(rows)


def toy_observed(A: float, n_subjects: int = 6, spread: float = 0.03) -> pd.DataFrame:
    """Subjects whose mean statistics equal linear_stats(A) exactly (+/- pairs)."""
    assert n_subjects % 2 == 0
    rng = np.random.default_rng(5)
    half = rng.standard_normal((n_subjects // 2, len(STATS))) * spread
    dev = np.concatenate([half, -half])
    target = linear_stats(A)
    return pd.DataFrame([{"subject": f"s{i}", **{k: target[k] * (1 + dev[i, j])
                                                  for j, k in enumerate(STATS)}}
                         for i in range(n_subjects)])


# --------------------------------------------------------------------------- toy tables


def test_simulated_means_exact_for_linear_table():
    table = toy_table()
    A = np.array([0.25, 0.3, 1.0, 2.7, 13.0, 32.0])
    got = simulated_means(table, A, stats=STATS)
    want = pd.DataFrame([linear_stats(a) for a in A])
    assert_allclose(got.to_numpy(), want[list(STATS)].to_numpy(), rtol=1e-12, atol=1e-14)
    assert list(got.columns) == list(STATS)
    with pytest.raises(ValueError, match="inside the table's grid"):
        simulated_means(table, [40.0])


@pytest.mark.parametrize("A_true", [0.31, 1.0, 2.7, 11.3, 29.0])
def test_fit_condition_exact_on_linear_table(A_true):
    table = toy_table()
    observed = toy_observed(A_true)
    res = fit_condition(observed, table, n_boot=50, rng=np.random.default_rng(0))
    assert res.A == pytest.approx(A_true, rel=1e-8)
    assert res.objective == pytest.approx(0.0, abs=1e-12)
    for k in DEFAULT_STATS:
        assert res.simulated[k] == pytest.approx(res.observed[k], rel=1e-8, abs=1e-12)
    assert res.at_boundary == ""
    assert res.A_low <= res.A <= res.A_high
    assert res.n_evaluations == len(GRID) * 6
    assert res.n_subjects == 6 and res.n_seeds == 6 and res.boot_A.shape == (50,)


def test_fit_condition_exact_at_grid_node_of_nonlinear_table():
    # PCHIP interpolates the nodes exactly, whatever the shape between them
    table = toy_table()
    table["h0"] = -0.5 * np.tanh(np.log(table["A"]) - 1.0) + table["h0"] * 0
    table["alpha"] = 1.0 / (1.0 + table["A"])
    node = GRID[9]
    obs = pd.DataFrame({"h0": [-0.5 * math.tanh(math.log(node) - 1.0)] * 2,
                        "alpha": [1.0 / (1.0 + node)] * 2})
    res = fit_condition(obs, table, stats=("h0", "alpha"), weights={"h0": 1.0, "alpha": 1.0},
                        n_boot=0, rng=np.random.default_rng(0))
    assert res.A == pytest.approx(node, rel=1e-8)
    assert math.isnan(res.A_low) and math.isnan(res.A_high)
    assert res.weight_source == "given"


def test_objective_curve_is_the_weighted_distance():
    table = toy_table()
    observed = toy_observed(3.0)
    w = {"h0": 2.0, "sigma": 0.5, "cv": 100.0, "alpha": 3.0}
    A = np.array([0.5, 3.0, 8.0])
    got = objective_curve(observed, table, A, weights=w)
    target = linear_stats(3.0)
    want = [sum(w[k] * (target[k] - linear_stats(a)[k]) ** 2 for k in w) for a in A]
    assert_allclose(got, want, rtol=1e-10, atol=1e-15)
    assert got[1] == pytest.approx(0.0, abs=1e-15)
    res = fit_condition(observed, table, weights=w, n_boot=0, rng=np.random.default_rng(0))
    assert res.objective == pytest.approx(float(objective_curve(observed, table, [res.A],
                                                                weights=w)[0]), abs=1e-14)


def test_boundary_fits_are_flagged():
    table = toy_table()
    hi = fit_condition(toy_observed(100.0), table, n_boot=0, rng=np.random.default_rng(0))
    lo = fit_condition(toy_observed(0.05), table, n_boot=0, rng=np.random.default_rng(0))
    assert hi.A == pytest.approx(32.0) and hi.at_boundary == "upper"
    assert lo.A == pytest.approx(0.25) and lo.at_boundary == "lower"


def test_default_weights():
    table = toy_table()
    observed = toy_observed(2.0)
    X = observed[list(DEFAULT_STATS)].to_numpy()
    Y = table.sort_values(["A", "seed"])[list(DEFAULT_STATS)].to_numpy().reshape(len(GRID), 6, 4)
    model = np.median(np.var(Y, axis=1, ddof=1), axis=0)
    rng = np.random.default_rng(0)
    plain = fit_condition(observed, table, n_boot=0, sim_noise=False, rng=rng)
    assert_allclose(list(plain.weights.values()), 1 / (np.var(X, axis=0) / 6), rtol=1e-12)
    assert plain.weight_source == "bootstrap"
    both = fit_condition(observed, table, n_boot=0, rng=rng)
    assert_allclose(list(both.weights.values()), 1 / (np.var(X, axis=0) / 6 + model / 6),
                    rtol=1e-12)
    assert both.weight_source == "bootstrap+sim"
    boot = fit_condition(observed, table, n_boot=400, sim_noise=False, rng=rng)
    # bootstrap variance of a mean ~ Var(ddof=0) / n
    assert_allclose(list(boot.weights.values()), list(plain.weights.values()), rtol=0.25)
    single = fit_condition(observed.iloc[:1], table, n_boot=20, sim_noise=False, rng=rng)
    assert single.weight_source == "model"
    assert_allclose(list(single.weights.values()), 1 / model, rtol=1e-12)


def test_bootstrap_is_reproducible_and_covers():
    table = toy_table()
    observed = toy_observed(4.0)
    a = fit_condition(observed, table, n_boot=100, rng=np.random.default_rng(42))
    b = fit_condition(observed, table, n_boot=100, rng=np.random.default_rng(42))
    c = fit_condition(observed, table, n_boot=100, rng=np.random.default_rng(43))
    assert_array_equal(a.boot_A, b.boot_A)
    assert a.as_row() == b.as_row()
    assert not np.array_equal(a.boot_A, c.boot_A)
    for lo, hi in (a.A_subjects, a.A_seeds, (a.A_low, a.A_high)):
        assert lo < 4.0 < hi
    row = a.as_row()
    assert {"A", "A_low", "A_high", "obs_h0", "sim_h0", "w_h0", "objective"} <= set(row)


def test_fit_subjects_exact_on_linear_table():
    table = toy_table()
    A_true = [0.4, 1.7, 5.0, 20.0]
    observed = pd.DataFrame([{"subject": f"p{i}", **linear_stats(a)}
                             for i, a in enumerate(A_true)])
    out = fit_subjects(observed, table, n_boot=40, rng=np.random.default_rng(1))
    assert list(out.subject) == ["p0", "p1", "p2", "p3"]
    assert_allclose(out.A, A_true, rtol=1e-7)
    assert_allclose(out.objective, 0.0, atol=1e-12)
    assert np.all(out.A_low <= out.A) and np.all(out.A <= out.A_high)
    again = fit_subjects(observed, table, n_boot=40, rng=np.random.default_rng(1))
    pd.testing.assert_frame_equal(out, again)


def test_refine_grid():
    table = pd.DataFrame({"A": [1.0, 2.0, 4.0, 8.0], "seed": 0})
    new = refine_grid(table, 3.0)  # nearest node 4: refine (2, 4) and (4, 8)
    assert_allclose(new, [2 * 2 ** (1 / 3), 2 * 2 ** (2 / 3), 4 * 2 ** (1 / 3), 4 * 2 ** (2 / 3)])
    assert_allclose(refine_grid(table, 1.0, points_per_interval=1), [math.sqrt(2)])
    assert refine_grid(table, 3.0, points_per_interval=0).size == 0


def test_default_grid():
    assert_allclose(default_A_grid(), 0.25 * 2.0 ** (np.arange(15) / 2))
    assert default_A_grid()[-1] == pytest.approx(32.0)


# --------------------------------------------------------------------------- input checks


def test_errors_name_the_argument():
    table = toy_table()
    observed = toy_observed(2.0)
    rng = np.random.default_rng(0)
    with pytest.raises(ValueError, match="observed is empty"):
        fit_condition(observed.iloc[:0], table, rng=rng)
    with pytest.raises(ValueError, match="unknown stat name 'hurst'"):
        fit_condition(observed, table, stats=("h0", "hurst"), rng=rng)
    with pytest.raises(ValueError, match="too few seeds"):
        fit_condition(observed, table[table.seed == 0], rng=rng)
    with pytest.raises(ValueError, match="one row per"):
        fit_condition(observed, table.iloc[1:], rng=rng)
    with pytest.raises(ValueError, match="observed lacks columns"):
        fit_condition(observed.drop(columns="cv"), table, rng=rng)
    with pytest.raises(ValueError, match="NaN"):
        fit_condition(observed.assign(h0=np.nan), table, rng=rng)
    with pytest.raises(ValueError, match="rng must be a numpy.random.Generator"):
        fit_condition(observed, table, rng=0)
    with pytest.raises(ValueError, match="ci must lie"):
        fit_condition(observed, table, ci=95, rng=rng)
    base = paper_params("normal", False)
    with pytest.raises(ValueError, match="A_grid must be finite and positive"):
        simulation_table(base, [0.0, 1.0], 200, [0, 1])
    with pytest.raises(ValueError, match="A_grid must be strictly increasing"):
        simulation_table(base, [2.0, 1.0], 200, [0, 1])
    with pytest.raises(ValueError, match="seeds has duplicates"):
        simulation_table(base, [1.0, 2.0], 200, [0, 0])
    with pytest.raises(ValueError, match="one length per seed"):
        simulation_table(base, [1.0, 2.0], [200, 300, 400], [0, 1])
    with pytest.raises(ValueError, match="too few seeds"):
        fit_cohort(pd.DataFrame({"subject": ["a"]}), seeds=[0], rng=rng)
    with pytest.raises(ValueError, match="observed is empty"):
        fit_cohort(pd.DataFrame(), seeds=[0, 1], rng=rng)
    with pytest.raises(ValueError, match="observed lacks columns"):
        fit_cohort(observed, seeds=[0, 1], rng=rng)
    cohort = observed.assign(pace="normal", metronome="no", n_strides=1000)
    with pytest.raises(ValueError, match="metronome must be boolean"):
        fit_cohort(cohort, seeds=[0, 1], rng=rng)


# --------------------------------------------------------------------------- real pieces


def stats_of(x, analysis=AnalysisSettings()):
    """The fit's statistics of one series (as a simulation table row holds them)."""
    stats, ok = series_statistics(x, analysis)
    assert ok
    return stats


def test_series_statistics_matches_the_estimators():
    raw = 1.0 + 0.02 * np.random.default_rng(3).standard_normal(3000)
    s = stats_of(raw)
    assert set(s) == set(STATS)
    # a simulated series is processed as a record: its warm-up and outliers are dropped
    x, _ = clean_series(raw, CleaningSettings(), simulated=True)
    assert 2900 < x.size < 3000 - 55
    a = AnalysisSettings()
    g = gaussian_fit(local_holder_exponents(x, **a.holder_kwargs(x.size)).h, bin_width=0.02)
    assert (s["h0"], s["sigma"]) == (g.h0, g.sigma)
    assert s["alpha"] == dfa_alpha(x, **{**a.dfa_kwargs(x.size), "max_window": x.size // 8})
    assert s["cv"] == pytest.approx(np.std(x, ddof=1) / np.mean(x), rel=1e-12)
    assert s["mean_s"] == pytest.approx(np.mean(x))
    assert abs(s["h0"] + 0.5) < 0.1 and abs(s["alpha"] - 0.5) < 0.1  # white noise
    # settings that scale with the length
    t = stats_of(raw, AnalysisSettings(s_max_fraction=1 / 32, dfa_max_window_fraction=0.1))
    assert t["alpha"] == dfa_alpha(x, **{**a.dfa_kwargs(x.size), "max_window": int(x.size * 0.1)})
    assert t["h0"] == gaussian_fit(local_holder_exponents(
        x, **{**a.holder_kwargs(x.size), "s_max": x.size / 32}).h, bin_width=0.02).h0
    # a failed simulation is a NaN row, flagged
    nan, ok = series_statistics(None, AnalysisSettings())
    assert not ok and all(np.isnan(v) for v in nan.values())
    with pytest.raises(ValueError, match="positive"):
        series_statistics(-x, AnalysisSettings())


def test_simulation_table_uses_common_random_numbers():
    base = paper_params("normal", False)
    table = simulation_table(base, [1.0, 4.0], [300, 400], [3, 5])
    assert list(table.columns) == ["A", "seed", "n_strides", *STATS, "ok"]
    assert list(zip(table.A, table.seed, table.n_strides, strict=True)) == [
        (1.0, 3, 300), (1.0, 5, 400), (4.0, 3, 300), (4.0, 5, 400)]
    for row in table.itertuples():
        # simulate() draws its inner frequencies from the seed exactly as the table does,
        # so the same frequencies drive both amplitudes
        x = simulate(dataclasses.replace(base, A=row.A), row.n_strides, row.seed)
        want = stats_of(x)
        assert {k: getattr(row, k) for k in STATS} == want
    assert table.ok.all()
    parallel = simulation_table(base, [1.0, 4.0], [300, 400], [3, 5], n_jobs=2)
    pd.testing.assert_frame_equal(table, parallel)


def test_failed_simulations_are_recorded_and_dropped():
    # gamma = 1 Hz puts inner frequencies below 0: the run is recorded as failed
    base = SCPGParams(gamma=1.0)
    table = simulation_table(base, [1.0, 2.0], 200, [0, 1])
    assert not table.ok.any() and table.h0.isna().all()
    with pytest.raises(ValueError, match="where every seed succeeded"):
        fit_condition(toy_observed(1.0), table, rng=np.random.default_rng(0))


def test_paper_model_fit_on_toy_table():
    gammas = default_A_grid(0.005, 0.08, 2)
    rows = []
    rng = np.random.default_rng(2)
    pattern = (1.0, -1.0, 0.5, -0.5)  # per-seed noise sums to zero: exact seed means
    for std, shift in ((True, 0.0), (False, 0.2)):
        for g in gammas:
            for pace in ("slow", "normal", "fast"):
                for met in (False, True):
                    h0_p, sig_p = PUBLISHED[(10 if met else 9, pace)]
                    e = 0.02 * rng.standard_normal()
                    for seed, c in enumerate(pattern):
                        rows.append({"standardize": std, "gamma": g, "seed": seed,
                                     "pace": pace, "metronome": met, "ok": True,
                                     "h0": h0_p + shift + 0.1 * math.log(g / 0.03) + c * e,
                                     "sigma": sig_p + 0.01 * math.log(g / 0.03) - c * e})
    table = pd.DataFrame(rows)
    res = fit_paper_model(table, n_boot=30, rng=np.random.default_rng(0))
    assert res.best["standardize"] is True
    assert res.best["gamma"] == pytest.approx(0.03, rel=1e-6)
    allfit = res.fits.set_index(["standardize", "subset"])
    assert allfit.loc[(True, "all"), "objective"] == pytest.approx(0.0, abs=1e-10)
    assert allfit.loc[(False, "all"), "objective"] > 1.0
    assert set(res.fits.subset) == {"all", "free", "metronome"}
    fitted = res.summary[(res.summary.standardize) & (res.summary.setting == "fitted")]
    assert len(fitted) == 12
    assert_allclose(fitted.model_mean, fitted.paper, atol=1e-8)
    assert set(res.summary.setting) == {"fitted", "paper"}
    h0_only = fit_paper_model(table, quantities=("h0",), n_boot=0, rng=np.random.default_rng(0))
    assert h0_only.best["gamma"] == pytest.approx(0.03, rel=1e-6)
    assert set(h0_only.summary.quantity) == {"h0"} and set(h0_only.fits.quantities) == {"h0"}
    with pytest.raises(ValueError, match="unknown stat name 'cv'"):
        fit_paper_model(table, quantities=("cv",), rng=np.random.default_rng(0))


def test_paper_model_table_follows_the_paper_protocol():
    table = paper_model_table([0.01, 0.02], [0, 1], standardize=(True,),
                              lengths={"normal": (300, 150)})
    assert len(table) == 2 * 2 * 2 and table.ok.all()
    free = table[(table.gamma == 0.02) & (table.seed == 1) & ~table.metronome].iloc[0]
    met = table[(table.gamma == 0.02) & (table.seed == 1) & table.metronome].iloc[0]
    assert (free.A, met.A) == (PAPER_A[("normal", False)], PAPER_A[("normal", True)])
    assert met.n_strides == 150 and free.f0 == PACE_F0["normal"]
    want = stats_of(simulate(paper_params("normal", False, gamma=0.02), 300, 1))
    assert {k: free[k] for k in STATS} == want
    res = fit_paper_model(table, target={("normal", False): (-0.093, 0.058),
                                         ("normal", True): (-0.276, 0.059)},
                          n_boot=5, rng=np.random.default_rng(0))
    assert len(res.fits) == 3 and 0.01 <= res.best["gamma"] <= 0.02


N_SUBJECTS = 10
N_FREE = 1500
RECOVERY_SEEDS = range(500, 516)


def synthetic_cohort(seed: int = 2024) -> pd.DataFrame:
    """10 subjects x 6 conditions from scpg.simulate: paper's A and f0, jittered per subject
    (A by a log-normal factor of SD 0.1, f0 by 2 %); free 1500, metronome 750 strides."""
    rng = np.random.default_rng(seed)
    rows = []
    for s in range(N_SUBJECTS):
        for pace in ("slow", "normal", "fast"):
            f0 = PACE_F0[pace] * (1 + 0.02 * rng.standard_normal())
            for met in (False, True):
                A = PAPER_A[(pace, met)] * math.exp(0.1 * rng.standard_normal())
                n = N_FREE // 2 if met else N_FREE
                x = simulate(paper_params(pace, met, f0=f0, A=A), n,
                             int(rng.integers(2**31)))
                rows.append({"subject": f"s{s:02d}", "pace": pace, "metronome": met,
                             "n_strides": n, "A_true": A, **stats_of(x)})
    return pd.DataFrame(rows)


@pytest.fixture(scope="module")
def cohort() -> pd.DataFrame:
    return synthetic_cohort()


@pytest.fixture(scope="module")
def recovered(cohort) -> fit.CohortFit:
    return fit_cohort(cohort, seeds=RECOVERY_SEEDS, n_boot=200,
                      rng=np.random.default_rng(7), n_jobs=2)


@pytest.mark.slow
def test_parameter_recovery(recovered, cohort):
    """The fitted A against the realised subject-mean A of each condition: within 20 % and
    inside the 95 % interval in at least 5 of 6 conditions. Observed and simulated series
    are processed alike (cleaned; no recorder here, so not quantised)."""
    c = recovered.conditions
    assert len(c) == 6
    realised = cohort.groupby(["pace", "metronome"]).A_true.mean()
    true = np.array([realised[(p, m)] for p, m in zip(c.pace, c.metronome, strict=True)])
    rel = c.A.to_numpy() / true - 1
    inside = (c.A_low.to_numpy() <= true) & (true <= c.A_high.to_numpy())
    report = "\n".join(f"{p:6s} metronome={m!s:5s} true {t:4.1f} fit {a:6.2f} "
                       f"[{lo:5.2f}, {hi:5.2f}]"
                       for p, m, t, a, lo, hi in zip(c.pace, c.metronome, true, c.A,
                                                     c.A_low, c.A_high, strict=True))
    assert np.sum(np.abs(rel) <= 0.20) >= 5, report
    assert inside.sum() >= 5, report
    # the metronome amplitudes are well identified: tight and ordered like the truth
    met = c[c.metronome].set_index("pace")
    assert met.loc["normal", "A"] < min(met.loc["slow", "A"], met.loc["fast", "A"]), report


@pytest.mark.slow
def test_recovery_outputs(recovered):
    c = recovered.conditions
    assert list(zip(c.pace, c.metronome, strict=True)) == [
        ("slow", False), ("normal", False), ("fast", False),
        ("slow", True), ("normal", True), ("fast", True)]
    # f0 is set from the data's mean stride
    assert_allclose(c.f0, [1 / 1.45, 1 / 1.1, 1 / 0.95, 1 / 1.45, 1 / 1.1, 1 / 0.95], rtol=0.03)
    # coarse grid (15) plus up to 4 refinement values, 16 seeds each
    assert np.all((c.n_grid >= 15) & (c.n_grid <= 19))
    assert recovered.n_evaluations == int(c.n_evaluations.sum()) == len(recovered.table)
    s = recovered.subjects
    assert len(s) == 6 * N_SUBJECTS
    assert np.all((s.A_low <= s.A) & (s.A <= s.A_high))
    # per-subject fits scatter around the cohort fit of their condition
    med = s.groupby(["pace", "metronome"]).A.median()
    cohort_A = c.set_index(["pace", "metronome"]).A
    assert np.all(np.abs(np.log(med / cohort_A.loc[med.index])) < 0.5)


def test_f0n_from_data_takes_the_normal_free_walks():
    obs = pd.DataFrame({"subject": ["1", "2", "1", "2"], "pace": ["normal"] * 2 + ["slow"] * 2,
                        "metronome": [False, False, False, False],
                        "mean_s": [1.0, 1.25, 1.4, 1.5]})
    assert data_f0n(obs) == pytest.approx(1 / 1.125)
    assert model_base(obs, ModelSettings()).f0n == pytest.approx(1 / 1.1)
    assert model_base(obs, ModelSettings(f0n_from_data=True)).f0n == pytest.approx(1 / 1.125)
    with pytest.raises(ValueError, match="normal-pace free walks"):
        data_f0n(obs[obs.pace == "slow"])
