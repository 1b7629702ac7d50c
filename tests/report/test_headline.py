"""The headline Markdown of a run, on small hand-made tables."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from gaitfractal.fit import metronome_effect
from gaitfractal.report import headline_markdown

YES, NO = "reproduced (|d| <= 2 u)", "not reproduced (|d| > 2 u)"
DISCLAIMER = "synthetic stand-in cohort"


def reproduction(with_fitted=True):
    rows = [
        # figure, what, setting, gait, quantity, paper, reproduced, uncertainty, verdict
        (3, "data, free, one subject", "data", "slow", "h0", 0.105, 0.110, 0.020, YES),
        (3, "data, free, one subject", "data", "slow", "sigma", 0.060, 0.070, 0.001, NO),
        (4, "data, free, cohort", "data", "normal", "h0", -0.092, -0.090, np.nan, NO),
        (4, "data, free, cohort", "data", "normal", "sigma", 0.069, 0.068, 0.004, YES),
        (9, "model, free", "paper", "fast", "h0", -0.015, -0.012, 0.010, YES),
        (9, "model, free", "paper", "fast", "sigma", 0.063, 0.090, 0.010, NO),
    ]
    if with_fitted:
        rows += [(9, "model, free", "fitted", "fast", "h0", -0.015, -0.016, 0.010, YES),
                 (9, "model, free", "fitted", "fast", "sigma", 0.063, 0.064, 0.010, YES),
                 (10, "model, metronome", "fitted", "slow", "h0", -0.516, -0.2, 0.05, NO),
                 (10, "model, metronome", "fitted", "slow", "sigma", 0.067, 0.07, 0.01, YES)]
    cols = ["figure", "what", "setting", "gait", "quantity", "paper", "reproduced",
            "uncertainty", "verdict"]
    t = pd.DataFrame(rows, columns=cols)
    return t.assign(difference=t.reproduced - t.paper, uncertainty_kind="test")


def fit(at_boundary=("", np.nan, "A"), truth=False):
    t = pd.DataFrame({"condition": ["slow-free", "normal-free", "fast-free"],
                      "f0": [1 / 1.45, 1 / 1.1, 1 / 0.95], "A": [2.1, 0.987, 0.5],
                      "A_low": [1.5, 0.7, 0.5], "A_high": [3.25, 1.3, 0.9],
                      "gamma": [0.02, 0.021, 0.03], "gamma_low": [0.015, 0.016, 0.02],
                      "gamma_high": [0.03, 0.031, 0.04], "r0_C": [1.0, 2.0, 3.0],
                      "r0_C_low": [0.5, 1.0, 1.5], "r0_C_high": [2.0, 4.0, 6.0],
                      "r0_C_prior_only": [False, True, False],
                      "predictive_p": [0.5, 0.3, 0.01],
                      "at_boundary": list(at_boundary), "paper_A": [2.0, 1.0, 2.0]})
    return t.assign(A_true=[2.2, 1.1, 1.9]) if truth else t


def paper_model():
    row = {"gamma_low": 0.015, "gamma_high": 0.03, "n_numbers": 12, "max_abs_z": 1.5,
           "objective_at_paper_gamma": 9.0}
    return pd.DataFrame([
        {**row, "subset": "all", "quantities": "h0+sigma", "standardize": False,
         "gamma": 0.035, "objective": 20.25},
        {**row, "subset": "free", "quantities": "h0+sigma", "standardize": True,
         "gamma": 0.5, "objective": 99.0},
        {**row, "subset": "all", "quantities": "h0+sigma", "standardize": True,
         "gamma": 0.02, "objective": 7.5},
    ])


def summary():
    h0 = np.array([0.1, -0.1, 0.0, 0.2])
    return pd.DataFrame({"record": list("abcd"), "h0": h0,
                         "alpha": 1 + 2 * h0 + 0.1,  # alpha - 1 = 2 h0 + 0.1: r = 1
                         "z_fgn": [3.0, 1.0, 2.0, -1.0], "p_fgn": [0.01, 0.2, 0.04, 0.5],
                         "z_shuffle": [5.0, 4.0, 6.0, 7.0], "p_shuffle": [0.001] * 4})


def records():
    return pd.DataFrame({"record": ["a", "b", "c", "d"], "n_raw": [100, 200, 300, 400],
                         "n_kept": [90, 180, 270, 360]})


def headline(database="umwdb", **tables):
    t = {"reproduction": reproduction(), "fit": fit(), "paper_model": paper_model(),
         "summary": summary(), "records": records(), **tables}
    return headline_markdown(t["reproduction"], t["fit"], t["paper_model"], t["summary"],
                             t["records"], database=database,
                             effect=(metronome_effect(t["subjects"]) if "subjects" in t
                                     else None))


def test_disclaimer_only_for_the_synthetic_database():
    synthetic = headline("synthetic")
    assert synthetic.startswith("**These numbers come from the " + DISCLAIMER)
    assert "Data: `synthetic`, 4 records" in synthetic
    for db in ("umwdb", "gait-maturation-db", "Synthetic"):
        text = headline(db)
        assert DISCLAIMER not in text
        assert text.startswith(f"Data: `{db}`, 4 records, 1000 strides, 900 kept after "
                               "cleaning.\n")
    assert headline().endswith("\n")


def test_counts_of_reproduced_numbers():
    text = headline()
    assert ("Per number, within k uncertainties: 2 of 4 (data); 1 of 2 (paper); 3 of 4 "
            "(fitted).") in text.splitlines()
    text = headline(reproduction=reproduction(with_fitted=False))
    assert ("Per number, within k uncertainties: 2 of 4 (data); 1 of 2 (paper).") in (
        text.splitlines())
    assert "(fitted)" not in text


def test_reproduction_rows():
    lines = headline().splitlines()
    assert ("| 3 | data, free, one subject | data | slow | 0.105 | 0.110 ± 0.020 | 0.060 | "
            "0.070 ± 0.001 | yes, no |") in lines
    # a NaN uncertainty prints the bare value
    assert ("| 4 | data, free, cohort | data | normal | -0.092 | -0.090 | 0.069 | "
            "0.068 ± 0.004 | no, yes |") in lines
    assert sum(line.startswith("| 9 | model, free |") for line in lines) == 2
    assert sum(line.startswith("| 10 |") for line in lines) == 1


def test_fit_section_adequacy_first_then_every_parameter():
    lines = headline().splitlines()
    head = "| condition | f0 (Hz) | A [95 % interval] | A paper | gamma | r0/C |"
    assert head in lines
    adequacy = [i for i, line in enumerate(lines) if line.startswith("The model does not fit")]
    assert adequacy and adequacy[0] < lines.index(head)
    assert "fast-free (posterior predictive p = 0.01 < 0.05)" in lines[adequacy[0]]
    assert ("| slow-free | 0.690 | 2.10 [1.50, 3.25] | 2 | 0.02 [0.015, 0.03] | "
            "1 [0.5, 2] |") in lines
    assert ("| normal-free | 0.909 | 0.99 [0.70, 1.30] | 1 | 0.021 [0.016, 0.031] | "
            "2 [1, 4] (prior only) |") in lines
    assert "| fast-free | 1.053 | 0.50 [0.50, 0.90] (prior edge) | 2 |" in "\n".join(lines)
    assert "\n".join(lines).count("(prior edge)") == 1


@pytest.mark.parametrize("flags, n_edges", [(("", "", ""), 0), ((np.nan,) * 3, 0),
                                            (("A", "", "A,gamma"), 3)])
def test_fit_section_edge_count(flags, n_edges):
    assert headline(fit=fit(flags)).count("(prior edge)") == n_edges


def test_fit_section_with_true_amplitudes():
    lines = headline(fit=fit(truth=True)).splitlines()
    assert ("| condition | f0 (Hz) | A [95 % interval] | A paper | gamma | r0/C | A true |"
            in lines)
    assert "|---|---|---|---|---|---|---|" in lines
    assert any(line.startswith("| slow-free | 0.690 | 2.10 [1.50, 3.25] | 2 |")
               and line.endswith("| 2.2 |") for line in lines)
    assert "A true" not in headline()


def test_fit_table_read_back_from_tsv_gives_the_same_headline(tmp_path):
    # the pipeline reads fit_parameters.tsv, where an empty at_boundary becomes NaN
    path = tmp_path / "fit.tsv"
    fit().to_csv(path, sep="\t", index=False)
    assert headline(fit=pd.read_csv(path, sep="\t")) == headline()


def test_surrogate_and_dfa_lines():
    lines = headline().splitlines()
    assert ("- against exact fGn with H = h0 + 1 surrogates: observed σ above their 95th "
            "percentile (p < 0.05) in 2 of 4 records; median z = 1.50") in lines
    assert ("- against shuffled surrogates: observed σ above their 95th percentile "
            "(p < 0.05) in 4 of 4 records; median z = 5.50") in lines
    assert not any("phase-randomised" in line for line in lines)
    # h0 - (alpha - 1) = -h0 - 0.1, mean -0.05 - 0.1
    assert ("- DFA cross-check: Pearson r(h0, α − 1) = 1.00 over 4 records; mean h0 − (α − 1) "
            "= -0.150") in lines
    with_phase = summary().assign(z_phase=[0.5, 0.5, 0.5, 0.5], p_phase=[0.3] * 4)
    assert ("- against phase-randomised surrogates: observed σ above their 95th percentile "
            "(p < 0.05) in 0 of 4 records; median z = 0.50") in headline(summary=with_phase)


def test_paper_model_lines_only_subset_all_standardised_first():
    model = [line for line in headline().splitlines() if line.startswith("- ")
             and "best gamma" in line]
    assert model == [
        "- standardised X: best gamma 0.02 [0.015, 0.03], objective (sum of z²) 7.5 over 12 "
        "numbers (h0+sigma), max |z| 1.50; at gamma 0.02: 9.0",
        "- literal unit-innovation X: best gamma 0.035 [0.015, 0.03], objective (sum of z²) "
        "20.2 over 12 numbers (h0+sigma), max |z| 1.50; at gamma 0.02: 9.0",
    ]


def test_subject_section_tests_one_difference_per_subject():
    rows = []
    for k in range(5):
        for pace in ("slow", "fast"):
            metro_A = 2.0 if k < 4 else 0.5  # 4 of 5 subjects rise, ratio 2 for those
            rows += [{"subject": str(k), "pace": pace, "metronome": False, "A": 1.0},
                     {"subject": str(k), "pace": pace, "metronome": True, "A": metro_A}]
    text = headline(subjects=pd.DataFrame(rows))
    # sign test over 5 subjects, not 10 pairs: P(X >= 4 or X <= 1 | n = 5) = 12 / 32
    assert (f"in 4 of 5 subjects (sign test p = {12 / 32:.2g}, Wilcoxon signed-rank p = "
            in text)
    assert "from 10 subject-pace pairs" in text
    # geometric mean of (2, 2, 2, 2, 0.5) = 2 ** 0.6
    assert f"ratio metronome / free A = {2 ** 0.6:.2f} [" in text
    assert "Per-subject fits" not in headline()
