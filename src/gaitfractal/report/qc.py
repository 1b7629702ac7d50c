"""The Markdown QC report of a database's records table: what cleaning removed, and why.

The table comes from :func:`gaitfractal.data.build_tables`; this module only renders it.
"""

from __future__ import annotations

from collections.abc import Sequence

import pandas as pd

from gaitfractal.data.cleaning import PLAUSIBLE_S
from gaitfractal.data.databases import DATABASES
from gaitfractal.data.samples import sheet_design
from gaitfractal.data.tables import expected_for, pattern_for
from gaitfractal.settings import CleaningSettings, RecordSettings

__all__ = ["qc_report"]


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
        f"{cleaning.max_sd:g} spreads ({cleaning.method}) from the median.",
        "", "## Mapping check", "",
    ]
    design = sheet_design(records).kind
    if design == "pace":
        lines += [f"- {p}" for p in problems] or [
            "Consistent: per subject, mean stride slow > normal > fast, and metronome walks "
            "are about half as long as free walks."]
    else:
        lines += [f"- {p}" for p in problems] or [f"Design {design!r}: no pace ordering to check."]
    counts = records.groupby("condition", sort=False).agg(
        records=("record", "size"), subjects=("subject", "nunique"))
    lines += ["", "## Conditions", "", "| condition | records | subjects |", "|---|---|---|"]
    lines += [f"| {c} | {r.records} | {r.subjects} |" for c, r in counts.iterrows()]
    odd = records[(records.n_short > 0) | (records.n_long > 0)]
    lines += ["", "## Implausible intervals", "",
              f"Intervals shorter than {PLAUSIBLE_S[0]:g} s (double detections) or longer "
              f"than {PLAUSIBLE_S[1]:g} s (pauses, turns), before cleaning:", ""]
    lines += [f"- {r.record} ({r.file}): {r.n_short} short, {r.n_long} long"
              for r in odd.itertuples()] or ["None."]
    header = records[records.n_header > 0] if "n_header" in records else records.iloc[:0]
    lines += ["", "## Headers", "",
              f"Up to text_header_lines={settings.text_header_lines} non-numeric first lines "
              "of a text file are its header; numeric lines are never skipped:", ""]
    lines += [f"- {r.file}: {r.n_header} header line(s) skipped"
              for r in header.itertuples()] or ["No file had a header."]
    floor = records[records.spread_floor] if "spread_floor" in records else records.iloc[:0]
    lines += ["", "## Spread floor", "",
              "Records whose robust spread was below their resolution (one recorder sample, "
              "or the smallest step between their values), so the outlier rule used the "
              "resolution (docs/method.md §1):", ""]
    lines += [f"- {r.record} ({r.file})" for r in floor.itertuples()] or ["None."]
    lines += ["", "## Records", "",
              "| record | file | format | raw | kept | warm-up | outliers | mean (s) | CV |",
              "|---|---|---|---|---|---|---|---|---|"]
    lines += [f"| {r.record} | {r.file} | {r.format} | {r.n_raw} | {r.n_kept} | {r.n_warmup} "
              f"| {r.n_outlier} | {r.mean_s:.3f} | {r.cv:.3f} |" for r in records.itertuples()]
    used = {**{type(settings).config_key(k): v for k, v in settings.as_dict().items()},
            **{type(cleaning).config_key(k): v for k, v in cleaning.as_dict().items()},
            "design": design}
    if database in DATABASES:
        used.update({"record_pattern": pattern_for(database, settings),
                     "expected_records": expected_for(database, settings)})
    lines += ["", "## Settings", ""] + [f"- {k}: `{v}`" for k, v in sorted(used.items())]
    return "\n".join(lines) + "\n"
