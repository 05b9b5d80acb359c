"""What each step of the study reads from the config: one definition for the workflow and the API.

The workflow's rules pass these as their ``params:`` (so a change to a key
reruns exactly the steps that read it), and :mod:`adaptive_inverse.pipeline.study`
runs the same steps with the same dictionaries.  Kept free of heavy
imports: the workflow reads it while building the DAG.
"""

from __future__ import annotations

from .variants import VARIANT_SECTIONS

__all__ = [
    "SCENARIO_SECTIONS",
    "SEEK_KEYS",
    "identification_params",
    "model_orders",
    "scenario_section",
    "sections",
    "seek_config",
    "seek_params",
    "settings_params",
]

#: The ``seeks`` keys every run uses (not the variant list or the seed).
SEEK_KEYS = ("n_seeks", "kf", "tail_seeks")


def sections(config: dict, *names: str) -> dict:
    """Config sections as plain dicts.

    Parameters
    ----------
    config : dict
        The study's config (its sections by name).
    *names : str
        The sections to take.

    Returns
    -------
    dict
        ``{name: dict(config[name])}``: a shallow copy of each section, in the order of
        ``names``.
    """
    return {name: dict(config[name]) for name in names}


def seek_config(config: dict) -> dict:
    """The seek-run keys every run uses (:data:`SEEK_KEYS`).

    Parameters
    ----------
    config : dict
        The study's config.

    Returns
    -------
    dict
        ``{"n_seeks", "kf", "tail_seeks"}`` of its ``seeks`` section (number of seeks,
        samples per seek ``k_f``, seeks each seek's ``r`` is carried).
    """
    return {key: config["seeks"][key] for key in SEEK_KEYS}


def model_orders(config: dict) -> dict:
    """The model orders n, m (``fit.n_poles``, ``fit.n_zeros``): of the fit and the RLS estimate.

    Parameters
    ----------
    config : dict
        The study's config.

    Returns
    -------
    dict
        ``{"n_poles": n, "n_zeros": m}`` of its ``fit`` section.
    """
    return {key: config["fit"][key] for key in ("n_poles", "n_zeros")}


def identification_params(config: dict) -> dict:
    """The identification keys a run uses; its seed is passed on its own (``{iseed}``).

    Parameters
    ----------
    config : dict
        The study's config.

    Returns
    -------
    dict
        Its ``identification`` section without ``seed`` (a new dict).
    """
    return {k: v for k, v in config["identification"].items() if k != "seed"}


def seek_params(config: dict, variant: str) -> dict:
    """Everything that sets a seek run of ``variant`` apart from its seed and its files:
    the input of :func:`adaptive_inverse.stw.run_config.run_setup_from_config`.

    Parameters
    ----------
    config : dict
        The study's config.
    variant : str
        The seek variant (a key of :data:`.variants.VARIANT_SECTIONS`; another name raises
        ``KeyError``).

    Returns
    -------
    dict
        ``variant``; the sections ``plant``, ``trajectory``, ``inverse``, ``settling`` and
        those the variant reads (:data:`.variants.VARIANT_SECTIONS`), as
        :func:`sections`; ``seeks`` (:func:`seek_config`) and ``fit``
        (:func:`model_orders`).
    """
    return {
        "variant": variant,
        **sections(
            config, "plant", "trajectory", "inverse", "settling", *VARIANT_SECTIONS[variant]
        ),
        "seeks": seek_config(config),
        "fit": model_orders(config),
    }


def settings_params(config: dict) -> dict:
    """What :class:`~adaptive_inverse.stw.seeks.SeekSettings` reads (seek length, trajectory,
    inverse, settling band, model orders): the input of
    :func:`adaptive_inverse.stw.run_config.settings_from_params` for every step that computes
    the ideal response or settling times (the same keys as in :func:`seek_params`).

    Parameters
    ----------
    config : dict
        The study's config.

    Returns
    -------
    dict
        ``seeks`` (:func:`seek_config`), the sections ``trajectory``, ``inverse`` and
        ``settling`` (:func:`sections`) and ``fit`` (:func:`model_orders`).
    """
    return {
        "seeks": seek_config(config),
        **sections(config, "trajectory", "inverse", "settling"),
        "fit": model_orders(config),
    }


#: The config sections a sensitivity scenario may override.
SCENARIO_SECTIONS = ("plant", "identification", "rls", "prefilter")


def scenario_section(config: dict, scenario: dict, section: str) -> dict:
    """A config section with a sensitivity scenario's overrides: the one merge of a
    scenario, for the rules' params and for its checks.

    Parameters
    ----------
    config : dict
        The study's config.
    scenario : dict
        One entry of ``sensitivity.scenarios`` (its sections override the config's keys).
    section : str
        The section's name.

    Returns
    -------
    dict
        A new dict: the config's section with the scenario's keys of that section on top
        (key by key, one level: a scenario without the section leaves it as it is).
    """
    return {**config[section], **scenario.get(section, {})}
