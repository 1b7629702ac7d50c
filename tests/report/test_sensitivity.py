"""The sensitivity analysis: variant parsing, the per-variant processing and the
aggregation into the tidy table (all on small hand-made inputs; seconds)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from gaitfractal.conditions import PACES, WALKS
from gaitfractal.estimators import process
from gaitfractal.report import DEFAULT, Variant, parse_variants
from gaitfractal.report.sensitivity import (
    cohort_shifts,
    sensitivity_markdown,
    sensitivity_table,
    summarise_series,
    variant_reproduction,
    verdict_shifts,
)
from gaitfractal.settings import AnalysisSettings, CleaningSettings, SensitivitySettings


# --------------------------------------------------------------------------------------
# parsing and validation
# --------------------------------------------------------------------------------------
def test_parse_variants_default_list_is_the_documented_one():
    variants = parse_variants()
    assert variants[0] == Variant(DEFAULT)
    assert [v.name for v in variants[1:]] == list(SensitivitySettings().variants)
    keys = {v.key for v in variants[1:]}
    assert keys == {"holder_s_lo", "holder_fit_min", "holder_fit_max_fraction",
                    "holder_slope_bound", "holder_bin_width", "holder_coi", "clean_max_sd",
                    "clean_method", "clean_skip_seconds"}


def test_parse_variants_reads_key_value_items():
    v = parse_variants(" holder_coi = 4 ,clean_method=sd,")
    assert [(x.name, x.key, x.value) for x in v] == [
        ("default", "", ""), ("holder_coi=4", "holder_coi", "4"),
        ("clean_method=sd", "clean_method", "sd")]
    cleaning, analysis = v[1].settings({"holder_coi": 3, "holder_s_lo": 2.5})
    assert analysis.coi == 4.0 and analysis.s_lo == 2.5 and cleaning == CleaningSettings()
    assert parse_variants("") == [Variant(DEFAULT)]


def test_unknown_key_is_a_value_error_naming_it():
    with pytest.raises(ValueError, match="unknown key 'holder_colt'.*did you mean holder_coi"):
        parse_variants("holder_s_lo=3,holder_colt=4")
    with pytest.raises(ValueError, match="unknown key 'dfa_order'"):
        parse_variants("dfa_order=2")  # alpha is not recomputed per variant


@pytest.mark.parametrize("spec, message", [
    ("holder_s_lo", "not key=value"),
    ("holder_s_lo=", "not key=value"),
    ("holder_s_lo=abc", "holder_s_lo='abc' is not float"),
    ("clean_method=median", "clean_method='median': must be one of 'mad', 'sd'"),
    ("clean_max_sd=-1", "clean_max_sd=-1.0: must be > 0"),
    ("holder_coi=4,holder_coi=4.0", "repeats 'holder_coi=4'"),
])
def test_bad_variants_are_value_errors(spec, message):
    with pytest.raises(ValueError, match=message):
        parse_variants(spec)


def test_variant_config_changes_one_key_only():
    base = {"holder_bin_width": 0.02, "clean_max_sd": 3}
    assert Variant("holder_bin_width=0.04", "holder_bin_width", "0.04").config(base) == {
        "holder_bin_width": 0.04, "clean_max_sd": 3}
    assert Variant(DEFAULT).config(base) == base


# --------------------------------------------------------------------------------------
# per-variant processing
# --------------------------------------------------------------------------------------
CLEANING = CleaningSettings(recorder_hz=300)


def _series(n=900, seed=0):
    rng = np.random.default_rng(seed)
    x = 1.1 + 0.03 * rng.standard_normal(n)
    x[[200, 500]] = 3.5  # two pauses for the outlier rule
    return x


def _run(variant, base, series):
    cleaning, analysis = variant.settings(base)
    cleaning = CleaningSettings(**{**cleaning.as_dict(), "recorder_hz": 300.0})
    items = [({"source": "data", "series": f"r{i}"}, x, None, False)
             for i, x in enumerate(series)]
    items.append(({"source": "model", "series": "m0"}, series[0], None, True))
    return summarise_series(items, cleaning, analysis)


def test_default_variant_reproduces_the_default_summaries_exactly():
    series = [_series(seed=s) for s in range(3)]
    summary, h = _run(Variant(DEFAULT), {}, series)
    for i, x in enumerate(series):
        ref = process(x, CLEANING, AnalysisSettings())
        row = summary[summary.series == f"r{i}"].iloc[0]
        for k in ("h0", "sigma", "n_strides", "n_raw", "hbar", "n_h"):
            assert row[k] == ref.summary[k], k
        np.testing.assert_array_equal(h[h.series == f"r{i}"].h.to_numpy(), ref.result.h)
    ref = process(series[0], CLEANING, AnalysisSettings(), simulated=True)
    assert summary[summary.series == "m0"].h0.iloc[0] == ref.summary["h0"]


def test_bin_width_changes_sigma_but_not_the_kept_strides():
    series = [_series(seed=s) for s in range(3)]
    base = {"holder_bin_width": 0.02}
    s0, h0 = _run(Variant(DEFAULT), base, series)
    s1, h1 = _run(parse_variants("holder_bin_width=0.04")[1], base, series)
    pd.testing.assert_series_equal(s0.n_strides, s1.n_strides)
    pd.testing.assert_series_equal(s0.n_h, s1.n_h)
    np.testing.assert_array_equal(h0.h.to_numpy(), h1.h.to_numpy())  # same exponents
    assert (s0.sigma != s1.sigma).all()


def test_cleaning_variant_changes_the_kept_strides():
    series = [_series(seed=s) for s in range(2)]
    s0, _ = _run(Variant(DEFAULT), {}, series)
    s1, _ = _run(parse_variants("clean_skip_seconds=120")[1], {}, series)
    assert (s1.n_strides < s0.n_strides).all()
    assert (s1.n_raw == s0.n_raw).all()


# --------------------------------------------------------------------------------------
# aggregation
# --------------------------------------------------------------------------------------
VARIANTS = [Variant(DEFAULT), Variant("holder_coi=4", "holder_coi", "4")]


def _hand_made():
    """Two subjects, one condition; model with two seeds."""
    rows = []
    for name, dh, ds in ((DEFAULT, 0.0, 0.0), ("holder_coi=4", 0.06, -0.005)):
        for h0, sigma, n in ((0.10, 0.06, 1000), (0.20, 0.08, 1010)):
            rows.append({"variant": name, "source": "data", "pace": "slow", "walk": "free",
                         "h0": h0 + dh, "sigma": sigma + ds, "n_strides": n})
        for h0 in (0.0, 0.1):
            rows.append({"variant": name, "source": "model", "pace": "slow",
                         "walk": "free", "h0": h0 + 2 * dh, "sigma": 0.06,
                         "n_strides": 2000})
    return pd.DataFrame(rows)


def test_cohort_shifts_arithmetic():
    t = cohort_shifts(_hand_made(), VARIANTS).set_index(["variant", "source", "quantity"])
    d = t.loc[(DEFAULT, "data", "h0")]
    se = np.std([0.10, 0.20], ddof=1) / np.sqrt(2)  # 0.05
    assert d.n == 2 and d.estimate == pytest.approx(0.15) and d.uncertainty == pytest.approx(se)
    assert d["shift"] == 0
    v = t.loc[("holder_coi=4", "data", "h0")]
    assert v.estimate == pytest.approx(0.21) and v["shift"] == pytest.approx(0.06)
    assert v.default_uncertainty == pytest.approx(se) and v.shift_in_u == pytest.approx(1.2)
    s = t.loc[("holder_coi=4", "data", "sigma")]
    assert s["shift"] == pytest.approx(-0.005)
    assert s.shift_in_u == pytest.approx(-0.005 / (np.std([0.06, 0.08], ddof=1) / np.sqrt(2)))
    m = t.loc[("holder_coi=4", "model", "h0")]
    assert m["shift"] == pytest.approx(0.12) and m.setting == "paper"
    assert t.loc[("holder_coi=4", "data", "n_strides")]["shift"] == 0


def _reproduction(shift_sigma, extra=False):
    """A hand-made reproduction table: one data number and one model number."""
    t = pd.DataFrame({"figure": [4, 9], "what": ["data", "model"], "gait": ["slow", "slow"],
                      "quantity": ["sigma", "h0"], "setting": ["data", "paper"],
                      "paper": [0.102, 0.058], "reproduced": [0.09 + shift_sigma, 0.06],
                      "uncertainty": [0.01, 0.02], "uncertainty_kind": ["b", "s"]})
    t["difference"] = t.reproduced - t.paper
    ok = t.difference.abs() <= 2 * t.uncertainty
    t["verdict"] = np.where(ok, "reproduced", "not reproduced")
    if extra:  # a further verdict column, as the reproduction table may grow one
        t["verdict_figure"] = np.where(ok, "figure reproduced", "figure not reproduced")
    return t


@pytest.mark.parametrize("extra", [False, True])
def test_verdict_shifts_flags_flips_in_every_verdict_column(extra):
    reps = {DEFAULT: _reproduction(0.0, extra), "holder_coi=4": _reproduction(-0.02, extra)}
    t = verdict_shifts(reps)
    v = t[(t.variant == "holder_coi=4") & (t.figure == 4)].iloc[0]
    assert v.estimate == pytest.approx(0.07) and v["shift"] == pytest.approx(-0.02)
    assert v.shift_in_u == pytest.approx(-2.0)
    assert (v.default_verdict, v.verdict, v.flipped) == ("reproduced", "not reproduced", True)
    assert (v.source, v.walk, v.statistic) == ("data", "free", "Figure 4")
    m = t[(t.variant == "holder_coi=4") & (t.figure == 9)].iloc[0]
    assert not m.flipped and m.source == "model"
    table = sensitivity_table(VARIANTS, cohort_shifts(_hand_made(), VARIANTS), t)
    assert ("verdict_figure" in table.columns) == extra
    assert ("default_verdict_figure" in table.columns) == extra
    assert list(table.variant.unique()) == [DEFAULT, "holder_coi=4"]
    assert set(table.key.fillna("")) == {"", "holder_coi"}
    md = sensitivity_markdown(table, database="test")
    assert "| `holder_coi=4` | Figure 4 | slow | sigma |" in md
    assert ("cohort h0 by more than one SE in at least one condition: `holder_coi=4`."
            in md)  # 1.2 SE
    assert "cohort sigma by more than one SE in at least one condition: none." in md


def test_sensitivity_table_without_verdicts():
    table = sensitivity_table(VARIANTS, cohort_shifts(_hand_made(), VARIANTS))
    assert "flipped" not in table.columns and (table.statistic == "cohort mean").all()
    md = sensitivity_markdown(table, database="children")
    assert "No paper verdicts" in md


def test_variant_reproduction_on_a_small_design():
    rng = np.random.default_rng(3)
    records, rows, frames = [], [], []
    for subject in ("1", "2", "3"):
        for pace in PACES:
            for walk in WALKS:
                rec = f"{subject}-{pace}-{walk}"
                records.append({"record": rec, "subject": subject, "pace": pace,
                                "metronome": walk == "metronome"})
                rows.append({"source": "data", "series": rec, "pace": pace, "walk": walk,
                             "h0": rng.normal(0.0, 0.05), "sigma": 0.07})
                frames.append(pd.DataFrame({"series": rec,
                                            "h": rng.normal(0.0, 0.07, 400)}))
    for pace in PACES:
        for walk in WALKS:
            for seed in (1, 2):
                rows.append({"source": "model", "series": f"m-{pace}-{walk}-{seed}",
                             "pace": pace, "walk": walk, "h0": rng.normal(-0.1, 0.02),
                             "sigma": 0.06 + 0.001 * seed})
    records = pd.DataFrame(records)
    default = pd.DataFrame({"record": records.record, "h0_fgn_sd": 0.05,
                            "sigma_fgn_sd": 0.01})
    rep = variant_reproduction(pd.DataFrame(rows), pd.concat(frames), records, default, "2",
                               bin_width=0.02, n_boot=4, rng=np.random.default_rng(0), k=2,
                               alpha=0.05)
    assert set(rep.figure) == {3, 4, 5, 9, 10}
    assert set(rep.setting) == {"data", "all subjects", "paper"}
    # Figures 3, 4, 5 (18), 3 and 5 over all subjects (12), 9 and 10 at paper settings (12)
    assert len(rep) == 18 + 12 + 12
    assert "joint_verdict" in rep.columns
    with pytest.raises(ValueError, match="no summary for records"):
        variant_reproduction(pd.DataFrame(rows[1:]), pd.concat(frames), records, default,
                             "2", bin_width=0.02, n_boot=4, rng=np.random.default_rng(0),
                             k=2, alpha=0.05)
