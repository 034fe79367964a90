"""Symmetric matrices of order 1 to 3 in pure Python (nested lists).

At this size numpy's per-call overhead costs more than the arithmetic; the convergence
processor solves and checks one such matrix per iteration.  Every function first divides
the matrix by its largest diagonal element, so the products inside (determinants,
squares) neither under- nor overflow whatever the matrix's magnitude (any positive
finite scale gives the same answer, scaled).
"""

from __future__ import annotations

import math

__all__ = ["solve_small", "eig_extremes", "inverse_small"]


def solve_small(N: list[list[float]], b: list[float], max_condition: float):
    """Solve N x = b for a symmetric positive-definite N of order 1, 2 or 3 (pure Python:
    numpy's per-call overhead dominates at this size).

    Returns None when N is singular for practical purposes: det N ≤ Π N_ii / max_condition
    (Hadamard's ratio, 1 for a diagonal N and 0 for a singular one).
    """
    n = len(b)
    if n == 3:
        return _solve3(N, b, max_condition)
    if n == 1:
        return [b[0] / N[0][0]] if N[0][0] > 0 else None
    m = _diag_max(N)
    if not (0.0 < m < math.inf):
        return None
    # N x = b  ⇔  (N/m) x = b/m
    N = [[x / m for x in row] for row in N]
    b = [x / m for x in b]
    if n == 2:
        (a, bb), (_, d) = N
        det = a * d - bb * bb
        if not (a > 0 and d > 0 and det > a * d / max_condition):
            return None
        return [(d * b[0] - bb * b[1]) / det, (a * b[1] - bb * b[0]) / det]


def _solve3(N, b, max_condition):
    """:func:`solve_small` of order 3, written out (it runs once per iteration)."""
    (a, bb, c), (_, d, e), (_, _, f) = N
    m = max(abs(a), abs(d), abs(f))
    if not (0.0 < m < math.inf):
        return None
    # N x = b  ⇔  (N/m) x = b/m
    a, bb, c, d, e, f = a / m, bb / m, c / m, d / m, e / m, f / m
    x0, x1, x2 = b[0] / m, b[1] / m, b[2] / m
    # cofactors of the symmetric matrix [[a, bb, c], [bb, d, e], [c, e, f]]
    A11, A12, A13 = d * f - e * e, c * e - bb * f, bb * e - c * d
    A22, A23, A33 = a * f - c * c, bb * c - a * e, a * d - bb * bb
    det = a * A11 + bb * A12 + c * A13
    if not (a > 0 and d > 0 and f > 0 and det > a * d * f / max_condition):
        return None
    return [(A11 * x0 + A12 * x1 + A13 * x2) / det,
            (A12 * x0 + A22 * x1 + A23 * x2) / det,
            (A13 * x0 + A23 * x1 + A33 * x2) / det]


def eig_extremes(N: list[list[float]]) -> tuple[float, float]:
    """Smallest and largest eigenvalue of a symmetric matrix of order 1 to 3 (nested lists).

    Order 3 in closed form (the trigonometric solution of the characteristic cubic,
    Smith 1961); numpy's eigvalsh costs more in call overhead than this does in arithmetic.
    """
    n = len(N)
    if n == 1:
        return N[0][0], N[0][0]
    m = _diag_max(N)
    if not (0.0 < m < math.inf):
        return (0.0, 0.0) if m == 0.0 else (math.nan, math.nan)
    if n == 3:
        (a, b, c), (_, d, e), (_, _, f) = N
        lo, hi = _eig_unit3(a / m, b / m, c / m, d / m, e / m, f / m)
        return lo * m, hi * m
    lo, hi = _eig_unit([[x / m for x in row] for row in N])
    return lo * m, hi * m


def _diag_max(N) -> float:
    return max(abs(N[i][i]) for i in range(len(N)))


def _eig_unit(N):
    if len(N) == 2:
        (a, b), (_, d) = N
        m, r = 0.5 * (a + d), math.hypot(0.5 * (a - d), b)
        return m - r, m + r
    (a, b, c), (_, d, e), (_, _, f) = N
    return _eig_unit3(a, b, c, d, e, f)


def _eig_unit3(a, b, c, d, e, f):
    p1 = b * b + c * c + e * e
    q = (a + d + f) / 3.0
    p2 = (a - q) ** 2 + (d - q) ** 2 + (f - q) ** 2 + 2.0 * p1
    if p2 <= 1e-300 * max(q * q, 1e-300):
        return q, q
    p = math.sqrt(p2 / 6.0)
    # B = (N − qI)/p,  r = det(B)/2 ∈ [−1, 1],  λ = q + 2p cos(acos(r)/3 + 2πk/3)
    a_, d_, f_ = (a - q) / p, (d - q) / p, (f - q) / p
    b_, c_, e_ = b / p, c / p, e / p
    r = 0.5 * (a_ * (d_ * f_ - e_ * e_) - b_ * (b_ * f_ - e_ * c_) + c_ * (b_ * e_ - d_ * c_))
    phi = math.acos(min(1.0, max(-1.0, r))) / 3.0
    lam_max = q + 2.0 * p * math.cos(phi)
    lam_min = q + 2.0 * p * math.cos(phi + 2.0 * math.pi / 3.0)
    return lam_min, lam_max


def inverse_small(N: list[list[float]]) -> list[list[float]] | None:
    """Inverse of a symmetric positive-definite matrix of order 1 to 3, or None if singular."""
    n = len(N)
    cols = [solve_small(N, [1.0 if i == j else 0.0 for i in range(n)], math.inf) for j in range(n)]
    if any(c is None for c in cols):
        return None
    return [[cols[j][i] for j in range(n)] for i in range(n)]
