"""The design responses: paper, stroke-wide guards and wear, and the failure semantics."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from hardpoint.errors import InputError
from hardpoint.kinematics.responses import evaluate_points, responses
from hardpoint.kinematics.sweep import sweep, sweep_batch
from hardpoint.names import (
    GUARD_RESPONSES,
    PAPER_RESPONSES,
    POINT_INDEX,
    RESPONSE_DESCRIPTIONS,
    RESPONSE_UNITS,
    RESPONSES,
    WEAR_RESPONSES,
)
from hardpoint.optim.constraints import Constraint, ConstraintSet, parse_expression
from hardpoint.tyre.model import TyreModel
from hardpoint.tyre.wear import wear_of_sweep

TRAVEL = np.linspace(-120.0, 120.0, 241)


def _sweep(corner):
    """The same sweep as evaluate_points solves (no derivative samples)."""
    sw = sweep_batch(corner, None, TRAVEL, derivatives=False)
    return type("One", (), {name: getattr(sw, name)[0] for name in (
        "camber_deg", "toe_deg", "caster_deg", "kpi_deg", "scrub_radius_mm", "trail_mm",
        "half_track_change_mm", "wheel_center_x_shift_mm")})


def _short_upper_arm(points: np.ndarray) -> np.ndarray:
    pts = points.copy()
    for name in ("uca_front", "uca_rear"):
        pts[POINT_INDEX[name], 1] -= 120.0  # a short upper arm: locks up in jounce/rebound
    return pts


def test_every_response_is_named_described_and_has_a_unit() -> None:
    assert RESPONSES == PAPER_RESPONSES + GUARD_RESPONSES + WEAR_RESPONSES
    assert len(set(RESPONSES)) == len(RESPONSES)
    for name in RESPONSES:
        assert name.isidentifier() and name in RESPONSE_DESCRIPTIONS and name in RESPONSE_UNITS
        assert parse_expression(name) == {name: 1.0}


def test_guards_are_the_stroke_extremes_of_the_sweep(rover, rover_opt) -> None:
    base = _sweep(rover)
    other = _sweep(rover_opt)
    r, _ = evaluate_points(rover, np.stack([rover.points, rover_opt.points]), TRAVEL,
                           names=GUARD_RESPONSES)
    for d, sw in enumerate((base, other)):
        assert r["caster_range_deg"][d] == np.max(sw.caster_deg) - np.min(sw.caster_deg)
        assert r["kpi_range_deg"][d] == np.max(sw.kpi_deg) - np.min(sw.kpi_deg)
        assert r["trail_min_mm"][d] == np.min(sw.trail_mm)
        assert r["scrub_change_max_mm"][d] == np.max(np.abs(sw.scrub_radius_mm
                                                            - base.scrub_radius_mm))
        x = sw.wheel_center_x_shift_mm
        assert r["recession_range_mm"][d] == np.max(x) - np.min(x)
    assert r["scrub_change_max_mm"][0] == 0.0  # the baseline against itself
    assert r["scrub_change_max_mm"][1] > 0.0


def test_wear_responses_are_wear_of_sweep(rover, rover_opt) -> None:
    tyre = TyreModel.from_corner(rover)
    r, _ = evaluate_points(rover, np.stack([rover.points, rover_opt.points]), TRAVEL,
                           names=WEAR_RESPONSES)
    for d, corner in enumerate((rover, rover_opt)):
        summary = wear_of_sweep(sweep_batch(corner, None, TRAVEL, derivatives=False),
                                tyre).summary
        assert r["W"][d] == summary.comprehensive_nmm[0]
        assert r["W_camber"][d] == summary.camber_part_nmm[0]
        assert r["W_toe"][d] == summary.toe_part_nmm[0]
    assert_allclose(r["W"], r["W_camber"] + r["W_toe"], rtol=1e-12)


def test_paper_responses_are_unchanged_by_asking_for_more(rover, rover_opt) -> None:
    pts = np.stack([rover.points, rover_opt.points])
    paper, _ = evaluate_points(rover, pts, TRAVEL)
    everything, _ = evaluate_points(rover, pts, TRAVEL, names=RESPONSES)
    assert tuple(paper) == PAPER_RESPONSES and tuple(everything) == RESPONSES
    for name in PAPER_RESPONSES:
        assert_array_equal(paper[name], everything[name])
    sw = _sweep(rover_opt)
    assert paper["Cs"][1] == sw.camber_deg[-1] and paper["Tx"][1] == sw.toe_deg[0]
    assert paper["Sm"][1] == abs(sw.half_track_change_mm[-1])


def test_a_design_that_fails_anywhere_has_nan_for_every_response(rover) -> None:
    bad = _short_upper_arm(rover.points)
    pts = np.stack([rover.points, bad, rover.points])
    r, sw = evaluate_points(rover, pts, TRAVEL, names=RESPONSES)
    assert_array_equal(sw.design_ok, [True, False, True])
    assert sw.ok[1].any()  # it does assemble at the design position and near it
    assert sw.failure[1] is not None and sw.failure[0] is None
    alone, _ = evaluate_points(rover, rover.points[None], TRAVEL, names=RESPONSES)
    for name in RESPONSES:
        assert np.isnan(r[name][1]), name
        assert r[name][0] == r[name][2] == alone[name][0], name


def test_design_ok_of_a_single_corner_sweep(rover) -> None:
    sw = sweep(rover, TRAVEL)
    assert sw.design_ok.shape == () and bool(sw.design_ok)
    one = responses(sw, 0.0, tyre=TyreModel.from_corner(rover), names=("W", "Cs"))
    assert np.ndim(one["W"]) == 0 and np.isfinite(one["W"])


def test_responses_need_their_inputs_and_known_names(rover) -> None:
    sw = sweep_batch(rover, None, TRAVEL, derivatives=False)
    with pytest.raises(InputError, match="tyre"):
        responses(sw, 0.0, names=("W",))
    with pytest.raises(InputError, match="baseline_scrub_mm"):
        responses(sw, 0.0, names=("scrub_change_max_mm",))
    with pytest.raises(InputError, match="baseline_scrub_mm"):
        responses(sw, 0.0, baseline_scrub_mm=np.zeros(3), names=("scrub_change_max_mm",))
    with pytest.raises(InputError, match="unknown response"):
        evaluate_points(rover, rover.points[None], TRAVEL, names=("Wear",))


def test_new_responses_in_constraints(rover, rover_opt) -> None:
    r, _ = evaluate_points(rover, np.stack([rover.points, rover_opt.points]), TRAVEL,
                           names=RESPONSES)
    guards = ConstraintSet((Constraint("caster", "caster_range_deg", upper=2.0),
                            Constraint("trail", "trail_min_mm", lower=-3.0),
                            Constraint("wear", "W", upper=2800.0)))
    assert [c.unit for c in guards] == ["deg", "mm", "N·mm"]
    g = guards.g(r)
    satisfied = g <= 0.0
    assert_array_equal(satisfied[:, 0], r["caster_range_deg"] <= 2.0)
    assert_array_equal(satisfied[:, 1], r["trail_min_mm"] >= -3.0)
    assert_array_equal(satisfied[:, 2], r["W"] <= 2800.0)
