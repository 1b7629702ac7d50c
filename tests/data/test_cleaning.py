"""The recorder's quantisation and the one cleaning path of real and simulated series."""

import numpy as np
import pytest

from gaitfractal.data import clean_reasons, clean_series, cleaning_for, quantise
from gaitfractal.settings import CleaningSettings


@pytest.fixture(scope="module")
def strides():
    rng = np.random.default_rng(3)
    x = 1.1 + 0.03 * rng.standard_normal(2000)
    x[[400, 900, 1500]] = (6.0, 7.5, 4.0)  # pauses
    return x


def test_quantise_puts_heel_strikes_on_the_grid(strides):
    t, x = quantise(strides, 300)
    np.testing.assert_allclose(t * 300, np.round(t * 300), rtol=0, atol=1e-9)
    np.testing.assert_allclose(np.cumsum(x), t, rtol=0, atol=1e-9)
    # each strike moves by at most half a sample, so no error accumulates over the walk
    assert np.max(np.abs(t - np.cumsum(strides))) <= 0.5 / 300 + 1e-12
    err = x - strides
    assert np.max(np.abs(err)) <= 1 / 300 + 1e-12
    # the interval errors are differences of the strike errors: SD (1/300) / sqrt(6)
    assert err.std() == pytest.approx(1 / 300 / np.sqrt(6), rel=0.1)


def test_quantise_zero_rate_is_the_identity(strides):
    t, x = quantise(strides, 0)
    np.testing.assert_array_equal(x, strides)
    np.testing.assert_allclose(t, np.cumsum(strides))


@pytest.mark.parametrize("bad", [[1.0, -0.5], [1.0, np.nan], [[1.0]]])
def test_quantise_rejects_what_is_not_a_stride_series(bad):
    with pytest.raises(ValueError, match="interval_s"):
        quantise(bad, 300)


def test_quantise_rejects_a_negative_rate(strides):
    with pytest.raises(ValueError, match="rate_hz"):
        quantise(strides, -1)


def test_a_real_record_is_cleaned_as_clean_reasons_labels_it(strides):
    time = np.cumsum(strides) + 2.0  # a record starts at its first heel strike
    kept, reasons = clean_series(strides, CleaningSettings(), time_s=time)
    expected = clean_reasons(time, strides)
    np.testing.assert_array_equal(reasons, expected)
    np.testing.assert_array_equal(kept, strides[expected == "kept"])
    assert set(np.flatnonzero(reasons == "outlier")) >= {400, 900, 1500}


def test_a_simulated_series_is_quantised_then_cleaned_by_the_same_rule(strides):
    cleaning = CleaningSettings(recorder_hz=300)
    kept, reasons = clean_series(strides, cleaning, simulated=True)
    t, x = quantise(strides, 300)
    np.testing.assert_array_equal(reasons, clean_reasons(t, x))
    np.testing.assert_array_equal(kept, x[reasons == "kept"])
    # without a recorder rate, simulated and real paths agree exactly
    same, _ = clean_series(strides, CleaningSettings(), simulated=True)
    real, _ = clean_series(strides, CleaningSettings())
    np.testing.assert_array_equal(same, real)


def test_cleaning_settings_reject_bad_values():
    with pytest.raises(ValueError, match="clean_method"):
        CleaningSettings(method="median")
    with pytest.raises(ValueError, match="recorder_hz"):
        CleaningSettings(recorder_hz=-300)


def test_the_preset_rate_fills_an_unset_recorder():
    assert cleaning_for("gait-maturation-db", CleaningSettings()).recorder_hz == 300
    assert cleaning_for("synthetic", CleaningSettings(recorder_hz=128.0)).recorder_hz == 128
