"""Tests of gaitfractal.estimators.estimator_check (the estimators on exact fGn)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from gaitfractal.estimators.estimator_check import FGN_CHECK_COLUMNS, MIN_LENGTH, fgn_check
from gaitfractal.rng import generator
from gaitfractal.settings import AnalysisSettings, EstimatorCheckSettings

ANALYSIS = AnalysisSettings()


def test_table_shape_columns_and_order() -> None:
    t = fgn_check([0.5, 0.8], [300, 600], 3, ANALYSIS, rng=np.random.default_rng(0))
    assert tuple(t.columns) == FGN_CHECK_COLUMNS
    assert t[["H", "N"]].to_numpy().tolist() == [[0.5, 300], [0.5, 600], [0.8, 300],
                                                  [0.8, 600]]
    assert (t.n_series == 3).all() and (t.n_fit == 3).all()
    assert np.allclose(t.h0_bias, t.h0_mean - (t.H - 1))
    assert np.allclose(t.alpha_bias, t.alpha_mean - t.H)
    assert (t.sigma_mean > 0).all() and (t.sigma_sd > 0).all() and (t.h0_bias_se > 0).all()


def test_same_seed_same_table_other_seed_other_table() -> None:
    def run(seed: int) -> pd.DataFrame:
        return fgn_check([0.65], [400], 3, ANALYSIS, rng=generator(seed, "estimator_check"))

    pd.testing.assert_frame_equal(run(5), run(5))
    assert not run(5).equals(run(6))


def test_white_noise_h0_and_alpha_near_their_true_values() -> None:
    # 24 series of 1000 white-noise points: the SE of the mean h0 is about 0.01 (the
    # full-size check gives a bias of +0.004 +- 0.006 here); allow a small positive bias
    # plus four standard errors.
    t = fgn_check([0.5], [1000], 24, ANALYSIS, rng=generator(1, "estimator_check")).iloc[0]
    assert abs(t.h0_bias) < 0.03 + 4 * t.h0_bias_se
    assert abs(t.alpha_bias) < 4 * t.alpha_bias_se + 0.01
    assert 0.05 < t.sigma_mean < 0.09


@pytest.mark.parametrize("kwargs, message", [
    ({"H_values": [1.0]}, "Hurst exponents 0 < H < 1"),
    ({"H_values": [0.0]}, "Hurst exponents 0 < H < 1"),
    ({"H_values": []}, "must not be empty"),
    ({"H_values": [0.5, 0.5]}, "must not repeat"),
    ({"H_values": 0.5}, "must be a sequence"),
    ({"lengths": [MIN_LENGTH - 1]}, f"integer lengths >= {MIN_LENGTH}"),
    ({"lengths": [300.0]}, "integer lengths"),
    ({"n_series": 1}, "n_series must be an integer >= 2"),
    ({"rng": 3}, "numpy.random.Generator"),
])
def test_bad_inputs_raise_value_error(kwargs, message) -> None:
    args = {"H_values": [0.5], "lengths": [300], "n_series": 2, "settings": ANALYSIS,
            "rng": np.random.default_rng(0), **kwargs}
    with pytest.raises(ValueError, match=message):
        fgn_check(**args)


def test_settings_read_the_check_keys() -> None:
    s = EstimatorCheckSettings.from_config({"check_fgn_H": "0.6,0.7", "check_fgn_lengths": 512,
                                            "check_fgn_n": 4, "check_fgn_seed": 9})
    assert (s.H, s.lengths, s.n, s.seed) == ((0.6, 0.7), (512,), 4, 9)
    assert EstimatorCheckSettings().lengths == (1000, 2000, 3000, 4000)


def test_figure_has_one_line_per_length_in_each_panel() -> None:
    import matplotlib.pyplot as plt

    from gaitfractal.figures import estimator_fgn_figure

    t = fgn_check([0.5, 0.8], [300, 600], 2, ANALYSIS, rng=np.random.default_rng(0))
    fig = estimator_fgn_figure(t)
    assert len(fig.axes) == 3
    assert all(len(ax.containers) == 2 for ax in fig.axes)  # one errorbar set per N
    plt.close(fig)
