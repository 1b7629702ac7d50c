"""The gaitdb and gaitndd presets on trees laid out as PhysioNet documents them.

The trees (``physionet_layouts``) hold synthetic strides only. Each test maps a tree with
the preset, reads its records and runs the content checks; the wrong guesses (a renamed
group prefix, a missing file, swapped groups, wrong columns, another database's files)
must stop with a MappingError that ends with the sheet advice, or a DataError naming the
file and line.
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from physionet_layouts import (
    GAITDB_AGES,
    build_gaitdb_like,
    build_gaitndd_like,
    gaitdb_names,
    gaitndd_names,
    listed_paths,
    write_index,
)

from gaitfractal.data.cleaning import clean_series
from gaitfractal.data.databases import DATABASES, GROUP_LABELS, LOCAL, group_spec, preset
from gaitfractal.data.formats import NDD_COLUMNS, DataError, parse_ndd_text, read_record
from gaitfractal.data.mapping import (
    MappingError,
    check_content,
    check_mapping,
    content_error,
    discover_records,
    preset_sheet,
    sheet_advice,
)
from gaitfractal.data.physionet import fetch_database, read_manifest
from gaitfractal.data.samples import SHEET_COLUMNS, format_sheet, parse_sheet, sheet_design
from gaitfractal.data.tables import verify_files
from gaitfractal.settings import CleaningSettings, DownloadSettings, RecordSettings

BUILDERS = {"gaitdb": build_gaitdb_like, "gaitndd": build_gaitndd_like}
SAMPLES_SCHEMA = Path(__file__).resolve().parents[2] / "workflow/schemas/samples.schema.yaml"


def sheet_of(database, paths, **kw):
    p = preset(database)
    kw = {"pattern": p["record_pattern"], "expected_records": p["expected_records"], **kw}
    return preset_sheet(paths, database=database, **kw)


def records_table(root, sheet, *, manifest=None, cleaning=CleaningSettings()):
    """The records table of a sheet, with the columns build_tables gives it."""
    rows = []
    covariates = [c for c in sheet.columns if c not in SHEET_COLUMNS]
    for r in sheet.itertuples(index=False):
        if manifest is not None:
            verify_files(root, [r.path], manifest)
        time, interval, fmt = read_record(root / r.path, fmt=r.format, min_strides=50)
        _, reasons = clean_series(interval, cleaning, time_s=time)
        k = interval[reasons == "kept"]
        rows.append({"record": r.record, "file": r.path, "format": fmt, "subject": r.subject,
                     "group": r.group, "pace": r.pace, "metronome": r.metronome,
                     "n_raw": time.size, "n_kept": k.size, "mean_s": k.mean(),
                     "sd_s": k.std(ddof=1), "cv": k.std(ddof=1) / k.mean(),
                     "duration_s": float(time[-1] - time[0] + interval[0]),
                     **{c: getattr(r, c) for c in covariates}})
    return pd.DataFrame(rows)


def ends_with_advice(err: pytest.ExceptionInfo, database: str) -> bool:
    return str(err.value).endswith(sheet_advice(database))


# --- the right layout ----------------------------------------------------------------

def test_gaitdb_sheet_maps_every_file_to_its_subject_group_and_age(tmp_path):
    base = build_gaitdb_like(tmp_path)
    sheet = sheet_of("gaitdb", listed_paths(base))
    assert len(sheet) == 15 and list(sheet.columns[:7]) == list(SHEET_COLUMNS)
    # the text files are read, not their WFDB copies of the same stem, nor the archives
    assert all(p.endswith("-si.txt") for p in sheet.path)
    want = {}
    for name, code in gaitdb_names().items():
        m = re.match(r"^([a-z]+\d+)(?:-(\d+))?-si\.txt$", name)
        want[name] = (m.group(1), group_spec("gaitdb", code).label,
                      float(m.group(2)) if m.group(2) else None)
    got = {r.path: (r.subject, r.group, None if np.isnan(r.age_years) else r.age_years)
           for r in sheet.itertuples()}
    assert got == want
    assert sheet.subject.is_unique and set(sheet.format) == {"text"}
    # by group in the preset's order, then by subject number
    assert list(sheet.subject[:5]) == ["y1", "y2", "y3", "y4", "y5"]
    assert list(dict.fromkeys(sheet.group)) == [GROUP_LABELS["young"], GROUP_LABELS["old"],
                                                GROUP_LABELS["parkinson"]]
    # the sheet round-trips through the sample-sheet reader and its schema, and is a
    # groups design
    schema = yaml.safe_load(SAMPLES_SCHEMA.read_text())
    again = parse_sheet(format_sheet(sheet), source="samples.tsv", schema=schema)
    assert again.age_years.tolist()[:5] == [float(a) for a in GAITDB_AGES["y"]]
    assert sheet_design(again).kind == "groups"


def test_gaitdb_records_read_as_two_column_text_and_pass_the_checks(tmp_path):
    base = build_gaitdb_like(tmp_path)
    records = records_table(base, sheet_of("gaitdb", listed_paths(base)))
    assert set(records.format) == {"text-2col"}
    for r in records.itertuples():
        assert r.n_raw == len((base / r.file).read_text().splitlines())
    healthy = records[records.group != GROUP_LABELS["parkinson"]]
    assert (healthy.duration_s > 14 * 60).all()
    assert check_content("gaitdb", records) == []


def test_gaitndd_sheet_and_records(tmp_path):
    base = build_gaitndd_like(tmp_path)
    sheet = sheet_of("gaitndd", listed_paths(base))
    assert len(sheet) == 64 and sheet.subject.is_unique
    assert sheet.group.value_counts().to_dict() == {"HD": 20, "control": 16, "PD": 15,
                                                    "ALS": 13}
    assert all(p.endswith(".ts") for p in sheet.path) and set(sheet.format) == {"ndd"}
    assert {r.subject: r.group for r in sheet.itertuples()} == {
        name: group_spec("gaitndd", code).label for name, code in gaitndd_names().items()}
    schema = yaml.safe_load(SAMPLES_SCHEMA.read_text())
    again = parse_sheet(format_sheet(sheet), source="samples.tsv", schema=schema)
    assert sheet_design(again).groups == ("control", "PD", "HD", "ALS")
    records = records_table(base, sheet)
    assert set(records.format) == {"ndd"}
    for r in records.itertuples():
        table = np.loadtxt(base / r.file)
        assert table.shape[1] == len(NDD_COLUMNS) and r.n_raw == table.shape[0]
    # the left stride interval, as documented, is the series read
    time, interval, _ = read_record(base / "hunt7.ts")
    table = np.loadtxt(base / "hunt7.ts")
    np.testing.assert_array_equal(interval, table[:, 1])
    np.testing.assert_array_equal(time, table[:, 0])
    assert check_content("gaitndd", records) == []


@pytest.mark.parametrize("database", ["gaitdb", "gaitndd"])
def test_presets_work_through_the_download_code_and_a_mirror(tmp_path, database):
    mirror = tmp_path / "mirror"
    BUILDERS[database](mirror)
    dest = tmp_path / "data" / "raw" / database / "1.0.0"
    report = fetch_database(dest, database=database, log=lambda s: None,
                            settings=DownloadSettings(mirror=str(mirror)))
    manifest = read_manifest(dest / "MANIFEST.tsv")
    assert sorted(report.fetched) == sorted(manifest)
    sheet = sheet_of(database, sorted(manifest))
    assert len(sheet) == preset(database)["expected_records"]
    records = records_table(dest, sheet, manifest=manifest)
    assert check_content(database, records) == []


def test_ndd_reader_right_foot_header_and_detection(tmp_path):
    base = build_gaitndd_like(tmp_path)
    text = (base / "park2.ts").read_text()
    table = np.loadtxt(base / "park2.ts")
    _, right = parse_ndd_text(text, source="park2.ts", side="right")
    np.testing.assert_array_equal(right, table[:, 2])
    t, _ = parse_ndd_text("elapsed\tleft ...\n" + text, source="park2.ts", header_lines=1)
    assert t.size == table.shape[0]
    # a 13-column file is a gaitndd file whatever its suffix
    (tmp_path / "park2.txt").write_text(text)
    assert read_record(tmp_path / "park2.txt")[2] == "ndd"
    with pytest.raises(ValueError, match="side must be one of"):
        parse_ndd_text(text, source="park2.ts", side="both")


# --- wrong guesses -------------------------------------------------------------------

def test_a_renamed_group_prefix_stops_the_mapping(tmp_path):
    base = build_gaitdb_like(tmp_path)
    (base / "y1-23-si.txt").rename(base / "yg1-23-si.txt")
    write_index(base)
    with pytest.raises(MappingError, match=r"(?s)matched 14 files, expected 15.*yg1-23-si.txt"
                       ) as err:
        sheet_of("gaitdb", listed_paths(base))
    assert ends_with_advice(err, "gaitdb")
    # with the count left open, the unmatched record file still stops it
    with pytest.raises(MappingError, match=r"(?s)every record file to match.*yg1-23-si.txt"
                       ) as err:
        sheet_of("gaitdb", listed_paths(base), expected_records=None)
    assert ends_with_advice(err, "gaitdb")


def test_a_missing_file_stops_the_mapping(tmp_path):
    base = build_gaitndd_like(tmp_path)
    (base / "als4.ts").unlink()
    write_index(base)
    with pytest.raises(MappingError, match="matched 63 files, expected 64") as err:
        sheet_of("gaitndd", listed_paths(base))
    assert ends_with_advice(err, "gaitndd")
    with pytest.raises(MappingError, match=r"group ALS: 12 records \(als1.ts, .*\), but "
                                           r"gaitndd documents 13 subjects") as err:
        sheet_of("gaitndd", listed_paths(base), expected_records=63)
    assert ends_with_advice(err, "gaitndd")


def test_a_young_old_swap_shows_in_the_ages(tmp_path):
    base = build_gaitdb_like(tmp_path, wfdb_copies=False)
    (base / "y1-23-si.txt").rename(base / "o1-23-si.tmp")
    (base / "o1-76-si.txt").rename(base / "y1-76-si.txt")
    (base / "o1-23-si.tmp").rename(base / "o1-23-si.txt")
    write_index(base)
    with pytest.raises(MappingError) as err:
        sheet_of("gaitdb", listed_paths(base))
    msg = str(err.value)
    assert "o1-23-si.txt: age 23 years is outside group old's 60-89 years" in msg
    assert "y1-76-si.txt: age 76 years is outside group young's 18-39 years" in msg
    assert ends_with_advice(err, "gaitdb")


def test_names_a_group_cannot_have(tmp_path):
    base = build_gaitdb_like(tmp_path, wfdb_copies=False)
    (base / "pd2-si.txt").rename(base / "pd2-66-si.txt")
    (base / "o2-74-si.txt").rename(base / "o2-si.txt")
    write_index(base)
    with pytest.raises(MappingError) as err:
        sheet_of("gaitdb", listed_paths(base))
    msg = str(err.value)
    assert "pd2-66-si.txt: group PD names carry no age in gaitdb, but this one gives 66" in msg
    assert "o2-si.txt: group old names give the age in gaitdb (expected 60-89 years)" in msg
    assert ends_with_advice(err, "gaitdb")


def test_pd_and_healthy_contents_swapped_show_in_the_durations(tmp_path):
    base = build_gaitdb_like(tmp_path, wfdb_copies=False)
    young, pd_ = (base / "y2-29-si.txt").read_text(), (base / "pd3-si.txt").read_text()
    (base / "y2-29-si.txt").write_text(pd_)
    (base / "pd3-si.txt").write_text(young)
    write_index(base)
    sheet = sheet_of("gaitdb", listed_paths(base))  # the names alone look right
    problems = check_content("gaitdb", records_table(base, sheet))
    assert len(problems) == 2
    assert problems[0].startswith("y2-29-si.txt: a walk of ") and "600-1200 s" in problems[0]
    assert problems[1].startswith("pd3-si.txt: a walk of ") and "240-600 s" in problems[1]
    err = content_error("gaitdb", problems)
    assert isinstance(err, MappingError) and str(err).endswith(sheet_advice("gaitdb"))
    assert "mapping_check=warn" in str(err)


def test_a_ts_file_with_wrong_columns_is_refused_naming_the_line(tmp_path):
    base = build_gaitndd_like(tmp_path)
    lines = (base / "control5.ts").read_text().splitlines()
    # the left stride column replaced by the swing interval: 13 columns, wrong content
    fields = lines[4].split("\t")
    fields[1] = fields[3]
    lines[4] = "\t".join(fields)
    (base / "control5.ts").write_text("\n".join(lines) + "\n")
    with pytest.raises(DataError, match=r"control5.ts, line 5: the elapsed time .* left "
                                        r"stride interval \(column 2\) is 0\.\d+ s"):
        read_record(base / "control5.ts")
    # twelve columns
    (base / "control6.ts").write_text("\n".join(
        "\t".join(ln.split("\t")[:12]) for ln in lines) + "\n")
    with pytest.raises(DataError, match=r"control6.ts, line 1: 12 fields; a gaitndd .ts line "
                                        r"has 13"):
        read_record(base / "control6.ts")


def test_gaitdb_files_given_to_the_gaitndd_preset(tmp_path):
    base = build_gaitdb_like(tmp_path)
    with pytest.raises(MappingError, match=r"(?s)matched 0 files, expected 64.*not of the "
                                           r"record suffix .ts.*y1-23-si.txt") as err:
        sheet_of("gaitndd", listed_paths(base))
    assert ends_with_advice(err, "gaitndd")
    # one gaitdb walk under a gaitndd name is refused by the reader
    ndd = build_gaitndd_like(tmp_path / "ndd")
    shutil.copy(base / "y1-23-si.txt", ndd / "control1.ts")
    with pytest.raises(DataError, match=r"control1.ts, line 1: 2 fields; a gaitndd .ts line "
                                        r"has 13 .*another database's"):
        read_record(ndd / "control1.ts")


def test_a_file_in_another_format_fails_the_content_check(tmp_path):
    base = build_gaitdb_like(tmp_path, wfdb_copies=False)
    ndd = build_gaitndd_like(tmp_path / "ndd")
    shutil.copy(ndd / "park1.ts", base / "o4-77-si.txt")  # 13 columns where 2 are documented
    sheet = sheet_of("gaitdb", listed_paths(base))
    sheet["format"] = ""  # detect, as a hand-edited sheet may
    problems = check_content("gaitdb", records_table(base, sheet))
    assert any(p.startswith("o4-77-si.txt: read as ndd, but gaitdb's records are text-2col")
               for p in problems)


def test_implausible_strides_and_unknown_groups_are_reported():
    records = pd.DataFrame({
        "record": ["park1", "control1", "x1"], "file": ["park1.ts", "control1.ts", "x1.ts"],
        "format": ["ndd"] * 3, "subject": ["park1", "control1", "x1"],
        "group": ["PD", "control", "XX"], "mean_s": [0.42, 1.1, 1.0], "cv": [0.05, 0.4, 0.1],
        "duration_s": [290.0, 290.0, 290.0]})
    problems = check_content("gaitndd", records)
    assert "x1.ts: group 'XX' is not one of gaitndd's groups (control, PD, HD, ALS)" in problems
    assert any(p.startswith("park1.ts: mean stride 0.420 s is outside group PD's plausible")
               for p in problems)
    assert any(p.startswith("control1.ts: coefficient of variation 0.400 is above")
               for p in problems)


# --- discovery and the other presets ---------------------------------------------------

def test_strict_discovery_reads_the_ts_file_not_the_wfdb_header_beside_it():
    paths = ["als1.ts", "als1.hea", "als1.let", "als1.rit", "subject-description.txt"]
    p = DATABASES["gaitndd"]
    (info,) = discover_records(paths, pattern=p["record_pattern"], design="groups",
                               record_suffix=p["record_suffix"], not_records=p["not_records"])
    assert (info.path, info.format, info.extra) == ("als1.ts", "ndd", {"group": "als"})
    # the lenient discovery of the other presets skips a file with a .hea sibling
    with pytest.raises(MappingError, match="matched 0 files"):
        discover_records(paths, pattern=p["record_pattern"], design="groups")


def test_every_mapping_error_ends_with_the_sheet_advice(tmp_path):
    errors = []
    for call in (
        lambda: discover_records(["1s.txt"], pattern=r"(?P<subject", design="pace",
                                 database="umwdb"),
        lambda: discover_records(["1s.txt"], pattern=r"(?P<subject>\d+)", design="pace",
                                 database="umwdb"),
        lambda: discover_records(["a/1s.txt", "b/1_slow.txt"],
                                 pattern=DATABASES["umwdb"]["record_pattern"], design="pace",
                                 database="umwdb"),
        lambda: sheet_of("gaitndd", ["control1.ts"], pattern=r"^(?P<subject>control\d+)\.ts$",
                         expected_records=None),
    ):
        with pytest.raises(MappingError) as err:
            call()
        errors.append(str(err.value))
    assert all(e.endswith(sheet_advice("umwdb")) for e in errors[:3])
    assert errors[3].endswith(sheet_advice("gaitndd")) and "no named group 'group'" in errors[3]
    # without a database the advice names the folder generically
    with pytest.raises(MappingError) as err:
        discover_records([], pattern=r"(?P<subject>\d+)", design="single")
    assert ends_with_advice(err, "<database>")


def test_content_check_of_the_pace_presets_is_the_mapping_check():
    records = pd.DataFrame({
        "subject": ["1"] * 2, "pace": ["normal"] * 2, "metronome": [False, True],
        "record": ["a", "b"], "file": ["1n.txt", "1mn.txt"], "mean_s": [1.1, 1.1],
        "n_raw": [1000, 1000]})
    settings = RecordSettings(mapping_length_ratio_min=0.3, mapping_length_ratio_max=0.75)
    assert check_content("umwdb", records, settings) == check_mapping(records) != []
    assert check_content("gait-maturation-db", records) == []


def test_two_names_for_one_subject_stop_the_mapping():
    with pytest.raises(MappingError, match=r"y1-76-si.txt and y1-23-si.txt both map to "
                                           r"subject y1 \(one record per subject\)") as err:
        sheet_of("gaitdb", ["y1-23-si.txt", "y1-76-si.txt"], expected_records=None)
    assert ends_with_advice(err, "gaitdb")


def test_lost_covariates_and_unknown_codes_are_named():
    records = pd.DataFrame({"record": ["y1-23-si"], "file": ["y1-23-si.txt"],
                            "format": ["text-2col"], "subject": ["y1"], "group": ["young"],
                            "mean_s": [1.0], "cv": [0.03], "duration_s": [900.0]})
    problems = check_content("gaitdb", records)
    assert ("no age_years column, but gaitdb's young and old names give ages (a "
            "record_pattern without an age_years group, or covariates lost on the way)"
            ) in problems
    with pytest.raises(MappingError, match=r"x1-si.txt: group code 'x' is not one of y, o, "
                                           r"pd") as err:
        sheet_of("gaitdb", ["x1-si.txt"], expected_records=None,
                 pattern=r"^(?P<subject>(?P<group>[a-z]+)\d+)-si\.txt$")
    assert ends_with_advice(err, "gaitdb")


def test_the_presets_are_the_vocabulary_s_databases():
    from gaitfractal.vocabulary import DATABASE_CHOICES, DATABASE_NAMES

    assert sorted(DATABASES) == sorted(DATABASE_NAMES)
    assert DATABASE_CHOICES == (*DATABASE_NAMES, LOCAL)
