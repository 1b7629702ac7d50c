"""Build the tidy stride and record tables and the QC report of one database."""

import sys
from pathlib import Path
from typing import TYPE_CHECKING

from gaitfractal.data import (
    DataError,
    MappingError,
    build_tables,
    cleaning_for,
    qc_report,
    read_manifest,
)
from gaitfractal.io import write_table, write_text
from gaitfractal.settings import CleaningSettings, RecordSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

settings = RecordSettings.from_config(snakemake.params.records)
cleaning = cleaning_for(snakemake.wildcards.database,
                        CleaningSettings.from_config(snakemake.params.cleaning))
manifest = read_manifest(snakemake.input.manifest)
try:
    # every file is verified against the sha256 its download recorded, then parsed
    strides, records, problems = build_tables(
        Path(snakemake.input.manifest).parent, sorted(manifest),
        database=snakemake.wildcards.database, settings=settings, cleaning=cleaning,
        manifest=manifest)
except (DataError, MappingError) as err:
    print(f"error: {err}", file=sys.stderr)
    database = snakemake.wildcards.database
    sys.__stderr__.write(f"\nerror while reading the records of {database}:\n{err}\n")
    sys.exit(1)
for line in problems:
    print(f"warning: {line}", file=sys.stderr)
write_table(strides, snakemake.output.strides)
write_table(records, snakemake.output.records)
write_text(snakemake.output.qc, qc_report(records, problems, settings=settings,
                                          cleaning=cleaning))
