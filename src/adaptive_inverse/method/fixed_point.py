"""Fixed-point arithmetic as a DSP does it, simulated exactly with integers, and the RLS of
eq. (14)-(16) in it (with ``P`` updated, or held: the paper's fixed covariance, Section VI).

A stored value is an integer ``q`` in a ``W``-bit two's-complement word with ``f`` fractional
bits (its binary point): it stands for ``q 2^-f``.  Each quantity of the algorithm (the cached
regressors, ``theta``, ``P``, ``P phi``, the denominator of eq. (15), its reciprocal, the gain,
the error) has its own binary point, chosen as a DSP programmer chooses it: from the largest
magnitude the quantity takes in a float64 simulation of the same algorithm, with one bit of
headroom (:func:`frac_bits`, :class:`RangeRecordingRLS`).  Then:

* products are exact and sums of them are accumulated exactly: the accumulator has ``2W + 8``
  bits (a DSP's 40-bit accumulator for 16-bit words, 56 for 24, 72 for 32), which no sum of at
  most 256 products of words can overflow;
* a result is stored once, rounded to nearest with ties towards ``+inf`` (add half an LSB, shift
  right) and saturated to the word (:func:`round_shift`, :func:`store`); every saturation is
  counted;
* the one division per sample is a reciprocal ``1 / (lambda + phi^T P phi)``, rounded the same
  way; a denominator that is not positive (``P`` no longer positive definite in the words)
  skips the sample's update and is counted as a lost update.

Integers are numpy ``int64`` where a product of two words fits (``W <= 32``) and Python
integers (``object`` arrays) where a sum of products may not: every step is exact, which
``tests/method/test_fixed_point.py`` checks against :class:`fractions.Fraction` arithmetic.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..errors import FixedPointError

__all__ = [
    "FixedPointError",
    "FixedPointKernel",
    "QUANTITIES",
    "RangeRecordingRLS",
    "Saturation",
    "WORDS",
    "WordFormat",
    "accumulate",
    "dot",
    "frac_bits",
    "matvec",
    "mul",
    "quantize",
    "reciprocal",
    "round_shift",
    "scaling",
    "shift_int",
    "store",
    "to_float",
]


@dataclass(frozen=True)
class WordFormat:
    """A DSP's word: ``word_bits``-bit two's complement, ``2 word_bits + 8``-bit accumulator;
    named by its fractional bits at full scale (``q15`` is a 16-bit word).

    Attributes
    ----------
    name : str
        The format's name (``"q15"``, ``"q23"``, ``"q31"``: :data:`WORDS`).
    word_bits : int
        ``W``, the bits of a stored word including the sign; in ``8 .. 32``.
    headroom_bits : int
        Bits left unused above a quantity's largest recorded magnitude when its binary point
        is chosen (:func:`frac_bits`).

    Raises
    ------
    FixedPointError
        If ``word_bits`` is outside ``8 .. 32``.
    """

    name: str
    word_bits: int
    headroom_bits: int = 1

    def __post_init__(self):
        if not 8 <= self.word_bits <= 32:
            raise FixedPointError(f"word_bits must be in 8..32, got {self.word_bits}")

    @property
    def accumulator_bits(self) -> int:
        return 2 * self.word_bits + 8

    @property
    def lo(self) -> int:
        return -(1 << (self.word_bits - 1))

    @property
    def hi(self) -> int:
        return (1 << (self.word_bits - 1)) - 1

    def describe(self) -> str:
        return f"{self.word_bits}-bit words, {self.accumulator_bits}-bit accumulator"


#: The word formats of the precision table: a 16-, 24- and 32-bit fixed-point DSP.
WORDS = {w.name: w for w in (WordFormat("q15", 16), WordFormat("q23", 24), WordFormat("q31", 32))}


def frac_bits(max_abs: float, word: WordFormat) -> int:
    """The binary point that holds ``max_abs`` with ``word.headroom_bits`` to spare:
    the largest ``f`` with ``max_abs 2^(f + headroom) < 2^(W - 1)``.

    Parameters
    ----------
    max_abs : float
        The largest magnitude the quantity takes (its float64 range); ``<= 0`` (never
        nonzero) gives the binary point of a quantity below 1.
    word : WordFormat
        The word the quantity is stored in (``word_bits``, ``headroom_bits``).

    Returns
    -------
    int
        The number of fractional bits ``f`` (negative when ``max_abs`` needs more integer
        bits than the word has).

    Raises
    ------
    FixedPointError
        If ``max_abs`` is not finite.
    """
    if not math.isfinite(max_abs):
        raise FixedPointError(f"cannot scale a quantity whose range is {max_abs}")
    if max_abs <= 0.0:
        return word.word_bits - 1 - word.headroom_bits
    _, e = math.frexp(max_abs)  # max_abs < 2^e
    return word.word_bits - 1 - word.headroom_bits - e


class Saturation:
    """Clips to the word and counts the values that did not fit (one count per element).

    Parameters
    ----------
    word : WordFormat
        The word whose range ``lo .. hi`` values are clipped to.

    Attributes
    ----------
    count : int
        The number of values clipped so far.
    """

    def __init__(self, word: WordFormat):
        self.word = word
        self.count = 0
        self._lo, self._hi = word.lo, word.hi  # read per stored value: kept, not recomputed

    def __call__(self, q):
        """``q`` (int64, or Python integers) clipped to the word, as int64.

        Parameters
        ----------
        q : array_like of int
            Integers (int64, or an ``object`` array of Python integers).

        Returns
        -------
        ndarray of int64
            ``q`` clipped to ``word.lo .. word.hi``; every clipped element adds 1 to ``count``.
        """
        lo, hi = self._lo, self._hi
        a = np.asarray(q)
        if a.dtype == object:  # beyond int64: clip first, exactly
            over = int(np.count_nonzero((a > hi) | (a < lo)))
            if over:
                self.count += over
                a = np.where(a > hi, hi, np.where(a < lo, lo, a))
            return a.astype(np.int64)
        if a.size and (a.max() > hi or a.min() < lo):
            c = np.minimum(np.maximum(a, lo), hi)
            self.count += int(np.count_nonzero(c != a))
            return c
        return a

    def scalar(self, v: int) -> int:
        """One Python integer clipped to the word (counted).

        Parameters
        ----------
        v : int
            The value.

        Returns
        -------
        int
            ``v`` clipped to ``word.lo .. word.hi``.
        """
        if v > self._hi:
            self.count += 1
            return self._hi
        if v < self._lo:
            self.count += 1
            return self._lo
        return v


def shift_int(v: int, s: int) -> int:
    """:func:`round_shift` of one Python integer.

    Parameters
    ----------
    v : int
        The value.
    s : int
        Bits to shift right, rounding to nearest with ties towards ``+inf`` (``s > 0``), or
        to shift left exactly (``s <= 0``).

    Returns
    -------
    int
        ``round(v / 2^s)``.
    """
    return (v + (1 << (s - 1))) >> s if s > 0 else v << -s


def quantize(x, f: int, sat: Saturation):
    """Float ``x`` to the word with ``f`` fractional bits: round to nearest (ties up), saturate.

    Parameters
    ----------
    x : array_like of float
        The values.
    f : int
        Fractional bits (binary point) of the word.
    sat : Saturation
        The word's saturation (counts the values that do not fit).

    Returns
    -------
    ndarray of int64
        The stored integers ``q``, standing for ``q 2^-f``.
    """
    w = sat.word
    scaled = np.ldexp(np.asarray(x, float), f)  # exact: a power of two
    scaled = np.clip(scaled, w.lo - 1.0, w.hi + 1.0)  # outside: saturates either way
    return sat(np.floor(scaled + 0.5).astype(np.int64))


def to_float(q, f: int):
    """The value a word with ``f`` fractional bits stands for (exact for ``W <= 53``).

    Parameters
    ----------
    q : array_like of int
        Stored integers.
    f : int
        Their fractional bits.

    Returns
    -------
    ndarray of float
        ``q 2^-f``.
    """
    return np.ldexp(np.asarray(q, np.int64).astype(float), -f)


def round_shift(t, s: int):
    """``round(t / 2^s)``, ties towards ``+inf``, exactly: ``floor((t + 2^(s-1)) / 2^s)`` for
    ``s > 0``, ``t 2^-s`` for ``s <= 0``.  ``t`` int64 with ``|t| < 2^62`` (a product of two
    words) or Python integers (``object``); a left shift returns Python integers.

    Parameters
    ----------
    t : int or array_like of int
        The values (int64 or Python integers).
    s : int
        Bits to shift right (``s > 0``, rounded) or left (``s < 0``, exact).

    Returns
    -------
    ndarray
        int64 for a right shift of int64 ``t``, Python integers (``object``) otherwise.
    """
    t = np.asarray(t, dtype=object) if isinstance(t, int) else np.asarray(t)
    if t.dtype == object:
        if s > 0:
            return (t + (1 << (s - 1))) >> s
        return t << (-s) if s < 0 else t
    if s <= 0:
        return round_shift(t.astype(object), s)
    if s > 62:  # |t| < 2^62 <= 2^(s-1): every value rounds to 0
        return np.zeros_like(t)
    return (t + np.int64(1 << (s - 1))) >> np.int64(s)


def mul(a, b, s: int, sat: Saturation):
    """Element-wise products of words (exact in int64), rounded by ``s`` bits, saturated.

    Parameters
    ----------
    a, b : array_like of int
        Words (broadcast against each other).
    s : int
        Bits the products are shifted right by (:func:`round_shift`): the factors' fractional
        bits minus the result's.
    sat : Saturation
        The result word's saturation.

    Returns
    -------
    ndarray of int64
        The stored products.
    """
    return sat(round_shift(np.multiply(a, b, dtype=np.int64), s))


#: The accumulator is held as ``2^16 hi + lo`` in two int64: every partial sum of at most 256
#: products of 32-bit words with one factor split into 16-bit halves fits.
_SPLIT = 16


def accumulate(a, b, axis: int = -1):
    """``sum(a * b)`` over ``axis`` of words, exactly, as the pair ``(hi, lo)`` with value
    ``2^16 hi + lo`` (the accumulator): ``b = 2^16 (b >> 16) + (b & 0xFFFF)``.

    Parameters
    ----------
    a, b : array_like of int
        Words (int64; broadcast against each other).
    axis : int
        The axis summed over.

    Returns
    -------
    hi, lo : ndarray of int64
        The accumulator pair.
    """
    a, b = np.asarray(a, np.int64), np.asarray(b, np.int64)
    hi = np.sum(a * (b >> _SPLIT), axis=axis)
    lo = np.sum(a * (b & 0xFFFF), axis=axis)
    return hi, lo


def matvec(M, v):
    """``M @ v`` of words, exactly, as the accumulator pair (see :func:`accumulate`).

    Parameters
    ----------
    M : array_like of int
        A matrix of words (int64).
    v : array_like of int
        A vector (or matrix) of words (int64), split into 16-bit halves.

    Returns
    -------
    hi, lo : ndarray of int64
        The accumulator pair of ``M @ v``.
    """
    M, v = np.asarray(M, np.int64), np.asarray(v, np.int64)
    return M @ (v >> _SPLIT), M @ (v & 0xFFFF)


def store(acc, s: int, sat: Saturation):
    """The accumulator ``(hi, lo)`` rounded by ``s`` bits (ties up) and saturated to a word.

    Parameters
    ----------
    acc : tuple of ndarray
        The accumulator pair ``(hi, lo)``, value ``2^16 hi + lo`` (:func:`accumulate`,
        :func:`matvec`).
    s : int
        Bits shifted right (rounded; left for ``s < 0``).
    sat : Saturation
        The result word's saturation.

    Returns
    -------
    ndarray of int64
        The stored words.
    """
    hi, lo = acc
    if s > _SPLIT:  # floor((2^16 hi + lo + 2^(s-1)) / 2^s) = round(hi + floor(lo / 2^16), s - 16)
        return sat(round_shift(hi + (lo >> _SPLIT), s - _SPLIT))
    if s == _SPLIT:
        return sat(hi + (lo >> _SPLIT) + (((lo & 0xFFFF) + (1 << (_SPLIT - 1))) >> _SPLIT))
    total = np.asarray(hi).astype(object) * (1 << _SPLIT) + np.asarray(lo).astype(object)
    return sat(round_shift(total, s))


def dot(a, b, s: int, sat: Saturation):
    """A stored dot product: :func:`accumulate` then :func:`store`.

    Parameters
    ----------
    a, b : array_like of int
        Words (int64), summed over the last axis.
    s : int
        Bits the exact sum is shifted right by (rounded).
    sat : Saturation
        The result word's saturation.

    Returns
    -------
    ndarray of int64
        The stored dot product(s).
    """
    return store(accumulate(a, b), s, sat)


def reciprocal(d: int, fd: int, fr: int, sat: Saturation) -> int | None:
    """``round(2^fr / (d 2^-fd))``: the reciprocal of a positive word ``d`` (``fd`` fractional
    bits) with ``fr`` fractional bits, ties up; None if ``d <= 0``.

    Parameters
    ----------
    d : int
        The divisor's word.
    fd : int
        The divisor's fractional bits.
    fr : int
        The reciprocal's fractional bits.
    sat : Saturation
        The reciprocal word's saturation.

    Returns
    -------
    int or None
        The stored reciprocal, saturated; None for a divisor that is not positive.
    """
    d = int(d)
    if d <= 0:
        return None
    if fr + fd >= 0:
        num = 1 << (fr + fd)
    else:  # 2^(fr + fd) < 1: scale the divisor instead
        num, d = 1, d << -(fr + fd)
    return sat.scalar((2 * num + d) // (2 * d))


# --- the RLS of eq. (14)-(16), the float64 range recording and the fixed-point run

#: The quantities of the per-sample update, each with its own binary point.
QUANTITIES = ("phi", "theta", "P", "Pphi", "den", "rec", "k", "e")


class RangeRecordingRLS:
    """Eq. (14)-(16) in float64, sample by sample, in exactly the arithmetic of
    :func:`.rls.rls_reference` (or, with ``P`` held, :func:`.rls.fixed_gain_block`), recording
    on the side the largest magnitude of every quantity of :data:`QUANTITIES` and the smallest
    diagonal entry of ``P``: the simulation a fixed-point scaling is chosen from.

    Attributes
    ----------
    ranges : dict
        Largest magnitude recorded so far of each quantity of :data:`QUANTITIES` (``phi``
        includes the targets ``y``).
    p_diag_min : float
        Smallest diagonal entry of ``P`` at the end of a block so far (``inf`` before any).
    """

    def __init__(self):
        self.ranges = dict.fromkeys(QUANTITIES, 0.0)
        self.p_diag_min = math.inf

    def _note(self, **values):
        for k, v in values.items():
            self.ranges[k] = max(self.ranges[k], float(np.max(np.abs(v))))

    def block(self, theta, P, Phi, Y, forgetting=1.0, hold=False):
        """RLS over one seek's rows; ``hold``: ``P`` is not updated (eq. 14-15 only).

        Parameters
        ----------
        theta : array_like, shape (q,)
            The estimate before the seek.
        P : array_like, shape (q, q)
            The covariance before the seek.
        Phi : ndarray, shape (N, q)
            The seek's regressors (eq. 12), one row per sample.
        Y : ndarray, shape (N,)
            The seek's targets.
        forgetting : float
            ``lambda`` of eq. (15)-(16).
        hold : bool
            Hold ``P`` (the fixed covariance, :func:`.rls.fixed_gain_block`'s arithmetic).

        Returns
        -------
        theta, P : ndarray
            The estimate and covariance after the seek (float64).
        """
        from .rls import fixed_gain_step, rls_step

        theta, P = np.array(theta, float), np.array(P, float)
        self._note(phi=Phi, theta=theta, P=P)
        self._note(phi=Y)
        seen = {k: [] for k in ("Pphi", "den", "rec", "k", "e", "P", "theta")}
        for phi, y in zip(Phi, Y, strict=True):
            Pphi = P @ phi
            den = forgetting + phi @ Pphi
            e = y - phi @ theta
            seen["Pphi"].append(Pphi)
            seen["den"].append(den)
            seen["rec"].append(1.0 / den)
            seen["k"].append(Pphi / den)
            seen["e"].append(e)
            if hold:  # fixed_gain_block's arithmetic
                theta = fixed_gain_step(theta, P, phi, y, forgetting)
            else:
                theta, P = rls_step(theta, P, phi, y, forgetting)
                seen["P"].append(P)
            seen["theta"].append(theta)
        # the block's largest magnitudes at once (a maximum does not depend on the order)
        self._note(**{k: np.array(v) for k, v in seen.items() if v})
        self.p_diag_min = min(self.p_diag_min, float(np.min(np.diag(P))))
        return theta, P


class FixedPointKernel:
    """Eq. (14)-(16), or eq. (14)-(15) with ``P`` held (the fixed covariance), on words of
    ``word`` with the binary points ``frac`` (one per quantity of :data:`QUANTITIES`).

    Per sample, in this order (each result stored once: rounded, saturated): ``P phi``; the
    denominator ``lambda + phi^T (P phi)``; its reciprocal (the one division); the gain
    ``k = (P phi) rec`` (eq. 15); the error ``e = y - phi^T theta`` (``y`` aligned in the
    accumulator); ``theta + k e`` (eq. 14); with ``P`` updated, ``P - k (P phi)^T`` on the upper
    triangle, mirrored (eq. 16), and ``P / lambda`` as ``P`` times the stored ``1 / lambda``.

    Parameters
    ----------
    word : WordFormat
        The DSP's word.
    frac : dict
        Fractional bits of each quantity of :data:`QUANTITIES` (:func:`scaling`); other keys
        are ignored.
    forgetting : float
        ``lambda`` of eq. (15)-(16), stored in the denominator's format (and ``1 / lambda``,
        for ``lambda != 1``, in its own).
    compiled : bool
        Run :meth:`block` and :meth:`held_block` through the compiled kernel
        (:mod:`.fixed_point_compiled`: the same words and counts, some hundred times faster);
        false: the numpy rows (:meth:`sample`), the reference it is tested against.

    Attributes
    ----------
    sat : Saturation
        The saturation of every stored result (its ``count``).
    lost : int
        Samples whose update was skipped (denominator not positive).

    Raises
    ------
    FixedPointError
        If ``frac`` lacks a quantity, or ``theta``'s binary point is outside
        ``0 .. word_bits - 1``.
    """

    def __init__(
        self, word: WordFormat, frac: dict, forgetting: float = 1.0, compiled: bool = True
    ):
        self.compiled = bool(compiled)
        missing = set(QUANTITIES) - set(frac)
        if missing:
            raise FixedPointError(f"no binary point for {sorted(missing)}")
        self.word, self.f = word, {k: int(frac[k]) for k in QUANTITIES}
        if not 0 <= self.f["theta"] <= word.word_bits - 1:
            raise FixedPointError(
                f"theta's binary point must be in 0..{word.word_bits - 1}, got {self.f['theta']}"
            )
        self.sat = Saturation(word)
        self.lost = 0
        f, sat = self.f, self.sat
        self.lam = int(quantize(forgetting, f["den"], sat))  # lambda in the denominator's format
        # 1 / lambda for P / lambda (eq. 16), with its own binary point
        self.f_lam = frac_bits(1.0 / forgetting, word)
        self.inv_lam = None if forgetting == 1.0 else quantize(1.0 / forgetting, self.f_lam, sat)

    def _estimate(self, theta: list, phi: list, y: int, k: list) -> list:
        """Eq. (14) on one row, in Python integers: the error ``e = y - phi^T theta`` (``y``
        aligned to the product's binary point in the accumulator) stored, then
        ``theta + k e`` stored element by element."""
        f, sat = self.f, self.sat.scalar
        acc = (y << f["theta"]) - sum(map(int.__mul__, phi, theta))
        e = sat(shift_int(acc, f["phi"] + f["theta"] - f["e"]))
        s = f["k"] + f["e"] - f["theta"]
        return [sat(t + sat(shift_int(kk * e, s))) for t, kk in zip(theta, k, strict=True)]

    def sample(self, theta, P, phi, y, hold: bool):
        """One sample's update on words; returns new ``(theta, P)`` (int64).

        Parameters
        ----------
        theta : ndarray of int64, shape (q,)
            The estimate's words.
        P : ndarray of int64, shape (q, q)
            The covariance's words.
        phi : ndarray of int64, shape (q,)
            The sample's regressor words.
        y : int
            The sample's target word (``phi``'s binary point).
        hold : bool
            Hold ``P`` (eq. 14-15 only).

        Returns
        -------
        theta, P : ndarray of int64
            After the sample; unchanged if the update was lost.
        """
        f, sat = self.f, self.sat
        Pphi = store(matvec(P, phi), f["P"] + f["phi"] - f["Pphi"], sat)
        den = sat(self.lam + dot(phi, Pphi, f["phi"] + f["Pphi"] - f["den"], sat))
        rec = reciprocal(den, f["den"], f["rec"], sat)
        if rec is None:  # P not positive definite in the words: the update is skipped
            self.lost += 1
            return theta, P
        k = mul(Pphi, rec, f["Pphi"] + f["rec"] - f["k"], sat)  # eq. (15)
        theta = np.array(self._estimate(theta.tolist(), phi.tolist(), int(y), k.tolist()))
        if not hold:  # eq. (16), symmetric: the upper triangle (diagonal included) mirrored
            dP = mul(k[:, None], Pphi[None, :], f["k"] + f["Pphi"] - f["P"], sat)
            P = sat(P - np.where(_upper(dP.shape[0]), dP, dP.T))
            if self.inv_lam is not None:
                P = mul(P, self.inv_lam, self.f_lam, sat)
        return theta, P

    def block(self, theta, P, Phi, Y):
        """Eq. (14)-(16) over one seek's rows (words).

        Parameters
        ----------
        theta : ndarray of int64, shape (q,)
            The estimate's words.
        P : ndarray of int64, shape (q, q)
            The covariance's words.
        Phi : ndarray of int64, shape (N, q)
            The seek's regressor words.
        Y : ndarray of int64, shape (N,)
            The seek's target words.

        Returns
        -------
        theta, P : ndarray of int64
            After the seek.
        """
        done = self._compiled(theta, P, Phi, Y, update_p=True)
        if done is not None:
            return done
        for phi, y in zip(Phi, Y, strict=True):
            theta, P = self.sample(theta, P, phi, y, hold=False)
        return theta, P

    def _compiled(self, theta, P, Phi, Y, update_p: bool):
        """The rows through :func:`.fixed_point_compiled.compiled_block` (the same words and
        counts as :meth:`sample` row by row), its counts added to ``sat`` and ``lost``; None
        where it does not apply (or ``compiled`` is false): the numpy rows then run."""
        if not self.compiled:
            return None
        from .fixed_point_compiled import compiled_block

        points = [self.f[k] for k in QUANTITIES]
        done = compiled_block(
            theta, P, Phi, Y, points, self.lam, self.inv_lam, self.f_lam, self.word, update_p
        )
        if done is None:
            return None
        theta, P, saturations, lost = done
        self.sat.count += saturations
        self.lost += lost
        return theta if not update_p else (theta, P)

    def held_block(self, theta, P, Phi, Y):
        """Eq. (14)-(15) with ``P`` held over one seek's rows: the gains depend on ``phi`` and
        the held ``P`` only, so they are computed for all rows at once (the same words as
        :meth:`sample` with ``hold=True`` row by row); the estimate runs row by row.

        Parameters
        ----------
        theta : array_like of int64, shape (q,)
            The estimate's words.
        P : ndarray of int64, shape (q, q)
            The held covariance's words (symmetric).
        Phi : array_like of int64, shape (N, q)
            The seek's regressor words.
        Y : array_like of int64, shape (N,)
            The seek's target words.

        Returns
        -------
        ndarray of int64, shape (q,)
            The estimate's words after the seek.
        """
        done = self._compiled(theta, P, Phi, Y, update_p=False)
        if done is not None:
            return done
        f, sat = self.f, self.sat
        Phi = np.asarray(Phi, np.int64)
        Pphi = store(matvec(Phi, P), f["P"] + f["phi"] - f["Pphi"], sat)  # P symmetric
        den = sat(self.lam + store(accumulate(Phi, Pphi, 1), f["phi"] + f["Pphi"] - f["den"], sat))
        rec = [reciprocal(d, f["den"], f["rec"], sat) for d in den]
        ok = np.array([r is not None for r in rec])
        self.lost += int(np.count_nonzero(~ok))
        recs = np.array([r for r in rec if r is not None], np.int64)
        K = mul(Pphi[ok], recs[:, None], f["Pphi"] + f["rec"] - f["k"], sat)  # eq. (15)
        th = np.asarray(theta, np.int64).tolist()
        for phi, y, k in zip(Phi[ok].tolist(), np.asarray(Y)[ok].tolist(), K.tolist(), strict=True):
            th = self._estimate(th, phi, y, k)
        return np.array(th, np.int64)


@lru_cache(maxsize=8)
def _upper(q: int) -> np.ndarray:
    """The upper triangle, diagonal included, of a ``q x q`` matrix (read-only mask)."""
    mask = np.triu(np.ones((q, q), bool))
    mask.setflags(write=False)
    return mask


def scaling(ranges: dict, word: WordFormat) -> dict:
    """Binary points of :data:`QUANTITIES` from a float64 run's ranges
    (:class:`RangeRecordingRLS`).

    Parameters
    ----------
    ranges : dict
        Largest magnitude of each quantity of :data:`QUANTITIES` (``RangeRecordingRLS.ranges``).
    word : WordFormat
        The word they are stored in.

    Returns
    -------
    dict
        Fractional bits of each quantity (:func:`frac_bits`).
    """
    return {k: frac_bits(ranges[k], word) for k in QUANTITIES}
