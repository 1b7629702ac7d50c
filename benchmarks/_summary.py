"""Markdown summaries of the benchmarks: results/bench/<name>.md and summary.md.

Each benchmark writes its measured numbers (and their ratios against the reference it
times in the same run) to ``results/bench/<name>.md`` with :func:`write_summary`;
``run_all.py`` joins those of one run into ``results/bench/summary.md``, which
``make readme`` pastes into docs/results.md (block ``bench``). No timestamps: two runs differ
only where their measurements do. Files are written atomically (temporary name, rename).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

from gaitfractal.io import write_text

#: Where the summaries go: results/bench/ of the repository (whatever the working dir).
RESULTS = Path(__file__).resolve().parents[1] / "results" / "bench"


def cores() -> int:
    """CPU cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def write_summary(name: str, title: str, setup: str, items: Sequence[str], *,
                  directory: Path = RESULTS) -> Path:
    """Write ``<directory>/<name>.md``: one top-level bullet (title, setup), one sub-bullet
    per measured item. Returns the path."""
    lines = [f"- **{title}** (`benchmarks/{name}.py`): {setup}"]
    lines += [f"  - {item}" for item in items]
    path = directory / f"{name}.md"
    write_text(path, "\n".join(lines) + "\n")
    return path


def load() -> float | None:
    """The 1-minute load average (None where the system has none)."""
    try:
        return os.getloadavg()[0]
    except (AttributeError, OSError):
        return None


def write_combined(names: Sequence[str], *, loads: Sequence[float | None] = (),
                   directory: Path = RESULTS) -> Path:
    """Join the summaries of ``names`` (in order) into ``<directory>/summary.md``;
    ``loads`` (the load average before and after the run) say how busy the machine was."""
    busy = [f"{x:.1f}" for x in loads if x is not None]
    when = f"; 1-minute load average {' -> '.join(busy)} over the run" if busy else ""
    parts = [f"Measured by `make bench` ({cores()} cores{when}; each ratio is against a "
             "reference timed in the same run):", ""]
    parts += [(directory / f"{name}.md").read_text().rstrip() for name in names]
    path = directory / "summary.md"
    write_text(path, "\n".join(parts) + "\n")
    return path
