"""Closed loops from a file: the layouts, every check, and the study's use of them."""

import json
from pathlib import Path

import numpy as np
import pytest

from adaptive_inverse.config.defaults import DEFAULTS
from adaptive_inverse.method.polynomials import tf_polys
from adaptive_inverse.stw.hdd_loop import hdd_closed_loop
from adaptive_inverse.stw.loop import LoopFileError, load_closed_loop, write_closed_loop
from adaptive_inverse.stw.model import DEFAULT_MODEL_FILE, paper_model
from adaptive_inverse.stw.plant import Plant, PlantParams, plant_from_config


def _write(tmp_path, data, name="loop.json"):
    path = tmp_path / name
    path.write_text(data if isinstance(data, str) else json.dumps(data))
    return path


def test_paper_file_gives_eq10_with_its_stated_unity_dc_gain():
    loop = load_closed_loop(DEFAULT_MODEL_FILE)
    B, A = tf_polys(paper_model(normalise_dc=True))
    # bit for bit the truth the study always used
    assert loop.num.tobytes() == B.tobytes() and loop.den.tobytes() == A.tobytes()
    assert loop.dt == paper_model().dt and loop.name == "eq. (10)"
    assert loop.dc_gain_file == pytest.approx(0.98379, abs=1e-5)  # as printed
    assert loop.dc_gain == pytest.approx(1.0, abs=1e-12)
    as_printed = load_closed_loop(DEFAULT_MODEL_FILE, honour_stated=False)
    assert as_printed.dc_scale == 1.0 and as_printed.dc_gain == pytest.approx(0.98379, abs=1e-5)


def test_num_den_layout_round_trip(tmp_path):
    num, den = hdd_closed_loop(37.9e-6)
    path = tmp_path / "hdd.json"
    write_closed_loop(path, num, den, 37.9e-6, name="HDD example")
    loop = load_closed_loop(path)
    np.testing.assert_array_equal(loop.num, num)
    np.testing.assert_array_equal(loop.den, den)
    assert (loop.order, loop.n_zeros, loop.relative_degree) == (9, 8, 1)
    assert loop.nyquist_hz == pytest.approx(0.5 / 37.9e-6)
    assert loop.dc_scale == 1.0 and abs(loop.dc_gain - 1) < 1e-9  # integral action: unity


def test_a_dc_gain_other_than_one_is_kept_unless_normalising_is_asked(tmp_path):
    path = _write(tmp_path, {"num": [0.45], "den": [1.0, -0.5], "dt": 1e-4})  # H(1) = 0.9
    kept = load_closed_loop(path)
    assert kept.dc_gain == pytest.approx(0.9) and kept.dc_scale == 1.0
    scaled = load_closed_loop(path, normalise_dc=True)
    assert scaled.dc_gain == pytest.approx(1.0) and scaled.dc_scale == pytest.approx(1 / 0.9)


@pytest.mark.parametrize(
    "data,problem",
    [
        ('{"num": [1.0], "den": [1.0, -0.5], ', "not valid JSON (line 1"),
        ([1, 2, 3], "must hold a JSON object"),
        ({"num": [1.0], "den": [1.0, -0.5]}, "missing keys (found: den, num)"),
        ({"num": [0.5], "den": [1.0, -1.5], "dt": 1e-4}, "not stable: 1 pole(s)"),
        (
            {"num": [1.0, 0.5, 0.1], "den": [1.0, -0.5], "dt": 1e-4},
            "not strictly proper: 2 zeros and 1 poles",
        ),
        ({"num": [1.0, 0.5], "den": [1.0, -0.5], "dt": 1e-4}, "not strictly proper"),
        ({"num": [float("nan")], "den": [1.0, -0.5], "dt": 1e-4}, "non-finite coefficient"),
        ({"num": ["1"], "den": [1.0, -0.5], "dt": 1e-4}, "not a real number"),
        ({"num": [1.0], "den": [1.0, -0.5], "dt": 0}, "'dt' must be a sample time in seconds > 0"),
        ({"num": [0.0], "den": [1.0, -0.5], "dt": 1e-4}, "'num' is identically zero"),
        ({"num": [], "den": [1.0, -0.5], "dt": 1e-4}, "'num' must be a non-empty list"),
        ({"num": [-0.5], "den": [1.0, -0.5], "dt": 1e-4}, "DC gain H(1) = -1 is negative"),
        (
            {"num": [0.0005], "den": [1.0, -0.5], "dt": 1e-4, "stated": {"dc_gain": 1}},
            "a rescale by 1000 is not the round-off",
        ),
        (
            {"num": [0.5], "den": [1.0, -0.5], "dt": 1e-4, "gain": 2.0},
            "gives keys of both layouts (num/den and factored)",
        ),
        ({"num": [0.5], "den": [1.0, -0.5], "dt": 1e-4, "name": "x" * 121}, "at most 120"),
    ],
)
def test_bad_files_are_refused_with_the_file_and_the_problem(tmp_path, data, problem):
    path = _write(tmp_path, data, "bad.json")
    with pytest.raises(LoopFileError) as err:
        load_closed_loop(path)
    msg = str(err.value)
    assert str(path) in msg and problem in msg, msg


def test_files_that_are_not_loop_files_are_refused_before_they_are_read(tmp_path):
    """A FIFO (the read would block), a device (it never ends), a huge file, UTF-16 text and
    a loop of too high an order: each refused with the file named."""
    import os

    fifo = tmp_path / "fifo.json"
    os.mkfifo(fifo)
    cases = [(fifo, "not a regular file"), (Path("/dev/zero"), "not a regular file")]
    big = tmp_path / "big.json"
    big.write_text(" " * 1_000_001)
    cases.append((big, "at most 1000000"))
    utf16 = tmp_path / "utf16.json"
    utf16.write_text('{"num": [0.5], "den": [1.0, -0.5], "dt": 1e-4}', encoding="utf-16")
    cases.append((utf16, "not UTF-8 text"))
    high = _write(tmp_path, {"num": [0.5], "den": [1.0] + [0.0] * 41, "dt": 1e-4}, "high.json")
    cases.append((high, "41 poles; this study handles closed loops of at most 40"))
    for path, problem in cases:
        with pytest.raises(LoopFileError) as err:
            load_closed_loop(path)
        assert str(path) in str(err.value) and problem in str(err.value), err.value


def test_repeated_poles_are_judged_from_the_factors_and_refused_only_as_clustered(tmp_path):
    """Stability from each factor's poles (a repeated pole is not lost); a loop whose
    expanded polynomial no longer holds its poles is refused as clustered, not as unstable."""

    def factored(poles):
        den = [[1.0, -p] for p in poles]
        dc = np.prod([1 - p for p in poles])
        return {
            "gain": dc,
            "numerator_factors": [[1.0]],
            "denominator_factors": den,
            "sample_time_s": 1e-4,
        }

    ok = load_closed_loop(_write(tmp_path, factored([0.9] * 3), "three.json"))
    assert ok.order == 3 and ok.dc_gain == pytest.approx(1.0)
    with pytest.raises(LoopFileError) as err:
        load_closed_loop(_write(tmp_path, factored([0.9] * 40), "forty.json"))
    msg = str(err.value)
    assert "factors' poles are stable (largest |p| = 0.9)" in msg and "clustered" in msg, msg
    assert "not stable" not in msg
    with pytest.raises(LoopFileError, match="not stable: 1 pole"):
        load_closed_loop(_write(tmp_path, factored([0.5, 1.01]), "out.json"))


def test_missing_file_is_named(tmp_path):
    with pytest.raises(LoopFileError, match="no such file"):
        load_closed_loop(tmp_path / "absent.json")


def test_plant_on_a_loaded_loop_keeps_its_sample_time_and_unity_dc(tmp_path):
    dt = 37.9e-6
    num, den = hdd_closed_loop(dt)
    path = tmp_path / "hdd.json"
    write_closed_loop(path, num, den, dt)
    plant = plant_from_config({**DEFAULTS["plant"], "model_file": str(path)}, path)
    assert plant.sample_time == dt
    for track in (0, 14, 42):  # encoder ripple on top keeps unity DC gain
        H = plant.closed_loop(track)
        assert float(np.real(H.dcgain())) == pytest.approx(1.0, abs=1e-8)
        assert np.all(np.abs(H.poles()) < 1)
    # the structural mode is discretised at the loop's own sample time
    with pytest.raises(ValueError, match="Nyquist"):
        Plant(PlantParams(mode_freq_hz=14000.0), nominal=load_closed_loop(path))
