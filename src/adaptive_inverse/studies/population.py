"""A population of drives: each its own closed loop, the same seek study on all (issue 11).

The paper's motivation is a population ("if we choose a fixed y_d that every
unit in the HDD population is capable of tracking, we would be sacrificing
performance on many units", Section I) and its closing claim that "the
settling time distribution for the nonadaptive case would likely be much
worse for a different STW in the population" (Section VI).  Here every drive
is the study's synthetic STW (the ``plant`` section) with its own:

* **dominant second-order dynamics**: the closed-loop pole pair nearest the
  closed-loop bandwidth (eq. 10: 1286 Hz, damping 0.75) moved in natural
  frequency and damping (:func:`move_pole_pair`), the DC gain kept -- the
  dynamics the paper names as the cause of the nonadaptive errors
  (Section III-B);
* **structural mode**: ``plant.mode_freq_hz`` and its antiresonance scaled
  together (an arm/suspension mode moves with the part's tolerances);
* **encoder ripple**: its amplitude ``plant.encoder_gain_variation`` and its
  phase ``plant.encoder_phase_deg`` (where the grating's fringes start);
* **loop gain**: ``plant.loop_gain`` (VCM torque constant, amplifier gain).

Drive 0 is the nominal drive, the study's own plant.  Every drive gets the
nonadaptive run with one fixed inverse, that of the model fitted to the
nominal drive's identification (what a production line does: identify one
reference unit, design once), and the adaptive runs, each starting from the
paper's unity-gain estimate.  Drive ``i`` uses the noise seed
``noise_seed + i`` in every run.  All drives of a run are simulated at once
(:mod:`~adaptive_inverse.stw.batched`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from ..method.polynomials import bandwidth_hz
from ..stw.loop import ClosedLoop

if TYPE_CHECKING:
    from ..stw.plant import Plant

__all__ = [
    "CLIP_SIGMA",
    "DRAWN",
    "DRIVE_COLUMNS",
    "PopulationSpread",
    "chunk_bounds",
    "damping_spread_limit",
    "dominant_pair",
    "draw_drives",
    "drive_plants",
    "drive_statistics",
    "move_pole_pair",
    "pole_frequency",
    "population_summary",
    "population_table",
    "simulate_chunk",
    "spread_problems",
]

#: The drive parameters a population draws, in the order of the random draws.
DRAWN = ("dominant_freq", "dominant_damping", "mode_freq", "loop_gain")
#: Clip of the standard-normal draws: no drive beyond 3 sigma.
CLIP_SIGMA = 3.0


@dataclass(frozen=True)
class PopulationSpread:
    """How the drives differ from the nominal one (config section ``population``).

    ``dominant_freq``, ``dominant_damping``, ``mode_freq`` and ``loop_gain`` are relative
    standard deviations (normal draws clipped at :data:`CLIP_SIGMA`).

    Attributes
    ----------
    n_drives : int
        Number of drives, the nominal drive 0 included.
    seed : int
        Seed of the draws (``numpy.random.default_rng``); not the noise seed.
    dominant_freq : float
        Relative std of the dominant pair's natural frequency.
    dominant_damping : float
        Relative std of the dominant pair's damping ratio.
    mode_freq : float
        Relative std of the structural mode's frequency (its antiresonance scaled with it).
    ripple_amplitude : float
        The encoder ripple's amplitude is uniform in ``delta (1 +- ripple_amplitude)``,
        ``delta`` the plant's ``encoder_gain_variation``.
    random_ripple_phase : bool
        The ripple's phase is uniform in [0, 360) degrees (else every drive has the
        plant's ``encoder_phase_deg``).
    loop_gain : float
        Relative std of the loop gain.
    """

    n_drives: int
    seed: int
    dominant_freq: float
    dominant_damping: float
    mode_freq: float
    ripple_amplitude: float
    random_ripple_phase: bool
    loop_gain: float

    @classmethod
    def from_config(cls, population: dict) -> PopulationSpread:
        """The spread of the config's ``population`` section (``n_drives``, ``seed`` and the
        keys of its ``spread``)."""
        s = population["spread"]
        return cls(
            n_drives=int(population["n_drives"]),
            seed=int(population["seed"]),
            dominant_freq=float(s["dominant_freq"]),
            dominant_damping=float(s["dominant_damping"]),
            mode_freq=float(s["mode_freq"]),
            ripple_amplitude=float(s["ripple_amplitude"]),
            random_ripple_phase=bool(s["random_ripple_phase"]),
            loop_gain=float(s["loop_gain"]),
        )


def pole_frequency(p, dt: float) -> tuple[float, float]:
    """Natural frequency (Hz) and damping ratio of a discrete pole (``s = ln(p)/T``).

    Parameters
    ----------
    p : complex
        The pole in the ``z`` plane.
    dt : float
        The sample time ``T`` (seconds).

    Returns
    -------
    freq_hz : float
        ``|s| / (2 pi)``.
    damping : float
        ``-Re(s) / |s|``.
    """
    s = np.log(complex(p)) / dt
    wn = abs(s)
    return wn / (2 * np.pi), -s.real / wn


def dominant_pair(B, A, dt: float) -> complex | None:
    """The upper pole of the complex pair of ``A`` whose natural frequency is nearest
    the closed-loop bandwidth: the loop's dominant second-order dynamics (None if the
    loop has no complex pole pair).

    Parameters
    ----------
    B, A : array_like
        Numerator and denominator of the closed loop (descending powers of ``z``).
    dt : float
        The sample time (seconds).

    Returns
    -------
    complex or None
        The pole with positive imaginary part whose natural frequency is nearest the
        -3 dB bandwidth (the Nyquist frequency if ``|H|`` never falls 3 dB).
    """
    poles = np.roots(A)
    upper = poles[poles.imag > 1e-12]
    if upper.size == 0:
        return None
    bw = bandwidth_hz(B, A, dt)
    if not np.isfinite(bw):  # |H| never falls 3 dB: the pair nearest the Nyquist frequency
        bw = 0.5 / dt
    freq = np.array([pole_frequency(p, dt)[0] for p in upper])
    return complex(upper[np.argmin(np.abs(freq - bw))])


def move_pole_pair(B, A, dt: float, pair: complex, freq_scale: float, damping_scale: float):
    """``(B', A')``: the pole pair ``pair, conj(pair)`` of ``A`` moved to natural frequency
    ``freq_scale`` times and damping ``damping_scale`` times its own (matched
    ``z = exp(sT)``), the other poles and the zeros kept, ``B`` rescaled so that the DC
    gain is unchanged.

    Parameters
    ----------
    B, A : array_like
        Numerator and denominator of the closed loop (descending powers of ``z``).
    dt : float
        The sample time (seconds).
    pair : complex
        One pole of the pair (e.g. :func:`dominant_pair`).
    freq_scale : float
        The moved pair's natural frequency over the pair's own.
    damping_scale : float
        The moved pair's damping ratio over the pair's own.

    Returns
    -------
    B2, A2 : numpy.ndarray
        The moved loop.

    Raises
    ------
    ValueError
        If the moved damping is not in (0, 1), or the pair is not a factor of ``A``.
    """
    fn, zeta = pole_frequency(pair, dt)
    wn = 2 * np.pi * fn * freq_scale
    zeta = zeta * damping_scale
    if not 0 < zeta < 1:
        raise ValueError(f"the moved pair's damping {zeta:.3g} is not in (0, 1)")
    new = np.exp(dt * wn * (-zeta + 1j * np.sqrt(1 - zeta**2)))
    quad_old = np.real(np.poly([pair, np.conj(pair)]))
    quad_new = np.real(np.poly([new, np.conj(new)]))
    rest, rem = np.polydiv(A, quad_old)
    if np.max(np.abs(rem)) > 1e-9 * np.max(np.abs(A)):
        raise ValueError("the pole pair is not a factor of A")
    A2 = np.polymul(rest, quad_new)
    B2 = np.asarray(B, float) * (np.polyval(A2, 1.0) / np.polyval(A, 1.0))
    return B2, A2


def draw_drives(base: Plant, spread: PopulationSpread):
    """The population's drive parameters as a ``pandas.DataFrame`` (one row per drive).

    Columns: ``drive``, the dominant pair's ``dominant_freq_hz`` and
    ``dominant_damping``, ``mode_freq_hz``, ``mode_zero_freq_hz``,
    ``encoder_gain_variation``, ``encoder_phase_deg``, ``loop_gain``.  Drive 0 is
    ``base`` itself; the others draw from ``numpy.random.default_rng(spread.seed)``
    in a fixed order, so adding drives keeps the first ones.

    Parameters
    ----------
    base : Plant
        The nominal drive (:class:`adaptive_inverse.stw.plant.Plant`): its nominal loop's
        dominant pair and its parameters are the centres of the draws.
    spread : PopulationSpread
        How the drives differ, and how many there are.

    Returns
    -------
    pandas.DataFrame
        One row per drive, the columns above (frequencies in Hz, phase in degrees);
        ``dominant_freq_hz`` and ``dominant_damping`` are NaN if the loop has no complex
        pole pair.
    """
    import pandas as pd

    D = spread.n_drives
    B, A = base.nominal_polys
    dt = base.sample_time
    p = base.params
    pair = dominant_pair(B, A, dt)
    fn, zeta = pole_frequency(pair, dt) if pair is not None else (np.nan, np.nan)
    rng = np.random.default_rng(spread.seed)
    draws = np.empty((D, 6))
    for i in range(D):  # per drive, so that drive i does not depend on n_drives
        draws[i] = np.concatenate(
            (rng.standard_normal(len(DRAWN)), rng.uniform(-1, 1, 1), rng.uniform(0, 360, 1))
        )
    z = np.clip(draws[:, :4], -CLIP_SIGMA, CLIP_SIGMA)
    z[0] = 0.0
    amp = draws[:, 4].copy()
    amp[0] = 0.0
    phase = draws[:, 5] if spread.random_ripple_phase else np.full(D, p.encoder_phase_deg)
    phase = phase.copy()
    phase[0] = p.encoder_phase_deg
    mode_scale = 1 + spread.mode_freq * z[:, 2]
    return pd.DataFrame(
        {
            "drive": np.arange(D),
            "dominant_freq_hz": fn * (1 + spread.dominant_freq * z[:, 0]),
            "dominant_damping": zeta * (1 + spread.dominant_damping * z[:, 1]),
            "mode_freq_hz": p.mode_freq_hz * mode_scale,
            "mode_zero_freq_hz": p.mode_zero_freq_hz * mode_scale,
            "encoder_gain_variation": p.encoder_gain_variation
            * (1 + spread.ripple_amplitude * amp),
            "encoder_phase_deg": phase,
            "loop_gain": p.loop_gain * (1 + spread.loop_gain * z[:, 3]),
        }
    )


def drive_plants(base: Plant, drives) -> list[Plant]:
    """One :class:`~adaptive_inverse.stw.plant.Plant` per row of :func:`draw_drives` (row 0:
    ``base`` itself).

    Parameters
    ----------
    base : Plant
        The nominal drive.
    drives : pandas.DataFrame
        Rows of :func:`draw_drives`: each drive's dominant pair is moved there
        (:func:`move_pole_pair`; kept if the loop has no complex pair) and its mode, ripple
        and loop gain set.

    Returns
    -------
    list of Plant
        One per row, in order.
    """
    from ..stw.plant import Plant

    B, A = base.nominal_polys
    dt = base.sample_time
    pair = dominant_pair(B, A, dt)
    if pair is not None:
        fn, zeta = pole_frequency(pair, dt)
    plants = []
    for row in drives.itertuples(index=False):
        if row.drive == 0:
            plants.append(base)
            continue
        if pair is None:  # no complex pair (spread_problems insists on a zero spread)
            B2, A2 = B, A
        else:
            B2, A2 = move_pole_pair(
                B, A, dt, pair, row.dominant_freq_hz / fn, row.dominant_damping / zeta
            )
        loop = ClosedLoop(num=B2, den=A2, dt=dt, name=f"drive {row.drive}")
        params = replace(
            base.params,
            mode_freq_hz=float(row.mode_freq_hz),
            mode_zero_freq_hz=float(row.mode_zero_freq_hz),
            encoder_gain_variation=float(row.encoder_gain_variation),
            encoder_phase_deg=float(row.encoder_phase_deg),
            loop_gain=float(row.loop_gain),
        )
        plants.append(Plant(params=params, nominal=loop))
    return plants


def damping_spread_limit(zeta: float) -> float:
    """The largest relative spread of a damping ratio ``zeta`` (to 3 decimals, rounded
    down) that keeps ``zeta (1 +- CLIP_SIGMA spread)`` in (0, 1).

    Parameters
    ----------
    zeta : float
        The dominant pair's damping ratio, in (0, 1).

    Returns
    -------
    float
        ``floor(1000 min(1/zeta - 1, 1) / CLIP_SIGMA) / 1000``.
    """
    return float(np.floor(1e3 * min(1 / zeta - 1, 1) / CLIP_SIGMA) / 1e3)


def spread_problems(loop, plant: dict, spread: PopulationSpread, where="population") -> list[str]:
    """Why the spread would give drives that are not drives (checked before any work).

    ``loop`` is the nominal closed loop (a :class:`~adaptive_inverse.stw.loop.ClosedLoop`),
    ``plant`` the
    config's ``plant`` section.  Refused: a moved dominant pair whose damping leaves
    (0, 1) or whose frequency reaches Nyquist, a structural mode that reaches Nyquist, a
    ripple as large as the encoder gain, a loop gain outside (0, 2] -- each at the
    :data:`CLIP_SIGMA` extremes of the draws (the ripple at its uniform draw's extreme).

    Parameters
    ----------
    loop : ClosedLoop
        The nominal closed loop (its ``num``, ``den`` and ``dt``).
    plant : dict
        The config's ``plant`` section (``loop_gain``, ``encoder_gain_variation``,
        ``encoder_gain_offset``, ``mode_freq_hz``, ``mode_zero_freq_hz``).
    spread : PopulationSpread
        The spread to check.
    where : str
        The config section the messages name (``{where}.spread.{key}``).

    Returns
    -------
    list of str
        One message per refused spread key; empty if the spread is usable.
    """
    dt = loop.dt
    nyq = 0.5 / dt
    k = CLIP_SIGMA
    s, p = spread, plant
    pair = dominant_pair(loop.num, loop.den, dt)
    if pair is None:
        if s.dominant_freq or s.dominant_damping:
            return [
                f"{where}.spread.dominant_freq = {s.dominant_freq}, dominant_damping = "
                f"{s.dominant_damping}: plant.model_file has no complex pole pair to vary; "
                "set both to 0"
            ]
        fn, zeta = 0.0, 0.5  # nothing to move: the checks below hold trivially
    else:
        fn, zeta = pole_frequency(pair, dt)
    checks = [
        (
            "dominant_freq",
            s.dominant_freq,
            1 - k * s.dominant_freq > 0 and fn * (1 + k * s.dominant_freq) < nyq,
            f"the dominant pair ({fn:.0f} Hz) must stay in (0, {nyq:.0f}) Hz at +-{k:g} sigma",
        ),
        (
            "dominant_damping",
            s.dominant_damping,
            1 - k * s.dominant_damping > 0 and zeta * (1 + k * s.dominant_damping) < 1,
            f"the dominant pair's damping ({zeta:.3f}) must stay in (0, 1) at +-{k:g} sigma: "
            f"at most {damping_spread_limit(zeta):g} for this loop",
        ),
        (
            "loop_gain",
            s.loop_gain,
            1 - k * s.loop_gain > 0 and p["loop_gain"] * (1 + k * s.loop_gain) <= 2,
            f"plant.loop_gain = {p['loop_gain']:g} must stay in (0, 2] at +-{k:g} sigma",
        ),
        (
            "ripple_amplitude",
            s.ripple_amplitude,
            p["encoder_gain_variation"] * (1 + s.ripple_amplitude) < p["encoder_gain_offset"],
            f"plant.encoder_gain_variation = {p['encoder_gain_variation']:g} times (1 + this) "
            f"must stay below plant.encoder_gain_offset = {p['encoder_gain_offset']:g}",
        ),
    ]
    if p["mode_freq_hz"] > 0:
        top = max(p["mode_freq_hz"], p["mode_zero_freq_hz"]) * (1 + k * s.mode_freq)
        checks.append(
            (
                "mode_freq",
                s.mode_freq,
                1 - k * s.mode_freq > 0 and top < nyq,
                f"the structural mode (plant.mode_freq_hz, mode_zero_freq_hz) must stay below "
                f"the Nyquist frequency {nyq:.1f} Hz at +-{k:g} sigma (reaches {top:.1f} Hz)",
            )
        )
    return [f"{where}.spread.{key} = {value}: {why}" for key, value, ok, why in checks if not ok]


def chunk_bounds(n_drives: int, chunk_drives: int) -> list[tuple[int, int]]:
    """``(first, stop)`` of every chunk of drives (the last one may be shorter).

    Parameters
    ----------
    n_drives : int
        Number of drives.
    chunk_drives : int
        Drives per chunk.

    Returns
    -------
    list of tuple of int
        ``(first, stop)``, ``stop`` exclusive, covering ``0..n_drives-1`` in order.
    """
    return [(a, min(a + chunk_drives, n_drives)) for a in range(0, n_drives, chunk_drives)]


def simulate_chunk(
    base: Plant, population: dict, variant, settings, first: int, stop: int, model=None
):
    """Drives ``first..stop-1`` of the population of ``base`` (config section
    ``population``) run as ``variant``, all at once: ``(drives, run)``, the drives'
    parameters (:func:`draw_drives`) and the :class:`~adaptive_inverse.stw.batched.BatchedRun`.

    Parameters
    ----------
    base : Plant
        The nominal drive.
    population : dict
        The config's ``population`` section (``seed``, ``spread``, ``noise_seed``; its
        ``n_drives`` is replaced by ``stop``, so the chunk's drives are those of the whole
        population).
    variant : Variant
        The run's variant (:class:`adaptive_inverse.stw.seeks.Variant`).
    settings : SeekSettings
        The seek settings.
    first, stop : int
        The chunk's drives, ``first..stop-1``.
    model : tuple, optional
        The fitted model ``(B, A)`` of the fixed inverse, the same for every drive
        (nonadaptive).

    Returns
    -------
    drives : pandas.DataFrame
        The chunk's rows of :func:`draw_drives`, reindexed from 0.
    run : BatchedRun
        The batched run; drive ``i`` has the noise seed ``noise_seed + i``.
    """
    from ..stw.batched import DriveBatch, run_batched

    spread = PopulationSpread.from_config({**population, "n_drives": stop})
    drives = draw_drives(base, spread).iloc[first:stop].reset_index(drop=True)
    plants = drive_plants(base, drives)
    seeds = int(population["noise_seed"]) + drives["drive"].to_numpy()
    batch = DriveBatch.from_plants(plants, settings, seeds)
    return drives, run_batched(batch, variant, settings, model=model)


def drive_statistics(settling, censored, startup_seeks: int, n_nmp=None, reference_nmp=None):
    """Per-drive settling statistics (samples) of a (D, S) array of settling times:
    ``mean``, ``std``, ``p90``, ``worst`` over all seeks, ``steady_mean`` and
    ``steady_p90`` and ``steady_worst`` over seeks ``startup_seeks + 1 ..``,
    ``censored`` (count); with the held inverses' NMP-zero counts ``n_nmp`` (D, S) and the
    fitted model's ``reference_nmp``, ``structure_changed_percent``: the seeks whose held
    inverse has another number of NMP zeros (the batched loop's part of the structure
    monitor, :mod:`~adaptive_inverse.method.structure`: it does not count cancelled pairs).

    Parameters
    ----------
    settling : array_like, shape (D, S)
        Settling times (samples) of ``D`` drives over ``S`` seeks.
    censored : array_like, shape (D, S)
        Whether each seek was censored (not settled within the record).
    startup_seeks : int
        Seeks ``1..startup_seeks`` are the start-up, left out of the ``steady_*`` columns.
    n_nmp : array_like, shape (D, S), optional
        NMP-zero counts of the held inverses; None leaves ``structure_changed_percent`` out.
    reference_nmp : int, optional
        The fitted model's NMP-zero count (needed with ``n_nmp``).

    Returns
    -------
    pandas.DataFrame
        One row per drive; ``std`` (``ddof = 1``) is NaN with a single seek.
    """
    import pandas as pd

    ts = np.asarray(settling, float)
    steady = ts[:, startup_seeks:]
    extra = {}
    if n_nmp is not None:
        extra["structure_changed_percent"] = 100.0 * np.mean(
            np.asarray(n_nmp) != int(reference_nmp), axis=1
        )
    return pd.DataFrame(
        {
            "mean": ts.mean(axis=1),
            "std": ts.std(axis=1, ddof=1) if ts.shape[1] > 1 else np.nan,
            "p90": np.percentile(ts, 90, axis=1),
            "worst": ts.max(axis=1).astype(int),
            "steady_mean": steady.mean(axis=1),
            "steady_p90": np.percentile(steady, 90, axis=1),
            "steady_worst": steady.max(axis=1).astype(int),
            "censored": np.asarray(censored).sum(axis=1).astype(int),
            **extra,
        }
    )


#: The per-drive parameters a population table carries, as :func:`draw_drives` names them.
DRIVE_COLUMNS = (
    "drive",
    "dominant_freq_hz",
    "dominant_damping",
    "mode_freq_hz",
    "encoder_gain_variation",
    "encoder_phase_deg",
    "loop_gain",
)


def population_table(
    drives, stats: dict, failures: dict, sample_time: float, tracks_per_surface: int
):
    """One row per drive: its parameters, per variant ``{variant}_{statistic}``
    (:func:`drive_statistics`) and ``{variant}_inverse_failures``, and per adaptive
    variant the servo-track-writer time it saves against the nonadaptive run, in
    seconds per 1000 seeks (``saved_s_per_1000_seeks_{variant}``) and per surface of
    ``tracks_per_surface`` single-track seeks (``saved_s_per_surface_{variant}``):
    the difference of the mean settling times over all seeks (start-up included) times
    the seek count and the sample time.  Only the settling time counts: the write
    itself takes the same time with either inverse.

    Parameters
    ----------
    drives : pandas.DataFrame
        The drives' parameters (:func:`draw_drives`; the :data:`DRIVE_COLUMNS` are kept).
    stats : dict
        ``{variant: drive_statistics(...)}``, rows in the order of ``drives``; must hold
        ``nonadaptive``.
    failures : dict
        ``{variant: per-drive count of inverse failures}``.
    sample_time : float
        The sample time (seconds).
    tracks_per_surface : int
        Single-track seeks per surface.

    Returns
    -------
    pandas.DataFrame
        One row per drive.

    Raises
    ------
    ValueError
        If ``stats`` has no ``nonadaptive`` run.
    """
    import pandas as pd

    if "nonadaptive" not in stats:
        raise ValueError("the population table needs the nonadaptive run as its reference")
    table = drives.loc[:, list(DRIVE_COLUMNS)].reset_index(drop=True).copy()
    for v, st in stats.items():
        for col in st.columns:
            table[f"{v}_{col}"] = st[col].to_numpy()
        table[f"{v}_inverse_failures"] = np.asarray(failures[v], int)
    ref = stats["nonadaptive"]["mean"].to_numpy()
    for v, st in stats.items():
        if v == "nonadaptive":
            continue
        gain = ref - st["mean"].to_numpy()  # samples per seek
        table[f"saved_s_per_1000_seeks_{v}"] = gain * 1000 * sample_time
        table[f"saved_s_per_surface_{v}"] = gain * tracks_per_surface * sample_time
    return pd.DataFrame(table)


def population_summary(table, variants, tracks_per_surface: int):
    """The distribution over the drives of each variant's per-drive statistics and of the
    time saved: one row per (quantity, variant) with the mean over the drives, the 10th,
    50th and 90th percentiles, the worst drive and the nominal drive (drive 0).

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`population_table`'s table.
    variants : iterable of str
        The variants to summarise (the time saved for all but ``nonadaptive``).
    tracks_per_surface : int
        Single-track seeks per surface (named in the time-saved quantity).

    Returns
    -------
    pandas.DataFrame
        Columns ``quantity``, ``variant``, ``drives``, ``mean``, ``p10``, ``median``,
        ``p90``, ``worst_drive`` (the largest settling time, the smallest time saved) and
        ``nominal_drive`` (NaN without drive 0).
    """
    import pandas as pd

    rows = []
    nominal = table[table["drive"] == 0]

    def row(quantity, variant, col, worst):
        x = table[col].to_numpy(float)
        rows.append(
            {
                "quantity": quantity,
                "variant": variant,
                "drives": int(x.size),
                "mean": float(x.mean()),
                "p10": float(np.percentile(x, 10)),
                "median": float(np.median(x)),
                "p90": float(np.percentile(x, 90)),
                "worst_drive": float(worst(x)),
                "nominal_drive": float(nominal[col].iloc[0]) if len(nominal) else np.nan,
            }
        )

    for v in variants:
        row("mean t_s (samples)", v, f"{v}_mean", np.max)
        row("steady-state mean t_s (samples)", v, f"{v}_steady_mean", np.max)
        row("p90 t_s (samples)", v, f"{v}_p90", np.max)
        row("worst t_s (samples)", v, f"{v}_worst", np.max)
        row("steady-state worst t_s (samples)", v, f"{v}_steady_worst", np.max)
        if f"{v}_structure_changed_percent" in table:
            row(
                "seeks with a changed structure (%)",
                v,
                f"{v}_structure_changed_percent",
                np.max,
            )
    for v in variants:
        if v == "nonadaptive":
            continue
        row("time saved per 1000 seeks (s)", v, f"saved_s_per_1000_seeks_{v}", np.min)
        row(
            f"time saved per surface of {tracks_per_surface:,} seeks (s)",
            v,
            f"saved_s_per_surface_{v}",
            np.min,
        )
    return pd.DataFrame(rows)
