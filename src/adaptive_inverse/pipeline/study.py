"""One study outside Snakemake: identify -> fit -> seeks, for a config dict or file.

The same steps, with the same parameters and seeds, as the pipeline's rules
``identify``, ``fit_model``, the seek runs and ``settling_summary`` on the
main seeds (``identification.seed``, ``seeks.seed``), so that::

    from adaptive_inverse.pipeline.study import run_study

    study = run_study(".test/config/config.yaml", variants=["nonadaptive", "adaptive_lpf_reset"])
    print(study.summary())              # = results/tables/settling_summary.csv (those rows)
    study.runs["adaptive_lpf_reset"]    # a SeekRun: per-seek t_s, y, r, theta-hat, ...

gives the pipeline's numbers to the last digit.  A config is completed with
the schema's defaults and checked as the Snakefile checks it: every problem
is raised at once as :class:`~adaptive_inverse.pipeline.validation.ConfigError`,
before any work.  The multi-seed studies (fidelity, sensitivity, long runs)
and the figures and paper stay the workflow's.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd
import yaml

from ..config import params as step_params
from ..config.defaults import SCHEMA_FILE, merge, with_defaults
from ..studies.tables import settling_summary
from ..stw.fitting import FitResult, fit_from_config
from ..stw.identification import TrackFRFs, identify_from_config
from ..stw.loop import PACKAGE_DATA, ClosedLoop, find_loop_file
from ..stw.plant import plant_from_config
from ..stw.run_config import run_setup_from_config, settings_from_params
from ..stw.run_files import seek_table
from ..stw.seeks import SeekRun
from .scope import resolve
from .validation import ConfigError, check_consistency, check_schema, load_loop

__all__ = [
    "PAPER_REPORTED",
    "Study",
    "load_config",
    "run_resolved",
    "run_resolved_many",
    "run_study",
]

#: The paper's reported numbers (the summary's ``paper_*`` columns).
PAPER_REPORTED = PACKAGE_DATA / "paper_reported.csv"


def load_config(config=None) -> dict:
    """The study's config: a dict or YAML file, or a list of them merged in order as
    Snakemake merges ``--configfile`` files (``None``: the defaults); completed with the
    schema's defaults and checked as the Snakefile checks it.

    The steps: the files' YAML checked (:func:`.validation.configfile_problems`), the items
    merged, the defaults set, the schema checked, the loop of ``plant.model_file`` loaded
    (looked up in the working directory, then among the package's loops), the config
    resolved for it (:func:`.scope.resolve`) and its keys' consistency checked.

    Parameters
    ----------
    config : dict, str, Path, list of them, or None
        A (partial) config or a YAML file's path; a list or tuple of them is merged in
        order (a later item's keys over an earlier one's); None (or an empty list) for the
        defaults.  An empty YAML file counts as ``{}``.

    Returns
    -------
    dict
        The complete config, resolved for its loop.

    Raises
    ------
    ConfigError
        Listing every problem: a missing or malformed file, a key out of range, an
        unknown key, an inconsistent pair of keys, an unusable ``plant.model_file``; or
        naming an item that is not a dict, a path or a string.
    """
    from .validation import configfile_problems

    items = config if isinstance(config, list | tuple) else [] if config is None else [config]
    odd = [c for c in items if not isinstance(c, dict | str | Path)]
    if odd:  # open(0) would read the process's standard input
        raise ConfigError(
            f"config: {odd[0]!r} is a {type(odd[0]).__name__}; give a dict, a YAML file's "
            "path, a list of them, or None for the defaults"
        )
    files = [c for c in items if not isinstance(c, dict)]
    problems = configfile_problems(files)
    if problems:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(problems))
    given = {}
    for item in items:
        item = item if isinstance(item, dict) else yaml.safe_load(Path(item).read_text()) or {}
        given = merge(given, item)
    full = with_defaults(given)
    check_schema(full, SCHEMA_FILE)
    loop = load_loop(full, PACKAGE_DATA.parent)
    full, _ = resolve(full, loop)  # the study on this loop, as the Snakefile resolves it
    check_consistency(full, loop)
    return full


@dataclass
class Study:
    """The records of one study: the config used, the loop, the identification, fit and runs.

    Attributes
    ----------
    config : dict
        The config used (complete, resolved for its loop: :func:`load_config`).
    loop_file : str
        The path of ``plant.model_file`` as found.
    frf : TrackFRFs
        The identification: the tracks' measured frequency responses
        (:class:`~adaptive_inverse.stw.identification.TrackFRFs`).
    fit : FitResult
        The model fitted to them (:class:`~adaptive_inverse.stw.fitting.FitResult`: ``B``,
        ``A``).
    runs : dict of SeekRun
        Per variant name, its seek run (:class:`~adaptive_inverse.stw.seeks.SeekRun`), in
        the order run.
    """

    config: dict
    loop_file: str
    frf: TrackFRFs
    fit: FitResult
    runs: dict[str, SeekRun] = field(default_factory=dict)

    @property
    def loop(self) -> ClosedLoop:
        """The closed loop of ``loop_file`` (loaded again, with ``plant.normalise_dc``)."""
        from ..stw.loop import load_closed_loop

        return load_closed_loop(self.loop_file, normalise_dc=self.config["plant"]["normalise_dc"])

    def _tables(self) -> tuple[pd.DataFrame, pd.DataFrame]:
        from .scope import is_paper_loop

        paper = pd.read_csv(PAPER_REPORTED) if is_paper_loop(self.loop) else None
        settings = settings_from_params(step_params.settings_params(self.config))
        return settling_summary(list(self.runs.values()), self.fit.B, self.fit.A, settings, paper)

    def summary(self) -> pd.DataFrame:
        """The settling-time summary of the runs (``results/tables/settling_summary.csv``).

        Its ``paper_*`` columns (the paper's reported numbers, :data:`PAPER_REPORTED`) are
        filled on eq. (10) only.
        """
        return self._tables()[0]

    def nmp_zeros(self) -> pd.DataFrame:
        """Seeks per number of NMP zeros of the inverse (``results/tables/nmp_zeros.csv``)."""
        return self._tables()[1]

    def seeks(self, variant: str) -> pd.DataFrame:
        """Per-seek results of one run (``results/seeks/{variant}.csv``).

        Parameters
        ----------
        variant : str
            A variant of :attr:`runs`.

        Returns
        -------
        pandas.DataFrame
            :func:`~adaptive_inverse.stw.run_files.seek_table` of its run.
        """
        return seek_table(self.runs[variant])

    def write_tables(self, outdir) -> list[Path]:
        """Write the summary, the NMP-zero counts and each run's per-seek table under
        ``outdir`` (``tables/`` and ``seeks/``, as in ``results/``); the paths written.

        Parameters
        ----------
        outdir : str or Path
            The folder: ``tables/settling_summary.csv``, ``tables/nmp_zeros.csv`` and
            ``seeks/{variant}.csv`` are written under it.

        Returns
        -------
        list of Path
            The files written, in that order.
        """
        from ..io import save_csv

        out = Path(outdir)
        summary, nmp = self._tables()
        written = [out / "tables" / "settling_summary.csv", out / "tables" / "nmp_zeros.csv"]
        save_csv(written[0], summary)
        save_csv(written[1], nmp)
        for variant in self.runs:
            written.append(out / "seeks" / f"{variant}.csv")
            save_csv(written[-1], self.seeks(variant))
        return written


def run_study(
    config: dict | str | Path | None = None,
    variants: list[str] | None = None,
    progress=None,
) -> Study:
    """Identify the synthetic STW, fit the model, run the seeks of ``variants``.

    Parameters
    ----------
    config : dict, path, list of them, or None
        A (partial) config, as ``config/config.yaml`` (see :func:`load_config`);
        ``None`` for the defaults.
        A relative ``plant.model_file`` is looked up in the working directory,
        then among the loops shipped with the package (``data/paper_model.json``).
    variants : list of str, optional
        The variants to run, in order.  Default: ``seeks.variants`` of the config (the
        paper's four).
    progress : callable, optional
        Called with a line of text after each step.

    Returns
    -------
    Study

    Raises
    ------
    ConfigError
        For a bad config (:func:`load_config`) or bad ``variants``
        (:func:`run_resolved`), before any work.
    """
    cfg = load_config(config)
    variants = list(cfg["seeks"]["variants"] if variants is None else variants)
    loop_file = find_loop_file(cfg["plant"]["model_file"], PACKAGE_DATA.parent)
    return run_resolved(cfg, loop_file, variants, progress)


def run_resolved(cfg: dict, loop_file, variants, progress=None, where: str | None = None) -> Study:
    """:func:`run_study`'s steps on a config already completed, resolved for its loop
    (:func:`.scope.resolve`) and checked.

    Parameters
    ----------
    cfg : dict
        The config: complete, resolved and checked.
    loop_file : str or Path
        ``plant.model_file`` as found.
    variants : iterable of str
        The variants to run, in order, on ``seeks.seed``.
    progress : callable, optional
        Called with a line of text after each step (the identification, the fit, each
        run); None says nothing.
    where : str, optional
        Names the run in a fit's failure; default ``identification seed <seed>``.

    Returns
    -------
    Study

    Raises
    ------
    ConfigError
        When ``variants`` is empty, names an unknown variant or one the config cannot run
        (:func:`.validation.variant_problems`).
    FitError
        (:class:`~adaptive_inverse.stw.fitting.FitError`) when the fit fails, with a hint
        naming the fit's keys and ``where``.
    """
    return run_resolved_many([cfg], loop_file, variants, progress, [where])[0]


def _same_work(*parts) -> str:
    """A key equal for the same inputs of a step (plain config values, in any key order)."""
    return json.dumps(parts, sort_keys=True, default=repr)


def run_resolved_many(cfgs, loop_file, variants, progress=None, wheres=None) -> list[Study]:
    """:func:`run_resolved` on several configs of one loop (the loop suite's seeds and
    corners): each identified and fitted, then every config's runs at once
    (:func:`~adaptive_inverse.stw.many.run_many`, the same runs as one config at a time).
    Configs with the same plant, identification, seed and fit share one identification and
    fit, and a variant whose run params (:func:`~adaptive_inverse.config.params.seek_params`)
    and noise seed are another config's, on the same fit, shares that run: the same work gives
    the same numbers, so it is done once.

    Parameters
    ----------
    cfgs : sequence of dict
        The configs: complete, resolved and checked.
    loop_file : str or Path
        ``plant.model_file`` as found (every config's).
    variants : iterable of str
        The variants run on every config, in order, on its ``seeks.seed``.
    progress : callable, optional
        Called with a line of text after each step; None says nothing.
    wheres : sequence of str or None, optional
        Each config's name in a fit's failure (:func:`run_resolved`).

    Returns
    -------
    list of Study
        One per config, in order.

    Raises
    ------
    ConfigError, FitError
        As :func:`run_resolved`, before any seek is run.
    """
    from ..stw.many import RunSpec, run_many
    from .validation import variant_problems

    variants = list(variants)
    wheres = [None] * len(cfgs) if wheres is None else list(wheres)
    for cfg in cfgs:
        problems = variant_problems(cfg, variants)
        if problems:  # the CLI's --variant and the API's variants= come in here
            raise ConfigError("invalid variants:\n  " + "\n  ".join(problems))
    say = progress or (lambda text: None)

    # configs that differ only where the identification and the fit do not read (the loop
    # suite's prefilter corners) share them, and runs whose params are the same (a variant
    # that does not read the corner) are run once: the same computation gives the same bits
    fitted, studies, keys, specs = {}, [], [], {}
    for cfg, where in zip(cfgs, wheres, strict=True):
        identification = step_params.identification_params(cfg)
        seed = int(cfg["identification"]["seed"])
        fit_key = _same_work(cfg["plant"], identification, seed, cfg["fit"])
        if fit_key not in fitted:
            plant = plant_from_config(cfg["plant"], loop_file)
            frf = identify_from_config(plant, identification, seed)
            say(f"identified {frf.tracks.size} tracks on {frf.freqs_hz.size} lines")
            fit = fit_from_config(
                frf.freqs_hz,
                frf.H,
                frf.variance,
                cfg["fit"],
                plant.sample_time,
                loop=plant.nominal,
                where=where or f"identification seed {seed}",
            )
            say(f"fit converged in {fit.iterations} iterations")
            fitted[fit_key] = (frf, fit)
        frf, fit = fitted[fit_key]
        studies.append(Study(config=cfg, loop_file=str(loop_file), frf=frf, fit=fit))
        noise = int(cfg["seeks"]["seed"])
        for name in variants:
            params = step_params.seek_params(cfg, name)
            key = _same_work(params, noise, fit_key)
            keys.append(key)
            if key not in specs:
                run_plant, settings, variant = run_setup_from_config(params, loop_file)
                specs[key] = RunSpec(run_plant, variant, settings, noise, (fit.B, fit.A))
    done = dict(zip(specs, run_many(list(specs.values())), strict=True))
    runs = iter(keys)
    for study in studies:
        for name in variants:
            study.runs[name] = done[next(runs)]
            ts = study.runs[name].settling
            say(f"{name}: t_s mean {ts.mean():.3f} over {ts.size} seeks")
    return studies
