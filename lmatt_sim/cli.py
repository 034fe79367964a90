"""The ``lmatt`` command line: ``run`` (a whole surface scenario: settle, sensors,
estimates, report), ``view`` (open a run's recording), ``estimate`` (68-FM-125 attitude from
a telemetry file), ``covariance`` (the 65-EG-11 covariance study), ``montecarlo`` (its
nonlinear Monte Carlo validation) and ``sweep`` (parameter sweeps and Monte Carlo runs of
any of them on dask).

Exit codes: 0 success; 2 invalid input (one line per problem on stderr, naming the file
and key path); 3 the data cannot give an attitude (for ``run``: an estimate did not end
with the status its scenario expects); 4 for ``estimate``: a poor fit (the residuals do
not fit the declared errors; alpha and sigma are still given; ``--accept-poor-fit`` makes it
0), for ``run``: the simulation failed (the LM did not settle, a MuJoCo warning, a pass
without trackable frames); 5 for ``sweep``: cases not done (a lost scheduler or an
interrupt; ``--resume`` finishes them); 6 for ``sweep``: every case recorded but the report
could not be made; 130 interrupted.  Bad input never shows a traceback.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

from .io.errors import InputError

__all__ = ["main", "build_parser"]

EXIT_OK, EXIT_INPUT, EXIT_NO_ATTITUDE, EXIT_SIMULATION = 0, 2, 3, 4
#: lmatt run --truth-check: the settled truth is not converged (or a check settle failed)
EXIT_TRUTH = 7


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors and exit code 2."""

    def error(self, message: str):  # noqa: D102 - argparse hook
        self.exit(EXIT_INPUT, f"{self.prog}: {message} (see {self.prog} --help)\n")


class _Version(argparse.Action):
    """``--version``, looked up only when asked for."""

    def __call__(self, parser, namespace, values, option_string=None):
        from . import version
        parser.exit(0, f"lmatt {version()}\n")


def _positive(kind):
    def conv(text: str):
        try:
            x = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a {kind.__name__}, got {text!r}") from None
        if not (math.isfinite(x) and x > 0):
            raise argparse.ArgumentTypeError(f"expected a positive finite number, got {text!r}")
        return x
    return conv


def _within(kind, lo, hi, open_low: bool = False, open_high: bool = False):
    """A number of ``kind`` in [lo, hi] (or with open ends); the range is in the message."""
    text_range = f"{'(' if open_low else '['}{lo:g}, {hi:g}{')' if open_high else ']'}"

    def conv(text: str):
        try:
            x = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected {'an integer' if kind is int else 'a number'} in {text_range}, "
                f"got {text!r}") from None
        ok = (math.isfinite(x) and (x > lo if open_low else x >= lo)
              and (x < hi if open_high else x <= hi))
        if not ok:
            raise argparse.ArgumentTypeError(f"expected a value in {text_range}, got {text!r}")
        return x
    return conv


def _seed(text: str) -> int:
    try:
        x = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a non-negative integer, got {text!r}") from None
    if x < 0:
        raise argparse.ArgumentTypeError(f"expected a non-negative integer, got {text!r}")
    return x


def _sigma(limit: float, zero: bool = False, low: float | None = None):
    """A 1σ option: a finite number > 0 (or >= 0, or >= ``low``) and at most ``limit``."""
    def conv(text: str) -> float:
        try:
            x = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        ok_low = x >= low if low is not None else (x >= 0 if zero else x > 0)
        if not (math.isfinite(x) and ok_low and x <= limit):
            bound = f">= {low:g}" if low is not None else (">= 0" if zero else "> 0")
            raise argparse.ArgumentTypeError(
                f"expected a number {bound} and <= {limit:g}, got {text!r}")
        return x
    return conv


def _sigmas(n: int, limit: float):
    """``n`` comma-separated 1σ values >= 0."""
    one = _sigma(limit, zero=True)

    def conv(text: str) -> tuple[float, ...]:
        parts = [p for p in text.split(",")]
        if len(parts) != n:
            raise argparse.ArgumentTypeError(f"expected {n} comma-separated numbers, got {text!r}")
        return tuple(one(p) for p in parts)
    return conv


def _non_negative(text: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (math.isfinite(x) and x >= 0):
        raise argparse.ArgumentTypeError(f"expected a non-negative finite number, got {text!r}")
    return x


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="lmatt", description="LM attitude on the lunar surface from rendezvous-radar "
                "angles (MSC IN 68-FM-125) and related analyses.")
    p.add_argument("--version", action=_Version, nargs=0, help="show the version and exit")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True

    r = sub.add_parser("run", help="simulate a scenario end to end: settle the LM, generate the radar "
                       "passes, estimate the attitude, write results, figures and a recording",
                       description="Run a scenario: the LM settles on the generated terrain in MuJoCo, "
                       "the CSM passes overhead, the rendezvous-radar and gravity telemetry is generated "
                       "and the attitude estimated; writes telemetry.json, result.json, figures and "
                       "recording.rrd into the output directory.")
    r.add_argument("scenario", nargs="?", metavar="SCENARIO",
                   help="scenario file (lmatt-scenario/1) or built-in name (default: nominal)")
    r.add_argument("--out", metavar="DIR", help="output directory (default: out/<scenario name>)")
    r.add_argument("--seed", type=_seed, metavar="N", help="seed (default: the scenario's)")
    r.add_argument("--no-rerun", action="store_true", help="do not write recording.rrd")
    r.add_argument("--no-figures", action="store_true", help="do not draw the report figures")
    r.add_argument("--truth-check", action="store_true",
                   help="check that the settled truth is converged: land it again at half the "
                   "timestep and, if that moves it by more than 0.01 deg, from perturbed starts "
                   "and at a quarter of the step (up to ten more settles, two at a time); the "
                   "verdict is result.json's truth_check; exit 7 when not converged")
    r.add_argument("--quiet", action="store_true", help="no progress and no summary")
    r.set_defaults(func=_cmd_run)

    v = sub.add_parser("view", help="open a run's recording in the rerun viewer",
                       description="Open OUT_DIR/recording.rrd (written by lmatt run) in the rerun "
                       "viewer shipped with rerun-sdk, on the layout generated for the run: the "
                       "landing site, the sky, a panel per estimate and batch, the touchdown.")
    v.add_argument("out_dir", metavar="OUT_DIR", help="output directory of lmatt run")
    v.set_defaults(func=_cmd_view)

    e = sub.add_parser("estimate", help="estimate the LM attitude from an lmatt-rr-telemetry file",
                       description="Estimate the LM attitude from rendezvous-radar shaft and trunnion "
                       "angles (and gravity vectors in modes II and fused) in an "
                       "lmatt-rr-telemetry/2 (or /1) file. Exit codes: 0 converged, 2 invalid "
                       "input, 3 no attitude, 4 a poor fit (alpha and sigma still written).")
    e.add_argument("file", metavar="FILE.json", help="telemetry file")
    e.add_argument("--batches", required=True, metavar="RR1[,RR2]",
                   help="one or two RR batch IDs to process together")
    e.add_argument("--lm-vector", required=True, metavar="ID",
                   help="LM position vector to use (e.g. LSD, PGNS, AGS)")
    e.add_argument("--mode", choices=["I", "II", "fused"], default="I",
                   help="I: all three rotations from RR data (default); II: alpha2, alpha3 from "
                   "the gravity vector, alpha1 from RR data; fused: RR data and gravity "
                   "vector(s) together")
    e.add_argument("--gravity", metavar="ID[,ID]", help="gravity vector ID (mode II: one; fused: "
                   "one or more, averaged as one measurement)")
    e.add_argument("--json", metavar="OUT.json", help="write the result as JSON (atomically)")
    e.add_argument("--figures", metavar="DIR", help="write report figures (PNG) into DIR: residuals "
                   "with 3 sigma, observed vs computed angles, the pass in the LM's sky")
    e.add_argument("--gravity-sigma-mrad", type=_sigma(1e3, low=1e-3), default=None, metavar="X",
                   help="gravity-vector direction error, 1 sigma per axis, at least 0.001 mrad "
                   "(overrides the file; default: the file's, else 0.05 mrad from the "
                   "simulator's IMU model)")
    e.add_argument("--lm-sigma-m", type=_sigma(1e7, zero=True), default=None, metavar="X",
                   help="LM-vector error, 1 sigma per axis (overrides the file's)")
    e.add_argument("--rr-bias-sigma-mrad", type=_sigmas(2, 1e3), default=None, metavar="S,T",
                   help="RR shaft and trunnion bias, 1 sigma (overrides the file's)")
    e.add_argument("--time-tag-sigma-ms", type=_sigma(1e6, zero=True), default=None, metavar="X",
                   help="time-tag error, 1 sigma (overrides the file's)")
    e.add_argument("--csm-sigma-m", type=_sigmas(3, 1e7), default=None, metavar="R,I,C",
                   help="CSM ephemeris error radial, in-track, cross-track, 1 sigma, constant "
                   "over a pass (overrides the file's)")
    e.add_argument("--gravity-tolerance-deg", type=_within(float, 0.0, 180.0, open_low=True,
                                                            open_high=True),
                   default=0.05, metavar="X", help="two batches: largest allowed angle between "
                   "gravity vectors, in (0, 180) (default 0.05)")
    e.add_argument("--edit-sigma", type=_within(float, 1.0, 1e6), default=4.0, metavar="K",
                   help="reject frames with residuals beyond K sigma (robustly scaled), K in "
                   "[1, 1e6] (default 4)")
    e.add_argument("--max-iterations", type=_within(int, 1, 10_000), default=25, metavar="N",
                   help="Gauss-Newton iteration limit per editing round, in [1, 10000] (default 25)")
    e.add_argument("--fit-significance", type=_within(float, 0.0, 1.0, open_low=True,
                                                       open_high=True),
                   default=0.001, metavar="X", help="significance of the goodness-of-fit "
                   "gate, in (0, 1): split between the chi-square test's two tails and the "
                   "gravity tilt check (default 0.001)")
    e.add_argument("--accept-poor-fit", action="store_true",
                   help="exit 0 on a poor fit (the JSON still says fit.ok: false)")
    e.add_argument("--quiet", action="store_true", help="no summary on stdout")
    e.set_defaults(func=_cmd_estimate)

    c = sub.add_parser("covariance", help="regenerate the 65-EG-11 Tables II and III (linear "
                       "covariance study of LEM ascent and rendezvous)",
                       description="Run the 65-EG-11 covariance study: the midcourse-criteria "
                       "grid (Table II) and every measurement scheme x initial covariance "
                       "(Table III), written as CSV, Markdown and PNG figures beside the note's "
                       "printed values.")
    _study_arguments(c, "covariance", "")
    c.set_defaults(func=_cmd_covariance)

    m = sub.add_parser("montecarlo", help="validate the covariance study by nonlinear Monte Carlo "
                       "(truth, EKF navigation, Lambert and terminal guidance)",
                       description="Simulate one measurement scheme x initial covariance of the "
                       "65-EG-11 study case by case: nonlinear truth, an extended Kalman filter fed "
                       "with sampled measurements, real midcourse (Lambert) and terminal corrections "
                       "with execution and IMU errors; compare the sample RMS dispersions, "
                       "navigation errors and delta-V with the linear covariance analysis.")
    _study_arguments(m, "montecarlo", "; its montecarlo section gives the defaults")
    m.add_argument("--scheme", metavar="NAME", help="measurement scheme (its 1-sigma Table III "
                   "section gives the criteria and report range)")
    m.add_argument("--section", metavar="ID", help="Table III section instead of --scheme (e.g. IIIa-2)")
    m.add_argument("--case", metavar="NAME", help="initial covariance case (e.g. pgncs_da)")
    m.add_argument("--cases", type=_positive(int), metavar="N", help="number of Monte Carlo cases")
    m.add_argument("--seed", type=_seed, metavar="S", help="study seed (non-negative integer)")
    m.add_argument("--corrections", choices=["own", "linear_schedule"],
                   help="own: each case's filter applies the midcourse criteria; linear_schedule: "
                   "midcourse corrections at the linear run's times")
    m.add_argument("--imu-errors", choices=["per_correction", "constant"],
                   help="IMU scale factor and misalignment drawn per correction (as the covariance "
                   "study) or once per case")
    m.set_defaults(func=_cmd_montecarlo)

    w = sub.add_parser("sweep", help="run a parameter sweep or Monte Carlo of an attitude scenario "
                       "or the covariance study on dask (lmatt-sweep/1 file)",
                       description="Validate every case of an lmatt-sweep/1 file, run them on a "
                       "local dask cluster (or an existing one), stream one row per case into a "
                       "Parquet dataset in DIR/rows, and write a summary report (DIR/report.md "
                       "and DIR/figures). Failed cases are recorded, not fatal; --resume runs "
                       "only the cases not yet in DIR.",
                       epilog="exit codes: 0 every case recorded (ok or failed); 2 invalid input, "
                       "nothing written; 5 cases not done (the scheduler or their tasks were "
                       "lost): the finished ones are kept, --resume runs the rest; 6 the report "
                       "could not be written (the results are complete); 130 interrupted. "
                       "See docs/sweeps.md.")
    w.add_argument("sweep", metavar="SWEEP.yaml", help="sweep file (lmatt-sweep/1)")
    where = w.add_mutually_exclusive_group()
    where.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                       help="run on an existing dask cluster (started with `dask scheduler` and "
                       "`dask worker`) instead of a local one")
    where.add_argument("--workers", type=_positive(int), metavar="N",
                       help="local cluster: N worker processes of one thread (default: the "
                       "number of CPUs)")
    w.add_argument("--connect-timeout", type=_positive(float), metavar="S", default=20.0,
                   help="seconds to wait for the scheduler, at the start and after losing it "
                   "(default: 20)")
    w.add_argument("--out", metavar="DIR", help="output directory (default: out/sweep/<name of "
                   "the sweep file>)")
    w.add_argument("--resume", action="store_true",
                   help="continue the sweep recorded in DIR: skip its finished cases")
    w.add_argument("--settle-cache", metavar="DIR", help="attitude scenarios: directory of settled "
                   "LM states shared by the workers (default: DIR/settle-cache; 'none' disables)")
    w.add_argument("--no-report", action="store_true", help="do not write the summary report")
    w.add_argument("--quiet", action="store_true", help="no progress bar and no summary")
    w.set_defaults(func=_cmd_sweep)
    return p


def _study_arguments(p: argparse.ArgumentParser, command: str, study_note: str) -> None:
    """The study file, ``--out`` and ``--quiet`` arguments of the 65-EG-11 commands."""
    p.add_argument("study", nargs="?", metavar="STUDY.yaml",
                   help="study file (lmatt-covariance-study/1; default: the built-in "
                   f"scenarios/covariance/study.yaml){study_note}")
    p.add_argument("--out", metavar="DIR", default=f"out/{command}",
                   help=f"output directory (default: out/{command})")
    p.add_argument("--quiet", action="store_true", help="no progress and no summary")


def _load_study(args):
    """The study a 65-EG-11 command names (default: the built-in one)."""
    from .rendezvous import DEFAULT_STUDY, load_study

    if args.study is None and not DEFAULT_STUDY.is_file():
        raise InputError(f"lmatt {args.command}: the built-in study {DEFAULT_STUDY} is not "
                         "installed (run from a source checkout or give STUDY.yaml)")
    return load_study(args.study if args.study is not None else DEFAULT_STUDY)


def _cmd_run(args) -> int:
    from pathlib import Path

    from .io.errors import SimulationError
    from .report import format_run_summary, write_run
    from .report.workers import FIGURES, RECORDING, ReportWorkers
    from .scenario import load_scenario, resolve_scenario, run_scenario

    path = resolve_scenario(args.scenario)
    scenario = load_scenario(args.scenario)
    name = path.stem
    out = Path(args.out) if args.out else Path("out") / name
    kinds = [k for k, asked in ((FIGURES, not args.no_figures), (RECORDING, not args.no_rerun)) if asked]
    # forked now, with the simulation's modules loaded (nothing is imported twice): the
    # reporting processes import matplotlib and rerun while this process settles the LM
    with ReportWorkers(kinds) as workers:
        try:
            run = run_scenario(scenario, args.seed, name=name, source=str(path),
                               progress=not args.quiet, check_truth=args.truth_check)
        except SimulationError as exc:
            print(f"lmatt run: {path}: the simulation failed: {exc}", file=sys.stderr)
            return EXIT_SIMULATION
        run = write_run(run, out, record=not args.no_rerun, figures=not args.no_figures,
                        progress=not args.quiet, workers=workers)
    if not args.quiet:
        print(format_run_summary(run))
    for e in run.estimates:
        if not e.as_expected:
            print(f"lmatt run: estimate {e.name}: {e.result.status.value} (expected "
                  f"{e.config.expect}): {e.result.message}", file=sys.stderr)
    check = run.truth_check
    truth_bad = check is not None and check.status not in ("converged", "chaotic")
    if truth_bad:
        print(f"lmatt run: {path}: the settled truth is {check.status}: "
              + (check.error if check.error else
                 f"halving the {1e3 * check.timestep_s:g} ms step moves it by {check.diff_deg:.3f} deg")
              + " (result.json truth_check)", file=sys.stderr)
    # an estimate that did not end as expected (3) before a truth not converged (7)
    return EXIT_NO_ATTITUDE if not run.ok else EXIT_TRUTH if truth_bad else EXIT_OK


def _cmd_view(args) -> int:
    from .report.view import open_viewer

    return open_viewer(args.out_dir)


#: ProcessorOptions fields and the lmatt estimate options that set them.
_OPTION_FLAGS = {"max_iterations": "--max-iterations", "edit_sigma": "--edit-sigma",
                 "gravity_tolerance_rad": "--gravity-tolerance-deg",
                 "fit_significance": "--fit-significance"}


def _cmd_estimate(args) -> int:
    from .estimate import (EstimateRequest, exit_code, format_summary, result_to_json,
                           run_estimate)
    from .estimate.outputs import output_problems, write_outputs
    from .io import load_telemetry

    batches = tuple(b.strip() for b in args.batches.split(",") if b.strip())
    gravity = (tuple(g.strip() for g in args.gravity.split(",") if g.strip())
               if args.gravity else None)
    try:
        from estimators.attitude import ProcessorOptions

        options = ProcessorOptions(max_iterations=args.max_iterations, edit_sigma=args.edit_sigma,
                                   gravity_tolerance_rad=math.radians(args.gravity_tolerance_deg),
                                   fit_significance=args.fit_significance)
    except ValueError as exc:      # the parser's ranges are the options' own: defensive
        lines = str(exc).split(": ", 1)[-1].split("; ")
        raise InputError([_flag_line(line) for line in lines]) from None
    mrad = (lambda x: None if x is None else x * 1e-3)
    req = EstimateRequest(batches, args.lm_vector, args.mode, gravity,
                          mrad(args.gravity_sigma_mrad), options, args.lm_sigma_m,
                          None if args.rr_bias_sigma_mrad is None
                          else tuple(x * 1e-3 for x in args.rr_bias_sigma_mrad),
                          mrad(args.time_tag_sigma_ms), args.csm_sigma_m, args.accept_poor_fit)
    problems = output_problems(args.json, args.figures)
    if problems:
        raise InputError(problems)
    tel = load_telemetry(args.file)
    res = run_estimate(tel, req)
    if not args.quiet:
        print(format_summary(res, req))
    if not res.converged:
        print(f"lmatt estimate: {res.status.value}: {res.message}", file=sys.stderr)
    for w in res.warnings:         # warnings go to stderr whatever --quiet says
        print(f"lmatt estimate: warning: {w}", file=sys.stderr)
    figures = {}
    if args.figures is not None and res.has_estimate:
        from .report.figures import render_figures
        figures = render_figures(res)
    text = None
    if args.json is not None:
        text = json.dumps(result_to_json(res, req), indent=2, allow_nan=False) + "\n"
    paths = write_outputs(args.json, text, args.figures, figures)
    if paths and not args.quiet:
        print(f"  figures: {', '.join(str(p) for p in paths)}")
    return exit_code(res, req.accept_poor_fit)


def _flag_line(line: str) -> str:
    """'edit_sigma must be in [1, 1e6], got 0.5' → '--edit-sigma: must be in ...'."""
    name, _, rest = line.partition(" ")
    return f"lmatt estimate: {_OPTION_FLAGS.get(name, name)}: {rest}"


def _cmd_covariance(args) -> int:
    from .rendezvous import run_study
    from .rendezvous.study.budget import study_budgets
    from .rendezvous.study.docking import docking_covariances
    from .rendezvous.study.report import StudyExtras, console_summary, write_outputs
    from .rendezvous.study.validity import validity_checks, warning_lines

    study = _load_study(args)
    res = run_study(study, progress=not args.quiet)
    extras = StudyExtras(study_budgets(res), docking_covariances(res), validity_checks(res))
    try:
        paths = write_outputs(res, extras, args.out)
    except OSError as exc:
        raise InputError(f"--out: cannot write {args.out}: {exc.strerror or exc}") from None
    if not args.quiet:
        print(console_summary(res, extras, args.out, len(paths)))
    # warnings are printed whatever --quiet says: a number that should not be trusted
    for line in warning_lines(extras.validity, {k: c.label for k, c in study.cases.items()}):
        print(line, file=sys.stderr)
    if res.problems:
        for k, t, name, what in res.problems:
            print(f"covariance error: {k.scheme} {k.case} ratio {k.ratio:g}: {name} at t = "
                  f"{t:.1f} s is not a covariance: {what}", file=sys.stderr)
        return EXIT_SIMULATION
    return EXIT_OK


def _cmd_montecarlo(args) -> int:
    from .rendezvous.montecarlo import build_setup, resolve_settings, run_montecarlo
    from .rendezvous.montecarlo.report import console_summary, write_outputs
    from .rendezvous.montecarlo.stats import disagreements, report_comparison

    study = _load_study(args)
    st = resolve_settings(study, scheme=args.scheme, section=args.section, case=args.case,
                          cases=args.cases, seed=args.seed, corrections=args.corrections,
                          imu_errors=args.imu_errors)
    setup = build_setup(study, st)
    batch = run_montecarlo(setup, progress=not args.quiet)
    try:
        paths = write_outputs(setup, batch, args.out)
    except OSError as exc:
        raise InputError(f"--out: cannot write {args.out}: {exc.strerror or exc}") from None
    if not args.quiet:
        print(console_summary(setup, batch, args.out, len(paths)))
    # printed whatever --quiet says: the linear numbers should not be trusted there
    for line in disagreements(setup, report_comparison(setup, batch), len(batch.rows)):
        print(line, file=sys.stderr)
    return EXIT_OK


#: lmatt sweep: cases not done (lost scheduler or workers); the finished ones are kept
EXIT_SWEEP_INCOMPLETE = 5
#: lmatt sweep: every case recorded, but the report could not be written
EXIT_SWEEP_REPORT = 6


def _cmd_sweep(args) -> int:
    from pathlib import Path

    from .sweep import run_sweep_file
    from .sweep.cluster import quiet_dask_logs

    # the engine reports a lost scheduler itself, in one line: no log lines or tracebacks
    quiet_dask_logs()
    out = Path(args.out) if args.out else Path("out") / "sweep" / Path(args.sweep).stem
    res = run_sweep_file(args.sweep, out, scheduler=args.scheduler, workers=args.workers,
                         resume=args.resume, settle_cache=args.settle_cache,
                         report=not args.no_report, progress=not args.quiet,
                         connect_timeout_s=args.connect_timeout)
    s = res.summary
    if not args.quiet:
        where = f" on {s.workers} worker(s), {s.live_workers} live at the end" if s.run_cases else ""
        print(f"lmatt sweep: {s.total_cases} cases ({s.skipped_cases} done before, {s.run_cases} "
              f"run now: {s.ok_cases} ok, {s.failed_cases} failed; {s.lost_cases} lost) in "
              f"{s.wall_s:.1f} s{where}; results in {out / 'rows'}")
        if res.report:
            print(f"  report: {res.report[0]}")
    _print_warnings(s)
    if not s.complete:
        why = s.stopped or f"their tasks were lost {_attempts()} times"
        print(f"lmatt sweep: {s.lost_cases} case(s) not done: {why}; the {s.skipped_cases + s.run_cases} "
              f"finished are in {out / 'rows'}; run the same command with --resume to finish",
              file=sys.stderr)
        return EXIT_SWEEP_INCOMPLETE
    if res.report_error:
        print(f"lmatt sweep: the report could not be written ({res.report_error}); the results "
              f"in {out / 'rows'} are complete; `--resume` writes the report again", file=sys.stderr)
        return EXIT_SWEEP_REPORT
    return EXIT_OK


#: distinct worker warnings printed after a sweep
_MAX_WARNINGS = 10
#: what the counted warnings mean, in the summary
_WARNING_PHRASES = {
    "SettleCacheWarning: rejected": "settle-cache entries rejected (settled again)",
    "SettleCacheWarning: unusable": "settles without the settle cache (it could not be used there)",
    "SettleCacheWarning: not stored": "settled states the cache could not store"}


def _print_warnings(s) -> None:
    """The warnings the sweep's tasks raised on their workers, once each, on stderr
    (printed whatever --quiet says: they say a result was had the slow way, or worse)."""
    if not s.warnings:
        return
    what = ", ".join(f"{n} {_WARNING_PHRASES.get(k, k)}" for k, n in sorted(s.warning_reasons.items()))
    print(f"lmatt sweep: {sum(s.warning_reasons.values())} warning(s) on the workers ({what}):",
          file=sys.stderr)
    top = sorted(s.warnings.items(), key=lambda kv: -kv[1])
    for msg, n in top[:_MAX_WARNINGS]:
        print(f"  {msg}" + (f" ({n} times)" if n > 1 else ""), file=sys.stderr)
    if len(top) > _MAX_WARNINGS:
        print(f"  ... and {len(top) - _MAX_WARNINGS} more distinct warning(s)", file=sys.stderr)


def _attempts() -> int:
    from .sweep.engine import MAX_ATTEMPTS
    return MAX_ATTEMPTS


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``lmatt`` console script; returns the exit code."""
    for stream in (sys.stdout, sys.stderr):
        # a terminal that cannot print a character gets an escape, never an exception
        if hasattr(stream, "reconfigure"):
            stream.reconfigure(errors="backslashreplace")
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        return args.func(args)
    except InputError as exc:
        for line in exc.problems:
            print(line, file=sys.stderr)
        return EXIT_INPUT
    except SystemExit as exc:  # argparse --help / errors
        return int(exc.code or 0)
    except KeyboardInterrupt:
        print("lmatt: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
