"""The reproduction verdicts and the choice of the subject of the single-subject figures."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from gaitfractal.estimators import reproduced_values
from gaitfractal.paper import FIGURE_WHAT, PUBLISHED
from gaitfractal.report import choose_figure_subject, reproduction_table
from gaitfractal.settings import FitSettings

PACES = ("slow", "normal", "fast")
#: The configured verdict thresholds (config reproduction_k, reproduction_alpha).
K, ALPHA = FitSettings().reproduction_k, FitSettings().reproduction_alpha


# --------------------------------------------------------------------------------------
# reproduction_table
# --------------------------------------------------------------------------------------
def rep(rows):
    return pd.DataFrame(rows, columns=["figure", "gait", "quantity", "setting", "reproduced",
                                       "uncertainty", "uncertainty_kind"])


def test_reproduction_table_difference_sign_and_columns():
    t = reproduction_table(rep([(3, "slow", "h0", "data", 0.205, 0.01, "fGn"),
                                (4, "fast", "sigma", "data", 0.051, 0.01, "bootstrap")]), k=K,
                                alpha=ALPHA)
    assert list(t.columns) == ["figure", "what", "gait", "quantity", "setting", "paper",
                               "reproduced", "difference", "uncertainty", "uncertainty_kind",
                               "verdict"]
    r3, r4 = t.iloc[0], t.iloc[1]
    assert (r3.figure, r3.paper, r3.what) == (3, 0.105, FIGURE_WHAT[3])
    assert r3.difference == pytest.approx(0.1, abs=1e-12)  # above the paper: positive
    assert r4.paper == 0.081 and r4.difference == pytest.approx(-0.03, abs=1e-12)
    assert r3.verdict == "not reproduced (|d| > 2 u)"
    assert r4.verdict == "not reproduced (|d| > 2 u)"
    assert r4.uncertainty_kind == "bootstrap"


@pytest.mark.parametrize("k", [2.0, 4.0, 0.5])
def test_reproduction_table_verdict_boundary_is_inclusive(k):
    paper = PUBLISHED[(9, "normal")][0]
    value = 0.3
    d = value - paper  # the difference as the table computes it
    u = abs(d) / k  # division and multiplication by a power of two are exact
    assert k * u == abs(d)
    below = np.nextafter(u, 0.0)
    t = reproduction_table(rep([(9, "normal", "h0", "paper", value, u, "seeds"),
                                (9, "normal", "h0", "fitted", value, below, "seeds")]), k=k,
                                alpha=ALPHA)
    verdict = dict(zip(t.setting, t.verdict, strict=True))
    assert verdict == {"paper": f"reproduced (|d| <= {k:g} u)",
                       "fitted": f"not reproduced (|d| > {k:g} u)"}


def test_reproduction_table_k_appears_in_the_verdict():
    t = reproduction_table(rep([(10, "fast", "sigma", "paper", 0.063, 0.001, "seeds")]), k=1.5,
                           alpha=ALPHA)
    assert t.verdict.tolist() == ["reproduced (|d| <= 1.5 u)"]
    assert t.difference.tolist() == [0.0]


def test_reproduction_table_nan_uncertainty_is_not_reproduced():
    t = reproduction_table(rep([(3, "fast", "h0", "data", -0.012, np.nan, "none")]), k=K,
                           alpha=ALPHA)
    assert t.verdict.tolist() == ["not reproduced (|d| > 2 u)"]


@pytest.mark.parametrize("k", [0, -1.0, -0.01])
def test_reproduction_table_rejects_non_positive_k(k):
    with pytest.raises(ValueError, match=rf"k must be positive, got {k}"):
        reproduction_table(rep([(3, "slow", "h0", "data", 0.1, 0.01, "fGn")]), k=k, alpha=ALPHA)


def test_reproduction_table_drops_numbers_the_paper_does_not_print_and_sorts():
    rows = [(10, "slow", "sigma", "paper", 0.07, 0.01, "seeds"),
            (6, "slow", "h0", "data", -0.5, 0.05, "bootstrap"),   # Figure 6: no caption numbers
            (6, "normal", "sigma", "data", 0.07, 0.01, "bootstrap"),
            (9, "fast", "h0", "paper", 0.0, 0.01, "seeds"),
            (9, "slow", "sigma", "paper", 0.07, 0.01, "seeds"),
            (9, "slow", "h0", "fitted", 0.05, 0.01, "seeds"),
            (9, "slow", "h0", "paper", 0.05, 0.01, "seeds"),
            (3, "normal", "sigma", "data", 0.06, 0.01, "fGn")]
    t = reproduction_table(rep(rows), k=K, alpha=ALPHA)
    assert 6 not in set(t.figure)
    keys = list(zip(t.figure, t.setting, t.gait, t.quantity, strict=True))
    # settings in the order data, all subjects, paper, fitted
    assert keys == [(3, "data", "normal", "sigma"),
                    (9, "paper", "slow", "h0"), (9, "paper", "slow", "sigma"),
                    (9, "paper", "fast", "h0"), (9, "fitted", "slow", "h0"),
                    (10, "paper", "slow", "sigma")]
    assert t.index.tolist() == list(range(6))


# --------------------------------------------------------------------------------------
# choose_figure_subject
# --------------------------------------------------------------------------------------
def records_for(subjects, missing=()):
    """Records table in the order build_tables writes it (walk, subject number, pace)."""
    rows = [{"record": f"{s}-{p}-{'metronome' if m else 'free'}", "subject": s, "pace": p,
             "metronome": m}
            for m in (False, True) for s in subjects for p in PACES]
    return pd.DataFrame([r for r in rows if r["record"] not in missing])


def summary_for(records, offset):
    """Each record's (h0, sigma): the paper's Figures 3 / 5 numbers plus offset[subject]."""
    rows = []
    for r in records.itertuples():
        h0, sigma = PUBLISHED[(5 if r.metronome else 3, r.pace)]
        d = offset[r.subject]
        rows.append({"record": r.record, "h0": h0 + d, "sigma": sigma + d})
    return pd.DataFrame(rows)


def test_explicit_subject_is_taken():
    records = records_for(["1", "2"], missing={"1-fast-metronome"})
    assert choose_figure_subject(records, "2") == ("2", "set by figure_subject")
    assert choose_figure_subject(records, "1") == ("1", "set by figure_subject")


def test_unknown_subject_lists_the_choices():
    records = records_for(["1", "2", "3"])
    with pytest.raises(ValueError, match=r"figure_subject='7' is not a subject of the data; "
                                         r"choose one of \['1', '2', '3'\] or auto"):
        choose_figure_subject(records, "7")


def test_auto_without_summary_takes_the_first_complete_subject():
    records = records_for(["1", "2", "3"], missing={"1-normal-free"})
    assert choose_figure_subject(records, "auto") == ("2", "first subject with all six records")
    assert choose_figure_subject(records_for(["4", "5"]), "auto")[0] == "4"


def test_auto_without_summary_follows_the_table_order_not_string_order():
    # subject 1 incomplete; of 2 and 10 the records table (numeric order) has 2 first
    records = records_for(["1", "2", "10"], missing={"1-slow-metronome"})
    assert choose_figure_subject(records, "auto")[0] == "2"


def test_auto_without_any_complete_subject_raises():
    records = records_for(["1", "2"], missing={"1-slow-free", "2-fast-metronome"})
    with pytest.raises(ValueError, match=r"no subject has all six records"):
        choose_figure_subject(records, "auto")


def test_auto_with_summary_picks_the_subject_nearest_the_paper():
    records = records_for(["1", "2", "3", "4"], missing={"1-fast-free"})
    summary = summary_for(records, {"1": 0.0, "2": 0.05, "3": 0.0, "4": -0.02})
    # subject 1 matches exactly but lacks a record; subject 3 matches exactly
    subject, reason = choose_figure_subject(records, "auto", summary)
    assert subject == "3"
    assert reason == ("auto: closest to the paper's Figures 3 and 5 (root sum of squares "
                      "0.000 over 12 numbers)")
    # without subject 3, subject 4 (0.02 off in all 12 numbers: sqrt(12) * 0.02 = 0.069)
    sub = records[records.subject != "3"]
    subject, reason = choose_figure_subject(sub, "auto", summary)
    assert subject == "4"
    assert f"root sum of squares {np.sqrt(12) * 0.02:.3f} over 12 numbers" in reason


def test_auto_with_summary_compares_metronome_walks_with_figure_5():
    records = records_for(["1", "2"])
    # subject 1: every walk at the Figure 3 (free) numbers, metronome too -- far from Fig 5;
    # subject 2: 0.03 off the right figure everywhere
    rows = []
    for r in records.itertuples():
        h0, sigma = PUBLISHED[(3, r.pace)] if r.subject == "1" else tuple(
            v + 0.03 for v in PUBLISHED[(5 if r.metronome else 3, r.pace)])
        rows.append({"record": r.record, "h0": h0, "sigma": sigma})
    assert choose_figure_subject(records, "auto", summary=pd.DataFrame(rows))[0] == "2"


# --------------------------------------------------------------------------------------
# joint verdicts
# --------------------------------------------------------------------------------------
def test_reproduction_table_adds_the_joint_verdict_per_figure():
    values = rep([(9, pace, q, "paper", PUBLISHED[(9, pace)][i], 0.05, "seeds")
                  for pace in PACES for i, q in enumerate(("h0", "sigma"))])
    joint = pd.DataFrame({"figure": [9], "setting": ["paper"], "joint_statistic": [5.0],
                          "joint_df": [6], "joint_p": [0.01], "joint_method": ["F"]})
    t = reproduction_table(values, joint, alpha=0.05, k=K)
    assert (t.verdict.str.startswith("reproduced")).all()  # each number on its own ...
    assert set(t.joint_verdict) == {"inconsistent (p < 0.05)"}  # ... but not jointly
    t = reproduction_table(values, joint.assign(joint_p=0.2), alpha=0.05, k=K)
    assert set(t.joint_verdict) == {"consistent (p >= 0.05)"}


@pytest.fixture(scope="module")
def small_run():
    """Five subjects x six records of Gaussian 'exponents', and two model ensembles."""
    rng = np.random.default_rng(4)
    records, summary, h = [], [], {}
    for subject in "12345":
        for metronome in (False, True):
            for k, pace in enumerate(PACES):
                rec = f"{subject}{'m' if metronome else ''}{pace[0]}"
                center = -0.1 * k - 0.4 * metronome + 0.03 * rng.standard_normal()
                h[rec] = center + 0.07 * rng.standard_normal(3000)
                records.append({"record": rec, "subject": subject, "pace": pace,
                                "metronome": metronome})
                summary.append({"record": rec, "h0": center, "sigma": 0.07,
                                "h0_fgn_sd": 0.04, "sigma_fgn_sd": 0.005})
    ens = [pd.DataFrame({"walk": np.repeat(["free", "metronome"], 20), "seed": np.tile(
        np.arange(20), 2), "h0": rng.normal(-0.2, 0.1, 40), "sigma": rng.normal(0.07, 0.005,
                                                                                 40)})
           for _ in PACES]
    return h, pd.DataFrame(records), pd.DataFrame(summary), {"paper": ens}


def test_reproduced_values_scores_the_figure_subject_against_all_subjects(small_run):
    h, records, summary, ensembles = small_run
    values, joint = reproduced_values(h, records, summary, "2", ensembles, bin_width=0.02,
                                      n_boot=30, rng=np.random.default_rng(0), selected=True, k=K)
    allsub = values[values.setting == "all subjects"]
    assert set(allsub.figure) == {3, 5} and len(allsub) == 12
    assert (allsub.n_subjects == 5).all()
    assert allsub.percentile.between(0, 100).all()
    assert allsub.n_within.between(0, 5).all()
    # the paper's slow free h0 (0.105) lies above all five subjects (centres near 0)
    slow = allsub[(allsub.figure == 3) & (allsub.gait == "slow") & (allsub.quantity == "h0")]
    assert slow.percentile.iloc[0] == 100.0
    single = values[(values.setting == "data") & values.figure.isin([3, 5])]
    assert single.selected.all() and single.uncertainty_kind.str.contains("not a test").all()
    assert set(zip(joint.figure, joint.setting, strict=True)) == {
        (3, "data"), (4, "data"), (5, "data"), (3, "all subjects"), (5, "all subjects"),
        (9, "paper"), (10, "paper")}
    # is one of the five subjects the paper's? the best match's chi2(6) over the noise
    member = joint[joint.setting == "all subjects"]
    assert member.joint_p.between(0, 1).all() and (member.joint_df == 6).all()
    assert member.joint_method.str.startswith("best-matching subject of 5").all()
    # the cohort figure: Hotelling per pace on 5 subjects' pseudo-values, F(2, 3), Holm
    cohort = joint[(joint.figure == 4) & (joint.setting == "data")].iloc[0]
    assert (cohort.joint_df, cohort.joint_df2) == (2, 3) and 0 <= cohort.joint_p <= 1
    assert "Holm over 3 paces" in cohort.joint_method
    assert joint[joint.setting == "paper"].joint_p.between(0, 1).all()
    # the model rows: the paper's rank among 20 seeds, p a multiple of 1/21
    model = joint[joint.setting == "paper"]
    assert model.joint_df2.isna().all() and (model.joint_df == 6).all()
    assert np.allclose(model.joint_p * 21, np.round(model.joint_p * 21))
    assert model.joint_method.str.contains("among 20 seeds").all()
    assert joint.loc[joint.setting != "data", "joint_power"].between(0, 1).all()
    assert (joint.joint_power_shift.loc[joint.setting != "data"] != "").all()
    t = reproduction_table(values, joint, k=K, alpha=ALPHA)
    assert {"joint_verdict", "percentile", "selected"} <= set(t.columns)
