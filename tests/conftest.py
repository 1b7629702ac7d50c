"""Shared fixtures: a local PhysioNet-like HTTP server with fault injection, a small
umwdb-like database the tests build themselves, the read-only real PhysioNet copy, and the
Snakemake runs built once per test session and shared by the workflow tests (the
data-independent results/model/ outputs, and the umwdb-like database's full run).
"""

from __future__ import annotations

import fcntl
import gzip
import hashlib
import http.server
import json
import os
import re
import shutil
import subprocess
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

REPO = Path(__file__).resolve().parents[1]
_SHARED = Path(os.environ.get("GAITFRACTAL_SHARED_PHYSIONET",
                              REPO.parent / "shared" / "physionet" / "files"))
PACE_MEAN = {"slow": 1.45, "normal": 1.1, "fast": 0.95}


def pytest_configure(config):
    os.environ.setdefault("MPLBACKEND", "Agg")


def pytest_collection_modifyitems(config, items):
    """Run the end-to-end Snakemake tests first, then the other slow ones: ``make test``
    hands the tests out one at a time to a process per core (pytest-xdist), and a long
    test handed out last would run alone at the end. Among the Snakemake tests, the one
    that builds the session's shared runs (:func:`umwdb_run`) goes first, those that need
    none next, then those that need the model's run, and those that copy the umwdb-like
    run last (by then it is built)."""
    def rank(item):
        uses = set(getattr(item, "fixturenames", ()))
        shared = (3 if "umwdb_copy" in uses else 0 if "umwdb_run" in uses
                  else 2 if "model_run" in uses else 1)
        return (item.get_closest_marker("workflow") is None,
                item.get_closest_marker("slow") is None, shared)

    items.sort(key=rank)  # stable: the order within each rank is kept


@pytest.fixture(scope="session")
def shared_physionet() -> Path:
    """The read-only real PhysioNet files (``files/<db>/<version>``); skip when absent."""
    if not (_SHARED / "gait-maturation-db" / "1.0.0" / "SHA256SUMS.txt").is_file():
        pytest.skip(f"real PhysioNet test data not found at {_SHARED} (it sits beside the "
                    "repository on the project's machines; set GAITFRACTAL_SHARED_PHYSIONET "
                    "to a copy of physionet files/ to run these tests)")
    return _SHARED


def write_sha256sums(root: Path) -> None:
    """Write a PhysioNet-style SHA256SUMS.txt listing every file under ``root``."""
    lines = []
    for path in sorted(p for p in root.rglob("*") if p.is_file()):
        if path.name == "SHA256SUMS.txt":
            continue
        digest = hashlib.sha256(path.read_bytes()).hexdigest()
        lines.append(f"{digest}  {path.relative_to(root).as_posix()}")
    (root / "SHA256SUMS.txt").write_text("\n".join(lines) + "\n")


def ar1_strides(rng: np.random.Generator, n: int, mean: float, *, cv: float = 0.03,
                a: float = 0.9) -> np.ndarray:
    """A correlated stride series with the given mean and coefficient of variation."""
    x = np.empty(n)
    x[0] = rng.standard_normal()
    eps = rng.standard_normal(n) * np.sqrt(1 - a * a)
    for i in range(1, n):
        x[i] = a * x[i - 1] + eps[i]
    return mean * (1 + cv * x)


def build_umwdb_like(root: Path, *, subjects: int = 2, n_free: int = 600, seed: int = 7,
                     wfdb_subject: int | None = 2, pauses: bool = True) -> Path:
    """Write a small umwdb-like database at ``root/umwdb/1.0.0`` and return that path.

    Subject k walks slow / normal / fast free (``n_free`` strides) and with a metronome
    (half as many), as ``data/<k><m?><s|n|f>.txt``: two-column text, except subject 1's
    metronome walks (one-column) and ``wfdb_subject``'s metronome walks (WFDB header plus
    ``.str`` annotation). Free walks get a few pauses (long intervals) to clean away.
    """
    import wfdb

    rng = np.random.default_rng(seed)
    base = root / "umwdb" / "1.0.0"
    data = base / "data"
    data.mkdir(parents=True, exist_ok=True)
    for k in range(1, subjects + 1):
        for metronome in (False, True):
            for pace, mean in PACE_MEAN.items():
                n = n_free // 2 if metronome else n_free
                x = ar1_strides(rng, n, mean * (1 + 0.02 * (k - 1)))
                if pauses and not metronome:
                    x[rng.choice(np.arange(100, n), 3, replace=False)] = 4.5
                x = np.round(x, 4)
                t = np.round(np.cumsum(x), 4)
                name = f"{k}{'m' if metronome else ''}{pace[0]}"
                if metronome and k == wfdb_subject:
                    samples = np.round(np.concatenate([[0.0], t]) * 300).astype(int) + 30
                    wfdb.wrann(name, "str", samples, symbol=["N"] * samples.size, fs=300,
                               write_dir=str(data))
                    (data / f"{name}.hea").write_text(f"{name} 0 300 {samples[-1] + 300}\n")
                elif metronome and k == 1:
                    (data / f"{name}.txt").write_text("".join(f"{v:.4f}\n" for v in x))
                else:
                    (data / f"{name}.txt").write_text(
                        "".join(f"{a:.4f}\t{b:.4f}\n" for a, b in zip(t, x, strict=True)))
    (base / "README.txt").write_text("umwdb-like test database built by the test suite\n")
    write_sha256sums(base)
    return base


#: Age in months of each child of :func:`build_maturation_like` (two per age band).
CHILD_MONTHS = (40, 52, 80, 100, 130, 160)


def build_maturation_like(root: Path, *, n: int = 400, seed: int = 5) -> Path:
    """Write a small gait-maturation-db-like database at ``root/gait-maturation-db/1.0.0``
    (``data/<subject>-<age in months>.txt``, two-column text; the children's strides
    shorten and steady with age) and return that path."""
    rng = np.random.default_rng(seed)
    base = root / "gait-maturation-db" / "1.0.0"
    (base / "data").mkdir(parents=True, exist_ok=True)
    for k, months in enumerate(CHILD_MONTHS, start=1):
        x = np.round(ar1_strides(rng, n, 1.0 - months / 1000, cv=0.06 - months / 5000,
                                 a=0.6 + months / 500), 4)
        t = np.round(np.cumsum(x), 4)
        (base / "data" / f"{k}-{months}.txt").write_text(
            "".join(f"{a:.4f}\t{b:.4f}\n" for a, b in zip(t, x, strict=True)))
    (base / "README.txt").write_text("gait-maturation-db-like test database\n")
    write_sha256sums(base)
    return base


@pytest.fixture
def umwdb_mirror(tmp_path) -> Path:
    """A mirror directory ``<mirror>/umwdb/1.0.0/...`` holding a small umwdb-like tree."""
    mirror = tmp_path / "mirror"
    build_umwdb_like(mirror)
    return mirror


class _Handler(http.server.SimpleHTTPRequestHandler):
    """Serves files from the server's root; ``server.faults`` maps a URL path to a fault."""

    def log_message(self, *args):  # keep test output quiet
        pass

    def _body(self) -> bytes:
        return Path(self.translate_path(self.path)).read_bytes()

    def _send(self, status: int, body: bytes, headers: dict | None = None) -> None:
        self.send_response(status)
        for key, value in {"Content-Length": str(len(body)), **(headers or {})}.items():
            self.send_header(key, value)
        self.end_headers()
        self.wfile.write(body)

    def do_GET(self):
        fault = self.server.faults.get(self.path)
        self.server.hits[self.path] = self.server.hits.get(self.path, 0) + 1
        self.server.request_headers[self.path] = dict(self.headers)
        if isinstance(fault, tuple):  # (mode, argument...)
            mode, *args = fault
            if mode == "stall":  # no response at all for args[0] seconds
                time.sleep(args[0])
                return
            if mode == "trickle":  # headers at once, then one byte every args[0] seconds
                body = self._body()
                self.send_response(200)
                self.send_header("Content-Length", str(len(body)))
                self.end_headers()
                try:
                    for i in range(min(len(body), args[1] if len(args) > 1 else 10**9)):
                        self.wfile.write(body[i:i + 1])
                        self.wfile.flush()
                        time.sleep(args[0])
                except (BrokenPipeError, ConnectionResetError):
                    pass
                self.close_connection = True
                return
            if mode == "retry-after":  # HTTP 429 with Retry-After: args[1] the first args[0] times
                if self.server.hits[self.path] <= args[0]:
                    self._send(429, b"slow down", {"Retry-After": str(args[1])})
                    return
                fault = None
        if fault == "gzip":  # compressed whatever the client asked for, as some proxies do
            body = gzip.compress(self._body(), mtime=0)
            self._send(200, body, {"Content-Encoding": "gzip"})
            return
        if fault == "redirect-loop":
            self.send_response(302)
            self.send_header("Location", self.path)
            self.send_header("Content-Length", "0")
            self.end_headers()
            return
        if fault == "html":  # a login page served with 200 in place of the file
            self._send(200, b"<html><body>Please log in</body></html>",
                       {"Content-Type": "text/html; charset=utf-8"})
            return
        if fault == "403":
            self.send_error(403)
            return
        if fault == "latin1":  # the file's bytes re-encoded, not UTF-8
            self._send(200, "caf\xe9 \xb5\n".encode("latin-1"))
            return
        if fault == "404":
            self.send_error(404)
            return
        if isinstance(fault, int):  # fail with HTTP 500 this many times, then serve
            if self.server.hits[self.path] <= fault:
                self.send_error(500)
                return
        if fault == "500":
            self.send_error(500)
            return
        if fault == "truncate":
            body = self._body()
            self.send_response(200)
            self.send_header("Content-Length", str(len(body)))
            self.end_headers()
            self.wfile.write(body[: len(body) // 2])
            self.wfile.flush()
            self.close_connection = True
            return
        super().do_GET()


class LocalServer:
    """A threaded HTTP server on 127.0.0.1 serving ``root``; ``url`` is its base URL."""

    def __init__(self, root: Path):
        handler = lambda *a, **k: _Handler(*a, directory=str(root), **k)  # noqa: E731
        self.httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
        self.httpd.faults, self.httpd.hits, self.httpd.request_headers = {}, {}, {}
        self.root = root
        self.url = f"http://127.0.0.1:{self.httpd.server_address[1]}"
        # a short poll interval: shutdown() waits for it, at every test's teardown
        self.thread = threading.Thread(target=self.httpd.serve_forever, args=(0.02,),
                                       daemon=True)
        self.thread.start()

    @property
    def faults(self) -> dict:
        return self.httpd.faults

    @property
    def hits(self) -> dict:
        return self.httpd.hits

    @property
    def request_headers(self) -> dict:
        return self.httpd.request_headers

    def close(self):
        self.httpd.shutdown()
        self.httpd.server_close()


@pytest.fixture
def http_root(tmp_path) -> Path:
    root = tmp_path / "served"
    root.mkdir()
    return root


@pytest.fixture
def server(http_root):
    """A local server over ``http_root``, which tests fill (copies, built trees)."""
    srv = LocalServer(http_root)
    yield srv
    srv.close()


@pytest.fixture
def served_maturation(http_root, shared_physionet, server):
    """The real gait-maturation-db files, copied under the local server's root."""
    shutil.copytree(shared_physionet / "gait-maturation-db",
                    http_root / "gait-maturation-db")
    return server


def build_local_cohort(root: Path, *, per_group: int = 4, n: int = 450, seed: int = 11
                       ) -> Path:
    """A lab's own stride files under ``root`` (names no preset knows) and a hand-written
    sample sheet beside them; returns the sheet's path.

    Two groups of ``per_group`` subjects, one walk each: "PD" (weakly correlated, more
    variable strides) and "control"; files in nested folders as two-column tab text,
    two-column comma text or one-column text. The sheet has covariates age_years and sex.
    """
    rng = np.random.default_rng(seed)
    lines = ["record\tpath\tsubject\tgroup\tage_years\tsex"]
    for g, (group, folder, a, cv) in enumerate((("PD", "patients/visit1", 0.5, 0.05),
                                                ("control", "controls", 0.95, 0.025))):
        for k in range(1, per_group + 1):
            x = np.round(ar1_strides(rng, n, 1.05 + 0.02 * k, cv=cv, a=a), 4)
            t = np.round(np.cumsum(x), 4)
            style = k % 3
            name = {0: f"{group}_{k:02d}_walk.csv", 1: f"s{k}-{group.lower()}.txt",
                    2: f"{group.lower()}{k}.dat"}[style]
            path = root / folder / name
            path.parent.mkdir(parents=True, exist_ok=True)
            if style == 0:
                path.write_text("".join(f"{u:.4f},{v:.4f}\n" for u, v in zip(t, x, strict=True)))
            elif style == 1:
                path.write_text("".join(f"{u:.4f}\t{v:.4f}\n" for u, v in zip(t, x, strict=True)))
            else:
                path.write_text("".join(f"{v:.4f}\n" for v in x))
            subject = f"{group[0].lower()}{k}"
            lines.append(f"{subject}-walk\t{folder}/{name}\t{subject}\t{group}\t"
                         f"{60 + 3 * k + 5 * g}\t{'FM'[k % 2]}")
    sheet = root.parent / "samples.tsv"
    sheet.write_text("\n".join(lines) + "\n")
    return sheet


# --- a toy model for the inference engine ----------------------------------------
def toy_simulate(points: pd.DataFrame) -> pd.DataFrame:
    """A cheap stand-in for the model: statistics that are smooth known functions of the
    log parameters (A, gamma, r0 / C) with Gaussian noise, seeded per point."""
    out = points.reset_index(drop=True).copy()
    la, lg, lr = np.log(out.A), np.log(out.gamma), np.log(out.r0 / out.C)
    mean = np.c_[-0.3 * la + 0.1 * lr, 0.8 * lg + 0.1 * la, 0.2 * lr - 0.2 * la,
                 1.0 * lg - 0.05 * la]
    z = np.array([np.random.default_rng(int(s)).standard_normal(4) for s in out.seed])
    y = mean + 0.1 * z
    for j, k in enumerate(("h0", "log_sigma", "alpha", "log_cv")):
        out[k] = y[:, j]
    out["ok"] = True
    return out


# --- Snakemake runs ------------------------------------------------------------------
SNAKEMAKE = Path(sys.executable).with_name("snakemake")

# The inference engine at a size that checks its plumbing (a 64-point design in two chunks,
# linear emulators, short chains); its statistics are tested in tests/fit/test_engine.py.
ENGINE_SMALL = ("engine_design_points=64", "engine_chunk=32", "engine_degree=1",
                "engine_local_degree=1", "engine_rounds=1", "engine_local_points=32",
                "engine_check_points=4", "engine_check_replicates=2", "engine_walkers=8",
                "engine_steps=60", "engine_burn=20", "fit_predictive_draws=4")

# Small ensembles, grids and bootstraps: the workflow tests check the plumbing; the
# statistics are tested on their own in test_holder, test_scpg and test_fit.
SMALL = ("surrogates_n=8", "scpg_n_seeds=3", "scpg_strides_slow=700", "scpg_strides_normal=700",
         "scpg_strides_fast=700", "fit_n_seeds=3", "fit_A_per_octave=1", "fit_refine=1",
         "fit_n_boot=20", "fit_paper_n_seeds=3", "fit_paper_gammas=0.01,0.02",
         "check_fgn_n=3", "check_fgn_H=0.5,0.8", "check_fgn_lengths=512",
         "lyapunov_A=1,4", "lyapunov_mu=1", "lyapunov_n_init=2", "lyapunov_duration=120",
         "lyapunov_transient=20", *ENGINE_SMALL)


def run_snakemake(workdir: Path, *config: str, targets: tuple[str, ...] = (),
                  extra: tuple[str, ...] = (), plain: bool = False
                  ) -> subprocess.CompletedProcess:
    """Run the repository's Snakefile in ``workdir`` with its own copy of config/
    (``plain``: as a user types it, without --show-failed-logs)."""
    if not (workdir / "config").exists():
        shutil.copytree(REPO / "config", workdir / "config")
    cmd = [str(SNAKEMAKE), "-s", str(REPO / "Snakefile"), "-d", str(workdir), "-j2",
           *(() if plain else ("--show-failed-logs",)), *extra, *targets,
           "--config", *config]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=600)


def fixture_config(server) -> tuple[str, ...]:
    """The umwdb-like database's configuration (``server``: a LocalServer or its URL)."""
    url = getattr(server, "url", server)
    return (f"physionet_base_url={url}", "expected_records=12", "min_strides=50",
            "download_retries=1", "download_backoff=0.01", *SMALL)


def jobs_run(proc: subprocess.CompletedProcess) -> dict[str, int]:
    """The rules a Snakemake run ran (its "rule <name>:" lines), with their job counts."""
    counts: dict[str, int] = {}
    for m in re.finditer(r"^(?:local)?(?:rule|checkpoint) (\w+):$", proc.stdout + proc.stderr,
                         re.MULTILINE):
        counts[m.group(1)] = counts.get(m.group(1), 0) + 1
    return counts


def copy_run(src: Path, dst: Path, parts: tuple[str, ...] = ("config", "data", "results")
             ) -> None:
    """Copy a finished run's ``parts`` and Snakemake's records of its outputs
    (.snakemake/metadata) into ``dst``, modification times kept: Snakemake takes the
    copies as up to date (and reruns what another configuration would change)."""
    for part in (*parts, ".snakemake/metadata"):
        if (src / part).exists():
            shutil.copytree(src / part, dst / part, dirs_exist_ok=True,
                            copy_function=shutil.copy2)


@pytest.fixture(scope="session")
def shared_tmp(tmp_path_factory) -> Path:
    """A directory that every pytest-xdist worker of this session shares."""
    base = tmp_path_factory.getbasetemp()
    return base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base


def build_once(shared: Path, name: str, build: Callable[[Path], None]) -> Path:
    """``shared/name``, built by ``build`` once per session: the first worker to ask builds
    it under a file lock, the others wait for it; a failed build fails them all."""
    out = shared / name
    with open(shared / f"{name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            if (out / "FAILED").exists():
                pytest.fail(f"the shared run {name} failed:\n{(out / 'FAILED').read_text()}")
            if not (out / "DONE").exists():
                shutil.rmtree(out, ignore_errors=True)
                out.mkdir(parents=True)
                try:
                    build(out)
                except BaseException as err:
                    (out / "FAILED").write_text(f"{type(err).__name__}: {err}"[-5000:])
                    raise
                (out / "DONE").touch()
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)
    return out


# The data-independent outputs (results/model/) and the umwdb-like database's
# paper-setting ensembles, which depend on the model's settings alone.
MODEL_RULES = ("estimator_check", "lyapunov", "fit_paper_model", "paper_model_md")
MODEL_TARGETS = (
    "results/model/estimator_fgn.tsv", "results/model/figures/estimator_fgn.png",
    "results/model/estimator_fgn.md", "results/model/paper_model_fit.tsv",
    "results/model/paper_model.md", "results/model/lyapunov.tsv",
    "results/model/figures/lyapunov.png", "results/model/lyapunov.md",
    *(f"results/umwdb/scpg/paper/{pace}{s}.tsv" for pace in PACE_MEAN
      for s in ("", "-h", "-summary")))


@pytest.fixture(scope="session")
def model_run(shared_tmp) -> Path:
    """The working directory of a run of :data:`MODEL_TARGETS` at :data:`SMALL`, built once
    per session; :func:`copy_run` it into a test's working directory."""
    def build(out: Path) -> None:
        proc = run_snakemake(out / "work", *SMALL, targets=MODEL_TARGETS)
        assert proc.returncode == 0, proc.stderr[-3000:]

    return build_once(shared_tmp, "model", build) / "work"


@dataclass(frozen=True)
class SharedRun:
    """A finished Snakemake run: its working directory (read only: copy it), the
    configuration it ran with, and what it printed."""
    work: Path
    config: tuple[str, ...]
    url: str
    proc: subprocess.CompletedProcess


@pytest.fixture(scope="session")
def umwdb_run(shared_tmp, model_run) -> SharedRun:
    """The whole pipeline (target all) on an umwdb-like database served by a local server,
    the model's outputs copied in from :func:`model_run`; built once per session."""
    def build(out: Path) -> None:
        build_umwdb_like(out / "served")
        srv = LocalServer(out / "served")
        try:
            copy_run(model_run, out / "work")
            config = fixture_config(srv)
            proc = run_snakemake(out / "work", *config)
        finally:
            srv.close()
        (out / "run.json").write_text(json.dumps(
            {"config": config, "url": srv.url, "stdout": proc.stdout, "stderr": proc.stderr}))
        assert proc.returncode == 0, proc.stderr[-3000:]

    out = build_once(shared_tmp, "umwdb", build)
    run = json.loads((out / "run.json").read_text())
    return SharedRun(out / "work", tuple(run["config"]), run["url"],
                     subprocess.CompletedProcess([], 0, run["stdout"], run["stderr"]))


@pytest.fixture
def umwdb_copy(umwdb_run, tmp_path) -> Path:
    """A working directory of this test's own holding a copy of :func:`umwdb_run`."""
    work = tmp_path / "work"
    copy_run(umwdb_run.work, work)
    return work
