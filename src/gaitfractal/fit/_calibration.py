"""Calibration of the inference engine's intervals (docs/method.md §4.4).

A calibration cohort is one condition of ``subjects`` subjects whose model parameters
(A, gamma, r0, C) are drawn log-uniformly over the engine's prior box (its prior with
the default ``engine_A_prior``; with A's prior uniform in A the truths stay log-uniform,
which keeps a fair share of cohorts where the statistics hardly depend on A) and whose
pace f0 is drawn uniformly from [``f0_min``, ``f0_max``]; every subject's series has its
own seed and a length drawn from [``length_min``, ``length_max``], and is simulated and
processed as records are (the design's path, :func:`~gaitfractal.fit.simulate_design`).
The cohort is then fitted through the engine exactly as a condition of the data
(:func:`~gaitfractal.fit.fit_condition_engine`) and each parameter's interval is scored
against the truth. Besides the K cohorts of the model the fit assumes, each *variant*
(a model reading the fit does not assume, e.g. ``C_reading=fwhm`` or
``standardize=false``) gets its own cohorts at the fixed truths
:data:`VARIANT_TRUTHS` in turn (a prior draw of gamma and r0 would often make an
unstandardised chain's frequencies negative), simulated with that reading and fitted
with the design of the default one.

Every row carries the settings hash of everything the calibration depends on and the
commit that made it; :func:`check_stamps` refuses rows of several hashes or commits.

Examples
--------
>>> plan = calibration_plan(CalibrationSettings(cohorts=3, variant_cohorts=2,
...                                             variants=("C_reading=fwhm",)),
...                         EngineSettings())
>>> plan[["k", "variant"]].values.tolist()
[[0, 'none'], [1, 'none'], [2, 'none'], [3, 'C_reading=fwhm'], [4, 'C_reading=fwhm']]
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
import pandas as pd

from gaitfractal import rng as seed_streams
from gaitfractal.estimators.stats import wilson_interval
from gaitfractal.fit._emulator import stat_columns
from gaitfractal.fit._engine import CONDITION_KEYS, fit_condition_engine
from gaitfractal.fit._posterior import condition_stats
from gaitfractal.fit._predictive import PREDICTIVE_ALPHA
from gaitfractal.io import settings_hash
from gaitfractal.model import SCPGParams
from gaitfractal.settings import CalibrationSettings, EngineSettings
from gaitfractal.vocabulary import ENGINE_PARAMS

__all__ = ["CALIBRATION_PARAMS", "VARIANT_TRUTHS", "calibrate_cohort", "calibration_plan",
           "calibration_stamp", "calibration_verdict", "check_stamps", "coverage_table",
           "variant_params"]

#: The parameters the verdict scores: what the statistics identify (r0 and C alone are
#: reported but not scored: only their ratio is identified).
CALIBRATION_PARAMS = ("A", "gamma", "r0/C")

#: The fixed truths (A, gamma, r0, C) of the variants' cohorts, in turn: the paper's
#: normal-pace values at both walks, and three others across the prior.
VARIANT_TRUTHS = ((1.0, 0.02, 25.0, 25.0), (4.0, 0.02, 25.0, 25.0), (2.0, 0.04, 60.0, 20.0),
                  (8.0, 0.01, 10.0, 30.0), (0.5, 0.03, 100.0, 50.0))

Simulator = Callable[[pd.DataFrame], pd.DataFrame]


def variant_params(base: SCPGParams, variant: str) -> SCPGParams:
    """``base`` with a variant's reading: "none", or ``field=value`` (a boolean, number or
    word field of :class:`~gaitfractal.model.SCPGParams`).

    Examples
    --------
    >>> variant_params(SCPGParams(), "standardize=false").standardize
    False
    """
    if variant == "none":
        return base
    name, _, text = variant.partition("=")
    if not hasattr(base, name) or not text:
        raise ValueError(f"calibration variant {variant!r}: expected field=value with a "
                         "field of the model (e.g. C_reading=fwhm, standardize=false).")
    current = getattr(base, name)
    value: Any
    if isinstance(current, bool):
        if text.lower() not in ("true", "false"):
            raise ValueError(f"calibration variant {variant!r}: {name} is true or false.")
        value = text.lower() == "true"
    elif isinstance(current, int | float):
        value = type(current)(float(text))
    else:
        value = text
    return dataclasses.replace(base, **{name: value})


def calibration_plan(settings: CalibrationSettings, engine: EngineSettings) -> pd.DataFrame:
    """The calibration's cohorts: k, variant, the true A, gamma, r0, C and f0 (stream
    "calibration" of ``settings.seed``, keyed by k): ``cohorts`` of the assumed model,
    truths drawn log-uniformly over the prior's box, then ``variant_cohorts`` of each variant at
    :data:`VARIANT_TRUTHS` in turn."""
    variants = [("none", -1)] * settings.cohorts + [
        (v, i) for v in settings.variants for i in range(settings.variant_cohorts)]
    b = engine.bounds()
    rows = []
    for k, (variant, i) in enumerate(variants):
        gen = seed_streams.generator(settings.seed, "calibration", k)
        truth = {p: float(np.exp(gen.uniform(np.log(b[p][0]), np.log(b[p][1]))))
                 for p in ENGINE_PARAMS}
        if i >= 0:
            truth = dict(zip(ENGINE_PARAMS, VARIANT_TRUTHS[i % len(VARIANT_TRUTHS)],
                             strict=True))
        rows.append({"k": k, "variant": variant, **truth,
                     "f0": float(gen.uniform(settings.f0_min, settings.f0_max))})
    return pd.DataFrame(rows)


def _cohort_points(row: Mapping[str, Any], settings: CalibrationSettings) -> pd.DataFrame:
    gen = seed_streams.generator(settings.seed, "calibration", int(row["k"]), 1)
    n = settings.subjects
    pts = pd.DataFrame({p: float(row[p]) for p in ENGINE_PARAMS}, index=range(n))
    pts["n_strides"] = gen.integers(settings.length_min, settings.length_max + 1, size=n)
    pts["f0"] = float(row["f0"])
    pts["seed"] = gen.integers(2 ** 32, size=n)
    return pts


def calibrate_cohort(row: Mapping[str, Any], design: pd.DataFrame, simulate: Simulator,
                     settings: CalibrationSettings, engine: EngineSettings, *,
                     simulate_truth: Simulator, ci: float = 0.95,
                     predictive_draws: int = 0) -> list[dict[str, Any]]:
    """One calibration cohort (a row of :func:`calibration_plan`): its subjects simulated
    by ``simulate_truth`` (the variant's model), fitted through the engine (``design``
    and ``simulate``: the assumed model's), scored per parameter (A, gamma, r0, C and
    r0 / C): truth, median, interval, covered, prior_only, with the fit's R-hat and
    predictive p (simulated at ``predictive_draws`` posterior draws by ``simulate``, the
    assumed model; the emulator's p beside it). A cohort whose series do not all give
    finite statistics is one row with ``status`` naming the failure."""
    k, variant = int(row["k"]), str(row["variant"])
    lead = {"k": k, "variant": variant, "f0": float(row["f0"])}
    table = simulate_truth(_cohort_points(row, settings))
    ok = table["ok"].to_numpy(bool)
    if ok.sum() < settings.subjects:
        return [{**lead, "param": "", "status": f"{int((~ok).sum())} series failed"}]
    cond = condition_stats(f"cohort {k}", stat_columns(table), table["n_strides"],
                           float(row["f0"]))
    try:
        fit = fit_condition_engine(cond, design, simulate, engine,
                                   key=CONDITION_KEYS * (k + 1), ci=ci,
                                   predictive_draws=predictive_draws)
    except ValueError as err:
        return [{**lead, "param": "", "status": f"fit failed: {err}"}]
    truth = {p: float(row[p]) for p in ENGINE_PARAMS}
    truth["r0/C"] = truth["r0"] / truth["C"]
    out = []
    for r in fit.summary.itertuples():
        t = truth[r.param]
        out.append({**lead, "param": r.param, "status": "ok", "truth": t,
                    "median": r.median, "low": r.low, "high": r.high,
                    "covered": bool(r.low <= t <= r.high), "prior_only": bool(r.prior_only),
                    "rhat": fit.posterior.diagnostics["rhat"],
                    "predictive_p": fit.predictive_p, "predictive": fit.predictive,
                    "predictive_p_emulator": fit.predictive_p_emulator})
    return out


def calibration_stamp(config: Mapping[str, Any]) -> str:
    """The settings hash of the calibration's rows: every key of ``config`` (flat keys)
    but those that cannot change a row (the run's database, its data and figure keys are
    left in: a safe excess)."""
    return settings_hash(dict(config))


def check_stamps(rows: pd.DataFrame, stamp: str | None = None) -> None:
    """Refuse calibration rows made with several settings hashes (or with another one
    than ``stamp``) or by several commits."""
    hashes = sorted(set(rows["settings_hash"]))
    if len(hashes) > 1 or (stamp is not None and hashes != [stamp]):
        raise ValueError(f"the calibration's chunks were made with other settings (hashes "
                         f"{hashes}{'' if stamp is None else f', these settings {stamp}'}); "
                         "delete results/model/calibration/ and rerun make calibrate.")
    commits = sorted(set(rows["commit"]))
    if len(commits) > 1:
        raise ValueError(f"the calibration's chunks were made by different code (commits "
                         f"{commits}); delete results/model/calibration/ and rerun.")


def coverage_table(rows: pd.DataFrame, *, level: float = 0.95) -> pd.DataFrame:
    """Per variant and parameter: cohorts scored, intervals holding the truth, coverage
    with its Wilson interval (``level``), the share of prior-only posteriors, the median
    R-hat, the share of cohorts whose predictive p is below 0.05 (``misfit``; NaN for
    rows without it), and the cohorts that failed."""
    good = rows[rows["status"] == "ok"]
    out = []
    for (variant, param), g in good.groupby(["variant", "param"], sort=False):
        n, hit = len(g), int(g["covered"].sum())
        lo, hi = wilson_interval(hit, n, level)
        out.append({"variant": variant, "param": param, "n": n, "covered": hit,
                    "coverage": hit / n, "coverage_low": lo, "coverage_high": hi,
                    "prior_only": float(g["prior_only"].mean()),
                    "rhat_median": float(g["rhat"].median()),
                    "misfit": (float(np.mean(g["predictive_p"] < PREDICTIVE_ALPHA))
                               if "predictive_p" in g else np.nan),
                    "failed": int(((rows["variant"] == variant)
                                   & (rows["status"] != "ok")).sum())})
    return pd.DataFrame(out)


def calibration_verdict(table: pd.DataFrame, settings: CalibrationSettings
                        ) -> tuple[bool, list[str]]:
    """The rule of docs/method.md §4.4, written before the run that applies it: for the
    assumed model, each of :data:`CALIBRATION_PARAMS` passes when the Wilson interval of
    its coverage overlaps [``band_min``, ``band_max``] and the coverage is at least
    ``floor``; under each variant, A's coverage is at least ``variant_floor``. Returns
    whether all pass, and one line per check."""
    lines, ok = [], True
    base = table[table["variant"] == "none"].set_index("param")
    for p in CALIBRATION_PARAMS:
        if p not in base.index:
            lines.append(f"{p}: no cohort scored; FAIL")
            ok = False
            continue
        r = base.loc[p]
        overlap = r.coverage_high >= settings.band_min and r.coverage_low <= settings.band_max
        good = overlap and r.coverage >= settings.floor
        ok &= bool(good)
        lines.append(f"{p}: {int(r.covered)} of {int(r.n)} ({r.coverage:.2f}, Wilson "
                     f"[{r.coverage_low:.2f}, {r.coverage_high:.2f}]); "
                     f"{'pass' if good else 'FAIL'}")
    for variant, g in table[table["variant"] != "none"].groupby("variant", sort=False):
        r = g.set_index("param").loc["A"]
        good = r.coverage >= settings.variant_floor
        ok &= bool(good)
        misfit = (f"; predictive p < {PREDICTIVE_ALPHA} in {int(round(r.misfit * r.n))}"
                  if np.isfinite(r.get("misfit", np.nan)) else "")
        lines.append(f"A under {variant}: {int(r.covered)} of {int(r.n)} ({r.coverage:.2f}, "
                     f"Wilson [{r.coverage_low:.2f}, {r.coverage_high:.2f}]{misfit}); "
                     f"{'pass' if good else 'FAIL'}")
    if "misfit" in base.columns and "A" in base.index:
        # the predictive check's level under the assumed model (A's row: one per cohort)
        r = base.loc["A"]
        if np.isfinite(r.misfit):
            hits = int(round(r.misfit * r.n))
            lo, hi = wilson_interval(hits, int(r.n), 0.95)
            good = lo <= PREDICTIVE_ALPHA
            ok &= bool(good)
            lines.append(f"predictive check: p < {PREDICTIVE_ALPHA} in {hits} of {int(r.n)} "
                         f"cohorts ({r.misfit:.2f}, Wilson [{lo:.2f}, {hi:.2f}]); "
                         f"{'pass' if good else 'FAIL'}")
    return ok, lines
