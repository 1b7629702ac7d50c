"""The synthetic stand-in cohort: its truth table, the simulation of every record, and the
umwdb-like rendering that goes through the real parsing, mapping and cleaning code."""

from __future__ import annotations

import dataclasses
import re

import numpy as np
import pandas as pd
import pytest

from gaitfractal.data import build_tables, parse_stride_text, sheet_for
from gaitfractal.model import (
    cohort_truth,
    inner_frequencies,
    paper_params,
    render_two_column,
    simulate_cohort,
    simulate_from_frequencies,
    synthetic_file,
)
from gaitfractal.paper import PACE_F0, PAPER_A, PAPER_LENGTHS
from gaitfractal.settings import RecordSettings, SyntheticSettings

PACES = ("slow", "normal", "fast")
#: The configured jitters (synthetic_jitter_*), which cohort_truth takes explicitly.
JITTER = {"jitter_A": SyntheticSettings().jitter_A, "jitter_f0": SyntheticSettings().jitter_f0}
SHORT = {"slow": 241, "normal": 260, "fast": 283}  # odd lengths: metronome = floor(n / 2)


# --------------------------------------------------------------------------------------
# cohort_truth
# --------------------------------------------------------------------------------------
def test_cohort_truth_rows_and_paper_amplitudes():
    truth = cohort_truth(3, np.random.default_rng(0), **JITTER)
    assert len(truth) == 18
    assert not truth.duplicated(["subject", "pace", "metronome"]).any()
    assert sorted(set(truth.subject)) == ["1", "2", "3"]
    for row in truth.itertuples():
        assert row.A_condition == PAPER_A[(row.pace, row.metronome)]
        assert row.record == f"{row.subject}-{row.pace}-" + (
            "metronome" if row.metronome else "free")
        # r0 follows the paper's law r0n [1 + B (f0 - f0n)^2], f0n = 1/1.1
        assert row.r0 == pytest.approx(row.r0n * (1 + row.B * (row.f0 - 1 / 1.1) ** 2),
                                       rel=1e-12)
    # the paper's shared settings
    assert set(truth.gamma) == {0.02} and set(truth.C) == {25.0}
    assert set(truth.chain_length) == {20000} and set(truth.boundary) == {"reflect"}


def test_cohort_truth_without_jitter_is_the_paper():
    truth = cohort_truth(2, np.random.default_rng(1), jitter_A=0.0, jitter_f0=0.0)
    for row in truth.itertuples():
        assert row.A == PAPER_A[(row.pace, row.metronome)]
        assert row.f0 == PACE_F0[row.pace]


def test_cohort_truth_free_and_metronome_share_f0():
    truth = cohort_truth(4, np.random.default_rng(2), **JITTER)
    per = truth.groupby(["subject", "pace"]).f0
    assert (per.nunique() == 1).all()
    # but subjects differ, and so do the amplitudes of the two walks
    assert truth.groupby("pace").f0.nunique().eq(4).all()
    assert truth.groupby(["subject", "pace"]).A.nunique().eq(2).all()


def test_cohort_truth_jitter_sizes():
    truth = cohort_truth(40, np.random.default_rng(3), jitter_A=0.15, jitter_f0=0.03)
    log_ratio = np.log(truth.A / truth.A_condition)
    assert log_ratio.std(ddof=1) == pytest.approx(0.15, abs=0.03)  # SE ~ 0.007
    f0 = truth[~truth.metronome]  # one f0 per subject and pace
    rel = f0.f0 / f0.pace.map(PACE_F0) - 1
    assert rel.std(ddof=1) == pytest.approx(0.03, abs=0.008)  # SE ~ 0.002


def test_cohort_truth_overrides_and_determinism():
    over = {"gamma": 0.03, "C": 10.0}
    a = cohort_truth(2, np.random.default_rng(4), overrides=over, **JITTER)
    b = cohort_truth(2, np.random.default_rng(4), overrides=over, **JITTER)
    pd.testing.assert_frame_equal(a, b)
    assert set(a.gamma) == {0.03} and set(a.C) == {10.0}
    # overrides do not replace the per-subject f0 and A
    assert a.A.nunique() == 12


@pytest.mark.parametrize("args", [(0, 0.15, 0.03), (-1, 0.15, 0.03), (2, -0.1, 0.03),
                                  (2, 0.15, -0.01)])
def test_cohort_truth_rejects_bad_arguments(args):
    n, ja, jf = args
    with pytest.raises(ValueError, match=r"need n_subjects >= 1 and non-negative jitters"):
        cohort_truth(n, np.random.default_rng(0), jitter_A=ja, jitter_f0=jf)


# --------------------------------------------------------------------------------------
# simulate_cohort
# --------------------------------------------------------------------------------------
def test_simulate_cohort_lengths():
    truth = cohort_truth(2, np.random.default_rng(5), **JITTER)
    series = simulate_cohort(truth, np.random.default_rng(6), lengths=SHORT)
    assert set(series) == set(truth.record)
    for row in truth.itertuples():
        expected = SHORT[row.pace] // 2 if row.metronome else SHORT[row.pace]
        assert series[row.record].shape == (expected,)
        x = series[row.record]
        assert np.all(np.isfinite(x)) and np.all(x > 0)
        # the stride follows the subject's pace: mean interval near 1 / f0
        assert x.mean() == pytest.approx(1 / row.f0, rel=0.05)


def test_simulate_cohort_default_lengths_are_the_papers():
    truth = cohort_truth(1, np.random.default_rng(7), **JITTER)
    series = simulate_cohort(truth, np.random.default_rng(8))
    assert PAPER_LENGTHS == {"slow": 2500, "normal": 3300, "fast": 3800}
    for row in truth.itertuples():
        n = PAPER_LENGTHS[row.pace]
        assert series[row.record].size == (n // 2 if row.metronome else n)


def test_simulate_cohort_free_and_metronome_share_frequencies():
    truth = cohort_truth(2, np.random.default_rng(9), **JITTER)
    # metronome A set to the free A: the metronome walk must be the free walk's first half
    free_A = truth[~truth.metronome].set_index(["subject", "pace"]).A
    same = truth.assign(A=[free_A[(s, p)] for s, p in zip(truth.subject, truth.pace,
                                                          strict=True)])
    series = simulate_cohort(same, np.random.default_rng(10), lengths=SHORT)
    for subject in ("1", "2"):
        for pace in PACES:
            free = series[f"{subject}-{pace}-free"]
            np.testing.assert_array_equal(series[f"{subject}-{pace}-metronome"],
                                          free[: SHORT[pace] // 2])
    # with their own (larger) A they differ
    own = simulate_cohort(truth, np.random.default_rng(10), lengths=SHORT)
    np.testing.assert_array_equal(own["1-slow-free"], series["1-slow-free"])
    assert not np.allclose(own["1-slow-metronome"], own["1-slow-free"][: SHORT["slow"] // 2])


def test_simulate_cohort_equals_scpg_with_the_same_rng_state():
    truth = cohort_truth(2, np.random.default_rng(11), overrides={"gamma": 0.03}, **JITTER)
    series = simulate_cohort(truth, np.random.default_rng(12), lengths=SHORT)
    rng = np.random.default_rng(12)
    for subject in ("1", "2"):  # one frequency series per subject and pace, in table order
        for pace in PACES:
            rows = truth[(truth.subject == subject) & (truth.pace == pace)].set_index(
                "metronome")
            base = paper_params(pace, False, f0=float(rows.f0[False]),
                                A=float(rows.A[False]), gamma=0.03)
            freqs = inner_frequencies(base, SHORT[pace] + base.transient, rng)
            np.testing.assert_array_equal(series[f"{subject}-{pace}-free"],
                                          simulate_from_frequencies(freqs, base))
            metro = simulate_from_frequencies(
                freqs, dataclasses.replace(base, A=float(rows.A[True])))
            np.testing.assert_array_equal(series[f"{subject}-{pace}-metronome"],
                                          metro[: SHORT[pace] // 2])


# --------------------------------------------------------------------------------------
# render_two_column
# --------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def intervals():
    rng = np.random.default_rng(13)
    return 1.1 + 0.03 * rng.standard_normal(500)


def test_render_round_trip_except_pauses(intervals):
    text = render_two_column(intervals, np.random.default_rng(14), pauses=4,
                             pause_s=(3.0, 8.0), rate_hz=0)
    lines = text.splitlines()
    assert len(lines) == 500 and text.endswith("\n")
    assert all(re.fullmatch(r"\d+\.\d{4}\t\d+\.\d{4}", line) for line in lines)
    t, x = parse_stride_text(text, source="rendered.txt")
    off = np.flatnonzero(np.abs(x - intervals) > 1e-4)
    assert off.size == 4
    assert off.min() >= 100
    assert np.all((x[off] >= 3.0) & (x[off] <= 8.0))
    keep = np.setdiff1d(np.arange(500), off)
    np.testing.assert_allclose(x[keep], intervals[keep], rtol=0, atol=5e-5 + 1e-12)
    # times are cumulative: t[0] = x[0], t[i] - t[i-1] = x[i]
    assert t[0] == x[0]
    np.testing.assert_allclose(np.diff(t), x[1:], rtol=0, atol=1e-4)
    np.testing.assert_allclose(t, np.cumsum(x), rtol=0, atol=1e-4)


def test_render_times_heel_strikes_on_the_recorder_grid(intervals):
    text = render_two_column(intervals, np.random.default_rng(14), pauses=0, rate_hz=300)
    t, x = parse_stride_text(text, source="rendered.txt")
    # heel strikes on the 1/300 s grid (to the 4 written decimals), intervals too
    np.testing.assert_allclose(t * 300, np.round(t * 300), rtol=0, atol=300 * 5e-5)
    np.testing.assert_allclose(x * 300, np.round(x * 300), rtol=0, atol=300 * 1e-4)
    # each strike moves by at most half a sample, so the intervals by at most one
    assert np.max(np.abs(x - intervals)) <= 1 / 300 + 1e-4
    assert np.max(np.abs(t - np.cumsum(intervals))) <= 0.5 / 300 + 5e-5


def test_render_without_pauses_and_pause_range(intervals):
    _, x = parse_stride_text(render_two_column(intervals, np.random.default_rng(15),
                                               pauses=0, rate_hz=300.0), source="r.txt")
    np.testing.assert_allclose(x, intervals, rtol=0, atol=1 / 300 + 1e-4)
    _, x = parse_stride_text(render_two_column(intervals, np.random.default_rng(15),
                                               pauses=6, pause_s=(20.0, 21.0),
                                               rate_hz=300.0), source="r.txt")
    pauses = x[x > 2]
    assert pauses.size == 6 and np.all((pauses >= 20.0) & (pauses <= 21.0))
    assert np.all(np.flatnonzero(x > 2) >= 100)


def test_render_does_not_modify_its_input(intervals):
    before = intervals.copy()
    render_two_column(intervals, np.random.default_rng(16), pauses=3, rate_hz=300.0)
    np.testing.assert_array_equal(intervals, before)


# --------------------------------------------------------------------------------------
# End to end: rendered files through the real mapping and cleaning
# --------------------------------------------------------------------------------------
def test_rendered_cohort_maps_and_cleans_like_umwdb(tmp_path):
    rng = np.random.default_rng(17)
    truth = cohort_truth(2, rng, **JITTER)
    lengths = {"slow": 300, "normal": 340, "fast": 380}
    series = simulate_cohort(truth, rng, lengths=lengths)
    paths = []
    for row in truth.itertuples():
        rel = synthetic_file(row.subject, row.pace, row.metronome)
        (tmp_path / "data").mkdir(exist_ok=True)
        (tmp_path / rel).write_text(render_two_column(series[row.record], rng, pauses=3,
                                                      rate_hz=300.0))
        paths.append(rel)
    settings = RecordSettings(expected_records=12, min_strides=50)
    strides, records, problems = build_tables(
        tmp_path, sheet_for("synthetic", paths + ["README.txt"], settings),
        database="synthetic", settings=settings)
    assert problems == []
    assert sorted(records.record) == sorted(truth.record)
    merged = records.merge(truth[["record", "subject", "pace", "metronome"]], on="record",
                           suffixes=("", "_truth"))
    assert (merged.subject == merged.subject_truth).all()
    assert (merged.pace == merged.pace_truth).all()
    assert (merged.metronome == merged.metronome_truth).all()
    assert set(records.format) == {"text-2col"}
    for r in records.itertuples():
        x = series[r.record]
        assert r.n_raw == x.size
        assert r.n_outlier >= 3  # the three pauses, all after stride 100 (> 60 s)
        kept = strides[(strides.record == r.record) & strides.kept]
        # the generator timed the strikes at 300 Hz: within one sample of the series
        np.testing.assert_allclose(kept.interval_s, x[kept.stride], rtol=0,
                                   atol=1 / 300 + 1e-4)
