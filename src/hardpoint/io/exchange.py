"""Reading and writing a corner in any of the formats of :mod:`hardpoint.io` (the
implementation behind its public API)."""


from __future__ import annotations

import os
from pathlib import Path

from hardpoint.corner import Corner
from hardpoint.errors import InputError
from hardpoint.io import adams, chrono, table
from hardpoint.io import corner_file as _corner_file
from hardpoint.io.checks import check_input_file, check_name
from hardpoint.io.files import (
    loads_toml,
    not_utf8,
    read_toml,
    utf16_name,
    write_bytes,
    write_text,
)
from hardpoint.io.formats import FORMAT_DESCRIPTIONS, FORMATS, TEXT_FORMATS, Imported, format_of

__all__ = [
    "FORMATS", "FORMAT_DESCRIPTIONS", "TEXT_FORMATS", "Imported", "corner_from_bytes",
    "corner_from_text", "corner_to_bytes", "corner_to_text", "format_of", "import_bytes",
    "import_corner", "import_text", "read_corner", "write_beside", "write_corner",
]


LEGACY_TEXT_FORMATS = ("adams", "csv")
"""Text formats also read as Latin-1 when they are not UTF-8."""


def _name_of(source: str) -> str:
    """The corner's name from the file's name, checked as a name in a file is (no control
    characters such as a newline, at most :data:`~hardpoint.io.checks.MAX_NAME_LENGTH`)."""
    if not source or source.startswith("<"):
        return "corner"
    return check_name(source, "name (the file's name)", Path(source).stem)


def _check_format(format: str, source: str) -> str:
    name = format.strip().lower() if isinstance(format, str) else format
    if name not in FORMATS:
        raise InputError(source, "format", format,
                         f"unknown format (expected one of {', '.join(FORMATS)})")
    return name


def import_text(text: str, format: str, *, source: str = "<upload>", side: str | None = None,
                defaults: Corner | None = None, units: str | None = None,
                skip_checks: tuple[str, ...] = ()) -> Imported:
    """Read a corner from the text of a file in ``format`` (any of :data:`TEXT_FORMATS`).

    Parameters
    ----------
    text : str
        The file's content.
    format : str
        ``"toml"``, ``"adams"``, ``"chrono"`` or ``"csv"``.
    source : str
        The file's name, for messages and the corner's name.
    side : {"left", "right"} or None
        Which corner of an asymmetric file to take (not for TOML: always the left corner).
    defaults : Corner or None
        Wheel, vehicle and tyre data for what the file lacks (not for TOML).
    units : str or None
        Length unit of a CSV table whose header does not give one.
    skip_checks : tuple of str
        Plausibility checks (``"frame"``, ``"size"``) to switch off for an unusual design;
        every format is checked like a corner file otherwise (see
        :func:`hardpoint.io.corner_file.check_read_points`).

    Raises
    ------
    InputError
        Naming the file, the line and the value.
    """
    fmt = _check_format(format, source)
    text = text.removeprefix("\ufeff")  # a byte-order mark, as spreadsheets write
    if fmt == "toml":
        data = loads_toml(text, source)
        return Imported(_corner_file.parse(data, source, skip_checks), "toml")
    if fmt == "adams":
        return adams.parse(text, source, side=side, defaults=defaults, name=_name_of(source),
                           skip_checks=skip_checks)
    if fmt == "chrono":
        return chrono.parse(text, source, defaults=defaults, name=_name_of(source),
                            skip_checks=skip_checks)
    if fmt == "csv":
        return table.parse_csv(text, source, side=side, defaults=defaults, units=units,
                               name=_name_of(source), skip_checks=skip_checks)
    raise InputError(source, "format", fmt, "is binary: use import_bytes")


def import_bytes(data: bytes, format: str, *, source: str = "<upload>",
                 side: str | None = None, defaults: Corner | None = None,
                 units: str | None = None, skip_checks: tuple[str, ...] = ()) -> Imported:
    """Read a corner from a file's bytes in any of :data:`FORMATS` (see :func:`import_text`)."""
    fmt = _check_format(format, source)
    if fmt == "xlsx":
        return table.parse_xlsx(data, source, side=side, defaults=defaults, units=units,
                                name=_name_of(source), skip_checks=skip_checks)
    if utf16_name(data) is not None:  # UTF-16 without a byte-order mark decodes as UTF-8
        raise not_utf8(source, data)
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError:
        if fmt not in LEGACY_TEXT_FORMATS:
            raise not_utf8(source, data) from None
        text = data.decode("latin-1")  # older ADAMS files and spreadsheet CSV exports
    return import_text(text, fmt, source=source, side=side, defaults=defaults, units=units,
                       skip_checks=skip_checks)


def import_corner(path: str | os.PathLike[str], *, format: str | None = None,
                  side: str | None = None, defaults: Corner | None = None,
                  units: str | None = None, skip_checks: tuple[str, ...] = ()) -> Imported:
    """Read a corner file of any of :data:`FORMATS` with the reader's notes.

    The format comes from ``format`` or from the extension (:data:`FORMATS`). See
    :func:`import_text` for the other parameters.
    """
    check_input_file(path)  # a folder or a pipe is named as such, whatever its name
    fmt = format_of(path, format)
    source = str(path)
    if fmt == "toml":  # hardpoint's own reader
        document = read_toml(path)
        corner = _corner_file.parse(document, source, skip_checks)
        left_out = _corner_file.defaulted(document)
        notes = (f"not in the file, hardpoint's defaults used: {', '.join(left_out)}",) \
            if left_out else ()
        return Imported(corner, "toml", notes)
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        raise InputError(source, "<file>", source, f"cannot read: {exc.strerror}") from None
    return import_bytes(data, fmt, source=source, side=side, defaults=defaults, units=units,
                        skip_checks=skip_checks)


def read_corner(path: str | os.PathLike[str], *, format: str | None = None,
                side: str | None = None, defaults: Corner | None = None,
                units: str | None = None, skip_checks: tuple[str, ...] = ()) -> Corner:
    """Read a corner file of any of :data:`FORMATS` (see :func:`import_corner`)."""
    return import_corner(path, format=format, side=side, defaults=defaults, units=units,
                         skip_checks=skip_checks).corner


def corner_from_text(text: str, format: str, *, source: str = "<upload>",
                     side: str | None = None, defaults: Corner | None = None,
                     units: str | None = None, skip_checks: tuple[str, ...] = ()) -> Corner:
    """Return the corner of a file's text (see :func:`import_text`)."""
    return import_text(text, format, source=source, side=side, defaults=defaults,
                       units=units, skip_checks=skip_checks).corner


def corner_from_bytes(data: bytes, format: str, *, source: str = "<upload>",
                      side: str | None = None, defaults: Corner | None = None,
                      units: str | None = None, skip_checks: tuple[str, ...] = ()) -> Corner:
    """Return the corner of a file's bytes (see :func:`import_bytes`)."""
    return import_bytes(data, format, source=source, side=side, defaults=defaults,
                        units=units, skip_checks=skip_checks).corner


def corner_to_text(corner: Corner, format: str) -> str:
    """Return the text of ``corner`` as a file in ``format`` (any of :data:`TEXT_FORMATS`).

    ``"adams"`` gives a ``.sub`` subsystem file. Coordinates are written as the shortest
    decimals that read back to the same doubles: reading the text gives the same points.
    """
    fmt = _check_format(format, "corner_to_text")
    if fmt == "toml":  # a corner file holds the left corner
        return _corner_file.dumps(corner if corner.side == "left" else corner.mirrored())
    if fmt == "adams":
        return adams.dumps(corner)
    if fmt == "chrono":
        return chrono.dumps(corner)
    if fmt == "csv":
        return table.dumps_csv(corner)
    raise InputError("corner_to_text", "format", fmt, "is binary: use corner_to_bytes")


def corner_to_bytes(corner: Corner, format: str) -> bytes:
    """Return the bytes of ``corner`` as a file in any of :data:`FORMATS`."""
    fmt = _check_format(format, "corner_to_bytes")
    if fmt == "xlsx":
        return table.xlsx_bytes(corner)
    return corner_to_text(corner, fmt).encode("utf-8")


def write_corner(corner: Corner, path: str | os.PathLike[str], *,
                 format: str | None = None) -> Path:
    """Write ``corner`` to ``path`` (atomically) in ``format`` or the extension's format.

    Returns
    -------
    Path
        ``path``.
    """
    fmt = format_of(path, format)
    if fmt == "xlsx":
        return write_bytes(path, table.xlsx_bytes(corner))
    if fmt == "adams":
        file_type = "asy" if Path(path).suffix.lower() == ".asy" else "sub"
        return write_text(path, adams.dumps(corner, file_type))
    return write_text(path, corner_to_text(corner, fmt))


def write_beside(corner_path: str | os.PathLike[str], suffix: str = ".sub") -> Path:
    """Write the corner file ``corner_path`` again beside itself in the format of ``suffix``.

    ``write_beside(out / "chosen.toml")`` writes ``out / "chosen.sub"`` holding exactly the
    coordinates that ``chosen.toml`` holds (whatever precision its writer used).
    """
    source = Path(corner_path)
    return write_corner(read_corner(source), source.with_suffix(suffix))
