"""An HDD-like sampled-data track-following loop, to try the study on a loop that is not eq. (10).

Continuous actuator (track per unit input): a rigid-body double integrator
``K/s^2`` plus lightly damped structural modes in modal (residue) form, in
series with a first-order power-amplifier/coil pole::

    P(s) = [K/s^2 + sum_i K r_i / (s^2 + 2 zeta_i w_i s + w_i^2)] / (s/w_a + 1)

Compensator: integrator plus lead, ``C(s) = K_c (1 + w_c/(10 s)) (s/(w_c/4) + 1)/(s/(4 w_c) + 1)``,
with ``K_c`` set for a crossover at ``crossover_hz``.  Both are discretised
with ZOH (``control.sample_system``); the unity-feedback closed loop
``H = L/(1 + L)`` then has 7 + 2 states, relative degree 1 and unity DC gain
(the loop holds three integrators).  With the defaults at 37.9 us: 9 poles,
8 zeros, one NMP zero (the sampling zero near -2.55), -3 dB bandwidth about
1.1 kHz, phase margin about 52 deg.
"""

from __future__ import annotations

import numpy as np

__all__ = ["DEFAULT_MODES", "actuator", "compensator", "hdd_closed_loop", "main"]

#: (frequency Hz, damping ratio, residue relative to the rigid body)
DEFAULT_MODES = ((4200.0, 0.02, 0.35), (7800.0, 0.015, -0.25))


def actuator(gain: float = 6.4e7, modes=DEFAULT_MODES, amplifier_hz: float | None = 9000.0):
    """Continuous-time actuator ``P(s)`` (track per unit input); ``amplifier_hz`` None: no
    amplifier pole.

    Parameters
    ----------
    gain : float
        ``K``, the rigid body's gain: ``P(s) = K/s^2`` without modes and amplifier
        (track/s^2 per unit input).
    modes : sequence of (float, float, float)
        Structural modes ``(f_i, zeta_i, r_i)``: frequency (Hz), damping ratio and
        residue relative to the rigid body; each adds ``K r_i/(s^2 + 2 zeta_i w_i s +
        w_i^2)``.  Default :data:`DEFAULT_MODES`.
    amplifier_hz : float or None
        Corner of the first-order power-amplifier/coil pole ``1/(s/w_a + 1)`` (Hz).

    Returns
    -------
    control.TransferFunction
        Continuous-time, after ``control.minreal``.
    """
    from ..method.libraries import python_control

    control = python_control()  # here, not at the top: ``--help`` need not wait for python-control

    s = control.tf("s")
    P = gain / s**2
    for f, zeta, residue in modes:
        w = 2 * np.pi * f
        P = P + gain * residue / (s**2 + 2 * zeta * w * s + w**2)
    if amplifier_hz is not None:
        P = P / (s / (2 * np.pi * amplifier_hz) + 1)
    return control.minreal(P, verbose=False)


def compensator(
    kc: float, crossover_hz: float, integrator_ratio: float | None = 10.0, lead_ratio: float = 4.0
):
    """Lead around ``crossover_hz`` (zero at ``w_c/lead_ratio``, pole at ``lead_ratio w_c``),
    with an integrator whose zero is at ``w_c/integrator_ratio`` (None: no integrator).

    ``C(s) = kc (1 + w_c/(integrator_ratio s)) (s/(w_c/lead_ratio) + 1)/(s/(lead_ratio w_c) + 1)``,
    ``w_c = 2 pi crossover_hz``.

    Parameters
    ----------
    kc : float
        ``K_c``, the compensator's gain (:func:`hdd_closed_loop` sets it for a unit
        loop gain at the crossover).
    crossover_hz : float
        ``f_c``, the frequency the lead is centred on (Hz).
    integrator_ratio : float or None
        ``w_c`` over the integrator's zero; None: no integrator.
    lead_ratio : float
        ``w_c`` over the lead's zero, and the lead's pole over ``w_c``.

    Returns
    -------
    control.TransferFunction
        Continuous-time.
    """
    from ..method.libraries import python_control

    control = python_control()

    s = control.tf("s")
    wc = 2 * np.pi * crossover_hz
    if integrator_ratio is None:
        return kc * (s / (wc / lead_ratio) + 1) / (s / (lead_ratio * wc) + 1)
    return (
        kc
        * (1 + wc / integrator_ratio / s)
        * (s / (wc / lead_ratio) + 1)
        / (s / (lead_ratio * wc) + 1)
    )


def _discrete_loop(
    dt, kc, crossover_hz, integrator_ratio=10.0, lead_ratio=4.0, delay_samples=0, **actuator_kw
):
    from ..method.libraries import python_control

    control = python_control()

    Pd = control.sample_system(actuator(**actuator_kw), dt, method="zoh")
    Cd = control.sample_system(
        compensator(kc, crossover_hz, integrator_ratio, lead_ratio), dt, method="zoh"
    )
    L = Cd * Pd
    for _ in range(delay_samples):  # the computation delay: z^-1 per sample
        L = L * control.tf([1.0], [1.0, 0.0], dt)
    return L


def hdd_closed_loop(dt: float = 37.9e-6, crossover_hz: float = 600.0, **loop_kw):
    """``(num, den)`` of the discrete closed loop ``H = L/(1 + L)``.

    The actuator and the compensator are discretised with ZOH at ``dt``, and the
    compensator's gain ``K_c`` is set so that ``|L| = 1`` at ``crossover_hz``.

    Parameters
    ----------
    dt : float
        Sample time (s).
    crossover_hz : float
        Open-loop crossover frequency (Hz).
    **loop_kw
        The compensator's ``integrator_ratio`` and ``lead_ratio`` (:func:`compensator`),
        a computation delay ``delay_samples`` (a ``z^-1`` per sample in ``L``) and the
        actuator's ``gain``, ``modes``, ``amplifier_hz`` (:func:`actuator`); defaults:
        the HDD-like loop above.

    Returns
    -------
    num, den : ndarray
        Descending powers of ``z``; ``den`` is monic.  Leading numerator coefficients
        below ``1e-10`` of its largest are dropped.
    """
    L1 = _discrete_loop(dt, 1.0, crossover_hz, **loop_kw)
    kc = 1.0 / abs(complex(L1(np.exp(2j * np.pi * crossover_hz * dt))))
    L = _discrete_loop(dt, kc, crossover_hz, **loop_kw)
    Ln = np.asarray(L.num[0][0], float)
    Ld = np.asarray(L.den[0][0], float)
    Ln = Ln[np.flatnonzero(np.abs(Ln) > 1e-10 * np.abs(Ln).max())[0] :]
    # unity feedback as polynomials (no cancellation by a state-space realisation)
    den = Ld + np.concatenate((np.zeros(Ld.size - Ln.size), Ln))
    return Ln / den[0], den / den[0]


def main(argv=None) -> None:
    """Write the loop as a model file.

    ``python -m adaptive_inverse.stw.hdd_loop OUT.json [--dt SECONDS] [--crossover-hz HZ]``

    Parameters
    ----------
    argv : list of str, optional
        The command-line arguments (without the program name); None reads
        ``sys.argv``.
    """
    import argparse

    from .loop import write_closed_loop

    ap = argparse.ArgumentParser(
        prog="python -m adaptive_inverse.stw.hdd_loop",
        description="Write the HDD-like closed loop (a double integrator with two structural "
        "modes, an amplifier pole, an integrator-plus-lead compensator) as a model file for "
        "plant.model_file.",
    )
    ap.add_argument("out", help="the model file to write (JSON)")
    ap.add_argument(
        "--dt", type=float, default=37.9e-6, help="sample time (s; default %(default)g)"
    )
    ap.add_argument(
        "--crossover-hz",
        type=float,
        default=600.0,
        help="open-loop crossover frequency (Hz; default %(default)g)",
    )
    args = ap.parse_args(argv)
    num, den = hdd_closed_loop(args.dt, args.crossover_hz)
    write_closed_loop(args.out, num, den, args.dt, name=f"HDD-like loop ({len(den) - 1} poles)")
    print(f"wrote {args.out}: {len(den) - 1} poles, {len(num) - 1} zeros, T = {args.dt:g} s")


if __name__ == "__main__":
    main()
