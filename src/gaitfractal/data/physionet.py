"""Fetch a PhysioNet database, verified file by file against its published sha256 sums.

A PhysioNet database version lives at ``{base_url}/{database}/{version}/`` and lists
every file with its hash in ``SHA256SUMS.txt`` (``<sha256>  <path>`` per line). This
module reads that index (or, for a database without one, ``RECORDS`` and the WFDB files
it implies), downloads each file over HTTP, or copies it from a local mirror laid out
like ``<mirror>/<database>/<version>/...``, streams it to a temporary name, checks its
hash and only then gives it its final name. ``MANIFEST.tsv`` records what was fetched.

Refreshing re-reads the index and re-fetches only files that are missing or whose hash
changed; files already in place are not touched, so their modification times (and
everything a workflow built from them) stay as they are.
"""

from __future__ import annotations

import csv
import hashlib
import os
import time
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path, PurePosixPath

import requests
from requests.adapters import HTTPAdapter
from urllib3.util.retry import Retry

from gaitfractal.io import write_text

__all__ = [
    "ChecksumError",
    "DownloadError",
    "FileEntry",
    "FetchReport",
    "fetch_database",
    "format_sha256sums",
    "parse_records",
    "parse_sha256sums",
    "read_manifest",
    "sha256_file",
]

MANIFEST_NAME = "MANIFEST.tsv"
MANIFEST_COLUMNS = ("path", "sha256", "bytes", "source_url", "retrieved_utc")
WFDB_SUFFIXES = (".hea", ".str")
_CHUNK = 1 << 16


class DownloadError(RuntimeError):
    """A file could not be fetched (network, HTTP status, truncated body, bad index)."""


class ChecksumError(DownloadError):
    """A fetched file's sha256 differs from the one the index lists."""


@dataclass(frozen=True)
class FileEntry:
    """One file of a database version: its relative path and expected sha256 (or None)."""

    path: str
    sha256: str | None


@dataclass(frozen=True)
class FetchReport:
    """What a fetch did: files fetched anew, files already in place, files left over."""

    fetched: tuple[str, ...]
    unchanged: tuple[str, ...]
    stale: tuple[str, ...]

    def summary(self) -> str:
        lines = [f"{len(self.fetched)} fetched, {len(self.unchanged)} unchanged"]
        lines += [f"  fetched: {p}" for p in self.fetched]
        lines += [f"  no longer listed (left in place): {p}" for p in self.stale]
        return "\n".join(lines)


def _safe_relpath(path: str, source: str, lineno: int) -> str:
    rel = PurePosixPath(path)
    if rel.is_absolute() or ".." in rel.parts or not rel.parts:
        raise DownloadError(f"{source}, line {lineno}: unsafe file path {path!r} in the index")
    return rel.as_posix()


def parse_sha256sums(text: str, *, source: str = "SHA256SUMS.txt") -> list[FileEntry]:
    """Parse PhysioNet's ``SHA256SUMS.txt``.

    Parameters
    ----------
    text : str
        File content, one ``<64 hex digits> <space(s) or *> <path>`` per line.
    source : str
        Name used in error messages.

    Returns
    -------
    list of FileEntry
        In file order.

    Raises
    ------
    DownloadError
        On a malformed line (naming the line) or an empty index.
    """
    entries = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        digest, _, rest = line.strip().partition(" ")
        path = rest.strip().lstrip("*")
        if len(digest) != 64 or any(c not in "0123456789abcdefABCDEF" for c in digest) or not path:
            raise DownloadError(
                f"{source}, line {lineno}: expected '<sha256>  <path>', got {line!r}"
            )
        entries.append(FileEntry(_safe_relpath(path, source, lineno), digest.lower()))
    if not entries:
        raise DownloadError(f"{source} lists no files")
    return entries


def format_sha256sums(digests: dict[str, str]) -> str:
    """Render ``{relative path: sha256}`` in PhysioNet's SHA256SUMS.txt format, sorted."""
    return "".join(f"{digests[p]}  {p}\n" for p in sorted(digests))


def parse_records(text: str, *, source: str = "RECORDS") -> list[FileEntry]:
    """Turn a WFDB ``RECORDS`` list into the header and stride-annotation files it implies.

    No hashes are published this way, so the entries carry ``sha256=None``.
    """
    entries = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        name = line.strip()
        if not name or name.startswith("#"):
            continue
        name = _safe_relpath(name, source, lineno)
        entries += [FileEntry(name + suffix, None) for suffix in WFDB_SUFFIXES]
    if not entries:
        raise DownloadError(f"{source} lists no records")
    return entries


def sha256_file(path: str | os.PathLike) -> str:
    """Return the hex sha256 of a file, read in chunks."""
    digest = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(_CHUNK), b""):
            digest.update(chunk)
    return digest.hexdigest()


def read_manifest(path: str | os.PathLike) -> dict[str, dict[str, str]]:
    """Read ``MANIFEST.tsv`` into ``{relative path: row}``; an absent file gives ``{}``."""
    path = Path(path)
    if not path.exists():
        return {}
    with path.open(newline="") as fh:
        return {row["path"]: row for row in csv.DictReader(fh, delimiter="\t")}


def _write_manifest(path: Path, rows: Iterable[dict[str, str]]) -> None:
    lines = ["\t".join(MANIFEST_COLUMNS)]
    lines += ["\t".join(str(row[c]) for c in MANIFEST_COLUMNS) for row in rows]
    write_text(path, "\n".join(lines) + "\n")


class _Source:
    """Where files come from: an HTTP base URL (with retries) or a local mirror directory."""

    def __init__(self, *, base_url: str, mirror: str | os.PathLike | None, database: str,
                 version: str, timeout: float, retries: int, backoff: float):
        self.database, self.version = database, version
        self.mirror = Path(mirror) / database / version if mirror else None
        self.root_url = f"{base_url.rstrip('/')}/{database}/{version}/"
        self.timeout, self.retries, self.backoff = timeout, retries, backoff
        self.session: requests.Session | None = None
        if self.mirror is None:
            retry = Retry(total=retries, connect=retries, read=retries, status=retries,
                          backoff_factor=backoff, status_forcelist=(429, 500, 502, 503, 504),
                          allowed_methods=("GET",), raise_on_status=False)
            self.session = requests.Session()
            self.session.mount("http://", HTTPAdapter(max_retries=retry))
            self.session.mount("https://", HTTPAdapter(max_retries=retry))

    def url(self, rel: str) -> str:
        if self.mirror is not None:
            return (self.mirror / rel).as_uri() if self.mirror.is_absolute() else str(
                self.mirror / rel)
        return self.root_url + rel

    def _unreachable(self, url: str, err: Exception) -> DownloadError:
        return DownloadError(
            f"could not reach {url} ({type(err).__name__}: {err}).\n"
            "Check the network, or fetch from a local copy laid out as "
            f"DIR/{self.database}/{self.version}/... (the pipeline's config key mirror=DIR, "
            "e.g. make reproduce CONFIG=mirror=DIR; the command line's --mirror DIR), "
            "or run the offline demo on the synthetic cohort: make demo"
        )

    def chunks(self, rel: str) -> Iterator[bytes]:
        """Yield the bytes of one file; raise DownloadError (FileNotFoundError if absent)."""
        if self.mirror is not None:
            path = self.mirror / rel
            if not path.is_file():
                raise FileNotFoundError(f"{path} is missing from the mirror")
            with path.open("rb") as fh:
                yield from iter(lambda: fh.read(_CHUNK), b"")
            return
        url = self.url(rel)
        try:
            resp = self.session.get(url, stream=True, timeout=self.timeout)
        except requests.exceptions.RetryError as err:
            raise DownloadError(f"{url}: server kept failing after {self.retries} retries "
                                f"({err})") from err
        except (requests.ConnectionError, requests.Timeout) as err:
            raise self._unreachable(url, err) from err
        with resp:
            if resp.status_code == 404:
                raise FileNotFoundError(f"{url}: 404 Not Found")
            if resp.status_code != 200:
                raise DownloadError(f"{url}: HTTP {resp.status_code} {resp.reason} "
                                    f"(after {self.retries} retries)")
            expected = resp.headers.get("Content-Length")
            n = 0
            try:
                for chunk in resp.iter_content(_CHUNK):
                    n += len(chunk)
                    yield chunk
            except (requests.exceptions.ChunkedEncodingError,
                    requests.exceptions.ConnectionError) as err:
                raise _Truncated(f"{url}: connection broke after {n} bytes ({err})") from err
            if expected is not None and n != int(expected):
                raise _Truncated(f"{url}: got {n} bytes, the server announced {expected}")

    def read_text(self, rel: str) -> str:
        return b"".join(self.fetch_with_retries(rel, lambda c: c)).decode("utf-8")

    def fetch_with_retries(self, rel: str, consume: Callable[[Iterator[bytes]], object]):
        """Run ``consume(chunks)``, retrying truncated transfers with backoff."""
        for attempt in range(self.retries + 1):
            try:
                return consume(self.chunks(rel))
            except _Truncated as err:
                if attempt == self.retries:
                    raise DownloadError(f"{err}; gave up after {attempt + 1} attempts") from err
                time.sleep(self.backoff * 2**attempt)
        raise AssertionError("unreachable")


class _Truncated(DownloadError):
    pass


def _fetch_index(src: _Source) -> tuple[list[FileEntry], str]:
    try:
        return parse_sha256sums(src.read_text("SHA256SUMS.txt"),
                                source=src.url("SHA256SUMS.txt")), "SHA256SUMS.txt"
    except FileNotFoundError:
        pass
    try:
        return parse_records(src.read_text("RECORDS"), source=src.url("RECORDS")), "RECORDS"
    except FileNotFoundError as err:
        raise DownloadError(
            f"neither SHA256SUMS.txt nor RECORDS found at {src.url('')}: check database="
            f"{src.database!r} and database_version={src.version!r}") from err


def _fetch_file(src: _Source, entry: FileEntry, final: Path) -> tuple[str, int]:
    """Stream one file to a temporary name beside ``final``, verify, rename. Return hash, size."""
    final.parent.mkdir(parents=True, exist_ok=True)
    tmp = final.with_name(f".{final.name}.{os.getpid()}.part")

    def consume(chunks: Iterator[bytes]) -> tuple[str, int]:
        digest, size = hashlib.sha256(), 0
        with tmp.open("wb") as fh:
            for chunk in chunks:
                digest.update(chunk)
                fh.write(chunk)
                size += len(chunk)
        return digest.hexdigest(), size

    try:
        actual, size = src.fetch_with_retries(entry.path, consume)
        if entry.sha256 is not None and actual != entry.sha256:
            raise ChecksumError(
                f"checksum mismatch for {entry.path} (from {src.url(entry.path)}): "
                f"expected sha256 {entry.sha256}, got {actual}. The file was discarded; "
                "the source may be corrupt or changed since its SHA256SUMS.txt was written."
            )
        os.replace(tmp, final)
        return actual, size
    finally:
        tmp.unlink(missing_ok=True)


def fetch_database(dest: str | os.PathLike, *, database: str, version: str,
                   base_url: str = "https://physionet.org/files", mirror: str | None = None,
                   timeout: float = 30.0, retries: int = 3, backoff: float = 0.5,
                   log: Callable[[str], None] = print) -> FetchReport:
    """Fetch (or refresh) every file of a PhysioNet database version into ``dest``.

    Parameters
    ----------
    dest : path
        Target directory; files keep their relative paths, and ``MANIFEST.tsv`` is
        written there last.
    database, version : str
        E.g. ``"umwdb"``, ``"1.0.0"``.
    base_url : str
        PhysioNet's file root, ``https://physionet.org/files``.
    mirror : str or None
        A local directory laid out like ``<mirror>/<database>/<version>/...``; when
        given, no network is used.
    timeout : float
        Seconds for connecting and for each read.
    retries : int
        Retries per request (connection errors, HTTP 429/5xx, truncated bodies).
    backoff : float
        Backoff factor in seconds (waits ``backoff * 2**k``).
    log : callable
        Receives one progress line per fetched file.

    Returns
    -------
    FetchReport
        Which files were fetched and which were already in place. A file already in
        place with the listed hash is not touched; the manifest is rewritten only when
        something changed.

    Raises
    ------
    DownloadError, ChecksumError
        The message names the URL or file and what to do. No file is left under its
        final name unverified.
    """
    if retries < 0 or timeout <= 0 or backoff < 0:
        raise ValueError(f"need retries >= 0, timeout > 0, backoff >= 0; got {retries}, "
                         f"{timeout}, {backoff}")
    dest = Path(dest)
    src = _Source(base_url=base_url, mirror=mirror, database=database, version=version,
                  timeout=timeout, retries=retries, backoff=backoff)
    entries, index_name = _fetch_index(src)
    manifest_path = dest / MANIFEST_NAME
    old = read_manifest(manifest_path)
    rows, fetched, unchanged = [], [], []
    for entry in entries:
        final = dest / entry.path
        prev = old.get(entry.path)
        in_place = final.is_file() and (
            (entry.sha256 is not None and sha256_file(final) == entry.sha256)
            or (entry.sha256 is None and prev is not None and sha256_file(final) == prev["sha256"])
        )
        if in_place and prev is not None:
            rows.append(prev)
            unchanged.append(entry.path)
            continue
        if in_place:
            digest, size = entry.sha256, final.stat().st_size
        else:
            try:
                digest, size = _fetch_file(src, entry, final)
            except FileNotFoundError as err:
                if index_name == "RECORDS" and entry.path.endswith(".str"):
                    log(f"no stride annotation for {entry.path} ({err}); skipped")
                    continue
                raise DownloadError(f"{err}; it is listed in {index_name}") from err
            log(f"fetched {entry.path} ({size} bytes)")
            fetched.append(entry.path)
        rows.append({"path": entry.path, "sha256": digest, "bytes": size,
                     "source_url": src.url(entry.path),
                     "retrieved_utc": datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ")})
    listed = {e.path for e in entries}
    stale = tuple(sorted(p for p in old if p not in listed))
    if fetched or not manifest_path.exists() or stale or len(rows) != len(old):
        dest.mkdir(parents=True, exist_ok=True)
        _write_manifest(manifest_path, rows)
    return FetchReport(tuple(fetched), tuple(unchanged), stale)

