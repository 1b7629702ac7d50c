"""The last stage of the data flow: what a run found, as tables and Markdown.

- :mod:`~gaitfractal.report.reproduction`: the paper-vs-reproduction table and the
  choice of the single-subject figures' subject;
- :mod:`~gaitfractal.report.headline`: the headline summary pasted into the README, the
  oscillator's chaos check and the fit of the paper's own model figures;
- :mod:`~gaitfractal.report.groups`: the headline of a groups or covariate-band design;
- :mod:`~gaitfractal.report.estimator_check`: the estimators on exact fGn, in a few lines;
- :mod:`~gaitfractal.report.multifractality`: the multifractality check's verdicts;
- :mod:`~gaitfractal.report.sensitivity`: the one-at-a-time sensitivity analysis, its
  table and its summary.

The numbers and test statistics these tables quote are computed in
:mod:`gaitfractal.estimators` (e.g. :func:`~gaitfractal.estimators.reproduced_values`,
:mod:`~gaitfractal.estimators.stats`). Every name of :data:`__all__` is imported from
here; its module is loaded on first use (PEP 562).
"""

from __future__ import annotations

import importlib
from typing import Any

#: Module -> the public names it holds (every name of ``__all__``, once).
_HOMES = {
    "estimator_check": ("fgn_check_markdown",),
    "groups": ("fit_section", "groups_markdown", "parameter_verdict"),
    "headline": ("chaos_markdown", "headline_markdown", "maturation_markdown",
                 "paper_model_markdown"),
    "multifractality": ("multifractality_markdown",),
    "reproduction": ("choose_figure_subject", "reproduction_table"),
    "sensitivity": ("DEFAULT", "VARIANT_KEYS", "Variant", "cohort_shifts", "parse_variants",
                    "sensitivity_markdown", "sensitivity_table", "summarise_series",
                    "variant_reproduction", "verdict_shifts"),
}
_MODULE_OF = {name: module for module, names in _HOMES.items() for name in names}

__all__ = [
    "DEFAULT",
    "VARIANT_KEYS",
    "Variant",
    "chaos_markdown",
    "choose_figure_subject",
    "cohort_shifts",
    "fgn_check_markdown",
    "fit_section",
    "groups_markdown",
    "headline_markdown",
    "maturation_markdown",
    "multifractality_markdown",
    "paper_model_markdown",
    "parameter_verdict",
    "parse_variants",
    "reproduction_table",
    "sensitivity_markdown",
    "sensitivity_table",
    "summarise_series",
    "variant_reproduction",
    "verdict_shifts",
]


def __getattr__(name: str) -> Any:
    module = _MODULE_OF.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{module}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
