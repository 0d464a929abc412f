"""Study files: defaults, and an error that names the key for each kind of mistake."""

from __future__ import annotations

import dataclasses
import tomllib
from pathlib import Path

import pytest

from hardpoint.errors import InputError
from hardpoint.io import study_file as study


def _data() -> dict:
    return tomllib.loads(study.DEFAULT_TEXT)


def test_default_text_is_the_spec_default() -> None:
    s = study.parse(_data(), "defaults")
    assert s == dataclasses.replace(study.defaults(), source="defaults")
    assert (s.travel_min_mm, s.travel_max_mm, s.travel_points) == (-120.0, 120.0, 241)
    assert (s.population, s.generations, s.seed, s.weights) == (100, 200, 1, (1.0, 1.5))
    assert s.optimization_mode == "exact" and s.variables == "selected"
    assert s.threshold_pct == 5.0 and s.half_range_mm == 20.0
    bounds = {c.name: (c.expression, c.lower, c.upper) for c in s.constraints}
    assert bounds == {
        "Cx-Cs": ("Cx - Cs", 0.0, None), "Tx-Ts": ("Tx - Ts", 0.0, None),
        "Cs": ("Cs", -4.0, -3.0), "Cx": ("Cx", 0.0, 1.0), "Ts": ("Ts", -1.0, 0.0),
        "Tx": ("Tx", 1.0, 2.0), "Sm": ("Sm", 0.0, 15.0), "Ctm": ("Ctm", 5.0, 7.0),
        "Km": ("Km", -1.0, 1.0),
        # the stroke-wide guards of the default profile paper+guards
        "caster_range_deg": ("caster_range_deg", None, 2.0),
        "kpi_range_deg": ("kpi_range_deg", None, 6.0),
        "trail_min_mm": ("trail_min_mm", -3.0, None),
        "scrub_change_max_mm": ("scrub_change_max_mm", None, 8.0),
        "recession_range_mm": ("recession_range_mm", None, 10.0)}
    assert s.constraint_profile == "paper+guards" and s.screen_by is None
    assert (s.restarts, s.feasibility_starts) == (2, 8)
    assert (s.tolerance_deg, s.tolerance_mm) == (1e-6, 1e-4)
    assert s.objectives == ("Cx - Cs", "Tx - Ts")


def test_profile_paper_keeps_the_source_study_constraints_only() -> None:
    data = _data()
    data["constraints"]["profile"] = "paper"
    s = study.parse(data, "paper")
    assert [c.name for c in s.constraints] == [
        "Cx-Cs", "Tx-Ts", "Cs", "Cx", "Ts", "Tx", "Sm", "Ctm", "Km"]
    # a guard bound can be changed, and the old screen chosen
    data = _data()
    data["constraints"]["caster_range_deg"] = ["none", 3.0]
    data["sensitivity"]["by"] = ["Cs", "Cx", "Ts", "Tx"]
    s = study.parse(data, "guards")
    assert {c.name: c.upper for c in s.constraints}["caster_range_deg"] == 3.0
    assert s.screen_by == ("Cs", "Cx", "Ts", "Tx")


def test_wear_as_an_objective_with_matching_weights() -> None:
    data = _data()
    del data["objectives"]["camber"], data["objectives"]["toe"]
    data["objectives"]["expressions"] = ["Cx - Cs", "Tx - Ts", "W"]
    del data["optimization"]["weights"]
    s = study.parse(data, "wear")
    assert s.objectives == ("Cx - Cs", "Tx - Ts", "W") and s.weights == (1.0, 1.0, 1.0)
    data["optimization"]["weights"] = [1.0, 1.5]
    with pytest.raises(InputError, match="3 numbers"):
        study.parse(data, "wear")
    data["objectives"]["expressions"] = ["Cx * Cs"]
    with pytest.raises(InputError, match=r"objectives\.expressions.*joined by"):
        study.parse(data, "wear")


def test_an_empty_file_takes_every_default() -> None:
    s = study.parse({}, "empty")
    assert s.corner_preset == "lunar-rover" and s.constraints == study.defaults().constraints


@pytest.mark.parametrize(("section", "key", "value", "problem"), [
    ("optimization", "populaton", 10, "did you mean 'population'"),
    ("optimization", "population", "many", "whole number"),
    ("optimization", "population", 2, ">= 4"),
    ("optimization", "mode", "fast", "one of exact, surrogate, both"),
    ("optimization", "weights", [1.0], "one per objective"),
    ("optimization", "restarts", 0, ">= 1"),
    ("optimization", "tolerance_deg", -1.0, ">= 0"),
    ("constraints", "profile", "guards", "paper, paper+guards"),
    ("sensitivity", "by", ["Cq"], "unknown response"),
    ("sensitivity", "by", "camber", "used"),
    ("objectives", "expressions", ["W"], "not both"),
    ("optimization", "variables", ["lca_outer.w"], "unknown design variable"),
    ("travel", "min_mm", 10.0, "<= 0"),
    ("travel", "points", 2, ">= 3"),
    ("tyre", "camber_mode", "exact", "parts, signed, spin"),
    ("sensitivity", "threshold_pct", 150.0, "<= 100"),
    ("surrogate", "pure_quadratic", "yes", "true or false"),
    ("variables", "half_range_mm", 0.0, "> 0"),
    ("constraints", "Tx", [3.0, 1.0], "lower bound must be below"),
    ("constraints", "Qq", [0.0, 1.0], "unknown response"),
    ("constraints", "Zz", False, "no default constraint"),
    ("constraints", "Cs", ["none", "none"], "at least one bound"),
    ("corner", "preset", "mars", "unknown preset"),
])
def test_bad_value_names_its_key(section: str, key: str, value: object, problem: str,
                                 tmp_path: Path) -> None:
    data = _data()
    data.setdefault(section, {})[key] = value
    with pytest.raises(InputError) as info:
        study.parse(data, "my-study.toml", tmp_path)
    assert info.value.key == f"{section}.{key}"
    assert problem in str(info.value) and "my-study.toml" in str(info.value)


def test_unknown_section(tmp_path: Path) -> None:
    path = tmp_path / "s.toml"
    path.write_text("[optimisation]\npopulation = 10\n")
    with pytest.raises(InputError, match=r"s.toml: optimisation = .*did you mean 'optimization'"):
        study.load(path)


def test_corner_file_is_relative_to_the_study(tmp_path: Path) -> None:
    from hardpoint.io.corner_file import dump, load_preset

    dump(load_preset("lunar-rover"), tmp_path / "mine.toml")
    (tmp_path / "s.toml").write_text('[corner]\nfile = "mine.toml"\n')
    s = study.load(tmp_path / "s.toml")
    assert s.corner().name == "lunar-rover"
    (tmp_path / "t.toml").write_text('[corner]\nfile = "nope.toml"\n')
    with pytest.raises(InputError, match=r"corner\.file"):
        study.load(tmp_path / "t.toml")


def test_constraints_can_be_removed_changed_and_added() -> None:
    data = _data()
    data["constraints"]["Tx"] = False
    data["constraints"]["Ts"] = [-2.0, "none"]
    data["constraints"]["Cs+Km"] = ["none", 0.0]
    s = study.parse(data)
    names = {c.name: c for c in s.constraints}
    assert "Tx" not in names
    assert (names["Ts"].lower, names["Ts"].upper) == (-2.0, None)
    assert names["Cs+Km"].expression == "Cs + Km" and names["Cs+Km"].upper == 0.0


def test_default_text_gives_exactly_the_library_defaults() -> None:
    """DEFAULT_TEXT, the StudySettings field defaults, hardpoint.defaults and the defaults of
    the library functions and commands are one set of values."""
    import inspect

    from hardpoint import defaults
    from hardpoint.cli import build_parser
    from hardpoint.doe.design_variables import DesignSpace
    from hardpoint.kinematics.sweep import DEFAULT_TRAVEL_MM
    from hardpoint.optim.constraints import DEFAULT_CONSTRAINTS
    from hardpoint.optim.optimize import DEFAULT_WEIGHTS, compromise_index
    from hardpoint.tyre.wear import wear_of_sweep

    s = study.parse(_data(), "defaults")
    fields = dataclasses.replace(study.StudySettings(source="defaults"),
                                 constraints=s.constraints)
    assert s == fields  # every other field is the dataclass default
    assert (s.travel_min_mm, s.travel_max_mm, s.travel_points) == (
        defaults.TRAVEL_MIN_MM, defaults.TRAVEL_MAX_MM, defaults.TRAVEL_POINTS)
    assert list(DEFAULT_TRAVEL_MM) == list(s.travel_mm())
    assert (s.objective_camber, s.objective_toe) == defaults.OBJECTIVES
    assert s.weights == defaults.WEIGHTS == DEFAULT_WEIGHTS
    assert inspect.signature(compromise_index).parameters["weights"].default == s.weights
    assert s.camber_mode == defaults.CAMBER_MODE
    assert inspect.signature(wear_of_sweep).parameters["camber_mode"].default == s.camber_mode
    space = DesignSpace.from_corner(s.corner())
    assert set(space.half_range_mm) == {s.half_range_mm} == {defaults.HALF_RANGE_MM}
    assert (s.population, s.generations, s.seed, s.checkpoint_every) == (
        defaults.POPULATION, defaults.GENERATIONS, defaults.SEED, defaults.CHECKPOINT_EVERY)
    assert s.threshold_pct == defaults.THRESHOLD_PCT
    assert s.sensitivity_method == defaults.SENSITIVITY_METHOD
    assert [(c.name, c.expression, c.lower, c.upper) for c in s.constraints] == [
        (c.name, c.expression, c.lower, c.upper) for c in DEFAULT_CONSTRAINTS]
    # the commands take the same defaults
    parser = build_parser()
    opt = parser.parse_args(["optimize", "--preset", "lunar-rover"])
    assert (opt.population, opt.generations, opt.seed, opt.checkpoint_every) == (
        s.population, s.generations, s.seed, s.checkpoint_every)
    assert opt.half_range_mm == s.half_range_mm and opt.threshold == s.threshold_pct
    from hardpoint.cli.optimize import _objectives, _weights

    assert _weights(opt.weights, _objectives(opt.objectives)) == s.weights
    assert opt.objectives.split(",") == [s.objective_camber, s.objective_toe]
    assert (opt.restarts, opt.feasibility_starts, opt.profile) == (
        s.restarts, s.feasibility_starts, s.constraint_profile)
    assert (opt.tolerance_deg, opt.tolerance_mm) == (s.tolerance_deg, s.tolerance_mm)
    assert opt.travel == f"{s.travel_min_mm:g}:{s.travel_max_mm:g}:{s.travel_points}"
    wear = parser.parse_args(["wear", "--preset", "lunar-rover"])
    assert wear.camber_mode == s.camber_mode and wear.travel == opt.travel


def test_old_tyre_mode_key_is_read_with_a_deprecation_message() -> None:
    from hardpoint.errors import DeprecatedSpellingWarning

    data = _data()
    del data["tyre"]["camber_mode"]
    data["tyre"]["mode"] = "spin"
    with pytest.warns(DeprecatedSpellingWarning, match=r"old\.toml: tyre\.mode is deprecated, "
                                                      r"write tyre\.camber_mode"):
        s = study.parse(data, "old.toml")
    assert s.camber_mode == "spin"
    data["tyre"]["camber_mode"] = "parts"
    with pytest.raises(InputError, match=r"tyre\.mode .* also given"):
        study.parse(data, "old.toml")


def test_the_command_line_shows_a_deprecation_as_one_line(tmp_path: Path, capsys) -> None:
    from hardpoint.cli import main

    path = tmp_path / "old.toml"
    path.write_text('[tyre]\nmode = "spin"\n[optimization]\npopulation = "lots"\n')
    assert main(["study", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.splitlines()
    assert err[0] == (f"hardpoint: warning: {path}: tyre.mode is deprecated, write "
                      "tyre.camber_mode")
    assert "optimization.population = 'lots'" in err[1] and len(err) == 2


def test_another_corner_keeping_the_lunar_windows_is_told_and_the_relative_profile_fits(
        tmp_path) -> None:
    """The source's absolute windows were set for the lunar rover: a study of another corner
    that keeps them is told so; profile relative+guards places the camber, half-track and
    caster windows around the corner's own values instead (and keeps the signs, Km and
    the guards)."""
    import numpy as np

    from hardpoint.io.corner_file import dump, load_preset
    from hardpoint.io.study_file import foreign_windows, foreign_windows_note
    from hardpoint.io.study_file import load as load_study
    from hardpoint.kinematics.responses import evaluate_points
    from hardpoint.pipeline.study import study_constraints

    other = load_preset("lunar-rover-published-opt")
    dump(other, tmp_path / "c.toml")
    (tmp_path / "a.toml").write_text('[corner]\nfile = "c.toml"\n')
    (tmp_path / "r.toml").write_text('[corner]\nfile = "c.toml"\n[constraints]\n'
                                     'profile = "relative+guards"\nCx = [-0.2, 0.9]\n')
    (tmp_path / "p.toml").write_text('[corner]\npreset = "lunar-rover"\n')
    kept = foreign_windows(load_study(tmp_path / "a.toml"))
    assert kept == ("Cs", "Cx", "Ts", "Tx", "Sm", "Ctm")
    assert "relative+guards" in foreign_windows_note(kept)
    assert foreign_windows(load_study(tmp_path / "p.toml")) == ()
    settings = load_study(tmp_path / "r.toml")
    assert foreign_windows(settings) == ()
    cs = study_constraints(settings)
    r, _ = evaluate_points(other, other.points[None], settings.travel_mm(),
                           names=("Cs", "Sm", "Ctm"))
    base = {k: float(v[0]) for k, v in r.items()}
    assert (cs["Cs"].lower, cs["Cs"].upper) == pytest.approx((base["Cs"] - 0.5,
                                                              base["Cs"] + 0.5), abs=1e-12)
    assert cs["Sm"].upper == pytest.approx(base["Sm"], abs=1e-12) and cs["Sm"].lower is None
    assert (cs["Ctm"].lower, cs["Ctm"].upper) == pytest.approx((base["Ctm"] - 1.0,
                                                                base["Ctm"] + 1.0), abs=1e-12)
    assert (cs["Cx"].lower, cs["Cx"].upper) == (-0.2, 0.9)  # a given window is absolute
    assert "Ts" not in cs.names and "Tx" not in cs.names
    assert {"Cx-Cs", "Tx-Ts", "Km", "recession_range_mm"} <= set(cs.names)
    assert np.isfinite(base["Cs"])
