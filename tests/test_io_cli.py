"""``hardpoint import`` / ``export``, corner files of other tools given straight to the other
commands, bad files as one line with exit status 2, and chosen.sub from the optimiser."""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

import numpy as np
import pytest

from hardpoint.cli import COMMANDS, main
from hardpoint.corner import Corner
from hardpoint.io import read_corner
from hardpoint.io.corner_file import load
from test_io_adams import ROVER_SUB, box_points, box_text


def run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(list(argv))
    return code, out.getvalue(), err.getvalue()


def test_registered() -> None:
    assert "import" in COMMANDS and "export" in COMMANDS


def test_import_subsystem_to_corner_file(rover: Corner, tmp_path: Path) -> None:
    sub = tmp_path / "front.sub"
    sub.write_text(ROVER_SUB)
    code, printed, notes = run("import", str(sub), "--to", str(tmp_path / "front.toml"),
                               "--preset", "lunar-rover")
    assert code == 0
    corner = load(tmp_path / "front.toml")
    assert np.array_equal(corner.points, rover.points)
    assert corner.wheel == rover.wheel and corner.vehicle == rover.vehicle
    assert corner.tyre == rover.tyre
    assert "lca_outer" in printed and "-750.011" in printed and "wrote" in printed
    assert "note: ignored 3 hardpoint(s)" in notes and "drive_shaft_inr" in notes
    assert "taken from 'lunar-rover'" in notes


def test_import_default_output_and_no_overwrite(tmp_path: Path) -> None:
    sub = tmp_path / "box.sub"
    sub.write_text(box_text())
    assert run("import", str(sub))[0] == 0
    assert np.array_equal(load(tmp_path / "box.toml").points, box_points())
    code, _, err = run("import", str(tmp_path / "box.toml"))
    assert code == 2 and "would overwrite" in err


RIGHT_BOX_CSV = """\
name,x,y,z
hpr_uca_front,0,8,16
hpr_uca_rear,16,8,16
hpr_uca_outer,8,24,16
hpr_lca_front,0,8,4
hpr_lca_rear,16,8,4
hpr_lca_outer,8,24,4
hpr_tierod_inner,12,8,10
hpr_tierod_outer,12,24,10
hpr_top_mount,8,12,22
hpr_lwr_strut_mount,8,18,4
hpr_wheel_center,8,28,10
"""


def test_import_table_with_units_and_side(tmp_path: Path) -> None:
    table = tmp_path / "box.csv"
    table.write_text(RIGHT_BOX_CSV)
    code, _, err = run("import", str(table), "--to", str(tmp_path / "b.toml"), "--units",
                       "inch")
    assert code == 2 and "--side right" in err
    code, _, err = run("import", str(table), "--to", str(tmp_path / "b.toml"), "--units",
                       "inch", "--side", "right")
    assert code == 0, err
    assert np.array_equal(load(tmp_path / "b.toml").points, box_points("inch"))


def test_export_then_commands_read_the_export(rover: Corner, tmp_path: Path) -> None:
    for suffix in (".sub", ".json", ".csv", ".xlsx"):
        path = tmp_path / f"rover{suffix}"
        code, printed, _ = run("export", "--preset", "lunar-rover", "--to", str(path))
        assert code == 0 and f"wrote {path}" in printed
        assert np.max(np.abs(read_corner(path).points - rover.points)) <= 1e-9
    code, _, _ = run("export", str(tmp_path / "rover.sub"), "--to", str(tmp_path / "x.dat"),
                     "--format", "chrono")
    assert code == 0 and '"Template": "DoubleWishbone"' in (tmp_path / "x.dat").read_text()


def test_sweep_reads_a_subsystem_directly(tmp_path: Path) -> None:
    assert run("presets", "--export", "lunar-rover", "--to", str(tmp_path / "lr.toml"))[0] == 0
    sub = tmp_path / "front.sub"
    sub.write_text(ROVER_SUB)
    travel = "--travel=-60:60:13"
    assert run("sweep", "--preset", "lunar-rover", travel, "--out", str(tmp_path / "a"))[0] == 0
    code, _, err = run("sweep", str(sub), "--vehicle", str(tmp_path / "lr.toml"), travel,
                       "--out", str(tmp_path / "b"))
    assert code == 0 and "note: ignored" in err
    assert (tmp_path / "a" / "sweep.csv").read_text() == (tmp_path / "b" / "sweep.csv").read_text()
    renamed = tmp_path / "front.txt"
    renamed.write_text(ROVER_SUB)
    code, _, err = run("sweep", str(renamed), travel, "--out", str(tmp_path / "c"))
    assert code == 2 and "unknown corner file type" in err
    assert run("sweep", str(renamed), "--format", "adams", travel, "--out",
               str(tmp_path / "c"))[0] == 0


@pytest.mark.parametrize(("text", "expected"), [
    (box_text().replace("'lca_rear' 'left/right' 16 -8 4", "'lca_rear' 'left/right' 16 -8 x"),
     "bad.sub, line 14: [HARDPOINT] 'lca_rear' z_value = 'x': not a finite number"),
    (box_text(length="parsec"), "bad.sub, line 5: [UNITS] LENGTH = 'parsec'"),
])
def test_bad_file_is_one_line_and_status_2(text: str, expected: str, tmp_path: Path) -> None:
    bad = tmp_path / "bad.sub"
    bad.write_text(text)
    for argv in (["import", str(bad)], ["sweep", str(bad)], ["export", str(bad), "--to",
                                                               str(tmp_path / "o.json")]):
        code, _, err = run(*argv)
        assert code == 2
        lines = err.strip().splitlines()
        assert len(lines) == 1 and expected.replace(str(bad), "") in lines[0]
        assert str(bad) in lines[0] and "Traceback" not in err


def test_optimize_writes_chosen_sub_beside_chosen_toml(tmp_path: Path) -> None:
    out = tmp_path / "opt"
    code, printed, _ = run("optimize", "--preset", "lunar-rover", "--travel=-120:120:25",
                           "--no-progress", "--pop", "8", "--gen", "2", "--out", str(out))
    assert code == 0 and str(out / "chosen.sub") in printed
    assert np.array_equal(read_corner(out / "chosen.sub").points,
                          load(out / "chosen.toml").points)


def test_import_and_export_refuse_to_overwrite_a_file_without_force(tmp_path: Path) -> None:
    sub = tmp_path / "box.sub"
    sub.write_text(box_text())
    out = tmp_path / "box.toml"
    out.write_text("# somebody's corner file\n")
    code, _, err = run("import", str(sub))
    assert code == 2
    assert "--to" in err and str(out) in err and "file exists" in err and "--force" in err
    assert out.read_text() == "# somebody's corner file\n"
    assert run("import", str(sub), "--force")[0] == 0
    assert np.array_equal(load(out).points, box_points())

    csv = tmp_path / "rover.csv"
    csv.write_text("keep me\n")
    code, _, err = run("export", "--preset", "lunar-rover", "--to", str(csv))
    assert code == 2 and str(csv) in err and "file exists" in err
    assert csv.read_text() == "keep me\n"
    assert run("export", "--preset", "lunar-rover", "--to", str(csv), "--force")[0] == 0
    assert "lca_outer" in csv.read_text()
