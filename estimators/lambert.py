"""Lambert's problem: the two-body arc joining two positions in a given time, batched.

Universal-variable formulation (Bate, Mueller & White, *Fundamentals of Astrodynamics*,
1971, §5.3; Curtis, *Orbital Mechanics for Engineering Students*, Algorithm 5.2; Vallado,
*Fundamentals of Astrodynamics and Applications*, 4th ed., Algorithm 58).  With the
transfer angle Δθ, A = sin Δθ √(r₁ r₂ / (1 − cos Δθ)) and the Stumpff functions C(z), S(z),

    y(z) = r₁ + r₂ + A (z S(z) − 1) / √C(z),
    √μ Δt = (y/C)^{3/2} S + A √y,

is solved for z (z = χ²/a; z > 0 elliptic, z < 0 hyperbolic), then the Lagrange
coefficients f = 1 − y/r₁, g = A √(y/μ), ġ = 1 − y/r₂ give v₁ = (r₂ − f r₁)/g and
v₂ = (ġ r₂ − r₁)/g.  Zero revolutions only.  The time of flight increases monotonically with
z on the admissible interval (y > 0, z < 4π²), so a Newton iteration safeguarded by a
bisection bracket converges for every problem of the batch; one loop serves all of them.

Direction of motion: the transfer goes the way of ``normal`` (the orbit's angular momentum
direction): Δθ ∈ (0, π) when (r₁ × r₂)·normal ≥ 0, else 2π − Δθ.  Transfers of exactly
0 or π are singular (A = 0 or the plane is undefined) and are refused.

SI: positions in m, times in s, velocities in m/s, any inertial frame (MCI here).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["lambert", "stumpff"]


def stumpff(z: ArrayLike) -> tuple[NDArray, NDArray]:
    """Stumpff functions C(z) = (1 − cos √z)/z and S(z) = (√z − sin √z)/√z³ for any real z
    (hyperbolic forms for z < 0, series for |z| < 1e-4)."""
    z = np.asarray(z, dtype=float)
    C = np.empty_like(z)
    S = np.empty_like(z)
    pos, neg = z > 1e-4, z < -1e-4
    small = ~(pos | neg)
    sp = np.sqrt(z[pos])
    C[pos] = (1.0 - np.cos(sp)) / z[pos]
    S[pos] = (sp - np.sin(sp)) / sp**3
    sn = np.sqrt(-z[neg])
    C[neg] = (np.cosh(sn) - 1.0) / (-z[neg])
    S[neg] = (np.sinh(sn) - sn) / sn**3
    zs = z[small]
    # C = 1/2 − z/24 + z²/720 − …,  S = 1/6 − z/120 + z²/5040 − …
    C[small] = 0.5 - zs / 24.0 + zs * zs / 720.0 - zs**3 / 40320.0
    S[small] = 1.0 / 6.0 - zs / 120.0 + zs * zs / 5040.0 - zs**3 / 362880.0
    return C, S


def _y(z, r1, r2, A):
    C, S = stumpff(z)
    # y(z) = r₁ + r₂ + A (z S − 1)/√C
    return r1 + r2 + A * (z * S - 1.0) / np.sqrt(C), C, S


def lambert(r1_m: ArrayLike, r2_m: ArrayLike, tof_s: ArrayLike, mu_m3_s2: float,
            normal: ArrayLike = (0.0, 0.0, 1.0), *, rtol: float = 1e-13,
            max_iter: int = 200) -> tuple[NDArray, NDArray]:
    """Velocities (v₁, v₂), each (N, 3) in m/s, of the zero-revolution arcs r₁ → r₂ in ``tof_s``.

    ``r1_m``, ``r2_m``: (N, 3) or (3,) (broadcast), m, inertial; ``tof_s``: (N,) or scalar,
    s, > 0; ``normal``: (3,) or (N, 3), the sense of motion (see the module docstring).
    Converges to |Δt(z) − tof| ≤ rtol·tof (or to round-off in z, checked to 1e-7·tof).  Raises ``ValueError`` for a transfer angle of
    0 or π, a non-positive time, or no convergence.
    """
    r1v = np.atleast_2d(np.asarray(r1_m, dtype=float))
    r2v = np.atleast_2d(np.asarray(r2_m, dtype=float))
    tof = np.atleast_1d(np.asarray(tof_s, dtype=float))
    n = max(r1v.shape[0], r2v.shape[0], tof.shape[0])
    r1v = np.broadcast_to(r1v, (n, 3))
    r2v = np.broadcast_to(r2v, (n, 3))
    tof = np.broadcast_to(tof, (n,))
    nrm = np.broadcast_to(np.atleast_2d(np.asarray(normal, dtype=float)), (n, 3))
    if np.any(tof <= 0):
        raise ValueError("lambert: the time of flight must be positive")
    r1 = np.linalg.norm(r1v, axis=1)
    r2 = np.linalg.norm(r2v, axis=1)
    cos_dth = np.clip(np.einsum("ij,ij->i", r1v, r2v) / (r1 * r2), -1.0, 1.0)
    h_dir = np.einsum("ij,ij->i", np.cross(r1v, r2v), nrm)
    sin_abs = np.sqrt(np.maximum(1.0 - cos_dth**2, 0.0))
    # Δθ in (0, π) going the way of the normal, else 2π − Δθ (sin Δθ < 0)
    sin_dth = np.where(h_dir >= 0.0, sin_abs, -sin_abs)
    if np.any(sin_abs < 1e-12):
        raise ValueError("lambert: transfer angle of 0 or 180 deg (the plane is undefined)")
    # A = sin Δθ √(r₁ r₂ / (1 − cos Δθ))
    A = sin_dth * np.sqrt(r1 * r2 / (1.0 - cos_dth))
    sqmu = np.sqrt(mu_m3_s2)
    target = sqmu * tof

    def F(z):
        y, C, S = _y(z, r1, r2, A)
        ok = y > 0.0
        ys = np.where(ok, y, 1.0)
        # F(z) = (y/C)^{3/2} S + A √y − √μ Δt; an inadmissible z (y ≤ 0) lies below the root
        val = np.where(ok, (ys / C) ** 1.5 * S + A * np.sqrt(ys) - target, -np.inf)
        return val, ok, ys, C, S

    # bracket: F(lo) < 0 < F(hi); the time of flight → ∞ as z → 4π²
    hi = np.full(n, 4.0 * np.pi**2 * (1.0 - 1e-10))
    lo = np.full(n, -4.0 * np.pi**2)
    for _ in range(60):
        f_lo, *_ = F(lo)
        grow = f_lo > 0.0
        if not grow.any():
            break
        hi = np.where(grow, lo, hi)
        lo = np.where(grow, 4.0 * lo, lo)
    z = np.zeros(n)
    z = np.where((z > lo) & (z < hi), z, 0.5 * (lo + hi))
    done = np.zeros(n, dtype=bool)
    for _ in range(max_iter):
        f, ok, y, C, S = F(z)
        # converged: the time matches, or the bracket has shrunk to round-off (near z = 4π²
        # on long transfers y loses digits to cancellation and rtol may be out of reach)
        done = ok & ((np.abs(f) <= rtol * target) | (hi - lo <= 4e-16 * np.maximum(1.0, np.abs(z))))
        if done.all():
            break
        lo = np.where(f < 0.0, z, lo)
        hi = np.where(f > 0.0, z, hi)
        # dF/dz (Curtis eq. 5.43); its z → 0 limit below |z| < 1e-3
        zs = np.where(np.abs(z) < 1e-3, 1.0, z)
        d_gen = ((y / C) ** 1.5 * (1.0 / (2.0 * zs) * (C - 1.5 * S / C) + 0.75 * S * S / C)
                 + A / 8.0 * (3.0 * S / C * np.sqrt(y) + A * np.sqrt(C / y)))
        d_0 = (np.sqrt(2.0) / 40.0 * y**1.5 + A / 8.0 * (np.sqrt(y) + A * np.sqrt(0.5 / y)))
        d = np.where(np.abs(z) < 1e-3, d_0, d_gen)
        with np.errstate(divide="ignore", invalid="ignore"):
            z_new = z - f / d
        bad = ~ok | ~np.isfinite(z_new) | (z_new <= lo) | (z_new >= hi)
        z_new = np.where(bad, 0.5 * (lo + hi), z_new)
        z = np.where(done, z, z_new)
    f, ok, *_ = F(z)
    good = ok & (np.abs(f) <= 1e-7 * target)
    if not good.all():
        raise ValueError(f"lambert: no convergence for {int((~good).sum())} of {n} problems")
    y, C, S = _y(z, r1, r2, A)
    # f = 1 − y/r₁, g = A √(y/μ), ġ = 1 − y/r₂
    f_l = 1.0 - y / r1
    g_l = A * np.sqrt(y / mu_m3_s2)
    gdot = 1.0 - y / r2
    # v₁ = (r₂ − f r₁)/g,  v₂ = (ġ r₂ − r₁)/g
    v1 = (r2v - f_l[:, None] * r1v) / g_l[:, None]
    v2 = (gdot[:, None] * r2v - r1v) / g_l[:, None]
    return v1, v2
