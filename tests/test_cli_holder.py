"""Tests of the ``gaitfractal holder`` command."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from gaitfractal.cli import main
from gaitfractal.estimators import dfa_alpha, fgn_davies_harte, gaussian_fit, local_holder_exponents


@pytest.fixture
def strides() -> np.ndarray:
    return 1.1 + 0.03 * fgn_davies_harte(1500, 0.8, np.random.default_rng(40))


def write_two_columns(path: Path, strides: np.ndarray) -> Path:
    times = np.cumsum(strides)
    lines = ["# time (s)\tstride (s)", ""]
    lines += [f"{t:.4f}\t{s:.6f}" for t, s in zip(times, strides, strict=True)]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_json_matches_api(tmp_path: Path, strides: np.ndarray, capsys) -> None:
    f = write_two_columns(tmp_path / "s01.txt", strides)
    assert main(["holder", str(f), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    x = np.round(strides, 6)
    res = local_holder_exponents(x)
    fit = gaussian_fit(res.h)
    assert out["n"] == fit.n and out["length"] == 1500
    assert out["h0"] == pytest.approx(fit.h0, rel=1e-9)
    assert out["sigma"] == pytest.approx(fit.sigma, rel=1e-9)
    assert out["mean"] == pytest.approx(fit.mean, rel=1e-9)
    assert out["sd"] == pytest.approx(fit.sd, rel=1e-9)
    assert out["hbar"] == pytest.approx(res.hbar, rel=1e-9)
    assert out["alpha"] == pytest.approx(dfa_alpha(x), rel=1e-9)
    assert out["s_lo"] == 2.0 and out["voices"] == 8


def test_text_table_and_options(tmp_path: Path, strides: np.ndarray, capsys) -> None:
    f = write_two_columns(tmp_path / "s01.txt", strides)
    assert main(["holder", str(f), "--s-lo", "3", "--voices", "10"]) == 0
    text = capsys.readouterr().out
    rows = dict(line.split(None, 1) for line in text.strip().splitlines())
    for key in ("h0", "sigma", "mean", "sd", "n", "hbar", "alpha"):
        assert key in rows
    assert rows["voices"].strip() == "10"
    assert float(rows["s_lo"]) == 3.0
    # --column 0 is the first (time) column: a trend, very different exponents
    assert main(["holder", str(f), "--column", "0", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["alpha"] > 1.2


def test_single_column_file(tmp_path: Path, strides: np.ndarray, capsys) -> None:
    f = tmp_path / "one.txt"
    f.write_text("\n".join(f"{v:.6f}" for v in strides))
    assert main(["holder", str(f), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["length"] == 1500


@pytest.mark.parametrize(
    ("content", "match"),
    [
        ("1.0 2.0\n1.1 abc\n", r"bad\.txt:2: not a number: 'abc'"),
        ("1.0 2.0\n1.1\n", r"bad\.txt:2: no column 1"),
        ("1.0 nan\n", r"bad\.txt:1: non-finite"),
        ("# only a comment\n\n", r"bad\.txt: no numeric data"),
        ("\n".join(str(v) for v in range(40)), r"bad\.txt: x is too short"),
    ],
)
def test_bad_file_exit_2(tmp_path: Path, capsys, content: str, match: str) -> None:
    f = tmp_path / "bad.txt"
    f.write_text(content)
    column = ["--column", "1"] if "no column" in match else []
    assert main(["holder", str(f), *column]) == 2
    err = capsys.readouterr().err
    assert re.search(match, err), err


def test_missing_file_and_usage(tmp_path: Path, capsys) -> None:
    assert main(["holder", str(tmp_path / "nope.txt")]) == 2
    assert "nope.txt: cannot read file" in capsys.readouterr().err
    assert main([]) == 2  # a subcommand is required
    assert main(["holder", "--help"]) == 0
    assert "ZERO" in capsys.readouterr().out  # help names the column convention
