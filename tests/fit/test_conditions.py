"""Conditions defined by any grouping (``by``), the grid fit of A by group (the
cross-check), and the ``fit_params`` key of the engine's fitted parameters."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import yaml
from numpy.testing import assert_allclose

from gaitfractal import rng as streams
from gaitfractal.estimators import process
from gaitfractal.fit import (
    cohort_tables,
    default_A_grid,
    fit_cohort,
    fit_data,
    metronome_effect,
    split_conditions,
)
from gaitfractal.fit._per_condition import _inflated
from gaitfractal.model import SCPGParams, simulate
from gaitfractal.settings import AnalysisSettings, CleaningSettings, FitSettings, check_config
from gaitfractal.vocabulary import ENGINE_PARAMS, FIT_PARAM_SETS

from conftest import REPO

RECORDER = CleaningSettings(recorder_hz=300.0)


def test_fit_params_name_the_engines_free_parameters():
    assert FitSettings().free == ENGINE_PARAMS  # "" = all four
    assert FitSettings.from_config({"fit_params": "A,gamma"}).free == ("A", "gamma")
    assert FitSettings(params="A,r0,C").free == ("A", "r0", "C")
    assert "A" in FIT_PARAM_SETS and all(s.startswith("A") for s in FIT_PARAM_SETS)
    for bad in ("gamma", "gamma,A", "A,C,r0", "A,r0n", ",", "a"):
        with pytest.raises(ValueError, match=r"fit_params=.*must be one of '', 'A', 'A,gamma'"):
            FitSettings.from_config({"fit_params": bad})


def test_the_shipped_config_checks_fit_params_in_one_line():
    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    schema = yaml.safe_load((REPO / "workflow" / "schemas" / "config.schema.yaml").read_text())
    assert FitSettings.from_config(config).free == ENGINE_PARAMS
    bad = check_config({**config, "fit_params": "r0n,A"}, schema)
    assert len(bad) == 1 and bad[0].startswith("config key fit_params='r0n,A': must be one "
                                               "of ['', 'A', 'A,gamma'")


def group_observed(groups, n_subjects: int, n_strides: int, seed: int,
                   jitter_f0: float = 0.03) -> pd.DataFrame:
    """Subjects of named groups with known (A, r0n), each from its own seed, walking at
    their own pace (f0n = f0, so r0 = r0n), processed as 300 Hz records are."""
    rng = np.random.default_rng(seed)
    rows = []
    for name, (A, r0n) in groups.items():
        for i in range(n_subjects):
            f0 = 1.0 * (1 + jitter_f0 * rng.standard_normal())
            x = simulate(SCPGParams(f0=f0, f0n=f0, A=A, r0n=r0n), n_strides,
                         int(rng.integers(2**31)))
            s = process(x, RECORDER, AnalysisSettings(), simulated=True).summary
            rows.append({"subject": f"{name}{i:02d}", "condition": name,
                         **{k: s[k] for k in ("n_strides", "n_raw", "mean_s", "h0", "sigma",
                                              "cv", "alpha")}})
    return pd.DataFrame(rows)


def test_conditions_by_any_grouping():
    obs = group_observed({"PD": (2.0, 10.0), "age 3.0-6.1 y": (6.0, 60.0)}, 3, 300, 1)
    obs = obs.iloc[[3, 0, 1, 2, 4, 5]]  # "age ..." appears first
    conds = split_conditions(obs, ("h0",), SCPGParams(), 4, by=("condition",))
    assert [c.label for c in conds] == ["age 3.0-6.1 y", "PD"]
    assert [c.key for c in conds] == [("age 3.0-6.1 y",), ("PD",)]
    assert all(c.params.f0n == c.f0 and c.pace is None for c in conds)
    assert conds[1].f0 == pytest.approx(1 / obs[obs.condition == "PD"].mean_s.mean())
    # the paper's design keeps its order and the data's f0n rule
    two = obs.assign(pace=["slow", "fast"] * 3, metronome=False)
    paced = split_conditions(two, ("h0",), SCPGParams(), 4, by=["pace", "metronome"])
    assert [c.label for c in paced] == ["slow-free", "fast-free"]
    assert all(c.params.f0n == SCPGParams().f0n for c in paced)
    multi = split_conditions(two, ("h0",), SCPGParams(), 4, by=("condition", "pace"))
    assert multi[0].label == "age 3.0-6.1 y, slow" and multi[0].params.f0n != multi[0].f0
    with pytest.raises(ValueError, match=r"observed lacks columns \['pace', 'metronome'\]"):
        split_conditions(obs, ("h0",), SCPGParams(), 4)
    with pytest.raises(ValueError, match="by must not contain 'subject'"):
        split_conditions(obs, ("h0",), SCPGParams(), 4, by=("subject",))
    with pytest.raises(ValueError, match="missing values in the grouping columns"):
        split_conditions(obs.assign(condition=None), ("h0",), SCPGParams(), 4,
                         by=("condition",))


def test_fit_cohort_and_fit_data_by_group():
    obs = group_observed({"young": (2.0, 10.0), "old": (6.0, 60.0)}, 3, 300, 2)
    kw = {"seeds": [0, 1], "A_grid": [1.0, 4.0, 16.0], "refine": 0, "n_boot": 10,
          "cleaning": RECORDER, "by": ("condition",), "rng": np.random.default_rng(0)}
    res = fit_cohort(obs.assign(group=obs.condition).drop(columns="condition"),
                     **{**kw, "by": ("group",)})
    assert list(res.conditions.columns[:4]) == ["condition", "group", "f0", "A"]
    assert list(res.conditions.condition) == ["young", "old"] and "paper_A" not in res.conditions
    assert list(res.fits) == [("young",), ("old",)]
    assert list(res.subjects.columns[:3]) == ["condition", "group", "subject"]
    assert set(res.table.group) == {"young", "old"}
    conditions, subjects = cohort_tables(res)
    assert list(conditions.columns[:2]) == ["condition", "group"]  # no second label
    wide = _inflated(res, 2.0)
    assert_allclose(np.log(wide.conditions.A_high / wide.conditions.A_low),
                    2 * np.log(res.conditions.A_high / res.conditions.A_low))
    assert wide.fits[("old",)].A_high == wide.conditions.A_high.iloc[1]
    with pytest.raises(ValueError, match="subjects lacks columns"):
        metronome_effect(res.subjects)
    # fit_data with a grouping: the same fit as fit_cohort from the settings' streams
    settings = FitSettings(n_seeds=2, A_min=1.0, A_max=16.0, A_per_octave=1, refine=0,
                           n_boot=10, subjects=False, ci_inflation=1.5)
    by_data = fit_data(obs, settings, cleaning=RECORDER, by=("condition",))
    direct = fit_cohort(obs, seeds=streams.seeds(7, "fit", 2), A_grid=default_A_grid(1, 16, 1),
                        refine=0, n_boot=10, subjects=False, cleaning=RECORDER,
                        by=("condition",), rng=streams.generator(7, "fit"))
    pd.testing.assert_frame_equal(by_data.conditions, _inflated(direct, 1.5).conditions)
    assert list(by_data.conditions.condition) == ["young", "old"]
    truth = obs.assign(A=2.0, A_condition=2.0, f0=1.0, r0n=10.0)
    c, _ = cohort_tables(by_data, truth)
    assert {"A_true", "f0_true"} <= set(c.columns) and "r0n_true" not in c.columns


