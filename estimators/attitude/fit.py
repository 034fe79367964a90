"""The goodness-of-fit gate: do the residuals agree with the declared errors?

After convergence the weighted residuals are tested against the whole declared error
model — the RR angle noise (the weights), the gravity vectors and every consider
parameter with its a priori σ.  The statistic is the minimum of

    J(δα, p) = Σ W (Δy − A δα − H p)² + pᵀ P_p⁻¹ p

over the attitude and the consider parameters p (:func:`fit_cost`: the squared length of
the residual vector at the minimum, formed from the rows scaled by √W — not as
ΔyᵀWΔy − gᵀM⁻¹g, which assumes AᵀWΔy = 0 and is ill-conditioned for extreme
weights), which for a linear model with Gaussian errors is χ²-distributed with
dof = (rows used) − (states adjusted): each consider parameter adds one pseudo-measurement
and one unknown.  Edited frames are not counted (their rows leave the sum and the dof).
(The fused mode estimates those parameters, and its χ² is the minimum of the same cost
directly: :mod:`~estimators.attitude.fused`.)

The test is two-sided, its significance split equally between the tails: χ² too large
(P(χ²_dof ≥ χ²) < significance/2) means the residuals are larger than the declared
errors allow — weights too large (k1..k4 below the real noise) or an error not declared;
χ² too small (P(χ²_dof ≤ χ²) < significance/2) means the declared errors are larger than
the data show — weights too small (k1..k4 above the real noise), every σ overstated.
The diagnosis of a failed fit is :mod:`~estimators.attitude.diagnosis`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from .chi2 import chi2_lower, chi2_upper
from .linalg3 import eig_extremes, solve_small
from .sums import combine, dot, gram, products

__all__ = ["FitTest", "chi2_test", "residual_chi2", "explained_chi2", "fit_cost",
           "converged_minimum", "p_value", "fit_test"]


@dataclass(frozen=True)
class FitTest:
    """χ² of the weighted residuals, its degrees of freedom, p = P(χ²_dof ≥ χ²) (the upper
    tail), ``significance`` the two-sided level of this test and ``p_lower`` =
    P(χ²_dof ≤ χ²) (nan: only the upper tail is tested)."""

    chi2: float
    dof: int
    p_value: float
    significance: float
    p_lower: float = math.nan

    @property
    def high(self) -> bool:
        """χ² too large: residuals beyond the declared errors."""
        return self.p_value < self.significance / 2

    @property
    def low(self) -> bool:
        """χ² too small: the declared errors overstate the residuals."""
        return self.p_lower < self.significance / 2

    @property
    def ok(self) -> bool:
        return not (self.high or self.low)


def p_value(dof: int, chi2: float) -> float:
    """P(χ²_dof ≥ chi2)."""
    return chi2_upper(dof, chi2)


def fit_test(chi2: float, dof: int, significance: float) -> FitTest:
    """The two-sided test of ``chi2`` with ``dof`` degrees of freedom (dof ≤ 0: nothing to
    test, ok)."""
    if dof <= 0:
        return FitTest(chi2, dof, 1.0, significance, 1.0)
    if not math.isfinite(chi2):
        return FitTest(math.inf, dof, 0.0, significance, 1.0)
    return FitTest(chi2, dof, chi2_upper(dof, chi2), significance, chi2_lower(dof, chi2))


# eigenvalues (unit columns, after projection) below which a direction is not estimated:
# for a freely estimated parameter, directions the attitude already absorbs (an F column of
# less than 1e-5 of its length), and for any parameter, directions neither the data nor the
# prior determine beyond rounding (1e-13 ≫ the 1e-16 to which the Gram matrix is known)
_TOL_FREE = 1e-10
_TOL_ROUNDING = 1e-13


def _pinv(G: NDArray, tol: float) -> NDArray:
    """Pseudo-inverse of the symmetric (k, k) ``G`` over its eigenvalues > ``tol``."""
    lam, V = np.linalg.eigh(0.5 * (G + G.T))
    keep = lam > tol
    return (V[:, keep] / lam[keep]) @ V[:, keep].T


def _inverse_scaled(G: NDArray) -> tuple[NDArray, float]:
    """(inverse, condition) of the positive semi-definite ``G`` through its unit-diagonal
    form (zero rows and exactly singular directions left out)."""
    d = np.sqrt(np.diag(G))
    if G.shape[0] <= 3 and d.min() > 0:
        dd = np.outer(d, d)
        Gs = G / dd
        lo, hi = eig_extremes(Gs.tolist())
        if lo > 1e-12 * hi:                       # order ≤ 3, well inside double precision
            return np.linalg.inv(Gs) / dd, hi / lo
    inv_d = np.where(d > 0, 1.0 / np.where(d > 0, d, 1.0), 0.0)
    Gs = G * np.outer(inv_d, inv_d)
    lam, V = np.linalg.eigh(0.5 * (Gs + Gs.T))
    keep = lam > 1e-15 * G.shape[0]
    Vk = V[:, keep] * inv_d[:, None]
    cond = lam[-1] / lam[keep][0] if keep.any() else 1.0
    return (Vk / lam[keep]) @ Vk.T, float(cond)


def converged_minimum(J: float, red: float, cond: float) -> float | None:
    """J − red, the minimum of a quadratic cost from its value J and the part
    red = bᵀN⁻¹b the correction from there explains — when that is exact: red is known to
    ~1e-16 · cond(N) of itself, so for 0 ≤ red ≤ J · min(1e-3, 100 / cond) (a converged
    iterate) the result carries ≤ 1e-14 of J in error, nothing cancels, and it is
    ≥ 0.999 J.  None otherwise: form the residual (:func:`fit_cost`)."""
    return J - red if 0.0 <= red <= J * min(1e-3, 100.0 / cond) else None


def fit_cost(r: NDArray, w: NDArray, A: NDArray, H: NDArray | None = None,
             p_inv: NDArray | None = None) -> float:
    """min over δα and p of  Σ w (r − Aᵀδα − H p)² + Σ p_inv p²  (in the units of ``w``).

    ``r`` (m,) residuals, ``w`` (m,) weights (zero for rows not used), ``A`` (n, m) the
    adjusted states' partials, ``H`` (m, n_p) further parameters' partials with prior
    weights ``p_inv`` (n_p,) (0: estimated freely, without a prior).

    Everything is formed from the weighted rows y = √w r, Ã = √w A, H̃ = √w H, and the
    minimum is the squared length of an explicit residual vector — never a difference of
    large sums, so it is ≥ 0 and carries the relative precision of the data whatever the
    weights:

    1. e = y − Ãᵀ(ÃÃᵀ)⁻¹Ã y and F = H̃ − Ãᵀ(ÃÃᵀ)⁻¹Ã H̃, the parts of y and H̃ orthogonal to
       the attitude's columns: nothing is assumed of r (a Gauss–Newton iterate leaves
       AᵀWr ≠ 0 at the convergence tolerance).  Rounding leaves a part along Ã of
       ~1e-16 · cond(ÃÃᵀ), which adds only its square to the minimum: one pass, a second
       when cond > 1e8.  Without H and with at most 3 states, when the attitude explains
       little of |y|² (a converged iterate, :func:`converged_minimum`), the minimum is
       |y|² − bᵀ(ÃÃᵀ)⁻¹b, b = Ã y, from one 4 × 4 sum: nothing cancels;
    2. the parameters u = |H̃| p on the scaled columns (F/|H̃|; λ), λ = √p_inv / |H̃|,
       solved through the eigenvalues of their Gram matrix (each column of unit length
       before the projection: directions below ``_TOL_FREE`` dropped for free
       parameters — the attitude absorbs them —, below ``_TOL_ROUNDING`` for any);
    3. the minimum |e − F p|² + Σ p_inv p², with one refinement of p on the residual.

    Sums over rows stay on the calling thread (:mod:`.sums`).
    """
    s = np.sqrt(w)
    n = A.shape[0]
    if H is None or H.shape[1] == 0:
        if n <= 3:
            # G = [Ã; y][Ã; y]ᵀ: N = ÃÃᵀ, b = Ã y, J = |y|²
            Z = np.empty((n + 1, s.size))
            np.multiply(A, s, out=Z[:n])
            np.multiply(r, s, out=Z[n])
            G = gram(Z, Z).tolist()
            N, b, J = [row[:n] for row in G[:n]], [row[n] for row in G[:n]], G[n][n]
            x = solve_small(N, b, 1e15)
            lo, hi = eig_extremes(N)
            if x is not None and lo > 0:
                chi2 = converged_minimum(J, math.fsum(xi * bi for xi, bi in zip(x, b)), hi / lo)
                if chi2 is not None:
                    return chi2
        B = A * s
        Binv, _ = _inverse_scaled(products(B, B))
        e = s * r
        for _ in range(2):
            e = e - np.einsum("i,ik->k", Binv @ np.einsum("ik,k->i", B, e), B)
        return dot(e, e)
    B = A * s
    Binv, cond = _inverse_scaled(products(B, B))
    # rounding leaves a part of e (and F) along Ã of ~1e-16 · cond; it adds its square to
    # the minimum, so one pass is enough unless Ã is ill-conditioned
    passes = 1 if cond < 1e8 else 2
    n_p = H.shape[1]
    p_inv = np.broadcast_to(np.asarray(p_inv, dtype=float), (n_p,))
    V = np.empty((1 + n_p, s.size))
    np.multiply(s, r, out=V[0])
    np.multiply(H.T, s, out=V[1:])
    d = np.sqrt(np.einsum("ik,ik->i", V[1:], V[1:]))       # |H̃| per column
    for _ in range(passes):
        V -= combine((Binv @ products(B, V)).T, B)
    e, F = V[0], V[1:]
    # prior rows: p_inv p² = λ² u² for u = |H̃| p; the columns (F/|H̃|; λ) scaled by
    # c = 1/√(1 + λ²) (a zero column or an infinite prior weight holds p at 0: prior row 1)
    with np.errstate(over="ignore", divide="ignore"):
        lam = np.where(d > 0, np.sqrt(p_inv) / np.where(d > 0, d, 1.0), np.inf)
    held = ~np.isfinite(lam)
    lam = np.where(held, 0.0, lam)
    c = np.where(held, 0.0, 1.0 / np.hypot(1.0, lam))
    lam_c = np.where(held, 1.0, lam * c)
    # the solve's columns F̂_j = c_j F_j / |H̃_j| (length ≤ 1: |F_j| ≤ |H̃_j|)
    Fh = F * (c / np.where(d > 0, d, 1.0))[:, None]
    G = products(Fh, Fh) + np.diag(lam_c ** 2)
    Ginv = _pinv(G, _TOL_FREE if np.any(p_inv == 0) else _TOL_ROUNDING)
    u = np.zeros(n_p)
    res, prior = e, np.zeros(n_p)
    for _ in range(2):
        # u += Ĝ⁻¹ (F̂ e_u − λ̂ (λ̂ u)), e_u = e − F̂ᵀ u, λ̂ = lam_c
        u = u + Ginv @ (np.einsum("ik,k->i", Fh, res) - lam_c * prior)
        res = e - np.einsum("i,ik->k", u, Fh)
        prior = lam_c * u
    return dot(res, res) + float(prior @ prior)


def residual_chi2(r: NDArray, w: NDArray, A: NDArray, H: NDArray | None,
                  p_var: NDArray | None, scale: float) -> float:
    """χ² (true units) of the residuals against the declared errors: :func:`fit_cost` with
    the weights w · ``scale`` and the parameters of ``H`` (m, n_p) under their prior
    variances ``p_var`` (n_p,) in their own units (or None)."""
    p_inv = None
    if H is not None and H.shape[1]:
        with np.errstate(over="ignore", divide="ignore"):
            p_inv = 1.0 / (np.asarray(p_var, dtype=float) * scale)
    return fit_cost(r, w, A, H, p_inv) * scale        # floats: may overflow to inf, silently


def chi2_test(r: NDArray, w: NDArray, A: NDArray, H: NDArray | None,
              p_var: NDArray | None, scale: float, dof: int,
              significance: float) -> FitTest:
    """The gate's statistic.

    ``r`` (m,) residuals (RR rows, then any gravity rows), ``w`` (m,) scaled weights
    (true W = w · ``scale``; zero for rows not used), ``A`` (n, m) partials of the
    adjusted states, ``H`` (m, n_p) consider partials with variances ``p_var`` (n_p,) in
    their own units (or None), ``dof`` the degrees of freedom.
    """
    return fit_test(residual_chi2(r, w, A, H, p_var, scale), dof, significance)


def explained_chi2(r: NDArray, w: NDArray, A: NDArray, H: NDArray, scale: float) -> float:
    """χ² left when the parameters of ``H`` (m, n_p) are estimated freely (no prior)."""
    return fit_cost(r, w, A, H, np.zeros(H.shape[1])) * scale
