"""A closed loop from a file: the servo loop the synthetic STW is built on.

Two JSON layouts are read:

* ``{"num": [...], "den": [...], "dt": <seconds>}`` -- coefficients in
  descending powers of ``z`` (the convention of python-control and
  ``scipy.signal``), any order;
* the factored layout of ``data/paper_model.json`` (eq. 10 as printed):
  ``gain``, ``numerator_factors``, ``denominator_factors``,
  ``sample_time_s``.

Either may carry ``"stated": {"dc_gain": g}``: the DC gain the (rounded)
coefficients stand for -- the paper's text says eq. (10) has unity DC gain
while its printed coefficients give 0.98379 -- and an optional ``"name"``.

Everything is checked before any work starts, with messages that name the
file and say what was found and how to fix it: valid JSON with the keys
above, finite real coefficients, a positive sample time, a nonzero
denominator, a strictly proper loop (a sampled loop has at least one sample
of delay), stability.  The DC gain is reported; it is changed only when the
file states another value or normalisation is asked for explicitly.

Kept free of heavy imports (numpy only): the workflow loads the loop while
it builds the DAG, to check every frequency of the config against the
loop's Nyquist frequency.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from functools import reduce
from pathlib import Path

import numpy as np

from ..errors import LoopFileError
from ..method.polynomials import is_nmp

__all__ = [
    "MAX_FILE_BYTES",
    "MAX_NAME",
    "MAX_ORDER",
    "PACKAGE_DATA",
    "STATED_DC_TOL",
    "ClosedLoop",
    "LoopFileError",
    "find_loop_file",
    "load_closed_loop",
    "write_closed_loop",
]


@dataclass(frozen=True)
class ClosedLoop:
    """A discrete-time SISO closed loop ``H = num/den``.

    Made by :func:`load_closed_loop`, which checks the file; constructing one directly
    checks nothing (``den`` is taken as given: monic, stable, strictly proper).

    Attributes
    ----------
    num, den : ndarray
        Coefficients in descending powers of ``z``; ``den`` monic, no leading zeros.
    dt : float
        Sample time ``T`` (s).
    name : str
        What the loop is (from the file's ``name``, else the file name); default
        ``"closed loop"``.
    dc_gain_file : float
        ``H(1)`` of the coefficients as written in the file (default 1).
    dc_scale : float
        Factor applied to ``num`` (1, the default, when the DC gain was kept).
    """

    num: np.ndarray
    den: np.ndarray
    dt: float
    name: str = "closed loop"
    dc_gain_file: float = 1.0
    dc_scale: float = 1.0

    @property
    def order(self) -> int:
        """``n``, the number of poles."""
        return self.den.size - 1

    @property
    def n_zeros(self) -> int:
        """``m``, the number of zeros."""
        return self.num.size - 1

    @property
    def relative_degree(self) -> int:
        """``n - m``, the delay of the loop's impulse response (samples)."""
        return self.order - self.n_zeros

    @property
    def nyquist_hz(self) -> float:
        """``1/(2T)`` (Hz)."""
        return 0.5 / self.dt

    @property
    def dc_gain(self) -> float:
        """``H(1)`` of the loop as used (after any rescaling)."""
        return float(np.polyval(self.num, 1.0) / np.polyval(self.den, 1.0))

    def poles(self) -> np.ndarray:
        """Roots of ``den`` (of the expanded polynomial)."""
        return np.roots(self.den)

    def zeros(self) -> np.ndarray:
        """Roots of ``num``."""
        return np.roots(self.num)

    def nmp_zeros(self) -> np.ndarray:
        """Zeros outside the unit circle."""
        z = self.zeros()
        return z[is_nmp(z)]

    def tf(self):
        """The loop as a ``control.TransferFunction``."""
        from ..method.libraries import python_control

        control = python_control()

        return control.tf(self.num, self.den, self.dt)

    def to_json(self) -> dict:
        """The ``num``/``den``/``dt`` layout of this loop (as used, after any rescaling)."""
        return {
            "name": self.name,
            "num": self.num.tolist(),
            "den": self.den.tolist(),
            "dt": self.dt,
        }


def _fail(path, problem: str, fix: str = ""):
    raise LoopFileError(f"plant.model_file {path}: {problem}" + (f" -- {fix}" if fix else ""))


def _coefficients(path, key, value) -> np.ndarray:
    if not isinstance(value, list) or not value:
        _fail(
            path,
            f"'{key}' must be a non-empty list of numbers, found {type(value).__name__}"
            f" {json.dumps(value)[:60]}",
        )
    for c in value:
        if isinstance(c, bool) or not isinstance(c, (int, float)):
            _fail(
                path,
                f"'{key}' holds {json.dumps(c)[:40]}, not a real number",
                "write every coefficient as a JSON number",
            )
    arr = np.array(value, float)
    if not np.all(np.isfinite(arr)):
        bad = [v for v in value if not math.isfinite(v)]
        _fail(
            path,
            f"'{key}' holds non-finite coefficient(s) {bad}",
            "every coefficient must be finite",
        )
    return arr


def _factored(path, data) -> tuple[np.ndarray, np.ndarray, float, np.ndarray]:
    """``(num, den, dt, poles)``: the poles from each denominator factor (accurate where
    the expanded polynomial's roots are not: repeated poles)."""
    gain = data["gain"]
    if isinstance(gain, bool) or not isinstance(gain, (int, float)) or not math.isfinite(gain):
        _fail(path, f"'gain' must be a finite number, found {json.dumps(gain)}")
    factors = {}
    for key in ("numerator_factors", "denominator_factors"):
        value = data[key]
        if not isinstance(value, list) or not value:
            _fail(path, f"'{key}' must be a non-empty list of coefficient lists")
        factors[key] = [_coefficients(path, f"{key}[{i}]", f) for i, f in enumerate(value)]
    num = gain * reduce(np.convolve, factors["numerator_factors"])
    den = reduce(np.convolve, factors["denominator_factors"])
    poles = np.concatenate([np.roots(f) for f in factors["denominator_factors"]])
    return num, den, data["sample_time_s"], poles


#: How far a file's ``stated.dc_gain`` may be from its coefficients' H(1) (eq. (10)'s
#: printed coefficients give 0.98379 against the stated 1: 1.6 %).
STATED_DC_TOL = 0.1
#: The highest loop order accepted (poles).
MAX_ORDER = 40
#: The largest loop file read (bytes).
MAX_FILE_BYTES = 1_000_000
#: The longest loop name (it titles the paper's tables and figures).
MAX_NAME = 120

_LAYOUTS = {
    "num/den": ("num", "den", "dt"),
    "factored": ("gain", "numerator_factors", "denominator_factors", "sample_time_s"),
}


def _trim(path, key, p) -> np.ndarray:
    nz = np.flatnonzero(p != 0.0)
    if nz.size == 0:
        _fail(path, f"'{key}' is identically zero")
    return p[nz[0] :]


#: The loops shipped with the package (``data/`` of a source checkout).
PACKAGE_DATA = Path(__file__).resolve().parents[1] / "data"


def find_loop_file(path, *roots) -> str:
    """``plant.model_file`` as the path to read.

    Nothing is read or checked here: a path found nowhere is returned as given,
    so that :func:`load_closed_loop` names it.

    Parameters
    ----------
    path : path-like
        The configured path.  An absolute path, or a relative one that exists
        in the working directory, is returned unchanged.
    *roots : path-like
        Directories in which a relative path not in the working directory is
        looked up, in turn: the workflow's own directory when it runs as a
        Snakemake module from another directory (so that a deployed config's
        ``data/paper_model.json`` names the loop shipped with the workflow),
        or the package (:data:`PACKAGE_DATA`'s parent) for the API.

    Returns
    -------
    str
        The path to read.  A path found under a root stays relative when it
        lies inside the working directory (as the pipeline's rules name it);
        elsewhere it is absolute.
    """
    path = Path(path)
    if path.is_absolute() or path.exists():
        return str(path)
    for root in roots:
        candidate = Path(root) / path
        if candidate.exists():
            try:
                return str(candidate.resolve().relative_to(Path.cwd().resolve()))
            except ValueError:
                return str(candidate.resolve())
    return str(path)


def load_closed_loop(path, normalise_dc: bool = False, honour_stated: bool = True) -> ClosedLoop:
    """Read and check a closed-loop file (see the module docstring).

    Parameters
    ----------
    path : path-like
        The JSON file, in either layout (a regular file of at most
        :data:`MAX_FILE_BYTES`, UTF-8 with an optional BOM).
    normalise_dc : bool
        Rescale the numerator so that ``H(1) = 1`` (otherwise the file's
        stated DC gain, if it states one, else the coefficients' own).
        Takes precedence over ``stated.dc_gain``, which is then not checked
        against :data:`STATED_DC_TOL`.
    honour_stated : bool
        False keeps the coefficients exactly as written even when the file
        states another DC gain (eq. 10 "as printed").

    Returns
    -------
    ClosedLoop
        ``num``, ``den`` divided by the denominator's leading coefficient
        (``den`` monic), ``num`` rescaled to the target DC gain if there is
        one; ``name`` the file's (whitespace collapsed) or the file's stem.

    Raises
    ------
    LoopFileError
        With the file, what is wrong and how to fix it: not a readable UTF-8
        regular file, not JSON, keys of neither or both layouts, coefficients
        that are not finite real numbers, a sample time not > 0, an all-zero
        polynomial, more than :data:`MAX_ORDER` poles, not strictly proper,
        unstable (as factored or as the expanded polynomial), a DC gain that
        is zero, non-finite or negative, a ``stated.dc_gain`` that is not a
        finite nonzero number or is more than :data:`STATED_DC_TOL` from
        ``H(1)``, a name longer than :data:`MAX_NAME`.
    """
    path = Path(path)
    if path.exists() and not path.is_file():  # a FIFO blocks the read, a device never ends
        _fail(path, "not a regular file", "give the path of a JSON file")
    if path.is_file() and path.stat().st_size > MAX_FILE_BYTES:
        _fail(
            path,
            f"{path.stat().st_size} bytes; a loop file has at most {MAX_FILE_BYTES} "
            "(a closed loop of a few dozen coefficients is a few kB)",
        )
    try:
        text = path.read_bytes().decode("utf-8-sig")  # a BOM is allowed; UTF-16 is named
    except UnicodeDecodeError as exc:
        _fail(path, f"not UTF-8 text ({exc.reason} at byte {exc.start})", "save it as UTF-8")
    except FileNotFoundError:
        _fail(
            path, "no such file", "give the path of a JSON file, relative to the working directory"
        )
    except OSError as exc:
        _fail(path, f"cannot be read ({exc.strerror})")
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        _fail(path, f"not valid JSON (line {exc.lineno}, column {exc.colno}: {exc.msg})")
    if not isinstance(data, dict):
        _fail(path, f"must hold a JSON object, found a {type(data).__name__}")
    given = [name for name, keys in _LAYOUTS.items() if any(k in data for k in keys)]
    if len(given) > 1:
        _fail(
            path,
            f"gives keys of both layouts ({' and '.join(given)}): one of them would be ignored",
            "keep one: num/den/dt or gain/numerator_factors/denominator_factors/sample_time_s",
        )
    layout = next((name for name, keys in _LAYOUTS.items() if all(k in data for k in keys)), None)
    if layout is None:
        found = ", ".join(sorted(data)) or "none"
        _fail(
            path,
            f"missing keys (found: {found})",
            'write {"num": [...], "den": [...], "dt": <seconds>} with coefficients in '
            "descending powers of z",
        )
    if layout == "num/den":
        num = _coefficients(path, "num", data["num"])
        den = _coefficients(path, "den", data["den"])
        dt = data["dt"]
        poles = None  # from the polynomial below
    else:
        num, den, dt, poles = _factored(path, data)
    if (
        isinstance(dt, bool)
        or not isinstance(dt, (int, float))
        or not (math.isfinite(dt) and dt > 0)
    ):
        key = "dt" if layout == "num/den" else "sample_time_s"
        _fail(path, f"'{key}' must be a sample time in seconds > 0, found {json.dumps(dt)}")
    num, den = _trim(path, "num", num), _trim(path, "den", den)
    if den.size - 1 > MAX_ORDER:
        _fail(
            path,
            f"{den.size - 1} poles; this study handles closed loops of at most {MAX_ORDER} "
            "(its checks and fits scale with the order; a drive's loop has about 5-15)",
        )
    if num.size >= den.size:
        _fail(
            path,
            f"not strictly proper: {num.size - 1} zeros and {den.size - 1} poles",
            "a sampled closed loop has at least one sample of delay (fewer zeros than poles); "
            "check that the coefficients are in descending powers of z",
        )
    num, den = num / den[0], den / den[0]
    expanded = np.roots(den)
    poles = expanded if poles is None else poles
    unstable = poles[np.abs(poles) >= 1.0]
    if not unstable.size and np.abs(expanded).max() >= 1.0:
        # stable as factored, but the study simulates the expanded polynomial, whose
        # float64 coefficients do not hold poles this clustered
        _fail(
            path,
            f"its factors' poles are stable (largest |p| = {np.abs(poles).max():.4g}), but "
            f"the expanded denominator's are not (largest |p| = "
            f"{np.abs(expanded).max():.4g}): poles this clustered are lost in its float64 "
            "coefficients, and the study simulates the polynomial",
            "give fewer repeated poles (spread them, or model the loop at a lower order)",
        )
    if unstable.size:
        shown = ", ".join(f"{p.real:.4g}{p.imag:+.4g}j (|p| = {abs(p):.4g})" for p in unstable[:4])
        _fail(
            path,
            f"not stable: {unstable.size} pole(s) on or outside the unit circle: {shown}",
            "the file must hold the closed loop (y/r with the feedback loop closed), "
            "with every pole inside the unit circle",
        )
    dc_file = float(np.polyval(num, 1.0) / np.polyval(den, 1.0))
    if not math.isfinite(dc_file) or dc_file == 0.0:
        _fail(path, f"DC gain H(1) = {dc_file}: the loop does not follow a constant reference")
    if dc_file < 0:
        _fail(
            path,
            f"DC gain H(1) = {dc_file:.6g} is negative: the loop would move the head away "
            "from its reference",
            "a closed position loop follows its reference with positive gain; check the sign "
            "of num",
        )
    stated = data.get("stated") if isinstance(data.get("stated"), dict) else {}
    stated = stated.get("dc_gain") if honour_stated else None
    target = 1.0 if normalise_dc else stated
    if target is not None and (
        isinstance(target, bool)
        or not isinstance(target, (int, float))
        or not math.isfinite(target)
        or target == 0
    ):
        _fail(path, f"'stated.dc_gain' must be a finite nonzero number, found {json.dumps(target)}")
    if stated is not None and not normalise_dc and abs(stated / dc_file - 1) > STATED_DC_TOL:
        _fail(
            path,
            f"'stated.dc_gain' = {stated:g} but the coefficients give H(1) = {dc_file:.6g}: "
            f"a rescale by {stated / dc_file:.4g} is not the round-off of printed coefficients "
            f"(allowed: within {STATED_DC_TOL:.0%})",
            "correct the coefficients or the stated gain, or drop 'stated'",
        )
    if target is not None:
        # num * (g den(1)) / num(1): for g = 1 the arithmetic of paper_model(normalise_dc=True)
        num = num * (float(target) * np.polyval(den, 1.0)) / np.polyval(num, 1.0)
    name = " ".join(str(data.get("name") or path.stem).split())
    if len(name) > MAX_NAME:
        _fail(path, f"'name' has {len(name)} characters; at most {MAX_NAME} (it titles tables)")
    return ClosedLoop(
        num=num,
        den=den,
        dt=float(dt),
        name=name,
        dc_gain_file=dc_file,
        dc_scale=1.0 if target is None else float(target) / dc_file,
    )


def write_closed_loop(path, num, den, dt: float, name: str | None = None) -> None:
    """Write a loop in the ``num``/``den``/``dt`` layout (descending powers of ``z``).

    Nothing is checked: :func:`load_closed_loop` checks the file when it is read.

    Parameters
    ----------
    path : path-like
        The JSON file to write (overwritten).
    num, den : array_like
        Numerator and denominator coefficients in descending powers of ``z``,
        written as floats as given (not normalised).
    dt : float
        Sample time (s).
    name : str, optional
        The loop's ``name``; omitted from the file when None or empty.
    """
    data = {
        "num": [float(c) for c in np.asarray(num, float)],
        "den": [float(c) for c in np.asarray(den, float)],
        "dt": float(dt),
    }
    if name:
        data["name"] = name
    Path(path).write_text(json.dumps(data, indent=2) + "\n")
