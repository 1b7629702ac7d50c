"""Fetch (rule download) or refresh (rule refresh) a PhysioNet database version."""

import dataclasses
import sys
from typing import TYPE_CHECKING

from gaitfractal.data import DownloadError, fetch_database, preset
from gaitfractal.io import exit_job
from gaitfractal.settings import DownloadSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

refresh = not snakemake.output
database = snakemake.params.get("database") or snakemake.wildcards.database
# read here, not as rule params, so that changing them reruns nothing downstream
s = DownloadSettings.from_config(snakemake.config)
# a synthetic cohort is always read from the mirror the pipeline generated
mirror = "data/mirror" if preset(database)["synthetic"] else s.mirror
try:
    report = fetch_database(f"data/raw/{database}/{s.database_version}", database=database,
                            settings=dataclasses.replace(s, mirror=mirror),
                            log=lambda line: print(line, file=sys.stderr))
except DownloadError as err:
    exit_job(f"download of {database} failed", err)
summary = ("refresh: " if refresh else "download: ") + report.summary()
print(summary, file=sys.stderr)
if refresh:
    print(summary, file=sys.__stdout__)
