"""The level and power of every test the pipeline prints, at the sizes it uses them:
`make levels` writes results/levels.md (the ``levels`` block of docs/results.md, pasted
by ``make readme``; docs/method.md §6 describes the tests).

Each test is run under its null on Gaussian and on heavy-tailed data (Student t with 3
degrees of freedom), and under a stated shift for its power; the Monte-Carlo standard
error of a level from R trials is sqrt(0.05 0.95 / R). The suite's level tests
(tests/estimators/test_levels.py, test_reproduction_levels.py, test_multifractal.py)
assert these within Monte-Carlo error; this study prints them.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

from gaitfractal.conditions import PACES
from gaitfractal.estimators import (
    cohort_jackknife,
    condition_histograms,
    multifractal_null,
    multifractal_statistics,
    null_tests,
    permutation_test,
    rank_predictive,
    record_model,
    sign_flip_test,
)
from gaitfractal.estimators.reproduction import _cohort_test, _membership_test
from gaitfractal.fit import metronome_effect
from gaitfractal.settings import AnalysisSettings, MultifractalSettings

ALPHA = 0.05
ROOT = Path(__file__).resolve().parents[1]


def _draw(rng, kind, size):
    return rng.standard_normal(size) if kind == "gauss" else rng.standard_t(3, size)


def groups(reps: int, rng) -> list[dict]:
    rows = []
    for na, nb in [(3, 3), (5, 5), (10, 10), (20, 20)]:
        row = {"test": "groups: permutation of labels (unpaired)", "n": f"{na} vs {nb}"}
        for kind in ("gauss", "t3"):
            row[kind] = np.mean([permutation_test(_draw(rng, kind, na), _draw(rng, kind, nb),
                                                  n_perm=999, rng=rng).p <= ALPHA
                                 for _ in range(reps)])
        row["power"] = np.mean([permutation_test(rng.standard_normal(na),
                                                 1.0 + rng.standard_normal(nb), n_perm=999,
                                                 rng=rng).p <= ALPHA for _ in range(reps)])
        row["shift"] = "1 SD"
        rows.append(row)
    for n in (5, 10, 20):
        row = {"test": "groups: sign flips (paired)", "n": f"{n} subjects"}
        for kind in ("gauss", "t3"):
            row[kind] = np.mean([sign_flip_test(_draw(rng, kind, n), n_perm=999, rng=rng).p
                                 <= ALPHA for _ in range(reps)])
        row["power"] = np.mean([sign_flip_test(1.0 + rng.standard_normal(n), n_perm=999,
                                               rng=rng).p <= ALPHA for _ in range(reps)])
        row["shift"] = "1 SD of the differences"
        rows.append(row)
    return rows


def _effect_p(d: np.ndarray) -> tuple[float, float]:
    n = d.size
    fits = pd.DataFrame({"subject": np.tile(np.arange(n), 2), "pace": "normal",
                         "metronome": np.repeat([False, True], n),
                         "A": np.r_[np.ones(n), np.exp(d)]})
    r = metronome_effect(fits).iloc[0]
    return r.sign_p, r.wilcoxon_p


def metronome(reps: int, rng) -> list[dict]:
    rows = []
    for n in (5, 10, 20):
        row = {"test": "metronome effect on A: sign test / Wilcoxon over subjects",
               "n": f"{n} subjects"}
        p_values = _effect_p

        for kind in ("gauss", "t3"):
            ps = np.array([p_values(_draw(rng, kind, n)) for _ in range(reps)])
            row[kind] = float(np.mean(ps[:, 1] <= ALPHA))  # the Wilcoxon's; sign test below
            row[f"{kind}_sign"] = float(np.mean(ps[:, 0] <= ALPHA))
        ps = np.array([p_values(1.0 + rng.standard_normal(n)) for _ in range(reps)])
        row["power"] = float(np.mean(ps[:, 1] <= ALPHA))
        row["shift"] = (f"1 SD of the log ratios (Wilcoxon; sign test: level "
                        f"{row['gauss_sign']:.3f} / {row['t3_sign']:.3f}, power "
                        f"{np.mean(ps[:, 0] <= ALPHA):.2f})")
        rows.append(row)
    return rows


def _cohort(rng, kind, n, points=500):
    records, h = [], {}
    for s in range(n):
        for pace in PACES:
            rec = f"{s:03d}-{pace}"
            centre = 0.05 * (rng.standard_normal() if kind == "gauss"
                             else rng.standard_t(3) / np.sqrt(3.0))
            h[rec] = centre + 0.08 * np.exp(0.2 * rng.standard_normal()) * rng.standard_normal(
                points)
            records.append({"record": rec, "subject": f"{s:03d}", "pace": pace,
                            "metronome": False})
    return h, pd.DataFrame(records)


def cohort(reps: int, rng) -> list[dict]:
    truth = {}
    for kind in ("gauss", "t3"):
        h, records = _cohort(np.random.default_rng(99), kind, 3000)
        panels = condition_histograms(h, records, metronome=False, bin_width=0.02)
        value = tuple(np.mean([panels[p][2:] for p in PACES], axis=0))
        truth[kind] = {p: value for p in PACES}
    rows = []
    for n in (5, 10, 20):
        row = {"test": ("cohort figure: Hotelling per pace on jackknife pseudo-values, "
                        "bootstrap p, Holm"),
               "n": f"{n} subjects"}
        for kind in ("gauss", "t3"):
            hits = []
            for _ in range(reps):
                h, records = _cohort(rng, kind, n)
                pseudo = cohort_jackknife(h, records, metronome=False, bin_width=0.02)
                hits.append(_cohort_test(pseudo, truth[kind], rng=rng, power=False)["p"] <= ALPHA)
            row[kind] = np.mean(hits)
        shifted, between = [], []
        for _ in range(reps):
            h, records = _cohort(rng, "gauss", n)
            pseudo = cohort_jackknife(h, records, metronome=False, bin_width=0.02)
            sd = pseudo["slow"].std(axis=0, ddof=1)
            target = dict(truth["gauss"])
            target["slow"] = tuple(np.asarray(target["slow"]) + sd)
            shifted.append(_cohort_test(pseudo, target, rng=rng, power=False)["p"] <= ALPHA)
            between.append(sd)
        row["power"] = np.mean(shifted)
        row["shift"] = "1 between-subject SD in h0 and sigma at one pace"
        rows.append(row)
    return rows


def membership(reps: int, rng) -> list[dict]:
    rows = []
    sd = np.array([0.04, 0.005] * 3)
    for n in (3, 10, 20):
        row = {"test": "single-subject figure: is one of the subjects the paper's",
               "n": f"{n} subjects"}
        for kind in ("gauss", "t3"):
            hits = []
            for _ in range(reps):
                truth = (rng.normal(0.0, 0.1, (n, 6)) if kind == "gauss"
                         else 0.1 * rng.standard_t(3, (n, 6)))
                ours = truth + sd * rng.standard_normal((n, 6))
                paper = truth[rng.integers(n)] + sd * rng.standard_normal(6)
                hits.append(_membership_test(ours, np.tile(sd, (n, 1)), paper,
                                             [str(i) for i in range(n)])["p"] <= ALPHA)
            row[kind] = np.mean(hits)
        truth = rng.normal(0.0, 0.1, (n, 6))
        ours = truth + sd * rng.standard_normal((n, 6))
        row["power"] = _membership_test(ours, np.tile(sd, (n, 1)), ours[0], ["0"] * n)["power"]
        row["shift"] = "every subject 2 noise SDs away in every number"
        rows.append(row)
    return rows


def model_rows(reps: int, rng) -> list[dict]:
    rows = []
    cov = 0.5 * np.eye(6) + 0.5
    chol = np.linalg.cholesky(cov)
    for n in (10, 20, 50):
        row = {"test": "model figure: rank of one realisation among the seeds",
               "n": f"{n} seeds"}
        for kind in ("gauss", "t3"):
            hits = []
            for _ in range(reps):
                seeds = _draw(rng, kind, (n, 6)) @ chol.T
                paper = chol @ _draw(rng, kind, 6)
                hits.append(rank_predictive(seeds, paper)[3] <= ALPHA)
            row[kind] = np.mean(hits)
        row["power"] = np.mean([rank_predictive(rng.standard_normal((n, 6)) @ chol.T,
                                                chol @ rng.standard_normal(6)
                                                + 2.0)[3] <= ALPHA for _ in range(reps)])
        row["shift"] = "2 between-seed SDs in every number"
        rows.append(row)
    return rows


def multifractal(reps: int, rng) -> list[dict]:
    rows = []
    settings, analysis = MultifractalSettings(n_surrogates=39), AnalysisSettings()
    for n, h0 in ((500, -0.3), (3000, -0.3), (1500, 0.2)):
        hits = []
        for _ in range(reps):
            x = 1.0 + 0.03 * record_model(n, h0=h0, lam2=0.0, rng=rng)
            null = multifractal_null(x, h0=h0, rng=rng, settings=settings, analysis=analysis,
                                     kinds=("fgn",), statistics=("c2",))
            row = multifractal_statistics(x, sigma=0.0, settings=settings, analysis=analysis)
            hits.append(null_tests(row, null)["p_c2_fgn"] < ALPHA)
        rows.append({"test": "multifractality: c2 below its fGn (fBm where h0 >= 0) null",
                     "n": f"N = {n}, h0 = {h0:g}", "gauss": np.mean(hits), "t3": np.nan,
                     "power": np.nan, "shift": "c2's coverage table: results/model/c2_coverage.md"})
    return rows


def markdown(table: pd.DataFrame, reps: int) -> str:
    se = np.sqrt(ALPHA * (1 - ALPHA) / reps)
    lines = [f"Level (rejections under the null, nominal {ALPHA:g}) and power of each test the "
             f"pipeline prints (Monte-Carlo SE of a level from {reps} trials: {se:.3f}); "
             "heavy-tailed: Student t, 3 df (for the subjects; the estimator noise of the "
             "single-subject test stays Gaussian).", "",
             "| test | size | trials | level, Gaussian | level, heavy-tailed | power | shift |",
             "|---|---|---|---|---|---|---|"]
    for r in table.itertuples():
        t3 = f"{r.t3:.3f}" if np.isfinite(r.t3) else "–"
        pw = f"{r.power:.2f}" if np.isfinite(r.power) else "–"
        lines.append(f"| {r.test} | {r.n} | {r.trials} | {r.gauss:.3f} | {t3} | {pw} | "
                     f"{r.shift} |")
    lines += ["", "A level of 0 where the sizes allow no p below 0.05 (3 against 3 subjects: "
              "p >= 0.1; 5 paired subjects: p >= 0.0625): those designs are described, and "
              "the headline says no test can reach the level."]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--reps", type=int, default=1000)
    ap.add_argument("--out", type=Path, default=ROOT / "results" / "levels.md")
    args = ap.parse_args(argv)
    rng = np.random.default_rng(2026)
    start = time.perf_counter()
    rows = []
    for part in (groups, metronome, cohort, membership, model_rows, multifractal):
        reps = args.reps if part not in (cohort, multifractal) else max(args.reps // 3, 50)
        rows += [{**r, "trials": reps} for r in part(reps, rng)]
        print(f"{part.__name__}: {time.perf_counter() - start:.0f} s", flush=True)
    table = pd.DataFrame(rows).drop(columns=["gauss_sign", "t3_sign"], errors="ignore")
    text = markdown(table, args.reps)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
