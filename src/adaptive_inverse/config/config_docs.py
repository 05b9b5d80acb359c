"""``config/README.md``, written from the config schema (the one source of every key).

``python -m adaptive_inverse.config.config_docs config/README.md`` rewrites it;
``--check`` exits 1 if it is not current (a test runs the same comparison).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .defaults import schema
from .schema_text import _allowed

__all__ = ["HEADER", "main", "render"]

HEADER = """\
# Configuration

`config/config.yaml` holds the study of the paper; every key below can be
changed there or in a file given with `--configfile` (later files override
earlier ones, section by section).  `.test/config/config.yaml` is the small
study the end-to-end tests run.  Each key is checked before any job starts:
a value outside its range, an unknown key or an inconsistent pair of keys
stops the run with one line per problem.

Usage as a Snakemake module (for example after `snakedeploy deploy-workflow`):
copy this directory's `config.yaml` next to your `workflow/Snakefile`, change
what you study, and run `snakemake --cores all`.  A relative
`plant.model_file` is looked up in your working directory first, then in the
workflow's own directory, so `data/paper_model.json` names the paper's loop.

This file is generated from the schema
(`src/adaptive_inverse/schemas/config.schema.yaml`, also
`workflow/schemas/config.schema.yaml`) by
`python -m adaptive_inverse.config.config_docs config/README.md`; do not edit it by hand.
"""


def _text(value) -> str:
    """One table cell: folded to one line, pipes escaped."""
    return " ".join(str(value).split()).replace("|", "\\|")


def _default(node: dict) -> str:
    if "default" not in node:
        return "(required)"
    return f"`{json.dumps(node['default'])}`"


def _rows(prefix: str, node: dict) -> list[str]:
    """One row per key under ``node``; a sub-section (an object with its own keys) gets
    its row, then one row per key of its own (``section.sub.key``)."""
    rows = []
    for key, sub in node.get("properties", {}).items():
        rows.append(
            f"| `{prefix}.{key}` | {_text(_default(sub))} | {_text(_allowed(sub))} "
            f"| {_text(sub.get('description', ''))} |"
        )
        if sub.get("type") == "object" and "properties" in sub:
            rows += _rows(f"{prefix}.{key}", sub)
    return rows


def render(root: dict | None = None) -> str:
    """The Markdown of ``config/README.md`` for the schema ``root`` (default: the package's).

    Parameters
    ----------
    root : dict or None
        A parsed config schema (a JSON-schema object whose ``properties`` are the
        config's sections); None: the package's (:func:`.defaults.schema`).

    Returns
    -------
    str
        :data:`HEADER`, the schema's description, then per section a heading, its
        description and a table with one row per key (``key``, ``default``, ``allowed``,
        ``meaning``; a sub-section's keys as ``section.sub.key``), ending in one newline.
    """
    root = schema() if root is None else root
    lines = [HEADER, _text(root.get("description", "")), ""]
    for section, node in root["properties"].items():
        lines += [f"## `{section}`", ""]
        if node.get("description"):
            lines += [_text(node["description"]), ""]
        lines += ["| key | default | allowed | meaning |", "|---|---|---|---|"]
        lines += _rows(section, node)
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m adaptive_inverse.config.config_docs",
        description="Write config/README.md from the config schema (the one source of every "
        "key), or check that it is current.",
    )
    parser.add_argument(
        "out",
        nargs="?",
        default="config/README.md",
        help="the Markdown file to write or check (default: %(default)s)",
    )
    parser.add_argument(
        "--check",
        action="store_true",
        help="write nothing; exit 1 if the file is not current with the schema",
    )
    return parser


def main(argv=None) -> int:
    """Write ``config/README.md`` from the schema (:func:`render`), or check it is current.

    Parameters
    ----------
    argv : list of str or None
        The command line's arguments: the Markdown file (default ``config/README.md``)
        and ``--check``; None: ``sys.argv[1:]``.

    Returns
    -------
    int
        The exit status: 0 when the file was written or, with ``--check``, is current; 1
        when, with ``--check``, it is missing or differs from :func:`render` (a message on
        stderr says how to rewrite it). Without ``--check`` the file is overwritten.
    """
    args = _parser().parse_args(argv)
    out = Path(args.out)
    text = render()
    if args.check:
        if not out.exists() or out.read_text() != text:
            print(
                f"{out} is not current with the schema: run "
                f"python -m adaptive_inverse.config.config_docs {out}",
                file=sys.stderr,
            )
            return 1
        return 0
    out.write_text(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
