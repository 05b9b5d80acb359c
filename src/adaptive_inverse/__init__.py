"""Adaptive inverse control for settling performance: a reproduction.

Rigney, Pao & Lawrence, "Adaptive Inverse Control for Settling Performance
Improvements", ACC 2009, on a synthetic servo track writer built on any
closed loop (by default the paper's eq. 10).  Units: tracks (1 track =
1 urad) and samples of the loop's sample time (the paper's: 68 us).

Layers
------
Each subpackage imports only itself, the ones listed above it and the two base modules
(a test walks the import graph):

errors    every exception of the package, under ``StudyError``
io        atomic writes, CSV/NPZ/JSON files and their damage checks
config    the configuration: schema defaults, variants, per-step params (no numpy)
method    the paper's algorithms: trajectory, inversion, RLS, prefilters, guards, settling
stw       the simulated servo track writer: loops, plant, identification, fitting, seeks
studies   what the runs become: tables, fidelity, sweeps, population, mechanism, DSP
plots     the figures
pipeline  validation, scope, the study API, loop suite, claims, report, paper, CLI

The names below are imported lazily (PEP 562), so that importing one
submodule (as each pipeline step does) loads only what it uses -- the
workflow declares exactly those source files as a step's inputs.
``__version__`` too (:func:`adaptive_inverse.config.version.package_version`: pyproject.toml's
``version`` in a checkout, the installed metadata otherwise, computed once).
"""

from importlib import import_module

_EXPORTS = {
    "method.inversion": [
        "Inverse",
        "InversionError",
        "split_zeros",
        "taylor_coefficients",
        "taylor_inverse",
    ],
    "method.polynomials": [
        "bandwidth_hz",
        "dc_gain",
        "freqresp",
        "polys_to_theta",
        "tf_polys",
        "theta_to_polys",
    ],
    "stw.model": ["paper_model"],
    "stw.loop": ["ClosedLoop", "LoopFileError", "load_closed_loop", "write_closed_loop"],
    "config.defaults": ["DEFAULTS", "defaults", "with_defaults"],
    "method.estimators": ["FastRLS", "FixedModel", "ReferenceRLS"],
    "method.guards": ["structural_problem"],
    "stw.plant": ["Plant", "PlantParams", "encoder_gain", "plant_from_config"],
    "method.rls": [
        "covariance",
        "regressors",
        "rls_reference",
        "rls_seek_update",
        "rls_step",
        "sqrt_information",
        "unity_gain_theta",
    ],
    "stw.seeks": [
        "SeekRun",
        "SeekSettings",
        "Variant",
        "ideal_response",
        "paper_variant",
        "run_seeks",
    ],
    "stw.run_config": ["settings_from_config", "variant_from_config"],
    "stw.run_files": ["load_run", "save_run", "seek_table"],
    "config.variants": ["VARIANTS", "VARIANT_SECTIONS"],
    "method.settling": [
        "Settling",
        "periodic_amplitude",
        "periodicity_peak_ratio",
        "settling_time",
    ],
    "method.trajectory": ["desired_trajectory"],
    "stw.identification": ["multisine", "estimate_frf", "identify_tracks", "magnitude_vs_track"],
    "stw.fitting": ["FitError", "FitResult", "fit_frf", "fit_report"],
    "config.version": ["describe", "package_version", "version_info"],
}
_WHERE = {name: mod for mod, names in _EXPORTS.items() for name in names}
__all__ = sorted(_WHERE)


def __getattr__(name):
    if name == "__version__":
        return import_module(".config.version", __name__).package_version()
    if name in _WHERE:
        return getattr(import_module(f".{_WHERE[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
