"""Build the tidy stride and record tables and the QC report of one database."""

import sys
from pathlib import Path
from typing import TYPE_CHECKING

from gaitfractal._io import write_table, write_text
from gaitfractal.physionet import read_manifest
from gaitfractal.records import DataError, MappingError, build_tables, qc_report

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
root = Path(snakemake.input.manifest).parent
try:
    strides, records, problems = build_tables(
        root, sorted(read_manifest(snakemake.input.manifest)),
        database=snakemake.wildcards.database, pattern=p.record_pattern, design=p.design,
        expected_records=p.expected_records, skip_seconds=p.clean_skip_seconds,
        max_dev=p.clean_max_sd, method=p.clean_method, min_strides=p.min_strides,
        header_lines=p.text_header_lines, wfdb_annotation=p.wfdb_annotation,
        length_ratio=tuple(p.length_ratio), mapping_check=p.mapping_check)
except (DataError, MappingError) as err:
    print(f"error: {err}", file=sys.stderr)
    sys.exit(1)
for line in problems:
    print(f"warning: {line}", file=sys.stderr)
write_table(strides, snakemake.output.strides)
write_table(records, snakemake.output.records)
write_text(snakemake.output.qc, qc_report(records, problems, params=dict(p.items())))
