"""Settings objects, one per group of flat configuration keys (a module per stage:
``_data``, ``_estimators``, ``_model``, ``_fit``; this module gathers them).

The configuration (``config/config.yaml``) is flat so that any key can be overridden with
``--config key=value``; the code takes one frozen settings object per group instead of
loose keyword arguments. Each class knows its keys: :meth:`from_config` builds it from a
flat mapping (missing keys keep their defaults) and :meth:`subset` picks its keys out of a
configuration, which is what a Snakemake rule passes as a param, so that changing an
unrelated key reruns nothing.

These classes are the one source of every key: a field is named as its key less the
group's prefix (or as the whole key, marked ``unprefixed``) and carries its default,
description, range, vocabulary (from :mod:`gaitfractal.vocabulary`) and config section
(:func:`gaitfractal._config.setting`). ``make config`` renders the schema
(``workflow/schemas/config.schema.yaml``) and ``config/config.yaml`` from them, and
``tests/test_settings.py`` fails when the three disagree.

==============================  ========================================  ====================
class                           keys                                      used by
==============================  ========================================  ====================
:class:`DownloadSettings`       database, database_version, mirror, ...   data.physionet
:class:`RecordSettings`         record_pattern, ..., min_strides          data.mapping, data.tables
:class:`SampleSettings`         samples, data_dir, band_*                 data.samples, data.tables
:class:`GroupSettings`          groups_*                                  estimators.groups
:class:`CleaningSettings`       clean_*, recorder_hz                      data.cleaning
:class:`AnalysisSettings`       holder_*, dfa_*                           estimators
:class:`SurrogateSettings`      surrogates_*                              estimators.summary
:class:`ModelSettings`          scpg_* (model parameters)                 model
:class:`EnsembleSettings`       scpg_seed, scpg_n_seeds, scpg_strides_*   model ensembles
:class:`SyntheticSettings`      synthetic_*                               model.synthetic
:class:`FigureSettings`         figure_subject                            report.reproduction
:class:`FitSettings`            fit_*, reproduction_*                     fit, report
:class:`LyapunovSettings`       lyapunov_*                                model.lyapunov
:class:`EstimatorCheckSettings` check_fgn_*                               estimators.estimator_check
:class:`SensitivitySettings`    sensitivity_*                             report.sensitivity
:class:`MultifractalSettings`   mf_*                                      estimators.multifractal
:class:`CalibrationSettings`    calibration_*                             fit.calibration
:class:`EngineSettings`         engine_*                                  fit (the engine)
==============================  ========================================  ====================

Examples
--------
>>> AnalysisSettings.from_config({"holder_s_lo": 3, "dfa_order": 2}).s_lo
3.0
>>> FitSettings.from_config({"fit_stats": "h0,cv"}).stats
('h0', 'cv')
>>> sorted(SurrogateSettings.subset({"surrogates_n": 10, "fit_seed": 1}))
['surrogates_n']
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from gaitfractal import _config
from gaitfractal._config import ConfigGroup, cli_value
from gaitfractal.settings._data import (
    CleaningSettings,
    DownloadSettings,
    GroupSettings,
    RecordSettings,
    SampleSettings,
)
from gaitfractal.settings._estimators import (
    AnalysisSettings,
    EstimatorCheckSettings,
    MultifractalSettings,
    SensitivitySettings,
    SurrogateSettings,
)
from gaitfractal.settings._fit import (
    CalibrationSettings,
    EngineSettings,
    FigureSettings,
    FitSettings,
    parse_fit_params,
)
from gaitfractal.settings._model import (
    EnsembleSettings,
    LyapunovSettings,
    ModelSettings,
    SyntheticSettings,
)
from gaitfractal.vocabulary import FIT_PARAM_SETS

__all__ = [
    "FIT_PARAM_SETS",
    "GROUPS",
    "AnalysisSettings",
    "CalibrationSettings",
    "EngineSettings",
    "check_config",
    "cli_value",
    "CleaningSettings",
    "DownloadSettings",
    "EnsembleSettings",
    "EstimatorCheckSettings",
    "FigureSettings",
    "FitSettings",
    "GroupSettings",
    "LyapunovSettings",
    "ModelSettings",
    "MultifractalSettings",
    "RecordSettings",
    "SampleSettings",
    "SensitivitySettings",
    "SurrogateSettings",
    "SyntheticSettings",
    "parse_fit_params",
]


def check_config(config: Mapping[str, Any], schema: Mapping[str, Any]) -> list[str]:
    """One line per problem of a flat configuration: against its JSON schema, then by
    building every settings group of this module (:func:`gaitfractal._config.check_config`).

    Examples
    --------
    >>> schema = {"type": "object", "properties": {"fit_stats": {"type": "string"}}}
    >>> check_config({"fit_stats": "h0,cv"}, schema)
    []
    """
    return _config.check_config(config, schema, GROUPS)


#: Every settings group, in the order of config/config.yaml's sections.
GROUPS: tuple[type[ConfigGroup], ...] = (
    DownloadSettings, SampleSettings, GroupSettings, RecordSettings, CleaningSettings,
    FigureSettings, AnalysisSettings, SurrogateSettings, SensitivitySettings,
    EnsembleSettings, ModelSettings, LyapunovSettings, SyntheticSettings, FitSettings,
    EngineSettings, EstimatorCheckSettings, MultifractalSettings, CalibrationSettings)
