"""The vocabulary of the experimental design: paces, walk types and their conditions.

A *condition* of the paper's design is a pace (slow, normal, fast) walked either freely
or keyed to a metronome. This module is the one place that spells those words, orders
them, and turns a boolean ``metronome`` flag into the walk's name and back; the record id
``{subject}-{pace}-{walk}`` of a file is built here too.

Examples
--------
>>> Condition("fast", True).label
'fast-metronome'
>>> Condition.parse("slow-free") == Condition("slow", False)
True
>>> record_id("3", "normal", False)
'3-normal-free'
>>> [c.label for c in CONDITIONS][:2]
['slow-free', 'normal-free']
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Literal

__all__ = [
    "CONDITIONS",
    "PACES",
    "PACE_CODES",
    "WALKS",
    "Condition",
    "Pace",
    "Walk",
    "check_pace",
    "is_metronome",
    "pace_rank",
    "record_id",
    "sort_conditions",
    "walk_name",
]

Pace = Literal["slow", "normal", "fast"]
Walk = Literal["free", "metronome"]

#: The paper's paces, slowest first (the order of every panel and table).
PACES: tuple[Pace, ...] = ("slow", "normal", "fast")
#: Walk types: self-paced, and keyed to a metronome at the self-selected pace.
WALKS: tuple[Walk, ...] = ("free", "metronome")
#: Codes accepted in file names for each pace (case-insensitive).
PACE_CODES: dict[str, Pace] = {
    "s": "slow", "slow": "slow",
    "n": "normal", "normal": "normal", "norm": "normal", "u": "normal", "usual": "normal",
    "f": "fast", "fast": "fast",
}


def walk_name(metronome: object) -> Walk:
    """``"metronome"`` for a true flag, ``"free"`` otherwise.

    Examples
    --------
    >>> walk_name(True), walk_name(0)
    ('metronome', 'free')
    """
    return "metronome" if bool(metronome) else "free"


def is_metronome(walk: str) -> bool:
    """The boolean flag of a walk name; raises ValueError naming the allowed walks.

    Examples
    --------
    >>> is_metronome("metronome")
    True
    """
    if walk not in WALKS:
        raise ValueError(f"walk must be one of {WALKS}, got {walk!r}")
    return walk == "metronome"


def check_pace(pace: str) -> Pace:
    """Return ``pace`` if it is one of :data:`PACES`, else raise ValueError."""
    if pace not in PACES:
        raise ValueError(f"pace must be one of {PACES}, got {pace!r}")
    return pace  # type: ignore[return-value]


def pace_rank(pace: str) -> int:
    """Position of a pace in :data:`PACES`; unknown paces sort after the known ones."""
    return PACES.index(pace) if pace in PACES else len(PACES)  # type: ignore[arg-type]


def record_id(subject: str, pace: str, metronome: object) -> str:
    """The record id of one walk, ``{subject}-{pace}-{walk}``."""
    return f"{subject}-{pace}-{walk_name(metronome)}"


@dataclass(frozen=True, order=False)
class Condition:
    """One condition of the paper's design: a pace, walked freely or with a metronome."""

    pace: Pace
    metronome: bool

    def __post_init__(self) -> None:
        check_pace(self.pace)
        object.__setattr__(self, "metronome", bool(self.metronome))

    @property
    def walk(self) -> Walk:
        """``"free"`` or ``"metronome"``."""
        return walk_name(self.metronome)

    @property
    def label(self) -> str:
        """``"{pace}-{walk}"``, e.g. ``"slow-free"`` (the fit tables' condition column)."""
        return f"{self.pace}-{self.walk}"

    @property
    def key(self) -> tuple[Pace, bool]:
        """``(pace, metronome)``, the key of per-condition mappings."""
        return (self.pace, self.metronome)

    def record(self, subject: str) -> str:
        """The record id of this condition for ``subject``."""
        return record_id(subject, self.pace, self.metronome)

    @classmethod
    def parse(cls, label: str) -> Condition:
        """The condition of a ``"{pace}-{walk}"`` label."""
        pace, _, walk = label.partition("-")
        return cls(check_pace(pace), is_metronome(walk))


#: The six conditions in the paper's order: free walks first, slow to fast.
CONDITIONS: tuple[Condition, ...] = tuple(Condition(p, m) for m in (False, True) for p in PACES)


def sort_conditions(keys: Iterable[tuple[str, bool]]) -> list[tuple[str, bool]]:
    """Sort ``(pace, metronome)`` keys: free before metronome, then slow to fast."""
    return sorted(keys, key=lambda c: (bool(c[1]), pace_rank(c[0]), str(c[0])))
