"""A run's output directory: written completely, or not at all.

:func:`write_run` writes, for a :class:`~lmatt_sim.scenario.run.RunResult`:

* ``telemetry.json`` — the ``lmatt-rr-telemetry`` file the estimates were made from;
* ``result.json`` — truth, every estimate with its per-axis and total attitude error, σ,
  NEES, status, the seed and the software versions (identical for the same scenario and
  seed: wall times go to ``timings.json``);
* ``report.html`` — the run for people: scenario, touchdown, each estimate with its error,
  σ, NEES, fit and error budget, and every figure embedded (:mod:`.page`);
* ``figures/<estimate>/*.png`` — residuals with ±3σ, observed and computed angles, the
  pass in the LM's sky with the RR coverage region, estimate minus truth with 3σ bars;
  ``figures/touchdown.png`` — strokes, pad loads and attitude over the touchdown;
* ``recording.rrd`` — the rerun recording (:mod:`.recording`; ``lmatt view DIR``);
* ``timings.json`` — wall time of settle, measurements, estimation, the truth check (with ``--truth-check``) and report (everything
  this module writes), and the time the figures and the recording took within it.

Outputs are written into a staging directory beside ``out_dir`` and moved into place only
when the run is complete, so a failed run leaves no partial output behind.  A run into the
directory of an earlier one then removes the earlier run's recording and figures that it
did not write itself (``--no-rerun``, ``--no-figures``, an estimate of another name):
``recording.rrd``, ``figures/touchdown.png`` and ``figures/<estimate>/<figure>.png`` of the
names lmatt writes, so no output of another run stays beside ``result.json``; no other
file is touched.  matplotlib and
rerun are imported only when figures or the recording are asked for.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import os
import shutil
import tempfile
import time
from pathlib import Path

from ..io.files import write_text_atomic
from ..io.progress import Progress
from ..io.telemetry import dumps_telemetry
from ..scenario.run import RunResult
from .document import estimate_section, run_sections, to_markdown, touchdown_of
from .features import features_under_pads
from .workers import FIGURES, RECORDING, Job, ReportWorkers

__all__ = ["write_run"]


def write_run(run: RunResult, out_dir: str | os.PathLike, *, record: bool = True,
              figures: bool = True, progress: bool = False,
              workers: ReportWorkers | None = None) -> RunResult:
    """Write the outputs of ``run`` into ``out_dir``; returns ``run`` with ``files`` (the
    final paths by output name) and the reporting times added to its timings: ``report``
    the wall time of writing everything (figures and recording included), ``figures`` and
    ``recording`` the time their drawing and writing took (in ``workers`` they overlap).

    ``workers``: :class:`~.workers.ReportWorkers` started before the run (``lmatt run``
    does), which draw the figures and write the recording concurrently; without them
    everything is done here, one after the other.  The files are the same either way."""
    t0 = time.perf_counter()
    timings = dict(run.timings_s)
    out = Path(out_dir)
    made = not out.exists()
    out.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(prefix=".lmatt-run-", dir=out))
    placed = None
    try:
        with contextlib.ExitStack() as stack:
            if workers is None:
                workers = stack.enter_context(ReportWorkers(processes=0))
            else:
                timings["report_start"] = workers.start_s
            files = _write_outputs(run, stage, out, timings, workers, record=record,
                                   figures=figures, progress=progress)
        timings["report"] = time.perf_counter() - t0
        write_text_atomic(stage / "timings.json", json.dumps(timings, indent=2) + "\n")
        files["timings.json"] = stage / "timings.json"
        placed = _place(stage, out, files)
        _remove_stale(out, placed)
    finally:
        shutil.rmtree(stage, ignore_errors=True)
        if placed is None and made:
            with contextlib.suppress(OSError):
                out.rmdir()              # the directory this run made, still empty
    return dataclasses.replace(run, timings_s=timings, files=placed)


#: The figures of an estimate: (function of :mod:`.figures`, file name, needs the truth).
ESTIMATE_FIGURES = (("residuals_figure", "residuals.png", False), ("angles_figure", "angles.png", False),
                    ("sky_figure", "sky.png", False), ("truth_figure", "truth_vs_estimate.png", True))
TOUCHDOWN_FIGURE = "figures/touchdown.png"
_FIGURES_MODULE = "lmatt_sim.report.figures"


def _figure_jobs(run: RunResult, stage: Path, touchdown) -> tuple[list[Job], dict[str, list[str]]]:
    """The figure jobs of ``run`` and the output-relative paths of each estimate's figures."""
    jobs, paths = [], {}
    for e in run.estimates:
        if not e.result.has_estimate:
            continue
        for function, name, needs_truth in ESTIMATE_FIGURES:
            rel = f"figures/{e.name}/{name}"
            args = (e.result, e.truth_alpha_rad, stage / rel) if needs_truth else (e.result, stage / rel)
            jobs.append(Job(FIGURES, _FIGURES_MODULE, function, args, note=f"{e.name} {name}"))
            paths.setdefault(e.name, []).append(rel)
    if touchdown is not None:
        jobs.append(Job(FIGURES, _FIGURES_MODULE, "touchdown_figure",
                        (touchdown.history, run.simulation.truth.landed.alpha_rad,
                         stage / TOUCHDOWN_FIGURE), note="touchdown.png"))
    return jobs, paths


def _write_outputs(run: RunResult, stage: Path, out: Path, timings: dict, workers: ReportWorkers,
                   *, record: bool, figures: bool, progress: bool) -> dict[str, Path]:
    files = {}
    doc = run.to_json()
    write_text_atomic(stage / "telemetry.json", dumps_telemetry(run.simulation.telemetry))
    files["telemetry.json"] = stage / "telemetry.json"
    write_text_atomic(stage / "result.json", json.dumps(doc, indent=2) + "\n")
    files["result.json"] = stage / "result.json"
    touchdown = touchdown_of(run)
    truth = run.simulation.truth
    features = [f["label"] for f in features_under_pads(truth.terrain, truth.landed)]
    jobs, figure_paths = _figure_jobs(run, stage, touchdown) if figures else ([], {})
    td_figures = (TOUCHDOWN_FIGURE,) if figures and touchdown is not None else ()
    sections = run_sections(doc, touchdown, features, figure_paths, td_figures)
    title = f"lmatt run {run.name}, seed {run.seed}"
    if record:
        estimate_text = {e["name"]: to_markdown(f"Estimate {e['name']}", [estimate_section(e)])
                         for e in doc["estimates"]}
        # the longest job first, so it starts while the figures are shared out
        jobs.insert(0, Job(RECORDING, "lmatt_sim.report.recording", "write_recording",
                           (run, stage / "recording.rrd"),
                           {"out_dir": out, "summary_markdown": to_markdown(title, sections),
                            "estimate_markdown": estimate_text, "touchdown": touchdown},
                           note="recording"))
    with Progress(len(jobs) + 1, "reporting", enabled=progress) as prog:
        _, spent = workers.run(jobs, on_done=lambda job: prog.update(note=job.note))
        for rel in [r for rels in figure_paths.values() for r in rels] + list(td_figures):
            files[rel] = stage / rel
        if record:
            files["recording.rrd"] = stage / "recording.rrd"
        from .page import render_page
        write_text_atomic(stage / "report.html", render_page(title, sections, stage))
        files["report.html"] = stage / "report.html"
        prog.update(note="report.html")
    timings.update(spent)
    return files


def _place(stage: Path, out: Path, files: dict[str, Path]) -> dict[str, Path]:
    """Move the staged files into ``out`` (each move atomic); return their final paths."""
    placed = {}
    for rel, path in files.items():
        target = out / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        os.replace(path, target)
        placed[rel] = target
    return placed


def _remove_stale(out: Path, placed: dict[str, Path]) -> None:
    """Remove the recording and the figures in ``out`` that this run did not write (left by
    an earlier run into the same directory), and figure directories left empty."""
    keep = {p.resolve() for p in placed.values()}
    figures = out / "figures"
    ours = {name for _, name, _ in ESTIMATE_FIGURES}
    stale = [out / "recording.rrd", out / TOUCHDOWN_FIGURE]
    if figures.is_dir():
        stale += [p for d in figures.iterdir() if d.is_dir() for p in d.iterdir()
                  if p.name in ours]
    for path in stale:
        if path.is_file() and path.resolve() not in keep:
            with contextlib.suppress(OSError):
                path.unlink()
    if figures.is_dir():
        for d in [d for d in figures.iterdir() if d.is_dir()] + [figures]:
            with contextlib.suppress(OSError):
                d.rmdir()                # only if empty
