"""Stage 6 of the data flow: the figures. Each function returns a matplotlib Figure.

- :mod:`~gaitfractal.figures.paper`: the paper's Figures 1-10 (stride series and
  Hölder-exponent histograms);
- :mod:`~gaitfractal.figures.checks`: QC, the width test against surrogates, DFA against
  Hölder, exponents against a covariate, the oscillator's Lyapunov exponent;
- :mod:`~gaitfractal.figures.fit`: observed against simulated statistics, per-subject A,
  the shared fit's profile;
- :mod:`~gaitfractal.figures.groups`: any design's conditions compared, and the model's
  parameters fitted per condition.

Plot functions draw on an ``ax`` (created when None) and return it; figure functions
compose them. Nothing here reads or writes files: the workflow scripts save the figures
with :func:`gaitfractal.io.save_figure`.
"""

from gaitfractal.figures._style import COLORS, MARKERS, STYLE, SYNTHETIC_NOTE
from gaitfractal.figures.checks import (
    dfa_holder_figure,
    estimator_fgn_figure,
    lyapunov_figure,
    maturation_figure,
    qc_figure,
    surrogate_width_figure,
)
from gaitfractal.figures.fit import (
    fit_diagnostics_figure,
    shared_profile_figure,
    subject_A_figure,
)
from gaitfractal.figures.groups import STAT_LABELS, fit_groups_figure, group_figure
from gaitfractal.figures.paper import (
    holder_histogram_figure,
    plot_holder_histogram,
    plot_stride_series,
    stride_series_figure,
)

__all__ = [
    "COLORS",
    "MARKERS",
    "STYLE",
    "STAT_LABELS",
    "SYNTHETIC_NOTE",
    "fit_groups_figure",
    "group_figure",
    "dfa_holder_figure",
    "estimator_fgn_figure",
    "fit_diagnostics_figure",
    "holder_histogram_figure",
    "lyapunov_figure",
    "maturation_figure",
    "plot_holder_histogram",
    "plot_stride_series",
    "qc_figure",
    "shared_profile_figure",
    "stride_series_figure",
    "subject_A_figure",
    "surrogate_width_figure",
]
