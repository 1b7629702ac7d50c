"""Write the run's sample sheet, results/{database}/samples.tsv: a preset's guess from the
downloaded file names, or the configured sheet (samples=...), checked."""

import sys
from pathlib import Path
from typing import TYPE_CHECKING

from gaitfractal.data import (
    MappingError,
    SheetError,
    draft_sheet,
    format_sheet,
    pattern_for,
    read_manifest,
    read_sheet,
    sheet_for,
)
from gaitfractal.io import exit_job, write_text
from gaitfractal.settings import RecordSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

database = snakemake.wildcards.database
p = snakemake.params
try:
    if p.samples:
        sheet = read_sheet(p.samples, schema=p.schema, data_dir=p.data_dir)
    else:
        paths = sorted(read_manifest(snakemake.input.manifest))
        sheet = sheet_for(database, paths, RecordSettings.from_config(p.records))
except (MappingError, SheetError) as err:
    if not p.samples:
        # a draft of every stride file, for the user to complete (not an output of the
        # rule, so that it stays when the rule fails)
        settings = RecordSettings.from_config(p.records)
        draft = draft_sheet(paths, database=database, pattern=pattern_for(database, settings))
        write_text(Path(snakemake.output.sheet).with_suffix(".draft.tsv"), format_sheet(draft))
    exit_job(f"error while making the sample sheet of {database}", err)
write_text(snakemake.output.sheet, format_sheet(sheet))
source = p.samples or f"the {database} preset's file-name pattern"
print(f"{len(sheet)} records from {source}, data in {Path(p.data_dir)}", file=sys.stderr)
