"""Tests of the multi-parameter fit (gaitfractal.fit._surface), of fitting conditions
defined by any grouping (``by``), and of the ``fit_params`` keys: exact toy surfaces
first, then ground-truth recovery of (A, r0n) from simulated groups."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pandas as pd
import pytest
import yaml
from numpy.testing import assert_allclose

from gaitfractal import rng as streams
from gaitfractal.estimators import process
from gaitfractal.fit import (
    STATS,
    cohort_tables,
    default_A_grid,
    fit_cohort,
    fit_condition,
    fit_data,
    metronome_effect,
    series_statistics,
    simulation_table,
    split_conditions,
)
from gaitfractal.fit._per_condition import _inflated
from gaitfractal.fit._surface import (
    fit_surface,
    fit_surface_cohort,
    fit_surface_subjects,
    settings_grids,
    surface_arrays,
    surface_table,
)
from gaitfractal.model import SCPGParams, paper_params, simulate
from gaitfractal.settings import AnalysisSettings, CleaningSettings, FitSettings, check_config

from conftest import REPO

# statistic k of the toy surfaces = INTERCEPT[k] + SA[k] ln A + SR[k] ln r0n + SC[k] ln C
INTERCEPT = {"h0": -0.2, "sigma": 0.08, "cv": 0.02, "alpha": 0.8, "mean_s": 1.1}
SA = {"h0": -0.15, "sigma": 0.001, "cv": -0.002, "alpha": -0.12, "mean_s": 0.0}
SR = {"h0": 0.08, "sigma": 0.004, "cv": -0.001, "alpha": 0.09, "mean_s": 0.0}
SC = {"h0": -0.05, "sigma": 0.0, "cv": 0.0015, "alpha": -0.02, "mean_s": 0.0}
A_GRID = default_A_grid(0.25, 32.0, 2)
R_GRID = np.geomspace(2.0, 200.0, 7)
C_GRID = np.geomspace(5.0, 100.0, 4)
RECORDER = CleaningSettings(recorder_hz=300.0)


def linear_stats(A: float, r0n: float, C: float = 25.0) -> dict[str, float]:
    return {k: INTERCEPT[k] + SA[k] * math.log(A) + SR[k] * math.log(r0n)
            + SC[k] * math.log(C / 25.0) for k in STATS}


def toy_surface(grids: dict, n_seeds: int = 6, noise: float = 0.05) -> pd.DataFrame:
    """A product-grid table whose seed deviations come in +/- pairs: exact seed means."""
    rng = np.random.default_rng(11)
    names = list(grids)
    rows = []
    for node in np.array(np.meshgrid(*grids.values(), indexing="ij")).reshape(len(names), -1).T:
        values = dict(zip(names, map(float, node), strict=True))
        base = linear_stats(**values)
        dev = rng.standard_normal((n_seeds // 2, len(STATS))) * noise
        dev = np.concatenate([dev, -dev])
        for s in range(n_seeds):
            rows.append({**values, "seed": s, "n_strides": 500,
                         **{k: base[k] * (1 + dev[s, j]) for j, k in enumerate(STATS)},
                         "ok": True})
    return pd.DataFrame(rows)


def toy_observed(n_subjects: int = 6, spread: float = 0.03, **truth) -> pd.DataFrame:
    """Subjects whose mean statistics equal linear_stats(**truth) exactly (+/- pairs)."""
    rng = np.random.default_rng(5)
    half = rng.standard_normal((n_subjects // 2, len(STATS))) * spread
    dev = np.concatenate([half, -half])
    target = linear_stats(**truth)
    return pd.DataFrame([{"subject": f"s{i}", **{k: target[k] * (1 + dev[i, j])
                                                  for j, k in enumerate(STATS)}}
                         for i in range(n_subjects)])


# --------------------------------------------------------------------------- settings


def test_fit_params_are_validated_naming_the_key_and_the_allowed_sets():
    assert FitSettings().fitted == ("A",)
    assert FitSettings.from_config({"fit_params": "A,r0n"}).fitted == ("A", "r0n")
    assert FitSettings(params="A,r0n,C").fitted == ("A", "r0n", "C")
    assert FitSettings().fitted_for("groups") == ("A", "r0n")  # "" = the design's default
    for bad in ("r0n", "r0n,A", "A,C", "A,r0n,C,gamma", ",", "a"):
        with pytest.raises(ValueError, match=r"fit_params=.*must be one of '', 'A', 'A,r0n', "
                                             r"'A,r0n,C'"):
            FitSettings.from_config({"fit_params": bad})
    with pytest.raises(ValueError, match="fit_r0n_min < fit_r0n_max"):
        FitSettings(r0n_min=50, r0n_max=20)
    with pytest.raises(ValueError, match="fit_C_points=1: must be >= 2"):
        FitSettings(C_points=1)
    grids = settings_grids(FitSettings(params="A,r0n,C", r0n_min=4, r0n_max=64, r0n_points=3))
    assert list(grids) == ["A", "r0n", "C"]
    assert_allclose(grids["r0n"], [4, 16, 64])
    assert_allclose(grids["C"], np.geomspace(5, 100, 5))
    assert_allclose(grids["A"], default_A_grid())


def test_the_shipped_config_checks_the_new_keys_in_one_line_each():
    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    schema = yaml.safe_load((REPO / "workflow" / "schemas" / "config.schema.yaml").read_text())
    assert FitSettings.from_config(config).fitted == ("A",)
    assert settings_grids(FitSettings.from_config({**config, "fit_params": "A,r0n"}))[
        "r0n"].size == 7
    bad = check_config({**config, "fit_params": "r0n,A"}, schema)
    assert len(bad) == 1 and bad[0].startswith("config key fit_params='r0n,A': must be one "
                                               "of ['', 'A', 'A,r0n', 'A,r0n,C']")
    bad = check_config({**config, "fit_r0n_min": 300}, schema)
    assert bad == ["need 0 < fit_r0n_min < fit_r0n_max and fit_r0n_points >= 2, got 300.0, "
                   "200.0, 7"]


def test_subset_passes_the_surface_keys_only_when_more_than_A_is_fitted():
    config = {"fit_seed": 1, "fit_params": "A", "fit_r0n_min": 3, "fit_C_points": 4}
    assert FitSettings.subset(config) == {"fit_seed": 1}
    assert FitSettings.subset({**config, "fit_params": "A,r0n"}) == {
        **config, "fit_params": "A,r0n"}
    assert FitSettings.subset(config, surface=True) == config


# --------------------------------------------------------------------------- toy surfaces


@pytest.mark.parametrize("truth", [(0.4, 3.0), (2.7, 25.0), (11.0, 150.0)])
def test_fit_surface_is_exact_on_a_linear_surface(truth):
    table = toy_surface({"A": A_GRID, "r0n": R_GRID})
    observed = toy_observed(A=truth[0], r0n=truth[1])
    res = fit_surface(observed, table, n_boot=30, rng=np.random.default_rng(0))
    assert res.params == ("A", "r0n")
    assert res.estimate["A"] == pytest.approx(truth[0], rel=1e-5)
    assert res.estimate["r0n"] == pytest.approx(truth[1], rel=1e-5)
    assert res.objective == pytest.approx(0.0, abs=1e-9)
    assert res.at_boundary == {"A": "", "r0n": ""} and res.boundary == ""
    for p, t in zip(res.params, truth, strict=True):
        assert res.low[p] <= t <= res.high[p]
        assert res.subjects_interval[p][0] <= t <= res.subjects_interval[p][1]
    assert res.boot.shape == (30, 2)
    row = res.as_row()
    assert list(row)[:6] == ["A", "A_low", "A_high", "r0n", "r0n_low", "r0n_high"]
    assert {"at_boundary_A", "at_boundary_r0n", "n_grid_r0n", "obs_h0", "w_alpha"} <= set(row)
    assert row["n_grid"] == A_GRID.size * R_GRID.size
    assert row["n_evaluations"] == A_GRID.size * R_GRID.size * 6


def test_fit_surface_with_three_parameters_and_a_boundary():
    table = toy_surface({"A": A_GRID[::2], "r0n": R_GRID[::2], "C": C_GRID}, n_seeds=4)
    res = fit_surface(toy_observed(A=3.0, r0n=12.0, C=40.0), table, params="A,r0n,C",
                      n_boot=0, rng=np.random.default_rng(0))
    assert_allclose([res.estimate[p] for p in ("A", "r0n", "C")], [3.0, 12.0, 40.0],
                    rtol=1e-4)
    assert all(math.isnan(v) for v in res.low.values())
    # a truth beyond the r0n grid: the fit stays inside the grid and says so
    out = fit_surface(toy_observed(A=3.0, r0n=400.0), toy_surface({"A": A_GRID, "r0n": R_GRID}),
                      n_boot=0, rng=np.random.default_rng(0))
    assert out.estimate["r0n"] == pytest.approx(200.0)
    assert out.at_boundary["r0n"] == "upper" and out.boundary == "r0n:upper"


def test_a_one_axis_surface_agrees_with_the_one_parameter_fit():
    table = toy_surface({"A": A_GRID, "r0n": [25.0]})
    observed = toy_observed(A=1.9, r0n=25.0)
    one = fit_condition(observed, table.drop(columns="r0n"), n_boot=0,
                        rng=np.random.default_rng(0))
    res = fit_surface(observed, table, params="A", n_boot=0, rng=np.random.default_rng(0))
    assert res.estimate["A"] == pytest.approx(one.A, rel=1e-7)
    assert res.weights == one.weights and res.simulated == pytest.approx(one.simulated)


def test_failed_nodes_drop_whole_slices():
    table = toy_surface({"A": A_GRID, "r0n": R_GRID})
    # one failed node drops its A slice (the smaller share of nodes), as the 1-D fit would
    bad = (table.A == A_GRID[3]) & (table.r0n == R_GRID[2]) & (table.seed == 1)
    arr = surface_arrays(table.assign(ok=~bad), ("h0", "alpha"), ("A", "r0n"))
    assert arr.n_dropped == {"A": 1, "r0n": 0} and A_GRID[3] not in arr.axes[0]
    # a failed r0n value at every A drops that r0n slice instead
    arr = surface_arrays(table.assign(ok=table.r0n != R_GRID[-1]), ("h0",), ("A", "r0n"))
    assert arr.n_dropped == {"A": 0, "r0n": 1} and arr.axes[1][-1] == R_GRID[-2]
    res = fit_surface(toy_observed(A=2.0, r0n=10.0), table.assign(ok=~bad), n_boot=0,
                      rng=np.random.default_rng(0))
    assert res.estimate["A"] == pytest.approx(2.0, rel=1e-5)
    with pytest.raises(ValueError, match="fewer than 2 values of"):
        surface_arrays(table.assign(ok=table.r0n == R_GRID[0]), ("h0",), ("A", "r0n"))
    with pytest.raises(ValueError, match="one row per"):
        surface_arrays(table.iloc[1:], ("h0",), ("A", "r0n"))
    with pytest.raises(ValueError, match="params='A,C' is not allowed"):
        fit_surface(toy_observed(A=2.0, r0n=10.0), table, params=("A", "C"),
                    rng=np.random.default_rng(0))


def test_fit_surface_subjects_is_exact_on_a_linear_surface():
    table = toy_surface({"A": A_GRID, "r0n": R_GRID})
    truths = [(0.5, 4.0), (2.0, 30.0), (8.0, 120.0)]
    observed = pd.DataFrame([{"subject": f"p{i}", **linear_stats(a, r)}
                             for i, (a, r) in enumerate(truths)])
    out = fit_surface_subjects(observed, table, n_boot=20, rng=np.random.default_rng(1))
    assert list(out.columns[:7]) == ["subject", "A", "A_low", "A_high", "r0n", "r0n_low",
                                     "r0n_high"]
    assert_allclose(out.A, [t[0] for t in truths], rtol=1e-5)
    assert_allclose(out.r0n, [t[1] for t in truths], rtol=1e-5)
    assert np.all((out.A_low <= out.A) & (out.A <= out.A_high))
    again = fit_surface_subjects(observed, table, n_boot=20, rng=np.random.default_rng(1))
    pd.testing.assert_frame_equal(out, again)


# --------------------------------------------------------------------------- real pieces


def test_surface_table_shares_each_seeds_random_numbers_across_the_grid():
    base = paper_params("normal", False)
    table = surface_table(base, {"A": [1.0, 4.0], "r0n": [10.0, 40.0]}, [300, 350], [3, 5])
    assert list(table.columns) == ["A", "r0n", "seed", "n_strides", *STATS, "ok"]
    for r0n in (10.0, 40.0):
        one = simulation_table(dataclasses.replace(base, r0n=r0n), [1.0, 4.0], [300, 350],
                               [3, 5])
        got = table[table.r0n == r0n].drop(columns="r0n").reset_index(drop=True)
        pd.testing.assert_frame_equal(got, one)
    parallel = surface_table(base, {"A": [1.0, 4.0], "r0n": [10.0, 40.0]}, [300, 350], [3, 5],
                             n_jobs=2)
    pd.testing.assert_frame_equal(table, parallel)


def group_observed(groups, n_subjects: int, n_strides: int, seed: int,
                   jitter_f0: float = 0.03) -> pd.DataFrame:
    """Subjects of named groups with known (A, r0n), each from its own seed, walking at
    their own pace (f0n = f0, so r0 = r0n), processed as 300 Hz records are."""
    rng = np.random.default_rng(seed)
    rows = []
    for name, (A, r0n) in groups.items():
        for i in range(n_subjects):
            f0 = 1.0 * (1 + jitter_f0 * rng.standard_normal())
            x = simulate(SCPGParams(f0=f0, f0n=f0, A=A, r0n=r0n), n_strides,
                         int(rng.integers(2**31)))
            s = process(x, RECORDER, AnalysisSettings(), simulated=True).summary
            rows.append({"subject": f"{name}{i:02d}", "condition": name,
                         **{k: s[k] for k in ("n_strides", "n_raw", "mean_s", "h0", "sigma",
                                              "cv", "alpha")}})
    return pd.DataFrame(rows)


def test_conditions_by_any_grouping():
    obs = group_observed({"PD": (2.0, 10.0), "age 3.0-6.1 y": (6.0, 60.0)}, 3, 300, 1)
    obs = obs.iloc[[3, 0, 1, 2, 4, 5]]  # "age ..." appears first
    conds = split_conditions(obs, ("h0",), SCPGParams(), 4, by=("condition",))
    assert [c.label for c in conds] == ["age 3.0-6.1 y", "PD"]
    assert [c.key for c in conds] == [("age 3.0-6.1 y",), ("PD",)]
    assert all(c.params.f0n == c.f0 and c.pace is None for c in conds)
    assert conds[1].f0 == pytest.approx(1 / obs[obs.condition == "PD"].mean_s.mean())
    # the paper's design keeps its order and the data's f0n rule
    two = obs.assign(pace=["slow", "fast"] * 3, metronome=False)
    paced = split_conditions(two, ("h0",), SCPGParams(), 4, by=["pace", "metronome"])
    assert [c.label for c in paced] == ["slow-free", "fast-free"]
    assert all(c.params.f0n == SCPGParams().f0n for c in paced)
    multi = split_conditions(two, ("h0",), SCPGParams(), 4, by=("condition", "pace"))
    assert multi[0].label == "age 3.0-6.1 y, slow" and multi[0].params.f0n != multi[0].f0
    with pytest.raises(ValueError, match=r"observed lacks columns \['pace', 'metronome'\]"):
        split_conditions(obs, ("h0",), SCPGParams(), 4)
    with pytest.raises(ValueError, match="by must not contain 'subject'"):
        split_conditions(obs, ("h0",), SCPGParams(), 4, by=("subject",))
    with pytest.raises(ValueError, match="missing values in the grouping columns"):
        split_conditions(obs.assign(condition=None), ("h0",), SCPGParams(), 4,
                         by=("condition",))


def test_fit_cohort_and_fit_data_by_group():
    obs = group_observed({"young": (2.0, 10.0), "old": (6.0, 60.0)}, 3, 300, 2)
    kw = {"seeds": [0, 1], "A_grid": [1.0, 4.0, 16.0], "refine": 0, "n_boot": 10,
          "cleaning": RECORDER, "by": ("condition",), "rng": np.random.default_rng(0)}
    res = fit_cohort(obs.assign(group=obs.condition).drop(columns="condition"),
                     **{**kw, "by": ("group",)})
    assert list(res.conditions.columns[:4]) == ["condition", "group", "f0", "A"]
    assert list(res.conditions.condition) == ["young", "old"] and "paper_A" not in res.conditions
    assert list(res.fits) == [("young",), ("old",)]
    assert list(res.subjects.columns[:3]) == ["condition", "group", "subject"]
    assert set(res.table.group) == {"young", "old"}
    conditions, subjects = cohort_tables(res)
    assert list(conditions.columns[:2]) == ["condition", "group"]  # no second label
    wide = _inflated(res, 2.0)
    assert_allclose(np.log(wide.conditions.A_high / wide.conditions.A_low),
                    2 * np.log(res.conditions.A_high / res.conditions.A_low))
    assert wide.fits[("old",)].A_high == wide.conditions.A_high.iloc[1]
    with pytest.raises(ValueError, match="subjects lacks columns"):
        metronome_effect(res.subjects)
    # fit_data with a grouping: the same fit as fit_cohort from the settings' streams
    settings = FitSettings(n_seeds=2, A_min=1.0, A_max=16.0, A_per_octave=1, refine=0,
                           n_boot=10, subjects=False, ci_inflation=1.5)
    by_data = fit_data(obs, settings, cleaning=RECORDER, by=("condition",))
    direct = fit_cohort(obs, seeds=streams.seeds(7, "fit", 2), A_grid=default_A_grid(1, 16, 1),
                        refine=0, n_boot=10, subjects=False, cleaning=RECORDER,
                        by=("condition",), rng=streams.generator(7, "fit"))
    pd.testing.assert_frame_equal(by_data.conditions, _inflated(direct, 1.5).conditions)
    assert list(by_data.conditions.condition) == ["young", "old"]
    truth = obs.assign(A=2.0, A_condition=2.0, f0=1.0, r0n=10.0)
    c, _ = cohort_tables(by_data, truth)
    assert {"A_true", "f0_true"} <= set(c.columns) and "r0n_true" not in c.columns


def paced_observed() -> pd.DataFrame:
    rows = []
    for s in range(2):
        for pace in ("slow", "normal"):
            x = simulate(paper_params(pace, False), 300, 40 + s + (pace == "slow"))
            st, _ = series_statistics(x, AnalysisSettings(), RECORDER)
            rows.append({"subject": f"s{s}", "pace": pace, "metronome": False,
                         "n_strides": 300, **st})
    return pd.DataFrame(rows)


def test_fit_params_A_is_the_one_parameter_fit():
    """fit_data with fit_params = A is fit_cohort from the settings' seed streams, widened
    by ci_inflation (the 1-D path before the multi-parameter fit existed); the keys of the
    multi-parameter fit change nothing then, and by = (pace, metronome) is the default.
    Both paths run here, on this machine: the fitted numbers are compared with each other,
    bit for bit, never with numbers printed elsewhere (they differ across CPUs and BLAS
    builds in the tenth digit)."""
    obs = paced_observed()
    settings = FitSettings(n_seeds=2, A_min=0.5, A_max=8.0, A_per_octave=1, refine=1,
                           n_boot=10, ci_inflation=1.24)
    res = fit_data(obs, settings, cleaning=RECORDER)
    c = res.conditions
    assert ((0.5 <= c.A) & (c.A <= 8.0) & (c.A_low <= c.A) & (c.A <= c.A_high)).all(), c
    assert len(res.subjects) == 4 and res.subjects.A.between(0.5, 8.0).all()
    old = fit_cohort(obs, seeds=streams.seeds(7, "fit", 2), A_grid=default_A_grid(0.5, 8.0, 1),
                     refine=1, n_boot=10, cleaning=RECORDER, rng=streams.generator(7, "fit"))
    old = _inflated(old, 1.24)
    for a, b in ((res.conditions, old.conditions), (res.subjects, old.subjects),
                 (res.table, old.table)):
        pd.testing.assert_frame_equal(a, b, check_exact=True)
    assert list(res.conditions.columns[:5]) == ["pace", "metronome", "f0", "paper_A", "A"]
    assert list(res.fits) == [("slow", False), ("normal", False)]
    other = dataclasses.replace(settings, r0n_min=3.0, r0n_points=4, C_max=50.0)
    again = fit_data(obs, other, cleaning=RECORDER, by=("pace", "metronome"))
    pd.testing.assert_frame_equal(res.conditions, again.conditions, check_exact=True)
    pd.testing.assert_frame_equal(res.subjects, again.subjects, check_exact=True)


def test_fit_surface_cohort_on_the_paper_design():
    obs = paced_observed()
    res = fit_surface_cohort(obs, seeds=[0, 1], grids={"A": [1.0, 4.0], "r0n": [10.0, 40.0]},
                             refine=1, n_boot=5, cleaning=RECORDER, rng=np.random.default_rng(0))
    c = res.conditions
    assert list(c.columns[:8]) == ["pace", "metronome", "f0", "f0n", "paper_A", "A", "A_low",
                                   "A_high"]
    assert (c.f0n == SCPGParams().f0n).all()
    assert list(c.n_grid_A) == [3, 3] and list(c.n_grid_r0n) == [2, 2]  # one refined A
    assert res.n_evaluations == len(res.table) == 2 * 3 * 2 * 2
    assert list(res.subjects.columns[:4]) == ["pace", "metronome", "subject", "A"]
    conditions, _ = cohort_tables(res)
    assert list(conditions.condition) == ["slow-free", "normal-free"]
    wide = _inflated(res, 2.0).conditions
    for p in ("A", "r0n"):
        assert_allclose(np.log(wide[f"{p}_high"] / wide[f"{p}_low"]),
                        2 * np.log(c[f"{p}_high"] / c[f"{p}_low"]))


# --------------------------------------------------------------------------- recovery

#: The small settings of this test (benchmarks/study_fit_surface.py --small runs them),
#: with the shipped widening of the intervals (config fit_ci_inflation).
SMALL = FitSettings(params="A,r0n", n_seeds=12, A_min=0.5, A_max=16.0, A_per_octave=1,
                    refine=1, n_boot=100, r0n_min=3.0, r0n_max=200.0, r0n_points=5,
                    subjects=False, seed=31, ci_inflation=1.24)
TRUTHS = {"low": (2.0, 10.0), "high": (6.0, 60.0)}
#: Largest |ln(estimate / truth)| accepted: the largest of 40 replicates of the study,
#: rounded up to 0.05 (the low group's A, weakly identified, reached the grid's lower end).
TOLERANCE = {"low": {"A": 1.40, "r0n": 1.00}, "high": {"A": 0.70, "r0n": 0.40}}


@pytest.mark.slow
def test_recovers_A_and_r0n_of_two_groups():
    """Ground truth: two groups of 10 subjects x 500 strides (children-like), each
    subject simulated from its own seed with known (A, r0n) and its own pace (3 % SD),
    processed as a 300 Hz record, fitted with by=("condition",) at SMALL.

    What the recovery study (benchmarks/study_fit_surface.py --small, 40 replicates at
    these settings; docs/method.md §4) measured, and this draw must meet:
    |ln(estimate / truth)| within TOLERANCE (the largest of the 40); the true values inside
    the intervals widened by 1.24 (all four covered in 36 of 40 replicates); the group
    with the larger truth has the larger A and r0n, and the two groups' r0n intervals are
    disjoint (40 of 40)."""
    obs = group_observed(TRUTHS, 10, 500, seed=2718)
    res = fit_data(obs, SMALL, cleaning=RECORDER, by=("condition",), n_jobs=2)
    c = res.conditions.set_index("condition")
    report = c[["A", "A_low", "A_high", "r0n", "r0n_low", "r0n_high", "at_boundary"]]
    for name, truth in TRUTHS.items():
        for p, t in zip(("A", "r0n"), truth, strict=True):
            assert abs(math.log(c.loc[name, p] / t)) <= TOLERANCE[name][p], report
            assert c.loc[name, f"{p}_low"] <= t <= c.loc[name, f"{p}_high"], report
    assert c.loc["high", "A"] > c.loc["low", "A"] and c.loc["high", "r0n"] > c.loc["low", "r0n"]
    assert c.loc["high", "r0n_low"] > c.loc["low", "r0n_high"], report
    assert (c.ci_inflation == 1.24).all()
