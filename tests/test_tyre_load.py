"""Load-weighted wear W_load: the tyre load along the stroke against the rates path's wheel
force (an independent motion ratio), the unseated and bottomed ends, W_load as the stroke
mean of the brush model at those loads, and W_load as an objective."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hardpoint.analyses.rates import rates
from hardpoint.analyses.spring_sizing import size_spring
from hardpoint.analyses.tyre_load import loaded_wear, w_load_of_points
from hardpoint.corner import Corner
from hardpoint.errors import InputError
from hardpoint.kinematics.sweep import sweep_batch
from hardpoint.optim.constraints import PAPER_CONSTRAINTS, used_responses
from hardpoint.pipeline.optimize import ExactModel, LoadWearModel
from hardpoint.pipeline.options import OptimizeOptions
from hardpoint.tyre.model import TyreModel
from hardpoint.tyre.wear import wear_of_curves

TRAVEL = np.linspace(-120.0, 120.0, 241)


def _sized(corner: Corner) -> Corner:
    s = size_spring(corner).sized
    return dataclasses.replace(corner, vehicle=dataclasses.replace(
        corner.vehicle, spring_stiffness_n_per_mm=s.spring_rate_n_per_mm,
        spring_free_length_mm=s.free_length_mm))


def test_load_is_the_rates_wheel_force_plus_the_unsprung_weight(rover: Corner) -> None:
    corner = _sized(rover)
    result = w_load_of_points(corner, corner.points[None], TRAVEL)
    r = rates(corner, TRAVEL)
    v = corner.vehicle
    hand = r.wheel_force_n + v.unsprung_mass_kg * v.gravity_m_s2
    assert not result.load.bottomed.any()
    assert_allclose(result.load.load_n[0], hand, rtol=1e-6)
    assert result.load.load_n[0, 120] == pytest.approx(v.corner_load_n, rel=1e-9)


def test_unseated_and_bottomed_ends_of_the_preset_spring(rover: Corner) -> None:
    """The 180 N/mm spring unseats at -14.96 mm (the tyre then carries the unsprung weight)
    and would push the wheel past its bottoming deflection in jounce (clipped there)."""
    result = w_load_of_points(rover, rover.points[None], TRAVEL)
    load = result.load
    v = rover.vehicle
    unseated = TRAVEL < -14.97
    assert np.array_equal(load.unseated[0][TRAVEL < -15.5], np.ones((TRAVEL < -15.5).sum(),
                                                                     dtype=bool))
    assert_allclose(load.load_n[0][unseated], v.unsprung_mass_kg * v.gravity_m_s2)
    assert load.bottoming_load_n == pytest.approx(rover.tyre.radial_stiffness_n_per_m
                                                  * 2 * 810.0 / 16500.0, rel=1e-9)
    assert load.load_n[0].max() == pytest.approx(load.bottoming_load_n)
    assert load.bottomed[0, -1] and not load.bottomed[0, 120]
    assert len(result.notes) >= 2


def test_the_assumed_free_length_is_the_rates_one_and_needs_a_spring_that_carries(
        rover: Corner) -> None:
    from hardpoint.analyses.rates import spring_model
    from hardpoint.analyses.tyre_load import tyre_load

    curves = sweep_batch(rover, np.stack([rover.points, rover.points]), TRAVEL,
                         derivatives=True)
    free = dataclasses.replace(rover, vehicle=dataclasses.replace(
        rover.vehicle, spring_free_length_mm=None))
    load = tyre_load(free, curves)
    assert_allclose(load.free_length_mm, spring_model(free).free_length_mm, rtol=1e-9)
    # a second design whose motion ratio at the design position is not positive: its spring
    # cannot carry the corner, so it has no tyre load (not a load clipped at bottoming)
    mr = np.array(curves.motion_ratio, copy=True)
    mr[1] = -mr[1]
    load = tyre_load(free, dataclasses.replace(curves, motion_ratio=mr))
    assert np.isfinite(load.load_n[0]).all() and np.isnan(load.load_n[1]).all()
    assert np.isnan(load.free_length_mm[1]) and not load.bottomed[1].any()


@pytest.mark.filterwarnings("ignore::hardpoint.tyre.model.LargeDeflectionWarning")
def test_w_load_is_the_stroke_mean_at_those_loads(rover: Corner) -> None:
    corner = _sized(rover)
    curves = sweep_batch(corner, None, TRAVEL)
    result = loaded_wear(corner, curves)
    tyre = TyreModel.from_corner(corner)
    hand = rates(corner, TRAVEL).wheel_force_n + 45.0 * 1.62
    wear = wear_of_curves(TRAVEL, curves.camber_deg[0], curves.toe_deg[0], tyre, load_n=hand)
    assert float(result.w_load_nmm[0]) == pytest.approx(
        float(wear.summary.comprehensive_nmm), rel=1e-6)
    # at the static load everywhere it is W
    static = wear_of_curves(TRAVEL, curves.camber_deg[0], curves.toe_deg[0], tyre)
    w = float(static.summary.comprehensive_nmm)
    assert w == pytest.approx(2690.76, abs=0.01)
    assert float(result.w_load_nmm[0]) != pytest.approx(w, rel=0.05)


def test_batch_designs_each_get_their_own_spring(rover: Corner, rover_opt: Corner) -> None:
    both = np.stack([rover.points, rover_opt.points])
    batch = w_load_of_points(rover, both, TRAVEL)
    one = w_load_of_points(rover, rover_opt.points[None], TRAVEL)
    assert float(batch.w_load_nmm[1]) == pytest.approx(float(one.w_load_nmm[0]), rel=1e-12)
    assert batch.load.free_length_mm[0] != batch.load.free_length_mm[1]


def test_w_load_model_and_options(rover: Corner, rover_opt: Corner) -> None:
    both = np.stack([rover.points, rover_opt.points])
    out = LoadWearModel(ExactModel(rover, TRAVEL), rover, TRAVEL)(both)
    assert_allclose(out.responses["W_load"], w_load_of_points(rover, both, TRAVEL).w_load_nmm)
    assert "W" in used_responses(["Cx - Cs", "W_load"], PAPER_CONSTRAINTS)
    opts = OptimizeOptions(objectives=("Cx - Cs", "W_load"))
    assert opts.load_responses == ("W_load",)
    with pytest.raises(InputError, match="exact mode"):
        OptimizeOptions(objectives=("Cx - Cs", "W_load"), mode="surrogate")
