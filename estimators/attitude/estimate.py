"""From a converged solution to an estimate: the error budget, the χ² of the fit and the
candidates a failed fit is diagnosed with — for modes I and II (systematic errors
considered) and for the fused mode (systematic errors estimated).

Modes I and II (the note's processor): the estimate is weighted by the RR angle noise;
every declared systematic error is a consider parameter (:mod:`~estimators.attitude.consider`,
S = N⁻¹ AᵀW H, P += S P_p Sᵀ) and mode II carries the gravity angles' covariance P_g on
α2, α3 and through them on α1 (:mod:`~estimators.attitude.budget`).  The fused mode:
:mod:`~estimators.attitude.fused` (the budget is the covariance each kind of row
contributes to M⁻¹).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from numpy.typing import NDArray

from .budget import ErrorBudget
from .consider import consider_sensitivity
from .diagnosis import consider_candidates, fused_candidates
from .fit import residual_chi2
from .fused import FusedFit
from .gravity_rows import gravity_angle_covariance
from .model import Observations
from .processor import Solution
from .systematics import CONSIDER_SOURCES, Systematics

__all__ = ["Estimate", "consider_estimate", "fused_estimate"]


@dataclass(frozen=True)
class Estimate:
    """α (3,) rad, its error budget (the covariance is ``budget.total``), the χ² of the
    fit with its degrees of freedom, the residual RMS per angle in rad and in σ, and
    ``candidates()``: the χ² left per candidate error estimated freely (for a poor fit)."""

    alpha_rad: NDArray
    budget: ErrorBudget
    chi2: float
    dof: int
    rms_rad: tuple[float, float]
    rms_sigma: tuple[float, float]
    candidates: Callable[[], dict]


def _rms(residual: NDArray, sol: Solution) -> tuple[tuple, tuple]:
    n, used = sol.used.size, sol.used
    rS, rT = residual[:n][used], residual[n:][used]
    if not used.any():
        nan = float("nan")
        return (nan, nan), (nan, nan)
    rms = (float(np.sqrt(np.mean(rS**2))), float(np.sqrt(np.mean(rT**2))))
    rms_sig = (float(np.sqrt(np.mean((rS / sol.sigma_shaft[used]) ** 2))),
               float(np.sqrt(np.mean((rT / sol.sigma_trunnion[used]) ** 2))))
    return rms, rms_sig


def consider_estimate(obs: Observations, sol: Solution, systematics: Systematics,
                      every: Callable[[], Systematics], mode: str, sigma_g: float) -> Estimate:
    """Modes I and II: the budget with the declared sources considered, and the χ² of the
    residuals against the whole declared model (:func:`~estimators.attitude.fit.chi2_test`'s
    statistic: the consider parameters and, in mode II, the gravity angles with their
    priors).  ``every()`` gives every source's columns, declared or not (diagnosis)."""
    fi = list(sol.free)
    ev, used = sol.evaluation, sol.used
    scale = sol.weight_scale
    w = np.where(np.concatenate([used, used]), ev.w, 0.0)
    A = ev.A[fi]
    N = sol.normal_scaled[np.ix_(fi, fi)]
    Ninv = np.linalg.inv(N)
    budget = ErrorBudget.empty()
    idx = np.ix_(fi, fi)

    def embed(P_free):
        P = np.zeros((3, 3))
        P[idx] = P_free
        return P

    # RR angle noise: N⁻¹ (N = Σ AᵀWA over the used rows)
    budget.add("rr_noise", embed(Ninv / scale))
    H_fit, var_fit = [], []
    if mode == "II":
        Pg = gravity_angle_covariance(sigma_g, sol.alpha_rad[1])
        # T = [−N11⁻¹ N1g; I]: P11 = N11⁻¹ + k P_g kᵀ, P1g = −k P_g, Pgg = P_g
        k = sol.normal_scaled[0, 1:] / sol.normal_scaled[0, 0]
        T = np.vstack([-k[None, :], np.eye(2)])
        budget.add("gravity", T @ Pg @ T.T)
        H_fit.append(ev.A[1:3].T)                         # the gravity angles as parameters
        var_fit.append(np.diag(Pg))
    if systematics.n:
        H = systematics.matrix(sol.alpha_rad, scaled=False)
        var = systematics.sigma ** 2
        for name in systematics.sources:
            cols = systematics.columns(name)
            # S = N⁻¹ AᵀW H; P += S P_p Sᵀ
            S = consider_sensitivity(ev.A, w, H[:, cols], sol.free, N)
            budget.add(name, embed((S * var[cols]) @ S.T))
        H_fit.append(H)
        var_fit.append(var)
    r = ev.residual
    n_used = int(used.sum())
    dof = 2 * n_used - len(fi)
    chi2 = (residual_chi2(r, w, A, np.hstack(H_fit), np.concatenate(var_fit), scale)
            if H_fit else residual_chi2(r, w, A, None, None, scale))
    rms, rms_sig = _rms(r, sol)

    def candidates():
        every_s = every()
        H = every_s.matrix(sol.alpha_rad, scaled=False)
        cand = {name: H[:, every_s.columns(name)] for name in every_s.sources}
        if mode == "II":
            cand["gravity"] = ev.A[1:3].T
        return consider_candidates(r, w, A, cand, 0, scale)

    return Estimate(sol.alpha_rad, budget, chi2, dof, rms, rms_sig, candidates)


def fused_estimate(obs: Observations, sol: Solution, ffit: FusedFit,
                   every: Callable[[], Systematics]) -> Estimate:
    """The fused mode: the covariance M⁻¹ split by the rows that contribute it — RR rows
    (``rr_noise``), gravity rows, and each systematic source's prior rows — and the χ²,
    the minimum of the whole cost (dof = rows − states, the priors counted as rows)."""
    budget = ErrorBudget.empty()
    budget.add("rr_noise", ffit.term(ffit.kinds == 0)[:3, :3])
    budget.add("gravity", ffit.term(ffit.kinds == 1)[:3, :3])
    prior = np.flatnonzero(ffit.kinds == 2)
    for name in ffit.systematics.sources:
        which = np.zeros(ffit.kinds.size, dtype=bool)
        which[prior[ffit.systematics.columns(name)]] = True
        budget.add(name, ffit.term(which)[:3, :3])
    n_g = int(np.count_nonzero(ffit.kinds == 1))
    dof = 2 * int(sol.used.sum()) + n_g - 3
    n = obs.n
    model_residual = ffit.r[: 2 * n]
    rms, rms_sig = _rms(model_residual, sol)

    def candidates():
        every_s = every()
        H = every_s.matrix(sol.alpha_rad, scaled=False)
        H_all = {name: H[:, every_s.columns(name)] for name in CONSIDER_SOURCES
                 if name in every_s.sources}
        return fused_candidates(ffit, H_all, gravity=n_g > 0)

    return Estimate(sol.alpha_rad, budget, ffit.chi2, dof, rms, rms_sig, candidates)
