"""Fetch (rule download) or refresh (rule refresh) a PhysioNet database version."""

import sys
from typing import TYPE_CHECKING

from gaitfractal.physionet import DownloadError, fetch_database

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

refresh = not snakemake.output
database = snakemake.params.get("database") or snakemake.wildcards.database
version = snakemake.config["database_version"]
dest = f"data/raw/{database}/{version}"
try:
    report = fetch_database(dest, database=database, version=version,
                            base_url=snakemake.params.base_url,
                            mirror=snakemake.params.mirror or None,
                            timeout=snakemake.params.timeout, retries=snakemake.params.retries,
                            backoff=snakemake.params.backoff,
                            log=lambda line: print(line, file=sys.stderr))
except DownloadError as err:
    print(f"error: {err}", file=sys.stderr)
    sys.exit(1)
summary = ("refresh: " if refresh else "download: ") + report.summary()
print(summary, file=sys.stderr)
if refresh:
    print(summary, file=sys.__stdout__)
