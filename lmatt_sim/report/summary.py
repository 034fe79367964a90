"""The terminal summary of a run: truth, estimate, error, 3σ and pass/fail per axis."""

from __future__ import annotations

import math
import textwrap
from pathlib import Path

from estimators.attitude.diagnosis import number

__all__ = ["format_run_summary", "format_truth_check"]

_SOURCES = {"rr_noise": "RR noise", "gravity": "gravity", "rr_bias": "RR bias",
            "time_tag": "time tags", "csm_position": "CSM ephemeris", "lm_vector": "LM vector"}
_AXES = ("alpha1 (about local vertical)", "alpha2 (about displaced east)",
         "alpha3 (about displaced north)")


def _estimate_block(e) -> list[str]:
    r, cfg = e.result, e.config
    head = (f"  estimate {e.name} (mode {cfg.mode}, batch{'es' if len(cfg.batches) > 1 else ''} "
            f"{', '.join(cfg.batches)}, LM vector {cfg.lm_vector}): {r.status.value}")
    if not r.has_estimate:
        verdict = "as expected" if e.as_expected else f"EXPECTED {cfg.expect}"
        return [f"{head} ({verdict})", f"    {r.message}"]
    lines = [f"{head} in {r.iterations} iterations, {r.frames_used} frames used, "
             f"{r.frames_rejected} rejected, {r.frames_invalid} invalid"
             + ("" if e.as_expected else f" (EXPECTED {cfg.expect})")]
    lines.append(f"    {'':30s}{'truth [deg]':>13s}{'estimate [deg]':>16s}{'error [deg]':>13s}"
                 f"{'3 sigma [deg]':>15s}  |error| <= 3 sigma")
    for k, axis in enumerate(_AXES):
        err, s3 = e.error_rad[k], 3.0 * r.sigma_rad[k]
        verdict = "pass" if abs(err) <= s3 + 1e-15 else "FAIL"
        lines.append(f"    {axis:30s}{math.degrees(e.truth_alpha_rad[k]):13.4f}"
                     f"{math.degrees(r.alpha_rad[k]):16.4f}{math.degrees(err):13.4f}"
                     f"{math.degrees(s3):15.4f}  {verdict}")
    lines.append(f"    total attitude error {math.degrees(e.total_error_rad):.4f} deg; NEES "
                 f"{e.nees:.2f} over {e.nees_dof} axes; residual RMS {r.residual_rms_sigma[0]:.2f} "
                 f"(shaft), {r.residual_rms_sigma[1]:.2f} (trunnion) sigma")
    budget = r.budget.sigma_rad
    terms = [f"{_SOURCES[k]} {'/'.join(f'{math.degrees(x) * 1e3:.2f}' for x in v)}"
             for k, v in budget.items() if v.any()]
    lines.append(f"    1 sigma budget [mdeg, alpha1/2/3]: {'; '.join(terms)}")
    f = r.fit
    lines.append(f"    fit: chi2 {number(f.chi2)} for {f.dof} degrees of freedom, p = {f.p_value:.3g} "
                 f"({'ok' if f.ok else 'POOR FIT'})")
    t = r.tilt_check
    if t is not None:
        lines.append(f"    gravity tilt check ({', '.join(t.gravity)}): chi2 {number(t.chi2)} for 2 "
                     f"degrees of freedom, p = {t.p_value:.3g} ({'ok' if t.ok else 'POOR FIT'})")
    if r.message:
        lines.append(f"    {r.message}")
    return lines


def format_truth_check(check) -> str:
    """One line on the settled truth's convergence verdict (``lmatt run --truth-check``)."""
    step = f"{1e3 * check.timestep_s:g} ms"
    if check.status == "converged":
        return (f"truth check: converged: halving the {step} step moves the attitude by "
                f"{check.diff_deg:.4f} deg (tolerance {check.tolerance_deg:g})")
    if check.status == "chaotic":
        from ..surface.truth_check import PERTURB_M, PERTURB_M_S
        return (f"truth check: chaotic: starts {1e3 * PERTURB_M_S:g} mm/s and "
                f"{1e2 * PERTURB_M:g} cm apart settle up to "
                f"{check.spread_deg:.3f} deg from their mean, and halving the {step} step draws from the same outcomes (shift "
                f"{check.shift_deg:.3f} deg, p = {check.p_value:.2f}); the truth is known to "
                f"{check.spread_deg:.3f} deg")
    if check.status == "failed":
        return f"truth check: FAILED: {check.error}"
    q = ("" if check.diff_quarter_deg is None else
         f"; half against quarter step {check.diff_quarter_deg:.3f} deg")
    return (f"truth check: NOT CONVERGED: halving the {step} step moves the attitude by "
            f"{check.diff_deg:.3f} deg, beyond what the start changes (shift {check.shift_deg:.3f} "
            f"deg, p = {check.p_value:.3f}){q}")


def format_run_summary(run) -> str:
    """A few lines for people; the numbers are those of ``result.json``."""
    truth = run.simulation.truth
    landed = truth.landed
    lines = [f"lmatt run {run.name}, seed {run.seed}"]
    lines += textwrap.wrap(run.scenario.description, 92, initial_indent="  ", subsequent_indent="  ")
    passes = ", ".join(f"{p.id} {p.radar.frames.raw.t_tag_s.size} frames" for p in truth.passes)
    lines.append(f"  settled after {landed.settle_time_s:.2f} s (simulated) at "
                 f"{math.degrees(landed.tilt_rad):.2f} deg tilt, strut strokes "
                 f"{' '.join(f'{x:.3f}' for x in landed.strut_stroke_m)} m; passes: {passes}")
    td = getattr(landed, "touchdown", None)
    if td is not None:
        v = td.touchdown_velocity_m_s
        lines.append(f"  touchdown at {-v[2]:.2f} m/s down, {math.hypot(v[0], v[1]):.2f} m/s across; "
                     f"peak {td.peak_deceleration_g:.2f} g; sinkage "
                     f"{' '.join(f'{100 * x:.1f}' for x in td.sinkage_m)} cm; load at rest "
                     f"{' '.join(f'{x / 1e3:.1f}' for x in td.pad_load_at_rest_n)} kN; skirt "
                     f"clearance {td.min_skirt_clearance_m:.2f} m; "
                     f"{'TIPPED OVER' if td.tipped else 'upright'}")
    if truth.post_landing is not None:
        lines.append(f"  post-landing settling at t = {truth.move_time_s:g} s changed the attitude "
                     f"by {math.degrees(truth.post_landing.attitude_change_rad):.3f} deg")
    check = getattr(run, "truth_check", None)
    if check is not None:
        lines.append("  " + format_truth_check(check))
    for e in run.estimates:
        lines += _estimate_block(e)
    if run.files:
        out = Path(next(iter(run.files.values()))).parent
        names = sorted(run.files)
        figs = [n for n in names if n.startswith("figures/")]
        others = [n for n in names if not n.startswith("figures/")]
        lines.append(f"  outputs in {out}: {', '.join(others)}"
                     + (f", {len(figs)} figures in figures/" if figs else ""))
        if "report.html" in run.files:
            lines.append(f"  read the report: {run.files['report.html']}")
        if "recording.rrd" in run.files:
            lines.append(f"  review the recording with: lmatt view {out}")
    timings = ", ".join(f"{k} {v:.2f} s" for k, v in run.timings_s.items())
    lines.append(f"  wall time: {timings}")
    return "\n".join(lines)
