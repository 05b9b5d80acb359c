"""Adaptive inverse control for settling performance: a reproduction.

Rigney, Pao & Lawrence, "Adaptive Inverse Control for Settling Performance
Improvements", ACC 2009, on a synthetic servo track writer.  Units: tracks
(1 track = 1 urad) and samples (T = 68 us).
"""
from .inversion import Inverse, InversionError, split_zeros, taylor_coefficients, taylor_inverse
from .model import (SAMPLE_TIME, bandwidth_hz, dc_gain, freqresp, paper_model, polys_to_theta,
                    tf_polys, theta_to_polys)
from .plant import Plant, PlantParams, encoder_gain
from .rls import (covariance, regressors, rls_reference, rls_seek_update, rls_step,
                  sqrt_information, unity_gain_theta)
from .seeks import VARIANTS, SeekRun, SeekSettings, Variant, ideal_response, paper_variant, run_seeks
from .settling import Settling, periodic_amplitude, periodicity_peak_ratio, settling_time
from .trajectory import desired_trajectory

__version__ = "0.1.0"
