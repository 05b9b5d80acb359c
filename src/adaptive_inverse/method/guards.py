"""Checks of a new RLS estimate before it is inverted.

An option for loops the method was not tuned for.

The paper re-inverts every estimate (Section IV).  On a loop with slow,
lightly excited dynamics (for example the integrator dipole of a PI loop, a
time constant longer than one seek) the equation-error estimate can carry
structure no physical loop has, and the Taylor inverse of such an estimate
(eq. 7-8) is then poor in a way that shows only in the next seek:

* a pole on or near the unit circle: the estimate claims an (almost)
  undamped mode, whose inverse zero cannot cancel the real loop's dynamics;
* a zero within ``zero_margin`` of the unit circle: it becomes an inverse
  pole that barely decays (a minimum-phase zero) or flips between the MP and
  NMP factors from seek to seek, which changes ``m_n`` and ``k_p``;
* a pole and a zero closer than ``cancellation``: a nearly cancelled pair is
  not identifiable from the data (any pair at that place fits equally
  well), yet its zero enters the inverse.

``structural`` rejects an estimate with any of these; the seek loop then
keeps the inverse it holds (as it does when an estimate cannot be inverted).
RLS itself is not touched: the next seek's data still update the estimate.
"""

from __future__ import annotations

import numpy as np

from .inversion import _roots
from .polynomials import trim_leading_zeros

__all__ = ["GUARDS", "structural_problem"]

#: ``rls.guard`` choices.
GUARDS = ("none", "structural")


def structural_problem(
    B, A, pole_radius: float, zero_margin: float, cancellation: float
) -> str | None:
    """Why the estimate ``B/A`` should not be inverted, or None if it may.

    The checks, in this order: a numerator that is identically zero; non-finite poles or
    zeros; a pole of modulus ``>= pole_radius``; a zero whose modulus is within
    ``zero_margin`` of 1; a zero closer than ``cancellation`` to a pole (module doc).

    Parameters
    ----------
    B, A : array_like
        The estimate's numerator and denominator (descending powers of ``z``; leading zero
        coefficients are dropped).
    pole_radius : float
        Largest admissible pole modulus (exclusive; ``rls.guard_pole_radius``).
    zero_margin : float
        Smallest admissible distance ``| |z| - 1 |`` of a zero from the unit circle
        (``rls.guard_zero_margin``).
    cancellation : float
        Smallest admissible distance in the ``z``-plane between a zero and a pole
        (``rls.guard_cancellation``).

    Returns
    -------
    str or None
        The first check that failed, in words; None if all pass.
    """
    p = _roots(trim_leading_zeros(A))
    try:
        z = _roots(trim_leading_zeros(B))
    except ValueError:
        return "the numerator is identically zero"
    if not (np.all(np.isfinite(p)) and np.all(np.isfinite(z))):
        return "non-finite poles or zeros"
    if p.size and np.abs(p).max() >= pole_radius:
        return f"pole of modulus {np.abs(p).max():.4f} >= {pole_radius}"
    if z.size:
        margin = np.abs(np.abs(z) - 1.0).min()
        if margin < zero_margin:
            return f"zero {margin:.2g} from the unit circle (< {zero_margin})"
        if p.size:
            gap = np.abs(z[:, None] - p[None, :]).min()
            if gap < cancellation:
                return f"pole-zero pair {gap:.2g} apart (< {cancellation}): not identifiable"
    return None
