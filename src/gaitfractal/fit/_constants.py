"""The fit's constants: the statistics a fit matches and the shared parameters (words of
:mod:`gaitfractal.vocabulary`), its seed and grid minima, and the configured defaults of
its keyword arguments.

Light on purpose (numpy-free arithmetic on names): the fit's interval and coverage
arithmetic (``fit._curve``) import it without loading the simulation
(``fit._table``, numba).
"""

from __future__ import annotations

from collections.abc import Sequence

from gaitfractal.settings import FitSettings
from gaitfractal.vocabulary import FIT_STATS, SHARED_PARAMS

__all__ = ["DEFAULT_STATS", "FINE_POINTS", "MIN_SEEDS", "SHARED_PARAMS", "STATS", "check_stats"]

#: Statistics of a simulated series that a fit can match (see estimators.summarise).
STATS = FIT_STATS

#: The configured fit settings (config ``fit_*``): the one source of the keyword defaults
#: of this package's functions, so that no signature repeats a configured value.
_DEFAULTS = FitSettings()

#: Statistics matched by default (``fit_stats``).
DEFAULT_STATS = _DEFAULTS.stats


#: Fewest seeds a fit accepts (a seed bootstrap needs two); use >= 20 for real fits.
MIN_SEEDS = 2


#: Points per grid interval of the fine search of the interpolated objective.
FINE_POINTS = 64


def check_stats(stats: Sequence[str], allowed: Sequence[str] = STATS) -> tuple[str, ...]:
    if isinstance(stats, str):
        stats = (stats,)
    out = tuple(stats)
    if not out:
        raise ValueError(f"stats is empty; choose from {tuple(allowed)}.")
    for k in out:
        if k not in allowed:
            raise ValueError(f"unknown stat name {k!r} in stats; choose from {tuple(allowed)}.")
    if len(set(out)) != len(out):
        raise ValueError(f"stats has duplicates: {out}; list each statistic once.")
    return out
