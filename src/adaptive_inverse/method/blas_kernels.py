"""numpy's own matrix products and SciPy's own LAPACK calls, made from compiled (numba) code,
bit for bit, and the seek loop's kernels built on them.

A float64 ``numpy.matmul`` of small matrices costs a microsecond or two of dispatch around a
BLAS call that takes a fraction of that.  Its result, though, is fixed by *which* BLAS routine
numpy calls with *which* arguments (the routine's kernel, chosen by OpenBLAS for this machine,
sets the summation order), not by numpy's Python-level machinery.  This module makes the same
calls from compiled code:

* the routines are the ones numpy itself links: ``cblas_dgemm``, ``cblas_dgemv`` and
  ``cblas_ddot`` of the OpenBLAS library shipped in numpy's wheel (``scipy-openblas64``, 64-bit
  integers), looked up by symbol and registered with LLVM under names of our own, so a
  compiled function that calls them is cached like any other (the address is resolved when
  the cache is loaded, in each process);
* SciPy's ``dgeev``, ``dgeqrf`` and ``dtrtrs`` (``scipy.linalg.cython_lapack``, the routines
  ``scipy.linalg.lapack`` wraps) are registered the same way and called with the arguments
  SciPy's wrappers pass (column order, their default ``lwork``);
* :func:`matmul` makes numpy's choice for C-contiguous operands (numpy's ``DOUBLE_matmul`` in
  ``numpy/_core/src/umath/matmul.c.src``): a ``(1, n) @ (n, 1)`` product is numpy's ``dot``
  (``cblas_ddot``, added to 0.0), a product with an inner dimension of 1 and one output
  dimension of 1 is numpy's plain loop, a vector times a matrix and a matrix times a vector are
  ``cblas_dgemv`` with numpy's order and transposition, an outer product is numpy's plain loop,
  and everything else is ``cblas_dgemm`` (row-major, neither operand transposed; numpy's
  ``syrk`` case, an operand times its own transpose, cannot arise between C-contiguous
  operands).

On them: :func:`impulse_responses` and :func:`step_responses` (the held inverse's response,
:mod:`.filtering`), :func:`taylor_inverse` (:func:`.inversion.taylor_inverse`) and
:func:`seek_update` (:func:`.rls.rls_seek_update`), each the numpy code's operations in its
order.  :func:`available` says whether the libraries were found and the compiled products equal
numpy's on a check run once per process (cases of every branch above); if not -- another numpy
build, numba missing -- the callers run numpy instead, with the same bits, slower.  Where they
run is the process's choice (:mod:`.compiled`).  ``tests/method/test_blas_kernels.py`` compares
each with the numpy code it replaces on thousands of random shapes and values.
"""

from __future__ import annotations

import ctypes
import glob
import os
from functools import lru_cache

import numpy as np

__all__ = [
    "available",
    "impulse_responses",
    "matmul",
    "seek_update",
    "step_responses",
    "taylor_inverse",
    "warm_up",
]

#: CBLAS enumerations (cblas.h).
ROW_MAJOR, COL_MAJOR, NO_TRANS, TRANS = 101, 102, 111, 112

#: numpy's routines as our symbols: ``(our name, numpy's OpenBLAS symbol)``.
SYMBOLS = (
    ("adaptive_inverse_numpy_dgemm", "scipy_cblas_dgemm64_"),
    ("adaptive_inverse_numpy_dgemv", "scipy_cblas_dgemv64_"),
    ("adaptive_inverse_numpy_ddot", "scipy_cblas_ddot64_"),
)


def _library_candidates() -> list[str]:
    """The OpenBLAS libraries numpy's wheel ships (Linux ``numpy.libs``, macOS ``.dylibs``)."""
    root = os.path.dirname(np.__file__)
    patterns = (
        os.path.join(root, os.pardir, "numpy.libs", "libscipy_openblas64_*"),
        os.path.join(root, ".dylibs", "libscipy_openblas64_*"),
    )
    return sorted(p for pattern in patterns for p in glob.glob(pattern))


#: SciPy's LAPACK routines as our symbols: ``(our name, SciPy's name)`` (the ones
#: ``scipy.linalg.lapack.dgeev``, ``dgeqrf`` and ``dtrtrs`` wrap).
LAPACK = (
    ("adaptive_inverse_scipy_dgeev", "dgeev"),
    ("adaptive_inverse_scipy_dgeqrf", "dgeqrf"),
    ("adaptive_inverse_scipy_dtrtrs", "dtrtrs"),
)
DGEEV = LAPACK[0][0]


@lru_cache(maxsize=1)
def _register() -> bool:
    """Find numpy's routines and SciPy's ``dgeev`` and register them with LLVM; False where
    that is impossible."""
    try:
        import llvmlite.binding as llvm
        from numba.extending import get_cython_function_address
    except ImportError:  # pragma: no cover - the lock installs numba (and llvmlite)
        return False
    try:
        for name, routine in LAPACK:
            address = get_cython_function_address("scipy.linalg.cython_lapack", routine)
            llvm.add_symbol(name, address)
    except (ImportError, ValueError):  # pragma: no cover - SciPy always has them
        return False
    for path in _library_candidates():
        try:
            lib = ctypes.CDLL(path)
            addresses = [
                ctypes.cast(getattr(lib, sym), ctypes.c_void_p).value for _, sym in SYMBOLS
            ]
        except (OSError, AttributeError):
            continue
        for (name, _), address in zip(SYMBOLS, addresses, strict=True):
            llvm.add_symbol(name, address)
        return True
    return False


try:  # numba is in the lock; without it the callers run numpy (the same bits, slower)
    from numba import njit, types
except ImportError:  # pragma: no cover - the lock installs numba
    njit = None

if njit is not None:
    _i32, _i64, _f64, _ptr = types.int32, types.int64, types.float64, types.voidptr
    _dgemm = types.ExternalFunction(
        SYMBOLS[0][0],
        types.void(
            _i32, _i32, _i32, _i64, _i64, _i64, _f64, _ptr, _i64, _ptr, _i64, _f64, _ptr, _i64
        ),
    )
    _dgemv = types.ExternalFunction(
        SYMBOLS[1][0],
        types.void(_i32, _i32, _i64, _i64, _f64, _ptr, _i64, _ptr, _i64, _f64, _ptr, _i64),
    )
    _ddot = types.ExternalFunction(SYMBOLS[2][0], _f64(_i64, _ptr, _i64, _ptr, _i64))
    # Fortran dgeev(jobvl, jobvr, n, a, lda, wr, wi, vl, ldvl, vr, ldvr, work, lwork, info),
    # every argument by address, SciPy's 32-bit integers
    _dgeev = types.ExternalFunction(DGEEV, types.void(*([_ptr] * 14)))
    # dgeqrf(m, n, a, lda, tau, work, lwork, info); dtrtrs(uplo, trans, diag, n, nrhs, a, lda,
    # b, ldb, info)
    _dgeqrf = types.ExternalFunction(LAPACK[1][0], types.void(*([_ptr] * 8)))
    _dtrtrs = types.ExternalFunction(LAPACK[2][0], types.void(*([_ptr] * 10)))

    @njit(cache=True)
    def matmul(a, b, out):  # pragma: no cover - compiled; tested against numpy.matmul
        """``out[:] = a @ b`` for C-contiguous float64 ``a`` (m, n), ``b`` (n, p), ``out``
        (m, p) with numpy's own BLAS call for those shapes (module doc); ``out`` must not
        overlap ``a`` or ``b``."""
        m, n = a.shape
        p = b.shape[1]
        if m == 0 or n == 0 or p == 0:  # numpy's plain loop: zeros (or nothing)
            out[:, :] = 0.0
        elif m == 1 and p == 1:  # row @ column: numpy's dot, a double sum from 0.0
            s = 0.0
            s += _ddot(n, a.ctypes.data, 1, b.ctypes.data, 1)
            out[0, 0] = s
        elif n == 1:
            # an inner dimension of 1 with a vector side ("scalar_vec") or an outer
            # product ("column @ row"): numpy's plain loop, 0.0 + a b
            for i in range(m):
                for j in range(p):
                    out[i, j] = 0.0 + a[i, 0] * b[0, j]
        elif m == 1:  # vector @ matrix: gemv on b, row-major, transposed
            _dgemv(
                ROW_MAJOR,
                TRANS,
                n,
                p,
                1.0,
                b.ctypes.data,
                p,
                a.ctypes.data,
                1,
                0.0,
                out.ctypes.data,
                1,
            )
        elif p == 1:  # matrix @ vector: gemv on a, column-major, transposed
            _dgemv(
                COL_MAJOR,
                TRANS,
                n,
                m,
                1.0,
                a.ctypes.data,
                n,
                b.ctypes.data,
                1,
                0.0,
                out.ctypes.data,
                1,
            )
        else:  # matrix @ matrix: gemm, row-major, neither transposed
            _dgemm(
                ROW_MAJOR,
                NO_TRANS,
                NO_TRANS,
                m,
                p,
                n,
                1.0,
                a.ctypes.data,
                n,
                b.ctypes.data,
                p,
                0.0,
                out.ctypes.data,
                p,
            )

else:  # pragma: no cover - the lock installs numba
    matmul = None


#: Shapes (m, n, p) of the check :func:`available` runs: every branch of :func:`matmul`.
CHECK_SHAPES = ((1, 7, 1), (5, 1, 1), (1, 1, 6), (4, 1, 3), (1, 7, 7), (7, 7, 1), (9, 7, 7))


@lru_cache(maxsize=1)
def available() -> bool:
    """Whether compiled code can make numpy's own BLAS calls here: numba imported, numpy's
    OpenBLAS found, and :func:`matmul` equal to ``numpy.matmul`` on :data:`CHECK_SHAPES`
    (random values; checked once per process)."""
    if matmul is None or not _register():
        return False
    rng = np.random.default_rng(0)
    for m, n, p in CHECK_SHAPES:
        a, b = rng.standard_normal((m, n)), rng.standard_normal((n, p))
        out = np.empty((m, p))
        matmul(a, b, out)
        if not np.array_equal(out, a @ b):
            return False
    return True


def _impulse_responses(num, den, K):  # pragma: no cover - compiled; tested against filtering
    """:func:`.filtering.impulse_responses` drive by drive, each matrix product numpy's own
    (:func:`matmul`): the same powers of the companion matrix by repeated doubling."""
    D, L = den.shape
    h = np.empty((D, K))
    for d in range(D):
        h[d, 0] = num[d, 0]
    if L == 1 or K == 1:
        h[:, 1:] = 0.0
        return h
    q = L - 1
    c = np.empty((D, q, 1))
    W = np.empty((D, K - 1, q))
    out = np.empty((K - 1, 1))
    for d in range(D):
        for i in range(q):
            c[d, i, 0] = num[d, 1 + i] - num[d, 0] * den[d, 1 + i]
        PT = np.zeros((q, q))  # the companion matrix transposed: shift above the diagonal,
        for i in range(q - 1):  # -a in the first column
            PT[i, i + 1] = 1.0
        for i in range(q):
            PT[i, 0] = -den[d, 1 + i]
        Wd = W[d]
        Wd[0, :] = 0.0
        Wd[0, 0] = 1.0
        w = 1
        while w < K - 1:
            step = min(w, K - 1 - w)
            matmul(Wd[:step], PT, Wd[w : w + step])
            w += step
            if w < K - 1:
                P2 = np.empty((q, q))
                matmul(PT, PT, P2)
                PT = P2
        matmul(Wd, c[d], out)
        for k in range(K - 1):
            h[d, 1 + k] = out[k, 0]
    return h


def _step_responses(h, lags, increments):  # pragma: no cover - compiled; tested
    """:func:`.filtering.step_responses`: each increment times the shifted impulse response
    added to the sum (two roundings, as numpy's ``+=`` of a product), then the running sum."""
    D, K = h.shape
    g = np.zeros((D, K))
    for d in range(D):
        for s in range(lags.shape[0]):
            lag, inc = lags[s], increments[s]
            for k in range(K - lag):
                g[d, lag + k] = g[d, lag + k] + inc * h[d, k]
        acc = g[d, 0]
        for k in range(1, K):
            acc = acc + g[d, k]
            g[d, k] = acc
    return g


if njit is not None:
    _impulse_responses = njit(cache=True)(_impulse_responses)
    _step_responses = njit(cache=True)(_step_responses)


def impulse_responses(num, den, K: int):
    """:func:`.filtering.impulse_responses` compiled, the same bits; None where
    :func:`available` is false (the caller then runs numpy).

    Parameters
    ----------
    num, den : ndarray, shape (D, L)
        The filters, coefficients of ``z^0, z^-1, ...``, ``den[:, 0] = 1``.
    K : int
        Number of samples of each impulse response (``>= 1``).

    Returns
    -------
    ndarray, shape (D, K), or None
    """
    if not available():
        return None
    num = np.ascontiguousarray(num, np.float64)
    den = np.ascontiguousarray(den, np.float64)
    return _impulse_responses(num, den, int(K))


def step_responses(h, steps):
    """:func:`.filtering.step_responses` compiled, the same bits; None where numba is missing.

    Parameters
    ----------
    h : ndarray, shape (D, K)
        The filters' impulse responses.
    steps : sequence of (int, float)
        The command's increments ``(k, y_d(k) - y_d(k-1))``, each with ``0 <= k < K``.

    Returns
    -------
    ndarray, shape (D, K), or None
    """
    if njit is None:
        return None
    lags = np.array([k for k, _ in steps], np.int64)
    increments = np.array([v for _, v in steps], np.float64)
    return _step_responses(np.ascontiguousarray(h, np.float64), lags, increments)


# -- the Taylor inverse (eq. 7-8), as inversion.taylor_inverse computes it ------------------

#: :func:`taylor_inverse`'s outcomes (the reasons ``inversion.taylor_inverse`` raises).
OK, NOT_FINITE, B_ZERO, A_ZERO, IMPROPER, NO_CONVERGENCE, BN0_ZERO, DC_UNDEFINED = range(8)
#: Longest polynomial the compiled inverse takes (numpy sums up to 128 entries in one block).
MAX_COEFFICIENTS = 128


def _pairwise(a, n):  # pragma: no cover - compiled; tested against numpy.sum
    """``numpy.sum`` of ``a[:n]`` for ``n <= 128``, in numpy's order: a plain loop from 0.0
    below 8 entries, else eight accumulators combined pairwise, then the rest in order.
    (:mod:`.rls_compiled` has the same function; numba's cache tracks one source file, so each
    compiled module keeps its own.)"""
    if n < 8:
        res = 0.0
        for i in range(n):
            res += a[i]
        return res
    r0, r1, r2, r3 = a[0], a[1], a[2], a[3]
    r4, r5, r6, r7 = a[4], a[5], a[6], a[7]
    m = n - n % 8
    for i in range(8, m, 8):
        r0 += a[i]
        r1 += a[i + 1]
        r2 += a[i + 2]
        r3 += a[i + 3]
        r4 += a[i + 4]
        r5 += a[i + 5]
        r6 += a[i + 6]
        r7 += a[i + 7]
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    for i in range(m, n):
        res += a[i]
    return res


def _trimmed(p):  # pragma: no cover - compiled
    """``p`` without its exactly zero leading coefficients (empty if all are zero)."""
    i = 0
    while i < p.size and p[i] == 0.0:
        i += 1
    return p[i:].copy()


def _roots(p, zr, zi):  # pragma: no cover - compiled
    """``inversion._roots`` of ``p`` (nonzero leading coefficient) into ``zr + 1j zi``: the
    exact zeros at the origin split off, then the companion matrix's eigenvalues by SciPy's
    ``dgeev`` as ``scipy.linalg.lapack.dgeev`` calls it (the matrix in column order, no
    eigenvectors, ``lwork = 4 deg``).  Returns ``dgeev``'s ``info`` (0: converged)."""
    size = p.size
    while size > 1 and p[size - 1] == 0.0:
        size -= 1
    deg = size - 1
    zr[:] = 0.0
    zi[:] = 0.0
    if deg == 1:
        zr[0] = -p[1] / p[0]
    elif deg > 1:
        a = np.zeros(deg * deg)  # column-major: a[i + j deg] = C[i, j]
        for j in range(deg):
            a[j * deg] = -p[1 + j] / p[0]
        for i in range(1, deg):
            a[i + (i - 1) * deg] = 1.0
        ints = np.array([deg, deg, 1, 1, 4 * deg, 0], np.int32)  # n lda ldvl ldvr lwork info
        job = np.array([ord("N")], np.uint8)
        wr, wi = np.empty(deg), np.empty(deg)
        vl, vr, work = np.empty(1), np.empty(1), np.empty(4 * deg)
        _dgeev(
            job.ctypes.data,
            job.ctypes.data,
            ints[0:].ctypes.data,
            a.ctypes.data,
            ints[1:].ctypes.data,
            wr.ctypes.data,
            wi.ctypes.data,
            vl.ctypes.data,
            ints[2:].ctypes.data,
            vr.ctypes.data,
            ints[3:].ctypes.data,
            work.ctypes.data,
            ints[4:].ctypes.data,
            ints[5:].ctypes.data,
        )
        if ints[5] != 0:
            return ints[5]
        zr[:deg] = wr
        zi[:deg] = wi
    return 0


def _poly(zr, zi, pick, want):  # pragma: no cover - compiled
    """``inversion._poly`` of the zeros ``zr + 1j zi`` where ``pick == want``: the monic
    polynomial built in Python's complex arithmetic (``c[i] - z c[i-1]``, ``(-z) c[-1]``, each
    product ``(a c - b d) + (a d + b c) j``), its real parts."""
    count = 0
    for k in range(zr.size):
        if pick[k] == want:
            count += 1
    cr, ci = np.zeros(count + 1), np.zeros(count + 1)
    nr, ni = np.zeros(count + 1), np.zeros(count + 1)
    cr[0] = 1.0
    size = 1
    for k in range(zr.size):
        if pick[k] != want:
            continue
        a, b = zr[k], zi[k]
        nr[0], ni[0] = cr[0], ci[0]
        for i in range(1, size):
            nr[i] = cr[i] - (a * cr[i - 1] - b * ci[i - 1])
            ni[i] = ci[i] - (a * ci[i - 1] + b * cr[i - 1])
        nr[size] = (-a) * cr[size - 1] - (-b) * ci[size - 1]
        ni[size] = (-a) * ci[size - 1] + (-b) * cr[size - 1]
        size += 1
        cr[:size], ci[:size] = nr[:size], ni[:size]
    return cr


def _failed(status, norm):  # pragma: no cover - compiled
    """:func:`_taylor`'s result for an estimate it does not invert: ``status``, no arrays."""
    empty = np.zeros(0)
    return status, empty, empty, 0, 0, 0, empty, empty, 0.0, norm


def _taylor(B, A, taylor_order, unit_circle_tol, dc_tol):  # pragma: no cover - compiled
    """``inversion.taylor_inverse`` step by step (its docstring): ``(status, num, den, k_p,
    m_n, m_T, B_n, alpha, dc_gain, norm)``, the arrays empty unless ``status == OK``."""
    for v in B:
        if not np.isfinite(v):
            return _failed(NOT_FINITE, 0.0)
    for v in A:
        if not np.isfinite(v):
            return _failed(NOT_FINITE, 0.0)
    B, A = _trimmed(B), _trimmed(A)
    if B.size == 0:
        return _failed(B_ZERO, 0.0)
    if A.size == 0:
        return _failed(A_ZERO, 0.0)
    if A[0] != 1.0:
        a0 = A[0]
        B, A = B / a0, A / a0
    n = A.size - 1
    if B.size - 1 > n:
        return _failed(IMPROPER, 0.0)
    zr, zi = np.zeros(B.size - 1), np.zeros(B.size - 1)
    if _roots(B, zr, zi) != 0:
        return _failed(NO_CONVERGENCE, 0.0)
    bound = 1.0 + -unit_circle_tol
    nmp = np.empty(zr.size, np.bool_)
    for k in range(zr.size):
        nmp[k] = np.hypot(zr[k], zi[k]) > bound
    Bm = B[0] * _poly(zr, zi, nmp, False)
    Bn = _poly(zr, zi, nmp, True)
    m_n = Bn.size - 1
    m_m = Bm.size - 1
    m_T = taylor_order if m_n > 0 else 0
    alpha = np.empty(m_T + 1)
    if m_n > 0:
        c0 = Bn[m_n]  # ascending powers: c_l = Bn[m_n - l]
        if c0 == 0.0:
            return _failed(BN0_ZERO, 0.0)
        for i in range(m_T + 1):
            acc = 1.0 if i == 0 else 0.0
            for l in range(1, min(i, m_n) + 1):
                acc -= Bn[m_n - l] * alpha[i - l]
            alpha[i] = acc / c0
    else:
        alpha[0] = 1.0
    norm = _pairwise(Bn, Bn.size) * _pairwise(alpha, alpha.size)
    biggest = 0.0
    for v in Bn:
        biggest = max(biggest, abs(v))
    if abs(norm) < dc_tol * biggest:
        return _failed(DC_UNDEFINED, norm)
    p = n - m_m - m_n
    k_p = p + m_n + m_T
    L = n + m_T + 1
    pad = taylor_order - m_T
    num, den = np.zeros(L + pad), np.zeros(L + pad)
    if m_T == 0:  # convolve_rows with one coefficient: the products alone
        for i in range(n + 1):
            num[i] = A[i] * alpha[0]
    else:
        for i in range(n + 1):
            for k in range(m_T + 1):
                num[i + k] = num[i + k] + A[i] * alpha[m_T - k]
    for j in range(L):
        den[j] = (Bm[j] if j <= m_m else 0.0) * norm
    dc = _pairwise(num, num.size) / _pairwise(den, den.size)
    d0 = den[0]
    return OK, num / d0, den / d0, k_p, m_n, m_T, Bn, alpha, dc, norm


if njit is not None:
    _pairwise = njit(cache=True)(_pairwise)
    _trimmed = njit(cache=True)(_trimmed)
    _roots = njit(cache=True)(_roots)
    _failed = njit(cache=True)(_failed)
    _poly = njit(cache=True)(_poly)
    _taylor = njit(cache=True)(_taylor)


def taylor_inverse(B, A, taylor_order: int, unit_circle_tol: float, dc_tol: float):
    """``inversion.taylor_inverse``'s arithmetic compiled, the same bits; None where
    :func:`available` is false or a polynomial is longer than :data:`MAX_COEFFICIENTS`
    (the caller then runs numpy).

    Parameters
    ----------
    B, A : array_like
        Closed-loop numerator and denominator (descending powers of ``z``).
    taylor_order : int
        ``m_T >= 0``.
    unit_circle_tol : float
        Zeros with ``|z| > 1 - unit_circle_tol`` are NMP.
    dc_tol : float
        Smallest admissible ``|B_n(1) sum alpha|`` relative to ``max|B_n|``.

    Returns
    -------
    tuple or None
        ``(status, num, den, k_p, m_n, m_T, B_n, alpha, dc_gain, norm)``: ``status`` one of
        :data:`OK` .. :data:`DC_UNDEFINED`, the inverse's fields where it is :data:`OK`.
    """
    if not available():
        return None
    B = np.ascontiguousarray(B, np.float64).reshape(-1)
    A = np.ascontiguousarray(A, np.float64).reshape(-1)
    if max(B.size, A.size) + taylor_order > MAX_COEFFICIENTS:
        return None
    return _taylor(B, A, int(taylor_order), float(unit_circle_tol), float(dc_tol))


# -- the square-root RLS's seek update, as rls.rls_seek_update computes it ------------------

#: :func:`seek_update`'s outcomes (the reasons ``rls.rls_seek_update`` raises).
QR_FAILED, SINGULAR = 1, 2


def _seek_update(theta, R, Phi, Y):  # pragma: no cover - compiled; tested against rls
    """``rls.rls_seek_update`` in float64 without forgetting: ``M = [R, R theta; Phi, Y]``
    (``R theta`` numpy's product for ``R``'s own row stride), SciPy's ``dgeqrf`` on it in
    column order with ``lwork = 3 (q + 1)``, the triangle times the 0/1 mask, ``dtrtrs`` on
    it.  Returns ``(status, info, theta, T)``: ``T`` (q + 1, q + 1), whose ``[:q, :q]`` is the
    new ``R``."""
    N, q = Phi.shape
    m, n = q + N, q + 1
    lda = R.strides[0] // 8
    Rt = np.empty(q)
    if q == 1:  # numpy's dot for (1, 1) @ (1,)
        s = 0.0
        s += _ddot(1, R.ctypes.data, 1, theta.ctypes.data, 1)
        Rt[0] = s
    else:  # numpy's matrix @ vector: gemv, column-major, transposed, R's row stride
        _dgemv(
            COL_MAJOR,
            TRANS,
            q,
            q,
            1.0,
            R.ctypes.data,
            lda,
            theta.ctypes.data,
            1,
            0.0,
            Rt.ctypes.data,
            1,
        )
    a = np.empty(m * n)  # column-major: a[i + j m] = M[i, j]
    for i in range(q):
        for j in range(q):
            a[i + j * m] = R[i, j]
        a[i + q * m] = Rt[i]
    for k in range(N):
        for j in range(q):
            a[q + k + j * m] = Phi[k, j]
        a[q + k + q * m] = Y[k]
    lwork = max(3 * n, 1)
    ints = np.array([m, n, m, lwork, 0], np.int32)  # m n lda lwork info
    tau, work = np.empty(min(m, n)), np.empty(lwork)
    _dgeqrf(
        ints[0:].ctypes.data,
        ints[1:].ctypes.data,
        a.ctypes.data,
        ints[2:].ctypes.data,
        tau.ctypes.data,
        work.ctypes.data,
        ints[3:].ctypes.data,
        ints[4:].ctypes.data,
    )
    T = np.empty((n, n))
    if ints[4] != 0:
        return QR_FAILED, ints[4], theta, T
    for i in range(n):
        for j in range(n):
            T[i, j] = a[i + j * m] * (1.0 if j >= i else 0.0)
    b = np.empty(q)
    u = np.empty(q * q)  # the new R in column order, for dtrtrs
    for i in range(q):
        b[i] = T[i, q]
        for j in range(q):
            u[i + j * q] = T[i, j]
    flags = np.array([ord("U"), ord("N"), ord("N")], np.uint8)
    ints2 = np.array([q, 1, q, q, 0], np.int32)  # n nrhs lda ldb info
    _dtrtrs(
        flags[0:].ctypes.data,
        flags[1:].ctypes.data,
        flags[2:].ctypes.data,
        ints2[0:].ctypes.data,
        ints2[1:].ctypes.data,
        u.ctypes.data,
        ints2[2:].ctypes.data,
        b.ctypes.data,
        ints2[3:].ctypes.data,
        ints2[4:].ctypes.data,
    )
    if ints2[4] != 0:
        return SINGULAR, ints2[4], theta, T
    return 0, 0, b, T


if njit is not None:
    _seek_update = njit(cache=True)(_seek_update)


def seek_update(theta, R, Phi, Y, forgetting: float):
    """``rls.rls_seek_update``'s float64 arithmetic compiled, the same bits; None where
    :func:`available` is false, ``forgetting != 1`` (numpy's array power would have to be
    reproduced) or an array is not float64 (the caller then runs numpy).

    Parameters
    ----------
    theta : ndarray, shape (q,)
        The estimate before the block.
    R : ndarray, shape (q, q)
        The square-root information factor before the block (rows contiguous, any row
        stride: numpy's product depends on it, and is made with it).
    Phi : ndarray, shape (N, q)
        The regressors, ``N >= 1``.
    Y : ndarray, shape (N,)
        The targets.
    forgetting : float
        ``lambda``; only 1 is taken.

    Returns
    -------
    tuple or None
        ``(status, info, theta, R)``: ``status`` 0, :data:`QR_FAILED` or :data:`SINGULAR`
        with LAPACK's ``info``; the new estimate and factor where it is 0.
    """
    if forgetting != 1.0 or not available():
        return None
    arrays = (theta, R, Phi, Y)
    if any(np.asarray(x).dtype != np.float64 for x in arrays):
        return None
    R = np.asarray(R)
    if R.ndim != 2 or R.strides[1] != 8 or R.strides[0] < 8 * R.shape[1]:
        return None
    theta = np.ascontiguousarray(theta)
    Phi, Y = np.ascontiguousarray(Phi), np.ascontiguousarray(Y)
    status, info, new, T = _seek_update(theta, R, Phi, Y)
    q = theta.shape[0]
    return int(status), int(info), new, T[:q, :q]


def warm_up() -> bool:
    """Compile or load from the cache every kernel above for the argument types the seek
    loop gives them, in this process (the warm worker does it once, so the jobs it forks
    start with them loaded: :mod:`adaptive_inverse.pipeline.warm`).

    Returns
    -------
    bool
        :func:`available` (false: nothing to load, the callers run numpy).
    """
    if not available():
        return False
    num, den = np.array([[1.0, 0.5]]), np.array([[1.0, -0.5]])
    h = impulse_responses(num, den, 8)
    step_responses(h, [(0, 1.0), (3, -0.5)])
    taylor_inverse([1.0, 0.5], [1.0, -0.5, 0.1], 2, 1e-6, 1e-9)
    theta, Phi, Y = np.zeros(2), np.eye(2), np.ones(2)
    square = np.eye(2)
    strided = np.eye(3)[:2, :2]  # a factor an update left as a view (row stride q + 1)
    for R in (square, strided):
        seek_update(theta, R, Phi, Y, 1.0)
    return True
