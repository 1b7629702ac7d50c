"""Reading and writing the pipeline's files: atomic, byte-reproducible, one format.

Tables are tab-separated with a fixed float format; ``subject`` is always read as text
(ids like ``01`` stay as they are). Every writer goes through a temporary name beside the
target and ``os.replace``, so an interrupted run never leaves a partial output. Figures
are saved with the project's style (dpi, fonts) and without timestamps in their metadata.
"""

from __future__ import annotations

import os
from pathlib import Path

import pandas as pd

__all__ = ["atomic_path", "read_table", "save_figure", "write_table", "write_text"]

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


def save_figure(fig, path: str | os.PathLike) -> None:
    """Save a matplotlib figure atomically, in the project's style, without timestamps.

    The style file of :mod:`gaitfractal.figures` is applied at save time too, so its
    ``savefig.dpi`` and font types (TrueType in PDF) take effect; the format follows the
    file's suffix.
    """
    import matplotlib.pyplot as plt

    from gaitfractal.figures._style import STYLE

    path = Path(path)
    fmt = path.suffix.lstrip(".")
    metadata = {"pdf": {"CreationDate": None, "ModDate": None, "Producer": None},
                "png": {"Software": None}, "svg": {"Date": None}}.get(fmt, {})
    tmp = atomic_path(path)
    with plt.style.context(STYLE):
        fig.savefig(tmp, format=fmt, metadata=metadata)
    os.replace(tmp, path)
