"""Stage 3 of the data flow: the statistics of a stride series.

- :mod:`~gaitfractal.estimators.holder`: Struzik's mean-field local Hölder exponents on
  the modulus maxima of an L1-normalised Mexican-hat wavelet transform;
- :mod:`~gaitfractal.estimators.histogram`: histograms and their Gaussian fits;
- :mod:`~gaitfractal.estimators.dfa`: the DFA cross-check (MFDFA package);
- :mod:`~gaitfractal.estimators.surrogates`: monofractal surrogates and the width test;
- :mod:`~gaitfractal.estimators.summary`: :func:`summarise`, the one path from a series
  to its statistics, and the surrogate row of a record;
- :mod:`~gaitfractal.estimators.cohort`: per-condition histograms, subject bootstraps,
  ensembles, covariate trends;
- :mod:`~gaitfractal.estimators.groups`: any design's conditions summarised over subjects,
  and every pair of conditions compared;
- :mod:`~gaitfractal.estimators.validation`: the estimators on exact fGn of known H.

All functions are pure: arrays and tables in, arrays and tables out.
"""

from gaitfractal.estimators.cohort import (
    cohort_bootstrap,
    cohort_bootstrap_draws,
    condition_histograms,
    covariate_trends,
    diagnostics_table,
    ensemble_histograms,
)
from gaitfractal.estimators.dfa import dfa_alpha, dfa_windows
from gaitfractal.estimators.groups import (
    GROUP_STATS,
    condition_summary,
    group_differences,
    subject_means,
)
from gaitfractal.estimators.histogram import (
    GaussianFit,
    cohort_histogram,
    fit_gaussian_histogram,
    gaussian_fit,
    histogram,
)
from gaitfractal.estimators.holder import (
    HolderResult,
    cwt_mexican_hat,
    local_holder_exponents,
    log_scales,
    modulus_maxima,
)
from gaitfractal.estimators.summary import (
    STATISTICS,
    Processed,
    process,
    summarise,
    surrogate_summary,
)
from gaitfractal.estimators.surrogates import (
    HURST_CLIP,
    KINDS,
    empirical_test,
    fgn_autocovariance,
    fgn_davies_harte,
    fgn_hurst_for,
    phase_randomized,
    shuffled,
    surrogate_widths,
)
from gaitfractal.estimators.validation import fgn_check, fgn_check_markdown

__all__ = [
    "GROUP_STATS",
    "condition_summary",
    "group_differences",
    "subject_means",
    "HURST_CLIP",
    "KINDS",
    "STATISTICS",
    "GaussianFit",
    "HolderResult",
    "Processed",
    "cohort_bootstrap",
    "cohort_bootstrap_draws",
    "cohort_histogram",
    "condition_histograms",
    "covariate_trends",
    "cwt_mexican_hat",
    "dfa_alpha",
    "dfa_windows",
    "diagnostics_table",
    "empirical_test",
    "fgn_check",
    "fgn_check_markdown",
    "ensemble_histograms",
    "fgn_autocovariance",
    "fgn_davies_harte",
    "fgn_hurst_for",
    "fit_gaussian_histogram",
    "gaussian_fit",
    "histogram",
    "local_holder_exponents",
    "log_scales",
    "modulus_maxima",
    "phase_randomized",
    "process",
    "shuffled",
    "summarise",
    "surrogate_summary",
    "surrogate_widths",
]
