"""Guards at full lock (scrub_lock_max_mm ...) as optimisation constraints."""

from __future__ import annotations

import pytest

from hardpoint.analyses.maps import SteerGuards, steered_responses
from hardpoint.errors import InputError
from hardpoint.io.corner_file import load_preset
from hardpoint.optim.constraints import PAPER_CONSTRAINTS, Constraint, ConstraintSet
from hardpoint.pipeline import OptimizeOptions
from hardpoint.pipeline.optimize import run_optimize


def test_a_full_lock_guard_is_evaluated_and_reported(tmp_path) -> None:
    rover = load_preset("lunar-rover")
    guards = SteerGuards(rack_mm=40.0)
    lock = Constraint("scrub_lock_max_mm", "scrub_lock_max_mm", upper=30.0)
    constraints = ConstraintSet((*PAPER_CONSTRAINTS, lock))
    assert constraints.steered == ("scrub_lock_max_mm",)
    options = OptimizeOptions(variables="tierod_inner.z,tierod_outer.z", constraints=constraints,
                              steered=guards, population=8, generations=2, restarts=1,
                              feasibility_starts=1)
    run = run_optimize(rover, options, tmp_path)
    row = next(r for r in run.result.constraint_report() if r.name == "scrub_lock_max_mm")
    # the value reported for the chosen design is the steered analysis of that design
    expected, why = steered_responses(run.chosen, None, guards)
    assert why == [None]
    assert row.value == pytest.approx(float(expected["scrub_lock_max_mm"][0]), abs=1e-9)
    assert row.unit == "mm"
    assert any(c.name == "scrub_lock_max_mm" for c in run.summary.constraints_chosen)
    # the build-ready stage judges built corners at the design's steering only: skipped
    assert run.build_ready is None and not (tmp_path / "build_ready.json").exists()


def test_a_full_lock_guard_without_the_steered_table_is_refused() -> None:
    lock = Constraint("scrub_lock_max_mm", "scrub_lock_max_mm", upper=30.0)
    with pytest.raises(InputError, match="steered"):
        OptimizeOptions(constraints=ConstraintSet((*PAPER_CONSTRAINTS, lock)))
