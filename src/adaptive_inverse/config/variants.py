"""The four seek variants of the paper, this study's, and the config sections each depends on.

Kept free of heavy imports: the workflow reads it while building the DAG.
"""

__all__ = ["PAPER_VARIANTS", "VARIANTS", "VARIANT_LABELS", "VARIANT_SECTIONS"]

#: The paper's runs: fixed inverse (III-B), baseline RLS (V-A), with low-pass
#: prefilters (V-B), and with covariance resetting as well (V-C); and this study's
#: ``adaptive_safe`` (V-C's with supervised acceptance,
# :mod:`~adaptive_inverse.method.acceptance`); and the paper's two
#: named extensions (Section VI and [14]): ``adaptive_fixed_covariance`` (V-C's with ``P`` held
#: at ``P(reset seek, k_f)``: eq. (14)-(15) only) and ``adaptive_online_d`` (V-C's with the
#: trajectory's ``d`` chosen after every seek from the estimate,
# :mod:`~adaptive_inverse.method.online_d`).
VARIANTS = (
    "nonadaptive",
    "adaptive_baseline",
    "adaptive_lpf",
    "adaptive_lpf_reset",
    "adaptive_safe",
    "adaptive_fixed_covariance",
    "adaptive_online_d",
)
#: The paper's four.
PAPER_VARIANTS = VARIANTS[:4]

#: How figures and tables name each variant (words, not identifiers).
VARIANT_LABELS = {
    "nonadaptive": "fixed inverse of the fitted model",
    "adaptive_baseline": "baseline adaptive inverse (RLS)",
    "adaptive_lpf": "adaptive inverse with low-pass prefilters",
    "adaptive_lpf_reset": "adaptive inverse with prefilters and covariance resetting",
    "adaptive_safe": "adaptive inverse with supervised acceptance (this study's)",
    "adaptive_fixed_covariance": "adaptive inverse with prefilters and a fixed covariance",
    "adaptive_online_d": "adaptive inverse with prefilters, covariance resetting and on-line d",
}

#: Config sections each variant depends on, beyond plant/seeks/trajectory/inverse/settling.
VARIANT_SECTIONS = {
    "nonadaptive": (),
    "adaptive_baseline": ("rls",),
    "adaptive_lpf": ("rls", "prefilter"),
    "adaptive_lpf_reset": ("rls", "prefilter", "covariance_reset"),
    "adaptive_safe": ("rls", "prefilter", "covariance_reset", "acceptance"),
    "adaptive_fixed_covariance": ("rls", "prefilter", "covariance_reset"),
    "adaptive_online_d": ("rls", "prefilter", "covariance_reset", "online_d"),
}
