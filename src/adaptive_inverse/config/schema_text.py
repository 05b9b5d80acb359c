"""How a schema node's allowed values read in words: one wording for the validation messages
(:mod:`~adaptive_inverse.pipeline.validation`) and the config reference (:mod:`.config_docs`).
Stdlib only."""

from __future__ import annotations

__all__ = []


def _range(node: dict) -> str | None:
    """The allowed interval of a numeric schema node, e.g. ``(0, 1]``.

    Parameters
    ----------
    node : dict
        A schema node (its ``minimum``, ``exclusiveMinimum``, ``maximum``,
        ``exclusiveMaximum``; an exclusive bound wins over an inclusive one).

    Returns
    -------
    str or None
        The interval, an open end written ``-inf`` or ``inf``; None if the node has no
        bound.
    """
    lo = node.get("exclusiveMinimum", node.get("minimum"))
    hi = node.get("exclusiveMaximum", node.get("maximum"))
    if lo is None and hi is None:
        return None
    left = "(" if "exclusiveMinimum" in node or lo is None else "["
    right = ")" if "exclusiveMaximum" in node or hi is None else "]"
    return f"{left}{'-inf' if lo is None else lo}, {'inf' if hi is None else hi}{right}"


def _allowed(node: dict) -> str:
    """The allowed values of a key, as the validation messages state them.

    Parameters
    ----------
    node : dict
        The key's schema node (``enum``, ``const``, ``anyOf``, ``type``, bounds, an
        array's ``items``, ``minItems``, ``uniqueItems``, a string's ``minLength``).

    Returns
    -------
    str
        E.g. ``"one of `taylor`, `zpetc`"``, ``"number, (0, 1]"``, ``"list (at least 1,
        distinct) of integer"``; ``"any"`` if the node restricts nothing.
    """
    if "enum" in node:
        return "one of " + ", ".join(f"`{v}`" for v in node["enum"])
    if "const" in node:
        return f"`{node['const']}`"
    if "anyOf" in node:
        return " or ".join(_allowed(alt) for alt in node["anyOf"])
    kinds = node.get("type")
    kinds = kinds if isinstance(kinds, list) else [kinds] if kinds else []
    parts = [" or ".join(k for k in kinds if k)] if kinds else []
    span = _range(node)
    if span:
        parts.append(span)
    if node.get("type") == "array":
        items = node.get("items", {})
        inner = _allowed(items) if items else ""
        size = []
        if "minItems" in node:
            size.append(f"at least {node['minItems']}")
        if node.get("uniqueItems"):
            size.append("distinct")
        parts = [
            "list"
            + (f" ({', '.join(size)})" if size else "")
            + (f" of {inner}" if inner and items.get("type") != "object" else "")
        ]
        if items.get("type") == "object":
            keys = ", ".join(f"`{k}`" for k in items["properties"])
            parts.append(f"of mappings with keys {keys}")
    if node.get("type") == "string" and node.get("minLength"):
        parts.append("non-empty")
    return ", ".join(p for p in parts if p) or "any"
