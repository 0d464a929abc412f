"""The nominal-against-robust comparison of a study: its figures recomputed independently
from the built corners, the document's round trip and errors, the study's stages, and the
report section."""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

import numpy as np
import pytest

from hardpoint.errors import InputError
from hardpoint.io import study_file as study
from hardpoint.kinematics.responses import evaluate_points
from hardpoint.kinematics.sweep import sweep_batch
from hardpoint.names import POINTS
from hardpoint.optim.constraints import Constraint, ConstraintSet
from hardpoint.optim.robust import RobustModel, RobustSettings, compare_as_built
from hardpoint.optim.robust_report import RobustComparison
from hardpoint.pipeline import OptimizeOptions, study_stages
from hardpoint.pipeline.options import RobustCompareOptions
from hardpoint.report import html as report
from hardpoint.report import sections

TRAVEL = np.linspace(-120.0, 120.0, 25)


def _constraints(rover) -> ConstraintSet:
    """Bounds near the baseline's Cs and Tx, so that yields lie between 0 and 1."""
    nominal, _ = evaluate_points(rover, rover.points[None], TRAVEL)
    cs, tx = float(nominal["Cs"][0]), float(nominal["Tx"][0])
    return ConstraintSet((Constraint("Cs", "Cs", lower=cs - 0.05, upper=cs + 0.5),
                          Constraint("Tx", "Tx", lower=tx - 5.0, upper=tx + 0.1)))


@pytest.fixture(scope="module")
def compared(rover):
    model = RobustModel(rover, _constraints(rover), ("Cx - Cs", "Tx - Ts"),
                        RobustSettings(samples=12, quantile=0.9, min_yield=0.5, seed=3),
                        travel_mm=TRAVEL)
    other = rover.points.copy()
    other[POINTS.index("tierod_inner"), 2] += 1.5  # changes toe
    designs = {"baseline": rover.points, "robust optimum": other}
    return model, designs, compare_as_built(model, designs, check_samples=60, check_seed=8)


def test_figures_from_the_built_corners_directly(compared) -> None:
    model, designs, doc = compared
    check = RobustModel(model.corner, model.constraints, model.objective_expressions,
                        RobustSettings(samples=60, quantile=0.9, min_yield=0.5, seed=8),
                        travel_mm=TRAVEL)
    assert not np.array_equal(check.offsets()[:12], model.offsets())  # fresh samples
    cs, tx = model.constraints["Cs"], model.constraints["Tx"]
    for d, points in zip(doc.designs, designs.values(), strict=True):
        built = points[None] + check.offsets()
        r, _ = evaluate_points(model.corner, built, TRAVEL)
        ok = np.all([np.isfinite(v) for v in r.values()], axis=0)
        f1, f2 = r["Cx"] - r["Cs"], r["Tx"] - r["Ts"]
        assert d.robust_objectives == pytest.approx(
            [np.quantile(f1[ok], 0.9), np.quantile(f2[ok], 0.9)], rel=1e-12)
        meets_cs = ok & (r["Cs"] >= cs.lower) & (r["Cs"] <= cs.upper)  # type: ignore[operator]
        meets_tx = ok & (r["Tx"] >= tx.lower) & (r["Tx"] <= tx.upper)  # type: ignore[operator]
        assert d.yield_.passed == int(np.count_nonzero(meets_cs & meets_tx))
        assert d.yield_.n == 60 and d.yield_.low <= d.yield_.value <= d.yield_.high
        assert d.per_constraint["Cs"] == pytest.approx(meets_cs.mean())
        assert d.per_constraint["Tx"] == pytest.approx(meets_tx.mean())
        assert d.objective_spread[1].percentiles["p95"] == pytest.approx(
            np.percentile(f2[ok], 95.0), rel=1e-12)
        sw = sweep_batch(model.corner, built, TRAVEL)
        np.testing.assert_allclose(d.band("toe_deg"),
                                   np.percentile(sw.toe_deg[ok], doc.percentiles, axis=0),
                                   rtol=1e-12, atol=1e-12)
        drawn, _ = evaluate_points(model.corner, points[None], TRAVEL)
        assert d.nominal_objectives[0] == pytest.approx(drawn["Cx"][0] - drawn["Cs"][0])
        # and over the search's own samples: what the optimiser saw
        a = model.assess(points[None])
        assert d.search_objectives == pytest.approx(a.objectives[0].tolist(), rel=1e-12)
        assert d.search_yield.value == pytest.approx(a.yields[0])
    # the case is not trivial: the designs differ as built
    assert doc.designs[0].robust_objectives != doc.designs[1].robust_objectives
    assert 0.0 < doc.designs[0].yield_.value < 1.0 or 0.0 < doc.designs[1].yield_.value < 1.0


def test_document_round_trip_and_errors(compared, tmp_path: Path) -> None:
    _, _, doc = compared
    path = doc.save(tmp_path / "comparison.json")
    assert RobustComparison.load(path) == doc
    data = json.loads(path.read_text())
    assert data["kind"] == "hardpoint.robust_comparison" and data["version"] == 1
    data["designs"][1]["toe_band_deg"][0][3] = "wide"
    with pytest.raises(InputError, match=r"designs\[1\]\.toe_band_deg"):
        RobustComparison.from_dict(data, "c.json")
    data = json.loads(path.read_text())
    data["designs"][0]["robust_objectives"] = [1.0]
    with pytest.raises(InputError, match="one value per objective"):
        RobustComparison.from_dict(data, "c.json")
    data = json.loads(path.read_text())
    del data["designs"][0]["yield"]["ci_low"]
    with pytest.raises(InputError, match=r"c.json: designs\[0\]\.yield\.ci_low"):
        RobustComparison.from_dict(data, "c.json")


def test_the_section_says_what_the_robust_design_trades(compared, tmp_path: Path) -> None:
    import dataclasses

    _, _, doc = compared
    base = doc.designs[0]
    nominal = dataclasses.replace(base, label="nominal optimum")
    better_yield = dataclasses.replace(
        doc.designs[1], nominal_objectives=tuple(v + 1.0 for v in base.nominal_objectives),
        yield_=dataclasses.replace(base.yield_, value=min(1.0, base.yield_.value + 0.2)))
    three = dataclasses.replace(doc, designs=(base, nominal, better_yield), min_yield=None)
    text, css = sections.robust_verdict(three)
    assert css == "warn" and "+20.0 points" in text  # a trade: worse as drawn, higher yield
    unmet = dataclasses.replace(three, min_yield=better_yield.search_yield.value + 0.01)
    text, css = sections.robust_verdict(unmet)
    assert css == "bad" and "found no design with yield" in text
    worse = dataclasses.replace(better_yield, yield_=base.yield_)
    assert sections.robust_verdict(dataclasses.replace(three, designs=(base, nominal, worse))
                                   )[1] == "bad"
    page = report.render("t", [], [sections.robust(three, tmp_path)])
    assert (tmp_path / "robust_bands.png").is_file()
    for needle in ("Nominal and robust optimum", "robust − nominal", "q0.9 as built",
                   "yield as built, 95 % interval", "tierod_inner.z",
                   "over the search&#39;s 12 samples"):
        assert needle in page, needle
    assert "uca_outer.x" not in page  # only the coordinates that differ are listed


def test_study_runs_the_robust_search_and_the_comparison_only_when_asked(tmp_path: Path
                                                                         ) -> None:
    data = tomllib.loads(study.DEFAULT_TEXT)
    plain = [s.folder for s in study_stages(study.parse(data, "s.toml"), tmp_path)]
    assert "optimize_robust" not in plain and "robust" not in plain
    data["optimization"]["robust"] = {"samples": 8, "quantile": 0.9, "check_samples": 300}
    stages = {s.folder: s for s in study_stages(study.parse(data, "s.toml"), tmp_path)}
    assert list(stages)[4:7] == ["optimize", "optimize_robust", "robust"]
    nominal, robust = stages["optimize"].options, stages["optimize_robust"].options
    assert isinstance(nominal, OptimizeOptions) and isinstance(robust, OptimizeOptions)
    assert nominal.robust is None and nominal.feasibility_starts == 8
    assert robust.robust == RobustSettings(samples=8, quantile=0.9, min_yield=0.99, seed=1)
    compare = stages["robust"].options
    assert isinstance(compare, RobustCompareOptions)
    assert (compare.check_samples, compare.seed) == (300, 2)
    assert compare.constraints == nominal.constraints
    for bad in (1, 2_000_000, "many"):
        data["optimization"]["robust"] = {"check_samples": bad}
        with pytest.raises(InputError, match=r"^s.toml: optimization.robust.check_samples = "):
            study.parse(data, "s.toml")


ROBUST_STUDY = """
[corner]
preset = "lunar-rover"
[travel]
points = 25
[optimization]
mode = "exact"
population = 8
generations = 2
restarts = 1
feasibility_starts = 0
robust = { samples = 8, quantile = 0.9, min_yield = 0.5, check_samples = 64 }
[drive]
enabled = false
[analyses]
enabled = false
"""


@pytest.mark.slow
@pytest.mark.browser
def test_a_robust_study_reports_both_optima_side_by_side(tmp_path: Path, capsys) -> None:
    from browser import chromium
    from hardpoint.cli import main
    from hardpoint.io.corner_file import load
    from hardpoint.report.results import load_robust

    (tmp_path / "s.toml").write_text(ROBUST_STUDY)
    out = tmp_path / "out"
    assert main(["study", str(tmp_path / "s.toml"), "--out", str(out)]) == 0
    assert "as built: 64 fresh tolerance samples" in capsys.readouterr().out
    doc = load_robust(out / "robust")
    assert doc is not None
    assert doc.labels == ("baseline", "nominal optimum", "robust optimum")
    for d, folder in zip(doc.designs[1:], ("optimize", "optimize_robust"), strict=True):
        assert np.array_equal(np.array(d.points_mm), load(out / folder / "chosen.toml").points)
    assert (out / "report" / "robust_bands.png").is_file()
    with chromium(tmp_path / "profile") as driver:
        driver.get((out / "report.html").resolve().as_uri())
        titles = driver.execute_script(
            "return Array.from(document.querySelectorAll('section h2')).map(h => h.textContent)")
        assert titles[2:4] == ["Chosen design", "Nominal and robust optimum"]
        driver.set_script_timeout(120)
        driver.execute_async_script("const done = arguments[arguments.length - 1];"
                                    "hardpointRenderAll().then(() => done(true));")
        bands = driver.execute_script("""
            const d = Array.from(document.querySelectorAll('.plotly-graph-div')).find(
              d => d._fullLayout && d._fullLayout.title.text.startsWith('Camber and toe'));
            return d ? d.data.length : 0""")
        assert bands == 3 * 2 * 2 * 2  # designs x (band, line) x rows x columns
        assert [e for e in driver.get_log("browser") if e["level"] == "SEVERE"] == []
