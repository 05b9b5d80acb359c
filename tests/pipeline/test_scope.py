"""The study on another loop (adaptive_inverse.pipeline.scope): what adapts, what steps aside, and
why; fit failures that say what to change."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from adaptive_inverse.config.defaults import with_defaults
from adaptive_inverse.method.polynomials import freqresp
from adaptive_inverse.pipeline.scope import (
    CALIBRATED_PLANT_KEYS,
    StudyScope,
    is_paper_loop,
    resolve,
)
from adaptive_inverse.pipeline.validation import config_problems
from adaptive_inverse.studies.population import PopulationSpread, spread_problems
from adaptive_inverse.stw.fitting import FitError, fit_frf, fit_from_config
from adaptive_inverse.stw.hdd_loop import hdd_closed_loop
from adaptive_inverse.stw.loop import PACKAGE_DATA, ClosedLoop, load_closed_loop

PAPER = load_closed_loop(PACKAGE_DATA / "paper_model.json")
CONFIG = yaml.safe_load((Path(__file__).parents[2] / "config" / "config.yaml").read_text())


def _hdd():
    num, den = hdd_closed_loop()
    return ClosedLoop(num=num, den=den, dt=37.9e-6, name="HDD-like loop")


def test_paper_loop_is_recognised_and_nothing_changes_on_it():
    cfg = with_defaults(CONFIG)
    resolved, scope = resolve(cfg, PAPER)
    assert is_paper_loop(PAPER) and scope.paper_loop and scope.calibration == "paper"
    assert scope.notes == ()
    # only the calibration key is resolved: every value the study reads is the config's
    expected = {**cfg, "plant": {**cfg["plant"], "calibration": "paper"}}
    assert resolved == expected
    assert cfg["plant"]["calibration"] == "auto"  # the input is not modified


def test_another_loop_gets_the_generic_stw_and_says_why():
    loop = _hdd()
    cfg = with_defaults({**CONFIG, "fit": {**CONFIG["fit"], "n_poles": 9, "n_zeros": 8}})
    resolved, scope = resolve(cfg, loop)
    assert not is_paper_loop(loop) and scope.calibration == "generic"
    plant = resolved["plant"]
    assert plant["pivot_freq_hz"] == 0 and plant["mode_freq_hz"] == 0
    # the STW effects every drive has stay as configured
    for key in ("encoder_gain_variation", "sensor_noise", "quantisation", "disturbance_rms"):
        assert plant[key] == cfg["plant"][key]
    # no scenario left that changes a calibrated add-on; the others stay
    left = resolved["sensitivity"]["scenarios"]
    assert all(not set(sc.get("plant", {})) & set(CALIBRATED_PLANT_KEYS) for sc in left)
    assert any("identification" in sc for sc in left)
    for study in ("fidelity", "mechanism", "pivot friction", "structural mode"):
        assert scope.stepped_aside(study), study
    assert "eq. (10)" in scope.stepped_aside("fidelity")
    assert "plant.calibration: paper" in scope.stepped_aside("pivot friction")
    # the README's HDD example used to be refused: its damping spread is adapted instead
    spread = PopulationSpread.from_config(resolved["population"])
    assert spread.dominant_damping < cfg["population"]["spread"]["dominant_damping"]
    assert spread_problems(loop, plant, spread) == []
    assert any(n["study"] == "population" for n in scope.notes)
    assert config_problems(resolved, loop) == []
    # round trip through the file the paper reads
    assert StudyScope.from_json(scope.to_json()) == scope


def test_calibration_key_overrides_the_choice():
    loop = _hdd()
    on = with_defaults({"plant": {"calibration": "paper"}})
    resolved, scope = resolve(on, loop)
    assert scope.calibration == "paper" and resolved["plant"]["pivot_freq_hz"] > 0
    assert scope.stepped_aside("fidelity") is not None  # still not the paper's loop
    off = with_defaults({"plant": {"calibration": "generic"}})
    resolved, scope = resolve(off, PAPER)
    assert scope.paper_loop and resolved["plant"]["pivot_freq_hz"] == 0
    assert scope.stepped_aside("fidelity") is None


def test_loop_without_complex_pair_spreads_no_dominant_dynamics():
    dt = 50e-6
    loop = ClosedLoop(num=np.array([0.25]), den=np.array([1.0, -1.0, 0.25]), dt=dt, name="real")
    # a double real pole at 0.5
    resolved, scope = resolve(with_defaults({}), loop)
    spread = resolved["population"]["spread"]
    assert spread["dominant_freq"] == 0 and spread["dominant_damping"] == 0
    assert any("no complex pole pair" in n["why"] for n in scope.notes)


def _frf(loop, n_lines=200):
    f = np.linspace(50.0, 0.45 / loop.dt, n_lines)
    return f, freqresp(loop.num, loop.den, f, loop.dt)


def test_failed_fit_names_the_keys_the_place_and_the_loop_orders():
    loop = _hdd()
    f, H = _frf(loop)
    fit = with_defaults({"fit": {"max_iterations": 1, "weighting": "uniform"}})["fit"]
    with pytest.raises(FitError) as err:
        fit_from_config(
            f, np.vstack([H, H]), np.ones((2, f.size)), fit, loop.dt, loop=loop, where="seed 7"
        )
    text = str(err.value)
    for needle in (
        "seed 7",
        "fit.n_poles = 7",
        "fit.max_iterations = 1",
        "fit.tolerance",
        "9 poles and 8 zeros",
        "try fit.n_poles: 9 and fit.n_zeros: 8",
    ):
        assert needle in text, needle


def test_default_fit_settings_fit_a_slow_loop_exactly():
    """A 6/4 loop with two NMP zeros, fitted noise-free with the schema's settings (the old
    30 iterations stopped at a relative change of 0.7 % on such a loop)."""
    dt = 40e-6

    def pair(fn, zeta):
        w = 2 * np.pi * fn
        p = np.exp(dt * w * (-zeta + 1j * np.sqrt(1 - zeta**2)))
        return [p, np.conj(p)]

    den = np.real(np.poly(pair(1000, 0.6) + pair(3000, 0.3) + pair(6000, 0.5)))
    num = np.real(np.poly([-1.3 + 0.4j, -1.3 - 0.4j, 0.5, 0.8]))
    num *= np.polyval(den, 1) / np.polyval(num, 1)
    loop = ClosedLoop(num=num, den=den, dt=dt)
    f, H = _frf(loop)
    fit = with_defaults({"fit": {"n_poles": 6, "n_zeros": 4}})["fit"]
    result = fit_frf(f, H, dt=dt, n=6, m=4, max_iter=fit["max_iterations"], tol=fit["tolerance"])
    assert np.allclose(
        np.sort_complex(np.roots(result.B)), np.sort_complex(np.roots(num)), atol=1e-6
    )
