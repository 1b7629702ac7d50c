"""The paper's facts, in one catalogue: published numbers, model settings, figures.

B. J. West and N. Scafetta, "A nonlinear dynamical model of human gait", Phys. Rev. E
67, 051917 (2003). Everything the pipeline takes from the paper is declared here and
imported elsewhere (docs/method.md §3 and §7):

- :data:`PUBLISHED`: the Gaussian fit (h0, sigma) of the local Hölder exponent
  histograms in the captions of Figures 3, 4, 5, 9 and 10;
- :data:`PACE_F0`, :data:`F0_NORMAL`, :data:`PAPER_A`: the model's driver frequency per
  pace and forcing amplitude per condition;
- :data:`PAPER_LENGTHS`: the stride counts of the umwdb free walks (the paper does not
  give its model series lengths, so the model ensembles use these);
- :data:`FIGURES`: what each of Figures 1-10 shows, which the workflow's rules, the figure
  scripts and the reproduction table all iterate over.

Examples
--------
>>> FIGURES[5].what, FIGURES[5].condition_walk
('data, metronome, one subject', 'metronome')
>>> [f.number for f in FIGURES.values() if f.published]
[3, 4, 5, 9, 10]
>>> len(published_table())
30
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import pandas as pd

from gaitfractal.conditions import PACES, walk_name

__all__ = [
    "PAPER_DATABASE",
    "F0_NORMAL",
    "FIGURES",
    "FIGURE_WHAT",
    "PACE_F0",
    "PAPER_A",
    "PAPER_LENGTHS",
    "PUBLISHED",
    "Figure",
    "figures_of",
    "published_table",
]

#: (figure, gait) -> (h0, sigma), as printed in the captions of Figures 3, 4, 5, 9, 10.
PUBLISHED: dict[tuple[int, str], tuple[float, float]] = {
    (3, "slow"): (0.105, 0.060), (3, "normal"): (-0.125, 0.063), (3, "fast"): (-0.012, 0.056),
    (4, "slow"): (0.046, 0.102), (4, "normal"): (-0.092, 0.069), (4, "fast"): (-0.035, 0.081),
    (5, "slow"): (-0.765, 0.064), (5, "normal"): (-0.204, 0.064), (5, "fast"): (-0.436, 0.066),
    (9, "slow"): (0.058, 0.068), (9, "normal"): (-0.093, 0.058), (9, "fast"): (-0.015, 0.063),
    (10, "slow"): (-0.516, 0.067), (10, "normal"): (-0.276, 0.059),
    (10, "fast"): (-0.373, 0.063),
}

#: Driver frequency f0 (Hz) of the paper's three paces.
PACE_F0: dict[str, float] = {"slow": 1 / 1.45, "normal": 1 / 1.1, "fast": 1 / 0.95}
#: The normal pace f0n of the correlation-range law r0 = r0n [1 + B (f0 - f0n)^2].
F0_NORMAL: float = PACE_F0["normal"]
#: Driver amplitude A of the paper's runs, keyed by (pace, metronome).
PAPER_A: dict[tuple[str, bool], float] = {
    ("slow", False): 2.0,
    ("normal", False): 1.0,
    ("fast", False): 2.0,
    ("slow", True): 8.0,
    ("normal", True): 4.0,
    ("fast", True): 8.0,
}
#: The database the paper analyses (PhysioNet's umwdb): outputs that depend on no data,
#: such as the fit of the paper's own model figures, process model series as its records.
PAPER_DATABASE = "umwdb"

#: Typical umwdb stride counts of a free walk (about 1 h); metronome walks are half.
PAPER_LENGTHS: dict[str, int] = {"slow": 2500, "normal": 3300, "fast": 3800}


@dataclass(frozen=True)
class Figure:
    """What one of the paper's figures shows.

    Attributes
    ----------
    number : int
        1 to 10.
    kind : {"strides", "holder"}
        Stride-interval series (three panels) or Hölder-exponent histograms.
    source : {"data", "model"}
        The umwdb records or the SCPG model.
    metronome : bool
        Metronome-paced walking (else free walking).
    cohort : bool
        The cohort curve (average of the subjects' histograms) rather than one subject;
        False for model figures (one realisation is shown).
    """

    number: int
    kind: Literal["strides", "holder"]
    source: Literal["data", "model"]
    metronome: bool
    cohort: bool = False

    @property
    def name(self) -> str:
        """File stem, ``fig01`` ... ``fig10``."""
        return f"fig{self.number:02d}"

    @property
    def condition_walk(self) -> str:
        """``"free"`` or ``"metronome"``."""
        return walk_name(self.metronome)

    @property
    def published(self) -> bool:
        """Whether the caption prints (h0, sigma) for the three paces."""
        return (self.number, PACES[0]) in PUBLISHED

    @property
    def what(self) -> str:
        """Short description, e.g. ``"data, free, one subject"``, ``"model, metronome"``."""
        if self.source == "model":
            return f"model, {self.condition_walk}"
        return f"data, {self.condition_walk}, {'cohort' if self.cohort else 'one subject'}"

    def paper(self) -> dict[str, tuple[float, float]] | None:
        """pace -> published (h0, sigma), or None for a figure without numbers."""
        if not self.published:
            return None
        return {pace: PUBLISHED[(self.number, pace)] for pace in PACES}


#: Figures 1-10 of the paper, by number.
FIGURES: dict[int, Figure] = {f.number: f for f in (
    Figure(1, "strides", "data", False),
    Figure(2, "strides", "data", True),
    Figure(3, "holder", "data", False),
    Figure(4, "holder", "data", False, cohort=True),
    Figure(5, "holder", "data", True),
    Figure(6, "holder", "data", True, cohort=True),
    Figure(7, "strides", "model", False),
    Figure(8, "strides", "model", True),
    Figure(9, "holder", "model", False),
    Figure(10, "holder", "model", True),
)}
#: figure -> short description, for the figures with published numbers.
FIGURE_WHAT: dict[int, str] = {n: f.what for n, f in FIGURES.items() if f.published}


def figures_of(kind: str, source: str) -> list[Figure]:
    """The figures of one kind and source, in order (e.g. the data histograms 3-6).

    Examples
    --------
    >>> [f.number for f in figures_of("holder", "data")]
    [3, 4, 5, 6]
    """
    return [f for f in FIGURES.values() if f.kind == kind and f.source == source]


def published_table() -> pd.DataFrame:
    """The 30 published numbers as a long table: figure, what, gait, quantity, paper."""
    rows = [{"figure": fig, "what": FIGURE_WHAT[fig], "gait": gait, "quantity": q,
             "paper": val}
            for (fig, gait), pair in PUBLISHED.items()
            for q, val in zip(("h0", "sigma"), pair, strict=True)]
    return pd.DataFrame(rows)
