"""Packaging: pyproject.toml declares every third-party module the package imports, and
every module of the package imports (what `pip install .` must give)."""

from __future__ import annotations

import ast
import importlib
import importlib.metadata
import pkgutil
import re
import sys
import tomllib

import gaitfractal

from conftest import REPO

SRC = REPO / "src" / "gaitfractal"


def _name(requirement: str) -> str:
    """A requirement's distribution name, normalised (PEP 503)."""
    name = re.match(r"\s*([A-Za-z0-9][A-Za-z0-9._-]*)", requirement).group(1)
    return re.sub(r"[-_.]+", "-", name).lower()


def third_party_imports() -> dict[str, list[str]]:
    """Top-level third-party modules imported anywhere in src/gaitfractal, with where."""
    found: dict[str, list[str]] = {}
    for path in sorted(SRC.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            else:
                continue
            for name in names:
                top = name.split(".")[0]
                if top not in sys.stdlib_module_names and top != "gaitfractal":
                    found.setdefault(top, []).append(str(path.relative_to(REPO)))
    return found


def test_every_third_party_import_is_a_declared_dependency():
    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    declared = {_name(r) for r in project["dependencies"]}
    providers = importlib.metadata.packages_distributions()
    imports = third_party_imports()
    assert {"numpy", "pymultifracs", "MFDFA"} <= set(imports)  # the scan sees the imports
    missing = {}
    for module, where in imports.items():
        dists = {_name(d) for d in providers.get(module, [])}
        assert dists, f"{module} (imported by {where[0]}) is not installed"
        if not dists & declared:
            missing[module] = (sorted(dists), where[0])
    assert not missing, f"imported but not in pyproject's dependencies: {missing}"


def test_the_test_extra_has_what_make_test_runs():
    extra = tomllib.loads((REPO / "pyproject.toml").read_text())["project"][
        "optional-dependencies"]["test"]
    assert {"pytest", "pytest-xdist"} <= {_name(r) for r in extra}


def _modules() -> list[str]:
    return sorted(m.name for m in pkgutil.walk_packages(gaitfractal.__path__, "gaitfractal."))


def test_every_module_imports():
    failed = {}
    for module in _modules():
        try:
            importlib.import_module(module)
        except Exception as err:  # noqa: BLE001 - every failure is reported
            failed[module] = f"{type(err).__name__}: {err}"
    assert not failed, failed


def test_the_module_list_is_the_source_tree():
    files = {".".join(("gaitfractal", *p.relative_to(SRC).with_suffix("").parts))
             for p in SRC.rglob("*.py")}
    files = {f.removesuffix(".__init__") for f in files} - {"gaitfractal"}
    assert set(_modules()) == files
