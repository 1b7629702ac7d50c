"""Recovery study of the multi-parameter fit (A, r0n): bias, spread and coverage.

Not a benchmark (``make bench`` runs only ``bench_*.py``): a measurement run once, whose
numbers are quoted in docs/method.md §4 ("Fitting more than A") and chose the tolerance
of tests/fit/test_fit_surface.py.

Each replicate k is a cohort of groups, one per truth (A, r0n): ``--subjects`` subjects
of ``--strides`` raw strides each, walking at f0 = ``--f0`` Hz jittered by 3 % per
subject, every subject simulated by ``gaitfractal.model.simulate`` from its own seed with
f0n = its f0 (so r0 = r0n), then processed as a 300 Hz record is
(``estimators.process``). The cohort is fitted by ``fit_data`` with
``by=("condition",)``, ``fit_params`` = A,r0n and every other fit setting at its default
(``--small`` uses the small grids of the test instead), with fit seed k, so the
replicates also differ on the simulation side. Intervals are recorded raw
(``fit_ci_inflation`` = 1); coverage after widening by 1.24 is computed from them.

Run: ``PYTHONPATH=src .venv/bin/python benchmarks/study_fit_surface.py --reps 20
--procs 2 --out results/study/fit_surface.tsv`` (then ``--summarise`` on that file).
"""

from __future__ import annotations

import argparse
import math
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd

from gaitfractal.estimators import process
from gaitfractal.fit import fit_data, inflate_interval
from gaitfractal.model import SCPGParams, simulate
from gaitfractal.settings import AnalysisSettings, CleaningSettings, FitSettings

#: (A, r0n) of the groups: low and high A, short and long correlation ranges.
TRUTHS = ((2.0, 10.0), (6.0, 60.0), (1.0, 25.0), (4.0, 120.0), (0.5, 5.0))
#: The small settings of tests/fit/test_fit_surface.py (fast grids, few seeds).
SMALL = {"n_seeds": 12, "A_min": 0.5, "A_max": 16.0, "A_per_octave": 1, "refine": 1,
         "n_boot": 100, "r0n_min": 3.0, "r0n_max": 200.0, "r0n_points": 5}
CLEANING = CleaningSettings(recorder_hz=300.0)


def cohort(k: int, truths, n_subjects: int, n_strides: int, f0: float,
           jitter_f0: float = 0.03) -> pd.DataFrame:
    """One replicate's observed table: a group per truth, each subject its own seed."""
    rng = np.random.default_rng([20250, k])
    rows = []
    for g, (A, r0n) in enumerate(truths):
        for i in range(n_subjects):
            f = f0 * (1 + jitter_f0 * rng.standard_normal())
            x = simulate(SCPGParams(f0=f, f0n=f, A=A, r0n=r0n), n_strides,
                         int(rng.integers(2**31)))
            s = process(x, CLEANING, AnalysisSettings(), simulated=True).summary
            rows.append({"subject": f"g{g}-{i:02d}", "condition": f"A={A:g}, r0n={r0n:g}",
                         **{c: s[c] for c in ("n_strides", "n_raw", "mean_s", "h0", "sigma",
                                              "cv", "alpha")}})
    return pd.DataFrame(rows)


def replicate(job: tuple) -> list[dict]:
    k, truths, n_subjects, n_strides, f0, small = job
    obs = cohort(k, truths, n_subjects, n_strides, f0)
    settings = FitSettings(**{**(SMALL if small else {}), "seed": 1000 + k,
                              "params": "A,r0n", "subjects": False, "ci_inflation": 1.0})
    start = time.perf_counter()
    res = fit_data(obs, settings, cleaning=CLEANING, by=("condition",))
    elapsed = time.perf_counter() - start
    rows = []
    for (A, r0n), c in zip(truths, res.conditions.itertuples(), strict=True):
        rows.append({"k": k, "A_true": A, "r0n_true": r0n, "A": c.A, "A_low": c.A_low,
                     "A_high": c.A_high, "r0n": c.r0n, "r0n_low": c.r0n_low,
                     "r0n_high": c.r0n_high, "at_boundary": c.at_boundary,
                     "objective": c.objective, "seconds": elapsed / len(truths)})
    return rows


def summarise(table: pd.DataFrame, factor: float = 1.24) -> pd.DataFrame:
    """Per truth and parameter: median and mean log error, its SD, the 90th and max
    |log error|, and coverage of the raw and widened intervals."""
    out = []
    for (A, r0n), grp in table.groupby(["A_true", "r0n_true"], sort=False):
        for p, truth in (("A", A), ("r0n", r0n)):
            err = np.log(grp[p] / truth)
            raw = (grp[f"{p}_low"] <= truth) & (truth <= grp[f"{p}_high"])
            wide = [inflate_interval(lo, hi, factor) for lo, hi in
                    zip(grp[f"{p}_low"], grp[f"{p}_high"], strict=True)]
            cov_w = np.mean([lo <= truth <= hi for lo, hi in wide])
            out.append({"A_true": A, "r0n_true": r0n, "param": p, "n": len(grp),
                        "median_log_error": float(np.median(err)),
                        "mean_log_error": float(err.mean()), "sd_log_error": float(err.std()),
                        "q90_abs_log_error": float(np.quantile(np.abs(err), 0.9)),
                        "max_abs_log_error": float(np.abs(err).max()),
                        "coverage_raw": float(raw.mean()), f"coverage_x{factor:g}": cov_w,
                        "median_width": float(np.median(np.log(grp[f"{p}_high"]
                                                               / grp[f"{p}_low"]))),
                        "at_boundary": int((grp.at_boundary.fillna("") != "").sum())})
    return pd.DataFrame(out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=20)
    ap.add_argument("--first", type=int, default=0)
    ap.add_argument("--procs", type=int, default=2)
    ap.add_argument("--subjects", type=int, default=10)
    ap.add_argument("--strides", type=int, default=500)
    ap.add_argument("--f0", type=float, default=1.0)
    ap.add_argument("--small", action="store_true", help="the test's small settings")
    ap.add_argument("--truths", default="", help="e.g. '2:10,6:60' (default: TRUTHS)")
    ap.add_argument("--out", default="fit_surface_study.tsv")
    ap.add_argument("--summarise", action="store_true", help="only summarise --out")
    args = ap.parse_args(argv)
    out = Path(args.out)
    if not args.summarise:
        truths = (tuple(tuple(float(v) for v in t.split(":")) for t in args.truths.split(","))
                  if args.truths else TRUTHS)
        jobs = [(k, truths, args.subjects, args.strides, args.f0, args.small)
                for k in range(args.first, args.first + args.reps)]
        rows = []
        start = time.perf_counter()
        with ProcessPoolExecutor(max_workers=args.procs) as pool:
            for i, part in enumerate(pool.map(replicate, jobs)):
                rows.extend(part)
                print(f"replicate {i + 1}/{len(jobs)} after {time.perf_counter() - start:.0f} s",
                      flush=True)
                pd.DataFrame(rows).to_csv(out, sep="\t", index=False)
    table = pd.read_csv(out, sep="\t")
    pd.set_option("display.width", 250)
    print(summarise(table).to_string(index=False, float_format=lambda v: f"{v:.3g}"))
    print(f"seconds per group fit: median {table.seconds.median():.1f}")
    return 0 if math.isfinite(table.A.sum()) else 1


if __name__ == "__main__":
    raise SystemExit(main())
