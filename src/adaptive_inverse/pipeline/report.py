"""The Snakemake report's items: each result table as a small HTML page.

Snakemake's report offers a CSV only as a download; an HTML page is shown in
place.  Kept to the standard library (``csv``, ``html``, ``math``): the job is
one of the last of the pipeline and should cost nothing but its start-up
(:func:`format_frame` imports pandas only when called).

Numbers are shown to meaningful digits (:func:`format_number`,
:func:`format_column`): integers as integers, other numbers to 4 significant
digits, and floating-point round-off (e.g. ``6.95e-14`` in a column of numbers
of order 1) as ``0``.  Each cell of a page keeps the CSV's full value as its
tooltip; the CSV files themselves are untouched.
"""

from __future__ import annotations

import csv
import html
import math
import numbers
from decimal import ROUND_HALF_UP, Decimal
from pathlib import Path

from ..io import atomic_write

__all__ = [
    "DIGITS",
    "MISSING",
    "ZERO_ABSOLUTE",
    "ZERO_RELATIVE",
    "column_scale",
    "format_column",
    "format_frame",
    "format_number",
    "markdown_text",
    "rst_text",
    "scope_as_text",
    "table_html",
    "write_table_html",
    "zero_level",
]

#: ASCII punctuation: what Markdown (pandoc) and reStructuredText may read as markup.
_PUNCTUATION = frozenset("!\"#$%&'()*+,-./:;<=>?@[\\]^_`{|}~")


def markdown_text(value) -> str:
    """``value`` as literal text in pandoc Markdown: every ASCII punctuation character
    backslash-escaped (pandoc reads ``\\x`` as the character ``x`` for any of them), line
    breaks and other control characters as spaces, runs of white space as one space (four
    leading spaces would make a code block).  The one path by which a user's string
    (a loop's name, a suite loop's description, a scenario's name) reaches the paper: no
    tag, link, image, emphasis or math of it is read as markup.

    Parameters
    ----------
    value
        Any value; its ``str`` is escaped.

    Returns
    -------
    str
        The escaped text, stripped at both ends.
    """
    out = []
    for ch in str(value):
        if ch in _PUNCTUATION:
            out.append("\\" + ch)
        elif ch.isprintable():
            out.append(ch)
        else:
            out.append(" ")
    return " ".join("".join(out).split())


def rst_text(value) -> str:
    """``value`` as literal text in reStructuredText (the Snakemake report's description):
    punctuation backslash-escaped, control characters as spaces (:func:`markdown_text`'s
    text, runs of white space as one space).

    Parameters
    ----------
    value
        Any value; its ``str`` is escaped.

    Returns
    -------
    str
        The escaped text.
    """
    return markdown_text(value)


def scope_as_text(scope: dict) -> dict:
    """A study scope's record (:meth:`.scope.StudyScope.to_json`) for the report's
    description: the loop's name and each note's words as reStructuredText text.

    Parameters
    ----------
    scope : dict
        The record: ``loop_name``, ``notes`` (a list of dicts; none if absent) and the
        other keys, which are kept as they are.

    Returns
    -------
    dict
        A copy with ``loop_name`` and every value of every note through :func:`rst_text`.
    """
    out = dict(scope)
    out["loop_name"] = rst_text(scope["loop_name"])
    out["notes"] = [{k: rst_text(v) for k, v in note.items()} for note in scope.get("notes", [])]
    return out


#: Significant digits of a number that is not an integer.
DIGITS = 4

#: A number at most this fraction of its column's largest magnitude is round-off: shown as 0.
ZERO_RELATIVE = 1e-9

#: A number at most this large is round-off in any column: shown as 0.  The study's
#: quantities are in units of order 1 (tracks, samples, radians, seconds); double-precision
#: round-off of such numbers is ~1e-16 times the terms summed, and the smallest real
#: values in the tables are far above it (e.g. ZMETC's final error, 7e-07 track).
ZERO_ABSOLUTE = 1e-12

#: A missing value (an empty CSV cell, NaN, None).
MISSING = "\u2013"


def _as_number(value) -> int | float | None:
    """``value`` as an ``int`` or ``float``, or None if it is not a number (text,
    booleans, None).  Numeric text (a CSV cell) counts: ``"12"`` is an int,
    ``"12.0"`` and ``"nan"`` are floats."""
    if isinstance(value, bool) or value is None:
        return None
    if isinstance(value, str):
        text = value.strip()
        try:
            return int(text)
        except ValueError:
            pass
        try:
            return float(text)
        except ValueError:
            return None
    if isinstance(value, numbers.Integral):  # int, numpy integers
        return int(value)
    if isinstance(value, numbers.Real):  # float, numpy floats
        return float(value)
    return None


def _is_missing(value) -> bool:
    """None, NaN (also as text: a CSV cell ``nan``), pandas' NA and NaT, empty text."""
    if value is None or type(value).__name__ in ("NAType", "NaTType"):
        return True
    if isinstance(value, str) and value.strip() == "":
        return True
    num = _as_number(value)
    return isinstance(num, float) and math.isnan(num)


def column_scale(values) -> float:
    """The largest finite magnitude among the numbers of ``values`` (0 if none).

    Parameters
    ----------
    values : iterable
        A column's cells: numbers (Python or numpy) or CSV text; text that is not a number,
        booleans, None, NaN and infinities are left out.

    Returns
    -------
    float or int
        The largest magnitude (an int when it is an integer cell's), ``0.0`` if none.
    """
    mags = [abs(n) for n in map(_as_number, values) if n is not None and math.isfinite(n)]
    return max(mags, default=0.0)


def zero_level(values) -> float:
    """The magnitude at or below which a number of ``values`` (a column) is round-off:
    :data:`ZERO_RELATIVE` of the column's largest magnitude, at least :data:`ZERO_ABSOLUTE`.

    Parameters
    ----------
    values : iterable
        A column's cells, as for :func:`column_scale`.

    Returns
    -------
    float
        The round-off level.
    """
    return max(ZERO_RELATIVE * column_scale(values), ZERO_ABSOLUTE)


def format_number(value, digits: int = DIGITS, zero: float = 0.0) -> str:
    """One table cell as text, to meaningful digits.

    Integers print in full (``12345``); other numbers to ``digits`` significant digits,
    rounding half away from zero the number as written (``4.800265988`` ->
    ``4.8``, ``-1.1945`` -> ``-1.195``, ``0.000123456`` -> ``0.0001235``), to
    the unit below ``1e15`` when their integer part already has ``digits``
    digits or more (``123456.7`` -> ``123457``, never ``1.235e+05``); ``-0``
    as ``0``; infinities as ``inf`` and ``-inf``.

    Parameters
    ----------
    value
        A number (Python or numpy) or a CSV cell's text (``"12"`` is an integer,
        ``"12.0"`` a float).  NaN (also as text), None, pandas' NA and NaT and empty text
        print :data:`MISSING`; other text and booleans print unchanged (as ``str``).
    digits : int
        Significant digits of a number that is not an integer.
    zero : float
        The round-off level: a number of magnitude at most ``zero`` prints ``0``
        (:func:`format_column` passes its column's :func:`zero_level`, so that
        ``6.95e-14`` in a column reaching ``4.8`` prints ``0``).

    Returns
    -------
    str
        The cell's text.
    """
    if _is_missing(value):
        return MISSING
    num = _as_number(value)
    if num is None:
        return str(value)
    if isinstance(num, int):
        return str(num)
    if math.isinf(num):
        return "inf" if num > 0 else "-inf"
    if abs(num) <= zero:  # also 0 and -0
        return "0"
    # rounded as written (the shortest text of the float), half away from zero: the
    # paper's -1.1945 is -1.195, not -1.194 as its binary value would round
    written = Decimal(repr(num))
    if 10**digits <= abs(num) < 1e15:  # an integer part of digits digits or more
        return str(written.quantize(Decimal(1), rounding=ROUND_HALF_UP))
    step = Decimal(1).scaleb(written.adjusted() - digits + 1)
    rounded = float(written.quantize(step, rounding=ROUND_HALF_UP))
    text = f"{rounded:.{digits}g}"  # exact: rounded has digits significant digits
    if "e+" in text and abs(rounded) < 1e15:  # 9999.6 -> 10000, not 1e+04
        text = f"{rounded:.0f}"
    return text


def format_column(values, digits: int = DIGITS, zero: float | None = None) -> list[str]:
    """A column's cells as text (:func:`format_number`); round-off (magnitude at most
    ``zero``, by default the column's own :func:`zero_level`) prints ``0``.

    Parameters
    ----------
    values : iterable
        The column's cells (numbers or CSV text).
    digits : int
        Significant digits of the numbers that are not integers.
    zero : float, optional
        The round-off level; default the column's :func:`zero_level`.

    Returns
    -------
    list of str
        One text per cell, in order.
    """
    values = list(values)
    zero = zero_level(values) if zero is None else zero
    return [format_number(v, digits, zero) for v in values]


def format_frame(frame, digits: int | dict = DIGITS, zero: float | dict | None = None):
    """A copy of a pandas DataFrame with its numbers as text, column by column
    (:func:`format_column`), for a table in a page or in the paper.

    Missing values stay missing (``None``) so that the caller's own missing-value mark
    applies (e.g. ``to_markdown(missingval=...)``); the index is left as it is.

    Parameters
    ----------
    frame : pandas.DataFrame
        The table (not changed).
    digits : int or dict
        Significant digits, for every column or per column name (a dict; the columns it
        leaves out get :data:`DIGITS`).
    zero : float or dict, optional
        The round-off level (:func:`format_column`), likewise for every column or per
        column name (by default, and for the columns a dict leaves out, each column's
        :func:`zero_level`).

    Returns
    -------
    pandas.DataFrame
        The copy, of dtype object: text, and None for the missing values.
    """
    out = frame.astype(object).copy()
    for i, name in enumerate(frame.columns):
        nd = digits.get(name, DIGITS) if isinstance(digits, dict) else digits
        nz = zero.get(name) if isinstance(zero, dict) else zero
        col = frame.iloc[:, i].tolist()
        text = format_column(col, nd, nz)
        out.iloc[:, i] = [None if _is_missing(v) else t for v, t in zip(col, text, strict=True)]
    return out


_STYLE = """
body { font-family: system-ui, sans-serif; margin: 1em; color: #222; }
h1 { font-size: 1.1em; } p { max-width: 60em; }
div.table { overflow-x: auto; max-width: 100%; }
table { border-collapse: collapse; font-size: 0.85em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.5em; }
th { background: #eee; position: sticky; top: 0; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
tr:nth-child(even) td { background: #fafafa; }
"""


def table_html(csv_path, title: str, caption: str, digits: int = DIGITS) -> str:
    """A CSV table as a self-contained HTML page with its title and caption.

    Numbers are shown by :func:`format_column` (each cell's tooltip holds the
    CSV's own text); the page says where the full values are.

    Parameters
    ----------
    csv_path : str or Path
        The table (its first row the header).
    title : str
        The page's title and heading (HTML-escaped).
    caption : str
        The paragraph under the heading (HTML-escaped).
    digits : int
        Significant digits of the numbers that are not integers.

    Returns
    -------
    str
        The page.

    Raises
    ------
    ValueError
        When the CSV has no rows at all (not even a header).
    """
    with open(csv_path, newline="") as fh:
        rows = list(csv.reader(fh))
    if not rows:
        raise ValueError(f"{csv_path}: empty table")
    head, body = rows[0], rows[1:]
    width = max([len(head), *map(len, body)])
    columns = [[row[j] if j < len(row) else "" for row in body] for j in range(width)]
    shown = [format_column(col, digits) for col in columns]
    out = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{html.escape(title)}</title><style>{_STYLE}</style></head><body>",
        f"<h1>{html.escape(title)}</h1>",
        f"<p>{html.escape(caption)}</p>",
        f"<p><code>{html.escape(Path(csv_path).name)}</code>: {len(body)} rows; numbers "
        f"to {digits} significant digits (hover over a cell for the full value).</p>",
        '<div class="table"><table><thead><tr>'
        # a snake_case head may break after an underscore: narrower number columns
        + "".join(f"<th>{html.escape(h).replace('_', '_<wbr>')}</th>" for h in head)
        + "</tr>",
        "</thead><tbody>",
    ]
    for i, row in enumerate(body):
        cells = []
        for j, raw in enumerate(row):
            text = html.escape(shown[j][i])
            if _as_number(raw) is None or raw.strip() == "":
                cells.append(f"<td>{html.escape(raw)}</td>")
            elif text == html.escape(raw):
                cells.append(f'<td class="num">{text}</td>')
            else:
                cells.append(f'<td class="num" title="{html.escape(raw)}">{text}</td>')
        out.append(f"<tr>{''.join(cells)}</tr>")
    out.append("</tbody></table></div></body></html>")
    return "\n".join(out) + "\n"


def write_table_html(csv_path, out_path, title: str, caption: str) -> None:
    """Write :func:`table_html` of ``csv_path`` to ``out_path`` (atomically).

    Parameters
    ----------
    csv_path : str or Path
        The table.
    out_path : str or Path
        The HTML page to write (:func:`adaptive_inverse.io.atomic_write`).
    title, caption : str
        As for :func:`table_html` (numbers to :data:`DIGITS` digits).
    """
    text = table_html(csv_path, title, caption)
    with atomic_write(out_path) as tmp:
        Path(tmp).write_text(text)
