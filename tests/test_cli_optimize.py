"""``hardpoint optimize`` end to end: files, chosen corner file, summary, resume, errors."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from hardpoint.cli import COMMANDS, main
from hardpoint.doe.sensitivity import Selection
from hardpoint.io.corner_file import load, load_preset
from hardpoint.kinematics.sweep import sweep
from hardpoint.names import DESIGN_VARIABLES, RESPONSES
from hardpoint.optim.constraints import DEFAULT_CONSTRAINTS
from hardpoint.pipeline.optimize import OPTIMIZE_FILES as OUTPUTS
from hardpoint.tyre.model import TyreModel
from hardpoint.tyre.wear import compare, wear_of_sweep

TRAVEL = "-120:120:25"
FAST = ["--travel", TRAVEL, "--no-progress", "--population", "12", "--generations", "4"]


def test_registered() -> None:
    assert "optimize" in COMMANDS


@pytest.fixture(scope="module")
def run_all(tmp_path_factory) -> tuple[Path, str]:
    out = tmp_path_factory.mktemp("opt") / "all"
    import contextlib
    import io

    buffer = io.StringIO()
    with contextlib.redirect_stdout(buffer):
        code = main(["optimize", "--preset", "lunar-rover", "--variables", "all", *FAST,
                     "--out", str(out)])
    assert code == 0
    return out, buffer.getvalue()


def test_writes_every_file(run_all) -> None:
    out, printed = run_all
    for name in (*OUTPUTS, "checkpoint.npz"):
        assert (out / name).is_file(), name
    assert not [p for p in out.iterdir() if p.name.startswith(".")]  # no temporary files
    assert "comprehensive wear work" in printed and "% (less)" in printed
    assert "constraint" in printed and "-4 <= Cs <= -3 deg" in printed


def test_pareto_csv_has_variables_objectives_constraints_feasible(run_all) -> None:
    out, _ = run_all
    table = pd.read_csv(out / "pareto.csv")
    for column in (*DESIGN_VARIABLES, "f1_camber_change_deg", "f2_toe_change_deg", *RESPONSES,
                   "violation", "feasible", "chosen"):
        assert column in table.columns, column
    g_columns = [c for c in table.columns if c.startswith("g[")]
    assert len(g_columns) == DEFAULT_CONSTRAINTS.n_g + 1  # + assembly
    assert table["chosen"].sum() == 1
    pareto = json.loads((out / "summary.json").read_text())["pareto"]
    assert pareto == {"designs": len(table), "feasible": int(table["feasible"].sum())}
    np.testing.assert_allclose(table["f1_camber_change_deg"], table["Cx"] - table["Cs"])
    np.testing.assert_allclose(table["f2_toe_change_deg"], table["Tx"] - table["Ts"])
    feasible = table[g_columns].max(axis=1) <= 0.0
    assert (feasible == table["feasible"]).all()


def test_chosen_toml_is_a_corner_file_every_command_accepts(run_all, tmp_path) -> None:
    out, _ = run_all
    chosen = load(out / "chosen.toml")
    base = load_preset("lunar-rover")
    assert chosen.tyre == base.tyre and chosen.vehicle == base.vehicle
    assert chosen.wheel == base.wheel
    # nominal.toml is the search's chosen design (exact: the CSV keeps every digit) ...
    nominal = load(out / "nominal.toml")
    table = pd.read_csv(out / "pareto.csv")
    row = table[table["chosen"]].iloc[0]
    for var in DESIGN_VARIABLES:
        assert nominal.coordinate(var) == row[var]
    # ... and chosen.toml the build-ready design of build_ready.json, on the 0.001 mm grid,
    # both recording the baseline they were optimised from
    delivered = json.loads((out / "build_ready.json").read_text())["designs"]["delivered"]
    assert chosen.point_dict() == {k: tuple(v) for k, v in delivered["points"].items()}
    assert all(repr(c) == repr(round(c, 3)) for p in chosen.point_dict().values() for c in p)
    for design in (chosen, nominal):
        np.testing.assert_array_equal(design.baseline_points, base.points)
    # the other commands read it
    assert main(["sweep", str(out / "chosen.toml"), "--travel", TRAVEL,
                 "--out", str(tmp_path / "sweep")]) == 0
    assert main(["wear", str(out / "chosen.toml"), "--travel", TRAVEL,
                 "--out", str(tmp_path / "wear")]) == 0


def test_summary_matches_independent_sweeps(run_all) -> None:
    out, _ = run_all
    doc = json.loads((out / "summary.json").read_text())
    travel = np.linspace(-120.0, 120.0, 25)
    base = load_preset("lunar-rover")
    chosen = load(out / "chosen.toml")
    sb, sa = sweep(base, travel), sweep(chosen, travel)
    for metric, key in (("camber_deg", "camber"), ("toe_deg", "toe")):
        before = float(np.ptp(getattr(sb, metric)))
        after = float(np.ptp(getattr(sa, metric)))
        assert doc[key]["range_before_deg"] == pytest.approx(before, rel=1e-12)
        assert doc[key]["range_after_deg"] == pytest.approx(after, rel=1e-12)
        assert doc[key]["change_pct"] == pytest.approx(100.0 * (after / before - 1.0))
    f1 = doc["objectives"]["f1"]
    assert f1["before"] == pytest.approx(sb.camber_deg[0] - sb.camber_deg[-1])
    assert f1["after"] == pytest.approx(sa.camber_deg[0] - sa.camber_deg[-1])
    f2 = doc["objectives"]["f2"]
    assert f2["after"] == pytest.approx(sa.toe_deg[0] - sa.toe_deg[-1])
    names = [row["name"] for row in doc["constraints"]["chosen"]]
    assert names == list(DEFAULT_CONSTRAINTS.names)
    tyre = TyreModel.from_corner(base)
    wear = compare(wear_of_sweep(sb, tyre), wear_of_sweep(sa, tyre))
    figures = doc["wear"]["figures"]
    for figure in ("comprehensive_nmm", "camber_part_nmm", "toe_part_nmm"):
        row = wear.row(figure)
        assert figures[figure]["before_nmm"] == pytest.approx(row.before_nmm, rel=1e-12)
        assert figures[figure]["after_nmm"] == pytest.approx(row.after_nmm, rel=1e-12)
        assert figures[figure]["change_pct"] == pytest.approx(row.change_pct, rel=1e-9)
    # two restarts by default (seeds 1 and 2), four generations each
    assert [r["seed"] for r in doc["search"]["restarts"]] == [1, 2]
    assert doc["settings"]["pop"] == 12 and doc["settings"]["generations_done"] == 2 * 4
    assert doc["search"]["floors"] == {"Cx - Cs": 3.0, "Tx - Ts": 1.0}
    assert doc["search"]["feasibility"]["starts"] == 8


@pytest.mark.slow
def test_resume_continues_to_the_same_result(tmp_path) -> None:
    args = ["optimize", "--preset", "lunar-rover", "--variables", "published", "--travel",
            TRAVEL, "--no-progress", "--pop", "10", "--seed", "3"]
    assert main([*args, "--gen", "6", "--out", str(tmp_path / "full")]) == 0
    assert main([*args, "--gen", "3", "--out", str(tmp_path / "part")]) == 0
    assert main([*args, "--gen", "6", "--resume", str(tmp_path / "part")]) == 0
    full = (tmp_path / "full" / "pareto.csv").read_bytes()
    assert (tmp_path / "part" / "pareto.csv").read_bytes() == full
    assert (tmp_path / "part" / "chosen.toml").read_bytes() == \
        (tmp_path / "full" / "chosen.toml").read_bytes()


def test_default_variables_come_from_the_doe_selection(tmp_path, capsys) -> None:
    out = tmp_path / "sel"
    assert main(["optimize", "--preset", "lunar-rover", *FAST, "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "DOE selection run here" in printed
    selection = json.loads((out / "selection.json").read_text())
    table = pd.read_csv(out / "pareto.csv")
    summary = json.loads((out / "summary.json").read_text())
    added = summary["search"]["added_variables"]  # a screened set may be widened, said so
    assert all(any(v in note for note in summary["search"]["notes"]) for v in added)
    assert [c for c in table.columns if c in DESIGN_VARIABLES] == \
        [*selection["variables"], *added]
    # the saved selection can be given back
    again = tmp_path / "again"
    assert main(["optimize", "--preset", "lunar-rover", *FAST, "--selection",
                 str(out / "selection.json"), "--out", str(again)]) == 0
    assert (again / "pareto.csv").read_bytes() == (out / "pareto.csv").read_bytes()


def test_no_feasible_design_is_reported(tmp_path, capsys) -> None:
    out = tmp_path / "none"
    assert main(["optimize", "--preset", "lunar-rover", "--variables", "lca_outer.z", *FAST,
                 "--constraint", "Cs=10:11", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "NO FEASIBLE DESIGN" in printed and "least-violating" in printed
    doc = json.loads((out / "summary.json").read_text())
    assert doc["feasible"] is False
    cs = next(r for r in doc["constraints"]["chosen"] if r["name"] == "Cs")
    assert cs["satisfied"] is False and cs["lower"] == 10.0
    assert (out / "chosen.toml").is_file()


def test_surrogate_mode_reports_the_surrogate_error(tmp_path, capsys) -> None:
    out = tmp_path / "sur"
    assert main(["optimize", "--preset", "lunar-rover", "--mode", "surrogate", "--variables",
                 "tierod_inner.z,tierod_outer.z", *FAST, "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "surrogate - exact" in printed
    doc = json.loads((out / "summary.json").read_text())
    # the surfaces model every response: the default constraints use the guards too
    assert set(doc["surrogate_error"]) == set(RESPONSES)
    assert (out / "surfaces.json").is_file()
    # the reported responses are the exact ones of the chosen corner
    chosen = load(out / "chosen.toml")
    sw = sweep(chosen, np.linspace(-120.0, 120.0, 25))
    assert doc["responses"]["after"]["Cs"] == pytest.approx(sw.camber_deg[-1], abs=1e-12)
    assert doc["responses"]["after"]["Tx"] == pytest.approx(sw.toe_deg[0], abs=1e-12)


@pytest.mark.parametrize("extra, message", [
    (["--weights", "1"], "--weights"),
    (["--weights=-1,2"], "--weights"),
    (["--constraint", "Cs=-3:-4"], "lower bound must be below"),
    (["--constraint", "Cs"], "NAME=LO:HI"),
    (["--no-constraint", "camber"], "unknown constraint"),
    (["--variables", "wheel_center.z"], "unknown design variable"),
    (["--variables", "all", "--selection", "sel.json"], "--selection"),
    (["--pop", "2"], "--pop"),
    (["--objectives", "Cx-Cs", "--weights", "1,1.5"], "1 non-negative numbers"),
    (["--objectives", ","], "expected response expressions"),
    (["--objectives", "Cx-Cs,Tx-Tz"], "unknown response 'Tz'"),
    (["--mode", "exact", "--resume", "nowhere"], "no checkpoint"),
])
def test_bad_input_is_one_line_error(tmp_path, capsys, extra, message) -> None:
    args = ["optimize", "--preset", "lunar-rover", "--variables", "lca_outer.z", *FAST,
            "--out", str(tmp_path / "bad")]
    if "--variables" in extra:
        i = args.index("--variables")
        del args[i:i + 2]
    if "sel.json" in extra:  # a real selection: the misuse, not a missing file, is refused
        Selection(("lca_outer.z",), corner="lunar-rover").save(tmp_path / "sel.json")
    code = main([*args, *[str(tmp_path / e) if e in ("sel.json", "nowhere") else e
                          for e in extra]])
    assert code == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_other_objectives_are_minimised_and_reported(tmp_path) -> None:
    out = tmp_path / "obj"
    assert main(["optimize", "--preset", "lunar-rover", "--variables", "tierod_inner.z",
                 *FAST, "--objectives", "Cx-Cs,Tx-Ts-Km", "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["objectives"]["f1"]["definition"] == "Cx - Cs, deg"
    assert summary["objectives"]["f2"]["definition"] == "Tx - Ts - Km, deg"
    table = pd.read_csv(out / "pareto.csv")
    f2 = next(c for c in table.columns if c.startswith("f2"))
    assert np.allclose(table[f2], table["Tx"] - table["Ts"] - table["Km"], atol=1e-12)


def test_profile_relative_places_the_windows_around_the_corner(tmp_path) -> None:
    out = tmp_path / "rel"
    assert main(["optimize", "--preset", "lunar-rover-published-opt", "--profile",
                 "relative+guards", "--variables", "all", "--pop", "8", "--gen", "2",
                 "--restarts", "1", "--feasibility-starts", "1", "--no-build-ready",
                 "--no-progress", "--out", str(out)]) == 0
    doc = json.loads((out / "summary.json").read_text())
    ctm = next(r for r in doc["constraints"]["baseline"] if r["name"] == "Ctm")
    # the baseline sits in the middle of its own caster window, 1 deg from either side
    assert ctm["margin"] == pytest.approx(1.0, abs=1e-9)
    assert not any(r["name"] in ("Ts", "Tx") for r in doc["constraints"]["baseline"])
