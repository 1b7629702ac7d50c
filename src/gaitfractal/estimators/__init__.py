"""Stage 3 of the data flow: the statistics of a stride series.

- :mod:`~gaitfractal.estimators.holder`: Struzik's mean-field local Hölder exponents on
  the modulus maxima of an L1-normalised Mexican-hat wavelet transform;
- :mod:`~gaitfractal.estimators.histograms`: histograms and their Gaussian fits;
- :mod:`~gaitfractal.estimators.dfa`: the DFA cross-check (MFDFA package);
- :mod:`~gaitfractal.estimators.surrogates`: monofractal surrogates and their widths;
- :mod:`~gaitfractal.estimators.stats`: the test statistics (surrogate test, joint
  chi-square, Hotelling's one-sample F, the rank test of one more draw, quantiles);
- :mod:`~gaitfractal.estimators.summary`: :func:`summarise`, the one path from a series
  to its statistics, and the surrogate row of a record;
- :mod:`~gaitfractal.estimators.cohort`: per-condition histograms, subject bootstraps,
  ensembles, covariate trends;
- :mod:`~gaitfractal.estimators.groups`: any design's conditions summarised over subjects,
  and every pair of conditions compared;
- :mod:`~gaitfractal.estimators.estimator_check`: the estimators on exact fGn of known H;
- :mod:`~gaitfractal.estimators.reproduction`: the reproduction's value of each of the
  paper's published numbers, with its uncertainty and a joint test per figure;
- :mod:`~gaitfractal.estimators.multifractal`: is a series multifractal? Wavelet-leader
  log-cumulants, MFDFA and Struzik's width against one surrogate null, with the calls
  over many records (Benjamini-Hochberg) and a verdict per condition.

All functions are pure: arrays and tables in, arrays and tables out. Every name of
:data:`__all__` is imported from here; its module is loaded on first use (PEP 562), so
that a job pays only for what it calls (``pymultifracs`` and ``scipy.stats`` are loaded
by the multifractality check alone).
"""

from __future__ import annotations

from gaitfractal._lazy import exports

#: Module -> the public names it holds (every name of ``__all__``, once).
_HOMES = {
    ".cohort": ("cohort_bootstrap", "cohort_bootstrap_draws", "cohort_jackknife",
                "condition_histograms",
               "covariate_trends", "diagnostics_table", "ensemble_histograms"),
    ".dfa": ("dfa_alpha", "dfa_windows"),
    ".estimator_check": ("FGN_CHECK_COLUMNS", "fgn_check"),
    ".groups": ("GROUP_STATS", "condition_summary", "group_differences", "subject_means"),
    ".histograms": ("GaussianFit", "cohort_histogram", "fit_gaussian_histogram",
                   "gaussian_fit", "histogram"),
    ".holder": ("HolderResult", "cwt_mexican_hat", "local_holder_exponents", "log_scales",
               "modulus_maxima"),
    ".multifractal": ("C2_COVERAGE_CELLS", "C2_COVERAGE_COLUMNS", "C2_COVERAGE_H0",
                      "c2_belt", "c2_coverage", "c2_from_belt", "c2_model_interval",
                      "model_phase_rows", "multifractal_null", "multifractal_statistics",
                      "record_model", "record_statistics"),
    "._leaders": ("LogCumulants", "log_cumulants"),
    "._mfdfa": ("mfdfa_exponents",),
    "._nulltests": ("DIRECTION", "ESTIMATORS", "ESTIMATOR_LABELS", "null_tests"),
    "._verdicts": ("bh_calls", "cohort_verdicts", "min_detectable_fraction",
                   "multifractality_table", "verdict_groups"),
    ".reproduction": ("REPRODUCTION_SETTINGS", "reproduced_values"),
    ".stats": ("chi2_quantile", "empirical_test", "holm", "hotelling_bootstrap",
               "hotelling_bootstrap_power", "hotelling_one_sample",
               "joint_chi2", "normal_quantile", "permutation_test", "rank_predictive",
               "rank_predictive_power", "PermutationResult",
               "sign_flip_test", "t_interval", "t_quantile", "welch_interval",
               "wilson_interval"),
    ".summary": ("STATISTICS", "Processed", "process", "summarise", "surrogate_summary"),
    ".surrogates": ("HURST_CLIP", "KIND_LABELS", "fgn_autocovariance",
                   "fgn_davies_harte", "fgn_hurst_for", "mrw_increments", "phase_randomised",
                   "shuffled",
                   "surrogate_widths"),
}

__all__, __getattr__, __dir__ = exports(__name__, _HOMES)
