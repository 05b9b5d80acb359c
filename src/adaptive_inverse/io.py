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

FIXED_ZIP_TIME = (1980, 1, 1, 0, 0, 0)

#: Members of an identification result (``results/identification/seed*/frf.npz``).
FRF_MEMBERS = ("tracks", "freqs_hz", "H", "variance", "dt")


def corrupt_file(path, problem: str) -> CorruptFileError:
    """The error for an unusable intermediate: its path, the problem and the remedy."""
    return CorruptFileError(
        f"{path}: {problem} -- delete it and run snakemake again (it is "
        "rebuilt), or rerun its rule with --forcerun <rule>"
    )


@contextlib.contextmanager
def atomic_write(path):
    """Yield a unique temporary path beside ``path``; on success flush it to disk and
    rename it to ``path``; on any failure remove it."""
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
    """Write arrays to an uncompressed ``.npz`` with fixed member timestamps."""
    with atomic_write(path) as tmp, zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_STORED) as zf:
        for name in sorted(arrays):
            buf = io.BytesIO()
            np.lib.format.write_array(buf, np.asanyarray(arrays[name]), allow_pickle=False)
            info = zipfile.ZipInfo(name + ".npy", date_time=FIXED_ZIP_TIME)
            info.external_attr = 0o644 << 16
            zf.writestr(info, buf.getvalue())


def load_npz(path, require=(), finite=()) -> dict:
    """Read a ``.npz`` into a plain dict of arrays (:class:`CorruptFileError` if it cannot,
    if a member named in ``require`` is missing, or one named in ``finite`` holds NaN or inf)."""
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
    with atomic_write(path) as tmp, open(tmp, "w") as fh:
        json.dump(_jsonable(obj), fh, indent=2, sort_keys=True)
        fh.write("\n")


def load_json(path):
    """Read a JSON file (:class:`CorruptFileError` naming it if it cannot)."""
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
    """``(B, A)`` of a fitted model written by the ``fit_model`` rule, checked finite."""
    return _model_polys(path, load_json(path))


def load_scenario_fits(path, n_scenarios: int) -> list[dict]:
    """The sensitivity scenarios' fits (``sensitivity_fits``): one record per scenario,
    each with finite ``B``, ``A`` (as arrays) and ``nmp_zero_distance``; an emptied or
    short file is refused with its path, not read as fewer scenarios."""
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
    """Write a pandas DataFrame (no index) with full float precision."""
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
    PNGs with a palette (:func:`_palette_png`)."""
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
    file (and the remedy) if it cannot be read or lacks one (``missing``: the message then;
    default, the missing columns)."""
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
    with its path and the remedy instead of being read as a shorter run."""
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
