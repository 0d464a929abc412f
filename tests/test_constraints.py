"""Constraints as data: the SPEC defaults, the normalised g <= 0 form, configuration."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from hardpoint.errors import InputError
from hardpoint.io.documents import Fields
from hardpoint.names import RESPONSES
from hardpoint.optim.constraints import (
    DEFAULT_CONSTRAINTS,
    DEFAULT_PROFILE,
    GUARD_CONSTRAINTS,
    PAPER_CONSTRAINTS,
    PROFILES,
    Constraint,
    ConstraintCheck,
    ConstraintSet,
    Slack,
    configured,
    interval_text,
    parse_bounds,
    parse_expression,
    profile,
)

# SPEC, "Optimisation": Cx - Cs > 0; Tx - Ts > 0; -4 < Cs < -3; 0 < Cx < 1; -1 < Ts < 0;
# 1 < Tx < 2; 0 < Sm < 15 mm; 5 < Ctm < 7; -1 < Km < 1 deg.
SPEC_TABLE = {
    "Cx-Cs": ({"Cx": 1.0, "Cs": -1.0}, 0.0, None),
    "Tx-Ts": ({"Tx": 1.0, "Ts": -1.0}, 0.0, None),
    "Cs": ({"Cs": 1.0}, -4.0, -3.0),
    "Cx": ({"Cx": 1.0}, 0.0, 1.0),
    "Ts": ({"Ts": 1.0}, -1.0, 0.0),
    "Tx": ({"Tx": 1.0}, 1.0, 2.0),
    "Sm": ({"Sm": 1.0}, 0.0, 15.0),
    "Ctm": ({"Ctm": 1.0}, 5.0, 7.0),
    "Km": ({"Km": 1.0}, -1.0, 1.0),
}


def _responses(**values: float) -> dict[str, np.ndarray]:
    base = {name: 0.0 for name in RESPONSES}
    base.update(values)
    return {k: np.atleast_1d(np.asarray(v, dtype=float)) for k, v in base.items()}


# SPEC, "Engineering guards": over the stroke caster range <= 2 deg, KPI range <= 6 deg,
# trail >= -3 mm, scrub radius within 8 mm of the baseline's, wheel-centre fore-aft movement
# (recession) <= 10 mm.
GUARD_TABLE = {
    "caster_range_deg": (None, 2.0, "deg"),
    "kpi_range_deg": (None, 6.0, "deg"),
    "trail_min_mm": (-3.0, None, "mm"),
    "scrub_change_max_mm": (None, 8.0, "mm"),
    "recession_range_mm": (None, 10.0, "mm"),
}


def test_paper_profile_is_the_spec_constraints() -> None:
    assert PAPER_CONSTRAINTS.names == tuple(SPEC_TABLE)
    assert profile("paper") == PAPER_CONSTRAINTS
    for c in PAPER_CONSTRAINTS:
        terms, lo, hi = SPEC_TABLE[c.name]
        assert c.terms == terms
        assert (c.lower, c.upper) == (lo, hi)
    assert PAPER_CONSTRAINTS["Sm"].unit == "mm"
    assert PAPER_CONSTRAINTS["Cs"].unit == "deg"
    assert PAPER_CONSTRAINTS.n_g == 2 + 2 * 7


def test_default_profile_adds_the_stroke_wide_guards() -> None:
    assert DEFAULT_PROFILE == "paper+guards"
    assert DEFAULT_CONSTRAINTS is PROFILES["paper+guards"]
    assert DEFAULT_CONSTRAINTS.names == (*SPEC_TABLE, *GUARD_TABLE)
    for c in GUARD_CONSTRAINTS:
        lo, hi, unit = GUARD_TABLE[c.name]
        assert c.terms == {c.name: 1.0}
        assert (c.lower, c.upper, c.unit) == (lo, hi, unit)
    assert DEFAULT_CONSTRAINTS.responses == (
        "Cs", "Cx", "Ts", "Tx", "Sm", "Ctm", "Km", *GUARD_TABLE)
    with pytest.raises(InputError, match="unknown constraint profile"):
        profile("guards")


def test_g_is_normalised_distance_outside_the_band() -> None:
    cs = DEFAULT_CONSTRAINTS["Cs"]  # -4 <= Cs <= -3, band width 1 deg
    g = cs.g({"Cs": np.array([-3.5, -3.0, -2.5, -4.25])})
    assert_allclose(g, [[-0.5, -0.5], [-1.0, 0.0], [-1.5, 0.5], [0.25, -1.25]])
    sm = DEFAULT_CONSTRAINTS["Sm"]  # 0 <= Sm <= 15 mm, scale 15 mm
    assert_allclose(sm.g({"Sm": np.array([18.0])}), [[-18.0 / 15.0, 3.0 / 15.0]])
    one_sided = DEFAULT_CONSTRAINTS["Tx-Ts"]  # Tx - Ts >= 0, scale 1 deg
    assert_allclose(one_sided.g({"Tx": np.array([1.0]), "Ts": np.array([1.5])}), [[0.5]])
    explicit = Constraint("Cs", "Cs", lower=-4.0, upper=-3.0, scale=0.5)
    assert_allclose(explicit.g({"Cs": np.array([-2.5])}), [[-3.0, 1.0]])


@given(lo=st.floats(-50, 50), width=st.floats(0.01, 50), y=st.floats(-200, 200))
def test_g_nonpositive_exactly_inside_the_band(lo: float, width: float, y: float) -> None:
    hi = lo + width
    if hi <= lo:  # float rounding for tiny widths at large |lo|
        return
    c = Constraint("Km", "Km", lower=lo, upper=hi)
    g = c.g({"Km": np.array([y])})
    assert bool(np.all(g <= 0.0)) == (lo <= y <= hi)


def test_set_evaluates_all_columns_in_order() -> None:
    r = _responses(Cs=-3.5, Cx=0.5, Ts=-0.5, Tx=1.5, Sm=10.0, Ctm=6.0, Km=0.0,
                   caster_range_deg=1.0, kpi_range_deg=5.0, trail_min_mm=2.0,
                   scrub_change_max_mm=1.0)
    G = DEFAULT_CONSTRAINTS.g(r)
    assert G.shape == (1, DEFAULT_CONSTRAINTS.n_g)
    assert np.all(G <= 0.0)
    assert DEFAULT_CONSTRAINTS.g_names[:4] == ("Cx-Cs>=0", "Tx-Ts>=0", "Cs>=-4", "Cs<=-3")
    values = DEFAULT_CONSTRAINTS.values(r)
    assert_allclose(values["Cx-Cs"], [4.0])
    assert_allclose(values["Tx-Ts"], [2.0])


def test_report_rows_name_the_violation() -> None:
    r = _responses(Cs=-3.5, Cx=0.5, Ts=-0.5, Tx=2.5, Sm=10.0, Ctm=6.0, Km=0.0)
    rows = {row.name: row for row in PAPER_CONSTRAINTS.report(r)}
    assert rows["Tx"].satisfied is False
    assert rows["Tx"].g == pytest.approx(0.5)
    assert rows["Tx"].value == pytest.approx(2.5)
    assert rows["Tx"].margin == pytest.approx(-0.5)
    assert rows["Sm"].margin == pytest.approx(5.0)  # 15 - 10 mm
    assert rows["Cs"].margin == pytest.approx(0.5)  # nearer bound: -3 - (-3.5)
    assert all(row.satisfied for name, row in rows.items() if name != "Tx")


def test_a_check_is_the_row_the_study_stores_and_reads_back() -> None:
    # one shape from the evaluation to summary.json and back: the JSON round trip is exact,
    # and a design without a value (it cannot assemble) is not met and says so
    r = _responses(Cs=-3.5, Cx=0.5, Ts=-0.5, Tx=2.5, Sm=math.nan, Ctm=6.0, Km=0.0)
    checks = PAPER_CONSTRAINTS.report(r)
    assert all(isinstance(c, ConstraintCheck) for c in checks)
    for c in checks:
        again = ConstraintCheck.from_fields(Fields(json.loads(json.dumps(c.to_dict())), "t"))
        assert again == c
    sm = next(c for c in checks if c.name == "Sm")
    assert (sm.value, sm.g, sm.margin, sm.satisfied, sm.assessed) == (None, None, None,
                                                                      False, False)
    assert sm.describe() == "0 <= Sm <= 15 mm" and sm.bounds_text == "[0, 15] mm"
    assert interval_text(None, 2.0, "deg") == "[−∞, 2] deg"
    assert interval_text(1.0, None) == "[1, +∞]"
    tx = next(c for c in checks if c.name == "Tx")
    assert tx.assessed and tx.describe() == PAPER_CONSTRAINTS["Tx"].describe()


def test_tolerance_decides_met_on_the_boundary() -> None:
    # Tx over its bound by 2e-9 deg and Sm by 5e-5 mm: met within 1e-6 deg / 1e-4 mm
    r = _responses(Cs=-3.5, Cx=0.5, Ts=-0.5, Tx=2.0 + 2e-9, Sm=15.0 + 5e-5, Ctm=6.0, Km=0.0)
    rows = {row.name: row for row in PAPER_CONSTRAINTS.report(r)}
    assert rows["Tx"].satisfied and rows["Sm"].satisfied
    assert rows["Tx"].margin < 0.0 and rows["Tx"].tolerance == 1e-6
    assert np.all(PAPER_CONSTRAINTS.g_tolerant(r) <= 0.0)
    assert np.any(PAPER_CONSTRAINTS.g(r) > 0.0)
    # ... but not by 1e-5 deg, nor with a zero tolerance
    r["Tx"] = np.array([2.0 + 1e-5])
    assert not {row.name: row for row in PAPER_CONSTRAINTS.report(r)}["Tx"].satisfied
    strict = Slack(deg=0.0, mm=0.0, nmm=0.0)
    r["Tx"] = np.array([2.0 + 2e-9])
    assert not {row.name: row
                for row in PAPER_CONSTRAINTS.report(r, strict)}["Tx"].satisfied
    with pytest.raises(InputError, match="deg"):
        Slack(deg=-1.0)


@given(lo=st.floats(-50, 50), width=st.floats(0.01, 50), y=st.floats(-200, 200),
       tol=st.floats(0.0, 1.0))
def test_tolerant_g_agrees_with_the_margin(lo: float, width: float, y: float,
                                           tol: float) -> None:
    hi = lo + width
    if hi <= lo:
        return
    c = Constraint("Km", "Km", lower=lo, upper=hi)
    r = {"Km": np.array([y])}
    margin = float(c.margin(r)[0])
    assert margin == pytest.approx(min(y - lo, hi - y))
    met = bool(np.all(c.g_tolerant(r, Slack(deg=tol)) <= 0.0))
    # the two tests of "met" agree up to the rounding of the normalisation
    if abs(margin + tol) > 1e-9 * max(1.0, abs(y), abs(lo), abs(hi)):
        assert met == (margin >= -tol)


def test_floor_of_the_objectives_follows_from_the_bounds() -> None:
    # Cs <= -3 and Cx >= 0 force Cx - Cs >= 3; Tx >= 1 and Ts <= 0 force Tx - Ts >= 1
    assert PAPER_CONSTRAINTS.floor("Cx - Cs") == pytest.approx(3.0)
    assert PAPER_CONSTRAINTS.floor("Tx - Ts") == pytest.approx(1.0)
    assert PAPER_CONSTRAINTS.floor("Cs") == pytest.approx(-4.0)
    assert PAPER_CONSTRAINTS.floor("-Cs") == pytest.approx(3.0)
    assert PAPER_CONSTRAINTS.floor("W") is None
    # a constraint on the expression itself can raise the floor
    tighter = configured(PAPER_CONSTRAINTS, bounds=[("Tx-Ts", 1.5, None)])
    assert tighter.floor("Tx - Ts") == pytest.approx(1.5)
    # without Cs <= -3 only Cx - Cs >= 0 is left; without that too, nothing bounds it
    assert configured(PAPER_CONSTRAINTS, remove=["Cs"]).floor("Cx - Cs") == 0.0
    assert configured(PAPER_CONSTRAINTS, remove=["Cs", "Cx-Cs"]).floor("Cx - Cs") is None


def test_mixed_units_are_refused() -> None:
    with pytest.raises(InputError, match="mixes units"):
        Constraint("odd", "Sm + Cs", upper=1.0)


def test_parse_expression() -> None:
    assert parse_expression("Cx - Cs") == {"Cx": 1.0, "Cs": -1.0}
    assert parse_expression("Tx-Ts") == {"Tx": 1.0, "Ts": -1.0}
    assert parse_expression("-Km") == {"Km": -1.0}
    for bad in ("", "Cx Cs", "Cx * 2", "camber", "__import__('os')"):
        with pytest.raises(InputError):
            parse_expression(bad)


def test_bad_constraints_are_input_errors() -> None:
    with pytest.raises(InputError, match="lower bound must be below"):
        Constraint("Cs", "Cs", lower=-3.0, upper=-4.0)
    with pytest.raises(InputError, match="at least one bound"):
        Constraint("Cs", "Cs")
    with pytest.raises(InputError, match="finite"):
        Constraint("Cs", "Cs", lower=float("nan"))
    with pytest.raises(InputError, match="appears twice"):
        ConstraintSet((Constraint("Cs", "Cs", lower=0.0), Constraint("Cs", "Cx", lower=0.0)))
    for bad in ("-4", True):  # a text or a flag is refused in words, not by a TypeError
        with pytest.raises(InputError, match=r"constraint Cs: lower = .*: must be a finite"):
            Constraint("Cs", "Cs", lower=bad)  # type: ignore[arg-type]


def test_bounds_are_floats_whatever_number_they_were_given_as() -> None:
    # a study file's `lower = 0` and a float give the same constraint and the same
    # summary.json row (0.0, not 0)
    c = Constraint("Cx", "Cx", lower=0, upper=np.int64(1))  # type: ignore[arg-type]
    assert (type(c.lower), type(c.upper)) == (float, float)
    assert c == Constraint("Cx", "Cx", 0.0, 1.0)
    row = ConstraintSet((c,)).report({"Cx": np.array([0.5])})[0].to_dict()
    assert json.dumps([row["lower"], row["upper"]]) == "[0.0, 1.0]"


def test_configure_changes_removes_and_adds() -> None:
    out = configured(bounds=[parse_bounds("Cs=-4.5:-3"), parse_bounds("Sm=:")],
                     remove=["Km"])
    assert (out["Cs"].lower, out["Cs"].upper) == (-4.5, -3.0)
    assert "Sm" not in out.names and "Km" not in out.names
    added = configured(bounds=[("Cx + Cs", None, 1.0)])
    assert added["Cx + Cs"].terms == {"Cx": 1.0, "Cs": 1.0}
    assert added.names[-1] == "Cx + Cs"
    with pytest.raises(InputError, match="unknown constraint"):
        configured(remove=["camber"])
    assert DEFAULT_CONSTRAINTS["Cs"].lower == -4.0  # the defaults are untouched


def test_parse_bounds() -> None:
    assert parse_bounds("Tx=1:2") == ("Tx", 1.0, 2.0)
    assert parse_bounds("Tx-Ts=0:") == ("Tx-Ts", 0.0, None)
    assert parse_bounds("Km=:1") == ("Km", None, 1.0)
    for bad in ("Tx", "Tx=1", "=1:2", "Tx=a:2", "Tx=inf:2"):
        with pytest.raises(InputError):
            parse_bounds(bad)


def test_empty_set_gives_zero_columns() -> None:
    G = ConstraintSet().g({"Cs": np.zeros(3)})
    assert G.shape == (3, 0)
