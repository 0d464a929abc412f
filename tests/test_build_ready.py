"""The build-ready stage: constraint shifts, the shift search on a problem with a known
reliability optimum, yields against brute-force Monte Carlo through the independent sweep
path, the drawing grid, the knuckle rotation of an unaligned corner, and bad input."""

from __future__ import annotations

import json
import math
import tomllib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation
from scipy.special import ndtri

from hardpoint.cli import main
from hardpoint.corner import Tolerances
from hardpoint.doe.tolerance import meets_constraints, run_tolerance, yield_of
from hardpoint.errors import InputError
from hardpoint.io.corner_file import load, load_preset, parse
from hardpoint.io.study_file import load as load_study
from hardpoint.kinematics.alignment import (
    KNUCKLE_POINTS,
    as_built_alignment_deg,
    knuckle_rotation,
)
from hardpoint.names import POINT_INDEX
from hardpoint.optim.build_ready import (
    BuildReadySettings,
    BuiltCorners,
    aim_yield,
    build_ready,
    round_to_grid,
    search_shift,
    shifted,
)
from hardpoint.optim.build_ready_report import BuildReadySummary
from hardpoint.optim.constraints import Constraint, ConstraintSet, configured
from hardpoint.optim.nsga2 import NSGA2Settings
from hardpoint.optim.optimize import ExactModel, optimize


@pytest.fixture(scope="module")
def rover():
    return load_preset("lunar-rover")


# ----------------------------------------------------------------- a known reliability optimum
def test_shift_search_finds_the_closed_form_reliability_optimum() -> None:
    """Minimise x1 + x2 subject to y1 = x1 + e1 >= 1 and y2 = x2 + e2 >= 1 with independent
    Gaussian build scatter e_i ~ N(0, s_i). The design that meets both with probability Y
    puts each at 1 + k s_i with Phi(k)^2 = Y (by symmetry of the cost in k), so the shift
    the search must find is k* = Phi^-1(sqrt(Y))."""
    sigma = {"y1": 0.2, "y2": 0.05}
    cs = ConstraintSet((Constraint("y1", "Cs", lower=1.0), Constraint("y2", "Cx", lower=1.0)))
    rng = np.random.default_rng(7)
    e = rng.standard_normal((200_000, 2)) * np.array([sigma["y1"], sigma["y2"]])
    target = 0.99

    def attempt(k: float):
        tight, capped = shifted(cs, sigma, k)
        assert capped == ()
        x = np.array([tight["y1"].lower, tight["y2"].lower])  # the shifted optimum
        built = {"Cs": x[0] + e[:, 0], "Cx": x[1] + e[:, 1]}
        passed, each = meets_constraints(built, np.ones(e.shape[0], dtype=bool), cs)
        return x, yield_of(passed, each).value

    k0 = float(ndtri(1.0 - (1.0 - target) / 2))  # the Bonferroni start
    found, tried = search_shift(attempt, k0, float(ndtri(target)), target)
    k_best = min(found)
    k_star = float(ndtri(math.sqrt(target)))
    assert found and tried
    assert k_star <= k_best + 1e-9  # no shift below the optimum meets the target ...
    assert k_best - k_star < 0.07   # ... and the bracket ends next to it
    x_best, y_best = found[k_best]
    np.testing.assert_allclose(x_best, [1 + k_best * 0.2, 1 + k_best * 0.05])
    assert y_best >= target


def test_shift_search_halves_a_first_guess_that_cannot_be_met() -> None:
    calls = []

    def attempt(k: float):
        calls.append(k)
        return None if k > 2.0 else ("design", 0.5 + 0.2 * k)

    found, _ = search_shift(attempt, 3.0, 1.0, 0.85)
    assert calls[:2] == [3.0, 2.0]  # halved towards k_low, then scanned and bisected
    assert min(found) == pytest.approx(1.75, abs=0.07)


def test_shifted_tightens_each_bound_and_caps_a_narrow_window() -> None:
    cs = ConstraintSet((Constraint("a", "Tx", lower=1.0, upper=2.0),
                        Constraint("b", "Sm", upper=15.0)))
    tight, capped = shifted(cs, {"a": 0.1, "b": 0.5}, 2.0)
    assert (tight["a"].lower, tight["a"].upper) == (1.2, 1.8)
    assert tight["b"].upper == 14.0 and tight["b"].lower is None
    assert tight["a"].effective_scale == 1.0  # the normalisation of the original window
    narrow, capped = shifted(cs, {"a": 0.4, "b": 0.5}, 2.0)
    assert capped == ("a",) and narrow["a"].lower < narrow["a"].upper


def test_aim_yield_adds_the_sampling_margin_of_the_check() -> None:
    assert aim_yield(0.99, 2048, 4096) > 0.99
    assert aim_yield(0.99, 10**9, 10**9) == pytest.approx(0.99, abs=1e-5)
    assert aim_yield(1.0, 16, 16) == 1.0


# ------------------------------------------------------- yields against brute-force Monte Carlo
@pytest.mark.parametrize("alignment", ["aligned", "built"])
def test_yield_of_built_corners_matches_the_sweep_path_sample_by_sample(rover,
                                                                        alignment) -> None:
    """The stage's fused-kernel yield equals `hardpoint tolerance`'s (the Sweep path) on
    the same offsets, sample by sample, on a constraint set that about half the built
    corners meet, aligned or not."""
    cs = ConstraintSet((Constraint("Cs", "Cs", lower=-4.0, upper=-3.7817),
                        Constraint("Tx", "Tx", upper=9.80)))
    tol = Tolerances.uniform(0.5)
    mc = run_tolerance(rover, tol, n_samples=512, seed=3, constraints=cs, alignment=alignment)
    offsets = np.zeros((512, 11, 3))
    for k, name in enumerate(tol.coordinates):
        point, axis = name.split(".")
        offsets[:, POINT_INDEX[point], "xyz".index(axis)] = mc.offsets[:, k]
    built = BuiltCorners(rover, offsets, alignment=alignment)
    r, ok = built.responses(rover.points)
    passed, _ = meets_constraints(r, ok, cs)
    assert 0.2 < passed.mean() < 0.8
    assert np.array_equal(passed, mc.passed)
    y = built.judge(rover.points, cs)
    assert (y.value, y.low, y.high) == (mc.yield_.value, mc.yield_.low, mc.yield_.high)


# ------------------------------------------------------------------------------ the drawing grid
@settings(max_examples=200, deadline=None)
@given(x=st.floats(-5000.0, 5000.0, allow_nan=False),
       res=st.sampled_from([0.001, 0.01, 0.05, 0.1, 0.5, 1.0]))
def test_round_to_grid_lands_on_the_nearest_multiple(x: float, res: float) -> None:
    r = float(round_to_grid([x], res)[0])
    n = round(r / res)
    assert abs(r - n * res) <= 1e-9 * max(1.0, abs(r))
    assert abs(r - x) <= res / 2 + 1e-9 * max(1.0, abs(x))
    assert len(repr(r).split(".")[-1]) <= 6  # written short, not 1717.4499999999998


# ------------------------------------------------------------------------ alignment model
@settings(max_examples=30, deadline=None)
@given(rotvec=st.lists(st.floats(-0.02, 0.02), min_size=3, max_size=3),
       shift=st.lists(st.floats(-2.0, 2.0), min_size=3, max_size=3))
def test_knuckle_rotation_recovers_a_rigid_motion(rotvec, shift) -> None:
    rover = load_preset("lunar-rover")
    R = Rotation.from_rotvec(rotvec).as_matrix()
    rows = [POINT_INDEX[p] for p in KNUCKLE_POINTS]
    nominal = np.array(rover.points)
    built = nominal.copy()
    c = nominal[rows].mean(axis=0)
    built[rows] = (nominal[rows] - c) @ R.T + c + np.asarray(shift)
    np.testing.assert_allclose(knuckle_rotation(nominal, built[None])[0], R, atol=1e-12)


def test_an_unmoved_knuckle_keeps_the_static_alignment(rover) -> None:
    cam, toe = as_built_alignment_deg(rover, np.array(rover.points),
                                      np.array(rover.points)[None])
    assert cam[0] == pytest.approx(rover.wheel.static_camber_deg, abs=1e-12)
    assert toe[0] == pytest.approx(rover.wheel.static_toe_deg, abs=1e-12)


def test_as_built_corners_scatter_in_static_toe_and_aligned_ones_do_not(rover) -> None:
    tol = Tolerances.uniform(0.5)
    aligned = BuiltCorners.sample(rover, tol, 64, 1)
    built = BuiltCorners.sample(rover, tol, 64, 1, alignment="built")
    cs = ConstraintSet((Constraint("Tx", "Tx", upper=100.0),))
    sa, sb = aligned.scatter(rover.points, cs), built.scatter(rover.points, cs)
    assert sb["Tx"] > 1.5 * sa["Tx"]  # the static toe error adds to the toe at rebound


# ------------------------------------------------------------------------- the whole stage
@pytest.fixture(scope="module")
def small_stage(rover):
    result = optimize(rover, "all", nsga2=NSGA2Settings(population=16, generations=4, seed=1),
                      restarts=1, feasibility_starts=2)
    assert result.any_feasible
    s = BuildReadySettings(samples=256, check_samples=512, min_yield=0.9)
    return result, build_ready(result, s)


def test_the_delivered_design_is_the_rounded_one_and_judged_as_such(rover, small_stage) -> None:
    result, br = small_stage
    pts = np.asarray(br.best.points)
    assert np.array_equal(pts, round_to_grid(pts, 0.001))
    exact = ExactModel(rover)(pts[None]).responses
    assert {k: float(v[0]) for k, v in exact.items()} == br.delivered_responses
    rr = {k: np.atleast_1d(v) for k, v in br.delivered_responses.items()}
    assert br.margins("delivered") == {c.name: float(c.margin(rr)[0])
                                       for c in result.constraints}
    check = BuiltCorners.sample(rover, Tolerances.uniform(0.5), 512, 2)
    assert check.judge(pts, result.constraints) == br.delivered_check
    if br.met:
        assert br.delivered_check.value > br.nominal_check.value


def test_the_summary_document_reads_back(small_stage, tmp_path) -> None:
    _, br = small_stage
    doc = BuildReadySummary.of(br)
    path = doc.save(tmp_path / "build_ready.json")
    back = BuildReadySummary.load(path)
    assert back.to_dict() == json.loads(path.read_text())
    assert back.designs["delivered"].yield_value == br.delivered_check.value
    assert back.margin_cost() == pytest.approx(
        {k: a - b for k, a, b in zip(br.objective_expressions, br.objectives("delivered"),
                                     br.objectives("nominal"), strict=True)})


def test_the_allocation_shares_are_first_order_variance_shares(small_stage) -> None:
    """Each share is b_i^2 var(x_i) / var(y): the five largest add up to at most the fit's
    R^2 (to the small correlations of a finite sample), and Ctm, which the two ball
    joints' x and z alone set, is explained by them."""
    _, br = small_stage
    a = br.allocation
    assert a is not None
    for name, shares in a.shares.items():
        assert all(v >= 0.0 for v in shares.values())
        assert sum(shares.values()) <= a.r2[name] + 0.01, name
    ctm = a.shares["Ctm"]
    assert set(list(ctm)[:2]) == {"lca_outer.x", "uca_outer.x"}
    assert sum(ctm.values()) == pytest.approx(a.r2["Ctm"], abs=0.01)


# ----------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("value", [0.0, -0.5, 1.5, math.nan, True])
def test_a_yield_target_outside_0_1_is_refused(value) -> None:
    with pytest.raises(InputError, match="min_yield"):
        BuildReadySettings(min_yield=value)


def test_a_study_file_yield_target_outside_0_1_names_the_key(tmp_path) -> None:
    f = tmp_path / "s.toml"
    f.write_text('[corner]\npreset = "lunar-rover"\n[optimization]\nmin_yield = 1.2\n')
    with pytest.raises(InputError, match=r"optimization\.min_yield"):
        load_study(f)


def test_the_cli_refuses_a_yield_target_in_one_line(capsys, tmp_path) -> None:
    code = main(["optimize", "--preset", "lunar-rover", "--min-yield", "0",
                 "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert code == 2 and "min_yield" in err and "Traceback" not in err


# ------------------------------------------------------------------ designs record a baseline
def test_a_design_file_records_its_baseline_and_tolerance_measures_against_it(
        rover, tmp_path, capsys) -> None:
    from hardpoint.io.corner_file import dump

    design = rover.moved({"lca_outer.y": -752.0, "uca_outer.y": -673.0}, name="d")
    f = dump(design.with_baseline(rover), tmp_path / "d.toml")
    back = load(f)
    assert np.array_equal(back.baseline_points, rover.points)
    assert back.reference().name == "lunar-rover"
    cs = configured(ConstraintSet((Constraint("Km", "Km", lower=-1.0, upper=1.0),)))
    km_ref = run_tolerance(back, Tolerances.uniform(0.1), n_samples=64, constraints=cs)
    km_self = run_tolerance(back, Tolerances.uniform(0.1), n_samples=64, constraints=cs,
                            reference=back.with_points(back.points))
    assert km_ref.nominal["Km"] != pytest.approx(0.0, abs=1e-3)
    assert km_self.nominal["Km"] == pytest.approx(0.0, abs=1e-12)
    plain = dump(design, tmp_path / "plain.toml")
    assert main(["tolerance", str(plain), "--samples", "16", "--no-progress",
                 "--out", str(tmp_path / "t")]) == 0
    assert "records no [baseline]" in capsys.readouterr().out
    assert "[baseline]" not in plain.read_text()
    assert tomllib.loads(f.read_text())["baseline"]["name"] == "lunar-rover"
    assert parse(tomllib.loads(f.read_text()), "x.toml").baseline_name == "lunar-rover"


def test_an_unreachable_target_says_so_and_names_the_tolerances_to_tighten(small_stage) -> None:
    """At +/-2 mm everywhere no design of the lunar rover reaches 99 %: the stage delivers
    the highest-yield design it found, marked as such, and halves the tolerances that
    drive the failing constraints, each halving re-measured."""
    result, _ = small_stage
    s = BuildReadySettings(samples=256, check_samples=512)
    br = build_ready(result, s, tolerances=Tolerances.uniform(2.0))
    assert not br.met and br.delivered is None
    assert br.best.name.endswith("-best-yield")
    assert any("tolerances to tighten" in note for note in br.notes)
    assert br.allocation is not None and br.allocation.tightenings
    yields = [br.delivered_check.value] + [t.yield_.value for t in br.allocation.tightenings]
    assert yields[-1] > yields[0]
    first = br.allocation.tightenings[0]
    assert (first.from_mm, first.to_mm) == (2.0, 1.0)


def test_build_ready_false_delivers_the_on_paper_optimum_and_says_so(rover, tmp_path,
                                                                        capsys) -> None:
    out = tmp_path / "o"
    assert main(["optimize", "--preset", "lunar-rover", "--variables", "all", "--pop", "16",
                 "--gen", "3", "--restarts", "1", "--feasibility-starts", "2",
                 "--no-build-ready", "--no-progress", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "build-ready stage off" in printed
    assert not (out / "build_ready.json").exists() and not (out / "nominal.toml").exists()
    import pandas as pd

    row = pd.read_csv(out / "pareto.csv").query("chosen").iloc[0]
    chosen = load(out / "chosen.toml")
    for name in ("lca_outer.z", "uca_outer.y", "tierod_outer.x"):
        assert chosen.coordinate(name) == row[name]  # the search's own, not rounded
    assert chosen.baseline_points is not None  # it still records its baseline
