"""The public API of the stage packages: every name of __all__ resolves, from its one home,
to an object (not a module), however many submodules are loaded."""

from __future__ import annotations

import importlib
import pkgutil
import subprocess
import sys
import types

import pytest

import gaitfractal.data
import gaitfractal.estimators
import gaitfractal.figures
import gaitfractal.fit
import gaitfractal.model
import gaitfractal.report

PACKAGES = [gaitfractal.data, gaitfractal.estimators, gaitfractal.model, gaitfractal.fit,
            gaitfractal.figures, gaitfractal.report]


@pytest.mark.parametrize("package", PACKAGES, ids=lambda p: p.__name__)
def test_every_public_name_resolves_after_every_module_is_loaded(package):
    module_of = {name: module for module, names in package._HOMES.items() for name in names}
    assert sorted(package.__all__) == sorted(module_of)
    for info in pkgutil.iter_modules(package.__path__):
        importlib.import_module(f"{package.__name__}.{info.name}")
    for name in package.__all__:
        value = getattr(package, name)
        assert not isinstance(value, types.ModuleType), name
        home = importlib.import_module(module_of[name], package.__name__)
        assert value is getattr(home, name)
    with pytest.raises(AttributeError, match="no attribute"):
        package.no_such_name  # noqa: B018


def test_the_package_loads_no_heavy_module_until_used():
    code = ("import sys, gaitfractal.estimators, gaitfractal.report; "
            "from gaitfractal.estimators import process, surrogate_summary; "
            "from gaitfractal.report import headline_markdown, chaos_markdown; "
            "print(sorted(m for m in ('scipy.stats', 'pymultifracs') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "[]"
