"""A package's public names, each loaded from its module on first use (PEP 562).

A stage package (``gaitfractal.data``, ``.estimators``, ``.model``, ``.fit``, ``.figures``,
``.report``) lists which module holds each of its public names; importing the package
loads none of them, and the first use of a name imports its module, so that a Snakemake
job pays only for the modules (and the heavy dependencies: numba, scipy.stats,
pymultifracs, matplotlib, wfdb) that it calls.

Examples
--------
>>> import types, sys
>>> pkg = types.ModuleType("demo_pkg")
>>> sys.modules["demo_pkg"] = pkg
>>> pkg.__all__, pkg.__getattr__, pkg.__dir__ = exports("demo_pkg", {"math": ("sqrt",)})
>>> pkg.sqrt(9.0), pkg.__all__
(3.0, ['sqrt'])
>>> del sys.modules["demo_pkg"]
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Mapping, Sequence

__all__ = ["exports"]


def exports(package: str, homes: Mapping[str, Sequence[str]]
            ) -> tuple[list[str], Callable[[str], object], Callable[[], list[str]]]:
    """``(__all__, __getattr__, __dir__)`` of ``package`` whose public names live in the
    modules of ``homes`` (module -> its names; a module name starting with "." is relative
    to the package). A name listed twice is an error: every name has one home.
    """
    module_of: dict[str, str] = {}
    for module, names in homes.items():
        for name in names:
            if name in module_of:
                raise ValueError(f"{package}: {name!r} is listed under both "
                                 f"{module_of[name]!r} and {module!r}")
            module_of[name] = module
    namespace = sys.modules[package].__dict__

    def __getattr__(name: str) -> object:
        module = module_of.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(module, package), name)
        namespace[name] = value
        return value

    def __dir__() -> list[str]:
        return sorted({*namespace, *module_of})

    return sorted(module_of), __getattr__, __dir__
