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
import threading
import time
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path, PurePosixPath

import requests
from requests.adapters import HTTPAdapter
from urllib3.exceptions import ReadTimeoutError
from urllib3.util.retry import Retry

from gaitfractal.io import write_text
from gaitfractal.settings import DownloadSettings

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
#: Time allowed for one file when ``download_deadline`` is 0, in multiples of the per-read
#: timeout.
DEADLINE_FACTOR = 10
_DOWNLOAD = DownloadSettings()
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


#: Longest file or directory name most file systems accept, in bytes.
_NAME_MAX = 255


def _safe_relpath(path: str, source: str, lineno: int) -> str:
    rel = PurePosixPath(path)
    if rel.is_absolute() or ".." in rel.parts or not rel.parts:
        raise DownloadError(f"{source}, line {lineno}: unsafe file path {path!r} in the index")
    long = [part for part in rel.parts if len(part.encode()) > _NAME_MAX]
    if long:
        raise DownloadError(f"{source}, line {lineno}: the name {long[0][:40]!r}... is "
                            f"{len(long[0].encode())} bytes long, more than the file system's "
                            f"{_NAME_MAX}; the index is corrupt or not a PhysioNet index")
    if rel.as_posix() == MANIFEST_NAME:
        raise DownloadError(f"{source}, line {lineno}: the index lists a file named "
                            f"{MANIFEST_NAME}, the name of the pipeline's own provenance "
                            "file; the two would overwrite each other")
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


def _decode_index(data: bytes, url: str) -> str:
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as err:
        raise DownloadError(f"{url} is not UTF-8 text ({err}); it is not a PhysioNet index "
                            "(a wrong physionet_base_url, or a proxy's error page?)") from None


def _capped_retry(cap: float, log: Callable[[str], None]) -> type[Retry]:
    """A Retry that honours Retry-After up to ``cap`` seconds, and says so."""

    class CappedRetry(Retry):
        def get_retry_after(self, response):
            after = super().get_retry_after(response)
            if after is None:
                return None
            if after > cap:
                log(f"server asked to wait {after:g} s before retrying (Retry-After); "
                    f"waiting {cap:g} s instead (download_retry_after_max)")
                return cap
            log(f"server asked to wait {after:g} s before retrying (Retry-After); waiting")
            return after

    return CappedRetry


class _Source:
    """Where files come from: an HTTP base URL (with retries) or a local mirror directory."""

    def __init__(self, *, base_url: str, mirror: str | os.PathLike | None, database: str,
                 version: str, timeout: float, retries: int, backoff: float,
                 deadline: float, retry_after_max: float, log: Callable[[str], None]):
        self.database, self.version = database, version
        self.mirror = Path(mirror) / database / version if mirror else None
        if mirror and not self.mirror.is_dir():
            missing = Path(mirror) if not Path(mirror).is_dir() else self.mirror
            raise DownloadError(f"mirror directory {missing} does not exist (mirror={mirror}); "
                                f"a mirror is laid out as DIR/{database}/{version}/...")
        self.root_url = f"{base_url.rstrip('/')}/{database}/{version}/"
        self.timeout, self.retries, self.backoff = timeout, retries, backoff
        self.deadline = deadline
        self.session: requests.Session | None = None
        if self.mirror is None:
            retry = _capped_retry(retry_after_max, log)(
                total=retries, connect=retries, read=retries, status=retries,
                backoff_factor=backoff, status_forcelist=_RETRIED_STATUS,
                allowed_methods=("GET",), raise_on_status=False)
            self.session = requests.Session()
            # no compression: the byte count can then be checked against Content-Length
            self.session.headers["Accept-Encoding"] = "identity"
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

    def _mirror_chunks(self, rel: str) -> Iterator[bytes]:
        path = self.mirror / rel
        # a mirror is read as files: links could copy anything on this machine into data/
        for part in [path, *path.parents]:
            if part == self.mirror.parent:
                break
            if part.is_symlink():
                raise DownloadError(f"{part} in the mirror is a symbolic link; links are not "
                                    "followed (copy the file into the mirror instead)")
        if not path.is_file():
            raise FileNotFoundError(f"{path} is missing from the mirror")
        with path.open("rb") as fh:
            yield from iter(lambda: fh.read(_CHUNK), b"")

    def _get(self, url: str) -> requests.Response:
        try:
            return self.session.get(url, stream=True, timeout=self.timeout)
        except requests.exceptions.RetryError as err:
            raise DownloadError(f"{url}: server kept failing after {self.retries} retries "
                                f"({err})") from err
        except requests.exceptions.TooManyRedirects as err:
            raise DownloadError(f"{url}: the server redirects in a loop ({err}); check "
                                "physionet_base_url") from err
        except (requests.exceptions.InvalidURL, requests.exceptions.MissingSchema,
                requests.exceptions.InvalidSchema) as err:
            raise DownloadError(f"{url} is not a valid URL ({err}); set physionet_base_url "
                                "to e.g. https://physionet.org/files") from err
        except requests.exceptions.ConnectTimeout as err:
            raise self._unreachable(url, err) from err
        except requests.exceptions.ReadTimeout as err:
            raise self._stalled(url) from err
        except requests.ConnectionError as err:
            reason = getattr(err.args[0], "reason", None) if err.args else None
            if isinstance(reason, ReadTimeoutError):  # retried, then given up
                raise self._stalled(url) from err
            raise self._unreachable(url, err) from err

    def _stalled(self, url: str) -> DownloadError:
        return DownloadError(
            f"{url}: the server accepted the connection but sent no response within "
            f"{self.timeout:g} s (download_timeout), {self.retries + 1} time(s); it may be "
            "overloaded: try again later, or raise download_timeout")

    def chunks(self, rel: str, *, expect_hash: bool = True) -> Iterator[bytes]:
        """Yield the bytes of one file; raise DownloadError (FileNotFoundError if absent).

        ``expect_hash=False`` (no published hash to verify against): an HTML page served in
        place of the file is refused by its Content-Type.
        """
        if self.mirror is not None:
            yield from self._mirror_chunks(rel)
            return
        url = self.url(rel)
        start = time.monotonic()
        resp = self._get(url)
        with resp:
            if resp.status_code == 404:
                raise FileNotFoundError(f"{url}: 404 Not Found")
            if resp.status_code != 200:
                tried = (f" (after {self.retries} retries)"
                         if resp.status_code in _RETRIED_STATUS else "")
                raise DownloadError(f"{url}: HTTP {resp.status_code} {resp.reason}{tried}")
            kind = resp.headers.get("Content-Type", "")
            if not expect_hash and kind.split(";")[0].strip().lower() in _PAGE_TYPES:
                raise DownloadError(
                    f"{url}: the server sent a web page ({kind}) instead of the file, and no "
                    "hash is published to check it against (a login or error page?); the "
                    "file was not saved")
            expected = resp.headers.get("Content-Length")
            encoded = resp.headers.get("Content-Encoding", "identity").lower() != "identity"
            expired = threading.Event()
            timer = _arm_deadline(resp, self.deadline - (time.monotonic() - start), expired)
            n = 0
            try:
                try:
                    for chunk in resp.iter_content(_CHUNK):
                        n += len(chunk)
                        yield chunk
                except (requests.exceptions.ChunkedEncodingError,
                        requests.exceptions.ConnectionError) as err:
                    if not expired.is_set():
                        raise _Truncated(f"{url}: connection broke after {resp.raw.tell()} "
                                         f"bytes ({err})") from err
                except Exception:
                    if not expired.is_set():
                        raise
                if expired.is_set():
                    raise DownloadError(
                        f"{url}: not complete after {self.deadline:g} s (download_deadline; "
                        f"{resp.raw.tell()} bytes so far): the server sends too slowly. Try "
                        "again later, or raise download_deadline")
            finally:
                timer.cancel()
            # a compressing server or proxy announces the compressed length
            received = resp.raw.tell() if encoded else n
            if expected is not None and received != int(expected):
                raise _Truncated(f"{url}: got {received} bytes, the server announced "
                                 f"{expected}")

    def read_text(self, rel: str) -> str:
        data = b"".join(self.fetch_with_retries(rel, lambda c: c))
        return _decode_index(data, self.url(rel))

    def fetch_with_retries(self, rel: str, consume: Callable[[Iterator[bytes]], object], *,
                           expect_hash: bool = True):
        """Run ``consume(chunks)``, retrying truncated transfers with backoff."""
        for attempt in range(self.retries + 1):
            try:
                return consume(self.chunks(rel, expect_hash=expect_hash))
            except _Truncated as err:
                if attempt == self.retries:
                    raise DownloadError(f"{err}; gave up after {attempt + 1} attempts") from err
                time.sleep(self.backoff * 2**attempt)
        raise AssertionError("unreachable")


class _Truncated(DownloadError):
    pass


def _arm_deadline(resp: requests.Response, seconds: float,
                  expired: threading.Event) -> threading.Timer:
    """After ``seconds``, set ``expired`` and shut the response's socket down, which ends
    a read that a server keeps alive by trickling bytes (no read timeout fires then)."""
    def fire() -> None:
        expired.set()
        try:
            resp.raw.shutdown()  # urllib3 >= 2.3: wakes a read blocked on the socket
        except (ValueError, RuntimeError, OSError):
            pass

    timer = threading.Timer(max(seconds, 0.0), fire)
    timer.daemon = True
    timer.start()
    return timer


#: HTTP statuses that are retried (with backoff, honouring Retry-After).
_RETRIED_STATUS = (429, 500, 502, 503, 504)
#: Content types of a web page, refused where no hash can tell the page from the file.
_PAGE_TYPES = ("text/html", "application/xhtml+xml")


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
        actual, size = src.fetch_with_retries(entry.path, consume,
                                              expect_hash=entry.sha256 is not None)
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


def _remove_partials(dest: Path, log: Callable[[str], None]) -> None:
    """Remove ``.<name>.<pid>.part`` files an earlier, killed fetch left behind."""
    if not dest.is_dir():
        return
    for part in sorted(dest.rglob(".*.part")):
        if part.is_file():
            part.unlink()
            log(f"removed {part.relative_to(dest)}, left by an interrupted fetch")


def _row(entry_path: str, digest: str, size: int, url: str) -> dict[str, str]:
    return {"path": entry_path, "sha256": digest, "bytes": str(size), "source_url": url,
            "retrieved_utc": datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ")}


def fetch_database(dest: str | os.PathLike, *, database: str,
                   settings: DownloadSettings = _DOWNLOAD,
                   log: Callable[[str], None] = print) -> FetchReport:
    """Fetch (or refresh) every file of a PhysioNet database version into ``dest``.

    Parameters
    ----------
    dest : path
        Target directory; files keep their relative paths, and ``MANIFEST.tsv`` records
        each verified file.
    database : str
        E.g. ``"umwdb"`` (``settings.database`` is the configured one; this may be any).
    settings : DownloadSettings
        The version (``database_version``), PhysioNet's file root
        (``physionet_base_url``), a ``mirror`` (a local directory laid out like
        ``<mirror>/<database>/<version>/...``; when set, no network is used, and symbolic
        links in it are refused), and the transport: ``timeout`` (seconds for connecting
        and for each read), ``retries`` per request (connection errors, HTTP 429/5xx,
        truncated bodies), ``backoff`` (waits ``backoff * 2**k``), ``deadline`` (seconds
        allowed for one file's transfer, however steadily it trickles in; 0 for
        ``DEADLINE_FACTOR * timeout``) and ``retry_after_max`` (longest wait a server's
        ``Retry-After`` may impose before a retry, logged).
    log : callable
        Receives one progress line per fetched file, and the waits.

    Returns
    -------
    FetchReport
        Which files were fetched and which were already in place. A file counts as in
        place only when its hash on disk, its MANIFEST row and the index all agree; such
        a file is not touched.

    Raises
    ------
    DownloadError, ChecksumError
        The message names the URL or file and what to do. No file is left under its
        final name unverified, and MANIFEST.tsv is rewritten (atomically) after every
        file that is verified, so an interrupted run leaves it true to the disk.
    """
    s = settings
    if s.retries < 0 or s.timeout <= 0 or s.backoff < 0 or s.deadline < 0 or (
            s.retry_after_max < 0):
        raise ValueError(f"need retries >= 0, timeout > 0, backoff, deadline and "
                         f"retry_after_max >= 0; got {s.retries}, {s.timeout}, {s.backoff}, "
                         f"{s.deadline}, {s.retry_after_max}")
    dest = Path(dest)
    src = _Source(base_url=s.physionet_base_url, mirror=s.mirror or None, database=database,
                  version=s.database_version, timeout=s.timeout, retries=s.retries,
                  backoff=s.backoff, deadline=s.deadline or DEADLINE_FACTOR * s.timeout,
                  retry_after_max=s.retry_after_max, log=log)
    entries, index_name = _fetch_index(src)
    _remove_partials(dest, log)
    manifest_path = dest / MANIFEST_NAME
    old = read_manifest(manifest_path)
    listed = {e.path for e in entries}
    rows = {p: row for p, row in old.items() if p in listed}
    fetched, unchanged = [], []
    changed = len(rows) != len(old)

    def save() -> None:
        dest.mkdir(parents=True, exist_ok=True)
        _write_manifest(manifest_path, [rows[e.path] for e in entries if e.path in rows])

    for entry in entries:
        final = dest / entry.path
        prev = rows.get(entry.path)
        disk = sha256_file(final) if final.is_file() else None
        want = entry.sha256 if entry.sha256 is not None else (prev or {}).get("sha256")
        if disk is not None and disk == want and prev is not None and prev["sha256"] == disk:
            unchanged.append(entry.path)
            continue
        if disk is not None and entry.sha256 is not None and disk == entry.sha256:
            # the right file, but its row is missing or stale (an interrupted run)
            rows[entry.path] = _row(entry.path, disk, final.stat().st_size,
                                    src.url(entry.path))
            log(f"recorded {entry.path} (already in place, verified)")
        else:
            try:
                digest, size = _fetch_file(src, entry, final)
            except FileNotFoundError as err:
                if index_name == "RECORDS" and entry.path.endswith(".str"):
                    log(f"no stride annotation for {entry.path} ({err}); skipped")
                    continue
                raise DownloadError(f"{err}; it is listed in {index_name}") from err
            rows[entry.path] = _row(entry.path, digest, size, src.url(entry.path))
            log(f"fetched {entry.path} ({size} bytes)")
            fetched.append(entry.path)
        changed = True
        save()
    stale = tuple(sorted(p for p in old if p not in listed))
    if changed or not manifest_path.exists():
        save()
    return FetchReport(tuple(fetched), tuple(unchanged), stale)
