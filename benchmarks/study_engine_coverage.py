"""A first look at the engine's interval coverage: cohorts whose truth is drawn from the
prior, each fitted through the engine (docs/method.md §4.3).

Not the calibration the pipeline will run (``make calibrate`` still scores the grid fit):
a small study to see where the engine stands. Each cohort: (A, gamma, r0, C) drawn
log-uniformly from the engine's prior (``EngineSettings``), 10 subjects of 2500-3500
strides at the normal pace, simulated and processed as records are, then fitted with
the engine's settings (the refinement rounds and steps can be lowered for speed). Prints
and writes (results/bench/study_engine_coverage.md) the fraction of 95 % intervals that
hold the truth per parameter, with Wilson intervals.

Run: ``.venv/bin/python benchmarks/study_engine_coverage.py [--cohorts 20] [--rounds 1]``
(about 15 s a cohort on 2 cores).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import time

import numpy as np
import pandas as pd
from _summary import write_summary

from gaitfractal import rng as streams
from gaitfractal.fit import design_points, simulate_design, wilson_interval
from gaitfractal.fit._engine import fit_condition_engine
from gaitfractal.fit._posterior import condition_stats
from gaitfractal.model import SCPGParams
from gaitfractal.paper import PACE_F0
from gaitfractal.settings import AnalysisSettings, CleaningSettings, EngineSettings
from gaitfractal.vocabulary import ENGINE_PARAMS, ENGINE_STATS

SEED = 20031218


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cohorts", type=int, default=20)
    ap.add_argument("--rounds", type=int, default=EngineSettings().rounds)
    ap.add_argument("--steps", type=int, default=EngineSettings().steps)
    ap.add_argument("--n-jobs", type=int, default=min(2, os.cpu_count() or 1))
    args = ap.parse_args(argv)
    engine = dataclasses.replace(EngineSettings(), rounds=args.rounds, steps=args.steps,
                                 burn=args.steps // 3)
    base, analysis, cleaning = SCPGParams(), AnalysisSettings(), CleaningSettings()

    def simulate(points):
        return simulate_design(points, base, analysis=analysis, cleaning=cleaning,
                               n_jobs=args.n_jobs)

    t0 = time.perf_counter()
    design = simulate(design_points(engine.bounds(), engine.design_points, engine.seed))
    t_design = time.perf_counter() - t0
    bounds = engine.bounds()
    f0 = PACE_F0["normal"]
    rows, times = [], []
    for k in range(args.cohorts):
        gen = streams.generator(SEED, "calibration", k)
        truth = {p: float(np.exp(gen.uniform(np.log(bounds[p][0]), np.log(bounds[p][1]))))
                 for p in ENGINE_PARAMS}
        pts = pd.DataFrame([{**truth, "n_strides": int(gen.integers(2500, 3501)), "f0": f0}
                            for _ in range(10)])
        pts["seed"] = gen.integers(2 ** 32, size=10)
        obs = simulate(pts)
        obs = obs[obs.ok]
        if len(obs) < 6:
            print(f"cohort {k}: {10 - len(obs)} of 10 series failed; skipped ({truth})")
            continue
        cond = condition_stats(f"cohort {k}", obs[list(ENGINE_STATS)].to_numpy(),
                               obs.n_strides.to_numpy(), f0)
        t0 = time.perf_counter()
        fit = fit_condition_engine(cond, design, simulate, engine, key=10 * (k + 1))
        times.append(time.perf_counter() - t0)
        s = fit.summary.set_index("param")
        for p, v in {**truth, "r0/C": truth["r0"] / truth["C"]}.items():
            rows.append({"cohort": k, "param": p, "truth": v, "low": s.loc[p, "low"],
                         "high": s.loc[p, "high"], "prior_only": s.loc[p, "prior_only"],
                         "covered": bool(s.loc[p, "low"] <= v <= s.loc[p, "high"]),
                         "rhat": fit.posterior.diagnostics["rhat"],
                         "predictive_p": fit.predictive_p})
        print(f"cohort {k}: {time.perf_counter() - t0:.1f} s, truth "
              + ", ".join(f"{p} {v:.3g}" for p, v in truth.items())
              + " | covered: " + " ".join(f"{r['param']}:{int(r['covered'])}"
                                          for r in rows[-5:]), flush=True)
    table = pd.DataFrame(rows)
    items = [f"global design {engine.design_points} points in {t_design:.0f} s; "
             f"{table.cohort.nunique()} cohorts fitted in {np.mean(times):.1f} s each "
             f"(rounds {engine.rounds}, {engine.steps} steps)"]
    for p, grp in table.groupby("param", sort=False):
        n, c = len(grp), int(grp.covered.sum())
        lo, hi = wilson_interval(c, n)
        line = (f"{p}: 95 % intervals hold the truth in {c} of {n} cohorts ({c / n:.2f}, "
                f"Wilson [{lo:.2f}, {hi:.2f}]); prior-only in {int(grp.prior_only.sum())}")
        print(line)
        items.append(line)
    items.append(f"R-hat median {table.groupby('cohort').rhat.first().median():.2f}, "
                 f"max {table.rhat.max():.2f}; predictive p below 0.05 in "
                 f"{int((table.groupby('cohort').predictive_p.first() < 0.05).sum())} cohorts")
    print(items[-1])
    path = write_summary("study_engine_coverage", "Engine coverage, first look",
                         f"{args.n_jobs} worker process(es), 10-subject cohorts drawn from "
                         "the prior", items)
    print(f"summary: {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
