"""The words a setting may take: one home for every vocabulary of the configuration.

The settings dataclasses (:mod:`gaitfractal.settings`) take their enums and list patterns
from here, and so do the stages that check or branch on the same words (the model's
boundary and start conditions, the readers' formats, the surrogate kinds, ...). The
experimental design's words (paces, walks, conditions) are in :mod:`gaitfractal.conditions`.

Examples
--------
>>> DATABASE_CHOICES[-1]
'local'
>>> list_pattern(SURROGATE_KINDS)
'^(fgn|phase|shuffle)(,(fgn|phase|shuffle))*$'
"""

from __future__ import annotations

import re
from collections.abc import Sequence

__all__ = [
    "A_PRIORS",
    "BOUNDARIES",
    "C_READINGS",
    "CHAIN_STARTS",
    "CLEAN_METHODS",
    "DATABASE_CHOICES",
    "DATABASE_NAMES",
    "ENGINE_INPUTS",
    "ENGINE_PARAMS",
    "ENGINE_STATS",
    "FIT_PARAM_SETS",
    "FIT_STATS",
    "FORMATS",
    "LOCAL",
    "MAPPING_CHECKS",
    "NUMBER",
    "SHARED_PARAMS",
    "SURROGATE_KINDS",
    "WALKER_STARTS",
    "list_pattern",
]

#: The built-in databases (config ``database``): PhysioNet's umwdb (the paper's data),
#: gait-maturation-db (the children), gaitdb and gaitndd, and the synthetic stand-in for
#: umwdb. Their presets are in :mod:`gaitfractal.data.databases`.
DATABASE_NAMES = ("umwdb", "gait-maturation-db", "gaitdb", "gaitndd", "synthetic")
#: The database name of a hand-written sample sheet (config keys samples and data_dir).
LOCAL = "local"
#: Every value of config ``database``.
DATABASE_CHOICES = (*DATABASE_NAMES, LOCAL)

#: Stride file formats a sample sheet may name (its ``format`` column; empty = detect).
FORMATS = ("text", "wfdb", "ndd")
#: What a mapping that disagrees with the files' content does (config ``mapping_check``).
MAPPING_CHECKS = ("error", "warn")
#: The spread of the outlier rule: scaled median absolute deviation, or SD (``clean_method``).
CLEAN_METHODS = ("mad", "sd")
#: Monofractal surrogates: fGn of the record's H, phase-randomised, shuffled.
SURROGATE_KINDS = ("fgn", "phase", "shuffle")

#: Walker boundary conditions of the SCPG model's chain (``scpg_boundary``).
BOUNDARIES = ("reflect", "periodic")
#: Where the walker starts: mid-chain (the paper's reading) or at a uniformly drawn node.
WALKER_STARTS = ("middle", "random")
#: How X_0 is drawn: from the AR(1) chain's stationary distribution, or X_0 = 0.
CHAIN_STARTS = ("stationary", "zero")
#: Readings of the walker's "Gaussian distribution of width C": C is its standard
#: deviation, its full width at half maximum, or its variance (docs/method.md §3).
C_READINGS = ("sd", "fwhm", "variance")

#: The statistics of a series a fit may match (config ``fit_stats``; the default matches
#: the first four).
FIT_STATS = ("h0", "sigma", "cv", "alpha", "mean_s")
#: The SCPG parameters the shared-parameter fit may fit, start from and profile.
SHARED_PARAMS = ("gamma", "r0n", "B", "C")
#: The parameters of one model series that the inference engine's design spans; r0 is
#: the chain's correlation range at the series' own pace (docs/method.md §4.3).
ENGINE_PARAMS = ("A", "gamma", "r0", "C")
#: The parameter sets a fit may estimate (config ``fit_params``): A, with any of gamma,
#: r0 and C, in that order; the others are held at the model settings' values
#: (docs/method.md §4.3).
FIT_PARAM_SETS = tuple(",".join(("A", *rest)) for rest in (
    (), ("gamma",), ("r0",), ("C",), ("gamma", "r0"), ("gamma", "C"), ("r0", "C"),
    ("gamma", "r0", "C")))
#: Shapes of A's prior in the inference engine (config ``engine_A_prior``): uniform in A,
#: or uniform in log A (docs/method.md §4.3).
A_PRIORS = ("uniform", "log-uniform")
#: The engine design's inputs: the parameters, then the series' length and pace.
ENGINE_INPUTS = (*ENGINE_PARAMS, "n_strides", "f0")
#: The statistics the engine emulates: h0, log sigma, DFA alpha, log cv.
ENGINE_STATS = ("h0", "log_sigma", "alpha", "log_cv")

#: A number as a ``name=value`` list item may spell it.
NUMBER = "[0-9.eE+-]+"


def list_pattern(words: Sequence[str], *, value: str = "", empty: bool = False) -> str:
    """The regex of a comma-separated list of ``words`` (each followed by ``=value`` when
    ``value`` is a pattern); ``empty``: the empty string matches too.

    Examples
    --------
    >>> list_pattern(("a", "b"), empty=True)
    '^((a|b)(,(a|b))*)?$'
    >>> list_pattern(("x",), value=NUMBER)
    '^(x)=[0-9.eE+-]+(,(x)=[0-9.eE+-]+)*$'
    """
    item = "(" + "|".join(re.escape(w) for w in words) + ")" + (f"={value}" if value else "")
    body = f"{item}(,{item})*"
    return f"^({body})?$" if empty else f"^{body}$"
