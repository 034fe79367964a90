"""Why a fit failed: one line naming the statistic and the likely causes.

* χ² too large: for each candidate error — an RR bias, a wrong LM vector, a time-tag
  error, a CSM ephemeris error, and a wrong gravity vector where one is used — the χ² left
  when it is estimated freely (:func:`~estimators.attitude.fit.explained_chi2`, or on the
  fused mode's stacked rows).  Candidates whose free estimation passes the test are named,
  best first; when none does, the weights are too large (the real noise exceeds k1..k4)
  or several errors combine.
* χ² too small: the declared errors are larger than the residuals: the weights are too
  small (k1..k4 above the real noise) and every σ is overstated.
* the gravity tilt block failed (:mod:`~estimators.attitude.tilt`): the gravity vector,
  or the LM moved, or an RR systematic error that the RR data alone cannot see.
"""

from __future__ import annotations

import math

import numpy as np

from .fit import FitTest, explained_chi2, fit_cost, fit_test
from .tilt import TiltCheck

__all__ = ["CAUSES", "fit_message", "tilt_message", "number", "fused_candidates"]

CAUSES = {"rr_bias": "a radar bias", "lm_vector": "a wrong LM vector",
          "time_tag": "a time-tag error", "csm_position": "a CSM ephemeris error",
          "gravity": "a wrong gravity vector"}


def number(x: float) -> str:
    """A statistic for a message: fixed point for ordinary sizes, else scientific."""
    if not math.isfinite(x):
        return "inf" if x > 0 else str(x)
    return f"{x:.1f}" if 0.1 <= abs(x) < 1e6 or x == 0 else f"{x:.3e}"


def _p(x: float) -> str:
    return f"{x:.2g}"


def consider_candidates(r, w, A, cand: dict, n_extra_rows: int, scale: float) -> dict:
    """χ² left (true units) for each candidate H (RR rows, n_p) estimated freely, over RR
    rows followed by ``n_extra_rows`` other rows (zero in H)."""
    left = {}
    for name, H in cand.items():
        if n_extra_rows:
            H = np.vstack([H, np.zeros((n_extra_rows, H.shape[1]))])
        left[name] = explained_chi2(r, w, A, H, scale)
    return left


def fused_candidates(ffit, H_all: dict, gravity: bool) -> dict:
    """χ² left for each candidate of the fused fit ``ffit``
    (:class:`~estimators.attitude.fused.FusedFit`): an undeclared source (``H_all[name]``,
    RR rows) estimated freely; a declared one with its prior removed; the gravity rows."""
    n_rr = int(np.count_nonzero(ffit.kinds == 0))
    R = ffit.r.size
    syst = ffit.systematics
    left = {}
    names = list(H_all) + (["gravity"] if gravity else [])
    for name in names:
        if name == "gravity":
            E = np.zeros((R, 2))
            rows = np.flatnonzero(ffit.kinds == 1)
            E[rows, [0, 1]] = 1.0
        elif name in syst.sources:
            cols = syst.columns(name)
            prior_rows = np.flatnonzero(ffit.kinds == 2)[cols]
            E = np.zeros((R, cols.size))
            E[prior_rows, np.arange(cols.size)] = 1.0
        else:
            E = np.zeros((R, H_all[name].shape[1]))
            E[:n_rr] = H_all[name]
        left[name] = fit_cost(ffit.r, ffit.w, ffit.J, E, np.zeros(E.shape[1])) * ffit.G
    return left


def fit_message(fit: FitTest, rms_sigma: tuple[float, float], left: dict) -> str:
    """The reason of a failed χ² test (``left``: χ² left per candidate, for a high χ²)."""
    rms = f"residual RMS {rms_sigma[0]:.2f} sigma shaft, {rms_sigma[1]:.2f} sigma trunnion"
    tail = fit.significance / 2
    if fit.low:
        factor = 1.0 / max(math.sqrt(fit.chi2 / fit.dof), 1e-300) if fit.dof > 0 else math.inf
        return (f"the residuals are smaller than the declared errors allow: chi2 "
                f"{number(fit.chi2)} for {fit.dof} degrees of freedom (P(chi2 <= "
                f"{number(fit.chi2)}) = {_p(fit.p_lower)} < {tail:g}; {rms}); likely cause: "
                f"weights too small (k1..k4 above the real noise, about {factor:.3g} times), "
                f"so every sigma is overstated")
    head = (f"the residuals do not fit the declared errors: chi2 {number(fit.chi2)} for "
            f"{fit.dof} degrees of freedom (p = {_p(fit.p_value)} < {tail:g}; {rms})")
    order = sorted(left, key=left.get)
    fixes = [n for n in order if not fit_test(left[n], fit.dof, fit.significance).high]
    if fixes:
        named = " or ".join(f"{CAUSES[n]} (estimating it would leave chi2 {number(left[n])})"
                            for n in fixes)
        return f"{head}; likely cause: {named}; else weights too large (k1..k4 below the real noise)"
    tail_text = (f" (none alone explains it: estimating {CAUSES[order[0]]} would leave chi2 "
                 f"{number(left[order[0]])})") if order else ""
    return (f"{head}; likely causes: weights too large (k1..k4 below the real noise), a wrong "
            f"LM vector or a radar bias{tail_text}")


def tilt_message(t: TiltCheck) -> str:
    """The reason of a failed gravity tilt check."""
    (d2, d3), (s2, s3) = t.difference_rad, t.sigma_rad
    ids = ", ".join(t.gravity)
    what = (f"gravity vector{'s' if len(t.gravity) > 1 else ''} {ids}" if ids
            else "the gravity vector")
    return (f"the RR tilt disagrees with {what}: alpha2 differs by "
            f"{math.degrees(d2):.4g} deg ({abs(d2) / s2:.1f} sigma), alpha3 by "
            f"{math.degrees(d3):.4g} deg ({abs(d3) / s3:.1f} sigma) (chi2 {number(t.chi2)} for "
            f"2 degrees of freedom, p = {_p(t.p_value)} < {t.significance:g}); likely cause: "
            f"the gravity vector (or the LM moved, or an undeclared RR systematic: an LM "
            f"vector error across the track, a CSM ephemeris error or a radar bias, which "
            f"the RR data of one pass cannot tell from attitude)")
