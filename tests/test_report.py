"""The report's parts: one palette for HTML and PNG, escaping, bands, margins, the oracle."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from matplotlib.colors import to_hex
from matplotlib.lines import Line2D

from hardpoint import palette
from hardpoint.kinematics.oracle import agreement, camber_toe_deg
from hardpoint.kinematics.outline import pose_outlines
from hardpoint.kinematics.sweep import sweep
from hardpoint.names import POINT_INDEX
from hardpoint.optim.constraints import Constraint, ConstraintSet
from hardpoint.plotting.bands import constraint_bands
from hardpoint.plotting.geometry import corner_figure
from hardpoint.plotting.optimize import pareto_points_figure
from hardpoint.plotting.sweep import travel_figure
from hardpoint.plotting.wear import wear_range_figure
from hardpoint.report import html as report
from hardpoint.report import interactive
from hardpoint.report.results import ConstraintView, VariableView

TRAVEL = np.linspace(-120.0, 120.0, 25)


@pytest.fixture(scope="module")
def designs(rover, rover_opt):
    return [(palette.series("baseline"), rover, sweep(rover, TRAVEL)),
            (palette.series("published"), rover_opt, sweep(rover_opt, TRAVEL))]


def _mpl_series(fig) -> set[tuple[str, str]]:
    """(label, colour) of every labelled line and patch of a matplotlib figure."""
    out = set()
    for ax in fig.axes:
        for artist in [*ax.lines, *ax.patches]:
            label = artist.get_label()
            if label.startswith("_"):
                continue
            color = artist.get_color() if isinstance(artist, Line2D) else artist.get_facecolor()
            out.add((label, to_hex(color)))
    return out


def _plotly_series(fig) -> set[tuple[str, str]]:
    out = set()
    for t in fig.data:
        color = (t.line.color if t.mode and "lines" in t.mode else None) or t.marker.color
        if t.fill == "toself":
            color = t.line.color
        out.add((t.name, to_hex(color)))
    return out


# ------------------------------------------------------------------- one palette, twins
def test_travel_curves_twin_draws_the_same_series(designs, rover) -> None:
    sweeps = [d[2] for d in designs]
    series = [d[0] for d in designs]
    cons = [{"expression": "Cs", "lower": -4.0, "upper": -3.0, "unit": "deg"},
            {"expression": "Tx", "lower": 1.0, "upper": 2.0, "unit": "deg"},
            {"expression": "Cx - Cs", "lower": 0.0, "upper": None, "unit": "deg"}]
    bands = constraint_bands(cons, -120.0, 120.0, 10.0)
    html_fig = interactive.travel_curves(sweeps, series, bands=bands)
    png_fig = travel_figure(sweeps, series, bands=bands)
    assert _plotly_series(html_fig) == _mpl_series(png_fig)
    # every panel: one line per design, in the palette's colours
    names = {name for name, _ in _plotly_series(html_fig)}
    assert {s.label for s in series} <= names
    n_panels = len(palette.TRAVEL_PANELS)
    assert sum(t.name == series[0].label for t in html_fig.data) == n_panels
    assert {to_hex(t.line.color) for t in html_fig.data if t.name == series[1].label} == {
        palette.DESIGNS["published"].color}


def test_wear_twin_draws_the_same_series() -> None:
    x = np.linspace(-2.0, 10.0, 50)
    curves = {"W against toe": (x, 263.18 * x**2)}
    ranges = [(palette.series("baseline"), -1.77, 9.74), (palette.series("chosen"), -0.3, 3.7)]
    a = interactive.wear_curves(curves, ranges, title="t", x_title="toe, deg")
    b = wear_range_figure(curves, ranges, title="t", x_title="toe, deg")
    assert _plotly_series(a) == _mpl_series(b)
    # the ranges span what each design sweeps, not a fixed 0..5 deg
    spans = [(min(t.x), max(t.x)) for t in a.data[1:]]
    assert spans == [(-1.77, 9.74), (-0.3, 3.7)]
    # the range bars have a band of their own: the wear axis starts at 0, not below it
    assert a.data[0].yaxis == "y" and {t.yaxis for t in a.data[1:]} == {"y2"}
    assert b.axes[0].get_ylim()[0] == 0.0 and len(b.axes) == 2
    assert all(min(line.get_ydata()) >= 0.0 for line in b.axes[0].get_lines())


def test_pareto_twin_draws_the_same_series() -> None:
    f1, f2 = np.array([1.0, 2.0, 3.0]), np.array([3.0, 2.0, 1.0])
    feasible, chosen = np.array([True, False, True]), np.array([False, False, True])
    args = (f1, f2, feasible, chosen, (4.0, 4.0))
    a = interactive.pareto_chart(*args, x_title="f1", y_title="f2", hover=["a", "b", "c"])
    b = pareto_points_figure(*args, x_title="f1", y_title="f2")
    assert _plotly_series(a) == _mpl_series(b)


def test_geometry_twin_colours_members_as_the_3d_view(rover) -> None:
    poses = pose_outlines(rover, sweep(rover, np.array([-60.0, 0.0, 60.0])), tyre_width_mm=100,
                          patch_half_length_mm=160)
    s = palette.series("baseline")
    fig3d = interactive.corner_3d([(s, poses)], start_index=1)
    png = corner_figure([(s, poses[1])])
    members_html = {(t.name, to_hex(t.line.color)) for t in fig3d.data
                    if t.type == "scatter3d" and t.name in palette.MEMBERS and "lines" in t.mode}
    members_png = {(label, c) for label, c in _mpl_series(png) if label in palette.MEMBERS}
    assert members_html == members_png
    assert {m for m, _ in members_html} >= {"upper arm", "lower arm", "tie rod", "knuckle",
                                             "spring/damper"}
    assert {m: c for m, c in members_html} == {m: palette.MEMBERS[m] for m, _ in members_html}


def test_3d_view_has_a_travel_slider_over_solved_poses(rover) -> None:
    travel = np.array([-120.0, -60.0, 0.0, 60.0, 120.0])
    poses = pose_outlines(rover, sweep(rover, travel), tyre_width_mm=100,
                          patch_half_length_mm=160)
    fig = interactive.corner_3d([(palette.series("baseline"), poses)], start_index=2)
    assert [f.name for f in fig.frames] == ["-120", "-60", "+0", "+60", "+120"]
    assert [s.label for s in fig.layout.sliders[0].steps] == ["-120", "-60", "+0", "+60",
                                                              "+120"]
    # each frame holds the knuckle where the solver put it at that travel
    lower_arm = next(i for i, t in enumerate(fig.data) if t.name == "lower arm")
    for frame, pose in zip(fig.frames, poses, strict=True):
        z = frame.data[lower_arm].z
        assert z[1] == pytest.approx(pose.points["lca_outer"][2])
    assert {b.label for b in fig.layout.updatemenus[0].buttons} == {"iso", "front", "side",
                                                                    "top"}


def test_roll_centre_of_the_outline_matches_the_sweep(rover) -> None:
    result = sweep(rover, TRAVEL)
    poses = pose_outlines(rover, result, tyre_width_mm=100, patch_half_length_mm=160)
    height = np.array([p.roll_centre[2] - p.contact[2] for p in poses])
    np.testing.assert_allclose(height, result.roll_center_height_mm, rtol=1e-9, atol=1e-9)


# ------------------------------------------------------------------------------ escaping
def test_every_string_is_escaped() -> None:
    evil = "<script>alert('x')</script>"
    fig = interactive.pareto_chart(np.array([1.0]), np.array([1.0]), np.array([True]),
                                   np.array([True]), (2.0, 2.0), x_title=evil, y_title="f2",
                                   hover=[evil])
    page = report.render(evil, [evil], [report.Section(evil, [
        report.Text(evil), report.Table(evil, [evil], [[evil]], sortable=True),
        report.Facts([(evil, evil, "bad")]), report.Details(evil, [report.Text(evil)]),
        report.Figure(fig, evil)])])
    assert evil not in page
    assert "&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt;" in page
    # the figure's JSON cannot close its script element
    assert "</script><script>alert" not in page
    assert page.count("<script") == page.count("</script>")


# --------------------------------------------------------------------------------- bands
def test_constraint_bands_sit_where_each_response_is_measured() -> None:
    cons = [{"expression": "Cs", "lower": -4.0, "upper": -3.0, "unit": "deg"},
            {"expression": "Tx", "lower": 1.0, "upper": 2.0, "unit": "deg"},
            {"expression": "Sm", "lower": 0.0, "upper": 15.0, "unit": "mm"},
            {"expression": "Km", "lower": -1.0, "upper": 1.0, "unit": "deg"},
            {"expression": "Cx - Cs", "lower": 0.0, "upper": None, "unit": "deg"},
            {"expression": "trail_min_mm", "lower": 5.0, "upper": None, "unit": "mm",
             "kind": "guard"}]
    bands = {b.label.split(" ")[0]: b for b in constraint_bands(cons, -100.0, 80.0, 10.0)}
    assert set(bands) == {"Cs", "Tx", "Sm", "Km", "trail_min_mm"}  # Cx - Cs has no curve
    cs, tx, sm, km, trail = (bands[k] for k in ("Cs", "Tx", "Sm", "Km", "trail_min_mm"))
    assert (cs.metric, cs.x1_mm, cs.lower, cs.upper) == ("camber_deg", 80.0, -4.0, -3.0)
    assert (tx.metric, tx.x0_mm) == ("toe_deg", -100.0)
    assert (sm.metric, sm.lower, sm.upper) == ("half_track_change_mm", -15.0, 15.0)
    assert (km.metric, km.lower, km.upper) == ("kpi_deg", 9.0, 11.0)
    assert km.x0_mm < 0.0 < km.x1_mm
    assert (trail.kind, trail.x0_mm, trail.x1_mm, trail.upper) == ("guard", -100.0, 80.0, None)
    _, y = trail.polygon(0.0, 10.0)
    assert y.min() == 5.0 and y.max() > 10.0  # open side drawn past the data


# ------------------------------------------------------------------------ margins, bounds
@given(st.floats(-10, 10), st.floats(-5, 5), st.floats(0.01, 5))
def test_signed_margin_is_the_distance_inside_the_band(value, lower, width) -> None:
    upper = lower + width
    check, = ConstraintSet((Constraint("Cs", "Cs", lower, upper),)).report(
        {"Cs": np.array([value])})
    inside = lower <= value <= upper
    assert check.margin is not None and (check.margin >= 0.0) == inside
    assert abs(check.margin) == pytest.approx(min(abs(value - lower), abs(value - upper))
                                              if inside else (lower - value if value < lower
                                                              else value - upper))
    # a stored row without its margin: the report measures it from the value and bounds
    assert ConstraintView(replace(check, margin=None), None).margin == pytest.approx(
        check.margin, rel=0, abs=1e-12)
    assert ConstraintView(replace(check, lower=None, upper=None, margin=None),
                          None).margin == math.inf
    assert ConstraintView(replace(check, value=None, margin=None), None).margin == -math.inf


def test_variable_on_a_bound() -> None:
    assert VariableView("a", 1, 0.0, 19.99, -20.0, 20.0).bound == "upper"
    assert VariableView("a", 1, 0.0, -20.0, -20.0, 20.0).bound == "lower"
    assert VariableView("a", 1, 0.0, 19.0, -20.0, 20.0).bound is None


# ----------------------------------------------------------------- independent solver
def test_oracle_agrees_with_the_solver(rover, rover_opt) -> None:
    samples = np.linspace(-120.0, 120.0, 7)
    for corner in (rover, rover_opt):
        a = agreement(corner, samples)
        assert a.max_angle_diff_deg < 1e-8
        assert a.max_point_diff_mm < 1e-8
    # the oracle is sensitive: 2 mm on the steering arm changes its toe curve
    _, toe, _ = camber_toe_deg(rover, samples)
    moved = rover.points.copy()
    moved[POINT_INDEX["tierod_outer"], 0] += 2.0
    _, toe_moved, _ = camber_toe_deg(rover.with_points(moved), samples)
    assert np.max(np.abs(toe_moved - toe)) > 0.05


def test_operating_range_holds_all_but_the_tails_of_the_drive() -> None:
    from types import SimpleNamespace

    from hardpoint.drive.report import HistogramShare
    from hardpoint.report.results import operating_range_mm

    edges = tuple(float(e) for e in range(-100, 101, 10))  # 20 bins of 10 mm
    share = [0.0] * 20
    share[3], share[10], share[16] = 0.001, 0.99, 0.009  # bins -70..-60, 0..10, 60..70
    doc = SimpleNamespace(histograms={"travel_mm": HistogramShare(edges, tuple(share),
                                                                   tuple(share))})
    assert operating_range_mm(doc) == (0.0, 70.0)  # the 0.1 % tail at -70 mm is left out
    assert operating_range_mm(doc, share=0.0) == (-70.0, 70.0)
    assert operating_range_mm(SimpleNamespace(histograms={})) is None


def test_heatmap_twin_shows_the_same_cells() -> None:
    from hardpoint.plotting.sensitivity import share_heatmap

    rng = np.random.default_rng(3)
    z = 20.0 * rng.random((4, 3))
    rows, cols, sel = ["a (DV1)", "b (DV2)", "c (DV3)", "d (DV4)"], ["Cs", "Tx", "f1"], \
        [True, False, True, False]
    a = interactive.heatmap(z, rows, cols, title="t", selected_rows=sel, threshold=5.0)
    b = share_heatmap(z, rows, cols, title="t", selected_rows=sel, threshold=5.0)
    ax = b.axes[0]
    assert list(a.data[0].y) == [t.get_text() for t in ax.get_yticklabels()]
    assert list(a.data[0].x) == [t.get_text() for t in ax.get_xticklabels()]
    np.testing.assert_array_equal(np.asarray(a.data[0].z), ax.images[0].get_array())
    assert [label.startswith("▶") for label in a.data[0].y] == sel


def test_side_effects_name_a_sign_flip_a_moved_mean_and_a_wider_range() -> None:
    from types import SimpleNamespace

    from hardpoint.report.sections import SIDE_EFFECT_CURVES, side_effects

    flat = np.linspace(-1.0, 1.0, 11)
    base = {m: 5.0 + flat for m, _, _ in SIDE_EFFECT_CURVES}
    same = side_effects(SimpleNamespace(**base), SimpleNamespace(**base))
    assert same == []
    moved = dict(base, scrub_radius_mm=-5.0 + flat, trail_mm=20.0 + flat,
                 caster_deg=5.0 + 3.0 * flat)
    text = side_effects(SimpleNamespace(**base), SimpleNamespace(**moved))
    assert len(text) == 3
    assert text[0].startswith("the scrub radius changes sign")
    assert "mean of +5.00 to +20.00 mm" in text[1]
    assert "ranges over 6.00 deg where the baseline's ranges over 2.00" in text[2]


def test_distinct_rows_keep_the_chosen_design_among_its_equals() -> None:
    import pandas as pd

    from hardpoint.report.sections import distinct_rows

    table = pd.DataFrame({"design": [0, 1, 2, 3], "f1": [3.0, 3.00001, 3.00001, 4.0],
                          "feasible": [True] * 4, "chosen": [False, False, True, False]})
    shown, dropped = distinct_rows(table, {"f1": "{:.4f}"})
    assert dropped == 2 and list(shown["design"]) == [2, 3]
    assert shown["chosen"].sum() == 1
