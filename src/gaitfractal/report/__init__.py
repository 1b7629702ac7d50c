"""The last stage of the data flow: what a run found, as tables and Markdown.

- :mod:`~gaitfractal.report.reproduction`: the paper-vs-reproduction table and the
  choice of the single-subject figures' subject;
- :mod:`~gaitfractal.report.headline`: the headline summary pasted into the README;
- :mod:`~gaitfractal.report.groups`: the headline of a groups or covariate-band design.
"""

from gaitfractal.report.groups import fit_section, groups_markdown, parameter_verdict
from gaitfractal.report.headline import (
    chaos_markdown,
    headline_markdown,
    maturation_markdown,
    paper_model_markdown,
)
from gaitfractal.report.reproduction import (
    choose_figure_subject,
    reproduced_values,
    reproduction_table,
)

__all__ = [
    "chaos_markdown",
    "fit_section",
    "groups_markdown",
    "parameter_verdict",
    "choose_figure_subject",
    "headline_markdown",
    "maturation_markdown",
    "paper_model_markdown",
    "reproduced_values",
    "reproduction_table",
]
