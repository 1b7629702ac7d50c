"""`make demo`'s wall time from fresh clones, against a reference commit's, back to back:
`make time-demo` (about 25 minutes on 2 cores at the defaults).

The demo's time target (docs/method.md §6.2) is a speed target on a machine whose speed
drifts by half from hour to hour, so it is measured as a ratio against a reference timed
in the same run: the demo of ``--base`` (default 67120ab, the last commit before the
inference engine, whose fresh-clone demo took 5 min 21 s when the target was set). Each
run clones this repository into a temporary folder, checks out its commit and runs
``make demo`` there with empty installer caches (a fresh machine's install, the user's
own caches untouched), timing the whole command; the two commits alternate in ABBA order
(``--pairs`` pairs), so a drift of the machine's speed over the run cancels to first
order. The clones are removed after each run (their logs are kept in the work folder).

Writes results/timings/demo_against.md (pasted under the README's timings by
``make readme``). It informs, it does not gate: exit 0 when every run succeeded.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from _summary import cores

from gaitfractal.io import write_text

REPO = Path(__file__).resolve().parents[1]
OUT = REPO / "results" / "timings" / "demo_against.md"
#: The last commit before the inference engine (its demo: 5 min 21 s from a fresh clone).
BASE = "67120ab"
#: Environment a run must not inherit: the outer make's flags and variables, and this
#: clone's venv (each clone installs and uses its own).
_DROP = ("MAKEFLAGS", "MFLAGS", "MAKELEVEL", "MAKEOVERRIDES", "VIRTUAL_ENV", "PYTHONPATH")


@dataclass(frozen=True)
class Run:
    """One timed ``make demo``: the commit, its wall time and the parts the run wrote."""

    label: str
    commit: str
    total: float
    install: float | None
    demo: float | None


def order(pairs: int) -> list[str]:
    """The runs' order, ABBA: "base", "head", "head", "base", ... (``2 * pairs`` runs).

    Examples
    --------
    >>> order(2)
    ['base', 'head', 'head', 'base']
    """
    if pairs < 1:
        raise ValueError(f"pairs must be >= 1, got {pairs}")
    runs: list[str] = []
    for i in range(pairs):
        runs += ["base", "head"] if i % 2 == 0 else ["head", "base"]
    return runs


def minutes(seconds: float | None) -> str:
    """``m:ss`` of a duration, or "-" where the run wrote none.

    Examples
    --------
    >>> minutes(321.4), minutes(None)
    ('5:21', '-')
    """
    if seconds is None:
        return "-"
    s = round(seconds)
    return f"{s // 60}:{s % 60:02d}"


def summary(runs: Sequence[Run], *, head: str, base: str, n_cores: int) -> str:
    """The Markdown of the runs: a table, then the ratios of head's sums to base's."""
    lines = [f"`make demo` from fresh clones ({n_cores} cores, empty installer caches), "
             f"{head} against {base}, timed back to back by `make time-demo`:", "",
             "| run | commit | total | install | demo |", "|---|---|---|---|---|"]
    lines += [f"| {i + 1} | {r.commit} | {minutes(r.total)} | {minutes(r.install)} | "
              f"{minutes(r.demo)} |" for i, r in enumerate(runs)]
    head_runs = [r for r in runs if r.label == "head"]
    base_runs = [r for r in runs if r.label == "base"]
    ratio = sum(r.total for r in head_runs) / sum(r.total for r in base_runs)
    lines += ["", f"- total, head / base: {ratio:.3f}"]
    if all(r.demo is not None for r in runs):
        demo_ratio = sum(r.demo for r in head_runs) / sum(r.demo for r in base_runs)
        lines.append(f"- the demo alone (no install), head / base: {demo_ratio:.3f}")
    return "\n".join(lines) + "\n"


def _git(*args: str, cwd: Path = REPO) -> str:
    return subprocess.run(["git", *args], cwd=cwd, check=True, capture_output=True,
                          text=True).stdout.strip()


def resolve(ref: str) -> str:
    """The short hash of ``ref`` in this repository (SystemExit with advice if absent)."""
    try:
        return _git("rev-parse", "--short", "--verify", f"{ref}^{{commit}}")
    except subprocess.CalledProcessError:
        raise SystemExit(f"error: commit {ref!r} is not in this clone's history; fetch it "
                         "(a shallow clone lacks it: git fetch --unshallow) or pass "
                         "--base another commit") from None


def run_environment(workdir: Path, name: str) -> dict[str, str]:
    """The environment of one run: empty caches of its own, no outer make or venv."""
    env = {k: v for k, v in os.environ.items() if k not in _DROP}
    venv_bin = str(REPO / ".venv" / "bin")
    env["PATH"] = os.pathsep.join(p for p in env.get("PATH", "").split(os.pathsep)
                                  if p and os.path.realpath(p) != os.path.realpath(venv_bin))
    env["UV_CACHE_DIR"] = str(workdir / f"{name}-uv-cache")
    env["PIP_NO_CACHE_DIR"] = "1"
    return env


def _read_seconds(path: Path) -> float | None:
    try:
        return float(path.read_text().split()[0])
    except (OSError, ValueError, IndexError):
        return None


def time_one(label: str, commit: str, workdir: Path, name: str, jobs: int,
             env: Mapping[str, str]) -> Run:
    """Clone, check out ``commit``, run ``make demo`` and time it; the clone is removed."""
    clone = workdir / name
    log = workdir / f"{name}.log"
    try:
        subprocess.run(["git", "clone", "-q", str(REPO), str(clone)], check=True)
        _git("checkout", "-q", commit, cwd=clone)
    except subprocess.CalledProcessError as err:
        raise SystemExit(f"error: could not clone {REPO} at {commit} into {clone} "
                         f"({err}); is there room in {workdir}? (--workdir picks another "
                         "folder)") from None
    start = time.monotonic()
    with open(log, "w") as out:
        rc = subprocess.run(["make", "demo", f"JOBS={jobs}"], cwd=clone, env=dict(env),
                            stdout=out, stderr=subprocess.STDOUT).returncode
    total = time.monotonic() - start
    timings = clone / "results" / "timings"
    run = Run(label, commit, total, _read_seconds(timings / "install.s"),
              _read_seconds(timings / "demo.s"))
    shutil.rmtree(clone, ignore_errors=True)
    shutil.rmtree(workdir / f"{name}-uv-cache", ignore_errors=True)
    if rc != 0:
        tail = log.read_text().splitlines()[-15:]
        raise SystemExit(f"error: make demo at {commit} failed (exit {rc}); the end of "
                         f"{log}:\n" + "\n".join(tail))
    return run


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", default=BASE, help=f"the reference commit (default {BASE})")
    ap.add_argument("--pairs", type=int, default=2, help="pairs of runs, ABBA (default 2)")
    ap.add_argument("--jobs", type=int, default=2, help="make demo's JOBS (default 2)")
    ap.add_argument("--workdir", type=Path, default=None,
                    help="where the clones go (default: a new temporary folder)")
    args = ap.parse_args(argv)
    if args.pairs < 1:
        ap.error(f"--pairs must be >= 1, got {args.pairs}")
    commits = {"head": resolve("HEAD"), "base": resolve(args.base)}
    if _git("status", "--porcelain", "--untracked-files=no"):
        print("note: the working tree has uncommitted changes; the runs measure the "
              f"committed HEAD ({commits['head']})", flush=True)
    workdir = args.workdir or Path(tempfile.mkdtemp(prefix="gaitfractal-time-demo-"))
    workdir.mkdir(parents=True, exist_ok=True)
    runs = []
    for i, label in enumerate(order(args.pairs)):
        name = f"{i + 1}-{label}"
        run = time_one(label, commits[label], workdir, name, args.jobs,
                       run_environment(workdir, name))
        print(f"run {i + 1}: {label} {run.commit}: {minutes(run.total)} (install "
              f"{minutes(run.install)}, demo {minutes(run.demo)})", flush=True)
        runs.append(run)
    text = summary(runs, head=commits["head"], base=commits["base"], n_cores=cores())
    write_text(OUT, text)
    print(text + f"written: {OUT.relative_to(REPO)} (logs in {workdir})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
