"""ADAMS/Car subsystem and assembly files (TeimOrbit text, ``.sub`` / ``.asy``).

What is read
------------
* ``[MDI_HEADER]`` ``FILE_TYPE`` must be ``'sub'`` or ``'asy'`` (another kind of ADAMS
  file, e.g. a ``'tir'`` tyre property file, is refused by name).
* ``[UNITS]``: ``LENGTH`` in mm, cm, meter, km, inch or foot (converted exactly to mm);
  ``ANGLE`` in deg/degrees or radians; ``FORCE`` must be a force unit ADAMS knows
  (hardpoint reads no forces, but an unknown one means we misread the file).
* ``[HARDPOINT]``: the table ``{hardpoint_name symmetry x_value y_value z_value}``.
  Names may be quoted, with trailing spaces, with ``hpl_``/``hpr_``/``hps_`` prefixes or in a
  variant spelling (see :data:`hardpoint.io.point_rows.NAME_VARIANTS`). ``symmetry`` is
  ``left/right`` (the row gives the left point, the right one is its mirror), ``left``,
  ``right`` or ``single`` (a single point: left if y <= 0, right if y > 0). The pair rules
  are those of :func:`hardpoint.io.point_rows.assemble`.
* ``[PARAMETER]``: ``camber_angle`` and ``toe_angle`` (the static alignment; ADAMS and
  hardpoint both count camber + = top outboard and toe + = toe-in).
* ``$`` lines are comments. Other blocks are skipped.

ADAMS/Car's vehicle frame is hardpoint's frame (x rearward, y right, z up), so coordinates
are only scaled to mm.

What is written
---------------
``[MDI_HEADER]``, ``[SUBSYSTEM_HEADER]`` (double-wishbone template), ``[UNITS]`` (mm, deg,
newton, kg, second), ``[HARDPOINT]`` with every point as a ``left/right`` pair, and
``[PARAMETER]`` with the static camber and toe. Numbers are the shortest decimals that read
back to the same doubles, so import after export gives the same corner exactly.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from decimal import Decimal

from hardpoint import __version__
from hardpoint.corner import Corner
from hardpoint.errors import InputError
from hardpoint.io.formats import FileData, Imported, build_corner
from hardpoint.io.point_rows import PointRow, assemble, normalise
from hardpoint.io.units import decimal_of, length_factor, mm_text, to_mm
from hardpoint.names import POINTS

FILE_TYPES = ("sub", "asy")
ANGLE_UNITS: dict[str, str] = {"deg": "deg", "degree": "deg", "degrees": "deg",
                               "rad": "rad", "radian": "rad", "radians": "rad"}
FORCE_UNITS = ("newton", "n", "kilonewton", "kn", "millinewton", "pound_force", "lbf",
               "kpound_force", "kilogram_force", "kgf", "ounce_force", "dyne")
LENGTH_UNITS_ADAMS = ("mm", "cm", "meter", "km", "inch", "foot")
HARDPOINT_COLUMNS = ("hardpoint_name", "symmetry", "x_value", "y_value", "z_value")
PARAMETER_COLUMNS = ("parameter_name", "symmetry", "type", "value")
SYMMETRIES = ("left/right", "left", "right", "single")
CAMBER_NAMES = ("camber_angle", "static_camber", "static_camber_angle", "camber")
TOE_NAMES = ("toe_angle", "static_toe", "static_toe_angle", "toe")

SINGLE_BLOCKS = ("MDI_HEADER", "UNITS", "PARAMETER")
"""Blocks read once: a second one (or a key given twice in one) is refused, not skipped."""

_TOKEN = re.compile(r"'[^']*'|\"[^\"]*\"|[^\s'\"]+")
_BLOCK = re.compile(r"^\[\s*([A-Za-z0-9_]+)\s*\]\s*$")


def _unquote(token: str) -> str:
    if len(token) >= 2 and token[0] == token[-1] and token[0] in "'\"":
        return token[1:-1]
    return token


@dataclass
class _Block:
    name: str
    line: int
    keys: dict[str, tuple[str, int]] = field(default_factory=dict)
    columns: tuple[str, ...] = ()
    columns_line: int = 0
    rows: list[tuple[list[str], int]] = field(default_factory=list)


def _blocks(text: str, source: str) -> list[_Block]:
    """Split TeimOrbit text into blocks with their ``KEY = value`` lines and table rows."""
    blocks: list[_Block] = []
    current: _Block | None = None
    in_subblock = False
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("$") or line.startswith("!"):
            continue
        match = _BLOCK.match(line)
        if match:
            current = _Block(match.group(1).upper(), number)
            blocks.append(current)
            in_subblock = False
            continue
        if current is None:
            raise InputError(f"{source}, line {number}", "text", line[:60],
                             "not an ADAMS/Car TeimOrbit file: text before the first [BLOCK] "
                             "(a TeimOrbit file starts with [MDI_HEADER])")
        if line.startswith("(") and line.endswith(")"):
            in_subblock = True  # e.g. (COMMENTS) inside [MDI_HEADER]: not a table of ours
            continue
        if line.startswith("{"):
            if not line.endswith("}"):
                raise InputError(f"{source}, line {number}", f"[{current.name}] table header",
                                 line, "a table header must be closed by '}'")
            if not in_subblock:
                current.columns = tuple(line[1:-1].split())
                current.columns_line = number
            continue
        if "=" in line and not line.startswith(("'", '"')) and not current.columns:
            key, _, value = line.partition("=")
            name = key.strip().upper()
            if name in current.keys and current.name in SINGLE_BLOCKS:
                raise InputError(f"{source}, line {number}", f"[{current.name}] {name}",
                                 value.strip(), f"given twice: also at line "
                                 f"{current.keys[name][1]}")
            current.keys[name] = (value.strip(), number)
            continue
        if in_subblock:
            continue
        if current.columns:
            tokens = _TOKEN.findall(line)
            comment = next((i for i, t in enumerate(tokens) if t.startswith("$")), None)
            current.rows.append((tokens[:comment], number))  # a trailing $ comment is dropped
        # other free text inside blocks we do not read is skipped
    return blocks


def _key(block: _Block | None, key: str) -> tuple[str, int] | None:
    if block is None or key not in block.keys:
        return None
    value, line = block.keys[key]
    return _unquote(value).strip(), line


def _units(blocks: dict[str, _Block], source: str, notes: list[str]
           ) -> tuple[Decimal, str, str]:
    """``(mm per length unit, angle unit, how lengths were read)`` of the ``[UNITS]`` block."""
    units = blocks.get("UNITS")
    if units is None:
        notes.append("no [UNITS] block: lengths read as mm and angles as deg (ADAMS defaults)")
        return Decimal(1), "deg", "lengths read as mm (the file has no [UNITS] block)"
    length = _key(units, "LENGTH")
    factor = Decimal(1)
    reading = "lengths read as mm ([UNITS] gives no LENGTH)"
    if length is not None:
        reading = (f"lengths read as {length[0]} ([UNITS] LENGTH = {length[0]!r}, "
                   f"line {length[1]})")
        found = length_factor(length[0])
        if found is None:
            raise InputError(f"{source}, line {length[1]}", "[UNITS] LENGTH", length[0],
                             f"unknown length unit (expected one of "
                             f"{', '.join(LENGTH_UNITS_ADAMS)})")
        factor = found
    angle_unit = "deg"
    angle = _key(units, "ANGLE")
    if angle is not None:
        if angle[0].lower() not in ANGLE_UNITS:
            raise InputError(f"{source}, line {angle[1]}", "[UNITS] ANGLE", angle[0],
                             "angle unit hardpoint cannot map (expected deg/degrees or "
                             "radians)")
        angle_unit = ANGLE_UNITS[angle[0].lower()]
    force = _key(units, "FORCE")
    if force is not None and force[0].lower() not in FORCE_UNITS:
        raise InputError(f"{source}, line {force[1]}", "[UNITS] FORCE", force[0],
                         f"force unit hardpoint cannot map (expected one of "
                         f"{', '.join(FORCE_UNITS)})")
    return factor, angle_unit, reading


def _table_rows(block: _Block, expected: tuple[str, ...], source: str
                ) -> list[tuple[list[str], int, str]]:
    """The rows of a table block, ``(tokens, line, where)``, once its column header and the
    number of values of every row are checked."""
    got = tuple(c.lower() for c in block.columns)
    if got[:len(expected)] != expected:
        raise InputError(f"{source}, line {block.columns_line or block.line}",
                         f"[{block.name}] columns", " ".join(block.columns) or "(none)",
                         f"expected {{{' '.join(expected)}}}")
    rows = []
    for tokens, line in block.rows:
        where = f"{source}, line {line}"
        if len(tokens) != len(expected):
            raise InputError(where, f"[{block.name}] row", " ".join(tokens),
                             f"expected {len(expected)} values ({' '.join(expected)}), "
                             f"got {len(tokens)}")
        rows.append((tokens, line, where))
    return rows


def _symmetry(token: str, where: str, name: str) -> str:
    sym = _unquote(token).strip().lower()
    if sym not in SYMMETRIES:
        raise InputError(where, f"[HARDPOINT] {name!r} symmetry", _unquote(token),
                         f"expected one of {', '.join(SYMMETRIES)}")
    return sym


def _number(token: str, where: str, key: str) -> Decimal:
    value = decimal_of(_unquote(token))
    if value is None:
        raise InputError(where, key, _unquote(token), "not a finite number")
    return value


def _hardpoint_rows(block: _Block, factor: Decimal, source: str) -> list[PointRow]:
    rows = []
    for tokens, line, where in _table_rows(block, HARDPOINT_COLUMNS, source):
        name = _unquote(tokens[0])
        sym = _symmetry(tokens[1], where, name.strip())
        xyz = tuple(to_mm(_number(t, where, f"[HARDPOINT] {name.strip()!r} {axis}_value"),
                          factor) for t, axis in zip(tokens[2:], "xyz", strict=True))
        side = {"left/right": "both", "left": "left", "right": "right"}.get(sym)
        if side is None:  # single: the sign of y says which side it is on
            side = "right" if xyz[1] > 0.0 else "left"
        rows.append(PointRow(name, side, xyz, f"line {line}"))  # type: ignore[arg-type]
    return rows


def _parameters(block: _Block | None, angle_unit: str, source: str, side: str | None,
                data: FileData) -> None:
    if block is None or not block.rows:
        return
    wanted = {**dict.fromkeys(CAMBER_NAMES, "static_camber_deg"),
              **dict.fromkeys(TOE_NAMES, "static_toe_deg")}
    take = side or "left"
    for tokens, _line, where in _table_rows(block, PARAMETER_COLUMNS, source):
        name = normalise(_unquote(tokens[0]))
        prefix = re.match(r"^pv([lrs])_", name)
        sym = _unquote(tokens[1]).strip().lower()
        if prefix:
            name = name[prefix.end():]
            sym = {"l": "left", "r": "right", "s": sym}[prefix.group(1)]
        if name not in wanted or sym not in ("left/right", "single", take):
            continue
        value = _number(tokens[3], where, f"[PARAMETER] {name!r} value")
        deg = float(value) if angle_unit == "deg" else math.degrees(float(value))
        key = wanted[name]
        data.wheel[key] = deg
        data.where[f"wheel.{key}"] = where


def parse(text: str, source: str = "<adams>", *, side: str | None = None,
          defaults: Corner | None = None, name: str | None = None,
          skip_checks: tuple[str, ...] = ()) -> Imported:
    """Read the corner of an ADAMS/Car subsystem or assembly file's text.

    Parameters
    ----------
    text : str
        TeimOrbit text.
    source : str
        The file, for messages.
    side : {"left", "right"} or None
        Which corner of an asymmetric subsystem to take (see
        :func:`hardpoint.io.point_rows.assemble`).
    defaults : Corner or None
        Wheel, vehicle and tyre data for what the file lacks.
    name : str or None
        Name of the corner (default: the file's stem).
    skip_checks : tuple of str
        Plausibility checks to switch off (see
        :func:`hardpoint.io.corner_file.check_read_points`).

    Raises
    ------
    InputError
        Naming the file, the line and the value, for every problem.
    """
    blocks_list = _blocks(text, source)
    blocks: dict[str, _Block] = {}
    for block in blocks_list:
        earlier = blocks.setdefault(block.name, block)
        if earlier is not block and block.name in SINGLE_BLOCKS:
            raise InputError(f"{source}, line {block.line}", f"[{block.name}]", None,
                             f"the block is given twice: also at line {earlier.line} "
                             "(which one holds the file's data?)")
    header = blocks.get("MDI_HEADER")
    if header is None:
        raise InputError(source, "[MDI_HEADER]", None,
                         "not an ADAMS/Car TeimOrbit file (no [MDI_HEADER] block)")
    file_type = _key(header, "FILE_TYPE")
    if file_type is None or file_type[0].lower() not in FILE_TYPES:
        where = f"{source}, line {file_type[1]}" if file_type else source
        raise InputError(where, "[MDI_HEADER] FILE_TYPE", file_type and file_type[0],
                         "not an ADAMS/Car subsystem or assembly file (FILE_TYPE must be "
                         "'sub' or 'asy'; property files such as 'tir' or 'spr' hold no "
                         "hardpoints)")
    notes: list[str] = []
    factor, angle_unit, reading = _units(blocks, source, notes)
    rows: list[PointRow] = []
    for block in blocks_list:
        if block.name == "HARDPOINT":
            rows += _hardpoint_rows(block, factor, source)
    if not rows:
        usage = [v for b in blocks_list if b.name == "SUBSYSTEM"
                 for k, v in b.keys.items() if k in ("USAGE", "FILE_NAME")]
        hint = (f"; the assembly uses {', '.join(_unquote(u) for u, _ in usage)}: import the "
                "suspension subsystem") if usage else ""
        raise InputError(source, "[HARDPOINT]", None, f"no hardpoints in the file{hint}")
    points, point_notes = assemble(rows, source, side, table="[HARDPOINT]")
    notes += point_notes
    data = FileData()
    _parameters(blocks.get("PARAMETER"), angle_unit, source, side, data)
    stem = name if name is not None else _stem(source)
    return build_corner(source, "adams", points, stem, data, defaults, notes,
                        skip_checks=skip_checks, reading=reading,
                        frame_hint="x forward (ISO) coordinates in an ADAMS/Car file "
                                   "(x rearward)")


def _stem(source: str) -> str:
    base = source.replace("\\", "/").rsplit("/", 1)[-1]
    return base.rsplit(".", 1)[0] if "." in base else base


def quoted(name: str) -> str:
    """Return ``name`` in TeimOrbit quotes."""
    return f"'{name}'"


def dumps(corner: Corner, file_type: str = "sub") -> str:
    """Return the TeimOrbit text of a double-wishbone subsystem holding ``corner``.

    Every point is written as a ``left/right`` pair (the left corner's value), in mm; the
    static camber and toe go to ``[PARAMETER]``. :func:`parse` reads it back exactly.
    """
    if file_type not in FILE_TYPES:
        raise ValueError(f"file_type must be one of {FILE_TYPES}")
    left = corner if corner.side == "left" else corner.mirrored()
    name = corner.name.replace("'", "")

    def rule(block: str) -> str:
        return "$" + "-" * (79 - len(block)) + block

    lines = [
        rule("MDI_HEADER"), "[MDI_HEADER]",
        f" FILE_TYPE     =  '{file_type}'",
        " FILE_VERSION  =  4.0",
        " FILE_FORMAT   =  'ASCII'",
        "(COMMENTS)",
        "{comment_string}",
        f"'double-wishbone corner {name}, written by hardpoint {__version__}'",
        rule("SUBSYSTEM_HEADER"), "[SUBSYSTEM_HEADER]",
        " TEMPLATE_NAME  =  'mdids://acar_shared/templates.tbl/_double_wishbone.tpl'",
        " MAJOR_ROLE  =  'suspension'",
        " MINOR_ROLE  =  'any'",
        rule("UNITS"), "[UNITS]",
        " LENGTH  =  'mm'",
        " ANGLE  =  'deg'",
        " FORCE  =  'newton'",
        " MASS  =  'kg'",
        " TIME  =  'second'",
        rule("HARDPOINT"), "[HARDPOINT]",
        "{hardpoint_name        symmetry       x_value        y_value        z_value}",
    ]
    for point, xyz in zip(POINTS, left.points, strict=True):
        values = "  ".join(f"{mm_text(float(c)):>13}" for c in xyz)
        lines.append(f"{quoted(point):<22}'left/right'  {values}")
    lines += [
        rule("PARAMETER"), "[PARAMETER]",
        "{parameter_name        symmetry       type           value}",
        f"{quoted('camber_angle'):<22}'left/right'  'real'  "
        f"{mm_text(left.wheel.static_camber_deg)}",
        f"{quoted('toe_angle'):<22}'left/right'  'real'  {mm_text(left.wheel.static_toe_deg)}",
    ]
    return "\n".join(lines) + "\n"
