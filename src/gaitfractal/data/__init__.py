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

These are the only modules of the package that read input files. Each public name is
loaded from its module on first use (:mod:`gaitfractal._lazy`).
"""

from __future__ import annotations

from gaitfractal._lazy import exports

#: Module -> the public names it holds (every name of ``__all__``, once).
_HOMES = {
    ".cleaning": ("AS_SIMULATED", "clean_reasons", "clean_series", "implausible", "PLAUSIBLE_S",
                  "quantise", "resolution", "robust_spread"),
    ".databases": ("cleaning_for", "DATABASES", "databases_with_design", "design_of",
                   "DESIGNS", "LOCAL", "preset"),
    ".formats": ("DataError", "FORMATS", "header_count", "parse_stride_text", "read_record",
                 "record_files", "TIME_TOLERANCE", "validate_series"),
    ".mapping": ("check_content", "check_mapping", "content_error", "discover_records",
                 "draft_sheet", "MappingError", "preset_sheet", "RecordInfo",
                 "sheet_advice"),
    ".physionet": ("ChecksumError", "DownloadError", "fetch_database", "FetchReport",
                   "FileEntry", "format_sha256sums", "parse_records", "parse_sha256sums",
                   "read_manifest", "sha256_file"),
    ".samples": ("Design", "format_sheet", "parse_sheet", "read_sheet", "SHEET_COLUMNS",
                 "sheet_design", "SheetError"),
    ".tables": ("build_tables", "check_record_files", "data_stamp", "design_bands",
                "expected_for", "holder_by_record", "pattern_for", "read_clean_record",
                "read_job_record",
                "RECORD_COLUMNS",
                "record_covariates", "RECORD_META", "record_meta", "record_series",
                "sheet_for", "verify_files"),
}

__all__, __getattr__, __dir__ = exports(__name__, _HOMES)
