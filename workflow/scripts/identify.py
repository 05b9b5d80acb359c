"""Rule identify: multisine injection at every track of the synthetic STW."""
import numpy as np

from adaptive_inverse.identification import identify_tracks, multisine
from adaptive_inverse.io import log_to, save_npz
from adaptive_inverse.plant import Plant, PlantParams

cfg = snakemake.params.identification  # noqa: F821
with log_to(snakemake.log[0]) as log:  # noqa: F821
    plant = Plant(PlantParams(**snakemake.params.plant))  # noqa: F821
    excitation = multisine(int(cfg["period_samples"]), (cfg["band_low_hz"], cfg["band_high_hz"]),
                           dt=plant.params.sample_time, rms=float(cfg["rms"]), phases=cfg["phases"],
                           rng=np.random.default_rng(int(snakemake.wildcards.iseed)))  # noqa: F821
    tracks = int(cfg["first_track"]) + np.arange(int(cfg["n_tracks"]))
    seed = int(snakemake.wildcards.iseed)  # noqa: F821
    frf = identify_tracks(plant, tracks, seed=seed, excitation=excitation,
                          n_periods=int(cfg["n_periods"]), n_transient=int(cfg["n_transient"]))
    log.info("identified %d tracks on %d lines (%.1f-%.1f Hz)", tracks.size, frf.freqs_hz.size,
             frf.freqs_hz[0], frf.freqs_hz[-1])
    save_npz(snakemake.output[0], tracks=frf.tracks, freqs_hz=frf.freqs_hz, H=frf.H,  # noqa: F821
             variance=frf.variance)
