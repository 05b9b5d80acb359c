"""The loop suite: the study's seek runs on closed loops other than the one it was tuned on.

``data/loop_suite.yaml`` lists the loops: eq. (10) itself (a ``model_file``) and loops built
from physical parameters (:func:`build_loop`: actuator, compensator, computation delay,
discretised with ZOH, as :mod:`~adaptive_inverse.stw.hdd_loop`).  On each loop, with and without
the paper
drive's STW effects (its Dahl pivot friction and its unmodelled structural mode,
``plant.calibration: paper`` against ``generic``), and on each of ``loop_suite.seeds``
(identification and seek noise), :func:`run_loop` identifies the loop, fits a model of the
loop's own orders and runs the variants, as :func:`.study.run_study` does for the study
itself.  :func:`suite_rows` measures each run (start-up and steady-state mean, p99,
censored seeks, the structure monitor's changed fraction) and :func:`suite_table` averages
over the seeds: ``results/tables/loop_suite.csv``.
"""

from __future__ import annotations

import copy
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import SuiteError

__all__ = [
    "BUILD_KEYS",
    "FIT_KEYS",
    "LOOP_NAME",
    "MODE_NYQUIST_FRACTION",
    "RUN_SECTIONS",
    "STW_NAMES",
    "SuiteError",
    "SuiteLoop",
    "build_loop",
    "corner_label",
    "load_suite",
    "loop_structure",
    "read_suite_run",
    "run_loop",
    "run_rows",
    "safe_against_fixed",
    "selected_loops",
    "suite_config",
    "suite_table",
]

#: ``loop_suite.stw_effects`` values and how the files and tables name them.
STW_NAMES = {False: "stw_off", True: "stw_on"}
#: A suite loop's name, whole (it names the loop's results folder).
LOOP_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*")
#: The keys of a built loop's entry (the others: name, description, why, expect).
BUILD_KEYS = (
    "dt",
    "crossover_hz",
    "modes",
    "amplifier_hz",
    "integrator_ratio",
    "lead_ratio",
    "delay_samples",
)
#: The fit keys a suite entry may set for its loop.
FIT_KEYS = {"max_iterations", "tolerance"}
#: The STW's structural mode steps aside on a loop whose Nyquist frequency it is not below
#: this fraction of (its zero as well): it cannot be placed on that sampler.
MODE_NYQUIST_FRACTION = 0.95


@dataclass(frozen=True)
class SuiteLoop:
    """One entry of the suite file.

    Attributes
    ----------
    name : str
        The loop's name (letters, digits and ``_``, starting with a letter: :data:`LOOP_NAME`);
        it names the loop's results folder.
    description : str
        A line describing the loop (:func:`load_suite`: the file's ``description``, else
        the name).
    why : str
        Why the loop is in the suite (the file's ``why``, whitespace collapsed).
    expect : dict
        The structure the loop must have: ``poles``, ``zeros``, ``relative_degree`` and
        ``nmp_zeros`` (as :func:`loop_structure` gives them).
    model_file : str or None
        The loop's model file, for a loop given as one; None for a loop built from physical
        parameters (:func:`build_loop`).
    build : dict
        A built loop's parameters, the keys :data:`BUILD_KEYS` (``dt`` in s, ``crossover_hz``
        and ``amplifier_hz`` in Hz, ``modes`` as ``[frequency Hz, damping, residue]``,
        ``delay_samples`` in samples); empty for a ``model_file`` loop.
    fit : dict
        The fit keys this loop needs (of :data:`FIT_KEYS`: ``max_iterations``,
        ``tolerance``), as a user would set them.
    """

    name: str
    description: str
    why: str
    expect: dict
    model_file: str | None = None
    build: dict = field(default_factory=dict)
    #: fit keys this loop needs (``max_iterations``, ``tolerance``), as a user would set them
    fit: dict = field(default_factory=dict)

    @property
    def built(self) -> bool:
        """Whether the loop is built from physical parameters (it has no ``model_file``)."""
        return self.model_file is None


def load_suite(path) -> list[SuiteLoop]:
    """The loops of a suite file, checked: every problem named with the entry and key.

    Parameters
    ----------
    path : str or Path
        The suite file (YAML with a non-empty list ``loops``, as ``data/loop_suite.yaml``).

    Returns
    -------
    list of SuiteLoop
        The entries, in the file's order.

    Raises
    ------
    SuiteError
        When the file cannot be read or parsed, has no non-empty ``loops``, or any entry is
        bad (all problems in one message): no ``name`` or one that is not :data:`LOOP_NAME`,
        a name used twice, ``expect`` without exactly its four keys, a ``model_file`` entry
        with build keys, a built entry missing one of :data:`BUILD_KEYS`, ``dt`` outside
        [1e-6, 1e-3] s, ``crossover_hz`` outside (0, Nyquist/2) Hz, ``delay_samples`` not an
        integer 0..4, a mode that is not a list of three, or ``fit`` keys besides
        :data:`FIT_KEYS`.
    """
    import yaml

    from ..config.defaults import SAFE_LOADER

    path = Path(path)
    try:
        data = yaml.load(path.read_text(), Loader=SAFE_LOADER)  # noqa: S506 (a SafeLoader)
    except (OSError, yaml.YAMLError) as exc:
        raise SuiteError(f"{path}: cannot read the loop suite ({exc})") from exc
    entries = data.get("loops") if isinstance(data, dict) else None
    if not isinstance(entries, list) or not entries:
        raise SuiteError(f"{path}: needs a non-empty list 'loops'")
    loops, problems = [], []
    for k, e in enumerate(entries):
        where = f"{path}: loops[{k}]"
        if not isinstance(e, dict) or not isinstance(e.get("name"), str):
            problems.append(f"{where}: needs a 'name'")
            continue
        where = f"{path}: loop {e['name']!r}"
        if not LOOP_NAME.fullmatch(e["name"]):
            problems.append(
                f"{where}: a suite loop's name is a path segment of its results: letters, "
                "digits and '_', starting with a letter"
            )
            continue
        expect = e.get("expect", {})
        want = {"poles", "zeros", "relative_degree", "nmp_zeros"}
        if not isinstance(expect, dict) or set(expect) != want:
            problems.append(f"{where}: 'expect' needs exactly {sorted(want)}")
        if "model_file" in e:
            extra = sorted(set(e) & set(BUILD_KEYS))
            if extra:
                problems.append(f"{where}: a model_file entry has no build keys, got {extra}")
            build = {}
        else:
            missing = [key for key in BUILD_KEYS if key not in e]
            if missing:
                problems.append(f"{where}: missing {missing} (or give a model_file)")
                continue
            build = {key: e[key] for key in BUILD_KEYS}
            if not (isinstance(build["dt"], float | int) and 1e-6 <= build["dt"] <= 1e-3):
                problems.append(f"{where}: dt must be in [1e-6, 1e-3] s, got {build['dt']!r}")
            elif not 0 < build["crossover_hz"] < 0.25 / build["dt"]:
                problems.append(
                    f"{where}: crossover_hz must be in (0, Nyquist/2 = {0.25 / build['dt']:g}) "
                    f"Hz, got {build['crossover_hz']!r}"
                )
            if not (isinstance(build["delay_samples"], int) and 0 <= build["delay_samples"] <= 4):
                problems.append(f"{where}: delay_samples must be an integer 0..4")
            for mode in build["modes"]:
                if not (isinstance(mode, list) and len(mode) == 3):
                    problems.append(f"{where}: each mode is [frequency Hz, damping, residue]")
        fit = e.get("fit", {})
        if not isinstance(fit, dict) or set(fit) - FIT_KEYS:
            problems.append(f"{where}: 'fit' may set only {sorted(FIT_KEYS)}")
            fit = {}
        names = [lp.name for lp in loops]
        if e["name"] in names:
            problems.append(f"{where}: the name is used twice")
        loops.append(
            SuiteLoop(
                name=e["name"],
                description=str(e.get("description", e["name"])),
                why=" ".join(str(e.get("why", "")).split()),
                expect=dict(expect) if isinstance(expect, dict) else {},
                model_file=e.get("model_file"),
                build=build,
                fit=dict(fit),
            )
        )
    if problems:
        raise SuiteError("invalid loop suite:\n  " + "\n  ".join(problems))
    return loops


def selected_loops(section: dict, root):
    """``(file, loops by name, names run)`` of the config's ``loop_suite`` section, the file
    found as ``plant.model_file`` is (the working directory, then ``root``).

    Parameters
    ----------
    section : dict
        The config's ``loop_suite`` section: its ``file`` (the suite file) and ``loops``
        (the names to run; empty runs every entry).
    root : str or Path
        The directory to look the suite file and the entries' model files up in when they
        are not found from the working directory
        (:func:`~adaptive_inverse.stw.loop.find_loop_file`).

    Returns
    -------
    tuple of (str, dict, list of str)
        The suite file's path, its loops by name (:class:`SuiteLoop`, every entry of the
        file) and the names run (``section["loops"]``, or every entry's in the file's order).

    Raises
    ------
    ConfigError
        (:class:`.validation.ConfigError`) naming the key, for a missing suite file, a bad
        one (:func:`load_suite`'s problems), a name the file does not hold, or a loop run
        whose ``model_file`` is not found.
    """
    from ..stw.loop import find_loop_file
    from .validation import ConfigError

    path = Path(find_loop_file(section["file"], root))
    if not path.is_file():
        raise ConfigError(f"loop_suite.file = {section['file']!r}: no such file")
    try:
        loops = {lp.name: lp for lp in load_suite(path)}
    except SuiteError as exc:
        raise ConfigError(f"loop_suite.file = {section['file']!r}: {exc}") from None
    unknown = [n for n in section["loops"] if n not in loops]
    if unknown:
        raise ConfigError(
            f"loop_suite.loops: {unknown} not in {section['file']}; allowed: {sorted(loops)}"
        )
    for name in section["loops"] or loops:
        lp = loops[name]
        if not lp.built and not Path(find_loop_file(lp.model_file, root)).is_file():
            raise ConfigError(
                f"loop_suite.file = {section['file']!r}: loop {name!r}: model_file "
                f"{lp.model_file!r} not found"
            )
    return str(path), loops, list(section["loops"]) or list(loops)


def build_loop(loop: SuiteLoop):
    """``(num, den, dt)`` of a built loop (:func:`~adaptive_inverse.stw.hdd_loop.hdd_closed_loop`).

    Parameters
    ----------
    loop : SuiteLoop
        A built entry: its ``build`` holds :data:`BUILD_KEYS`.

    Returns
    -------
    num, den : ndarray
        The discrete closed loop's numerator and (monic) denominator, descending powers of z.
    dt : float
        The sample time (s).
    """
    from ..stw.hdd_loop import hdd_closed_loop

    b = loop.build
    num, den = hdd_closed_loop(
        float(b["dt"]),
        float(b["crossover_hz"]),
        integrator_ratio=b["integrator_ratio"],
        lead_ratio=float(b["lead_ratio"]),
        delay_samples=int(b["delay_samples"]),
        modes=tuple(tuple(float(x) for x in m) for m in b["modes"]),
        amplifier_hz=b["amplifier_hz"],
    )
    return num, den, float(b["dt"])


def loop_structure(num, den) -> dict:
    """The orders, relative degree and NMP zeros of a loop (the suite file's ``expect``).

    Parameters
    ----------
    num, den : array_like
        The loop's numerator and denominator, descending powers of z (orders read from their
        lengths, leading zeros included).

    Returns
    -------
    dict
        ``poles`` (``len(den) - 1``), ``zeros`` (``len(num) - 1``), ``relative_degree``
        (their difference) and ``nmp_zeros`` (zeros strictly outside the unit circle,
        :func:`~adaptive_inverse.method.polynomials.is_nmp`), all int.
    """
    from ..method.inversion import _roots
    from ..method.polynomials import is_nmp

    zeros = _roots(np.asarray(num, float))
    return {
        "poles": int(len(den) - 1),
        "zeros": int(len(num) - 1),
        "relative_degree": int(len(den) - len(num)),
        "nmp_zeros": int(np.sum(is_nmp(zeros))),
    }


#: The config sections a suite run reads (its params: a change elsewhere reruns nothing).
RUN_SECTIONS = (
    "plant",
    "identification",
    "fit",
    "trajectory",
    "inverse",
    "settling",
    "seeks",
    "rls",
    "prefilter",
    "covariance_reset",
    "acceptance",
)


def corner_label(corner) -> str:
    """A ``loop_suite.corners`` entry as its wildcard: ``study``, ``auto`` or the Hz.

    Parameters
    ----------
    corner : str or float
        The entry: a string (``study``, ``auto``) is returned as it is; a number, the
        prefilter corner in Hz, as ``f"{corner:g}"``.

    Returns
    -------
    str
        The label.
    """
    if isinstance(corner, str):
        return corner
    return f"{float(corner):g}"


def suite_config(
    base: dict,
    loop_file,
    closed_loop,
    stw_effects: bool,
    seed: int,
    fit: dict | None = None,
    corner="study",
) -> dict:
    """The study config of one suite run: ``base`` (the study's :data:`RUN_SECTIONS`) on
    ``loop_file``, a fit of the loop's own orders (and the entry's ``fit`` keys),
    identification and seek noise ``seed``, the paper's STW effects on or off (the
    structural mode off where the sampler cannot hold it); resolved for the loop
    (:func:`.scope.resolve`).  The sections a suite run does not read keep their defaults,
    and no Fig. 5 example seeks.

    Parameters
    ----------
    base : dict
        The study's config; only its :data:`RUN_SECTIONS` are taken (copied).
    loop_file : str or Path
        The loop's model file, set as ``plant.model_file``.
    closed_loop : ClosedLoop
        That loop (:class:`~adaptive_inverse.stw.loop.ClosedLoop`): its sample time, its
        order (``fit.n_poles``) and its numerator's order (``fit.n_zeros``).
    stw_effects : bool
        The paper drive's STW effects on (``plant.calibration: paper``) or off
        (``generic``).  On, the structural mode is turned off (``plant.mode_freq_hz = 0``)
        when it or its zero is at or above :data:`MODE_NYQUIST_FRACTION` of the loop's
        Nyquist frequency.
    seed : int
        The identification and seek-noise seed (``identification.seed``, ``seeks.seed``).
    fit : dict, optional
        The entry's fit keys (:attr:`SuiteLoop.fit`), set before the loop's orders.
    corner : str or float
        A ``loop_suite.corners`` entry: ``study`` keeps the study's
        ``prefilter.corner_hz``; ``auto`` or a corner in Hz replaces it (``auto`` is then
        resolved for the loop).

    Returns
    -------
    dict
        The config: the schema's defaults set for every section, resolved for the loop
        (:func:`.scope.resolve`).
    """
    from ..config.defaults import with_defaults
    from .scope import resolve

    cfg = with_defaults({k: copy.deepcopy(base[k]) for k in RUN_SECTIONS if k in base})
    plant = cfg["plant"]
    plant["model_file"] = str(loop_file)
    plant["calibration"] = "paper" if stw_effects else "generic"
    nyquist = 0.5 / closed_loop.dt
    mode = max(plant["mode_freq_hz"], plant["mode_zero_freq_hz"])
    if stw_effects and mode >= MODE_NYQUIST_FRACTION * nyquist:
        plant["mode_freq_hz"] = 0.0
    cfg["fit"].update(fit or {}, n_poles=closed_loop.order, n_zeros=len(closed_loop.num) - 1)
    cfg["identification"]["seed"] = int(seed)
    cfg["seeks"]["seed"] = int(seed)
    cfg["figures"]["example_seeks"] = []
    if corner != "study":
        cfg["prefilter"]["corner_hz"] = corner
    cfg, _ = resolve(cfg, closed_loop)
    return cfg


def run_rows(run, startup_seeks: int, ideal: int, **labels) -> dict:
    """One run of the suite measured: start-up and steady-state mean, steady-state p99,
    censored seeks, the structure monitor's changed percentage, the fixed inverse's share
    (``adaptive_safe``).

    Parameters
    ----------
    run : SeekRun
        The run (:class:`~adaptive_inverse.stw.seeks.SeekRun`): its per-seek settling times
        (samples), censored seeks, structure monitor and ``fixed_held`` flags.
    startup_seeks : int
        The start-up's seeks (``sweeps.startup_seeks``): the first ones, at most all but the
        last, so that the steady state keeps at least one seek.
    ideal : int
        The model's ideal settling time (samples), recorded as the row's ``ideal``.
    **labels
        Columns put first in the row (the loop, STW setting, corner, seed ...).

    Returns
    -------
    dict
        ``labels`` and ``variant``, ``startup_mean`` (NaN with no start-up seeks),
        ``steady_mean`` and ``steady_p99`` (samples), ``censored`` (a count),
        ``structure_changed_percent``, ``fixed_held_percent`` (NaN unless the run has
        ``meta["acceptance"]``) and ``ideal``.
    """
    ts = np.asarray(run.settling, float)
    k = min(startup_seeks, ts.size - 1)
    steady = ts[k:]
    return {
        **labels,
        "variant": run.variant,
        "startup_mean": float(ts[:k].mean()) if k else float("nan"),
        "steady_mean": float(steady.mean()),
        "steady_p99": float(np.percentile(steady, 99)),
        "censored": int(np.sum(run.censored)),
        "structure_changed_percent": float(100.0 * np.mean(run.structure_changed)),
        "fixed_held_percent": float(100.0 * np.mean(run.fixed_held))
        if run.meta.get("acceptance")
        else float("nan"),
        "ideal": int(ideal),
    }


def run_loop(
    base: dict,
    loop: SuiteLoop,
    loop_file,
    stw_effects,
    seeds,
    variants,
    startup_seeks: int,
    log=None,
    corner="study",
) -> list[dict]:
    """Every seed's runs of ``variants`` on one loop of the suite, at the prefilter
    ``corner`` (a ``loop_suite.corners`` entry), for each STW setting: rows of
    :func:`run_rows`.

    Each setting's and seed's config is :func:`suite_config`'s, checked
    (:func:`.validation.cross_problems`, every one before any work) and run as a study, all of
    their runs as one batch of drives (:func:`.study.run_resolved_many`).

    Parameters
    ----------
    base : dict
        The study's config (:func:`suite_config`); its ``plant.normalise_dc`` is used to load
        the loop.
    loop : SuiteLoop
        The suite entry: its name labels the rows, its ``fit`` keys go into the config.
    loop_file : str or Path
        The loop's model file.
    stw_effects : bool or iterable of bool
        The paper drive's STW effects on or off (:func:`suite_config`), or several such
        settings (the rows of each in turn).
    seeds : iterable of int
        The identification and seek-noise seeds, one study each.
    variants : iterable of str
        The variants run on every seed.
    startup_seeks : int
        The start-up's seeks (:func:`run_rows`).
    log : callable, optional
        Called with one line per seed and variant (steady mean, censored seeks, changed
        structure); None logs nothing.
    corner : str, float or list
        A ``loop_suite.corners`` entry (:func:`suite_config`), or several (the rows of each in
        turn, every corner's runs in the same batch).

    Returns
    -------
    list of dict
        One row per corner, STW setting, seed and variant, labelled ``loop``, ``stw_effects``
        (:data:`STW_NAMES`), ``corner`` (:func:`corner_label`), ``corner_hz`` (the corner
        run, Hz), ``seed`` and ``structural_mode`` (``on``/``off``).

    Raises
    ------
    ConfigError
        (:class:`.validation.ConfigError`) when a seed's config fails the cross checks,
        naming the loop, STW setting, corner and seed.
    """
    from ..config import params as step_params
    from ..stw.loop import load_closed_loop
    from ..stw.run_config import settings_from_params
    from ..stw.seeks import ideal_settling_time
    from .study import run_resolved_many
    from .validation import ConfigError, cross_problems

    closed = load_closed_loop(loop_file, normalise_dc=base["plant"]["normalise_dc"])
    settings_stw = [bool(stw_effects)] if isinstance(stw_effects, bool) else list(stw_effects)
    corners = list(corner) if isinstance(corner, list | tuple) else [corner]
    seeds = [int(s) for s in seeds]
    cfgs, wheres, cases = [], [], []
    for at in corners:  # every corner's, setting's and seed's config checked before any work
        for stw in settings_stw:
            for seed in seeds:
                cfg = suite_config(base, loop_file, closed, stw, seed, loop.fit, at)
                where = (
                    f"loop suite: {loop.name}, {STW_NAMES[stw]}, corner "
                    f"{corner_label(at)}, seed {seed}"
                )
                problems = cross_problems(cfg, closed)
                if problems:
                    raise ConfigError(
                        f"{where}: invalid configuration:\n  " + "\n  ".join(problems)
                    )
                cfgs.append(cfg)
                wheres.append(where)
                cases.append((at, stw, seed))
    # all the runs as one batch of drives (each config's study as run_resolved runs it)
    studies = run_resolved_many(cfgs, loop_file, list(variants), wheres=wheres)
    rows = []
    for (at, stw, seed), study in zip(cases, studies, strict=True):
        settings = settings_from_params(step_params.settings_params(study.config))
        ideal = ideal_settling_time(study.fit.B, study.fit.A, settings)
        mode_off = stw and study.config["plant"]["mode_freq_hz"] == 0.0
        for name in variants:
            rows.append(
                run_rows(
                    study.runs[name],
                    startup_seeks,
                    ideal,
                    loop=loop.name,
                    stw_effects=STW_NAMES[stw],
                    corner=corner_label(at),
                    corner_hz=float(study.config["prefilter"]["corner_hz"]),
                    seed=int(seed),
                    structural_mode="off" if (mode_off or not stw) else "on",
                )
            )
            if log is not None:
                r = rows[-1]
                log(
                    f"{loop.name} {STW_NAMES[stw]} corner {r['corner_hz']:g} Hz "
                    f"seed {seed} {name}: steady "
                    f"{r['steady_mean']:.3f}, censored {r['censored']}, changed "
                    f"{r['structure_changed_percent']:.1f} %"
                )
    return rows


def read_suite_run(path, loop: str, stw: str, corner: str, seeds, variants):
    """One ``loop_suite_run`` CSV, checked whole: a row per seed and variant, all of the
    loop, STW setting and corner its path names.  A truncated or swapped file is refused
    with its path and the remedy instead of being tabulated as the suite.

    Parameters
    ----------
    path : str or Path
        The CSV (rows of :func:`run_loop`).
    loop, stw, corner : str
        The loop's name, the STW setting (:data:`STW_NAMES`) and the corner label
        (:func:`corner_label`) that every row must have.
    seeds : sequence of int
        The seeds expected, each once per variant.
    variants : sequence of str
        The variants expected, each once per seed.

    Returns
    -------
    pandas.DataFrame
        The file's rows.

    Raises
    ------
    CorruptFileError
        (:func:`adaptive_inverse.io.corrupt_file`) when the file cannot be read, lacks a
        column, or its rows are not exactly one per seed and variant of that loop, STW
        setting and corner.
    """
    from ..io import corrupt_file, read_csv_with

    frame = read_csv_with(path, {"loop", "stw_effects", "corner", "seed", "variant", "steady_mean"})
    expected = sorted((int(s), str(v)) for s in seeds for v in variants)
    got = sorted(zip(frame.seed.astype(int), frame.variant.astype(str), strict=True))
    labels = {
        "loop": set(frame["loop"].astype(str)),
        "stw_effects": set(frame.stw_effects.astype(str)),
        "corner": set(frame.corner.astype(str)),
    }
    if got != expected or labels != {"loop": {loop}, "stw_effects": {stw}, "corner": {corner}}:
        raise corrupt_file(
            path,
            f"holds {len(frame)} rows of loop(s) {sorted(labels['loop'])}, "
            f"{sorted(labels['stw_effects'])}, corner(s) {sorted(labels['corner'])}; its path "
            f"names {loop}, {stw}, corner {corner} with {len(seeds)} seed(s) x "
            f"{len(variants)} variant(s) = {len(expected)} rows",
        )
    return frame


def suite_table(rows, loops: list[SuiteLoop], structures: dict):
    """``results/tables/loop_suite.csv``: per loop, STW setting and variant, the seeds'
    means (start-up, steady state, p99, changed structure, fixed inverse's share), the
    spread of the steady-state mean over the seeds, censored seeks summed over the seeds,
    and the loop's structure (``structures[name]``: :func:`loop_structure`).

    Parameters
    ----------
    rows : list of dict
        Rows of :func:`run_loop` (of any number of loops, STW settings and corners); rows
        without a ``corner`` are taken as the study's corner (``corner_hz`` NaN).
    loops : list of SuiteLoop
        The suite's loops: their order orders the table, their ``description`` is printed.
    structures : dict
        Per loop name, :func:`loop_structure`'s dict plus ``dt_us``, the sample time (us).

    Returns
    -------
    pandas.DataFrame
        One row per loop, STW setting, corner and variant, ordered by ``loops`` and then by
        STW setting (stably: corners and variants as first seen); ``steady_spread`` is the
        sample standard deviation of the seeds' steady-state means (0 for one seed),
        ``n_seeds`` the number of seeds.
    """
    import pandas as pd

    frame = pd.DataFrame(rows)
    order = {lp.name: k for k, lp in enumerate(loops)}
    out = []
    if "corner" not in frame:  # rows of one corner, the study's
        frame["corner"], frame["corner_hz"] = "study", float("nan")
    keys = ["loop", "stw_effects", "corner", "variant"]
    for (name, stw, corner, variant), g in frame.groupby(keys, sort=False):
        s = structures[name]
        out.append(
            {
                "loop": name,
                "description": next(lp.description for lp in loops if lp.name == name),
                "poles": s["poles"],
                "zeros": s["zeros"],
                "relative_degree": s["relative_degree"],
                "nmp_zeros": s["nmp_zeros"],
                "dt_us": s["dt_us"],
                "stw_effects": stw,
                "structural_mode": g["structural_mode"].iloc[0],
                "corner": corner,
                "corner_hz": float(g["corner_hz"].iloc[0]),
                "variant": variant,
                "ideal": float(g["ideal"].mean()),
                "startup_mean": float(g["startup_mean"].mean()),
                "steady_mean": float(g["steady_mean"].mean()),
                "steady_spread": float(g["steady_mean"].std(ddof=1)) if len(g) > 1 else 0.0,
                "steady_p99": float(g["steady_p99"].mean()),
                "censored": int(g["censored"].sum()),
                "structure_changed_percent": float(g["structure_changed_percent"].mean()),
                "fixed_held_percent": float(g["fixed_held_percent"].mean()),
                "n_seeds": int(len(g)),
            }
        )
    table = pd.DataFrame(out)
    table["_order"] = table["loop"].map(order)
    table = table.sort_values(["_order", "stw_effects"], kind="stable").drop(columns="_order")
    return table.reset_index(drop=True)


def safe_against_fixed(table, slack: float = 0.2):
    """Per loop, STW setting and corner: ``adaptive_safe``'s steady-state mean and censored seeks
    against the fixed inverse's, and whether it holds (steady mean within ``slack`` samples
    of the fixed inverse's or below, censored no more): the issue's acceptance check.

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`suite_table`'s table (without a ``corner`` column, one corner: ``study``).
    slack : float
        How far ``adaptive_safe``'s steady-state mean may exceed the fixed inverse's
        (samples).

    Returns
    -------
    pandas.DataFrame
        One row per loop, STW setting and corner that has both ``nonadaptive`` and
        ``adaptive_safe``: ``fixed_steady``, ``safe_steady``, ``excess`` (their difference,
        samples), ``fixed_censored``, ``safe_censored`` and ``holds``.  Empty (no columns)
        when no group has both.
    """
    import pandas as pd

    rows = []
    if "corner" not in table:
        table = table.assign(corner="study")
    for (name, stw, corner), g in table.groupby(["loop", "stw_effects", "corner"], sort=False):
        g = g.set_index("variant")
        if not {"nonadaptive", "adaptive_safe"} <= set(g.index):
            continue
        fixed, safe = g.loc["nonadaptive"], g.loc["adaptive_safe"]
        rows.append(
            {
                "loop": name,
                "stw_effects": stw,
                "corner": corner,
                "fixed_steady": fixed.steady_mean,
                "safe_steady": safe.steady_mean,
                "excess": safe.steady_mean - fixed.steady_mean,
                "fixed_censored": int(fixed.censored),
                "safe_censored": int(safe.censored),
                "holds": bool(
                    safe.steady_mean <= fixed.steady_mean + slack
                    and safe.censored <= fixed.censored
                ),
            }
        )
    return pd.DataFrame(rows)
