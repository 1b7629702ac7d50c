"""Tests of gaitfractal.report.estimator_check (the fGn check in a few lines)."""

from __future__ import annotations

import pandas as pd
import pytest

from gaitfractal.report import fgn_check_markdown


def test_markdown_quotes_the_nearest_length() -> None:
    t = pd.DataFrame({"H": [0.5, 0.5], "N": [1000, 4000], "n_series": [5, 5],
                      "h0_bias": [0.02, 0.01], "h0_bias_se": [0.005, 0.004],
                      "sigma_mean": [0.071, 0.059], "sigma_sd": [0.007, 0.002],
                      "alpha_bias": [0.0, -0.01]})
    text = fgn_check_markdown(t, quote_length=3000)
    assert "+0.010 to +0.020" in text
    assert "series of 4000 points: σ = 0.059 " in text
    with pytest.raises(ValueError, match="missing columns"):
        fgn_check_markdown(t.drop(columns="sigma_sd"))
