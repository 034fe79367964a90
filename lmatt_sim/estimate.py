"""``lmatt estimate``: a telemetry file → the LM attitude, as JSON and as a table.

This is the boundary between files and the estimator: it checks the selections (batch
IDs, LM vector, gravity vector) against the file, runs
:func:`estimators.attitude.estimate_attitude`, and renders the result in the contract's
JSON (``docs/telemetry-format.md``) and a short human summary.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from importlib import metadata

import numpy as np

from estimators.attitude import (AttitudeResult, ProcessorOptions, Status, estimate_attitude,
                                 make_working_batch)

from .errors import InputError
from .telemetry import Telemetry

__all__ = ["EstimateRequest", "run_estimate", "result_to_json", "format_summary", "exit_code",
           "version"]


def version() -> str:
    """The installed lmatt version."""
    try:
        return metadata.version("lmatt")
    except metadata.PackageNotFoundError:  # running from a source tree
        return "0+unknown"


@dataclass(frozen=True)
class EstimateRequest:
    """What the operator selects (68-FM-125, "Initialization")."""

    batches: tuple[str, ...]
    lm_vector: str
    mode: str = "I"
    gravity: str | None = None
    gravity_sigma_rad: float = 0.0
    options: ProcessorOptions = ProcessorOptions()
    lm_position_sigma_m: float = 0.0


def _names(keys) -> str:
    keys = list(keys)
    return ", ".join(keys) if keys else "none"


def run_estimate(tel: Telemetry, req: EstimateRequest) -> AttitudeResult:
    """Check the request against the file and run the processor.

    Raises :class:`InputError` (exit code 2) naming the key path for selections the file
    cannot satisfy.
    """
    src = tel.source
    problems = []
    if not 1 <= len(req.batches) <= 2:
        problems.append(f"--batches: give one or two batch IDs (68-FM-125 processes at most "
                        f"two together), got {len(req.batches)}")
    if len(set(req.batches)) != len(req.batches):
        problems.append(f"--batches: a batch is named twice: {','.join(req.batches)}")
    for b in req.batches:
        if b not in tel.batches:
            problems.append(f"{src}: rr_batches: no batch with id {json.dumps(b)} "
                            f"(the file has {_names(tel.batches)})")
    if req.lm_vector not in tel.lm_vectors:
        problems.append(f"{src}: lm_vectors: no LM vector {json.dumps(req.lm_vector)} "
                        f"(the file has {_names(tel.lm_vectors)})")
    if req.mode not in ("I", "II"):
        problems.append(f"--mode: expected I or II, got {req.mode!r}")
    g_B = None
    gids = [g.id for g in tel.gravity_vectors]
    if req.mode == "II":
        if req.gravity is None:
            problems.append(f"--gravity: mode II takes alpha2 and alpha3 from a gravity vector; "
                            f"name one (gravity_vectors in {src} has {_names(gids)})")
        elif req.gravity not in gids:
            problems.append(f"{src}: gravity_vectors: no gravity vector with id "
                            f"{json.dumps(req.gravity)} (the file has {_names(gids)})")
        else:
            g_B = tel.gravity_vectors[gids.index(req.gravity)].g_B
    elif req.gravity is not None and req.gravity not in gids:
        problems.append(f"{src}: gravity_vectors: no gravity vector with id "
                        f"{json.dumps(req.gravity)} (the file has {_names(gids)})")
    if problems:
        raise InputError(problems)
    working = [make_working_batch(tel.batches[b], tel.shaft_rad_per_count,
                                  tel.trunnion_rad_per_count, tel.time_tag_offset_s)
               for b in req.batches]
    return estimate_attitude(working, tel.ephemeris, tel.lm_vectors[req.lm_vector], tel.weights,
                             mode=req.mode, gravity_B=g_B,
                             gravity_sigma_rad=req.gravity_sigma_rad,
                             gravity_vectors=tel.gravity_vectors,
                             lm_position_sigma_m=req.lm_position_sigma_m, options=req.options)


def _finite_or_none(x: float):
    return None if x is None or not math.isfinite(x) else float(x)


def result_to_json(res: AttitudeResult, req: EstimateRequest) -> dict:
    """The contract's result object (plus a few documented extras)."""
    ok = res.converged
    out = {
        "status": res.status.value,
        "mode": res.mode,
        "alpha_deg": np.degrees(res.alpha_rad).tolist() if ok else None,
        "sigma_deg": np.degrees(res.sigma_rad).tolist() if ok else None,
        "covariance_rad2": res.covariance_rad2.tolist() if ok else None,
        "iterations": res.iterations,
        "frames_used": res.frames_used,
        "frames_rejected": res.frames_rejected,
        "frames_invalid": res.frames_invalid,
        "frames_seed": res.frames_seed,
        "frames_singular": res.frames_singular,
        "residual_rms_rad": {"shaft": _finite_or_none(res.residual_rms_rad[0]),
                             "trunnion": _finite_or_none(res.residual_rms_rad[1])},
        "residual_rms_sigma": {"shaft": _finite_or_none(res.residual_rms_sigma[0]),
                               "trunnion": _finite_or_none(res.residual_rms_sigma[1])},
        "batches": list(res.batches),
        "lm_vector": req.lm_vector,
        "lm_position_sigma_m": req.lm_position_sigma_m,
    }
    if req.mode == "II":
        out["gravity_vector"] = req.gravity
        out["gravity_sigma_rad"] = req.gravity_sigma_rad
    if res.gravity_check is not None:
        gc = res.gravity_check
        out["gravity_check"] = {"max_angle_deg": math.degrees(gc.max_angle_rad),
                                "tolerance_deg": math.degrees(gc.tolerance_rad),
                                "passed": gc.passed, "compared": list(gc.compared),
                                "missing": list(gc.missing)}
    if res.message:
        out["message"] = res.message
    out["lmatt_version"] = version()
    return out


def format_summary(res: AttitudeResult, req: EstimateRequest) -> str:
    """A short table for people: α and σ in degrees, frame counts, residual statistics."""
    head = (f"LM attitude, mode {res.mode}, batch{'es' if len(res.batches) > 1 else ''} "
            f"{', '.join(res.batches)}, LM vector {req.lm_vector}")
    lines = [head]
    if res.converged:
        lines[0] += f": converged in {res.iterations} iterations"
        lines.append(f"  {'':28s}{'estimate [deg]':>15s}{'1 sigma [deg]':>15s}{'1 sigma [mrad]':>16s}")
        names = ["alpha1 (about local vertical)", "alpha2 (about displaced east)",
                 "alpha3 (about displaced north)"]
        for name, a, s in zip(names, np.degrees(res.alpha_rad), res.sigma_rad):
            lines.append(f"  {name:28s}{a:15.4f}{math.degrees(s):15.4f}{s * 1e3:16.3f}")
        rs, rt = res.residual_rms_rad
        zs, zt = res.residual_rms_sigma
        lines.append(f"  residual RMS: shaft {rs * 1e3:.3f} mrad ({zs:.2f} sigma), "
                     f"trunnion {rt * 1e3:.3f} mrad ({zt:.2f} sigma)")
    else:
        lines[0] += f": {res.status.value}"
        lines.append(f"  {res.message}")
    lines.append(f"  frames: {res.frames_used} used, {res.frames_rejected} rejected "
                 f"({res.frames_singular} near cos T = 0), {res.frames_invalid} invalid, "
                 f"{res.frames_seed} rate seed(s)")
    if res.gravity_check is not None:
        gc = res.gravity_check
        verdict = "passed" if gc.passed else "FAILED"
        lines.append(f"  gravity check: max angle {math.degrees(gc.max_angle_rad):.4f} deg "
                     f"over {', '.join(gc.compared) or 'no vectors'}, tolerance "
                     f"{math.degrees(gc.tolerance_rad):.4f} deg: {verdict}")
    return "\n".join(lines)


def exit_code(res: AttitudeResult) -> int:
    """0 converged; 3 the data cannot give an attitude."""
    return 0 if res.status is Status.CONVERGED else 3
