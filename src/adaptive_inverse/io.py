"""Every file format of the pipeline in one place (NPZ, CSV, JSON, figures).

Outputs are byte-for-byte reproducible: NPZ members carry a fixed timestamp,
JSON keys are sorted, figures are saved without creation dates.
"""
from __future__ import annotations

import contextlib
import io
import json
import logging
import os
import sys
import time
import zipfile
from pathlib import Path

import numpy as np

FIXED_ZIP_TIME = (1980, 1, 1, 0, 0, 0)


def _atomic_target(path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    return path.with_name(path.name + ".part")


def _commit(tmp: Path, path) -> None:
    os.replace(tmp, path)


def save_npz(path, **arrays) -> None:
    """Write arrays to an uncompressed ``.npz`` with fixed member timestamps."""
    tmp = _atomic_target(path)
    with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_STORED) as zf:
        for name in sorted(arrays):
            buf = io.BytesIO()
            np.lib.format.write_array(buf, np.asanyarray(arrays[name]), allow_pickle=False)
            info = zipfile.ZipInfo(name + ".npy", date_time=FIXED_ZIP_TIME)
            info.external_attr = 0o644 << 16
            zf.writestr(info, buf.getvalue())
    _commit(tmp, path)


def load_npz(path) -> dict:
    """Read a ``.npz`` into a plain dict of arrays."""
    with np.load(path, allow_pickle=False) as data:
        return {k: data[k] for k in data.files}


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
    tmp = _atomic_target(path)
    with open(tmp, "w") as fh:
        json.dump(_jsonable(obj), fh, indent=2, sort_keys=True)
        fh.write("\n")
    _commit(tmp, path)


def load_json(path):
    with open(path) as fh:
        return json.load(fh)


def load_model(path) -> tuple[np.ndarray, np.ndarray]:
    """``(B, A)`` of a fitted model written by the ``fit_model`` rule."""
    fit = load_json(path)
    return np.array(fit["B"], float), np.array(fit["A"], float)


def save_csv(path, frame) -> None:
    """Write a pandas DataFrame (no index) with full float precision."""
    tmp = _atomic_target(path)
    frame.to_csv(tmp, index=False, float_format="%.10g", lineterminator="\n")
    _commit(tmp, path)


_NO_DATES = {"pdf": {"CreationDate": None, "ModDate": None, "Producer": None, "Creator": None},
             "png": {"Software": None},
             "svg": {"Date": None, "Creator": None}}


def save_figure(fig, paths) -> None:
    """Save a matplotlib figure to each path (format from the suffix), dateless."""
    for p in ([paths] if isinstance(paths, (str, Path)) else paths):
        p = Path(p)
        fmt = p.suffix.lstrip(".")
        tmp = _atomic_target(p)
        fig.savefig(tmp, format=fmt, metadata=_NO_DATES.get(fmt), dpi=150)
        _commit(tmp, p)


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
            logging.getLogger("adaptive_inverse").info("compute %.3f s", time.perf_counter() - start)
        except BaseException:
            logging.getLogger("adaptive_inverse").exception("step failed")
            raise
        finally:
            sys.stdout, sys.stderr = old_out, old_err
            root.removeHandler(handler)
