"""The shared fit (gaitfractal.fit._shared) on ground truth: three conditions of a toy
model whose statistics see r0 / C, with r0 following the paper's pace law; the joint
posterior must hold the true shared parameters and every condition's A."""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
import pandas as pd
import pytest

from gaitfractal.fit._emulator import design_points, simulate_design
from gaitfractal.fit._engine import fit_from_design, local_design
from gaitfractal.fit._posterior import condition_stats, profile_interval
from gaitfractal.fit._shared import (
    CANDIDATE_THIN,
    condition_emulator,
    first_fit_table,
    fit_shared,
    join_refinement,
    read_first_fit,
    refinement_chunk,
    refinement_table,
    shared_emulators,
    shared_n_free,
    shared_problem,
    shared_r0,
    shared_refinement,
    shared_start,
    shared_tables,
)
from gaitfractal.io import read_table, write_table
from gaitfractal.model import SCPGParams
from gaitfractal.report import shared_summary
from gaitfractal.settings import AnalysisSettings, CleaningSettings, EngineSettings
from gaitfractal.vocabulary import ENGINE_STATS

from conftest import toy_simulate

TRUTH = {"gamma": 0.02, "r0n": 25.0, "B": 50.0, "C": 20.0}
PACES = {"slow": (0.7, 1.0), "normal": (0.9, 2.0), "fast": (1.1, 4.0)}  # f0, A
F0N = 0.9
SETTINGS = EngineSettings(A_min=0.5, A_max=8.0, gamma_min=0.005, gamma_max=0.08,
                          r0_min=5.0, r0_max=200.0, C_min=5.0, C_max=100.0, degree=2,
                          local_degree=2, rounds=1, local_points=256, check_points=16,
                          check_replicates=8, walkers=16, steps=1500, burn=500, seed=4,
                          length_min=400.0, length_max=600.0, f0_min=0.6, f0_max=1.2)


def _cohort(label, f0, A, seed0):
    r0 = shared_r0(TRUTH["r0n"], TRUTH["B"], f0, F0N)
    pts = pd.DataFrame([{"A": A, "gamma": TRUTH["gamma"], "r0": r0, "C": TRUTH["C"],
                         "n_strides": 500, "f0": f0, "seed": seed0 + s} for s in range(10)])
    obs = toy_simulate(pts)
    return condition_stats(label, obs[list(ENGINE_STATS)].to_numpy(), obs.n_strides, f0)


@pytest.fixture(scope="module")
def toy_fits():
    table = toy_simulate(design_points(SETTINGS.bounds(), 512, 1))
    conds, locals_, rows = [], [], []
    for i, (label, (f0, A)) in enumerate(PACES.items()):
        cond = _cohort(label, f0, A, 100 * i)
        local = local_design(cond, table, toy_simulate, SETTINGS, key=100 * (i + 1))
        fit = fit_from_design(cond, table, local, SETTINGS, key=100 * (i + 1))
        s = fit.summary.set_index("param")["median"]
        rows.append({"condition": label, "f0": f0, **{p: s[p] for p in ("A", "gamma", "r0",
                                                                          "C")}})
        conds.append(cond)
        locals_.append(local)
    return table, conds, locals_, pd.DataFrame(rows)


def test_shared_fit_holds_the_true_shared_parameters_and_each_A(toy_fits):
    table, conds, locals_, per_condition = toy_fits
    ems = [condition_emulator(t, table, SETTINGS) for t in locals_]
    start = shared_start(per_condition, [c.label for c in conds], f0n=F0N, B=100.0)
    fit = fit_shared(conds, ems, SETTINGS, f0n=F0N, start=start, B_max=200.0, key=7)
    s = fit.summary.set_index("param")
    for p, v in {"gamma": TRUTH["gamma"], "r0n/C": TRUTH["r0n"] / TRUTH["C"],
                 "B": TRUTH["B"]}.items():
        assert s.loc[p, "low"] <= v <= s.loc[p, "high"], (p, s.loc[p].to_dict())
    for label, (_, A) in PACES.items():
        row = s.loc[f"A[{label}]"]
        assert row["low"] <= A <= row["high"], (label, row.to_dict())
    # the statistics see r0n / C: C alone is prior-only, the ratio is not
    assert not s.loc["r0n/C", "prior_only"] and s.loc["C", "prior_only"]
    assert fit.posterior.diagnostics["rhat"] < 1.2
    assert all(0.05 < p <= 1 for p in fit.predictive_p.values())
    # the same seed gives the same posterior
    again = fit_shared(conds, ems, SETTINGS, f0n=F0N, start=start, B_max=200.0, key=7)
    assert np.array_equal(again.posterior.samples, fit.posterior.samples)
    # the tables: one row per shared parameter, r0n / C, then A per condition
    truth = pd.DataFrame([{**TRUTH, "pace": p, "metronome": False, "A_condition": A, "A": A}
                          for p, (_, A) in PACES.items()])
    params, draws = shared_tables(fit, truth.assign(), n_draws=500, seed=1)
    assert list(params.param) == ["gamma", "r0n", "B", "C", "r0n/C", "A", "A", "A"]
    assert params.loc[params.param == "A", "condition"].tolist() == list(PACES)
    assert len(draws) == 500 and (draws["r0n/C"] > 0).all()
    assert np.isfinite(params.truth[params.param == "gamma"]).all()
    # a condition's true A is its subjects' geometric mean, as in the per-condition table
    jittered = truth.assign(A=truth.A * np.r_[0.5, 1.0, 2.0])
    both = pd.concat([truth, jittered]).assign(condition=lambda t: t["pace"])
    pt, _ = shared_tables(fit, both, n_draws=10, seed=1)
    factors = dict(zip(PACES, [0.5, 1.0, 2.0], strict=True))
    expected = [A * np.sqrt(factors[p]) for p, (_, A) in PACES.items()]
    np.testing.assert_allclose(pt.loc[pt.param == "A", "truth"], expected)
    text = shared_summary(params, wall_time=1.0)
    assert "gamma" in text and "R-hat" in text


def test_a_start_outside_the_design_falls_back_to_the_best_prior_draws(toy_fits):
    table, conds, locals_, per_condition = toy_fits
    ems = [condition_emulator(t, table, SETTINGS) for t in locals_]
    start = shared_start(per_condition, [c.label for c in conds], f0n=F0N, B=1e4,
                         r0_max=SETTINGS.r0_max)
    r0 = [shared_r0(start["r0n"], start["B"], f0, F0N) for f0, _ in PACES.values()]
    assert max(r0) < SETTINGS.r0_max  # B is capped so that every pace's r0 is inside
    # r0n at the top of the box: the slow and fast conditions' r0 leave it
    fit = fit_shared(conds, ems, dataclasses.replace(SETTINGS, steps=300, burn=100),
                     f0n=F0N, start={**start, "r0n": 199.0}, key=7)
    assert np.isfinite(fit.posterior.samples).all()


def test_the_shared_refinement_narrows_the_emulators_error_and_keeps_the_truths(toy_fits):
    table, conds, locals_, per_condition = toy_fits
    ems = [condition_emulator(t, table, SETTINGS) for t in locals_]
    start = shared_start(per_condition, [c.label for c in conds], f0n=F0N, B=100.0)
    first = fit_shared(conds, ems, SETTINGS, f0n=F0N, start=start, B_max=200.0, key=7)
    refinement = shared_refinement(first, conds, toy_simulate, SETTINGS, key=30)
    per = SETTINGS.local_points + SETTINGS.check_points * SETTINGS.check_replicates
    assert refinement.groupby("condition").size().tolist() == [per] * len(conds)
    assert set(refinement["round"]) == {1}
    checks = refinement[refinement.role == "check"]
    assert (checks.groupby(["condition", "point"]).size() == SETTINGS.check_replicates).all()
    # each condition's points sit at its pace, with r0 from the joint draws' pace law
    for cond in conds:
        assert (refinement.loc[refinement.condition == cond.label, "f0"] == cond.f0).all()
    refined, regions, check = shared_emulators(conds, refinement, table, SETTINGS,
                                               before=ems)
    assert sorted(set(check["round"])) == [0, 1]
    assert len(check) == 2 * len(conds) * len(ENGINE_STATS)
    # the joint posterior's medians lie inside every condition's new region
    med = first.start()
    assert set(med) == set(first.posterior.names)
    theta = np.array([[np.log(med["gamma"]), np.log(med["r0n"]), med["B"], np.log(med["C"]),
                       *[np.log(med[f"A[{c.label}]"]) for c in conds]]])
    for i, region in enumerate(regions):
        assert region.contains(first.condition_phi(theta, i))[0]
    final = fit_shared(conds, refined, SETTINGS, f0n=F0N, start=med, B_max=200.0, key=9,
                       regions=regions, candidates=first.posterior.samples[::25])
    s = final.summary.set_index("param")
    for p, v in {"gamma": TRUTH["gamma"], "r0n/C": TRUTH["r0n"] / TRUTH["C"]}.items():
        assert s.loc[p, "low"] <= v <= s.loc[p, "high"], (p, s.loc[p].to_dict())
    for label, (_, A) in PACES.items():
        assert s.loc[f"A[{label}]", "low"] <= A <= s.loc[f"A[{label}]", "high"], label
    # inside the regions only: every draw's conditions are where their emulators learnt
    for i, region in enumerate(regions):
        assert region.contains(final.condition_phi(final.posterior.samples, i)).all()
    text = shared_summary(shared_tables(final)[0], emulator=check)
    assert "refined around the shared posterior" in text


def test_a_smaller_t_exponent_widens_the_shared_intervals(toy_fits):
    """n_free sets the t kernel's exponent (n - k + n_free) / 2: fewer free dimensions per
    condition, a flatter likelihood, wider intervals (docs/method.md §4.3)."""
    table, conds, locals_, per_condition = toy_fits
    ems = [condition_emulator(t, table, SETTINGS) for t in locals_]
    start = shared_start(per_condition, [c.label for c in conds], f0n=F0N, B=100.0)
    widths = []
    for n_free in (len(ENGINE_STATS), shared_n_free(len(conds)), 1.0):
        fit = fit_shared(conds, ems, SETTINGS, f0n=F0N, start=start, B_max=200.0, key=7,
                         n_free=n_free)
        s = fit.summary.set_index("param")
        widths.append(np.log(s.loc["gamma", "high"] / s.loc["gamma", "low"]))
    assert widths[0] < widths[1] and widths[0] < widths[2], widths
    assert shared_n_free(6) == pytest.approx(10 / 6)


def test_the_first_fit_table_round_trips_exactly_and_gives_the_same_start(toy_fits, tmp_path):
    """The reported shared fit starts from the first fit's stored medians and draws
    (engine_shared_points.py writes them, fit_shared_sample.py reads them): the stored floats
    must come back bit for bit, or a rerun would not be byte-identical."""
    table, conds, locals_, per_condition = toy_fits
    ems = [condition_emulator(t, table, SETTINGS) for t in locals_]
    start = shared_start(per_condition, [c.label for c in conds], f0n=F0N, B=100.0)
    fit = fit_shared(conds, ems, dataclasses.replace(SETTINGS, steps=300, burn=100),
                     f0n=F0N, start=start, B_max=200.0, key=3)
    path = tmp_path / "shared_first.tsv"
    write_table(first_fit_table(fit), path, float_format="%.17g")
    got_start, got_draws = read_first_fit(read_table(path))
    assert got_start == fit.start()
    np.testing.assert_array_equal(got_draws, fit.posterior.samples[::CANDIDATE_THIN])
    with pytest.raises(ValueError, match="one 'start' row"):
        read_first_fit(read_table(path).iloc[1:])


def test_the_refinement_in_chunks_is_the_refinement_in_one_job_to_the_byte(tmp_path):
    """The workflow simulates the shared refinement's points in fit_shared_jobs chunks
    (engine_shared_chunk.py, exact floats) and joins them (engine_shared_local.py): the
    joined file must be the one a single job writes, whatever the number of chunks."""
    n = 23
    points = design_points(SETTINGS.bounds(), 32, 5).iloc[:n].assign(
        condition=np.where(np.arange(n) < 12, "slow-free", "fast-metronome"),
        role=np.where(np.arange(n) % 5 == 0, "check", "train"),
        point=np.where(np.arange(n) % 5 == 0, np.arange(n) // 5, -1))
    simulate = functools.partial(simulate_design, base=SCPGParams(),
                                 analysis=AnalysisSettings(), cleaning=CleaningSettings())
    one = tmp_path / "one.tsv"
    write_table(refinement_table(points, simulate), one)
    for jobs in (1, 4, 30):  # 30 > 23 points: some chunks are empty
        chunks = []
        for k in range(jobs):
            path = tmp_path / f"chunk-{jobs}-{k}.tsv"
            write_table(refinement_chunk(points, simulate, k, jobs), path, float_format="%.17g")
            chunks.append(read_table(path))
        joined = tmp_path / f"joined-{jobs}.tsv"
        write_table(join_refinement(chunks), joined)
        assert joined.read_bytes() == one.read_bytes(), jobs
    with pytest.raises(ValueError, match="split differently"):
        join_refinement(chunks[::-1])
    with pytest.raises(ValueError, match="chunk must be in"):
        refinement_chunk(points, simulate, 4, 4)


def test_the_profile_interval_of_gamma_matches_the_posterior_on_a_well_identified_fit(
        toy_fits):
    """Where gamma is well identified, the prior-free profile-likelihood interval and the
    posterior's central interval nearly agree (both about the same likelihood)."""
    table, conds, locals_, per_condition = toy_fits
    ems = [condition_emulator(t, table, SETTINGS) for t in locals_]
    start = shared_start(per_condition, [c.label for c in conds], f0n=F0N, B=100.0)
    fit = fit_shared(conds, ems, SETTINGS, f0n=F0N, start=start, B_max=200.0, key=7)
    problem = shared_problem(conds, ems, SETTINGS, f0n=F0N, B_max=200.0)
    mle, low, high, prof = profile_interval(problem, fit.posterior.samples[::20], 0,
                                            points=15)
    s = fit.summary.set_index("param").loc["gamma"]
    width = np.log(s["high"] / s["low"])
    assert low < mle < high
    assert abs(low - np.log(s["low"])) < 0.25 * width
    assert abs(high - np.log(s["high"])) < 0.25 * width
    assert prof["drop"].min() == 0.0
