"""Robust optimisation: the robust objectives and the yield constraint recomputed
independently from the built corners, common random samples, and the model inside
optimize()."""

from __future__ import annotations

import numpy as np
import pytest

from hardpoint.corner import Tolerances
from hardpoint.errors import InputError
from hardpoint.kinematics.responses import evaluate_points
from hardpoint.optim.constraints import Constraint, ConstraintSet
from hardpoint.optim.nsga2 import NSGA2Settings
from hardpoint.optim.optimize import ModelOutput, penalised
from hardpoint.optim.robust import (
    RobustModel,
    RobustSettings,
    compare_as_built,
    robust_optimize,
)

TRAVEL = np.linspace(-120.0, 120.0, 25)


def _designs(rover, n: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return rover.points[None] + rng.uniform(-2.0, 2.0, (n, *rover.points.shape))


def _constraints(rover) -> ConstraintSet:
    """Bounds near the nominal Cs and Tx, so that yields lie between 0 and 1."""
    nominal, _ = evaluate_points(rover, rover.points[None], TRAVEL)
    cs, tx = float(nominal["Cs"][0]), float(nominal["Tx"][0])
    return ConstraintSet((Constraint("Cs", "Cs", lower=cs - 0.05, upper=cs + 0.5),
                          Constraint("Tx", "Tx", lower=tx - 5.0, upper=tx + 0.1)))


def test_robust_values_from_the_built_corners_directly(rover) -> None:
    settings = RobustSettings(samples=40, quantile=0.9, min_yield=0.8, seed=3)
    constraints = _constraints(rover)
    model = RobustModel(rover, constraints, ("Cx - Cs", "Tx - Ts"), settings,
                        travel_mm=TRAVEL)
    designs = _designs(rover, 5)
    a = model.assess(designs)
    offsets = model.offsets()
    for i, design in enumerate(designs):
        r, sweep = evaluate_points(rover, design[None] + offsets, TRAVEL)
        f1, f2 = r["Cx"] - r["Cs"], r["Tx"] - r["Ts"]
        np.testing.assert_allclose(a.objectives[i], [np.quantile(f1, 0.9), np.quantile(f2, 0.9)],
                                   rtol=1e-12)
        ok = sweep.ok.all(axis=1)
        cs, tx = constraints["Cs"], constraints["Tx"]
        meets = (ok & (r["Cs"] >= cs.lower) & (r["Cs"] <= cs.upper)  # type: ignore[operator]
                 & (r["Tx"] >= tx.lower) & (r["Tx"] <= tx.upper))  # type: ignore[operator]
        assert a.yields[i] == pytest.approx(meets.mean())
        # the yield constraint holds exactly when the yield reaches min_yield
        assert (a.g[i, 0] <= 0.0) == (meets.mean() >= 0.8)
    assert np.any((a.yields > 0.0) & (a.yields < 1.0))  # the case is not trivial


@pytest.mark.parametrize("min_yield", [0.05, 0.3, 0.5, 0.75, 0.97, 1.0])
def test_yield_constraint_is_exactly_the_yield_bound(rover, min_yield: float) -> None:
    model = RobustModel(rover, _constraints(rover),
                        settings=RobustSettings(samples=24, min_yield=min_yield),
                        travel_mm=TRAVEL)
    a = model.assess(_designs(rover, 12, seed=1))
    assert np.array_equal(a.g[:, 0] <= 0.0, a.yields >= min_yield)


def test_mean_plus_k_sigma(rover) -> None:
    model = RobustModel(rover, _constraints(rover), ("Tx - Ts",),
                        RobustSettings(samples=16, quantile=None, k_sigma=2.0),
                        travel_mm=TRAVEL)
    design = _designs(rover, 1)
    r, _ = evaluate_points(rover, design + model.offsets(), TRAVEL)
    f = r["Tx"] - r["Ts"]
    assert model.assess(design).objectives[0, 0] == pytest.approx(
        f.mean() + 2.0 * f.std(ddof=1), rel=1e-12)


def test_common_random_samples(rover) -> None:
    """A design is judged on the same built corners alone or inside any population."""
    model = RobustModel(rover, _constraints(rover), settings=RobustSettings(samples=8),
                        travel_mm=TRAVEL)
    assert np.array_equal(model.offsets(), model.offsets())
    designs = _designs(rover, 6)
    together = model(designs)
    alone = model(designs[3:4])
    assert np.array_equal(together.objectives[3], alone.objectives[0])
    assert np.array_equal(together.g[3], alone.g[0])
    other_seed = RobustModel(rover, _constraints(rover),
                             settings=RobustSettings(samples=8, seed=2), travel_mm=TRAVEL)
    assert not np.array_equal(model.offsets(), other_seed.offsets())
    assert np.abs(model.offsets()).max() <= 0.5  # the default uniform +-0.5 mm


def test_penalised_uses_the_models_own_values() -> None:
    responses = {name: np.zeros(2) for name in ("Cs", "Cx", "Ts", "Tx", "Sm", "Ctm", "Km")}
    out = ModelOutput(responses, np.array([True, False]), (None, "x"),
                      objectives=np.array([[1.0, 2.0], [3.0, 4.0]]), g=np.array([[-0.5], [0.1]]))
    F, G = penalised(out, ConstraintSet(()))
    assert F[0].tolist() == [1.0, 2.0] and G[0].tolist() == [-0.5, 0.0]
    assert F[1].tolist() == [1e3, 1e3] and G[1].tolist() == [1e3, 1e3]


def test_robust_optimize_reports_robust_values(rover) -> None:
    settings = RobustSettings(samples=8, min_yield=0.75)
    constraints = _constraints(rover)
    tol = Tolerances.uniform(0.3)
    result, model = robust_optimize(
        rover, "tierod_inner.z,uca_outer.z", settings, constraints=constraints,
        tolerances=tol, travel_mm=TRAVEL, half_range_mm=2.0,
        nsga2=NSGA2Settings(population=8, generations=3, handle_interrupt=False))
    assert result.g_names == ("yield>=0.75", "assembly")
    again = model.assess(result.space.to_points(result.X))
    np.testing.assert_array_equal(result.F, again.objectives)
    np.testing.assert_array_equal(result.G[:, 0], again.g[:, 0])
    # responses are those of the designs as drawn
    r, _ = evaluate_points(rover, result.space.to_points(result.X), TRAVEL)
    np.testing.assert_array_equal(result.responses["Tx"], r["Tx"])
    doc = compare_as_built(model, {"baseline": rover.points,
                                   "robust": result.chosen_corner.points},
                           check_samples=16, check_seed=9)
    assert doc.labels == ("baseline", "robust")
    # over the search's own samples, the chosen design's figures are the search's
    assert doc.designs[1].search_objectives == pytest.approx(result.F[result.chosen].tolist())


@pytest.mark.parametrize(("kwargs", "key"), [
    ({"samples": 1}, "samples"),
    ({"quantile": 1.0}, "quantile"),
    ({"quantile": None, "k_sigma": None}, "quantile/k_sigma"),
    ({"quantile": 0.9, "k_sigma": 1.0}, "quantile/k_sigma"),
    ({"quantile": None, "k_sigma": -1.0}, "k_sigma"),
    ({"min_yield": 0.0}, "min_yield"),
])
def test_bad_settings(kwargs: dict, key: str) -> None:
    with pytest.raises(InputError, match=f"robust: {key}"):
        RobustSettings(**kwargs)


def test_study_file_robust_table() -> None:
    import tomllib

    from hardpoint.io.study_file import DEFAULT_TEXT, parse

    data = tomllib.loads(DEFAULT_TEXT)
    assert parse(data, "s.toml").robust is None
    data["optimization"]["robust"] = {"samples": 64, "quantile": 0.9}
    robust = parse(data, "s.toml").robust
    assert robust is not None
    settings = RobustSettings(**robust.as_kwargs())
    assert (settings.samples, settings.quantile, settings.min_yield) == (64, 0.9, 0.99)
    data["optimization"]["robust"] = {"samples": 16, "k_sigma": 2, "min_yield": 0}
    robust = parse(data, "s.toml").robust
    assert robust is not None and robust.k_sigma == 2.0 and robust.quantile is None
    assert robust.min_yield is None
    for bad, key in (({"quantil": 0.9}, "optimization.robust.quantil"),
                     ({"samples": 1}, "optimization.robust.samples"),
                     ({"quantile": 1.5}, "optimization.robust.quantile"),
                     ({"quantile": 0.9, "k_sigma": 1}, "optimization.robust.k_sigma"),
                     ({"min_yield": "high"}, "optimization.robust.min_yield")):
        data["optimization"]["robust"] = bad
        with pytest.raises(InputError, match=f"^s.toml: {key} = "):
            parse(data, "s.toml")


def test_optimize_cli_robust(tmp_path, capsys) -> None:
    from hardpoint.cli import main
    from hardpoint.optim.robust_report import RobustComparison

    out = tmp_path / "rob"
    assert main(["optimize", "--preset", "lunar-rover", "--variables",
                 "tierod_inner.z,uca_outer.z", "--pop", "8", "--gen", "2", "--travel",
                 "-120:120:25", "--robust", "--robust-samples", "8", "--min-yield", "0.9",
                 "--no-constraint", "Tx", "--no-constraint", "Ts", "--no-constraint", "Sm",
                 "--out", str(out), "--no-progress"]) == 0
    text = capsys.readouterr().out
    doc = RobustComparison.load(out / "robust.json")
    assert doc.labels == ("baseline", "robust optimum")
    assert (doc.samples, doc.check_samples, doc.check_seed) == (8, 1000, 2)
    assert "robust: 8 common tolerance samples, q0.95 of each objective, yield >= 0.9" in text
    assert "robust: no feasibility stage" in text  # SLSQP cannot follow the yield quantile
    pareto = (out / "pareto.csv").read_text().splitlines()[0]
    assert "g[yield>=0.9]" in pareto
    code = main(["optimize", "--preset", "lunar-rover", "--robust", "--robust-quantile", "2",
                 "--out", str(tmp_path / "bad"), "--variables", "uca_outer.z"])
    assert code == 2
    assert "--robust-quantile = 2.0: must be in (0, 1)" in capsys.readouterr().err
