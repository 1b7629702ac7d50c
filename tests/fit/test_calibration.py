"""The calibration of the engine's intervals (gaitfractal.fit._calibration): its plan,
its variants, its scoring of a cohort of known truth (a toy model), the coverage table,
the verdict's rule and the refusal of mixed stamps."""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd
import pytest

from gaitfractal.fit import (
    VARIANT_TRUTHS,
    calibrate_cohort,
    calibration_plan,
    calibration_stamp,
    calibration_verdict,
    check_stamps,
    coverage_table,
    design_points,
    variant_params,
)
from gaitfractal.model import SCPGParams
from gaitfractal.settings import CalibrationSettings, EngineSettings

from conftest import toy_simulate

ENGINE = EngineSettings(A_min=0.5, A_max=8.0, gamma_min=0.005, gamma_max=0.08, r0_min=5.0,
                        r0_max=100.0, C_min=5.0, C_max=100.0, degree=2, local_degree=2,
                        rounds=1, local_points=128, check_points=8, check_replicates=4,
                        walkers=12, steps=600, burn=200, seed=3, length_min=400.0,
                        length_max=600.0, f0_min=0.7, f0_max=1.1)
CAL = CalibrationSettings(cohorts=4, variant_cohorts=2, variants=("standardize=false",),
                          subjects=10, length_min=450, length_max=550, f0_min=0.8,
                          f0_max=1.0)


def test_the_plan_draws_truths_from_the_prior_reproducibly():
    plan = calibration_plan(CAL, ENGINE)
    assert list(plan.k) == list(range(6)) and CAL.n_cohorts == 6
    assert list(plan.variant) == ["none"] * 4 + ["standardize=false"] * 2
    b = ENGINE.bounds()
    for p in ("A", "gamma", "r0", "C"):
        assert plan[p][:4].between(*b[p]).all()
    assert plan.f0.between(0.8, 1.0).all()
    # the variants' cohorts sit at the fixed truths, in turn
    assert plan.loc[4, ["A", "gamma", "r0", "C"]].tolist() == list(VARIANT_TRUTHS[0])
    assert plan.loc[5, ["A", "gamma", "r0", "C"]].tolist() == list(VARIANT_TRUTHS[1])
    pd.testing.assert_frame_equal(plan, calibration_plan(CAL, ENGINE))
    other = calibration_plan(dataclasses.replace(CAL, seed=CAL.seed + 1), ENGINE)
    assert not np.allclose(other.A, plan.A)


def test_variants_set_one_model_field_and_bad_ones_are_refused():
    assert variant_params(SCPGParams(), "C_reading=fwhm").C_reading == "fwhm"
    assert variant_params(SCPGParams(), "standardize=false").standardize is False
    assert variant_params(SCPGParams(), "f0n=1.2").f0n == 1.2
    assert variant_params(SCPGParams(), "none") == SCPGParams()
    for bad in ("nofield=1", "standardize=maybe", "C_reading"):
        with pytest.raises(ValueError, match="calibration variant"):
            variant_params(SCPGParams(), bad)


def test_a_cohort_of_known_truth_is_scored_per_parameter():
    table = toy_simulate(design_points(ENGINE.bounds(), 512, 1))
    row = calibration_plan(CAL, ENGINE).iloc[0].to_dict()
    out = pd.DataFrame(calibrate_cohort(row, table, toy_simulate, CAL, ENGINE,
                                        simulate_truth=toy_simulate))
    assert list(out.param) == ["A", "gamma", "r0", "C", "r0/C"]
    assert (out.status == "ok").all() and (out.k == 0).all()
    assert out.covered.equals((out.low <= out.truth) & (out.truth <= out.high))
    assert out.truth[out.param == "r0/C"].iloc[0] == pytest.approx(row["r0"] / row["C"])
    # the predictive check simulated at 10 posterior draws by the assumed model
    checked = pd.DataFrame(calibrate_cohort(row, table, toy_simulate, CAL, ENGINE,
                                            simulate_truth=toy_simulate, predictive_draws=10))
    assert (checked.predictive == "simulated").all() and (out.predictive == "emulator").all()
    assert checked.predictive_p.between(0, 1).all() and checked.predictive_p.nunique() == 1
    assert checked.predictive_p_emulator.equals(out.predictive_p)
    # a cohort whose series fail is one row that says so
    def failing(points):
        return toy_simulate(points).assign(ok=False)
    bad = calibrate_cohort(row, table, toy_simulate, CAL, ENGINE, simulate_truth=failing)
    assert len(bad) == 1 and bad[0]["status"] == "10 series failed"


def _rows(hits: dict[str, int], n: int, variant: str = "none") -> pd.DataFrame:
    rows = []
    for p, h in hits.items():
        for i in range(n):
            rows.append({"k": i, "variant": variant, "param": p, "status": "ok",
                         "covered": i < h, "prior_only": False, "rhat": 1.01})
    return pd.DataFrame(rows)


def test_coverage_and_the_verdicts_rule():
    cal = CalibrationSettings()
    good = _rows({"A": 95, "gamma": 94, "r0/C": 96}, 100)
    table = coverage_table(pd.concat([good, _rows({"A": 9}, 10, "C_reading=fwhm")]))
    ok, lines = calibration_verdict(table, cal)
    assert ok and len(lines) == 4 and all(line.endswith("pass") for line in lines)
    row = table.set_index(["variant", "param"]).loc[("none", "A")]
    assert row.coverage == 0.95 and row.coverage_low < 0.95 < row.coverage_high
    # 89 of 100: the Wilson interval [0.81, 0.94] overlaps the band but 0.89 < 0.90
    ok, lines = calibration_verdict(coverage_table(_rows({"A": 89, "gamma": 95,
                                                          "r0/C": 95}, 100)), cal)
    assert not ok and lines[0].endswith("FAIL")
    # 100 of 100: the Wilson interval [0.96, 1] overlaps the band; passes
    ok, _ = calibration_verdict(coverage_table(_rows({"A": 100, "gamma": 95,
                                                      "r0/C": 95}, 100)), cal)
    assert ok
    # a variant whose A covers 8 of 10 fails (below 0.85)
    table = coverage_table(pd.concat([good, _rows({"A": 8}, 10, "standardize=false")]))
    ok, lines = calibration_verdict(table, cal)
    assert not ok and "A under standardize=false" in lines[-1]


def test_the_verdict_judges_the_predictive_checks_level_under_the_assumed_model():
    cal = CalibrationSettings()

    def rows(below, n=100, variant="none"):
        t = _rows({"A": 95, "gamma": 95, "r0/C": 95} if variant == "none" else {"A": 10},
                  n, variant)
        return t.assign(predictive_p=np.where(t["k"] < below, 0.01, 0.5))

    # 3 of 100 below 0.05: Wilson [0.01, 0.08] reaches 0.05; a variant's share is reported
    table = coverage_table(pd.concat([rows(3), rows(6, 10, "C_reading=fwhm")]))
    assert table.set_index(["variant", "param"]).loc[("none", "A"), "misfit"] == 0.03
    ok, lines = calibration_verdict(table, cal)
    assert ok and lines[-1].startswith("predictive check: p < 0.05 in 3 of 100")
    assert "predictive p < 0.05 in 6" in lines[-2] and lines[-2].endswith("pass")
    # 12 of 100: Wilson [0.07, 0.20] is above the level; fails
    ok, lines = calibration_verdict(coverage_table(rows(12)), cal)
    assert not ok and lines[-1].endswith("FAIL")


def test_mixed_stamps_are_refused():
    stamp = calibration_stamp({"calibration_cohorts": 100, "engine_seed": 7})
    assert stamp == calibration_stamp({"engine_seed": 7, "calibration_cohorts": 100})
    assert stamp != calibration_stamp({"calibration_cohorts": 101, "engine_seed": 7})
    rows = pd.DataFrame({"settings_hash": [stamp] * 2, "commit": ["abc"] * 2})
    check_stamps(rows, stamp)
    with pytest.raises(ValueError, match="other settings"):
        check_stamps(rows.assign(settings_hash=[stamp, "x"]))
    with pytest.raises(ValueError, match="other settings"):
        check_stamps(rows, "another")
    with pytest.raises(ValueError, match="different code"):
        check_stamps(rows.assign(commit=["abc", "def"]))
