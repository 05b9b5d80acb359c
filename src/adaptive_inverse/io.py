"""Every file format of the pipeline in one place (NPZ, CSV, JSON, figures).

Outputs are byte-for-byte reproducible: NPZ members carry a fixed timestamp,
JSON keys are sorted, figures are saved without creation dates.  Every file
is written to a unique temporary file beside it, flushed to disk and renamed
into place, so a failed or interrupted step leaves nothing half-written.
Every loader names the file and the remedy when it cannot read it.
"""

from __future__ import annotations

import contextlib
import io
import json
import logging
import os
import sys
import tempfile
import time
import zipfile
from pathlib import Path

import numpy as np

from .errors import CorruptFileError, StudyError

__all__ = [
    "FIXED_ZIP_TIME",
    "FRF_MEMBERS",
    "CorruptFileError",
    "atomic_write",
    "corrupt_file",
    "damaged_results",
    "load_json",
    "load_model",
    "load_npz",
    "load_scenario_fits",
    "log_to",
    "read_csv_with",
    "read_seek_table",
    "save_csv",
    "save_figure",
    "save_json",
    "save_npz",
]

FIXED_ZIP_TIME = (1980, 1, 1, 0, 0, 0)

#: Members of an identification result (``results/identification/seed*/frf.npz``).
FRF_MEMBERS = ("tracks", "freqs_hz", "H", "variance", "dt")


def corrupt_file(path, problem: str) -> CorruptFileError:
    """The error for an unusable intermediate: its path, the problem and the remedy.

    Parameters
    ----------
    path : str or Path
        The file that cannot be used (named first in the message).
    problem : str
        What is wrong with it (``"missing"``, ``"an empty .npz"``, ...).

    Returns
    -------
    CorruptFileError
        The error, not raised: its message is ``"<path>: <problem> -- delete it and run
        snakemake again ..."``, the remedy of a rebuilt intermediate.
    """
    return CorruptFileError(
        f"{path}: {problem} -- delete it and run snakemake again (it is "
        "rebuilt), or rerun its rule with --forcerun <rule>"
    )


@contextlib.contextmanager
def atomic_write(path):
    """Yield a unique temporary path beside ``path``; on success flush it to disk and
    rename it to ``path``; on any failure remove it.

    Parameters
    ----------
    path : str or Path
        The file to write. Its directory is created if missing; the temporary file is
        ``.<name>.<random>.part`` in that directory, so the rename stays on one file
        system. The file is left with mode ``0o644``.

    Yields
    ------
    Path
        The temporary file to write to (it exists, empty, when the block starts).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".part")
    os.close(fd)
    tmp = Path(tmp)
    try:
        yield tmp
        fd = os.open(tmp, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def save_npz(path, **arrays) -> None:
    """Write arrays to an uncompressed ``.npz`` with fixed member timestamps.

    The members are written in sorted order, each dated :data:`FIXED_ZIP_TIME` with mode
    ``0o644``, so the same arrays give the same bytes (written by :func:`atomic_write`).

    Parameters
    ----------
    path : str or Path
        The ``.npz`` file to write.
    **arrays : array_like
        The members, by name (member ``<name>.npy``); object arrays are refused (no
        pickles).
    """
    with atomic_write(path) as tmp, zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_STORED) as zf:
        for name in sorted(arrays):
            buf = io.BytesIO()
            np.lib.format.write_array(buf, np.asanyarray(arrays[name]), allow_pickle=False)
            info = zipfile.ZipInfo(name + ".npy", date_time=FIXED_ZIP_TIME)
            info.external_attr = 0o644 << 16
            zf.writestr(info, buf.getvalue())


def load_npz(path, require=(), finite=()) -> dict:
    """Read a ``.npz`` into a plain dict of arrays (:class:`CorruptFileError` if it cannot,
    if a member named in ``require`` is missing, or one named in ``finite`` holds NaN or inf).

    Parameters
    ----------
    path : str or Path
        The ``.npz`` file (read without pickles).
    require : iterable of str
        Members that must be present.
    finite : iterable of str
        Members that must be present and, if of a float or complex dtype, hold no NaN or
        inf (members of other dtypes are only checked to be present).

    Returns
    -------
    dict
        ``{member name: numpy.ndarray}`` of every member of the file.

    Raises
    ------
    CorruptFileError
        If the file is missing, not a readable ``.npz``, holds no member, lacks a member
        named in ``require`` or ``finite``, or a ``finite`` member is not finite.
    """
    try:
        with np.load(path, allow_pickle=False) as data:
            out = {k: data[k] for k in data.files}
    except FileNotFoundError:
        raise corrupt_file(path, "missing") from None
    except (OSError, ValueError, EOFError, zipfile.BadZipFile, KeyError) as exc:
        raise corrupt_file(path, f"not a readable .npz ({type(exc).__name__}: {exc})") from None
    if not out:
        raise corrupt_file(path, "an empty .npz")
    missing = [name for name in (*require, *finite) if name not in out]
    if missing:
        raise corrupt_file(path, f"missing member(s) {', '.join(missing)}")
    bad = [
        name
        for name in finite
        if out[name].dtype.kind in "fc" and not np.all(np.isfinite(out[name]))
    ]
    if bad:
        raise corrupt_file(path, f"non-finite values in {', '.join(bad)}")
    return out


def _jsonable(obj):
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, (np.floating,)):
        return float(obj)
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (np.bool_,)):
        return bool(obj)
    if isinstance(obj, complex):
        return {"re": obj.real, "im": obj.imag}
    return obj


def save_json(path, obj) -> None:
    """Write ``obj`` as JSON: keys sorted, indented by 2, a final newline.

    NumPy arrays and scalars are written as lists and plain numbers, tuples as lists,
    dictionary keys as strings and a complex number as ``{"re": ..., "im": ...}``.

    Parameters
    ----------
    path : str or Path
        The file to write (by :func:`atomic_write`).
    obj : object
        What to write: dicts, lists, tuples, numbers, strings, None, NumPy arrays and
        scalars, nested.
    """
    with atomic_write(path) as tmp, open(tmp, "w") as fh:
        json.dump(_jsonable(obj), fh, indent=2, sort_keys=True)
        fh.write("\n")


def load_json(path):
    """Read a JSON file (:class:`CorruptFileError` naming it if it cannot).

    Parameters
    ----------
    path : str or Path
        The JSON file.

    Returns
    -------
    object
        The parsed content (dicts, lists, numbers, strings, None).

    Raises
    ------
    CorruptFileError
        If the file is missing, is not valid JSON (the message gives the line and
        column) or cannot be read.
    """
    try:
        with open(path) as fh:
            return json.load(fh)
    except FileNotFoundError:
        raise corrupt_file(path, "missing") from None
    except json.JSONDecodeError as exc:
        raise corrupt_file(
            path, f"not valid JSON (line {exc.lineno}, column {exc.colno}: {exc.msg})"
        ) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise corrupt_file(path, f"cannot be read ({exc})") from None


def _model_polys(path, fit, what: str = "") -> tuple[np.ndarray, np.ndarray]:
    """``(B, A)`` of one fitted model's JSON record, checked finite and non-empty."""
    try:
        B, A = np.array(fit["B"], float), np.array(fit["A"], float)
    except (KeyError, TypeError, ValueError) as exc:
        raise corrupt_file(
            path, f"{what}not a fitted model ({type(exc).__name__}: {exc})"
        ) from None
    if not (
        B.ndim == A.ndim == 1
        and B.size
        and A.size
        and np.all(np.isfinite(B))
        and np.all(np.isfinite(A))
    ):
        raise corrupt_file(path, f"{what}the fitted model's coefficients are empty or not finite")
    return B, A


def load_model(path) -> tuple[np.ndarray, np.ndarray]:
    """``(B, A)`` of a fitted model written by the ``fit_model`` rule, checked finite.

    Parameters
    ----------
    path : str or Path
        The model's JSON file (keys ``B`` and ``A``: the numerator and denominator
        coefficients of the discrete-time model).

    Returns
    -------
    B, A : numpy.ndarray
        The numerator and denominator coefficients (1-D float arrays).

    Raises
    ------
    CorruptFileError
        If the file cannot be read (:func:`load_json`), lacks ``B`` or ``A``, or their
        coefficients are not 1-D, are empty or are not finite.
    """
    return _model_polys(path, load_json(path))


def load_scenario_fits(path, n_scenarios: int) -> list[dict]:
    """The sensitivity scenarios' fits (``sensitivity_fits``): one record per scenario,
    each with finite ``B``, ``A`` (as arrays) and ``nmp_zero_distance``; an emptied or
    short file is refused with its path, not read as fewer scenarios.

    Parameters
    ----------
    path : str or Path
        The JSON file written by the ``sensitivity_fits`` rule (a list of records).
    n_scenarios : int
        How many records it must hold (one per sensitivity scenario).

    Returns
    -------
    list of dict
        Per scenario, in the file's order: ``{"B": ndarray, "A": ndarray,
        "nmp_zero_distance": float}``.

    Raises
    ------
    CorruptFileError
        If the file cannot be read, is not a list of ``n_scenarios`` records, or a record
        lacks finite non-empty ``B``, ``A`` or a numeric ``nmp_zero_distance``.
    """
    fits = load_json(path)
    if not isinstance(fits, list) or len(fits) != n_scenarios:
        got = f"{len(fits)} records" if isinstance(fits, list) else type(fits).__name__
        raise corrupt_file(path, f"holds {got}, not the {n_scenarios} scenarios' fits")
    out = []
    for k, fit in enumerate(fits):
        B, A = _model_polys(path, fit, f"scenario {k}: ")
        distance = fit.get("nmp_zero_distance") if isinstance(fit, dict) else None
        if not isinstance(distance, (int, float)):
            raise corrupt_file(path, f"scenario {k}: no nmp_zero_distance")
        out.append({"B": B, "A": A, "nmp_zero_distance": float(distance)})
    return out


def save_csv(path, frame) -> None:
    """Write a pandas DataFrame (no index) with full float precision.

    Floats are written with 10 significant digits (``%.10g``), with Unix line ends.

    Parameters
    ----------
    path : str or Path
        The CSV file to write (by :func:`atomic_write`).
    frame : pandas.DataFrame
        The table; its index is not written.
    """
    with atomic_write(path) as tmp:
        frame.to_csv(tmp, index=False, float_format="%.10g", lineterminator="\n")


_NO_DATES = {
    "pdf": {"CreationDate": None, "ModDate": None, "Producer": None, "Creator": None},
    "png": {"Software": None},
    "svg": {"Date": None, "Creator": None},
}


def _palette_png(path) -> None:
    """Rewrite a PNG with a 256-colour palette (no dithering).

    A line plot has few colours: this keeps it visually unchanged at about a
    third of the bytes, which keeps the paper's HTML (figures embedded) under
    the 2 MB that Chromium allows a data URL, as the Snakemake report's frame
    needs it.
    """
    from PIL import Image

    with Image.open(path) as im:
        flat = im.convert("RGB")
    palette = flat.quantize(colors=256, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
    palette.save(path, format="PNG", optimize=True)


def save_figure(fig, paths) -> None:
    """Save a matplotlib figure to each path (format from the suffix), dateless;
    PNGs with a palette (:func:`_palette_png`).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure to save (at 150 dpi; the creation date and software metadata of PDF,
        PNG and SVG files are left out).
    paths : str, Path or iterable of them
        One file or several (e.g. ``[pdf, png]``), each written by :func:`atomic_write`.
    """
    for p in [paths] if isinstance(paths, (str, Path)) else paths:
        p = Path(p)
        fmt = p.suffix.lstrip(".")
        with atomic_write(p) as tmp:
            fig.savefig(tmp, format=fmt, metadata=_NO_DATES.get(fmt), dpi=150)
            if fmt == "png":
                _palette_png(tmp)


@contextlib.contextmanager
def log_to(path):
    """Send ``logging`` (INFO), stdout and stderr of a pipeline step to ``path``.

    The last line of a successful step is ``compute <seconds> s``: the time
    spent inside the block, i.e. the step's work without the interpreter's
    start-up and imports (``benchmarks/bench_pipeline.py`` sums these).

    Parameters
    ----------
    path : str, Path or None
        The step's log file (its directory is created; the file is overwritten). None
        redirects nothing: the block runs with the package's logger as it is, no
        ``compute`` line is logged and exceptions pass through unchanged.

    Yields
    ------
    logging.Logger
        The ``adaptive_inverse`` logger.

    Raises
    ------
    SystemExit
        If the block raises a :class:`StudyError` (``path`` given): its type and message
        are logged (no traceback) and are the exit message. Any other exception is logged
        with its traceback and re-raised.
    """
    if path is None:
        yield logging.getLogger("adaptive_inverse")
        return
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w") as fh:
        handler = logging.StreamHandler(fh)
        handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(message)s"))
        root = logging.getLogger()
        root.addHandler(handler)
        root.setLevel(logging.INFO)
        old_out, old_err = sys.stdout, sys.stderr
        sys.stdout = sys.stderr = fh
        start = time.perf_counter()
        try:
            yield logging.getLogger("adaptive_inverse")
            logging.getLogger("adaptive_inverse").info(
                "compute %.3f s", time.perf_counter() - start
            )
        except StudyError as exc:
            # an expected failure: its message says what to do, a traceback would only hide it
            logging.getLogger("adaptive_inverse").error("%s: %s", type(exc).__name__, exc)
            raise SystemExit(f"{type(exc).__name__}: {exc}") from None
        except BaseException:
            logging.getLogger("adaptive_inverse").exception("step failed")
            raise
        finally:
            sys.stdout, sys.stderr = old_out, old_err
            root.removeHandler(handler)


def read_csv_with(path, columns, missing: str | None = None):
    """An intermediate CSV with at least ``columns``: :class:`CorruptFileError` naming the
    file (and the remedy) if it cannot be read or lacks one.

    Parameters
    ----------
    path : str or Path
        The CSV file.
    columns : iterable of str
        The columns it must have (others are kept).
    missing : str or None
        The problem the error states when a column is missing; default (None): the
        missing columns.

    Returns
    -------
    pandas.DataFrame
        The whole table.

    Raises
    ------
    CorruptFileError
        If pandas cannot read the file (an ``OSError`` or ``ValueError``, a missing file
        included) or a column of ``columns`` is missing.
    """
    import pandas as pd

    try:
        frame = pd.read_csv(path)
    except (OSError, ValueError) as exc:
        raise corrupt_file(path, f"not a readable CSV ({exc})") from exc
    if not set(columns) <= set(frame.columns):
        lost = sorted(set(columns) - set(frame.columns))
        raise corrupt_file(path, missing or f"missing columns {lost}")
    return frame


def read_seek_table(path, n_seeks: int):
    """A per-seek table (``results/seeks/{variant}.csv``), checked whole: seeks
    ``1..n_seeks`` in order, each with its settling time.  A truncated table is refused
    with its path and the remedy instead of being read as a shorter run.

    Parameters
    ----------
    path : str or Path
        The per-seek CSV (columns ``seek`` and ``settling_time`` at least).
    n_seeks : int
        The run's number of seeks: the ``seek`` column must be exactly ``1..n_seeks``.

    Returns
    -------
    pandas.DataFrame
        The table, one row per seek.

    Raises
    ------
    CorruptFileError
        If it cannot be read (:func:`read_csv_with`), lacks ``seek`` or
        ``settling_time``, or its ``seek`` column is not ``1..n_seeks`` in order.
    """
    frame = read_csv_with(
        path,
        {"seek", "settling_time"},
        "not a per-seek table (no seek and settling_time columns)",
    )
    if not np.array_equal(frame.seek.to_numpy(), np.arange(1, n_seeks + 1)):
        raise corrupt_file(
            path, f"holds {len(frame)} rows; the run has seeks 1..{n_seeks}, one row each"
        )
    return frame


def damaged_results(root) -> list[str]:
    """Intermediates under ``root`` that cannot be what they claim: an ``.npz`` whose zip
    directory is unreadable (a truncated file), a ``.json`` that does not parse, a ``.csv``
    that is not a file.

    Cheap (no member is read), so the workflow runs it before every DAG: a file
    truncated behind Snakemake's back, with its modification time restored, is
    reported instead of being trusted as up to date.

    Parameters
    ----------
    root : str or Path
        The directory searched recursively (``results/``); if it is not a directory,
        nothing is reported.

    Returns
    -------
    list of str
        One :func:`corrupt_file` message per damaged file (the ``.npz``, then the
        ``.json``, then the ``.csv`` files, each sorted by path); empty if none.
    """
    lines = []
    root = Path(root)
    if not root.is_dir():
        return lines
    for path in sorted(root.rglob("*.npz")):
        try:
            with zipfile.ZipFile(path) as zf:
                if not zf.namelist():
                    raise zipfile.BadZipFile("no members")
        except (zipfile.BadZipFile, OSError, EOFError) as exc:
            lines.append(str(corrupt_file(path, f"damaged ({exc})")))
    for path in sorted(root.rglob("*.json")):
        try:
            json.loads(path.read_text())
        except (json.JSONDecodeError, OSError, UnicodeDecodeError) as exc:
            lines.append(str(corrupt_file(path, f"damaged ({exc})")))
    for path in sorted(root.rglob("*.csv")):
        if not path.is_file():  # e.g. a directory where a table belongs
            lines.append(str(corrupt_file(path, "not a file")))
    return lines
