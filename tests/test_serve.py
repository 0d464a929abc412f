"""``hardpoint serve`` without a server: edit state, evaluation, figure updates, caps, files."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hs

from hardpoint.errors import InputError, KinematicsError
from hardpoint.io.corner_file import dumps, load_preset, preset_text
from hardpoint.kinematics.outline import pose_outlines
from hardpoint.kinematics.responses import baseline_kpi_deg, responses
from hardpoint.kinematics.sweep import sweep
from hardpoint.names import POINT_INDEX, RESPONSES, WEAR_RESPONSES
from hardpoint.optim.constraints import DEFAULT_CONSTRAINTS, DEFAULT_SLACK
from hardpoint.report import interactive
from hardpoint.serve import figures
from hardpoint.serve import state as st
from hardpoint.serve.evaluate import CURVE_METRICS, evaluate
from hardpoint.serve.files import MAX_UPLOAD_BYTES, corner_download, corner_from_upload
from hardpoint.serve.limits import RateLimiter
from hardpoint.tyre.model import TyreModel

ROVER = load_preset("lunar-rover")
FAILING = ("uca_outer.z", -80.0)  # lowers the upper ball joint until the arms lock in rebound


def moved(variable: str, delta_mm: float):
    return ROVER.moved({variable: ROVER.coordinate(variable) + delta_mm})


# ----------------------------------------------------------------------------- state
@settings(max_examples=60, deadline=None)
@given(hs.lists(hs.sampled_from(["push", "undo", "redo", "reset"]), max_size=30),
       hs.randoms(use_true_random=False))
def test_history_follows_a_list_model(ops, rnd):
    """Undo/redo/reset against an independent list-and-cursor model of an editor history."""
    state = st.initial(ROVER)
    model, cursor = [ROVER.points.ravel().tolist()], 0
    for op in ops:
        if op == "push":
            pts = np.array(state.points)
            pts[rnd.randrange(8), rnd.randrange(3)] += rnd.choice([-1.5, 0.5, 2.0])
            state = st.push(state, pts)
            flat = pts.ravel().tolist()
            if flat != model[cursor]:
                model = [*model[: cursor + 1], flat]
                cursor = len(model) - 1
        elif op == "undo":
            state = st.undo(state)
            cursor = max(cursor - 1, 0)
        elif op == "redo":
            state = st.redo(state)
            cursor = min(cursor + 1, len(model) - 1)
        else:
            state = st.reset(state)
            flat = ROVER.points.ravel().tolist()
            if flat != model[cursor]:
                model = [*model[: cursor + 1], flat]
                cursor = len(model) - 1
        assert state.points.ravel().tolist() == model[cursor]
        assert state.can_undo == (cursor > 0)
        assert state.can_redo == (cursor < len(model) - 1)
        back = st.from_json(st.to_json(state))
        assert (back.history, back.index) == (state.history, state.index)
        np.testing.assert_array_equal(back.baseline.points, ROVER.points)


def test_history_is_capped():
    state = st.initial(ROVER)
    for k in range(st.MAX_HISTORY + 10):
        state = st.push(state, ROVER.moved({"lca_outer.z": 130.0 + 0.01 * (k + 1)}).points)
    assert len(state.history) == st.MAX_HISTORY
    assert state.corner.coordinate("lca_outer.z") == pytest.approx(130.0 + 0.01 * 210)


OPT = load_preset("lunar-rover-published-opt")


def test_an_upload_changes_the_current_design_only_and_undo_takes_it_back():
    edited = st.push(st.initial(ROVER), moved("lca_outer.z", 2.0).points)
    loaded = st.load(edited, OPT)
    assert loaded.baseline == ROVER  # name, points and data of the baseline stay
    np.testing.assert_array_equal(loaded.points, OPT.points)
    assert loaded.name == OPT.name and loaded.corner.name == OPT.name
    assert loaded.can_undo
    back = st.undo(loaded)
    np.testing.assert_array_equal(back.points, edited.points)
    assert back.name == "lunar-rover" and back.baseline == ROVER
    again = st.from_json(st.to_json(loaded))
    assert again == loaded


def test_an_upload_recording_a_baseline_sets_both_in_one_step():
    chosen = OPT.with_baseline(moved("uca_outer.z", -3.0).with_points(
        moved("uca_outer.z", -3.0).points, name="older"))
    state = st.push(st.initial(ROVER), moved("tierod_inner.z", 1.0).points)
    loaded = st.load(state, chosen)
    assert loaded.baseline.name == "older"
    np.testing.assert_array_equal(loaded.baseline.points, moved("uca_outer.z", -3.0).points)
    assert loaded.baseline.baseline_points is None
    np.testing.assert_array_equal(loaded.points, OPT.points)
    assert loaded.index == state.index + 1
    back = st.undo(loaded)  # one step takes both back
    assert back.baseline == ROVER
    np.testing.assert_array_equal(back.points, state.points)
    assert st.redo(back) == loaded
    assert st.from_json(st.to_json(loaded)) == loaded
    # a file recording its baseline opened on the command line starts the same way
    opened = st.initial(chosen)
    assert opened.baseline == loaded.baseline and opened.name == OPT.name
    assert not opened.can_undo


def test_make_baseline_is_one_undoable_step():
    state = st.load(st.initial(ROVER), OPT)
    made = st.make_baseline(state)
    assert made.baseline.name == OPT.name
    np.testing.assert_array_equal(made.baseline.points, OPT.points)
    assert made.baseline.tyre == ROVER.tyre  # the design's data were the baseline's
    np.testing.assert_array_equal(made.points, OPT.points)
    assert st.make_baseline(made) == made  # already the baseline: nothing added
    back = st.undo(made)
    assert back.baseline == ROVER and back.name == state.name and back.can_redo
    np.testing.assert_array_equal(back.points, state.points)
    # an entry's range is now measured from the new baseline
    far = OPT.coordinate("lca_outer.z") + 19.0
    st.check_entry(made, "lca_outer.z", str(far))
    with pytest.raises(InputError, match=r"outside the baseline 128\.8"):
        st.check_entry(made, "lca_outer.z", str(far + 2.0))


def test_the_baselines_of_the_history_are_capped_and_unused_ones_dropped():
    state = st.initial(ROVER)
    for k in range(st.MAX_BASELINES + 5):
        state = st.make_baseline(st.push(state, moved("lca_outer.z", 0.1 * (k + 1)).points))
    assert len(state.baselines) == st.MAX_BASELINES
    assert len(set(state.bases)) == st.MAX_BASELINES
    assert state.baseline.coordinate("lca_outer.z") == pytest.approx(130.02 + 0.1 * 21)
    back = st.from_json(st.to_json(state))
    assert back == state
    # a new edit after undoing drops the redo branch and the baselines only it used
    undone = st.undo(st.undo(st.undo(state)))
    edited = st.push(undone, moved("lca_front.x", 1.0).points)
    assert len(edited.history) == undone.index + 2
    assert set(edited.bases) == set(range(len(edited.baselines)))


def test_the_baselines_km_and_scrub_margins_are_full_and_the_uploads_measured_from_it():
    state = st.load(st.initial(ROVER), OPT)
    ev = evaluate(state.baseline, state.points)
    base = {r.name: r for r in ev.constraints[0]}
    cur = {r.name: r for r in ev.constraints[1]}
    assert base["Km"].value == 0.0 and base["Km"].margin == pytest.approx(1.0)
    assert base["scrub_change_max_mm"].value == 0.0
    assert base["scrub_change_max_mm"].margin == pytest.approx(8.0)
    assert cur["Km"].value == pytest.approx(baseline_kpi_deg(OPT) - baseline_kpi_deg(ROVER),
                                            abs=1e-12)
    assert cur["Km"].value != 0.0
    want_scrub = float(np.max(np.abs(sweep(OPT).scrub_radius_mm
                                     - sweep(ROVER).scrub_radius_mm)))
    assert cur["scrub_change_max_mm"].value == pytest.approx(want_scrub, rel=1e-9)
    assert cur["scrub_change_max_mm"].value > 0.0


@settings(max_examples=80, deadline=None)
@given(hs.recursive(hs.none() | hs.booleans() | hs.floats() | hs.integers() | hs.text(),
                    lambda inner: hs.lists(inner, max_size=5)
                    | hs.dictionaries(hs.text(max_size=8), inner, max_size=5), max_leaves=20))
def test_from_json_refuses_anything_else(data):
    with pytest.raises(st.InvalidState):
        st.from_json(data)


@pytest.mark.parametrize("change", [
    {"version": 1}, {"version": 3}, {"index": 1}, {"index": -1}, {"index": True},
    {"history": []}, {"history": [[0.0] * 32]}, {"history": [[float("nan")] * 33]},
    {"baselines": ["x = 1"]}, {"baselines": [7]}, {"baselines": []}, {"baseline": "x = 1"},
    {"baselines": [preset_text("lunar-rover")] * 2}, {"bases": [1]}, {"bases": [True]},
    {"bases": []}, {"names": []}, {"names": [7]}, {"names": ["a\x00b"]}, {"extra": 1},
])
def test_from_json_refuses_a_tampered_state(change):
    data = {**st.to_json(st.initial(ROVER)), **change}
    with pytest.raises(st.InvalidState):
        st.from_json(data)


def test_check_entry_sets_exactly_one_coordinate():
    state = st.initial(ROVER)
    pts = st.check_entry(state, "uca_outer.z", " 550.1 ")
    expected = np.array(ROVER.points)
    expected[POINT_INDEX["uca_outer"], 2] = 550.1
    np.testing.assert_array_equal(pts, expected)


@pytest.mark.parametrize(("variable", "text", "range_mm", "problem"), [
    ("lca_outer.z", "abc", 20.0, "is not a number"),
    ("lca_outer.z", "", 20.0, "is not a number"),
    ("lca_outer.z", "nan", 20.0, "must be finite"),
    ("lca_outer.z", "-inf", 20.0, "must be finite"),
    ("lca_outer.z", "150.03", 20.0, "outside the baseline 130.02 +/- 20 mm"),
    ("lca_outer.z", None, 20.0, "must be a number"),
    ("wheel_center.y", "5", 1000.0, "right-hand corner"),
    ("lca_outer.z", "555.1", 1000.0, "lies on the"),
])
def test_check_entry_refuses_with_a_message(variable, text, range_mm, problem):
    state = st.initial(ROVER)
    if variable == "lca_outer.z" and text == "555.1":
        # put the lower ball joint on the upper one except for z: then z = 555.1 coincides
        state = st.push(state, ROVER.moved({"lca_outer.x": 1807.245, "lca_outer.y": -675.35})
                        .points)
        problem = "coincides with points.uca_outer"
    with pytest.raises(InputError) as info:
        st.check_entry(state, variable, text, range_mm)
    message = str(info.value)
    assert problem in message
    assert message.startswith("entry: ")


# ----------------------------------------------------------------------------- evaluate
def test_evaluation_matches_the_single_corner_sweep():
    corner = moved("uca_outer.z", -5.0)
    ev = evaluate(ROVER, corner.points)
    assert ev.ok
    reference = sweep(corner)
    for metric in CURVE_METRICS:
        np.testing.assert_allclose(getattr(ev.sweeps[1], metric), getattr(reference, metric),
                                   rtol=0, atol=0, err_msg=metric)
        np.testing.assert_allclose(getattr(ev.sweeps[0], metric), getattr(sweep(ROVER), metric),
                                   rtol=0, atol=1e-9, err_msg=metric)
    want = responses(reference, baseline_kpi_deg(ROVER))
    # the stroke-wide guards and the wear work, from their definitions
    assert ev.responses["trail_min_mm"][1] == pytest.approx(reference.trail_mm.min(), abs=1e-9)
    assert ev.responses["caster_range_deg"][1] == pytest.approx(
        np.ptp(reference.caster_deg), abs=1e-9)
    # the wear responses as hardpoint.kinematics.responses computes them
    wear = responses(reference, baseline_kpi_deg(ROVER), names=WEAR_RESPONSES,
                     tyre=TyreModel.from_corner(ROVER))
    for name in WEAR_RESPONSES:
        assert ev.responses[name][1] == pytest.approx(float(wear[name]), rel=1e-12)
    assert list(ev.responses) == list(RESPONSES)
    for name, value in want.items():
        assert ev.responses[name][1] == pytest.approx(float(value), abs=1e-9)
    g = DEFAULT_CONSTRAINTS.g({k: np.array([v[1]]) for k, v in ev.responses.items()})[0]
    k = 0
    for row, c in zip(ev.constraints[1], DEFAULT_CONSTRAINTS, strict=True):
        worst = max(g[k:k + len(c.g_names)])
        k += len(c.g_names)
        # the margin in response units is the normalised g undone, with its sign turned
        assert row.margin == pytest.approx(-worst * c.effective_scale, abs=1e-9)
        assert row.satisfied == bool(row.margin >= -DEFAULT_SLACK.of(c.unit))
    assert [r.satisfied for r in ev.constraints[1]] != [r.satisfied for r in ev.constraints[0]]


def test_a_design_that_cannot_assemble_says_where_and_why():
    corner = moved(*FAILING)
    with pytest.raises(KinematicsError) as info:
        sweep(corner)
    ev = evaluate(ROVER, corner.points)
    assert not ev.ok
    assert ev.failure is not None and ev.failure in str(info.value)
    assert "fails at travel" in ev.failure
    assert all(math.isnan(v[1]) for v in ev.responses.values())
    # no value to judge: not assessed, and so not met
    assert all(not r.assessed and r.value is None and r.margin is None and r.satisfied is False
               for r in ev.constraints[1])
    assert ev.wear[1] is None and ev.wear[0] is not None
    assert np.isnan(ev.sweeps[1].toe_deg).any()
    assert np.isfinite(ev.sweeps[0].toe_deg).all()


def test_degenerate_geometry_is_a_failure_not_an_error():
    pts = np.array(ROVER.points)
    pts[POINT_INDEX["lca_outer"]] = pts[POINT_INDEX["uca_outer"]]
    ev = evaluate(ROVER, pts)
    assert ev.failure is not None and "coincides with points.uca_outer" in ev.failure


# ----------------------------------------------------------------------------- figures
def _ys(fig) -> list[np.ndarray]:
    return [np.array(t.y, dtype=float) for t in fig.data]


@pytest.mark.parametrize("constraints", [None, DEFAULT_CONSTRAINTS])
def test_alignment_patch_reproduces_the_full_figure(constraints):
    edited = evaluate(ROVER, moved("uca_outer.z", -5.0).points)
    kpi = baseline_kpi_deg(ROVER)
    start = figures.alignment_figure(evaluate(ROVER, ROVER.points), constraints, kpi)
    for index, trace in figures.alignment_update(edited, constraints).items():
        start.data[index].y = trace["y"]
    full = figures.alignment_figure(edited, constraints, kpi)
    assert len(full.data) == len(start.data)
    labels = {s.label for s in figures.SERIES}
    for a, b in zip(start.data, full.data, strict=True):
        if a.name not in labels:
            continue  # a band: its open side reaches as far as the curves of its build
        np.testing.assert_allclose(np.array(a.y, dtype=float), np.array(b.y, dtype=float),
                                   rtol=0, atol=1e-12, equal_nan=True)


def test_the_patched_toe_trace_is_the_toe_curve():
    edited = evaluate(ROVER, moved("uca_outer.z", -5.0).points)
    toe_trace = figures.current_traces()[CURVE_METRICS.index("toe_deg")]
    np.testing.assert_allclose(figures.alignment_update(edited)[toe_trace]["y"],
                               sweep(moved("uca_outer.z", -5.0)).toe_deg, rtol=0, atol=1e-9)


@pytest.mark.parametrize("travel_index", [0, 60, 120, 240])
def test_corner_view_patch_equals_the_builder_on_the_posed_designs(travel_index):
    current = moved("lca_outer.z", 8.0).points
    ev = evaluate(ROVER, current)
    title, traces = figures.corner_update(ROVER, current, ev, travel_index)
    fig = figures.corner_figure(ROVER, current, ev)
    for i, xyz in traces.items():
        fig.data[i].update(xyz)
    # the report's own outlines of each corner's full sweep, taken at that travel
    tyre = TyreModel.from_corner(ROVER)
    reference = interactive.corner_3d([
        (s, [pose_outlines(c, sweep(c), tyre_width_mm=0.4 * c.wheel.loaded_radius_mm,
                           patch_half_length_mm=1e3 * float(tyre.half_length_m()))
             [travel_index]])
        for s, c in zip(figures.SERIES, (ROVER, ROVER.with_points(current)), strict=True)],
        start_index=0)
    assert sorted(traces) == sorted(figures.corner_traces().values())
    for i in traces:
        for axis in "xyz":
            np.testing.assert_allclose(np.array(getattr(fig.data[i], axis), dtype=float),
                                       np.array(getattr(reference.data[i], axis), dtype=float),
                                       rtol=0, atol=1e-9)
    assert f"{ev.sweeps[0].travel_mm[travel_index]:+.1f} mm" in title


def test_posed_outline_is_rigid_and_at_design_for_zero_travel():
    current = moved("lca_outer.z", 8.0).points
    ev = evaluate(ROVER, current)
    at_design = figures.posed_outline(ROVER, current, ev, 1, 120).points
    for name, p in zip(POINT_INDEX, current, strict=True):
        np.testing.assert_allclose(at_design[name], p, rtol=0, atol=1e-6)
    jounce = figures.posed_outline(ROVER, current, ev, 1, 240).points
    for a, b in (("lca_outer", "uca_outer"), ("uca_outer", "wheel_center"),
                 ("tierod_outer", "lca_outer"), ("lca_front", "lca_outer")):
        assert np.linalg.norm(jounce[a] - jounce[b]) == pytest.approx(
            np.linalg.norm(at_design[a] - at_design[b]), abs=1e-6)
    assert jounce["wheel_center"][2] - at_design["wheel_center"][2] == pytest.approx(
        120.0, abs=1e-6)


def test_corner_view_of_a_design_unsolved_there_is_empty_and_named():
    current = moved(*FAILING).points
    ev = evaluate(ROVER, current)
    title, traces = figures.corner_update(ROVER, current, ev, 0)
    assert "current design cannot assemble here" in title
    empty = [i for i, xyz in traces.items() if not xyz["x"]]
    assert len(empty) == len(traces) // 2


def test_wear_patches_reproduce_the_full_figures():
    edited = evaluate(ROVER, moved("tierod_inner.z", 6.0).points)
    start = figures.wear_stroke_figure(evaluate(ROVER, ROVER.points))
    for index, trace in figures.wear_stroke_update(edited).items():
        start.data[index].update(trace)
    full = figures.wear_stroke_figure(edited)
    for a, b in zip(start.data, full.data, strict=True):
        assert a.name == b.name
        np.testing.assert_allclose(np.array(a.y, dtype=float), np.array(b.y, dtype=float),
                                   rtol=0, atol=1e-9)
    for angle in ("camber", "toe"):
        start = figures.wear_angle_figure(evaluate(ROVER, ROVER.points), angle)
        for index, trace in figures.wear_angle_update(edited, angle).items():
            start.data[index].update(trace)
        full = figures.wear_angle_figure(edited, angle)
        for i in (1, 2):  # the range bars (the curve spans the angles of its own build)
            assert start.data[i].name == full.data[i].name
            np.testing.assert_allclose(start.data[i].x, full.data[i].x, rtol=0, atol=1e-12)
        values = getattr(edited.sweeps[1], f"{angle}_deg")
        np.testing.assert_allclose(full.data[2].x, [values.min(), values.max()], rtol=0,
                                   atol=0)


# ----------------------------------------------------------------------------- limits
def test_rate_limiter_allows_a_burst_then_the_rate():
    now = [100.0]
    limiter = RateLimiter(rate_per_s=2.0, burst=3, clock=lambda: now[0])
    assert [limiter.allow("a") for _ in range(4)] == [True, True, True, False]
    assert limiter.allow("b")  # other clients have their own bucket
    now[0] += 0.49
    assert not limiter.allow("a")
    now[0] += 0.02  # half a second: one token back
    assert limiter.allow("a")
    assert not limiter.allow("a")
    now[0] += 60.0  # never more than the burst
    assert [limiter.allow("a") for _ in range(4)] == [True, True, True, False]


# ----------------------------------------------------------------------------- files
def test_upload_round_trip_and_refusals():
    opt = load_preset("lunar-rover-published-opt")
    back, _ = corner_from_upload(corner_download(opt, "toml").encode(), "C:\\x\\opt.TOML")
    np.testing.assert_array_equal(back.points, opt.points)
    assert back.name == opt.name
    with pytest.raises(InputError, match="too large"):
        corner_from_upload(b"#" * (MAX_UPLOAD_BYTES + 1), "big.toml")
    with pytest.raises(InputError, match="unknown corner file type"):
        corner_from_upload(b"x", "corner.exe")
    with pytest.raises(InputError, match="not UTF-8"):
        corner_from_upload(b"a = \xff\x80", "c.toml")
    # (\xff\xfe alone is the byte-order mark of UTF-16, which the readers name since io-hardening)
    with pytest.raises(InputError, match="UTF-16 LE text; save it as UTF-8"):
        corner_from_upload(b"\xff\xfe", "c.toml")
    with pytest.raises(InputError) as info:
        corner_from_upload(preset_text("lunar-rover").replace("130.02", '"a"').encode(),
                           "/etc/secret/dir/bad.toml")
    assert str(info.value).startswith("bad.toml: points.lca_outer[2]")
    assert "/etc" not in str(info.value)
    assert dumps(ROVER) == corner_download(ROVER, "toml")


def test_the_wear_table_writes_a_change_as_every_table_does():
    """-97.5 % (less): 100 (current/baseline - 1), hardpoint.change's convention."""
    from hardpoint.change import change_text
    from hardpoint.serve.app import _wear_table

    ev = evaluate(ROVER, moved("tierod_inner.z", -2.0).points)
    div = _wear_table(ev)
    table, note = div.children
    row = next(r for r in table.children if getattr(r, "id", None) == "wear-comprehensive_nmm")
    base, cur = ev.wear
    assert cur is not None
    expected = change_text(base.summary.comprehensive_nmm, cur.summary.comprehensive_nmm)
    assert row.children[3].children == expected and "%" in expected
    assert "negative = less wear" in note.children
