"""Tests of the ``gaitfractal holder`` command: the pipeline's reader, cleaning and
settings, so that it prints what holder_summary.tsv holds for the same record."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from gaitfractal.cli import main, repository_config
from gaitfractal.data import build_tables, clean_reasons, record_series, sheet_for
from gaitfractal.estimators import fgn_davies_harte, summarise
from gaitfractal.settings import AnalysisSettings, CleaningSettings, RecordSettings

from conftest import build_umwdb_like


@pytest.fixture
def strides() -> np.ndarray:
    x = 1.1 + 0.03 * fgn_davies_harte(1500, 0.8, np.random.default_rng(40))
    x[[400, 900]] = 5.0  # two pauses for the cleaning to remove
    return np.round(x, 4)


def write_two_columns(path: Path, strides: np.ndarray) -> Path:
    times = np.round(np.cumsum(strides), 4)
    path.write_text("".join(f"{t:.4f}\t{s:.4f}\n" for t, s in zip(times, strides, strict=True)))
    return path


def run_json(capsys, *argv) -> dict:
    assert main(["holder", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_cleans_and_analyses_like_the_pipeline(tmp_path, strides, capsys):
    f = write_two_columns(tmp_path / "s01.txt", strides)
    out = run_json(capsys, str(f))
    t = np.round(np.cumsum(strides), 4)
    reasons = clean_reasons(t, strides)
    _, want = summarise(strides[reasons == "kept"], AnalysisSettings())
    assert out["format"] == "text-2col" and out["n_raw"] == 1500
    assert out["n_outlier"] == int((reasons == "outlier").sum()) >= 2  # the two pauses, ...
    assert reasons[400] == reasons[900] == "outlier"
    assert out["n_warmup"] == int((reasons == "warmup").sum())
    assert out["n_kept"] == want["n_strides"] == 1500 - out["n_warmup"] - out["n_outlier"]
    for key, value in want.items():
        assert out[key] == value, key
    assert (out["s_lo"], out["voices"], out["bin_width"]) == (2.0, 8, 0.02)


@pytest.mark.shared
def test_agrees_with_the_pipeline_on_a_real_childrens_record(shared_physionet, capsys):
    """1-40.txt: the pipeline's tables and summary against the command, same config."""
    root = shared_physionet / "gait-maturation-db" / "1.0.0"
    settings = RecordSettings(expected_records=1)
    strides, records, _ = build_tables(
        root, sheet_for("gait-maturation-db", ["data/1-40.txt"], settings),
        database="gait-maturation-db", settings=settings)
    _, pipeline = summarise(record_series(strides, "1-40"), AnalysisSettings())
    out = run_json(capsys, str(root / "data" / "1-40.txt"))
    assert out["n_kept"] == records.n_kept.iloc[0] == pipeline["n_strides"]
    assert out["n_raw"] == records.n_raw.iloc[0]
    for key in ("h0", "sigma", "alpha", "cv", "mean_s", "hbar"):
        assert out[key] == pipeline[key], key
    # the record's values as printed to three decimals (the last bits differ across CPUs;
    # rounding could flip a digit at a boundary, a tolerance cannot)
    assert out["h0"] == pytest.approx(-0.227, abs=1e-3)
    assert out["sigma"] == pytest.approx(0.086, abs=1e-3)


def test_text_output_reports_the_cleaning(tmp_path, strides, capsys):
    f = write_two_columns(tmp_path / "s01.txt", strides)
    assert main(["holder", str(f), "--s-lo", "3", "--voices", "10"]) == 0
    captured = capsys.readouterr()
    rows = dict(line.split(None, 1) for line in captured.out.strip().splitlines())
    for key in ("h0", "sigma", "h_mean", "h_sd", "n_h", "hbar", "alpha", "n_kept"):
        assert key in rows
    assert rows["voices"].strip() == "10" and float(rows["s_lo"]) == 3.0
    assert re.search(r"kept \d+ of 1500 strides \(\d+ warm-up, \d+ outliers\)", captured.err)


def test_no_clean_and_config_file(tmp_path, strides, capsys):
    f = write_two_columns(tmp_path / "s01.txt", strides)
    raw = run_json(capsys, str(f), "--no-clean")
    assert raw["n_kept"] == raw["n_raw"] == 1500
    assert raw["h0"] == summarise(strides, AnalysisSettings())[1]["h0"]
    cfg = tmp_path / "c.yaml"
    cfg.write_text("clean_skip_seconds: 0\nclean_max_sd: 1000\nholder_bin_width: 0.01\n")
    out = run_json(capsys, str(f), "--config", str(cfg))
    assert out["n_kept"] == 1500 and out["config"] == str(cfg)
    assert out["h0"] == summarise(strides, AnalysisSettings(bin_width=0.01))[1]["h0"]


def test_default_settings_are_the_repository_config():
    """Without a config file the command falls back to the defaults: they must be the
    repository's config values, or the two would disagree."""
    import yaml

    config = yaml.safe_load(repository_config().read_text())
    for group in (AnalysisSettings, CleaningSettings, RecordSettings):
        assert group.from_config(config) == group(), group.__name__


def test_one_column_column_choice_and_wfdb(tmp_path, strides, capsys):
    one = tmp_path / "one.txt"
    one.write_text("".join(f"{v:.4f}\n" for v in strides))
    assert run_json(capsys, str(one))["format"] == "text-1col"
    wide = tmp_path / "wide.txt"
    wide.write_text("".join(f"{i}\t{v:.4f}\t7\n" for i, v in enumerate(strides)))
    out = run_json(capsys, str(wide), "--column", "1")
    assert out["n_raw"] == 1500 and out["format"] == "text, column 1"
    base = build_umwdb_like(tmp_path / "db", n_free=1200)  # subject 2 walks are WFDB
    out = run_json(capsys, str(base / "data" / "2mn.hea"))
    assert out["format"] == "wfdb" and out["n_raw"] == 600


@pytest.mark.parametrize(
    ("content", "match"),
    [
        ("1.0 2.0\n1.1 abc\n", r"bad\.txt, line 2: non-numeric field"),
        ("1.0 2.0 3.0\n", r"bad\.txt, line 1: 3 columns"),
        ("1.0 nan\n", r"bad\.txt, line 1: NaN"),
        ("# only a comment\n\n", r"bad\.txt: no stride data"),
        ("\n".join(f"{v:.4f}" for v in 1 + 0.05 * np.random.default_rng(1).random(40)),
         r"bad\.txt: h has \d+ values; a Gaussian fit needs at least 10"),
    ],
)
def test_bad_file_exit_2(tmp_path: Path, capsys, content: str, match: str) -> None:
    f = tmp_path / "bad.txt"
    f.write_text(content)
    assert main(["holder", str(f), "--no-clean"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("gaitfractal holder: error: ")
    assert re.search(match, err), err


def test_missing_file_and_usage(tmp_path: Path, capsys) -> None:
    assert main(["holder", str(tmp_path / "nope.txt")]) == 2
    assert "nope.txt: cannot read file" in capsys.readouterr().err
    assert main([]) == 2  # a subcommand is required
    assert main(["holder", "--help"]) == 0
    assert "ZERO" in capsys.readouterr().out  # help names the column convention
