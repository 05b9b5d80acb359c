"""The identification and fit steps as the rules run them (adaptive_inverse.pipeline.models):
the files hold what the API's own identify -> fit gives, and the steps do not depend on the
seeds identified before them in the same job (rule fidelity_models runs several)."""

import json

import numpy as np
import pandas as pd

from adaptive_inverse.config import params as step_params
from adaptive_inverse.io import load_npz
from adaptive_inverse.pipeline.models import fit_model, identify
from adaptive_inverse.pipeline.study import load_config
from adaptive_inverse.stw.fitting import fit_from_config
from adaptive_inverse.stw.identification import identify_from_config
from adaptive_inverse.stw.loop import PACKAGE_DATA
from adaptive_inverse.stw.plant import plant_from_config

SMALL = {"identification": {"n_tracks": 3, "period_samples": 1024, "n_periods": 3}}
LOOP = PACKAGE_DATA / "paper_model.json"


def _steps(cfg, plant, seed, where):
    frf, model, table = where / f"frf{seed}.npz", where / f"m{seed}.json", where / f"m{seed}.csv"
    identify(plant, step_params.identification_params(cfg), seed, frf)
    fit_model(frf, LOOP, cfg["fit"], cfg["plant"]["normalise_dc"], seed, model, table)
    return frf, model, table


def test_the_files_hold_the_api_s_identification_and_fit(tmp_path):
    cfg = load_config(SMALL)
    plant = plant_from_config(cfg["plant"], LOOP)
    frf_file, model_file, table_file = _steps(cfg, plant, 5, tmp_path)
    frf = identify_from_config(plant, step_params.identification_params(cfg), 5)
    got = load_npz(frf_file)
    assert np.array_equal(got["H"], frf.H) and np.array_equal(got["tracks"], frf.tracks)
    assert float(got["dt"]) == plant.sample_time
    fit = fit_from_config(
        frf.freqs_hz, frf.H, frf.variance, cfg["fit"], plant.sample_time, loop=plant.nominal
    )
    model = json.loads(model_file.read_text())
    assert np.array_equal(model["B"], fit.B) and np.array_equal(model["A"], fit.A)
    assert model["config"] == cfg["fit"] and model["iterations"] == fit.iterations
    assert len(pd.read_csv(table_file)) > 0


def test_a_seed_s_files_do_not_depend_on_the_seeds_before_it(tmp_path):
    cfg = load_config(SMALL)
    plant = plant_from_config(cfg["plant"], LOOP)
    (tmp_path / "alone").mkdir()
    (tmp_path / "after").mkdir()
    alone = _steps(cfg, plant, 7, tmp_path / "alone")
    _steps(cfg, plant, 3, tmp_path / "after")
    after = _steps(cfg, plant, 7, tmp_path / "after")
    for a, b in zip(alone, after, strict=True):
        assert a.read_bytes() == b.read_bytes()
