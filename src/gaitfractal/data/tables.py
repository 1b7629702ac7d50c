"""The tidy tables of a database: one row per stride, one row per record, and QC.

:func:`build_tables` reads, maps, validates and cleans every record of a downloaded
database; :func:`qc_report` renders what the cleaning removed.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from gaitfractal.conditions import pace_rank
from gaitfractal.data.cleaning import PLAUSIBLE_S, clean_series, implausible
from gaitfractal.data.databases import cleaning_for, preset
from gaitfractal.data.formats import DataError, read_record, record_files
from gaitfractal.data.mapping import MappingError, check_mapping, discover_records
from gaitfractal.data.physionet import read_manifest, sha256_file
from gaitfractal.settings import CleaningSettings, RecordSettings

__all__ = ["build_tables", "expected_for", "pattern_for", "qc_report", "read_clean_record",
           "read_job_record", "record_series", "verify_files"]


def pattern_for(database: str, settings: RecordSettings) -> str:
    """The record pattern in force: the configured one, or the database preset's."""
    return settings.pattern or str(preset(database)["record_pattern"])


def expected_for(database: str, settings: RecordSettings) -> int:
    """The number of records expected: the configured one, or the preset's."""
    return settings.expected_records or int(preset(database)["expected_records"])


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
                      ) -> tuple[NDArray, NDArray, NDArray, str]:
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
        kind = "wfdb" if file.endswith(".hea") else "text"
        verify_files(root, record_files(file, kind, settings.wfdb_annotation), manifest)
    time, interval, fmt = read_record(Path(root) / file, header_lines=settings.header_lines,
                                    wfdb_annotation=settings.wfdb_annotation,
                                    min_strides=settings.min_strides,
                                    tolerance=settings.time_tolerance)
    _, reasons = clean_series(interval, cleaning, time_s=time)
    kept = int((reasons == "kept").sum())
    if kept < settings.min_strides:
        raise DataError(f"{file}: only {kept} strides left after cleaning, "
                        f"fewer than min_strides={settings.min_strides}")
    return time, interval, reasons, fmt


def read_job_record(root: str | Path, files: Sequence[str | Path], *, database: str,
                    settings: RecordSettings = RecordSettings(),
                    cleaning: CleaningSettings = CleaningSettings(),
                    ) -> tuple[NDArray, NDArray, CleaningSettings]:
    """A record as a per-record job reads it: its raw files, verified and read.

    Parameters
    ----------
    root : path
        The database's download folder (``data/raw/<database>/<version>``), with its
        MANIFEST.tsv.
    files : sequence of path
        The record's files (the first is read; e.g. a WFDB header or a text file).
    database : str
        Selects the preset recorder rate when ``cleaning.recorder_hz`` is 0.
    settings, cleaning : RecordSettings, CleaningSettings
        As configured.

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
    time, interval, _, _ = read_clean_record(root, first, settings=settings, cleaning=cleaning,
                                             manifest=read_manifest(root / "MANIFEST.tsv"))
    return time, interval, cleaning


def build_tables(root: str | Path, paths: Sequence[str], *, database: str,
                 settings: RecordSettings = RecordSettings(),
                 cleaning: CleaningSettings = CleaningSettings(),
                 manifest: Mapping[str, Mapping[str, str]] | None = None,
                 ) -> tuple[pd.DataFrame, pd.DataFrame, list[str]]:
    """Read, map, validate and clean every record of a downloaded database.

    Parameters
    ----------
    root : path
        The database's directory (the files of ``paths`` are relative to it).
    paths : sequence of str
        Every file of the database, from its index or MANIFEST.tsv.
    database : str
        A built-in database (its preset fills ``settings.pattern`` and
        ``settings.expected_records`` when they are empty or 0).
    settings : RecordSettings
        Mapping and parsing settings.
    cleaning : CleaningSettings
        The cleaning rule.
    manifest : mapping, optional
        MANIFEST.tsv rows: every record's files are verified against them before parsing.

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
    if settings.mapping_check not in ("error", "warn"):
        raise ValueError("mapping_check must be 'error' or 'warn', got "
                         f"{settings.mapping_check!r}")
    design = str(preset(database)["design"])
    infos = discover_records(paths, pattern=pattern_for(database, settings), design=design,
                             expected_records=expected_for(database, settings))
    stride_frames, rows = [], []
    for info in infos:
        time, interval, reasons, fmt = read_clean_record(root, info.path, settings=settings,
                                                         cleaning=cleaning, manifest=manifest)
        kept = reasons == "kept"
        n_short, n_long = implausible(interval)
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
                     "n_short": n_short, "n_long": n_long,
                     "duration_s": float(time[-1] - time[0] + interval[0]),
                     "mean_s": float(k.mean()), "sd_s": float(k.std(ddof=1)),
                     "cv": float(k.std(ddof=1) / k.mean()), **info.extra})
    records = pd.DataFrame(rows)
    records = records.assign(_s=pd.to_numeric(records.subject, errors="coerce"),
                             _p=records.pace.map(pace_rank))
    records = records.sort_values(["metronome", "_s", "subject", "_p"]).drop(columns=["_s", "_p"])
    records = records.reset_index(drop=True)
    strides = pd.concat(stride_frames, ignore_index=True)
    strides["record"] = pd.Categorical(strides["record"], categories=records["record"])
    strides = strides.sort_values(["record", "stride"]).reset_index(drop=True)
    strides["record"] = strides["record"].astype(str)
    problems = (check_mapping(records, length_ratio=settings.length_ratio)
                if design == "pace" else [])
    if problems and settings.mapping_check == "error":
        raise MappingError(
            "the file-to-condition mapping disagrees with the content:\n  "
            + "\n  ".join(problems)
            + "\nFix record_pattern, or set mapping_check=warn if the data really are so.")
    return strides, records, problems


def qc_report(records: pd.DataFrame, problems: Sequence[str], *,
              settings: RecordSettings = RecordSettings(),
              cleaning: CleaningSettings = CleaningSettings()) -> str:
    """Render a Markdown QC report of the records table: what cleaning removed, and why."""
    database = records["database"].iloc[0]
    tot = records[["n_raw", "n_kept", "n_warmup", "n_outlier"]].sum()
    lines = [
        f"# QC report: {database}", "",
        f"{len(records)} records, {tot.n_raw} raw strides, {tot.n_kept} kept "
        f"({100 * tot.n_kept / tot.n_raw:.1f} %): {tot.n_warmup} in the first "
        f"{cleaning.skip_seconds:g} s, {tot.n_outlier} outliers farther than "
        f"{cleaning.max_dev:g} spreads ({cleaning.method}) from the median.",
        "", "## Mapping check", "",
    ]
    lines += [f"- {p}" for p in problems] or ["Consistent: per subject, mean stride slow > "
                                              "normal > fast, and metronome walks are about "
                                              "half as long as free walks."]
    odd = records[(records.n_short > 0) | (records.n_long > 0)]
    lines += ["", "## Implausible intervals", "",
              f"Intervals shorter than {PLAUSIBLE_S[0]:g} s (double detections) or longer "
              f"than {PLAUSIBLE_S[1]:g} s (pauses, turns), before cleaning:", ""]
    lines += [f"- {r.record} ({r.file}): {r.n_short} short, {r.n_long} long"
              for r in odd.itertuples()] or ["None."]
    lines += ["", "## Records", "",
              "| record | file | format | raw | kept | warm-up | outliers | mean (s) | CV |",
              "|---|---|---|---|---|---|---|---|---|"]
    lines += [f"| {r.record} | {r.file} | {r.format} | {r.n_raw} | {r.n_kept} | {r.n_warmup} "
              f"| {r.n_outlier} | {r.mean_s:.3f} | {r.cv:.3f} |" for r in records.itertuples()]
    used = {**{type(settings).config_key(k): v for k, v in settings.as_dict().items()},
            **{type(cleaning).config_key(k): v for k, v in cleaning.as_dict().items()},
            "record_pattern": pattern_for(database, settings),
            "expected_records": expected_for(database, settings),
            "design": preset(database)["design"]}
    lines += ["", "## Settings", ""] + [f"- {k}: `{v}`" for k, v in sorted(used.items())]
    return "\n".join(lines) + "\n"
