"""WFDB stride records (``.hea`` + an annotation file), read with the ``wfdb`` package.

Loaded by :func:`gaitfractal.data.formats.read_record` when a record is a WFDB one, so
that reading text records does not import ``wfdb``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import wfdb
from numpy.typing import NDArray

from gaitfractal.data.formats import DataError, validate_series

__all__ = ["read_wfdb"]


def read_wfdb(stem: Path, annotation: str) -> tuple[NDArray, NDArray]:
    """(time, interval) in s of the stride annotation ``<stem>.<annotation>`` of a WFDB
    record, its beats converted with the sampling frequency of the annotation or header."""
    ann_file = stem.with_name(f"{stem.name}.{annotation}")
    if not ann_file.is_file():
        raise DataError(f"{stem}.hea: no stride annotation file {ann_file.name}; set "
                        "wfdb_annotation to the annotation extension the database uses")
    try:
        ann = wfdb.rdann(str(stem), annotation)
        fs = ann.fs or wfdb.rdheader(str(stem)).fs
    except Exception as err:  # wfdb raises many types for a corrupt file
        raise DataError(f"{ann_file}: cannot be read as a WFDB annotation ({err})") from err
    if not fs:
        raise DataError(f"{stem}.hea: no sampling frequency; cannot convert samples to s")
    beats = np.asarray(ann.sample, dtype=float) / float(fs)
    time, interval = beats[1:], np.diff(beats)
    validate_series(time, interval, source=str(ann_file), lines=np.arange(2, beats.size + 1),
                    unit="annotation")
    return time, interval
