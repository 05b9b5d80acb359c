"""A seek run from the config: the pipeline's sections (plain dicts) as the run's
:class:`~adaptive_inverse.stw.seeks.SeekSettings`, :class:`~adaptive_inverse.stw.seeks.Variant`
and plant.  The config's keys are mapped here, once; the seek loop knows no config."""

from __future__ import annotations

from ..config.defaults import DEFAULTS
from ..method.acceptance import AcceptanceRule
from .seeks import SeekSettings, Variant, paper_variant

__all__ = [
    "run_setup_from_config",
    "settings_from_config",
    "settings_from_params",
    "variant_from_config",
]

_D = DEFAULTS


def settings_from_config(
    seeks: dict, trajectory: dict, inverse: dict, settling: dict, fit: dict
) -> SeekSettings:
    """``SeekSettings`` from the pipeline config's ``seeks``, ``trajectory``,
    ``inverse``, ``settling`` and ``fit`` (orders) sections (plain dicts).

    Parameters
    ----------
    seeks : dict
        ``n_seeks``, ``kf`` (samples) and ``tail_seeks``.
    trajectory : dict
        ``d`` of eq. (1) (samples).
    inverse : dict
        ``taylor_order`` (``m_T``, eq. 8) and, optionally, ``method`` (default: the
        schema's).
    settling : dict
        ``window``: the settling band's half-width (track).
    fit : dict
        ``n_poles`` and ``n_zeros``: the orders ``n``, ``m`` of the RLS estimate.

    Returns
    -------
    SeekSettings
        With ``first_track`` at its default (1).
    """
    return SeekSettings(
        n_seeks=int(seeks["n_seeks"]),
        kf=int(seeks["kf"]),
        d=int(trajectory["d"]),
        taylor_order=int(inverse["taylor_order"]),
        inverse_method=str(inverse.get("method", _D["inverse"]["method"])),
        window=float(settling["window"]),
        tail_seeks=int(seeks["tail_seeks"]),
        n=int(fit["n_poles"]),
        m=int(fit["n_zeros"]),
    )


def settings_from_params(params: dict) -> SeekSettings:
    """``SeekSettings`` from :func:`adaptive_inverse.config.params.settings_params` of a config
    (or from a run's :func:`~adaptive_inverse.config.params.seek_params`, which holds the same
    keys).

    Parameters
    ----------
    params : dict
        Its ``seeks``, ``trajectory``, ``inverse``, ``settling`` and ``fit`` sections, as
        :func:`settings_from_config` reads them.

    Returns
    -------
    SeekSettings
    """
    p = params
    return settings_from_config(p["seeks"], p["trajectory"], p["inverse"], p["settling"], p["fit"])


def run_setup_from_config(cfg: dict, loop_file):
    """``(plant, settings, variant)`` of a run from its rule's params and its declared loop file.

    Parameters
    ----------
    cfg : dict
        The run's params: ``variant`` (its name), ``plant``, ``seeks``, ``trajectory``,
        ``inverse``, ``settling``, ``fit`` and the variant's own sections
        (``VARIANT_SECTIONS``; see :func:`adaptive_inverse.config.params.seek_params`).
    loop_file : str or Path
        The closed-loop file the plant is built on (:func:`.plant.plant_from_config`).

    Returns
    -------
    plant : Plant
    settings : SeekSettings
    variant : Variant
    """
    from ..config.variants import VARIANT_SECTIONS
    from .plant import plant_from_config

    name = cfg["variant"]
    plant = plant_from_config(cfg["plant"], loop_file)
    settings = settings_from_params(cfg)
    return plant, settings, variant_from_config(name, **{k: cfg[k] for k in VARIANT_SECTIONS[name]})


def variant_from_config(
    name: str,
    rls: dict | None = None,
    prefilter: dict | None = None,
    covariance_reset: dict | None = None,
    acceptance: dict | None = None,
    online_d: dict | None = None,
) -> Variant:
    """The named variant configured by the config sections that concern it (pass ``None``
    for a section it does not use; see ``VARIANT_SECTIONS``).  ``adaptive_fixed_covariance``
    keeps its own RLS form whatever ``rls.form`` says.

    Parameters
    ----------
    name : str
        The variant (:func:`paper_variant`).
    rls : dict or None
        The ``rls`` section: ``p0``, ``forgetting``, ``regressor``,
        ``encoder_offset_tracks``, ``counts_per_track``, ``guard``, ``guard_pole_radius``,
        ``guard_zero_margin``, ``guard_cancellation``, ``leak``, ``leak_seeks``,
        ``leak_start`` and, optionally, ``form`` (the :class:`Variant` fields of the same
        names; ``form`` is ``rls_form``).
    prefilter : dict or None
        The ``prefilter`` section: ``order``, ``corner_hz`` (Hz) and, optionally,
        ``initial_state``.
    covariance_reset : dict or None
        The ``covariance_reset`` section: ``seek``.
    acceptance : dict or None
        The ``acceptance`` section: the fields of
        :class:`~adaptive_inverse.method.acceptance.AcceptanceRule`.
    online_d : dict or None
        The ``online_d`` section: ``d_values`` and ``from_seek``.

    Returns
    -------
    Variant
        :func:`paper_variant` of ``name`` with these settings as overrides (the defaults
        for the sections passed as None).
    """
    overrides = {}
    if rls is not None:
        overrides.update(
            p0=float(rls["p0"]),
            forgetting=float(rls["forgetting"]),
            regressor=rls["regressor"],
            encoder_offset_tracks=float(rls["encoder_offset_tracks"]),
            counts_per_track=float(rls["counts_per_track"]),
            guard=rls["guard"],
            guard_pole_radius=float(rls["guard_pole_radius"]),
            guard_zero_margin=float(rls["guard_zero_margin"]),
            guard_cancellation=float(rls["guard_cancellation"]),
            leak=float(rls["leak"]),
            leak_seeks=float(rls["leak_seeks"]),
            leak_start=int(rls["leak_start"]),
            rls_form=rls.get("form", _D["rls"]["form"]),
        )
        if name == "adaptive_fixed_covariance":
            overrides["rls_form"] = "fixed_covariance"
    if prefilter is not None:
        overrides.update(
            prefilter_order=int(prefilter["order"]),
            prefilter_corner_hz=float(prefilter["corner_hz"]),
            prefilter_initial_state=prefilter.get(
                "initial_state", _D["prefilter"]["initial_state"]
            ),
        )
    if covariance_reset is not None:
        overrides.update(covariance_reset_seek=int(covariance_reset["seek"]))
    if acceptance is not None:
        overrides.update(
            acceptance=AcceptanceRule(
                rule=str(acceptance["rule"]),
                prediction=bool(acceptance["prediction"]),
                projection=bool(acceptance["projection"]),
                window=int(acceptance["window"]),
                confidence=float(acceptance["confidence"]),
                probe_seeks=int(acceptance["probe_seeks"]),
                min_fixed_seeks=int(acceptance["min_fixed_seeks"]),
                band_margin=float(acceptance["band_margin"]),
            )
        )
    if online_d is not None:
        overrides.update(
            online_d=tuple(int(d) for d in online_d["d_values"]),
            online_d_from=int(online_d["from_seek"]),
        )
    return paper_variant(name, **overrides)
