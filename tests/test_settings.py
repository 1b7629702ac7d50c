"""Settings objects: built from the flat configuration, and the keyword arguments they give."""

from __future__ import annotations

import dataclasses

import pytest

from gaitfractal import settings
from gaitfractal.settings import (
    AnalysisSettings,
    CleaningSettings,
    EnsembleSettings,
    FitSettings,
    ModelSettings,
    RecordSettings,
    SurrogateSettings,
)


# --------------------------------------------------------------------------------------
# AnalysisSettings
# --------------------------------------------------------------------------------------
def test_from_config_empty_gives_defaults():
    assert AnalysisSettings.from_config({}) == AnalysisSettings()


def test_from_config_reads_prefixed_keys_and_casts_types():
    cfg = {"holder_s_lo": "3", "holder_voices": 12.0, "holder_bin_width": "0.01",
           "holder_fit_min": 4, "dfa_order": 2.0, "dfa_windows": "20",
           "dfa_max_window_fraction": 0.25}
    s = AnalysisSettings.from_config(cfg)
    assert (s.s_lo, s.voices, s.bin_width, s.fit_min) == (3.0, 12, 0.01, 4.0)
    assert (s.dfa_order, s.dfa_windows, s.dfa_max_window_fraction) == (2, 20, 0.25)
    for name in ("s_lo", "bin_width", "fit_min", "dfa_max_window_fraction"):
        assert type(getattr(s, name)) is float, name
    for name in ("voices", "dfa_order", "dfa_windows"):
        assert type(getattr(s, name)) is int, name
    # untouched fields keep their defaults
    assert (s.coi, s.slope_bound, s.s_max_fraction, s.dfa_min_window) == (3.0, 2.0, 1 / 16, 10)


def test_from_config_ignores_unprefixed_and_foreign_keys():
    cfg = {"s_lo": 9, "voices": 3, "holder_dfa_order": 5, "dfa_s_lo": 7, "coi": 1.0,
           "mirror": "/somewhere", "holder_unknown": 1}
    assert AnalysisSettings.from_config(cfg) == AnalysisSettings()


def test_holder_kwargs_default_scale_range():
    kw = AnalysisSettings().holder_kwargs(3200)
    assert kw == {"s_lo": 2.0, "voices": 8, "s_max": 200.0, "fit_range": None,
                  "slope_bound": 2.0, "coi": 3.0}


def test_holder_kwargs_s_max_is_floored_at_twice_s_lo():
    # 40 / 16 = 2.5 < 2 * 2 = 4
    assert AnalysisSettings().holder_kwargs(40)["s_max"] == 4.0
    assert AnalysisSettings(s_lo=3.0).holder_kwargs(80)["s_max"] == 6.0
    # exactly at the floor and just above it
    assert AnalysisSettings().holder_kwargs(64)["s_max"] == 4.0
    assert AnalysisSettings().holder_kwargs(80)["s_max"] == 5.0


@pytest.mark.parametrize("settings, expected", [
    (AnalysisSettings(fit_min=4.0), (4.0, 200.0)),
    (AnalysisSettings(fit_max_fraction=1 / 32), (2.0, 100.0)),
    (AnalysisSettings(fit_min=8.0, fit_max_fraction=1 / 64), (8.0, 50.0)),
    (AnalysisSettings(fit_min=2.0), None),  # = s_lo: the default range, nothing set
])
def test_holder_kwargs_fit_range_only_when_set(settings, expected):
    assert settings.holder_kwargs(3200)["fit_range"] == expected


def test_dfa_kwargs():
    assert AnalysisSettings().dfa_kwargs(3000) == {"order": 1, "n_windows": 16,
                                                   "min_window": 10, "max_window": 375}
    # int() truncates: 1001 / 8 = 125.125
    assert AnalysisSettings().dfa_kwargs(1001)["max_window"] == 125
    s = AnalysisSettings(dfa_order=2, dfa_windows=12, dfa_min_window=16,
                         dfa_max_window_fraction=0.25)
    assert s.dfa_kwargs(1000) == {"order": 2, "n_windows": 12, "min_window": 16,
                                  "max_window": 250}


def test_every_config_key_belongs_to_one_settings_group():
    """config.yaml and the settings classes agree: no key is read by two groups, and every
    key is read by some group."""
    import yaml

    from gaitfractal import settings as mod

    from conftest import REPO

    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    groups = [g for g in (getattr(mod, name) for name in mod.__all__) if isinstance(g, type)]
    owners: dict[str, list[str]] = {}
    for group in groups:
        keys = (group.subset(config, shared=True) if group is FitSettings
                else group.subset(config))
        # keys that schedule jobs but change no result are read by their group, unhashed
        keys = [*keys, *(k for k in getattr(group, "SCHEDULING_KEYS", ()) if k in config)]
        for key in keys:
            owners.setdefault(key, []).append(group.__name__)
    for key, names in owners.items():
        assert len(names) == 1, (key, names)
    unowned = set(config) - set(owners)
    assert not unowned, unowned


def test_every_field_is_named_as_its_config_key():
    """A field's key is the group's prefix plus its name, or (marked ``unprefixed``) its
    name alone; no other mapping exists."""
    from dataclasses import fields

    from gaitfractal import settings as mod

    for group in mod.GROUPS:
        assert not hasattr(group, "KEYS"), group
        for f in fields(group):
            key = group.config_key(f.name)
            marked = f.metadata.get("unprefixed", False)
            assert key == (f.name if marked else group.PREFIX + f.name), (group, f.name)
            if marked:
                assert group.PREFIX and not f.name.startswith(group.PREFIX), (group, f.name)


def test_list_keys_parse_from_comma_strings():
    fit = FitSettings.from_config({"fit_stats": "h0,sigma", "fit_paper_gammas": "0.01,0.02",
                                   "fit_subjects": "false"})
    assert fit.stats == ("h0", "sigma") and fit.paper_gammas == (0.01, 0.02)
    assert fit.subjects is False
    assert SurrogateSettings.from_config({"surrogates_kinds": "fgn"}).kinds == ("fgn",)


def test_fit_subset_leaves_out_the_shared_fit_unless_asked():
    config = {"fit_seed": 1, "fit_shared": True, "fit_shared_B_max": 50, "scpg_gamma": 0.1}
    assert FitSettings.subset(config) == {"fit_seed": 1}
    assert FitSettings.subset(config, shared=True) == {"fit_seed": 1, "fit_shared": True,
                                                      "fit_shared_B_max": 50}


def test_groups_read_their_renamed_keys():
    r = RecordSettings.from_config({"record_pattern": "x", "mapping_length_ratio_min": 0.2,
                                    "text_header_lines": 1})
    assert (r.record_pattern, r.mapping_length_ratio_min, r.text_header_lines) == ("x", 0.2, 1)
    assert r.length_ratio == (0.2, 0.75)
    assert CleaningSettings.from_config({"clean_max_sd": 4}).max_sd == 4.0
    m = ModelSettings.from_config({"scpg_gamma": 0.03, "scpg_standardize": "false"})
    assert m.overrides()["gamma"] == 0.03 and m.standardize is False
    e = EnsembleSettings.from_config({"scpg_strides_fast": 1000})
    assert e.lengths("fast") == {"free": 1000, "metronome": 500}


@pytest.mark.parametrize("group", [AnalysisSettings, FitSettings, ModelSettings])
def test_subset_round_trips(group):
    default = group()
    config = {group.config_key(k): v for k, v in default.as_dict().items()}
    assert group.from_config(group.subset(config)) == default


def test_check_config_on_the_shipped_config_and_its_schema():
    import yaml

    from gaitfractal.settings import check_config

    from conftest import REPO

    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    schema = yaml.safe_load((REPO / "workflow" / "schemas" / "config.schema.yaml").read_text())
    assert check_config(config, schema) == []
    bad = {**config, "surogates_n": 5, "fit_ci": 2, "fit_stats": "h0,cv", "database": "x"}
    problems = check_config(bad, schema)
    assert problems[0].startswith("unknown config key 'surogates_n' (did you mean "
                                  "surrogates_n")
    assert any(p.startswith("config key database='x': must be one of") for p in problems)
    assert any(p.startswith("config key fit_ci=2:") for p in problems)
    assert len(problems) == 3  # one line each; fit_stats is fine


# --------------------------------------------------------------------------------------
# One source: config.yaml, the schema and the dataclasses agree on every key
# --------------------------------------------------------------------------------------
def _shipped():
    import yaml

    from conftest import REPO

    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text(encoding="utf-8"))
    schema = yaml.safe_load((REPO / "workflow" / "schemas" / "config.schema.yaml")
                            .read_text(encoding="utf-8"))
    return config, schema


def test_committed_schema_and_config_are_what_make_config_renders():
    from gaitfractal._config_files import rendered

    from conftest import REPO

    for path, text in rendered().items():
        assert (REPO / path).read_text(encoding="utf-8") == text, (
            f"{path} is not what `make config` renders from src/gaitfractal/settings/")


def _disagreements(config, schema) -> list[str]:
    """Every disagreement among config.yaml, the schema and the dataclasses: the same keys
    everywhere, and for each key the same default (in value and YAML type), range, enum,
    pattern and description."""
    from dataclasses import fields

    import jsonschema

    from gaitfractal._config import coerce, yaml_default
    from gaitfractal.settings import GROUPS

    props = schema["properties"]
    rows = {g.config_key(f.name): (g, f) for g in GROUPS for f in fields(g)}
    out = []
    if len(rows) != sum(len(fields(g)) for g in GROUPS):
        out.append("a key is read by two fields")
    if not set(config) == set(props) == set(rows):
        out.append(f"keys differ: {sorted(set(config) ^ set(props))} "
                   f"{sorted(set(props) ^ set(rows))}")
    bounds = {"minimum": "minimum", "maximum": "maximum",
              "exclusive_minimum": "exclusiveMinimum", "exclusive_maximum": "exclusiveMaximum"}
    for key, (_, f) in rows.items():
        if key not in config or key not in props:
            continue
        prop, value, item = props[key], config[key], f.metadata.get("item")
        md = f.metadata
        checks = {
            "config = schema default": (type(value) is type(prop.get("default"))
                                        and value == prop.get("default")),
            "config = dataclass default": (value == yaml_default(f)
                                           and coerce(f.default, value, item) == f.default),
            "range": all(prop.get(w) == md.get(n) for n, w in bounds.items()),
            "enum": prop.get("enum") == (list(md["enum"]) if "enum" in md else None),
            "pattern": prop.get("pattern") == md.get("pattern"),
            "description": prop.get("description") == md["description"],
            "required": (key in schema.get("required", [])) == bool(md.get("required")),
        }
        out += [f"{key}: {what}" for what, ok in checks.items() if not ok]
    out += [f"config.yaml against the schema: {e.message}"
            for e in jsonschema.Draft202012Validator(schema).iter_errors(config)]
    return out


def test_every_key_agrees_among_config_schema_and_dataclasses():
    """Read back from the YAML files, not from the renderer."""
    from gaitfractal.settings import GROUPS

    config, schema = _shipped()
    assert _disagreements(config, schema) == []
    for group in GROUPS:
        assert group.from_config(config) == group(), group


def test_the_default_of_the_calibrated_interval_inflation_is_the_calibrated_one():
    from gaitfractal.settings import FitSettings

    config, schema = _shipped()
    assert FitSettings().ci_inflation == config["fit_ci_inflation"] == 1.24
    assert schema["properties"]["fit_ci_inflation"]["default"] == 1.24


@pytest.mark.parametrize("change", ["config value", "config type", "schema default",
                                    "schema range", "schema enum", "missing key"])
def test_the_agreement_check_fails_on_any_disagreement(change):
    import copy

    config, schema = _shipped()
    config, schema = dict(config), copy.deepcopy(schema)
    props = schema["properties"]
    if change == "config value":
        config["fit_ci_inflation"] = 1.0
    elif change == "config type":
        config["holder_s_lo"] = 2.0
    elif change == "schema default":
        props["fit_seed"]["default"] = 8
    elif change == "schema range":
        props["fit_seed"]["minimum"] = 1
    elif change == "schema enum":
        props["scpg_boundary"]["enum"] = ["reflect"]
    else:
        del config["mf_seed"]
    assert _disagreements(config, schema)


def test_the_core_imports_no_stage():
    """settings, and the rest of the core, load no stage: the model's defaults come from
    the settings, not the other way round."""
    import subprocess
    import sys

    core = ("settings", "_config", "_config_files", "vocabulary", "conditions", "paper",
            "rng", "_validation")
    code = ("import sys\n"
            + "".join(f"import gaitfractal.{m}\n" for m in core)
            + "import gaitfractal.data\n"
            "stages = ('estimators', 'model', 'fit', 'figures', 'report')\n"
            "print(sorted(m for m in sys.modules if m.split('.')[1:2] and "
            "m.split('.')[0] == 'gaitfractal' and m.split('.')[1] in stages))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "[]", out


def test_the_model_takes_its_defaults_from_the_settings():
    from gaitfractal.model.scpg import SCPGParams

    params = SCPGParams()
    for name, value in ModelSettings().overrides().items():
        assert getattr(params, name) == value, name


def test_the_length_ratio_bounds_must_be_ordered():
    from gaitfractal.settings import check_config

    config, schema = _shipped()
    bad = {**config, "mapping_length_ratio_min": 0.8}
    assert check_config(bad, schema) == [
        "config: mapping_length_ratio_min must be below mapping_length_ratio_max, got 0.8 "
        "and 0.75"]


@pytest.mark.parametrize(("config", "message"), [
    ({"clean_max_sd": 0}, "clean_max_sd=0.0: must be > 0"),
    ({"band_count": 0}, "band_count=0: must be >= 1"),
    ({"calibration_band_max": 1.5}, "calibration_band_max=1.5: must be <= 1"),
    ({"clean_method": "median"}, "clean_method='median': must be one of 'mad', 'sd'"),
    ({"check_fgn_H": "0.5,1.2"}, "check_fgn_H=.0.5,1.2.: must match"),
])
def test_groups_check_the_ranges_they_declare(config, message):
    """The range and vocabulary of a field (the schema's) are checked when a group is
    built from a configuration, so a library user gets the workflow's checks."""
    groups = [g for g in settings.GROUPS if set(config) <= set(g.subset(
        {g.config_key(f.name): None for f in dataclasses.fields(g)}))]
    assert groups, config
    with pytest.raises(ValueError, match=message):
        groups[0].from_config(config)


def test_the_shared_fits_burn_in_must_be_shorter_than_its_chain():
    with pytest.raises(ValueError, match="need fit_shared_burn < fit_shared_steps, got 7000"):
        settings.FitSettings.from_config({"fit_shared_burn": 7000})
