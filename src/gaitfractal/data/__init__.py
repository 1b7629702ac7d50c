"""Stage 1-2 of the data flow: download a database, read and clean its records.

- :mod:`~gaitfractal.data.physionet`: fetch a PhysioNet database version, sha256-verified
  (HTTP or a local mirror), with a refresh that re-fetches only what changed;
- :mod:`~gaitfractal.data.databases`: the built-in databases' presets;
- :mod:`~gaitfractal.data.formats`: read two-column, one-column and WFDB stride files;
- :mod:`~gaitfractal.data.samples`: the sample sheet (one row per record) and its design;
- :mod:`~gaitfractal.data.mapping`: a preset's guess of the sheet from file names, and its
  content checks;
- :mod:`~gaitfractal.data.cleaning`: the recorder's quantisation and the cleaning rule;
- :mod:`~gaitfractal.data.tables`: the tidy stride and record tables, and the QC report.

These are the only modules of the package that read input files.
"""

from gaitfractal.data.cleaning import (
    PLAUSIBLE_S,
    clean_reasons,
    clean_series,
    implausible,
    quantise,
)
from gaitfractal.data.databases import (
    DATABASES,
    DESIGNS,
    LOCAL,
    cleaning_for,
    databases_with_design,
    design_of,
    preset,
)
from gaitfractal.data.formats import (
    FORMATS,
    TIME_TOLERANCE,
    DataError,
    parse_stride_text,
    read_record,
    record_files,
    validate_series,
)
from gaitfractal.data.mapping import (
    MappingError,
    RecordInfo,
    check_content,
    check_mapping,
    content_error,
    discover_records,
    draft_sheet,
    preset_sheet,
    sheet_advice,
)
from gaitfractal.data.physionet import (
    ChecksumError,
    DownloadError,
    FetchReport,
    FileEntry,
    fetch_database,
    format_sha256sums,
    parse_records,
    parse_sha256sums,
    read_manifest,
    sha256_file,
)
from gaitfractal.data.samples import (
    SHEET_COLUMNS,
    Design,
    SheetError,
    format_sheet,
    parse_sheet,
    read_sheet,
    sheet_design,
)
from gaitfractal.data.tables import (
    RECORD_COLUMNS,
    RECORD_META,
    build_tables,
    design_bands,
    expected_for,
    pattern_for,
    qc_report,
    read_clean_record,
    read_job_record,
    record_covariates,
    record_meta,
    record_series,
    sheet_for,
    verify_files,
)

__all__ = [
    "DATABASES",
    "FORMATS",
    "LOCAL",
    "RECORD_COLUMNS",
    "RECORD_META",
    "record_covariates",
    "record_meta",
    "SHEET_COLUMNS",
    "Design",
    "SheetError",
    "design_bands",
    "format_sheet",
    "parse_sheet",
    "preset_sheet",
    "check_content",
    "content_error",
    "draft_sheet",
    "sheet_advice",
    "read_sheet",
    "sheet_design",
    "sheet_for",
    "PLAUSIBLE_S",
    "TIME_TOLERANCE",
    "DESIGNS",
    "ChecksumError",
    "DataError",
    "DownloadError",
    "FetchReport",
    "FileEntry",
    "MappingError",
    "RecordInfo",
    "build_tables",
    "check_mapping",
    "clean_reasons",
    "clean_series",
    "cleaning_for",
    "databases_with_design",
    "design_of",
    "discover_records",
    "expected_for",
    "fetch_database",
    "implausible",
    "format_sha256sums",
    "parse_records",
    "parse_sha256sums",
    "parse_stride_text",
    "pattern_for",
    "quantise",
    "preset",
    "qc_report",
    "read_manifest",
    "read_clean_record",
    "read_job_record",
    "read_record",
    "record_files",
    "record_series",
    "sha256_file",
    "validate_series",
    "verify_files",
]
