"""The package's layering, checked on its source (docs/method.md §8, issue: architecture).

- the core (settings, vocabulary, conditions, paper facts, seed streams, io, validation,
  config machinery) imports no stage subpackage;
- no import hides inside a function (heavy dependencies are imported at the top of the
  modules that need them; packages load those modules lazily);
- Markdown is written only in ``report/`` (a string literal that is a Markdown table row
  or heading, outside a docstring);
- no module is longer than 600 lines.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "gaitfractal"
STAGES = ("data", "estimators", "model", "fit", "figures", "report")
CORE = ("settings", "_config", "_config_files", "vocabulary", "conditions", "paper", "rng",
        "io", "_validation", "_progress")
MODULES = sorted(PACKAGE.rglob("*.py"))
MAX_LINES = 600
#: Modules longer than MAX_LINES that hold one concept, and why.
ONE_CONCEPT: dict[str, str] = {}
#: Modules whose '# ' strings are YAML comments, not Markdown.
YAML_WRITERS = ("_config.py", "_config_files.py")


def _rel(path: Path) -> str:
    return str(path.relative_to(PACKAGE.parent))


def _tree(path: Path) -> ast.Module:
    return ast.parse(path.read_text(encoding="utf-8"), filename=str(path))


def _imported(node: ast.Import | ast.ImportFrom) -> list[str]:
    if isinstance(node, ast.Import):
        return [a.name for a in node.names]
    if node.level:  # relative imports are not used in this package
        return [f".{node.module or ''}"]
    return [node.module or ""] + [f"{node.module}.{a.name}" for a in node.names]


def _docstrings(tree: ast.Module) -> set[int]:
    ids = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                ids.add(id(body[0].value))
    return ids


@pytest.mark.parametrize("name", CORE)
def test_core_imports_no_stage(name):
    path = PACKAGE / f"{name}.py"
    files = [path] if path.exists() else sorted((PACKAGE / name).glob("*.py"))
    if not files:
        pytest.skip(f"{name} is not a module or package of this version")
    stages = {f"gaitfractal.{s}" for s in STAGES}
    bad = [f"{_rel(f)}:{node.lineno}: {mod}"
           for f in files
           for node in ast.walk(_tree(f)) if isinstance(node, ast.Import | ast.ImportFrom)
           for mod in _imported(node)
           if any(mod == s or mod.startswith(s + ".") for s in stages)]
    assert not bad, "the core imports a stage:\n" + "\n".join(bad)


# Third-party modules that take about a second to import and that most jobs never call
# (method §6.1): these alone may be imported inside the one function that needs them.
DEFERRED = ("emcee", "scipy.optimize", "scipy.spatial", "scipy.stats")


def _deferrable(node: ast.Import | ast.ImportFrom) -> bool:
    names = ([node.module or ""] if isinstance(node, ast.ImportFrom)
             else [a.name for a in node.names])
    return all(n in DEFERRED or n.startswith(tuple(d + "." for d in DEFERRED)) for n in names)


def test_no_import_inside_a_function():
    bad = []
    for path in MODULES:
        for fn in ast.walk(_tree(path)):
            if isinstance(fn, ast.FunctionDef | ast.AsyncFunctionDef):
                bad += [f"{_rel(path)}:{node.lineno} in {fn.name}()"
                        for node in ast.walk(fn)
                        if isinstance(node, ast.Import | ast.ImportFrom)
                        and not _deferrable(node)]
    assert not bad, "imports inside functions:\n" + "\n".join(sorted(set(bad)))


def test_the_deferred_imports_rule_can_fail():
    parse = lambda src: ast.parse(src).body[0]  # noqa: E731
    assert _deferrable(parse("from scipy.stats import qmc"))
    assert _deferrable(parse("import emcee"))
    assert not _deferrable(parse("from scipy import optimize"))
    assert not _deferrable(parse("import numpy, emcee"))
    assert not _deferrable(parse("from gaitfractal.fit import _engine"))


def _markdown(text: str) -> bool:
    lines = [line.strip() for line in text.splitlines()]
    return any(line.startswith(("| ", "|-", "|:")) or line.startswith(("# ", "## ", "### "))
               for line in lines)


def test_markdown_only_in_report():
    bad = []
    for path in MODULES:
        if path.parent.name == "report" or path.name in YAML_WRITERS:
            continue
        tree = _tree(path)
        docs = _docstrings(tree)
        for node in ast.walk(tree):
            if (isinstance(node, ast.Constant) and isinstance(node.value, str)
                    and id(node) not in docs and _markdown(node.value)):
                bad.append(f"{_rel(path)}:{node.lineno}: {node.value[:40]!r}")
    assert not bad, "Markdown written outside report/:\n" + "\n".join(bad)


def test_modules_are_short():
    long = {_rel(p): n for p in MODULES
            if (n := len(p.read_text(encoding="utf-8").splitlines())) > MAX_LINES
            and _rel(p) not in ONE_CONCEPT}
    assert not long, f"modules over {MAX_LINES} lines: {long}"


def test_the_markdown_check_can_fail():
    assert _markdown("| a | b |\n|---|---|") and _markdown("## Heading")
    assert not _markdown("a | b") and not _markdown("#hashtag")
