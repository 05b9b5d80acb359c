"""Configuration checks with messages that name the key and the allowed range.

The JSON schema (``workflow/schemas/config.schema.yaml``) holds every range;
this module turns its violations into one line each, and adds the checks
that involve several keys.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import jsonschema
import yaml

from ..config.params import SCENARIO_SECTIONS, scenario_section
from ..config.schema_text import _allowed, _range
from ..errors import ConfigError

__all__ = [
    "BAND_NOISE_SIGMAS",
    "BASE_SCENARIOS",
    "DC_TOL",
    "MIN_MODE_HZ",
    "RESETTING",
    "SEEK_MAP_LIMIT",
    "TRUTH_KEYS",
    "ConfigError",
    "UniqueKeyLoader",
    "check_configfiles",
    "check_consistency",
    "check_results",
    "check_schema",
    "config_problems",
    "configfile_problems",
    "cross_problems",
    "load_loop",
    "main",
    "nonfinite_problems",
    "population_problems",
    "remember_truth_verdicts",
    "remembered",
    "scenario_problems",
    "schema_problems",
    "sweep_problems",
    "truth_problems",
    "variant_problems",
]

_RULES = {
    "enum": lambda v: "one of " + ", ".join(map(str, v)),
    "type": lambda v: f"of type {v}",
    "minItems": lambda v: f"at least {v} items",
    "uniqueItems": lambda v: "without repeated items",
    "contains": lambda v: f"a list that includes {v.get('const', v)}",
}


def _where(path) -> str:
    return ".".join(str(p) for p in path) or "(top level)"


def nonfinite_problems(config, path=()) -> list[str]:
    """Every NaN or infinite number in ``config``, by key path.

    JSON-schema ranges are always satisfied by NaN (every comparison with it
    is false), so non-finite numbers are refused here, before the schema.

    Parameters
    ----------
    config
        A config, or any value in it: dicts and lists (and tuples) are searched
        recursively; a float that is NaN or infinite is a problem.
    path : tuple
        The key path of ``config`` itself (keys and list indices), for the messages.

    Returns
    -------
    list of str
        One line per non-finite number: ``key.path = nan: must be a finite number``.
    """
    if isinstance(config, dict):
        return [line for k, v in config.items() for line in nonfinite_problems(v, (*path, k))]
    if isinstance(config, (list, tuple)):
        return [line for i, v in enumerate(config) for line in nonfinite_problems(v, (*path, i))]
    if isinstance(config, float) and not math.isfinite(config):
        return [f"{_where(path)} = {config!r}: must be a finite number"]
    return []


def schema_problems(config: dict, schema: dict) -> list[str]:
    """One line per schema violation: key, value, allowed range (non-finite numbers first).

    Parameters
    ----------
    config : dict
        The config.
    schema : dict
        The JSON schema (``config.schema.yaml`` as loaded).  Each section is validated on
        its own; a section equal to one validated before in this process is not validated
        again.

    Returns
    -------
    list of str
        :func:`nonfinite_problems`' lines if there are any (the schema is then not
        checked); else one line per violation, sorted by key path: unknown keys with the
        allowed ones, a number outside its range, a value not of the allowed kinds.
    """
    lines = nonfinite_problems(config)
    if lines:
        return lines
    for err in sorted(_schema_errors(config, schema), key=lambda e: list(map(str, e.path))):
        if err.validator == "additionalProperties":
            allowed = ", ".join(sorted(err.schema.get("properties", {})))
            extra = sorted(set(err.instance) - set(err.schema.get("properties", {})))
            lines.append(
                f"{_where(err.path)}: unknown key(s) {', '.join(extra)} (allowed: {allowed})"
            )
        elif err.validator in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
            lines.append(
                f"{_where(err.path)} = {err.instance!r}: outside the allowed range "
                f"{_range(err.schema)}"
            )
        elif err.validator == "anyOf":
            lines.append(f"{_where(err.path)} = {err.instance!r}: must be {_allowed(err.schema)}")
        elif err.validator in _RULES:
            lines.append(
                f"{_where(err.path)} = {err.instance!r}: must be "
                f"{_RULES[err.validator](err.validator_value)}"
            )
        else:
            lines.append(f"{_where(err.path)}: {err.message}")
    return lines


@dataclass(frozen=True)
class _SchemaError:
    """The parts of a ``jsonschema`` error :func:`schema_problems` reads, path from the top."""

    path: tuple
    validator: str
    validator_value: object
    instance: object
    schema: dict
    message: str


def _schema_errors(config: dict, schema: dict) -> list[_SchemaError]:
    """``jsonschema`` errors of ``config``, validated section by section: a section equal to
    one validated before in this process (the scenarios and sweep values share most of the
    study's) is not validated again.  The same errors as one validation of the whole."""
    import json

    props = schema.get("properties", {})
    # the top level: the sections' names and types only, then each section on its own
    errors = [_error(e, ()) for e in _validator(schema).iter_errors(config)]
    for name, section in config.items():
        if name not in props:
            continue
        key = (id(schema), name, json.dumps(section, sort_keys=True, default=repr))
        if key not in _SECTION_ERRORS:
            _SECTION_ERRORS[key] = [
                _error(e, (name,)) for e in _validator(schema, name).iter_errors(section)
            ]
        errors += _SECTION_ERRORS[key]
    return errors


_SECTION_ERRORS: dict = {}


def _error(err, prefix: tuple) -> _SchemaError:
    return _SchemaError(
        path=(*prefix, *err.path),
        validator=err.validator,
        validator_value=err.validator_value,
        instance=err.instance,
        schema=err.schema,
        message=err.message,
    )


def _validator(schema: dict, name=None):
    """A validator of ``schema`` (or of its section ``name``), one per schema object."""
    key = (id(schema), name)
    if key not in _VALIDATORS:
        if name is None:  # the top level: the sections' names, each section accepted as is
            sub = {**schema, "properties": {n: {} for n in schema.get("properties", {})}}
        else:
            sub = schema["properties"][name]
        _VALIDATORS[key] = (schema, jsonschema.Draft202012Validator(sub))  # keeps id valid
    return _VALIDATORS[key][1]


_VALIDATORS: dict = {}


#: Unity DC gain to this tolerance counts as unity.
DC_TOL = 1e-6


def load_loop(config: dict, *roots):
    """The closed loop of ``plant.model_file`` (looked up as
    :func:`~adaptive_inverse.stw.loop.find_loop_file`
    does, in the working directory, then in ``roots``).

    Parameters
    ----------
    config : dict
        The config: its ``plant.model_file`` and ``plant.normalise_dc`` (rescale the loop to
        unity DC gain).
    *roots : str or Path
        The directories to look a relative ``plant.model_file`` up in, in turn.

    Returns
    -------
    ClosedLoop
        The loop (:func:`~adaptive_inverse.stw.loop.load_closed_loop`).

    Raises
    ------
    ConfigError
        Naming the file if it is unusable (a :class:`~adaptive_inverse.stw.loop.LoopFileError`).
    """
    from ..stw.loop import LoopFileError, find_loop_file, load_closed_loop

    plant = config["plant"]
    try:
        path = find_loop_file(plant["model_file"], *roots)
        return load_closed_loop(path, normalise_dc=bool(plant["normalise_dc"]))
    except LoopFileError as exc:
        raise ConfigError(f"invalid configuration:\n  {exc}") from None


#: The variants that reset the covariance at ``covariance_reset.seek``.
RESETTING = (
    "adaptive_lpf_reset",
    "adaptive_safe",
    "adaptive_fixed_covariance",
    "adaptive_online_d",
)


def variant_problems(config: dict, variants) -> list[str]:
    """The variants a run is asked for (``seeks.variants``, the CLI's ``--variant``, the
    API's ``variants=``) against the config: at least one, each known, and a covariance
    reset inside the run for those that reset.

    Parameters
    ----------
    config : dict
        The config: its ``covariance_reset.seek`` and ``seeks.n_seeks``.
    variants : iterable of str
        The variants asked for.

    Returns
    -------
    list of str
        At most one line: no variant; the unknown ones with the allowed ones; or, when a
        variant of :data:`RESETTING` is asked for, ``covariance_reset.seek`` not below
        ``seeks.n_seeks``.  Empty when they are fine.
    """
    from ..config.variants import VARIANTS

    variants = list(variants)
    if not variants:
        return [f"variants: none asked for; give at least one of {', '.join(VARIANTS)}"]
    unknown = [v for v in variants if v not in VARIANTS]
    if unknown:
        return [
            f"unknown variant(s) {', '.join(map(str, unknown))}; allowed: {', '.join(VARIANTS)}"
        ]
    seek, n_seeks = config["covariance_reset"]["seek"], config["seeks"]["n_seeks"]
    resetting = [v for v in variants if v in RESETTING]
    if resetting and not seek < n_seeks:
        return [
            f"covariance_reset.seek = {seek}: must be < seeks.n_seeks = {n_seeks}, or "
            f"{' and '.join(resetting)} never reset (adaptive_lpf_reset would equal adaptive_lpf)"
        ]
    return []


#: The settling band's half-width must exceed this many sensor-noise standard deviations
#: (at 2, white noise alone leaves the band on 4.6 % of samples).
BAND_NOISE_SIGMAS = 2.0


#: The lowest structural mode (Hz): below, the "mode" is a second rigid body of the loop.
MIN_MODE_HZ = 1.0


def variance_weighting_problems(config: dict) -> list[str]:
    """A fit weighted by the measurement variance on a loop without noise.

    ``fit.method: pooled`` weights every track's lines by ``1 / variance``, and so does
    ``fit.weighting: measurement`` for the averaged fit; the variance is the period-to-period
    scatter of the identification's measurement, which is exactly zero when nothing random
    enters it (``plant.sensor_noise`` and ``plant.disturbance_rms`` both 0: the periods repeat
    sample for sample, the quantisation included), and the weights are then infinite.

    Parameters
    ----------
    config : dict
        The config (defaults set): its ``fit`` and ``plant`` sections.

    Returns
    -------
    list of str
        At most one line naming the keys and what is allowed.
    """
    fit, plant = config["fit"], config["plant"]
    if fit["method"] == "pooled":
        uses = "fit.method = pooled"
    elif fit["weighting"] == "measurement":
        uses = "fit.weighting = measurement"
    else:
        return []
    if plant["sensor_noise"] > 0 or plant["disturbance_rms"] > 0:
        return []
    return [
        f"{uses} weights each line by 1 / (its measurement variance), which is zero here: "
        "plant.sensor_noise and plant.disturbance_rms are both 0, so the identification's "
        "periods repeat exactly; give either a value > 0, or fit the averaged FRF "
        "(fit.method: averaged) with fit.weighting track_scatter or uniform"
    ]


def cross_problems(config: dict, loop=None) -> list[str]:
    """Checks that involve several keys (run after the schema passed).

    Without a loop: the fit's orders, ``seeks.kf`` against them, the trajectory and the
    largest ``online_d.d_values``, the identification band, the encoder gain's range, the
    fit's variance weights against the noise (:func:`variance_weighting_problems`), the
    variants (:func:`variant_problems`), the example seeks, the identification amplitude
    and the settling band against the noise and the quantisation, the RLS memory, leakage
    and the long run's keys.  With one: every frequency below its Nyquist frequency and
    the structural mode at least :data:`MIN_MODE_HZ`; when those hold, the synthetic STW's
    stability (:func:`truth_problems`) and the prefilter's step within one seek; then the
    identification's excited lines, the seek maps' memory (:data:`SEEK_MAP_LIMIT`) and the
    DC gain against ``fit.dc_constraint`` (:data:`DC_TOL`).

    Parameters
    ----------
    config : dict
        The config (defaults set).  A ``prefilter.corner_hz`` of ``auto`` (not resolved
        by :func:`.scope.resolve`: a sweep value's or a scenario's) is the one problem
        reported.
    loop : ClosedLoop, optional
        The loop of ``plant.model_file`` (a :class:`~adaptive_inverse.stw.loop.ClosedLoop`): it
        gives the sample
        time that every frequency is checked against, and the DC gain the fit constraint
        needs.  None skips the checks that need it.

    Returns
    -------
    list of str
        One line per problem, naming the keys; empty when the config is consistent.
    """
    lines = []
    fit, seeks, ident = config["fit"], config["seeks"], config["identification"]
    n, m = fit["n_poles"], fit["n_zeros"]
    if config["prefilter"]["corner_hz"] == "auto":
        # the study's own corner is resolved from its loop before these checks (scope.resolve)
        lines.append(
            "prefilter.corner_hz = auto: resolved for the study's config only; a sweep value "
            "or a sensitivity scenario must give the corner in Hz"
        )
        return lines
    if not m < n:
        lines.append(f"fit.n_zeros = {m}: must be < fit.n_poles = {n} (relative degree >= 1)")
    if not seeks["kf"] > n:
        lines.append(
            f"seeks.kf = {seeks['kf']}: must be > fit.n_poles = {n} "
            "(RLS skips the first n samples of every seek)"
        )
    high = ident.get("band_high_hz")
    if high is not None and not ident["band_low_hz"] < high:
        lines.append(
            f"identification.band_low_hz = {ident['band_low_hz']}: must be < "
            f"identification.band_high_hz = {high}"
        )
    plant, seek_count = config["plant"], seeks["n_seeks"]
    if not plant["encoder_gain_variation"] < plant["encoder_gain_offset"]:
        lines.append(
            f"plant.encoder_gain_variation = {plant['encoder_gain_variation']}: must be < "
            f"plant.encoder_gain_offset = {plant['encoder_gain_offset']} (the encoder gain "
            "must stay positive)"
        )
    lines += variance_weighting_problems(config)
    lines += variant_problems(config, seeks["variants"])
    late = [s for s in config["figures"]["example_seeks"] if s > seek_count]
    if late:
        lines.append(
            f"figures.example_seeks = {config['figures']['example_seeks']}: seek(s) {late} "
            f"beyond seeks.n_seeks = {seek_count}"
        )
    rms, noise = ident["rms"], plant["sensor_noise"]
    floor = max(plant["quantisation"], noise / ident["n_periods"] ** 0.5)
    if not rms > floor:
        lines.append(
            f"identification.rms = {rms:g} track: must exceed plant.quantisation = "
            f"{plant['quantisation']:g} track (one encoder step) and the sensor noise left "
            f"after averaging identification.n_periods = {ident['n_periods']} periods "
            f"({noise:g}/sqrt({ident['n_periods']}) = {noise / ident['n_periods'] ** 0.5:.3g} "
            "track), or the identification measures the noise, not the loop"
        )
    window = config["settling"]["window"]
    if not window > BAND_NOISE_SIGMAS * noise:
        lines.append(
            f"settling.window = {window:g} track: must be > {BAND_NOISE_SIGMAS:g} x "
            f"plant.sensor_noise = {BAND_NOISE_SIGMAS * noise:g} track, or the sensor noise "
            "alone carries the measured position out of the band on more than 1 sample in "
            "20 at rest, and t_s measures the noise, not the seek"
        )
    if not window > plant["quantisation"]:
        lines.append(
            f"settling.window = {window:g} track: must be > plant.quantisation = "
            f"{plant['quantisation']:g} track (one encoder step would span the band)"
        )
    rls = config["rls"]
    q, lam = n + m + 1, rls["forgetting"]
    if lam < 1 and not 1 / (1 - lam) >= q:
        lines.append(
            f"rls.forgetting = {lam:g}: its memory 1/(1 - lambda) = {1 / (1 - lam):.3g} "
            f"samples must be >= the {q} parameters RLS estimates (fit.n_poles + "
            f"fit.n_zeros + 1), so lambda >= {1 - 1 / q:.4g}: with a shorter memory the "
            "estimate is underdetermined on every window"
        )
    if rls["leak"] > 0 and not rls["leak_start"] < seek_count:
        lines.append(
            f"rls.leak_start = {rls['leak_start']}: must be < seeks.n_seeks = {seek_count}, "
            f"or rls.leak = {rls['leak']:g} never acts"
        )
    lr = config["longrun"]
    if "adaptive_lpf_reset" in lr["variants"] and not rls["leak_start"] < lr["n_seeks"]:
        lines.append(
            f"rls.leak_start = {rls['leak_start']}: must be < longrun.n_seeks = "
            f"{lr['n_seeks']}, or the long run's remedy (longrun.leak from that seek on) "
            "never acts and equals adaptive_lpf_reset"
        )
    if not lr["block_seeks"] <= lr["n_seeks"]:
        lines.append(
            f"longrun.block_seeks = {lr['block_seeks']}: must be <= longrun.n_seeks = "
            f"{lr['n_seeks']}"
        )
    d, m_t = config["trajectory"]["d"], config["inverse"]["taylor_order"]
    need = 2 * d + n + m_t + n  # y_d's 2d samples, k_p <= n + m_T, and n samples to settle
    if not seeks["kf"] >= need:
        lines.append(
            f"seeks.kf = {seeks['kf']}: must be >= 2 trajectory.d + fit.n_poles + "
            f"inverse.taylor_order + fit.n_poles = {need}: the seek ends before a response to "
            "its y_d can settle, and every seek would be censored"
        )
    od = config["online_d"]
    need_od = 2 * max(od["d_values"]) + n + m_t + n
    if not seeks["kf"] >= need_od:
        lines.append(
            f"online_d.d_values = {od['d_values']}: the largest needs seeks.kf >= {need_od} "
            f"(as trajectory.d does), got {seeks['kf']}: its seeks could not settle"
        )
    if loop is None:
        return lines
    nyq = loop.nyquist_hz
    where = f"the Nyquist frequency {nyq:.1f} Hz of plant.model_file (T = {loop.dt:.6g} s)"
    plant, prefilter = config["plant"], config["prefilter"]
    freqs = {
        "identification.band_low_hz": ident["band_low_hz"],
        "identification.band_high_hz": high,
        "prefilter.corner_hz": prefilter["corner_hz"],
    }
    if plant["mode_freq_hz"] > 0:
        freqs.update(
            {
                "plant.mode_freq_hz": plant["mode_freq_hz"],
                "plant.mode_zero_freq_hz": plant["mode_zero_freq_hz"],
            }
        )
    if plant["disturbance_rms"] > 0:
        freqs["plant.disturbance_freq_hz"] = plant["disturbance_freq_hz"]
    if plant["pivot_freq_hz"] > 0:
        freqs["plant.pivot_freq_hz"] = plant["pivot_freq_hz"]
    bad_freq = [key for key, f in freqs.items() if f is not None and not f < nyq]
    for key in bad_freq:
        lines.append(f"{key} = {freqs[key]}: must be below {where}")
    if plant["mode_freq_hz"] > 0:  # a mode, not a second rigid body (its DC gain is 1)
        for key in ("mode_freq_hz", "mode_zero_freq_hz"):
            if not plant[key] >= MIN_MODE_HZ:
                bad_freq.append(f"plant.{key}")
                lines.append(
                    f"plant.{key} = {plant[key]:g}: a structural mode (with "
                    f"plant.mode_freq_hz > 0) must be at least {MIN_MODE_HZ:g} Hz (a drive's "
                    "are at kHz); plant.mode_freq_hz = 0 turns it off"
                )
    if not bad_freq:
        lines += truth_problems(config, loop)
        from ..method.prefilter import MIN_SEEK_STEP, seek_step

        step = remembered(
            "seek_step",
            [prefilter["order"], prefilter["corner_hz"], seeks["kf"] + 1],
            loop,
            lambda: float(
                seek_step(prefilter["order"], prefilter["corner_hz"], loop.dt, seeks["kf"] + 1)
            ),
        )
        if not step >= MIN_SEEK_STEP:
            lines.append(
                f"prefilter.corner_hz = {prefilter['corner_hz']:g} (prefilter.order = "
                f"{prefilter['order']}): the filter passes {step:.3g} of a step within one "
                f"seek of {seeks['kf'] + 1} samples (T = {loop.dt:.6g} s), less than "
                f"{MIN_SEEK_STEP:g}: the filtered regressors would carry round-off, not the seek"
            )
    from ..stw.identification import band_hz, excited_lines

    P = ident["period_samples"]
    band = band_hz(ident, loop.dt)
    if excited_lines(P, band, loop.dt).size == 0:
        lines.append(
            f"identification.band_low_hz/band_high_hz = {band[0]:g}-{band[1]:g} Hz: no FFT "
            f"line of a {P}-sample period (spacing {1 / (P * loop.dt):.4g} Hz) lies in the band"
        )
    lines += _seek_map_memory(config, loop)
    dc = loop.dc_gain
    if fit["dc_constraint"] and abs(dc - 1.0) > DC_TOL:
        lines.append(
            f"plant.model_file {config['plant']['model_file']}: DC gain {dc:.6g}, but "
            "fit.dc_constraint imposes unity DC gain -- set plant.normalise_dc: true to "
            "rescale the loop to unity, or fit.dc_constraint: false to fit it as it is"
        )
    return lines


#: The plant keys that shape the truth loop's dynamics (named when it is unstable).
TRUTH_KEYS = (
    "loop_gain",
    "loop_gain_drift",
    "encoder_gain_offset",
    "encoder_gain_variation",
    "mode_freq_hz",
    "mode_zero_freq_hz",
    "mode_damping",
    "pivot_freq_hz",
    "pivot_breakaway",
    "pivot_damping",
    "pivot_reference_rms",
)


def truth_problems(config: dict, loop) -> list[str]:
    """The synthetic STW must be a stable loop at every encoder gain, during the
    identification (at its amplitude) and during the seeks: an unstable truth would
    diverge mid-run, or give an identification of nothing physical.

    Each distinct plant is checked once per process: the scenarios and sweep values
    that leave the plant as the study's have it (most of them) reuse its verdict.  With
    :func:`remember_truth_verdicts` the verdicts also persist between processes (the
    workflow's DAG builds), keyed by the plant, the identification amplitude, the loop and
    the package's source.

    Parameters
    ----------
    config : dict
        The config: its ``plant`` section and ``identification.rms`` (tracks).
    loop : ClosedLoop
        The nominal closed loop the synthetic STW is built on.

    Returns
    -------
    list of str
        Empty if the truth is stable at the lowest, nominal and highest encoder gain
        (during the seeks with ``plant.loop_gain_drift``); else one line naming the
        :data:`TRUTH_KEYS` changed from their defaults and the closed-loop pole radius, or
        the plant's own parameter error.
    """
    payload = [config["plant"], float(config["identification"]["rms"])]
    return list(remembered("truth", payload, loop, lambda: _truth_problems(config, loop)))


def remembered(kind: str, payload, loop, compute):
    """``compute()``'s value for this ``kind``, ``payload`` (JSON-able), closed loop and
    package source: computed once per process, or read from the file of
    :func:`remember_truth_verdicts`.

    Parameters
    ----------
    kind : str
        What is remembered (``truth``, ``seek_step``): part of the key.
    payload
        The inputs of ``compute`` besides the loop, JSON-able (non-JSON values as ``str``):
        part of the key.
    loop : ClosedLoop
        The closed loop: its sample time, numerator and denominator are part of the key.
    compute : callable
        Called with no arguments when the key has no verdict yet; its value must be
        JSON-able (a list or a float, to persist).

    Returns
    -------
    object
        The verdict (computed now, or remembered).
    """
    import hashlib
    import json

    key = hashlib.sha256(
        json.dumps([kind, payload, loop.dt], sort_keys=True, default=str).encode()
        + loop.num.tobytes()
        + loop.den.tobytes()
        + _source_digest()
    ).hexdigest()
    if key not in _TRUTH_VERDICTS:
        _TRUTH_VERDICTS[key] = compute()
        _TRUTH_NEW.add(key)
    return _TRUTH_VERDICTS[key]


#: truth_problems' verdicts by a digest of plant, identification amplitude, loop and code.
_TRUTH_VERDICTS: dict = {}
#: The file they persist in (None: this process only); :func:`remember_truth_verdicts`.
_TRUTH_FILE = None
#: Verdicts computed since the file was last written.
_TRUTH_NEW: set = set()


def remember_truth_verdicts(path) -> None:
    """Keep the checks' verdicts (:func:`truth_problems`, the prefilter's passed step) in
    ``path`` (JSON) between processes: a no-op rerun of the workflow then neither simulates
    nor imports ``scipy.signal`` for them (about 3 s of each DAG build).  A missing or
    unreadable file is a cold start.

    Parameters
    ----------
    path : str or Path
        The JSON file.  Its verdicts (64-character keys with list or float values) are
        read now; :func:`check_consistency` writes the new ones back (atomically; a file
        that cannot be written is ignored).
    """
    import json
    from pathlib import Path

    global _TRUTH_FILE
    _TRUTH_FILE = Path(path)
    try:
        stored = json.loads(_TRUTH_FILE.read_text())
    except (OSError, ValueError):
        return
    if isinstance(stored, dict):
        _TRUTH_VERDICTS.update(
            {k: v for k, v in stored.items() if isinstance(v, (list, float)) and len(k) == 64}
        )


def _store_truth_verdicts() -> None:
    if _TRUTH_FILE is None or not _TRUTH_NEW:
        return
    import json

    from ..io import atomic_write

    try:
        with atomic_write(_TRUTH_FILE) as tmp:
            tmp.write_text(json.dumps(_TRUTH_VERDICTS, sort_keys=True))
        _TRUTH_NEW.clear()
    except OSError:
        pass  # a cache: the verdicts are recomputed next time


def _source_digest() -> bytes:
    """Digest of the package's Python source (a verdict is as current as the code)."""
    global _SOURCE_DIGEST
    if _SOURCE_DIGEST is None:
        import hashlib
        from pathlib import Path

        h = hashlib.sha256()
        package = Path(__file__).resolve().parents[1]
        for f in sorted(package.rglob("*.py")):
            h.update(f.relative_to(package).as_posix().encode() + f.read_bytes())
        _SOURCE_DIGEST = h.digest()
    return _SOURCE_DIGEST


_SOURCE_DIGEST = None


def _truth_problems(config: dict, loop) -> list[str]:
    import numpy as np

    from ..config.defaults import DEFAULTS
    from ..stw.plant import Plant, params_from_config

    plant = config["plant"]
    try:
        params = params_from_config(plant)
    except ValueError as exc:
        return [f"plant: {exc}"]
    base = Plant(params=params, nominal=loop)
    k0, dk = params.encoder_gain_offset, params.encoder_gain_variation
    gains = np.array([k0 - dk, k0, k0 + dk])
    cases = {
        "the identification": (base.identifying(config["identification"]["rms"]), gains),
        "the seeks": (base.seeking(), gains * (1 + params.loop_gain_drift)),
    }
    for what, (truth, ks) in cases.items():
        radius = max(np.abs(np.roots(truth.closed_loop_polys(float(k))[0][1])).max() for k in ks)
        if not radius < 1:
            changed = ", ".join(
                f"plant.{k} = {plant[k]}" for k in TRUTH_KEYS if plant[k] != DEFAULTS["plant"][k]
            )
            return [
                f"{changed or 'plant'}: the synthetic STW's loop is unstable during {what} "
                f"(closed-loop pole radius {radius:.4f} >= 1 at some encoder gain); "
                "choose values that keep it stable"
            ]
    return []


#: Largest memory the cached seek maps of one run may take (bytes).
SEEK_MAP_LIMIT = 4 * 2**30


def _seek_map_memory(config: dict, loop) -> list[str]:
    """The seek loop caches one (N + nx) x (nx + 2N) map per distinct encoder gain."""
    plant, seeks = config["plant"], config["seeks"]
    period = plant["encoder_period"]
    n = int(seeks["n_seeks"])
    if plant["encoder_gain_variation"] == 0:
        distinct = 1
    elif float(period).is_integer():
        distinct = min(n, int(period))
    else:
        distinct = n
    nx = loop.order + (2 if plant["mode_freq_hz"] > 0 else 0) + (2 if plant["pivot_freq_hz"] else 0)
    N = int(seeks["kf"]) + 1
    need = distinct * 8 * (N + nx) * (nx + 2 * N)
    if need > SEEK_MAP_LIMIT:
        return [
            f"seeks.kf = {seeks['kf']}: the seek maps of one run need {need / 2**30:.1f} GiB "
            f"({distinct} distinct encoder gains x {8 * (N + nx) * (nx + 2 * N) / 2**20:.0f} MiB), "
            f"more than the {SEEK_MAP_LIMIT / 2**30:.0f} GiB allowed; shorten the seeks"
        ]
    return []


def config_problems(config: dict, loop=None) -> list[str]:
    """A whole config (defaults set) checked as the Snakefile checks it: the schema,
    then the cross-key checks.  For the configs a scenario or a sweep value makes.

    Parameters
    ----------
    config : dict
        The config.
    loop : ClosedLoop, optional
        The loop of ``plant.model_file`` (:func:`cross_problems`).

    Returns
    -------
    list of str
        The schema's problems (:func:`schema_problems`) if any, else
        :func:`cross_problems`'.
    """
    from ..config.defaults import schema

    return schema_problems(config, schema()) or cross_problems(config, loop)


def population_problems(config: dict, loop=None) -> list[str]:
    """The population study's keys against the seeks and the loop (see
    :mod:`~adaptive_inverse.studies.population`).

    Parameters
    ----------
    config : dict
        The config: its ``population``, ``seeks`` and ``rls`` sections.
    loop : ClosedLoop, optional
        The loop: with it, the spread of the drives' dynamics is checked too
        (:func:`~adaptive_inverse.studies.population.spread_problems`).

    Returns
    -------
    list of str
        One line per problem: a chunk's noise over :data:`SEEK_MAP_LIMIT` bytes, an
        adaptive variant with ``rls.guard`` other than ``none`` or ``rls.form`` other than
        ``square_root`` (all the batched drives implement), the spread's problems.
    """
    pop = config["population"]
    lines = []
    need = (
        8
        * int(pop["chunk_drives"])
        * int(config["seeks"]["n_seeks"])
        * (int(config["seeks"]["kf"]) + 1)
    )
    if need > SEEK_MAP_LIMIT:
        lines.append(
            f"population.chunk_drives = {pop['chunk_drives']}: a chunk's noise needs "
            f"{need / 2**30:.1f} GiB (n_seeks x (kf + 1) x 8 bytes per drive), more than the "
            f"{SEEK_MAP_LIMIT / 2**30:.0f} GiB allowed; use smaller chunks"
        )
    adaptive = [v for v in pop["variants"] if v != "nonadaptive"]
    if adaptive and config["rls"]["guard"] != "none":
        lines.append(
            f"rls.guard = {config['rls']['guard']!r}: the population's batched drives implement "
            "only 'none'; remove the adaptive variants from population.variants or set "
            "rls.guard: none"
        )
    if loop is not None:
        from ..studies.population import PopulationSpread, spread_problems

        lines += spread_problems(loop, config["plant"], PopulationSpread.from_config(pop))
    return lines


#: The names of the sensitivity table's own first row (rule sensitivity).
BASE_SCENARIOS = ("calibrated (config)", "as configured")


def scenario_problems(config: dict, loop=None) -> list[str]:
    """Every sensitivity scenario's merged config checked like the config itself.

    Parameters
    ----------
    config : dict
        The config (defaults set), its ``sensitivity.scenarios``.
    loop : ClosedLoop, optional
        The loop (:func:`config_problems`).

    Returns
    -------
    list of str
        One line per problem: a scenario's name (white space collapsed) used twice or by
        one of :data:`BASE_SCENARIOS`, a name over 80 characters, and each merged config's
        problems (:func:`config_problems`) prefixed with the scenario's index and name.
    """
    lines, names = [], set()
    for k, sc in enumerate(config.get("sensitivity", {}).get("scenarios", [])):
        name = " ".join(str(sc.get("name", "")).split())
        if name in names or name in BASE_SCENARIOS:
            lines.append(
                f"sensitivity.scenarios[{k}].name = {sc.get('name')!r}: used twice (or by the "
                f"study's own row, {' / '.join(BASE_SCENARIOS)}); each row of Table IV needs "
                "its own name"
            )
        if len(name) > 80:
            lines.append(f"sensitivity.scenarios[{k}].name: {len(name)} characters, at most 80")
        names.add(name)
        merged = {
            **config,
            **{sec: scenario_section(config, sc, sec) for sec in SCENARIO_SECTIONS},
            "sensitivity": {**config["sensitivity"], "scenarios": []},
        }
        where = f"sensitivity.scenarios[{k}] ({sc.get('name', '?')})"
        lines += [f"{where}: {p}" for p in config_problems(merged, loop)]
    return lines


def _raise(problems):
    if problems:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(problems))


def check_configfiles(paths) -> None:
    """Raise :class:`ConfigError` naming every config file that is missing, not a mapping or
    gives a key twice (Snakemake itself keeps the last of two equal keys silently).

    Parameters
    ----------
    paths : iterable of str or Path
        The config files (:func:`configfile_problems`).

    Raises
    ------
    ConfigError
        Listing the problems, if any.
    """
    problems = configfile_problems(paths)
    if problems:
        raise ConfigError("invalid config file:\n  " + "\n  ".join(problems))


def check_environment() -> None:
    """Raise :class:`ConfigError` if an environment variable the run reads has a value it
    refuses (:data:`adaptive_inverse.method.compiled.ENV`, which the jobs read, and
    :data:`adaptive_inverse.pipeline.warm.ENV_MODE`, the warm worker's), before any job starts.

    Raises
    ------
    ConfigError
        Naming the variable and its allowed values.
    """
    from ..method.compiled import wanted
    from .warm import mode

    for check in (wanted, mode):
        try:
            check()
        except ValueError as exc:
            raise ConfigError(f"invalid environment: {exc}") from None


def check_schema(config: dict, schema_path) -> None:
    """Raise :class:`ConfigError` listing every schema violation of ``config``.

    Parameters
    ----------
    config : dict
        The config.
    schema_path : str or Path
        The JSON schema as YAML (``config.schema.yaml``).

    Raises
    ------
    ConfigError
        Listing :func:`schema_problems`' lines, if any.
    """
    _raise(schema_problems(config, _load_schema(schema_path)))


def _load_schema(path) -> dict:
    """The schema at ``path``: the package's parsed once (:func:`.defaults.schema`), another
    read with libyaml's parser where PyYAML has it (about 10x faster than pure Python)."""
    from ..config.defaults import SAFE_LOADER, SCHEMA_FILE, schema

    if Path(path).resolve() == SCHEMA_FILE.resolve():
        return schema()
    with open(path) as fh:
        return yaml.load(fh, Loader=SAFE_LOADER)  # noqa: S506 (a SafeLoader)


def check_results(root) -> None:
    """Raise :class:`ConfigError` naming every damaged intermediate under ``root``.

    Parameters
    ----------
    root : str or Path
        The results folder (:func:`adaptive_inverse.io.damaged_results`).

    Raises
    ------
    ConfigError
        Naming the damaged files, if any.
    """
    from ..io import damaged_results

    damaged = damaged_results(root)
    if damaged:
        raise ConfigError("damaged results:\n  " + "\n  ".join(damaged))


def check_consistency(config: dict, loop=None) -> None:
    """Raise :class:`ConfigError` for inconsistent keys (config with defaults set), the
    sensitivity scenarios' merged configs included.

    The config's own :func:`cross_problems` first; only when it has none, the scenarios'
    (:func:`scenario_problems`), the sweeps' (:func:`sweep_problems`) and the population's
    (:func:`population_problems`).  The new verdicts are then written to the file of
    :func:`remember_truth_verdicts`, if one is set.

    Parameters
    ----------
    config : dict
        The config (defaults set, resolved for its loop).
    loop : ClosedLoop, optional
        The loop of ``plant.model_file``.

    Raises
    ------
    ConfigError
        Listing every problem found.
    """
    problems = cross_problems(config, loop)
    if not problems:
        problems = (
            scenario_problems(config, loop)
            + sweep_problems(config, loop)
            + population_problems(config, loop)
        )
    _store_truth_verdicts()
    _raise(problems)


class UniqueKeyLoader(yaml.SafeLoader):
    """``yaml.SafeLoader`` that refuses a mapping with a key twice (plain YAML keeps the
    last one silently: ``n_seeks: 500`` then ``n_seeks: 1000`` would run 1000 seeks).

    Parameters
    ----------
    stream : str or file
        The YAML to read (``yaml.SafeLoader``'s); used as ``yaml.load(fh,
        Loader=UniqueKeyLoader)``.
    """

    def construct_mapping(self, node, deep=False):
        """The mapping of ``node``; a ``yaml.constructor.ConstructorError`` naming both lines
        when a key is given twice."""
        seen = {}
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    f"in the mapping that starts at line {node.start_mark.line + 1}",
                    node.start_mark,
                    f"the key {key!r} is given twice (first at line {seen[key] + 1})",
                    key_node.start_mark,
                )
            seen[key] = key_node.start_mark.line
        return super().construct_mapping(node, deep=deep)


def configfile_problems(paths) -> list[str]:
    """One line per config file that does not exist, is not a YAML mapping or gives a key
    twice (with its line).

    Parameters
    ----------
    paths : iterable of str or Path
        The config files.  An empty file (YAML ``null``) is fine.

    Returns
    -------
    list of str
        One line per bad file, naming it: no such file, not valid YAML (with the line and
        column, e.g. of a key given twice: :class:`UniqueKeyLoader`), not readable, or not
        a mapping.
    """
    lines = []
    for path in paths:
        try:
            with open(path) as fh:
                data = yaml.load(fh, Loader=UniqueKeyLoader)  # noqa: S506 (a SafeLoader)
        except FileNotFoundError:
            lines.append(f"{path}: no such config file")
            continue
        except yaml.MarkedYAMLError as exc:
            mark = exc.problem_mark
            where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else "unknown place"
            lines.append(f"{path}: not valid YAML at {where}: {exc.problem}")
            continue
        except (OSError, yaml.YAMLError) as exc:
            lines.append(f"{path}: cannot be read as YAML ({exc})")
            continue
        if data is not None and not isinstance(data, dict):
            lines.append(
                f"{path}: must hold a mapping of config sections, found a {type(data).__name__}"
            )
    return lines


def main(argv=None) -> int:
    """``python -m adaptive_inverse.pipeline.validation [snakemake args]``: check the
    ``--configfile`` files
    named in the arguments before Snakemake reads them (one line per problem, exit 2).

    Parameters
    ----------
    argv : list of str, optional
        Snakemake's arguments; default ``sys.argv[1:]``.  Only ``--configfile`` (or
        ``--configfiles``, repeatable) is read; every other argument is passed over.

    Returns
    -------
    int
        The exit status: 0 when every file is fine, 2 when any is not (each problem
        printed on stderr after ``invalid configuration:``).
    """
    import argparse
    import sys

    parser = argparse.ArgumentParser(
        prog="python -m adaptive_inverse.pipeline.validation",
        description="Check the --configfile files among snakemake's arguments before Snakemake "
        "reads them: one line per missing or malformed file, exit 2 (run.sh runs it first). "
        "Every other argument is snakemake's and passed over.",
        allow_abbrev=False,  # snakemake's --config is no abbreviation of --configfile
    )
    parser.add_argument(
        "--configfile",
        "--configfiles",
        nargs="+",
        action="extend",
        default=[],
        metavar="FILE",
        help="config files, as snakemake takes them (repeatable)",
    )
    args, _snakemakes = parser.parse_known_args(sys.argv[1:] if argv is None else argv)
    problems = configfile_problems(args.configfile)
    for line in problems:
        print(f"invalid configuration: {line}", file=sys.stderr)
    return 2 if problems else 0


def sweep_problems(config: dict, loop=None) -> list[str]:
    """Every sweep checked: its key, and each value as the config itself is checked
    (:mod:`~adaptive_inverse.studies.sweeps` names the keys and labels the values).

    Parameters
    ----------
    config : dict
        The config (defaults set): its ``sweeps`` section and ``seeks.n_seeks``.
    loop : ClosedLoop, optional
        The loop (:func:`config_problems`).

    Returns
    -------
    list of str
        One line per problem: ``sweeps.startup_seeks`` not below ``seeks.n_seeks``; per
        sweep, a name that is not a lowercase path segment or is used twice, its key's
        problems (the values are then not checked), a value's label too long or repeated,
        and each value's config's problems (:func:`config_problems`).
    """
    from ..studies.sweeps import MAX_LABEL, NAME, key_problems, override, value_label

    sweeps = config.get("sweeps", {})
    lines, names = [], set()
    n_seeks = int(config["seeks"]["n_seeks"])
    if int(sweeps.get("startup_seeks", 0)) >= n_seeks:
        lines.append(
            f"sweeps.startup_seeks = {sweeps['startup_seeks']}: must be < seeks.n_seeks = "
            f"{n_seeks}, or no seek is left for the steady state"
        )
    for k, study in enumerate(sweeps.get("studies", [])):
        where = f"sweeps.studies[{k}] ({study.get('name', '?')})"
        if not NAME.fullmatch(str(study["name"])):  # the schema's pattern, matched whole
            lines.append(
                f"sweeps.studies[{k}].name = {study['name']!r}: a sweep's name is a path "
                "segment, lowercase letters, digits and '_' starting with a letter (no line "
                "break)"
            )
        if study["name"] in names:
            lines.append(f"{where}: the name {study['name']} is used twice")
        names.add(study["name"])
        problems = key_problems(config, where, study["key"])
        if problems:
            lines += problems
            continue
        labels = [value_label(v) for v in study["values"]]
        long = [label for label in labels if len(label) > MAX_LABEL]
        if long:
            lines.append(
                f"{where}.values: {long[0][:40]}... has {len(long[0])} characters; a value "
                f"names its files and columns, at most {MAX_LABEL}"
            )
        if len(set(labels)) != len(labels):
            lines.append(f"{where}.values: {study['values']} repeats a value")
        quiet = {**config, "sweeps": {**sweeps, "studies": []}}
        for value in study["values"]:
            merged = override(quiet, study["key"], value)
            lines += [
                f"{where}, value {value_label(value)}: {p}" for p in config_problems(merged, loop)
            ]
    return lines


if __name__ == "__main__":
    raise SystemExit(main())
