"""Stage 6 of the data flow: the figures. Each function returns a matplotlib Figure.

- the paper's Figures 1-10 (stride series and Hölder-exponent histograms):
  :func:`stride_series_figure`, :func:`holder_histogram_figure` and their panels;
- the checks: QC, the width test against surrogates, DFA against Hölder, exponents
  against a covariate, the estimators on fGn, the oscillator's Lyapunov exponent;
- the fits: observed against simulated statistics, per-subject A, the shared fit's
  profile, any design's conditions and the model's parameters fitted per condition;
- the calibration of the fit's intervals and the sensitivity of the reproduction.

Plot functions draw on an ``ax`` (created when None) and return it; figure functions
compose them. Nothing here reads files; :func:`save_figure` writes a figure atomically
in the project's style (:data:`STYLE`), without timestamps. The modules are private and
imported on first use of a name (PEP 562), so a script pays only for what it draws.
"""

import importlib

#: Public name -> the module that defines it (imported on first use).
_EXPORTS = {
    "COLORS": "._style",
    "MARKERS": "._style",
    "STYLE": "._style",
    "SYNTHETIC_NOTE": "._style",
    "save_figure": "._style",
    "dfa_holder_figure": "._checks",
    "estimator_fgn_figure": "._checks",
    "lyapunov_figure": "._checks",
    "maturation_figure": "._checks",
    "qc_figure": "._checks",
    "surrogate_width_figure": "._checks",
    "fit_diagnostics_figure": "._fit",
    "shared_profile_figure": "._fit",
    "subject_A_figure": "._fit",
    "STAT_LABELS": "._groups",
    "fit_groups_figure": "._groups",
    "group_figure": "._groups",
    "holder_histogram_figure": "._paper",
    "plot_holder_histogram": "._paper",
    "plot_stride_series": "._paper",
    "stride_series_figure": "._paper",
    "calibration_figure": "._calibration",
    "sensitivity_figure": "._sensitivity",
}

__all__ = [
    "COLORS",
    "MARKERS",
    "STAT_LABELS",
    "STYLE",
    "SYNTHETIC_NOTE",
    "calibration_figure",
    "dfa_holder_figure",
    "estimator_fgn_figure",
    "fit_diagnostics_figure",
    "fit_groups_figure",
    "group_figure",
    "holder_histogram_figure",
    "lyapunov_figure",
    "maturation_figure",
    "plot_holder_histogram",
    "plot_stride_series",
    "qc_figure",
    "save_figure",
    "sensitivity_figure",
    "shared_profile_figure",
    "stride_series_figure",
    "subject_A_figure",
    "surrogate_width_figure",
]

def __getattr__(name: str) -> object:
    """Import a public name's module on first use (PEP 562), so that importing the
    package costs only what a caller uses."""
    try:
        module = _EXPORTS[name]
    except KeyError:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
    value = getattr(importlib.import_module(module, __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
