"""The sample sheet: one row per record, the cohort's design read from it.

A sample sheet (``config/samples.tsv``, config key ``samples``) is a tab-separated table,
the Snakemake-workflow convention for saying which files are which samples. Its columns:

==============  ========  ================================================================
column          required  meaning
==============  ========  ================================================================
``record``      yes       the record's id (letters, digits, ``_ . + -``; names its outputs)
``path``        yes       the stride file, relative to the data directory (``data_dir``)
``subject``     yes       who walked (records of one subject are not independent)
``group``       yes       free text, e.g. ``young``, ``PD``, ``age 3-5``
``pace``        no        ``slow``, ``normal`` or ``fast`` (empty: the subject's own pace)
``metronome``   no        ``true`` / ``false`` (empty: free walking)
``format``      no        a stride file format of :data:`~gaitfractal.data.formats.FORMATS`
                          (empty: detected from the file)
others          no        covariates (``age_years``, ``sex``, ...): numeric where every
                          value is a number, text otherwise
==============  ========  ================================================================

The sheet is checked against its schema (``workflow/schemas/samples.schema.yaml``) row by
row; every problem is reported with its line, record and column (:class:`SheetError`).
The built-in databases *generate* their sheet from their file names and content
(:mod:`~gaitfractal.data.mapping`); ``database: local`` takes a hand-written one
(docs/method.md §1).

The design (:func:`sheet_design`) follows from the sheet: paces or metronome walks make
the paper's pace x metronome design; otherwise each group is one condition, optionally
split further into bands of a continuous covariate (:func:`covariate_bands`).

Examples
--------
>>> sheet = parse_sheet("record\\tpath\\tsubject\\tgroup\\n"
...                     "a\\ta.txt\\t1\\tPD\\nb\\tb.txt\\t2\\tcontrol\\n", source="s.tsv")
>>> sheet_design(sheet).kind, sheet_design(sheet).groups
('groups', ('PD', 'control'))
>>> list(sheet.columns[:6])
['record', 'path', 'subject', 'group', 'pace', 'metronome']
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path, PurePosixPath
from typing import Any, Literal

import jsonschema
import numpy as np
import pandas as pd

from gaitfractal.conditions import PACES, Condition
from gaitfractal.settings import SampleSettings
from gaitfractal.vocabulary import FORMATS

#: The configured defaults of the sheet and its bands (config ``samples``, ``band_*``).
_SAMPLES = SampleSettings()

__all__ = [
    "DESIGN_KINDS",
    "REQUIRED_COLUMNS",
    "SHEET_COLUMNS",
    "Design",
    "SheetError",
    "band_labels",
    "check_sheet",
    "condition_labels",
    "covariate_bands",
    "format_sheet",
    "parse_sheet",
    "read_sheet",
    "sheet_design",
]

#: The sheet's own columns, in the order a generated sheet writes them.
SHEET_COLUMNS = ("record", "path", "subject", "group", "pace", "metronome", "format")
#: Columns every sheet must have.
REQUIRED_COLUMNS = ("record", "path", "subject", "group")
#: Designs a sheet can have: the paper's paces, one condition per group, or a single group.
DESIGN_KINDS = ("pace", "groups", "single")

_TRUE = {"true", "yes", "1", "t", "y"}
_FALSE = {"false", "no", "0", "f", "n"}


class SheetError(ValueError):
    """A sample sheet is malformed; the message names the sheet, line, record and fix."""


def _where(source: str, line: int, record: str | None = None) -> str:
    rec = f" (record {record!r})" if record else ""
    return f"{source}, line {line}{rec}"


def parse_sheet(text: str, *, source: str,
                schema: Mapping[str, Any] | None = None) -> pd.DataFrame:
    """Parse and check the text of a sample sheet (no file access).

    Parameters
    ----------
    text : str
        Tab-separated, a header line first; blank lines and lines starting with ``#``
        are ignored.
    source : str
        The sheet's name for messages.
    schema : mapping, optional
        JSON schema of one row (``workflow/schemas/samples.schema.yaml``): each row,
        with values converted to the types the schema declares, is validated against it.

    Returns
    -------
    DataFrame
        One row per record: the :data:`SHEET_COLUMNS` (``pace`` ``""`` where unstated,
        ``metronome`` bool, ``format`` ``""`` for detection) then the covariates, numeric
        where every value is a number. The attribute ``attrs["lines"]`` maps each row to
        its line in the sheet.

    Raises
    ------
    SheetError
        Listing every problem: missing columns, a wrong field count, an empty required
        field, a bad pace, metronome or format, a value the schema refuses, duplicate
        records or paths, a path that leaves the data directory.
    """
    lines = [(i, ln.rstrip("\r\n")) for i, ln in
             enumerate(text.removeprefix("\ufeff").splitlines(), start=1)]
    lines = [(i, ln) for i, ln in lines if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise SheetError(f"{source}: empty; it needs a header line ({', '.join(SHEET_COLUMNS)}) "
                         "and one row per record")
    header_line, header = lines[0]
    columns = [c.strip() for c in header.split("\t")]
    problems = []
    missing = [c for c in REQUIRED_COLUMNS if c not in columns]
    if missing:
        raise SheetError(f"{source}, line {header_line}: no column {', '.join(missing)}; the "
                         f"header needs {', '.join(REQUIRED_COLUMNS)} (tab-separated), and "
                         f"has {columns}")
    dup = sorted({c for c in columns if columns.count(c) > 1})
    if dup or "" in columns:
        raise SheetError(f"{source}, line {header_line}: "
                         + (f"column {dup[0]!r} appears twice" if dup else "an empty column name")
                         + "; give every column one unique name")
    rows, where = [], []
    for lineno, line in lines[1:]:
        fields = [f.strip() for f in line.split("\t")]
        if len(fields) != len(columns):
            problems.append(f"{_where(source, lineno)}: {len(fields)} tab-separated fields, "
                            f"the header has {len(columns)}")
            continue
        rows.append(dict(zip(columns, fields, strict=True)))
        where.append(lineno)
    if not rows and not problems:
        raise SheetError(f"{source}: a header but no records; add one row per record")
    declared = dict((schema or {}).get("properties", {}))
    out = []
    for lineno, row in zip(where, rows, strict=True):
        at = _where(source, lineno, row.get("record"))
        for col in REQUIRED_COLUMNS:
            if not row[col]:
                problems.append(f"{at}: column {col} is empty")
        typed, bad = _typed_row(row, declared)
        problems += [f"{at}: {b}" for b in bad.values()]
        if schema is not None:  # the other columns' problems too, not only the first kind
            problems += [f"{at}: {p}" for p in _schema_problems(typed, schema, skip=set(bad))]
        problems += [f"{at}: {p}" for p in _path_problems(row["path"])]
        out.append(typed)
    problems += _duplicates(out, where, source)
    if problems:
        raise SheetError(f"{source}: {len(problems)} problem(s):\n  " + "\n  ".join(problems)
                         + "\nFix these rows (docs/method.md §1 describes the columns).")
    sheet = pd.DataFrame(out)
    for col in SHEET_COLUMNS:
        if col not in sheet.columns:
            sheet[col] = False if col == "metronome" else ""
    covariates = [c for c in sheet.columns if c not in SHEET_COLUMNS]
    sheet = sheet[[*SHEET_COLUMNS, *covariates]]
    for col in covariates:
        if col in declared:
            continue
        numeric = pd.to_numeric(sheet[col].replace("", np.nan), errors="coerce")
        if numeric.notna().sum() == (sheet[col] != "").sum():
            sheet[col] = numeric
    sheet["metronome"] = sheet["metronome"].astype(bool)
    sheet.attrs["lines"] = dict(zip(sheet["record"], where, strict=True))
    return sheet


def _typed_row(row: Mapping[str, str], declared: Mapping[str, Any]
               ) -> tuple[dict[str, Any], dict[str, str]]:
    """The row with values converted to the declared types, and the problem of each
    column that fails (its vocabulary or its type)."""
    out: dict[str, Any] = dict(row)
    bad: dict[str, str] = {}
    pace = row.get("pace", "")
    if pace and pace not in PACES:
        bad["pace"] = f"column pace: {pace!r} is not one of {', '.join(PACES)} (or empty)"
    met = row.get("metronome", "").lower()
    if met in _TRUE or met in _FALSE or not met:
        out["metronome"] = met in _TRUE
    else:
        bad["metronome"] = (f"column metronome: {row['metronome']!r} is not true or false "
                            "(or empty)")
    fmt = row.get("format", "")
    if fmt and fmt not in FORMATS:
        bad["format"] = (f"column format: unknown format {fmt!r}; known: {', '.join(FORMATS)} "
                         "(or empty to detect it)")
    for col, spec in declared.items():
        if col in SHEET_COLUMNS or col not in row:
            continue
        types = spec.get("type", "string")
        types = [types] if isinstance(types, str) else list(types)
        value = row[col]
        if value == "":
            out[col] = None
        elif "number" in types or "integer" in types:
            try:
                out[col] = float(value)
            except ValueError:
                bad[col] = (f"column {col}: {value!r} is not a number (the schema declares "
                            f"{col} numeric)")
                continue
            if "integer" in types and "number" not in types and not out[col].is_integer():
                bad[col] = f"column {col}: {value!r} is not a whole number"
    return out, bad


def _schema_problems(row: Mapping[str, Any], schema: Mapping[str, Any], *,
                     skip: set[str] = frozenset()) -> list[str]:
    """The schema's problems with a typed row, but for the columns in ``skip`` (already
    refused for their type or vocabulary)."""
    validator = jsonschema.Draft202012Validator(schema)
    out = []
    for err in sorted(validator.iter_errors({k: v for k, v in row.items() if k not in skip}),
                      key=lambda e: list(e.path)):
        col = ".".join(str(p) for p in err.path) or "row"
        out.append(f"column {col}: {err.message}")
    return out


def _path_problems(path: str) -> list[str]:
    if not path:
        return []
    p = PurePosixPath(path.replace("\\", "/"))
    if p.is_absolute() or re.match(r"^[A-Za-z]:", path):
        return [f"column path: {path!r} is absolute; give it relative to data_dir"]
    if ".." in p.parts:
        return [f"column path: {path!r} leaves data_dir (..); give it relative to data_dir"]
    return []


def _duplicates(rows: Sequence[Mapping[str, Any]], where: Sequence[int], source: str
                ) -> list[str]:
    out = []
    for col in ("record", "path"):
        first: dict[str, int] = {}
        for row, lineno in zip(rows, where, strict=True):
            value = row.get(col)
            if not value:
                continue
            if value in first:
                what = "record id" if col == "record" else "path (one file, two records)"
                out.append(f"{_where(source, lineno, row.get('record'))}: duplicate {what} "
                           f"{value!r}, first on line {first[value]}")
            else:
                first[value] = lineno
    return out


def check_sheet(sheet: pd.DataFrame, data_dir: str | Path, *, source: str) -> None:
    """Check that every record's file exists under ``data_dir``, and is there: a symbolic
    link (of the file or of a folder on its path) whose target leaves ``data_dir`` is
    refused; one that stays inside it is followed.

    Raises
    ------
    SheetError
        Naming each row whose file is missing or leaves ``data_dir``, and the folder.
    """
    root = Path(data_dir)
    if not root.is_dir():
        raise SheetError(f"data_dir {str(root)!r} is not a folder; set data_dir to the folder "
                         f"the paths of {source} are relative to")
    lines = sheet.attrs.get("lines", {})
    real_root = root.resolve()
    problems = []
    for r in sheet.itertuples():
        at, path = _where(source, lines.get(r.record, 0), r.record), root / r.path
        if not path.is_file():
            problems.append(f"{at}: no file {r.path!r} in {root}")
        elif not path.resolve().is_relative_to(real_root):
            problems.append(f"{at}: {r.path!r} is a symbolic link to {path.resolve()}, outside "
                            f"data_dir {root}; copy the file into data_dir (or set data_dir "
                            "to a folder that holds it)")
    if problems:
        raise SheetError(f"{source}: {len(problems)} file problem(s):\n  "
                         + "\n  ".join(problems) + "\nFix the path column, or data_dir.")


def read_sheet(path: str | Path, *, schema: Mapping[str, Any] | None = None,
               data_dir: str | Path | None = None) -> pd.DataFrame:
    """Read a sample sheet (:func:`parse_sheet`); with ``data_dir``, check its files too."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SheetError(f"sample sheet {str(path)!r} not found; set samples to a "
                         "tab-separated sheet (docs/method.md §1)") from None
    except UnicodeDecodeError as err:
        raise SheetError(f"{path}: not UTF-8 text ({err}); save the sheet as UTF-8 "
                         "tab-separated text") from None
    sheet = parse_sheet(text, source=str(path), schema=schema)
    if data_dir is not None:
        check_sheet(sheet, data_dir, source=str(path))
    return sheet


def format_sheet(sheet: pd.DataFrame) -> str:
    """The sheet as tab-separated text, as :func:`parse_sheet` reads it back.

    Examples
    --------
    >>> s = parse_sheet("record\\tpath\\tsubject\\tgroup\\tage_years\\n"
    ...                 "a\\ta.txt\\t1\\tkids\\t3.5\\n", source="s")
    >>> format_sheet(s).splitlines()[1].split("\\t")
    ['a', 'a.txt', '1', 'kids', '', 'false', '', '3.5']
    """
    out = sheet.copy()
    out["metronome"] = np.where(out["metronome"].astype(bool), "true", "false")
    return out.to_csv(sep="\t", index=False, lineterminator="\n", na_rep="")


@dataclass(frozen=True)
class Design:
    """The design a sheet implies.

    Attributes
    ----------
    kind : {"pace", "groups", "single"}
        ``pace``: paces and/or metronome walks (the paper's design; one group);
        ``groups``: several groups, each one condition; ``single``: one group.
    groups : tuple of str
        The groups in order of first appearance.
    """

    kind: Literal["pace", "groups", "single"]
    groups: tuple[str, ...]


def sheet_design(sheet: pd.DataFrame) -> Design:
    """The design of a sheet (see :class:`Design`).

    Raises
    ------
    SheetError
        Several groups *and* several paces or metronome walks: that crossed design is not
        supported; run one sheet per group.
    """
    groups = tuple(dict.fromkeys(str(g) for g in sheet["group"]))
    paces = {p for p in sheet["pace"] if p}
    paced = len(paces) > 1 or bool(sheet["metronome"].any())
    if paced and len(groups) > 1:
        raise SheetError(f"the sheet has {len(groups)} groups ({', '.join(groups[:5])}) and "
                         "several paces or metronome walks; groups x pace designs are not "
                         "supported: run one sheet per group")
    if paced:
        return Design("pace", groups)
    return Design("groups" if len(groups) > 1 else "single", groups)


def covariate_bands(values: pd.Series | Sequence[float],
                    settings: SampleSettings = _SAMPLES) -> tuple[float, ...]:
    """Band edges of a continuous covariate: ``settings.band_edges``, or quantiles.

    Without edges, ``settings.band_count`` bands of about equal size (the covariate's
    quantiles), from its minimum to its maximum, to 2 decimals. Given edges must be
    increasing and cover every value.

    Examples
    --------
    >>> covariate_bands([3, 4, 5, 6, 7, 8, 9, 10, 11], SampleSettings(band_count=3))
    (3.0, 5.67, 8.33, 11.0)
    >>> covariate_bands([3, 12], SampleSettings(band_edges=(0, 6, 15)))
    (0.0, 6.0, 15.0)
    """
    edges, n_bands = settings.band_edges, settings.band_count
    x = np.asarray(pd.to_numeric(pd.Series(values), errors="coerce"), dtype=float)
    if x.size == 0 or not np.all(np.isfinite(x)):
        raise ValueError("the covariate has missing or non-numeric values; every record "
                         "needs one to be put in a band")
    if len(edges):
        e = np.asarray(edges, dtype=float)
        if e.size < 2 or np.any(np.diff(e) <= 0):
            raise ValueError(f"band edges must be at least two increasing numbers, got {edges}")
        if x.min() < e[0] or x.max() > e[-1]:
            raise ValueError(f"band edges {tuple(edges)} do not cover the covariate's range "
                             f"{x.min():g}..{x.max():g}; widen the first or last edge")
        return tuple(float(v) for v in e)
    if n_bands < 1:
        raise ValueError(f"n_bands must be >= 1, got {n_bands}")
    # quantiles to 2 decimals, the ends rounded outwards so that every value is covered
    q = np.round(np.quantile(x, np.linspace(0, 1, n_bands + 1)), 2)
    q[0], q[-1] = np.floor(x.min() * 100) / 100, np.ceil(x.max() * 100) / 100
    return tuple(float(v) for v in q)


def band_labels(values: pd.Series | Sequence[float], edges: Sequence[float], *,
                name: str) -> list[str]:
    """The band of each value, labelled ``"{name} lo-hi"`` (bands closed on the right,
    the first also on the left).

    Examples
    --------
    >>> band_labels([3, 5, 9], (3, 5, 10), name="age")
    ['age 3-5', 'age 3-5', 'age 5-10']
    """
    x = np.asarray(values, dtype=float)
    e = np.asarray(edges, dtype=float)
    idx = np.clip(np.searchsorted(e, x, side="left") - 1, 0, e.size - 2)
    return [f"{name} {e[i]:g}-{e[i + 1]:g}" for i in idx]


def condition_labels(table: pd.DataFrame, kind: str) -> list[str]:
    """The condition of each row of a records table under a design ``kind``.

    ``pace``: the paper's ``{pace}-{walk}`` label (a row without a pace walks at its
    normal pace); otherwise the row's ``band`` where the table has one (prefixed by its
    group when there are several groups), else its group.

    Examples
    --------
    >>> t = pd.DataFrame({"group": ["PD", "young"], "pace": ["", ""],
    ...                   "metronome": [False, False]})
    >>> condition_labels(t, "groups")
    ['PD', 'young']
    """
    if kind == "pace":
        return [Condition(p or "normal", m).label
                for p, m in zip(table["pace"], table["metronome"], strict=True)]
    if "band" in table.columns:
        several = table["group"].nunique() > 1
        return [f"{g}, {b}" if several else str(b)
                for g, b in zip(table["group"], table["band"], strict=True)]
    return [str(g) for g in table["group"]]
