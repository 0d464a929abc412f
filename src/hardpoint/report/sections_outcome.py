"""The study report's outcome sections: the summary, the curves through the stroke and the
chosen design.

Part of :mod:`hardpoint.report.sections`, which re-exports every name.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from hardpoint.change import change_text, pct_text
from hardpoint.kinematics.responses import baseline_kpi_deg
from hardpoint.kinematics.sweep import Sweep
from hardpoint.names import RESPONSE_DESCRIPTIONS
from hardpoint.optim.build_ready_report import NEAR_BOX_MM, BuildReadySummary
from hardpoint.plotting import draw_and_save
from hardpoint.plotting.bands import constraint_bands
from hardpoint.report import html as report
from hardpoint.report import interactive
from hardpoint.report.results import (
    Optimization,
    operating_range_mm,
)
from hardpoint.report.sections_common import (
    ACTIVE_MARGIN,
    GUARD_DESCRIPTIONS,
    PASSAGE,
    WEAR_NAMES,
    _travel,
    next_step,
)
from hardpoint.report.sections_designs import build_ready_facts, robust_facts
from hardpoint.report.sections_extras import drive_wear_facts
from hardpoint.tyre.model import TyreModel
from hardpoint.tyre.wear import effect_over_ranges

if TYPE_CHECKING:
    from hardpoint.report.study_report import StudyResults

# ------------------------------------------------------------------------------ summary


def _outcome(opt: Optimization, br: BuildReadySummary | None) -> str:
    if not opt.feasible:
        return "no feasible design: the least-violating one is shown"
    if br is None:
        return "feasible compromise design, on paper (no build-ready stage)"
    return ("build-ready design" if br.met else
            "NOT build-ready: the highest-yield design found is shown")


def _active_limits(opt: Optimization, br: BuildReadySummary | None) -> tuple[str, str]:
    """The constraints at or near their limit at the delivered design, counted: within
    1 sigma of its build scatter (build-ready), else within :data:`ACTIVE_MARGIN`."""
    if br is not None:
        d = br.designs["delivered"]
        near = d.near_limits(br.sigma)
        return (f"{len(near)} of {len(d.margins)} constraints within 1 σ of their build scatter "
                f"of a limit" + (f": {', '.join(near)}" if near else "")
                + f"; the nearest, {min(d.margins, key=lambda k: d.margins[k] / br.sigma[k])},"
                f" {min(m / br.sigma[k] for k, m in d.margins.items()):.1f} σ inside",
                "warn" if near else "good")
    near = tuple(c.name for c in opt.constraints if c.margin < ACTIVE_MARGIN)
    return (f"{len(near)} of {len(opt.constraints)} constraints on their limit (margin below "
            f"{ACTIVE_MARGIN:g})" + (f": {', '.join(near)}" if near else ""),
            "warn" if near else "good")


SIDE_EFFECT_SHARE = 0.5
"""A curve the objectives do not see is named in the summary when its range or its mean
moves by more than this share of the baseline's (or its sign flips)."""

SIDE_EFFECT_CURVES: tuple[tuple[str, str, str], ...] = (
    ("scrub_radius_mm", "scrub radius", "mm"),
    ("trail_mm", "mechanical trail", "mm"),
    ("wheel_center_x_shift_mm", "wheel-centre fore-aft shift (recession)", "mm"),
    ("caster_deg", "caster", "deg"),
    ("kpi_deg", "KPI", "deg"),
)
"""The curves checked for side effects: (metric, name, unit)."""


def side_effects(before: Sweep, after: Sweep) -> list[str]:
    """One sentence for each curve of :data:`SIDE_EFFECT_CURVES` whose sign flips, or whose
    range or mean over the stroke moves by more than :data:`SIDE_EFFECT_SHARE` of the
    baseline's."""
    out = []
    for metric, name, unit in SIDE_EFFECT_CURVES:
        b = np.asarray(getattr(before, metric), dtype=float).ravel()
        a = np.asarray(getattr(after, metric), dtype=float).ravel()
        if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
            continue
        b_lo, b_hi, a_lo, a_hi = b.min(), b.max(), a.min(), a.max()
        span = f"{b_lo:+.1f} … {b_hi:+.1f} → {a_lo:+.1f} … {a_hi:+.1f} {unit}"
        flips = (b_lo > 0.0 and a_hi < 0.0) or (b_hi < 0.0 and a_lo > 0.0)
        rb, ra = b_hi - b_lo, a_hi - a_lo
        mb, ma = float(np.mean(b)), float(np.mean(a))
        scale = max(abs(mb), rb, 1e-9)
        parts = []
        if flips:
            parts.append("changes sign")
        if abs(ma - mb) > SIDE_EFFECT_SHARE * scale:
            parts.append(f"moves from a mean of {mb:+.2f} to {ma:+.2f} {unit}")
        if rb > 0.0 and abs(ra - rb) > SIDE_EFFECT_SHARE * rb:
            parts.append(f"ranges over {ra:.2f} {unit} where the baseline's ranges over "
                         f"{rb:.2f}")
        if parts:
            out.append(f"the {name} " + " and ".join(parts) + f" ({span})")
    return out


def foreign_window_blocks(results: StudyResults) -> list[Any]:
    """A warning when a study of another corner keeps the lunar rover's windows."""
    from hardpoint.io.study_file import foreign_windows, foreign_windows_note

    kept = foreign_windows(results.settings)
    return [report.Text(foreign_windows_note(kept).removeprefix("note: ").capitalize(),
                        "warn")] if kept else []


def side_effect_blocks(results: StudyResults) -> list[Any]:
    """The side effects of the delivered design that no objective sees, in one warning."""
    effects = side_effects(results.baseline.sweep, results.chosen_design.sweep)
    if not effects:
        return []
    return [report.Text("What the objectives do not see (read the curves before building): "
                        + "; ".join(effects) + ".", "warn")]


def _headline(results: StudyResults) -> str:
    """The result in one sentence: the design delivered, its yield and what changed."""
    opt, br = results.chosen, results.build_ready
    changes = "; ".join(f"{o.key} = {o.definition.split(',')[0]} {o.before:.3f} → "
                        f"{o.after:.3f} ({pct_text(o.change_pct)})" for o in opt.objectives)
    w = opt.wear_figure("comprehensive_nmm")
    wear = "" if w is None else (f"; wear work {w.before_nmm:.1f} → {w.after_nmm:.1f} N·mm "
                                 f"({pct_text(w.change_pct)})")
    where = f"{opt.stage}/chosen.toml"
    if br is None:
        head = (f"Delivered: the on-paper compromise ({where}); its yield as built was not "
                "assessed (no build-ready stage)." if opt.feasible else
                f"No feasible design: the least-violating one ({where}).")
    else:
        d = br.designs["delivered"]
        head = (f"Delivered: the build-ready design ({where}), "
                f"{100 * d.yield_value:.2f} % [{100 * d.yield_low:.2f}, "
                f"{100 * d.yield_high:.2f}] of corners built to {br.tolerances} meet every "
                f"constraint ({br.alignment}; the on-paper optimum: "
                f"{100 * br.designs['nominal'].yield_value:.2f} %)."
                if br.met else
                f"NOT build-ready ({where}): the best design found meets every constraint "
                f"in {100 * d.yield_value:.2f} % of built corners, below the "
                f"{100 * br.min_yield:g} % target.")
    return f"{head} Against the baseline: {changes}{wear}."


def summary(results: StudyResults, verdict: tuple[str, str]) -> report.Section:
    opt = results.chosen
    br = results.build_ready
    items: list[tuple[str, str, str]] = []
    items.append(("outcome", _outcome(opt, br), "good" if opt.feasible and (
        br is None or br.met) else "bad"))
    if opt.feasibility is not None:
        f = opt.feasibility
        items.append(("feasibility stage", "feasible" if f.feasible else
                      f"infeasible; binding at its best point: {', '.join(f.binding)}",
                      "good" if f.feasible else "bad"))
    active = _active_limits(opt, br)
    items.append(("active limits of the delivered design", active[0], active[1]))
    if br is None:
        items.append(("next step", next_step(opt), "" if opt.feasible else "warn"))
    else:
        items += build_ready_facts(br)
    for o in opt.objectives:
        floor = "" if o.floor is None else f"; constraint floor {o.floor:.4f}"
        items.append((f"{o.key} = {o.definition}",
                      f"{o.before:.4f} → {o.after:.4f}, {pct_text(o.change_pct)}{floor}", ""))
    for key in ("comprehensive_nmm", "toe_part_nmm", "camber_part_nmm"):
        w = opt.wear_figure(key)
        if w is not None:
            items.append((f"wear work, {WEAR_NAMES[key]}",
                          f"{w.before_nmm:.1f} → {w.after_nmm:.1f} N·mm, "
                          f"{change_text(w.before_nmm, w.after_nmm)}",
                          "good" if w.after_nmm <= w.before_nmm else "bad"))
    if results.robust is not None:
        items += robust_facts(results.robust)
    if results.drive_wear is not None:
        items += drive_wear_facts(results.drive_wear)
    if results.drive is not None:
        for key in ("wear_per_km_j", "weighted_wear_nmm"):
            value = results.drive.metrics.get(key)
            if value is not None:
                items.append((results.drive.descriptions.get(key, key), f"{value:.4g}", ""))
    worst = opt.worst
    if worst is not None:
        met = ("met" if worst.margin >= 0.0 else "met within the tolerance") \
            if worst.satisfied else "NOT met"
        meaning = RESPONSE_DESCRIPTIONS.get(worst.name, worst.chosen.expression)
        items.append(("worst constraint margin", f"{worst.name} {worst.margin:+.4f} "
                      f"{worst.unit}, {met} ({meaning})", "good" if worst.satisfied else "bad"))
    if br is not None:
        near_box = br.designs["delivered"].on_bound
        items.append((f"coordinates within {NEAR_BOX_MM:g} mm of the ±box",
                      f"{len(near_box)} of {len(br.variables)}"
                      + (f": {', '.join(near_box)}" if near_box else ""),
                      "warn" if near_box else ""))
    else:
        bound = opt.variables_on_bound
        items.append(("variables on a bound", ", ".join(f"{v.name} ({v.bound})"
                                                         for v in bound) or "none",
                      "warn" if bound else ""))
    items.append(("solver check", verdict[0], verdict[1]))
    if results.settings.corner_preset == "lunar-rover":
        items.append(("baseline", "the source study's hardpoint table (its Table 2) under exact "
                      "kinematics; it does not reproduce the source's published toe curve "
                      "(toe +9.74 deg at −120 mm against about +1.7 published; see "
                      "Verification)", "warn"))
    blocks: list[Any] = [report.Text(_headline(results), "good" if opt.feasible and (
                             br is None or br.met) else "bad"),
                         report.Text(f"How it was chosen: {opt.decision}"),
                         *foreign_window_blocks(results),
                         *side_effect_blocks(results),
                         report.Facts(items),
                         report.Text("Design shown: "
                                     + ("the build-ready design" if br is not None else
                                        "the compromise")
                                     + f" of the {opt.mode}-mode optimisation "
                                     f"({opt.stage}/chosen.toml), re-simulated exactly"
                                     + ("; the on-paper optimum is "
                                        f"{opt.stage}/nominal.toml" if br is not None else "")
                                     + ". Changes are after − before. " + PASSAGE)]
    return report.Section("Summary", blocks)


# ------------------------------------------------------------------------------- curves
def _constraint_dicts(opt: Optimization) -> list[dict[str, object]]:
    return [{"expression": c.chosen.expression, "lower": c.chosen.lower,
             "upper": c.chosen.upper, "unit": c.unit, "kind": c.kind} for c in opt.constraints]


def curves(results: StudyResults, png_dir: Path) -> report.Section:
    from hardpoint.plotting.sweep import travel_figure
    from hardpoint.plotting.wear import effect_label, wear_range_figure

    designs = results.designs
    travel = _travel(results)
    bands = constraint_bands(_constraint_dicts(results.chosen), float(travel[0]),
                             float(travel[-1]), baseline_kpi_deg(results.baseline.corner))
    sweeps = [d.sweep for d in designs]
    series = [d.series for d in designs]
    operating = None if results.drive is None else operating_range_mm(results.drive)
    shaded = None if operating is None else (max(operating[0], float(travel[0])),
                                             min(operating[1], float(travel[-1])))
    fig = interactive.travel_curves(sweeps, series, bands=bands, operating_range_mm=shaded,
                                    title="Every curve through the stroke")
    draw_and_save(png_dir / "travel_curves.png", travel_figure, sweeps, series, bands=bands,
                  operating_range_mm=shaded)
    blocks: list[Any] = [
        report.Text("Green bars: the constraint bands at the travel where each constraint is "
                    "measured (Cs/Ts at maximum jounce, Cx/Tx at maximum rebound, Sm as "
                    "±bound on the half-track change at maximum jounce, Ctm/Km at the design "
                    "position); orange: guards over the stroke. Constraints on several "
                    "responses (Cx − Cs ≥ 0 ...) are in the constraint table only."
                    + ("" if operating is None else
                       f" Grey: the drive's operating range, {operating[0]:+.0f} .. "
                       f"{operating[1]:+.0f} mm (99 % of the samples in contact"
                       + ("; it goes beyond the stroke studied" if shaded != operating else "")
                       + ").")),
        report.Figure(fig)]
    tyre = TyreModel.from_corner(results.baseline.corner)
    mode = results.settings.camber_mode
    for angle, metric in (("camber", "camber_deg"), ("toe", "toe_deg")):
        c, spans = effect_over_ranges(tyre, angle, [getattr(d.sweep, metric) for d in designs],
                                      camber_mode=mode)
        curves_ = {effect_label(c): (c.angle_deg, c.wear_nmm)}
        ranges = [(d.series, lo, hi) for d, (lo, hi) in zip(designs, spans, strict=True)]
        title = f"Wear work against {angle}, over the range every design sweeps ({mode} mode)"
        blocks.append(report.Figure(interactive.wear_curves(
            curves_, ranges, title=title, x_title=f"{angle}, deg")))
        draw_and_save(png_dir / f"wear_{angle}.png", wear_range_figure, curves_, ranges,
                      title=title, x_title=f"{angle}, deg")
    blocks.append(report.Text("Brush model assumptions: " + "; ".join(tyre.assumptions)))
    return report.Section("Curves through the stroke", blocks)


# ------------------------------------------------------------------------ chosen design
def legend_rows(opt: Optimization) -> list[list[str]]:
    """Every code used in the constraint tables, with its meaning."""
    rows = [[code, text] for code, text in RESPONSE_DESCRIPTIONS.items()]
    rows += [[o.key, f"objective {o.definition} (minimised)"] for o in opt.objectives]
    described = {row[0] for row in rows}
    rows += [[k, v] for k, v in GUARD_DESCRIPTIONS.items()
             if k not in described
             and (any(c.name == k for c in opt.constraints) or k in opt.responses_after)]
    return rows


def constraint_table(opt: Optimization, caption: str) -> report.Table:
    rows, css = [], []
    for c in opt.constraints:
        bm = c.baseline_margin
        rows.append([c.name, c.kind, c.chosen.bounds_text,
                     "–" if c.baseline_value is None else f"{c.baseline_value:.6f}",
                     "–" if bm is None else f"{bm:+.6f}", f"{c.value:.6f}", f"{c.margin:+.6f}",
                     ("yes" if c.margin >= 0.0 else "yes, within the tolerance")
                     if c.satisfied else "NO"])
        css.append("" if c.satisfied else "bad")
    return report.Table(caption, ["constraint", "kind", "allowed", "baseline",
                                  "baseline margin", "chosen", "chosen margin", "satisfied"],
                        rows, sortable=True, row_css=css, table_id="constraints")


def chosen_design(results: StudyResults) -> report.Section:
    opt = results.chosen
    rows, css = [], []
    for v in opt.variables:
        rows.append([v.name, f"DV{v.dv}", f"{v.baseline_mm:.3f}", f"{v.chosen_mm:.3f}",
                     f"{v.change_mm:+.3f}", f"[{v.lower_mm:.3f}, {v.upper_mm:.3f}]",
                     v.bound or ""])
        css.append("warn" if v.bound else "")
    changes = report.Table("Hardpoint changes of the chosen design, mm (change = chosen − "
                           "baseline)", ["variable", "DV", "baseline", "chosen", "change",
                                         "bounds used", "on a bound"], rows, sortable=True,
                           row_css=css, table_id="changes")
    wear_rows = [[WEAR_NAMES.get(w.key, w.key), f"{w.before_nmm:.2f}", f"{w.after_nmm:.2f}",
                  change_text(w.before_nmm, w.after_nmm)] for w in opt.wear]
    resp_rows = [[k, RESPONSE_DESCRIPTIONS.get(k, GUARD_DESCRIPTIONS.get(k, "")),
                  f"{opt.responses_before.get(k, math.nan):.4f}", f"{v:.4f}"]
                 for k, v in opt.responses_after.items()]
    blocks: list[Any] = [
        changes,
        constraint_table(opt, "Constraints: signed margin = distance inside the allowed range "
                              "(+ satisfied, − violated), in the constraint's unit"),
        report.Table("Codes", ["code", "meaning"], legend_rows(opt)),
        report.Table("Responses", ["response", "meaning", "baseline", "chosen"], resp_rows),
        report.Table(f"Wear work per contact passage, N·mm (change = after / before − 1). "
                     f"{PASSAGE}", ["figure", "before", "after", "change"], wear_rows,
                     table_id="wear"),
    ]
    return report.Section("Chosen design", blocks)
