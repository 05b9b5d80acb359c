import numpy as np
import pytest

from adaptive_inverse.method.polynomials import tf_polys
from adaptive_inverse.studies.mechanism import (
    error_table,
    loop_ratio,
    noise_free_period,
    pivot_summary,
)
from adaptive_inverse.stw.model import paper_model
from adaptive_inverse.stw.plant import SEEK_AMPLITUDE, Plant, PlantParams
from adaptive_inverse.stw.seeks import SeekSettings, ideal_settling_time


def test_loop_ratio_is_one_without_friction_or_at_the_seek_amplitude():
    f = np.array([50.0, 400.0, 1000.0, 3000.0])
    assert np.allclose(loop_ratio(Plant(PlantParams(pivot_freq_hz=0.0)), 0.2, f), 1.0)
    # identified with the seeks' own motion: nothing to misidentify
    assert np.allclose(loop_ratio(Plant(), SEEK_AMPLITUDE / np.sqrt(2), f), 1.0)
    r = loop_ratio(Plant(), 0.2, f)
    assert abs(r[0]) > 1 > abs(r[2])  # softer pivot: more gain below its resonance, less above
    assert abs(r[3]) == pytest.approx(1.0, abs=2e-3)


def test_pivot_summary_and_error_table_agree_with_the_runs():
    rows = {q: (i, s) for q, i, s, _ in pivot_summary(Plant(), 0.2)}
    f_id, f_seek = rows["pivot resonance"]
    assert f_seek < f_id
    B, A = tf_polys(paper_model(normalise_dc=True))
    s = SeekSettings()
    run = noise_free_period(Plant(), (B, A), s, 56)
    assert run.y.shape[0] == 56
    again = noise_free_period(Plant(), (B, A), s, 56)
    np.testing.assert_array_equal(run.y, again.y)  # no noise at all
    ideal = ideal_settling_time(B, A, s)
    table = error_table(run, ideal)
    for row, y, ts in zip(table, run.y, run.settling, strict=True):
        assert row["settling_time"] == ts
        e = y[ideal + 1 :] - 1
        assert row["overshoot"] == e.max() and row["undershoot"] == e.min()
        assert row["overshoot_sample"] > ideal
