"""Reading stride files: two-column text, one-column text, WFDB stride annotations and
gaitndd's 13-column ``.ts`` files.

A record is one walk of one subject: a series of heel-strike times and stride intervals
(seconds). Files come as

- two-column text: time of the heel strike that ends the stride, stride interval;
- one-column text: stride intervals (times are their cumulative sum);
- WFDB: a header (``.hea``) with a stride annotation file (``.str`` by default), one
  annotation per heel strike; read with :mod:`wfdb`;
- ``ndd``: PhysioNet gaitndd's ``.ts`` files, one stride per line in the 13 columns of
  :data:`NDD_COLUMNS` (elapsed time, then left and right stride, swing, stance and double
  support intervals); the left foot's stride interval is read, timed by the first column
  (:func:`parse_ndd_text`).

The format is detected per file (docs/method.md §1). Every reader validates what it read
and raises :class:`DataError` naming the file, the line and the fix.
"""

from __future__ import annotations

import importlib
import re
from collections.abc import Callable
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gaitfractal.settings import RecordSettings
from gaitfractal.vocabulary import FORMATS

#: The WFDB reader's module, loaded when a WFDB record is read (it imports ``wfdb``, which
#: only WFDB databases need, at its top).
_WFDB = "gaitfractal.data._wfdb"

__all__ = ["FORMATS", "NDD_COLUMNS", "NDD_SIDES", "NDD_SUFFIX", "TEXT_SUFFIXES",
           "TIME_TOLERANCE", "DataError", "header_count", "parse_ndd_text", "parse_stride_text",
           "read_record", "record_files", "validate_series"]

TEXT_SUFFIXES = (".txt", ".csv", ".tsv", ".dat", "")
#: Suffix of gaitndd's stride files (read as format ``ndd`` unless the sheet says otherwise).
NDD_SUFFIX = ".ts"
#: The columns of a gaitndd ``.ts`` file, in order, as PhysioNet's description lists them.
NDD_COLUMNS = ("elapsed time (s)", "left stride interval (s)", "right stride interval (s)",
               "left swing interval (s)", "right swing interval (s)",
               "left swing interval (% of stride)", "right swing interval (% of stride)",
               "left stance interval (s)", "right stance interval (s)",
               "left stance interval (% of stride)", "right stance interval (% of stride)",
               "double support interval (s)", "double support interval (% of stride)")
#: Which foot's stride interval an ``ndd`` file gives, and its column (0-based): the left
#: one by default, the foot whose heel strikes the elapsed time follows.
NDD_SIDES = {"left": 1, "right": 2}
#: The configured defaults of reading a record (config ``text_header_lines``, ...).
_RECORDS = RecordSettings()
#: Default agreement (s) between a two-column file's times and its intervals (config
#: ``time_tolerance``).
TIME_TOLERANCE = _RECORDS.time_tolerance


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
        At most this many lines that are not numeric, before the first numeric line, are
        a header and skipped (0 for PhysioNet's gait databases); a numeric line is never
        skipped. A UTF-8 byte-order mark is not a line: it is dropped.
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
    first: list[int] = []

    def columns(lineno: int, n: int) -> None:
        if not first:
            first.append(n)
            if n not in (1, 2):
                raise DataError(f"{source}, line {lineno}: {n} columns; expected 1 "
                                "(interval) or 2 (time, interval)")
        elif n != first[0]:
            raise DataError(f"{source}, line {lineno}: {n} fields, but the file "
                            f"started with {first[0]}")

    arr, lines = _numeric_lines(text, source=source, header_lines=header_lines,
                                check_fields=columns)
    ncol = arr.shape[1]
    if ncol == 1:
        interval = arr[:, 0]
        validate_series(np.arange(interval.size), interval, source=source, lines=lines)
        time = np.cumsum(interval)
        i = _first_gap(time, interval, tolerance)
        if i is not None:  # a huge interval: the summed times can no longer resolve strides
            j = int(np.argmax(interval[:i]))
            raise DataError(f"{source}, line {lines[j]}: stride interval {interval[j]:g} s is "
                            "too long to be a stride (the heel-strike times summed from the "
                            f"intervals cannot resolve the strides after it, from line "
                            f"{lines[i]}); fix or remove the line")
    else:
        time, interval = arr[:, 0], arr[:, 1]
    validate_series(time, interval, source=source, lines=lines)
    if ncol == 2:
        i = _first_gap(time, interval, tolerance)
        if i is not None:
            raise DataError(
                f"{source}, line {lines[i]}: the time {time[i]:g} s is {time[i] - time[i - 1]:g} "
                f"s after the previous heel strike, but the stride interval is "
                f"{interval[i]:g} s (they differ by more than time_tolerance={tolerance:g} "
                "s): the columns disagree; fix the file, or raise time_tolerance")
    return time, interval


def parse_ndd_text(text: str, *, source: str, header_lines: int = 0,
                   tolerance: float = TIME_TOLERANCE, side: str = "left"
                   ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Parse a gaitndd ``.ts`` file: 13 numeric columns per stride (:data:`NDD_COLUMNS`).

    Parameters
    ----------
    text : str
        File content; fields separated by whitespace or tabs (commas and semicolons are
        accepted too); blank lines and lines starting with ``#`` are ignored.
    source : str
        File name for error messages.
    header_lines : int
        At most this many non-numeric lines before the first numeric one are skipped
        (none in the documented layout).
    tolerance : float
        Each elapsed time must follow the previous one by the row's *left* stride
        interval, within this many seconds: the check that the columns are the
        documented ones, whichever foot is read.
    side : {"left", "right"}
        Whose stride interval is returned (:data:`NDD_SIDES`). The times are the elapsed
        times of the rows either way.

    Returns
    -------
    time_s, interval_s : ndarray, shape (n,)
        Elapsed time at the end of each stride, and the chosen foot's stride interval (s).

    Raises
    ------
    DataError
        Naming the file and line of a line without 13 numeric fields, a NaN, a
        non-positive interval, times that do not increase, or times that disagree with
        the left stride intervals.

    Examples
    --------
    >>> row = "\\t".join(["{:.4f}"] * 13)
    >>> lines = [row.format(t, x, x + 0.01, *[0.4] * 10) for t, x in
    ...          [(1.2, 1.2), (2.3, 1.1), (3.5, 1.2)]]
    >>> t, x = parse_ndd_text("\\n".join(lines), source="als1.ts")
    >>> x.tolist(), t.tolist()
    ([1.2, 1.1, 1.2], [1.2, 2.3, 3.5])
    >>> parse_ndd_text("1.0\\t1.0\\n", source="y1-23-si.txt")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    gaitfractal.data.formats.DataError: y1-23-si.txt, line 1: 2 fields; a gaitndd .ts ...
    """
    if side not in NDD_SIDES:
        raise ValueError(f"side must be one of {sorted(NDD_SIDES)}, got {side!r}")

    def thirteen(lineno: int, n: int) -> None:
        if n != len(NDD_COLUMNS):
            raise DataError(f"{source}, line {lineno}: {n} fields; a gaitndd .ts line has "
                            f"{len(NDD_COLUMNS)} (elapsed time, left/right stride, swing "
                            "and stance intervals, double support); is this file another "
                            "database's?")

    arr, lines = _numeric_lines(text, source=source, header_lines=header_lines,
                                check_fields=thirteen)
    time, left = arr[:, 0], arr[:, NDD_SIDES["left"]]
    interval = arr[:, NDD_SIDES[side]]
    validate_series(time, left, source=source, lines=lines)
    validate_series(time, interval, source=source, lines=lines)
    i = _first_gap(time, left, tolerance)
    if i is not None:
        raise DataError(
            f"{source}, line {lines[i]}: the elapsed time {time[i]:g} s is "
            f"{time[i] - time[i - 1]:g} s after the previous line's, but the left stride "
            f"interval (column 2) is {left[i]:g} s (they differ by more than "
            f"time_tolerance={tolerance:g} s): the columns are not the documented ones, or "
            "strides are missing; fix the file, or raise time_tolerance")
    return time, interval


def _first_gap(time: NDArray, interval: NDArray, tolerance: float) -> int | None:
    """The first row whose time is not the previous row's plus its interval (within
    ``tolerance`` s), or None."""
    bad = np.flatnonzero(np.abs(np.diff(time) - interval[1:]) > tolerance)
    return int(bad[0]) + 1 if bad.size else None


def _numeric_lines(text: str, *, source: str, header_lines: int,
                   check_fields: Callable[[int, int], None]
                   ) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """The numeric rows of a stride text and their line numbers.

    Up to ``header_lines`` lines that are not numeric and come before the first numeric
    line are a header and skipped (a numeric line is never skipped: a file without a
    header loses no stride); blank lines and ``#`` lines are skipped; fields are
    separated by whitespace, commas or semicolons; ``check_fields(lineno, n_fields)``
    refuses a line with the wrong number of fields. A UTF-8 byte-order mark is dropped.
    """
    rows: list[list[float]] = []
    lines: list[int] = []
    skipped = 0
    for lineno, line in enumerate(text.removeprefix("\ufeff").splitlines(), start=1):
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        fields = re.split(r"[\s,;]+", stripped)
        try:
            values = [float(f) for f in fields]
        except ValueError:
            if not rows and skipped < header_lines:  # a header: before the first number
                skipped += 1
                continue
            hint = ("it looks like a header: set text_header_lines=1 (only lines before the "
                    "first numeric line that are not numbers are skipped, so files without "
                    "a header keep every stride)" if not rows else "fix or remove the line")
            raise DataError(f"{source}, line {lineno}: non-numeric field in {line!r}; "
                            f"{hint}") from None
        check_fields(lineno, len(values))
        if not all(np.isfinite(values)):
            raise DataError(f"{source}, line {lineno}: NaN or infinite value in {line!r}")
        rows.append(values)
        lines.append(lineno)
    if not rows:
        raise DataError(f"{source}: no stride data found")
    return np.asarray(rows, dtype=float), np.asarray(lines)


def _data_lines(text: str, header_lines: int) -> list[str]:
    """The lines of a stride text after its header (:func:`header_count`), blank and ``#``
    lines dropped."""
    out = [ln.strip() for ln in text.removeprefix("\ufeff").splitlines()]
    out = [ln for ln in out if ln and not ln.startswith("#")]
    return out[header_count(text, header_lines):]


def header_count(text: str, header_lines: int) -> int:
    """How many header lines a stride text has: its lines that are not numeric before
    the first numeric one, at most ``header_lines`` (config ``text_header_lines``; blank
    and ``#`` lines are not counted).

    Examples
    --------
    >>> header_count("time,interval\\n1.1,1.1\\n2.2,1.1\\n", 1)
    1
    >>> header_count("1.1,1.1\\n2.2,1.1\\n", 1)  # no header: no stride is lost
    0
    """
    n = 0
    for line in text.removeprefix("\ufeff").splitlines():
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        try:
            [float(f) for f in re.split(r"[\s,;]+", stripped)]
        except ValueError:
            if n < header_lines:
                n += 1
                continue
        break
    return n


def _text_columns(text: str, header_lines: int) -> int:
    lines = _data_lines(text, header_lines)
    return len(re.split(r"[\s,;]+", lines[0])) if lines else 0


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


def read_record(path: str | Path, settings: RecordSettings = _RECORDS, *,
                min_strides: int = 1, fmt: str = "", ndd_side: str = "left"
                ) -> tuple[NDArray[np.float64], NDArray[np.float64], str]:
    """Read one record file, detecting its format unless ``fmt`` (one of :data:`FORMATS`)
    names it.

    Detection: a ``.hea`` path is a WFDB record; a ``.ts`` path (:data:`NDD_SUFFIX`), or a
    text file whose first data line has the 13 fields of :data:`NDD_COLUMNS`, is a
    gaitndd file (``ndd``, the ``ndd_side`` foot's stride interval); any other text file
    has one or two columns. ``settings`` gives the header lines of a text file
    (``text_header_lines``), the WFDB annotation's extension (``wfdb_annotation``) and the
    agreement of a two-column file's times with its intervals (``time_tolerance``);
    ``min_strides`` is the reader's own floor (the pipeline passes the configured one).

    Returns
    -------
    time_s, interval_s : ndarray
    format : {"text-2col", "text-1col", "wfdb", "ndd"}

    Raises
    ------
    DataError
        An unknown format, a path that cannot hold the named format, or a file the
        reader refuses (naming the file, the line and the fix).
    """
    path = Path(path)
    header_lines, tolerance = settings.text_header_lines, settings.time_tolerance
    wfdb_annotation = settings.wfdb_annotation
    if fmt and fmt not in FORMATS:
        raise DataError(f"{path}: unknown format {fmt!r}; known: {', '.join(FORMATS)}")
    if fmt == "wfdb" and path.suffix != ".hea":
        raise DataError(f"{path}: format wfdb needs the record's .hea header as its path")
    if fmt in ("text", "ndd") and path.suffix == ".hea":
        raise DataError(f"{path}: a WFDB header cannot be read as format {fmt}; give the "
                        "stride text file as the path, or format wfdb")
    if path.suffix == ".hea":
        time, interval = importlib.import_module(_WFDB).read_wfdb(path.with_suffix(""),
                                                                       wfdb_annotation)
        fmt = "wfdb"
    else:
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError as err:
            raise DataError(f"{path}: not a text file ({err}); is it a WFDB record without "
                            "its .hea header?") from err
        if not fmt:
            ndd = (path.suffix == NDD_SUFFIX
                   or _text_columns(text, header_lines) == len(NDD_COLUMNS))
            fmt = "ndd" if ndd else "text"
        if fmt == "ndd":
            time, interval = parse_ndd_text(text, source=str(path), header_lines=header_lines,
                                            tolerance=tolerance, side=ndd_side)
        else:
            time, interval = parse_stride_text(text, source=str(path),
                                               header_lines=header_lines, tolerance=tolerance)
            fmt = f"text-{_text_columns(text, header_lines)}col"
    validate_series(time, interval, source=str(path), min_strides=min_strides)
    return time, interval, fmt


def record_files(file: str, fmt: str, wfdb_annotation: str) -> list[str]:
    """The files a record is read from: the file itself, and a WFDB header's annotation
    (extension ``wfdb_annotation``, config ``wfdb_annotation``).

    Examples
    --------
    >>> record_files("data/2ms.hea", "wfdb", "str")
    ['data/2ms.hea', 'data/2ms.str']
    """
    if fmt == "wfdb":
        return [file, f"{file.removesuffix('.hea')}.{wfdb_annotation}"]
    return [file]
