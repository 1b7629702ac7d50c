"""Command-line interface: ``gaitfractal <command> ...``.

Each subcommand is registered by an ``_add_<name>(subparsers)`` function that builds its
parser and sets ``func`` to a handler ``(args) -> int``. To add a command, write such a
pair and append the adder to ``_COMMANDS``.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

__all__ = ["build_parser", "main", "read_column"]

PROG = "gaitfractal"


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
def _add_holder(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "holder",
        help="local Hölder exponents of a series (Gaussian fit, mean field, DFA)",
        description=(
            "Struzik's mean-field local Hölder exponents of one numeric column of a "
            "text file, with a Gaussian fit of their histogram and the DFA-1 alpha. "
            "Exit status 2 on an unreadable or unusable file."
        ),
    )
    p.add_argument(
        "file",
        metavar="FILE",
        help="whitespace/tab separated numeric text file "
        "('#' comments and blank lines are skipped)",
    )
    p.add_argument(
        "--column",
        type=int,
        default=-1,
        metavar="N",
        help="ZERO-based column index; negative counts from the end (default: -1, the last column)",
    )
    p.add_argument("--json", action="store_true", help="print the results as JSON")
    p.add_argument(
        "--s-lo",
        type=float,
        default=2.0,
        metavar="S",
        help="small scale of the local exponents, in samples (default: 2)",
    )
    p.add_argument(
        "--voices", type=int, default=8, metavar="V", help="wavelet scales per octave (default: 8)"
    )
    p.add_argument(
        "--bin-width",
        type=float,
        default=0.02,
        metavar="W",
        help="histogram bin width of the Gaussian fit (default: 0.02)",
    )
    p.set_defaults(func=_run_holder)


def _run_holder(args: argparse.Namespace) -> int:
    from gaitfractal.estimators import dfa_alpha, gaussian_fit, local_holder_exponents

    try:
        x = read_column(args.file, args.column)
        res = local_holder_exponents(x, s_lo=args.s_lo, voices=args.voices)
        fit = gaussian_fit(res.h, bin_width=args.bin_width)
        alpha = dfa_alpha(x)
    except (ValueError, RuntimeError) as exc:  # InputFileError, too short, fit failure
        msg = str(exc) if isinstance(exc, InputFileError) else f"{args.file}: {exc}"
        print(f"{PROG} holder: error: {msg}", file=sys.stderr)
        return 2
    out = {
        "file": str(args.file),
        "column": args.column,
        "length": int(x.size),
        "h0": fit.h0,
        "sigma": fit.sigma,
        "mean": fit.mean,
        "sd": fit.sd,
        "n": fit.n,
        "hbar": res.hbar,
        "alpha": alpha,
        "s_lo": res.s_lo,
        "voices": res.voices,
        "bin_width": fit.bin_width,
    }
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        width = max(len(k) for k in out)
        for key, value in out.items():
            text = f"{value:.4f}" if isinstance(value, float) else str(value)
            print(f"{key:<{width}}  {text}")
    return 0


def _add_fetch(subparsers: argparse._SubParsersAction) -> None:
    sp = subparsers.add_parser(
        "fetch", help="download (or refresh) a PhysioNet database, sha256-verified",
        description="Fetch every file listed in <base>/<database>/<version>/SHA256SUMS.txt "
                    "into DEST, verified; files already in place are kept.")
    sp.add_argument("database", help="e.g. umwdb or gait-maturation-db")
    sp.add_argument("dest", help="target directory")
    sp.add_argument("--version", dest="db_version", default="1.0.0")
    sp.add_argument("--base-url", default="https://physionet.org/files")
    sp.add_argument("--mirror", default=None,
                    help="local directory laid out as MIRROR/<database>/<version>/")
    sp.add_argument("--retries", type=int, default=3)
    sp.add_argument("--timeout", type=float, default=30.0)
    sp.set_defaults(func=_run_fetch)


def _run_fetch(args: argparse.Namespace) -> int:
    from gaitfractal.data.physionet import DownloadError, fetch_database

    try:
        report = fetch_database(args.dest, database=args.database, version=args.db_version,
                                base_url=args.base_url, mirror=args.mirror,
                                retries=args.retries, timeout=args.timeout,
                                log=lambda line: print(line, file=sys.stderr))
    except DownloadError as err:
        print(f"{PROG} fetch: error: {err}", file=sys.stderr)
        return 1
    print(report.summary())
    return 0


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
    sp.set_defaults(func=_run_readme)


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
    from gaitfractal import __version__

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
    return int(args.func(args))


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
