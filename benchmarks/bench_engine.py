"""The inference engine on cohorts of known truth (gaitfractal.fit._engine): cost and
recovery, with the grid fit's time on the same data beside it.

1. A global design over (A, gamma, r0, C, length, f0): its simulation cost per point.
2. For each truth below, a 10-subject cohort simulated at it (the subjects' lengths
   2500-3500 strides, the normal pace), processed as records are, then fitted through the
   engine: its refinement design (global emulator -> posterior -> design points drawn
   around it, held-out replicates at posterior draws; the pipeline's cached job), then
   the fit from the designs (local emulator, its error, posterior), then its predictive
   check simulated at posterior draws as the pipeline's fit runs it (fit_predictive_draws
   replicated cohorts): seconds of each, the local emulator's error in SDs of one series,
   whether each 95 % interval holds the truth.
3. The 1-D grid fit of A alone (gamma, r0, C at their truths) on the first cohort, timed
   in the same run.
4. The shared fit of the paper's six conditions (gamma, r0n, B, C common, A per
   condition) through the pipeline's path (first fit, shared refinement, reported fit),
   timed beside the grid fit of A per condition on the same cohort (its calibration:
   ``make calibrate-shared``).

Writes results/bench/bench_engine.md. Run: ``.venv/bin/python benchmarks/bench_engine.py
[--points 1024] [--n-jobs 2]`` (about 5 minutes on 2 cores).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import time

import numpy as np
import pandas as pd
from _summary import write_summary

from gaitfractal.fit import fit_cohort, fit_condition, simulated_checks, simulation_table
from gaitfractal.fit._emulator import design_points, simulate_design
from gaitfractal.fit._engine import fit_from_design, local_design
from gaitfractal.fit._posterior import condition_stats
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
from gaitfractal.model import SCPGParams
from gaitfractal.paper import PACE_F0, PAPER_A
from gaitfractal.settings import (
    AnalysisSettings,
    CleaningSettings,
    EngineSettings,
    FitSettings,
)
from gaitfractal.vocabulary import ENGINE_PARAMS, ENGINE_STATS

BOUNDS = {"A": (0.25, 32.0), "gamma": (0.003, 0.1), "r0": (2.0, 400.0), "C": (5.0, 100.0),
          "n_strides": (1000.0, 4000.0), "f0": (0.6, 1.2)}
TRUTHS = [
    {"A": 1.0, "gamma": 0.02, "r0": 25.0, "C": 25.0},
    {"A": 4.0, "gamma": 0.02, "r0": 25.0, "C": 25.0},
    {"A": 2.0, "gamma": 0.04, "r0": 60.0, "C": 20.0},
]
SEED = 20031217
#: The engine's defaults, its design over BOUNDS' lengths and paces.
ENGINE = EngineSettings(seed=SEED, length_min=BOUNDS["n_strides"][0],
                        length_max=BOUNDS["n_strides"][1], f0_min=BOUNDS["f0"][0],
                        f0_max=BOUNDS["f0"][1])
#: ... and the shared fit's sampler (the pipeline's defaults).
SHARED = FitSettings().shared_sampler(ENGINE)
#: ... and the predictive checks' draws (the pipeline's default).
DRAWS = FitSettings().predictive_draws
#: ... and its refinement design's sizes (the pipeline's defaults).
SHARED_DESIGN = FitSettings().shared_design(ENGINE)


def _cohort(truth: dict, k: int, simulate, f0: float = PACE_F0["normal"]) -> pd.DataFrame:
    rng = np.random.default_rng([SEED, k])
    pts = pd.DataFrame([{**truth, "n_strides": int(rng.integers(2500, 3500)), "f0": f0}
                        for _ in range(10)])
    pts["seed"] = rng.integers(2 ** 32, size=10)
    return simulate(pts)


def _last(check: pd.DataFrame) -> pd.DataFrame:
    return check[check["round"] == check["round"].max()]


def _shared_cohorts(table, simulate, base, rep: int):
    """The paper's six conditions, 10 subjects each at the model's defaults with the
    paper's A (replicate ``rep``: its own seeds), each through the engine: conditions,
    emulators, per-condition medians, the observed table, the refinement time."""
    f0n = base.f0n
    conds, ems, rows, observed, t_local = [], [], [], [], 0.0
    for i, ((pace, met), A) in enumerate(PAPER_A.items()):
        f0 = PACE_F0[pace]
        r0 = shared_r0(base.r0n, base.B, f0, f0n)
        truth = {"A": A, "gamma": base.gamma, "r0": r0, "C": base.C}
        obs = _cohort(truth, 100 + i + 1000 * rep, simulate, f0=f0)
        label = f"{pace}-{'metronome' if met else 'free'}"
        cond = condition_stats(label, obs[list(ENGINE_STATS)].to_numpy(),
                               obs.n_strides.to_numpy(), f0)
        t0 = time.perf_counter()
        local = local_design(cond, table, simulate, ENGINE, key=1000 + 100 * i)
        t_local += time.perf_counter() - t0
        fit = fit_from_design(cond, table, local, ENGINE, key=1000 + 100 * i)
        s = fit.summary.set_index("param")["median"]
        rows.append({"condition": label, "f0": f0, **{p: s[p] for p in ENGINE_PARAMS}})
        conds.append(cond)
        ems.append(condition_emulator(local, table, ENGINE))
        observed.append(obs.assign(pace=pace, metronome=met, subject=[str(j) for j in range(10)],
                                   sigma=np.exp(obs.log_sigma), cv=np.exp(obs.log_cv),
                                   mean_s=1.0 / f0))
    return conds, ems, pd.DataFrame(rows), pd.concat(observed, ignore_index=True), t_local


def _shared(table, simulate, analysis, cleaning, base, n_jobs) -> str:
    """4. The shared fit of the paper's six conditions (10 subjects each, the model's
    defaults with the paper's A) through the pipeline's path, timed beside the grid fit of
    A per condition on the same cohort: the first shared fit on the conditions'
    emulators, the shared refinement design, the reported fit on its emulators. (Its
    calibration on 20 such cohorts is ``make calibrate-shared``.)"""
    f0n = base.f0n
    conds, ems, rows, obs, t_local = _shared_cohorts(table, simulate, base, 0)
    start = shared_start(rows, [c.label for c in conds], f0n=f0n, B=base.B,
                         r0_max=ENGINE.r0_max)
    t0 = time.perf_counter()
    first = fit_shared(conds, ems, SHARED, f0n=f0n, start=start, key=5000)
    t_first = time.perf_counter() - t0
    t0 = time.perf_counter()
    refinement = shared_refinement(first, conds, simulate, SHARED_DESIGN, key=20_000)
    t_refine = time.perf_counter() - t0
    refined, regions, check = shared_emulators(conds, refinement, table, ENGINE, before=ems)
    t0 = time.perf_counter()
    fit = fit_shared(conds, refined, SHARED, f0n=f0n, start=first.start(), key=5001,
                     regions=regions, candidates=first.posterior.samples[::CANDIDATE_THIN])
    t_final = time.perf_counter() - t0
    t0 = time.perf_counter()
    fit = shared_simulated_check(fit, conds, simulate, n_draws=DRAWS,
                                 seed=SEED, key=13_000)
    t_check = time.perf_counter() - t0
    p_min = min(fit.predictive_p.values())
    s = fit.summary.set_index("param")
    worst = check.groupby("round")["error_sd"].max()
    print(f"4. shared fit of 6 conditions: first {t_first:.1f} s, shared refinement "
          f"{t_refine:.0f} s, reported fit {t_final:.1f} s, its simulated predictive check "
          f"{t_check:.0f} s (smallest p {p_min:.2f}) (per-condition refinement designs "
          f"{t_local:.0f} s); R-hat {fit.posterior.diagnostics['rhat']:.3f}", flush=True)
    print(s.round(4).to_string())
    t0 = time.perf_counter()
    fit_cohort(obs, seeds=range(20), A_grid=np.geomspace(0.25, 32, 15), n_boot=200,
               subjects=False, analysis=analysis, cleaning=cleaning, n_jobs=n_jobs,
               rng=np.random.default_rng(SEED))
    t_grid = time.perf_counter() - t0
    return (f"shared fit (gamma, r0n, B, C common, A per condition) of the paper's six "
            f"conditions, 10 subjects each at the model's defaults: the first fit "
            f"{t_first:.1f} s and the reported one {t_final:.1f} s once the designs exist "
            f"(target 2 min), its predictive check simulated at "
            f"{DRAWS} joint draws {t_check:.0f} s (smallest of the "
            f"six p-values {p_min:.2f}), the shared refinement design {t_refine:.0f} s and "
            f"the six "
            f"conditions' own {t_local:.0f} s; "
            + "; ".join(f"{p} {s.loc[p, 'median']:.3g} [{s.loc[p, 'low']:.3g}, "
                        f"{s.loc[p, 'high']:.3g}]" for p in ("gamma", "r0n/C", "B"))
            + f"; R-hat {fit.posterior.diagnostics['rhat']:.2f}; the emulators' largest "
            f"error at the shared posterior {worst[1]:.2f} SD of one series (the "
            f"conditions' own: {worst[0]:.2f}); the grid fit of A per condition (gamma, "
            f"r0n, C fixed at their truths) {t_grid:.1f} s in the same run")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n-jobs", type=int, default=min(2, os.cpu_count() or 1))
    ap.add_argument("--points", type=int, default=EngineSettings().design_points)
    args = ap.parse_args(argv)
    base, analysis, cleaning = SCPGParams(), AnalysisSettings(), CleaningSettings()

    def simulate(points):
        return simulate_design(points, base, analysis=analysis, cleaning=cleaning,
                               n_jobs=args.n_jobs)

    simulate(design_points(BOUNDS, 2, 0))  # numba cache
    t0 = time.perf_counter()
    table = simulate(design_points(ENGINE.bounds(), args.points, SEED))
    t_design = time.perf_counter() - t0
    print(f"1. global design: {args.points} points in {t_design:.0f} s "
          f"({t_design / args.points * 1e3:.0f} ms a point, {args.n_jobs} worker(s)); "
          f"{int((~table.ok).sum())} failed or degenerate")
    items = [f"global design: {args.points} points in {t_design:.0f} s "
             f"({t_design / args.points * 1e3:.0f} ms a point with {args.n_jobs} worker(s)); "
             f"{int((~table.ok).sum())} points failed or degenerate"]
    hits, times, local_times, errors, check_times = [], [], [], [], []
    for k, truth in enumerate(TRUTHS):
        obs = _cohort(truth, k, simulate)
        cond = condition_stats(f"truth {k}", obs[list(ENGINE_STATS)].to_numpy(),
                               obs.n_strides.to_numpy(), PACE_F0["normal"])
        t0 = time.perf_counter()
        local = local_design(cond, table, simulate, ENGINE, key=10 * k)
        t_local = time.perf_counter() - t0
        t0 = time.perf_counter()
        fit = fit_from_design(cond, table, local, ENGINE, key=10 * k)
        dt = time.perf_counter() - t0
        times.append(dt)
        local_times.append(t_local)
        t0 = time.perf_counter()
        fit = simulated_checks([(fit, cond, 10 * k)], simulate, n_draws=DRAWS, seed=SEED)[0]
        t_check = time.perf_counter() - t0
        check_times.append(t_check)
        s = fit.summary.set_index("param")
        truth_all = {**truth, "r0/C": truth["r0"] / truth["C"]}
        inside = {p: bool(s.loc[p, "low"] <= v <= s.loc[p, "high"]) for p, v in truth_all.items()}
        hits.extend(inside.values())
        d = fit.posterior.diagnostics
        err = _last(fit.emulator_check).error_sd.max()
        errors.append(err)
        print(f"2.{k} truth {truth}: refinement design {t_local:.1f} s ({len(local)} "
              f"series), fit {dt:.1f} s, predictive check {t_check:.1f} s, predictive p "
              f"({fit.predictive}) {fit.predictive_p:.2f}, R-hat "
              f"{d['rhat']:.3f}, ESS {d['ess']:.0f}")
        print(s.round(4).to_string())
        print("   local emulator error (SD of one series):",
              "; ".join(f"{r.stat} {r.error_sd:.2f}" for _, r in fit.emulator_check.iterrows()))
        items.append(
            f"truth A={truth['A']:g}, gamma={truth['gamma']:g}, r0={truth['r0']:g}, "
            f"C={truth['C']:g}: refinement design {t_local:.1f} s ({len(local)} series), "
            f"then the fit {dt:.1f} s; "
            + "; ".join(f"{p} {s.loc[p, 'median']:.3g} [{s.loc[p, 'low']:.3g}, "
                        f"{s.loc[p, 'high']:.3g}]{'' if inside[p] else ' (misses)'}"
                        f"{' prior-only' if s.loc[p, 'prior_only'] else ''}"
                        for p in [*ENGINE_PARAMS, "r0/C"])
            + f"; emulator error at the posterior {err:.2f} SD at most; "
            f"predictive p ({fit.predictive}) {fit.predictive_p:.2f}")
    # 3. the grid fit of A alone on the first cohort, same run
    truth = TRUTHS[0]
    obs = _cohort(truth, 0, simulate).rename(columns={"log_sigma": "sigma", "log_cv": "cv"})
    obs["sigma"], obs["cv"] = np.exp(obs["sigma"]), np.exp(obs["cv"])
    p = dataclasses.replace(base, gamma=truth["gamma"], r0n=truth["r0"], C=truth["C"],
                            f0=PACE_F0["normal"], f0n=PACE_F0["normal"])
    t0 = time.perf_counter()
    grid = simulation_table(p, np.geomspace(0.25, 32, 15), obs.n_strides.tolist() * 2,
                            range(20), analysis=analysis, cleaning=cleaning,
                            n_jobs=args.n_jobs)
    res = fit_condition(obs.assign(subject=[str(i) for i in range(10)]), grid,
                        stats=("h0", "sigma", "cv", "alpha"), n_boot=200,
                        rng=np.random.default_rng(SEED))
    t_grid = time.perf_counter() - t0
    print(f"3. grid fit of A alone (15 A x 20 seeds): {t_grid:.1f} s, A = {res.A:.3g} "
          f"[{res.A_low:.3g}, {res.A_high:.3g}]")
    items.append(f"seconds per engine fit of 4 parameters once the designs exist: "
                 f"{', '.join(f'{t:.1f}' for t in times)} (target 10 s), and its predictive "
                 f"check simulated at {DRAWS} posterior draws ({DRAWS} x 10 series) "
                 f"{', '.join(f'{t:.1f}' for t in check_times)} s; its refinement "
                 f"design {', '.join(f'{t:.0f}' for t in local_times)} s (simulated once, "
                 f"cached as a job); the 1-D grid fit of A alone on the first cohort (15 A x "
                 f"20 seeds, 200 bootstraps) {t_grid:.1f} s in the same run")
    items.append(f"95 % intervals holding the truth: {sum(hits)} of {len(hits)}; the local "
                 f"emulator's largest error per fit {', '.join(f'{e:.2f}' for e in errors)} "
                 "SD of one series (aim 0.2)")
    items.append(_shared(table, simulate, analysis, cleaning, base, args.n_jobs))
    path = write_summary("bench_engine", "Inference engine (emulated synthetic likelihood)",
                         f"{args.n_jobs} worker process(es), {args.points} global points",
                         items)
    print(f"summary: {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
