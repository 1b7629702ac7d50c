"""Mapping files to records, and checking the mapping against the content.

Files are mapped to (subject, pace, metronome), or to (subject, group), by a regular
expression with named groups applied to the file name (:func:`discover_records`); a
built-in database's preset turns the mapping into its sample sheet
(:func:`preset_sheet`). The mapping is then checked against what the files contain
(:func:`check_content`): for the pace databases per subject the mean stride must order
slow > normal > fast, and a metronome walk must be about half as long as the free walk
(:func:`check_mapping`); for the group databases (gaitdb, gaitndd) the records must have
the documented counts per group, ages in their group's band, the documented format,
plausible strides and walk durations (docs/method.md §1).

Every :class:`MappingError` ends with the same advice (:func:`sheet_advice`): the sheet a
preset generates can be copied, edited and given back as ``samples``.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from gaitfractal.conditions import PACE_CODES, PACES, record_id, walk_name
from gaitfractal.data.databases import DESIGNS, GroupSpec, preset
from gaitfractal.data.formats import NDD_SUFFIX, TEXT_SUFFIXES
from gaitfractal.data.samples import SHEET_COLUMNS
from gaitfractal.settings import RecordSettings

#: The configured defaults of the record mapping (config ``record_pattern``, ...).
_RECORDS = RecordSettings()

__all__ = ["MappingError", "RecordInfo", "check_content", "check_mapping", "content_error",
           "discover_records", "draft_sheet", "preset_sheet", "sheet_advice"]


def sheet_advice(database: str = "<database>") -> str:
    """The advice every :class:`MappingError` ends with: edit the generated sheet.

    Examples
    --------
    >>> print(sheet_advice("gaitdb"))  # doctest: +NORMALIZE_WHITESPACE
    The preset's sample sheet is written to results/gaitdb/samples.tsv (where the names
    cannot be mapped, a draft listing every stride file: results/gaitdb/samples.draft.tsv):
    copy it, edit it, and run with --config samples=/path/to/edited.tsv (the data stay in
    the download folder), or fix record_pattern.
    """
    return (f"The preset's sample sheet is written to results/{database}/samples.tsv (where "
            "the names cannot be mapped, a draft listing every stride file: "
            f"results/{database}/samples.draft.tsv): copy it, edit it, and run with --config "
            "samples=/path/to/edited.tsv (the data stay in the download folder), or fix "
            "record_pattern.")


def draft_sheet(paths: Sequence[str], *, database: str, pattern: str) -> pd.DataFrame:
    """A draft sample sheet of every stride file of a database, for a user to complete.

    Each file that could be a record (a text stride file, a WFDB header, the preset's
    record suffix) gets a row; what ``pattern`` gives (subject, pace, metronome, group
    code) is filled in, the rest left empty.

    Examples
    --------
    >>> d = draft_sheet(["data/1s.txt", "data/one-slowish.txt", "README.md"],
    ...                 database="umwdb", pattern=preset("umwdb")["record_pattern"])
    >>> d[["record", "path", "subject", "pace"]].values.tolist()
    [['1s', 'data/1s.txt', '1', 'slow'], ['one-slowish', 'data/one-slowish.txt', '', '']]
    """
    p = preset(database)
    suffix = p.get("record_suffix")
    regex = re.compile(pattern, re.IGNORECASE) if pattern else None
    rows = []
    for rel in sorted(paths):
        path = Path(rel)
        if path.name in {"SHA256SUMS.txt", "MANIFEST.tsv"}:
            continue
        if suffix and not path.name.endswith(str(suffix)):
            continue
        if not suffix and path.suffix.lower() not in TEXT_SUFFIXES + (".hea",):
            continue
        m = regex.search(path.name) if regex else None
        g = {k: v for k, v in (m.groupdict() if m else {}).items() if v is not None}
        pace = PACE_CODES.get(g.get("pace", "").lower(), "")
        rows.append({"record": path.stem, "path": rel,
                     "subject": g.get("subject", "").lstrip("0") if "subject" in g else "",
                     "group": str(p.get("group", "")) if m else "", "pace": pace,
                     "metronome": bool(g.get("metronome")),
                     "format": "wfdb" if path.suffix == ".hea" else ""})
    return pd.DataFrame(rows, columns=list(SHEET_COLUMNS))


class MappingError(ValueError):
    """Files could not be mapped to records consistently (or disagree with the layout)."""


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


def _error(message: str, database: str | None) -> MappingError:
    return MappingError(f"{message}\n{sheet_advice(database or '<database>')}")


def discover_records(paths: Sequence[str], *, pattern: str, design: str,
                     expected_records: int | None = None, record_suffix: str | None = None,
                     not_records: str | None = None, database: str | None = None
                     ) -> list[RecordInfo]:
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
        Otherwise it needs ``subject``; other named groups are kept as record attributes
        (e.g. ``age_months``, or ``group``, the group code of a group design).
    design : {"pace", "groups", "single"}
    expected_records : int or None
        When given, a different count is an error listing the unmatched files.
    record_suffix : str or None
        Strict discovery (the group presets): only files with this suffix are records,
        and every one of them (but those ``not_records`` names) must match ``pattern``;
        a WFDB header beside a record file is not read in its place. None: any text file
        or WFDB header may be a record, and a WFDB header is read in place of the text
        file of the same stem.
    not_records : str or None
        Regex of the names that are not records (descriptions, licences, WFDB copies).
    database : str or None
        Named in the advice that ends each error.

    Raises
    ------
    MappingError
        No or too few matches, unmatched record files (strict discovery), duplicates,
        or an unknown pace code, listing the files and the configuration key to set.

    Examples
    --------
    >>> [i.record for i in discover_records(["a/als1.ts", "a/als1.hea", "LICENSE.txt"],
    ...     pattern=r"^(?P<subject>als\\d+)\\.ts$", design="groups",
    ...     record_suffix=".ts", not_records=r"\\.(hea|txt)$")]
    ['als1']
    """
    if design not in DESIGNS:
        raise ValueError(f"design must be one of {DESIGNS}, got {design!r}")
    try:
        regex = re.compile(pattern, re.IGNORECASE)
    except re.error as err:
        raise _error(f"record_pattern {pattern!r} is not a valid regex: {err}",
                     database) from err
    needed = {"subject", "pace"} if design == "pace" else {"subject"}
    if not needed <= set(regex.groupindex):
        raise _error(f"record_pattern needs named groups {sorted(needed)}; it has "
                     f"{sorted(regex.groupindex)}", database)
    skip = re.compile(not_records) if not_records else None
    names = set(paths)
    records, unmatched, others, seen = [], [], [], {}
    for rel in sorted(paths):
        p = Path(rel)
        if record_suffix is not None:
            if skip is not None and skip.search(p.name):
                continue
            if p.suffix.lower() != record_suffix.lower():
                others.append(rel)
                continue
        # annotation/signal files of a WFDB record belong to its header
        elif p.suffix != ".hea" and p.with_suffix(".hea").as_posix() in names:
            continue
        m = regex.search(p.name)
        if m is None:
            if record_suffix is not None or p.suffix.lower() in TEXT_SUFFIXES + (".hea",):
                unmatched.append(rel)
            continue
        groups = {k: v for k, v in m.groupdict().items() if v is not None}
        if design == "pace":
            code = groups["pace"].lower()
            if code not in PACE_CODES:
                raise _error(f"{rel}: pace code {groups['pace']!r} is not one of "
                             f"{sorted(PACE_CODES)}", database)
            pace, metronome = PACE_CODES[code], bool(groups.get("metronome"))
        else:
            pace, metronome = "normal", False
        subject = groups["subject"].lstrip("0") or "0"
        key = (subject, pace, metronome)
        if key in seen:
            what = (f"subject {subject}, {pace}, {walk_name(metronome)}" if design == "pace"
                    else f"subject {subject} (one record per subject)")
            raise _error(f"{rel} and {seen[key]} both map to {what}; make record_pattern "
                         "more specific", database)
        seen[key] = rel
        extra = {k: v for k, v in groups.items() if k not in ("subject", "pace", "metronome")}
        record = record_id(subject, pace, metronome) if design == "pace" else p.stem
        fmt = "wfdb" if p.suffix == ".hea" else "ndd" if p.suffix == NDD_SUFFIX else "text"
        records.append(RecordInfo(record, rel, fmt, subject, pace, metronome, extra))
    wrong_count = expected_records is not None and len(records) != expected_records
    if not records or wrong_count or (record_suffix is not None and unmatched):
        listing = "\n  ".join(unmatched[:40]) or "(none)"
        also = ""
        if others and (not records or wrong_count):
            also = (f"\nFiles not of the record suffix {record_suffix} (not read):\n  "
                    + "\n  ".join(others[:20]))
        raise _error(
            f"record_pattern matched {len(records)} files, expected "
            f"{expected_records if expected_records is not None else 'at least one'}"
            + (", and every record file to match" if record_suffix is not None else "")
            + f". Files it did not match:\n  {listing}{also}\nSet record_pattern (a regex "
            "with named groups subject, pace and optionally metronome, or subject and group "
            "for a group database) and/or expected_records in config/config.yaml or with "
            "--config record_pattern=...; if the names are not the preset's guess, a "
            "pattern that matches them is all it takes.", database)
    return records


def check_mapping(records: pd.DataFrame, settings: RecordSettings = _RECORDS) -> list[str]:
    """Check a (subject, pace, metronome) mapping against the content.

    For each subject and walk type the mean stride must order slow > normal > fast, and
    each metronome record must be ``settings.length_ratio`` (min, max) times as long (in
    strides) as the same subject's free walk at that pace.

    Parameters
    ----------
    records : DataFrame
        Columns subject, pace, metronome, record, mean_s, n_raw.
    settings : RecordSettings
        The length ratio (``mapping_length_ratio_min``, ``mapping_length_ratio_max``).

    Returns
    -------
    list of str
        One line per inconsistency (empty when consistent).
    """
    length_ratio = settings.length_ratio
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


def _subject_order(subject: str) -> tuple[str, int, str]:
    """Sort key: letters, then the number (``y2`` before ``y10``)."""
    m = re.match(r"^(\D*)(\d+)(.*)$", subject)
    return (m.group(1), int(m.group(2)), m.group(3)) if m else (subject, -1, "")


def preset_sheet(paths: Sequence[str], *, database: str, pattern: str,
                 expected_records: int | None = None) -> pd.DataFrame:
    """The sample sheet a built-in database's preset guesses from its file names.

    Parameters
    ----------
    paths : sequence of str
        Every file of the database (from its MANIFEST.tsv).
    database : str
        A built-in database: its preset gives the design, the group of its subjects (or
        the labels of its group codes), the files that are records and their format.
    pattern, expected_records
        As :func:`discover_records` (the configured ones, or the preset's).

    Returns
    -------
    DataFrame
        The :data:`~gaitfractal.data.samples.SHEET_COLUMNS`, then the pattern's other
        named groups as covariates (an ``age_months`` group also gives ``age_years``; a
        group design's ``group`` code gives the ``group`` column instead). Group designs
        list their records by group in the preset's order, then by subject number.

    Raises
    ------
    MappingError
        Unmatched or miscounted files, duplicates, an unknown group code, or (group
        presets) a group whose count or ages in the names disagree with the documented
        layout; the message ends with :func:`sheet_advice`.

    Examples
    --------
    >>> names = [f"{g}{k}-{a}-si.txt" for g, a in (("y", 25), ("o", 75)) for k in range(1, 6)]
    >>> names += [f"pd{k}-si.txt" for k in range(1, 6)] + ["LICENSE.txt", "pd1-si.hea"]
    >>> sheet = preset_sheet(names, database="gaitdb",
    ...                      pattern=preset("gaitdb")["record_pattern"], expected_records=15)
    >>> sheet.loc[[0, 5, 10], ["record", "subject", "group", "format", "age_years"]]
    ... # doctest: +NORMALIZE_WHITESPACE
          record subject  group format  age_years
    0   y1-25-si      y1  young   text       25.0
    5   o1-75-si      o1    old   text       75.0
    10    pd1-si     pd1     PD   text        NaN
    """
    p = preset(database)
    groups: Mapping[str, GroupSpec] | None = p.get("groups")  # type: ignore[assignment]
    infos = discover_records(paths, pattern=pattern, design=str(p["design"]),
                             expected_records=expected_records,
                             record_suffix=p.get("record_suffix"),  # type: ignore[arg-type]
                             not_records=p.get("not_records"),  # type: ignore[arg-type]
                             database=database)
    rows, problems = [], []
    for info in infos:
        extra: dict[str, object] = {k: _number(v) for k, v in info.extra.items()
                                    if k != "group"}
        if "age_months" in extra:
            extra["age_years"] = round(float(extra["age_months"]) / 12, 2)
        if groups:
            code = info.extra.get("group")
            if code is None:
                raise _error(f"record_pattern has no named group 'group' (the group code "
                             f"of {database}'s file names: {', '.join(groups)}); its groups "
                             f"are {sorted(info.extra)}", database)
            if code.lower() not in groups:
                problems.append(f"{info.path}: group code {code!r} is not one of "
                                f"{', '.join(groups)}")
                continue
            group, fmt = groups[code.lower()].label, str(p["format"])
        else:
            group, fmt = str(p["group"]), "wfdb" if info.format == "wfdb" else ""
        rows.append({"record": info.record, "path": info.path, "subject": info.subject,
                     "group": group,
                     "pace": info.pace if p["design"] == "pace" else "",
                     "metronome": info.metronome, "format": fmt, **extra})
    sheet = pd.DataFrame(rows, columns=None if rows else list(SHEET_COLUMNS))
    if groups:
        problems += _layout_problems(database, sheet, file_column="path")
        if problems:
            raise _error(f"{database}'s files do not have its documented layout:\n  "
                         + "\n  ".join(problems), database)
        rank = {g.label: i for i, g in enumerate(groups.values())}
        order = sorted(range(len(sheet)), key=lambda i: (
            rank[sheet["group"].iat[i]], _subject_order(sheet["subject"].iat[i])))
        sheet = sheet.iloc[order].reset_index(drop=True)
    return sheet[[*SHEET_COLUMNS, *[c for c in sheet.columns if c not in SHEET_COLUMNS]]]


def _files(table: pd.DataFrame, file_column: str, limit: int = 6) -> str:
    names = [Path(str(f)).name for f in table[file_column]]
    more = f", ... ({len(names)} in all)" if len(names) > limit else ""
    return ", ".join(names[:limit]) + more


def _layout_problems(database: str, table: pd.DataFrame, *, file_column: str) -> list[str]:
    """What the names say against the documented layout: counts per group, ages."""
    groups: Mapping[str, GroupSpec] = preset(database)["groups"]  # type: ignore[assignment]
    by_label = {g.label: g for g in groups.values()}
    problems = []
    for label, spec in by_label.items():
        mine = table[table["group"] == label]
        if len(mine) != spec.count:
            have = f" ({_files(mine, file_column)})" if len(mine) else ""
            problems.append(f"group {label}: {len(mine)} records{have}, but {database} "
                            f"documents {spec.count} subjects")
    for label in sorted(set(table["group"]) - set(by_label)):
        mine = table[table["group"] == label]
        problems.append(f"{_files(mine, file_column)}: group {label!r} is not one of "
                        f"{database}'s groups ({', '.join(by_label)})")
    if "age_years" not in table.columns:
        aged = [g.label for g in by_label.values() if g.age_years is not None]
        if aged:
            problems.append(f"no age_years column, but {database}'s {' and '.join(aged)} "
                            "names give ages (a record_pattern without an age_years group, "
                            "or covariates lost on the way)")
        return problems
    for row, age in zip(table.itertuples(), table["age_years"], strict=True):
        spec = by_label.get(row.group)
        if spec is None:
            continue
        where = getattr(row, file_column)
        if spec.age_years is None:
            if pd.notna(age):
                problems.append(f"{where}: group {row.group} names carry no age in "
                                f"{database}, but this one gives {age:g} years")
        elif pd.isna(age):
            problems.append(f"{where}: group {row.group} names give the age in {database} "
                            f"(expected {spec.age_years[0]:g}-{spec.age_years[1]:g} years), "
                            "this one none")
        elif not spec.age_years[0] <= float(age) <= spec.age_years[1]:
            problems.append(f"{where}: age {float(age):g} years is outside group "
                            f"{row.group}'s {spec.age_years[0]:g}-{spec.age_years[1]:g} "
                            "years; are the group codes swapped?")
    return problems


def check_content(database: str, records: pd.DataFrame,
                  settings: RecordSettings = RecordSettings()) -> list[str]:
    """Check the records of a preset-generated sheet against what their files contain.

    Parameters
    ----------
    database : str
        A built-in database.
    records : DataFrame
        The records table: record, file, format, subject, group, pace, metronome, n_raw,
        n_kept, mean_s, sd_s, cv, duration_s and the covariates.
    settings : RecordSettings
        ``length_ratio`` for the pace databases.

    Returns
    -------
    list of str
        One line per problem, naming the file(s) and what was expected (empty when
        consistent):

        - pace databases (umwdb, synthetic): :func:`check_mapping`;
        - group databases (gaitdb, gaitndd): each group's documented number of records;
          ages in the names within the group's band (and only where the group's names
          carry one); the preset's format for every record (gaitdb: two-column text,
          gaitndd: the 13-column ``.ts``); mean kept stride, coefficient of variation and
          walk duration within the group's plausible bands
          (:class:`~gaitfractal.data.databases.GroupSpec`);
        - other databases: nothing is checked (empty list).

    Examples
    --------
    >>> rec = pd.DataFrame({"record": ["als1"], "file": ["als1.ts"], "format": ["ndd"],
    ...                     "subject": ["als1"], "group": ["ALS"], "mean_s": [0.45],
    ...                     "cv": [0.05], "duration_s": [290.0]})
    >>> for line in check_content("gaitndd", rec)[-2:]:
    ...     print(line[:71])
    group ALS: 1 records (als1.ts), but gaitndd documents 13 subjects
    als1.ts: mean stride 0.450 s is outside group ALS's plausible 0.7-2.5 s
    """
    p = preset(database)
    if p["design"] == "pace":
        return check_mapping(records, settings)
    groups: Mapping[str, GroupSpec] | None = p.get("groups")  # type: ignore[assignment]
    if not groups:
        return []
    problems = _layout_problems(database, records, file_column="file")
    by_label = {g.label: g for g in groups.values()}
    want = str(p["read_format"])
    for row in records.itertuples():
        if row.format != want:
            problems.append(f"{row.file}: read as {row.format}, but {database}'s records are "
                            f"{want}; is it another database's file?")
        spec = by_label.get(row.group)
        if spec is None:
            continue
        lo, hi = spec.mean_stride_s
        if not lo <= row.mean_s <= hi:
            problems.append(f"{row.file}: mean stride {row.mean_s:.3f} s is outside group "
                            f"{row.group}'s plausible {lo:g}-{hi:g} s (swing or stance "
                            "intervals read as strides?)")
        if not row.cv <= spec.max_cv:
            problems.append(f"{row.file}: coefficient of variation {row.cv:.3f} is above "
                            f"group {row.group}'s plausible {spec.max_cv:g}")
        lo, hi = spec.duration_s
        if not lo <= row.duration_s <= hi:
            problems.append(f"{row.file}: a walk of {row.duration_s:.0f} s, outside group "
                            f"{row.group}'s documented {lo:g}-{hi:g} s; are the groups "
                            "mapped right?")
    return problems


def content_error(database: str, problems: Sequence[str]) -> MappingError:
    """The error :func:`check_content`'s problems stop a run with, ending in the advice.

    Examples
    --------
    >>> print(content_error("umwdb", ["1s.txt: too short"]))  # doctest: +ELLIPSIS
    the records of umwdb disagree with its documented layout:
      1s.txt: too short
    If the data really are so, set mapping_check=warn.
    The preset's sample sheet is written to results/umwdb/samples.tsv ...
    """
    return _error(f"the records of {database} disagree with its documented layout:\n  "
                  + "\n  ".join(problems)
                  + "\nIf the data really are so, set mapping_check=warn.", database)
