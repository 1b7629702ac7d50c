"""Progress lines for long numerical steps (private).

A :class:`Progress` is given a callback (e.g. printing to a rule's log) and the number of
steps; each :meth:`Progress.step` sends one line with the fraction done, the time elapsed
and an estimate of the time left. With no callback nothing is written, so numerical code
stays free of I/O unless its caller asks for the lines.

Examples
--------
>>> lines = []
>>> ticks = iter([0.0, 10.0, 20.0])
>>> p = Progress(4, "fit", lines.append, clock=lambda: next(ticks))
>>> p.step(); p.step(detail="slow-free")
>>> for line in lines:
...     print(line)
fit: 1/4 (25 %), 10 s elapsed, about 30 s left
fit: 2/4 (50 %), 20 s elapsed, about 20 s left; slow-free
"""

from __future__ import annotations

import time
from collections.abc import Callable

__all__ = ["Progress"]

Log = Callable[[str], None] | None


def _duration(seconds: float) -> str:
    if seconds < 120:
        return f"{seconds:.0f} s"
    return f"{seconds / 60:.1f} min"


class Progress:
    """Counts steps of a known total and reports each through ``log``."""

    def __init__(self, total: int, label: str, log: Log = None, *,
                 clock: Callable[[], float] = time.monotonic):
        self.total, self.label, self.log, self.clock = max(int(total), 1), label, log, clock
        self.done = 0
        self.start = clock()

    def step(self, n: int = 1, *, detail: str = "") -> None:
        """Count ``n`` more steps done and report."""
        self.done += n
        if self.log is None:
            return
        elapsed = self.clock() - self.start
        left = elapsed / self.done * max(self.total - self.done, 0) if self.done else 0.0
        line = (f"{self.label}: {self.done}/{self.total} ({100 * self.done / self.total:.0f} %)"
                f", {_duration(elapsed)} elapsed, about {_duration(left)} left")
        self.log(line + (f"; {detail}" if detail else ""))
