"""Defining property of :mod:`adaptive_inverse.method.blas_kernels`: numpy's own matrix
products and the held inverse's responses, made from compiled code, bit for bit numpy's."""

import os
import subprocess
import sys

import numpy as np
import pytest

from adaptive_inverse.method import blas_kernels
from adaptive_inverse.method.filtering import (
    command_steps,
    impulse_responses,
    step_contributions,
    step_responses,
)


def test_the_compiled_path_is_available_in_the_locked_environment():
    """The lock installs numba and numpy's OpenBLAS wheel: the compiled products must be in
    use (a silent fallback to numpy would keep the bits but lose the speed the docs claim)."""
    assert blas_kernels.available()


def _values(rng, shape):
    """Standard normal values with a sprinkling of the awkward ones: signed zeros, huge,
    tiny and subnormal magnitudes."""
    x = rng.standard_normal(shape)
    special = np.array([0.0, -0.0, 1e300, -1e-300, 5e-324, 1e-8, 3.0])
    mask = rng.random(shape) < 0.1
    x[mask] = rng.choice(special, size=int(mask.sum()))
    return x


def test_matmul_is_numpys_for_every_shape_branch():
    """Every (m, n, p) with dimensions 0..9 (numpy's dot, plain-loop, gemv and gemm cases),
    three draws each: :func:`blas_kernels.matmul` equals ``numpy.matmul`` bit for bit."""
    rng = np.random.default_rng(0)
    for m in range(10):
        for n in range(10):
            for p in range(10):
                for _ in range(3):
                    a, b = _values(rng, (m, n)), _values(rng, (n, p))
                    out = np.full((m, p), np.nan)
                    blas_kernels.matmul(a, b, out)
                    with np.errstate(over="ignore", invalid="ignore"):
                        want = a @ b
                    assert np.array_equal(out, want, equal_nan=True), (m, n, p)
                    assert np.array_equal(np.signbit(out), np.signbit(want)), (m, n, p)


def test_matmul_is_numpys_on_the_inverses_shapes():
    """The shapes the held inverse's doubling makes (K - 1 up to 1000 rows of a state of 1-16),
    with values spanning many orders of magnitude."""
    rng = np.random.default_rng(1)
    for _ in range(400):
        q = int(rng.integers(1, 17))
        m = int(rng.integers(1, 1000))
        a = rng.standard_normal((m, q)) * 10.0 ** rng.uniform(-8, 8, (m, 1))
        b = rng.standard_normal((q, q))
        out = np.empty((m, q))
        blas_kernels.matmul(a, b, out)
        assert np.array_equal(out, a @ b)
        c = rng.standard_normal((q, 1))
        out = np.empty((m, 1))
        blas_kernels.matmul(a, c, out)
        assert np.array_equal(out, a @ c)


def _filters(rng, D, L):
    num = rng.standard_normal((D, L))
    den = rng.standard_normal((D, L)) * rng.uniform(0.05, 0.6)
    den[:, 0] = 1.0
    return num, den


def test_the_compiled_impulse_responses_are_numpys_bit_for_bit():
    """Random stacks of 1-5 filters of 1-11 coefficients over 1-450 samples (every branch:
    no state, one sample, a state of one, the doubling's single-row and block steps), stable
    and unstable denominators (whose responses overflow to inf and nan)."""
    rng = np.random.default_rng(2)
    for _ in range(1500):
        D, L, K = int(rng.integers(1, 6)), int(rng.integers(1, 12)), int(rng.integers(1, 451))
        num, den = _filters(rng, D, L)
        want = impulse_responses(num, den, K, compiled=False)
        got = impulse_responses(num, den, K, compiled=True)
        assert np.array_equal(got, want, equal_nan=True), (D, L, K)


def test_the_compiled_step_responses_are_numpys_bit_for_bit():
    """Every trajectory of eq. (1) with d = 1..8 and arbitrary increments, on random responses."""
    rng = np.random.default_rng(3)
    for _ in range(500):
        D, K = int(rng.integers(1, 6)), int(rng.integers(1, 451))
        h = _values(rng, (D, K))
        steps = command_steps(int(rng.integers(1, 9)), K)
        if rng.random() < 0.5:  # arbitrary increments at arbitrary lags
            lags = np.sort(rng.choice(K, size=min(K, 5), replace=False))
            steps = [
                (int(k), float(v))
                for k, v in zip(lags, rng.standard_normal(lags.size), strict=True)
            ]
        want = step_responses(h, steps, compiled=False)
        got = step_responses(h, steps, compiled=True)
        assert np.array_equal(got, want, equal_nan=True)


def test_a_stack_row_is_that_drive_alone():
    """A drive's held response does not depend on the drives stacked with it (the batched
    loop's bit-identity with the single drive rests on it)."""
    rng = np.random.default_rng(4)
    num, den = _filters(rng, 7, 8)
    steps = command_steps(3, 400)
    stacked = impulse_responses(num, den, 400, compiled=True)
    for d in range(7):
        alone = impulse_responses(num[d : d + 1], den[d : d + 1], 400, compiled=True)
        assert np.array_equal(stacked[d], alone[0])
    assert np.array_equal(
        step_contributions(num, den, steps, 400),
        step_responses(impulse_responses(num, den, 400, compiled=False), steps, compiled=False),
    )


def test_without_the_compiled_path_numpy_runs(monkeypatch):
    """Where numpy's BLAS cannot be reached (another numpy build), the callers get numpy's
    result from numpy."""
    rng = np.random.default_rng(5)
    num, den = _filters(rng, 2, 8)
    want = impulse_responses(num, den, 100, compiled=False)
    monkeypatch.setattr(blas_kernels, "available", lambda: False)
    assert blas_kernels.impulse_responses(num, den, 100) is None
    assert np.array_equal(impulse_responses(num, den, 100, compiled=True), want)


@pytest.mark.parametrize(
    ("value", "numba_loaded", "want"),
    [
        (None, True, True),
        (None, False, False),
        ("auto", False, False),
        ("always", False, True),
        (" Always ", False, True),
        ("never", True, False),
        ("", True, True),
    ],
)
def test_where_the_compiled_kernels_run(monkeypatch, value, numba_loaded, want):
    """ADAPTIVE_INVERSE_COMPILED: auto runs them where numba already runs; always, never."""
    from adaptive_inverse.method import compiled

    if value is None:
        monkeypatch.delenv(compiled.ENV, raising=False)
    else:
        monkeypatch.setenv(compiled.ENV, value)
    if not numba_loaded:
        monkeypatch.delitem(sys.modules, "numba")
    assert compiled.wanted() is want
    assert compiled.wanted(True) is True and compiled.wanted(False) is False


def test_a_bad_setting_is_refused_before_any_job(monkeypatch):
    """A value other than auto / always / never: the DAG build names the variable."""
    from adaptive_inverse.errors import ConfigError
    from adaptive_inverse.method import compiled
    from adaptive_inverse.pipeline.validation import check_environment

    monkeypatch.setenv(compiled.ENV, "yes")
    with pytest.raises(ConfigError, match="ADAPTIVE_INVERSE_COMPILED='yes': allowed values are"):
        check_environment()
    with pytest.raises(ValueError, match="auto, always, never"):
        compiled.wanted()
    monkeypatch.setenv(compiled.ENV, "never")
    check_environment()


@pytest.mark.parametrize("found", [[], ["/nonexistent/libscipy_openblas64_.so"]])
def test_no_library_no_registration(monkeypatch, found):
    """No numpy OpenBLAS library (or one that does not load): nothing is registered."""
    monkeypatch.setattr(blas_kernels, "_library_candidates", lambda: found)
    blas_kernels._register.cache_clear()
    try:
        assert blas_kernels._register() is False
    finally:
        monkeypatch.undo()
        blas_kernels._register.cache_clear()
        assert blas_kernels._register() is True


def _same_inverse(a, b):
    for field in ("num", "den", "Bn", "alpha"):
        x, y = getattr(a, field), getattr(b, field)
        assert x.shape == y.shape and np.array_equal(x, y), field
        assert np.array_equal(np.signbit(x), np.signbit(y)), field
    assert (a.delay, a.n_nmp, a.taylor_order, a.method) == (
        b.delay,
        b.n_nmp,
        b.taylor_order,
        b.method,
    )
    assert a.dc_gain == b.dc_gain or (np.isnan(a.dc_gain) and np.isnan(b.dc_gain))


def _outcome(B, A, order, **kw):
    from adaptive_inverse.errors import InversionError
    from adaptive_inverse.method.inversion import taylor_inverse

    out = []
    for compiled in (False, True):
        try:
            out.append(taylor_inverse(B, A, order, compiled=compiled, **kw))
        except InversionError as exc:
            out.append(str(exc))
    return out


def _models(rng):
    """Random (B, A): zeros anywhere (inside, outside, on and near the unit circle, at the
    origin, at z = 1, complex pairs), leading and trailing exact zeros, non-monic A."""
    n = int(rng.integers(0, 11))
    m = int(rng.integers(0, n + 2))  # sometimes deg B > deg A (improper)
    kind = rng.integers(0, 4)
    if kind == 0:  # plain random coefficients
        B = rng.standard_normal(m + 1)
    else:  # from zeros
        zs = []
        while len(zs) < m:
            r = rng.choice([rng.uniform(0, 0.99), rng.uniform(1.01, 3), 1.0, 1 - 1e-10, 0.0])
            if rng.random() < 0.5 and len(zs) + 2 <= m:
                ang = rng.uniform(0, np.pi)
                zs += [r * np.exp(1j * ang), r * np.exp(-1j * ang)]
            else:
                zs.append(r * rng.choice([-1.0, 1.0]))
        B = np.real(np.poly(zs)) * rng.uniform(0.01, 10) if zs else np.array([rng.uniform(0.1, 2)])
    A = np.concatenate(([1.0], rng.standard_normal(n) * 0.3))
    if rng.random() < 0.2:
        A = A * rng.uniform(0.1, 5)
    if rng.random() < 0.15:
        B = np.concatenate((np.zeros(int(rng.integers(1, 3))), B))
    if rng.random() < 0.15:
        B = np.concatenate((B[: max(1, B.size - 1)], [0.0]))
    if rng.random() < 0.03:
        B = np.zeros(B.size)
    if rng.random() < 0.03:
        B = B.copy()
        B[0] = np.nan
    return B, A


def test_the_compiled_taylor_inverse_is_numpys_bit_for_bit():
    """Defining property: for 4000 random models and Taylor orders 0-4, the compiled
    inverse equals :func:`~adaptive_inverse.method.inversion.taylor_inverse`'s numpy path
    field for field, bit for bit, or raises the same error."""
    rng = np.random.default_rng(6)
    seen = set()
    for _ in range(4000):
        B, A = _models(rng)
        order = int(rng.integers(0, 5))
        want, got = _outcome(B, A, order)
        if isinstance(want, str):
            assert got == want
            seen.add(want.split(":")[0][:20])
        else:
            _same_inverse(got, want)
            seen.add(("nmp", want.n_nmp > 0))
    assert ("nmp", True) in seen and ("nmp", False) in seen and len(seen) >= 5, seen


def test_the_compiled_taylor_inverse_on_the_study_models():
    """The paper's model and RLS estimates around it (small perturbations), every order."""
    from adaptive_inverse.stw.plant import Plant

    B0, A0 = Plant().nominal_polys
    rng = np.random.default_rng(7)
    for _ in range(500):
        B = np.asarray(B0) * (1 + 1e-3 * rng.standard_normal(len(B0)))
        A = np.asarray(A0) + 1e-3 * rng.standard_normal(len(A0)) * (np.arange(len(A0)) > 0)
        for order in range(4):
            want, got = _outcome(B, A, order)
            if isinstance(want, str):
                assert got == want
            else:
                _same_inverse(got, want)


@pytest.mark.parametrize(
    ("choice", "loaded"), [("auto", False), ("never", False), ("always", True)]
)
def test_a_run_imports_numba_only_where_the_compiled_kernels_run(choice, loaded):
    """The default (auto) keeps a process that does not already run numba on numpy: a
    fresh process's adaptive run does not import numba (whose start, ~0.5 s, would cost a
    job more than one run saves); ``always`` runs the compiled kernels, with the same run."""
    from adaptive_inverse.method.compiled import ENV

    code = (
        "import sys\n"
        "from adaptive_inverse.stw.plant import Plant\n"
        "from adaptive_inverse.stw.seeks import SeekSettings, paper_variant, run_seeks\n"
        "r = run_seeks(Plant(), paper_variant('adaptive_lpf_reset'), SeekSettings(n_seeks=30),"
        " seed=0)\n"
        "print('numba' in sys.modules, r.settling.sum())\n"
    )
    env = {**os.environ, ENV: choice}
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, check=True, capture_output=True, text=True
    ).stdout.split()
    assert out[0] == str(loaded)
    reference = subprocess.run(
        [sys.executable, "-c", code],
        env={**env, ENV: "never"},
        check=True,
        capture_output=True,
        text=True,
    ).stdout.split()
    assert out[1] == reference[1]


def test_the_compiled_seek_update_is_numpys_bit_for_bit():
    """Defining property of :func:`blas_kernels.seek_update`: the square-root RLS's seek
    (eq. 14-16 as one QR) equals :func:`~adaptive_inverse.method.rls.rls_seek_update`'s numpy
    path bit for bit, from a contiguous factor and from the strided one an update leaves,
    over two chained updates, for 1-15 parameters and 1-59 rows over six orders of magnitude;
    the factor it returns has numpy's strides (the next seek's product depends on them)."""
    from adaptive_inverse.method.rls import rls_seek_update

    rng = np.random.default_rng(8)
    for _ in range(1500):
        q, N = int(rng.integers(1, 16)), int(rng.integers(1, 60))
        R = np.triu(rng.standard_normal((q, q))) + 3.0 * np.eye(q)
        if rng.random() < 0.5:
            T = np.zeros((q + 1, q + 1))
            T[:q, :q] = R
            R = T[:q, :q]
        theta = rng.standard_normal(q)
        Phi = rng.standard_normal((N, q)) * 10.0 ** rng.uniform(-3, 3)
        Y = rng.standard_normal(N)
        want = rls_seek_update(theta, R, Phi, Y, compiled=False)
        got = rls_seek_update(theta, R, Phi, Y, compiled=True)
        want += rls_seek_update(*want, Phi, Y, compiled=False)
        got += rls_seek_update(*got, Phi, Y, compiled=True)
        for a, b in zip(got, want, strict=True):
            assert np.array_equal(a, b) and np.array_equal(np.signbit(a), np.signbit(b))
        assert got[1].strides == want[1].strides


def test_the_compiled_seek_update_declines_and_fails_as_numpy():
    """Forgetting, float32 and a column-strided factor go to numpy; a singular factor (no data
    and no prior in a direction) raises numpy's error."""
    from adaptive_inverse.method.rls import rls_seek_update

    rng = np.random.default_rng(9)
    Phi, Y = rng.standard_normal((5, 3)), rng.standard_normal(5)
    assert blas_kernels.seek_update(np.zeros(3), np.eye(3), Phi, Y, 0.99) is None
    assert blas_kernels.seek_update(np.zeros(3, np.float32), np.eye(3), Phi, Y, 1.0) is None
    assert blas_kernels.seek_update(np.zeros(3), np.eye(3).T[:, ::-1], Phi, Y, 1.0) is None
    Phi[:, 2] = 0.0
    R = np.diag([1.0, 1.0, 0.0])
    for compiled in (False, True):
        with pytest.raises(np.linalg.LinAlgError, match="singular information factor"):
            rls_seek_update(np.zeros(3), R, Phi, Y, compiled=compiled)


def test_a_factory_estimator_without_the_attribute_runs():
    """``run_seeks(rls=factory)`` with an estimator that has no ``compiled`` attribute (and
    cannot take one): the loop's choice is not forced on it."""
    from adaptive_inverse.method.estimators import FastRLS
    from adaptive_inverse.stw.plant import Plant
    from adaptive_inverse.stw.seeks import SeekSettings, paper_variant, run_seeks

    class Slotted:
        __slots__ = ("inner",)

        def __init__(self, *args, **kwargs):
            self.inner = FastRLS(*args, **kwargs)

        def __getattr__(self, name):
            if name == "compiled":  # an estimator of one's own, without the attribute
                raise AttributeError(name)
            return getattr(self.inner, name)

        def __setattr__(self, name, value):
            if name != "inner":
                raise AttributeError(name)
            object.__setattr__(self, name, value)

    s = SeekSettings(n_seeks=20)
    variant = paper_variant("adaptive_lpf_reset")
    want = run_seeks(Plant(), variant, s, seed=0, rls="fast")
    got = run_seeks(Plant(), variant, s, seed=0, rls=Slotted)
    assert np.array_equal(got.y, want.y)
