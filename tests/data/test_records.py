"""Parsing of each stride format, the file-to-condition mapping and its check, cleaning."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from gaitfractal.data import (
    DATABASES,
    DataError,
    MappingError,
    build_tables,
    check_mapping,
    clean_reasons,
    discover_records,
    parse_sha256sums,
    parse_stride_text,
    read_clean_record,
    read_record,
    sheet_for,
)
from gaitfractal.report import qc_report
from gaitfractal.settings import CleaningSettings, RecordSettings

from conftest import build_umwdb_like

UMW = DATABASES["umwdb"]


def umwdb_tables(base, **kw):
    paths = [e.path for e in parse_sha256sums((base / "SHA256SUMS.txt").read_text())]
    settings = RecordSettings(expected_records=12, min_strides=50, **kw)
    return build_tables(base, sheet_for("umwdb", paths, settings), database="umwdb",
                        settings=settings)


def test_two_column_text():
    t, x = parse_stride_text("1.0\t1.0\n2.1\t1.1\n# note\n\n3.0 0.9\n", source="f.txt")
    np.testing.assert_array_equal(t, [1.0, 2.1, 3.0])
    np.testing.assert_array_equal(x, [1.0, 1.1, 0.9])


def test_one_column_text_gets_cumulative_times():
    t, x = parse_stride_text("1.0\n1.5\n0.5\n", source="f.txt")
    np.testing.assert_allclose(t, [1.0, 2.5, 3.0])
    np.testing.assert_array_equal(x, [1.0, 1.5, 0.5])


def test_header_lines_are_skipped_when_configured():
    t, _ = parse_stride_text("time interval\n1.0 1.0\n", source="f.txt", header_lines=1)
    assert t.tolist() == [1.0]


@pytest.mark.parametrize("text, match", [
    ("1.0\t1.0\n2.0\tabc\n", r"f.txt, line 2: non-numeric field"),
    ("1.0\t1.0\n2.0\tnan\n", r"f.txt, line 2: NaN or infinite"),
    ("1.0\t1.0\n2.0\t0\n", r"f.txt, line 2: stride interval 0 s is not positive"),
    ("1.0\t1.0\n2.0\t-1\n", r"f.txt, line 2: stride interval -1 s is not positive"),
    ("1.0\t1.0\n3.0\t1.0\n2.5\t1.0\n", r"f.txt, line 3: time 2.5 s does not increase"),
    ("1.0\t1.0\n2.0\t1.0\t5\n", r"f.txt, line 2: 3 fields, but the file started with 2"),
    ("1 2 3\n", r"f.txt, line 1: 3 columns"),
    ("# only a comment\n", r"f.txt: no stride data"),
])
def test_bad_text_names_file_and_line(text, match):
    with pytest.raises(DataError, match=match):
        parse_stride_text(text, source="f.txt")


def test_too_few_strides(tmp_path):
    path = tmp_path / "1s.txt"
    path.write_text("1.0\t1.0\n2.0\t1.0\n")
    with pytest.raises(DataError, match=r"1s.txt: 2 strides, fewer than min_strides=10"):
        read_record(path, min_strides=10)


def test_wfdb_record_matches_text_version(tmp_path):
    base = build_umwdb_like(tmp_path, subjects=2, wfdb_subject=2, pauses=False)
    t, x, fmt = read_record(base / "data" / "2ms.hea")
    assert fmt == "wfdb" and x.size == 300
    # slow pace of subject 2 (mean 1.45 * 1.02 s), on a 300 Hz sample grid
    assert abs(x.mean() - 1.45 * 1.02) < 0.05
    np.testing.assert_allclose(x * 300, np.round(x * 300), atol=1e-9)
    assert np.all(np.diff(t) > 0)
    t1, x1, fmt1 = read_record(base / "data" / "1ms.txt")
    assert fmt1 == "text-1col" and x1.size == 300


def test_wfdb_without_annotation_says_what_to_set(tmp_path):
    (tmp_path / "3ms.hea").write_text("3ms 0 300 1000\n")
    with pytest.raises(DataError, match="no stride annotation file 3ms.str.*wfdb_annotation"):
        read_record(tmp_path / "3ms.hea")


def test_discover_maps_names_and_groups_wfdb_files():
    paths = ["data/1s.txt", "data/1n.txt", "data/1f.txt", "data/1ms.hea", "data/1ms.str",
             "data/1mn.txt", "data/1mf.txt", "README.txt", "SHA256SUMS.txt"]
    infos = discover_records(paths, pattern=UMW["record_pattern"], design="pace",
                             expected_records=6)
    got = {(i.subject, i.pace, i.metronome): (i.path, i.format) for i in infos}
    assert got[("1", "slow", True)] == ("data/1ms.hea", "wfdb")
    assert got[("1", "normal", False)] == ("data/1n.txt", "text")
    assert len(got) == 6


def test_discover_lists_unmatched_files_and_the_key_to_set():
    with pytest.raises(MappingError, match=r"(?s)matched 0 files, expected 60.*walk_a.txt"
                                           r".*record_pattern"):
        discover_records(["data/walk_a.txt", "data/walk_b.txt"],
                         pattern=UMW["record_pattern"], design="pace", expected_records=60)


def test_discover_rejects_duplicates_and_bad_patterns():
    with pytest.raises(MappingError, match="both map to subject 1, slow, free"):
        discover_records(["a/1s.txt", "b/1_slow.txt"], pattern=UMW["record_pattern"],
                         design="pace")
    with pytest.raises(MappingError, match="needs named groups"):
        discover_records(["1s.txt"], pattern=r"(?P<subject>\d+)", design="pace")
    with pytest.raises(MappingError, match="not a valid regex"):
        discover_records(["1s.txt"], pattern=r"(?P<subject", design="pace")


def test_maturation_pattern_keeps_age():
    cfg = DATABASES["gait-maturation-db"]
    infos = discover_records(["data/2-45.txt", "data/README.txt"],
                             pattern=cfg["record_pattern"], design="single")
    assert [(i.record, i.subject, i.extra["age_months"]) for i in infos] == [("2-45", "2",
                                                                              "45")]


def test_cleaning_drops_warmup_and_pauses():
    x = np.full(200, 1.0)
    x[150] = 6.0
    x += np.linspace(-0.01, 0.01, 200)
    t = np.cumsum(x)
    reasons = clean_reasons(t, x, CleaningSettings(skip_seconds=60, max_sd=3, method="mad"))
    # strides ending within 60 s of the first heel strike: t[i] - t[0] < 60
    warm = t - t[0] < 60
    assert (reasons[warm] == "warmup").all() and reasons[np.argmin(warm)] == "kept"
    assert warm.sum() == 61
    assert reasons[150] == "outlier" and (reasons == "outlier").sum() == 1
    with pytest.raises(ValueError, match="clean_method=.*must be one of"):
        clean_reasons(t, x, CleaningSettings(method="iqr"))


def test_build_tables_on_umwdb_like_tree(tmp_path):
    base = build_umwdb_like(tmp_path)
    strides, records, problems = umwdb_tables(base)
    assert problems == []
    assert len(records) == 12 and set(records.format) == {"text-2col", "text-1col", "wfdb"}
    assert len(strides) == records.n_raw.sum()
    assert (records.n_outlier[~records.metronome] >= 3).all()
    assert (strides.reason[strides.interval_s == 4.5] == "outlier").sum() == 18
    assert list(strides.columns) == ["database", "record", "subject", "group", "pace",
                                     "metronome", "condition", "stride", "time_s",
                                     "interval_s", "kept", "reason"]
    assert set(records.group) == {"young men"}
    assert (records.condition == [f"{p}-{'metronome' if m else 'free'}" for p, m in
                                  zip(records.pace, records.metronome, strict=True)]).all()
    assert strides.kept.sum() == records.n_kept.sum()
    report = qc_report(records, problems, settings=RecordSettings(expected_records=12),
                       cleaning=CleaningSettings(skip_seconds=30.0))
    assert "| 1-slow-free | data/1s.txt | text-2col | 600 |" in report
    # the settings in force are listed under their config keys, presets resolved
    assert "- clean_skip_seconds: `30.0`" in report and "- expected_records: `12`" in report
    assert f"- record_pattern: `{UMW['record_pattern']}`" in report
    assert "strides in the first 30 s" not in report and "in the first 30 s" in report


def test_swapped_mapping_is_reported(tmp_path):
    base = build_umwdb_like(tmp_path, wfdb_subject=None)
    data = base / "data"
    # swap subject 1's slow and fast free walks on disk
    (data / "1s.txt").rename(data / "tmp.txt")
    (data / "1f.txt").rename(data / "1s.txt")
    (data / "tmp.txt").rename(data / "1f.txt")
    with pytest.raises(MappingError, match=r"(?s)subject 1 free: mean stride slow .* is not "
                                           r"above normal.*mapping_check=warn"):
        umwdb_tables(base)
    _, _, problems = umwdb_tables(base, mapping_check="warn")
    assert len(problems) == 2


def test_length_ratio_check():
    records = pd.DataFrame({
        "subject": ["1"] * 2, "pace": ["normal"] * 2, "metronome": [False, True],
        "record": ["a", "b"], "file": ["1n.txt", "1mn.txt"], "mean_s": [1.1, 1.1],
        "n_raw": [1000, 1000]})
    (problem,) = check_mapping(records)
    assert "1mn.txt: 1000 strides is 1.00 times the free walk" in problem


def test_warmup_counts_from_the_first_heel_strike_even_after_a_huge_first_interval():
    x = np.full(300, 1.0)
    x[0] = 5000.0  # an implausible first interval must not disable the warm-up cut
    t = np.cumsum(x)
    reasons = clean_reasons(t, x, CleaningSettings(skip_seconds=60, max_sd=3))
    assert (reasons[1:60] == "warmup").all() and reasons[61] == "kept"


def test_times_must_follow_the_intervals():
    text = "1.0\t1.0\n2.1\t1.1\n3.6\t0.9\n"  # 3.6 - 2.1 = 1.5, not 0.9
    with pytest.raises(DataError, match=r"f.txt, line 3: the time 3.6 s is 1.5 s after the "
                                        r"previous heel strike, but the stride interval is "
                                        r"0.9 s .*time_tolerance=0.01"):
        parse_stride_text(text, source="f.txt")
    t, _ = parse_stride_text(text, source="f.txt", tolerance=1.0)
    assert t.size == 3


def test_a_byte_order_mark_is_not_a_header():
    t, x = parse_stride_text("\ufeff1.0\t1.0\n2.1\t1.1\n", source="bom.txt")
    np.testing.assert_array_equal(x, [1.0, 1.1])


def test_patterns_match_whole_names():
    with pytest.raises(MappingError, match="matched 0 files"):
        discover_records(["data/1_1s.txt", "data/x2n.txt"], pattern=UMW["record_pattern"],
                         design="pace")
    (info,) = discover_records(["data/12ms.txt"], pattern=UMW["record_pattern"],
                               design="pace")
    assert info.record == "12-slow-metronome"


def test_raw_files_are_verified_against_the_manifest(tmp_path):
    base = build_umwdb_like(tmp_path)
    manifest = {e.path: {"sha256": e.sha256} for e in
                parse_sha256sums((base / "SHA256SUMS.txt").read_text())}
    strides, _, _ = umwdb_tables(base)  # fine as downloaded
    (base / "data" / "1n.txt").write_text((base / "data" / "1n.txt").read_text()[:-20])
    paths = sorted(manifest)
    with pytest.raises(DataError, match=r"data/1n.txt: its content differs from the sha256 "
                                        r"recorded in MANIFEST.tsv.*make refresh"):
        settings = RecordSettings(expected_records=12, min_strides=50)
        build_tables(base, sheet_for("umwdb", paths, settings), database="umwdb",
                     manifest=manifest, settings=settings)
    with pytest.raises(DataError, match="2ms.str: not in MANIFEST.tsv"):
        read_clean_record(base, "data/2ms.hea", manifest={"data/2ms.hea": manifest[
            "data/2ms.hea"]})


def test_qc_names_implausible_intervals(tmp_path):
    base = build_umwdb_like(tmp_path)
    _, records, problems = umwdb_tables(base)
    assert (records.n_long[~records.metronome] == 3).all()  # the three 4.5 s pauses
    report = qc_report(records, problems)
    assert "## Implausible intervals" in report
    assert "- 1-slow-free (data/1s.txt): 0 short, 3 long" in report

