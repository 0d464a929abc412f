"""Tests that pin the results: golden sweeps of the presets and every headline number of the
README (the baseline, its wear work, the sensitivity selection, the fit quality)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from hardpoint import pipeline
from hardpoint.defaults import SELECTION_RESPONSES
from hardpoint.io.corner_file import PRESETS, load_preset
from hardpoint.kinematics.responses import baseline_kpi_deg, responses
from hardpoint.kinematics.sweep import sweep
from hardpoint.names import PAPER_RESPONSES, RESPONSES
from hardpoint.optim.constraints import DEFAULT_CONSTRAINTS, PAPER_CONSTRAINTS
from hardpoint.tyre.model import TyreModel
from hardpoint.tyre.wear import wear_of_sweep

GOLDEN = Path(__file__).resolve().parent / "golden"


@pytest.mark.parametrize("name", list(PRESETS))
def test_golden_sweep(name: str) -> None:
    """Every column of the default sweep of each preset, pinned at rtol 1e-9 (regenerate with
    tests/golden/regenerate.py only for an intended, explained change)."""
    expected = pd.read_csv(GOLDEN / f"sweep_{name}.csv")
    got = sweep(load_preset(name)).to_pandas()
    assert list(got.columns) == list(expected.columns)
    assert len(got) == len(expected) == 241
    for column in expected.columns:
        np.testing.assert_allclose(got[column].to_numpy(), expected[column].to_numpy(),
                                   rtol=1e-9, atol=1e-12, err_msg=f"{name}: {column}")


def _responses(name: str) -> dict[str, float]:
    r = responses(sweep(load_preset(name)), baseline_kpi_deg(load_preset("lunar-rover")),
                  baseline_scrub_mm=sweep(load_preset("lunar-rover")).scrub_radius_mm,
                  tyre=TyreModel.from_corner(load_preset("lunar-rover")), names=RESPONSES)
    return {k: float(np.asarray(v).ravel()[0]) for k, v in r.items()}


def test_readme_baseline_alignment() -> None:
    s = sweep(load_preset("lunar-rover"))
    lo, hi = s.range("camber_deg")
    assert (round(lo, 3), round(hi, 3)) == (-3.782, 0.653)
    lo, hi = s.range("toe_deg")
    assert (round(lo, 3), round(hi, 3)) == (-1.774, 9.741)
    r = _responses("lunar-rover")
    assert round(r["Cx"] - r["Cs"], 3) == 3.985  # f1 before
    assert round(r["Tx"] - r["Ts"], 2) == 11.32  # f2 before
    # the baseline violates Tx <= 2, Ts <= 0 and Sm <= 15, and only those; it meets every
    # stroke-wide guard (caster range 0.68, KPI range 5.06 deg, trail >= -2.46 mm)
    for constraints in (PAPER_CONSTRAINTS, DEFAULT_CONSTRAINTS):
        violated = {row.name for row in constraints.report(
            {k: np.array([v]) for k, v in r.items()}) if not row.satisfied}
        assert violated == {"Tx", "Ts", "Sm"}
    assert (round(r["caster_range_deg"], 2), round(r["kpi_range_deg"], 2),
            round(r["trail_min_mm"], 2), r["scrub_change_max_mm"]) == (0.68, 5.06, -2.46, 0.0)


def test_readme_published_variant_does_not_reduce_the_toe_change() -> None:
    r = _responses("lunar-rover-published-opt")
    assert (round(r["Tx"], 2), round(r["Ts"], 2)) == (10.06, -2.10)
    base = _responses("lunar-rover")
    assert r["Tx"] - r["Ts"] > base["Tx"] - base["Ts"]


def test_readme_baseline_wear_work() -> None:
    corner = load_preset("lunar-rover")
    wear = wear_of_sweep(sweep(corner), TyreModel.from_corner(corner))
    assert round(float(wear.summary.comprehensive_nmm), 2) == 2690.76


def test_readme_sensitivity_selection(tmp_path: Path) -> None:
    # the default screen: every response of the objectives and the default constraints
    run = pipeline.run_sensitivity(load_preset("lunar-rover"), pipeline.SensitivityOptions(),
                                   tmp_path / "used")
    assert (run.result.n_evaluated, run.result.n_failed) == (64, 5)
    assert run.selection.by == DEFAULT_CONSTRAINTS.responses
    assert run.selection.variables == (
        "uca_front.x", "uca_front.y", "uca_front.z", "uca_rear.y", "uca_rear.z",
        "uca_outer.x", "uca_outer.y", "uca_outer.z", "lca_front.x", "lca_front.y",
        "lca_front.z", "lca_rear.x", "lca_rear.y", "lca_rear.z", "lca_outer.x", "lca_outer.y",
        "lca_outer.z", "tierod_inner.z", "tierod_outer.x", "tierod_outer.z")
    # (lca_rear.y: its share in the wheel recession guard, recession_range_mm)
    # the source study's rule (camber and toe only) keeps 12 and drops lca_outer.x/y,
    # which set caster and KPI; the paper's seven responses select those two back
    old = pipeline.run_sensitivity(load_preset("lunar-rover"), pipeline.SensitivityOptions(
        by=SELECTION_RESPONSES), tmp_path / "old")
    assert old.selection.variables == (
        "uca_front.y", "uca_front.z", "uca_rear.z", "uca_outer.x", "uca_outer.y",
        "uca_outer.z", "lca_front.z", "lca_rear.z", "lca_outer.z", "tierod_inner.z",
        "tierod_outer.x", "tierod_outer.z")
    paper = pipeline.run_sensitivity(load_preset("lunar-rover"), pipeline.SensitivityOptions(
        by=PAPER_CONSTRAINTS.responses), tmp_path / "paper")
    assert set(paper.selection.variables) - set(old.selection.variables) == {
        "lca_outer.x", "lca_outer.y"}


@pytest.mark.slow
def test_readme_fit_quality(tmp_path: Path) -> None:
    """The study's surfaces on the (19-variable) selection meet the method's limit (R² and
    adjusted R² > 0.95) for the paper's responses (measured: R² >= 0.993, adjusted R² >=
    0.989); the stroke-wide guards (maxima and minima over the stroke, with kinks where the
    extreme moves from one travel to another) fit worse, and the report says so."""
    rover = load_preset("lunar-rover")
    pipeline.run_sensitivity(rover, pipeline.SensitivityOptions(), tmp_path / "s")
    fit = pipeline.run_fit(rover, pipeline.FitOptions(
        selection_file=tmp_path / "s" / "selection.json", holdout=60), tmp_path / "f")
    quality = fit.report.responses
    assert all(quality[r].r2 > 0.95 and quality[r].adj_r2 > 0.95 for r in PAPER_RESPONSES)
    assert not quality["scrub_change_max_mm"].meets_r2_limit
    for r in quality:
        assert quality[r].meets_r2_limit == (quality[r].r2 >= 0.95
                                             and quality[r].adj_r2 >= 0.95)
