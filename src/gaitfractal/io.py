"""Reading and writing the pipeline's files: atomic, byte-reproducible, one format.

Tables are tab-separated with a fixed float format; ``subject`` is always read as text
(ids like ``01`` stay as they are). Every writer goes through a temporary name beside the
target and ``os.replace``, so an interrupted run never leaves a partial output. Figures
are saved by :func:`gaitfractal.figures.save_figure`, through :func:`atomic_path`. A
fit handed from one job of a run to the next (the shared fit's posterior, sampled on one
core, to its predictive check on two) goes through :func:`write_handoff`: a pickle, never
a result (the rule marks it temporary).
"""

from __future__ import annotations

import hashlib
import json
import os
import pickle
import subprocess
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any, NoReturn

import pandas as pd

__all__ = ["atomic_path", "exit_job", "git_commit", "read_handoff", "read_table", "settings_hash",
           "source_hash", "write_handoff", "write_table", "write_text"]

#: Columns always read as strings (subject ids; the stamps of stored results, whose hex
#: digits may all be decimal ones).
_TEXT_COLUMNS = {"subject": str, "settings_hash": str, "commit": str}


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
    """Read a tab-separated table written by :func:`write_table` (subject ids and stamps
    as text)."""
    return pd.read_csv(path, sep="\t", dtype=_TEXT_COLUMNS)


def write_table(df: pd.DataFrame, path: str | os.PathLike, *,
                float_format: str = "%.10g") -> None:
    """Write a tab-separated table atomically with a fixed float format."""
    write_text(path, df.to_csv(sep="\t", index=False, float_format=float_format,
                               lineterminator="\n"))


def write_handoff(obj: Any, path: str | os.PathLike) -> None:
    """Pickle ``obj`` to ``path`` atomically: what one job of a run hands to the next, read
    back by :func:`read_handoff` with the same code (not a stored result)."""
    tmp = atomic_path(path)
    with open(tmp, "wb") as f:
        pickle.dump(obj, f, protocol=pickle.HIGHEST_PROTOCOL)
    os.replace(tmp, path)


def read_handoff(path: str | os.PathLike) -> Any:
    """The object :func:`write_handoff` wrote to ``path`` (a file this run's own jobs
    wrote: unpickling runs code, so never point it at a file from elsewhere)."""
    with open(path, "rb") as f:
        return pickle.load(f)


def settings_hash(values: Mapping[str, Any]) -> str:
    """A short stable hash of configured values (sorted keys, JSON): the stamp of a stored
    result, so that results made with other settings are noticed.

    Examples
    --------
    >>> settings_hash({"b": 1, "a": [0.5, "x"]}) == settings_hash({"a": [0.5, "x"], "b": 1})
    True
    >>> len(settings_hash({}))
    16
    """
    text = json.dumps(dict(values), sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def source_hash(*parts: str) -> str:
    """A short hash of the package's own source files under ``parts`` (modules or
    subpackages of :mod:`gaitfractal`, e.g. ``"model"``, ``"data/cleaning.py"``): given to
    a rule as a param, it reruns the rule's cached results when the code they depend on
    changes (Snakemake tracks a rule's script, not the package it imports).

    Examples
    --------
    >>> source_hash("model") == source_hash("model") != source_hash("data/cleaning.py")
    True
    """
    root = Path(__file__).resolve().parent
    files: list[Path] = []
    for part in parts:
        path = root / part
        files += sorted(path.rglob("*.py")) if path.is_dir() else [path]
    digest = hashlib.sha256()
    for f in files:
        digest.update(f.relative_to(root).as_posix().encode() + b"\0" + f.read_bytes())
    return digest.hexdigest()[:16]


def git_commit(directory: str | os.PathLike) -> str:
    """The commit checked out in ``directory`` (``-dirty`` when it has uncommitted changes
    to tracked files), or ``unknown`` outside a git checkout."""
    def git(*args: str) -> str:
        return subprocess.run(["git", "-C", str(directory), *args], capture_output=True,
                              text=True, check=True, timeout=30).stdout.strip()

    try:
        head = git("rev-parse", "--short=12", "HEAD")
        dirty = git("status", "--porcelain", "--untracked-files=no")
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return head + ("-dirty" if dirty else "")


def exit_job(what: str, err: Exception) -> NoReturn:
    """End a workflow job on bad input: the reason in its log and on the console.

    A job's script sends ``sys.stderr`` to its log; Snakemake's console shows only the
    job's own error stream (``sys.__stderr__``), so the reason is written to both, under
    ``what`` (e.g. ``"error in the fit of umwdb"``), and the job exits with status 1 and
    no traceback.
    """
    print(f"error: {err}", file=sys.stderr)
    if sys.stderr is not sys.__stderr__:
        sys.__stderr__.write(f"\n{what}:\n{err}\n")
    sys.exit(1)
