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
from ..stw.seeks import SeekRun, run_seeks, run_setup_from_config, seek_table, settings_from_params
from .scope import resolve
from .validation import ConfigError, check_consistency, check_schema, load_loop

#: The paper's reported numbers (the summary's ``paper_*`` columns).
PAPER_REPORTED = PACKAGE_DATA / "paper_reported.csv"


def load_config(config=None) -> dict:
    """The study's config: a dict or YAML file, or a list of them merged in order as
    Snakemake merges ``--configfile`` files (``None``: the defaults); completed with the
    schema's defaults and checked as the Snakefile checks it.

    Raises
    ------
    ConfigError
        Listing every problem: a missing or malformed file, a key out of range, an
        unknown key, an inconsistent pair of keys, an unusable ``plant.model_file``.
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
    """The records of one study: the config used, the loop, the identification, fit and runs."""

    config: dict
    loop_file: str
    frf: TrackFRFs
    fit: FitResult
    runs: dict[str, SeekRun] = field(default_factory=dict)

    @property
    def loop(self) -> ClosedLoop:
        from ..stw.loop import load_closed_loop

        return load_closed_loop(self.loop_file, normalise_dc=self.config["plant"]["normalise_dc"])

    def _tables(self) -> tuple[pd.DataFrame, pd.DataFrame]:
        from .scope import is_paper_loop

        paper = pd.read_csv(PAPER_REPORTED) if is_paper_loop(self.loop) else None
        settings = settings_from_params(step_params.settings_params(self.config))
        return settling_summary(list(self.runs.values()), self.fit.B, self.fit.A, settings, paper)

    def summary(self) -> pd.DataFrame:
        """The settling-time summary of the runs (``results/tables/settling_summary.csv``)."""
        return self._tables()[0]

    def nmp_zeros(self) -> pd.DataFrame:
        """Seeks per number of NMP zeros of the inverse (``results/tables/nmp_zeros.csv``)."""
        return self._tables()[1]

    def seeks(self, variant: str) -> pd.DataFrame:
        """Per-seek results of one run (``results/seeks/{variant}.csv``)."""
        return seek_table(self.runs[variant])

    def write_tables(self, outdir) -> list[Path]:
        """Write the summary, the NMP-zero counts and each run's per-seek table under
        ``outdir`` (``tables/`` and ``seeks/``, as in ``results/``); the paths written."""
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
        Default: ``seeks.variants`` of the config (the paper's four).
    progress : callable, optional
        Called with a line of text after each step.

    Returns
    -------
    Study
    """
    cfg = load_config(config)
    variants = list(cfg["seeks"]["variants"] if variants is None else variants)
    loop_file = find_loop_file(cfg["plant"]["model_file"], PACKAGE_DATA.parent)
    return run_resolved(cfg, loop_file, variants, progress)


def run_resolved(cfg: dict, loop_file, variants, progress=None, where: str | None = None) -> Study:
    """:func:`run_study`'s steps on a config already completed, resolved for its loop
    (:func:`.scope.resolve`) and checked, with ``plant.model_file`` found at ``loop_file``
    (the loop suite's runs come in here); ``where`` names the run in a fit's failure."""
    from .validation import variant_problems

    problems = variant_problems(cfg, variants)
    if problems:  # the CLI's --variant and the API's variants= come in here
        raise ConfigError("invalid variants:\n  " + "\n  ".join(problems))
    say = progress or (lambda text: None)

    plant = plant_from_config(cfg["plant"], loop_file)
    frf = identify_from_config(
        plant, step_params.identification_params(cfg), int(cfg["identification"]["seed"])
    )
    say(f"identified {frf.tracks.size} tracks on {frf.freqs_hz.size} lines")
    fit = fit_from_config(
        frf.freqs_hz,
        frf.H,
        frf.variance,
        cfg["fit"],
        plant.sample_time,
        loop=plant.nominal,
        where=where or f"identification seed {cfg['identification']['seed']}",
    )
    say(f"fit converged in {fit.iterations} iterations")

    study = Study(config=cfg, loop_file=str(loop_file), frf=frf, fit=fit)
    seed = int(cfg["seeks"]["seed"])
    for name in variants:
        run_plant, settings, variant = run_setup_from_config(
            step_params.seek_params(cfg, name), loop_file
        )
        study.runs[name] = run_seeks(run_plant, variant, settings, seed=seed, model=(fit.B, fit.A))
        ts = study.runs[name].settling
        say(f"{name}: t_s mean {ts.mean():.3f} over {ts.size} seeks")
    return study
