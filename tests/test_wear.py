"""Wear along a sweep: per-point parts, the comprehensive stroke mean (trapezoid), weights,
before/after comparisons, effect curves, figures and bad input."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from hardpoint.errors import InputError
from hardpoint.kinematics.sweep import sweep
from hardpoint.plotting import save
from hardpoint.plotting.wear import effect_figure, stroke_figure
from hardpoint.tyre.model import TyreModel
from hardpoint.tyre.wear import (
    CSV_COLUMNS,
    SUMMARY_FIGURES,
    compare,
    effect_curve,
    effect_over_ranges,
    relative_change_pct,
    stroke_mean,
    wear_of_curves,
    wear_of_sweep,
)

TRAVEL = np.linspace(-120.0, 120.0, 25)


@pytest.fixture(scope="module")
def tyre(rover) -> TyreModel:
    return TyreModel.from_corner(rover)


def synthetic(travel: np.ndarray = TRAVEL) -> tuple[np.ndarray, np.ndarray]:
    """Camber and toe curves shaped like a corner's: camber falls in jounce, toe bows."""
    z = travel / 120.0
    return 0.3 - 2.0 * z - 1.5 * z**2, 1.0 - 1.2 * z + 0.8 * z**3


def test_per_point_values_come_from_the_tyre_model(tyre) -> None:
    camber, toe = synthetic()
    for mode in ("parts", "signed", "spin"):
        res = wear_of_curves(TRAVEL, camber, toe, tyre, camber_mode=mode, name="syn")
        for i in range(TRAVEL.size):
            one = tyre.wear(toe[i], camber[i], camber_mode=mode)
            assert res.wear_nmm[i] == pytest.approx(one.total_nmm, rel=1e-14)
            assert res.wear_toe_nmm[i] == pytest.approx(one.toe_nmm, rel=1e-14)
            assert res.wear_camber_nmm[i] == pytest.approx(one.camber_nmm, rel=1e-12,
                                                           abs=1e-12)
        assert np.allclose(res.wear_camber_nmm + res.wear_toe_nmm, res.wear_nmm, rtol=1e-13)


def test_comprehensive_is_the_trapezoid_mean_over_the_stroke(tyre) -> None:
    camber, toe = synthetic()
    res = wear_of_curves(TRAVEL, camber, toe, tyre)
    w = res.wear_nmm
    manual = sum(0.5 * (w[i] + w[i + 1]) * (TRAVEL[i + 1] - TRAVEL[i])
                 for i in range(TRAVEL.size - 1)) / (TRAVEL[-1] - TRAVEL[0])
    s = res.summary
    assert s.comprehensive_nmm == pytest.approx(manual, rel=1e-13)
    assert s.camber_part_nmm + s.toe_part_nmm == pytest.approx(s.comprehensive_nmm, rel=1e-13)
    assert s.max_nmm == w.max()
    assert s.rebound_end_nmm == w[0] and s.jounce_end_nmm == w[-1]
    assert not s.weighted
    assert s.toe_part_nmm > s.camber_part_nmm > 0.0


def test_constant_alignment_gives_its_own_wear(tyre) -> None:
    n = TRAVEL.size
    res = wear_of_curves(TRAVEL, np.full(n, 1.0), np.full(n, 1.0), tyre)
    assert res.summary.comprehensive_nmm == pytest.approx(272.2036, rel=1e-6)   # spec
    assert res.summary.toe_part_nmm == pytest.approx(263.1802, rel=1e-6)
    assert res.summary.camber_part_nmm == pytest.approx(9.02336, rel=1e-5)


def test_trapezoid_mean_of_a_linear_profile() -> None:
    t = np.array([-100.0, -20.0, 0.0, 50.0, 120.0])     # uneven spacing
    assert stroke_mean(t, 3.0 * t + 7.0) == pytest.approx(3.0 * 10.0 + 7.0)
    assert stroke_mean(t, np.vstack([t, 2 * t])) == pytest.approx([10.0, 20.0])


@settings(max_examples=60, deadline=None)
@given(values=arrays(np.float64, 25, elements=st.floats(0.0, 1e4)),
       weights=arrays(np.float64, 25, elements=st.floats(0.0, 10.0)))
def test_mean_lies_within_the_values(values: np.ndarray, weights: np.ndarray) -> None:
    m = stroke_mean(TRAVEL, values)
    assert values.min() - 1e-9 <= m <= values.max() + 1e-9
    if np.trapezoid(weights, TRAVEL) > 1e-6:
        mw = stroke_mean(TRAVEL, values, weights)
        assert values.min() - 1e-6 <= mw <= values.max() + 1e-6
        assert stroke_mean(TRAVEL, values, 3.7 * weights) == pytest.approx(mw, rel=1e-12)


def test_weights(tyre) -> None:
    camber, toe = synthetic()
    plain = wear_of_curves(TRAVEL, camber, toe, tyre)
    uniform = wear_of_curves(TRAVEL, camber, toe, tyre, weights=np.full(TRAVEL.size, 2.5))
    assert uniform.summary.weighted
    for figure, _ in SUMMARY_FIGURES:
        assert getattr(uniform.summary, figure) == pytest.approx(
            getattr(plain.summary, figure), rel=1e-13)
    # weights concentrated near the design position, where the wear is least
    w = np.exp(-0.5 * (TRAVEL / 15.0) ** 2)
    weighted = wear_of_curves(TRAVEL, camber, toe, tyre, weights=w)
    expected = np.trapezoid(w * plain.wear_nmm, TRAVEL) / np.trapezoid(w, TRAVEL)
    assert weighted.summary.comprehensive_nmm == pytest.approx(expected, rel=1e-13)
    assert weighted.summary.comprehensive_nmm < plain.summary.comprehensive_nmm
    assert weighted.summary.max_nmm == plain.summary.max_nmm     # max and ends unweighted


def test_load_per_point(tyre) -> None:
    camber, toe = synthetic()
    load = np.linspace(700.0, 950.0, TRAVEL.size)
    res = wear_of_curves(TRAVEL, camber, toe, tyre, load_n=load)
    assert np.allclose(res.wear_nmm, tyre.wear(toe, camber, load).total_nmm, rtol=1e-14)
    nominal = wear_of_curves(TRAVEL, camber, toe, tyre, load_n=810.0)
    assert np.allclose(nominal.wear_nmm, wear_of_curves(TRAVEL, camber, toe, tyre).wear_nmm,
                       rtol=1e-14)
    assert "load_n" in res.columns()


def test_batch_of_designs(tyre) -> None:
    camber, toe = synthetic()
    cams = np.vstack([camber, 0.5 * camber, camber + 1.0])
    toes = np.vstack([toe, toe, -toe])
    batch = wear_of_curves(TRAVEL, cams, toes, tyre)
    assert batch.is_batch
    for i in range(3):
        one = wear_of_curves(TRAVEL, cams[i], toes[i], tyre)
        for figure, _ in SUMMARY_FIGURES:
            assert getattr(batch.summary, figure)[i] == pytest.approx(
                getattr(one.summary, figure), rel=1e-13)
    with pytest.raises(ValueError, match="single corner"):
        batch.columns()
    assert len(json.loads(json.dumps(batch.summary.to_dict()))["comprehensive_nmm"]) == 3


def test_compare(tyre) -> None:
    camber, toe = synthetic()
    before = wear_of_curves(TRAVEL, camber, toe, tyre, name="before")
    after = wear_of_curves(TRAVEL, 0.5 * camber, toe / math.sqrt(2.0), tyre, name="after")
    comp = compare(before, after)
    assert [r.figure for r in comp.rows] == [f for f, _ in SUMMARY_FIGURES]
    for row in comp.rows:
        b = getattr(before.summary, row.figure)
        a = getattr(after.summary, row.figure)
        assert row.before_nmm == b and row.after_nmm == a
        assert row.change_pct == pytest.approx(100.0 * (a / b - 1.0), rel=1e-13)
    # wear ~ slip^2 at small slip: halving the toe slip^2 roughly halves the toe part
    assert -60.0 < comp.row("toe_part_nmm").change_pct < -40.0
    same = compare(before, before)
    assert all(r.change_pct == 0.0 for r in same.rows)
    d = json.loads(json.dumps(comp.to_dict()))
    assert d["figures"]["comprehensive_nmm"]["change_pct"] == pytest.approx(
        comp.row("comprehensive_nmm").change_pct)
    with pytest.raises(KeyError):
        comp.row("nope")


def test_relative_change() -> None:
    """100 (after / before - 1): negative = less after (hardpoint.change)."""
    assert relative_change_pct(200.0, 150.0) == pytest.approx(-25.0)
    assert relative_change_pct(100.0, 130.0) == pytest.approx(30.0)
    assert math.isnan(relative_change_pct(0.0, 1.0))
    assert np.allclose(relative_change_pct([1.0, 2.0], [0.5, 2.0]), [-50.0, 0.0])


def test_compare_needs_the_same_tyre_mode_and_travel(tyre) -> None:
    camber, toe = synthetic()
    before = wear_of_curves(TRAVEL, camber, toe, tyre)
    other_tyre = dataclasses.replace(tyre, friction_coefficient=0.8)
    with pytest.raises(InputError, match="same tyre"):
        compare(before, wear_of_curves(TRAVEL, camber, toe, other_tyre))
    with pytest.raises(InputError) as info:
        compare(before, wear_of_curves(TRAVEL, camber, toe, tyre, camber_mode="spin"))
    assert info.value.key == "after.mode" and info.value.value == "spin"
    t2 = np.linspace(-100.0, 100.0, TRAVEL.size)
    with pytest.raises(InputError, match="same travel"):
        compare(before, wear_of_curves(t2, camber, toe, tyre))
    with pytest.raises(InputError, match="weights"):
        compare(before, wear_of_curves(TRAVEL, camber, toe, tyre, weights=np.ones(TRAVEL.size)))
    batch = wear_of_curves(TRAVEL, np.vstack([camber, camber]), toe, tyre)
    with pytest.raises(InputError, match="single-corner"):
        compare(batch, before)


@pytest.mark.parametrize(("kwargs", "key", "value"), [
    ({"toe_deg": np.where(np.arange(25) == 3, np.nan, 0.0)}, "toe_deg[3]", math.nan),
    ({"camber_deg": np.where(np.arange(25) == 7, np.inf, 0.0)}, "camber_deg[7]", math.inf),
    ({"travel_mm": TRAVEL[::-1]}, "travel_mm[1]", 110.0),
    ({"travel_mm": np.where(np.arange(25) == 2, np.nan, TRAVEL)}, "travel_mm[2]", math.nan),
    ({"weights": -np.ones(25)}, "weights[0]", -1.0),
    ({"weights": np.zeros(25)}, "weights", None),
    ({"weights": np.ones(24)}, "weights", "shape (24,)"),
    ({"toe_deg": np.zeros(24)}, "toe_deg", "shape (24,)"),
    ({"load_n": np.where(np.arange(25) == 4, 0.0, 810.0)}, "load_n[4]", 0.0),
    ({"load_n": -5.0}, "load_n[0]", -5.0),
    ({"camber_mode": "both"}, "camber_mode", "both"),
])
def test_bad_input_names_key_and_value(tyre, kwargs, key: str, value: object) -> None:
    camber, toe = synthetic()
    args = {"travel_mm": TRAVEL, "camber_deg": camber, "toe_deg": toe}
    for k in ("travel_mm", "camber_deg", "toe_deg"):
        if k in kwargs:
            args[k] = kwargs.pop(k)
    with pytest.raises(InputError) as info:
        wear_of_curves(args["travel_mm"], args["camber_deg"], args["toe_deg"], tyre, **kwargs)
    assert info.value.key == key
    if isinstance(value, float) and math.isnan(value):
        assert math.isnan(info.value.value)
    elif value is not None:
        assert info.value.value == value
    assert key in str(info.value)


def test_effect_curves(tyre) -> None:
    cam = effect_curve(tyre, "camber")
    toe = effect_curve(tyre, "toe")
    assert cam.angle_deg[0] == 0.0 and cam.angle_deg[-1] == 5.0 and cam.angle_deg.size == 101
    assert np.all(np.diff(cam.wear_nmm) > 0.0) and np.all(np.diff(toe.wear_nmm) > 0.0)
    assert cam.wear_nmm[20] == pytest.approx(9.0234, rel=1e-4)       # 1 deg, spec
    assert toe.wear_nmm[-1] == pytest.approx(5779.31, rel=1e-6)      # 5 deg, spec
    assert np.all(effect_curve(tyre, "camber", camber_mode="spin").wear_nmm == pytest.approx(0.0))
    assert np.allclose(effect_curve(tyre, "toe", camber_mode="signed").wear_nmm, toe.wear_nmm)
    assert json.loads(json.dumps(cam.to_dict()))["angle"] == "camber"
    with pytest.raises(InputError):
        effect_curve(tyre, "caster")


def test_rover_sweep_wear_and_published_variant(rover, rover_opt, tyre) -> None:
    sw = sweep(rover, TRAVEL)
    res = wear_of_sweep(sw, tyre, name=rover.name)
    assert np.array_equal(res.camber_deg, sw.camber_deg)
    assert np.array_equal(res.toe_deg, sw.toe_deg)
    i0 = int(np.flatnonzero(TRAVEL == 0.0)[0])
    assert res.wear_nmm[i0] == pytest.approx(0.0, abs=1e-9)     # static alignment 0, 0
    assert np.all(res.wear_nmm >= 0.0)
    assert list(res.columns()) == list(CSV_COLUMNS)
    assert list(res.to_pandas().columns) == list(CSV_COLUMNS)
    d = json.loads(json.dumps(res.to_dict(points=True)))
    for figure, _ in SUMMARY_FIGURES:
        assert d[figure] == pytest.approx(getattr(res.summary, figure))
    assert d["tyre"]["contact_half_length_mm"] == pytest.approx(164.4525, rel=1e-6)
    assert any("isotropic mesh" in line for line in d["assumptions"])
    assert len(d["points"]["wear_nmm"]) == TRAVEL.size
    other = wear_of_sweep(sweep(rover_opt, TRAVEL), tyre, name=rover_opt.name)
    comp = compare(res, other)
    assert comp.row("comprehensive_nmm").before_nmm == res.summary.comprehensive_nmm


def test_figures(tmp_path: Path, tyre) -> None:
    camber, toe = synthetic()
    a = wear_of_curves(TRAVEL, camber, toe, tyre, name="a")
    b = wear_of_curves(TRAVEL, 0.5 * camber, 0.5 * toe, tyre, name="b")
    fig = stroke_figure([a, b])
    assert len(fig.axes[0].lines) == 2 * 3 + 1          # 3 per corner + the design line
    save(fig, tmp_path / "stroke.png")
    curves = [effect_curve(tyre, "toe"), effect_curve(tyre, "toe", camber_mode="spin")]
    fig = effect_figure(curves)
    assert len(fig.axes[0].lines) == 2
    save(fig, tmp_path / "toe.png")
    assert (tmp_path / "stroke.png").stat().st_size > 1000
    assert (tmp_path / "toe.png").read_bytes()[:4] == b"\x89PNG"
    with pytest.raises(ValueError):
        effect_figure([effect_curve(tyre, "toe"), effect_curve(tyre, "camber")])
    with pytest.raises(ValueError):
        stroke_figure([])


@settings(max_examples=60, deadline=None)
@given(st.sampled_from(["camber", "toe"]),
       st.lists(arrays(np.float64, st.integers(1, 30),
                       elements=st.floats(-15.0, 15.0) | st.just(np.nan))
                .filter(lambda a: bool(np.isfinite(a).any())), min_size=1, max_size=3))
def test_effect_over_ranges_covers_every_range_and_zero(rover, angle: str,
                                                        angles: list[np.ndarray]) -> None:
    tyre = TyreModel.from_corner(rover)
    curve, ranges = effect_over_ranges(tyre, angle, angles)
    assert ranges == [(float(np.nanmin(a)), float(np.nanmax(a))) for a in angles]
    x = curve.angle_deg
    assert x.size == 201 and np.all(np.diff(x) > 0.0)
    assert x[0] < min(0.0, *(lo for lo, _ in ranges))
    assert x[-1] > max(0.0, *(hi for _, hi in ranges))
    # the curve is the tyre's own wear work at those angles, the other angle 0
    direct = (tyre.wear(0.0, x) if angle == "camber" else tyre.wear(x, 0.0)).total_nmm
    np.testing.assert_array_equal(curve.wear_nmm, np.broadcast_to(direct, x.shape))


def test_the_comparison_figures_show_the_range_each_corner_sweeps(tyre) -> None:
    from hardpoint import palette
    from hardpoint.pipeline.wear import range_curves

    camber, toe = synthetic()
    a = wear_of_curves(TRAVEL, camber, toe, tyre, name="before-corner")
    b = wear_of_curves(TRAVEL, 0.5 * camber, 0.2 * toe, tyre, name="after-corner")
    curves, ranges, title = range_curves(tyre, "toe", ["parts"], (a, b))
    assert [(s.label, s.color) for s, _, _ in ranges] == [
        ("before-corner", palette.series("baseline").color),
        ("after-corner", palette.series("chosen").color)]
    assert [(lo, hi) for _, lo, hi in ranges] == [
        (float(toe.min()), float(toe.max())), (float((0.2 * toe).min()), float((0.2 * toe).max()))]
    assert list(curves) == ["W against toe (camber 0), Fz 810 N"] and "(parts mode)" in title
    both, _, title = range_curves(tyre, "camber", ["signed", "parts"], (a, b))
    assert [k.split(", ")[1] for k in both] == ["signed mode", "parts mode"]
    assert "(signed, parts modes)" in title
    for mode, (x, w) in zip(("signed", "parts"), both.values(), strict=True):
        assert x[0] < min(0.0, float(camber.min())) and x[-1] > max(0.0, float(camber.max()))
        direct = tyre.wear(0.0, x, camber_mode=mode).total_nmm
        np.testing.assert_array_equal(w, np.broadcast_to(direct, x.shape))
