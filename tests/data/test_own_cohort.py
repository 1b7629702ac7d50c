"""A user's own cohort, the cases that went wrong before: links out of the data folder,
headers, every bad file listed at once, misleading messages, series of zero spread, and
the stamp that says what data a results folder describes (docs/method.md §1)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from gaitfractal._config import check_config
from gaitfractal.data import (
    DataError,
    build_tables,
    check_record_files,
    clean_series,
    data_stamp,
    header_count,
    parse_sheet,
    parse_stride_text,
    quantise,
    read_record,
    robust_spread,
)
from gaitfractal.data.samples import SheetError, check_sheet
from gaitfractal.report import qc_report
from gaitfractal.settings import CleaningSettings, RecordSettings

REPO = Path(__file__).resolve().parents[2]
SAMPLES_SCHEMA = yaml.safe_load((REPO / "workflow/schemas/samples.schema.yaml").read_text())
CONFIG_SCHEMA = yaml.safe_load((REPO / "workflow/schemas/config.schema.yaml").read_text())
HEAD = "record\tpath\tsubject\tgroup"


def _strides(n: int, seed: int = 0) -> np.ndarray:
    return np.round(1.1 + 0.03 * np.random.default_rng(seed).standard_normal(n), 4)


def _write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def _sheet(rows: list[str]) -> str:
    return "\n".join([HEAD, *rows]) + "\n"


# --- symbolic links ---------------------------------------------------------------
def test_a_link_that_leaves_data_dir_is_refused_and_one_inside_is_followed(tmp_path):
    data, outside = tmp_path / "data", tmp_path / "elsewhere"
    x = "".join(f"{v}\n" for v in _strides(200))
    _write(data / "real" / "a.txt", x)
    _write(outside / "b.txt", x)
    (data / "inside.txt").symlink_to(data / "real" / "a.txt")
    (data / "outside.txt").symlink_to(outside / "b.txt")
    (data / "linked_dir").symlink_to(outside, target_is_directory=True)
    good = parse_sheet(_sheet(["a\tinside.txt\t1\tg"]), source="s.tsv")
    check_sheet(good, data, source="s.tsv")  # a link inside data_dir is fine
    bad = parse_sheet(_sheet(["a\tinside.txt\t1\tg", "b\toutside.txt\t2\tg",
                              "c\tlinked_dir/b.txt\t3\tg"]), source="s.tsv")
    with pytest.raises(SheetError) as err:
        check_sheet(bad, data, source="s.tsv")
    msg = str(err.value)
    assert "2 file problem(s)" in msg
    assert "line 3 (record 'b'): 'outside.txt' is a symbolic link to" in msg
    assert "line 4 (record 'c'): 'linked_dir/b.txt' is a symbolic link to" in msg
    assert "outside data_dir" in msg and "record 'a'" not in msg


# --- headers ----------------------------------------------------------------------
def test_a_header_is_skipped_per_file_and_no_stride_of_a_headerless_file_is_lost(tmp_path):
    x = _strides(900)
    t = np.round(np.cumsum(x), 4)
    body = "".join(f"{u:.4f},{v:.4f}\n" for u, v in zip(t, x, strict=True))
    plain = _write(tmp_path / "plain.csv", body)
    headed = _write(tmp_path / "headed.csv", "time_s,interval_s\n" + body)
    one_col = _write(tmp_path / "one.txt", "".join(f"{v:.4f}\n" for v in x))
    settings = RecordSettings(text_header_lines=1)
    for path in (plain, headed, one_col):
        _, interval, _ = read_record(path, settings)
        assert interval.size == 900, path.name  # the header-less files keep every stride
        np.testing.assert_allclose(interval, x)
    assert header_count(headed.read_text(), 1) == 1 and header_count(plain.read_text(), 1) == 0
    # without the key, a header is refused with the advice, naming the file and line
    with pytest.raises(DataError, match=r"headed.csv, line 1: .*looks like a header: set "
                                        r"text_header_lines=1"):
        read_record(headed, RecordSettings())
    # a non-numeric line after the data started is an error, not a header
    with pytest.raises(DataError, match=r"line 3: non-numeric .* fix or remove the line"):
        parse_stride_text("1.1\n1.2\nabc\n1.1\n", source="f.txt", header_lines=1)


def test_the_records_table_and_qc_say_which_files_had_a_header(tmp_path):
    x = _strides(300)
    _write(tmp_path / "a.txt", "interval\n" + "".join(f"{v}\n" for v in x))
    _write(tmp_path / "b.txt", "".join(f"{v}\n" for v in x))
    sheet = parse_sheet(_sheet(["a\ta.txt\t1\tg", "b\tb.txt\t2\tg"]), source="s.tsv")
    settings = RecordSettings(text_header_lines=1, min_strides=50)
    _, records, _ = build_tables(tmp_path, sheet, database="local", settings=settings)
    assert records.set_index("record").n_header.to_dict() == {"a": 1, "b": 0}
    assert (records.n_raw == 300).all()
    qc = qc_report(records, [], settings=settings)
    assert "- a.txt: 1 header line(s) skipped" in qc and "- b.txt" not in qc


# --- every bad file at once -------------------------------------------------------
def test_four_bad_files_are_reported_in_one_pass(tmp_path):
    good = "".join(f"{v}\n" for v in _strides(300))
    _write(tmp_path / "ok.txt", good)
    _write(tmp_path / "text.txt", good.replace("\n", "\n", 5).replace(
        good.splitlines()[10], "oops", 1))
    _write(tmp_path / "negative.txt", good.replace(good.splitlines()[20], "-1.0", 1))
    _write(tmp_path / "short.txt", "".join(f"{v}\n" for v in _strides(10)))
    _write(tmp_path / "three.txt", "".join(f"{v} {v} {v}\n" for v in _strides(300)))
    rows = ["ok\tok.txt\t1\tg", "t\ttext.txt\t2\tg", "n\tnegative.txt\t3\tg",
            "s\tshort.txt\t4\tg", "c\tthree.txt\t5\tg"]
    sheet = parse_sheet(_sheet(rows), source="s.tsv")
    problems = check_record_files(tmp_path, sheet, source="s.tsv",
                                  settings=RecordSettings(min_strides=50))
    assert len(problems) == 4, problems
    expected = [("line 3 (record 't')", "line 11: non-numeric"),
                ("line 4 (record 'n')", "line 21: stride interval -1 s is not positive"),
                ("line 5 (record 's')", "fewer than min_strides=50"),
                ("line 6 (record 'c')", "3 columns")]
    for line, (where, what) in zip(problems, expected, strict=True):
        assert line.startswith(f"s.tsv, {where}: ") and what in line, line


# --- messages that misled -----------------------------------------------------------
def test_a_huge_interval_in_a_one_column_file_is_named_on_its_own_line():
    x = [f"{v}" for v in _strides(50)]
    x[9] = "1e308"
    with pytest.raises(DataError) as err:
        parse_stride_text("\n".join(x) + "\n", source="f.txt")
    msg = str(err.value)
    assert msg.startswith("f.txt, line 10: stride interval 1e+308 s is too long to be a stride")
    assert "does not increase" not in msg


def test_an_empty_config_value_is_named_as_empty():
    problems = check_config({"data_dir": None}, CONFIG_SCHEMA)
    assert any(p.startswith("config key data_dir is given without a value (data_dir=)")
               for p in problems), problems
    assert not any("None" in p for p in problems)


def test_a_rows_vocabulary_error_does_not_hide_its_range_errors():
    text = _sheet(["a\tx.txt\t1\tg\tsprint\t250"]).replace(HEAD, HEAD + "\tpace\tage_years")
    with pytest.raises(SheetError) as err:
        parse_sheet(text, source="s.tsv", schema=SAMPLES_SCHEMA)
    msg = str(err.value)
    assert "2 problem(s)" in msg
    assert "column pace: 'sprint' is not one of" in msg
    assert "column age_years: 250.0 is greater than the maximum of 120" in msg


# --- zero spread --------------------------------------------------------------------
def test_a_quantised_series_of_zero_spread_keeps_its_strides():
    # more than half the intervals are one recorder sample: the MAD is 0
    rng = np.random.default_rng(3)
    x = 1.0 + (1 / 300) * rng.choice([-1, 0, 0, 0, 1], size=1000)
    cleaning = CleaningSettings(recorder_hz=300, skip_seconds=0)
    t, q = quantise(x, 300)
    med = np.median(q)
    assert np.median(np.abs(q - med)) == 0
    spread, floored = robust_spread(q, cleaning)
    assert floored and spread == pytest.approx(1 / 300)
    kept, reasons = clean_series(q, cleaning, time_s=t)
    assert (reasons == "kept").mean() > 0.99  # before: only the intervals equal to the median
    assert kept.std() > 1e-4
    # a spread above the resolution is not touched
    wide = 1.0 + 0.03 * rng.standard_normal(1000)
    assert robust_spread(wide, cleaning)[1] is False


def test_the_qc_names_the_records_whose_spread_was_floored(tmp_path):
    x = 1.0 + (1 / 300) * np.random.default_rng(4).choice([-1, 0, 0, 0, 1], size=400)
    _, q = quantise(x, 300)
    _write(tmp_path / "flat.txt", "".join(f"{v:.6f}\n" for v in q))
    _write(tmp_path / "ok.txt", "".join(f"{v}\n" for v in _strides(400)))
    sheet = parse_sheet(_sheet(["flat\tflat.txt\t1\tg", "ok\tok.txt\t2\tg"]), source="s.tsv")
    cleaning = CleaningSettings(recorder_hz=300)
    _, records, _ = build_tables(tmp_path, sheet, database="local", cleaning=cleaning,
                                 settings=RecordSettings(min_strides=50))
    assert records.set_index("record").spread_floor.to_dict() == {"flat": True, "ok": False}
    qc = qc_report(records, [], cleaning=cleaning)
    assert "- flat (flat.txt)" in qc.split("## Spread floor")[1].split("##")[0]


# --- the data stamp -----------------------------------------------------------------
def test_the_data_stamp_changes_with_the_sheet_and_with_any_file():
    base = data_stamp("sheet", {"a.txt": "1", "b.txt": "2"}, sheet="s.tsv")
    assert base == data_stamp("sheet", {"b.txt": "2", "a.txt": "1"}, sheet="s.tsv")
    assert base["sheet_sha256"] != data_stamp("sheet2", {"a.txt": "1", "b.txt": "2"},
                                              sheet="s.tsv")["sheet_sha256"]
    assert base["files_sha256"] != data_stamp("sheet", {"a.txt": "1", "b.txt": "3"},
                                              sheet="s.tsv")["files_sha256"]
