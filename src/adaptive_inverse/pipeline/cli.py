"""The command line: one study (identify -> fit -> seeks) without Snakemake.

::

    python -m adaptive_inverse run --configfile .test/config/config.yaml \\
        --variant nonadaptive --variant adaptive_lpf_reset --tables out/

prints the settling-time summary (the pipeline's ``settling_summary.csv`` for
those variants) and, with ``--tables DIR``, writes it with the NMP-zero
counts and the per-seek tables under ``DIR/tables`` and ``DIR/seeks``.
A bad config ends with one line per problem and exit status 2.  ``--version`` prints
``adaptive-inverse <version>``.  Installed, the same command is the console script
``adaptive-inverse`` (``[project.scripts]`` in pyproject.toml).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from ..config.variants import VARIANTS
from ..config.version import DISTRIBUTION, package_version

__all__ = ["main"]


def _prog() -> str:
    """How the command was called: the console script by its name, else ``python -m``."""
    name = os.path.basename(sys.argv[0]) if sys.argv and sys.argv[0] else ""
    console = name and name != "-c" and not name.endswith(".py")  # not __main__.py, cli.py
    return name if console else "python -m adaptive_inverse"


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog=_prog(),
        description="Adaptive inverse control for settling (Rigney, Pao & Lawrence, ACC 2009) "
        "on a synthetic servo track writer, without Snakemake.",
    )
    parser.add_argument(
        "--version", action="version", version=f"{DISTRIBUTION} {package_version()}"
    )
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser(
        "run",
        help="identify, fit and run the seeks of one study; print the settling summary",
        description="Identify the synthetic STW, fit the model and run the seeks of the given "
        "variants on the main seeds, as the pipeline does; print the settling summary.",
    )
    run.add_argument(
        "--configfile",
        nargs="+",
        default=[],
        metavar="FILE",
        help="config files merged in order over the schema's defaults (as with snakemake)",
    )
    run.add_argument(
        "--variant",
        action="append",
        choices=VARIANTS,
        help="a variant to run (repeat for several; default: seeks.variants of the config)",
    )
    run.add_argument(
        "--tables", metavar="DIR", help="also write the tables under DIR/tables and DIR/seeks"
    )
    run.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    return parser


def main(argv=None) -> int:
    """Run the command line (``python -m adaptive_inverse``, the ``adaptive-inverse`` script).

    ``run`` computes the study (:func:`adaptive_inverse.pipeline.study.run_study`) on the
    given config files and variants, prints its settling summary on stdout (numbers to 10
    significant digits) and, with ``--tables DIR``, writes the tables under ``DIR``
    (naming each file written on stderr, as with the progress lines, unless ``--quiet``).

    Parameters
    ----------
    argv : list of str, optional
        The arguments after the program's name; default ``sys.argv[1:]`` (argparse's).

    Returns
    -------
    int
        The exit status: 0 on success; 2 when ``--tables`` names something that exists and
        is not a directory (checked before the study is computed), or when the config, the
        loop file or the study is bad (:class:`~.validation.ConfigError`,
        :class:`~adaptive_inverse.stw.loop.LoopFileError`,
        :class:`~adaptive_inverse.errors.StudyError`: their message is printed on stderr).
        Bad command-line arguments, ``--help`` and ``--version`` end in argparse's
        ``SystemExit`` instead.
    """
    args = _parser().parse_args(argv)
    from ..errors import StudyError
    from ..stw.loop import LoopFileError
    from .study import run_study
    from .validation import ConfigError

    def progress(text):
        if not args.quiet:
            print(text, file=sys.stderr)

    if args.tables and Path(args.tables).exists() and not Path(args.tables).is_dir():
        # before the study is computed, not after
        print(f"--tables {args.tables}: exists and is not a directory", file=sys.stderr)
        return 2
    try:
        study = run_study(args.configfile or None, variants=args.variant, progress=progress)
    except (ConfigError, LoopFileError, StudyError) as exc:
        print(str(exc), file=sys.stderr)
        return 2
    summary = study.summary()
    print(summary.to_string(index=False, float_format=lambda v: f"{v:.10g}"))
    if args.tables:
        for path in study.write_tables(args.tables):
            progress(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
