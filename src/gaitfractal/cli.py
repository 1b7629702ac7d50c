"""Command-line interface: ``gaitfractal <command> ...``.

Each subcommand is registered by an ``_add_<name>(subparsers)`` function that builds its
parser and sets ``func`` to the name of a handler ``(args) -> int``: a function of this
module, or one of ``gaitfractal._commands`` listed in ``_LAZY_HANDLERS`` (a handler that
needs the data readers or the estimators lives there, so that ``gaitfractal --help``
stays fast). To add a command, write such a pair and append the adder to ``_COMMANDS``.
"""

from __future__ import annotations

import argparse
import importlib
import math
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
import yaml
from numpy.typing import NDArray

from gaitfractal import __version__
from gaitfractal.settings import DownloadSettings

__all__ = ["build_parser", "main", "read_column"]

PROG = "gaitfractal"

#: Handlers defined in ``gaitfractal._commands``, imported when their command runs
#: (:func:`__getattr__`): they need the data readers and the estimators, which
#: ``gaitfractal --help`` should not load.
_LAZY_HANDLERS = ("run_fetch", "run_holder")


def __getattr__(name: str) -> object:
    """The stage-dependent command handlers, imported on first use (PEP 562)."""
    if name not in _LAZY_HANDLERS:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(importlib.import_module("gaitfractal._commands"), name)


class InputFileError(ValueError):
    """A data file that cannot be read; the message names the file (and line)."""


def read_column(path: str | Path, column: int = -1) -> NDArray[np.float64]:
    """Read one numeric column of a whitespace- or tab-separated text file.

    Blank lines and lines starting with ``#`` are skipped. ``column`` is a zero-based
    index; negative values count from the end (-1 = last column), per line.

    Raises
    ------
    InputFileError
        If the file cannot be opened, a line lacks the column, a value is not a finite
        number, or no values are found. The message names the file and the line.
    """
    path = Path(path)
    try:
        lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError as exc:
        raise InputFileError(f"{path}: cannot read file: {exc.strerror or exc}") from None
    values: list[float] = []
    for lineno, line in enumerate(lines, start=1):
        fields = line.split()
        if not fields or fields[0].startswith("#"):
            continue
        try:
            text = fields[column]
        except IndexError:
            raise InputFileError(
                f"{path}:{lineno}: no column {column} (zero-based) in a line with "
                f"{len(fields)} field(s)"
            ) from None
        try:
            value = float(text)
        except ValueError:
            raise InputFileError(f"{path}:{lineno}: not a number: {text!r}") from None
        if not math.isfinite(value):
            raise InputFileError(f"{path}:{lineno}: non-finite value: {text!r}")
        values.append(value)
    if not values:
        raise InputFileError(f"{path}: no numeric data found")
    return np.asarray(values)


# --------------------------------------------------------------------------------------
# holder
# --------------------------------------------------------------------------------------
def repository_config() -> Path | None:
    """``config/config.yaml`` of the checkout the package runs from, if there is one."""
    path = Path(__file__).resolve().parents[2] / "config" / "config.yaml"
    return path if path.is_file() else None


def _load_config(path: str | None) -> tuple[dict, str]:
    """The flat config of ``--config FILE``, else the repository's, else the defaults."""
    chosen = Path(path) if path else repository_config()
    if chosen is None:
        return {}, "built-in defaults (no config/config.yaml found)"
    try:
        config = yaml.safe_load(chosen.read_text(encoding="utf-8")) or {}
    except (OSError, yaml.YAMLError) as exc:
        raise InputFileError(f"{chosen}: cannot read the configuration: {exc}") from None
    if not isinstance(config, dict):
        raise InputFileError(f"{chosen}: a configuration must be a mapping of flat keys")
    return config, str(chosen)


def _add_holder(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "holder",
        help="Hölder and DFA summary of one stride file, cleaned as the pipeline cleans it",
        description=(
            "Read one stride file with the pipeline's reader (two-column or one-column "
            "text, or a WFDB header with its stride annotation), clean it with the "
            "pipeline's rule, and print Struzik's local Hölder exponents' Gaussian fit "
            "(h0, sigma) and the DFA alpha of the kept strides: the numbers the pipeline "
            "writes to holder_summary.tsv for the same record and configuration. "
            "Exit status 2 on an unreadable or unusable file."
        ),
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    p.add_argument("file", metavar="FILE",
                   help="stride file: text (time and interval, or intervals alone; "
                        "whitespace, tab or comma separated) or a WFDB .hea header")
    p.add_argument("--config", metavar="YAML", default=None,
                   help="configuration whose clean_*, holder_*, dfa_*, text_header_lines and "
                        "wfdb_annotation keys apply (default: the repository's "
                        "config/config.yaml, else the built-in defaults, which equal it)")
    p.add_argument("--column", type=int, default=None, metavar="N",
                   help="read this ZERO-based column of a text file of any width instead "
                        "(negative counts from the end); times are then the cumulative sum")
    p.add_argument("--no-clean", action="store_true",
                   help="analyse every stride, without the pipeline's cleaning")
    p.add_argument("--s-lo", type=float, default=None, metavar="S",
                   help="small scale of the local exponents, in samples (default: "
                        "holder_s_lo of the configuration)")
    p.add_argument("--voices", type=int, default=None, metavar="V",
                   help="wavelet scales per octave (default: holder_voices)")
    p.add_argument("--bin-width", type=float, default=None, metavar="W",
                   help="histogram bin of the Gaussian fit (default: holder_bin_width)")
    p.add_argument("--json", action="store_true", help="print the results as JSON")
    p.set_defaults(func="run_holder")


# --------------------------------------------------------------------------------------
# fetch
# --------------------------------------------------------------------------------------
def _add_fetch(subparsers: argparse._SubParsersAction) -> None:
    d = DownloadSettings()
    sp = subparsers.add_parser(
        "fetch", help="download (or refresh) a PhysioNet database, sha256-verified",
        description="Fetch every file listed in BASE/DATABASE/VERSION/SHA256SUMS.txt (or "
                    "implied by its RECORDS) into DEST, each verified against its sha256; "
                    "files already in place with the listed hash are kept, so a second "
                    "call re-fetches only what changed. Exit status 1 on a failed fetch.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    sp.add_argument("database", help="PhysioNet database, e.g. umwdb or gait-maturation-db")
    sp.add_argument("dest", help="target directory (created if needed)")
    sp.add_argument("--db-version", default=d.database_version, metavar="VERSION",
                    help="version directory of the database")
    sp.add_argument("--base-url", default=d.physionet_base_url, help="PhysioNet's file root")
    sp.add_argument("--mirror", default=None, metavar="DIR",
                    help="read from a local copy laid out as DIR/DATABASE/VERSION/ "
                         "instead of the network")
    sp.add_argument("--retries", type=int, default=d.retries,
                    help="retries per request (connection errors, HTTP 429/5xx, truncation)")
    sp.add_argument("--timeout", type=float, default=d.timeout,
                    help="seconds allowed per connection and per read")
    sp.set_defaults(func="run_fetch")


# --------------------------------------------------------------------------------------
# readme
# --------------------------------------------------------------------------------------
def _markers(block: str) -> tuple[str, str]:
    return f"<!-- {block}:start -->", f"<!-- {block}:end -->"


def _add_readme(subparsers: argparse._SubParsersAction) -> None:
    sp = subparsers.add_parser(
        "readme", help="put a run's headline results into the README",
        description="Replace the text between <!-- BLOCK:start --> and <!-- BLOCK:end --> "
                    "in README with the content of HEADLINE "
                    "(results/<database>/tables/headline.md).")
    sp.add_argument("readme", type=Path)
    sp.add_argument("headline", type=Path)
    sp.add_argument("--block", default="results",
                    help="name of the marked block to replace (default: results)")
    sp.set_defaults(func="_run_readme")


def _run_readme(args: argparse.Namespace) -> int:
    try:
        # bytes, not text mode: the rest of the README keeps its line endings exactly
        text = args.readme.read_bytes().decode("utf-8")
        body = args.headline.read_text(encoding="utf-8")
    except OSError as err:
        print(f"{PROG} readme: error: {err}; run the pipeline first (make demo or make "
              "reproduce)", file=sys.stderr)
        return 2
    begin, finish = _markers(args.block)
    start, end = text.find(begin), text.find(finish)
    if start < 0 or end < start:
        print(f"{PROG} readme: error: {args.readme} has no {begin} ... {finish} block",
              file=sys.stderr)
        return 2
    new = text[: start + len(begin)] + "\n" + body.rstrip() + "\n" + text[end:]
    tmp = args.readme.with_name(f".{args.readme.name}.tmp")
    tmp.write_bytes(new.encode("utf-8"))
    tmp.replace(args.readme)
    return 0


_COMMANDS: list[Callable[[argparse._SubParsersAction], None]] = [_add_holder, _add_fetch,
                                                                  _add_readme]


def build_parser() -> argparse.ArgumentParser:
    """The ``gaitfractal`` argument parser with all registered subcommands."""
    parser = argparse.ArgumentParser(
        prog=PROG, description="Fractal analysis of gait stride-interval series."
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for add in _COMMANDS:
        add(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (argparse usage errors give 2)."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version, usage errors
        return exc.code if isinstance(exc.code, int) else 1
    # a handler is named: those of gaitfractal._commands load only when they run
    return int(getattr(sys.modules[__name__], args.func)(args))


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
