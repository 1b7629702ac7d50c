"""Calibration of the shared fit (gamma, r0n, B, C common, A per condition) on cohorts of
known truth, through the pipeline's own path (docs/method.md §4.4).

Each of K cohorts has the paper's six conditions (10 subjects each, lengths 2500-3500
strides, the paper's paces and A, gamma 0.02, r0n 25, B 50, C 25: the demo's truth), its
own seeds, simulated and processed as the design's series are. Each goes through the
engine as the pipeline runs it: every condition's refinement design and fit, the shared
fit on those emulators (round 0), the shared refinement around that posterior and the
shared fit on its emulators (round 1, the reported one), each with the shared fit's
sampler (``fit_shared_walkers``, ``_steps``, ``_burn``). Per cohort and parameter
(gamma, r0n/C, B, the six A): the median, the 95 % interval, whether it holds the truth
and the z-score (log median - log truth) / (log interval width / 3.92) (B on its own
scale); per cohort and condition, the reported fit's predictive p simulated as the
pipeline's fit_shared runs it (fit_predictive_draws joint draws).

The verdict rule (written in docs/method.md §4.4 before the run): pooled over the nine
parameters, the Wilson 95 % interval of the coverage overlaps [0.93, 0.97], and for
gamma and r0n/C the SD of the z-scores has a 95 % chi-square interval that contains 1;
and the simulated predictive check rejects its own model at most at its level: the
Wilson 95 % interval of the share of the cohorts' condition p-values below 0.05 reaches
down to 0.05 or below.

Writes results/model/shared_calibration.tsv (one row per cohort, round and parameter,
stamped with the settings hash and commit), results/model/shared_predictive.tsv (one row
per cohort and condition, stamped alike) and results/model/shared_calibration.md. Run:
``make calibrate-shared`` (about 3-5 minutes a cohort on 2 cores, 92 min in all at a6adcf8).

``--f0n-truth HZ`` runs the variant the fit does not assume, f0n elsewhere: the cohorts'
r0 per pace follow the law around f0n = HZ while the fit assumes the paper's 1/1.1 Hz, so
no (r0n, B) of the fit reproduces them. Only the six A and gamma have a truth there; the
rule (method.md §4.4) is that the six A's coverage is at least 0.85; the predictive
check's share of p < 0.05 is reported (its power), not judged. Its files are
``shared_calibration_f0n.{tsv,md}`` and ``shared_predictive_f0n.tsv``
(``make calibrate-shared-f0n``).
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import time
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats as st

from gaitfractal.estimators.stats import wilson_interval
from gaitfractal.fit._emulator import design_points, simulate_design
from gaitfractal.fit._engine import fit_from_design, local_design
from gaitfractal.fit._posterior import condition_stats
from gaitfractal.fit._predictive import PREDICTIVE_ALPHA
from gaitfractal.fit._shared import (
    CANDIDATE_THIN,
    condition_emulator,
    fit_shared,
    shared_emulators,
    shared_r0,
    shared_refinement,
    shared_simulated_check,
    shared_start,
)
from gaitfractal.io import settings_hash, write_table, write_text
from gaitfractal.model import SCPGParams
from gaitfractal.paper import PACE_F0, PAPER_A
from gaitfractal.settings import (
    AnalysisSettings,
    CleaningSettings,
    EngineSettings,
    FitSettings,
)
from gaitfractal.vocabulary import ENGINE_PARAMS, ENGINE_STATS

SEED = 20031224
BOUNDS_F0 = (0.6, 1.2)
LENGTHS = (2500, 3500)
ENGINE = EngineSettings(seed=SEED, length_min=1000.0, length_max=4000.0,
                        f0_min=BOUNDS_F0[0], f0_max=BOUNDS_F0[1])
#: ... and the shared fit's sampler (the pipeline's defaults).
SHARED = FitSettings().shared_sampler(ENGINE)
#: ... and its refinement design's sizes (the pipeline's defaults).
SHARED_DESIGN = FitSettings().shared_design(ENGINE)
#: ... and its predictive check's draws (the pipeline's default).
DRAWS = FitSettings().predictive_draws
OUT = Path("results/model")
#: The variant's floor on the six A's coverage (the per-condition variants' floor,
#: ``calibration_variant_floor``; method.md §4.4).
VARIANT_FLOOR = 0.85


def _label(pace: str, metronome: bool) -> str:
    return f"{pace}-{'metronome' if metronome else 'free'}"


def _cohort(base: SCPGParams, k: int, simulate, f0n: float | None = None) -> list:
    """The six conditions of cohort ``k`` (its own seeds) as the engine's statistics;
    their r0 from the law around ``f0n`` (default: the model's)."""
    f0n = base.f0n if f0n is None else f0n
    out = []
    for i, ((pace, met), A) in enumerate(PAPER_A.items()):
        f0 = PACE_F0[pace]
        rng = np.random.default_rng([SEED, k, i])
        pts = pd.DataFrame([{"A": A, "gamma": base.gamma,
                             "r0": shared_r0(base.r0n, base.B, f0, f0n), "C": base.C,
                             "n_strides": int(rng.integers(*LENGTHS)), "f0": f0}
                            for _ in range(10)])
        pts["seed"] = rng.integers(2 ** 32, size=10)
        obs = simulate(pts)
        out.append(condition_stats(_label(pace, met), obs[list(ENGINE_STATS)].to_numpy(),
                                   obs.n_strides.to_numpy(), f0))
    return out


def _rows(fit, truth: dict, k: int, rnd: int) -> list[dict]:
    s = fit.summary.set_index("param")
    rows = []
    for p, v in truth.items():
        med, lo, hi = (float(s.loc[p, c]) for c in ("median", "low", "high"))
        if p == "B":
            z = (med - v) / ((hi - lo) / 3.92)
        else:
            z = (np.log(med) - np.log(v)) / ((np.log(hi) - np.log(lo)) / 3.92)
        rows.append({"cohort": k, "round": rnd, "param": p, "truth": v, "median": med,
                     "low": lo, "high": hi, "covered": bool(lo <= v <= hi), "z": z,
                     "rhat": fit.posterior.diagnostics["rhat"]})
    return rows


def _commit() -> str:
    try:
        out = subprocess.run(["git", "describe", "--always", "--dirty", "--abbrev=12"],
                             capture_output=True, text=True, check=True)
        return out.stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def _predictive_lines(pred: pd.DataFrame) -> tuple[list[str], bool]:
    """The simulated check's share of p below PREDICTIVE_ALPHA over the cohorts'
    conditions (and over cohorts, any condition), and whether it meets the rule."""
    low = pred["predictive_p"] < PREDICTIVE_ALPHA
    n, c = len(pred), int(low.sum())
    lo, hi = wilson_interval(c, n)
    any_low = low.groupby(pred["cohort"]).any()
    a_lo, a_hi = wilson_interval(int(any_low.sum()), len(any_low))
    simulated = int((pred["predictive"] == "simulated").sum())
    return ([f"Simulated predictive check of the reported fit ({simulated} of {n} p-values "
             f"simulated): p < {PREDICTIVE_ALPHA:g} in {c}/{n} conditions = {c / n:.2f} "
             f"[{lo:.2f}, {hi:.2f}] (the six of a cohort share its draws, so the interval is "
             f"too narrow); cohorts where the headline would say that the model does not fit "
             f"some condition: {int(any_low.sum())}/{len(any_low)} = {any_low.mean():.2f} "
             f"[{a_lo:.2f}, {a_hi:.2f}]."], lo <= PREDICTIVE_ALPHA)


def _summary(rows: pd.DataFrame, K: int, stamp: str, commit: str, seconds: float,
             pred: pd.DataFrame | None = None) -> str:
    lines = [f"Shared-fit calibration: {K} cohorts of the paper's six conditions (10 subjects "
             "each) at the demo's truth (gamma 0.02, r0n 25, B 50, C 25, the paper's A), "
             f"through the pipeline's path; settings hash {stamp}, commit {commit}; "
             f"{seconds / 60:.0f} min on 2 cores.", ""]
    lines += ["| round | parameter | coverage of the 95 % interval [Wilson] | mean z | SD of z "
              "[95 %] |", "|---|---|---|---|---|"]
    verdicts = []
    for rnd, g in rows.groupby("round"):
        name = {0: "first (conditions' emulators)", 1: "reported (refined)"}[rnd]
        groups = [(p, g[g.param == p]) for p in ("gamma", "r0n/C", "B")]
        groups.append(("six A", g[g.param.str.startswith("A[")]))
        groups.append(("all nine", g))
        for p, d in groups:
            n, c = len(d), int(d.covered.sum())
            lo, hi = wilson_interval(c, n)
            sd = float(d.z.std(ddof=1))
            df = n - 1
            sd_lo = sd * np.sqrt(df / st.chi2.ppf(0.975, df))
            sd_hi = sd * np.sqrt(df / st.chi2.ppf(0.025, df))
            lines.append(f"| {name} | {p} | {c}/{n} = {c / n:.2f} [{lo:.2f}, {hi:.2f}] | "
                         f"{d.z.mean():+.2f} | {sd:.2f} [{sd_lo:.2f}, {sd_hi:.2f}] |")
            if rnd == 1 and p == "all nine":
                verdicts.append(hi >= 0.93 and lo <= 0.97)
            if rnd == 1 and p in ("gamma", "r0n/C"):
                verdicts.append(sd_lo <= 1.0 <= sd_hi)
    ok = all(verdicts)
    # how often one cohort has all nine intervals holding: the demo's own check is one
    # such cohort (not a verdict; the rule above is)
    final = rows[rows["round"] == 1]
    every = final.groupby("cohort")["covered"].all()
    e_lo, e_hi = wilson_interval(int(every.sum()), len(every))
    lines += ["", f"Cohorts with all nine intervals holding their truths (reported round): "
              f"{int(every.sum())}/{len(every)} = {every.mean():.2f} [{e_lo:.2f}, {e_hi:.2f}]."]
    rule = ("the pooled coverage's Wilson interval must overlap [0.93, 0.97] and the SD of z "
            "for gamma and r0n/C must have a 95 % interval containing 1")
    if pred is not None:
        text, level_ok = _predictive_lines(pred)
        lines += ["", *text]
        ok = ok and level_ok
        rule += (f", and the Wilson interval of the share of p < {PREDICTIVE_ALPHA:g} must "
                 f"reach down to {PREDICTIVE_ALPHA:g}")
    lines += ["", f"Verdict (docs/method.md §4.4): {'met' if ok else 'not met'}: {rule}."]
    return "\n".join(lines) + "\n"


def _variant_summary(rows: pd.DataFrame, K: int, stamp: str, commit: str, seconds: float,
                     pred: pd.DataFrame, f0n_truth: float, f0n_fit: float) -> str:
    """The f0n-elsewhere variant: the coverage of gamma and the six A per round, the six
    A's by condition, the rule on the reported six A's, the predictive check's share."""
    lines = [f"Shared-fit calibration, variant f0n elsewhere: {K} cohorts of the paper's six "
             f"conditions (10 subjects each) whose r0 per pace follows the law around f0n = "
             f"{f0n_truth:.4g} Hz, fitted assuming f0n = {f0n_fit:.4g} Hz (gamma 0.02, "
             "r0n 25, B 50, C 25, the paper's A); r0n, B and C have no truth in the fit's "
             f"terms; settings hash {stamp}, commit {commit}; {seconds / 60:.0f} min on 2 "
             "cores.", ""]
    lines += ["| round | parameter | coverage of the 95 % interval [Wilson] | mean z |",
              "|---|---|---|---|"]
    ok = False
    for rnd, g in rows.groupby("round"):
        name = {0: "first (conditions' emulators)", 1: "reported (refined)"}[rnd]
        for p, d in (("gamma", g[g.param == "gamma"]), ("six A", g[g.param.str.startswith("A[")])):
            n, c = len(d), int(d.covered.sum())
            lo, hi = wilson_interval(c, n)
            lines.append(f"| {name} | {p} | {c}/{n} = {c / n:.2f} [{lo:.2f}, {hi:.2f}] | "
                         f"{d.z.mean():+.2f} |")
            if rnd == 1 and p == "six A":
                ok = c / n >= VARIANT_FLOOR
    final = rows[(rows["round"] == 1) & rows.param.str.startswith("A[")]
    by = final.groupby("param", sort=False)["covered"].agg(["sum", "count"])
    lines += ["", "Reported round, A by condition: " + ", ".join(
        f"{p[2:-1]} {int(r['sum'])}/{int(r['count'])}" for p, r in by.iterrows()) + "."]
    low = pred["predictive_p"] < PREDICTIVE_ALPHA
    c, n = int(low.sum()), len(pred)
    lo, hi = wilson_interval(c, n)
    lines += ["", f"Simulated predictive check of the reported fit (its power against this "
              f"reading; reported, not judged): p < {PREDICTIVE_ALPHA:g} in {c}/{n} conditions "
              f"= {c / n:.2f} [{lo:.2f}, {hi:.2f}]."]
    lines += ["", f"Verdict (docs/method.md §4.4): {'met' if ok else 'not met'}: the six A's "
              f"coverage must be at least {VARIANT_FLOOR:g}."]
    return "\n".join(lines) + "\n"


def _files(variant: bool) -> tuple[Path, Path, Path]:
    """The rows, the predictive p-values and the summary (of the f0n variant if asked)."""
    tag = "_f0n" if variant else ""
    return (OUT / f"shared_calibration{tag}.tsv", OUT / f"shared_predictive{tag}.tsv",
            OUT / f"shared_calibration{tag}.md")


def _resummarise(f0n_truth: float | None) -> int:
    """Rewrite the summary from the stored tables (one settings hash and commit required);
    the run's duration is read back from the old summary."""
    rows_path, pred_path, md_path = _files(f0n_truth is not None)
    rows = pd.read_csv(rows_path, sep="\t")
    stamps = rows[["settings_hash", "commit"]].drop_duplicates()
    if len(stamps) != 1:
        raise SystemExit(f"error: {rows_path} mixes settings hashes or "
                         f"commits ({stamps.to_dict('records')}); rerun make calibrate-shared.")
    old = md_path.read_text(encoding="utf-8")
    minutes = re.search(r"; (\d+) min on 2 cores", old)
    if minutes is None:
        raise SystemExit(f"error: no run time in {md_path}; rerun make calibrate-shared.")
    stamp = stamps.iloc[0]
    pred = None
    if pred_path.exists():
        pred = pd.read_csv(pred_path, sep="\t")
        other = pred[["settings_hash", "commit"]].drop_duplicates()
        if len(other) != 1 or not (other.iloc[0] == stamp).all():
            raise SystemExit(f"error: {pred_path} is stamped otherwise than {rows_path}; "
                             "rerun make calibrate-shared.")
    args = (rows, rows["cohort"].nunique(), str(stamp["settings_hash"]), str(stamp["commit"]),
            60.0 * int(minutes.group(1)))
    if f0n_truth is None:
        text = _summary(*args, pred)
    else:
        if pred is None:
            raise SystemExit(f"error: {pred_path} is missing; rerun make calibrate-shared-f0n.")
        text = _variant_summary(*args, pred, f0n_truth, SCPGParams().f0n)
    write_text(md_path, text)
    print(text)
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cohorts", type=int, default=20)
    ap.add_argument("--n-jobs", type=int, default=min(2, os.cpu_count() or 1))
    ap.add_argument("--summarise", action="store_true",
                    help="only rewrite the summary from the stored table (its stamp, "
                         "commit and cohorts; the run's minutes from the old summary)")
    ap.add_argument("--f0n-truth", type=float, default=None, metavar="HZ",
                    help="the variant f0n elsewhere: the cohorts' r0 law centred at HZ, "
                         "the fit assuming the model's f0n")
    args = ap.parse_args(argv)
    if args.f0n_truth is not None and not 0.3 <= args.f0n_truth <= 2.0:
        raise SystemExit(f"error: --f0n-truth {args.f0n_truth} is not a pace in Hz "
                         "(0.3-2.0); e.g. --f0n-truth 0.833333 for a 1.2 s normal stride")
    if args.summarise:
        return _resummarise(args.f0n_truth)
    base, analysis, cleaning = SCPGParams(), AnalysisSettings(), CleaningSettings()

    def simulate(points):
        return simulate_design(points, base, analysis=analysis, cleaning=cleaning,
                               n_jobs=args.n_jobs)

    t0 = time.perf_counter()
    table = simulate(design_points(ENGINE.bounds(), ENGINE.design_points, SEED))
    variant = args.f0n_truth is not None
    # under the variant r0n, B and C have no truth in the fit's parameterisation
    truth = {"gamma": base.gamma,
             **({} if variant else {"r0n/C": base.r0n / base.C, "B": base.B}),
             **{f"A[{_label(p, m)}]": A for (p, m), A in PAPER_A.items()}}
    rows: list[dict] = []
    pred_rows: list[dict] = []
    for k in range(args.cohorts):
        conds = _cohort(base, k, simulate, args.f0n_truth)
        ems, medians = [], []
        for i, cond in enumerate(conds):
            local = local_design(cond, table, simulate, ENGINE, key=1000 + 100 * i)
            fit = fit_from_design(cond, table, local, ENGINE, key=1000 + 100 * i)
            s = fit.summary.set_index("param")["median"]
            medians.append({"condition": cond.label, "f0": cond.f0,
                            **{p: s[p] for p in ENGINE_PARAMS}})
            ems.append(condition_emulator(local, table, ENGINE))
        start = shared_start(pd.DataFrame(medians), [c.label for c in conds], f0n=base.f0n,
                             B=base.B, r0_max=ENGINE.r0_max)
        first = fit_shared(conds, ems, SHARED, f0n=base.f0n, start=start, key=10_000)
        refinement = shared_refinement(first, conds, simulate, SHARED_DESIGN, key=20_000)
        refined, regions, _ = shared_emulators(conds, refinement, table, ENGINE)
        final = fit_shared(conds, refined, SHARED, f0n=base.f0n, start=first.start(),
                           key=12_000, regions=regions,
                           candidates=first.posterior.samples[::CANDIDATE_THIN])
        final = shared_simulated_check(final, conds, simulate, n_draws=DRAWS, seed=SEED,
                                       key=13_000)
        rows += _rows(first, truth, k, 0) + _rows(final, truth, k, 1)
        pred_rows += [{"cohort": k, "condition": c.label, "predictive_p": final.predictive_p[
                           c.label], "predictive_p_emulator": final.predictive_p_emulator[
                           c.label], "predictive": final.predictive} for c in conds]
        last = pd.DataFrame(rows[-len(truth):])
        print(f"cohort {k}: " + ", ".join(f"{r.param} {r.median:.3g} [{r.low:.3g}, {r.high:.3g}]"
                                          for r in last.itertuples()
                                          if not r.param.startswith("A[")), flush=True)
    seconds = time.perf_counter() - t0
    # every setting the rows depend on: the engine's box and sizes, the shared sampler and
    # the shared refinement's sizes (method.md §4.4)
    stamp = settings_hash({"engine": repr(ENGINE), "sampler": repr(SHARED),
                           "shared_design": repr(SHARED_DESIGN), "model": repr(base),
                           "analysis": repr(analysis), "cleaning": repr(cleaning),
                           "cohorts": args.cohorts, "seed": SEED, "predictive_draws": DRAWS,
                           **({"f0n_truth": args.f0n_truth} if variant else {})})
    commit = _commit()
    out = pd.DataFrame(rows).assign(settings_hash=stamp, commit=commit)
    OUT.mkdir(parents=True, exist_ok=True)
    pred = pd.DataFrame(pred_rows).assign(settings_hash=stamp, commit=commit)
    rows_path, pred_path, md_path = _files(variant)
    write_table(out, rows_path)
    write_table(pred, pred_path)
    text = (_variant_summary(out, args.cohorts, stamp, commit, seconds, pred, args.f0n_truth,
                             base.f0n) if variant
            else _summary(out, args.cohorts, stamp, commit, seconds, pred))
    write_text(md_path, text)
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
