"""Mapping files to records, and checking the mapping against the content.

Files are mapped to (subject, pace, metronome) by a regular expression with named groups,
applied to the file name (:func:`discover_records`); the mapping is then checked against
what the files contain (:func:`check_mapping`): per subject the mean stride must order
slow > normal > fast, and a metronome walk must be about half as long as the free walk
(docs/method.md §1).
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from gaitfractal.conditions import PACE_CODES, PACES, record_id, walk_name
from gaitfractal.data.databases import DESIGNS, preset
from gaitfractal.data.formats import TEXT_SUFFIXES
from gaitfractal.data.samples import SHEET_COLUMNS

__all__ = ["MappingError", "RecordInfo", "check_mapping", "discover_records", "preset_sheet"]


class MappingError(ValueError):
    """Files could not be mapped to (subject, pace, metronome) consistently."""


@dataclass(frozen=True)
class RecordInfo:
    """One record: its id, file(s), format and the condition its name maps to."""

    record: str
    path: str
    format: str
    subject: str
    pace: str
    metronome: bool
    extra: Mapping[str, str] = field(default_factory=dict)


def discover_records(paths: Sequence[str], *, pattern: str, design: str,
                     expected_records: int | None = None) -> list[RecordInfo]:
    """Map database files to records by ``pattern``.

    Parameters
    ----------
    paths : sequence of str
        Relative paths of all files of the database (from its index).
    pattern : str
        Regular expression searched (case-insensitively) in each file's name; anchor it
        (``^...$``) so that it matches whole names, as the presets do. For
        ``design="pace"`` it needs named groups ``subject`` and ``pace`` (a code in
        ``PACE_CODES``) and may have ``metronome`` (non-empty match: metronome walk).
        For ``design="single"`` it needs ``subject``; other named groups are kept as
        record attributes (e.g. ``age_months``).
    design : {"pace", "single"}
    expected_records : int or None
        When given, a different count is an error listing the unmatched files.

    Raises
    ------
    MappingError
        No or too few matches, duplicates, or an unknown pace code, listing the files
        and the configuration key to set.
    """
    if design not in DESIGNS:
        raise ValueError(f"design must be one of {DESIGNS}, got {design!r}")
    try:
        regex = re.compile(pattern, re.IGNORECASE)
    except re.error as err:
        raise MappingError(f"record_pattern {pattern!r} is not a valid regex: {err}") from err
    needed = {"subject", "pace"} if design == "pace" else {"subject"}
    if not needed <= set(regex.groupindex):
        raise MappingError(f"record_pattern needs named groups {sorted(needed)}; it has "
                           f"{sorted(regex.groupindex)}")
    names = set(paths)
    records, unmatched, seen = [], [], {}
    for rel in sorted(paths):
        p = Path(rel)
        # annotation/signal files of a WFDB record belong to its header
        if p.suffix != ".hea" and p.with_suffix(".hea").as_posix() in names:
            continue
        m = regex.search(p.name)
        if m is None:
            if p.suffix.lower() in TEXT_SUFFIXES + (".hea",):
                unmatched.append(rel)
            continue
        groups = {k: v for k, v in m.groupdict().items() if v is not None}
        if design == "pace":
            code = groups["pace"].lower()
            if code not in PACE_CODES:
                raise MappingError(f"{rel}: pace code {groups['pace']!r} is not one of "
                                   f"{sorted(PACE_CODES)}")
            pace, metronome = PACE_CODES[code], bool(groups.get("metronome"))
        else:
            pace, metronome = "normal", False
        subject = groups["subject"].lstrip("0") or "0"
        key = (subject, pace, metronome)
        if key in seen:
            raise MappingError(f"{rel} and {seen[key]} both map to subject {subject}, {pace}, "
                               f"{walk_name(metronome)}; make record_pattern "
                               "more specific")
        seen[key] = rel
        extra = {k: v for k, v in groups.items() if k not in ("subject", "pace", "metronome")}
        record = record_id(subject, pace, metronome) if design == "pace" else p.stem
        records.append(RecordInfo(record, rel, "wfdb" if p.suffix == ".hea" else "text",
                                  subject, pace, metronome, extra))
    if not records or (expected_records is not None and len(records) != expected_records):
        listing = "\n  ".join(unmatched[:40]) or "(none)"
        raise MappingError(
            f"record_pattern matched {len(records)} files, expected "
            f"{expected_records if expected_records is not None else 'at least one'}. "
            f"Files it did not match:\n  {listing}\nSet record_pattern (a regex with named "
            "groups subject, pace and optionally metronome) and/or expected_records in "
            "config/config.yaml or with --config record_pattern=...; if the names are "
            "not the preset's guess, a pattern that matches them is all it takes")
    return records


def check_mapping(records: pd.DataFrame, *, length_ratio: tuple[float, float] = (0.3, 0.75)
                  ) -> list[str]:
    """Check a (subject, pace, metronome) mapping against the content.

    For each subject and walk type the mean stride must order slow > normal > fast, and
    each metronome record must be ``length_ratio`` (min, max) times as long (in strides)
    as the same subject's free walk at that pace.

    Parameters
    ----------
    records : DataFrame
        Columns subject, pace, metronome, record, mean_s, n_raw.

    Returns
    -------
    list of str
        One line per inconsistency (empty when consistent).
    """
    problems = []
    for (subject, metro), grp in records.groupby(["subject", "metronome"], sort=True):
        means = grp.set_index("pace")["mean_s"]
        order = [p for p in PACES if p in means.index]
        for a, b in zip(order, order[1:], strict=False):
            if not means[a] > means[b]:
                problems.append(
                    f"subject {subject} {walk_name(metro)}: mean stride "
                    f"{a} {means[a]:.3f} s is not above {b} {means[b]:.3f} s "
                    f"({grp.set_index('pace').loc[a, 'file']}, "
                    f"{grp.set_index('pace').loc[b, 'file']})")
    free = records[~records.metronome].set_index(["subject", "pace"])
    for row in records[records.metronome].itertuples():
        if (row.subject, row.pace) not in free.index:
            problems.append(f"{row.file}: metronome record without a free walk to compare")
            continue
        ratio = row.n_raw / free.loc[(row.subject, row.pace), "n_raw"]
        if not length_ratio[0] <= ratio <= length_ratio[1]:
            problems.append(
                f"{row.file}: {row.n_raw} strides is {ratio:.2f} times the free walk "
                f"({free.loc[(row.subject, row.pace), 'file']}), outside {length_ratio}; are "
                "free and metronome swapped?")
    return problems



def _number(value: str) -> object:
    try:
        return int(value)
    except ValueError:
        try:
            return float(value)
        except ValueError:
            return value


def preset_sheet(paths: Sequence[str], *, database: str, pattern: str,
                 expected_records: int | None = None) -> pd.DataFrame:
    """The sample sheet a built-in database's preset guesses from its file names.

    Parameters
    ----------
    paths : sequence of str
        Every file of the database (from its MANIFEST.tsv).
    database : str
        A built-in database: its preset gives the design and the group of its subjects.
    pattern, expected_records
        As :func:`discover_records` (the configured ones, or the preset's).

    Returns
    -------
    DataFrame
        The :data:`~gaitfractal.data.samples.SHEET_COLUMNS`, then the pattern's other
        named groups as covariates (an ``age_months`` group also gives ``age_years``).
    """
    p = preset(database)
    infos = discover_records(paths, pattern=pattern, design=str(p["design"]),
                             expected_records=expected_records)
    rows = []
    for info in infos:
        extra: dict[str, object] = {k: _number(v) for k, v in info.extra.items()}
        if "age_months" in extra:
            extra["age_years"] = round(float(extra["age_months"]) / 12, 2)
        rows.append({"record": info.record, "path": info.path, "subject": info.subject,
                     "group": str(p["group"]),
                     "pace": info.pace if p["design"] == "pace" else "",
                     "metronome": info.metronome,
                     "format": "wfdb" if info.format == "wfdb" else "", **extra})
    sheet = pd.DataFrame(rows)
    return sheet[[*SHEET_COLUMNS, *[c for c in sheet.columns if c not in SHEET_COLUMNS]]]
