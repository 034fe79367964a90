"""Sums over frames that stay on the calling thread.

The normal equations are 4 × 4 sums over 2N rows.  A BLAS matrix product is the fastest
way to form them, but a multi-threaded BLAS call on a loaded machine can cost far more
than the arithmetic (its threads wait for cores).  numpy's BLAS (OpenBLAS in the PyPI
wheels) runs a product on the calling thread when m·n·k ≤ 65536 · 4
(``GEMM_MULTITHREAD_THRESHOLD``), and a dot product when n ≤ 10000; so the sums here go
through BLAS in column chunks of :data:`CHUNK` rows — 4 × 4 × 4096 = 65536, a quarter of
the limit — and every call is single-threaded however many frames there are.
:func:`products` and :func:`combine` do the same for other small shapes (a · b · rows ≤
65536 per call); a matrix–vector shape, which BLAS runs as gemv (threaded from 9216
elements), goes through ``einsum`` instead.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["CHUNK", "gram", "dot", "rotate", "products", "combine"]

#: Rows per BLAS call.
CHUNK = 4096


def gram(WM: NDArray, M: NDArray) -> NDArray:
    """Σ_k WM[:, k] M[:, k]ᵀ, (m, m) for (m ≤ 4, K) arrays: WM @ Mᵀ in chunks of rows
    (:func:`products`; for m = 4 the chunk is :data:`CHUNK`)."""
    return products(WM, M)


def dot(a: NDArray, b: NDArray) -> float:
    """Σ a b for 1-D arrays, in chunks of rows."""
    K = a.size
    if K <= CHUNK:
        return float(a @ b)
    return float(sum(a[k:k + CHUNK] @ b[k:k + CHUNK] for k in range(0, K, CHUNK)))


def rotate(C: NDArray, U: NDArray, out: NDArray | None = None) -> NDArray:
    """C @ U for C (3, 3) and U (3, N), in chunks of columns (3 × 3 × 4096 per call)."""
    N = U.shape[1]
    if N <= CHUNK:
        return np.matmul(C, U, out=out)
    if out is None:
        out = np.empty((3, N))
    for k in range(0, N, CHUNK):
        np.matmul(C, U[:, k:k + CHUNK], out=out[:, k:k + CHUNK])
    return out


def _rows_per_call(a: int, b: int) -> int:
    # a · b · rows ≤ 65536, a quarter of the single-thread limit (as :func:`gram`)
    return max(1, 65536 // max(1, a * b))


def products(X: NDArray, Y: NDArray) -> NDArray:
    """X @ Yᵀ, (a, b), for X (a, K) and Y (b, K) of any small a, b: in chunks of K."""
    a, K = X.shape
    if a == 1 or Y.shape[0] == 1:
        # a matrix–vector product: BLAS would take gemv, threaded from 9216 elements
        return np.einsum("ik,jk->ij", X, Y)
    step = _rows_per_call(a, Y.shape[0])
    if K <= step:
        return X @ Y.T
    G = X[:, :step] @ Y[:, :step].T
    for k in range(step, K, step):
        G += X[:, k:k + step] @ Y[:, k:k + step].T
    return G


def combine(X: NDArray, B: NDArray) -> NDArray:
    """X @ B, (a, K), for X (a, b) of any small a, b and B (b, K): in chunks of K."""
    K = B.shape[1]
    if 1 in X.shape:
        return np.einsum("ij,jk->ik", X, B)           # gemv or an outer product: no BLAS
    step = _rows_per_call(*X.shape)
    if K <= step:
        return X @ B
    out = np.empty((X.shape[0], K))
    for k in range(0, K, step):
        np.matmul(X, B[:, k:k + step], out=out[:, k:k + step])
    return out
