"""The structure monitor: the inverse each seek holds, against the identified model's structure.

A settling time below the ideal, or a gain from a setting, is only an improvement when the model
behind the inverse still has the loop's structure.  An equation-error estimate (eq. 12-13) fed
with low-pass prefiltered data (Section V-B) is poorly determined above the prefilter's corner,
so its zeros there can move across the unit circle or settle onto a pole; the Taylor inverse
(eq. 7-8) then changes ``m_n`` and ``k_p`` (eq. 9) and no longer inverts the loop it runs on.
The monitor counts, per seek:

* ``n_nmp`` -- zeros of the held model with ``|z| > 1 - unit_circle_tol`` (``m_n`` of eq. 2,
  the count :func:`.inversion.taylor_inverse` uses);
* ``cancelled_pairs`` -- zeros within ``cancellation`` of a pole (a pair the data cannot
  identify, :mod:`.guards`; the distance taken as the Newton step ``|A(z)/A'(z)|``);
* ``estimate_nmp`` -- the NMP zeros of the estimate made after the seek (whether or not it
  was inverted);

and a seek has a **changed structure** when its held model has a different number of NMP
zeros from the identified model's, or more nearly cancelled pairs.  ``k_p`` follows from
``m_n`` at fixed orders (``k_p = n - m + 2 m_n + m_T`` with ``m_T = 0`` when ``m_n = 0``), so
it needs no test of its own; the per-seek tables record it beside ``n_nmp``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .inversion import _roots
from .polynomials import UNIT_CIRCLE_TOL, is_nmp, trim_leading_zeros

__all__ = [
    "CANCELLATION",
    "Monitor",
    "Structure",
    "changed_percent",
    "companion_roots",
    "monitor_run",
    "stacked_roots",
]

#: The distance (in the z-plane) below which a zero and a pole count as cancelled
#: (the default of ``rls.guard_cancellation``).
CANCELLATION = 1e-3


@dataclass(frozen=True)
class Structure:
    """The structure of one model ``B/A``.

    Attributes
    ----------
    n_nmp : int
        Zeros outside (or on) the unit circle: ``|z| > 1 - UNIT_CIRCLE_TOL`` (``m_n`` of
        eq. 2).
    cancelled_pairs : int
        Zeros within ``cancellation`` of a pole (the Newton-step distance, module doc).
    max_pole : float
        The largest pole modulus (0 for a constant ``A``).
    """

    n_nmp: int
    cancelled_pairs: int
    max_pole: float

    @classmethod
    def of(cls, B, A, cancellation: float = CANCELLATION) -> Structure:
        """The structure of the model ``B/A``.

        Parameters
        ----------
        B, A : array_like
            Numerator and denominator, descending powers of ``z`` (leading zeros trimmed).
        cancellation : float
            Distance in the z-plane below which a zero and a pole count as cancelled.

        Returns
        -------
        Structure
        """
        A = trim_leading_zeros(np.asarray(A, float))
        z = _roots(trim_leading_zeros(np.asarray(B, float)))
        p = _roots(A)
        return cls(
            n_nmp=int(np.sum(is_nmp(z, -UNIT_CIRCLE_TOL))),
            cancelled_pairs=int(_cancelled(z[None], A[None], cancellation)[0]),
            max_pole=float(np.abs(p).max()) if p.size else 0.0,
        )

    @classmethod
    def of_rows(cls, B, A, cancellation=CANCELLATION, zeros=None) -> list[Structure]:
        """:meth:`of` of every row of ``B`` (D, m+1) and ``A`` (D, n+1), the same values: the
        rows' companion eigenvalues in one stacked LAPACK ``dgeev`` call and their cancelled
        pairs at once.  A row with a zero leading or trailing coefficient (a lower degree, or
        a root :func:`.inversion._roots` splits off at the origin) or a value that is not
        finite is done alone by :meth:`of`.

        Parameters
        ----------
        B, A : array_like, shape (D, m+1) and (D, n+1)
            One model per row, descending powers of ``z``.
        cancellation : float or array_like, shape (D,)
            Each row's cancellation distance (:meth:`of`).
        zeros : ndarray, shape (D, m), optional
            The rows' zeros when the caller has them already (:func:`companion_roots` of these
            very rows of ``B``: the batched inverse's), used instead of computing them again
            (the same LAPACK call on the same matrix: the same values).  Only the rows done at
            once are read: a row that is not finite or has a zero leading coefficient may hold
            anything.

        Returns
        -------
        list of Structure
            One per row.
        """
        B, A = np.asarray(B, float), np.asarray(A, float)
        D = B.shape[0]
        cancellation = np.broadcast_to(np.asarray(cancellation, float), (D,))
        plain = (
            np.all(np.isfinite(B), axis=1)
            & np.all(np.isfinite(A), axis=1)
            & (B[:, 0] != 0.0)
            & (B[:, -1] != 0.0)
            & (A[:, 0] != 0.0)
            & (A[:, -1] != 0.0)
        )
        out = [None] * D
        rows = np.flatnonzero(plain) if B.shape[1] > 2 and A.shape[1] > 2 else np.zeros(0, int)
        if rows.size:
            z = companion_roots(B[rows]) if zeros is None else zeros[rows]
            p = companion_roots(A[rows])
            n_nmp = np.sum(is_nmp(z, -UNIT_CIRCLE_TOL), axis=1)
            pairs = _cancelled(z, A[rows], cancellation[rows][:, None])
            max_pole = np.abs(p).max(axis=1)
            for j, row in enumerate(rows.tolist()):
                out[row] = cls(int(n_nmp[j]), int(pairs[j]), float(max_pole[j]))
        for row in range(D):
            if out[row] is None:
                out[row] = cls.of(B[row], A[row], float(cancellation[row]))
        return out

    def differs(self, n_nmp, cancelled_pairs):
        """Where a model with ``n_nmp`` NMP zeros and ``cancelled_pairs`` pairs has a changed
        structure against this one (elementwise).

        Parameters
        ----------
        n_nmp : int or array_like of int
            NMP zero counts of the model(s) compared.
        cancelled_pairs : int or array_like of int
            Their nearly cancelled pairs.

        Returns
        -------
        bool or ndarray of bool
            True where ``n_nmp`` differs from this structure's or ``cancelled_pairs`` exceeds
            it.
        """
        return (np.asarray(n_nmp) != self.n_nmp) | (
            np.asarray(cancelled_pairs) > self.cancelled_pairs
        )


def companion_roots(P) -> np.ndarray:
    """Roots (S, L-1) of the rows of ``P`` (S, L), ``L >= 2``, each leading coefficient nonzero
    and every value finite: the companion matrices :func:`.inversion._roots` and ``np.roots``
    build, their eigenvalues in one stacked call (LAPACK ``dgeev`` per matrix, as theirs), so
    the same values as theirs for rows without a zero last coefficient (which both split off
    as roots at the origin first).

    Parameters
    ----------
    P : array_like, shape (S, L)
        One polynomial per row, descending powers.

    Returns
    -------
    ndarray of complex, shape (S, L - 1)
        The roots of each row, in LAPACK's order.
    """
    P = np.asarray(P, float)
    deg = P.shape[1] - 1
    C = np.zeros((P.shape[0], deg, deg))
    C[:, 0, :] = -P[:, 1:] / P[:, :1]
    idx = np.arange(1, deg)
    C[:, idx, idx - 1] = 1.0
    return np.linalg.eigvals(C).astype(complex)


def _cancelled(z: np.ndarray, A: np.ndarray, cancellation) -> np.ndarray:
    """Per row: zeros ``z`` (S, m) within ``cancellation`` of a root of ``A`` (S, n + 1).

    The distance from a zero to the nearest pole is taken as the Newton step
    ``|A(z) / A'(z)|``, exact to first order when the pair is close (the case that matters):
    no eigenvalues of ``A`` are needed, so the whole run's estimates are checked at once."""
    if z.shape[1] == 0 or A.shape[1] < 2:
        return np.zeros(z.shape[0], int)
    n = A.shape[1] - 1
    with np.errstate(all="ignore"):
        powers = z[:, :, None] ** np.arange(n, -1, -1)[None, None, :]  # z^n .. z^0
        value = np.einsum("smk,sk->sm", powers, A)
        dA = A[:, :-1] * np.arange(n, 0, -1)[None, :]
        slope = np.einsum("smk,sk->sm", powers[:, :, 1:], dA)
        step = np.abs(value / slope)
    near = np.isfinite(z) & (step < cancellation)
    return np.sum(near, axis=1).astype(int)


def stacked_roots(P) -> np.ndarray:
    """Roots of each row of ``P`` (S, L) (descending coefficients): (S, L - 1) complex.

    The stacked companion eigenvalues of every row at once; a row whose leading coefficient is
    exactly zero is done alone by :func:`.inversion._roots` after its leading zeros are
    trimmed, and padded with ``inf`` (a root at infinity is NMP).  A row that is not finite,
    or is all zero, has only ``inf`` roots.

    Parameters
    ----------
    P : array_like, shape (S, L)
        One polynomial per row, descending powers (e.g. the ``B`` of each estimate).

    Returns
    -------
    ndarray of complex, shape (S, L - 1)
        The roots of each row, in no particular order, ``inf`` where the degree is lower.
    """
    P = np.asarray(P, float)
    S, L = P.shape
    deg = L - 1
    out = np.full((S, deg), np.inf, complex)
    if deg == 0:
        return out
    good = (P[:, 0] != 0.0) & np.all(np.isfinite(P), axis=1)
    if good.any():
        out[good] = companion_roots(P[good])
    for i in np.flatnonzero(~good):
        row = P[i]
        if not np.all(np.isfinite(row)) or not np.any(row):
            continue
        r = _roots(trim_leading_zeros(row))
        out[i, : r.size] = r
    return out


@dataclass(frozen=True)
class Monitor:
    """The structure monitor of one run (``S`` seeks): see the module doc.

    Attributes
    ----------
    cancelled_pairs : ndarray of int, shape (S,)
        Nearly cancelled pairs of the model held in each seek.
    estimate_nmp : ndarray of int, shape (S,)
        NMP zeros of the estimate after each seek (-1: no estimate).
    structure_changed : ndarray of bool, shape (S,)
        The held model's structure differs from the reference's (:meth:`Structure.differs`;
        all False when there is no reference).
    reference : Structure or None
        The structure of the identified (fitted) model, if one was given.
    """

    cancelled_pairs: np.ndarray
    estimate_nmp: np.ndarray
    structure_changed: np.ndarray
    reference: Structure | None


def monitor_run(
    n_nmp_held,
    held_index,
    thetas,
    initial_model,
    n: int,
    m: int,
    reference=None,
    cancellation: float = CANCELLATION,
) -> Monitor:
    """The monitor of a run from what its loop recorded.

    Parameters
    ----------
    n_nmp_held : array_like of int, shape (S,)
        ``m_n`` of the inverse held in each seek (the loop's count).
    held_index : array_like of int, shape (S,)
        Which estimate each seek held: the row of ``thetas`` made after that seek, or -1 for
        ``initial_model`` (the fixed model, or ``theta0``'s).
    thetas : array_like, shape (S, n + m + 1)
        The estimates ``theta`` (eq. 13) after each seek (NaN rows: nonadaptive).
    initial_model : tuple (B, A)
        The model held before the first estimate, descending powers of ``z``.
    n, m : int
        Model orders: degrees of ``A`` and ``B`` (the layout of ``thetas``' rows).
    reference : tuple (B, A) or None
        The identified (fitted) model; None: no seek counts as changed.
    cancellation : float
        Distance in the z-plane below which a zero and a pole count as cancelled.

    Returns
    -------
    Monitor
    """
    n_nmp_held = np.asarray(n_nmp_held, int)
    held_index = np.asarray(held_index, int)
    S = held_index.size
    ref = None if reference is None else Structure.of(*reference, cancellation=cancellation)
    init = Structure.of(*initial_model, cancellation=cancellation)
    thetas = np.asarray(thetas, float)
    adaptive = np.isfinite(thetas).all(axis=1)
    cancelled = np.full(S, init.cancelled_pairs, int)
    est_nmp = np.full(S, -1, int)
    if adaptive.any():
        rows = np.flatnonzero(adaptive)
        # theta_to_polys of every row at once (eq. 13): A = [1, a_1..a_n], B = [b_0..b_m]
        est = thetas[rows]
        zb = stacked_roots(est[:, n:])
        est_nmp[rows] = np.sum(is_nmp(zb, -UNIT_CIRCLE_TOL), axis=1)
        pairs = np.zeros(S, int)
        A_rows = np.concatenate((np.ones((rows.size, 1)), est[:, :n]), axis=1)
        pairs[rows] = _cancelled(zb, A_rows, cancellation)
        from_estimate = held_index >= 0
        cancelled[from_estimate] = pairs[held_index[from_estimate]]
    changed = (ref.differs(n_nmp_held, cancelled) if ref is not None else np.zeros(S, bool)).astype(
        bool
    )
    return Monitor(
        cancelled_pairs=cancelled, estimate_nmp=est_nmp, structure_changed=changed, reference=ref
    )


def changed_percent(structure_changed, has_reference: bool = True) -> float:
    """Percentage of seeks with a changed structure (NaN without a reference).

    Parameters
    ----------
    structure_changed : array_like of bool
        :attr:`Monitor.structure_changed` of the seeks counted.
    has_reference : bool
        Whether the run had a reference model; False gives NaN.

    Returns
    -------
    float
        The percentage, 0 to 100; NaN without a reference or without seeks.
    """
    s = np.asarray(structure_changed, bool)
    return float(100.0 * s.mean()) if has_reference and s.size else float("nan")
