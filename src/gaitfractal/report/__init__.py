"""The last stage of the data flow: what a run found, as tables and Markdown.

- :mod:`~gaitfractal.report.reproduction`: the paper-vs-reproduction table and the
  choice of the single-subject figures' subject;
- :mod:`~gaitfractal.report.headline`: the headline summary pasted into docs/results.md, the
  oscillator's chaos check and the fit of the paper's own model figures;
- :mod:`~gaitfractal.report.groups`: the headline of a groups or covariate-band design;
- :mod:`~gaitfractal.report.estimator_check`: the estimators on exact fGn, in a few lines;
- :mod:`~gaitfractal.report.multifractality`: the multifractality check's verdicts;
- :mod:`~gaitfractal.report.sensitivity`: the one-at-a-time sensitivity analysis, its
  table and its summary (its variants, read when the workflow is parsed, in ``_variants``);
- :mod:`~gaitfractal.report.qc`: a database's QC report (what cleaning removed);
- :mod:`~gaitfractal.report.calibration`: the calibration of the fit's intervals;
- :mod:`~gaitfractal.report.shared_fit`: the summary of the optional shared fit.

The numbers and test statistics these tables quote are computed in
:mod:`gaitfractal.estimators` (e.g. :func:`~gaitfractal.estimators.reproduced_values`,
:mod:`~gaitfractal.estimators.stats`). Every name of :data:`__all__` is imported from
here; its module is loaded on first use (PEP 562).
"""

from __future__ import annotations

from gaitfractal._lazy import exports

#: Module -> the public names it holds (every name of ``__all__``, once).
_HOMES = {
    ".calibration": ("calibration_markdown",),
    ".estimator_check": ("fgn_check_markdown",),
    ".groups": ("differences_lines", "fit_section", "groups_markdown", "parameter_verdict"),
    ".headline": ("chaos_markdown", "data_stamp_markdown", "headline_markdown",
                  "maturation_markdown", "paper_model_markdown"),
    ".multifractality": ("c2_coverage_markdown", "multifractality_markdown"),
    ".qc": ("qc_report",),
    ".reproduction": ("choose_figure_subject", "reproduction_table"),
    "._variants": ("DEFAULT", "VARIANT_KEYS", "Variant", "parse_variants"),
    ".sensitivity": ("cohort_shifts", "sensitivity_markdown", "sensitivity_table",
                     "summarise_series", "variant_reproduction", "verdict_shifts"),
    ".shared_fit": ("shared_summary",),
}

__all__, __getattr__, __dir__ = exports(__name__, _HOMES)
