"""Rule sensitivity_fits: identification and fit of every sensitivity scenario's plant."""

from adaptive_inverse.pipeline.warm import delegate

delegate()  # in the warm worker, if the run started one: imports paid once per run

from adaptive_inverse.io import log_to, save_json
from adaptive_inverse.studies.fidelity import scenario_fit
from adaptive_inverse.stw.plant import plant_from_config

cfg = snakemake.params.cfg
with log_to(snakemake.log[0]) as log:
    fits = []
    for k, (plant, identification) in enumerate(
        zip(cfg["plants"], cfg["identifications"], strict=True)
    ):
        truth = plant_from_config(plant, snakemake.input.loop)
        B, A, distance = scenario_fit(
            truth,
            identification,
            cfg["fit"],
            int(identification["seed"]),
            where=f"sensitivity scenario {k} ({cfg['names'][k]})",
        )
        fits.append({"B": B, "A": A, "nmp_zero_distance": distance})
        log.info("scenario %d: NMP-zero distance %.4g", k, distance)
    save_json(snakemake.output[0], fits)
