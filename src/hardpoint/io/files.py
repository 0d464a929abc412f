"""File input and output.

Output is atomic: a reader never sees a half-written file, a crash never leaves one.
Input errors name the file (:class:`~hardpoint.errors.InputError`), never a raw traceback.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import tempfile
import tomllib
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

from hardpoint.errors import InputError

if TYPE_CHECKING:
    import pandas as pd


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; on success it replaces ``path`` atomically.

    Use it for writers that want a file name (``savefig``, ``write_html``). The temporary
    file keeps the suffix of ``path`` so that format detection by extension still works.
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    # the mark and the process id let a later run remove what a killed one left behind
    # (hardpoint.io.checks.remove_stale_temporaries)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.stem}.hp-tmp-{os.getpid()}-",
                                   suffix=target.suffix, dir=target.parent)
    except OSError as exc:
        raise _naming(exc, target, None) from exc
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        # mkstemp makes the file private (0600); give it the mode a plain open() would
        os.chmod(tmp_path, 0o666 & ~_umask())
        os.replace(tmp_path, target)
    except OSError as exc:
        raise _naming(exc, target, tmp_path) from exc
    finally:
        if tmp_path.exists():
            tmp_path.unlink()


def _naming(exc: OSError, target: Path, tmp: Path | None) -> OSError:
    """``exc`` naming the file being written, not its temporary (a full disk fails in a
    ``write`` that names no file)."""
    if exc.filename is not None and (tmp is None or Path(exc.filename) != tmp):
        return exc
    return type(exc)(exc.errno, exc.strerror or str(exc), str(target))


def write_text(path: str | os.PathLike[str], text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically and return the path."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


def write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically and return the path."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


def utf16_name(data: bytes) -> str | None:
    """``"UTF-16 LE"`` or ``"UTF-16 BE"`` if ``data`` looks like UTF-16 text (a byte-order
    mark, or a zero byte beside each of the first ASCII characters), else None."""
    if data.startswith(b"\xff\xfe"):
        return "UTF-16 LE"
    if data.startswith(b"\xfe\xff"):
        return "UTF-16 BE"
    head = data[:64]
    if len(head) >= 8 and head[1::2].count(0) == len(head[1::2]) and 0 not in head[0::2]:
        return "UTF-16 LE"
    if len(head) >= 8 and head[0::2].count(0) == len(head[0::2]) and 0 not in head[1::2]:
        return "UTF-16 BE"
    return None


def not_utf8(source: str, data: bytes) -> InputError:
    """The refusal of a file that is not UTF-8 text, naming UTF-16 when it is that."""
    utf16 = utf16_name(data)
    reason = (f"the file is {utf16} text; save it as UTF-8" if utf16 else "not UTF-8 text")
    return InputError(source, "<file>", source, f"cannot read: {reason}")


def read_text(path: str | os.PathLike[str]) -> str:
    """Read a UTF-8 text file; a missing or unreadable file is an InputError naming it."""
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        raise InputError(str(path), "<file>", str(path),
                         f"cannot read: {exc.strerror}") from None
    if utf16_name(data) is not None:  # UTF-16 without a byte-order mark decodes as UTF-8
        raise not_utf8(str(path), data)
    try:
        # utf-8-sig: a byte-order mark (as some editors write) is not part of the text
        return data.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise not_utf8(str(path), data) from None


TOO_DEEP = ("nested too deeply (arrays or tables hundreds of levels deep): not a file of "
            "hardpoint")
"""The refusal of a document whose nesting exhausts the parser's recursion."""


def loads_toml(text: str, source: str) -> dict[str, Any]:
    """Parse TOML text; invalid or absurdly nested TOML is an InputError naming ``source``."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(source, "<file>", source, f"not valid TOML: {exc}") from None
    except RecursionError:
        raise InputError(source, "<file>", source, TOO_DEEP) from None
    except ValueError:  # Python reads no integer of more than 4300 digits
        raise InputError(source, "<file>", source, "not valid TOML for hardpoint: an "
                         "integer of thousands of digits") from None


def read_toml(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Read a TOML file; unreadable or invalid TOML is an InputError naming the file."""
    return loads_toml(read_text(path), str(path))


def parse_json_document(text: str, source: str, kind: str,
                        version: int | None = None) -> dict[str, Any]:
    """Parse a JSON document of hardpoint whose ``"kind"`` must be ``kind`` (and whose
    ``"version"`` must be ``version`` when one is given).

    Raises
    ------
    InputError
        If the text is not JSON, not an object, of another kind or of another version.
    """
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(source, "JSON", text[:40], f"not valid JSON ({exc.msg})") from None
    except RecursionError:
        raise InputError(source, "<file>", source, TOO_DEEP) from None
    if not isinstance(data, dict) or data.get("kind") != kind:
        raise InputError(source, "kind", data.get("kind") if isinstance(data, dict) else data,
                         f"must be {kind!r}")
    if version is not None and data.get("version") != version:
        raise InputError(source, "version", data.get("version"),
                         f"this hardpoint reads version {version} of {kind!r} documents; "
                         "write the file again with this version")
    return data


def write_csv(path: str | os.PathLike[str], table: pd.DataFrame, *,
              float_format: str | None = "%.10g") -> Path:
    """Write a pandas table atomically, without its index: each float as ``float_format``
    (None: the shortest text that reads back exactly). Returns the path."""
    target = Path(path)
    with atomic_path(target) as tmp:
        table.to_csv(tmp, index=False, float_format=float_format)
    return target


def write_json(path: str | os.PathLike[str], data: Any) -> Path:
    """Write ``data`` as indented JSON (atomically) and return the path."""
    return write_text(path, json.dumps(data, indent=2) + "\n")


def json_number(value: Any) -> Any:
    """``value`` with NumPy scalars and arrays made plain and non-finite floats as None,
    recursively through dicts, lists and tuples (JSON has no NaN)."""
    if isinstance(value, dict):
        return {str(k): json_number(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [json_number(v) for v in value]
    if hasattr(value, "tolist") and hasattr(value, "dtype"):  # numpy array or scalar
        return json_number(value.tolist())
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
