"""Where the demo's shared fit puts gamma, and why (docs/method.md §4.3): checks on the
demo's own run (``make demo`` first), each on the pipeline's emulators and data.

1. The reported shared fit, rebuilt from the run's files as ``fit_shared_sample.py`` builds it
   (the check that this study reads the run it names).
2. The profile likelihood of gamma (the other ten parameters maximised, no prior) and its
   95 % likelihood-ratio interval.
3. The same posterior without the emulators' regions.
4. Every condition simulated at the truth (its subjects' lengths, ``--replicates`` series
   each): the emulator's error there (one-series SDs), and the observed mean's offset
   from the truth's (SDs of the observed mean).
5. The shared fit with every condition's observed mean moved to the truth's (its spread
   kept): what the prior and the emulators leave once the data's draw is gone; and moved
   to the emulators' own mean at the truth (no emulator error left either), under A's
   log-uniform prior and under the uniform one: what the prior alone leaves.
6. Each condition's own emulator (its fit's refinement) scored at 24 draws of its own
   posterior x 40 series each, against the run's check of 16 x 8 series.

Writes results/synthetic/shared_study.md. Run: ``.venv/bin/python
benchmarks/study_demo_shared.py`` (about 3 minutes on 2 cores).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from gaitfractal.data import cleaning_for
from gaitfractal.fit import (
    condition_emulator,
    fit_shared,
    model_base,
    profile_interval,
    read_first_fit,
    shared_conditions,
    shared_emulators,
    shared_problem,
    shared_r0,
    simulate_design,
)
from gaitfractal.fit._emulator import emulator_inputs, stat_columns
from gaitfractal.fit._engine import posterior_points
from gaitfractal.fit._posterior import Posterior, condition_stats, emulator_error, model_moments
from gaitfractal.io import read_table, write_text
from gaitfractal.model import SCPGParams
from gaitfractal.settings import (
    AnalysisSettings,
    CleaningSettings,
    EngineSettings,
    FitSettings,
    ModelSettings,
)
from gaitfractal.vocabulary import A_PRIORS, ENGINE_PARAMS, ENGINE_STATS

DB = "synthetic"
RESULTS = Path("results") / DB


def _interval(summary: pd.DataFrame, p: str) -> str:
    r = summary.set_index("param").loc[p]
    return f"{r['median']:.4g} [{r['low']:.4g}, {r['high']:.4g}]"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--replicates", type=int, default=40,
                    help="series per subject length at the truth")
    ap.add_argument("--n-jobs", type=int, default=min(2, os.cpu_count() or 1))
    args = ap.parse_args(argv)
    needed = [RESULTS / "config_used.yaml", RESULTS / "engine" / "shared_first.tsv",
              RESULTS / "tables" / "fit_shared.tsv"]
    if not all(f.exists() for f in needed):
        sys.exit(f"error: {', '.join(str(f) for f in needed if not f.exists())} missing: "
                 "run make demo first.")
    cfg = yaml.safe_load(needed[0].read_text(encoding="utf-8"))
    fit = FitSettings.from_config(FitSettings.subset(cfg, shared=True))
    engine = EngineSettings.from_config(EngineSettings.subset(cfg))
    model = ModelSettings.from_config(cfg)
    analysis = AnalysisSettings.from_config(AnalysisSettings.subset(cfg))
    cleaning = cleaning_for(DB, CleaningSettings.from_config(CleaningSettings.subset(cfg)))
    series_base = SCPGParams(**model.overrides())
    observed = read_table(RESULTS / "tables" / "holder_summary.tsv")
    base = model_base(observed, model)
    design = pd.concat([read_table(f) for f in sorted((RESULTS / "engine" / "design")
                                                      .glob("chunk-*.tsv"))],
                       ignore_index=True)
    local = read_table(RESULTS / "engine" / "local.tsv")
    conds = shared_conditions(observed, local, design, engine, base=base)
    stats = [s for _, s, _ in conds]
    start, candidates = read_first_fit(read_table(RESULTS / "engine" / "shared_first.tsv"))
    emulators, regions, _ = shared_emulators(stats, read_table(RESULTS / "engine" /
                                                               "shared_local.tsv"),
                                             design, engine)
    sampler = fit.shared_sampler(engine)

    def shared(cs, regs, sampler=sampler):
        return fit_shared(cs, emulators, sampler, f0n=base.f0n, start=start,
                          B_max=fit.shared_B_max, ci=fit.ci, key=12_000, regions=regs,
                          candidates=candidates)

    # 1. the reported fit, rebuilt
    reported = shared(stats, regions)
    table = read_table(RESULTS / "tables" / "fit_shared.tsv")
    row = table[table["param"] == "gamma"].iloc[0]
    same = bool(np.isclose(reported.summary.set_index("param").loc["gamma", "median"],
                           row["median"], rtol=1e-6))
    # 2. gamma's profile likelihood on the same emulators and regions
    problem = shared_problem(stats, emulators, sampler, f0n=base.f0n, B_max=fit.shared_B_max,
                             regions=regions)
    mle, lo, hi, _ = profile_interval(problem, reported.posterior.samples[::10], 0)
    # 3. without the regions
    free = shared(stats, None)
    # 4. the truth's means (the synthetic cohort's truth file: gamma, r0n, B, C and each
    # condition's A as its subjects' geometric mean)
    truth = read_table(next((Path("data/raw") / DB).glob("*/truth.tsv")))
    first = truth.iloc[0]
    rows, lines = [], []
    for i, (cdata, cond, _) in enumerate(conds):
        sub = truth[(truth["pace"] == cdata.pace) & (truth["metronome"] == cdata.metronome)]
        A = float(np.exp(np.log(sub["A"]).mean()))
        r0 = shared_r0(first["r0n"], first["B"], cond.f0, base.f0n)
        lengths = np.tile(cond.lengths, args.replicates).astype(int)
        seeds = np.random.default_rng([2003, i]).integers(2 ** 32, size=lengths.size)
        rows.append(pd.DataFrame({"i": i, "A": A, "gamma": first["gamma"], "r0": r0,
                                  "C": first["C"], "n_strides": lengths, "f0": cond.f0,
                                  "seed": seeds, "phi": [(A, r0)] * lengths.size}))
    points = pd.concat(rows, ignore_index=True)
    sims = simulate_design(points.drop(columns=["i", "phi"]), series_base, analysis=analysis,
                           cleaning=cleaning, n_jobs=args.n_jobs)
    sims["i"] = points["i"]
    moved, at_emulator, below = [], [], 0
    lines += ["| condition | emulator - simulation at the truth (one-series SDs: h0, log "
              "sigma, alpha, log cv) | observed - truth (SDs of the observed mean) |",
              "|---|---|---|"]
    for i, cond in enumerate(stats):
        y = sims.loc[sims["i"] == i, list(ENGINE_STATS)].to_numpy(float)
        A, r0 = points.loc[points["i"] == i, "phi"].iloc[0]
        mu, sig = model_moments(emulators[i][0], np.log([[A, first["gamma"], r0,
                                                          first["C"]]]), cond)
        err = (mu[0] - y.mean(axis=0)) / np.sqrt(np.diag(sig[0]))
        off = (cond.mean - y.mean(axis=0)) / np.sqrt(np.diag(cond.mean_cov))
        below += int((off < 0).sum())
        lines.append(f"| {cond.label} | {', '.join(f'{v:+.2f}' for v in err)} | "
                     f"{', '.join(f'{v:+.2f}' for v in off)} |")
        moved.append(condition_stats(cond.label, cond.y - cond.mean + y.mean(axis=0),
                                     cond.lengths, cond.f0))
        at_emulator.append(condition_stats(cond.label, cond.y - cond.mean + mu[0],
                                           cond.lengths, cond.f0))
    # 5. the data's draw removed
    noise_free = shared(moved, regions)
    by_prior = {prior: shared(at_emulator, regions,
                              dataclasses.replace(sampler, A_prior=prior))
                for prior in A_PRIORS}
    # 6. the conditions' own emulators, scored finely
    b = engine.bounds()
    box = [np.log([b[p][0] for p in ENGINE_PARAMS]), np.log([b[p][1] for p in ENGINE_PARAMS])]
    draws = read_table(RESULTS / "engine" / "posterior.tsv")
    run_check = read_table(RESULTS / "tables" / "engine_emulator.tsv")
    own = ["| condition | 24 x 40 (h0, log sigma, alpha, log cv) | the run's 16 x 8 |",
           "|---|---|---|"]
    above = 0
    for i, cond in enumerate(stats):
        em, _ = condition_emulator(local[local["condition"] == cond.label], design, engine)
        d = np.log(draws.loc[draws["condition"] == cond.label, list(ENGINE_PARAMS)]
                   .to_numpy(float))
        held = posterior_points(Posterior(tuple(ENGINE_PARAMS), d, *box), cond, 24,
                                spread=1.0, seed=engine.seed, key=90_000 + i,
                                replicates=40)
        out = simulate_design(held, series_base, analysis=analysis, cleaning=cleaning,
                              n_jobs=args.n_jobs)
        ok = out["ok"].to_numpy(bool)
        _, tab = emulator_error(em, emulator_inputs(out)[ok], stat_columns(out)[ok],
                                out["point"].to_numpy()[ok])
        mine = run_check[(run_check["condition"] == cond.label)
                         & (run_check["round"] == run_check["round"].max())]
        above += int((tab["error_sd"] > 0.2).sum())
        own.append(f"| {cond.label} | {', '.join(f'{v:.2f}' for v in tab['error_sd'])} | "
                   f"{', '.join(f'{v:.2f}' for v in mine['error_sd'])} |")
    n_cells = len(stats) * len(ENGINE_STATS)
    g = f"{first['gamma']:g}"
    text = "\n".join([
        f"Why the demo's shared gamma sits where it does (truth {g}), on the run's own "
        f"emulators and data ({args.replicates} series per subject length at the truth).",
        "",
        "| reading | gamma [95 %] |", "|---|---|",
        f"| reported shared fit, rebuilt ({'matches' if same else 'DOES NOT match'} "
        f"fit_shared.tsv) | {_interval(reported.summary, 'gamma')} |",
        f"| profile likelihood, no prior (maximum; likelihood-ratio interval) | "
        f"{np.exp(mle):.4g} [{np.exp(lo):.4g}, {np.exp(hi):.4g}] |",
        f"| posterior without the emulators' regions | {_interval(free.summary, 'gamma')} |",
        f"| observed means moved to the truth's (no data draw left) | "
        f"{_interval(noise_free.summary, 'gamma')} |",
        *[f"| observed means moved to the emulators' at the truth, A's prior {prior} | "
          f"{_interval(fit.summary, 'gamma')} |" for prior, fit in by_prior.items()],
        "", *lines, "",
        f"The observed mean lies below the truth's in {below} of {n_cells} condition x "
        "statistic cells.", "",
        "Each condition's own emulator (its fit's refinement), error in one-series SDs at "
        "24 draws of its posterior x 40 series, beside the run's own check:", "", *own, "",
        f"Above 0.2 SD: {above} of {n_cells} cells.", ""])
    write_text(RESULTS / "shared_study.md", text)
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
