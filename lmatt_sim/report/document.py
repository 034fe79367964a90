"""The run described for people: sections of text and tables, rendered as Markdown.

:func:`run_sections` builds the document from the ``result.json`` document of a run, its
touchdown report (when the run has one) and the features under the pads: the scenario, the
touchdown (per-leg stroke, sinkage, loads; peak deceleration, settle time, skirt
clearance, tipped), every estimate (truth, estimate, error, σ, error in σ, NEES, status,
and — where the result carries them — the noise-only σ, the goodness of fit and the error
budget) and how to read the recording.  :func:`to_markdown` renders it for the recording's
text views; :mod:`.page` renders the same sections as ``report.html``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

__all__ = ["Table", "Section", "run_sections", "estimate_section", "to_markdown", "touchdown_of"]

LEGS = ("forward", "right", "aft", "left")


@dataclass(frozen=True)
class Table:
    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]


@dataclass(frozen=True)
class Section:
    title: str
    blocks: tuple = ()
    figures: tuple[str, ...] = ()        # output-relative paths of the section's figures


def _f(x, fmt=".4f"):
    return "—" if x is None or (isinstance(x, float) and not math.isfinite(x)) else format(x, fmt)


def touchdown_of(run):
    """The run's touchdown report (``LandedState.touchdown``), or None without one."""
    return getattr(run.simulation.truth.landed, "touchdown", None)


def _unit_label(name: str) -> tuple[str, str, float]:
    """(label, unit, scale) of a touchdown field from its name's unit suffix."""
    for suffix, unit, scale in (("_m_s2", "m/s²", 1.0), ("_m_s", "m/s", 1.0), ("_n", "kN", 1e-3),
                                ("_mm", "mm", 1.0), ("_m", "m", 1.0), ("_s", "s", 1.0),
                                ("_g", "g", 1.0), ("_deg", "deg", 1.0),
                                ("_rad", "deg", 180 / math.pi)):
        if name.endswith(suffix):
            return name[: -len(suffix)].replace("_", " "), unit, scale
    return name.replace("_", " "), "", 1.0


def _yes_no(name: str, v) -> str | None:
    """Flags (a bool, or a 0/1 number named like one) as yes/no; None otherwise."""
    if isinstance(v, (bool, np.bool_)) or (name in ("tipped",) and np.ndim(v) == 0):
        return "yes" if bool(v) else "no"
    return None


def touchdown_section(touchdown, landed_summary: dict) -> Section:
    """The touchdown: every summary figure of the report, per leg where it has one value per
    leg (several per leg joined with " / "), units from the field names."""
    blocks = [f"At rest after {landed_summary['settle_time_s']:.2f} s of simulated time (the "
              f"simulation's clock at rest), at {landed_summary['tilt_deg']:.2f}° tilt."]
    if touchdown is None:
        blocks.append("No touchdown time history was recorded for this run (strokes at rest: "
                      + ", ".join(f"{leg} {s:.3f} m" for leg, s in zip(LEGS, landed_summary["strut_stroke_m"]))
                      + ").")
        return Section("Touchdown", tuple(blocks))
    per_leg, scalars = [], []
    for f in fields(touchdown):
        if f.name == "history":
            continue
        v = getattr(touchdown, f.name)
        label, unit, scale = _unit_label(f.name)
        flag = _yes_no(f.name, v)
        if v is None:
            continue
        if flag is not None:
            scalars.append((label, flag))
        elif np.ndim(v) >= 1 and np.shape(v)[0] == len(LEGS):
            per_leg.append((f"{label} [{unit}]" if unit else label,
                            [" / ".join(_f(float(x) * scale, ".3f") for x in np.atleast_1d(row))
                             for row in np.asarray(v, dtype=float)]))
        elif np.ndim(v) == 1:
            values = ", ".join(_f(float(x) * scale, ".3f") for x in v)
            scalars.append((label, f"({values}) {unit}".strip()))
        elif np.ndim(v) == 0:
            text = _f(float(v) * scale, ".3f")
            scalars.append((label, text if text == "—" else f"{text} {unit}".strip()))
    if per_leg:
        blocks.append(Table(("",) + LEGS, tuple((lab,) + tuple(vals) for lab, vals in per_leg)))
    if scalars:
        blocks.append(Table(("quantity", "value"), tuple(scalars)))
    return Section("Touchdown", tuple(blocks))


def estimate_section(e: dict, figures: tuple[str, ...] = ()) -> Section:
    """One estimate of ``result.json`` (a dict of its ``estimates``)."""
    name = e["name"]
    verdict = "as expected" if e["as_expected"] else f"EXPECTED {e['expect']}"
    blocks = [f"Mode {e['mode']}, batches {', '.join(e['batches'])}, LM vector {e['lm_vector']}: "
              f"**{e['status']}** ({verdict})."]
    if e.get("message"):
        blocks.append(e["message"])
    if e.get("alpha_deg") is not None or e.get("error_deg") is not None:
        def at(key, k):
            v = e.get(key)
            return None if v is None else v[k]

        noise = e.get("sigma_noise_deg")
        rows = []
        for k in range(3):
            row = [f"α{k + 1}", _f(at("truth_alpha_deg", k)), _f(at("alpha_deg", k)),
                   _f(at("error_deg", k)), _f(at("sigma_deg", k)), _f(at("error_sigma", k), ".2f")]
            if noise is not None:
                row.append(_f(noise[k]))
            rows.append(tuple(row))
        header = ("axis", "truth [deg]", "estimate [deg]", "error [deg]", "σ [deg]", "error / σ")
        if noise is not None:
            header += ("σ noise only [deg]",)
        blocks.append(Table(header, tuple(rows)))
        within = e.get("within_3sigma")
        blocks.append(f"Total attitude error {_f(e.get('total_error_deg'))}° (composed rotations); NEES "
                      f"{_f(e.get('nees'), '.2f')} over {e.get('nees_dof')} axes; within 3σ on every "
                      f"axis: {'—' if within is None else 'yes' if within else 'NO'}; residual RMS "
                      f"{_f(e['residual_rms_sigma']['shaft'], '.2f')}σ (shaft), "
                      f"{_f(e['residual_rms_sigma']['trunnion'], '.2f')}σ (trunnion); "
                      f"{e['frames_used']} frames used, {e['frames_rejected']} rejected, "
                      f"{e['frames_invalid']} invalid.")
    fit = e.get("fit")
    if fit:
        blocks.append(f"Goodness of fit: χ² = {_f(fit.get('chi2'), '.1f')} on {fit.get('dof')} degrees of "
                      f"freedom, p = {_f(fit.get('p_value'), '.3g')}: "
                      f"{'consistent with the weights' if fit.get('chi2_ok', fit.get('ok')) else 'POOR FIT'}.")
        tilt = fit.get("gravity_tilt")
        if tilt:
            blocks.append(f"Gravity tilt check ({', '.join(tilt['gravity_vectors'])} against the "
                          f"{tilt['rr_estimate']} tilt): χ² = {_f(tilt.get('chi2'), '.2f')} on 2 "
                          f"degrees of freedom, p = {_f(tilt.get('p_value'), '.3g')}: "
                          f"{'consistent' if tilt.get('ok') else 'POOR FIT'}.")
    budget = e.get("error_budget_deg")
    if budget:
        blocks.append(Table(("error source", "α1 [deg]", "α2 [deg]", "α3 [deg]"),
                            tuple((src,) + tuple(_f(x) for x in v) for src, v in budget.items())))
    return Section(f"Estimate {name}", tuple(blocks), figures)


def run_sections(doc: dict, touchdown=None, features=(), figures: dict | None = None,
                 touchdown_figures: tuple[str, ...] = ()) -> list[Section]:
    """The sections of a run: ``doc`` its result.json, ``touchdown`` its touchdown report
    (or None), ``features`` the labels of what lies under the pads, ``figures`` the
    output-relative figure paths by estimate name and ``touchdown_figures`` those of the
    touchdown (only figures that were drawn)."""
    figures = figures or {}
    truth = doc["truth"]
    n_bad = sum(not e["as_expected"] for e in doc["estimates"])
    head = [doc["scenario"]["description"],
            f"Seed {doc['seed']}; lmatt {doc['versions']['lmatt']}, MuJoCo {doc['versions']['mujoco']}, "
            f"rerun-sdk {doc['versions']['rerun-sdk']}. "
            + ("Every estimate ended as the scenario expects." if n_bad == 0 else
               f"**{n_bad} estimate(s) did not end as the scenario expects.**")]
    secs = [Section("Scenario", tuple(head))]
    td = touchdown_section(touchdown, truth)
    blocks = list(td.blocks)
    blocks.append("Under the pads: " + ("; ".join(features) if features else "no crater or rock.") )
    if "post_landing" in truth:
        pl = truth["post_landing"]
        blocks.append(f"At mission time {pl['time_s']:g} s the soil yields by {pl['sink_depth_m'] * 100:.1f} cm "
                      f"and the attitude changes by {pl['attitude_change_deg']:.3f}°.")
    if "truth_check" in doc:            # lmatt run --truth-check
        from ..surface.truth_check import TruthCheck
        from .summary import format_truth_check
        line = format_truth_check(TruthCheck(**doc["truth_check"])).replace("truth check: ", "", 1)
        blocks.append(f"Truth check: {line}.")
    secs.append(Section(td.title, tuple(blocks), tuple(touchdown_figures)))
    for e in doc["estimates"]:
        secs.append(estimate_section(e, tuple(figures.get(e["name"], ()))))
    return secs


def _md_table(t: Table) -> str:
    lines = ["| " + " | ".join(t.header) + " |", "|" + "---|" * len(t.header)]
    lines += ["| " + " | ".join(r) + " |" for r in t.rows]
    return "\n".join(lines)


def to_markdown(title: str, sections) -> str:
    out = [f"# {title}"]
    for s in sections:
        out.append(f"## {s.title}")
        for b in s.blocks:
            out.append(_md_table(b) if isinstance(b, Table) else b)
    return "\n\n".join(out) + "\n"
