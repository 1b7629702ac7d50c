"""The tidy tables of a database: one row per stride, one row per record, and QC.

:func:`build_tables` reads, maps, validates and cleans every record of a downloaded
database; :func:`gaitfractal.report.qc.qc_report` renders what the cleaning removed.
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from gaitfractal.conditions import pace_rank
from gaitfractal.data.cleaning import clean_series, implausible, robust_spread
from gaitfractal.data.databases import DATABASES, LOCAL, cleaning_for, preset
from gaitfractal.data.formats import DataError, header_count, read_record, record_files
from gaitfractal.data.mapping import (
    MappingError,
    check_content,
    check_mapping,
    content_error,
    preset_sheet,
)
from gaitfractal.data.physionet import read_manifest, sha256_file
from gaitfractal.data.samples import (
    SHEET_COLUMNS,
    band_labels,
    condition_labels,
    covariate_bands,
    sheet_design,
)
from gaitfractal.settings import CleaningSettings, RecordSettings, SampleSettings
from gaitfractal.vocabulary import MAPPING_CHECKS

__all__ = ["RECORD_COLUMNS", "RECORD_META", "build_tables", "check_record_files",
           "data_stamp", "design_bands", "expected_for", "holder_by_record",
           "pattern_for", "read_clean_record", "read_job_record", "record_covariates",
           "record_meta", "record_series", "sheet_for", "verify_files"]


#: The columns of a record that travel with its per-record results (``band`` only where
#: covariate bands are conditions).
RECORD_META = ("database", "record", "subject", "group", "pace", "metronome", "condition",
               "band")
#: The records table's own columns (the others are the sample sheet's covariates).
RECORD_COLUMNS = (*RECORD_META, "file", "format", "n_header", "n_raw", "n_kept", "n_warmup",
                  "n_outlier", "spread_floor", "n_short", "n_long", "duration_s", "mean_s",
                  "sd_s", "cv", "sha256")


def record_meta(row: Mapping[str, object] | pd.Series) -> dict[str, object]:
    """The :data:`RECORD_META` columns of one records-table row that it has.

    Examples
    --------
    >>> record_meta({"record": "1-slow-free", "subject": "1", "file": "1s.txt"})
    {'record': '1-slow-free', 'subject': '1'}
    """
    keys = row.index if isinstance(row, pd.Series) else row.keys()
    return {k: row[k] for k in RECORD_META if k in keys}


def record_covariates(records: pd.DataFrame) -> list[str]:
    """The covariate columns of a records table (from the sample sheet), in its order.

    Examples
    --------
    >>> record_covariates(pd.DataFrame(columns=["record", "group", "age_years", "cv"]))
    ['age_years']
    """
    return [c for c in records.columns if c not in RECORD_COLUMNS]


def pattern_for(database: str, settings: RecordSettings) -> str:
    """The record pattern in force: the configured one, or the database preset's."""
    return settings.record_pattern or str(preset(database)["record_pattern"])


def expected_for(database: str, settings: RecordSettings) -> int:
    """The number of records expected: the configured one, or the preset's."""
    return settings.expected_records or int(preset(database)["expected_records"])


def holder_by_record(tables: Iterable[pd.DataFrame]) -> dict[str, NDArray[np.float64]]:
    """Each record's local Hölder exponents from the Hölder stage's tables (columns
    record, position, h; one table per job, each holding one or more records), in the
    order the records appear; a record without exponents has no rows, and no entry.

    Examples
    --------
    >>> t = pd.DataFrame({"record": ["a", "a", "b"], "position": [3, 4, 3],
    ...                   "h": [0.1, 0.2, 0.3]})
    >>> {k: v.tolist() for k, v in holder_by_record([t, t.iloc[:0]]).items()}
    {'a': [0.1, 0.2], 'b': [0.3]}
    """
    out: dict[str, NDArray[np.float64]] = {}
    for table in tables:
        for record, rows in table.groupby("record", sort=False):
            out[str(record)] = rows["h"].to_numpy(float)
    return out


def record_series(strides: pd.DataFrame, record: str, *, kept_only: bool = True) -> NDArray:
    """Return one record's stride intervals from the tidy strides table."""
    rows = strides[strides["record"] == record]
    if rows.empty:
        raise KeyError(f"record {record!r} not in the strides table")
    if kept_only:
        rows = rows[rows["kept"]]
    return rows.sort_values("stride")["interval_s"].to_numpy()


def verify_files(root: str | Path, files: Sequence[str],
                 manifest: Mapping[str, Mapping[str, str]]) -> None:
    """Check files against the sha256 their download recorded in MANIFEST.tsv.

    Raises
    ------
    DataError
        Naming a file that is not in the manifest or whose content changed since it was
        downloaded and verified, and the fix.
    """
    for rel in files:
        row = manifest.get(rel)
        if row is None:
            raise DataError(f"{Path(root) / rel}: not in MANIFEST.tsv, so it was not verified "
                            "at download; run make refresh (snakemake refresh)")
        if sha256_file(Path(root) / rel) != row["sha256"]:
            raise DataError(f"{Path(root) / rel}: its content differs from the sha256 recorded "
                            "in MANIFEST.tsv when it was downloaded (edited or damaged since?); "
                            "run make refresh (snakemake refresh) to fetch it again")


def read_clean_record(root: str | Path, file: str, *,
                      settings: RecordSettings = RecordSettings(),
                      cleaning: CleaningSettings = CleaningSettings(),
                      manifest: Mapping[str, Mapping[str, str]] | None = None,
                      fmt: str = "") -> tuple[NDArray, NDArray, NDArray, str]:
    """Read one record as the records table does, and label its strides.

    With ``manifest``, its files are first verified (:func:`verify_files`).

    Returns
    -------
    time_s, interval_s : ndarray
    reasons : ndarray of str
        ``kept``, ``warmup`` or ``outlier`` per stride (:func:`clean_series`).
    format : str
        As :func:`~gaitfractal.data.read_record` detected it.
    """
    if manifest is not None:
        kind = fmt or ("wfdb" if file.endswith(".hea") else "text")
        verify_files(root, record_files(file, kind, settings.wfdb_annotation), manifest)
    time, interval, fmt = read_record(Path(root) / file, settings,
                                      min_strides=settings.min_strides, fmt=fmt)
    _, reasons = clean_series(interval, cleaning, time_s=time)
    kept = int((reasons == "kept").sum())
    if kept < settings.min_strides:
        raise DataError(f"{file}: only {kept} strides left after cleaning, "
                        f"fewer than min_strides={settings.min_strides}")
    return time, interval, reasons, fmt


def data_stamp(sheet_text: str, files: Mapping[str, str], *, sheet: str) -> dict[str, object]:
    """What data a results folder describes: its sample sheet and its files, by sha256.

    Parameters
    ----------
    sheet_text : str
        The run's sample sheet (``results/<database>/samples.tsv``).
    files : mapping
        Each record's file (relative to the data folder) and its sha256.
    sheet : str
        Where the sheet came from (the configured path, or the preset's name).

    Examples
    --------
    >>> s = data_stamp("record\\tpath\\n", {"a.txt": "00"}, sheet="s.tsv")
    >>> s["records"], s["sheet"], len(s["files_sha256"])
    (1, 's.tsv', 64)
    """
    listing = "".join(f"{path}\t{files[path]}\n" for path in sorted(files))
    return {"sheet": sheet, "sheet_sha256": hashlib.sha256(sheet_text.encode()).hexdigest(),
            "records": len(files),
            "files_sha256": hashlib.sha256(listing.encode()).hexdigest()}


def _header_lines(path: Path, fmt: str, settings: RecordSettings) -> int:
    """The header lines a text record's reader skipped (0 for WFDB)."""
    if fmt == "wfdb":
        return 0
    return header_count(path.read_text(encoding="utf-8"), settings.text_header_lines)


def check_record_files(root: str | Path, sheet: pd.DataFrame, *, source: str,
                       settings: RecordSettings = RecordSettings(),
                       cleaning: CleaningSettings = CleaningSettings()) -> list[str]:
    """Every problem of a sheet's files, in one pass: each record is read and cleaned as
    the records table reads it (:func:`read_clean_record`: format, header, values,
    times, length after cleaning), and each refusal is listed with the sheet's line and
    record (before any job runs, so that all bad files are fixed in one go).

    Returns
    -------
    list of str
        One line per bad file, empty when all are good.
    """
    lines = sheet.attrs.get("lines", {})
    out = []
    for r in sheet.itertuples():
        try:
            read_clean_record(root, r.path, settings=settings, cleaning=cleaning,
                              fmt=r.format)
        except DataError as err:
            out.append(f"{source}, line {lines.get(r.record, 0)} (record {r.record!r}): {err}")
    return out


def read_job_record(root: str | Path, files: Sequence[str | Path], *, database: str,
                    settings: RecordSettings = RecordSettings(),
                    cleaning: CleaningSettings = CleaningSettings(), fmt: str = "",
                    ) -> tuple[NDArray, NDArray, CleaningSettings]:
    """A record as a per-record job reads it: its raw files, verified and read.

    Parameters
    ----------
    root : path
        The data directory: a download folder (``data/raw/<database>/<version>``, with
        its MANIFEST.tsv, against which the files are verified), or a ``local`` sheet's
        ``data_dir``.
    files : sequence of path
        The record's files (the first is read; e.g. a WFDB header or a text file).
    database : str
        Selects the preset recorder rate when ``cleaning.recorder_hz`` is 0.
    settings, cleaning : RecordSettings, CleaningSettings
        As configured.
    fmt : str
        The sheet's format of the record ("" to detect it).

    Returns
    -------
    time_s, interval_s : ndarray
        The raw record (process it with :func:`gaitfractal.estimators.process`).
    cleaning : CleaningSettings
        The cleaning settings with the database's recorder rate.

    Raises
    ------
    DataError
        A file that fails its sha256 check, cannot be read, or is too short.
    """
    root = Path(root)
    cleaning = cleaning_for(database, cleaning)
    first = Path(files[0]).relative_to(root).as_posix()
    manifest = None if database == LOCAL else read_manifest(root / "MANIFEST.tsv")
    time, interval, _, _ = read_clean_record(root, first, settings=settings, cleaning=cleaning,
                                             manifest=manifest, fmt=fmt)
    return time, interval, cleaning


def build_tables(root: str | Path, sheet: pd.DataFrame, *, database: str,
                 settings: RecordSettings = RecordSettings(),
                 cleaning: CleaningSettings = CleaningSettings(),
                 manifest: Mapping[str, Mapping[str, str]] | None = None,
                 bands: SampleSettings | None = None, preset_checks: bool = False,
                 ) -> tuple[pd.DataFrame, pd.DataFrame, list[str]]:
    """Read, validate and clean every record of a sample sheet.

    Parameters
    ----------
    root : path
        The data directory (the sheet's paths are relative to it).
    sheet : DataFrame
        The sample sheet (:func:`~gaitfractal.data.samples.parse_sheet`, or the one a
        preset generates, :func:`~gaitfractal.data.mapping.preset_sheet`).
    database : str
        The database (``local`` for a hand-written sheet): names the records' rows.
    settings : RecordSettings
        Parsing settings, and what an inconsistent pace mapping does.
    cleaning : CleaningSettings
        The cleaning rule.
    manifest : mapping, optional
        MANIFEST.tsv rows of a download: every record's files are verified against them
        before parsing (a local sheet's files get their sha256 in the records table).
    bands : SampleSettings, optional
        The covariate bands of the design (:func:`design_bands`).
    preset_checks : bool
        The sheet is a built-in database's own guess (:func:`sheet_for`): check the
        records against its documented layout (:func:`~gaitfractal.data.mapping.
        check_content`). Otherwise a pace design's paces are still checked against the
        mean strides (:func:`~gaitfractal.data.mapping.check_mapping`).

    Returns
    -------
    strides : DataFrame
        One row per raw stride: database, record, subject, group, pace, metronome,
        condition, stride, time_s, interval_s, kept, reason.
    records : DataFrame
        One row per record: database, record, subject, group, pace, metronome, condition,
        [band,] file, format, n_raw, n_kept, n_warmup, n_outlier, n_short, n_long,
        duration_s, mean_s, sd_s, cv (of the kept strides), the sheet's covariates.
        A record without a pace walks at its own, ``normal``, pace.
    problems : list of str
        Content inconsistencies (raised as MappingError when ``mapping_check="error"``).
    """
    if settings.mapping_check not in MAPPING_CHECKS:
        raise ValueError(f"mapping_check must be {' or '.join(map(repr, MAPPING_CHECKS))}, "
                         f"got {settings.mapping_check!r}")
    design = sheet_design(sheet)
    covariates = [c for c in sheet.columns if c not in SHEET_COLUMNS]
    stride_frames, rows = [], []
    for row_in in sheet.to_dict("records"):
        info = SimpleNamespace(**{c: row_in[c] for c in SHEET_COLUMNS})
        time, interval, reasons, fmt = read_clean_record(
            root, info.path, settings=settings, cleaning=cleaning, manifest=manifest,
            fmt=info.format)
        kept = reasons == "kept"
        n_short, n_long = implausible(interval)
        pace = info.pace or "normal"
        ids = {"database": database, "record": info.record, "subject": str(info.subject),
               "group": info.group, "pace": pace, "metronome": bool(info.metronome)}
        stride_frames.append(pd.DataFrame({
            **ids, "stride": np.arange(time.size), "time_s": time, "interval_s": interval,
            "kept": kept, "reason": reasons}))
        k = interval[kept]
        _, floored = robust_spread(interval[reasons != "warmup"], cleaning)
        row = {**ids, "file": info.path, "format": fmt,
               "n_header": _header_lines(Path(root) / info.path, fmt, settings),
               "n_raw": time.size,
               "n_kept": int(kept.sum()), "n_warmup": int((reasons == "warmup").sum()),
               "n_outlier": int((reasons == "outlier").sum()), "spread_floor": floored,
               "n_short": n_short, "n_long": n_long,
               "duration_s": float(time[-1] - time[0] + interval[0]),
               "mean_s": float(k.mean()), "sd_s": float(k.std(ddof=1)),
               "cv": float(k.std(ddof=1) / k.mean()),
               **{c: row_in[c] for c in covariates}}
        if manifest is None:
            row["sha256"] = sha256_file(Path(root) / info.path)
        rows.append(row)
    records = pd.DataFrame(rows)
    covariate = (str(preset(database).get("bands", "")) if database in DATABASES else "")
    records = design_bands(records, bands, design=design.kind, covariate=covariate)
    # groups in the sheet's order, bands from the lowest, then walk, subject, pace
    band = (records.groupby("band")[bands.band_covariate or covariate].transform("min")
            if "band" in records else 0)
    records = records.assign(_g=records.group.map({g: i for i, g in enumerate(design.groups)}),
                             _b=band, _s=pd.to_numeric(records.subject, errors="coerce"),
                             _p=records.pace.map(pace_rank))
    records = records.sort_values(["_g", "_b", "metronome", "_s", "subject", "_p"],
                                  kind="stable")
    records = records.drop(columns=["_g", "_b", "_s", "_p"]).reset_index(drop=True)
    labels = condition_labels(records, design.kind)
    records.insert(records.columns.get_loc("metronome") + 1, "condition", labels)
    strides = pd.concat(stride_frames, ignore_index=True)
    strides.insert(strides.columns.get_loc("metronome") + 1, "condition",
                   strides["record"].map(dict(zip(records.record, labels, strict=True))))
    strides["record"] = pd.Categorical(strides["record"], categories=records["record"])
    strides = strides.sort_values(["record", "stride"]).reset_index(drop=True)
    strides["record"] = strides["record"].astype(str)
    if preset_checks and database in DATABASES:
        problems = check_content(database, records, settings)
    elif design.kind == "pace":
        problems = check_mapping(records, settings)
    else:
        problems = []
    if problems and settings.mapping_check == "error":
        if preset_checks and database in DATABASES:
            raise content_error(database, problems)
        raise MappingError(
            "the sheet's paces and walks disagree with the files' content:\n  "
            + "\n  ".join(problems)
            + "\nFix the sheet, or set mapping_check=warn if the data really are so.")
    return strides, records, problems


def design_bands(records: pd.DataFrame, bands: SampleSettings | None, *, design: str,
                 covariate: str = "") -> pd.DataFrame:
    """Add the covariate band of each record (column ``band``) where the design has bands.

    Bands apply outside the pace design, when ``bands.band_covariate`` names a column of
    the records (``covariate``, the preset's, when it is empty; ``none``: no bands): edges
    ``bands.band_edges``, or ``bands.band_count`` bands of about equal numbers of
    subjects (the quantiles of the subjects' covariate).
    """
    if bands is None or design == "pace" or bands.band_covariate == "none":
        return records
    covariate = bands.band_covariate or covariate
    if not covariate:
        return records
    if covariate not in records.columns:
        raise DataError(f"band_covariate={covariate!r} is not a column of the sample sheet "
                        "; set band_covariate to a numeric covariate column of the sheet, "
                        "or to none")
    per_subject = records.groupby("subject", sort=False)[covariate].first()
    edges = covariate_bands(per_subject, bands)
    name = covariate.removesuffix("_years").removesuffix("_months")
    out = records.copy()
    out["band"] = band_labels(out[covariate], edges, name=name)
    return out


def sheet_for(database: str, paths: Sequence[str], settings: RecordSettings) -> pd.DataFrame:
    """The sheet a built-in database's preset generates from its files' names."""
    return preset_sheet(paths, database=database, pattern=pattern_for(database, settings),
                        expected_records=expected_for(database, settings))
