"""A groups headline says only what its tests can support: a one-subject group is
described, not compared; 3 against 3 subjects cannot reach p < 0.05, and the headline
says so; a Monte Carlo test at its floor is printed as "p < 1/(B+1)"; the count of tests
is pairs x statistics (docs/method.md §2.1)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from gaitfractal.estimators import condition_summary, group_differences
from gaitfractal.report import groups_markdown

STATS = ("h0", "sigma", "alpha", "cv")


def _table(sizes: dict[str, int], shift: float, seed: int = 0) -> pd.DataFrame:
    """Per-record statistics of groups of ``sizes`` subjects; each group after the first
    is shifted by ``shift`` SDs in every statistic."""
    rng = np.random.default_rng(seed)
    rows = []
    for g, (name, n) in enumerate(sizes.items()):
        for k in range(n):
            rows.append({"condition": name, "group": name, "subject": f"{name}{k}",
                         **{s: g * shift + rng.standard_normal() for s in STATS}})
    return pd.DataFrame(rows)


def _records(table: pd.DataFrame) -> pd.DataFrame:
    return table.assign(n_raw=500, n_kept=490)


def _fits(table: pd.DataFrame, A: dict[str, tuple[float, float, float]]) -> pd.DataFrame:
    n = table.groupby("condition", sort=False).subject.nunique()
    return pd.DataFrame([{"condition": c, "n_subjects": int(n[c]), "f0": 0.9, "A": a,
                          "A_low": lo, "A_high": hi, "predictive_p": 0.5}
                         for c, (a, lo, hi) in A.items()])


def _headline(table, fits, *, n_perm=9999):
    cond = condition_summary(table, STATS, ci=0.95, alpha=0.05)
    comp = group_differences(table, STATS, n_perm=n_perm, ci=0.95,
                             rng=np.random.default_rng(1), min_subjects=3)
    text = groups_markdown(cond, comp, fits, _records(table), database="local",
                           params=("A",), min_subjects=3)
    return cond, comp, text


def test_a_one_subject_group_is_described_not_compared():
    table = _table({"young": 5, "middle": 5, "old": 1}, shift=3.0)
    fits = _fits(table, {"young": (1.0, 0.8, 1.2), "middle": (2.5, 2.1, 3.1),
                         "old": (0.5, 0.3, 0.7)})
    cond, comp, text = _headline(table, fits)
    old = cond.set_index("condition").loc["old"]
    assert np.isfinite(old.h0) and np.isnan(old.h0_low)  # described: a mean, no interval
    assert f"| old | 1 | {old.h0:.3f} (no interval) |" in text
    with_old = comp[(comp.condition_a == "old") | (comp.condition_b == "old")]
    assert len(with_old) == 2 * len(STATS) and not with_old.compared.any()
    assert with_old.p_perm.isna().all() and with_old.diff_low.isna().all()
    assert "young vs old: not compared: old has fewer than 3 subjects (5 and 1)." in text
    assert "of 1 compared pair x 4 statistics = 4 tests" in text
    # the fit's verdict compares young and middle only, and says why old is left out
    assert "A: higher in middle (2.5 [2.1, 3.1]) than in young (1 [0.8, 1.2])" in text
    assert "than in old" not in text and "(old has fewer than 3 subjects: not compared)" in text


def test_three_against_three_says_no_test_can_reach_the_level():
    table = _table({"a": 3, "b": 3}, shift=10.0)  # a huge difference
    _, comp, text = _headline(table, None)
    assert comp.p_exact.all() and np.allclose(comp.p_perm, 0.1) and np.allclose(
        comp.p_floor, 0.1)
    assert ("- none; with these group sizes no test can reach p < 0.05 (the smallest "
            "possible p is 0.1).") in text
    assert "p = 0.001" not in text


def test_a_monte_carlo_test_at_its_floor_prints_p_below_one_over_b_plus_one():
    table = _table({"a": 12, "b": 12}, shift=4.0)  # C(24, 12) > 9999: Monte Carlo
    _, comp, text = _headline(table, None, n_perm=999)
    assert not comp.p_exact.any() and np.allclose(comp.p_perm, 1 / 1000)
    assert "; p < 0.001, Monte Carlo over 999 arrangements" in text
    assert "of 1 compared pair x 4 statistics = 4 tests" in text


def test_a_condition_the_model_does_not_fit_is_said_first_and_gets_no_verdict():
    table = _table({"young": 6, "old": 6}, shift=0.5)
    fits = _fits(table, {"young": (1.0, 0.8, 1.2), "old": (4.0, 3.0, 5.0)})
    fits.loc[fits.condition == "old", "predictive_p"] = 0.001
    _, _, text = _headline(table, fits)
    section = text.split("The SCPG model fitted per condition")[1]
    first = [ln for ln in section.splitlines()[1:] if ln.strip()][0]
    assert first.startswith("The model does not fit old (posterior predictive p = 0.001 < "
                            "0.05): read its fitted parameters as the closest the model "
                            "comes, not as estimates."), first
    assert section.index("The model does not fit") < section.index("| condition |")
    assert "A: not compared: the model does not fit old." in section
    assert "higher in old" not in text
