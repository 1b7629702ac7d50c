"""The reproduction's value of each of the paper's 30 published numbers (docs/method.md §6).

:func:`reproduced_values` computes, from a run's per-record exponents and model ensembles,
the numbers each published figure reports, with an uncertainty of a stated kind, and a
joint test of each figure's numbers (:func:`~gaitfractal.estimators.stats.joint_chi2`,
:func:`~gaitfractal.estimators.stats.rank_predictive`);
:func:`gaitfractal.report.reproduction_table` sets them beside the published values with
the verdicts.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
import scipy.special
from numpy.typing import ArrayLike, NDArray

from gaitfractal.conditions import PACES
from gaitfractal.estimators.cohort import (
    cohort_bootstrap_draws,
    cohort_jackknife,
    condition_histograms,
)
from gaitfractal.estimators.stats import (
    chi2_quantile,
    holm,
    hotelling_bootstrap,
    hotelling_bootstrap_power,
    hotelling_one_sample,
    joint_chi2,
    rank_predictive,
    rank_predictive_power,
)
from gaitfractal.paper import FIGURES, PUBLISHED

__all__ = ["REPRODUCTION_SETTINGS", "reproduced_values"]

#: Settings of the reproduced numbers, in the table's order: the figure subject's records,
#: every subject's records, the model at the paper's and at the fitted parameters.
REPRODUCTION_SETTINGS = ("data", "all subjects", "paper", "fitted")


def _vector(values: Mapping[str, Sequence[float]]) -> NDArray[np.float64]:
    """(h0, sigma) per pace, slow to fast, as one vector of 6 numbers."""
    return np.array([v for pace in PACES for v in values[pace]], dtype=float)


#: Level of the joint tests' power (the verdict's level, config ``reproduction_alpha``).
_POWER_LEVEL = 0.05


#: Resamples of the cohort test's studentized bootstrap (its smallest p: 1 / 1000).
COHORT_BOOT = 999


def _cohort_test(pseudo: Mapping[str, NDArray], paper: Mapping[str, Sequence[float]], *,
                 rng: np.random.Generator, n_boot: int = COHORT_BOOT,
                 power: bool = True) -> dict[str, object]:
    """The cohort figure's joint test: per pace, Hotelling's T2 of the (h0, sigma)
    pseudo-values against the paper's pair, referred to its studentized bootstrap over
    subjects (:func:`~gaitfractal.estimators.stats.hotelling_bootstrap`; the F(2, n - 2)
    statistic is printed); Holm over the paces; the power against a shift of one
    between-subject SD of h0 and of sigma at one pace (Bonferroni level, Holm's first
    step), by Monte-Carlo of the test itself (skipped, NaN, without ``power``)."""
    n = min(len(v) for v in pseudo.values())
    if n <= 2:
        return {"stat": np.nan, "df": 2, "df2": n - 2, "p": np.nan, "power": np.nan,
                "method": f"too few subjects ({n}) for a joint test of 2 numbers per pace"}
    tests = {pace: hotelling_bootstrap(pseudo[pace], np.asarray(paper[pace], float),
                                       n_boot=n_boot, rng=rng) for pace in PACES}
    adjusted = holm([t[1] for t in tests.values()])
    worst = int(np.argmin(adjusted))
    pace = PACES[worst]
    F, df1, df2, _ = hotelling_one_sample(pseudo[pace], np.asarray(paper[pace], float))
    powers = [hotelling_bootstrap_power(v, 1.0, _POWER_LEVEL / len(PACES), seed=i)
              if power else np.nan for i, v in enumerate(pseudo.values())]
    return {"stat": F, "df": df1, "df2": df2, "p": float(adjusted[worst]),
            "power": float(np.median(powers)),
            "shift": "1 between-subject SD in h0 and sigma at one pace",
            "method": (f"Hotelling F({df1}, {df2}) per pace on jackknife pseudo-values over "
                       f"{len(pseudo[pace])} subjects, p from its studentized bootstrap "
                       f"over subjects ({n_boot} resamples); Holm over {len(PACES)} paces "
                       f"(smallest adjusted p: {pace})")}


def _membership_test(subjects: NDArray, noise: NDArray, paper: NDArray,
                     ids: Sequence[str]) -> dict[str, object]:
    """Is one of the cohort's subjects the paper's? Per subject, the sum over the six
    numbers of ((value - paper) / (sqrt 2 noise))^2 ~ chi2(6) when the paper's numbers
    are that subject's up to two independent estimates' noise; the test's p is the best
    subject's (the largest), so it rejects only when no subject matches (level at most
    alpha). Power: every subject 2 noise units away in every number."""
    z2 = (((subjects - paper) / (np.sqrt(2.0) * noise)) ** 2).sum(axis=1)
    df = subjects.shape[1]
    p = scipy.special.chdtrc(df, z2)
    best = int(np.argmax(p))
    crit = chi2_quantile(1 - _POWER_LEVEL, df)
    power = (1.0 - float(scipy.special.chndtr(crit, df, 4.0 * df))) ** len(z2)
    return {"stat": float(z2[best]), "df": df, "df2": np.nan, "p": float(p[best]),
            "power": power, "shift": "every subject 2 noise SDs away in every number",
            "method": (f"best-matching subject of {len(z2)} ({ids[best]}): chi2({df}) of "
                       "the differences over both estimates' noise; p of the best match")}


def reproduced_values(h_by_record: Mapping[str, ArrayLike], records: pd.DataFrame,
                      summary: pd.DataFrame, subject: str,
                      ensembles: Mapping[str, Sequence[pd.DataFrame]], *, bin_width: float,
                      n_boot: int, rng: np.random.Generator, k: float,
                      selected: bool = False) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The reproduction's value of every published number, with its uncertainty, and a
    joint test of each figure's numbers.

    Parameters
    ----------
    h_by_record : mapping record -> array_like
        Local Hölder exponents of each record.
    records : DataFrame
        The records table (record, subject, pace, metronome).
    summary : DataFrame
        The Hölder summary per record (record, h0, sigma, h0_fgn_sd, sigma_fgn_sd).
    subject : str
        The subject of the single-subject figures.
    ensembles : mapping setting -> sequence of DataFrame
        Per model setting ("paper", "fitted"), the per-pace ensemble summaries (columns
        walk, seed, h0, sigma), slow to fast.
    bin_width : float
        Histogram bin.
    n_boot : int
        Bootstrap replicates over subjects for the cohort figures.
    rng : numpy.random.Generator
        Drives the bootstrap.
    k : float
        Noise multiple of the all-subjects rows' ``n_within`` count (config
        ``reproduction_k``).
    selected : bool
        The figure subject was chosen as the one closest to the paper
        (``figure_subject: auto``): its rows are then marked, since numbers selected on
        their outcome are no test; the all-subjects rows are.

    Returns
    -------
    values : DataFrame
        figure, gait, quantity, setting, reproduced, uncertainty, uncertainty_kind, and
        for the single-subject figures ``selected`` and, on the "all subjects" rows,
        ``percentile`` (the paper's value's percentile among the subjects' values, %),
        ``n_within`` (subjects whose value lies within k times their record's estimator
        noise of the paper's) and ``n_subjects``: the input of
        :func:`gaitfractal.report.reproduction_table`.
    joint : DataFrame
        One row per (figure, setting): joint_statistic, joint_df, joint_p, joint_method.
        Single subject: sum of z^2 with the estimator noise (paces are different records,
        h0 and sigma taken as uncorrelated), chi2(6). Cohort: per pace, Hotelling's
        one-sample F(2, n - 2) statistic on the jackknife pseudo-values over subjects, its
        p from the studentized bootstrap over subjects, Holm over the three paces. All
        subjects: is one of the subjects the paper's (the best-matching subject's chi2(6)
        over both estimates' noise). Model: the paper's six numbers as one more
        realisation, by their rank among the n seeds' (Mahalanobis scores of
        the n + 1 pooled; exact at any distribution, the smallest p 1 / (n + 1); the
        statistic is the score, joint_df the 6 numbers)
        (:func:`~gaitfractal.estimators.stats.rank_predictive`). Also joint_df2 (NaN
        for a chi2 or the rank test), joint_power and joint_power_shift (the power at
        level 0.05 against that stated shift).
    """
    summary = summary.set_index("record")
    rows, joint = [], []

    def add(figure, gait, setting, values, uncertainties, kind, **extra):
        for i, (q, v, u) in enumerate(zip(("h0", "sigma"), values, uncertainties, strict=True)):
            rows.append({"figure": figure, "gait": gait, "quantity": q, "setting": setting,
                         "reproduced": v, "uncertainty": u, "uncertainty_kind": kind,
                         **{key: (val[i] if isinstance(val, tuple) else val)
                            for key, val in extra.items()}})

    def add_joint(figure, setting, stat, df, p, method, *, df2=np.nan, power=np.nan,
                  shift=""):
        joint.append({"figure": figure, "setting": setting, "joint_statistic": stat,
                      "joint_df": df, "joint_df2": df2, "joint_p": p, "joint_method": method,
                      "joint_power": power, "joint_power_shift": shift})

    data = [f for f in FIGURES.values() if f.published and f.source == "data"]
    for metronome in (False, True):
        single = condition_histograms(h_by_record, records, metronome=metronome,
                                      subject=subject, bin_width=bin_width)
        cohort = condition_histograms(h_by_record, records, metronome=metronome,
                                      bin_width=bin_width)
        draws = cohort_bootstrap_draws(h_by_record, records, metronome=metronome,
                                       n_boot=n_boot, rng=rng, bin_width=bin_width)
        fig_subject = next(f.number for f in data if f.metronome == metronome
                           and not f.cohort)
        fig_cohort = [f.number for f in data if f.metronome == metronome and f.cohort]
        walk = records[records.metronome == metronome].merge(
            summary[["h0", "sigma", "h0_fgn_sd", "sigma_fgn_sd"]], left_on="record",
            right_index=True)
        noise, subj_vectors = {}, {}
        note = (" (subject chosen as the closest to the paper: not a test)" if selected
                else "")
        for pace in PACES:
            rec = walk[(walk.subject == subject) & (walk.pace == pace)].record.iloc[0]
            noise[pace] = (summary.loc[rec, "h0_fgn_sd"], summary.loc[rec, "sigma_fgn_sd"])
            add(fig_subject, pace, "data", single[pace][2:], noise[pace],
                f"SD over same-length fGn surrogates (subject {subject}){note}",
                selected=selected)
            # every subject's record of this condition: is the paper's subject typical?
            at = walk[walk.pace == pace].sort_values("subject")
            paper = PUBLISHED[(fig_subject, pace)]
            stats = []
            for i, q in enumerate(("h0", "sigma")):
                v = at[q].to_numpy()
                u = at[f"{q}_fgn_sd"].to_numpy()
                stats.append((float(np.median(v)), float(v.std(ddof=1)),
                              float(100 * np.mean(v <= paper[i])),
                              int(np.sum(np.abs(v - paper[i]) <= k * u))))
            add(fig_subject, pace, "all subjects", tuple(s[0] for s in stats),
                tuple(s[1] for s in stats),
                f"median and SD over the {len(at)} subjects' records",
                percentile=tuple(s[2] for s in stats), n_within=tuple(s[3] for s in stats),
                n_subjects=len(at))
            subj_vectors[pace] = at.set_index("subject")[["h0", "sigma"]]
            for number in fig_cohort:
                sd = draws[pace].std(axis=0, ddof=1)
                add(number, pace, "data", cohort[pace][2:], (float(sd[0]), float(sd[1])),
                    f"bootstrap over subjects ({n_boot} resamples)")
        paper_vec = _vector({pace: PUBLISHED[(fig_subject, pace)] for pace in PACES})
        mine = _vector({pace: single[pace][2:] for pace in PACES})
        crit = chi2_quantile(1 - _POWER_LEVEL, paper_vec.size)
        add_joint(fig_subject, "data",
                  *joint_chi2(mine - paper_vec, np.diag(np.square(_vector(noise)))),
                  "chi2: sum of z^2 over estimator noise (fGn surrogates)",
                  power=1.0 - float(scipy.special.chndtr(crit, paper_vec.size,
                                                         4.0 * paper_vec.size)),
                  shift="2 noise SDs in every number")
        both = pd.concat([subj_vectors[pace].add_prefix(f"{pace}_") for pace in PACES],
                         axis=1, join="inner")
        noise_rows = pd.concat([walk[walk.pace == pace].set_index("subject")[
            ["h0_fgn_sd", "sigma_fgn_sd"]].add_prefix(f"{pace}_") for pace in PACES],
            axis=1, join="inner").loc[both.index]
        m = _membership_test(both.to_numpy(), noise_rows.to_numpy(), paper_vec,
                             [str(i) for i in both.index])
        add_joint(fig_subject, "all subjects", m["stat"], m["df"], m["p"], m["method"],
                  power=m["power"], shift=m["shift"])
        pseudo = cohort_jackknife(h_by_record, records, metronome=metronome,
                                  bin_width=bin_width)
        for number in fig_cohort:
            c = _cohort_test(pseudo, {pace: PUBLISHED[(number, pace)] for pace in PACES},
                             rng=rng)
            add_joint(number, "data", c["stat"], c["df"], c["p"], c["method"], df2=c["df2"],
                      power=c["power"], shift=c.get("shift", ""))
    model = [f for f in FIGURES.values() if f.published and f.source == "model"]
    for setting, tables in ensembles.items():
        for fig in model:
            per_pace = []
            for pace, s in zip(PACES, tables, strict=True):
                w = s[s.walk == fig.condition_walk]
                add(fig.number, pace, setting, (w.h0.mean(), w.sigma.mean()),
                    (w.h0.std(ddof=1), w.sigma.std(ddof=1)),
                    f"SD between {len(w)} seeds (mean over seeds)")
                per_pace.append(w[["h0", "sigma"]].to_numpy())
            n = min(len(x) for x in per_pace)
            samples = np.hstack([x[:n] for x in per_pace])  # paces: independent seeds
            paper_m = _vector({pace: PUBLISHED[(fig.number, pace)] for pace in PACES})
            score, rank, total, p_val = rank_predictive(samples, paper_m)
            power = rank_predictive_power(samples, 2.0, _POWER_LEVEL,
                                          seed=100 * fig.number + len(joint))
            add_joint(fig.number, setting, score, samples.shape[1], p_val,
                      f"rank of the paper's numbers among {n} seeds' (Mahalanobis score "
                      f"of the {total} pooled; exact, smallest p 1/{total}): rank {rank}",
                      power=power, shift="2 between-seed SDs in every number")
    return pd.DataFrame(rows), pd.DataFrame(joint)
