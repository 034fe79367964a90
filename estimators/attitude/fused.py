"""The fused mode: the minimum-variance attitude from RR angles, gravity vector(s) and every
declared systematic error together.

Modes I and II weight the RR angles by their noise alone and *consider* the systematic
errors (an RR bias, the time tags, the CSM ephemeris, the LM vector): the covariance
carries them, the estimate does not move.  A declared systematic error then spills into
whatever axis it projects on, and combining such an estimate with a gravity vector by the
noise weights alone can be worse than either.  The fused mode instead *estimates* the
declared systematic parameters q = p/σ_p (:class:`~estimators.attitude.systematics.Systematics`)
as additional states with their prior q ~ N(0, I):

    minimise  Σ W (Δy − A δα − H_q q)²  +  Σ W_g (Δy_g − A_g δα)²  +  |q|²

over δα (3) and q (n), which is the same as weighting the RR rows with their full error
covariance W⁻¹ + H_q H_qᵀ (the Woodbury identity).  The estimate is the best linear
unbiased one given every declared error, so information can only add: its covariance is
at most that of mode I and of mode II (Loewner order), axis by axis.

Each Gauss–Newton iteration re-weights the RR rows at the iterate (as the processor
does), recomputes H_q there and solves the (3 + n) normal equations with unit-diagonal
(Jacobi) scaling.  The three kinds of rows are summed with the weights divided by
G = max(scale, 1/σ_g², 1), so no sum over- or underflows whatever the weights.  The
editing rounds, the robust start and the convergence test are the processor's
(:mod:`~estimators.attitude.processor`), on the residuals Δy − H_q q.

The covariance of the estimate is M⁻¹ (M the normal matrix with the prior), and it is
the sum of one term per source, M⁻¹ M_s M⁻¹ with M = Σ_s M_s: the RR rows (the angle
noise), the gravity rows, and the prior rows of each systematic source — the budget of
the fused estimate, each term what that source's errors contribute to the total.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .fit import converged_minimum, fit_cost
from .gravity_rows import GravityRows
from .model import Evaluation, Observations, WeightModel, evaluate
from .editing import _edit, _observed_masks, edit_rounds, frame_classes, robust_start
from .processor import ProcessorOptions, Solution, Status, _rms_z
from .sums import gram
from .systematics import Systematics

__all__ = ["FusedFit", "solve_fused"]


@dataclass(frozen=True)
class FusedFit:
    """The fused solution's linear system at the last iterate, in the G-normalised units.

    ``K`` (m, m) the inverse of the unit-diagonal normal matrix, ``d`` (m,) its diagonal
    scaling (M = diag(d) Ms diag(d)), ``G`` the common weight scale (true information =
    G · M); ``rows`` the stacked rows (residuals (R,), weights (R,), partials (m, R)) of
    RR angles, gravity and priors; ``q`` (n,) the systematic states; ``kinds`` (R,) 0 RR,
    1 gravity, 2 prior; ``chi2`` the minimum of the cost (true units).
    """

    K: NDArray
    d: NDArray
    G: float
    r: NDArray
    w: NDArray
    J: NDArray
    kinds: NDArray
    q: NDArray
    chi2: float
    systematics: Systematics

    def covariance(self) -> NDArray:
        """The covariance of all states (m, m) in true units (α in rad²; q in σ²)."""
        with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
            dd = np.outer(self.d, self.d) * self.G
            return self.K / dd

    def term(self, which: NDArray) -> NDArray:
        """The covariance (m, m) contributed by the rows where ``which`` (R,) is true:
        M⁻¹ M_rows M⁻¹ (true units)."""
        Jn = self.J[:, which] / self.d[:, None]
        Ms = np.einsum("ik,jk->ij", Jn * self.w[which], Jn)
        with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
            return (self.K @ Ms @ self.K) / (np.outer(self.d, self.d) * self.G)


class _Model:
    """The fused rounds: state α (3) and q (n), weights scaled by G."""

    def __init__(self, obs: Observations, weights: WeightModel, gravity: GravityRows | None,
                 syst: Systematics, opt: ProcessorOptions):
        self.obs, self.weights, self.gravity, self.syst, self.opt = obs, weights, gravity, syst, opt
        w_g = 0.0 if gravity is None else 1.0 / gravity.sigma_rad**2
        self.G = max(weights.scale, w_g, 1.0)
        self.c_rr, self.c_g, self.c_p = weights.scale / self.G, w_g / self.G, 1.0 / self.G
        self.n = syst.n
        self.q = np.zeros(self.n)
        self.dq = np.zeros(self.n)
        self.system = None

    def residual(self, ev: Evaluation, alpha, q=None) -> NDArray:
        """Δy − H_q q (2N,)."""
        q = self.q if q is None else q
        return ev.residual - self.syst.matrix(alpha) @ q if self.n else ev.residual

    def _gravity(self, alpha):
        if self.gravity is None:
            return np.zeros(0), np.zeros((3, 0))
        return self.gravity.residuals(alpha).T.reshape(-1), self.gravity.partials(alpha)

    def stack(self, alpha, ev: Evaluation, usable: NDArray, q: NDArray):
        """(r, w, J, kinds) of every row at α: RR rows, gravity rows, prior rows."""
        H = self.syst.matrix(alpha) if self.n else np.zeros((2 * self.obs.n, 0))
        r_rr = ev.residual - H @ q if self.n else ev.residual
        w_rr = np.where(np.concatenate([usable, usable]), ev.w, 0.0) * self.c_rr
        r_g, A_g = self._gravity(alpha)
        m, k = 3 + self.n, r_g.size
        J = np.zeros((m, r_rr.size + k + self.n))
        J[:3, : r_rr.size] = ev.A
        J[3:, : r_rr.size] = H.T
        J[:3, r_rr.size: r_rr.size + k] = A_g
        J[3:, r_rr.size + k:] = np.eye(self.n)
        r = np.concatenate([r_rr, r_g, -q])
        w = np.concatenate([w_rr, np.full(k, self.c_g), np.full(self.n, self.c_p)])
        kinds = np.concatenate([np.zeros(r_rr.size, int), np.ones(k, int), np.full(self.n, 2)])
        return r, w, J, kinds

    def cost(self, alpha, ev, w_rr, q, H) -> float:
        r = ev.residual - H @ q if self.n else ev.residual
        r_g, _ = self._gravity(alpha)
        return float(np.dot(w_rr * r, r) + self.c_g * np.dot(r_g, r_g) + self.c_p * np.dot(q, q))

    def round(self, alpha0, ev: Evaluation, accepted: NDArray, contraction: float):
        """One Gauss–Newton round (the processor's contract, :func:`processor._gauss_newton`)."""
        opt, obs = self.opt, self.obs
        alpha, q = np.array(alpha0, dtype=float), self.q.copy()
        history, zero = [], np.zeros(3)
        previous = math.inf
        for it in range(1, opt.max_iterations + 1):
            usable = accepted & (ev.cos_trunnion >= opt.min_cos_trunnion)
            n_usable = int(np.count_nonzero(usable))
            if n_usable < opt.min_frames:
                return (Status.TOO_FEW_FRAMES, alpha, ev, zero, it - 1, history,
                        f"{n_usable} usable frame(s), at least {opt.min_frames} needed", contraction)
            r, w, J, kinds = self.stack(alpha, ev, usable, q)
            M = gram(J * w, J)
            b = J @ (w * r)
            cost = float(np.dot(w * r, r))
            solved = _solve(M, b, opt.max_condition)
            if isinstance(solved, str):
                return Status.UNOBSERVABLE, alpha, ev, zero, it - 1, history, solved, contraction
            dx, K, d, cond = solved
            da, dq = dx[:3], dx[3:]
            step = float(np.max(np.abs(da)))
            rho = step / previous if previous < math.inf else (contraction if it == 1 else math.inf)
            if previous < math.inf:
                contraction = rho
            if step <= opt.convergence_rad or (rho < 0.1 and step * rho / (1.0 - rho) <= opt.convergence_rad):
                self.q, self.dq = q + dq, dq
                bn = b / d
                # the part of the cost this last correction explains: bᵀ M⁻¹ b
                self.system = (K, d, r, w, J, kinds, cost, float(bn @ K @ bn), cond)
                return Status.CONVERGED, alpha, ev, da.copy(), it, history, M, contraction
            previous = step
            if step > opt.max_step_rad:
                f = opt.max_step_rad / step
                da, dq, step, previous = da * f, dq * f, opt.max_step_rad, math.inf
            H = self.syst.matrix(alpha) if self.n else np.zeros((2 * obs.n, 0))
            w_rr = w[: 2 * obs.n]
            for _ in range(30):
                trial, q_t = alpha + da, q + dq
                ev_t = evaluate(obs, trial, self.weights)
                # divergence guard: accept only steps that do not increase the cost
                if self.cost(trial, ev_t, w_rr, q_t, H) <= cost * (1.0 + 1e-12):
                    break
                da, dq, step, previous = 0.5 * da, 0.5 * dq, 0.5 * step, math.inf
            else:
                return (Status.DIVERGED, alpha, ev, zero, it, history,
                        "no step along the Gauss-Newton direction reduces the weighted residuals",
                        contraction)
            alpha, q, ev = trial, q_t, ev_t
            history.append(alpha)
        self.q = q
        return (Status.NOT_CONVERGED, alpha, ev, zero, opt.max_iterations, history,
                f"no convergence in {opt.max_iterations} iterations", contraction)


def _solve(M: NDArray, b: NDArray, max_condition: float):
    """(x, K, d, condition of Ms) for M x = b with Jacobi scaling (Ms = M / d dᵀ,
    K = Ms⁻¹), or the reason the system is singular."""
    d = np.sqrt(np.diag(M))
    if not (np.all(np.isfinite(d)) and np.all(d > 0)):
        return "the normal matrix is singular: an axis has no information in the used frames"
    Ms = M / np.outer(d, d)
    lam, V = np.linalg.eigh(0.5 * (Ms + Ms.T))
    if not lam[0] > lam[-1] / max_condition:
        cond = f"{lam[-1] / lam[0]:.1e}" if lam[0] > 0 else "infinite"
        return (f"the normal matrix is singular (condition {cond} > {max_condition:.0e}): "
                f"an axis is unobservable with this geometry and these errors")
    K = (V / lam) @ V.T
    return (K @ (b / d)) / d, K, d, float(lam[-1] / lam[0])


def solve_fused(obs: Observations, weights: WeightModel, alpha0: NDArray,
                gravity: GravityRows | None, syst: Systematics,
                opt: ProcessorOptions = ProcessorOptions()):
    """The fused estimate from ``alpha0`` (3,): returns ``(Solution, FusedFit | None)``
    (the fit for converged solutions).  ``gravity`` None gives the RR-only estimate with
    the systematic states (used for the gravity tilt check)."""
    model = _Model(obs, weights, gravity, syst, opt)
    active = _observed_masks(obs, opt).active
    alpha = np.array(alpha0, dtype=float)
    history = [alpha]
    ev = evaluate(obs, alpha, weights)
    alpha, ev, accepted, screened = robust_start(obs, weights, alpha, ev, active, (0, 1, 2), opt)
    if screened:
        history.append(alpha)

    def edit(a, e):
        return _edit(obs, e, active, opt, model.residual(e, a, model.q))

    out = edit_rounds(model.round, edit, alpha, ev, accepted, opt)
    history.extend(out.history)
    status, alpha, ev = out.status, out.alpha, out.ev
    _, used, edited, singular = frame_classes(obs, ev, out.accepted, opt)
    message = "" if status is Status.CONVERGED else out.detail
    fit = None
    N_alpha = np.zeros((3, 3))
    if status is Status.CONVERGED:
        K, d, r, w, J, kinds, cost, red, cond = model.system
        # χ²: the quadratic model's minimum over every state (the priors are rows)
        chi2 = converged_minimum(cost, red, cond)
        chi2 = (fit_cost(r, w, J) if chi2 is None else chi2) * model.G   # floats: inf at most
        fit = FusedFit(K, d, model.G, r, w, J, kinds, model.q.copy(), chi2, syst)
        P = fit.covariance()[:3, :3]
        sig = np.sqrt(np.abs(np.diag(P)))
        if not np.all(np.isfinite(P)) or sig.max() > opt.max_sigma_rad:
            worst = float(np.nanmax(np.where(np.isfinite(sig), sig, np.inf)))
            status = Status.UNOBSERVABLE
            message = (f"the weakest axis has sigma {math.degrees(worst):.4g} deg > "
                       f"{math.degrees(opt.max_sigma_rad):.4g} deg: the RR frames, the gravity "
                       f"vector and the declared errors cannot give an attitude "
                       f"(residual RMS {_rms_z(ev, used):.2g} of the declared sigma)")
            fit = None
        else:
            N_alpha = np.linalg.inv(P) / weights.scale
        alpha = alpha + out.final
        history.append(alpha)
    sol = Solution(status, alpha, N_alpha, out.iterations, out.rounds, used, edited, singular,
                   ev, ev.sigma_shaft, ev.sigma_trunnion, np.array(history), message,
                   (0, 1, 2), weights.scale, out.cycle)
    return sol, fit

