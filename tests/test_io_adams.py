"""ADAMS/Car TeimOrbit subsystem files: a hand-written subsystem of the reference corner, units,
name variants, the left/right rules, parameters, and one error per kind of bad file."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from hardpoint.corner import Corner
from hardpoint.errors import InputError
from hardpoint.io import corner_to_text, import_text, read_corner, write_corner
from hardpoint.kinematics.sweep import sweep
from hardpoint.names import POINTS

# The lunar-rover preset as a suspension engineer's subsystem file would hold it: padded
# quoted names, comments, hardpoints of other parts, a [PARAMETER] block.
ROVER_SUB = """\
$---------------------------------------------------------------------MDI_HEADER
[MDI_HEADER]
 FILE_TYPE     =  'sub'
 FILE_VERSION  =  5.0
 FILE_FORMAT   =  'ASCII'
(COMMENTS)
{comment_string}
'Lunar rover front suspension, left = right'
$--------------------------------------------------------------SUBSYSTEM_HEADER
[SUBSYSTEM_HEADER]
 TEMPLATE_NAME  =  '<acar_shared>/templates.tbl/_double_wishbone.tpl'
 MAJOR_ROLE  =  'suspension'
 MINOR_ROLE  =  'front'
 TIMESTAMP  =  '2019/05/13,20:47:31'
 HEADER_SIZE  =  9
$--------------------------------------------------------------------------UNITS
[UNITS]
 LENGTH  =  'mm'
 ANGLE  =  'deg'
 FORCE  =  'newton'
 MASS  =  'kg'
 TIME  =  'sec'
$----------------------------------------------------------------------HARDPOINT
[HARDPOINT]
{hardpoint_name                 symmetry         x_value      y_value      z_value}
'drive_shaft_inr             '  'left/right'      1767.457     -300.0       330.0
'global_part_reference       '  'single    '         0.0          0.0         0.0
'lca_front                   '  'left/right'      1567.33      -401.025     180.12
'lca_outer                   '  'left/right'      1767.25      -750.011     130.02
'lca_rear                    '  'left/right'      1967.12      -451.03      185.335
$ the spring/damper unit
'lwr_strut_mount             '  'left/right'      1767.55      -601.02      180.0
'subframe_front              '  'left/right'      1500.0       -350.0       200.0
'tierod_inner                '  'left/right'      1967.0       -400.0       330.0
'tierod_outer                '  'left/right'      1917.37      -750.0       330.0
'top_mount                   '  'left/right'      1807.356     -501.12      680.224
'uca_front                   '  'left/right'      1697.45      -450.25      555.1
'uca_outer                   '  'left/right'      1807.245     -675.35      555.1
'uca_rear                    '  'left/right'      2017.456     -490.12      560.0
'wheel_center                '  'left/right'      1767.457     -765.0       330.0
$----------------------------------------------------------------------PARAMETER
[PARAMETER]
{parameter_name                 symmetry         type        value}
'camber_angle                '  'left/right'     'real'      0.0
'kinematic_flag              '  'single    '     'integer'   0
'toe_angle                   '  'left/right'     'real'      0.0
"""

HEADER = """\
[MDI_HEADER]
FILE_TYPE = 'sub'
FILE_VERSION = 4.0
[UNITS]
LENGTH = '{length}'
ANGLE = '{angle}'
FORCE = '{force}'
[HARDPOINT]
{{hardpoint_name symmetry x_value y_value z_value}}
"""

# a box-shaped corner written in whole numbers of some length unit
BOX_ROWS = """\
'uca_front' 'left/right' 0 -8 16
'uca_rear' 'left/right' 16 -8 16
'uca_outer' 'left/right' 8 -24 16
'lca_front' 'left/right' 0 -8 4
'lca_rear' 'left/right' 16 -8 4
'lca_outer' 'left/right' 8 -24 4
'tierod_inner' 'left/right' 12 -8 10
'tierod_outer' 'left/right' 12 -24 10
'top_mount' 'left/right' 8 -12 22
'lwr_strut_mount' 'left/right' 8 -18 4
'wheel_center' 'left/right' 8 -28 10
"""
BOX = {"uca_front": (0, -8, 16), "uca_rear": (16, -8, 16), "uca_outer": (8, -24, 16),
       "lca_front": (0, -8, 4), "lca_rear": (16, -8, 4), "lca_outer": (8, -24, 4),
       "tierod_inner": (12, -8, 10), "tierod_outer": (12, -24, 10), "top_mount": (8, -12, 22),
       "lwr_strut_mount": (8, -18, 4), "wheel_center": (8, -28, 10)}
# what the whole numbers 4, 8, ... 28 are in mm, written out by hand per unit
MM_OF = {
    "inch": {4: 101.6, 8: 203.2, 10: 254.0, 12: 304.8, 16: 406.4, 18: 457.2, 22: 558.8,
             24: 609.6, 28: 711.2},
    "foot": {4: 1219.2, 8: 2438.4, 10: 3048.0, 12: 3657.6, 16: 4876.8, 18: 5486.4,
             22: 6705.6, 24: 7315.2, 28: 8534.4},
    "cm": {4: 40.0, 8: 80.0, 10: 100.0, 12: 120.0, 16: 160.0, 18: 180.0, 22: 220.0,
           24: 240.0, 28: 280.0},
    # km: the box is written in thousandths (0.004 km ...): whole km lie beyond ±100 m
    "km": {4: 4e3, 8: 8e3, 10: 1e4, 12: 1.2e4, 16: 1.6e4, 18: 1.8e4, 22: 2.2e4, 24: 2.4e4,
           28: 2.8e4},
    "mm": {k: float(k) for k in (4, 8, 10, 12, 16, 18, 22, 24, 28)},
}


def box_text(rows: str = BOX_ROWS, length: str = "mm", angle: str = "deg",
             force: str = "newton", extra: str = "") -> str:
    return HEADER.format(length=length, angle=angle, force=force) + rows + extra


def box_points(unit: str = "mm") -> np.ndarray:
    scale = MM_OF[unit]
    return np.array([[scale[abs(c)] * (1 if c > 0 else -1) if c else 0.0 for c in BOX[n]]
                     for n in POINTS])


def adams(text: str, **kw: object):
    return import_text(text, "adams", source="front.sub", **kw)  # type: ignore[arg-type]


def error(text: str, **kw: object) -> str:
    with pytest.raises(InputError) as info:
        adams(text, **kw)
    message = str(info.value)
    assert message.startswith("front.sub") and "\n" not in message
    return message


def test_reference_subsystem_is_the_preset(rover: Corner) -> None:
    imported = adams(ROVER_SUB, defaults=rover)
    corner = imported.corner
    assert np.array_equal(corner.points, rover.points)
    assert corner.wheel == rover.wheel and corner.vehicle == rover.vehicle
    assert corner.tyre == rover.tyre and corner.name == "front"
    ignored = next(n for n in imported.notes if n.startswith("ignored"))
    for name in ("drive_shaft_inr", "global_part_reference", "subframe_front"):
        assert name in ignored
    defaulted = next(n for n in imported.notes if "taken from 'lunar-rover'" in n)
    assert "wheel.loaded_radius_mm" in defaulted and "static_camber" not in defaulted


def test_sweep_of_the_imported_subsystem_is_the_presets(rover: Corner, tmp_path: Path) -> None:
    path = tmp_path / "rover_front.sub"
    path.write_text(ROVER_SUB)
    corner = read_corner(path, defaults=rover)
    travel = np.linspace(-120.0, 120.0, 241)
    pd.testing.assert_frame_equal(sweep(corner, travel).to_pandas(),
                                  sweep(rover, travel).to_pandas(), check_exact=True)


def test_without_defaults_the_generic_data_are_named() -> None:
    notes = adams(ROVER_SUB).notes
    assert any("hardpoint's generic defaults" in n and "--vehicle" in n for n in notes)


KM_ROWS = re.sub(r"(?<=\s)(-?)(\d+)(?=\s|$)",
                 lambda m: f"{m.group(1)}{int(m.group(2)) / 1000!r}", BOX_ROWS, flags=re.M)
"""The box in thousandths of a km (0.004 km = 4000 mm)."""


@pytest.mark.parametrize("unit", ["mm", "cm", "km", "inch", "foot"])
def test_length_units_convert_exactly(unit: str) -> None:
    rows = KM_ROWS if unit == "km" else BOX_ROWS
    # a box 3 ft or 28 m across is no vehicle's corner: the size check is switched off
    skip = ("size",) if unit in ("km", "foot") else ()
    corner = adams(box_text(rows, length=unit), skip_checks=skip).corner
    assert np.array_equal(corner.points, box_points(unit))
    if skip:
        assert "did you give inches" in error(box_text(rows, length=unit))


def test_whole_km_lie_beyond_the_coordinate_bound() -> None:
    message = error(box_text(length="km"))
    assert "within ±100000 mm" in message and "LENGTH = 'km'" in message


def test_metres() -> None:
    rows = """\
'uca_front' 'left/right' 1.69745 -0.45025 0.5551
'uca_rear' 'left/right' 2.017456 -0.49012 0.560
'uca_outer' 'left/right' 1.807245 -0.67535 0.5551
'lca_front' 'left/right' 1.56733 -0.401025 0.18012
'lca_rear' 'left/right' 1.96712 -0.45103 0.185335
'lca_outer' 'left/right' 1.76725 -0.750011 0.13002
'tierod_inner' 'left/right' 1.967 -0.4 0.33
'tierod_outer' 'left/right' 1.91737 -0.75 0.33
'top_mount' 'left/right' 1.807356 -0.50112 0.680224
'lwr_strut_mount' 'left/right' 1.76755 -0.60102 0.18
'wheel_center' 'left/right' 1.767457 -0.765 0.33
"""
    from hardpoint.io.corner_file import load_preset

    assert np.array_equal(adams(box_text(rows, length="meter")).corner.points,
                          load_preset("lunar-rover").points)


def test_name_variants_and_prefixes() -> None:
    rows = (BOX_ROWS.replace("'top_mount'", "'hpl_spring_upper   '")
            .replace("'lwr_strut_mount'", "'strut_lower'")
            .replace("'wheel_center'", "'hpl_wheel_centre'")
            .replace("'tierod_inner'", "'Tie-Rod Inner'")
            .replace("'uca_outer' 'left/right'", "'hpl_uca_outer' 'left'"))
    assert np.array_equal(adams(box_text(rows)).corner.points, box_points())


def test_scientific_notation_unquoted_symmetry_trailing_comment() -> None:
    rows = BOX_ROWS.replace("'uca_rear' 'left/right' 16 -8 16",
                            "uca_rear left/right 1.6E+01 -8.0e0 16.000  $ moved 2019")
    assert np.array_equal(adams(box_text(rows)).corner.points, box_points())


def _right(row: str) -> str:
    name, _, x, y, z = row.split()
    return f"{name} 'right' {x} {-float(y)} {z}"


def test_symmetric_left_and_right_rows_give_the_left_point() -> None:
    rows = BOX_ROWS.replace("'left/right'", "'left'") + "\n".join(
        _right(r) for r in BOX_ROWS.splitlines()) + "\n"
    assert np.array_equal(adams(box_text(rows)).corner.points, box_points())


def test_a_right_only_point_is_mirrored() -> None:
    lines = BOX_ROWS.splitlines()
    lines[2] = _right(lines[2])  # uca_outer given for the right side only, y > 0
    imported = adams(box_text("\n".join(lines) + "\n"))
    assert np.array_equal(imported.corner.points, box_points())
    assert any("mirrored" in n and "uca_outer" in n for n in imported.notes)


def test_single_points_take_their_side_from_y() -> None:
    lines = BOX_ROWS.splitlines()
    lines[6] = "'tierod_inner' 'single' 12 8 10"  # y > 0: a right point, mirrored
    lines[7] = "'tierod_outer' 'single' 12 -24 10"
    assert np.array_equal(adams(box_text("\n".join(lines) + "\n")).corner.points, box_points())


def test_right_corner_only_needs_side_right() -> None:
    rows = "\n".join(_right(r) for r in BOX_ROWS.splitlines()) + "\n"
    message = error(box_text(rows))
    assert "right side only" in message and "--side right" in message
    corner = adams(box_text(rows), side="right").corner
    assert np.array_equal(corner.points, box_points())


def test_asymmetric_pair_needs_side() -> None:
    lines = BOX_ROWS.replace("'left/right'", "'left'").splitlines()
    right = [_right(r) for r in BOX_ROWS.splitlines()]
    right[5] = "'lca_outer' 'right' 8 25 4"  # the right ball joint 1 unit further out
    text = box_text("\n".join(lines + right) + "\n")
    message = error(text)
    assert message.startswith("front.sub, line 26:")  # the right row of the asymmetric pair
    assert "lca_outer" in message and "--side" in message and "line 15" in message
    left = adams(text, side="left").corner
    assert np.array_equal(left.points, box_points())
    taken = adams(text, side="right").corner.points
    expected = box_points()
    expected[POINTS.index("lca_outer")] = [8.0, -25.0, 4.0]
    assert np.array_equal(taken, expected)


def test_static_camber_and_toe_are_read() -> None:
    extra = """[PARAMETER]
{parameter_name symmetry type value}
'camber_angle' 'left/right' 'real' -1.25
'toe_angle' 'left/right' 'real' 0.5
"""
    wheel = adams(box_text(extra=extra)).corner.wheel
    assert (wheel.static_camber_deg, wheel.static_toe_deg) == (-1.25, 0.5)
    in_radians = extra.replace("-1.25", "-0.01").replace("0.5", "0.02")
    wheel = adams(box_text(angle="radians", extra=in_radians)).corner.wheel
    assert wheel.static_camber_deg == pytest.approx(-0.01 * 180 / np.pi, rel=1e-15)
    assert wheel.static_toe_deg == pytest.approx(0.02 * 180 / np.pi, rel=1e-15)


def test_export_is_a_subsystem_that_reads_back(rover: Corner, tmp_path: Path) -> None:
    corner = rover.moved({"lca_outer.z": 128.8}, name="rover")
    text = corner_to_text(corner, "adams")
    for block in ("[MDI_HEADER]", "[UNITS]", "[HARDPOINT]", "[PARAMETER]"):
        assert block in text
    assert "FILE_TYPE     =  'sub'" in text and "LENGTH  =  'mm'" in text
    rows = [line.split() for line in text.splitlines()]
    assert ["'lca_outer'", "'left/right'", "1767.25", "-750.011", "128.8"] in rows
    assert ["'camber_angle'", "'left/right'", "'real'", "0.0"] in rows
    path = write_corner(corner, tmp_path / "rover.sub")
    again = read_corner(path, defaults=corner)
    assert np.array_equal(again.points, corner.points) and again.wheel == corner.wheel
    assert "FILE_TYPE     =  'asy'" in Path(write_corner(corner, tmp_path / "a.asy")).read_text()


# ---- one error per kind of bad file ------------------------------------------------------

def test_missing_hardpoint_is_named() -> None:
    rows = "\n".join(r for r in BOX_ROWS.splitlines() if "lca_rear" not in r) + "\n"
    message = error(box_text(rows))
    assert "lca_rear" in message and "missing" in message and "lca_back" in message


@pytest.mark.parametrize(("key", "value"), [("length", "furlong"), ("angle", "grad"),
                                            ("force", "poundal")])
def test_unknown_units_are_refused(key: str, value: str) -> None:
    message = error(box_text(**{key: value}))
    assert f"[UNITS] {key.upper()} = '{value}'" in message
    assert message.startswith(f"front.sub, line {4 + ('length', 'angle', 'force').index(key) + 1}")


@pytest.mark.parametrize(("row", "value", "problem"), [
    ("'lca_rear' 'left/right' 16 -8", "'lca_rear' 'left/right' 16 -8", "expected 5 values"),
    ("'lca_rear' 'left/right' 16 -8 four", "four", "not a finite number"),
    ("'lca_rear' 'left/right' 16 nan 4", "nan", "not a finite number"),
    ("'lca_rear' 'both' 16 -8 4", "both", "expected one of"),
])
def test_malformed_row(row: str, value: str, problem: str) -> None:
    rows = BOX_ROWS.replace("'lca_rear' 'left/right' 16 -8 4", row)
    message = error(box_text(rows))
    assert message.startswith("front.sub, line 14:") and repr(value) in message
    assert problem in message


def test_duplicated_name() -> None:
    rows = BOX_ROWS + "'spring_upper' 'left/right' 8 -12 23\n"
    message = error(box_text(rows))
    assert message.startswith("front.sub, line 21:")
    assert "top_mount" in message and "twice" in message
    assert "at line 18" in message


def test_bad_table_header() -> None:
    text = box_text().replace("{hardpoint_name symmetry x_value y_value z_value}",
                              "{hardpoint_name x_value y_value z_value}")
    assert "expected {hardpoint_name symmetry" in error(text)


def test_geometry_that_cannot_be_a_left_corner() -> None:
    rows = BOX_ROWS.replace("'uca_rear' 'left/right' 16 -8 16", "'uca_rear' 'left/right' 0 -8 16")
    assert "zero-length pivot axis" in error(box_text(rows))


@pytest.mark.parametrize(("text", "expected"), [
    ("[MDI_HEADER]\nFILE_TYPE = 'tir'\nFILE_VERSION = 3.0\n[UNITS]\nLENGTH = 'meter'\n",
     "FILE_TYPE = 'tir': not an ADAMS/Car subsystem"),
    ('template = "double_wishbone"\n[points]\n', "not an ADAMS/Car TeimOrbit file"),
    ("[UNITS]\nLENGTH = 'mm'\n", "no [MDI_HEADER]"),
    ("[MDI_HEADER]\nFILE_TYPE = 'asy'\n[SUBSYSTEM]\nUSAGE = '<VF>/subsystems.tbl/front.sub'\n",
     "the assembly uses <VF>/subsystems.tbl/front.sub"),
    ("[MDI_HEADER]\nFILE_TYPE = 'asy'\n[HARDPOINT]\n{hardpoint_name symmetry x_value y_value "
     "z_value}\n'global_part_reference ' 'single ' 0.0 0.0 0.0\n",
     "[HARDPOINT] = 'global_part_reference': none of the hardpoints of a double-wishbone"),
])
def test_a_file_of_another_kind(text: str, expected: str) -> None:
    assert expected in error(text)
