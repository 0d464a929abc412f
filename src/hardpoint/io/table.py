"""Plain hardpoint tables: CSV text and the first sheet of an XLSX workbook.

One row per point, a header row with the columns ``name``, ``x``, ``y``, ``z`` (any order,
any case; other columns are ignored with a note). Coordinates are in hardpoint's frame
(ADAMS/Car: x rearward, y right, z up). The length unit comes from the header, written as
``x_mm``, ``x [mm]``, ``x (m)`` or ``x/in`` (the same unit on all three columns), or from
``units=`` (``--units``); with neither, mm (and a note says so). Names follow the same rules
as ADAMS hardpoints (variants, ``hpl_``/``hpr_`` prefixes for the side; no prefix = left
corner), see :func:`hardpoint.io.point_rows.assemble`. Lines starting with ``#`` and empty
lines are skipped.

The writers give ``name,x_mm,y_mm,z_mm`` with our point names; the CSV numbers are the
shortest decimals that read back to the same doubles. XLSX cells are numbers written with 16
significant digits (openpyxl's writer), so an XLSX round trip is exact to 1e-16 relative
(1e-13 mm for coordinates under 1 m), not bit for bit.
"""

from __future__ import annotations

import csv
import io
import re
from collections.abc import Iterable, Sequence
from decimal import Decimal

from hardpoint.corner import Corner
from hardpoint.errors import InputError
from hardpoint.io.formats import FileData, Imported, build_corner
from hardpoint.io.point_rows import PointRow, assemble, split_name
from hardpoint.io.units import MM_PER_UNIT, decimal_of, length_factor, mm_text, to_mm
from hardpoint.names import POINTS

_COLUMN = re.compile(r"^\s*([xyz])\s*(?:[\[(]\s*([A-Za-z]+)\s*[\])]|[_/ ]\s*([A-Za-z]+))?\s*$",
                     re.IGNORECASE)
NAME_COLUMNS = ("name", "point", "hardpoint", "hardpoint_name")


_Header = tuple[int, dict[str, int], Decimal, list[str], str]
"""Name column, axis columns, mm per unit, notes, how lengths are read."""


def _header(cells: Sequence[str], where: str, source: str,
            units: str | None) -> _Header:
    names = [str(c).strip() for c in cells]
    name_col = next((i for i, c in enumerate(names) if c.lower() in NAME_COLUMNS), None)
    axes: dict[str, int] = {}
    header_units: dict[str, str] = {}
    ignored: list[str] = []
    for i, cell in enumerate(names):
        if i == name_col:
            continue
        match = _COLUMN.match(cell)
        if match is None or match.group(1).lower() in axes:
            if cell:
                ignored.append(cell)
            continue
        axis = match.group(1).lower()
        axes[axis] = i
        unit = match.group(2) or match.group(3)
        if unit:
            header_units[axis] = unit
    if name_col is None or set(axes) != {"x", "y", "z"}:
        raise InputError(f"{source}, {where}", "header", ",".join(names)[:80],
                         "not a hardpoint table: the first row must name the columns name, x, "
                         "y, z (units as x_mm, 'x [m]', ...)")
    notes = [f"ignored column(s) {', '.join(ignored)}"] if ignored else []
    found = set(header_units.values())
    if len(found) > 1 or (found and len(header_units) < 3):
        raise InputError(f"{source}, {where}", "header units", ",".join(names)[:80],
                         "give the same unit on x, y and z (or on none of them)")
    unit = found.pop() if found else None
    if unit is not None and units is not None and length_factor(unit) != length_factor(units):
        raise InputError(f"{source}, {where}", "header units", unit,
                         f"the header's unit contradicts --units {units}")
    origin = f"the header's unit, {where}" if unit else "--units"
    unit = unit or units
    if unit is None:
        notes.append("no unit in the header and no --units: coordinates read as mm")
        unit, origin = "mm", "no unit in the header or --units"
    reading = f"lengths read as {unit!r} ({origin})"
    factor = length_factor(unit)
    if factor is None:
        raise InputError(f"{source}, {where}" if units is None or found else source,
                         "units", unit,
                         f"unknown length unit (expected one of {', '.join(MM_PER_UNIT)})")
    return name_col, axes, factor, notes, reading


def _rows(records: Iterable[tuple[str, Sequence[object]]], source: str, units: str | None,
          side: str | None, defaults: Corner | None, name: str, fmt: str,
          skip_checks: tuple[str, ...] = ()) -> Imported:
    header: _Header | None = None
    rows: list[PointRow] = []
    notes: list[str] = []
    for where, cells in records:
        texts = ["" if c is None else str(c) for c in cells]
        if not any(t.strip() for t in texts) or texts[0].lstrip().startswith("#"):
            continue
        if header is None:
            header = _header(texts, where, source, units)
            notes += header[3]
            continue
        name_col, axes, factor, _, _ = header
        at = f"{source}, {where}"
        width = max(name_col, *axes.values()) + 1
        if len(texts) < width:
            raise InputError(at, "row", ",".join(texts), f"expected {width} columns, got "
                             f"{len(texts)}")
        raw = texts[name_col].strip()
        if not raw:
            raise InputError(at, "name", raw, "empty point name")
        xyz = []
        for axis in "xyz":
            cell = cells[axes[axis]]
            text = repr(float(cell)) if isinstance(cell, float) else str(cell)
            value = decimal_of(text) if not isinstance(cell, bool) else None
            if value is None:
                raise InputError(at, f"{raw} {axis}", texts[axes[axis]], "not a finite number")
            xyz.append(to_mm(value, factor))
        row_side = split_name(raw)[1] or "left"
        rows.append(PointRow(raw, row_side, (xyz[0], xyz[1], xyz[2]), where))
    if header is None:
        raise InputError(source, "header", None, "empty table: no header row name,x,y,z")
    points, point_notes = assemble(rows, source, side, table="table")
    return build_corner(source, fmt, points, name, FileData(), defaults, notes + point_notes,
                        skip_checks=skip_checks, reading=header[4],
                        frame_hint="x forward (ISO) coordinates in a table of hardpoint's frame "
                                   "(x rearward)")


def parse_csv(text: str, source: str = "<csv>", *, side: str | None = None,
              defaults: Corner | None = None, units: str | None = None,
              name: str = "corner", skip_checks: tuple[str, ...] = ()) -> Imported:
    """Read the corner of a CSV hardpoint table (see the module notes).

    ``skip_checks`` names plausibility checks to switch off (see
    :func:`hardpoint.io.corner_file.check_read_points`).

    Raises
    ------
    InputError
        Naming the file, the line and the value.
    """
    try:
        dialect: type[csv.Dialect] | csv.Dialect = csv.Sniffer().sniff(
            text[:2048], delimiters=",;\t")
    except csv.Error:
        dialect = csv.excel
    reader = csv.reader(io.StringIO(text), dialect)
    records: list[tuple[str, Sequence[object]]] = []
    try:
        for row in reader:
            if len(records) >= MAX_TABLE_ROWS:
                raise _too_many_rows(source)
            records.append((f"line {reader.line_num}", row))
    except csv.Error as exc:
        raise InputError(f"{source}, line {reader.line_num}", "CSV", text.splitlines()[
            min(reader.line_num, len(text.splitlines())) - 1][:60], f"not CSV ({exc})") from None
    return _rows(records, source, units, side, defaults, name, "csv", skip_checks)


MAX_TABLE_ROWS = 10_000
"""Most rows read from a table (CSV or sheet, empty rows included): a corner needs tens."""

MAX_XLSX_PART_BYTES = 16 * 1024 * 1024
"""Largest unpacked size of one part (member) of an XLSX workbook: 16 MB, a hundred times
a sheet of :data:`MAX_TABLE_ROWS` rows; a larger part is a decompression bomb."""

MAX_XLSX_BYTES = 64 * 1024 * 1024
"""Largest unpacked size of all the parts of an XLSX workbook together."""

_ENTITY_MARKS = tuple(mark.encode(codec) for mark in ("<!DOCTYPE", "<!ENTITY")
                      for codec in ("ascii", "utf-16-le", "utf-16-be"))


def _too_many_rows(source: str) -> InputError:
    return InputError(source, "rows", f"more than {MAX_TABLE_ROWS:,} rows",
                      "a corner table has tens of rows; the table is refused (see "
                      "docs/limits.md)")


def _check_xlsx_parts(data: bytes, source: str) -> None:
    """Refuse a workbook whose parts unpack to more than :data:`MAX_XLSX_PART_BYTES` each
    (or :data:`MAX_XLSX_BYTES` together), before anything is unpacked, or whose XML declares
    a document type or entities (which a workbook never needs, and which expand)."""
    import zipfile
    import zlib

    try:
        with zipfile.ZipFile(io.BytesIO(data)) as archive:
            members = archive.infolist()
            total = 0
            for member in members:
                total += member.file_size
                if member.file_size > MAX_XLSX_PART_BYTES or total > MAX_XLSX_BYTES:
                    most = (MAX_XLSX_PART_BYTES if member.file_size > MAX_XLSX_PART_BYTES
                            else MAX_XLSX_BYTES) // (1024 * 1024)
                    raise InputError(source, "xlsx part", member.filename,
                                     f"unpacks to {member.file_size / 1e6:.1f} MB; a hardpoint "
                                     f"table is at most {most} MB unpacked (a decompression "
                                     "bomb?)")
            for member in members:
                if not member.filename.lower().endswith((".xml", ".rels")):
                    continue
                with archive.open(member) as part:
                    head = part.read(MAX_XLSX_PART_BYTES)
                if any(mark in head for mark in _ENTITY_MARKS):
                    raise InputError(source, "xlsx part", member.filename,
                                     "declares a document type or XML entities (<!DOCTYPE, "
                                     "<!ENTITY); a workbook never needs them: refused")
    except (zipfile.BadZipFile, zipfile.LargeZipFile, zlib.error, OSError, EOFError,
            NotImplementedError) as exc:
        raise InputError(source, "<file>", source, f"not an XLSX workbook ({exc})") from None


def parse_xlsx(data: bytes, source: str = "<xlsx>", *, side: str | None = None,
               defaults: Corner | None = None, units: str | None = None,
               name: str = "corner", skip_checks: tuple[str, ...] = ()) -> Imported:
    """Read the corner of the first sheet of an XLSX workbook (see the module notes and
    :func:`parse_csv`).

    The workbook's parts are checked before openpyxl reads them (unpacked sizes, no XML
    entities), at most :data:`MAX_TABLE_ROWS` rows are read, and whatever openpyxl cannot
    read, while opening the workbook or its rows, is an :class:`InputError`.
    """
    import zipfile
    import zlib
    from xml.etree.ElementTree import ParseError

    import openpyxl

    _check_xlsx_parts(data, source)
    unreadable = (zipfile.BadZipFile, KeyError, OSError, ValueError, ParseError, IndexError,
                  TypeError, AttributeError, EOFError, zlib.error)
    try:
        book = openpyxl.load_workbook(io.BytesIO(data), read_only=True, data_only=True)
    except unreadable as exc:
        raise InputError(source, "<file>", source,
                         f"not an XLSX workbook ({type(exc).__name__}: {exc})") from None
    records: list[tuple[str, list[object]]] = []
    try:
        if not book.worksheets:
            raise InputError(source, "<file>", source,
                             "the workbook has no worksheet (the table must be in the first "
                             "sheet)")
        sheet = book.worksheets[0]
        title = str(sheet.title)
        if hasattr(sheet, "reset_dimensions"):  # rows as stored, not padded to a claimed size
            sheet.reset_dimensions()
        rows = sheet.iter_rows(values_only=True)
        while True:
            where = f"sheet {title!r} row {len(records) + 1}"
            try:
                row = next(rows, None)
            except ParseError as exc:
                raise InputError(f"{source}, {where}", "sheet XML", title,
                                 f"not an XLSX workbook (broken sheet XML: {exc})") from None
            except ValueError as exc:  # openpyxl casts <v> text to a number
                raise InputError(f"{source}, {where}", "cell", str(exc)[-40:],
                                 "a numeric cell is not a finite number") from None
            except unreadable as exc:
                raise InputError(f"{source}, {where}", "sheet", title,
                                 f"not an XLSX workbook ({type(exc).__name__}: {exc})"
                                 ) from None
            if row is None:
                break
            if len(records) >= MAX_TABLE_ROWS:
                raise _too_many_rows(source)
            records.append((where, list(row)))
    finally:
        book.close()
    if any(c is None for _, cells in records for c in cells[:4]):
        _check_formulas(data, source, title)
    return _rows(records, source, units, side, defaults, name, "xlsx", skip_checks)


def _check_formulas(data: bytes, source: str, title: str) -> None:
    """Refuse a cell holding a formula without a cached value (a workbook written by a
    program that computes no formulas), naming the cell: its value would be read as empty."""
    import openpyxl

    with_formulas = openpyxl.load_workbook(io.BytesIO(data), read_only=True, data_only=False)
    values = openpyxl.load_workbook(io.BytesIO(data), read_only=True, data_only=True)
    try:
        for n, (f_row, v_row) in enumerate(zip(with_formulas.worksheets[0].iter_rows(),
                                               values.worksheets[0].iter_rows(), strict=False)):
            if n >= MAX_TABLE_ROWS:
                break
            for f_cell, v_cell in zip(f_row, v_row, strict=False):
                formula = getattr(f_cell, "value", None)
                if isinstance(formula, str) and formula.startswith("=") \
                        and getattr(v_cell, "value", None) is None:
                    cell = getattr(f_cell, "coordinate", "?")
                    raise InputError(f"{source}, sheet {title!r} cell {cell}", "cell",
                                     formula[:40], "a formula without a computed value "
                                     "(the program that wrote the workbook computes no "
                                     "formulas): open and save it in a spreadsheet program, "
                                     "or type the number")
    finally:
        with_formulas.close()
        values.close()


def dumps_csv(corner: Corner) -> str:
    """Return the CSV table ``name,x_mm,y_mm,z_mm`` of the left corner's points."""
    left = corner if corner.side == "left" else corner.mirrored()
    lines = ["name,x_mm,y_mm,z_mm"]
    for point, xyz in zip(POINTS, left.points, strict=True):
        lines.append(",".join([point, *(mm_text(float(c)) for c in xyz)]))
    return "\n".join(lines) + "\n"


def xlsx_bytes(corner: Corner) -> bytes:
    """Return an XLSX workbook with the table ``name,x_mm,y_mm,z_mm`` in its first sheet."""
    import openpyxl

    left = corner if corner.side == "left" else corner.mirrored()
    book = openpyxl.Workbook()
    sheet = book.active
    assert sheet is not None
    sheet.title = "hardpoints"
    sheet.append(["name", "x_mm", "y_mm", "z_mm"])
    for point, xyz in zip(POINTS, left.points, strict=True):
        sheet.append([point, *(float(c) for c in xyz)])
    buffer = io.BytesIO()
    book.save(buffer)
    return buffer.getvalue()
