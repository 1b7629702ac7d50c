"""Build the tidy stride and record tables and the QC report of one database, from its
sample sheet (results/{database}/samples.tsv)."""

import sys
from typing import TYPE_CHECKING

import yaml

from gaitfractal.data import (
    DataError,
    MappingError,
    SheetError,
    build_tables,
    cleaning_for,
    data_stamp,
    read_manifest,
    read_sheet,
)
from gaitfractal.io import exit_job, write_table, write_text
from gaitfractal.report import qc_report
from gaitfractal.settings import CleaningSettings, RecordSettings, SampleSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

database = snakemake.wildcards.database
settings = RecordSettings.from_config(snakemake.params.records)
cleaning = cleaning_for(database, CleaningSettings.from_config(snakemake.params.cleaning))
# a download's files are verified against the sha256 its MANIFEST recorded; a local
# sheet's files are read where they are, their sha256 kept in the records table
manifest = read_manifest(snakemake.input.manifest) if snakemake.input.get("manifest") else None
try:
    sheet = read_sheet(snakemake.input.sheet, data_dir=snakemake.params.data_dir)
    strides, records, problems = build_tables(
        snakemake.params.data_dir, sheet, database=database, settings=settings,
        cleaning=cleaning, manifest=manifest,
        bands=SampleSettings.from_config(snakemake.params.bands),
        preset_checks=not snakemake.params.samples)
except (DataError, MappingError, SheetError, ValueError) as err:
    exit_job(f"error while reading the records of {database}", err)
for line in problems:
    print(f"warning: {line}", file=sys.stderr)
# what data these results describe: the sheet and every record's file, by sha256
sha = (records.set_index("file")["sha256"] if manifest is None
       else {f: manifest[f]["sha256"] for f in records["file"]})
stamp = data_stamp(open(snakemake.input.sheet, encoding="utf-8").read(), dict(sha),
                   sheet=snakemake.params.samples or f"the {database} preset's sheet")
write_text(snakemake.output.stamp, yaml.safe_dump(stamp, sort_keys=False))
write_table(strides, snakemake.output.strides)
write_table(records, snakemake.output.records)
write_text(snakemake.output.qc, qc_report(records, problems, settings=settings,
                                          cleaning=cleaning))
