"""Database presets: how each built-in database's files map to records.

A preset gives the file-name pattern (a regular expression with named groups), the design
(``"pace"``: subjects x slow/normal/fast x free/metronome, as umwdb; ``"single"``: one
walk per subject, as the children's database; ``"groups"``: one walk per subject in
several groups, as gaitdb and gaitndd) and the number of records expected. Each can be
overridden from the configuration (docs/method.md §1).

The group presets also carry what PhysioNet documents about each group
(:class:`GroupSpec`: its label, its number of subjects, the ages their file names may
give, plausible strides and walk durations); the content checks of
:mod:`~gaitfractal.data.mapping` hold the records against it.

Examples
--------
>>> preset("umwdb")["design"]
'pace'
>>> sorted(DATABASES)
['gait-maturation-db', 'gaitdb', 'gaitndd', 'synthetic', 'umwdb']
>>> {code: g.label for code, g in preset("gaitdb")["groups"].items()}
{'y': 'young', 'o': 'old', 'pd': 'PD'}
>>> sum(g.count for g in preset("gaitndd")["groups"].values())
64
"""

from __future__ import annotations

import dataclasses
from collections.abc import Collection
from dataclasses import dataclass

from gaitfractal.data.samples import DESIGN_KINDS
from gaitfractal.settings import CleaningSettings
from gaitfractal.vocabulary import LOCAL

__all__ = ["DATABASES", "DESIGNS", "GROUP_LABELS", "LOCAL", "GroupSpec", "cleaning_for",
           "databases_with_design", "design_of", "group_spec", "preset"]

#: Designs a database can have (the sample sheet's design kinds).
DESIGNS = DESIGN_KINDS

#: The group labels of the built-in databases' subjects (the sheet's ``group`` column),
#: by the condition they stand for. Presets take their labels from here.
GROUP_LABELS = {"young": "young", "old": "old", "parkinson": "PD", "control": "control",
                "huntington": "HD", "als": "ALS"}


@dataclass(frozen=True)
class GroupSpec:
    """What a database's documentation says about one group of its subjects.

    Attributes
    ----------
    label : str
        The group's label in the sample sheet (one of :data:`GROUP_LABELS`).
    count : int
        Number of subjects (each with one record) the documentation lists.
    age_years : (float, float) or None
        The band the age in a file name must lie in (inclusive); None: the names of this
        group carry no age, and a name with one is refused.
    mean_stride_s : (float, float)
        Band a record's mean kept stride interval must lie in (s).
    max_cv : float
        Largest plausible coefficient of variation of the kept strides.
    duration_s : (float, float)
        Band a record's duration (first to last heel strike) must lie in (s).
    """

    label: str
    count: int
    age_years: tuple[float, float] | None
    mean_stride_s: tuple[float, float]
    max_cv: float
    duration_s: tuple[float, float]


# anchored at the start of the name: "1_1s.txt" must not map to subject 1 by its tail
_PACE_PATTERN = (r"^(?P<subject>\d+)[-_.]?(?P<metronome>metronome|met|m)?[-_.]?"
                 r"(?P<pace>slow|normal|norm|usual|fast|s|n|u|f)(?:\.(?:txt|csv|tsv|dat|hea))?$")

# Files PhysioNet puts beside the records that are not records: the index, licence and
# WFDB bookkeeping, descriptions, archives of the same files, and the WFDB copies of the
# records (headers, stride annotations, force signals). A group preset reads only its
# record files; any other file of the record suffix stops the mapping.
_NOT_RECORDS = (r"(?i)^(SHA256SUMS\.txt|LICENSE\.txt|RECORDS|ANNOTATORS|DBS|README.*|"
                r"index\.html?|subject-description\.txt|.*\.(hea|str|let|rit|dat|tar|gz|"
                r"zip|tgz|pdf|html?|xls|xlsx))$")

# Stride bands: a healthy adult's mean stride is about 1.0-1.2 s at a self-chosen pace;
# the bands are wide (a patient walks slower and more variably) but exclude what a
# wrongly mapped file gives (a column of times, swing intervals, double counts).
_HEALTHY_STRIDE, _PATIENT_STRIDE = (0.8, 1.6), (0.7, 2.5)
_HEALTHY_CV, _PATIENT_CV = 0.15, 0.3

#: gaitdb (Gait in Aging and Disease, Hausdorff, Purdon & Peng, PhysioNet 1.0.0):
#: 5 healthy young adults, 5 healthy old adults, 5 older adults with Parkinson's disease,
#: ``y<k>-<age>-si.txt``, ``o<k>-<age>-si.txt``, ``pd<k>-si.txt``, two columns (time,
#: stride interval). PhysioNet gives the ages as 23-29 (young), 71-77 (old) and 60-77
#: (PD, not in the names); the file y4-21-si.txt names age 21, so the accepted bands are
#: wider than the stated ranges but do not overlap: a young/old swap still shows.
#: Healthy subjects walked 15 minutes, the PD subjects 6 minutes.
_GAITDB_GROUPS = {
    "y": GroupSpec(GROUP_LABELS["young"], 5, (18.0, 39.0), _HEALTHY_STRIDE, _HEALTHY_CV,
                   (600.0, 1200.0)),
    "o": GroupSpec(GROUP_LABELS["old"], 5, (60.0, 89.0), _HEALTHY_STRIDE, _HEALTHY_CV,
                   (600.0, 1200.0)),
    "pd": GroupSpec(GROUP_LABELS["parkinson"], 5, None, _PATIENT_STRIDE, _PATIENT_CV,
                    (240.0, 600.0)),
}
#: gaitndd (Gait Dynamics in Neuro-Degenerative Disease, Hausdorff et al., PhysioNet
#: 1.0.0): 16 controls, 15 Parkinson's, 20 Huntington's and 13 ALS subjects, one walk
#: of about 5 minutes each (the WFDB force records are 90000 samples at 300 Hz);
#: ``<group><k>.ts``, 13 columns (:data:`~gaitfractal.data.formats.NDD_COLUMNS`).
_GAITNDD_GROUPS = {
    "control": GroupSpec(GROUP_LABELS["control"], 16, None, _HEALTHY_STRIDE, _HEALTHY_CV,
                         (60.0, 330.0)),
    "park": GroupSpec(GROUP_LABELS["parkinson"], 15, None, _PATIENT_STRIDE, _PATIENT_CV,
                      (60.0, 330.0)),
    "hunt": GroupSpec(GROUP_LABELS["huntington"], 20, None, _PATIENT_STRIDE, _PATIENT_CV,
                      (60.0, 330.0)),
    "als": GroupSpec(GROUP_LABELS["als"], 13, None, _PATIENT_STRIDE, _PATIENT_CV,
                     (60.0, 330.0)),
}

#: Database name -> preset: ``record_pattern``, ``design``, ``expected_records``;
#: ``synthetic`` (generated by the pipeline itself, read from its local mirror, with its
#: true parameters in the file named by ``truth``); ``covariate`` (a record attribute
#: the exponents are regressed on, from the pattern's named group); ``bands`` (the
#: covariate whose bands are the conditions by default: the children's age; gaitdb's
#: ages are in its young and old names only, so its groups stay whole); ``recorder_hz`` (the
#: sampling rate of the recorder that timed the heel strikes: PhysioNet's footswitch and
#: force-sensor recordings are sampled at 300 Hz, their intervals multiples of 1/300 s;
#: the synthetic mirror's generator rounds its heel strikes to the same grid); ``group``
#: (the one group of a pace or single design). Group designs have instead ``groups``
#: (the pattern's ``group`` code -> :class:`GroupSpec`), ``record_suffix`` (the files
#: read: every other file with that suffix must match the pattern, and WFDB files beside
#: a record are not read in its place), ``not_records`` (a regex of the names that are
#: not records, e.g. descriptions and WFDB copies), ``format`` (the sheet's format
#: column) and ``read_format`` (the format :func:`~gaitfractal.data.formats.read_record`
#: must report for each record).
DATABASES: dict[str, dict[str, object]] = {
    "umwdb": {"record_pattern": _PACE_PATTERN, "design": "pace", "expected_records": 60,
              "synthetic": False, "recorder_hz": 300.0, "group": "young men"},
    "synthetic": {"record_pattern": _PACE_PATTERN, "design": "pace", "expected_records": 60,
                  "synthetic": True, "truth": "truth.tsv", "recorder_hz": 300.0,
                  "group": "synthetic"},
    "gait-maturation-db": {"record_pattern": r"^(?P<subject>\d+)-(?P<age_months>\d+)\.txt$",
                           "design": "single", "expected_records": 50, "synthetic": False,
                           "covariate": "age_years", "bands": "age_years",
                           "recorder_hz": 300.0, "group": "children"},
    # gaitdb documents its recorder: force-sensitive resistors sampled at 300 Hz
    "gaitdb": {"record_pattern": r"^(?P<subject>(?P<group>y|o|pd)\d+)(?:-(?P<age_years>\d+))?"
                                 r"-si\.txt$",
               "design": "groups", "expected_records": 15, "synthetic": False,
               "covariate": "age_years", "recorder_hz": 300.0, "groups": _GAITDB_GROUPS,
               "record_suffix": ".txt", "not_records": _NOT_RECORDS, "format": "text",
               "read_format": "text-2col"},
    # gaitndd's description names force-sensitive resistors but, in the copies read for
    # this preset, no sampling rate in words; 300 Hz is the rate its WFDB headers declare
    # (90000 samples for a 5-minute walk), as public loaders of the database assert. Not
    # checked against the real headers here (docs/method.md §1).
    "gaitndd": {"record_pattern": r"^(?P<subject>(?P<group>control|park|hunt|als)\d+)\.ts$",
                "design": "groups", "expected_records": 64, "synthetic": False,
                "recorder_hz": 300.0, "groups": _GAITNDD_GROUPS, "record_suffix": ".ts",
                "not_records": _NOT_RECORDS, "format": "ndd", "read_format": "ndd"},
}


# LOCAL (vocabulary) names a hand-written sample sheet (config keys samples and data_dir): its
# files are read where they are, nothing is downloaded, the design comes from the sheet.
# no pattern, no expected count; a recorder rate of 0 (no quantisation of simulated series)
# unless recorder_hz is configured
_LOCAL_PRESET: dict[str, object] = {"record_pattern": "", "design": "", "expected_records": 0,
                                    "synthetic": False, "recorder_hz": 0.0, "group": ""}


def preset(database: str) -> dict[str, object]:
    """The preset of a built-in database (or of ``local``); ValueError naming the known ones
    otherwise."""
    if database == LOCAL:
        return _LOCAL_PRESET
    if database not in DATABASES:
        raise ValueError(f"unknown database {database!r}; choose one of "
                         f"{sorted(DATABASES) + [LOCAL]}")
    return DATABASES[database]


def group_spec(database: str, code: str) -> GroupSpec:
    """The documented facts of one group of a group preset, by its file-name code.

    Examples
    --------
    >>> group_spec("gaitndd", "hunt").label, group_spec("gaitndd", "hunt").count
    ('HD', 20)
    >>> group_spec("gaitdb", "x")
    Traceback (most recent call last):
    ...
    KeyError: "gaitdb has no group code 'x'; its codes: y, o, pd"
    """
    groups = preset(database).get("groups")
    if not groups:
        raise KeyError(f"{database} is not a group preset (design "
                       f"{preset(database)['design']!r})")
    try:
        return groups[code.lower()]
    except KeyError:
        raise KeyError(f"{database} has no group code {code!r}; its codes: "
                       f"{', '.join(groups)}") from None


def design_of(database: str, *, configured: str = "", sheet_kind: str = "") -> str:
    """The design of a database: ``sheet_kind``, the design of a configured sample sheet,
    for the ``configured`` database, else its preset's ("" for ``local`` without a sheet).

    Examples
    --------
    >>> design_of("gaitdb"), design_of("umwdb", configured="umwdb", sheet_kind="groups")
    ('groups', 'groups')
    """
    if sheet_kind and database == configured:
        return sheet_kind
    return str(preset(database)["design"])


def databases_with_design(designs: str | Collection[str], *, configured: str = "",
                          sheet_kind: str = "") -> list[str]:
    """The databases (presets in their order, then ``local``) whose design
    (:func:`design_of`) is ``designs`` or one of them.

    Examples
    --------
    >>> databases_with_design("pace")
    ['umwdb', 'synthetic']
    >>> databases_with_design(("groups", "single"), configured="local", sheet_kind="single")
    ['gait-maturation-db', 'gaitdb', 'gaitndd', 'local']
    """
    wanted = (designs,) if isinstance(designs, str) else tuple(designs)
    return [d for d in (*DATABASES, LOCAL)
            if design_of(d, configured=configured, sheet_kind=sheet_kind) in wanted]


def cleaning_for(database: str, cleaning: CleaningSettings) -> CleaningSettings:
    """The cleaning settings of a database: ``recorder_hz`` 0 takes the preset's rate.

    Examples
    --------
    >>> cleaning_for("umwdb", CleaningSettings()).recorder_hz
    300.0
    >>> cleaning_for("umwdb", CleaningSettings(recorder_hz=1000.0)).recorder_hz
    1000.0
    """
    if cleaning.recorder_hz:
        return cleaning
    return dataclasses.replace(cleaning, recorder_hz=float(preset(database)["recorder_hz"]))
