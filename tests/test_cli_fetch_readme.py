"""The ``gaitfractal fetch`` and ``gaitfractal readme`` commands."""

from __future__ import annotations

import hashlib
import socket

import pytest

from gaitfractal.cli import main
from gaitfractal.data import parse_sha256sums, read_manifest

from conftest import build_umwdb_like

START, END = "<!-- results:start -->", "<!-- results:end -->"


def files_under(root):
    return sorted(p.relative_to(root).as_posix() for p in root.rglob("*") if p.is_file())


# --------------------------------------------------------------------------------------
# fetch
# --------------------------------------------------------------------------------------
def test_fetch_downloads_a_database(http_root, server, tmp_path, capsys):
    src = build_umwdb_like(http_root)
    dest = tmp_path / "raw"
    argv = ["fetch", "umwdb", str(dest), "--base-url", server.url, "--retries", "0",
            "--timeout", "5"]
    assert main(argv) == 0
    listed = parse_sha256sums((src / "SHA256SUMS.txt").read_text())
    assert len(listed) == 2 * 6 + 3 * 1 + 1  # 9 text walks, 3 WFDB pairs, README.txt
    for entry in listed:
        assert hashlib.sha256((dest / entry.path).read_bytes()).hexdigest() == entry.sha256
    assert files_under(dest) == sorted([e.path for e in listed] + ["MANIFEST.tsv"])
    assert set(read_manifest(dest / "MANIFEST.tsv")) == {e.path for e in listed}
    out = capsys.readouterr()
    assert out.out.splitlines()[0] == f"{len(listed)} fetched, 0 unchanged"
    assert "fetched data/1s.txt" in out.err  # progress lines go to stderr
    # a second run finds everything in place and fetches nothing
    hits = dict(server.hits)
    assert main(argv) == 0
    assert capsys.readouterr().out.splitlines()[0] == f"0 fetched, {len(listed)} unchanged"
    assert {p: n for p, n in server.hits.items() if hits.get(p) != n} == {
        "/umwdb/1.0.0/SHA256SUMS.txt": hits["/umwdb/1.0.0/SHA256SUMS.txt"] + 1}


def test_fetch_from_a_mirror(umwdb_mirror, tmp_path):
    dest = tmp_path / "raw"
    assert main(["fetch", "umwdb", str(dest), "--mirror", str(umwdb_mirror)]) == 0
    assert (dest / "data" / "2ms.hea").is_file() and (dest / "data" / "2ms.str").is_file()
    assert (dest / "data" / "1s.txt").read_bytes() == (
        umwdb_mirror / "umwdb" / "1.0.0" / "data" / "1s.txt").read_bytes()


def test_fetch_unknown_version_fails_with_a_message(http_root, server, tmp_path, capsys):
    build_umwdb_like(http_root)
    dest = tmp_path / "raw"
    code = main(["fetch", "umwdb", str(dest), "--base-url", server.url, "--db-version", "9.9.9",
                 "--retries", "0"])
    assert code == 1
    err = capsys.readouterr().err
    assert err.startswith("gaitfractal fetch: error: neither SHA256SUMS.txt nor RECORDS found")
    assert "database_version='9.9.9'" in err
    assert not dest.exists()


def test_fetch_unreachable_server(tmp_path, capsys):
    with socket.socket() as s:  # a port that was free a moment ago: nothing listens there
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    dest = tmp_path / "raw"
    code = main(["fetch", "umwdb", str(dest), "--base-url", f"http://127.0.0.1:{port}",
                 "--retries", "0", "--timeout", "2"])
    assert code == 1
    captured = capsys.readouterr()
    assert captured.out == ""
    err = captured.err
    assert err.startswith("gaitfractal fetch: error: could not reach "
                          f"http://127.0.0.1:{port}/umwdb/1.0.0/SHA256SUMS.txt")
    assert "--mirror DIR" in err and "make demo" in err  # the command's own option
    assert not dest.exists() or files_under(dest) == []


@pytest.mark.parametrize("argv", [["fetch"], ["fetch", "umwdb"],
                                  ["fetch", "umwdb", "d", "--retries", "x"]])
def test_fetch_usage_errors(argv, capsys):
    assert main(argv) == 2
    assert "usage: gaitfractal fetch" in capsys.readouterr().err


# --------------------------------------------------------------------------------------
# readme
# --------------------------------------------------------------------------------------
README = ("# gaitfractal\n\nIntro with σ and ±, `code`.\n\n## Results\n\n"
          f"{START}\nold results\n| a | b |\n{END}\n\n## After\n\ntrailing text\n")


@pytest.fixture
def files(tmp_path):
    readme, head = tmp_path / "README.md", tmp_path / "headline.md"
    readme.write_bytes(README.encode("utf-8"))
    head.write_bytes("**New** numbers: h0 = -0.125 ± 0.010\n\n| x | y |\n\n\n".encode())
    return readme, head


def test_readme_replaces_only_the_block(files):
    readme, head = files
    assert main(["readme", str(readme), str(head)]) == 0
    expected = ("# gaitfractal\n\nIntro with σ and ±, `code`.\n\n## Results\n\n"
                f"{START}\n**New** numbers: h0 = -0.125 ± 0.010\n\n| x | y |\n{END}\n\n"
                "## After\n\ntrailing text\n")
    assert readme.read_bytes() == expected.encode("utf-8")
    assert files_under(readme.parent) == ["README.md", "headline.md"]  # no temporary left


def test_readme_is_idempotent(files):
    readme, head = files
    assert main(["readme", str(readme), str(head)]) == 0
    once = readme.read_bytes()
    assert main(["readme", str(readme), str(head)]) == 0
    assert readme.read_bytes() == once


def test_readme_keeps_the_rest_byte_for_byte_with_crlf(tmp_path):
    readme, head = tmp_path / "README.md", tmp_path / "h.md"
    before, after = b"# T\r\n\r\nintro \xcf\x83\r\n", b"\r\ntail\r\n"
    readme.write_bytes(before + START.encode() + b"\r\nold\r\n" + END.encode() + after)
    head.write_bytes(b"new\n")
    assert main(["readme", str(readme), str(head)]) == 0
    assert readme.read_bytes() == before + START.encode() + b"\nnew\n" + END.encode() + after


def test_readme_with_an_empty_block(tmp_path):
    readme, head = tmp_path / "README.md", tmp_path / "h.md"
    readme.write_text(f"a\n{START}{END}\nb\n")
    head.write_text("body\n")
    assert main(["readme", str(readme), str(head)]) == 0
    assert readme.read_text() == f"a\n{START}\nbody\n{END}\nb\n"


@pytest.mark.parametrize("text", ["# no markers here\n", f"only the start {START}\n",
                                  f"{END}\nreversed\n{START}\n"])
def test_readme_without_markers(tmp_path, text, capsys):
    readme, head = tmp_path / "README.md", tmp_path / "h.md"
    readme.write_text(text)
    head.write_text("body\n")
    assert main(["readme", str(readme), str(head)]) == 2
    err = capsys.readouterr().err
    assert err == (f"gaitfractal readme: error: {readme} has no {START} ... {END} block\n")
    assert readme.read_text() == text


def test_readme_missing_headline(files, capsys):
    readme, _ = files
    missing = readme.parent / "results" / "headline.md"
    assert main(["readme", str(readme), str(missing)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("gaitfractal readme: error: ")
    assert str(missing) in err
    assert "run the pipeline first (make demo or make reproduce)" in err
    assert readme.read_bytes() == README.encode("utf-8")


def test_readme_missing_readme(tmp_path, capsys):
    head = tmp_path / "h.md"
    head.write_text("body\n")
    assert main(["readme", str(tmp_path / "nope.md"), str(head)]) == 2
    assert "nope.md" in capsys.readouterr().err
    assert not (tmp_path / "nope.md").exists()


def test_fetch_help_gives_every_default(capsys):
    assert main(["fetch", "--help"]) == 0
    out = capsys.readouterr().out
    flat = " ".join(out.split())  # argparse wraps the help text
    for text in ("--db-version VERSION", "(default: 1.0.0)", "(default: 3)",
                 "(default: 30.0)", "https://physionet.org/files"):
        assert text in flat, text
    assert main(["--version"]) == 0  # the program's version, not a database's
    assert capsys.readouterr().out.startswith("gaitfractal ")

