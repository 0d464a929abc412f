"""Sensitivity: two-level main effects, SALib Morris and Sobol, selection, failed designs."""

from __future__ import annotations

import itertools
import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hardpoint.doe.design_variables import DesignSpace
from hardpoint.doe.sensitivity import (
    Selection,
    SensitivityError,
    analyse,
    doe_main_effects,
    salib_indices,
    select,
    two_level_design,
)
from hardpoint.errors import InputError
from hardpoint.io.corner_file import load_preset

CORNER = load_preset("lunar-rover")


def box(k, rng):
    lower = rng.uniform(-50.0, 50.0, k)
    return {"names": [f"x{i}" for i in range(k)],
            "bounds": np.column_stack([lower, lower + rng.uniform(0.5, 40.0, k)]).tolist()}


# -- the two-level design -----------------------------------------------------------------------
@given(st.integers(1, 40))
def test_two_level_design_is_balanced_orthogonal_and_resolution_iv(k):
    D = two_level_design(k)
    n = D.shape[0]
    assert D.shape[1] == k and n == 2 * (1 << k.bit_length())
    assert set(np.unique(D)) == {-1.0, 1.0}
    np.testing.assert_array_equal(D.sum(axis=0), 0.0)  # balanced
    np.testing.assert_array_equal(D.T @ D, n * np.eye(k))  # orthogonal
    # no main effect is aliased with a two-factor interaction (fold-over: resolution IV)
    for i, j in itertools.combinations(range(k), 2):
        np.testing.assert_array_equal(D.T @ (D[:, i] * D[:, j]), 0.0)


def test_design_size_for_the_24_hardpoint_coordinates():
    assert two_level_design(24).shape == (64, 24)


# -- DOE main effects ---------------------------------------------------------------------------
def test_main_effects_of_a_linear_function_are_exact():
    rng = np.random.default_rng(7)
    problem = box(24, rng)
    a = rng.normal(size=24)
    b = np.asarray(problem["bounds"])
    result = doe_main_effects(problem, lambda X: {"y": 3.0 + X @ a})
    expected = a * (b[:, 1] - b[:, 0])  # mean(y | high) - mean(y | low)
    np.testing.assert_allclose(result.indices["y"]["effect"], expected, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(result.indices["y"]["effect_per_mm"], a, rtol=1e-9, atol=1e-12)
    share = np.abs(expected) / np.abs(expected).sum() * 100.0
    np.testing.assert_allclose(result.share_pct["y"], share, rtol=1e-9)
    assert result.share_pct["y"].sum() == pytest.approx(100.0)
    assert result.n_failed == 0 and result.n_evaluated == 64


def test_main_effect_is_the_mean_difference_of_the_runs():
    rng = np.random.default_rng(3)
    problem = box(6, rng)

    def model(X):
        return {"y": np.sin(X[:, 0] / 9.0) * X[:, 1] + np.exp(X[:, 2] / 50.0) + X[:, 3] ** 3}

    result = doe_main_effects(problem, model)
    y = model(result.X)["y"]
    high = result.X > np.asarray(problem["bounds"]).mean(axis=1)
    mean_difference = [y[high[:, i]].mean() - y[~high[:, i]].mean() for i in range(6)]
    np.testing.assert_allclose(result.indices["y"]["effect"], mean_difference, rtol=1e-9,
                               atol=1e-9)


@settings(max_examples=25, deadline=None)
@given(st.integers(2, 7), st.integers(0, 2**32 - 1))
def test_main_effects_of_a_quadratic_match_the_full_factorial(k, seed):
    """Fold-over: interactions and squares do not bias the main effects (oracle: 2^k runs)."""
    rng = np.random.default_rng(seed)
    problem = box(k, rng)
    b = np.asarray(problem["bounds"])
    a, B, c = rng.normal(size=k), np.triu(rng.normal(size=(k, k)), 1), rng.normal(size=k)

    def model(X):
        return {"y": X @ a + np.einsum("ni,ij,nj->n", X, B, X) + (X * X) @ c}

    full = np.array(list(itertools.product(*b)))  # every corner of the box
    y = model(full)["y"]
    oracle = [y[full[:, i] == b[i, 1]].mean() - y[full[:, i] == b[i, 0]].mean()
              for i in range(k)]
    result = doe_main_effects(problem, model)
    scale = np.abs(y).max()
    np.testing.assert_allclose(result.indices["y"]["effect"], oracle, atol=1e-9 * scale)


def test_failed_designs_are_reported_and_left_out_not_zeros():
    rng = np.random.default_rng(11)
    problem = box(10, rng)
    b = np.asarray(problem["bounds"])
    a = rng.normal(size=10)

    def model(X):
        y = 1.0 + X @ a
        fails = (X[:, 0] > b[0].mean()) & (X[:, 1] > b[1].mean()) & (X[:, 2] > b[2].mean())
        return {"y": np.where(fails, np.nan, y), "z": np.where(fails, np.nan, 2.0 * y)}

    result = doe_main_effects(problem, model)
    assert result.n_failed == 4  # x0, x1, x2 all high: 4 of the 32 runs (x2 = x0 x1 aliased)
    assert result.failed_X.shape == (4, 10)
    assert np.isnan(model(result.failed_X)["y"]).all()
    # left out: the linear model is still recovered exactly from the remaining runs
    np.testing.assert_allclose(result.indices["y"]["effect"], a * (b[:, 1] - b[:, 0]),
                               rtol=1e-9, atol=1e-12)
    # counting the failures as zeros would have given other effects
    zeros = doe_main_effects(problem, lambda X: {k: np.nan_to_num(v)
                                                 for k, v in model(X).items()})
    assert not np.allclose(zeros.indices["y"]["effect"], result.indices["y"]["effect"])


def test_too_many_failures_raise():
    problem = box(3, np.random.default_rng(0))
    lo = np.asarray(problem["bounds"])[0, 0]
    with pytest.raises(SensitivityError, match="cannot separate"):
        doe_main_effects(problem, lambda X: {"y": np.where(X[:, 0] == lo, np.nan, X[:, 1])})


# -- SALib through the one wrapper --------------------------------------------------------------
def ishigami(X, a=7.0, b=0.1):
    return {"y": np.sin(X[:, 0]) + a * np.sin(X[:, 1]) ** 2
            + b * X[:, 2] ** 4 * np.sin(X[:, 0])}


ISHIGAMI = {"names": ["x1", "x2", "x3"], "bounds": [[-np.pi, np.pi]] * 3}


def test_sobol_indices_of_ishigami_match_published_values():
    # published: S1 = 0.3139, 0.4424, 0.0; ST = 0.5576, 0.4424, 0.2437 (a = 7, b = 0.1)
    result = salib_indices(ISHIGAMI, ishigami, "sobol", n_samples=2048, seed=1)
    ind = result.indices["y"]
    s1 = np.array([0.3139, 0.4424, 0.0])
    st_ = np.array([0.5576, 0.4424, 0.2437])
    np.testing.assert_allclose(ind["S1"], s1, atol=0.04)
    np.testing.assert_allclose(ind["ST"], st_, atol=0.03)
    # and within twice the bootstrap 95 % half-width of each estimate
    assert np.all(np.abs(ind["S1"] - s1) < 2.0 * ind["S1_conf"])
    assert np.all(np.abs(ind["ST"] - st_) < 2.0 * ind["ST_conf"])
    assert result.X.shape == (2048 * 5, 3)
    np.testing.assert_allclose(result.share_pct["y"], ind["ST"] / ind["ST"].sum() * 100.0)


def test_morris_of_a_linear_function_is_exact():
    rng = np.random.default_rng(5)
    problem = box(6, rng)
    b = np.asarray(problem["bounds"])
    a = rng.normal(size=6)
    result = salib_indices(problem, lambda X: {"y": X @ a}, "morris", n_samples=8, seed=2)
    ind = result.indices["y"]
    # every elementary effect of a linear function is a_i (upper - lower)
    np.testing.assert_allclose(ind["mu"], a * (b[:, 1] - b[:, 0]), rtol=1e-9)
    np.testing.assert_allclose(ind["mu_star"], np.abs(a) * (b[:, 1] - b[:, 0]), rtol=1e-9)
    np.testing.assert_allclose(ind["sigma"], 0.0, atol=1e-9 * np.abs(ind["mu"]).max())


def test_salib_methods_leave_out_whole_groups_around_failures():
    def model(X):
        y = ishigami(X)["y"]
        return {"y": np.where(X[:, 0] > 2.5, np.nan, y)}

    sobol = salib_indices(ISHIGAMI, model, "sobol", n_samples=256, seed=4)
    assert sobol.n_failed > 0
    groups = sobol.used.reshape(-1, 5)
    assert np.all(groups.all(axis=1) | ~groups.any(axis=1))  # whole base samples only
    assert not sobol.used[~sobol.ok].any()
    assert np.all(np.isfinite(sobol.indices["y"]["ST"]))
    morris = salib_indices(ISHIGAMI, model, "morris", n_samples=30, seed=4)
    traj = morris.used.reshape(-1, 4)
    assert np.all(traj.all(axis=1) | ~traj.any(axis=1))
    assert not morris.used[~morris.ok].any() and morris.used.any()
    assert np.all(np.isfinite(morris.indices["y"]["mu_star"]))


def test_constant_response_has_zero_sobol_indices():
    result = salib_indices(ISHIGAMI, lambda X: {"y": np.full(len(X), 2.0)}, "sobol",
                           n_samples=64, seed=1)
    np.testing.assert_array_equal(result.indices["y"]["ST"], 0.0)
    np.testing.assert_array_equal(result.share_pct["y"], 0.0)


@pytest.mark.parametrize(("method", "n", "match"), [
    ("sobol", 100, "power of two"), ("morris", 1, "at least 2"), ("fast", None, "expected"),
])
def test_bad_method_settings_raise_input_error(method, n, match):
    with pytest.raises(InputError, match=match):
        analyse(ISHIGAMI, ishigami, method, n_samples=n)


def test_same_seed_same_sample_other_seed_other_sample():
    one = salib_indices(ISHIGAMI, ishigami, "morris", n_samples=6, seed=9)
    two = salib_indices(ISHIGAMI, ishigami, "morris", n_samples=6, seed=9)
    other = salib_indices(ISHIGAMI, ishigami, "morris", n_samples=6, seed=10)
    np.testing.assert_array_equal(one.X, two.X)
    np.testing.assert_array_equal(one.indices["y"]["mu_star_conf"],
                                  two.indices["y"]["mu_star_conf"])
    assert not np.array_equal(one.X, other.X)


# -- selection ------------------------------------------------------------------------------------
SPACE = DesignSpace.from_corner(CORNER, ["uca_front.z", "uca_outer.z", "lca_outer.z",
                                         "tierod_inner.z", "tierod_outer.x", "lca_rear.y"])
WEIGHTS = {"Cs": [1.0, 5.0, 0.0, 0.0, 0.0, 0.1], "Cx": [0.0, 4.0, 3.0, 0.0, 0.0, 0.0],
           "Ts": [0.0, 0.0, 0.0, 6.0, 0.1, 0.1], "Tx": [0.0, 0.0, 1.0, 5.0, 0.0, 0.0],
           "Sm": [0.0, 0.0, 0.0, 0.0, 0.0, 9.0]}


def synthetic(X):
    U = SPACE.to_coded(X)
    # a little interaction and curvature, which the DOE main effects do not see
    bend = 0.2 * U[:, 0] * U[:, 3] + 0.1 * U[:, 1] ** 2
    return {r: U @ np.asarray(w) + bend for r, w in WEIGHTS.items()}


def test_selection_uses_camber_and_toe_shares_over_the_threshold():
    result = doe_main_effects(SPACE, synthetic)
    sel = select(result, 5.0)
    share = {r: dict(zip(result.names, result.share_pct[r], strict=True)) for r in WEIGHTS}
    expected = tuple(n for n in result.names
                     if any(share[r][n] > 5.0 for r in ("Cs", "Cx", "Ts", "Tx")))
    assert sel.variables == expected
    assert "lca_rear.y" not in sel.variables  # only Sm depends on it strongly
    assert "tierod_outer.x" not in sel.variables  # 0.1 of 6.2 in Ts: under 5 %
    assert set(sel.variables) == {"uca_front.z", "uca_outer.z", "lca_outer.z",
                                  "tierod_inner.z"}
    assert select(result, 5.0, by=("Sm",)).variables == ("lca_rear.y",)


@pytest.mark.parametrize("method", ["doe", "morris", "sobol"])
def test_selection_is_stable_for_a_fixed_seed(method):
    n = {"doe": None, "morris": 10, "sobol": 64}[method]
    first = select(analyse(SPACE, synthetic, method, n_samples=n, seed=3))
    second = select(analyse(SPACE, synthetic, method, n_samples=n, seed=3))
    assert first == second
    expected = {"uca_outer.z", "lca_outer.z", "tierod_inner.z"}
    if method != "sobol":  # Sobol shares are variance shares: a 1 : 5 slope is 1 : 25
        expected.add("uca_front.z")
    assert set(first.variables) == expected


def test_selection_json_round_trip(tmp_path):
    result = doe_main_effects(SPACE, synthetic)
    sel = select(result, 5.0, half_range_mm={"uca_outer.z": 10.0, "lca_outer.z": 20.0},
                 corner=CORNER.name)
    path = sel.save(tmp_path / "selection.json")
    data = json.loads(path.read_text())
    assert data["variables"] == list(sel.variables)
    assert data["dv"] == [3, 9, 18, 21]
    loaded = Selection.load(path)
    assert loaded == sel
    space = loaded.design_space(CORNER)
    assert space.variables == sel.variables
    np.testing.assert_array_equal(space.half_range_mm, [20.0, 10.0, 20.0, 20.0])


@pytest.mark.parametrize(("text", "key"), [
    ("{not json", "JSON"),
    ('{"kind": "other"}', "kind"),
    ('{"kind": "hardpoint.selection", "variables": ["lca_outer.q"]}', "variables"),
    ('{"kind": "hardpoint.selection", "variables": ["lca_outer.z"], '
     '"half_range_mm": {"lca_outer.z": -1}}', "half_range_mm.lca_outer.z"),
    ('{"kind": "hardpoint.selection", "variables": [], "threshold_pct": 150}', "threshold_pct"),
])
def test_bad_selection_file_names_file_and_key(tmp_path, text, key):
    path = tmp_path / "sel.json"
    path.write_text(text)
    with pytest.raises(InputError) as info:
        Selection.load(path)
    assert str(info.value).startswith(f"{path}: {key} = ")


def test_empty_selection_cannot_make_a_space():
    with pytest.raises(InputError, match="lower the threshold"):
        Selection(()).design_space(CORNER)


def test_share_chart_says_what_its_colours_mean():
    from hardpoint.plotting.sensitivity import share_bar_chart

    result = doe_main_effects(SPACE, synthetic)
    sel = select(result, 5.0)
    fig = share_bar_chart(result, "Cs", threshold_pct=5.0, selected=sel.variables)
    ax = fig.axes[0]
    bars = {label.get_text().split(" ")[0]: patch.get_facecolor()
            for label, patch in zip(ax.get_yticklabels(), ax.patches, strict=True)}
    kept = {n for n, c in bars.items() if c == bars[sel.variables[0]]}
    assert kept == set(sel.variables)  # one colour for the kept, another for the rest
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert legend == ["kept by the screen (by any of its responses)", "not kept",
                      "threshold 5 %"]
    plain = share_bar_chart(result, "Cs")  # nothing kept, no threshold: no legend
    assert plain.axes[0].get_legend() is None
    every = share_bar_chart(result, "Cs", selected=result.names)  # no grey bar to explain
    assert [t.get_text() for t in every.axes[0].get_legend().get_texts()] == [
        "kept by the screen (by any of its responses)"]
