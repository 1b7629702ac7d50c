"""Cost benchmark of the simulation-based fit (gaitfractal.fit).

1. Per-series cost of one (A, seed) evaluation at 3000 strides: simulator, Hölder
   estimator, Gaussian fit, DFA (MFDFA), as medians of several runs.
2. One condition's simulation table (normal pace, free walking, 3000 strides): the coarse
   A grid (0.25 .. 32, two per octave) plus the local refinement, x 20 seeds, then the
   cohort fit and the per-subject fits with 200 bootstrap replicates.
3. The whole six-condition fit (umwdb-like lengths: free 2500 / 3300 / 3800, metronome
   half, 10 subjects): extrapolated from step 2 by the number of simulated strides, and
   run for real with :func:`gaitfractal.fit.fit_cohort` when the extrapolation is within
   the 2-minute target (``--no-full`` skips it).

The numbers are also written to results/bench/bench_fit.md (for the README's ``bench``
block).

Run: ``.venv/bin/python benchmarks/bench_fit.py [--n-jobs 2] [--seeds 20]`` (about 1-2
minutes on 2 cores). Exit code 0.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np
import pandas as pd
from _summary import write_summary

from gaitfractal.estimators import dfa_alpha, gaussian_fit, local_holder_exponents
from gaitfractal.fit import (
    default_A_grid,
    fit_cohort,
    fit_condition,
    fit_subjects,
    refine_grid,
    series_statistics,
    simulation_table,
)
from gaitfractal.model import (
    inner_frequencies,
    paper_params,
    simulate,
    simulate_from_frequencies,
)
from gaitfractal.paper import PACE_F0, PAPER_A, PAPER_LENGTHS
from gaitfractal.settings import AnalysisSettings

TARGET_S = 120.0
N_SUBJECTS = 10
LENGTHS = PAPER_LENGTHS  # free; metronome is half
N_ONE = 3000
SEED = 20030517


def _median_time(func, repeats: int = 7) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        func()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def _observed_cohort(rng: np.random.Generator) -> pd.DataFrame:
    """A synthetic umwdb-sized cohort: paper's A and f0, small per-subject jitter."""
    rows = []
    for s in range(N_SUBJECTS):
        for pace, n_free in LENGTHS.items():
            f0 = PACE_F0[pace] * (1 + 0.02 * rng.standard_normal())
            for met in (False, True):
                A = PAPER_A[(pace, met)] * float(np.exp(0.1 * rng.standard_normal()))
                n = n_free // 2 if met else n_free
                x = simulate(paper_params(pace, met, f0=f0, A=A), n, int(rng.integers(2**31)))
                rows.append({"subject": f"s{s:02d}", "pace": pace, "metronome": met,
                             "n_strides": n, **series_statistics(x, AnalysisSettings())[0]})
    return pd.DataFrame(rows)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n-jobs", type=int, default=min(2, os.cpu_count() or 1))
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--no-full", action="store_true", help="only extrapolate step 3")
    args = ap.parse_args(argv)
    seeds = range(args.seeds)

    # 1. per-series cost
    p = paper_params("normal", False)
    simulate(p, 10, 0)  # compile / load the numba cache
    freqs = inner_frequencies(p, N_ONE + p.transient, np.random.default_rng(SEED))
    x = simulate_from_frequencies(freqs, p)
    analysis = AnalysisSettings()
    res = local_holder_exponents(x, **analysis.holder_kwargs(x.size))
    t_sim = _median_time(lambda: simulate_from_frequencies(freqs, p))
    t_hold = _median_time(lambda: local_holder_exponents(x, **analysis.holder_kwargs(x.size)))
    t_gauss = _median_time(lambda: gaussian_fit(res.h, bin_width=analysis.bin_width))
    t_dfa = _median_time(lambda: dfa_alpha(x, **analysis.dfa_kwargs(x.size)))
    t_eval = t_sim + t_hold + t_gauss + t_dfa
    print(f"Fit benchmark ({args.n_jobs} worker process(es), {args.seeds} seeds)")
    print(f"1. one (A, seed) evaluation, {N_ONE} strides (median of 7):")
    print(f"   simulator {t_sim * 1e3:6.1f} ms | Hölder {t_hold * 1e3:6.1f} ms | "
          f"Gaussian fit {t_gauss * 1e3:5.1f} ms | DFA (MFDFA) {t_dfa * 1e3:5.1f} ms | "
          f"total {t_eval * 1e3:6.1f} ms")

    # 2. one condition
    grid = default_A_grid()
    t0 = time.perf_counter()
    table = simulation_table(p, grid, N_ONE, seeds, n_jobs=args.n_jobs)
    t_coarse = time.perf_counter() - t0
    observed = table[table.A == 1.0].iloc[:N_SUBJECTS].reset_index(drop=True)
    rng = np.random.default_rng(SEED)
    coarse = fit_condition(observed, table, n_boot=0, rng=rng)
    extra = refine_grid(table, coarse.A)
    t0 = time.perf_counter()
    more = simulation_table(p, extra, N_ONE, seeds, n_jobs=args.n_jobs)
    t_refine = time.perf_counter() - t0
    table = pd.concat([table, more]).sort_values(["A", "seed"]).reset_index(drop=True)
    t0 = time.perf_counter()
    fit = fit_condition(observed, table, n_boot=200, rng=rng)
    t_fit = time.perf_counter() - t0
    t0 = time.perf_counter()
    fit_subjects(observed, table, n_boot=200, rng=rng)
    t_subj = time.perf_counter() - t0
    n_eval = len(table)
    t_cond = t_coarse + t_refine + t_fit + t_subj
    print(f"2. one condition (normal, free, {N_ONE} strides): {len(grid)} + {extra.size} A "
          f"values x {args.seeds} seeds = {n_eval} evaluations")
    print(f"   table {t_coarse + t_refine:6.1f} s ({(t_coarse + t_refine) / n_eval * 1e3:.1f} "
          f"ms per evaluation) | cohort fit + 3x200 bootstrap {t_fit:5.2f} s | "
          f"{N_SUBJECTS} subject fits {t_subj:5.2f} s | total {t_cond:6.1f} s")
    print(f"   (fit A = {fit.A:.3f} [{fit.A_low:.3f}, {fit.A_high:.3f}] for subjects drawn at "
          f"A = 1 from the table itself)")

    # 3. six conditions
    strides_all = sum(n + n // 2 for n in LENGTHS.values())
    scale = strides_all / N_ONE
    n_eval_all = 6 * n_eval
    t_est = (t_coarse + t_refine) * scale + 6 * (t_fit + t_subj)
    verdict = "PASS" if t_est <= TARGET_S else "FAIL"
    print(f"3. six conditions (free {'/'.join(map(str, LENGTHS.values()))}, metronome half, "
          f"{N_SUBJECTS} subjects): ~{n_eval_all} evaluations")
    print(f"   extrapolated from step 2 by simulated strides (x{scale:.2f}): {t_est:6.1f} s "
          f"(target <= {TARGET_S:.0f} s) {verdict}")
    items = [
        f"one (A, seed) evaluation at {N_ONE} strides: {t_eval * 1e3:.1f} ms (simulator "
        f"{t_sim * 1e3:.1f}, Hölder {t_hold * 1e3:.1f}, Gaussian fit {t_gauss * 1e3:.1f}, "
        f"DFA {t_dfa * 1e3:.1f} ms; medians of 7)",
        f"one condition (normal, free, {N_ONE} strides): {n_eval} evaluations in "
        f"{t_coarse + t_refine:.1f} s ({(t_coarse + t_refine) / n_eval * 1e3:.1f} ms of "
        f"wall time each with {args.n_jobs} worker(s): "
        f"{(t_coarse + t_refine) / n_eval / t_eval:.2f}x the evaluation timed alone), "
        f"cohort and subject fits with bootstraps {t_fit + t_subj:.1f} s",
        f"six conditions ({N_SUBJECTS} subjects, free "
        f"{'/'.join(map(str, LENGTHS.values()))} strides, metronome half): extrapolated "
        f"{t_est:.0f} s (target <= {TARGET_S:.0f} s: {verdict})",
    ]
    if not args.no_full and t_est <= TARGET_S:
        obs = _observed_cohort(np.random.default_rng(SEED))
        t0 = time.perf_counter()
        cohort = fit_cohort(obs, seeds=seeds, n_boot=200, rng=np.random.default_rng(SEED),
                            n_jobs=args.n_jobs)
        t_all = time.perf_counter() - t0
        verdict = "PASS" if t_all <= TARGET_S else "FAIL"
        print(f"   measured fit_cohort: {cohort.n_evaluations} evaluations in {t_all:6.1f} s "
              f"(target <= {TARGET_S:.0f} s) {verdict}")
        items.append(f"measured fit_cohort: {cohort.n_evaluations} evaluations in "
                     f"{t_all:.0f} s ({t_all / t_est:.2f}x the extrapolation; target <= "
                     f"{TARGET_S:.0f} s: {verdict})")
        c = cohort.conditions
        for row in c.itertuples():
            print(f"     {row.pace:6s} {'metronome' if row.metronome else 'free':9s} "
                  f"true {row.paper_A:4.1f}  fit {row.A:6.2f} [{row.A_low:5.2f}, "
                  f"{row.A_high:5.2f}]")
    elif not args.no_full:
        print("   (not run: the extrapolation exceeds the target)")
        items.append("the full fit_cohort was not run: the extrapolation exceeds the target")
    path = write_summary("bench_fit", "Simulation-based fit",
                         f"{args.n_jobs} worker process(es), {args.seeds} seeds per A", items)
    print(f"   summary: {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
