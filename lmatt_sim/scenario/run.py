"""One scenario end to end: settle → CSM passes → telemetry → estimates, judged.

:func:`run_scenario` serves ``lmatt run``, the tests and parameter sweeps.  It returns a
:class:`RunResult`: the simulation, every estimate judged against the truth
(:class:`EstimateOutcome`: error by composing rotations, NEES), the wall time of each
phase, and the ``result.json`` document (:meth:`RunResult.to_json`, identical for the same
scenario and seed).  :func:`lmatt_sim.report.outputs.write_run` writes the output directory.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from estimators.attitude import AttitudeResult
from estimators.conventions import C_BL_from_alpha, rotation_angle, wrap_pi

from .. import version
from ..estimate import result_to_json, run_estimate
from ..io.progress import Progress
from ..surface.simulate import SimulationResult, simulate
from ..surface.truth_check import TruthCheck
from .file import EstimateConfig, Scenario

__all__ = ["EstimateOutcome", "RunResult", "run_scenario", "check_run_truth", "RESULT_FORMAT"]

RESULT_FORMAT = "lmatt-run-result/1"


@dataclass(frozen=True)
class EstimateOutcome:
    """One estimate of a run, judged against the truth.

    ``truth_alpha_rad`` (3,) is the true attitude during the first batch.  For a converged
    estimate: ``error_rad`` (3,) the state-space error wrap(α̂ − α) (what the covariance
    describes), ``total_error_rad`` the angle of the rotation between estimated and true
    attitude, ``nees`` eᵀP⁻¹e over the ``nees_dof`` axes with σ > 0.
    """

    config: EstimateConfig
    result: AttitudeResult
    truth_alpha_rad: NDArray
    error_rad: NDArray | None
    total_error_rad: float | None
    nees: float | None
    nees_dof: int

    @property
    def name(self) -> str:
        return self.config.name

    @property
    def as_expected(self) -> bool:
        """The status is the one the scenario expects (``converged`` unless stated)."""
        return self.result.status.value == self.config.expect

    @property
    def within_3sigma(self) -> bool | None:
        if self.error_rad is None:
            return None
        return bool(np.all(np.abs(self.error_rad) <= 3.0 * self.result.sigma_rad + 1e-15))


@dataclass(frozen=True)
class RunResult:
    """What :func:`run_scenario` produced.  ``files`` maps output names to their paths
    (empty without ``out_dir``)."""

    scenario: Scenario
    name: str
    source: str
    seed: int
    simulation: SimulationResult
    estimates: tuple[EstimateOutcome, ...]
    timings_s: dict[str, float]
    files: dict[str, Path] = field(default_factory=dict)
    truth_check: TruthCheck | None = None

    @property
    def ok(self) -> bool:
        """Every estimate ended with its expected status."""
        return all(e.as_expected for e in self.estimates)

    def to_json(self) -> dict:
        """The ``result.json`` document (deterministic for a scenario and seed)."""
        return {
            "format": RESULT_FORMAT,
            "scenario": {"name": self.name, "source": self.source,
                         "description": self.scenario.description},
            "seed": self.seed,
            "versions": _versions(),
            "truth": self.simulation.truth.summary(),
            "estimates": [_estimate_json(e) for e in self.estimates],
            "ok": self.ok,
        } | ({} if self.truth_check is None else {"truth_check": self.truth_check.to_json()})

    def rows(self) -> list[dict]:
        """One flat row per estimate (for tables and sweeps); angles in degrees."""
        rows = []
        for e in self.estimates:
            r = e.result
            row = {"scenario": self.name, "estimate": e.name, "seed": self.seed,
                   "status": r.status.value, "expected": e.config.expect,
                   "as_expected": e.as_expected, "message": r.message,
                   "frames_used": r.frames_used, "frames_rejected": r.frames_rejected,
                   "total_error_deg": _deg(e.total_error_rad), "nees": e.nees,
                   "nees_dof": e.nees_dof, "within_3sigma": e.within_3sigma}
            for k in range(3):
                row[f"truth_alpha{k + 1}_deg"] = math.degrees(e.truth_alpha_rad[k])
                row[f"alpha{k + 1}_deg"] = _deg(None if r.alpha_rad is None else r.alpha_rad[k])
                row[f"sigma{k + 1}_deg"] = _deg(None if r.sigma_rad is None else r.sigma_rad[k])
                row[f"error{k + 1}_deg"] = _deg(None if e.error_rad is None else e.error_rad[k])
            row.update({f"time_{k}_s": v for k, v in self.timings_s.items()})
            rows.append(row)
        return rows


def _deg(x):
    return None if x is None else math.degrees(float(x))


def _versions() -> dict:
    out = {"lmatt": version()}
    for dist in ("mujoco", "numpy", "scipy", "rerun-sdk"):
        try:
            out[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            out[dist] = None
    return out


def _estimate_json(e: EstimateOutcome) -> dict:
    doc = result_to_json(e.result, e.config.request())
    doc.pop("lmatt_version", None)
    doc.update({
        "name": e.name,
        "expect": e.config.expect,
        "as_expected": e.as_expected,
        "truth_alpha_deg": np.degrees(e.truth_alpha_rad).tolist(),
        "error_deg": None if e.error_rad is None else np.degrees(e.error_rad).tolist(),
        "error_sigma": None if e.error_rad is None else
        [float(x / s) if s > 0 else None for x, s in zip(e.error_rad, e.result.sigma_rad)],
        "total_error_deg": _deg(e.total_error_rad),
        "nees": e.nees, "nees_dof": e.nees_dof,
        "within_3sigma": e.within_3sigma,
    })
    return doc


def _judge(cfg: EstimateConfig, res: AttitudeResult, sim: SimulationResult) -> EstimateOutcome:
    truth = {p.id: p.alpha_rad for p in sim.truth.passes}[cfg.batches[0]]
    if not res.has_estimate:          # converged and poor_fit results carry α and σ
        return EstimateOutcome(cfg, res, truth, None, None, None, 0)
    # the state-space error, which the covariance describes
    err = wrap_pi(res.alpha_rad - truth)
    # the attitude error, by composing rotations
    total = float(rotation_angle(C_BL_from_alpha(res.alpha_rad), C_BL_from_alpha(truth)))
    axes = np.flatnonzero(res.sigma_rad > 0)
    P = res.covariance_rad2[np.ix_(axes, axes)]
    e = err[axes]
    # NEES = eᵀ P⁻¹ e
    nees = float(e @ np.linalg.solve(P, e)) if axes.size else None
    return EstimateOutcome(cfg, res, truth, err, total, nees, int(axes.size))


def check_run_truth(scenario: Scenario, seed: int, sim: SimulationResult, *,
                    progress: bool = False, jobs: int | None = None) -> TruthCheck:
    """Is the run's settled truth converged?  The verdict of
    :func:`~lmatt_sim.surface.truth_check.check_truth` on the run's own touchdown, with
    its settle as the reference: one more settle at half the step, up to nine more (the
    perturbed starts, the quarter step) when it moved; ``jobs`` processes (default: up
    to 2, the cores this process may use)."""
    import os
    from concurrent.futures import ProcessPoolExecutor
    from concurrent.futures.process import BrokenProcessPool

    from ..surface.truth_check import TOLERANCE_DEG, Settled, TouchdownCase, check_truth

    landed = sim.truth.landed
    cfg = scenario.simulation()
    ref = Settled(landed.C_BL, np.degrees(landed.alpha_rad), float(landed.touchdown.settle_time_s),
                  float(sim.timings_s.get("settle", 0.0)), int(landed.steps))
    jobs = jobs or max(1, min(2, len(os.sched_getaffinity(0))))
    stages = ("half step", "perturbed starts", "quarter step")
    with Progress(len(stages), "truth check", enabled=progress) as prog, \
            ProcessPoolExecutor(max_workers=jobs) as pool:
        started = []

        def stage(name: str) -> None:        # told before each stage: the one before is done
            prog.update(1 if started else 0, note=name)
            started.append(name)
        try:
            check = check_truth(TouchdownCase(cfg, seed), cfg.physics.timestep_s, map=pool.map,
                                reference=ref, on_stage=stage)
        except BrokenProcessPool as exc:     # a worker killed (memory, a signal): a verdict too
            check = TruthCheck("failed", cfg.physics.timestep_s, TOLERANCE_DEG,
                               error=f"a settling process died: {exc}")
        prog.update(len(stages) - prog.count, note=check.status)
    return check


def run_scenario(scenario: Scenario, seed: int | None = None, *, name: str = "scenario",
                 source: str = "", progress: bool = False, settle_cache=None,
                 check_truth: bool = False) -> RunResult:
    """Run ``scenario`` (with ``seed``, default the scenario's) end to end, in memory;
    with ``check_truth``, the settled truth's convergence verdict too
    (:func:`check_run_truth`, ``RunResult.truth_check``).

    Raises :class:`~lmatt_sim.io.errors.SimulationError` when the simulation fails (the LM
    did not settle, a MuJoCo warning, a pass without trackable frames).  Write the outputs
    with :func:`lmatt_sim.report.outputs.write_run`.
    """
    seed = scenario.seed if seed is None else int(seed)
    kwargs = {} if settle_cache is None else {"settle_cache": settle_cache}
    sim = simulate(scenario.simulation(), seed, progress=progress, **kwargs)
    timings = dict(sim.timings_s)

    t0 = time.perf_counter()
    outcomes = []
    with Progress(len(scenario.estimates), "estimation", enabled=progress) as prog:
        for cfg in scenario.estimates:
            res = run_estimate(sim.telemetry, cfg.request())
            outcomes.append(_judge(cfg, res, sim))
            prog.update(note=f"{cfg.name}: {res.status.value}")
    timings["estimation"] = time.perf_counter() - t0
    check = None
    if check_truth:
        t0 = time.perf_counter()
        check = check_run_truth(scenario, seed, sim, progress=progress)
        timings["truth_check"] = time.perf_counter() - t0
    return RunResult(scenario, name, source, seed, sim, tuple(outcomes), timings,
                     truth_check=check)
