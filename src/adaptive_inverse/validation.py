"""Configuration checks with messages that name the key and the allowed range.

The JSON schema (``workflow/schemas/config.schema.yaml``) holds every range;
this module turns its violations into one line each, and adds the checks
that involve several keys.
"""
from __future__ import annotations

import jsonschema
import yaml

_RULES = {
    "enum": lambda v: "one of " + ", ".join(map(str, v)),
    "type": lambda v: f"of type {v}",
    "minItems": lambda v: f"at least {v} items",
    "uniqueItems": lambda v: "without repeated items",
}


class ConfigError(ValueError):
    """The configuration is invalid; the message lists every problem."""


def _range(node: dict) -> str | None:
    """The allowed interval of a numeric schema node, e.g. ``(0, 1]``."""
    lo = node.get("exclusiveMinimum", node.get("minimum"))
    hi = node.get("exclusiveMaximum", node.get("maximum"))
    if lo is None and hi is None:
        return None
    left = "(" if "exclusiveMinimum" in node or lo is None else "["
    right = ")" if "exclusiveMaximum" in node or hi is None else "]"
    return f"{left}{'-inf' if lo is None else lo}, {'inf' if hi is None else hi}{right}"


def _where(path) -> str:
    return ".".join(str(p) for p in path) or "(top level)"


def schema_problems(config: dict, schema: dict) -> list[str]:
    """One line per schema violation: key, value, allowed range."""
    validator = jsonschema.Draft202012Validator(schema)
    lines = []
    for err in sorted(validator.iter_errors(config), key=lambda e: list(map(str, e.path))):
        if err.validator == "additionalProperties":
            allowed = ", ".join(sorted(err.schema.get("properties", {})))
            extra = sorted(set(err.instance) - set(err.schema.get("properties", {})))
            lines.append(f"{_where(err.path)}: unknown key(s) {', '.join(extra)} "
                         f"(allowed: {allowed})")
        elif err.validator in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
            lines.append(f"{_where(err.path)} = {err.instance!r}: outside the allowed range "
                         f"{_range(err.schema)}")
        elif err.validator in _RULES:
            lines.append(f"{_where(err.path)} = {err.instance!r}: must be "
                         f"{_RULES[err.validator](err.validator_value)}")
        else:
            lines.append(f"{_where(err.path)}: {err.message}")
    return lines


def cross_problems(config: dict) -> list[str]:
    """Checks that involve several keys (run after the schema passed)."""
    lines = []
    fit, seeks, ident = config["fit"], config["seeks"], config["identification"]
    if not fit["n_zeros"] < fit["n_poles"]:
        lines.append(f"fit.n_zeros = {fit['n_zeros']}: must be < fit.n_poles = {fit['n_poles']}")
    if not seeks["kf"] > fit["n_poles"]:
        lines.append(f"seeks.kf = {seeks['kf']}: must be > fit.n_poles = {fit['n_poles']} "
                     "(RLS skips the first n samples of every seek)")
    if not ident["band_low_hz"] < ident["band_high_hz"]:
        lines.append(f"identification.band_low_hz = {ident['band_low_hz']}: must be < "
                     f"identification.band_high_hz = {ident['band_high_hz']}")
    return lines


def _raise(problems):
    if problems:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(problems))


def check_schema(config: dict, schema_path) -> None:
    """Raise :class:`ConfigError` listing every schema violation of ``config``."""
    with open(schema_path) as fh:
        schema = yaml.safe_load(fh)
    _raise(schema_problems(config, schema))


def check_consistency(config: dict) -> None:
    """Raise :class:`ConfigError` for inconsistent keys (config with defaults set)."""
    _raise(cross_problems(config))
