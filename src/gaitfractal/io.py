"""Reading and writing the pipeline's files: atomic, byte-reproducible, one format.

Tables are tab-separated with a fixed float format; ``subject`` is always read as text
(ids like ``01`` stay as they are). Every writer goes through a temporary name beside the
target and ``os.replace``, so an interrupted run never leaves a partial output. Figures
are saved by :func:`gaitfractal.figures.save_figure`, through :func:`atomic_path`.
"""

from __future__ import annotations

import os
from pathlib import Path

import pandas as pd

__all__ = ["atomic_path", "read_table", "write_table", "write_text"]

#: Columns always read as strings.
_TEXT_COLUMNS = {"subject": str}


def atomic_path(path: str | os.PathLike) -> Path:
    """A temporary name beside ``path``: write there, then ``os.replace`` it into place."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    return path.with_name(f".{path.name}.{os.getpid()}.tmp")


def write_text(path: str | os.PathLike, text: str) -> None:
    """Write ``text`` to ``path`` atomically."""
    tmp = atomic_path(path)
    tmp.write_text(text)
    os.replace(tmp, path)


def read_table(path: str | os.PathLike) -> pd.DataFrame:
    """Read a tab-separated table written by :func:`write_table` (subject ids as text)."""
    return pd.read_csv(path, sep="\t", dtype=_TEXT_COLUMNS)


def write_table(df: pd.DataFrame, path: str | os.PathLike, *,
                float_format: str = "%.10g") -> None:
    """Write a tab-separated table atomically with a fixed float format."""
    write_text(path, df.to_csv(sep="\t", index=False, float_format=float_format,
                               lineterminator="\n"))
