"""What the paper and the report show besides the results: numbers to meaningful digits,
the version and git commit they were built from, wide tables that fit the page."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given
from hypothesis import strategies as st

from adaptive_inverse.config import version
from adaptive_inverse.config.defaults import with_defaults
from adaptive_inverse.pipeline import paper
from adaptive_inverse.pipeline.report import (
    MISSING,
    ZERO_ABSOLUTE,
    column_scale,
    format_column,
    format_frame,
    format_number,
    table_html,
    zero_level,
)

INFO = {"version": "9.8.7", "commit": "abc1234", "dirty": False}


# --- numbers to meaningful digits ---------------------------------------------------------


@pytest.mark.parametrize(
    "value, text",
    [
        (4.800265988, "4.8"),
        (0.123456789, "0.1235"),
        (-731.25, "-731.3"),  # half away from zero
        (-1.1945, "-1.195"),  # as written, not as its binary value (-1.19449...) rounds
        ("-1.1945", "-1.195"),
        (0.10988, "0.1099"),
        (12345.5, "12346"),
        (12344.5, "12345"),
        (-123456.5, "-123457"),
        (0.000123456, "0.0001235"),
        (1.5e-7, "1.5e-07"),  # tiny on its own: not round-off without a column scale
        (123456.7, "123457"),  # never 1.235e+05
        (9999.6, "10000"),
        (731.0, "731"),
        (12345, "12345"),  # integers in full
        (np.int64(42), "42"),
        (np.float32(0.25), "0.25"),
        (-0.0, "0"),
        (0.0, "0"),
        (float("inf"), "inf"),
        (float("-inf"), "-inf"),
        (float("nan"), MISSING),
        (None, MISSING),
        (pd.NA, MISSING),
        ("", MISSING),
        ("nan", MISSING),  # a CSV cell
        ("4.800265988", "4.8"),
        ("12", "12"),
        ("12.0", "12"),
        ("adaptive_lpf", "adaptive_lpf"),  # text as it is
        (True, "True"),
        (np.True_, "True"),
    ],
)
def test_format_number(value, text):
    assert format_number(value) == text


def test_format_number_digits_and_round_off():
    assert format_number(4.800265988, digits=2) == "4.8"
    assert format_number(4.800265988, digits=6) == "4.80027"
    assert format_number(6.95e-14) == "6.95e-14"  # alone, no number is round-off
    assert format_number(6.95e-14, zero=1e-12) == "0"
    assert format_number(-6.95e-14, zero=1e-12) == "0"
    assert format_number(1e-5, zero=1e-6) == "1e-05"
    assert format_number(12, zero=100) == "12"  # integers are exact


def test_format_column_judges_round_off_by_the_column():
    assert column_scale(["4.8", "", "x", "-1000", "inf"]) == 1000.0
    assert zero_level(["4.8", "-1000"]) == pytest.approx(1e-6)
    assert zero_level(["0.0005", "6.8e-07"]) == ZERO_ABSOLUTE
    # 6.95e-14 is round-off in a column reaching 4.8
    assert format_column(["4.800265988", "6.95e-14", "-1.2e-15", "", "1000"]) == [
        "4.8",
        "0",
        "0",
        MISSING,
        "1000",
    ]
    # Table VI's final errors: round-off of a unit step next to ZMETC's real 6.8e-07 track
    assert format_column([1.33e-15, 5.4e-14, 6.83722299e-07]) == ["0", "0", "6.837e-07"]
    # a column of 1e-5 next to 1e3 keeps it, unless told its round-off level
    assert format_column([1e-5, 1e3]) == ["1e-05", "1000"]
    assert format_column([1e-5, 1e3], zero=1e-3) == ["0", "1000"]
    assert format_column([6.95e-14, 1.2e-14], zero=0) == ["6.95e-14", "1.2e-14"]
    assert format_column([]) == []


def test_format_frame_per_column_with_missing_values_kept():
    frame = pd.DataFrame(
        {
            "mean": [4.800265988, np.nan, 6.95e-14],
            "variant": ["nonadaptive", None, "adaptive_lpf"],
            "seeks": [100, 60, 7],
            "pass": [True, False, True],
            "ratio": [1 / 3, 2 / 3, 1.0],
        },
        index=pd.Index([0.5, 1.5, 2.5], name="x"),
    )
    out = format_frame(frame, digits={"ratio": 2})
    assert format_frame(frame, zero={"mean": 0})["mean"].tolist() == ["4.8", None, "6.95e-14"]
    assert out["mean"].tolist() == ["4.8", None, "0"]
    assert out["variant"].tolist() == ["nonadaptive", None, "adaptive_lpf"]
    assert out["seeks"].tolist() == ["100", "60", "7"]
    assert out["pass"].tolist() == ["True", "False", "True"]
    assert out["ratio"].tolist() == ["0.33", "0.67", "1"]
    assert out.index.equals(frame.index)  # the index is the caller's
    assert frame["mean"].iloc[0] == 4.800265988  # a copy
    # the paper's table(): missing values get the caller's mark
    assert "| –" in out.to_markdown(missingval="–")
    assert format_frame(frame, digits=2)["mean"].tolist() == ["4.8", None, "0"]


def test_report_table_page_rounds_numbers_and_keeps_full_values_as_tooltips(tmp_path):
    csv = tmp_path / "t.csv"
    csv.write_text(
        "variant,paper_mean,imag,seeks,pass\n"
        "nonadaptive,4.800265988,6.95e-14,100,True\n"
        "adaptive_lpf,3.25,-1.5,60,\n"
    )
    page = table_html(csv, "Table II", "A caption.")
    assert '<td class="num" title="4.800265988">4.8</td>' in page
    assert '<td class="num" title="6.95e-14">0</td>' in page
    assert '<td class="num">3.25</td>' in page  # shown as it is: no tooltip
    assert '<td class="num">100</td>' in page
    assert "<td>nonadaptive</td>" in page and "<td>True</td>" in page and "<td></td>" in page
    assert "4.800265988<" not in page
    assert "<th>seeks</th>" in page and "<th>paper_<wbr>mean</th>" in page
    assert '<div class="table"><table>' in page and "overflow-x: auto" in page


# --- the paper: version line under the title, wide tables ----------------------------------


def test_build_metadata_is_the_version_line():
    assert paper.version_line(INFO) == "Built with adaptive-inverse 9.8.7 at commit abc1234"
    assert paper.build_metadata(INFO) == {"subtitle": paper.version_line(INFO)}
    assert paper.metadata_args({"subtitle": "a: b"}) == ["--metadata=subtitle=a: b"]
    dirty = paper.version_line({**INFO, "dirty": True})
    assert dirty.endswith("abc1234 (uncommitted changes)")
    unknown = paper.version_line({**INFO, "commit": "unknown"})  # no git, no checkout
    assert unknown == "Built with adaptive-inverse 9.8.7 (commit unknown)"


def test_rendered_paper_carries_the_version_line_and_fits_wide_tables(tmp_path):
    """render() on a small Markdown: the version line under the title in the HTML and
    in the typst source of the PDF; the HTML's tables shrink and wrap to the page."""
    cells = " | ".join(f"settling_mean_column_{i}" for i in range(12))
    md = tmp_path / "paper.md"
    md.write_text(
        "# A title\n\nSome text.\n\n"
        f"**Table II.** Wide.\n\n| {cells} |\n|{'---:|' * 12}\n| {' | '.join(['4.8'] * 12)} |\n"
    )
    html, pdf = tmp_path / "paper.html", tmp_path / "paper.pdf"
    paper.render(md, html, pdf, metadata=paper.build_metadata(INFO))
    text = " ".join(html.read_text().split())  # pandoc wraps its lines
    line = "Built with adaptive-inverse 9.8.7 at commit abc1234"
    assert f'<p class="subtitle">{line}</p>' in text
    assert '<h1 class="title">A title</h1>' in text
    assert "transform: translateX(-50%)" in text  # paper/build/paper.css
    assert "max-width: 36em" in text  # on top of pandoc's own page style
    assert "settling_<wbr>mean_<wbr>column_<wbr>0</th>" in text  # tables.lua
    typ = (tmp_path / "paper.typ").read_text()
    assert f"subtitle: [{line}]" in typ
    assert "wbr" not in typ and "settling\\_mean\\_column\\_0" in typ
    assert pdf.read_bytes().startswith(b"%PDF")


def test_render_names_this_checkout_by_default(tmp_path):
    md = tmp_path / "paper.md"
    md.write_text("# A title\n\nText.\n")
    paper.render(md, tmp_path / "p.html", tmp_path / "p.pdf")
    line = paper.version_line(version.version_info())
    assert version.package_version() in line
    assert f'<p class="subtitle">{line}</p>' in " ".join((tmp_path / "p.html").read_text().split())


# --- the report: the version line of the description ---------------------------------------


def _render_description(root, config):
    """workflow/report/workflow.rst as Snakemake renders it (its Jinja settings, docutils)."""
    from docutils.core import publish_parts
    from jinja2 import Environment

    class Snakemake:
        pass

    Snakemake.config = config
    text = (root / "workflow" / "report" / "workflow.rst").read_text()
    rst = (
        Environment(trim_blocks=True, lstrip_blocks=True)
        .from_string(text)
        .render(snakemake=Snakemake, categories={}, files={})
    )
    return rst, publish_parts(rst, writer_name="html")["html_body"]


@pytest.mark.filterwarnings('ignore:Argument "writer_name":PendingDeprecationWarning')
def test_report_description_names_the_version_and_commit(root):
    import yaml

    config = with_defaults(yaml.safe_load((root / "config" / "config.yaml").read_text()))
    rst, body = _render_description(root, {**config, "_build": INFO})
    assert (
        'Built with adaptive-inverse 9.8.7 at commit <tt class="docutils literal">abc1234</tt>'
        in body.replace("<code", "<tt").replace("</code>", "</tt>")
    ), rst
    assert "uncommitted" not in body
    _, body = _render_description(root, {**config, "_build": {**INFO, "dirty": True}})
    assert "abc1234</" in body and "(with uncommitted changes)" in body
    _, body = _render_description(root, {**config, "_build": {**INFO, "commit": "unknown"}})
    assert "adaptive-inverse 9.8.7 (commit unknown: not a git checkout)." in " ".join(body.split())
    # without the record (e.g. a config of another workflow) the description still renders
    _, body = _render_description(root, config)
    assert "Where to look" in body and "Built with" not in body


def test_the_workflow_records_the_build_outside_the_study_config(root):
    """common.smk puts version_info() in the config for the description under BUILD_KEY,
    and rule config_used (whose params would rerun the paper) writes the config without it."""
    common = (root / "workflow" / "rules" / "common.smk").read_text()
    assert 'BUILD_KEY = "_build"' in common and "config[BUILD_KEY] = version_info(ROOT)" in common
    rules = (root / "workflow" / "rules" / "paper.smk").read_text()
    used = rules[rules.index("rule config_used:") : rules.index("rule paper:")]
    assert "config=study_config()" in used


@given(st.floats(allow_nan=False, allow_infinity=False, min_value=-1e14, max_value=1e14))
def test_format_number_is_the_value_to_its_digits(x):
    """The text reads back as the value rounded: within half a unit of its 4th significant
    digit, or of the unit for an integer part of 4 digits or more."""
    shown = float(format_number(x))
    if abs(x) >= 1e4:
        assert abs(shown - x) <= 0.5 + 1e-9 * abs(x)
    else:
        assert abs(shown - x) <= 5e-4 * abs(x) * (1 + 1e-9)


HOSTILE = [
    '4th-order <script>alert(document.domain)</script><img src="secret.txt">',
    "![s](secret.txt) [l](javascript:alert(1)) *x* $y$ `c` <!-- c --> &amp; ~~s~~ H~2~O",
    '#read("secret.txt") #image("secret.png") @label <label>',
    "# heading",
    "1. item",
    "- item",
    "x\\y [@cite] ::: --- a|b 'q' \"d\" ^sup^",
]


def _pandoc(markdown: str, to: str = "html") -> str:
    """``markdown`` through the paper's pandoc reader, written as ``to``."""
    import subprocess

    import pypandoc

    proc = subprocess.run(
        [pypandoc.get_pandoc_path(), "-f", paper.READER, "-t", to, "--wrap=none"],
        input=markdown,
        capture_output=True,
        text=True,
        check=True,
    )
    return proc.stdout.strip()


def _pandoc_html(markdown: str) -> str:
    return _pandoc(markdown, "html")


@pytest.mark.parametrize("name", HOSTILE)
def test_a_user_string_reaches_the_paper_as_its_own_text(name):
    """report.markdown_text's defining property: pandoc (the paper's reader) renders it as
    one paragraph of exactly the string's characters, HTML-escaped: no tag, link, image,
    emphasis, math, list or heading."""
    import html

    from adaptive_inverse.pipeline.report import markdown_text

    out = _pandoc_html(markdown_text(name))
    assert out == f"<p>{html.escape(name, quote=False)}</p>"


@given(st.text(st.characters(codec="utf-8", exclude_categories=["Cs", "Zl", "Zp"]), max_size=40))
def test_markdown_text_is_text_for_any_string(name):
    import html

    from adaptive_inverse.pipeline.report import markdown_text

    text = markdown_text(name)
    words = " ".join(text.split())
    if not words:
        return
    out = _pandoc_html(text)
    assert out.startswith("<p>") and out.endswith("</p>"), out
    shown = " ".join(html.unescape(out[3:-4]).split())
    assert shown == " ".join("".join(c if c.isprintable() else " " for c in name).split())


def test_the_report_s_scope_notes_are_text():
    from adaptive_inverse.pipeline.report import scope_as_text

    scope = {
        "loop_name": "a `b <javascript:x>`_",
        "paper_loop": False,
        "calibration": "generic",
        "notes": [{"study": "fidelity", "status": "stepped aside", "why": "loop *a*"}],
    }
    out = scope_as_text(scope)
    assert out["loop_name"] == "a \\`b \\<javascript\\:x\\>\\`\\_"
    assert out["notes"][0]["why"] == "loop \\*a\\*" and out["paper_loop"] is False


@pytest.mark.parametrize("name", HOSTILE)
def test_a_user_string_reaches_the_pdf_source_as_text(name):
    """The PDF's typst source: every character typst reads as code or markup (``#`` starts
    code, ``$`` maths, ``<``/``@`` labels and references, ``*``/``_`` emphasis, brackets
    content) is escaped, so ``#read("secret.txt")`` is printed, never run."""
    from adaptive_inverse.pipeline.report import markdown_text

    out = _pandoc(markdown_text(name), "typst")
    i = 0
    while i < len(out):
        c = out[i]
        if c == "\\":
            i += 2  # an escape and the character it escapes
            continue
        assert c not in "#$<>@*_`[]", (c, out)
        i += 1


def test_the_papers_figures_and_tables_are_numbered_in_order_of_first_mention():
    """Figs. S1-S10 and Tables I-VIII are first named (and placed) in the order of their numbers,
    and each figure the source places is placed once."""
    import re

    source = (Path(__file__).resolve().parents[2] / "paper" / "paper.md").read_text()
    roman = ["I", "II", "III", "IV", "V", "VI", "VII", "VIII", "IX", "X"]
    # a mention in the text, or a figure placed with the catalogue's caption
    figs = [int(a or b) for a, b in re.findall(r'Fig\. S(\d+)|figure\(\s*"figS(\d+)_', source)]
    first = list(dict.fromkeys(figs))
    assert first == sorted(first) == list(range(1, len(first) + 1)), first
    tables = [roman.index(t) + 1 for t in re.findall(r"Table ([IVX]+)\b", source)]
    first = list(dict.fromkeys(tables))
    assert first == sorted(first) == list(range(1, len(first) + 1)), first
    placed = re.findall(r'figure\(\s*"(figS\d+)_', source)
    assert [int(p[4:]) for p in placed] == sorted(int(p[4:]) for p in placed), placed
    assert len(placed) == len(set(placed))
