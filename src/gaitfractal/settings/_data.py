"""The settings of the data stage: the download, the records and their mapping, the sample
sheet and its bands, the comparisons of conditions, the cleaning (docs/method.md §1-2)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from gaitfractal._config import ConfigGroup, setting
from gaitfractal.vocabulary import CLEAN_METHODS, DATABASE_CHOICES, MAPPING_CHECKS

__all__ = ["CleaningSettings", "DownloadSettings", "GroupSettings", "RecordSettings",
           "SampleSettings"]


@dataclass(frozen=True)
class DownloadSettings(ConfigGroup):
    """Where and how files are fetched (docs/method.md §1)."""

    PREFIX: ClassVar[str] = "download_"
    SECTION: ClassVar[str] = "data source"

    database: str = setting(
        "umwdb", unprefixed=True, enum=DATABASE_CHOICES, required=True,
        description=("PhysioNet database to analyse (umwdb, the paper's; gait-maturation-db, "
                     "the children; gaitdb, young, old and Parkinson's subjects; gaitndd, "
                     "controls and Parkinson's, Huntington's and ALS patients); synthetic is "
                     "the offline stand-in for umwdb; local reads your own stride files "
                     "through a sample sheet (samples, data_dir)."),
        comment=("umwdb (the paper's data), gait-maturation-db, gaitdb, gaitndd, synthetic, "
                 "local (your own files: samples, data_dir)"))
    database_version: str = setting(
        "1.0.0", unprefixed=True, pattern=r"^[0-9]+\.[0-9]+\.[0-9]+$", required=True,
        description="PhysioNet version directory of the database.",
        comment="PhysioNet version directory")
    physionet_base_url: str = setting(
        "https://physionet.org/files", unprefixed=True, pattern="^https?://", required=True,
        description="Root URL under which <database>/<version>/ lives.")
    mirror: str = setting(
        "", unprefixed=True,
        description=("Local directory laid out as <mirror>/<database>/<version>/; empty to use "
                     "HTTP."),
        comment="local directory laid out as <mirror>/<database>/<version>/")
    timeout: float = setting(
        30.0, exclusive_minimum=0,
        description="Seconds allowed per connection and per read.",
        comment="seconds, per connection and per read")
    retries: int = setting(
        3, minimum=0, maximum=10,
        description="Retries per request (connection errors, HTTP 429/5xx, truncated bodies).",
        comment="retries per request (connection errors, 5xx, truncation)")
    backoff: float = setting(
        0.5, minimum=0,
        description="Backoff factor in seconds between retries (doubling).",
        comment="backoff factor, seconds (waits 0.5, 1, 2, ...)")
    deadline: float = setting(
        0.0, minimum=0,
        description=("Seconds allowed for the whole transfer of one file, however steadily a "
                     "server trickles it; 0 for 10 times download_timeout."),
        comment="seconds allowed for one file however it trickles; 0 = 10 x timeout")
    retry_after_max: float = setting(
        60.0, minimum=0,
        description=("Longest wait in seconds that a server's Retry-After header may impose "
                     "before a retry (longer requests are capped, and logged)."),
        comment="longest wait a server's Retry-After may impose, seconds")


@dataclass(frozen=True)
class RecordSettings(ConfigGroup):
    """How files map to records and are parsed (docs/method.md §1).

    ``record_pattern`` and ``expected_records`` left empty / 0 take the database preset.
    """

    PREFIX: ClassVar[str] = ""
    SECTION: ClassVar[str] = "records: mapping files to conditions, and cleaning"

    record_pattern: str = setting(
        "",
        description=("Regex with named groups subject, pace and optionally metronome, searched "
                     "in each file name; empty for the database preset."),
        comment="regex with named groups subject, pace[, metronome]; \"\" = database preset")
    expected_records: int = setting(
        0, minimum=0,
        description="Number of records the pattern must match; 0 for the database preset.",
        comment="number of records the pattern must match; 0 = database preset")
    text_header_lines: int = setting(
        0, minimum=0,
        description=("At most this many lines that are not numeric, before a text stride "
                     "file's first numeric line, are its header and skipped (a numeric line "
                     "is never skipped, so files without a header lose no stride)."),
        comment="header: up to this many non-numeric first lines skipped per text file")
    wfdb_annotation: str = setting(
        "str", pattern="^[A-Za-z0-9_]+$",
        description="Extension of WFDB stride annotation files.",
        comment="extension of WFDB stride annotation files")
    mapping_check: str = setting(
        "error", enum=MAPPING_CHECKS,
        description=("Whether a mapping that disagrees with the content stops the run or is "
                     "only reported."),
        comment="error | warn: what an inconsistent mapping does")
    mapping_length_ratio_min: float = setting(
        0.3, exclusive_minimum=0,
        description="Lowest accepted ratio of metronome to free walk length (strides).",
        comment="metronome walk / free walk length (strides), lower bound")
    mapping_length_ratio_max: float = setting(
        0.75, exclusive_minimum=0,
        description="Highest accepted ratio of metronome to free walk length (strides).",
        comment="... upper bound")
    min_strides: int = setting(
        100, minimum=1,
        description="A record with fewer raw, or kept, strides is an error.",
        comment="a record with fewer raw or kept strides is an error")
    time_tolerance: float = setting(
        0.01, exclusive_minimum=0,
        description=("Seconds by which a two-column file's heel-strike times may differ from "
                     "the running sum of its intervals before the file is refused (PhysioNet's "
                     "files agree to 1e-4 s)."),
        comment="s: two-column files' times must follow their intervals this closely")

    def check(self) -> None:
        if not self.mapping_length_ratio_min < self.mapping_length_ratio_max:
            raise ValueError("config: mapping_length_ratio_min must be below "
                             "mapping_length_ratio_max, got "
                             f"{self.mapping_length_ratio_min} and "
                             f"{self.mapping_length_ratio_max}")

    @property
    def length_ratio(self) -> tuple[float, float]:
        """(min, max) length of a metronome walk relative to the free walk."""
        return (self.mapping_length_ratio_min, self.mapping_length_ratio_max)


@dataclass(frozen=True)
class SampleSettings(ConfigGroup):
    """Which records a run analyses, and the design's covariate bands (docs/method.md §1).

    ``samples`` names a hand-written sample sheet (empty: the database preset generates
    one into ``results/<database>/samples.tsv``); ``data_dir`` is the folder its paths are
    relative to (empty: the database's download folder; required for ``database: local``).
    ``band_covariate`` (empty: the preset's, e.g. ``age_years`` for the children; ``none``:
    no bands) splits every group into bands with edges ``band_edges`` (empty: ``band_count``
    bands of about equal size).

    Examples
    --------
    >>> SampleSettings.from_config({"band_edges": "3,6,9,15"}).band_edges
    (3.0, 6.0, 9.0, 15.0)
    """

    PREFIX: ClassVar[str] = ""
    SECTION: ClassVar[str] = "the sample sheet and the design (docs/method.md §1)"

    samples: str = setting(
        "",
        description=("Sample sheet (tab-separated; record, path, subject, group[, pace, "
                     "metronome, format, covariates]; docs/method.md §1); empty for the "
                     "database preset's own, written to results/<database>/samples.tsv."),
        comment=("sample sheet (TSV: record, path, subject, group[, pace, metronome, format, "
                 "covariates]); \"\" = the preset's, written to results/<db>/samples.tsv"))
    data_dir: str = setting(
        "",
        description="Folder the sample sheet's paths are relative to; only with database=local.",
        comment="folder the sheet's paths are relative to (database=local only)")
    band_covariate: str = setting(
        "",
        description=("Numeric covariate of the sheet that splits each group into bands "
                     "(conditions); empty for the preset's (age_years for gait-maturation-db), "
                     "none for no bands."),
        comment=("covariate splitting groups into bands; \"\" = preset's (children: "
                 "age_years); none"))
    band_edges: tuple[float, ...] = setting(
        (), item=float,
        description=("Comma-separated band edges of band_covariate, e.g. \"3,6,9,14\"; empty "
                     "for band_count bands of about equal size."),
        comment="band edges, e.g. \"3,6,9,14\"; \"\" = band_count bands of about equal size")
    band_count: int = setting(
        3, minimum=1,
        description="Number of covariate bands when band_edges is empty.")

    def check(self) -> None:
        if any(b <= a for a, b in zip(self.band_edges, self.band_edges[1:], strict=False)):
            raise ValueError(f"band_edges must increase, got {','.join(map(str, self.band_edges))}")


@dataclass(frozen=True)
class GroupSettings(ConfigGroup):
    """The per-condition summaries and comparisons over subjects (docs/method.md §2)."""

    PREFIX: ClassVar[str] = "groups_"
    SECTION: ClassVar[str] = "the sample sheet and the design (docs/method.md §1)"

    n_perm: int = setting(
        9999, minimum=19,
        description=("Permutations over subjects of a comparison of two conditions: every "
                     "arrangement when there are at most this many (an exact test), else "
                     "this many random ones."),
        comment="permutations over subjects of a comparison (exact when fewer exist)")
    min_subjects: int = setting(
        3, minimum=2,
        description=("A condition with fewer subjects is described, not compared: no "
                     "interval of a difference, no p-value, no verdict."),
        comment="a condition with fewer subjects is described, not compared")
    ci: float = setting(
        0.95, exclusive_minimum=0, exclusive_maximum=1,
        description="Level of the per-condition and comparison intervals (Student's t).",
        comment="their interval level")
    seed: int = setting(
        24, minimum=0,
        description="Seed of the random permutations of the comparisons.",
        comment="their seed")
    alpha: float = setting(
        0.05, exclusive_minimum=0, exclusive_maximum=1,
        description="Level at which a difference between conditions is listed in the headline.",
        comment="level at which the headline lists a difference between conditions")


@dataclass(frozen=True)
class CleaningSettings(ConfigGroup):
    """How a stride series is observed before it is analysed (docs/method.md §1).

    Real records and simulated series pass the same steps: a simulated series is first
    quantised as the database's recorder quantises heel strikes (``recorder_hz``; 0 =
    continuous, no quantisation), then both are cleaned Hausdorff-style (warm-up and
    outlier strides dropped).
    """

    PREFIX: ClassVar[str] = "clean_"
    SECTION: ClassVar[str] = "records: mapping files to conditions, and cleaning"

    skip_seconds: float = setting(
        60.0, minimum=0,
        description="Strides ending in the first this many seconds of a walk are dropped.",
        comment="drop strides in the first seconds of a walk")
    max_sd: float = setting(
        3.0, exclusive_minimum=0,
        description="Strides farther than this many spreads from the median are dropped.",
        comment="drop strides farther than this many spreads from the median")
    method: str = setting(
        "mad", enum=CLEAN_METHODS,
        description="Spread used by the outlier rule, scaled MAD (robust) or standard deviation.",
        comment="mad (1.4826 * median absolute deviation) | sd")
    recorder_hz: float = setting(
        0.0, unprefixed=True, minimum=0,
        description=("Sampling rate (Hz) of the recorder that timed the heel strikes; "
                     "simulated series are quantised to it before they are cleaned and "
                     "analysed, as the records were (docs/method.md §1); 0 takes the database "
                     "preset (300 Hz for PhysioNet's and the synthetic databases)."),
        comment=("Hz at which the recorder timed heel strikes; model series are quantised to "
                 "it before cleaning; 0 = database preset (300)"))
