"""The batch engines on a real Dask LocalCluster (2 workers, in this process) give the same
numbers, bit for bit, as in-process: sensitivity runs, response-surface samples, robust
populations and the nominal-against-robust comparison."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from hardpoint.doe.design_variables import DesignSpace, KinematicEvaluator
from hardpoint.doe.sensitivity import analyse
from hardpoint.doe.surrogate import fit_surfaces
from hardpoint.executor import DaskExecutor
from hardpoint.optim.constraints import DEFAULT_CONSTRAINTS
from hardpoint.optim.robust import RobustModel, RobustSettings, compare_as_built

TRAVEL = np.linspace(-120.0, 120.0, 25)


@pytest.fixture(scope="module")
def cluster():
    """A LocalCluster of 2 workers in this process (threads)."""
    with DaskExecutor.local(2, processes=False) as executor:
        yield executor


def test_sensitivity_runs_identical_on_a_local_cluster(rover, cluster) -> None:
    # wide bounds, so that some runs cannot assemble and are reported
    space = DesignSpace.from_corner(rover, ("lca_outer.z", "tierod_inner.z", "uca_outer.y"),
                                    half_range_mm=60.0)
    here, there = KinematicEvaluator(space, TRAVEL), KinematicEvaluator(space, TRAVEL,
                                                                        executor=cluster)
    a = analyse(space, here, "sobol", n_samples=64, seed=2)
    b = analyse(space, there, "sobol", n_samples=64, seed=2)
    assert a.n_evaluated == 320  # the probe's 64 here, 256 in chunks on the workers
    assert np.array_equal(a.ok, b.ok)
    for r in a.responses:
        assert np.array_equal(a.share_pct[r], b.share_pct[r], equal_nan=True)
        for key, value in a.indices[r].items():
            assert np.array_equal(value, b.indices[r][key], equal_nan=True)
    assert here.failures and [m for _, m in here.failures] == [m for _, m in there.failures]
    assert all(np.array_equal(x, y) for (x, _), (y, _) in
               zip(here.failures, there.failures, strict=True))


def test_response_surface_samples_identical_on_a_local_cluster(rover, cluster) -> None:
    space = DesignSpace.from_corner(rover, ("lca_outer.z", "tierod_inner.z", "uca_outer.z",
                                            "tierod_outer.z", "lca_front.z", "uca_rear.z"),
                                    half_range_mm=10.0)
    fits = [fit_surfaces(space.variables, space.lower_mm, space.upper_mm,
                         KinematicEvaluator(space, TRAVEL, executor=executor),
                         centre=space.baseline_mm, responses=("Cs", "Tx", "W"), seed=3)
            for executor in (None, cluster)]
    assert fits[0].X_train.shape[0] > 64  # some samples run on the workers
    assert fits[0].surfaces.to_json() == fits[1].surfaces.to_json()
    for r in ("Cs", "Tx", "W"):
        assert np.array_equal(fits[0].Y_test[r], fits[1].Y_test[r], equal_nan=True)


def test_robust_population_and_comparison_identical_on_a_local_cluster(rover, cluster
                                                                       ) -> None:
    settings = RobustSettings(samples=40, quantile=0.9, min_yield=0.5)
    here = RobustModel(rover, DEFAULT_CONSTRAINTS, settings=settings, travel_mm=TRAVEL)
    there = dataclasses.replace(here, executor=cluster)
    designs = rover.points[None] + np.random.default_rng(0).uniform(-2.0, 2.0, (4, 11, 3))
    a, b = here.assess(designs), there.assess(designs)
    for name in ("objectives", "g", "yields", "violation", "passed"):
        assert np.array_equal(getattr(a, name), getattr(b, name), equal_nan=True), name
    named = {"baseline": rover.points, "other": designs[0]}
    doc_here = compare_as_built(here, named, check_samples=50, check_seed=5)
    doc_there = compare_as_built(there, named, check_samples=50, check_seed=5)
    assert doc_there.executor == "LocalCluster of 2 workers"
    assert dataclasses.replace(doc_there, executor=doc_here.executor) == doc_here


def test_drive_fleet_identical_on_a_local_cluster(rover, rover_opt, cluster) -> None:
    from hardpoint.drive.duty import WEAR_METRICS, drive_wear
    from hardpoint.io.study_file import DriveSettings

    settings = DriveSettings(terrain_preset="worst-case", distance_km=0.15, seeds=(3, 1, 4))
    here = drive_wear(rover, [rover, rover_opt], settings, labels=("a", "b"))
    there = drive_wear(rover, [rover, rover_opt], settings, labels=("a", "b"),
                       executor=cluster)
    assert here.drive is not None and there.drive is None  # one batch here; chunks there
    for name in WEAR_METRICS:
        assert np.array_equal(here.per_seed[name], there.per_seed[name], equal_nan=True)
    assert here.warnings == there.warnings and any(here.warnings)
    assert here.assumptions == there.assumptions
    # the warnings are those of the whole drive (the worst seed), not of one chunk
    assert here.warnings == tuple(tuple(here.drive.warnings(i)) for i in range(2))
