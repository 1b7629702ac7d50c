"""Level tests of the reproduction's joint tests at the sizes the pipeline uses them:
the cohort figures' Hotelling test on jackknife pseudo-values with its studentized
bootstrap (5-20 subjects, Gaussian and heavy-tailed subjects), the best-matching-subject
test of the single-subject figures, and the model rows' rank test (docs/method.md §6).
Under each null a test rejects at most 5 % of the time within Monte-Carlo error; the old
chi2 with a bootstrap covariance taken as known rejected far more often."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from gaitfractal.conditions import PACES
from gaitfractal.estimators import cohort_jackknife, hotelling_bootstrap, rank_predictive
from gaitfractal.estimators.cohort import condition_histograms
from gaitfractal.estimators.reproduction import COHORT_BOOT, _cohort_test, _membership_test

ALPHA = 0.05
BIN = 0.02
N_POINTS = 500  # local exponents per record


def _subject_effects(rng, kind, n):
    if kind == "gauss":
        return 0.05 * rng.standard_normal(n)
    return 0.05 * rng.standard_t(3, n) / np.sqrt(3.0)  # heavy tails, the same SD


def _cohort(rng, kind, n):
    """Records of n subjects at three paces: each subject's local exponents are Gaussian
    about the subject's own mean, with the subject's own width."""
    records, h = [], {}
    for s in range(n):
        for pace in PACES:
            rec = f"{s:03d}-{pace}"
            centre = _subject_effects(rng, kind, 1)[0]
            width = 0.08 * np.exp(0.2 * rng.standard_normal())
            h[rec] = centre + width * rng.standard_normal(N_POINTS)
            records.append({"record": rec, "subject": f"{s:03d}", "pace": pace,
                            "metronome": False})
    return h, pd.DataFrame(records)


@pytest.fixture(scope="module")
def population():
    """The cohort curve's (h0, sigma) of a very large cohort: the null's true values (the
    paces are drawn alike, so their three values are averaged)."""
    out = {}
    for kind in ("gauss", "t3"):
        h, records = _cohort(np.random.default_rng(99), kind, 3000)
        panels = condition_histograms(h, records, metronome=False, bin_width=BIN)
        value = tuple(np.mean([panels[pace][2:] for pace in PACES], axis=0))
        out[kind] = {pace: value for pace in PACES}
    return out


@pytest.mark.parametrize("kind", ["gauss", "t3"])
@pytest.mark.parametrize("n, reps", [(5, 300), (10, 300), (20, 150)])
def test_the_cohort_test_holds_its_level(population, kind, n, reps):
    rng = np.random.default_rng(1000 + n)
    per_pace, holm_joint = [], []
    for _ in range(reps):
        h, records = _cohort(rng, kind, n)
        pseudo = cohort_jackknife(h, records, metronome=False, bin_width=BIN)
        truth = population[kind]
        per_pace += [hotelling_bootstrap(pseudo[p], np.asarray(truth[p]), n_boot=COHORT_BOOT,
                                         rng=rng)[1] <= ALPHA for p in PACES]
        holm_joint.append(_cohort_test(pseudo, truth, rng=rng, power=False)["p"] <= ALPHA)
    level = float(np.mean(per_pace))
    mc = 3 * np.sqrt(ALPHA * (1 - ALPHA) / len(per_pace))
    # within the Monte-Carlo error of 5 % (F(2, n - 2) on the same pseudo-values: 0.06-0.09,
    # the known-covariance chi2 before it: 61-84 % at n = 10)
    assert level <= ALPHA + mc, (kind, n, level)
    assert float(np.mean(holm_joint)) <= ALPHA + 3 * np.sqrt(ALPHA * (1 - ALPHA) / reps), (
        kind, n)


@pytest.mark.parametrize("subjects", ["gauss", "t3"])
@pytest.mark.parametrize("n", [3, 10, 20])
def test_the_best_matching_subject_test_holds_its_level(subjects, n):
    # the estimator noise is Gaussian (each number averages thousands of local exponents;
    # its SD is the fGn surrogates'); the subjects themselves may be heavy-tailed
    rng = np.random.default_rng(50 + n)
    sd = np.array([0.04, 0.005] * 3)
    rejected = []
    for _ in range(2000):
        truth = (rng.normal(0.0, 0.1, (n, 6)) if subjects == "gauss"
                 else 0.1 * rng.standard_t(3, (n, 6)))
        ours = truth + sd * rng.standard_normal((n, 6))
        # the paper's subject is one of them, its numbers estimated anew
        paper = truth[rng.integers(n)] + sd * rng.standard_normal(6)
        rejected.append(_membership_test(ours, np.tile(sd, (n, 1)), paper,
                                         [str(i) for i in range(n)])["p"] <= ALPHA)
    level = float(np.mean(rejected))
    assert level <= ALPHA + 3 * np.sqrt(ALPHA * (1 - ALPHA) / 2000), (subjects, n, level)


@pytest.mark.parametrize("kind", ["gauss", "t3"])
@pytest.mark.parametrize("n_seeds", [10, 20])
def test_the_model_rows_rank_test_holds_its_level(kind, n_seeds):
    """The model rows' rank test on the six numbers (h0 and sigma at three paces) of
    n_seeds realisations and one more: level 1/21 at 20 seeds, never a rejection at 10
    (its smallest p is 1/11), Gaussian or heavy-tailed."""
    rng = np.random.default_rng(n_seeds)
    cov = 0.5 * np.eye(6) + 0.5
    chol = np.linalg.cholesky(cov)

    def draw(shape):
        return (rng.standard_normal(shape) if kind == "gauss"
                else rng.standard_t(3, shape) / np.sqrt(3.0))

    rejected = []
    for _ in range(2000):
        seeds = draw((n_seeds, 6)) @ chol.T
        paper = chol @ draw(6)  # one more realisation
        rejected.append(rank_predictive(seeds, paper)[3] <= ALPHA)
    level = float(np.mean(rejected))
    exact = 1 / (n_seeds + 1) if 1 / (n_seeds + 1) <= ALPHA else 0.0
    assert abs(level - exact) <= 3 * np.sqrt(ALPHA * (1 - ALPHA) / 2000), (n_seeds, level)


def test_the_single_subject_chi2_holds_its_level_at_the_pipelines_surrogates():
    """One subject's six numbers against the paper's: sum of z^2 over the estimator noise,
    chi2(6), the noise SDs measured on the pipeline's 100 fGn surrogates per record
    (``surrogates_n``). Under the null (the paper's numbers are the record's, the estimate
    off by the estimator's noise) it rejects 5 % of the time within Monte-Carlo error.
    The noise is Gaussian here, as in the membership test: each number is a fit to
    thousands of local exponents. With t3 noise of the same SD it would reject 12 %
    (measured): the chi2 relies on that Gaussian noise (docs/method.md §6)."""
    from gaitfractal.estimators import joint_chi2
    from gaitfractal.settings import SurrogateSettings

    n_surrogates = SurrogateSettings().n
    rng = np.random.default_rng(77)
    sd = np.array([0.04, 0.005] * 3)
    rejected = []
    for _ in range(2000):
        estimate = sd * rng.standard_normal(6)  # the truth (the paper's) at 0
        measured = (sd * rng.standard_normal((n_surrogates, 6))).std(axis=0, ddof=1)
        rejected.append(joint_chi2(estimate, np.diag(measured ** 2))[2] <= ALPHA)
    level = float(np.mean(rejected))
    assert abs(level - ALPHA) <= 3 * np.sqrt(ALPHA * (1 - ALPHA) / 2000), level
