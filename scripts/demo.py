"""Settling-time summary of the four seek variants on the default synthetic STW.

    python scripts/demo.py [--seeks 1000] [--seed 0]
"""
import argparse

import numpy as np

from adaptive_inverse.model import paper_model
from adaptive_inverse.plant import Plant
from adaptive_inverse.seeks import VARIANTS, SeekSettings, paper_variant, run_seeks

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--seeks", type=int, default=1000)
ap.add_argument("--seed", type=int, default=0)
args = ap.parse_args()
plant = Plant()
print(f"{'variant':20s} {'mean':>6s} {'std':>6s} {'median':>6s} {'max':>4s} {'>40':>5s} {'censored':>8s}")
for name in VARIANTS:
    run = run_seeks(plant, paper_variant(name), SeekSettings(n_seeks=args.seeks), seed=args.seed,
                    model=paper_model(normalise_dc=True))
    ts = run.settling
    print(f"{name:20s} {ts.mean():6.2f} {ts.std():6.2f} {np.median(ts):6.1f} {ts.max():4d} "
          f"{np.mean(ts > 40):5.2f} {run.censored.sum():8d}")
