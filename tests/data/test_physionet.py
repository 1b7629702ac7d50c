"""Downloads through the real HTTP code path, against a local server on 127.0.0.1."""

from __future__ import annotations

import hashlib
import os
import shutil
import socket

import pytest

from gaitfractal.data import (
    ChecksumError,
    DownloadError,
    fetch_database,
    parse_records,
    parse_sha256sums,
    read_manifest,
)
from gaitfractal.settings import DownloadSettings

from conftest import build_umwdb_like, write_sha256sums

FAST = {"retries": 2, "backoff": 0.01, "timeout": 5}


def fetch(server, dest, database="umwdb", **kw):
    return fetch_database(dest, database=database, log=lambda s: None,
                          settings=DownloadSettings(physionet_base_url=server.url,
                                                    **{**FAST, **kw}))


def final_files(dest):
    return sorted(p.relative_to(dest).as_posix() for p in dest.rglob("*")
                  if p.is_file() and not p.name.startswith("."))


def leftovers(dest):
    return [p for p in dest.rglob(".*") if p.is_file()]


@pytest.fixture
def umwdb_served(http_root, server):
    build_umwdb_like(http_root)
    return server


def test_parse_sha256sums_accepts_physionet_format():
    text = f"{'a' * 64}  data/1-40.txt\n{'B' * 64} *RECORDS\n\n"
    entries = parse_sha256sums(text)
    assert [(e.path, e.sha256) for e in entries] == [("data/1-40.txt", "a" * 64),
                                                      ("RECORDS", "b" * 64)]


@pytest.mark.parametrize("line, match", [
    ("abc  file.txt", "line 2: expected"),
    (f"{'a' * 64}  ../escape.txt", "unsafe file path"),
    (f"{'a' * 64}  /etc/passwd", "unsafe file path"),
])
def test_parse_sha256sums_rejects_bad_lines(line, match):
    with pytest.raises(DownloadError, match=match):
        parse_sha256sums(f"{'a' * 64}  ok.txt\n{line}\n")


def test_parse_records_implies_wfdb_files():
    entries = parse_records("s1\n# comment\ndata/s2\n")
    assert [e.path for e in entries] == ["s1.hea", "s1.str", "data/s2.hea", "data/s2.str"]
    assert all(e.sha256 is None for e in entries)


def test_download_real_physionet_files(served_maturation, tmp_path):
    dest = tmp_path / "raw"
    report = fetch(served_maturation, dest, database="gait-maturation-db")
    src = served_maturation.root / "gait-maturation-db" / "1.0.0"
    listed = parse_sha256sums((src / "SHA256SUMS.txt").read_text())
    assert len(report.fetched) == len(listed) == 52
    manifest = read_manifest(dest / "MANIFEST.tsv")
    for entry in listed:
        got = dest / entry.path
        assert hashlib.sha256(got.read_bytes()).hexdigest() == entry.sha256
        row = manifest[entry.path]
        assert row["sha256"] == entry.sha256 and int(row["bytes"]) == got.stat().st_size
        assert row["source_url"].endswith("/gait-maturation-db/1.0.0/" + entry.path)
    assert not leftovers(dest)


def test_refresh_refetches_only_what_changed(umwdb_served, tmp_path):
    dest = tmp_path / "raw"
    fetch(umwdb_served, dest)
    src = umwdb_served.root / "umwdb" / "1.0.0"
    mtimes = {p: (dest / p).stat().st_mtime_ns for p in final_files(dest)}
    # nothing changed: nothing fetched, nothing touched, manifest kept
    report = fetch(umwdb_served, dest)
    assert report.fetched == () and {p: (dest / p).stat().st_mtime_ns for p in mtimes} == mtimes
    # one file changes upstream, one goes missing locally
    (src / "data" / "1n.txt").write_text((src / "data" / "1n.txt").read_text() + "999\t1.1\n")
    write_sha256sums(src)
    (dest / "data" / "2f.txt").unlink()
    report = fetch(umwdb_served, dest)
    assert sorted(report.fetched) == ["data/1n.txt", "data/2f.txt"]
    for p, before in mtimes.items():
        if p not in ("data/1n.txt", "data/2f.txt", "MANIFEST.tsv"):
            assert (dest / p).stat().st_mtime_ns == before, p
    assert (dest / "data" / "1n.txt").read_text().endswith("999\t1.1\n")


def test_checksum_mismatch_discards_file(umwdb_served, tmp_path):
    src = umwdb_served.root / "umwdb" / "1.0.0" / "data" / "1s.txt"
    expected = hashlib.sha256(src.read_bytes()).hexdigest()
    src.write_text("1.0\t1.0\n")  # corrupted after SHA256SUMS.txt was written
    actual = hashlib.sha256(src.read_bytes()).hexdigest()
    dest = tmp_path / "raw"
    with pytest.raises(ChecksumError, match=f"data/1s.txt.*expected sha256 {expected}, "
                                            f"got {actual}"):
        fetch(umwdb_served, dest)
    assert not (dest / "data" / "1s.txt").exists() and not leftovers(dest)
    # the manifest lists what was verified before the failure, and nothing else
    assert "data/1s.txt" not in read_manifest(dest / "MANIFEST.tsv")


def test_404_names_the_url(umwdb_served, tmp_path):
    umwdb_served.faults["/umwdb/1.0.0/data/1n.txt"] = "404"
    with pytest.raises(DownloadError, match=r"/umwdb/1.0.0/data/1n.txt: 404.*SHA256SUMS"):
        fetch(umwdb_served, tmp_path / "raw")
    assert not (tmp_path / "raw" / "data" / "1n.txt").exists()
    assert "data/1n.txt" not in read_manifest(tmp_path / "raw" / "MANIFEST.tsv")


def test_server_error_then_success_is_retried(umwdb_served, tmp_path):
    path = "/umwdb/1.0.0/data/1f.txt"
    umwdb_served.faults[path] = 2  # two HTTP 500s, then the file
    fetch(umwdb_served, tmp_path / "raw", retries=3)
    assert umwdb_served.hits[path] == 3
    assert (tmp_path / "raw" / "data" / "1f.txt").is_file()


def test_persistent_server_error_gives_up(umwdb_served, tmp_path):
    umwdb_served.faults["/umwdb/1.0.0/data/1f.txt"] = "500"
    with pytest.raises(DownloadError, match=r"data/1f.txt.*(500|retries)"):
        fetch(umwdb_served, tmp_path / "raw", retries=2)
    assert umwdb_served.hits["/umwdb/1.0.0/data/1f.txt"] == 3
    assert not (tmp_path / "raw" / "data" / "1f.txt").exists()


def test_truncated_body_is_retried_then_fails(umwdb_served, tmp_path):
    path = "/umwdb/1.0.0/data/2s.txt"
    umwdb_served.faults[path] = "truncate"
    with pytest.raises(DownloadError, match=r"data/2s.txt.*(bytes|broke).*gave up after 3"):
        fetch(umwdb_served, tmp_path / "raw", retries=2)
    assert umwdb_served.hits[path] == 3
    assert not (tmp_path / "raw" / "data" / "2s.txt").exists() and not leftovers(tmp_path)


def test_unreachable_server_points_to_mirror(tmp_path):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]  # closed once we leave: nothing listens there
    with pytest.raises(DownloadError, match=r"(?s)could not reach http://127.0.0.1:\d+/umwdb/"
                                            r"1.0.0/SHA256SUMS.txt.*mirror=DIR.*make demo"):
        fetch_database(tmp_path / "raw", database="umwdb", log=lambda s: None,
                       settings=DownloadSettings(physionet_base_url=f"http://127.0.0.1:{port}",
                                                 retries=1, backoff=0.01))
    assert not (tmp_path / "raw").exists()


def test_mirror_reads_and_verifies(umwdb_mirror, tmp_path):
    dest = tmp_path / "raw"
    report = fetch_database(dest, database="umwdb", log=lambda s: None,
                            settings=DownloadSettings(mirror=str(umwdb_mirror)))
    assert len(report.fetched) == len(final_files(dest)) - 1  # all but the manifest
    victim = umwdb_mirror / "umwdb" / "1.0.0" / "data" / "2n.txt"
    victim.write_text("corrupt\n")
    shutil.rmtree(dest)
    with pytest.raises(ChecksumError, match="data/2n.txt"):
        fetch_database(dest, database="umwdb", log=lambda s: None,
                       settings=DownloadSettings(mirror=str(umwdb_mirror)))
    assert not (dest / "data" / "2n.txt").exists()


def test_records_fallback_without_sha256sums(http_root, server, tmp_path):
    base = build_umwdb_like(http_root)
    os.remove(base / "SHA256SUMS.txt")
    (base / "RECORDS").write_text("data/2mn\ndata/2ms\n")
    report = fetch(server, tmp_path / "raw")
    assert sorted(report.fetched) == ["data/2mn.hea", "data/2mn.str", "data/2ms.hea",
                                      "data/2ms.str"]


def test_missing_index_says_what_to_check(server, tmp_path):
    with pytest.raises(DownloadError, match="neither SHA256SUMS.txt nor RECORDS.*database="):
        fetch(server, tmp_path / "raw", database="nosuchdb")
