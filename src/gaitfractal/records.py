"""Stride records: read each file format, map files to conditions, clean, tabulate.

A record is one walk of one subject: a series of heel-strike times and stride intervals
(seconds). Files come as

- two-column text: time of the heel strike that ends the stride, stride interval;
- one-column text: stride intervals (times are their cumulative sum);
- WFDB: a header (``.hea``) with a stride annotation file (``.str`` by default), one
  annotation per heel strike; read with :mod:`wfdb`.

The format is detected per file. Files are mapped to (subject, pace, metronome) by a
regular expression with named groups, applied to the file name; the mapping is then
checked against the content (:func:`check_mapping`).
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "DATABASES",
    "PACES",
    "DataError",
    "MappingError",
    "RecordInfo",
    "build_tables",
    "check_mapping",
    "clean_reasons",
    "discover_records",
    "parse_stride_text",
    "qc_report",
    "read_record",
    "record_series",
    "validate_series",
]

PACES = ("slow", "normal", "fast")
PACE_CODES = {"s": "slow", "slow": "slow", "n": "normal", "normal": "normal", "norm": "normal",
              "u": "normal", "usual": "normal", "f": "fast", "fast": "fast"}
TEXT_SUFFIXES = (".txt", ".csv", ".tsv", ".dat", "")

# Per-database defaults; each can be overridden from the configuration.
_PACE_PATTERN = (r"(?P<subject>\d+)[-_.]?(?P<metronome>metronome|met|m)?[-_.]?"
                 r"(?P<pace>slow|normal|norm|usual|fast|s|n|u|f)(?:\.(?:txt|csv|tsv|dat|hea))?$")
DATABASES: dict[str, dict[str, object]] = {
    "umwdb": {"record_pattern": _PACE_PATTERN, "design": "pace", "expected_records": 60},
    "synthetic": {"record_pattern": _PACE_PATTERN, "design": "pace", "expected_records": 60},
    "gait-maturation-db": {"record_pattern": r"(?P<subject>\d+)-(?P<age_months>\d+)\.txt$",
                           "design": "single", "expected_records": 50},
}


class DataError(ValueError):
    """A stride file is malformed; the message names the file, the line and the fix."""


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


def parse_stride_text(text: str, *, source: str, header_lines: int = 0
                      ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Parse a one- or two-column stride text file.

    Parameters
    ----------
    text : str
        File content; fields separated by whitespace, tabs or commas; lines starting
        with ``#`` and blank lines are ignored.
    source : str
        File name for error messages.
    header_lines : int
        Leading lines to skip (0 for PhysioNet's gait databases).

    Returns
    -------
    time_s, interval_s : ndarray, shape (n,)
        Heel-strike time ending each stride, and the stride interval, in seconds.

    Raises
    ------
    DataError
        Naming the file and line of a non-numeric field, a wrong field count, or a NaN.
    """
    rows: list[list[float]] = []
    lines: list[int] = []
    ncol = None
    for lineno, line in enumerate(text.splitlines(), start=1):
        if lineno <= header_lines:
            continue
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        fields = re.split(r"[\s,;]+", stripped)
        try:
            values = [float(f) for f in fields]
        except ValueError:
            raise DataError(f"{source}, line {lineno}: non-numeric field in {line!r}; "
                            "fix or remove the line (or set text_header_lines if the file "
                            "has a header)") from None
        if ncol is None:
            ncol = len(values)
            if ncol not in (1, 2):
                raise DataError(f"{source}, line {lineno}: {ncol} columns; expected 1 "
                                "(interval) or 2 (time, interval)")
        elif len(values) != ncol:
            raise DataError(f"{source}, line {lineno}: {len(values)} fields, but the file "
                            f"started with {ncol}")
        if not all(np.isfinite(values)):
            raise DataError(f"{source}, line {lineno}: NaN or infinite value in {line!r}")
        rows.append(values)
        lines.append(lineno)
    if not rows:
        raise DataError(f"{source}: no stride data found")
    arr = np.asarray(rows, dtype=float)
    if ncol == 1:
        interval = arr[:, 0]
        time = np.cumsum(interval)
    else:
        time, interval = arr[:, 0], arr[:, 1]
    validate_series(time, interval, source=source, lines=np.asarray(lines))
    return time, interval


def _text_columns(text: str, header_lines: int) -> int:
    for line in text.splitlines()[header_lines:]:
        if line.strip() and not line.lstrip().startswith("#"):
            return len(re.split(r"[\s,;]+", line.strip()))
    return 0


def validate_series(time_s: ArrayLike, interval_s: ArrayLike, *, source: str,
                    lines: ArrayLike | None = None, min_strides: int = 1,
                    unit: str = "line") -> None:
    """Check a stride series: finite, positive intervals, strictly increasing times.

    ``lines`` maps each stride to its line (or annotation) number for the message.
    """
    time_s, interval_s = np.asarray(time_s, float), np.asarray(interval_s, float)
    where = np.arange(1, time_s.size + 1) if lines is None else np.asarray(lines)
    bad = np.flatnonzero(~np.isfinite(time_s) | ~np.isfinite(interval_s))
    if bad.size:
        raise DataError(f"{source}, {unit} {where[bad[0]]}: NaN or infinite value")
    bad = np.flatnonzero(interval_s <= 0)
    if bad.size:
        raise DataError(f"{source}, {unit} {where[bad[0]]}: stride interval "
                        f"{interval_s[bad[0]]:g} s is not positive; remove or fix the line")
    bad = np.flatnonzero(np.diff(time_s) <= 0)
    if bad.size:
        i = bad[0] + 1
        raise DataError(f"{source}, {unit} {where[i]}: time {time_s[i]:g} s does not increase "
                        f"(previous {time_s[i - 1]:g} s); the file is out of order or has a "
                        "duplicated line")
    if time_s.size < min_strides:
        raise DataError(f"{source}: {time_s.size} strides, fewer than min_strides="
                        f"{min_strides}; drop the file or lower min_strides")


def _read_wfdb(stem: Path, annotation: str) -> tuple[NDArray, NDArray]:
    import wfdb  # imported here: only WFDB records need it

    ann_file = stem.with_name(f"{stem.name}.{annotation}")
    if not ann_file.is_file():
        raise DataError(f"{stem}.hea: no stride annotation file {ann_file.name}; set "
                        "wfdb_annotation to the annotation extension the database uses")
    try:
        ann = wfdb.rdann(str(stem), annotation)
        fs = ann.fs or wfdb.rdheader(str(stem)).fs
    except Exception as err:  # wfdb raises many types for a corrupt file
        raise DataError(f"{ann_file}: cannot be read as a WFDB annotation ({err})") from err
    if not fs:
        raise DataError(f"{stem}.hea: no sampling frequency; cannot convert samples to s")
    beats = np.asarray(ann.sample, dtype=float) / float(fs)
    time, interval = beats[1:], np.diff(beats)
    validate_series(time, interval, source=str(ann_file), lines=np.arange(2, beats.size + 1),
                    unit="annotation")
    return time, interval


def read_record(path: str | Path, *, header_lines: int = 0, wfdb_annotation: str = "str",
                min_strides: int = 1) -> tuple[NDArray[np.float64], NDArray[np.float64], str]:
    """Read one record file, detecting its format.

    Returns
    -------
    time_s, interval_s : ndarray
    format : {"text-2col", "text-1col", "wfdb"}
    """
    path = Path(path)
    if path.suffix == ".hea":
        time, interval = _read_wfdb(path.with_suffix(""), wfdb_annotation)
        fmt = "wfdb"
    else:
        try:
            text = path.read_text()
        except UnicodeDecodeError as err:
            raise DataError(f"{path}: not a text file ({err}); is it a WFDB record without "
                            "its .hea header?") from err
        time, interval = parse_stride_text(text, source=str(path), header_lines=header_lines)
        fmt = f"text-{_text_columns(text, header_lines)}col"
    validate_series(time, interval, source=str(path), min_strides=min_strides)
    return time, interval, fmt


def discover_records(paths: Sequence[str], *, pattern: str, design: str,
                     expected_records: int | None = None) -> list[RecordInfo]:
    """Map database files to records by ``pattern``.

    Parameters
    ----------
    paths : sequence of str
        Relative paths of all files of the database (from its index).
    pattern : str
        Regular expression searched (case-insensitively) in each file's name. For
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
    if design not in ("pace", "single"):
        raise ValueError(f"design must be 'pace' or 'single', got {design!r}")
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
                               f"{'metronome' if metronome else 'free'}; make record_pattern "
                               "more specific")
        seen[key] = rel
        extra = {k: v for k, v in groups.items() if k not in ("subject", "pace", "metronome")}
        record = (f"{subject}-{pace}-{'metronome' if metronome else 'free'}"
                  if design == "pace" else p.stem)
        records.append(RecordInfo(record, rel, "wfdb" if p.suffix == ".hea" else "text",
                                  subject, pace, metronome, extra))
    if not records or (expected_records is not None and len(records) != expected_records):
        listing = "\n  ".join(unmatched[:40]) or "(none)"
        raise MappingError(
            f"record_pattern matched {len(records)} files, expected {expected_records}. "
            f"Files it did not match:\n  {listing}\nSet record_pattern (a regex with named "
            "groups subject, pace and optionally metronome) and/or expected_records in "
            "config/config.yaml or with --config record_pattern=...")
    return records


def clean_reasons(time_s: ArrayLike, interval_s: ArrayLike, *, skip_seconds: float = 60.0,
                  max_dev: float = 3.0, method: str = "mad") -> NDArray[np.str_]:
    """Label each stride ``kept``, ``warmup`` or ``outlier`` (Hausdorff-style cleaning).

    Parameters
    ----------
    time_s, interval_s : array_like, shape (n,)
        Heel-strike times (s, end of stride) and intervals (s).
    skip_seconds : float
        Strides ending within this many seconds of the record's start (the first
        stride's start, ``time_s[0] - interval_s[0]``) are warm-up.
    max_dev : float
        Strides farther than ``max_dev`` spreads from the median of the remaining
        strides are outliers (pauses, turns).
    method : {"mad", "sd"}
        Spread: the scaled median absolute deviation (1.4826 MAD, robust to the
        pauses themselves) or the standard deviation.

    Returns
    -------
    ndarray of str, shape (n,)
    """
    time_s, interval_s = np.asarray(time_s, float), np.asarray(interval_s, float)
    if method not in ("mad", "sd"):
        raise ValueError(f"clean_method must be 'mad' or 'sd', got {method!r}")
    if skip_seconds < 0 or max_dev <= 0:
        raise ValueError(f"need clean_skip_seconds >= 0 and clean_max_sd > 0, got "
                         f"{skip_seconds}, {max_dev}")
    reasons = np.full(time_s.shape, "kept", dtype="<U7")
    start = time_s[0] - interval_s[0]
    warm = time_s - start < skip_seconds
    reasons[warm] = "warmup"
    rest = interval_s[~warm]
    if rest.size:
        med = np.median(rest)
        spread = (1.4826 * np.median(np.abs(rest - med)) if method == "mad" else rest.std())
        reasons[~warm & (np.abs(interval_s - med) > max_dev * spread)] = "outlier"
    return reasons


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
                    f"subject {subject} {'metronome' if metro else 'free'}: mean stride "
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


def record_series(strides: pd.DataFrame, record: str, *, kept_only: bool = True) -> NDArray:
    """Return one record's stride intervals from the tidy strides table."""
    rows = strides[strides["record"] == record]
    if rows.empty:
        raise KeyError(f"record {record!r} not in the strides table")
    if kept_only:
        rows = rows[rows["kept"]]
    return rows.sort_values("stride")["interval_s"].to_numpy()


def build_tables(root: str | Path, paths: Sequence[str], *, database: str, pattern: str,
                 design: str, expected_records: int | None, skip_seconds: float,
                 max_dev: float, method: str, min_strides: int, header_lines: int = 0,
                 wfdb_annotation: str = "str", length_ratio: tuple[float, float] = (0.3, 0.75),
                 mapping_check: str = "error") -> tuple[pd.DataFrame, pd.DataFrame, list[str]]:
    """Read, map, validate and clean every record of a downloaded database.

    Returns
    -------
    strides : DataFrame
        One row per raw stride: database, record, subject, pace, metronome, stride,
        time_s, interval_s, kept, reason.
    records : DataFrame
        One row per record: file, format, n_raw, n_kept, n_warmup, n_outlier,
        duration_s, mean_s, sd_s, cv (of the kept strides), plus pattern extras.
    problems : list of str
        Mapping inconsistencies (raised as MappingError when ``mapping_check="error"``).
    """
    if mapping_check not in ("error", "warn"):
        raise ValueError(f"mapping_check must be 'error' or 'warn', got {mapping_check!r}")
    infos = discover_records(paths, pattern=pattern, design=design,
                             expected_records=expected_records)
    stride_frames, rows = [], []
    for info in infos:
        time, interval, fmt = read_record(Path(root) / info.path, header_lines=header_lines,
                                          wfdb_annotation=wfdb_annotation,
                                          min_strides=min_strides)
        reasons = clean_reasons(time, interval, skip_seconds=skip_seconds, max_dev=max_dev,
                                method=method)
        kept = reasons == "kept"
        if kept.sum() < min_strides:
            raise DataError(f"{info.path}: only {kept.sum()} strides left after cleaning, "
                            f"fewer than min_strides={min_strides}")
        stride_frames.append(pd.DataFrame({
            "database": database, "record": info.record, "subject": info.subject,
            "pace": info.pace, "metronome": info.metronome, "stride": np.arange(time.size),
            "time_s": time, "interval_s": interval, "kept": kept, "reason": reasons}))
        k = interval[kept]
        rows.append({"database": database, "record": info.record, "subject": info.subject,
                     "pace": info.pace, "metronome": info.metronome, "file": info.path,
                     "format": fmt, "n_raw": time.size, "n_kept": int(kept.sum()),
                     "n_warmup": int((reasons == "warmup").sum()),
                     "n_outlier": int((reasons == "outlier").sum()),
                     "duration_s": float(time[-1] - time[0] + interval[0]),
                     "mean_s": float(k.mean()), "sd_s": float(k.std(ddof=1)),
                     "cv": float(k.std(ddof=1) / k.mean()), **info.extra})
    records = pd.DataFrame(rows)
    order = {p: i for i, p in enumerate(PACES)}
    records = records.assign(_s=pd.to_numeric(records.subject, errors="coerce"),
                             _p=records.pace.map(order))
    records = records.sort_values(["metronome", "_s", "subject", "_p"]).drop(columns=["_s", "_p"])
    records = records.reset_index(drop=True)
    strides = pd.concat(stride_frames, ignore_index=True)
    strides["record"] = pd.Categorical(strides["record"], categories=records["record"])
    strides = strides.sort_values(["record", "stride"]).reset_index(drop=True)
    strides["record"] = strides["record"].astype(str)
    problems = check_mapping(records, length_ratio=length_ratio) if design == "pace" else []
    if problems and mapping_check == "error":
        raise MappingError(
            "the file-to-condition mapping disagrees with the content:\n  "
            + "\n  ".join(problems)
            + "\nFix record_pattern, or set mapping_check=warn if the data really are so.")
    return strides, records, problems


def qc_report(records: pd.DataFrame, problems: Sequence[str], *,
              params: Mapping[str, object]) -> str:
    """Render a Markdown QC report of the records table: what cleaning removed, and why."""
    tot = records[["n_raw", "n_kept", "n_warmup", "n_outlier"]].sum()
    lines = [
        f"# QC report: {records['database'].iloc[0]}", "",
        f"{len(records)} records, {tot.n_raw} raw strides, {tot.n_kept} kept "
        f"({100 * tot.n_kept / tot.n_raw:.1f} %): {tot.n_warmup} in the first "
        f"{params.get('clean_skip_seconds')} s, {tot.n_outlier} outliers farther than "
        f"{params.get('clean_max_sd')} spreads ({params.get('clean_method')}) from the median.",
        "", "## Mapping check", "",
    ]
    lines += [f"- {p}" for p in problems] or ["Consistent: per subject, mean stride slow > "
                                              "normal > fast, and metronome walks are about "
                                              "half as long as free walks."]
    lines += ["", "## Records", "",
              "| record | file | format | raw | kept | warm-up | outliers | mean (s) | CV |",
              "|---|---|---|---|---|---|---|---|---|"]
    lines += [f"| {r.record} | {r.file} | {r.format} | {r.n_raw} | {r.n_kept} | {r.n_warmup} "
              f"| {r.n_outlier} | {r.mean_s:.3f} | {r.cv:.3f} |" for r in records.itertuples()]
    lines += ["", "## Settings", ""] + [f"- {k}: `{v}`" for k, v in sorted(params.items())]
    return "\n".join(lines) + "\n"
