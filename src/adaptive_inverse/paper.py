"""Build the paper: execute ``paper/paper.md`` (jupytext) and render HTML and PDF.

Route: jupytext reads the MyST/markdown notebook, nbclient executes it with
``PAPER_RESULTS`` pointing at the results folder, nbconvert exports Markdown
(code hidden, outputs kept), and pandoc renders a self-contained HTML
(maths as MathML, so it renders offline with no CDN) and a PDF through
xelatex.  Every number in the paper is printed by a code cell from
``results/``.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path


class PaperBuildError(RuntimeError):
    """A step of the paper build failed (message says which and why)."""


def execute_notebook(source, results_dir, timeout: int = 600):
    """Read a jupytext file and execute it; returns the executed notebook."""
    import jupytext
    from nbclient import NotebookClient

    nb = jupytext.read(source)
    old = os.environ.get("PAPER_RESULTS")
    os.environ["PAPER_RESULTS"] = str(Path(results_dir).resolve())
    try:
        NotebookClient(nb, timeout=timeout, kernel_name="python3",
                       resources={"metadata": {"path": str(Path(source).resolve().parent)}}).execute()
    finally:
        if old is None:
            os.environ.pop("PAPER_RESULTS", None)
        else:
            os.environ["PAPER_RESULTS"] = old
    return nb


def export_markdown(nb, build_dir) -> Path:
    """Executed notebook -> Markdown (inputs hidden) plus its output images."""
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
    pandoc = shutil.which("pandoc")
    if pandoc is None:
        raise PaperBuildError("pandoc not found: install the Debian packages listed in the README "
                              "(bash run.sh does it when run as root)")
    proc = subprocess.run([pandoc, *args], cwd=cwd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise PaperBuildError(f"pandoc {' '.join(args)} failed:\n{proc.stderr[-4000:]}")


def render(md: Path, html_out, pdf_out, title: str) -> None:
    """Markdown -> self-contained HTML (MathML) and PDF (xelatex)."""
    cwd = md.parent
    meta = ["--metadata", f"title={title}", "--resource-path", str(cwd)]
    # figures carry the paper's own numbers in their captions: no pandoc numbering
    md_in = ["-f", "markdown-implicit_figures"]
    _pandoc([md.name, *md_in, "--standalone", "--self-contained", "--mathml", *meta,
             "-o", str(Path(html_out).resolve())], cwd)
    if shutil.which("xelatex") is None:
        raise PaperBuildError("xelatex not found: install the Debian packages listed in the README")
    _pandoc([md.name, *md_in, "--pdf-engine=xelatex", "-V", "geometry:margin=2cm", "-V", "fontsize=10pt",
             *meta, "-o", str(Path(pdf_out).resolve())], cwd)


def build_paper(source, results_dir, html_out, pdf_out, notebook_out,
                title: str = "Adaptive inverse control for settling performance: a reproduction"):
    """The whole build: execute, export, render.  Outputs appear only on success."""
    import nbformat

    nb = execute_notebook(source, results_dir)
    with tempfile.TemporaryDirectory() as tmp:
        md = export_markdown(nb, tmp)
        html_tmp, pdf_tmp = Path(tmp) / "out.html", Path(tmp) / "out.pdf"
        render(md, html_tmp, pdf_tmp, title)
        for path in (html_out, pdf_out, notebook_out):
            Path(path).parent.mkdir(parents=True, exist_ok=True)
        shutil.move(html_tmp, html_out)
        shutil.move(pdf_tmp, pdf_out)
    nbformat.write(nb, notebook_out)
