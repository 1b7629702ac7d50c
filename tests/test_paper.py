"""The catalogue of the paper's facts: published numbers and what each figure shows."""

from __future__ import annotations

import pytest

from gaitfractal.paper import (
    FIGURE_WHAT,
    FIGURES,
    PACE_F0,
    PAPER_A,
    PUBLISHED,
    figures_of,
    published_table,
)

PACES = ("slow", "normal", "fast")


# --------------------------------------------------------------------------------------
# published_table
# --------------------------------------------------------------------------------------
def test_published_table_has_the_30_numbers():
    t = published_table()
    assert list(t.columns) == ["figure", "what", "gait", "quantity", "paper"]
    assert len(t) == 30  # 5 figures x 3 gaits x (h0, sigma)
    assert not t.duplicated(["figure", "gait", "quantity"]).any()
    assert sorted(set(t.figure)) == [3, 4, 5, 9, 10]
    assert t.groupby("figure").size().eq(6).all()
    assert set(t.gait) == set(PACES) and set(t.quantity) == {"h0", "sigma"}
    for row in t.itertuples():
        h0, sigma = PUBLISHED[(row.figure, row.gait)]
        assert row.paper == (h0 if row.quantity == "h0" else sigma)
        assert row.what == FIGURE_WHAT[row.figure]
    # widths are positive, and the metronome figures (5, 10) are anti-persistent, h0 < 0
    assert (t[t.quantity == "sigma"].paper > 0).all()
    assert (t[(t.quantity == "h0") & t.figure.isin([5, 10])].paper < 0).all()


def test_figure_catalogue_covers_figures_1_to_10():
    assert sorted(FIGURES) == list(range(1, 11))
    assert [f.number for f in figures_of("strides", "data")] == [1, 2]
    assert [f.number for f in figures_of("holder", "data")] == [3, 4, 5, 6]
    assert [f.number for f in figures_of("strides", "model")] == [7, 8]
    assert [f.number for f in figures_of("holder", "model")] == [9, 10]
    # metronome walks are the even figures of each pair, the cohorts 4 and 6
    assert [n for n, f in FIGURES.items() if f.metronome] == [2, 5, 6, 8, 10]
    assert [n for n, f in FIGURES.items() if f.cohort] == [4, 6]
    assert FIGURES[1].name == "fig01" and FIGURES[10].name == "fig10"


@pytest.mark.parametrize("number", [3, 4, 5, 9, 10])
def test_figure_paper_numbers_are_the_published_ones(number):
    assert FIGURES[number].paper() == {p: PUBLISHED[(number, p)] for p in PACES}


def test_figures_without_numbers():
    assert FIGURES[6].paper() is None and not FIGURES[6].published
    assert FIGURE_WHAT == {3: "data, free, one subject", 4: "data, free, cohort",
                           5: "data, metronome, one subject", 9: "model, free",
                           10: "model, metronome"}


def test_model_settings_of_the_paper():
    assert PACE_F0 == {"slow": 1 / 1.45, "normal": 1 / 1.1, "fast": 1 / 0.95}
    assert PAPER_A == {("slow", False): 2.0, ("normal", False): 1.0, ("fast", False): 2.0,
                       ("slow", True): 8.0, ("normal", True): 4.0, ("fast", True): 8.0}
