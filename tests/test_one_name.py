"""One name per concept (issue 29, item 2): one Travel and one grid check, population and
generations, Slack apart from Tolerances, the declared Literals in the signatures, one
spelling in public names, and a glossary whose references exist."""

from __future__ import annotations

import ast
import dataclasses
import importlib
import itertools
import re
import typing
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from hardpoint import defaults as d
from hardpoint.errors import InputError
from hardpoint.names import GLOSSARY
from hardpoint.travel import MAX_TRAVEL_POINTS, Travel, travel_grid

SRC = Path(__file__).resolve().parents[1] / "src" / "hardpoint"


def _modules() -> list[tuple[str, ast.Module]]:
    out = []
    for path in sorted(SRC.rglob("*.py")):
        name = ".".join(("hardpoint", *path.relative_to(SRC).with_suffix("").parts))
        out.append((name.removesuffix(".__init__"), ast.parse(path.read_text("utf-8"))))
    return out


def test_travel_is_defined_once_in_the_core() -> None:
    defined = [name for name, tree in _modules() for node in ast.walk(tree)
               if isinstance(node, ast.ClassDef) and node.name == "Travel"]
    assert defined == ["hardpoint.travel"]
    import hardpoint.pipeline as pipeline
    from hardpoint.pipeline import options

    assert pipeline.Travel is options.Travel is Travel


@given(st.lists(st.floats(-200.0, 200.0), min_size=0, max_size=8))
def test_the_grid_check_accepts_exactly_the_strictly_increasing_grids(values) -> None:
    """Oracle: a grid of at least two finite samples is accepted if and only if each
    sample exceeds the one before, and then returned as it is."""
    increasing = len(values) >= 2 and all(b > a for a, b in itertools.pairwise(values))
    if increasing:
        assert np.array_equal(travel_grid(values, source="sweep"), values)
    else:
        with pytest.raises(InputError) as info:
            travel_grid(values, source="sweep")
        assert info.value.source == "sweep" and info.value.key.startswith("travel_mm")


def test_every_travel_array_is_refused_with_the_same_words() -> None:
    """The sweep, the response evaluator, the wear work and an analysis refuse the same bad
    grid naming the same sample."""
    from hardpoint.analyses.rates import rates
    from hardpoint.io.corner_file import load_preset
    from hardpoint.kinematics.response_kernel import FusedResponses
    from hardpoint.kinematics.sweep import sweep
    from hardpoint.tyre.model import TyreModel
    from hardpoint.tyre.wear import wear_of_curves

    corner = load_preset("lunar-rover")
    bad = [-10.0, 0.0, 0.0, 10.0]
    zeros = np.zeros(4)
    calls = [lambda: sweep(corner, bad),
             lambda: FusedResponses(corner, bad, names=("Cs",)),
             lambda: wear_of_curves(bad, zeros, zeros, TyreModel.from_corner(corner))]
    problems = set()
    for call in calls:
        with pytest.raises(InputError) as info:
            call()
        assert (info.value.key, info.value.value) == ("travel_mm[2]", 0.0)
        problems.add(info.value.problem)
    assert len(problems) == 1
    with pytest.raises(InputError, match=r"travel_mm\[2\] = 0.0"):
        rates(corner, bad)


def test_a_stroke_is_checked_by_travel() -> None:
    assert Travel().samples_mm().shape == (d.TRAVEL_POINTS,)
    Travel(-1.0, 1.0, MAX_TRAVEL_POINTS)
    for bad in ((1.0, 2.0, 3), (0.0, 0.0, 3), (-1.0, 1.0, 1), (-1.0, 1.0, MAX_TRAVEL_POINTS + 1),
                (float("nan"), 1.0, 3), (-1.0, 1.0, 2.5)):
        with pytest.raises(InputError):
            Travel(*bad)  # type: ignore[arg-type]


def test_no_pop_size_or_n_gen_in_our_api() -> None:
    """Only the NSGA-II driver speaks pymoo's words; our results say population and
    generations."""
    from hardpoint.optim.checkpoint import GenerationRecord
    from hardpoint.optim.nsga2 import NSGA2Run, NSGA2Settings
    from hardpoint.optim.optimize import OptimizationResult, RestartRecord

    for cls in (GenerationRecord, NSGA2Run, NSGA2Settings, OptimizationResult,
                RestartRecord):
        names = {f.name for f in dataclasses.fields(cls)}
        assert not names & {"pop_size", "n_gen"}, cls
    for name, tree in _modules():
        if name == "hardpoint.optim.nsga2":
            continue
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute | ast.arg | ast.keyword):
                word = getattr(node, "attr", None) or getattr(node, "arg", None)
                assert word not in ("pop_size", "n_gen"), (name, node.lineno)


def test_slack_and_tolerances_are_distinct() -> None:
    import hardpoint.optim.constraints as constraints
    from hardpoint.corner import Tolerances

    assert not hasattr(constraints, "Tolerance")
    assert constraints.Slack is not Tolerances
    assert constraints.DEFAULT_SLACK.of("deg") == d.TOLERANCE_DEG


def test_one_constraint_result_shape() -> None:
    """A constraint judged on a design is a ConstraintCheck everywhere: the evaluation, the
    optimisation's result, summary.json's rows, the design server and the report's pair."""
    from hardpoint.optim.constraints import ConstraintCheck, ConstraintSet
    from hardpoint.optim.optimize import OptimizationResult
    from hardpoint.optim.summary import OptimizationSummary
    from hardpoint.report.results import ConstraintView
    from hardpoint.serve.evaluate import Evaluation

    classes = [(name, node.name) for name, tree in _modules() for node in ast.walk(tree)
               if isinstance(node, ast.ClassDef) and node.name.startswith("Constraint")]
    assert sorted(classes) == [
        ("hardpoint.doe.tolerance", "ConstraintLike"),  # what the yield needs of a Constraint
        ("hardpoint.io.study_file", "ConstraintSetting"),  # a study file's bounds
        ("hardpoint.optim.constraints", "Constraint"),
        ("hardpoint.optim.constraints", "ConstraintCheck"),
        ("hardpoint.optim.constraints", "ConstraintSet"),
        ("hardpoint.optim.robust_report", "ConstraintLimit"),  # a definition, not a result
        ("hardpoint.report.results", "ConstraintView"),
    ]
    shape = tuple[ConstraintCheck, ...]
    assert typing.get_type_hints(ConstraintSet.report)["return"] == shape
    assert typing.get_type_hints(OptimizationResult.constraint_report)["return"] == shape
    hints = typing.get_type_hints(OptimizationSummary)
    assert hints["constraints_chosen"] == hints["constraints_baseline"] == shape
    assert typing.get_type_hints(Evaluation)["constraints"] == tuple[shape, shape]
    view = typing.get_type_hints(ConstraintView)
    assert view["chosen"] is ConstraintCheck and view["baseline"] == ConstraintCheck | None


def test_the_array_types_are_defined_once() -> None:
    aliases = [(name, target.id) for name, tree in _modules() for node in tree.body
               if isinstance(node, ast.Assign) for target in node.targets
               if isinstance(target, ast.Name) and target.id.endswith("Array")]
    assert sorted(aliases) == [("hardpoint.arrays", "BoolArray"),
                               ("hardpoint.arrays", "FloatArray")]


@pytest.mark.parametrize(("where", "function", "argument", "literal"), [
    ("hardpoint.tyre.wear", "wear_of_curves", "camber_mode", d.CamberMode),
    ("hardpoint.tyre.model", "TyreModel.wear", "camber_mode", d.CamberMode),
    ("hardpoint.drive.simulation", "drive", "camber_mode", d.CamberMode),
    ("hardpoint.pipeline.options", "WearOptions", "camber_mode", d.CamberMode),
    ("hardpoint.pipeline.options", "DriveOptions", "camber_mode", d.CamberMode),
    ("hardpoint.io.study_file", "StudySettings", "camber_mode", d.CamberMode),
    ("hardpoint.optim.optimize", "optimize", "mode", d.OptimizationMode),
    ("hardpoint.pipeline.options", "OptimizeOptions", "mode", d.OptimizationMode),
    ("hardpoint.doe.sensitivity", "analyse", "method", d.SensitivityMethod),
    ("hardpoint.pipeline.options", "SensitivityOptions", "method", d.SensitivityMethod),
    ("hardpoint.io.study_file", "StudySettings", "sensitivity_method", d.SensitivityMethod),
])
def test_the_declared_literals_are_in_the_signatures(where: str, function: str, argument: str,
                                                     literal: object) -> None:
    obj: object = importlib.import_module(where)
    for part in function.split("."):
        obj = getattr(obj, part)
    target = obj.__init__ if isinstance(obj, type) else obj  # type: ignore[misc]
    assert typing.get_type_hints(target)[argument] == literal


def test_one_spelling_in_public_names() -> None:
    """Public names spell optimize/optimization (the command, the study's [optimization])."""
    british = re.compile(r"[Oo]ptimis")
    for name, tree in _modules():
        members = [n for c in tree.body if isinstance(c, ast.ClassDef) for n in c.body]
        for node in [*tree.body, *members]:  # module and class level: not local helpers
            if isinstance(node, ast.FunctionDef | ast.ClassDef) and \
                    not node.name.startswith("_"):
                assert not british.search(node.name), (name, node.name)
        module = importlib.import_module(name)
        for public in getattr(module, "__all__", ()):
            assert not british.search(public), (name, public)


def test_the_glossary_refers_to_things_that_exist() -> None:
    assert {"travel", "population", "generations", "slack", "tolerances"} <= set(GLOSSARY)
    refs = re.compile(r":(?:class|func|data|meth):`~?([\w.]+)`")
    for term, text in GLOSSARY.items():
        assert text.strip(), term
        for ref in refs.findall(text):
            parts = ref.split(".")
            if parts[0] != "hardpoint":
                import hardpoint.names as here

                assert hasattr(here, ref), (term, ref)
                continue
            for cut in range(len(parts), 0, -1):  # the longest importable module prefix
                try:
                    obj: object = importlib.import_module(".".join(parts[:cut]))
                except ModuleNotFoundError:
                    continue
                for attr in parts[cut:]:
                    obj = getattr(obj, attr)
                break
            else:
                pytest.fail(f"{term}: {ref}")
