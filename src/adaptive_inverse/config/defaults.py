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

__all__ = [
    "DEFAULTS",
    "SAFE_LOADER",
    "SCHEMA_FILE",
    "canonical_order",
    "defaults",
    "merge",
    "schema",
    "schema_keys",
    "with_defaults",
]

#: The config schema (also ``workflow/schemas/config.schema.yaml``, a link to it).
SCHEMA_FILE = Path(__file__).resolve().parents[1] / "schemas" / "config.schema.yaml"

#: libyaml's parser with PyYAML's safe constructor where PyYAML is built with it (about
#: 10x faster than pure Python), else the pure-Python ``yaml.SafeLoader``
SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


@lru_cache(maxsize=1)
def schema() -> dict:
    """The parsed config schema.

    Read once from :data:`SCHEMA_FILE` (cached: every call returns the same dict, which
    callers must not change).

    Returns
    -------
    dict
        The schema, a JSON-schema object whose ``properties`` are the config's sections.
    """
    with open(SCHEMA_FILE) as fh:
        return yaml.load(fh, Loader=SAFE_LOADER)  # noqa: S506 (a SafeLoader)


def schema_keys(node: dict | None = None, path: tuple = ()):
    """``(key path, schema node)`` of every key of the config that is not a section.

    Parameters
    ----------
    node : dict or None
        The schema node to walk; None: the whole schema (:func:`schema`).
    path : tuple of str
        The key path of ``node`` (prefixed to every path yielded; the recursion's).

    Yields
    ------
    tuple
        ``(path, node)``: the key's path from the config's root, e.g. ``("plant",
        "sensor_noise")``, and its schema node. An object with ``properties`` is a section:
        its keys are yielded instead of it.
    """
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
    """Every section of the config with its schema defaults (a fresh copy).

    Returns
    -------
    dict
        ``{section: {key: default}}``, nested as the schema's sections; a key without a
        ``default:`` (a required one) is left out, a ``null`` default is kept as None.
    """
    return copy.deepcopy(_all_defaults())


#: ``DEFAULTS[section][key]``: the schema default of every config key.
DEFAULTS = defaults()


def merge(base, over):
    """``over`` on top of ``base`` as Snakemake merges config files: nested sections
    key by key, lists and scalars replaced.

    Parameters
    ----------
    base : object
        The config (or a section, a value) merged into.
    over : object
        What overrides it: where both are dicts, each key of ``over`` is merged into
        ``base``'s (added if ``base`` lacks it); otherwise ``over`` replaces ``base``.

    Returns
    -------
    object
        The merged value; neither argument is changed. What comes from ``over`` is a deep
        copy; the values of ``base`` that ``over`` does not touch are the same objects, not
        copies.
    """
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
    key and every job that reads the section looked changed.

    Parameters
    ----------
    config : object
        The config, a section or a value; a value that is not a dict is returned as it is.
    template : dict or None
        The order to follow, nested as ``config``; None: :data:`DEFAULTS`.

    Returns
    -------
    object
        ``config`` with every dict rebuilt in that order (the same keys and values).
    """
    template = DEFAULTS if template is None else template
    if not (isinstance(config, dict) and isinstance(template, dict)):
        return config
    keys = [k for k in template if k in config] + [k for k in config if k not in template]
    return {k: canonical_order(config[k], template.get(k)) for k in keys}


def with_defaults(config: dict) -> dict:
    """``config`` (possibly partial) completed with the schema defaults, section by section.

    Lists and scalars are taken from ``config`` as they are; nested sections
    are merged key by key.

    Parameters
    ----------
    config : dict
        A config, possibly partial (sections and keys it gives override the defaults);
        None or empty: the defaults alone.

    Returns
    -------
    dict
        A new config: :func:`defaults` with ``config`` merged on top (:func:`merge`).
    """
    return merge(defaults(), config or {})
