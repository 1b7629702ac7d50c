"""The reproduction's value of each of the paper's 30 published numbers (docs/method.md §6).

:func:`reproduced_values` computes, from a run's per-record exponents and model ensembles,
the numbers each published figure reports, with an uncertainty of a stated kind, and a
joint test of each figure's numbers (:func:`~gaitfractal.estimators.stats.joint_chi2`,
:func:`~gaitfractal.estimators.stats.joint_predictive`);
:func:`gaitfractal.report.reproduction_table` sets them beside the published values with
the verdicts.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

from gaitfractal.conditions import PACES
from gaitfractal.estimators.cohort import cohort_bootstrap_draws, condition_histograms
from gaitfractal.estimators.stats import joint_chi2, joint_predictive
from gaitfractal.paper import FIGURES, PUBLISHED

__all__ = ["REPRODUCTION_SETTINGS", "reproduced_values"]

#: Settings of the reproduced numbers, in the table's order: the figure subject's records,
#: every subject's records, the model at the paper's and at the fitted parameters.
REPRODUCTION_SETTINGS = ("data", "all subjects", "paper", "fitted")


def _vector(values: Mapping[str, Sequence[float]]) -> NDArray[np.float64]:
    """(h0, sigma) per pace, slow to fast, as one vector of 6 numbers."""
    return np.array([v for pace in PACES for v in values[pace]], dtype=float)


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
        h0 and sigma taken as uncorrelated), chi2(6). Cohort: d' S^-1 d with the
        bootstrap covariance of the six numbers (subjects resampled jointly over paces),
        chi2(6). All subjects and model: Hotelling's predictive F test of the paper's six
        numbers as one more subject, or one more realisation
        (:func:`~gaitfractal.estimators.stats.joint_predictive`).
    """
    summary = summary.set_index("record")
    rows, joint = [], []

    def add(figure, gait, setting, values, uncertainties, kind, **extra):
        for i, (q, v, u) in enumerate(zip(("h0", "sigma"), values, uncertainties, strict=True)):
            rows.append({"figure": figure, "gait": gait, "quantity": q, "setting": setting,
                         "reproduced": v, "uncertainty": u, "uncertainty_kind": kind,
                         **{key: (val[i] if isinstance(val, tuple) else val)
                            for key, val in extra.items()}})

    def add_joint(figure, setting, stat, df, p, method):
        joint.append({"figure": figure, "setting": setting, "joint_statistic": stat,
                      "joint_df": df, "joint_p": p, "joint_method": method})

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
        add_joint(fig_subject, "data",
                  *joint_chi2(mine - paper_vec, np.diag(np.square(_vector(noise)))),
                  "chi2: sum of z^2 over estimator noise (fGn surrogates)")
        both = pd.concat([subj_vectors[pace].add_prefix(f"{pace}_") for pace in PACES],
                         axis=1, join="inner")
        f_stat, df1, _, p_val = joint_predictive(both.to_numpy(), paper_vec)
        add_joint(fig_subject, "all subjects", f_stat, df1, p_val,
                  f"Hotelling predictive F over {len(both)} subjects")
        boot = np.hstack([draws[pace] for pace in PACES])
        for number in fig_cohort:
            paper_c = _vector({pace: PUBLISHED[(number, pace)] for pace in PACES})
            mine_c = _vector({pace: cohort[pace][2:] for pace in PACES})
            add_joint(number, "data", *joint_chi2(mine_c - paper_c, np.cov(boot, rowvar=False)),
                      f"chi2: bootstrap covariance over subjects ({n_boot} resamples)")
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
            f_stat, df1, _, p_val = joint_predictive(samples, paper_m)
            add_joint(fig.number, setting, f_stat, df1, p_val,
                      f"Hotelling predictive F over {n} seeds")
    return pd.DataFrame(rows), pd.DataFrame(joint)
