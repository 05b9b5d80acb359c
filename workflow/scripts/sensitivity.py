"""Rule sensitivity: the study under each alternative setting of the config."""
import pandas as pd

from adaptive_inverse.fidelity import run_scenario
from adaptive_inverse.io import log_to, save_csv
from adaptive_inverse.seeks import settings_from_config, variant_from_config
from adaptive_inverse.variants import VARIANT_SECTIONS

cfg = snakemake.params.cfg  # noqa: F821
with log_to(snakemake.log[0]) as log:  # noqa: F821
    settings = settings_from_config(cfg["seeks"], cfg["trajectory"], cfg["inverse"], cfg["settling"],
                                    cfg["fit"])
    scenarios = [{"name": "calibrated (config)"}] + list(cfg["sensitivity"]["scenarios"])
    rows = []
    for sc in scenarios:
        plant = {**cfg["plant"], **sc.get("plant", {})}
        rls = {**cfg["rls"], **sc.get("rls", {})}
        sections = {"rls": rls, "prefilter": cfg["prefilter"], "covariance_reset": cfg["covariance_reset"]}
        variants = {v: variant_from_config(v, **{k: sections[k] for k in VARIANT_SECTIONS[v]})
                    for v in cfg["variants"]}
        per_seed = run_scenario(plant, snakemake.input.loop, cfg["identification"], cfg["fit"],  # noqa: F821
                                settings, variants, cfg["sensitivity"]["seeds"],
                                int(cfg["identification"]["seed"]), float(cfg["settling"]["window"]))
        mean = pd.DataFrame(per_seed).drop(columns="seed").mean()
        changes = "; ".join(f"{sec}.{k} = {v}" for sec in ("plant", "rls") for k, v in sc.get(sec, {}).items())
        rows.append({"scenario": sc["name"], "changes": changes or "-", **mean.to_dict()})
        log.info("%s: %s", sc["name"], mean.to_dict())
    save_csv(snakemake.output.table, pd.DataFrame(rows))  # noqa: F821
