"""A study's report is built from its runs in memory; ``hardpoint report DIR`` reads the
folder back and renders the same report."""

from __future__ import annotations

import re
import shutil
import tomllib
from pathlib import Path
from typing import Any

import pytest

from hardpoint.cli import main
from hardpoint.errors import InputError
from hardpoint.io import study_file as study
from hardpoint.io.study_folder import StudyFolder, StudyRecord
from hardpoint.pipeline import run_study
from hardpoint.pipeline.study import Stage

SMALL_STUDY = """
[corner]
preset = "lunar-rover"
[travel]
points = 21
[optimization]
mode = "both"
population = 8
generations = 2
checkpoint_every = 1
restarts = 1
[drive]
distance_km = 0.1
seeds = [1]
"""
DOCUMENTS = (".json", ".csv", ".toml", ".sub", ".npz")
"""What a stage writes besides its figures: every one of them is taken away before the
report stage."""


@pytest.fixture(scope="module")
def studied(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    """A small study whose stage documents are moved out of its folder (into ``kept``)
    before the report stage: its report can be built from nothing but its runs."""
    folder = tmp_path_factory.mktemp("in_memory")
    (folder / "small.toml").write_text(SMALL_STUDY)
    out, kept = folder / "out", folder / "kept"
    moved: list[Path] = []

    def on_stage(k: int, n: int, stage: Stage) -> None:
        if stage.folder != "report":
            return
        for path in sorted(out.rglob("*")):
            if path.is_file() and path.suffix in DOCUMENTS:
                target = kept / path.relative_to(out)
                target.parent.mkdir(parents=True, exist_ok=True)
                path.rename(target)
                moved.append(target)

    run = run_study(study.load(folder / "small.toml"), out, on_stage=on_stage)
    # the folder as the study left it: its documents back, beside what the report stage wrote
    shutil.copytree(out, kept, dirs_exist_ok=True)
    return {"out": out, "kept": kept, "run": run, "moved": moved}


def _content(page: str) -> str:
    """The report without the PNG bytes (the same drawing, byte for byte or not)."""
    return re.sub(r"data:image/png;base64,[A-Za-z0-9+/=]+", "data:image/png", page)


def test_the_report_is_built_without_reading_back_a_stage_document(studied) -> None:  # type: ignore[no-untyped-def]
    out, moved = studied["out"], studied["moved"]
    names = {p.relative_to(studied["kept"]).as_posix() for p in moved}
    # every document the stages wrote was gone while the report was built
    for name in ("sensitivity/selection.json", "sensitivity/sensitivity.csv",
                 "fit/surfaces.json", "fit/fit_statistics.json", "optimize/summary.json",
                 "optimize/pareto.csv", "optimize/chosen.toml", "optimize/build_ready.json",
                 "optimize/nominal.toml", "optimize_surrogate/summary.json",
                 "optimize_surrogate/pareto.csv", "optimize_surrogate/chosen.toml",
                 "compare/wear.json", "drive/drive_wear.json", "analyses/summary.json"):
        assert name in names, name
        assert not (out / name).exists()
    page = (out / "report.html").read_text()
    for heading in ("Summary", "Chosen design", "Build-ready design", "Optimisation",
                    "Sensitivity", "Response surfaces", "Drive-weighted wear",
                    "Standard analyses", "Appendix: corner, settings and run"):
        assert f">{heading}</h2>" in page, heading
    assert studied["run"].outcome is not None


def test_the_stages_hand_their_outcomes_forward(studied) -> None:  # type: ignore[no-untyped-def]
    runs = studied["run"].runs
    # the comparison is the optimisation's own before/after wear work, not a second one
    assert runs["compare"].comparison is runs["optimize"].wear
    # the comparison, the drive and the analyses judge the design the optimisation delivered
    assert runs["drive"].report.designs[1].label == "chosen"
    assert runs["analyses"].results[1].corner == runs["optimize"].chosen
    # the fit is over the sensitivity stage's selection
    assert runs["fit"].space.variables == runs["sensitivity"].selection.variables


def test_hardpoint_report_renders_the_same_report_from_the_folder(studied, capsys) -> None:  # type: ignore[no-untyped-def]
    out, kept = studied["out"], studied["kept"]
    study_page = (kept / "report.html").read_text()
    assert study_page == (out / "report.html").read_text()
    capsys.readouterr()
    assert main(["report", str(kept)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith(("FEASIBLE: ", "NO FEASIBLE DESIGN: "))
    assert lines[-1] == f"report: {kept / 'report.html'}"
    again = (kept / "report.html").read_text()
    assert _content(again) == _content(study_page)  # every section, table and number
    # and the same PNG twins of the interactive figures
    for png in sorted((out / "report").glob("*.png")):
        assert (kept / "report" / png.name).is_file()


def test_the_outcome_lines_are_the_same_from_the_runs_and_from_the_folder(studied) -> None:  # type: ignore[no-untyped-def]
    from hardpoint.report.study_report import outcome_lines, read_study

    run = studied["run"]
    assert outcome_lines(run.outcome, run.report) == outcome_lines(read_study(studied["kept"]),
                                                                   run.report)


def test_the_study_record_reads_back_every_setting(tmp_path: Path) -> None:
    data = tomllib.loads(study.DEFAULT_TEXT)
    data["optimization"].update(variables=["lca_outer.z", "tierod_inner.z"])
    data["optimization"]["robust"] = {"samples": 16, "quantile": 0.9}
    data["variables"]["half_range_override_mm"] = {"lca_outer.z": 5.0}
    data["drive"]["seeds"] = [3, 4]
    for settings in (study.defaults(), study.parse(data, "s.toml", tmp_path)):
        record = StudyRecord(settings, ("note: defaulted x",), (("baseline sweep", 0.25),),
                             3.5, "2026-12-24 10:00:00 UTC")
        path = record.save(tmp_path / "study.json")
        assert StudyRecord.load(path) == record
    assert record.settings.robust is not None and record.settings.robust.samples == 16


def test_a_folder_without_a_study_is_named_in_one_line(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["report", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (f"hardpoint report: error: {tmp_path / 'study.json'}: file = None: "
                   "missing: not the folder of a finished hardpoint study")


def test_a_folder_a_study_still_holds_is_refused(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    # a study still writing into DIR (its lock held) is not re-rendered under it
    from hardpoint.io.lock import LOCK_NAME, lock_folder

    with lock_folder(tmp_path, "study"):
        assert main(["report", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"hardpoint report: error: command line: DIR = '{tmp_path}': in use "
                          "by another hardpoint run: PID ")
    assert "(hardpoint study, since " in err and err.count("\n") == 0
    assert not (tmp_path / LOCK_NAME).exists()


def test_a_broken_setting_in_the_record_names_its_key(tmp_path: Path) -> None:
    import json

    record = StudyRecord(study.defaults(), (), (), 1.0, "now")
    doc = record.to_dict()
    doc["settings"]["population"] = "many"
    (tmp_path / "study.json").write_text(json.dumps(doc))
    with pytest.raises(InputError, match=r"study.json: settings.population = 'many': "
                                         r"must be a whole number"):
        StudyRecord.load(StudyFolder(tmp_path).record_file)


def test_the_study_record_refuses_a_setting_it_does_not_know(tmp_path: Path) -> None:
    import json

    doc = StudyRecord(study.defaults(), (), (), 1.0, "now").to_dict()
    doc["settings"]["drive"]["colour"] = "red"  # strict below the top too
    (tmp_path / "study.json").write_text(json.dumps(doc))
    with pytest.raises(InputError, match=r"study.json: settings.drive.colour = 'red': "
                                         r"unknown key"):
        StudyRecord.load(StudyFolder(tmp_path).record_file)
    doc["settings"]["drive"].pop("colour")
    doc["settings"]["variables"] = ["lca_outer.z", 3]  # str | tuple[str, ...]: neither
    (tmp_path / "study.json").write_text(json.dumps(doc))
    with pytest.raises(InputError, match=r"settings.variables = \['lca_outer.z', 3\]: "
                                         r"expected str \| tuple\[str, \.\.\.\]"):
        StudyRecord.load(StudyFolder(tmp_path).record_file)
