"""The standard alternatives to the paper's Taylor NMP inverse, in one interface.

For ``H = B/A = B_m B_u / A`` (``B_m``: the leading coefficient and the
minimum-phase zeros; ``B_u``: the monic factor of the ``s`` nonminimum-phase
zeros; relative degree ``d = n - m``), each method gives a causal, proper
inverse ``r = H_inv y_d`` (an :class:`~.inversion.Inverse`), whose response
``T = H H_inv`` has unity DC gain (Butterworth, Pao & Abramovitch, Mechatronics
22 (2012); Tomizuka, J. Dyn. Sys. Meas. Control 109 (1987)):

* ``npz_ignore``: ``H_inv = A / (z^{d+s} B_m B_u(1))``, so ``T = B_u(z) /
  (z^{d+s} B_u(1))``.  Identical to the paper's zero-order Taylor inverse
  (eq. 7-8 with ``m_T = 0``), which keeps only ``alpha_0 = 1/B_u(0)`` and
  normalises the DC gain: the paper's choice *is* NPZ-ignore;
* ``zpetc`` (zero phase error tracking): ``H_inv = A B~_u / (z^{d+2s} B_m
  B_u(1)^2)`` with the reciprocal polynomial ``B~_u(z) = z^s B_u(1/z)``, so
  ``T = B_u(z) B_u(1/z) / (z^d B_u(1)^2)``: with the ``d + s`` samples of
  delay removed, real and non-negative at every frequency (zero phase error);
* ``zmetc`` (zero magnitude error tracking): ``H_inv = A / (z^d B_m B~_u)``,
  so ``T = B_u / (z^d B~_u)``, an all-pass: ``|T| = 1`` at every frequency,
  the error is all phase;
* ``taylor``: the paper's eq. (7)-(8) of order ``m_T`` (:func:`~.inversion.taylor_inverse`).

Zeros count as NMP as in :mod:`.inversion` (``|z| > 1 - 1e-9``).  An inverse's
``delay`` is the lag of its response ``T``: ``d + s`` for Taylor (the paper's
``k_p`` with ``m_T = 0``), NPZ-ignore and ZPETC (the centre of its symmetric
response), ``d`` for ZMETC.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from .filtering import convolve_rows
from .inversion import Inverse, InversionError, split_zeros, taylor_inverse
from .polynomials import trim_leading_zeros

__all__ = [
    "COMPARED",
    "METHODS",
    "OMEGA",
    "compared",
    "comparison_table",
    "ideal_response",
    "lagless_response",
    "nmp_inverse",
    "noise_free_metrics",
    "npz_ignore_inverse",
    "response",
    "zmetc_inverse",
    "zpetc_inverse",
]

#: The inverse methods, as ``inverse.method`` names them.
METHODS = ("taylor", "zpetc", "zmetc", "npz_ignore")


def _z_inverse_form(num_desc, den_desc):
    """``(num, den)`` in powers of ``z^-1`` (``den[0] = 1``) of a proper rational function
    given in descending powers of ``z``."""
    num_desc, den_desc = np.asarray(num_desc, float), np.asarray(den_desc, float)
    if num_desc.size > den_desc.size:
        raise InversionError("improper inverse")
    num = np.concatenate((np.zeros(den_desc.size - num_desc.size), num_desc))
    return num / den_desc[0], den_desc / den_desc[0]


def _inverse(num_desc, den_desc, delay, n_nmp, Bu, method) -> Inverse:
    num, den = _z_inverse_form(num_desc, den_desc)
    dc = float(np.sum(num) / np.sum(den))
    return Inverse(
        num=num,
        den=den,
        delay=int(delay),
        n_nmp=int(n_nmp),
        taylor_order=0,
        Bn=np.asarray(Bu, float),
        alpha=np.array([1.0]),
        dc_gain=dc,
        method=method,
    )


def _factors(B, A, dc_tol):
    B, A = trim_leading_zeros(B), trim_leading_zeros(A)
    if A[0] != 1.0:  # the same model B/A with A monic (as taylor_inverse normalises it)
        B, A = B / A[0], A / A[0]
    Bm, Bu, _, zeros_nmp = split_zeros(B)
    d = A.size - B.size
    if d < 1:
        raise InversionError(f"the model must be strictly proper (relative degree {d})")
    bu1 = float(np.polyval(Bu, 1.0))
    if abs(bu1) < dc_tol:
        raise InversionError("an NMP zero at z = 1: the DC normalisation is undefined")
    return A, Bm, Bu, d, zeros_nmp.size, bu1


def npz_ignore_inverse(B, A, dc_tol: float = 1e-9) -> Inverse:
    """NPZ-ignore: the NMP zeros dropped, their DC gain kept (see the module docstring).

    Parameters
    ----------
    B, A : array_like
        The model's numerator and denominator (descending powers of ``z``); strictly proper.
    dc_tol : float
        Smallest admissible ``|B_u(1)|`` (absolute).

    Returns
    -------
    Inverse
        The causal inverse (``method="npz_ignore"``, ``taylor_order = 0``, ``alpha = [1]``,
        ``Bn = B_u``).

    Raises
    ------
    InversionError
        If the model is not strictly proper or ``|B_u(1)| < dc_tol`` (an NMP zero at
        ``z = 1``).
    """
    A, Bm, Bu, d, s, bu1 = _factors(B, A, dc_tol)
    den = np.concatenate((Bm * bu1, np.zeros(d + s)))
    return _inverse(A, den, d + s, s, Bu, "npz_ignore")


def zpetc_inverse(B, A, dc_tol: float = 1e-9) -> Inverse:
    """ZPETC (Tomizuka 1987): zero phase error, unity DC gain (see the module docstring).

    ``num`` and ``den`` are padded with trailing zeros to ``n + m + 1`` coefficients
    (``m = deg B``), the count of the most NMP zeros ``B`` can have.

    Parameters
    ----------
    B, A : array_like
        The model's numerator and denominator (descending powers of ``z``); strictly proper.
    dc_tol : float
        Smallest admissible ``|B_u(1)|`` (absolute).

    Returns
    -------
    Inverse
        The causal inverse (``method="zpetc"``, ``taylor_order = 0``, ``alpha = [1]``,
        ``Bn = B_u``).

    Raises
    ------
    InversionError
        If the model is not strictly proper or ``|B_u(1)| < dc_tol`` (an NMP zero at
        ``z = 1``).
    """
    A, Bm, Bu, d, s, bu1 = _factors(B, A, dc_tol)
    num = convolve_rows(A, Bu[::-1])  # A(z) B~_u(z): B~_u has B_u's coefficients reversed
    den = np.concatenate((Bm * bu1**2, np.zeros(d + 2 * s)))
    # trailing zeros (powers of z^-1 that are absent) up to the count of the most NMP zeros
    # B can have, n + m + 1: one coefficient count for every estimate (the same filter)
    pad = (A.size + Bm.size + Bu.size - 2) - num.size
    inv = _inverse(num, den, d + s, s, Bu, "zpetc")
    return replace(
        inv, num=np.pad(inv.num, (0, pad)), den=np.pad(inv.den, (0, pad))
    )  # delay: the zero-phase centre of T


def zmetc_inverse(B, A, dc_tol: float = 1e-9) -> Inverse:
    """ZMETC: an all-pass response, ``|T| = 1`` (see the module docstring).

    Parameters
    ----------
    B, A : array_like
        The model's numerator and denominator (descending powers of ``z``); strictly proper.
    dc_tol : float
        Smallest admissible ``|B_u(1)|`` (absolute).

    Returns
    -------
    Inverse
        The causal inverse (``method="zmetc"``, ``taylor_order = 0``, ``alpha = [1]``,
        ``Bn = B_u``).

    Raises
    ------
    InversionError
        If the model is not strictly proper or ``|B_u(1)| < dc_tol`` (an NMP zero at
        ``z = 1``).
    """
    A, Bm, Bu, d, s, bu1 = _factors(B, A, dc_tol)
    den = np.concatenate((convolve_rows(Bm, Bu[::-1]), np.zeros(d)))
    return _inverse(A, den, d, s, Bu, "zmetc")


def nmp_inverse(
    B, A, method: str = "taylor", taylor_order: int = 0, compiled: bool | None = None
) -> Inverse:
    """The inverse of ``B/A`` by ``method`` (:data:`METHODS`).

    Parameters
    ----------
    B, A : array_like
        The model's numerator and denominator (descending powers of ``z``).
    method : str
        One of :data:`METHODS`; each with its default tolerances.
    taylor_order : int
        ``m_T`` of eq. (8); used by ``"taylor"`` only.
    compiled : bool or None
        Whether the Taylor inverse runs compiled (:func:`.inversion.taylor_inverse`'s
        ``compiled``: the same bits); None: the process's choice.

    Returns
    -------
    Inverse
        The causal inverse (:func:`.inversion.taylor_inverse`, :func:`zpetc_inverse`,
        :func:`zmetc_inverse` or :func:`npz_ignore_inverse`).

    Raises
    ------
    InversionError
        If ``method`` is unknown or the method cannot invert ``B/A``.
    """
    if method == "taylor":
        return taylor_inverse(B, A, taylor_order, compiled=compiled)
    if method == "zpetc":
        return zpetc_inverse(B, A)
    if method == "zmetc":
        return zmetc_inverse(B, A)
    if method == "npz_ignore":
        return npz_ignore_inverse(B, A)
    raise InversionError(f"unknown inverse method {method!r}; allowed: {', '.join(METHODS)}")


def response(inv: Inverse, B, A, omega) -> np.ndarray:
    """``T(e^{jw}) = H(e^{jw}) H_inv(e^{jw})`` of the model ``B/A`` and an inverse of it.

    Parameters
    ----------
    inv : Inverse
        The inverse (``num``, ``den`` in powers of ``z^-1``).
    B, A : array_like
        The model's numerator and denominator (descending powers of ``z``).
    omega : array_like
        Frequencies (rad/sample).

    Returns
    -------
    ndarray of complex
        ``T`` at each frequency.
    """
    z = np.exp(1j * np.asarray(omega, float))
    H = np.polyval(B, z) / np.polyval(A, z)
    zi = 1.0 / z
    Hinv = np.polyval(inv.num[::-1], zi) / np.polyval(inv.den[::-1], zi)
    return H * Hinv


def lagless_response(inv: Inverse, B, A, omega) -> np.ndarray:
    """:func:`response` with the inverse's ``delay`` removed (``T e^{jw delay}``).

    Parameters
    ----------
    inv : Inverse
        The inverse; its ``delay`` (samples) is removed.
    B, A : array_like
        The model's numerator and denominator (descending powers of ``z``).
    omega : array_like
        Frequencies (rad/sample).

    Returns
    -------
    ndarray of complex
        ``T e^{jw delay}`` at each frequency.
    """
    omega = np.asarray(omega, float)
    return response(inv, B, A, omega) * np.exp(1j * omega * inv.delay)


#: The methods compared (``inverse.method``, ``inverse.taylor_order``) and their names.
COMPARED = (
    ("taylor", 0, "Taylor, m_T = 0 (the paper)"),
    ("taylor", 1, "Taylor, m_T = 1"),
    ("taylor", 2, "Taylor, m_T = 2"),
    ("taylor", 3, "Taylor, m_T = 3"),
    ("zpetc", 0, "ZPETC"),
    ("zmetc", 0, "ZMETC"),
    ("npz_ignore", 0, "NPZ-ignore"),
)


#: The frequencies (rad/sample, up to Nyquist) the comparison evaluates ``T`` on.
OMEGA = np.linspace(1e-3, np.pi, 512)


def ideal_response(B, A, settings) -> np.ndarray:
    """Noise-free response of the model ``B/A`` to its own inverse (eq. 9), N samples:
    ``settings`` a :class:`~adaptive_inverse.stw.seeks.SeekSettings` (its ``kf``, ``d``,
    ``inverse_method``,
    ``taylor_order``).

    Parameters
    ----------
    B, A : array_like
        The model's numerator and denominator (descending powers of ``z``).
    settings : SeekSettings
        Its ``kf`` (``N = kf + 1`` samples), ``d`` (the trajectory of eq. 1),
        ``inverse_method`` and ``taylor_order`` (the inverse).

    Returns
    -------
    ndarray, shape (N,)
        The model's output (tracks) for the one-track command ``y_d``.
    """
    from .trajectory import desired_trajectory

    N = settings.kf + 1
    inv = nmp_inverse(B, A, settings.inverse_method, settings.taylor_order)
    from .libraries import scipy_signal

    signal = scipy_signal()

    r = signal.lfilter(inv.num, inv.den, desired_trajectory(settings.d, N))
    Bp = np.concatenate((np.zeros(len(A) - len(B)), B))
    return signal.lfilter(Bp, A, r)


def compared(B, A, settings):
    """Each :data:`COMPARED` method on the noise-free model ``B/A``, with ``settings``'
    trajectory and seek length: ``(method, order, label, inverse, ideal response y,
    lagless T on OMEGA)``.

    Parameters
    ----------
    B, A : array_like
        The model's numerator and denominator (descending powers of ``z``).
    settings : SeekSettings
        Its ``kf`` and ``d`` (its ``inverse_method`` and ``taylor_order`` are replaced by each
        compared method's).

    Yields
    ------
    tuple
        ``(method, order, label, inverse, y, T)``, one per :data:`COMPARED` row.
    """
    from dataclasses import replace

    for method, order, label in COMPARED:
        inv = nmp_inverse(B, A, method, order)
        y = ideal_response(B, A, replace(settings, inverse_method=method, taylor_order=order))
        yield method, order, label, inv, y, lagless_response(inv, B, A, OMEGA)


def noise_free_metrics(B, A, settings) -> list[dict]:
    """Each compared method on the noise-free model ``B/A`` (its own inverse):
    ideal settling time (band ``settings.window``), peak and error at k_f, the
    inverse's delay (the preview it needs), its largest |r| (effort) and the
    response's worst magnitude and phase error over frequency.

    Parameters
    ----------
    B, A : array_like
        The model's numerator and denominator (descending powers of ``z``).
    settings : SeekSettings
        Its ``kf``, ``d`` and ``window`` (the settling band, tracks).

    Returns
    -------
    list of dict
        One row per :data:`COMPARED` method: ``method``, ``taylor_order``, ``label``,
        ``ideal_settling`` (samples), ``peak`` and ``final_error`` (tracks), ``delay``
        (samples), ``max_abs_r`` (tracks), ``max_magnitude_error`` and
        ``max_phase_error_rad`` (over :data:`OMEGA`).
    """
    from .libraries import scipy_signal

    signal = scipy_signal()

    from .settling import settling_time
    from .trajectory import desired_trajectory

    yd = desired_trajectory(settings.d, settings.kf + 1)
    rows = []
    for method, order, label, inv, y, T in compared(B, A, settings):
        ts = settling_time(y, 1.0, settings.window)
        r = signal.lfilter(inv.num, inv.den, yd)
        rows.append(
            {
                "method": method,
                "taylor_order": order,
                "label": label,
                "ideal_settling": int(ts.samples),
                "peak": float(y.max()),
                "final_error": float(abs(y[-1] - 1.0)),
                "delay": inv.delay,
                "max_abs_r": float(np.abs(r).max()),
                "max_magnitude_error": float(np.abs(np.abs(T) - 1.0).max()),
                "max_phase_error_rad": float(np.abs(np.angle(T)).max()),
            }
        )
    return rows


def comparison_table(
    noise_free: list[dict], method_sweep=None, order_sweep=None, method="taylor", taylor_order=0
):
    """The comparison table: :func:`noise_free_metrics` and, where the sweeps ran them,
    the seek runs (mean t_s, start-up and steady state) of the fixed inverse and of
    ``adaptive_lpf_reset`` re-inverting with each method.

    ``method_sweep`` is the summary of a sweep of ``inverse.method`` (run at the
    config's ``taylor_order``) and ``order_sweep`` of ``inverse.taylor_order`` (run
    with the config's ``method``: used only if that is ``taylor``); either may be
    ``None``.

    Parameters
    ----------
    noise_free : list of dict
        The rows of :func:`noise_free_metrics`.
    method_sweep : pandas.DataFrame, optional
        The summary of the ``inverse.method`` sweep (columns ``variant``, ``value``,
        ``startup_mean``, ``steady_mean``).
    order_sweep : pandas.DataFrame, optional
        The summary of the ``inverse.taylor_order`` sweep (the same columns).
    method : str
        The config's ``inverse.method``.
    taylor_order : int
        The config's ``inverse.taylor_order``.

    Returns
    -------
    pandas.DataFrame
        ``noise_free``'s columns and ``fixed_startup``, ``fixed_steady``,
        ``adaptive_startup``, ``adaptive_steady`` (mean settling times, samples; NaN where no
        sweep ran the method).
    """
    import pandas as pd

    table = pd.DataFrame(noise_free)
    runs = {}
    if method != "taylor":
        order_sweep = None
    for sweep, column in ((method_sweep, "method"), (order_sweep, "taylor_order")):
        if sweep is None:
            continue
        for _, row in sweep.iterrows():
            if row["variant"] not in ("nonadaptive", "adaptive_lpf_reset"):
                continue
            key = ("taylor", int(row["value"])) if column == "taylor_order" else None
            if column == "method":
                value = str(row["value"])
                key = (value, int(taylor_order) if value == "taylor" else 0)
            who = "fixed" if row["variant"] == "nonadaptive" else "adaptive"
            runs.setdefault(key, {}).update(
                {f"{who}_startup": row["startup_mean"], f"{who}_steady": row["steady_mean"]}
            )
    for col in ("fixed_startup", "fixed_steady", "adaptive_startup", "adaptive_steady"):
        table[col] = [
            runs.get((m, int(o)), {}).get(col, np.nan)
            for m, o in zip(table.method, table.taylor_order, strict=True)
        ]
    return table
