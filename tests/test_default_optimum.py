"""The default optimisation of the lunar-rover corner ends with a verified, sane optimum.

End to end (slow): the default screen, feasibility stage, NSGA-II and decision on the
preset, every number re-checked against independent single-corner sweeps of the written
``chosen.toml``.
"""

from __future__ import annotations

import numpy as np
import pytest

from hardpoint.io.corner_file import load, load_preset
from hardpoint.kinematics.sweep import sweep
from hardpoint.optim.constraints import PAPER_CONSTRAINTS
from hardpoint.pipeline import OptimizeOptions
from hardpoint.pipeline.optimize import run_optimize
from hardpoint.tyre.model import TyreModel
from hardpoint.tyre.wear import wear_of_sweep

pytestmark = pytest.mark.slow

TRAVEL = np.linspace(-120.0, 120.0, 241)


def _independent(corner, baseline):
    """Responses and guards of a corner from plain sweeps (not the fused kernel)."""
    sw, base = sweep(corner, TRAVEL), sweep(baseline, TRAVEL)
    jounce, rebound, design = 240, 0, 120
    wear = wear_of_sweep(sw, TyreModel.from_corner(baseline)).summary
    return {
        "Cs": sw.camber_deg[jounce], "Cx": sw.camber_deg[rebound],
        "Ts": sw.toe_deg[jounce], "Tx": sw.toe_deg[rebound],
        "Sm": abs(sw.half_track_change_mm[jounce]), "Ctm": sw.caster_deg[design],
        "Km": sw.kpi_deg[design] - base.kpi_deg[design],
        "caster_range_deg": np.ptp(sw.caster_deg), "kpi_range_deg": np.ptp(sw.kpi_deg),
        "trail_min_mm": np.min(sw.trail_mm),
        "scrub_change_max_mm": np.max(np.abs(sw.scrub_radius_mm - base.scrub_radius_mm)),
        "recession_range_mm": np.ptp(sw.wheel_center_x_shift_mm),
        "W": wear.comprehensive_nmm,
    }


@pytest.fixture(scope="module")
def rover():
    return load_preset("lunar-rover")


@pytest.fixture(scope="module")
def default_run(rover, tmp_path_factory):
    return run_optimize(rover, OptimizeOptions(seed=1), tmp_path_factory.mktemp("opt"))


def test_default_optimum_meets_every_paper_constraint_and_guard(rover, default_run) -> None:
    result = default_run.result
    assert result.any_feasible, result.message
    assert result.feasibility is not None and result.feasibility.feasible
    rows = result.constraint_report()
    assert {r.name for r in rows} >= {"Cs", "Tx", "caster_range_deg", "trail_min_mm",
                                          "scrub_change_max_mm", "kpi_range_deg"}
    assert all(r.satisfied for r in rows), [r for r in rows if not r.satisfied]
    # re-simulated from the written corner file with the plain sweep path
    chosen = load(default_run.files[0].parent / "chosen.toml")
    values = _independent(chosen, rover)
    tol = {"deg": 1e-6, "mm": 1e-4}
    for c in result.constraints:
        y = sum(k * values[name] for name, k in c.terms.items())
        t = tol[c.unit]
        assert c.lower is None or y >= c.lower - t, (c.name, y)
        assert c.upper is None or y <= c.upper + t, (c.name, y)


def test_default_optimum_cuts_toe_camber_and_wear_change(rover, default_run) -> None:
    result = default_run.result
    base = _independent(rover, rover)
    chosen = _independent(load(default_run.files[0].parent / "chosen.toml"), rover)
    f1_before, f2_before = base["Cx"] - base["Cs"], base["Tx"] - base["Ts"]
    assert f1_before == pytest.approx(3.985, abs=5e-4)
    assert f2_before == pytest.approx(11.324, abs=5e-4)
    f1, f2 = chosen["Cx"] - chosen["Cs"], chosen["Tx"] - chosen["Ts"]
    # the delivered design is build-ready: its margin costs camber change, so the targets
    # are those of the build-ready design (toe -85 %, camber -15 %, wear -95 %,
    # recession <= 10 mm); the on-paper optimum beside it is nominal.toml
    assert f2 <= 0.15 * f2_before, f2       # toe change at least 85 % smaller
    assert f1 <= 0.85 * f1_before, f1       # camber change at least 15 % smaller
    assert chosen["W"] <= 0.05 * base["W"]  # wear work at least 95 % smaller
    assert chosen["recession_range_mm"] <= 10.0
    objectives = default_run.summary.objectives
    np.testing.assert_allclose([objectives["f1"].after, objectives["f2"].after], [f1, f2],
                               atol=1e-9)
    nominal = _independent(load(default_run.files[0].parent / "nominal.toml"), rover)
    np.testing.assert_allclose(result.F[result.chosen],
                               [nominal["Cx"] - nominal["Cs"], nominal["Tx"] - nominal["Ts"]],
                               atol=1e-9)


def test_default_optimum_is_build_ready_on_fresh_samples(rover, default_run) -> None:
    """At least 99 % of corners built to +/-0.5 mm and aligned meet every constraint (the
    lower 95 % bound at least 98 %), in the stage's own check and in `hardpoint
    tolerance`'s independent sweep path on other samples; the on-paper optimum does not."""
    from hardpoint.corner import Tolerances
    from hardpoint.doe.tolerance import run_tolerance

    br = default_run.build_ready
    assert br is not None and br.met
    d = br.designs["delivered"]
    assert d.n >= 4000 and d.yield_value >= 0.99 and d.yield_low >= 0.98
    folder = default_run.files[0].parent
    for name, lowest, highest in (("chosen", 0.98, 1.0), ("nominal", 0.0, 0.5)):
        design = load(folder / f"{name}.toml")
        assert design.baseline_points is not None
        mc = run_tolerance(design, Tolerances.uniform(0.5), n_samples=4096, seed=11,
                           constraints=default_run.result.constraints)
        assert lowest <= mc.yield_.value <= highest, (name, mc.yield_)
        stage = br.designs["delivered" if name == "chosen" else "nominal"]
        # the two estimates agree within their intervals
        assert mc.yield_.low <= stage.yield_high and stage.yield_low <= mc.yield_.high
    pts = np.asarray(load(folder / "chosen.toml").points)
    np.testing.assert_array_equal(pts, np.round(pts, 3))


def test_paper_profile_reaches_the_constraint_floor(rover, tmp_path) -> None:
    run = run_optimize(rover, OptimizeOptions(seed=1, constraints=PAPER_CONSTRAINTS),
                       tmp_path)
    result = run.result
    assert result.any_feasible
    floors = result.floors
    assert floors == {"Cx - Cs": 3.0, "Tx - Ts": 1.0}
    f1, f2 = result.F[result.chosen]
    assert f1 <= 1.02 * floors["Cx - Cs"] and f2 <= 1.02 * floors["Tx - Ts"], (f1, f2)
    assert run.summary.search is not None
    assert run.summary.search.floors == floors
