"""Safe acceptance of the adaptive inverse (variant ``adaptive_safe``; not in the paper).

The paper re-inverts every RLS estimate (Section IV).  On the loop it was tuned on that wins;
on other loops the prefiltered equation-error estimate can lose the loop's structure (NMP zeros
gained or lost, :mod:`.structure`) and the adaptive inverse then settles far worse than the
fixed inverse of the identified model.  ``adaptive_safe`` runs the same RLS, prefilters and
covariance resetting as ``adaptive_lpf_reset``, and a supervisor decides which inverse each
seek holds, as in supervisory (switching) control with hysteresis [Morse 1996; Hespanha,
Liberzon & Morse 2003] and performance-based falsification of candidate controllers [Safonov
& Tsao 1997]: a candidate is kept only while the data it produced do not show it worse.

The rule (``acceptance.rule: supervised``), after every seek:

1. **Structure gate.**  The new estimate is a candidate only if it has the identified
   model's number of NMP zeros, no more nearly cancelled pole-zero pairs than it (within
   ``rls.guard_cancellation``), and every pole inside ``rls.guard_pole_radius``.
2. **Prediction gate** (``prediction: true``).  The candidate must explain the seeks just
   run: its output error ``e = y - B/A r`` over the last seek (simulated over the last
   :data:`HISTORY_SEEKS` seeks' measured ``r`` and ``y``, so that the seek's initial state
   is the model's own) added to its ideal response (eq. 9) must settle sooner than the fixed
   inverse's measured mean, into the settling band narrowed by ``band_margin`` (a fraction
   of ``settling.window``: the next seek's sensor noise must not carry the prediction out
   of the band).  This is the output error, not the equation error RLS minimises,
   and the test a candidate can fail before it runs: if ``B/A`` were the loop, the seek
   with its inverse would be its ideal response plus what ``B/A`` fails to explain.
3. **Start on the fixed inverse** of the identified model: it is held until it has run
   ``min_fixed_seeks`` seeks (its settling statistics exist).
4. **Probe.**  On the fixed inverse, a candidate that passes the gates is inverted and held
   (the adaptive branch; when the new estimate fails them, the last accepted estimate is
   the candidate, through the same gates) -- at once the first time, then no sooner than
   ``probe_seeks`` seeks after the last revert, the wait doubling at each revert (so a loop on
   which the adaptive branch never wins pays a number of probe seeks that grows with the log
   of the run) and starting again from ``probe_seeks`` once the adaptive branch has held for
   ``window`` seeks.
5. **Revert.**  On the adaptive branch, after each seek the mean settling time of its last
   ``window`` seeks (at most) is compared with the fixed inverse's over its last ``window``
   seeks; it reverts to the fixed inverse when
   ``mean_A > mean_F + confidence * max(std_F, 0.5) * sqrt(1/n_A + 1/n_F)``
   (a one-sided test; a censored seek counts ``k_f + 1`` samples; the 0.5-sample floor keeps a
   fixed inverse that settles in the same sample every seek from making any difference fatal).
   Otherwise a candidate that passes the gates replaces the held adaptive inverse; one that
   fails keeps it.

6. **Projection** (``projection: true``).  RLS learns from every seek, whichever inverse
   ran; but when its estimate leaves the admissible set (fails the structure gate) after an
   estimate has been accepted, the estimate is returned to the last accepted one (parameter
   projection onto the models with the identified structure, a standard modification of
   robust adaptive laws [Ioannou & Sun 1996, Sec. 4.10 and 8.5]).  Without it, the estimate
   of eq. (10)'s loop drifts within a few thousand seeks to models without the loop's NMP
   zeros (the long runs), and the supervisor could only fall back to the fixed inverse.

Why no equation-error test: the RLS estimate minimises the equation error over the data it was
fitted to, so comparing its error on those data with the held model's always favours it; the
output error of step 2 and the measured settling of the seeks run with it are the evidence.

``acceptance.rule: always`` accepts every estimate from the first seek on (``theta0``'s
inverse first): the run is then ``adaptive_lpf_reset`` bit for bit (tested).
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from .structure import Structure

__all__ = [
    "AcceptanceRule",
    "HISTORY_SEEKS",
    "PREDICTED_SEEKS",
    "RULES",
    "STD_FLOOR",
    "SeekPredictor",
    "Supervisor",
]

#: ``acceptance.rule`` choices.
RULES = ("supervised", "always")
#: Floor of the fixed inverse's settling-time spread in the revert test (samples).
STD_FLOOR = 0.5
#: Seeks of measured ``r`` and ``y`` the prediction gate simulates a candidate over (the last
#: one is compared; the earlier ones let the model's initial state settle).
HISTORY_SEEKS = 5
#: The last seeks of the history whose predicted settling times must all beat the fixed
#: inverse's mean (the worst of them is the candidate's prediction).
PREDICTED_SEEKS = 3


class SeekPredictor:
    """Step 2 of the rule: the settling time a candidate ``B/A`` predicts for its own inverse
    from the last seeks' measured data (module doc).  ``None`` when it cannot be inverted.

    Calling it with ``(B, A, u, y)`` simulates ``B/A`` from rest over the measured input ``u``
    and output ``y`` of the last seeks (at most :data:`HISTORY_SEEKS` of them, concatenated),
    adds the output error ``y - B/A u`` of each of the last :data:`PREDICTED_SEEKS` seeks to the
    ideal response of ``B/A`` to its own inverse of ``method`` (eq. 9), and returns the worst of
    their settling times (samples; a censored one counts ``N``), or ``None`` when
    :func:`.nmp_inverses.nmp_inverse` raises :class:`.inversion.InversionError`.

    Parameters
    ----------
    N : int
        Samples per seek (``k_f + 1``): the length of the ideal response and of each seek's
        part of ``u`` and ``y``.
    d : int
        Half-duration (samples) of the desired trajectory ``y_d`` of eq. (1).
    method : str
        The inverse method (:data:`.nmp_inverses.METHODS`).
    taylor_order : int
        ``m_T`` of the Taylor inverse (eq. 8); used by ``method="taylor"`` only.
    window : float
        Half-width of the settling band (tracks) the prediction must settle into: the run's
        ``settling.window`` narrowed by ``band_margin`` (:class:`AcceptanceRule`).
    """

    def __init__(self, N: int, d: int, method: str, taylor_order: int, window: float):
        from .trajectory import desired_trajectory

        self.N = N
        self.yd = desired_trajectory(d, N)
        self.method, self.taylor_order, self.window = method, taylor_order, window
        self._last = (None, None, None)  # the last candidate inverted: (B, A, inverse)

    def inverse(self, B, A):
        """The inverse :meth:`__call__` computed for these very ``B``, ``A`` objects (the last
        candidate it was called with), or None: the seek loop holds it instead of inverting
        the same model again.

        Parameters
        ----------
        B, A : array_like
            The model the caller is about to invert.

        Returns
        -------
        Inverse or None
        """
        lB, lA, inv = self._last
        return inv if (B is lB and A is lA) else None

    def __call__(self, B, A, u, y, inverse=None) -> int | None:
        """The predicted settling time (samples) of ``B/A`` with its own inverse, or ``None``.

        Parameters
        ----------
        B, A : array_like
            The candidate's numerator and denominator (descending powers of ``z``).
        u, y : ndarray, shape (k N,)
            The measured loop input ``r`` and output ``y`` (tracks) of the last ``k`` seeks,
            one after the other, each shifted to the first seek's start position.
        inverse : tuple of ndarray, optional
            ``(num, den)`` of ``B/A``'s inverse (powers of ``z^-1``, trailing zeros allowed:
            they leave the filter's output unchanged) when the caller has already computed it
            (the batched loop inverts every drive's estimate at once); else it is computed
            here and kept for :meth:`inverse`.

        Returns
        -------
        int or None
            The largest settling time over the last :data:`PREDICTED_SEEKS` seeks (``N`` for a
            censored one); ``None`` if ``B/A`` cannot be inverted.
        """
        from .inversion import InversionError
        from .libraries import lfilter
        from .nmp_inverses import nmp_inverse
        from .settling import settling_time

        if inverse is None:
            try:
                inv = nmp_inverse(B, A, self.method, self.taylor_order)
            except InversionError:
                return None
            self._last = (B, A, inv)
            inverse = (inv.num, inv.den)
        Bp = np.concatenate((np.zeros(len(A) - len(B)), B))
        num, den = (np.asarray(c, float) for c in inverse)
        ideal = lfilter(Bp, A, lfilter(num, den, self.yd))
        N = self.N
        error = (y - lfilter(Bp, A, u)).reshape(-1, N)[-PREDICTED_SEEKS:]
        st = settling_time(ideal[None] + error, 1.0, self.window)
        return int(np.where(st.censored, N, st.samples).max())


@dataclass(frozen=True)
class AcceptanceRule:
    """``adaptive_safe``'s rule (the config's ``acceptance`` section; see the module doc).

    Attributes
    ----------
    rule : {"supervised", "always"}
        :data:`RULES`: the supervisor of the module doc, or every estimate accepted
        (``adaptive_lpf_reset``).
    prediction : bool
        Apply the prediction gate (step 2).
    projection : bool
        Return an estimate that fails the structure gate to the last accepted one (step 6).
    window : int
        Seeks of each branch's settling times kept for the revert test (step 5); ``>= 1``.
    confidence : float
        Multiplier of the revert test's margin (step 5); ``>= 0``.
    probe_seeks : int
        Seeks on the fixed inverse after a revert before the first probe (step 4), doubled at
        each revert; ``>= 1``.
    min_fixed_seeks : int
        Seeks the fixed inverse runs before the first probe (step 3); ``>= 1``.
    band_margin : float
        Fraction of ``settling.window`` by which the prediction gate narrows the settling band
        (step 2); in ``[0, 1)``.

    Raises
    ------
    ValueError
        If ``rule`` is not in :data:`RULES`, ``window``, ``probe_seeks`` or
        ``min_fixed_seeks`` is below 1, ``confidence`` is negative (or NaN) or ``band_margin``
        is outside ``[0, 1)``.
    """

    rule: str = "supervised"
    prediction: bool = True
    projection: bool = True
    window: int = 50
    confidence: float = 2.0
    probe_seeks: int = 10
    min_fixed_seeks: int = 5
    band_margin: float = 0.3

    def __post_init__(self):
        if self.rule not in RULES:
            raise ValueError(f"acceptance rule must be one of {RULES}, got {self.rule!r}")
        if self.window < 1 or self.probe_seeks < 1 or self.min_fixed_seeks < 1:
            raise ValueError("acceptance window, probe_seeks and min_fixed_seeks must be >= 1")
        if not self.confidence >= 0:
            raise ValueError(f"acceptance confidence must be >= 0, got {self.confidence}")
        if not 0 <= self.band_margin < 1:
            raise ValueError(f"acceptance band_margin must be in [0, 1), got {self.band_margin}")


class Supervisor:
    """Which inverse the next seek holds: the fixed one or the adaptive one (module doc).

    ``after_seek`` returns ``"fixed"`` (hold the fixed inverse again), ``"adapt"`` (invert the
    new estimate and hold it), ``"readopt"`` (hold the last accepted estimate again) or
    ``"keep"`` (hold what is held).

    Parameters
    ----------
    rule : AcceptanceRule
        The rule's settings (``window``, ``confidence``, ``probe_seeks``, ...).
    reference : Structure
        The identified model's structure, which the structure gate (step 1) compares against.
    pole_radius : float
        Every pole of a candidate must have a modulus below it (``rls.guard_pole_radius``).
    cancellation : float
        Pole-zero distance below which a pair counts as nearly cancelled
        (``rls.guard_cancellation``).
    censored_value : int
        The settling time (samples) a censored seek counts in the revert test (``k_f + 1``).
    predictor : SeekPredictor, optional
        The prediction gate (step 2); ignored when ``rule.prediction`` is false, and without
        it only the structure gate applies.
    """

    def __init__(
        self,
        rule: AcceptanceRule,
        reference: Structure,
        pole_radius: float,
        cancellation: float,
        censored_value: int,
        predictor: SeekPredictor | None = None,
    ):
        self.rule = rule
        self.predictor = predictor if rule.prediction else None
        self.reference = reference
        self.pole_radius = pole_radius
        self.cancellation = cancellation
        self.censored_value = censored_value
        self.adaptive = False  # the branch held in the seek just run
        self.accepted = None  # the last estimate accepted (B, A)
        self.structure_ok = True  # the last estimate passed the structure gate
        self._fixed = deque(maxlen=rule.window)
        self._fixed_cache = None  # _fixed_stats() of _fixed as it is
        self._adapt = deque(maxlen=rule.window)
        self._seek = 0
        self._next_probe = 0
        self._wait = rule.probe_seeks

    def admissible(self, B, A, structure: Structure | None = None) -> bool:
        """The structure gate (step 1): ``B/A`` has the identified model's structure.

        Parameters
        ----------
        B, A : array_like
            The estimate's numerator and denominator (descending powers of ``z``).
        structure : Structure, optional
            ``B/A``'s structure (with :attr:`cancellation`) when already computed.

        Returns
        -------
        bool
            True if ``B/A`` has the reference's number of NMP zeros, no more nearly cancelled
            pole-zero pairs than it and every pole of modulus below ``pole_radius``.
        """
        s = Structure.of(B, A, cancellation=self.cancellation) if structure is None else structure
        return (
            s.n_nmp == self.reference.n_nmp
            and s.cancelled_pairs <= self.reference.cancelled_pairs
            and s.max_pole < self.pole_radius
        )

    def passes(self, B, A, u=None, y=None, admissible: bool | None = None, inverse=None) -> bool:
        """The structure gate (step 1) and, with a predictor and the last seeks' data, the
        prediction gate (step 2): the predicted settling time below the fixed inverse's mean.

        Parameters
        ----------
        B, A : array_like
            The candidate's numerator and denominator (descending powers of ``z``).
        u, y : ndarray, optional
            The last seeks' measured input and output (:meth:`SeekPredictor.__call__`);
            without ``u`` the prediction gate is skipped.
        admissible : bool, optional
            The structure gate's result when already known (:meth:`admissible` is not run).
        inverse : tuple of ndarray, optional
            ``(num, den)`` of the candidate's inverse when already known
            (:meth:`SeekPredictor.__call__`).

        Returns
        -------
        bool
            True if the candidate passes both gates.
        """
        if not (self.admissible(B, A) if admissible is None else admissible):
            return False
        if self.predictor is None or u is None:
            return True
        predicted = self.predictor(B, A, u, y, inverse)
        return predicted is not None and predicted < self._fixed_stats()[0]

    def _worse(self) -> bool:
        """Step 5: the mean of the adaptive branch's last ``k`` seeks, for every ``k`` up to
        ``window``, against the fixed inverse's (so one seek far worse reverts at once, and a
        small excess reverts once enough seeks show it)."""
        f_mean, spread, f_size = self._fixed_stats()
        scale = self.rule.confidence * spread
        total = 0.0  # the running sum of the last k seeks: numpy's cumsum, in Python floats
        for k, t in enumerate(reversed(self._adapt), start=1):
            total += t
            if total / k > f_mean + scale * math.sqrt(1.0 / k + 1.0 / f_size):
                return True
        return False

    def _fixed_stats(self) -> tuple[float, float, int]:
        """The fixed branch's mean settling time, its spread (``std``, ``ddof=1``, floored at
        :data:`STD_FLOOR`) and its seek count, over its last ``window`` seeks.  They change
        only when a fixed-inverse seek is recorded, so they are computed once per change (the
        adaptive branch compares against them after every one of its seeks)."""
        if self._fixed_cache is None:
            f = np.asarray(self._fixed, float)
            spread = max(float(f.std(ddof=1)) if f.size > 1 else 0.0, STD_FLOOR)
            self._fixed_cache = (float(f.mean()), spread, f.size)
        return self._fixed_cache

    def after_seek(
        self, settling: int, censored: bool, B, A, u=None, y=None, inverse=None, structure=None
    ) -> str:
        """Record the seek just run; decide the next seek's inverse.

        Also sets :attr:`structure_ok` (whether the estimate passed the structure gate; always
        True without projection) for the caller's projection (step 6).

        Parameters
        ----------
        settling : int
            The settling time of the seek just run (samples).
        censored : bool
            The seek did not settle within it (counts ``censored_value``).
        B, A : array_like
            The new RLS estimate's numerator and denominator (descending powers of ``z``).
        u, y : ndarray, optional
            The last seeks' measured input and output, for the prediction gate.
        inverse : tuple of ndarray, optional
            ``(num, den)`` of the new estimate's inverse when the caller has computed it
            (:meth:`SeekPredictor.__call__`).
        structure : Structure, optional
            ``Structure.of(B, A, cancellation)`` when the caller has computed it
            (:meth:`.structure.Structure.of_rows` for a batch's drives at once).

        Returns
        -------
        str
            ``"fixed"``, ``"adapt"``, ``"readopt"`` or ``"keep"`` (the class doc).
        """
        self._seek += 1
        # once per seek: the gate and the projection
        admissible = self.admissible(B, A, structure)
        self.structure_ok = admissible if self.rule.projection else True
        t = self.censored_value if censored else int(settling)
        if self.adaptive:
            self._adapt.append(t)
        else:
            self._fixed.append(t)
            self._fixed_cache = None
        if self.adaptive and len(self._adapt) == self.rule.window:
            self._wait = self.rule.probe_seeks  # it held a whole window: back-off forgiven
        if self.adaptive and self._worse():
            self.adaptive = False
            self._adapt.clear()
            self._next_probe = self._seek + self._wait
            self._wait *= 2
            return "fixed"
        if not self.adaptive and (
            len(self._fixed) < self.rule.min_fixed_seeks or self._seek < self._next_probe
        ):
            return "keep"
        if self.passes(B, A, u, y, admissible, inverse):
            self.adaptive = True
            return "adapt"
        if not self.adaptive and self.accepted is not None and self.passes(*self.accepted, u, y):
            self.adaptive = True  # probe with the last accepted estimate (step 4)
            return "readopt"
        return "keep"

    def inverse(self, B, A):
        """The prediction gate's inverse of these ``B``, ``A`` objects, if it computed one
        (:meth:`SeekPredictor.inverse`), else None.

        Parameters
        ----------
        B, A : array_like
            The model about to be inverted.

        Returns
        -------
        Inverse or None
        """
        return None if self.predictor is None else self.predictor.inverse(B, A)

    def accept(self, B, A) -> None:
        """The estimate ``B/A`` was inverted and is held: the last accepted estimate.

        Parameters
        ----------
        B, A : array_like
            The estimate's numerator and denominator (copied).
        """
        self.accepted = (np.asarray(B, float).copy(), np.asarray(A, float).copy())

    def inversion_failed(self) -> None:
        """The estimate ``after_seek`` chose could not be inverted: the held inverse stays
        (on the fixed branch that is the fixed inverse)."""
        if not self._adapt:
            self.adaptive = False
