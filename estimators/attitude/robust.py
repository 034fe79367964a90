"""A high-breakdown start and a contamination-proof scale for the convergence processor.

Least squares with editing (:mod:`~estimators.attitude.processor`) needs a start and a
scale that gross errors have not already spoiled: a solution pulled by contaminated frames
makes clean frames look bad, and a scale estimated around it opens the gate.  So:

* **Start** (:func:`lts_start`) — least trimmed squares over frames (Rousseeuw 1984;
  FAST-LTS, Rousseeuw & Van Driessen 2006): minimise the sum of the h smallest squared
  frame residuals z_i² = max(z_S², z_T²) (z = Δy/σ with the declared σ), with
  h = ⌊(n + p_f + 1)/2⌋ of the n active frames, where p_f = ⌈p/2⌉ frames (two angles
  each) determine the p adjusted angles.  Candidates: the
  closed-form solution of 40 pairs of frames (two lines of sight fix an attitude; mode II
  fixes α1 from them given the tilt), and the given start; the best three are improved by concentration steps (two Gauss–Newton
  steps on their h best frames, repeated until the h-set stops changing, at most 10).
* **Scale** (:func:`robust_scale`) — of the normalised row residuals: the LTS scale of
  the smaller half, s₀² = mean(z² of the ⌈m/2⌉ smallest |z|) / c(½), then re-weighted
  three times on the rows with |z| ≤ 2.5 s (s² = mean z² / c₂.₅, the consistency factors of
  a normal truncated at those points; fewer when the rows within the cut stop changing,
  a fixed point).  Gross errors beyond the cut leave no trace: with
  honest weights s ≈ 1 whatever the sign, size or clustering of up to half the frames.

Breakdown: LTS tolerates n − h arbitrarily wrong frames (just under half) *provided one
candidate pair is clean*.  Pairs are drawn at random (a fixed seed: the same data give the
same pairs) among frames at least a quarter of the active frames apart, so that their
lines of sight are well separated; with a fraction ε of the frames contaminated the chance
that every pair holds a bad frame is about (1 − (1 − ε)²)⁴⁰ at random — 1e-12 at 30 %,
3e-8 at 40 % — and somewhat more for one contiguous block (measured in
``tests/test_attitude_robust.py``).  More than half the frames agreeing on another
attitude cannot be told from the truth by any method.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from ..conventions.radar import los_from_angles
from ..conventions.rotations import R2, R3, C_BL_from_alpha, alpha_from_C_BL, wrap_pi
from .linalg3 import solve_small
from .model import Evaluation, Observations, WeightModel, evaluate
from .sums import dot, gram

__all__ = ["robust_scale", "scale_of_squares", "lts_start", "frame_z", "N_PAIRS"]

#: Candidate pairs of frames for the LTS start.
N_PAIRS = 40
_C_STEPS = 10
#: Candidates improved by concentration steps.
_STARTS = 3
_REWEIGHT_CUT = 2.5


def _phi(x: float) -> float:
    return math.exp(-0.5 * x * x) / math.sqrt(2.0 * math.pi)


def _truncated_second_moment(t: float) -> float:
    """E[z² | |z| ≤ t] for z ~ N(0, 1): 1 − 2 t φ(t) / (2Φ(t) − 1)."""
    mass = math.erf(t / math.sqrt(2.0))
    return 1.0 - 2.0 * t * _phi(t) / mass


def _normal_quantile_abs(q: float) -> float:
    """t with P(|z| ≤ t) = q (Newton on erf; q in (0, 1))."""
    t = 0.6744897501960817 if q == 0.5 else max(1e-3, math.sqrt(2.0) * 0.8 * q)
    for _ in range(50):
        f = math.erf(t / math.sqrt(2.0)) - q
        step = f / (2.0 * _phi(t))
        t = max(t - step, 1e-12)
        if abs(step) < 1e-14 * t:
            break
    return t


_C_REWEIGHT = _truncated_second_moment(_REWEIGHT_CUT)


@lru_cache(maxsize=64)
def _lts_factor(m: int) -> float:
    """c(h/m) = E[z² | |z| ≤ t] with P(|z| ≤ t) = h/m, h = ⌈m/2⌉ (1 when h = m)."""
    q = ((m + 1) // 2) / m
    return _truncated_second_moment(_normal_quantile_abs(q)) if q < 1 else 1.0


def robust_scale(z: NDArray) -> float:
    """Robust scale of normalised residuals ``z`` (any shape; |z| used), 1 for N(0, 1).

    See the module docstring.  Returns 1.0 for fewer than 4 values or all-zero residuals
    (no evidence either way).  Works on z² throughout: |z| ≤ t s ⇔ z² ≤ t² s².
    """
    z2 = np.array(np.ravel(z), dtype=float)
    np.multiply(z2, z2, out=z2)
    # one sum tells whether every z² is finite (a finite sum can only hide nothing; an
    # infinite one may be an overflow, so the mask decides)
    if not math.isfinite(float(z2.sum())):
        z2 = z2[np.isfinite(z2)]
    return scale_of_squares(z2)


def scale_of_squares(z2: NDArray, n_left_out: int = 0) -> float:
    """:func:`robust_scale` from finite squares z² (1-D, any order), of which
    ``n_left_out`` are zeros standing for rows left out of the sample (they are the
    smallest values, and inside every cut: they are taken off the index of the h-th
    smallest and off every count, and add nothing to a sum); ``z2`` is not modified."""
    m = z2.size - n_left_out
    if m < 4:
        return 1.0
    h = (m + 1) // 2
    # s₀² = mean of the h smallest z² / c(h/m)
    s2 = float(np.partition(z2, h - 1 + n_left_out)[:h + n_left_out].sum()) / h / _lts_factor(m)
    cut2 = _REWEIGHT_CUT * _REWEIGHT_CUT
    k_last = -1
    for _ in range(3):
        if not s2 > 0:
            return 1.0
        # s² = mean z² of the rows with |z| ≤ 2.5 s, over the truncated-normal factor
        inside = z2 <= cut2 * s2
        k = int(np.count_nonzero(inside)) - n_left_out
        # the sets |z| ≤ 2.5 s are nested in s: the same count is the same rows, and s²
        # would come out unchanged (a fixed point)
        if k < h // 2 or k == k_last:
            break
        s2 = dot(z2, inside) / k / _C_REWEIGHT       # (on the calling thread: sums.dot)
        k_last = k
    return math.sqrt(s2) if s2 > 0 else 1.0


def frame_z(ev: Evaluation, residual: NDArray | None = None) -> NDArray:
    """Per-frame normalised residual max(|z_S|, |z_T|) (N,), in units of σ."""
    r = ev.residual if residual is None else residual
    z = np.abs(r) / (ev._sigma_scaled * ev._weights.sigma_unit_rad)
    n = ev.n
    return np.maximum(z[:n], z[n:])


def _candidates(obs: Observations, pairs: NDArray, alpha0: NDArray, free) -> NDArray | None:
    """C_BL (K, 3, 3) fitting the two lines of sight of each pair (K, 2) exactly: the
    Wahba solution (SVD) of the pair, or for mode II the azimuth given the tilt of
    ``alpha0`` (:mod:`~estimators.attitude.start`), vectorised over pairs."""
    u_B = los_from_angles(obs.shaft_rad[pairs], obs.trunnion_rad[pairs])     # (K, 2, 3)
    u_L = obs.u_los_L[pairs]
    if len(free) == 3:
        # B = Σ u_B u_Lᵀ = U Σ Vᵀ;  C = U diag(1, 1, det U det V) Vᵀ
        B = np.einsum("kpi,kpj->kij", u_B, u_L)
        U, _, Vt = np.linalg.svd(B)
        d = np.linalg.det(U) * np.linalg.det(Vt)
        U[:, :, 2] *= d[:, None]
        return U @ Vt
    if tuple(free) == (0,):
        a2, a3 = float(alpha0[1]), float(alpha0[2])
        # v = (R3(α3) R2(α2))ᵀ u_B = R1(α1) u_L
        v = u_B @ (R3(a3) @ R2(a2))
        num = np.sum(v[..., 1] * u_L[..., 2] - v[..., 2] * u_L[..., 1], axis=1)
        den = np.sum(v[..., 1] * u_L[..., 1] + v[..., 2] * u_L[..., 2], axis=1)
        a = np.empty((pairs.shape[0], 3))
        a[:, 0], a[:, 1], a[:, 2] = np.arctan2(num, den), a2, a3
        return C_BL_from_alpha(a)
    return None


def _scores(obs: Observations, weights: WeightModel, C: NDArray, idx: NDArray, h: int):
    """LTS objective (K,) of K attitudes C (K, 3, 3): the sum of the h smallest frame z²
    over the frames ``idx`` — :func:`~estimators.attitude.model.evaluate`'s angles and σ,
    vectorised over the candidates as well as the frames."""
    n = obs.n
    cu = np.einsum("kij,jn->kin", C, obs._cu_T)              # c u_B for every frame
    cX, cY, cZ = cu[:, 0], cu[:, 1], cu[:, 2]
    ST = np.empty((C.shape[0], 2 * n))
    # S = atan2(cX, cZ), T = atan2(−Y, c ρ)
    np.arctan2(cX, cZ, out=ST[:, :n])
    np.arctan2(cY * obs._neg_c, obs.branch * np.hypot(cX, cZ), out=ST[:, n:])
    r = np.abs(wrap_pi(obs._observed - ST))
    rate, floor, _ = obs.weight_rows(weights)
    D = ST - obs._branch_pi2
    D[:, n:] *= obs.branch
    d = np.abs(np.diff(D, axis=1))
    np.minimum(d, 2.0 * math.pi - d, out=d)
    # σ̃ = k/s + |k' ẏ|/s (rates from the computed angles; seeds seed only)
    sig = np.empty_like(ST)
    sig[:, 1:] = d * rate[1:] + floor[1:]
    sig[:, obs._seed_rows] = np.inf
    z = r / sig
    z = np.maximum(z[:, :n], z[:, n:])[:, idx] / weights.sigma_unit_rad
    z2 = z * z
    return np.partition(z2, h - 1, axis=1)[:, :h].sum(axis=1)


def _pairs(idx: NDArray) -> list[tuple[int, int]]:
    """Up to N_PAIRS distinct pairs of frames of ``idx``, at least n/4 apart in order."""
    n = idx.size
    gap = max(1, n // 4)
    rng = np.random.default_rng(n)        # deterministic: the same data, the same pairs
    pairs = set()
    for _ in range(20):
        i = rng.integers(0, n, size=4 * N_PAIRS)
        j = rng.integers(0, n, size=4 * N_PAIRS)
        for a, b in zip(i.tolist(), j.tolist()):
            if abs(a - b) >= gap:
                pairs.add((int(idx[min(a, b)]), int(idx[max(a, b)])))
                if len(pairs) == N_PAIRS:
                    return sorted(pairs)
    return sorted(pairs)


def _ls_steps(obs, weights, alpha, mask, free, opt, steps=2):
    """Up to ``steps`` Gauss–Newton steps over the frames of ``mask`` (N,)."""
    fi = list(free)
    for _ in range(steps):
        ev = evaluate(obs, alpha, weights)
        w = np.where(np.concatenate([mask, mask]), ev.w, 0.0)
        G = gram(ev.AR * w, ev.AR).tolist()
        N = [[G[i][j] for j in fi] for i in fi]
        b = [G[i][3] for i in fi]
        dx = solve_small(N, b, opt.max_condition)
        if dx is None:
            return alpha
        step = max(abs(x) for x in dx)
        f = min(1.0, opt.max_step_rad / step) if step > 0 else 1.0
        alpha = alpha.copy()
        for k, j in enumerate(fi):
            alpha[j] += f * dx[k]
        if step <= opt.convergence_rad:
            break
    return alpha


def lts_start(obs: Observations, weights: WeightModel, alpha0: NDArray, active: NDArray,
              free, opt) -> NDArray:
    """The LTS attitude (3,) over the ``active`` frames (N,): candidates from pairs of
    frames and ``alpha0``, the best improved by concentration steps; ``alpha0`` when there
    are too few frames to trim any."""
    alpha0 = np.array(alpha0, dtype=float)
    idx = np.flatnonzero(active)
    n = idx.size
    # h = ⌊(n + p_f + 1)/2⌋ frames, p_f = ⌈p/2⌉ frames determine the p angles (2 rows each)
    h = (n + (len(free) + 1) // 2 + 1) // 2
    if h >= n:
        return alpha0
    pairs = np.array(_pairs(idx), dtype=int).reshape(-1, 2)
    C = _candidates(obs, pairs, alpha0, free) if pairs.size else None
    C = C_BL_from_alpha(alpha0)[None] if C is None else np.concatenate(
        [C_BL_from_alpha(alpha0)[None], C])
    with np.errstate(invalid="ignore", over="ignore"):
        obj = _scores(obs, weights, C, idx, h)
    obj = np.where(np.isfinite(obj), obj, np.inf)
    best_obj, best = math.inf, alpha0
    for k in np.argsort(obj, kind="stable")[:_STARTS]:
        if not math.isfinite(obj[k]):
            break
        alpha = alpha0 if k == 0 else alpha_from_C_BL(C[k])
        keep = None
        for _ in range(_C_STEPS):
            z = frame_z(evaluate(obs, alpha, weights, partials=False))[idx]
            order = np.argpartition(z, h - 1)[:h]
            new = np.zeros(obs.n, dtype=bool)
            new[idx[order]] = True
            if keep is not None and np.array_equal(new, keep):
                break
            keep = new
            alpha = _ls_steps(obs, weights, alpha, keep, free, opt)
        z = frame_z(evaluate(obs, alpha, weights, partials=False))[idx]
        value = float(np.sum(np.partition(z * z, h - 1)[:h]))
        if value < best_obj:
            best_obj, best = value, alpha
    return best
