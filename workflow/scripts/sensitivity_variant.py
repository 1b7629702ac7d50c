"""One sensitivity variant: every record (from its raw files) and every saved series of the
paper-setting model ensembles processed again with the variant's settings; for a paced
database, the variant's reproduction table (data figures, paper-setting model)."""

import sys
import time as clock
from pathlib import Path
from typing import TYPE_CHECKING

import pandas as pd

from gaitfractal import rng as streams
from gaitfractal.data import LOCAL, DataError, cleaning_for, read_clean_record, read_manifest
from gaitfractal.io import read_table, write_table
from gaitfractal.report import Variant
from gaitfractal.report.sensitivity import (
    summarise_series,
    variant_reproduction,
    walk_of,
)
from gaitfractal.settings import FitSettings, RecordSettings

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

t0 = clock.perf_counter()
p, inp, out = snakemake.params, snakemake.input, snakemake.output
database = snakemake.wildcards.database
variant = Variant(**p.variant)
cleaning, analysis = variant.settings(p.base)
cleaning = cleaning_for(database, cleaning)
root = Path(p.root)
# a download's files are verified against its MANIFEST; a local sheet's are read as they are
manifest = None if database == LOCAL else read_manifest(root / "MANIFEST.tsv")
records = read_table(inp.records)
settings = RecordSettings.from_config(p.records)
dropped = []


def series():
    for row in records.itertuples(index=False):
        meta = {"source": "data", "series": row.record, "record": row.record,
                "subject": row.subject, "pace": row.pace, "walk": walk_of(row.metronome),
                "seed": pd.NA}
        try:
            time, interval, _, _ = read_clean_record(root, row.file, settings=settings,
                                                     cleaning=cleaning, manifest=manifest)
        except DataError as err:  # the variant's cleaning leaves too few strides
            print(f"{row.record}: dropped: {err}", file=sys.stderr)
            dropped.append((meta, str(err)))
            continue
        yield meta, interval, time, False
    for path in inp.get("model", []):
        table = read_table(path)
        pace = table.pace.iloc[0] if "pace" in table else Path(path).stem
        for (seed, walk), grp in table.groupby(["seed", "walk"], sort=False):
            meta = {"source": "model", "series": f"model-{pace}-{walk}-{seed}",
                    "record": pd.NA, "subject": pd.NA, "pace": pace, "walk": walk,
                    "seed": seed}
            yield meta, grp.sort_values("stride").interval_s.to_numpy(), None, True


summary, h = summarise_series(series(), cleaning, analysis)
if dropped:
    summary = pd.concat([summary, pd.DataFrame([{**m, "note": e} for m, e in dropped])],
                        ignore_index=True)
summary.insert(0, "variant", variant.name)
summary.insert(1, "key", variant.key)
summary.insert(2, "value", variant.value)
write_table(summary, out.summary)

fit = FitSettings.from_config(p.fit)
if not p.paced:
    rep = pd.DataFrame({"note": [f"{database} has no pace design: no paper verdicts"]})
elif dropped:
    rep = pd.DataFrame({"note": [f"{len(dropped)} record(s) dropped by the variant's "
                                 "cleaning: no reproduction"]})
else:
    rep = variant_reproduction(
        summary, h, records, read_table(inp.default_summary),
        read_table(inp.subject).subject[0], bin_width=analysis.bin_width,
        n_boot=fit.n_boot, rng=streams.generator(fit.seed, "reproduction"),
        k=fit.reproduction_k, alpha=fit.reproduction_alpha)
write_table(rep, out.reproduction)
n_data = int((summary.source == "data").sum())
print(f"{variant.name}: {n_data} records, {len(summary) - n_data} model series, "
      f"{len(dropped)} dropped; {clock.perf_counter() - t0:.1f} s", file=sys.stderr)
