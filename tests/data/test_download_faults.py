"""Downloads against a misbehaving server or mirror, and interrupted refreshes: each case
ends with the right files and a true MANIFEST, or a message that names the URL or file and
what to do, never a traceback or a hang."""

from __future__ import annotations

import hashlib
import time

import pytest

from gaitfractal.data import DownloadError, fetch_database, physionet, read_manifest, sha256_file
from gaitfractal.settings import DownloadSettings

from conftest import build_umwdb_like, write_sha256sums

FAST = {"retries": 1, "backoff": 0.01, "timeout": 2}
FILE = "/umwdb/1.0.0/data/1n.txt"


def fetch(server, dest, **kw):
    lines = kw.pop("lines", [])
    return fetch_database(dest, database="umwdb", log=lines.append,
                          settings=DownloadSettings(physionet_base_url=server.url,
                                                    **{**FAST, **kw}))


@pytest.fixture
def served(http_root, server):
    build_umwdb_like(http_root)
    return server


def manifest_agrees_with_disk(dest):
    rows = read_manifest(dest / "MANIFEST.tsv")
    for path, row in rows.items():
        assert sha256_file(dest / path) == row["sha256"], path
    return rows


# --- 1: an interrupted refresh leaves neither stale results nor a wrong MANIFEST -------
def test_interrupted_refresh_then_rerun_fetches_what_changed(served, tmp_path, monkeypatch):
    dest = tmp_path / "raw"
    fetch(served, dest)
    src = served.root / "umwdb" / "1.0.0"
    for name in ("1n.txt", "2f.txt"):
        f = src / "data" / name
        f.write_text(f.read_text() + "9999.0\t1.1\n")
    write_sha256sums(src)
    # the refresh dies right after the first changed file is renamed into place
    real = physionet._fetch_file
    calls = []

    def dying(src_, entry, final):
        real(src_, entry, final)
        calls.append(entry.path)
        raise KeyboardInterrupt
    monkeypatch.setattr(physionet, "_fetch_file", dying)
    with pytest.raises(KeyboardInterrupt):
        fetch(served, dest)
    monkeypatch.setattr(physionet, "_fetch_file", real)
    assert calls == ["data/1n.txt"]
    # the file on disk is new; its row is stale (the run died before recording it)
    assert read_manifest(dest / "MANIFEST.tsv")["data/1n.txt"]["sha256"] != sha256_file(
        dest / "data" / "1n.txt")
    report = fetch(served, dest)
    assert report.fetched == ("data/2f.txt",)  # 1n.txt is in place: verified and recorded
    rows = manifest_agrees_with_disk(dest)
    listed = {e.path: e.sha256 for e in physionet.parse_sha256sums(
        (src / "SHA256SUMS.txt").read_text())}
    assert {p: r["sha256"] for p, r in rows.items()} == listed
    assert fetch(served, dest).fetched == ()


def test_manifest_is_written_after_every_verified_file(served, tmp_path):
    served.faults["/umwdb/1.0.0/data/2s.txt"] = "404"
    dest = tmp_path / "raw"
    with pytest.raises(DownloadError, match="2s.txt: 404"):
        fetch(served, dest)
    rows = manifest_agrees_with_disk(dest)
    assert "data/1s.txt" in rows and "data/2s.txt" not in rows


def test_a_file_edited_on_disk_is_fetched_again(served, tmp_path):
    dest = tmp_path / "raw"
    fetch(served, dest)
    (dest / "data" / "1s.txt").write_text("edited by hand\n")
    assert fetch(served, dest).fetched == ("data/1s.txt",)
    manifest_agrees_with_disk(dest)


# --- 2: a compressing server ------------------------------------------------------------
def test_compressed_response_is_decoded_and_verified(served, tmp_path):
    served.faults[FILE] = "gzip"
    dest = tmp_path / "raw"
    fetch(served, dest)
    assert served.request_headers[FILE]["Accept-Encoding"] == "identity"
    manifest_agrees_with_disk(dest)


# --- 3: no hang: an overall deadline, a capped and logged Retry-After ------------------
def test_a_trickling_server_meets_the_deadline(served, tmp_path):
    served.faults[FILE] = ("trickle", 0.2)
    start = time.monotonic()
    with pytest.raises(DownloadError, match=r"1n.txt: not complete after 1 s "
                                            r"\(download_deadline; \d+ bytes so far\)"):
        fetch(served, tmp_path / "raw", retries=0, timeout=1, deadline=1)
    assert time.monotonic() - start < 10


def test_default_deadline_is_a_multiple_of_the_timeout(served, tmp_path):
    served.faults[FILE] = ("trickle", 0.05)
    with pytest.raises(DownloadError, match=r"not complete after 2 s"):
        fetch(served, tmp_path / "raw", retries=0, timeout=0.2)  # 10 x 0.2 s


def test_retry_after_is_honoured_capped_and_logged(served, tmp_path):
    served.faults[FILE] = ("retry-after", 1, 3600)
    lines = []
    start = time.monotonic()
    fetch(served, tmp_path / "raw", retries=2, retry_after_max=0.5, lines=lines)
    assert time.monotonic() - start < 30 and served.hits[FILE] == 2
    assert any("asked to wait 3600 s" in line and "waiting 0.5 s instead" in line
               for line in lines), lines


def test_a_stall_before_headers_says_so(served, tmp_path):
    served.faults[FILE] = ("stall", 3)
    with pytest.raises(DownloadError, match=r"1n.txt: the server accepted the connection but "
                                            r"sent no response within 1 s"):
        fetch(served, tmp_path / "raw", retries=0, timeout=1)


# --- 7: messages, not tracebacks ----------------------------------------------------------
def test_redirect_loop(served, tmp_path):
    served.faults[FILE] = "redirect-loop"
    with pytest.raises(DownloadError, match="1n.txt: the server redirects in a loop"):
        fetch(served, tmp_path / "raw")


@pytest.mark.parametrize("base", ["http://", "ftp://example", "127.0.0.1:9/files"])
def test_invalid_base_url(tmp_path, base):
    # refused by the settings (the schema's pattern) or by the download itself
    with pytest.raises((DownloadError, ValueError), match="physionet_base_url"):
        fetch_database(tmp_path / "raw", database="umwdb", log=lambda s: None,
                       settings=DownloadSettings(physionet_base_url=base, retries=0))


def test_index_that_is_not_utf8(served, tmp_path):
    served.faults["/umwdb/1.0.0/SHA256SUMS.txt"] = "latin1"
    with pytest.raises(DownloadError, match="SHA256SUMS.txt is not UTF-8 text"):
        fetch(served, tmp_path / "raw")


def test_overlong_name_is_refused_before_anything_is_written(served, tmp_path):
    src = served.root / "umwdb" / "1.0.0"
    sums = src / "SHA256SUMS.txt"
    sums.write_text(sums.read_text() + f"{'a' * 64}  data/{'x' * 300}.txt\n")
    dest = tmp_path / "raw"
    with pytest.raises(DownloadError, match=r"line \d+: the name .* is 304 bytes long"):
        fetch(served, dest)
    assert not dest.exists()


def test_an_upstream_manifest_clashes(served, tmp_path):
    src = served.root / "umwdb" / "1.0.0"
    (src / "MANIFEST.tsv").write_text("theirs\n")
    write_sha256sums(src)
    with pytest.raises(DownloadError, match="lists a file named MANIFEST.tsv"):
        fetch(served, tmp_path / "raw")


# --- 8: no hash, and a web page instead of the file ----------------------------------
def test_records_fallback_refuses_an_html_page(http_root, server, tmp_path):
    base = build_umwdb_like(http_root)
    (base / "SHA256SUMS.txt").unlink()
    (base / "RECORDS").write_text("data/2mn\n")
    server.faults["/umwdb/1.0.0/data/2mn.hea"] = "html"
    with pytest.raises(DownloadError, match=r"2mn.hea: the server sent a web page "
                                            r"\(text/html; charset=utf-8\)"):
        fetch(server, tmp_path / "raw")
    assert not (tmp_path / "raw" / "data" / "2mn.hea").exists()


# --- 9: messages that say what happened ------------------------------------------------
def test_a_403_does_not_claim_retries(served, tmp_path):
    served.faults[FILE] = "403"
    with pytest.raises(DownloadError, match=r"1n.txt: HTTP 403 Forbidden$"):
        fetch(served, tmp_path / "raw", retries=3)
    assert served.hits[FILE] == 1


def test_truncation_counts_the_bytes_that_arrived(served, tmp_path):
    served.faults[FILE] = "truncate"
    size = (served.root / FILE.lstrip("/")).stat().st_size
    with pytest.raises(DownloadError) as err:
        fetch(served, tmp_path / "raw", retries=0)
    got = [int(n) for n in __import__("re").findall(r"(\d+) bytes", str(err.value))]
    assert got and got[0] == size // 2, str(err.value)


def test_missing_mirror_is_named(tmp_path):
    with pytest.raises(DownloadError, match=r"mirror directory .*nowhere does not exist"):
        fetch_database(tmp_path / "raw", database="umwdb", log=lambda s: None,
                       settings=DownloadSettings(mirror=str(tmp_path / "nowhere")))
    (tmp_path / "empty").mkdir()
    with pytest.raises(DownloadError, match=r"mirror directory .*empty/umwdb/1.0.0 does not"):
        fetch_database(tmp_path / "raw", database="umwdb", log=lambda s: None,
                       settings=DownloadSettings(mirror=str(tmp_path / "empty")))


# --- 11: odd cases ------------------------------------------------------------------------
def test_partial_files_of_a_killed_fetch_are_removed(served, tmp_path):
    dest = tmp_path / "raw"
    fetch(served, dest)
    stale = dest / "data" / ".1n.txt.12345.part"
    stale.write_bytes(b"half")
    lines = []
    fetch(served, dest, lines=lines)
    assert not stale.exists()
    assert any("removed data/.1n.txt.12345.part" in line for line in lines)


def test_symlinks_in_a_mirror_are_not_followed(umwdb_mirror, tmp_path):
    secret = tmp_path / "secret.txt"
    secret.write_text("not gait data\n")
    base = umwdb_mirror / "umwdb" / "1.0.0"
    (base / "data" / "1n.txt").unlink()
    (base / "data" / "1n.txt").symlink_to(secret)
    digest = hashlib.sha256(secret.read_bytes()).hexdigest()
    write_sha256sums(base)  # the index even lists the link's target hash
    assert digest in (base / "SHA256SUMS.txt").read_text()
    with pytest.raises(DownloadError, match=r"1n.txt in the mirror is a symbolic link"):
        fetch_database(tmp_path / "raw", database="umwdb",
                       settings=DownloadSettings(mirror=str(umwdb_mirror)), log=lambda s: None)
    assert not (tmp_path / "raw" / "data" / "1n.txt").exists()
