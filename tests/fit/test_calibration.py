"""Tests of gaitfractal.fit._calibration: the machinery on tiny cohorts, the coverage
arithmetic on hand-made tables, the widening rule and its split, and bad inputs."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from gaitfractal import rng as streams
from gaitfractal.fit import (
    CALIBRATION_COLUMNS,
    calibration_cohort,
    calibration_table,
    cohort_observed,
    coverage,
    estimate_inflation,
    fit_data,
    inflate_interval,
    score_fit,
    split_of,
    verdict,
    wilson_interval,
)
from gaitfractal.model import cohort_truth
from gaitfractal.paper import PAPER_A
from gaitfractal.report import calibration_markdown
from gaitfractal.settings import (
    CalibrationSettings,
    CleaningSettings,
    FitSettings,
    ModelSettings,
    SyntheticSettings,
)

# two subjects, short walks, a coarse grid, 2 seeds, 10 bootstrap replicates: ~2 s a cohort
TINY = {"synthetic": SyntheticSettings(subjects=2, pauses=1),
        "fit": FitSettings(n_seeds=2, A_min=0.5, A_max=16, A_per_octave=1, refine=0,
                           n_boot=10, ci_inflation=1.0),
        "model": ModelSettings(chain_length=2000),
        "cleaning": CleaningSettings(recorder_hz=300.0),
        "lengths": {"slow": 400, "normal": 450, "fast": 500}}
#: The configured coverage band (calibration_band_min, _max).
BAND = (CalibrationSettings().band_min, CalibrationSettings().band_max)
CAL = CalibrationSettings(seed=5)


@pytest.fixture(scope="module")
def cohort1() -> pd.DataFrame:
    return calibration_cohort(1, CAL, **TINY)


# --------------------------------------------------------------------------- one cohort


def test_cohort_table_columns_and_truth(cohort1):
    assert list(cohort1.columns) == list(CALIBRATION_COLUMNS)
    assert cohort1.condition.tolist() == ["slow-free", "normal-free", "fast-free",
                                          "slow-metronome", "normal-metronome",
                                          "fast-metronome"]
    assert (cohort1.k == 1).all() and (cohort1.split == "score").all()
    assert cohort1.A_condition.tolist() == [PAPER_A[(p, m)] for p, m in
                                            zip(cohort1.pace, cohort1.metronome, strict=True)]
    assert (cohort1.A_low <= cohort1.A_high).all() and (cohort1.n_subjects == 2).all()
    # covered flags agree with the interval, log errors with the estimate
    inside = (cohort1.A_low <= cohort1.A_condition) & (cohort1.A_condition <= cohort1.A_high)
    assert (cohort1.covered_condition == inside).all()
    assert_allclose(cohort1.log_error, np.log(cohort1.A_hat / cohort1.A_condition))
    # the arithmetic mean of the subjects' A is never below their geometric mean
    assert (cohort1.A_subject_mean >= cohort1.A_subject_gmean - 1e-12).all()
    assert cohort1.fit_seed.nunique() == 1


def test_same_seed_same_table_other_cohort_other_table(cohort1):
    again = calibration_cohort(1, CAL, **TINY)
    pd.testing.assert_frame_equal(again, cohort1)
    other = calibration_cohort(2, CAL, **TINY)
    assert other.fit_seed.iloc[0] != cohort1.fit_seed.iloc[0]
    assert not np.allclose(other.A_subject_gmean, cohort1.A_subject_gmean)


def test_observed_table_is_the_holder_summary_of_the_records():
    truth, observed = cohort_observed(0, CAL, synthetic=TINY["synthetic"],
                                      model=TINY["model"], cleaning=TINY["cleaning"],
                                      lengths=TINY["lengths"])
    assert len(truth) == len(observed) == 12
    assert {"subject", "pace", "metronome", "n_strides", "n_raw", "mean_s", "h0", "sigma",
            "cv", "alpha"} <= set(observed.columns)
    # raw lengths: the walks plus nothing (pauses replace strides); cleaning drops some
    free = observed[~observed.metronome]
    assert set(free.n_raw) == {400, 450, 500}
    assert (observed.n_strides < observed.n_raw).all()
    # the truth is cohort_truth drawn first from the "calibration" stream of cohort 0
    synthetic = TINY["synthetic"]
    again = cohort_truth(2, streams.generator(CAL.seed, "calibration", 0, 0),
                         jitter_A=synthetic.jitter_A, jitter_f0=synthetic.jitter_f0,
                         overrides=TINY["model"].overrides())
    pd.testing.assert_frame_equal(again, truth)


def test_fit_data_applies_the_inflation_in_log_A():
    _, observed = cohort_observed(0, CAL, synthetic=TINY["synthetic"], model=TINY["model"],
                                  cleaning=TINY["cleaning"], lengths=TINY["lengths"])
    kw = {"model": TINY["model"], "cleaning": CleaningSettings(recorder_hz=300.0)}
    raw = fit_data(observed, TINY["fit"], **kw).conditions
    wide = fit_data(observed, FitSettings(**{**TINY["fit"].as_dict(), "ci_inflation": 2.0}),
                    **kw).conditions
    assert_allclose(wide.A, raw.A)
    assert (raw.ci_inflation == 1).all() and (wide.ci_inflation == 2).all()
    assert_allclose(np.log(wide.A_high / wide.A_low), 2 * np.log(raw.A_high / raw.A_low))
    assert_allclose(np.log(wide.A_high * wide.A_low), np.log(raw.A_high * raw.A_low))


# --------------------------------------------------------------------------- arithmetic


def hand_rows() -> pd.DataFrame:
    """Five cohorts of one condition (truth 2) and two of another; intervals chosen so
    that the factor each row needs is known: 0, 0.5, 1, 2, inf-free."""
    rows = [
        # k, condition, A_hat, A_low, A_high  (truth A_condition = 2)
        (0, "slow-free", 2.0, 1.0, 4.0),      # centre 2: needs 0
        (1, "slow-free", 2.0, 1.0, 2.0),      # centre sqrt2, half ln2/2: needs 1 (edge)
        (2, "slow-free", 4.0, 4.0, 16.0),     # centre 8, half ln2: needs 2
        (3, "slow-free", 1.0, 0.5, 1.0),      # centre 1/sqrt2, half ln2/2: needs 3
        (4, "slow-free", 2.0, 1.5, 3.0),      # covered
        (0, "fast-free", 8.0, 4.0, 16.0),     # truth 8 at the centre
        (1, "fast-free", 16.0, 16.0, 32.0),   # centre 16*sqrt2, half ln2/2: needs 3
    ]
    df = pd.DataFrame(rows, columns=["k", "condition", "A_hat", "A_low", "A_high"])
    df["A_condition"] = np.where(df.condition == "slow-free", 2.0, 8.0)
    df["A_subject_gmean"] = df.A_condition
    df["A_subject_mean"] = df.A_condition * 1.01
    return df


def test_coverage_arithmetic_exact():
    c = coverage(hand_rows()).set_index("condition")
    assert c.loc["slow-free", "n"] == 5 and c.loc["slow-free", "covered"] == 3
    assert c.loc["slow-free", "coverage"] == 0.6
    assert c.loc["fast-free", "coverage"] == 0.5
    # log bias of slow-free: ln of (1, 1, 2, 1/2, 1) -> mean ln2 * (0+0+1-1+0)/5 = 0
    assert c.loc["slow-free", "mean_log_bias"] == pytest.approx(0.0, abs=1e-15)
    assert c.loc["slow-free", "median_log_bias"] == 0.0
    assert c.loc["slow-free", "rel_bias"] == pytest.approx((1 + 1 + 2 + 0.5 + 1) / 5 - 1)
    assert c.loc["slow-free", "width"] == 2.0  # median of 4, 2, 4, 2, 2
    # Wilson interval of 3/5 at 95 %, by hand
    z = 1.959963984540054
    centre = (0.6 + z * z / 10) / (1 + z * z / 5)
    half = z / (1 + z * z / 5) * math.sqrt(0.6 * 0.4 / 5 + z * z / 100)
    assert c.loc["slow-free", "coverage_low"] == pytest.approx(centre - half, rel=1e-12)
    assert c.loc["slow-free", "coverage_high"] == pytest.approx(centre + half, rel=1e-12)
    # widening by 2 covers the row that needs 2, not the one that needs 3
    c2 = coverage(hand_rows(), factor=2.0).set_index("condition")
    assert c2.loc["slow-free", "covered"] == 4 and c2.loc["fast-free", "covered"] == 1
    assert c2.loc["slow-free", "width"] == pytest.approx(4.0)
    # the arithmetic-mean target sits 1 % above: the edge row (k=1) is now a miss
    assert coverage(hand_rows(), target="mean").set_index("condition").loc[
        "slow-free", "covered"] == 2


def test_wilson_interval_known_values():
    assert wilson_interval(50, 50) == (pytest.approx(0.928652, abs=1e-6), 1.0)
    lo, hi = wilson_interval(0, 10)
    assert lo == 0.0 and hi == pytest.approx(0.277533, abs=1e-6)


def test_inflate_interval():
    lo, hi = inflate_interval(2.0, 8.0, 3.0)
    assert (lo, hi) == (pytest.approx(0.5), pytest.approx(32.0))
    assert inflate_interval(2.0, 8.0, 1.0) == (2.0, 8.0)
    assert all(math.isnan(v) for v in inflate_interval(float("nan"), float("nan"), 2.0))


# --------------------------------------------------------------------------- the split


def test_split_is_by_parity():
    assert [split_of(k) for k in range(4)] == ["estimate", "score", "estimate", "score"]


def test_inflation_is_estimated_on_the_even_cohorts_only():
    rows = hand_rows()
    # even rows need 0, 2, 0 (slow k=0, 2, 4) and 0 (fast k=0): 95 % -> the largest, 2
    assert estimate_inflation(rows) == pytest.approx(2.0)
    # changing the odd cohorts changes nothing
    odd = rows.k % 2 == 1
    moved = rows.assign(A_low=np.where(odd, 100.0, rows.A_low),
                        A_high=np.where(odd, 200.0, rows.A_high))
    assert estimate_inflation(moved) == pytest.approx(2.0)
    # at most 1 covers them all -> 1
    assert estimate_inflation(rows[rows.k == 0]) == 1.0


def test_calibration_table_scores_the_widened_intervals_on_the_odd_cohorts():
    t = calibration_table(hand_rows(), factor=2.0, targets=("condition",))
    raw = t[t.intervals == "raw"].set_index("condition")
    wide = t[t.intervals == "inflated"].set_index("condition")
    assert (raw.cohorts == "all").all() and (wide.cohorts == "score").all()
    assert raw.loc["slow-free", "n"] == 5 and wide.loc["slow-free", "n"] == 2
    # odd slow-free rows need 1 and 3: one of two covered at factor 2
    assert wide.loc["slow-free", "coverage"] == 0.5
    assert calibration_table(hand_rows()).intervals.unique().tolist() == ["raw"]
    assert not verdict(t, band=BAND)
    assert verdict(t.assign(coverage=0.95), band=BAND)


def test_markdown_states_the_rule_and_the_verdict():
    t = calibration_table(hand_rows(), factor=2.0)
    md = calibration_markdown(t, cohorts=5, ci=0.95, factor=2.0, estimated=2.0, band=BAND)
    assert "`fit_ci_inflation` = 2" in md and "odd cohorts" in md
    assert "**Verdict: not calibrated**" in md
    assert md.count("\n| ") == 3  # header and two conditions


# --------------------------------------------------------------------------- bad inputs


def test_bad_inputs_raise_value_error():
    rows = hand_rows()
    with pytest.raises(ValueError, match="unknown target"):
        coverage(rows, target="median")
    with pytest.raises(ValueError, match="non-empty"):
        coverage(rows.iloc[:0])
    with pytest.raises(ValueError, match="duplicate"):
        coverage(pd.concat([rows, rows.iloc[:1]]))
    with pytest.raises(ValueError, match="lack columns"):
        coverage(rows.drop(columns="A_low"))
    with pytest.raises(ValueError, match="factor"):
        coverage(rows, factor=0.0)
    with pytest.raises(ValueError, match="exceeds"):
        wilson_interval(6, 5)
    with pytest.raises(ValueError, match="estimation half"):
        estimate_inflation(rows[rows.k % 2 == 1])
    with pytest.raises(ValueError, match="scoring half"):
        calibration_table(rows[rows.k % 2 == 0], factor=2.0)
    with pytest.raises(ValueError, match="inflation factor"):
        inflate_interval(1.0, 2.0, -1.0)
    with pytest.raises(ValueError, match="k must be"):
        split_of(-1)
    with pytest.raises(ValueError, match="recorder_hz"):
        cohort_observed(0, CAL, cleaning=CleaningSettings())
    with pytest.raises(ValueError, match="CalibrationSettings"):
        cohort_observed(0, {"seed": 1}, cleaning=TINY["cleaning"])
    with pytest.raises(ValueError, match="calibration_cohorts"):
        CalibrationSettings(cohorts=0)
    with pytest.raises(ValueError, match="calibration_band_min < calibration_band_max"):
        CalibrationSettings(band_min=0.99, band_max=0.9)
    with pytest.raises(ValueError, match="fit_ci_inflation"):
        FitSettings(ci_inflation=0.0)
    truth = pd.DataFrame({"subject": ["1"], "pace": "slow", "metronome": False, "A": [1.0],
                          "A_condition": 2.0})
    fit = pd.DataFrame({"pace": ["fast"], "metronome": [False], "A": [2.0],
                        "A_low": [1.0], "A_high": [3.0]})
    with pytest.raises(ValueError, match="no condition"):
        score_fit(0, fit, truth)
    with pytest.raises(ValueError, match="n_boot > 0"):
        score_fit(0, fit.assign(pace="slow", A_low=np.nan, A_high=np.nan), truth)


# --------------------------------------------------------------------------- settings, rules


def test_settings_and_stream():
    s = CalibrationSettings.from_config({"calibration_cohorts": "8", "calibration_seed": 3})
    assert (s.cohorts, s.seed, s.band_min, s.band_max) == (8, 3, 0.9, 0.99)
    assert FitSettings.from_config({"fit_ci_inflation": "1.4"}).ci_inflation == 1.4
    fixed = [v for v in streams.STREAMS.values() if v is not None]
    assert len(fixed) == len(set(fixed)) and streams.STREAMS["calibration"] is not None


@pytest.mark.workflow
def test_over_coverage_within_its_wilson_interval_is_called_so():
    def table(covered, n=25):
        cov = covered / n
        lo, hi = (0.87, 1.0) if covered == n else (0.74, 0.93)
        return pd.DataFrame({"condition": "slow-free", "target": ["condition", "gmean"],
                             "intervals": "inflated", "cohorts": "odd", "n": n,
                             "covered": covered, "coverage": cov, "coverage_low": lo,
                             "coverage_high": hi, "mean_log_bias": 0.0,
                             "median_log_bias": 0.0, "rel_bias": 0.0, "width": 1.5,
                             "factor_needed": 0.9})

    raw = table(44, 50).assign(intervals="raw", cohorts="all")
    md = calibration_markdown(pd.concat([raw, table(25)]), cohorts=50, ci=0.95,
                              factor=1.24, estimated=1.24, band=BAND)
    assert "**Verdict: calibrated within sampling error**" in md
    assert "above 0.99 in slow-free" in md and "steps of 1/25" in md
    md = calibration_markdown(pd.concat([raw, table(21)]), cohorts=50, ci=0.95,
                              factor=1.24, estimated=1.24, band=BAND)
    assert "**Verdict: not calibrated**" in md and "below 0.90 in slow-free" in md
