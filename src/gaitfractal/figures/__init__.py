"""Stage 6 of the data flow: the figures. Each function returns a matplotlib Figure.

- the paper's Figures 1-10 (stride series and Hölder-exponent histograms):
  :func:`stride_series_figure`, :func:`holder_histogram_figure` and their panels;
- the checks: QC, the width test against surrogates, DFA against Hölder, exponents
  against a covariate, the estimators on fGn, the oscillator's Lyapunov exponent;
- the fits: observed against simulated statistics, per-subject A, the shared fit's
  profile, any design's conditions and the model's parameters fitted per condition;
- the inference engine's posterior per condition (:func:`engine_figure`) and its draws in
  pairs (:func:`engine_pairs_figure`);
- the calibration of the fit's intervals, the sensitivity of the reproduction and the
  multifractality check.

Plot functions draw on an ``ax`` (created when None) and return it; figure functions
compose them. Nothing here reads files; :func:`save_figure` writes a figure atomically
in the project's style (:data:`STYLE`), without timestamps. The modules are private and
imported on first use of a name (PEP 562), so a script pays only for what it draws.
"""

from __future__ import annotations

from gaitfractal._lazy import exports

#: Module -> the public names it holds (every name of ``__all__``, once).
_HOMES = {
    "._style": ("COLORS", "MARKERS", "STYLE", "SYNTHETIC_NOTE", "save_figure"),
    "._checks": (
        "dfa_holder_figure", "estimator_fgn_figure", "lyapunov_figure", "maturation_figure",
        "qc_figure", "surrogate_width_figure",
    ),
    "._fit": ("fit_diagnostics_figure", "subject_A_figure"),
    "._groups": ("STAT_LABELS", "fit_groups_figure", "group_figure"),
    "._paper": (
        "holder_histogram_figure", "plot_holder_histogram", "plot_stride_series",
        "stride_series_figure",
    ),
    "._calibration": ("calibration_figure",),
    "._engine": ("PAIRS", "engine_figure", "engine_pairs_figure", "shared_fit_figure"),
    "._sensitivity": ("sensitivity_figure",),
    "._multifractal": ("multifractality_figure",),
}

__all__, __getattr__, __dir__ = exports(__name__, _HOMES)
