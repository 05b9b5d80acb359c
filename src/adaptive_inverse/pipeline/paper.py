"""Build the paper: execute ``paper/paper.md`` (jupytext) and render HTML and PDF, from PyPI alone.

Route: jupytext reads the Markdown notebook, nbclient executes it with
``PAPER_RESULTS`` pointing at the results folder, nbconvert exports Markdown
(code hidden, outputs kept), and the pandoc bundled in the ``pypandoc-binary``
wheel renders a self-contained HTML (maths as MathML, so it renders offline
with no CDN) and typst markup, which the ``typst`` wheel compiles to PDF with
its own embedded fonts.  No system pandoc, TeX or fonts are used.  The build
assets are in ``paper/build/``: a Lua filter (table captions kept with their
tables, column widths by content, wide tables on a landscape page), a typst
header (table type size) and the page metadata, and the HTML's style sheet
(wide tables fit the page).  Every number in the paper is printed by a code
cell from ``results/``.

The build writes the version and commit it was made with under the title
(:func:`build_metadata`: pandoc's ``subtitle``, in the HTML and the PDF), read
when it runs (:func:`adaptive_inverse.config.version.version_info`).  The paper rule
does not rerun for a new commit alone: its code, assets and results are its
inputs, so the commit printed is the one the paper was last built at, and a
commit that changes nothing the paper reads leaves it as it is.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

from ..errors import PaperBuildError

__all__ = [
    "ASSETS",
    "CONFIG_USED",
    "READER",
    "PaperBuildError",
    "build_metadata",
    "build_paper",
    "execute_notebook",
    "export_markdown",
    "metadata_args",
    "render",
    "results_dir",
    "version_line",
]

#: Lua filter, typst header, page metadata and HTML style sheet of the build.
ASSETS = Path(__file__).resolve().parents[3] / "paper" / "build"
#: pandoc's reader of the exported notebook: no raw HTML, TeX or typst -- what the notebook
#: writes is Markdown, and a user's string in it (:func:`.report.markdown_text`) stays
#: text in the HTML and the PDF.
READER = "markdown-implicit_figures-raw_html-raw_tex-raw_attribute"


#: The record of the config a results folder was made with (rule ``config_used``).
CONFIG_USED = "config_used.json"


def results_dir(start=None) -> Path:
    """The ``results/`` folder a notebook reads: ``PAPER_RESULTS`` if set (the paper
    rule sets it), else the first ``results/`` holding :data:`CONFIG_USED` in the
    working directory or above it, so that a notebook opens from the repository
    root or from its own folder (where JupyterLab starts its kernel).

    Parameters
    ----------
    start : str or Path, optional
        The directory to search from (it and its parents); default the working directory.
        Not used when ``PAPER_RESULTS`` is set.

    Returns
    -------
    Path
        ``$PAPER_RESULTS`` as given (not checked), else the ``results/`` folder found.

    Raises
    ------
    FileNotFoundError
        When ``PAPER_RESULTS`` is not set and no ``results/`` with :data:`CONFIG_USED` is in
        ``start`` or above it.
    """
    if os.environ.get("PAPER_RESULTS"):
        return Path(os.environ["PAPER_RESULTS"])
    here = Path(start or Path.cwd()).resolve()
    for base in (here, *here.parents):
        if (base / "results" / CONFIG_USED).is_file():
            return base / "results"
    raise FileNotFoundError(
        f"no results/{CONFIG_USED} in {here} or above it: run the pipeline first "
        "(bash run.sh, or snakemake --cores all), or set PAPER_RESULTS to a results folder"
    )


def execute_notebook(source, results_dir, timeout: int = 600, claims_out=None):
    """Read a jupytext file and execute it; returns the executed notebook.

    The notebook runs with ``PAPER_RESULTS`` (and ``$PAPER_CLAIMS`` when ``claims_out`` is
    given) set in this process's environment, restored afterwards, in the ``python3``
    kernel with the source's folder as its working directory.

    Parameters
    ----------
    source : str or Path
        The jupytext notebook (``paper/paper.md``).
    results_dir : str or Path
        The results folder the notebook reads (``PAPER_RESULTS``, made absolute).
    timeout : int
        nbclient's limit on each cell's execution (s).
    claims_out : str or Path, optional
        Where the notebook writes its ledger of claims
        (:mod:`adaptive_inverse.pipeline.claims`, ``$PAPER_CLAIMS``, made absolute); None
        sets no ``$PAPER_CLAIMS``.

    Returns
    -------
    nbformat.NotebookNode
        The executed notebook.

    Raises
    ------
    PaperBuildError
        When an asserted claim does not hold on the results (a cell raised
        :class:`~adaptive_inverse.errors.ClaimFailed`), naming it.  Any other failing cell
        raises nbclient's ``CellExecutionError``.
    """
    import jupytext
    from nbclient import NotebookClient
    from nbclient.exceptions import CellExecutionError

    from .claims import LEDGER_ENV

    nb = jupytext.read(source)
    env = {"PAPER_RESULTS": str(Path(results_dir).resolve())}
    if claims_out is not None:
        env[LEDGER_ENV] = str(Path(claims_out).resolve())
    old = {key: os.environ.get(key) for key in env}
    os.environ.update(env)
    try:
        NotebookClient(
            nb,
            timeout=timeout,
            kernel_name="python3",
            resources={"metadata": {"path": str(Path(source).resolve().parent)}},
        ).execute()
    except CellExecutionError as exc:
        if getattr(exc, "ename", "") == "ClaimFailed":
            raise PaperBuildError(
                f"{Path(source).name}: the paper states what its results do not show: {exc.evalue}"
            ) from None
        raise
    finally:
        for key, value in old.items():
            if value is None:
                os.environ.pop(key, None)
            else:
                os.environ[key] = value
    return nb


def export_markdown(nb, build_dir) -> Path:
    """Executed notebook -> Markdown (inputs hidden) plus its output images.

    Parameters
    ----------
    nb : nbformat.NotebookNode
        The executed notebook (:func:`execute_notebook`).
    build_dir : str or Path
        The folder written: ``paper.md`` and the images under ``media/``.

    Returns
    -------
    Path
        ``build_dir / "paper.md"``.
    """
    from nbconvert import MarkdownExporter

    exporter = MarkdownExporter(exclude_input=True)
    body, resources = exporter.from_notebook_node(nb, resources={"output_files_dir": "media"})
    build_dir = Path(build_dir)
    for name, data in resources.get("outputs", {}).items():
        target = build_dir / name
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_bytes(data)
    md = build_dir / "paper.md"
    md.write_text(body)
    return md


def _pandoc(args, cwd):
    """Run the pandoc bundled in the pypandoc-binary wheel (never one on PATH)."""
    import pypandoc

    pandoc = pypandoc.get_pandoc_path()
    proc = subprocess.run([pandoc, *args], cwd=cwd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise PaperBuildError(f"pandoc {' '.join(args)} failed:\n{proc.stderr[-4000:]}")
    if proc.stderr.strip():
        raise PaperBuildError(f"pandoc {' '.join(args)} warned:\n{proc.stderr[-4000:]}")


def version_line(info: dict | None = None) -> str:
    """``"Built with adaptive-inverse 0.1.0 at commit 5e57b22"`` (and ``"(uncommitted
    changes)"`` after it when the working tree differed from that commit).

    Parameters
    ----------
    info : dict, optional
        A :func:`~adaptive_inverse.config.version.version_info` record (``version``,
        ``commit``, ``dirty``); default this checkout's, read now.

    Returns
    -------
    str
        ``"Built with "`` and :func:`~adaptive_inverse.config.version.describe`'s text
        (``"(commit unknown)"`` without a commit).
    """
    from ..config.version import describe, version_info

    return "Built with " + describe(version_info() if info is None else info)


def build_metadata(info: dict | None = None) -> dict[str, str]:
    """The pandoc metadata the build adds to the paper's own: the version line as
    the ``subtitle`` (under the title, in the HTML and the PDF).

    Parameters
    ----------
    info : dict, optional
        A :func:`~adaptive_inverse.config.version.version_info` record, by default this
        checkout's (:func:`version_line`).

    Returns
    -------
    dict of str
        ``{"subtitle": version_line(info)}``.
    """
    return {"subtitle": version_line(info)}


def metadata_args(metadata: dict[str, str]) -> list[str]:
    """``metadata`` as pandoc options (``-M key=value``: literal text, not Markdown).

    Parameters
    ----------
    metadata : dict of str
        Metadata key -> value.

    Returns
    -------
    list of str
        One ``--metadata=key=value`` option per item, in order.
    """
    return [f"--metadata={key}={value}" for key, value in metadata.items()]


def render(
    md: Path, html_out, pdf_out, assets: Path = ASSETS, metadata: dict | None = None
) -> None:
    """Markdown -> self-contained HTML (MathML) and typst -> PDF.

    The notebook's own first heading becomes the document title.  Figures carry the
    paper's numbers in their captions, so pandoc does not number them.  pandoc is read
    with :data:`READER`; the PDF is compiled with typst's embedded fonts only and
    timestamp 0 (the same bytes for the same inputs).

    Parameters
    ----------
    md : Path
        The exported Markdown (:func:`export_markdown`); its folder is pandoc's working
        directory and resource path, and receives the typst markup (``md`` with ``.typ``).
    html_out, pdf_out : str or Path
        The HTML and the PDF to write.
    assets : Path
        The build's assets (:data:`ASSETS`): ``tables.lua``, ``paper.css``, ``meta.yaml``,
        ``header.typ``.
    metadata : dict, optional
        pandoc metadata added to the document's (:func:`metadata_args`); default
        :func:`build_metadata`, the version line.

    Raises
    ------
    PaperBuildError
        When pandoc fails or writes any warning, or typst fails or warns.
    """
    import typst

    cwd = md.parent
    assets = Path(assets).resolve()
    common = [
        "-f",
        READER,
        "--shift-heading-level-by=-1",
        "--lua-filter",
        str(assets / "tables.lua"),
        *metadata_args(build_metadata() if metadata is None else metadata),
    ]
    _pandoc(
        [
            md.name,
            *common,
            "--standalone",
            "--embed-resources",
            "--mathml",
            # pandoc's own page style stays (its default without --css), ours on top
            "--variable=document-css=true",
            "--css",
            str(assets / "paper.css"),
            "--resource-path",
            str(cwd),
            "-o",
            str(Path(html_out).resolve()),
        ],
        cwd,
    )
    typ = md.with_suffix(".typ")
    _pandoc(
        [
            md.name,
            *common,
            "-t",
            "typst",
            "--standalone",
            "--metadata-file",
            str(assets / "meta.yaml"),
            "--include-in-header",
            str(assets / "header.typ"),
            "-o",
            str(typ),
        ],
        cwd,
    )
    # root "/": the exported Markdown links the figures by absolute path;
    # timestamp 0: no creation date, the same PDF bytes for the same inputs
    try:
        _, warnings = typst.compile_with_warnings(
            str(typ),
            output=str(Path(pdf_out).resolve()),
            root="/",
            ignore_system_fonts=True,
            timestamp=0,
        )
    except Exception as exc:  # typst raises its own TypstError
        raise PaperBuildError(f"typst could not compile {typ.name}: {exc}") from exc
    if warnings:
        raise PaperBuildError("typst warned: " + "; ".join(map(str, warnings)))


def build_paper(
    source,
    results_dir,
    html_out,
    pdf_out,
    notebook_out,
    assets: Path = ASSETS,
    metadata: dict | None = None,
    claims_out=None,
):
    """The whole build: execute, export, render.  Outputs appear only on success.

    The notebook is executed, exported and rendered in a temporary folder; the ledger, the
    HTML and the PDF are then moved to their places and the executed notebook written.

    Parameters
    ----------
    source : str or Path
        The jupytext notebook (``paper/paper.md``).
    results_dir : str or Path
        The results folder the notebook reads (:func:`execute_notebook`).
    html_out, pdf_out : str or Path
        The paper's HTML and PDF.
    notebook_out : str or Path
        The executed notebook (``.ipynb``).
    assets : Path
        The build's assets, as in :func:`render`.
    metadata : dict, optional
        As in :func:`render` (default: the version line of this checkout).
    claims_out : str or Path, optional
        The ledger of the paper's claims (``results/paper/claims.csv``); None keeps no
        ledger (the notebook still writes one, in the temporary folder).

    Raises
    ------
    PaperBuildError
        When a claim does not hold (:func:`execute_notebook`), pandoc or typst fails or
        warns (:func:`render`), or ``claims_out`` is given and the notebook wrote no ledger.
    """
    import nbformat

    with tempfile.TemporaryDirectory() as tmp:
        ledger = Path(tmp) / "claims.csv"
        nb = execute_notebook(source, results_dir, claims_out=ledger)
        md = export_markdown(nb, tmp)
        html_tmp, pdf_tmp = Path(tmp) / "out.html", Path(tmp) / "out.pdf"
        render(md, html_tmp, pdf_tmp, Path(assets), metadata)
        for path in (html_out, pdf_out, notebook_out):
            Path(path).parent.mkdir(parents=True, exist_ok=True)
        if claims_out is not None:
            if not ledger.is_file():
                raise PaperBuildError(f"{Path(source).name} wrote no ledger of its claims")
            shutil.move(ledger, claims_out)
        shutil.move(html_tmp, html_out)
        shutil.move(pdf_tmp, pdf_out)
    nbformat.write(nb, notebook_out)
