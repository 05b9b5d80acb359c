"""Rule identify: multisine injection at every track of the synthetic STW."""

from adaptive_inverse.io import log_to, save_npz
from adaptive_inverse.stw.identification import identify_from_config
from adaptive_inverse.stw.plant import plant_from_config

with log_to(snakemake.log[0]) as log:
    plant = plant_from_config(snakemake.params.plant, snakemake.input.loop)
    loop = plant.nominal
    log.info(
        "loop %s (%s): %d poles, %d zeros, T = %g s; DC gain %.6g as written%s",
        loop.name,
        snakemake.input.loop,
        loop.order,
        loop.n_zeros,
        loop.dt,
        loop.dc_gain_file,
        "" if loop.dc_scale == 1.0 else f", rescaled by {loop.dc_scale:.6g} to {loop.dc_gain:.6g}",
    )
    frf = identify_from_config(
        plant,
        snakemake.params.identification,
        int(snakemake.wildcards.iseed),
    )
    log.info(
        "identified %d tracks on %d lines (%.1f-%.1f Hz)",
        frf.tracks.size,
        frf.freqs_hz.size,
        frf.freqs_hz[0],
        frf.freqs_hz[-1],
    )
    save_npz(
        snakemake.output[0],
        tracks=frf.tracks,
        freqs_hz=frf.freqs_hz,
        H=frf.H,
        variance=frf.variance,
        dt=loop.dt,
    )
