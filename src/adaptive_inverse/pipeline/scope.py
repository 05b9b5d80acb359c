"""Which studies apply to the loop of ``plant.model_file``: the one place that adapts
the paper's assumptions to another loop, or steps a study aside with the reason.

The study was calibrated on the paper's loop, eq. (10).  Several of its parts
carry an assumption made for that loop:

* **the STW add-ons** calibrated against the paper's figures: the Dahl pivot
  friction (``plant.pivot_*``: a 400 Hz pre-sliding resonance set against the
  nonadaptive mean and worst seek of Figs. 4-5) and the 6.8 kHz structural mode
  (``plant.mode_*``: under eq. (10)'s 7.35 kHz Nyquist frequency);
* **the sensitivity scenarios** that vary those add-ons;
* **the fidelity bands** and **the paper's reported numbers** (readings of the
  paper's figures and tables, about its loop only);
* **the mechanism study** (the pivot's loop during the identification against
  the loop during the seeks: nothing to compare without pivot friction);
* **the population's spread** of the dominant pole pair's damping (a relative
  spread that must keep every drive's damping in (0, 1)).

``plant.calibration`` is the one key that decides: ``paper`` applies the
calibrated add-ons as the ``plant`` keys give them, ``generic`` turns the pivot
friction and the structural mode off (the encoder ripple, sensor noise,
quantisation and disturbance stay as configured: every STW has them), and
``auto`` (the default) is ``paper`` on eq. (10) and ``generic`` on any other
loop.  :func:`resolve` returns the config the study runs with and a
:class:`StudyScope` that lists what was adapted and what stepped aside, each
with a sentence saying why; the paper prints them.

Kept free of heavy imports (numpy only): the workflow resolves the scope while it
builds the DAG.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field

import numpy as np

from ..stw.loop import PACKAGE_DATA, ClosedLoop, load_closed_loop

__all__ = [
    "CALIBRATED_PLANT_KEYS",
    "StudyScope",
    "auto_corner_hz",
    "is_paper_loop",
    "resolve",
    "resolved_calibration",
]

#: The ``plant`` keys of the add-ons calibrated for the paper's drive.
CALIBRATED_PLANT_KEYS = (
    "pivot_freq_hz",
    "pivot_breakaway",
    "pivot_damping",
    "pivot_reference_rms",
    "mode_freq_hz",
    "mode_zero_freq_hz",
    "mode_damping",
    "loop_gain_drift",
)


@dataclass(frozen=True)
class StudyScope:
    """What the study is on this loop.

    Attributes
    ----------
    loop_name : str
        The loop's name (its file's ``name``).
    paper_loop : bool
        Whether ``plant.model_file`` is eq. (10) (same coefficients and sample time).
    calibration : str
        ``paper`` or ``generic``: ``plant.calibration`` resolved.
    notes : tuple of dict
        One per adaptation or step aside: ``study``, ``status`` (``adapted`` or
        ``stepped aside``) and ``why`` (a sentence).
    """

    loop_name: str
    paper_loop: bool
    calibration: str
    notes: tuple = field(default_factory=tuple)

    def stepped_aside(self, study: str) -> str | None:
        """Why ``study`` stepped aside on this loop (None when it runs).

        Parameters
        ----------
        study : str
            A note's ``study`` (``pivot friction``, ``mechanism``, ``fidelity`` ...).

        Returns
        -------
        str or None
            The first ``stepped aside`` note's ``why`` for it; None if there is none.
        """
        for note in self.notes:
            if note["study"] == study and note["status"] == "stepped aside":
                return note["why"]
        return None

    def to_json(self) -> dict:
        """The scope as a JSON-ready dict: the four attributes, ``notes`` as a list."""
        return {
            "loop_name": self.loop_name,
            "paper_loop": self.paper_loop,
            "calibration": self.calibration,
            "notes": [dict(n) for n in self.notes],
        }

    @classmethod
    def from_json(cls, data: dict) -> StudyScope:
        """The scope of a :meth:`to_json` record.

        Parameters
        ----------
        data : dict
            The record: ``loop_name``, ``paper_loop``, ``calibration`` and ``notes``.
        """
        return cls(
            loop_name=str(data["loop_name"]),
            paper_loop=bool(data["paper_loop"]),
            calibration=str(data["calibration"]),
            notes=tuple(dict(n) for n in data["notes"]),
        )


def _paper_loop() -> ClosedLoop:
    return load_closed_loop(PACKAGE_DATA / "paper_model.json")


def is_paper_loop(loop: ClosedLoop) -> bool:
    """Whether ``loop`` is eq. (10) as the study uses it (coefficients to 1e-9, same T).

    Parameters
    ----------
    loop : ClosedLoop
        The loop: the same numerator and denominator orders as ``data/paper_model.json``,
        coefficients equal to a relative 1e-9 (absolute 1e-12) and the sample time to a
        relative 1e-9.

    Returns
    -------
    bool
    """
    ref = _paper_loop()
    return (
        loop.num.shape == ref.num.shape
        and loop.den.shape == ref.den.shape
        and math.isclose(loop.dt, ref.dt, rel_tol=1e-9)
        and np.allclose(loop.num, ref.num, rtol=1e-9, atol=1e-12)
        and np.allclose(loop.den, ref.den, rtol=1e-9, atol=1e-12)
    )


def resolved_calibration(plant: dict, loop: ClosedLoop) -> str:
    """``plant.calibration`` resolved: ``auto`` is ``paper`` on eq. (10), else ``generic``.

    Parameters
    ----------
    plant : dict
        The config's ``plant`` section; a missing ``calibration`` counts as ``auto``.
    loop : ClosedLoop
        The loop of ``plant.model_file`` (:func:`is_paper_loop`).

    Returns
    -------
    str
        ``paper`` or ``generic`` for ``auto``; any other value as given.
    """
    choice = plant.get("calibration", "auto")
    if choice == "auto":
        return "paper" if is_paper_loop(loop) else "generic"
    return choice


def _note(study: str, status: str, why: str) -> dict:
    return {"study": study, "status": status, "why": why}


def _population(config: dict, loop: ClosedLoop, notes: list) -> None:
    """Adapt the population's spread of the dominant pair to ``loop`` (in place)."""
    from ..studies.population import damping_spread_limit, dominant_pair, pole_frequency

    spread = config["population"]["spread"]
    pair = dominant_pair(loop.num, loop.den, loop.dt)
    if pair is None:
        if spread["dominant_freq"] or spread["dominant_damping"]:
            notes.append(
                _note(
                    "population",
                    "adapted",
                    "the loop has no complex pole pair, so the drives do not differ in their "
                    "dominant dynamics (population.spread.dominant_freq and dominant_damping "
                    "used as 0)",
                )
            )
            spread["dominant_freq"] = 0.0
            spread["dominant_damping"] = 0.0
        return
    fn, zeta = pole_frequency(pair, loop.dt)
    limit = damping_spread_limit(zeta)
    if spread["dominant_damping"] > limit:
        notes.append(
            _note(
                "population",
                "adapted",
                f"the dominant pole pair ({fn:.0f} Hz) has damping {zeta:.3f}: a relative spread "
                f"of {spread['dominant_damping']:g} (population.spread.dominant_damping) would "
                f"put drives at 3 sigma outside (0, 1), so {limit:g} is used, the largest that "
                "keeps every drive underdamped",
            )
        )
        spread["dominant_damping"] = limit


def auto_corner_hz(fraction: float, loop: ClosedLoop) -> float:
    """``prefilter.corner_hz: auto``: ``fraction`` of the loop's -3 dB bandwidth (Hz, to
    0.1 Hz).

    Parameters
    ----------
    fraction : float
        The fraction of the bandwidth (``prefilter.auto_fraction``).
    loop : ClosedLoop
        The loop whose closed-loop -3 dB bandwidth
        (:func:`~adaptive_inverse.method.polynomials.bandwidth_hz`) is taken.

    Returns
    -------
    float
        The corner (Hz), rounded to 0.1 Hz.

    Raises
    ------
    ConfigError
        (:class:`.validation.ConfigError`) when the loop has no -3 dB crossing below its
        Nyquist frequency.
    """
    from ..method.polynomials import bandwidth_hz
    from .validation import ConfigError

    bandwidth = bandwidth_hz(loop.num, loop.den, loop.dt)
    if not np.isfinite(bandwidth):
        raise ConfigError(
            "invalid configuration:\n  prefilter.corner_hz = auto: the closed loop of "
            "plant.model_file has no -3 dB bandwidth below its Nyquist frequency; "
            "give the corner in Hz"
        )
    return round(float(fraction) * bandwidth, 1)


def _auto_corner(prefilter: dict, kf: int, loop: ClosedLoop, notes: list) -> None:
    """Resolve ``prefilter.corner_hz: auto`` (in place) and say so in the notes."""
    if prefilter["corner_hz"] != "auto":
        return
    corner = auto_corner_hz(prefilter["auto_fraction"], loop)
    from ..method.prefilter import MIN_SEEK_STEP, seek_step
    from .validation import ConfigError

    if not (corner > 0 and seek_step(prefilter["order"], corner, loop.dt, kf + 1) >= MIN_SEEK_STEP):
        raise ConfigError(
            "invalid configuration:\n  "
            f"prefilter.auto_fraction = {prefilter['auto_fraction']:g}: the corner it gives on "
            f"this loop, {corner:g} Hz, passes less than {MIN_SEEK_STEP:g} of a step within "
            f"one seek of {kf + 1} samples: the filtered regressors would carry round-off, "
            "not the seek; give a larger fraction"
        )
    notes.append(
        _note(
            "prefilter corner",
            "adapted",
            f"prefilter.corner_hz is auto: {prefilter['auto_fraction']:g} of the loop's -3 dB "
            f"bandwidth, {corner:g} Hz",
        )
    )
    prefilter["corner_hz"] = corner


def resolve(config: dict, loop: ClosedLoop) -> tuple[dict, StudyScope]:
    """The config the study runs with on ``loop`` (a copy; defaults set, schema checked)
    and its :class:`StudyScope`.

    On the ``generic`` calibration the pivot friction and the structural mode are
    turned off (``plant.pivot_freq_hz`` and ``plant.mode_freq_hz`` set to 0) and the
    sensitivity scenarios that change a calibrated plant key
    (:data:`CALIBRATED_PLANT_KEYS`) step aside.  On any loop the population's damping
    spread is capped so that every drive stays underdamped.  Off the paper's loop the
    fidelity bands and the paper's numbers step aside.  Without pivot friction (turned off
    or configured off) the mechanism study steps aside.  ``prefilter.corner_hz: auto`` is
    resolved (:func:`auto_corner_hz`), and ``plant.calibration`` is set to its resolved
    value.

    Parameters
    ----------
    config : dict
        The study's config, its defaults set and its schema checked (not changed: a deep
        copy is resolved).
    loop : ClosedLoop
        The loop of ``plant.model_file``.

    Returns
    -------
    config : dict
        The resolved copy.
    scope : StudyScope
        What was adapted and what stepped aside, and why.

    Raises
    ------
    ConfigError
        (:class:`.validation.ConfigError`) when ``prefilter.corner_hz`` is ``auto`` and the
        loop has no -3 dB bandwidth, or the corner it gives passes too little of a step
        within one seek (:data:`~adaptive_inverse.method.prefilter.MIN_SEEK_STEP`).
    """
    cfg = copy.deepcopy(config)
    plant = cfg["plant"]
    paper_loop = is_paper_loop(loop)
    calibration = resolved_calibration(plant, loop)
    notes: list[dict] = []
    if calibration == "generic":
        why_generic = (
            "plant.calibration is generic"
            + (
                " (auto: plant.model_file is not eq. (10))"
                if plant["calibration"] == "auto"
                else ""
            )
            + "; set plant.calibration: paper to apply it to this loop"
        )
        if plant["pivot_freq_hz"] > 0:
            notes.append(
                _note(
                    "pivot friction",
                    "stepped aside",
                    f"the {plant['pivot_freq_hz']:g} Hz Dahl pivot friction is the paper's "
                    "drive's, calibrated against its Figs. 4-5; " + why_generic,
                )
            )
            plant["pivot_freq_hz"] = 0.0
        if plant["mode_freq_hz"] > 0:
            notes.append(
                _note(
                    "structural mode",
                    "stepped aside",
                    f"the {plant['mode_freq_hz']:g} Hz unmodelled structural mode is placed for "
                    "eq. (10)'s sample time; " + why_generic,
                )
            )
            plant["mode_freq_hz"] = 0.0
        scenarios = cfg["sensitivity"]["scenarios"]
        kept = [
            sc
            for sc in scenarios
            if not any(k in CALIBRATED_PLANT_KEYS for k in sc.get("plant", {}))
        ]
        dropped = [sc["name"] for sc in scenarios if sc not in kept]
        if dropped:
            notes.append(
                _note(
                    "sensitivity",
                    "adapted",
                    f"{len(dropped)} of {len(scenarios)} scenarios change the pivot friction, "
                    "the structural mode or the loop-gain drift, which this STW does not have, "
                    "and step aside: " + "; ".join(dropped),
                )
            )
            cfg["sensitivity"]["scenarios"] = kept
    if plant["pivot_freq_hz"] == 0:
        notes.append(
            _note(
                "mechanism",
                "stepped aside",
                "it compares the pivot friction's loop during the identification with the loop "
                "during the seeks, and this STW has no pivot friction",
            )
        )
    if not paper_loop:
        why = (
            f"the bands are readings of the paper's figures and tables about its loop, eq. (10), "
            f"and this study's loop is {loop.name}"
        )
        notes.append(_note("fidelity", "stepped aside", why))
        notes.append(
            _note(
                "paper's numbers",
                "stepped aside",
                "the paper reports settling times of eq. (10) only; the summary leaves its "
                "paper_* columns empty",
            )
        )
    _population(cfg, loop, notes)
    _auto_corner(cfg["prefilter"], cfg["seeks"]["kf"], loop, notes)
    plant["calibration"] = calibration  # resolved: auto -> paper on eq. (10) reruns nothing
    scope = StudyScope(
        loop_name=loop.name, paper_loop=paper_loop, calibration=calibration, notes=tuple(notes)
    )
    return cfg, scope
