"""The metronome effect is tested with one paired difference per subject."""

import numpy as np
import pandas as pd
import pytest
from scipy.stats import t as student_t

from gaitfractal.fit import metronome_effect


def fits(log_ratios, paces=("slow", "normal", "fast")):
    rows = []
    for k, lr in enumerate(log_ratios):
        for pace in paces:
            rows += [{"subject": str(k), "pace": pace, "metronome": False, "A": 1.0},
                     {"subject": str(k), "pace": pace, "metronome": True, "A": float(np.exp(lr))}]
    return pd.DataFrame(rows)


def test_ten_subjects_give_ten_differences_not_thirty_pairs():
    row = metronome_effect(fits([1.0] * 10)).iloc[0]
    assert (row.n_subjects, row.n_pairs, row.n_up) == (10, 30, 10)
    assert row.sign_p == pytest.approx(2 / 1024)          # two-sided, n = 10, all up
    assert row.wilcoxon_p == pytest.approx(2 / 1024)      # exact: every rank positive


def test_ratio_and_its_t_interval_over_subjects():
    d = np.array([0.2, 0.5, 0.9, 1.1, 1.4])
    row = metronome_effect(fits(d), ci=0.9).iloc[0]
    half = student_t.ppf(0.95, 4) * d.std(ddof=1) / np.sqrt(5)
    assert row.ratio == pytest.approx(np.exp(d.mean()))
    assert row.ratio_low == pytest.approx(np.exp(d.mean() - half))
    assert row.ratio_high == pytest.approx(np.exp(d.mean() + half))


def test_a_subject_without_a_pair_at_some_pace_uses_the_paces_it_has():
    f = fits([0.5, 0.5]).query("not (subject == '1' and pace == 'fast')")
    row = metronome_effect(f).iloc[0]
    assert (row.n_subjects, row.n_pairs) == (2, 5)


def test_bad_tables_are_refused():
    with pytest.raises(ValueError, match="lacks columns"):
        metronome_effect(pd.DataFrame({"subject": ["1"]}))
    with pytest.raises(ValueError, match="both a free and a metronome"):
        metronome_effect(fits([0.5]).query("metronome"))
    with pytest.raises(ValueError, match="ci"):
        metronome_effect(fits([0.5, 0.2]), ci=1.5)
