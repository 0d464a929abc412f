"""The study report's sections of how the design was found: the verification, the 3-D
geometry, the optimisation, the sensitivity and the response surfaces.

Part of :mod:`hardpoint.report.sections`, which re-exports every name.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from hardpoint.io.study_file import ROBUST_STAGE
from hardpoint.kinematics.oracle import agreement
from hardpoint.kinematics.outline import pose_outlines
from hardpoint.kinematics.sweep import sweep
from hardpoint.names import POINTS, dv_number
from hardpoint.optim.constraints import Constraint
from hardpoint.plotting import background, draw_and_save
from hardpoint.report import html as report
from hardpoint.report import interactive
from hardpoint.report.results import (
    FitResult,
    Optimization,
    SensitivityView,
)
from hardpoint.report.sections_common import (
    AGREEMENT_OK_DEG,
    ORACLE_SAMPLES,
    RESIDUAL_OK_MM,
    RMSE_SHARE_WARN,
    WORKED_OK_NMM,
    _travel,
)
from hardpoint.report.validation import (
    WORKED_EXAMPLE,
    Row,
    compare_with_published,
    worked_example_nmm,
)
from hardpoint.tyre.model import TyreModel

if TYPE_CHECKING:
    from hardpoint.report.study_report import Design, StudyResults

# ------------------------------------------------------------------------- verification
@dataclass(frozen=True)
class Verification:
    section: report.Section
    verdict: tuple[str, str]


def verification(designs: Sequence[Design], png_dir: Path) -> Verification:
    res_rows, worst_res = [], 0.0
    for d in designs:
        link, trav = float(d.sweep.residual_mm), float(d.sweep.travel_residual_mm)
        worst_res = max(worst_res, link, trav)
        res_rows.append([d.series.label, f"{link:.2e}", f"{trav:.2e}",
                         str(int(np.sum(d.sweep.ok))) + f" / {d.sweep.travel_mm.size}"])
    travel = np.asarray(designs[0].sweep.travel_mm)
    samples = np.linspace(float(travel[0]), float(travel[-1]), ORACLE_SAMPLES)
    agree_rows, worst_agree = [], 0.0
    for d in designs:
        if d.series.key == "published":
            continue
        a = agreement(d.corner, samples)
        worst_agree = max(worst_agree, a.max_angle_diff_deg)
        agree_rows.append([d.series.label, str(samples.size), f"{a.max_angle_diff_deg:.1e}",
                           f"{a.max_point_diff_mm:.1e}"])
    worked = worked_example_nmm()
    worked_diff = worked - WORKED_EXAMPLE["expected_nmm"]
    ok = (worst_res <= RESIDUAL_OK_MM and worst_agree <= AGREEMENT_OK_DEG
          and abs(worked_diff) <= WORKED_OK_NMM)
    verdict = ((f"the exact solver agrees with an independent least-squares solver to "
                f"{worst_agree:.0e} deg; link residuals ≤ {worst_res:.0e} mm; the brush "
                f"model's worked example gives {worked:.2f} N·mm"), "good") if ok else (
        (f"CHECK: residual {worst_res:.1e} mm, solver agreement {worst_agree:.1e} deg, "
         f"worked example {worked:.3f} N·mm"), "bad")
    comparison = compare_with_published()

    def row(quantity: str) -> Row:
        return next(r for r in comparison.rows if r.quantity == quantity)

    pub_rows = [[r.quantity, r.published_text, f"{r.ours:.4f}", f"{r.difference:+.4f}", r.unit,
                 r.command] for r in comparison.rows]
    blocks: list[Any] = [
        report.Text(verdict[0], verdict[1]),
        report.Table("Largest residuals of every reported design (exact solver)",
                     ["design", "link length residual, mm", "travel residual, mm",
                      "poses solved"], res_rows, table_id="residuals"),
        report.Text("Independent formulation: hardpoint.kinematics.oracle solves each pose "
                    "separately as a generic least-squares problem on every point-distance "
                    "constraint (scipy), with no circles, frames or branch logic; the table is "
                    "the largest difference from the main solver at the sampled poses. The "
                    "tests use the same oracle."),
        report.Table("Agreement with the independent formulation",
                     ["design", "poses", "max |camber, toe difference|, deg",
                      "max hardpoint distance, mm"], agree_rows, table_id="oracle"),
        report.Table("Brush model worked example, recomputed now",
                     ["case", "expected, N·mm", "recomputed, N·mm", "difference"],
                     [["toe 1°, camber 0; R 300 mm, k_r 16.5 kN/m, μ 0.6, Fz 810 N",
                       f"{WORKED_EXAMPLE['expected_nmm']:.2f}", f"{worked:.4f}",
                       f"{worked_diff:+.4f}"]], table_id="worked"),
        report.Table("Published (source study) against hardpoint, reference corner and the "
                     "published optimised variant; difference = ours − published",
                     ["quantity", "published", "hardpoint", "difference", "unit",
                      "reproduce with"], pub_rows, table_id="published"),
        report.Text(f"Where they differ, and why: the published toe curve (range "
                    f"{row('baseline toe range').published:.1f}°) cannot be reproduced from "
                    "the published hardpoints — with them the tie rod forces "
                    f"{row('baseline toe at -120 mm').ours:.1f}° of toe-in at full rebound, "
                    f"and two independent solvers agree on it to {worst_agree:.0e} deg. "
                    "Camber, caster and KPI agree within what can be read off the published "
                    "plots. Under exact kinematics the published 'optimised' variant widens "
                    f"the toe range ({row('published-opt toe range').ours:.1f}° against "
                    f"{row('baseline toe range').ours:.1f}°) and changes the wear work by "
                    f"{row('wear work change, comprehensive').ours:+.1f} % instead of "
                    f"{row('wear work change, comprehensive').published:+.2f} %. See "
                    "docs/validation.md."),
    ]
    return Verification(report.Section("Verification", blocks), verdict)


# ----------------------------------------------------------------------------- geometry

def travel_samples(lo: float, hi: float, step: float) -> np.ndarray:
    """Travel positions of the slider: multiples of ``step`` within [lo, hi] plus the ends."""
    inner = np.arange(np.ceil(lo / step) * step, hi + 1e-9, step)
    return np.unique(np.concatenate([[lo], inner, [hi], [0.0]]))


def geometry(results: StudyResults, png_dir: Path, step_mm: float) -> report.Section:
    from hardpoint.plotting.geometry import corner_figure

    travel = _travel(results)
    samples = travel_samples(float(travel[0]), float(travel[-1]), step_mm)
    tyre = TyreModel.from_corner(results.baseline.corner)
    half = 1e3 * float(tyre.half_length_m())
    width = 0.4 * results.baseline.corner.wheel.loaded_radius_mm
    shown = [d for d in results.designs if d.series.key in ("baseline", "chosen", "surrogate")]
    designs = []
    for d in shown:
        poses = pose_outlines(d.corner, sweep(d.corner, samples), tyre_width_mm=width,
                              patch_half_length_mm=half)
        if len(poses) == samples.size:
            designs.append((d.series, poses))
    start = int(np.argmin(np.abs(samples)))
    fig = interactive.corner_3d(designs, start_index=start)
    draw_and_save(png_dir / "geometry.png", corner_figure,
                  [(s, poses[start]) for s, poses in designs])
    return report.Section("3-D geometry", [
        report.Text("Members coloured by kind; the baseline solid, the other designs "
                    "translucent. Buttons: camera presets. Slider: wheel travel (solved "
                    "poses). The tyre is drawn at the loaded radius with a drawing width of "
                    f"{width:.0f} mm; the contact patch is 2a = {2 * half:.0f} mm long. Dashed "
                    "line: contact point to the front-view roll centre (through the instant "
                    "centre)."),
        report.Figure(fig)])


# -------------------------------------------------------------------------- optimisation
def _pareto_margins(pareto: pd.DataFrame, opt: Optimization) -> pd.DataFrame:
    cols = {}
    for c in opt.constraints:
        limit = Constraint(c.name, c.chosen.expression, c.chosen.lower, c.chosen.upper)
        if c.kind != "constraint" or not all(r in pareto.columns for r in limit.terms):
            continue
        cols[f"{c.name} margin"] = limit.margin(
            {r: pareto[r].to_numpy(dtype=float) for r in limit.terms})
    return pd.DataFrame(cols)


def distinct_rows(table: pd.DataFrame, formats: dict[str, str]) -> tuple[pd.DataFrame, int]:
    """The rows of a Pareto table that differ in what is shown (every column but
    ``design``, as formatted), the chosen design first among its equals; and how many were
    left out."""
    shown = [c for c in table.columns if c != "design"]

    def key(row: pd.Series) -> tuple[str, ...]:
        return tuple(formats.get(c, "{}").format(row[c]) if isinstance(row[c], float)
                     else str(row[c]) for c in shown if c != "chosen")

    order = table.sort_values("chosen", ascending=False, kind="stable")
    keys = order.apply(key, axis=1)
    keep = order[~keys.duplicated()].sort_index()
    return keep, len(table) - len(keep)


def optimization(results: StudyResults, png_dir: Path) -> report.Section:
    from hardpoint.plotting.optimize import pareto_points_figure

    blocks: list[Any] = []
    for stage, opt in results.optimizations.items():
        folder = results.out / stage
        pareto = results.pareto[stage]
        f1c = next(c for c in pareto.columns if c.startswith("f1"))
        f2c = next(c for c in pareto.columns if c.startswith("f2"))
        feasible = pareto["feasible"].astype(bool).to_numpy()
        chosen = pareto["chosen"].astype(bool).to_numpy()
        o1, o2 = opt.objectives[0], opt.objectives[1]
        margins = _pareto_margins(pareto, opt)
        hover = [f"design {int(d)}: {f1c} {a:.4f}, {f2c} {b:.4f}, violation {v:.3g}"
                 for d, a, b, v in zip(pareto["design"], pareto[f1c], pareto[f2c],
                                       pareto["violation"], strict=True)]
        f1 = pareto[f1c].to_numpy(dtype=float)
        f2 = pareto[f2c].to_numpy(dtype=float)
        x_title, y_title = f"f1 = {o1.definition}", f"f2 = {o2.definition}"
        run, label = f"{opt.mode} mode", f"{opt.mode}-mode"
        if stage == ROBUST_STAGE:
            label = "robust"
            run = ("robust search (f1, f2: their statistic over the built corners; "
                   "feasible: the yield constraint is met)")
            x_title, y_title = f"{x_title}, as built", f"{y_title}, as built"
        blocks.append(report.Text(f"{run}: {opt.n_pareto} Pareto designs, "
                                  f"{opt.n_pareto_feasible} feasible. {opt.decision}",
                                  "good" if opt.feasible else "bad"))
        blocks.append(report.Figure(interactive.pareto_chart(
            f1, f2, feasible, chosen, (o1.before, o2.before), x_title=x_title,
            y_title=y_title, hover=hover)))
        draw_and_save(png_dir / f"pareto_{stage}.png", pareto_points_figure, f1, f2,
                      feasible, chosen, (o1.before, o2.before), x_title=x_title,
                      y_title=y_title)
        summary_cols = pd.concat([pareto[["design", f1c, f2c, "violation", "feasible",
                                          "chosen"]], margins], axis=1)
        fmt = {c: "{:+.4f}" for c in margins.columns}
        fmt.update({f1c: "{:.4f}", f2c: "{:.4f}", "violation": "{:.4g}", "design": "{:d}"})
        shown, dropped = distinct_rows(summary_cols, fmt)
        caption = "Pareto set: objectives and signed constraint margins"
        if dropped:
            caption += (f" ({dropped} designs that differ from one shown here only beyond the "
                        "digits shown are left out; every design is in pareto.csv)")
        blocks.append(report.table(caption, shown, sortable=True, formats=fmt,
                                   row_css=["good" if c else "" for c in shown["chosen"]],
                                   table_id=f"pareto-{stage}"))
        coord_cols = ["design", *[c for c in pareto.columns if "." in c
                                  and c.split(".")[0] in POINTS]]
        blocks.append(report.Details("Coordinates of every Pareto design, mm", [
            report.table("", pareto[coord_cols], sortable=True, default_format="{:.3f}",
                         formats={"design": "{:d}"})]))
        if background.exists(folder / "history.png"):
            blocks.append(report.Image.from_file(
                folder / "history.png", f"Convergence of each {label} NSGA-II run: feasible "
                                        "designs, smallest violation and best objectives per "
                                        "generation"))
        if opt.surrogate_error:
            rows = [[r, f"{e['max_abs']:.4g}", f"{e['rms']:.4g}", str(e.get("unit", ""))]
                    for r, e in opt.surrogate_error.items()]
            blocks.append(report.Table("Surrogate minus exact over the Pareto designs",
                                       ["response", "max |error|", "rms", "unit"], rows))
    return report.Section("Optimisation", blocks)


# --------------------------------------------------------------------------- sensitivity
def sensitivity(sens: SensitivityView, png_dir: Path) -> report.Section:
    from hardpoint.plotting.sensitivity import share_heatmap

    table = sens.table
    cols = [c for c in table.columns if c.startswith("share_") and c.endswith("_pct")]
    responses = [c[len("share_"):-len("_pct")] for c in cols]
    names = [f"{n} (DV{dv_number(n)})" for n in table["name"]]
    selected = [bool(s) for s in table["selected"]]
    z = table[cols].to_numpy(dtype=float)
    title = f"Share of the total effect, % ({sens.method})"
    fig = interactive.heatmap(z, names, responses, title=title, selected_rows=selected,
                              threshold=sens.threshold_pct)
    draw_and_save(png_dir / "sensitivity.png", share_heatmap, z, names, responses,
                  title=title, selected_rows=selected, threshold=sens.threshold_pct)
    df = pd.DataFrame({"variable": table["name"], "DV": table["dv"].astype(int),
                       **{r: table[c] for r, c in zip(responses, cols, strict=True)},
                       "selected": ["yes" if s else "" for s in selected]})
    return report.Section("Sensitivity", [
        report.Text(f"Rule: a variable is selected when its share exceeds "
                    f"{sens.threshold_pct:g} % for any of {', '.join(sens.by)}. Selected: "
                    f"{', '.join(sens.selected) or 'none'}."),
        report.Figure(fig),
        report.table("Shares of the total effect, % (click a heading to sort)", df,
                     sortable=True, default_format="{:.2f}", formats={"DV": "{:d}"},
                     table_id="sensitivity")])


# ---------------------------------------------------------------------------------- fit
def fit(fit_result: FitResult, opt: Optimization, folder: Path) -> report.Section:
    bands = {c.chosen.expression.replace(" ", ""): c.chosen.upper - c.chosen.lower
             for c in opt.constraints
             if c.chosen.lower is not None and c.chosen.upper is not None}
    rows, css, warnings = [], [], []
    for r in fit_result.responses:
        width = bands.get(r.response)
        share = None if (width is None or r.holdout_rmse is None) else r.holdout_rmse / width
        flag = share is not None and share > RMSE_SHARE_WARN
        if share is not None and flag:
            warnings.append(f"{r.response}: held-out RMSE {r.holdout_rmse:.3g} is "
                            f"{100 * share:.0f} % of its band width {width:g}")
        rows.append([r.response, f"{r.r2:.4f}", f"{r.adj_r2:.4f}", f"{r.rmse:.3g}",
                     "–" if r.holdout_rmse is None else f"{r.holdout_rmse:.3g}",
                     "–" if width is None else f"{width:g}",
                     "–" if share is None else f"{100 * share:.0f} %",
                     "yes" if r.meets_r2_limit else "NO",
                     "TOO COARSE" if flag else ("ok" if share is not None else "–"),
                     str(r.n_samples), str(r.n_holdout), str(r.n_terms)])
        css.append("bad" if flag or not r.meets_r2_limit else "")
    blocks: list[Any] = [
        report.Text(f"Second-order polynomials fitted by least squares on a Latin hypercube "
                    f"of {len(fit_result.variables)} variables; held-out samples were not used "
                    f"in the fit. A response is judged against its constraint: the held-out "
                    f"RMSE should stay below {100 * RMSE_SHARE_WARN:.0f} % of the band "
                    "width, or the surface cannot tell in-band from out-of-band designs."),
        report.Table("Fit diagnostics", ["response", "R²", "adj. R²", "RMSE", "held-out RMSE",
                                         "band width", "RMSE / band", f"R² ≥ "
                                         f"{fit_result.r2_limit:g}", "for its constraint",
                                         "samples", "held out", "terms"], rows,
                     row_css=css, table_id="fit")]
    blocks += [report.Text("Warning: " + w, "bad") for w in warnings]
    images = [report.Image.from_file(folder / f"pred_vs_actual_{r.response}.png",
                                     f"{r.response}: predicted against actual")
              for r in fit_result.responses
              if background.exists(folder / f"pred_vs_actual_{r.response}.png")]
    if images:
        blocks.append(report.Gallery(images, "Predicted against actual (exact kinematics), "
                                             "training and held-out samples"))
    return report.Section("Response surfaces", blocks)
