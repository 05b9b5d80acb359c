"""The Snakemake report's items: each result table as a small HTML page.

Snakemake's report offers a CSV only as a download; an HTML page is shown in
place.  Kept to the standard library (``csv``, ``html``): the job is one of
the last of the pipeline and should cost nothing but its start-up.
"""

from __future__ import annotations

import csv
import html
from pathlib import Path

from .io import atomic_write

#: Every table of ``results/tables`` the report shows: stem -> (label, caption).
#: The label is the table's name in the paper (``paper/paper.md``); a companion table
#: is named after the table it belongs to (the report lists the labels sorted as text).
TABLES = {
    "fitted_model": (
        "Table I",
        "The fitted model (weighted least squares, Section III-A) next to the true closed loop: "
        "poles and zeros paired root by root, DC gain, bandwidth.",
    ),
    "settling_summary": (
        "Table II",
        "Settling time (samples) of every variant on the main noise seed, with the paper's "
        "numbers and the reductions against the fixed inverse (Section V-C).",
    ),
    "fidelity": (
        "Table III",
        "Fidelity: each behaviour the paper reports, as a metric over the fidelity seeds, "
        "against its acceptance band (data/fidelity_targets.csv).",
    ),
    "sensitivity": (
        "Table IV",
        "Sensitivity: the whole study rerun under each alternative setting (means over the "
        "sensitivity seeds).",
    ),
    "longrun": (
        "Table V",
        "Long runs in blocks: mean settling time and the seeks slower than the ideal + 1 "
        "sample per block, with and without leakage.",
    ),
    "inverse_comparison": (
        "Table VI",
        "The NMP inverses compared: the paper's Taylor inverse (m_T = 0..3), ZPETC, ZMETC and "
        "NPZ-ignore, noise-free on the fitted model and in the seek runs of the sweeps.",
    ),
    "nmp_tracking": (
        "Table VII",
        "The NMP zeros of each adaptive estimate, seek by seek, against the true loop's: "
        "seeks with the true count, more or fewer, and how far the true NMP zeros are from "
        "the estimate's.",
    ),
    "population_summary": (
        "Table VIII",
        "A population of drives: the distribution over the drives of each variant's mean, "
        "steady-state, p90 and worst settling time and of the time saved against the fixed "
        "inverse of the nominal drive's model.",
    ),
    "population": (
        "Table VIII, per drive",
        "A population of drives: each drive's parameters, settling statistics per variant "
        "and the servo-track-writer time saved per 1000 seeks and per surface.",
    ),
    "pivot": (
        "Table IX",
        "The mechanism: the pivot friction's pre-sliding resonance during the identification "
        "and during the seeks, and the seek loop over the identified loop at 100, 1000, 3000 Hz.",
    ),
    "mechanism": (
        "Table IX, per seek",
        "One encoder period of noise-free seeks with the fixed inverse: settling time, and the "
        "largest overshoot and undershoot after the ideal settling time with their samples.",
    ),
    "nmp_zeros": (
        "Table II, NMP zeros",
        "Seeks per number of NMP zeros of the inverse in use, per variant.",
    ),
    "fidelity_per_seed": (
        "Table III, per seed",
        "The fidelity metrics of each noise seed (the rows Table III averages).",
    ),
}

_STYLE = """
body { font-family: system-ui, sans-serif; margin: 1em; color: #222; }
h1 { font-size: 1.1em; } p { max-width: 60em; }
table { border-collapse: collapse; font-size: 0.85em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.5em; }
th { background: #eee; position: sticky; top: 0; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
tr:nth-child(even) td { background: #fafafa; }
"""


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def table_html(csv_path, title: str, caption: str) -> str:
    """A CSV table as a self-contained HTML page with its title and caption."""
    with open(csv_path, newline="") as fh:
        rows = list(csv.reader(fh))
    if not rows:
        raise ValueError(f"{csv_path}: empty table")
    head, body = rows[0], rows[1:]
    out = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{html.escape(title)}</title><style>{_STYLE}</style></head><body>",
        f"<h1>{html.escape(title)}</h1>",
        f"<p>{html.escape(caption)}</p>",
        f"<p><code>{html.escape(Path(csv_path).name)}</code>: {len(body)} rows.</p>",
        "<table><thead><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in head) + "</tr>",
        "</thead><tbody>",
    ]
    for row in body:
        cells = "".join(
            f'<td class="num">{html.escape(c)}</td>'
            if _is_number(c)
            else f"<td>{html.escape(c)}</td>"
            for c in row
        )
        out.append(f"<tr>{cells}</tr>")
    out.append("</tbody></table></body></html>")
    return "\n".join(out) + "\n"


def write_table_html(csv_path, out_path, title: str, caption: str) -> None:
    """Write :func:`table_html` of ``csv_path`` to ``out_path`` (atomically)."""
    text = table_html(csv_path, title, caption)
    with atomic_write(out_path) as tmp:
        Path(tmp).write_text(text)
