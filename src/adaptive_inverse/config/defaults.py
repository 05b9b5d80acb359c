"""The one source of every default: the config schema's ``default:`` values.

``schemas/config.schema.yaml`` documents each key (units, range, physics)
and gives its default.  The pipeline fills a config from it (Snakemake's
``validate(..., set_default=True)``); the library's dataclasses and function
signatures take their defaults from :data:`DEFAULTS`, so the library and the
pipeline cannot disagree.  Kept light (``yaml`` only): the workflow imports it
while building the DAG.
"""

from __future__ import annotations

import copy
from functools import lru_cache
from pathlib import Path

import yaml

#: The config schema (also ``workflow/schemas/config.schema.yaml``, a link to it).
SCHEMA_FILE = Path(__file__).resolve().parents[1] / "schemas" / "config.schema.yaml"


@lru_cache(maxsize=1)
def schema() -> dict:
    """The parsed config schema."""
    with open(SCHEMA_FILE) as fh:
        return yaml.load(fh, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))


def schema_keys(node: dict | None = None, path: tuple = ()):
    """``(key path, schema node)`` of every key of the config that is not a section."""
    node = schema() if node is None else node
    if node.get("type") == "object" and "properties" in node:
        for key, sub in node["properties"].items():
            yield from schema_keys(sub, (*path, key))
    elif path:
        yield path, node


def _defaults(node: dict):
    if node.get("type") == "object" and "properties" in node:
        out = {}
        for key, sub in node["properties"].items():
            if sub.get("type") == "object" and "properties" in sub:
                out[key] = _defaults(sub)
            elif "default" in sub:
                out[key] = copy.deepcopy(sub["default"])  # null defaults included
        return out
    return copy.deepcopy(node.get("default"))


@lru_cache(maxsize=1)
def _all_defaults() -> dict:
    return _defaults(schema())


def defaults() -> dict:
    """Every section of the config with its schema defaults (a fresh copy)."""
    return copy.deepcopy(_all_defaults())


#: ``DEFAULTS[section][key]``: the schema default of every config key.
DEFAULTS = defaults()


def merge(base, over):
    """``over`` on top of ``base`` as Snakemake merges config files: nested sections
    key by key, lists and scalars replaced."""
    if isinstance(base, dict) and isinstance(over, dict):
        out = dict(base)
        for k, v in over.items():
            out[k] = merge(base.get(k), v) if k in base else copy.deepcopy(v)
        return out
    return copy.deepcopy(over)


def canonical_order(config, template=None):
    """``config`` with every section's keys in the schema's order (``template``: the
    defaults, :data:`DEFAULTS`), keys the schema does not list after them as given.

    What a rule's params show depends on the order of their keys; Snakemake merges config
    files key by key, so restating a default (``plant: {sensor_noise: 0.0075}``) moved the
    key and every job that reads the section looked changed."""
    template = DEFAULTS if template is None else template
    if not (isinstance(config, dict) and isinstance(template, dict)):
        return config
    keys = [k for k in template if k in config] + [k for k in config if k not in template]
    return {k: canonical_order(config[k], template.get(k)) for k in keys}


def with_defaults(config: dict) -> dict:
    """``config`` (possibly partial) completed with the schema defaults, section by section.

    Lists and scalars are taken from ``config`` as they are; nested sections
    are merged key by key.
    """
    return merge(defaults(), config or {})
