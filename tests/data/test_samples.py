"""The sample sheet: parsing, its checks (each naming the row), the design it implies,
covariate bands, and the records table built from a hand-written sheet."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from gaitfractal.data import build_tables, format_sheet, parse_sheet, read_sheet, sheet_design
from gaitfractal.data.samples import (
    SheetError,
    band_labels,
    check_sheet,
    condition_labels,
    covariate_bands,
)
from gaitfractal.settings import RecordSettings, SampleSettings

REPO = Path(__file__).resolve().parents[2]
SCHEMA = yaml.safe_load((REPO / "workflow" / "schemas" / "samples.schema.yaml").read_text())
HEAD = "record\tpath\tsubject\tgroup"


def sheet(*rows: str, head: str = HEAD) -> str:
    return "\n".join([head, *rows]) + "\n"


def test_covariates_are_typed_and_the_sheet_round_trips():
    text = sheet("a\tx/a.txt\t1\tPD\t71\tF\tlow", "b\tx/b.txt\t2\tPD\t\tM\thigh",
                 head=HEAD + "\tage_years\tsex\tupdrs_class")
    s = parse_sheet(text, source="s.tsv", schema=SCHEMA)
    assert list(s.columns) == ["record", "path", "subject", "group", "pace", "metronome",
                               "format", "age_years", "sex", "updrs_class"]
    assert s.age_years.dtype == float and np.isnan(s.age_years[1])
    assert s.updrs_class.tolist() == ["low", "high"] and not s.metronome.any()
    again = parse_sheet(format_sheet(s), source="again", schema=SCHEMA)
    pd.testing.assert_frame_equal(again, s)
    assert s.attrs["lines"] == {"a": 2, "b": 3}


def test_comments_and_blank_lines_keep_the_line_numbers():
    text = "# lab sheet\n" + HEAD + "\n\na\ta.txt\t1\tPD\nb\tb.txt\t2\t\n"
    with pytest.raises(SheetError, match=r"s.tsv, line 5 \(record 'b'\): column group is empty"):
        parse_sheet(text, source="s.tsv")


@pytest.mark.parametrize("row, message", [
    ("a\ta.txt\t1\tPD\tbrisk\t", "line 2 (record 'a'): column pace: 'brisk' is not one of "
                                 "slow, normal, fast"),
    ("a\ta.txt\t1\tPD\t\tmaybe", "column metronome: 'maybe' is not true or false"),
    ("a\t/abs/a.txt\t1\tPD\t\t", "column path: '/abs/a.txt' is absolute"),
    ("a\t../a.txt\t1\tPD\t\t", "column path: '../a.txt' leaves data_dir"),
    ("a b\ta.txt\t1\tPD\t\t", "column record: 'a b' does not match"),
    ("a\ta.txt\t1\tPD\t\t\textra", "7 tab-separated fields, the header has 6"),
])
def test_bad_rows_are_named(row, message):
    with pytest.raises(SheetError) as err:
        parse_sheet(sheet(row, head=HEAD + "\tpace\tmetronome"), source="s.tsv", schema=SCHEMA)
    assert message in str(err.value)


def test_every_problem_is_listed_at_once():
    text = sheet("a\ta.txt\t1\tPD\t70\tcsv", "a\tb.txt\t2\tPD\t-3\t",
                 "c\ta.txt\t3\tPD\t50\t", head=HEAD + "\tage_years\tformat")
    with pytest.raises(SheetError) as err:
        parse_sheet(text, source="s.tsv", schema=SCHEMA)
    msg = str(err.value)
    assert "4 problem(s)" in msg
    assert "line 2 (record 'a'): column format: unknown format 'csv'" in msg
    assert "line 3 (record 'a'): column age_years: -3.0 is less than the minimum of 0" in msg
    assert "line 3 (record 'a'): duplicate record id 'a', first on line 2" in msg
    assert "line 4 (record 'c'): duplicate path (one file, two records) 'a.txt'" in msg


def test_a_sheet_without_the_required_columns_says_which():
    with pytest.raises(SheetError, match=r"line 1: no column group; the header needs record, "
                                         r"path, subject, group"):
        parse_sheet("record\tpath\tsubject\na\ta.txt\t1\n", source="s.tsv")
    with pytest.raises(SheetError, match="a header but no records"):
        parse_sheet(HEAD + "\n", source="s.tsv")


def test_missing_files_are_named_with_the_folder(tmp_path):
    (tmp_path / "a.txt").write_text("1.0\n")
    s = parse_sheet(sheet("a\ta.txt\t1\tPD", "b\tsub/b.txt\t2\tPD"), source="s.tsv")
    with pytest.raises(SheetError, match=rf"s.tsv, line 3 \(record 'b'\): no file 'sub/b.txt' "
                                         rf"in {tmp_path}"):
        check_sheet(s, tmp_path, source="s.tsv")
    with pytest.raises(SheetError, match="not found; set samples"):
        read_sheet(tmp_path / "nope.tsv")


def test_the_design_follows_from_the_sheet():
    paced = parse_sheet(sheet("a\ta\t1\ty\tslow\t", "b\tb\t1\ty\tfast\ttrue",
                              head=HEAD + "\tpace\tmetronome"), source="s")
    assert sheet_design(paced).kind == "pace"
    one = parse_sheet(sheet("a\ta\t1\tkids", "b\tb\t2\tkids"), source="s")
    assert sheet_design(one).kind == "single" and sheet_design(one).groups == ("kids",)
    crossed = parse_sheet(sheet("a\ta\t1\ty\tslow", "b\tb\t2\to\tfast",
                                head=HEAD + "\tpace"), source="s")
    with pytest.raises(SheetError, match="groups x pace designs are not supported"):
        sheet_design(crossed)


def test_bands_have_about_equal_sizes_and_cover_every_value():
    ages = np.arange(3.0, 15.0, 0.5)
    edges = covariate_bands(ages, SampleSettings(band_count=3))
    labels = band_labels(ages, edges, name="age")
    counts = pd.Series(labels).value_counts()
    assert len(counts) == 3 and counts.max() - counts.min() <= 1
    assert labels[0].startswith("age 3-") and labels[-1].endswith("-14.5")
    with pytest.raises(ValueError, match="do not cover"):
        covariate_bands(ages, SampleSettings(band_edges=(4, 10, 20)))
    t = pd.DataFrame({"group": ["a", "b"], "band": ["age 3-5", "age 3-5"],
                      "pace": ["", ""], "metronome": [False, False]})
    assert condition_labels(t, "groups") == ["a, age 3-5", "b, age 3-5"]


def test_build_tables_from_a_hand_written_sheet(tmp_path):
    rng = np.random.default_rng(3)
    rows = []
    for k in range(6):
        x = np.round(1.0 + 0.03 * rng.standard_normal(300), 4)
        (tmp_path / f"walk {k}.txt").write_text("".join(f"{v:.4f}\n" for v in x))
        rows.append(f"w{k}\twalk {k}.txt\ts{k}\tkids\t{3 + 2 * k}")
    s = parse_sheet(sheet(*rows, head=HEAD + "\tage_years"), source="s", schema=SCHEMA)
    strides, records, problems = build_tables(
        tmp_path, s, database="local", settings=RecordSettings(min_strides=50),
        bands=SampleSettings(band_covariate="age_years", band_count=2))
    assert problems == [] and len(records) == 6 and len(strides) == 1800
    assert records.band.tolist() == ["age 3-8"] * 3 + ["age 8-13"] * 3
    assert (records.condition == records.band).all()
    assert records.sha256.str.fullmatch(r"[0-9a-f]{64}").all()
    assert (records.pace == "normal").all() and not records.metronome.any()


def test_the_template_sheet_parses_once_its_example_rows_are_in():
    text = (REPO / "config" / "samples.tsv").read_text()
    with pytest.raises(SheetError, match="a header but no records"):
        parse_sheet(text, source="config/samples.tsv", schema=SCHEMA)
    rows = [ln.removeprefix("# ") for ln in text.splitlines() if "-walk\t" in ln]
    header = text.splitlines()[-1]
    s = parse_sheet("\n".join([header, *rows]) + "\n", source="t", schema=SCHEMA)
    assert s.group.tolist() == ["PD", "control"] and s.age_years.tolist() == [67, 64]
