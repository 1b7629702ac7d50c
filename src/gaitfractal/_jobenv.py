"""The environment the pipeline's processes run in: glibc's allocator told to keep large
freed blocks (docs/method.md §6.1).

Every series the pipeline processes allocates NumPy temporaries of a few MiB (the
wavelet filter bank and the FFTs of the Hölder estimator: 53 scales x 6000 samples for
3000 strides; the surrogates; DFA's windows). With glibc's defaults a freed block of that
size goes back to the kernel (unmapped, or trimmed from the heap's top), so the next one
is faulted in again page by page: on a 2-core VM that made up about 40 % of the Hölder
estimator's time and 15 % of a design point's. Raising the two thresholds keeps the
blocks in the process; the arithmetic, and so every output byte, is unchanged (allocation
never changes what NumPy computes; ``make bench`` times both environments and checks that
their statistics agree exactly).

The Snakefile adds :func:`job_environment` to its own environment, which every job (and
its worker processes) inherits, under plain ``snakemake`` as under the SLURM profile;
the Makefile runs pytest and the benchmarks under it (``python -m gaitfractal._jobenv``
prints it as ``NAME=value``). A tunable the user has already set is kept. Elsewhere than
Linux nothing is set.

Examples
--------
>>> env = job_environment({"GLIBC_TUNABLES": "glibc.malloc.trim_threshold=1"},
...                       platform="linux")
>>> env["GLIBC_TUNABLES"]
'glibc.malloc.trim_threshold=1:glibc.malloc.mmap_threshold=33554432'
>>> job_environment({}, platform="darwin")
{}
"""

from __future__ import annotations

import os
import sys
from collections.abc import Mapping

__all__ = ["MALLOC_TUNABLES", "job_environment"]

_MIB = 2**20

#: glibc's malloc tunables (``GLIBC_TUNABLES``, glibc >= 2.26): blocks up to 32 MiB (the
#: largest mmap threshold glibc accepts on 64-bit systems) come from the heap, and the
#: heap's top is returned to the kernel only above 64 MiB free.
MALLOC_TUNABLES: dict[str, int] = {
    "glibc.malloc.mmap_threshold": 32 * _MIB,
    "glibc.malloc.trim_threshold": 64 * _MIB,
}


def job_environment(environ: Mapping[str, str] = os.environ, *,
                    platform: str = sys.platform) -> dict[str, str]:
    """The variables to set for the pipeline's processes, given the current environment.

    Parameters
    ----------
    environ : mapping
        The environment the processes would otherwise get.
    platform : str
        ``sys.platform``; the tunables are glibc's, so only ``linux`` gets them.

    Returns
    -------
    dict
        ``{"GLIBC_TUNABLES": ...}``: the tunables already in ``environ`` first (each one
        set there is kept), then :data:`MALLOC_TUNABLES`; empty elsewhere than Linux.
    """
    if not platform.startswith("linux"):
        return {}
    items = [t for t in environ.get("GLIBC_TUNABLES", "").split(":") if t]
    named = {t.split("=", 1)[0] for t in items}
    items += [f"{k}={v}" for k, v in MALLOC_TUNABLES.items() if k not in named]
    return {"GLIBC_TUNABLES": ":".join(items)}


if __name__ == "__main__":  # for the Makefile: env $(python -m gaitfractal._jobenv) CMD
    print(" ".join(f"{k}={v}" for k, v in job_environment().items()))
