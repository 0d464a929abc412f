"""NSGA-II wrapper and hardpoint optimisation: known fronts, oracles, resume, infeasibility."""

from __future__ import annotations

import os
import signal
from dataclasses import dataclass, replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from numpy.testing import assert_allclose, assert_array_equal
from scipy.optimize import brentq

from conftest import old_checkpoint_state
from hardpoint.corner import Corner
from hardpoint.doe.design_variables import DesignSpace, KinematicEvaluator
from hardpoint.doe.surrogate import fit_surfaces
from hardpoint.errors import InputError
from hardpoint.io.corner_file import dumps, load, load_preset
from hardpoint.kinematics.sweep import sweep
from hardpoint.names import PAPER_RESPONSES, RESPONSES, variable_index
from hardpoint.optim.constraints import (
    DEFAULT_CONSTRAINTS,
    PAPER_CONSTRAINTS,
    Constraint,
    ConstraintSet,
)
from hardpoint.optim.nsga2 import NSGA2Settings, minimize_nsga2
from hardpoint.optim.optimize import (
    PENALTY,
    ExactModel,
    ModelOutput,
    SurrogateModel,
    compromise_index,
    objectives,
    optimize,
    penalised,
    resolve_variables,
    violation,
)

TRAVEL = np.linspace(-120.0, 120.0, 25)


@pytest.fixture(scope="module")
def rover() -> Corner:
    return load_preset("lunar-rover")


# -- the generic wrapper -------------------------------------------------------------------

def zdt1(X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """ZDT1 (Zitzler, Deb, Thiele 2000); Pareto front f2 = 1 - sqrt(f1), f1 in [0, 1]."""
    f1 = X[:, 0]
    g = 1.0 + 9.0 * X[:, 1:].mean(axis=1)
    return np.column_stack([f1, g * (1.0 - np.sqrt(f1 / g))]), np.zeros((len(X), 0))


def igd(front: np.ndarray, F: np.ndarray) -> float:
    """Inverted generational distance: mean distance of the true front to the found set."""
    d = np.sqrt(((front[:, None, :] - F[None, :, :]) ** 2).sum(axis=-1))
    return float(d.min(axis=1).mean())


def test_zdt1_front_is_found() -> None:
    from pymoo.problems import get_problem  # the reference front, from pymoo itself

    front = get_problem("zdt1").pareto_front()
    assert_allclose(front[:, 1], 1.0 - np.sqrt(front[:, 0]))
    n_var = 10
    run = minimize_nsga2(zdt1, np.zeros(n_var), np.ones(n_var), n_obj=2, n_constr=0,
                         settings=NSGA2Settings(population=100, generations=100, seed=1))
    assert run.generations == 100 and run.n_eval == 100 * 100
    assert igd(front, run.F) < 0.01
    # every reported design is on (or just above) the front, none below it
    gap = run.F[:, 1] - (1.0 - np.sqrt(run.F[:, 0]))
    assert gap.min() > -1e-12 and np.median(gap) < 0.02
    assert run.feasible.all()


def constrained(X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A small constrained problem (two objectives, one constraint x0 + x1 >= 0.2)."""
    F = np.column_stack([X[:, 0], (1.0 + X[:, 1:].sum(axis=1)) * (1.0 - np.sqrt(X[:, 0]))])
    return F, np.column_stack([0.2 - X[:, 0] - X[:, 1]])


def test_same_seed_same_result_other_seed_other_result() -> None:
    def run(seed: int):
        return minimize_nsga2(constrained, np.zeros(3), np.ones(3), n_obj=2, n_constr=1,
                              settings=NSGA2Settings(population=16, generations=12, seed=seed))

    a, b, c = run(5), run(5), run(6)
    assert_array_equal(a.pop_X, b.pop_X)
    assert_array_equal(a.F, b.F)
    assert same_history(a.history, b.history)
    assert not np.array_equal(a.pop_X, c.pop_X)


def same_history(a, b) -> bool:
    """Histories equal, NaN matching NaN (best_f is NaN while nothing is feasible)."""
    return len(a) == len(b) and all(
        (x.generation, x.n_eval, x.n_feasible, x.min_cv)
        == (y.generation, y.n_eval, y.n_feasible, y.min_cv)
        and np.array_equal(x.best_f, y.best_f, equal_nan=True) for x, y in zip(a, b, strict=True))


def _interrupt_at(n_gen: int):
    def callback(record) -> None:
        if record.generation == n_gen:
            os.kill(os.getpid(), signal.SIGINT)  # what Ctrl-C sends
    return callback


def test_ctrl_c_stops_cleanly_and_resume_is_bit_identical(tmp_path) -> None:
    kw = dict(n_obj=2, n_constr=1)
    settings = NSGA2Settings(population=20, generations=25, seed=3)
    full = minimize_nsga2(constrained, np.zeros(4), np.ones(4), settings=settings, **kw)
    part = minimize_nsga2(constrained, np.zeros(4), np.ones(4), **kw, settings=replace(
        settings, checkpoint_folder=tmp_path, checkpoint_every=4,
        on_generation=_interrupt_at(11)))
    assert part.interrupted and part.generations == 11
    assert len(part.X) > 0 and np.isfinite(part.F).all()  # the best designs so far
    assert (tmp_path / "checkpoint.npz").is_file()
    assert not list(tmp_path.glob(".checkpoint*"))  # no temporary files left behind
    resumed = minimize_nsga2(constrained, np.zeros(4), np.ones(4), **kw, settings=replace(
        settings, checkpoint_folder=tmp_path, resume=True))
    assert resumed.resumed_from == 11 and resumed.generations == 25 and not resumed.interrupted
    for name in ("X", "F", "G", "CV", "pop_X", "pop_F", "pop_G", "pop_CV"):
        assert_array_equal(getattr(resumed, name), getattr(full, name), err_msg=name)
    assert same_history(resumed.history, full.history)
    assert resumed.n_eval == full.n_eval


def test_resume_refuses_other_inputs(tmp_path) -> None:
    kw = dict(n_obj=2, n_constr=1)
    written = NSGA2Settings(population=8, generations=3, seed=1, checkpoint_folder=tmp_path)
    minimize_nsga2(constrained, np.zeros(3), np.ones(3), settings=written, **kw)
    again = replace(written, resume=True)
    with pytest.raises(InputError, match=r"seed = 1: the checkpoint was written with a "
                                         r"different seed \(now 2\)"):
        minimize_nsga2(constrained, np.zeros(3), np.ones(3), settings=replace(again, seed=2),
                       **kw)
    with pytest.raises(InputError, match=r"population = 8: the checkpoint was written with a "
                                         r"different population \(now 10\)"):
        minimize_nsga2(constrained, np.zeros(3), np.ones(3),
                       settings=replace(again, population=10), **kw)
    with pytest.raises(InputError, match="xu"):
        minimize_nsga2(constrained, np.zeros(3), np.full(3, 2.0), settings=again, **kw)
    with pytest.raises(InputError, match="no checkpoint"):
        minimize_nsga2(constrained, np.zeros(3), np.ones(3), **kw,
                       settings=replace(again, checkpoint_folder=tmp_path / "empty"))
    (tmp_path / "bad").mkdir()
    (tmp_path / "bad" / "checkpoint.npz").write_bytes(b"not a pickle")
    with pytest.raises(InputError, match="cannot be read"):
        minimize_nsga2(constrained, np.zeros(3), np.ones(3), **kw,
                       settings=replace(again, checkpoint_folder=tmp_path / "bad"))
    # the settings that do not change the result may differ: more generations, another
    # cadence, no Ctrl-C handling
    more = minimize_nsga2(constrained, np.zeros(3), np.ones(3), **kw, settings=replace(
        again, generations=5, checkpoint_every=2, handle_interrupt=False))
    assert more.resumed_from == 3 and more.generations == 5
    with pytest.raises(InputError, match=r"^optimisation: generations = 4: the checkpoint "
                                         r"already holds 5"):
        minimize_nsga2(constrained, np.zeros(3), np.ones(3), settings=replace(
            again, generations=4), **kw)


def test_a_version_1_checkpoint_still_resumes_to_the_same_result(tmp_path, monkeypatch) -> None:
    """Version 1 checkpoints fingerprinted the population as "pop_size" and pickled the
    generation records from hardpoint.optim.optimize, where the driver lived then, with
    their generation as "n_gen"."""
    import pickle

    import hardpoint.optim.nsga2 as nsga2
    import hardpoint.optim.optimize as optimize_module

    kw = dict(n_obj=2, n_constr=1)
    settings = NSGA2Settings(population=8, generations=5, seed=2, handle_interrupt=False)
    full = minimize_nsga2(constrained, np.zeros(3), np.ones(3), settings=settings, **kw)
    state = old_checkpoint_state(constrained, np.zeros(3), np.ones(3), **kw,
                                 settings=replace(settings, generations=3))
    fingerprint = dict(state["fingerprint"])
    fingerprint["pop_size"] = fingerprint.pop("population")
    with monkeypatch.context() as m:  # pickle the records under their old module
        m.setattr(optimize_module, "GenerationRecord", nsga2.GenerationRecord, raising=False)
        m.setattr(nsga2.GenerationRecord, "__module__", "hardpoint.optim.optimize")
        m.setattr(nsga2.GenerationRecord, "__getstate__", lambda self: {  # its old field name
            "n_gen" if k == "generation" else k: v for k, v in vars(self).items()})
        old = pickle.dumps({**state, "format": ("hardpoint-nsga2-checkpoint", 1),
                            "fingerprint": fingerprint})
    assert b"hardpoint.optim.optimize" in old and b"pop_size" in old and b"n_gen" in old
    (tmp_path / "checkpoint.pkl").write_bytes(old)
    monkeypatch.delattr(optimize_module, "GenerationRecord", raising=False)
    resumed = minimize_nsga2(constrained, np.zeros(3), np.ones(3), **kw, settings=replace(
        settings, checkpoint_folder=tmp_path, resume=True, trust_checkpoint=True))
    assert resumed.resumed_from == 3 and resumed.generations == 5
    assert_array_equal(resumed.pop_X, full.pop_X)
    assert same_history(resumed.history, full.history)
    (tmp_path / "checkpoint.npz").unlink()  # the converted checkpoint, read before the pickle
    with pytest.raises(InputError, match=r"population = 8: the checkpoint was written with a "
                                         r"different population \(now 12\)"):
        minimize_nsga2(constrained, np.zeros(3), np.ones(3), **kw, settings=replace(
            settings, population=12, checkpoint_folder=tmp_path, resume=True,
            trust_checkpoint=True))


def test_bad_settings_are_input_errors() -> None:
    with pytest.raises(InputError, match="lower bound"):
        minimize_nsga2(zdt1, np.ones(2), np.zeros(2), n_obj=2, n_constr=0)
    for key, bad in (("population", 2), ("generations", 0), ("checkpoint_every", 0),
                     ("seed", -1), ("population", 10.0), ("generations", True)):
        with pytest.raises(InputError, match=f"{key} = {bad!r}: must be an integer"):
            NSGA2Settings(**{key: bad})
    with pytest.raises(InputError, match="resume = True: needs a checkpoint folder"):
        NSGA2Settings(resume=True)


# -- pieces of the hardpoint problem -------------------------------------------------------

def test_compromise_index_by_hand() -> None:
    F = np.array([[1.0, 10.0], [2.0, 6.0], [3.0, 5.0], [5.0, 4.0]])
    # normalised: f1 -> (0, .25, .5, 1), f2 -> (1, 1/3, 1/6, 0)
    # 1*f1 + 1.5*f2 = 1.5, 0.75, 0.75, 1.0 -> first of the tie, index 1
    assert compromise_index(F, (1.0, 1.5)) == 1
    assert compromise_index(F, (1.0, 0.0)) == 0
    assert compromise_index(F, (0.0, 1.0)) == 3
    assert compromise_index(F[:1]) == 0
    assert compromise_index(np.array([[2.0, 1.0], [2.0, 3.0]])) == 0  # equal f1: span 1
    for bad in ((1.0,), (-1.0, 1.0), (0.0, 0.0), (float("nan"), 1.0)):
        with pytest.raises(InputError, match="weights"):
            compromise_index(F, bad)


def test_compromise_index_with_objective_scales_by_hand() -> None:
    # the lunar rover's case: camber change 1 deg from its floor costs as much as the whole
    # 0.985 deg available, toe change 1 deg as 1/10.32 of the 10.32 deg available
    F = np.array([[3.66, 1.02], [3.00, 1.46], [3.30, 1.20]])
    scale = (0.985, 10.32)
    # 3.66/0.985 + 1.5 * 1.02/10.32 = 3.864; 3.046 + 0.212 = 3.258; 3.350 + 0.174 = 3.524
    assert compromise_index(F, (1.0, 1.5), scale) == 1
    # min-max over the set instead: (1, 0) -> 1.0; (0, 1) -> 1.5; (0.45, 0.41) -> 1.07
    assert compromise_index(F, (1.0, 1.5)) == 0
    # scaling the objectives and their scales together changes nothing
    assert compromise_index(F * [2.0, 0.5], (1.0, 1.5), (1.97, 5.16)) == 1
    for bad in ((0.0, 1.0), (1.0,), (1.0, float("inf"))):
        with pytest.raises(InputError, match="scale"):
            compromise_index(F, (1.0, 1.5), bad)


@settings(max_examples=60, deadline=None)
@given(F=hnp.arrays(np.float64, st.tuples(st.integers(1, 12), st.just(2)),
                    # quarter-degree steps, and below power-of-two scales and whole shifts:
                    # every rescaled value is exact, so the invariance is tested without
                    # rounding (underflow or absorption would merge distinct designs)
                    elements=st.integers(-200, 200).map(lambda k: k / 4.0)),
       w1=st.floats(0.1, 5.0), w2=st.floats(0.1, 5.0),
       scale=st.tuples(*[st.sampled_from([0.25, 0.5, 1.0, 2.0, 8.0, 16.0])] * 2),
       shift=st.tuples(st.integers(-100, 100), st.integers(-100, 100)))
def test_compromise_is_nondominated_and_scale_free(F, w1, w2, scale, shift) -> None:
    i = compromise_index(F, (w1, w2))
    dominated = np.all(F <= F[i], axis=1) & np.any(F < F[i], axis=1)
    assert not dominated.any()
    # min-max normalisation: changing the units or the origin of an objective changes nothing
    G = F * np.array(scale) + np.array(shift)
    j = compromise_index(G, (w1, w2))
    lo, hi = F.min(axis=0), F.max(axis=0)
    span = np.where(hi > lo, hi - lo, 1.0)
    score = ((F - lo) / span) @ np.array([w1, w2])
    assert score[j] == pytest.approx(score[i], abs=1e-9)


def test_penalised_failed_designs_are_finite_and_worst() -> None:
    r = {name: np.array([0.0, np.nan]) for name in RESPONSES}
    r.update(Cs=np.array([-3.5, np.nan]), Cx=np.array([0.5, np.nan]),
             Ts=np.array([-0.5, np.nan]), Tx=np.array([1.5, np.nan]),
             Sm=np.array([5.0, np.nan]), Ctm=np.array([6.0, np.nan]))
    out = ModelOutput(r, np.array([True, False]), (None, "fails at +87.0 mm"))
    F, G = penalised(out, DEFAULT_CONSTRAINTS)
    assert np.isfinite(F).all() and np.isfinite(G).all()
    assert_allclose(F[0], [4.0, 2.0])
    assert np.all(G[0] <= 0.0)
    assert np.all(F[1] == PENALTY) and G[1, -1] == PENALTY
    assert violation(G)[0] == 0.0 and violation(G)[1] >= PENALTY
    assert_allclose(objectives(r)[0], [4.0, 2.0])


def test_resolve_variables() -> None:
    assert len(resolve_variables("all")) == 24
    assert len(resolve_variables("published")) == 13
    assert resolve_variables("tierod_inner.z, lca_outer.z") == ("lca_outer.z", "tierod_inner.z")
    for bad in ("", "wheel_center.z", "lca_outer.z,lca_outer.z", "lca_outer.w"):
        with pytest.raises(InputError):
            resolve_variables(bad)


@dataclass(frozen=True)
class LinearModel:
    """A cheap stand-in for the kinematics: responses linear in the coordinates.

    Designs whose ``fail_variable`` is above ``fail_above_mm`` "cannot assemble".
    """

    corner: Corner
    slopes: dict[str, dict[str, float]]
    fail_variable: str | None = None
    fail_above_mm: float = np.inf

    def __call__(self, points: np.ndarray) -> ModelOutput:
        base = {"Cs": -3.5, "Cx": 0.5, "Ts": -0.5, "Tx": 1.5, "Sm": 10.0, "Ctm": 6.0, "Km": 0.0}
        r = {}
        for name in PAPER_RESPONSES:
            value = np.full(points.shape[0], base[name])
            for var, slope in self.slopes.get(name, {}).items():
                row, col = variable_index(var)
                value = value + slope * (points[:, row, col] - self.corner.coordinate(var))
            r[name] = value
        ok = np.ones(points.shape[0], dtype=bool)
        if self.fail_variable is not None:
            row, col = variable_index(self.fail_variable)
            ok = points[:, row, col] <= self.fail_above_mm
        for name in PAPER_RESPONSES:
            r[name] = np.where(ok, r[name], np.nan)
        return ModelOutput(r, ok, tuple(None if k else "cannot assemble" for k in ok))


def test_no_feasible_design_reports_the_least_violating(rover) -> None:
    var = "lca_outer.z"
    model = LinearModel(rover, {"Cs": {var: 0.01}})  # Cs at most -3.3 within +/-20 mm
    impossible = ConstraintSet((Constraint("Cs", "Cs", lower=10.0, upper=11.0),))
    res = optimize(rover, [var], constraints=impossible, exact_model=model,
                   nsga2=NSGA2Settings(population=12, generations=15, seed=2,
                                       handle_interrupt=False))
    assert not res.any_feasible and not res.feasible.any()
    assert "no feasible" in res.message and "least-violating" in res.message
    assert "Cs>=10" in res.message
    assert len(res.X) == 1 and res.chosen == 0
    # the least violating design pushes Cs as high as the box allows: the upper bound
    upper = rover.coordinate(var) + 20.0
    assert res.X[0, 0] == pytest.approx(upper, abs=0.05)
    assert res.CV[0] == pytest.approx(res.history[-1].min_cv)
    assert res.CV[0] == pytest.approx((10.0 - (-3.5 + 0.01 * 20.0)) / 1.0, abs=1e-3)
    rows = res.constraint_report()
    assert rows[0].satisfied is False and rows[0].value == pytest.approx(-3.3, abs=1e-3)


def test_failed_designs_never_crash_and_are_avoided(rover) -> None:
    var = "tierod_inner.z"
    z0 = rover.coordinate(var)
    # lower toe change with higher z, but designs above z0 + 5 mm cannot assemble
    model = LinearModel(rover, {"Tx": {var: -0.05}}, fail_variable=var, fail_above_mm=z0 + 5.0)
    res = optimize(rover, [var], exact_model=model, weights=(0.0, 1.0),
                   constraints=PAPER_CONSTRAINTS,
                   nsga2=NSGA2Settings(population=12, generations=15, seed=1,
                                       handle_interrupt=False))
    assert res.any_feasible
    assert np.all(res.X[:, 0] <= z0 + 5.0)
    assert res.X[res.chosen, 0] == pytest.approx(z0 + 5.0, abs=0.05)
    assert all(f is None for f in res.failure)


# -- the convergence figure ----------------------------------------------------------------

def _history_lines(fig):
    """(top, bottom, twin or None) axes of a history figure."""
    top, bottom, *rest = fig.axes
    return top, bottom, (rest[0] if rest else None)


def test_the_convergence_figure_draws_every_run_and_no_made_up_violation(rover) -> None:
    from hardpoint.plotting.optimize import history_figure

    var = "tierod_inner.z"
    model = LinearModel(rover, {"Tx": {var: -0.05}})
    res = optimize(rover, [var], exact_model=model, weights=(0.0, 1.0),
                   constraints=PAPER_CONSTRAINTS, restarts=2,
                   nsga2=NSGA2Settings(population=12, generations=6, seed=1,
                                       handle_interrupt=False))
    assert len(res.restarts) == 2
    fig = history_figure(res)
    top, bottom, twin = _history_lines(fig)
    feasible = [ln for ln in top.get_lines() if ln.get_label().startswith("feasible designs")]
    assert [ln.get_label() for ln in feasible] == [
        f"feasible designs, run {k + 1} (seed {r.seed})" for k, r in enumerate(res.restarts)]
    for line, run in zip(feasible, res.restarts, strict=True):
        assert_array_equal(line.get_ydata(), [r.n_feasible for r in run.history])
    assert len(bottom.get_lines()) == 2 * len(res.objectives)
    cvs = [r.min_cv for run in res.restarts for r in run.history]
    if twin is None:  # a feasible design in every generation: said, not drawn
        assert all(cv == 0.0 for cv in cvs)
        assert any("smallest violation 0" in t.get_text() for t in top.texts)
    else:  # drawn only where it is positive, as it is
        for line, run in zip(twin.get_lines(), res.restarts, strict=True):
            y = np.asarray(line.get_ydata(), dtype=float)
            cv = np.array([r.min_cv for r in run.history])
            assert_array_equal(np.isnan(y), cv == 0.0)
            assert_array_equal(y[cv > 0.0], cv[cv > 0.0])


def test_the_convergence_figure_of_an_infeasible_run_draws_its_violation(rover) -> None:
    from hardpoint.plotting.optimize import history_figure

    var = "lca_outer.z"
    model = LinearModel(rover, {"Cs": {var: 0.01}})
    impossible = ConstraintSet((Constraint("Cs", "Cs", lower=10.0, upper=11.0),))
    res = optimize(rover, [var], constraints=impossible, exact_model=model, restarts=1,
                   nsga2=NSGA2Settings(population=12, generations=5, seed=2,
                                       handle_interrupt=False))
    top, bottom, twin = _history_lines(history_figure(res))
    assert twin is not None and twin.get_yscale() == "log"
    (line,) = twin.get_lines()
    assert_array_equal(line.get_ydata(), [r.min_cv for r in res.history])
    assert [ln.get_label() for ln in top.get_lines()] == ["feasible designs"]  # one run
    assert any("no feasible design" in t.get_text() for t in bottom.texts)


# -- the exact kinematics ------------------------------------------------------------------

def test_best_bump_steer_with_only_tierod_inner_z_free(rover) -> None:
    """Raising the rack end by 30 mm builds a corner whose zero toe change lies inside the
    +/-20 mm box; minimising Tx - Ts subject to Tx - Ts >= 0 must find that root."""
    var = "tierod_inner.z"
    corner = rover.moved({var: rover.coordinate(var) + 30.0}, name="raised-rack")
    z0 = corner.coordinate(var)

    def toe_change(z: float) -> float:  # the oracle: single-corner sweeps, read the ends
        sw = sweep(corner.moved({var: z}), TRAVEL)
        return float(sw.toe_deg[np.argmin(TRAVEL)] - sw.toe_deg[np.argmax(TRAVEL)])

    assert toe_change(z0 - 20.0) > 0.0 > toe_change(z0 + 20.0)  # bracketed inside the box
    z_best = brentq(toe_change, z0 - 20.0, z0 + 20.0, xtol=1e-10)

    only = ConstraintSet((Constraint("Tx-Ts", "Tx - Ts", lower=0.0),))
    res = optimize(corner, [var], constraints=only, weights=(0.0, 1.0), travel_mm=TRAVEL,
                   nsga2=NSGA2Settings(population=20, generations=40, seed=1,
                                       handle_interrupt=False))
    assert res.any_feasible
    # "met" allows the feasibility tolerance (1e-6 deg below the bound): the root moves by
    # that much toe change, about 3e-6 mm of rack height here
    tol = res.tolerance.deg
    z_tol = brentq(lambda z: toe_change(z) + tol, z0 - 20.0, z0 + 20.0, xtol=1e-10)
    assert z_best < z_tol < z_best + 1e-4
    # NSGA-II approaches the constrained end of the front from the feasible side; 0.05 mm
    # of rack height is 0.016 deg of toe change here
    assert z_best - 0.05 <= res.X[res.chosen, 0] <= z_tol
    assert -tol <= res.F[res.chosen, 1] <= 0.02
    # the Pareto set spans the camber/toe trade-off: from the lower bound up to the root
    assert res.X[:, 0].min() == pytest.approx(z0 - 20.0, abs=0.5)
    assert res.X[:, 0].max() <= z_tol + 1e-9


SPEC_BOUNDS = {"Cs": (-4.0, -3.0), "Cx": (0.0, 1.0), "Ts": (-1.0, 0.0), "Tx": (1.0, 2.0),
               "Sm": (0.0, 15.0), "Ctm": (5.0, 7.0), "Km": (-1.0, 1.0)}


def test_chosen_design_of_a_short_run_meets_every_constraint(rover, tmp_path) -> None:
    res = optimize(rover, "all", travel_mm=TRAVEL,
                   nsga2=NSGA2Settings(population=40, generations=40, seed=1,
                                       handle_interrupt=False))
    assert res.any_feasible, res.message
    chosen = res.chosen_corner
    # the chosen design as a corner file, read back and re-simulated on its own
    path = tmp_path / "chosen.toml"
    path.write_text(dumps(chosen))
    again = load(path)
    assert_array_equal(again.points, chosen.points)
    sw, base = sweep(again, TRAVEL), sweep(rover, TRAVEL)
    jounce, rebound, design = np.argmax(TRAVEL), np.argmin(TRAVEL), np.flatnonzero(TRAVEL == 0)[0]
    values = {
        "Cs": sw.camber_deg[jounce], "Cx": sw.camber_deg[rebound],
        "Ts": sw.toe_deg[jounce], "Tx": sw.toe_deg[rebound],
        "Sm": abs(sw.half_track_change_mm[jounce]), "Ctm": sw.caster_deg[design],
        "Km": sw.kpi_deg[design] - base.kpi_deg[design],
    }
    for name, (lo, hi) in SPEC_BOUNDS.items():
        assert lo <= values[name] <= hi, (name, values[name])
    assert values["Cx"] - values["Cs"] > 0.0 and values["Tx"] - values["Ts"] > 0.0
    for name, value in values.items():
        assert res.chosen_responses[name] == pytest.approx(value, abs=1e-9)
    # better than the baseline in both objectives, and the objectives are the responses
    assert np.all(res.F[res.chosen] < res.baseline_F)
    assert_allclose(res.F[res.chosen], [values["Cx"] - values["Cs"], values["Tx"] - values["Ts"]])
    assert all(row.satisfied for row in res.constraint_report())
    assert np.all(res.X >= res.space.lower_mm - 1e-9) and np.all(res.X <= res.space.upper_mm + 1e-9)


def test_resumed_hardpoint_run_equals_uninterrupted(rover, tmp_path) -> None:
    kw = dict(travel_mm=TRAVEL, restarts=1)
    settings = NSGA2Settings(population=10, generations=6, seed=4)
    variables = ["lca_outer.z", "tierod_inner.z", "tierod_outer.z"]
    full = optimize(rover, variables, nsga2=settings, **kw)
    part = optimize(rover, variables, **kw, nsga2=replace(
        settings, checkpoint_folder=tmp_path, checkpoint_every=2,
        on_generation=_interrupt_at(3)))
    assert part.interrupted and part.generations == 3 and "stopped after 3 of 6" in part.message
    resume = replace(settings, checkpoint_folder=tmp_path, resume=True)
    resumed = optimize(rover, variables, nsga2=resume, **kw)
    assert_array_equal(resumed.X, full.X)
    assert_array_equal(resumed.F, full.F)
    assert_array_equal(resumed.G, full.G)
    assert resumed.chosen == full.chosen and same_history(resumed.history, full.history)
    with pytest.raises(InputError, match="variables"):
        optimize(rover, variables[:2], nsga2=resume, **kw)
    with pytest.raises(InputError, match="different seed"):
        optimize(rover, variables, nsga2=replace(resume, seed=5), **kw)


def test_run_interrupted_in_a_later_restart_resumes_to_the_same_result(rover,
                                                                      tmp_path) -> None:
    kw = dict(travel_mm=TRAVEL, restarts=2)
    settings = NSGA2Settings(population=10, generations=4, seed=2)
    variables = ["lca_outer.z", "tierod_inner.z"]
    full = optimize(rover, variables, nsga2=settings, **kw)
    assert [r.seed for r in full.restarts] == [2, 3] and full.generations == 8
    # generation 6 of 8 is the second generation of the second restart
    part = optimize(rover, variables, **kw, nsga2=replace(
        settings, checkpoint_folder=tmp_path, checkpoint_every=1,
        on_generation=_interrupt_at(6)))
    assert part.interrupted and part.generations == 6
    assert (tmp_path / "checkpoint.npz").is_file() and (tmp_path / "checkpoint-1.npz").is_file()
    resumed = optimize(rover, variables, **kw,
                       nsga2=replace(settings, checkpoint_folder=tmp_path, resume=True))
    assert not resumed.interrupted and resumed.generations == 8
    assert_array_equal(resumed.X, full.X)
    assert_array_equal(resumed.F, full.F)
    assert resumed.chosen == full.chosen


def test_surrogate_mode_reports_only_exact_values(rover) -> None:
    variables = ("tierod_inner.z", "tierod_outer.z")
    space = DesignSpace.from_corner(rover, variables)
    fit = fit_surfaces(space.variables, space.lower_mm, space.upper_mm,
                       KinematicEvaluator(space, TRAVEL), centre=space.baseline_mm,
                       responses=PAPER_RESPONSES, seed=1)
    surrogate = SurrogateModel(fit.surfaces.names, fit.surfaces.predict)
    # the paper's constraints: its seven responses are smooth enough for quadratic surfaces
    # (the stroke-wide guards are maxima over the stroke, kinked, and fit poorly)
    res = optimize(rover, space, mode="surrogate", surrogate=surrogate, travel_mm=TRAVEL,
                   constraints=PAPER_CONSTRAINTS,
                   nsga2=NSGA2Settings(population=12, generations=10, seed=1,
                                       handle_interrupt=False))
    assert res.mode == "surrogate"
    exact = ExactModel(rover, TRAVEL)(space.to_points(res.X))
    predicted = fit.surfaces.predict(res.X)
    for name in PAPER_RESPONSES:
        assert_array_equal(res.responses[name], exact.responses[name])
        err = predicted[name] - exact.responses[name]
        stats = res.surrogate_error[name]
        assert stats.n == len(res.X)
        assert stats.max_abs == pytest.approx(np.abs(err).max(), abs=1e-12)
        assert stats.mean == pytest.approx(err.mean(), abs=1e-12)
    assert_array_equal(res.F, objectives(exact.responses))
    short = NSGA2Settings(population=8, generations=1)
    with pytest.raises(InputError, match="surrogate"):
        optimize(rover, space, mode="surrogate", travel_mm=TRAVEL, nsga2=short)
    with pytest.raises(InputError, match="caster_range_deg"):  # the default guards
        optimize(rover, space, mode="surrogate", travel_mm=TRAVEL, nsga2=short,
                 surrogate=surrogate)
    with pytest.raises(InputError, match="not variables of the surrogate"):
        optimize(rover, ["lca_outer.z"], mode="surrogate", surrogate=surrogate, nsga2=short)


def test_designs_that_cannot_assemble_do_not_stop_the_run(rover) -> None:
    exact = ExactModel(rover, TRAVEL)
    seen: list[ModelOutput] = []

    def counting(points: np.ndarray) -> ModelOutput:
        out = exact(points)
        seen.append(out)
        return out

    res = optimize(rover, "all", half_range_mm=40.0, exact_model=counting, travel_mm=TRAVEL,
                   nsga2=NSGA2Settings(population=30, generations=3, seed=1,
                                       handle_interrupt=False))
    failed = [f for out in seen for ok, f in zip(out.ok, out.failure, strict=True) if not ok]
    assert failed, "the wide box should contain designs that cannot assemble"
    assert all(isinstance(f, str) and f for f in failed)
    assert np.isfinite(res.F).all() and np.isfinite(res.G).all()
    assert all(f is None for f in res.failure)  # the reported designs all assemble
