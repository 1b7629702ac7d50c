"""Reading stride files: two-column text, one-column text and WFDB stride annotations.

A record is one walk of one subject: a series of heel-strike times and stride intervals
(seconds). Files come as

- two-column text: time of the heel strike that ends the stride, stride interval;
- one-column text: stride intervals (times are their cumulative sum);
- WFDB: a header (``.hea``) with a stride annotation file (``.str`` by default), one
  annotation per heel strike; read with :mod:`wfdb`.

The format is detected per file (docs/method.md §1). Every reader validates what it read
and raises :class:`DataError` naming the file, the line and the fix.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["FORMATS", "TEXT_SUFFIXES", "TIME_TOLERANCE", "DataError", "parse_stride_text",
           "read_record",
           "record_files", "validate_series"]

TEXT_SUFFIXES = (".txt", ".csv", ".tsv", ".dat", "")
#: Stride file formats a sample sheet may name (its ``format`` column; empty = detect).
FORMATS = ("text", "wfdb")
#: Default agreement (s) between a two-column file's times and its intervals.
TIME_TOLERANCE = 0.01


class DataError(ValueError):
    """A stride file is malformed; the message names the file, the line and the fix."""


def parse_stride_text(text: str, *, source: str, header_lines: int = 0,
                      tolerance: float = TIME_TOLERANCE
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
        Leading lines to skip (0 for PhysioNet's gait databases). A UTF-8 byte-order mark
        is not a line: it is dropped.
    tolerance : float
        Two-column files: each heel-strike time must follow the previous one by the
        stride interval, within this many seconds (PhysioNet's files agree to 1e-4 s).

    Returns
    -------
    time_s, interval_s : ndarray, shape (n,)
        Heel-strike time ending each stride, and the stride interval, in seconds.

    Raises
    ------
    DataError
        Naming the file and line of a non-numeric field, a wrong field count, or a NaN.
    """
    text = text.removeprefix("\ufeff")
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
    if ncol == 2:
        gap = np.abs(np.diff(time) - interval[1:])
        bad = np.flatnonzero(gap > tolerance)
        if bad.size:
            i = bad[0] + 1
            raise DataError(
                f"{source}, line {lines[i]}: the time {time[i]:g} s is {time[i] - time[i - 1]:g} "
                f"s after the previous heel strike, but the stride interval is "
                f"{interval[i]:g} s (they differ by more than time_tolerance={tolerance:g} "
                "s): the columns disagree; fix the file, or raise time_tolerance")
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
                min_strides: int = 1, tolerance: float = TIME_TOLERANCE, fmt: str = ""
                ) -> tuple[NDArray[np.float64], NDArray[np.float64], str]:
    """Read one record file, detecting its format unless ``fmt`` (one of :data:`FORMATS`)
    names it.

    Returns
    -------
    time_s, interval_s : ndarray
    format : {"text-2col", "text-1col", "wfdb"}
    """
    path = Path(path)
    if fmt and fmt not in FORMATS:
        raise DataError(f"{path}: unknown format {fmt!r}; known: {', '.join(FORMATS)}")
    if fmt == "wfdb" and path.suffix != ".hea":
        raise DataError(f"{path}: format wfdb needs the record's .hea header as its path")
    if path.suffix == ".hea":
        time, interval = _read_wfdb(path.with_suffix(""), wfdb_annotation)
        fmt = "wfdb"
    else:
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError as err:
            raise DataError(f"{path}: not a text file ({err}); is it a WFDB record without "
                            "its .hea header?") from err
        time, interval = parse_stride_text(text, source=str(path), header_lines=header_lines,
                                           tolerance=tolerance)
        fmt = f"text-{_text_columns(text, header_lines)}col"
    validate_series(time, interval, source=str(path), min_strides=min_strides)
    return time, interval, fmt


def record_files(file: str, fmt: str, wfdb_annotation: str = "str") -> list[str]:
    """The files a record is read from: the file itself, and a WFDB header's annotation.

    Examples
    --------
    >>> record_files("data/2ms.hea", "wfdb")
    ['data/2ms.hea', 'data/2ms.str']
    """
    if fmt == "wfdb":
        return [file, f"{file.removesuffix('.hea')}.{wfdb_annotation}"]
    return [file]
