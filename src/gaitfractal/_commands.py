"""The handlers of the ``gaitfractal`` subcommands that need the pipeline's stages.

Private to :mod:`gaitfractal.cli`, which imports this module only when one of these
commands runs (PEP 562), so that ``gaitfractal --help`` loads neither the data readers
nor the estimators.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from gaitfractal.cli import PROG, InputFileError, _load_config, read_column
from gaitfractal.data import DataError, read_record
from gaitfractal.data.physionet import DownloadError, fetch_database
from gaitfractal.estimators import process, summarise
from gaitfractal.settings import (
    AnalysisSettings,
    CleaningSettings,
    DownloadSettings,
    RecordSettings,
)

__all__ = ["run_fetch", "run_holder"]


def _read_strides(args: argparse.Namespace, records: RecordSettings
                  ) -> tuple[NDArray[np.float64], NDArray[np.float64], str]:
    if args.column is not None:
        x = read_column(args.file, args.column)
        return np.cumsum(x), x, f"text, column {args.column}"
    path = Path(args.file)
    if not path.is_file():
        raise InputFileError(f"{path}: cannot read file: no such file")
    return read_record(path, records)


def run_holder(args: argparse.Namespace) -> int:
    """``gaitfractal holder``: the Hölder and DFA summary of one stride file."""
    try:
        config, source = _load_config(args.config)
        records = RecordSettings.from_config(config)
        cleaning = CleaningSettings.from_config(config)
        analysis = AnalysisSettings.from_config(config)
        overrides = {k: v for k, v in (("s_lo", args.s_lo), ("voices", args.voices),
                                       ("bin_width", args.bin_width)) if v is not None}
        analysis = dataclasses.replace(analysis, **overrides)
        time, interval, fmt = _read_strides(args, records)
        if args.no_clean:
            reasons = np.full(interval.shape, "kept")
            kept = interval
            result, summary = summarise(kept, analysis)
        else:
            out = process(interval, cleaning, analysis, time_s=time)
            kept, reasons, result, summary = out.kept, out.reasons, out.result, out.summary
    except (ValueError, RuntimeError) as exc:  # InputFileError, DataError, too short, ...
        known = isinstance(exc, InputFileError | DataError)
        print(f"{PROG} holder: error: {exc if known else f'{args.file}: {exc}'}",
              file=sys.stderr)
        return 2
    out = {
        "file": str(args.file),
        "format": fmt,
        "config": source,
        "n_raw": int(interval.size),
        "n_kept": int(kept.size),
        "n_warmup": int((reasons == "warmup").sum()),
        "n_outlier": int((reasons == "outlier").sum()),
        **summary,
        "s_lo": result.s_lo,
        "voices": result.voices,
        "bin_width": analysis.bin_width,
    }
    if args.json:
        print(json.dumps(out, indent=2))
        return 0
    if args.no_clean:
        print("cleaning: off (--no-clean); every stride analysed", file=sys.stderr)
    else:
        print(f"cleaning ({cleaning.method}, first {cleaning.skip_seconds:g} s, "
              f"{cleaning.max_sd:g} spreads): kept {out['n_kept']} of {out['n_raw']} "
              f"strides ({out['n_warmup']} warm-up, {out['n_outlier']} outliers)",
              file=sys.stderr)
    width = max(len(k) for k in out)
    for key, value in out.items():
        text = f"{value:.4f}" if isinstance(value, float) else str(value)
        print(f"{key:<{width}}  {text}")
    return 0


def run_fetch(args: argparse.Namespace) -> int:
    """``gaitfractal fetch``: download (or refresh) a PhysioNet database."""
    try:
        settings = DownloadSettings(database_version=args.db_version,
                                    physionet_base_url=args.base_url, mirror=args.mirror or "",
                                    retries=args.retries, timeout=args.timeout)
        report = fetch_database(args.dest, database=args.database, settings=settings,
                                log=lambda line: print(line, file=sys.stderr))
    except (DownloadError, ValueError) as err:
        print(f"{PROG} fetch: error: {err}", file=sys.stderr)
        return 1
    print(report.summary())
    return 0
