"""The study report's sections of the delivered designs: the build-ready design, and the
nominal against the robust optimum as built.

Part of :mod:`hardpoint.report.sections`, which re-exports every name.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from hardpoint.names import POINTS, RESPONSE_DESCRIPTIONS
from hardpoint.optim.build_ready_report import NEAR_BOX_MM, BuildReadySummary, tightening_text
from hardpoint.optim.constraints import interval_text
from hardpoint.optim.robust_report import (
    NOMINAL_OPTIMUM,
    ROBUST_OPTIMUM,
    BuiltDesign,
    RobustComparison,
    Spread,
    YieldEstimate,
)
from hardpoint.plotting import draw_and_save
from hardpoint.report import html as report
from hardpoint.report import interactive
from hardpoint.report.sections_common import GUARD_DESCRIPTIONS, _g


# ------------------------------------------------------------------------- build-ready
def build_ready_next_step(doc: BuildReadySummary) -> tuple[str, str]:
    """What to do with the delivered design, from its yield, its margins and the
    allocation (text, css)."""
    d = doc.designs["delivered"]
    if doc.met and d.yield_low >= doc.min_yield:
        return "none needed: build-ready with margin (lower 95 % bound of the yield above " \
               "the target)", "good"
    if doc.tightenings:
        what = tightening_text(doc.tightenings[0])
        if not doc.met:
            return f"not build-ready: {what}, or loosen the constraints", "bad"
        return f"build-ready, but only just (lower 95 % bound below the target): {what}", \
            "warn"
    if not doc.met:
        return "not build-ready: loosen the constraints or tighten the tolerances", "bad"
    return "build-ready (the lower 95 % bound of the yield is below the target)", "warn"


def build_ready_facts(doc: BuildReadySummary) -> list[tuple[str, str, str]]:
    """Summary lines: the delivered design's yield beside the on-paper optimum's."""
    d, n = doc.designs["delivered"], doc.designs["nominal"]
    near_d, near_n = d.near_limits(doc.sigma), n.near_limits(doc.sigma)
    objectives = "; ".join(f"{k} {n.objectives[k]:.4f} → {d.objectives[k]:.4f}"
                           for k in d.objectives)
    wear_n, wear_d = n.responses.get("W"), d.responses.get("W")
    wear = "" if wear_n is None or wear_d is None else \
        f"; W {wear_n:.1f} → {wear_d:.1f} N·mm"
    step, css = build_ready_next_step(doc)
    return [
        ("yield as built", f"delivered {100 * d.yield_value:.2f} % [{100 * d.yield_low:.2f}, "
         f"{100 * d.yield_high:.2f}] of {d.n} fresh corners ({doc.alignment}, "
         f"{doc.tolerances}); on-paper optimum {100 * n.yield_value:.2f} %; target "
         f"{100 * doc.min_yield:g} %", "good" if doc.met else "bad"),
        ("on paper → delivered", objectives + wear + " (the margin's cost)", ""),
        ("constraints within 1 σ of their limit",
         f"delivered {len(near_d)} ({', '.join(near_d) or 'none'}); on paper {len(near_n)} "
         f"({', '.join(near_n) or 'none'})", "warn" if near_d else "good"),
        ("next step", step, css),
    ]


def build_ready(doc: BuildReadySummary) -> report.Section:
    """The build-ready design beside the on-paper optimum and the baseline: objectives, wear,
    guards, the margin of every constraint in sigma of its build scatter, the yield and the
    tolerance allocation (``optimize/build_ready.json``)."""
    names = ("baseline", "nominal", "delivered")
    labels = ["baseline", "on paper (nominal.toml)", "delivered (chosen.toml)"]
    designs = [doc.designs[k] for k in names]
    rows: list[list[str]] = []
    css: list[str] = []
    for key in designs[2].objectives:
        rows.append([key, *(f"{d.objectives[key]:.4f}" for d in designs)])
        css.append("")
    rows.append(["weighted objective (decision), deg", *(f"{d.weighted:.4f}" for d in designs)])
    css.append("")
    for key, label in (("W", "wear work W, N·mm"), ("recession_range_mm", "recession, mm"),
                       ("caster_range_deg", "caster range, deg"),
                       ("trail_min_mm", "smallest trail, mm"),
                       ("scrub_change_max_mm", "scrub change, mm")):
        vals = [d.responses.get(key) for d in designs]
        rows.append([label, *("–" if v is None else f"{v:.3f}" for v in vals)])
        css.append("")
    rows.append([f"yield as built, % ({designs[2].n} fresh corners)",
                 *(f"{100 * d.yield_value:.2f} [{100 * d.yield_low:.2f}, "
                   f"{100 * d.yield_high:.2f}]" for d in designs)])
    css.append("good" if doc.met else "bad")
    rows.append([f"coordinates within {NEAR_BOX_MM:g} mm of the ±box of the "
                 f"{len(doc.variables)} variables",
                 *(str(len(d.on_bound)) for d in designs)])
    css.append("")
    table = report.Table("The baseline, the on-paper optimum and the delivered design",
                         ["quantity", *labels], rows, row_css=css)
    mrows, mcss = [], []
    for name, sigma in doc.sigma.items():
        cells = []
        for d in designs:
            m = d.margins.get(name)
            cells.append("–" if m is None else f"{m:+.4f} ({m / sigma:+.1f} σ)"
                         if sigma > 0 else f"{m:+.4f}")
        share = designs[2].per_constraint.get(name)
        top = doc.shares.get(name, {})
        lead = ", ".join(f"{c} {100 * v:.0f} %" for c, v in list(top.items())[:2])
        mrows.append([name, f"{sigma:.4f}", *cells,
                      "–" if share is None else f"{100 * share:.2f}", lead])
        dm = designs[2].margins.get(name, math.inf)
        mcss.append("warn" if dm < sigma else "")
    margins = report.Table(
        "Margin of every constraint (its unit, and in σ of its build scatter at the delivered "
        "design), the share of built corners meeting it, and the tolerances that drive it",
        ["constraint", "σ as built", *labels, "delivered: met by, %", "largest tolerance shares"],
        mrows, row_css=mcss)
    cost = ", ".join(f"{k} {v:+.4f}" for k, v in doc.margin_cost().items())
    text = (f"The on-paper optimum sits on its limits, so about half of its built corners "
            f"fall outside each active one. The delivered design keeps every constraint "
            f"{doc.k:.2f} σ of its build scatter inside its limits (σ from {doc.samples} "
            f"common tolerance samples, SORA), rounded to the {doc.drawing_resolution_mm:g} mm "
            f"drawing grid; the rounded design is the one simulated and judged here, over "
            f"{designs[2].n} fresh samples. What the margin costs against the on-paper "
            f"optimum: {cost} deg. Alignment model: "
            + ("each built corner is aligned after assembly: its static camber (by a shim) "
               "and toe (by the tie-rod length) are set back to the drawing's at the design "
               "position; the links are as built." if doc.alignment == "aligned" else
               "no adjustment: the wheel's spin axis turns with the knuckle as built, so "
               "static camber and toe scatter too."))
    blocks: list[Any] = [report.Text(doc.headline(), "good" if doc.met else "bad"),
                         report.Text(text), table, margins]
    for note in doc.notes:
        blocks.append(report.Text(note, "warn"))
    if doc.tightenings:
        blocks.append(report.Table(
            "Tolerances to tighten (each halved in turn, the yield re-measured on the same "
            "fresh samples)", ["coordinate", "from, mm", "to, mm", "yield after, %"],
            [[t.coordinate, f"±{t.from_mm:g}", f"±{t.to_mm:g}",
              f"{100 * t.yield_:.2f} [{100 * t.ci_low:.2f}, {100 * t.ci_high:.2f}]"]
             for t in doc.tightenings]))
    return report.Section("Build-ready design", blocks)


# ------------------------------------------------------------------ nominal and robust
def _yield_text(y: YieldEstimate) -> str:
    return f"{100 * y.value:.1f} % [{100 * y.low:.1f}, {100 * y.high:.1f}] ({y.passed}/{y.n})"


def _spread_text(s: Spread, lo: str = "p5", hi: str = "p95") -> str:
    a, b = s.percentiles.get(lo), s.percentiles.get(hi)
    return "–" if a is None or b is None else f"{a:.4f} … {b:.4f}"


def _difference(a: float | None, b: float | None, fmt: str = "+.4f") -> str:
    return "–" if a is None or b is None else format(b - a, fmt)


def robust_pair(doc: RobustComparison) -> tuple[BuiltDesign, BuiltDesign] | None:
    """The nominal and the robust optimum of a study's comparison (None without both)."""
    try:
        return doc.design(NOMINAL_OPTIMUM), doc.design(ROBUST_OPTIMUM)
    except KeyError:
        return None


def robust_verdict(doc: RobustComparison) -> tuple[str, str]:
    """What the robust optimum trades against the nominal one, in one sentence, and its css
    (good: higher yield at no loss; warn: a trade; bad: no gain in yield)."""
    pair = robust_pair(doc)
    if pair is None:
        return "", ""
    nom, rob = pair
    costs = []
    for k, expr in enumerate(doc.objectives):
        a, b = nom.nominal_objectives[k], rob.nominal_objectives[k]
        if a is None or b is None:
            continue
        pct = "" if a == 0.0 else f", {100 * (b - a) / abs(a):+.1f} %"
        costs.append(f"f{k + 1} = {expr} {a:.4f} → {b:.4f}{pct}")
    dy = rob.yield_.value - nom.yield_.value
    text = (f"As drawn, the robust optimum against the nominal optimum: {'; '.join(costs)}. "
            f"As built, its yield is {100 * rob.yield_.value:.1f} % against "
            f"{100 * nom.yield_.value:.1f} % ({100 * dy:+.1f} points).")
    worse = any(a is not None and b is not None and b > a for a, b in
                zip(nom.nominal_objectives, rob.nominal_objectives, strict=True))
    css = "bad" if dy <= 0.0 else ("warn" if worse else "good")
    if doc.min_yield is not None and rob.search_yield.value < doc.min_yield:
        text += (f" The robust search found no design with yield ≥ {doc.min_yield:g} over its "
                 f"{doc.samples} samples (its optimum reaches "
                 f"{100 * rob.search_yield.value:.1f} %): give it more generations or a "
                 "larger population, or loosen the constraints or the tolerances.")
        css = "bad"
    return text, css


def robust_facts(doc: RobustComparison) -> list[tuple[str, str, str]]:
    """Summary lines: the yield of the nominal and the robust optimum as built."""
    pair = robust_pair(doc)
    if pair is None:
        return []
    nom, rob = pair
    return [(f"yield as built ({doc.check_samples} tolerance samples)",
             f"nominal optimum {_yield_text(nom.yield_)}; robust optimum "
             f"{_yield_text(rob.yield_)}",
             "good" if rob.yield_.value >= nom.yield_.value else "bad")]


def _robust_detail_tables(doc: RobustComparison, pair: tuple[BuiltDesign, BuiltDesign] | None
                          ) -> tuple[report.Table, report.Details, report.Table]:
    """The robust section's tables of each constraint's share, of every response and of
    the hardpoints that differ."""
    designs = doc.designs
    labels = [d.label for d in designs]
    diff_col = pair is not None
    c_rows, c_css = [], []
    for c in doc.constraints:
        shares = [d.per_constraint.get(c.name) for d in designs]
        c_rows.append([c.name, c.expression, interval_text(c.lower, c.upper),
                       *(_g(None if v is None else 100 * v, ".1f") + " %" for v in shares)])
        c_css.append("warn" if any(v is not None and v < 1.0 for v in shares) else "")
    constraints = report.Table("Share of the built corners meeting each constraint on its own",
                               ["constraint", "expression", "allowed", *labels], c_rows,
                               row_css=c_css, table_id="robust-constraints")

    r_rows = []
    for r in designs[0].response_spread:
        r_rows.append([r, RESPONSE_DESCRIPTIONS.get(r, GUARD_DESCRIPTIONS.get(r, "")),
                       *(f"{_g(d.nominal.get(r), '.4f')} ({_spread_text(d.response_spread[r])})"
                         for d in designs)])
    responses = report.Details("Every response: as drawn (5 % … 95 % as built)", [
        report.Table("", ["response", "meaning", *labels], r_rows,
                     table_id="robust-responses")])

    p_rows = []
    for i, point in enumerate(POINTS):
        for j, axis in enumerate("xyz"):
            values = [d.points_mm[i][j] for d in designs]
            if max(values) - min(values) <= 1e-9:
                continue
            p_rows.append([f"{point}.{axis}", *(f"{v:.3f}" for v in values)]
                          + ([f"{pair[1].points_mm[i][j] - pair[0].points_mm[i][j]:+.3f}"]
                             if pair is not None else []))
    points = report.Table("Hardpoints that differ between the designs, mm",
                          ["coordinate", *labels] + (["robust − nominal"] if diff_col else []),
                          p_rows, table_id="robust-points")
    return constraints, responses, points


def robust(doc: RobustComparison, png_dir: Path) -> report.Section:
    """The baseline, the nominal and the robust optimum side by side, as drawn and as built
    (``robust/comparison.json``): objectives, yields, constraints, responses, hardpoints and
    the camber and toe bands."""
    from hardpoint.plotting.robust import robust_band_figure

    designs = doc.designs
    labels = [d.label for d in designs]
    pair = robust_pair(doc)
    diff_col = pair is not None
    columns = ["quantity", *labels] + (["robust − nominal"] if diff_col else [])
    rows: list[list[str]] = []
    css: list[str] = []

    def add(quantity: str, cells: list[str], diff: str = "", style: str = "") -> None:
        rows.append([quantity, *cells] + ([diff] if diff_col else []))
        css.append(style)

    for k, expr in enumerate(doc.objectives):
        name = f"f{k + 1} = {expr}"

        def diff(key: str, k: int = k) -> str:
            if pair is None:
                return ""
            return _difference(getattr(pair[0], key)[k], getattr(pair[1], key)[k])

        add(f"{name}, as drawn", [_g(d.nominal_objectives[k], ".4f") for d in designs],
            diff("nominal_objectives"))
        add(f"{name}, {doc.statistic} as built", [_g(d.robust_objectives[k], ".4f")
                                                  for d in designs], diff("robust_objectives"))
        add(f"{name}, 5 % … 95 % as built", [_spread_text(d.objective_spread[k])
                                             for d in designs])
        add(f"{name}, {doc.statistic} over the search's {doc.samples} samples",
            [_g(d.search_objectives[k], ".4f") for d in designs], diff("search_objectives"))
    goal = doc.min_yield
    add(f"yield as built, {100 * doc.confidence:.0f} % interval",
        [_yield_text(d.yield_) for d in designs],
        "" if pair is None else f"{100 * (pair[1].yield_.value - pair[0].yield_.value):+.1f} "
                                "points",
        "" if goal is None or pair is None else
        ("good" if pair[1].yield_.value >= goal else "bad"))
    add(f"yield over the search's {doc.samples} samples",
        [_yield_text(d.search_yield) for d in designs])
    add("built corners that assemble", [f"{100 * d.assembled_share:.1f} %" for d in designs])
    table = report.Table(
        "Side by side: as drawn, and as built over the same tolerance samples (objectives "
        "minimised; yield = share of built corners that assemble and meet every constraint)",
        columns, rows, row_css=css, table_id="robust")

    constraints, responses, points = _robust_detail_tables(doc, pair)

    title = "Camber and toe: drawn curve and 5-95 % of the built corners"
    fig = interactive.robust_bands(doc, title=title)
    draw_and_save(png_dir / "robust_bands.png", robust_band_figure, doc)
    verdict, verdict_css = robust_verdict(doc)
    search = (f"the robust search judged every design over {doc.samples} common samples "
              f"(seed {doc.seed}) by the {doc.statistic} of each objective"
              + ("" if doc.min_yield is None else f" with yield ≥ {doc.min_yield:g}"))
    blocks: list[Any] = [
        report.Text(f"Tolerances: {doc.tolerances}. Each design is judged at its drawn "
                    f"hardpoints and over the same {doc.check_samples} fresh tolerance samples "
                    f"(seed {doc.check_seed}), not the samples it was searched over: {search}. "
                    f"The yield's interval is the exact binomial (Clopper-Pearson) one. "
                    f"Evaluated {doc.executor}."),
    ]
    if verdict:
        blocks.append(report.Text(verdict, verdict_css))
    blocks += [table, report.Figure(fig), constraints, points, responses]
    return report.Section("Nominal and robust optimum", blocks)
