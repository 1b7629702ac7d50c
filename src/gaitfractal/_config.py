"""Flat configuration keys to typed, frozen settings fields.

A settings group (:class:`gaitfractal.settings.AnalysisSettings`, ...) is a frozen
dataclass deriving from :class:`ConfigGroup`: each field maps to one flat config key (the
group's prefix plus the field's name, or the field's name alone for a field marked
``unprefixed`` in its metadata (:func:`setting`)), and a value from
YAML or from ``--config key=value`` is converted to the type of the field's default
(:func:`coerce`). :func:`check_config` lists a configuration's problems against its JSON
schema and its groups. The groups themselves are in :mod:`gaitfractal.settings`; the
schema and config.yaml are rendered from them (:func:`config_schema`, :func:`render_schema`,
:func:`render_config`; ``make config`` runs :mod:`gaitfractal._config_files`).
"""

from __future__ import annotations

import dataclasses
import difflib
import json
import re
import textwrap
from collections.abc import Mapping, Sequence
from dataclasses import Field, asdict, fields
from typing import Any, ClassVar

import jsonschema
import yaml

__all__ = ["ConfigGroup", "check_config", "cli_value", "coerce", "config_fields", "config_schema",
           "key_schema", "render_config", "render_schema", "setting", "show_default",
           "yaml_default"]


def setting(default: Any, *, description: str, comment: str = "", section: str = "",
            unprefixed: bool = False, item: type | None = None,
            minimum: float | None = None, maximum: float | None = None,
            exclusive_minimum: float | None = None, exclusive_maximum: float | None = None,
            enum: Sequence[str] | None = None, pattern: str | None = None,
            literal: str | None = None, required: bool = False) -> Any:
    """A settings field: its default and all the configuration says of it.

    The schema (``workflow/schemas/config.schema.yaml``) and ``config/config.yaml`` are
    rendered from these (:func:`config_schema`, :func:`render_config`).

    Parameters
    ----------
    default
        The default value (its type is the field's: :func:`coerce`).
    description : str
        What the key means (the schema's description).
    comment : str
        The key's comment in config.yaml (empty: the description).
    section : str
        The config.yaml section the key sits in (empty: the group's ``SECTION``).
    unprefixed : bool
        The field's config key is its name alone, not the group's prefix plus its name
        (``recorder_hz`` among the ``clean_*`` keys).
    item : type
        The type of a list's items.
    minimum, maximum, exclusive_minimum, exclusive_maximum : float
        The allowed range (inclusive or exclusive bounds).
    enum : sequence of str
        The allowed values (a vocabulary of :mod:`gaitfractal.vocabulary`).
    pattern : str
        A regex the value (a string) must match.
    literal : str
        The default as config.yaml spells it, where that is not the canonical rendering
        of :func:`yaml_default` (``1.0`` for a float that would read ``1``).
    required : bool
        The schema requires the key.

    Examples
    --------
    >>> f = setting(3, description="A count.", minimum=1, unprefixed=True)
    >>> f.metadata["unprefixed"], f.metadata["minimum"]
    (True, 1)
    """
    metadata: dict[str, Any] = {"description": description}
    for name, value in (("comment", comment), ("section", section), ("item", item),
                        ("minimum", minimum), ("maximum", maximum),
                        ("exclusive_minimum", exclusive_minimum),
                        ("exclusive_maximum", exclusive_maximum),
                        ("enum", None if enum is None else tuple(enum)), ("pattern", pattern),
                        ("literal", literal)):
        if value is not None and value != "":
            metadata[name] = value
    if unprefixed:
        metadata["unprefixed"] = True
    if required:
        metadata["required"] = True
    return dataclasses.field(default=default, metadata=metadata)


def coerce(default: Any, value: Any, item: type | None) -> Any:
    """Convert a config value to the type of the field's default (``item``: the type of
    a list's items).

    Examples
    --------
    An empty string is an empty list.

    >>> coerce(0.5, "3", None), coerce(False, "True", None), coerce((), "1, 2", int)
    (3.0, True, (1, 2))
    >>> coerce((), "", str)
    ()
    """
    if isinstance(default, bool):
        if isinstance(value, str):
            return value.strip().lower() == "true"
        return bool(value)
    if isinstance(default, tuple):
        if isinstance(value, str):
            parts = value.split(",") if value.strip() else []
        else:  # a list, or one number (``--config key=3000`` arrives as an int)
            parts = list(value) if isinstance(value, list | tuple) else [value]
        return tuple((item or str)(p.strip() if isinstance(p, str) else p) for p in parts)
    if default is None:
        return value
    return type(default)(value)


def cli_value(value: Any) -> Any:
    """A value as the command line gives it (``--config key=value``, a sensitivity
    variant's ``key=value``), read as YAML would: text reading true or false (in any case)
    is a boolean, text that is an int or a float is that number, anything else is kept.

    Examples
    --------
    >>> cli_value("true"), cli_value("False"), cli_value("3"), cli_value("1.5"), cli_value("sd")
    (True, False, 3, 1.5, 'sd')
    """
    if not isinstance(value, str):
        return value
    if value.lower() in ("true", "false"):
        return value.lower() == "true"
    for kind in (int, float):
        try:
            return kind(value)
        except ValueError:
            pass
    return value


def show_default(default: Any) -> str:
    """A default as a user would type it on the command line."""
    return ",".join(map(str, default)) if isinstance(default, tuple) else repr(default)


def field_problem(key: str, value: Any, metadata: Mapping[str, Any]) -> str | None:
    """What is wrong with ``value`` for config key ``key`` by the range, enum and pattern
    of its field (:func:`setting`; each item of a list), or None.

    Examples
    --------
    >>> field_problem("clean_max_sd", 0.0, {"exclusive_minimum": 0})
    'config key clean_max_sd=0.0: must be > 0'
    >>> field_problem("clean_method", "sd", {"enum": ("mad", "sd")}) is None
    True
    """
    items = value if isinstance(value, tuple) else (value,)
    bounds = (("minimum", ">=", lambda v, b: v >= b), ("maximum", "<=", lambda v, b: v <= b),
              ("exclusive_minimum", ">", lambda v, b: v > b),
              ("exclusive_maximum", "<", lambda v, b: v < b))
    for item in items:
        for name, op, ok in bounds:
            bound = metadata.get(name)
            if bound is not None and isinstance(item, int | float) and not ok(item, bound):
                return f"config key {key}={value!r}: must be {op} {bound}"
        enum = metadata.get("enum")
        if enum is not None and item not in enum:
            return (f"config key {key}={value!r}: must be one of "
                    + ", ".join(map(repr, enum)))
    # a pattern is the schema's, on the text a user types (a list: comma-separated)
    pattern = metadata.get("pattern")
    text = show_default(value) if isinstance(value, tuple) else value
    if pattern and isinstance(text, str) and not re.search(pattern, text):
        return f"config key {key}={text!r}: must match {pattern!r}"
    return None


class ConfigGroup:
    """Mixin: a frozen dataclass whose fields map to flat config keys.

    Building a group checks every field against the range, enum and pattern it declares
    (:func:`field_problem`), then calls :meth:`check` for rules that tie fields together.
    """

    def __post_init__(self) -> None:
        for f in fields(self):  # type: ignore[arg-type]
            problem = field_problem(self.config_key(f.name), getattr(self, f.name), f.metadata)
            if problem:
                raise ValueError(problem)
        self.check()

    def check(self) -> None:
        """Rules that involve more than one field (none by default); raise ValueError."""

    #: Prefix of the config keys (``holder_`` for field ``s_lo`` -> ``holder_s_lo``); a
    #: field marked ``unprefixed`` (:func:`setting`) has its name as its key.
    PREFIX: ClassVar[str] = ""
    #: The config.yaml section of the group's keys (a field's ``section`` overrides it).
    SECTION: ClassVar[str] = ""

    @classmethod
    def config_key(cls, name: str) -> str:
        """The flat config key of field ``name``: the prefix plus the name, or the name
        alone for an ``unprefixed`` field."""
        f = {f.name: f for f in fields(cls)}[name]  # type: ignore[arg-type]
        return name if f.metadata.get("unprefixed") else cls.PREFIX + name

    @classmethod
    def from_config(cls, config: Mapping[str, Any]):
        """Build from flat keys; a key that is absent keeps the field's default."""
        values = {}
        for f in fields(cls):  # type: ignore[arg-type]
            key = cls.config_key(f.name)
            if key in config:
                default = f.default if f.default is not dataclasses.MISSING else f.default_factory()
                try:
                    values[f.name] = coerce(default, config[key], f.metadata.get("item"))
                except (TypeError, ValueError):
                    item = f.metadata.get("item")
                    kind = (f"a comma-separated list of {(item or str).__name__} values"
                            if isinstance(default, tuple) else type(default).__name__)
                    raise ValueError(f"config key {key}={config[key]!r} is not {kind} "
                                     f"(default: {show_default(default)})") from None
        return cls(**values)

    @classmethod
    def subset(cls, config: Mapping[str, Any]) -> dict[str, Any]:
        """The group's keys of ``config`` (what a rule passes as its param)."""
        keys = [cls.config_key(f.name) for f in fields(cls)]  # type: ignore[arg-type]
        return {k: config[k] for k in keys if k in config}

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)  # type: ignore[call-overload]


# --- the schema and config.yaml, rendered from the groups ------------------------------
#: Where the rendered files live, relative to the repository (``make config`` writes them).
SCHEMA_PATH = "workflow/schemas/config.schema.yaml"
CONFIG_PATH = "config/config.yaml"
_JSON_TYPES = {bool: "boolean", int: "integer", float: "number", str: "string"}


def config_fields(groups: Sequence[type[ConfigGroup]]
                  ) -> list[tuple[str, str, type[ConfigGroup], Field]]:
    """(section, key, group, field) of every key, in the rendered files' order: sections
    in the order they first appear among the groups' fields, keys in field order within
    a section."""
    rows = [(f.metadata.get("section") or g.SECTION, g.config_key(f.name), g, f)
            for g in groups for f in fields(g)]  # type: ignore[arg-type]
    order = list(dict.fromkeys(r[0] for r in rows))
    return sorted(rows, key=lambda r: order.index(r[0]))


def yaml_default(f: Field) -> Any:
    """A field's default as config.yaml and the schema hold it: a list as its
    comma-separated string, a float of integral value as an int (``30`` for 30.0) unless
    the field's ``literal`` spells it otherwise.

    Examples
    --------
    >>> yaml_default(setting((0.25, 1.0), description="", item=float))
    '0.25,1'
    >>> yaml_default(setting(30.0, description="")), yaml_default(setting(0.5, description=""))
    (30, 0.5)
    """
    if "literal" in f.metadata:
        return yaml.safe_load(f.metadata["literal"])
    d = f.default
    if isinstance(d, tuple):
        return ",".join(_number(x) if isinstance(x, float) else str(x) for x in d)
    if isinstance(d, float) and d.is_integer():
        return int(d)
    return d


def _number(x: float) -> str:
    return str(int(x)) if x.is_integer() else repr(x)


def key_schema(f: Field) -> dict[str, Any]:
    """The JSON schema of one field's key."""
    md, d = f.metadata, f.default
    if isinstance(d, tuple):
        item = md.get("item", str)
        kind: Any = "string" if item is str else ["string", _JSON_TYPES[item]]
    else:
        kind = _JSON_TYPES[type(d)]
    out: dict[str, Any] = {"type": kind}
    for name, word in (("enum", "enum"), ("pattern", "pattern"), ("minimum", "minimum"),
                       ("maximum", "maximum"), ("exclusive_minimum", "exclusiveMinimum"),
                       ("exclusive_maximum", "exclusiveMaximum")):
        if name in md:
            out[word] = list(md[name]) if name == "enum" else md[name]
    out["default"] = yaml_default(f)
    out["description"] = md["description"]
    return out


def config_schema(groups: Sequence[type[ConfigGroup]]) -> dict[str, Any]:
    """The JSON schema of the flat configuration (``workflow/schemas/config.schema.yaml``)."""
    rows = config_fields(groups)
    return {"$schema": "https://json-schema.org/draft/2020-12/schema",
            "description": "gaitfractal configuration (config/config.yaml); every key is flat.",
            "type": "object", "additionalProperties": False,
            "properties": {key: key_schema(f) for _, key, _, f in rows},
            "required": [key for _, key, _, f in rows if f.metadata.get("required")]}


def render_schema(groups: Sequence[type[ConfigGroup]]) -> str:
    """The text of ``workflow/schemas/config.schema.yaml``."""
    head = ("# Generated by `make config` from the settings dataclasses "
            "(src/gaitfractal/settings/):\n# edit those, not this file.\n")
    return head + yaml.safe_dump(config_schema(groups), sort_keys=False, allow_unicode=True,
                                 width=92)


def _scalar(value: Any) -> str:
    """One YAML scalar, as config.yaml spells it."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float):
        return str(value)
    plain = yaml.safe_dump(value, allow_unicode=True, width=10_000).removesuffix("\n...\n")
    plain = plain.strip()
    return plain if yaml.safe_load(plain) == value and not plain.startswith(("'", '"')) else (
        json.dumps(value, ensure_ascii=False))


def render_config(groups: Sequence[type[ConfigGroup]], header: str = "") -> str:
    """The text of ``config/config.yaml``: ``header``, then every key with its default
    and its comment, under its section's heading."""
    width, column = 100, 32
    lines = header.rstrip("\n").splitlines() if header else []
    section = None
    for sec, key, _, f in config_fields(groups):
        if sec != section:
            section = sec
            title = textwrap.wrap(sec, width - 10)
            first = f"# --- {title[0]} "
            lines += ["", first + "-" * max(3, width - 12 - len(first))]
            lines += [f"# {t}" for t in title[1:]]
        text = f"{key}: {f.metadata.get('literal') or _scalar(yaml_default(f))}"
        comment = f.metadata.get("comment") or f.metadata["description"]
        at = max(column, len(text) + 2)
        if at > width - 30:  # a long value: its comment goes above it
            lines += [f"# {t}" for t in textwrap.wrap(comment, width - 2)] + [text]
            continue
        parts = textwrap.wrap(comment, width - at - 2)
        lines.append(text.ljust(at) + "# " + parts[0])
        lines += [" " * at + "# " + t for t in parts[1:]]
    return "\n".join(lines) + "\n"


def _types(prop: Mapping[str, Any]) -> list[str]:
    t = prop.get("type", [])
    return [t] if isinstance(t, str) else list(t)


def check_config(config: Mapping[str, Any], schema: Mapping[str, Any],
                 groups: Sequence[type[ConfigGroup]] = ()) -> list[str]:
    """One line per problem of a flat configuration against its JSON schema.

    Unknown keys get a "did you mean" from the known ones; a bad value names its key, the
    value, what is allowed and the key's description. When the schema finds nothing, each
    of ``groups`` is built from the configuration, so that a list key that does not parse
    is named too.

    Examples
    --------
    >>> schema = {"type": "object", "additionalProperties": False,
    ...           "properties": {"holder_s_lo": {"type": "number", "minimum": 1}}}
    >>> check_config({"holder_s_l0": 2}, schema)
    ["unknown config key 'holder_s_l0' (did you mean holder_s_lo?)"]
    >>> check_config({"holder_s_lo": 0.5}, schema)[0].startswith("config key holder_s_lo=0.5")
    True
    """
    known = schema.get("properties", {})
    problems = []
    for key in sorted(set(config) - set(known)):
        close = difflib.get_close_matches(key, list(known), n=3, cutoff=0.6)
        hint = f" (did you mean {' or '.join(close)}?)" if close else (
            "; the keys are described in workflow/schemas/config.schema.yaml")
        problems.append(f"unknown config key {key!r}{hint}")
    empty = sorted(k for k, v in config.items() if v is None and k in known
                   and "null" not in _types(known[k]))
    for key in empty:  # `--config key=` with no value
        desc = known[key].get("description", "")
        problems.append(f"config key {key} is given without a value ({key}=); give one, or "
                        f"leave the key out for its default {known[key].get('default')!r}"
                        + (f" ({desc})" if desc else ""))
    validator = jsonschema.Draft202012Validator({**schema, "additionalProperties": True})
    rest = {k: v for k, v in config.items() if k not in empty}
    for err in sorted(validator.iter_errors(rest), key=lambda e: list(e.path)):
        key = err.path[0] if err.path else None
        if key is None:
            problems.append(f"config: {err.message}")
            continue
        desc = known.get(key, {}).get("description", "")
        allowed = known.get(key, {}).get("enum")
        what = f"must be one of {allowed}" if allowed else err.message.removeprefix(
            f"{config[key]!r} ")
        problems.append(f"config key {key}={config[key]!r}: {what}"
                        + (f" ({desc})" if desc else ""))
    if not problems:
        for group in groups:
            try:
                group.from_config(config)
            except ValueError as err:
                problems.append(str(err))
    return problems
