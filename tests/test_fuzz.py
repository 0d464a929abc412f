"""Fuzz run over every input format, study files and server requests (issue 30, the last
item of the reliability audit; the counts are in docs/limits.md, "Fuzz run").

Seeds are written by ``hardpoint export`` from the lunar-rover preset in every format it
writes (TOML, ADAMS/Car ``.sub``, Chrono ``.json``, CSV, XLSX) and by ``hardpoint study
--init`` (shrunk to a study of a few seconds). Every mutation is made from a seeded
``random.Random``: the cases, and so the counts, are the same on every run.

* generic mutations (byte flips, truncation, deleted and duplicated lines, huge numbers,
  NaN/inf spellings, an empty file, binary junk, very long lines and numbers, deep nesting):
  ``hardpoint sweep`` ends with status 0 or 2, never a traceback, within
  :data:`CASE_LIMIT_S`; a refusal is one line naming the file;
* semantic variants (another length unit over mm values, the frame flipped x -> -x or
  y -> -y, and some genuinely equivalent files): refused, or accepted with the camber and
  toe of the seed's own sweep within 1e-6 deg, never a silently different corner;
* study files: mutated files through ``hardpoint.io.study_file.load`` (and the checks of
  every stage's options), and a handful of whole ``hardpoint study`` runs;
* the real ``hardpoint serve``: a few dozen mutated requests.

The sweeps run in one subprocess (a hang cannot take the test run with it: each case has
an alarm, the subprocess a timeout). ``python -m pytest -q -s tests/test_fuzz.py`` prints
one ``fuzz:`` summary line per group.
"""

from __future__ import annotations

import base64
import contextlib
import csv
import io
import json
import random
import re
import signal
import subprocess
import sys
import time
import traceback
import zipfile
from collections import Counter
from decimal import Decimal
from pathlib import Path
from typing import Any

import pytest

TESTS = Path(__file__).resolve().parent
SRC = TESTS.parent / "src"
SEED = 30
CASE_LIMIT_S = 20.0
"""Wall-clock limit of one case (a sweep of a corner file takes about 0.3 s)."""
STUDY_LIMIT_S = 120.0
"""Wall-clock limit of one whole (shrunk) study run."""
SEEDS = {"toml": "seed.toml", "adams": "seed.sub", "chrono": "seed.json", "csv": "seed.csv",
         "xlsx": "seed.xlsx"}
GENERIC_KINDS = (("flip", 10), ("truncate", 6), ("delete_line", 5), ("duplicate_line", 5),
                 ("huge", 6), ("nonfinite", 6), ("empty", 1), ("junk", 3), ("long_line", 3),
                 ("long_number", 2), ("deep", 3))
"""Generic mutations and how many cases of each per format (50 in all)."""
HUGE = (b"1e308", b"1e400", b"-1e308", b"1e-400", b"9" * 400, b"-" + b"1" * 5000)
NONFINITE = (b"nan", b"NaN", b"-nan", b"+nan", b"inf", b"-inf", b"+inf", b"Infinity",
             b"-Infinity", b"NAN", b"INF", b"1e999", b"-1e999")
NUMBER = re.compile(rb"(?<![\w.])-?\d+(?:\.\d+)?(?:[eE][+-]?\d+)?")
TOLERANCE_DEG = 1e-6
MAX_ERROR_LINE = 600
"""Longest refusal line, characters: it names the file (twice at most, a long temporary
path here), the key and a shortened value, never a value of thousands of characters."""


# ---------------------------------------------------------------- mutations

def _lines_of(fmt: str) -> bytes:
    """What a "line" is in a format: a text line, or a ``<row>`` of the sheet XML."""
    return b"<row " if fmt == "xlsx" else b"\n"


def generic(fmt: str, data: bytes, kind: str, rng: random.Random) -> bytes:
    """``data`` (for XLSX the sheet XML) mutated by ``kind``."""
    if kind == "flip":
        out = bytearray(data)
        for _ in range(rng.randint(1, 4)):
            i = rng.randrange(len(out))
            out[i] ^= rng.randint(1, 255)
        return bytes(out)
    if kind == "truncate":
        return data[:rng.randrange(len(data))]
    if kind in ("delete_line", "duplicate_line"):
        sep = _lines_of(fmt)
        parts = data.split(sep)
        i = rng.randrange(1, len(parts)) if len(parts) > 1 else 0
        if kind == "delete_line":
            del parts[i]
        else:
            parts.insert(i, parts[i])
        return sep.join(parts)
    if kind == "empty":
        return b""
    if kind == "junk":
        return rng.randbytes(rng.choice((1, 64, 4096)))
    if kind == "long_line":
        sep = _lines_of(fmt)
        parts = data.split(sep)
        line = rng.choice((b"x", b"9", b"#", b" ", b"'")) * rng.choice((10_000, 300_000,
                                                                          2_000_000))
        parts.insert(rng.randrange(len(parts) + 1), line)
        return sep.join(parts)
    numbers = list(NUMBER.finditer(data))
    match = rng.choice(numbers)
    if kind == "huge":
        new = rng.choice(HUGE)
    elif kind == "nonfinite":
        new = rng.choice(NONFINITE)
    elif kind == "long_number":
        new = b"1" * rng.choice((5_000, 200_000)) + b".5"
    elif kind == "deep":
        depth = rng.choice((100, 1_000, 5_000, 50_000))
        new = b"[" * depth + b"1" + b"]" * depth
    else:
        raise ValueError(kind)
    return data[:match.start()] + new + data[match.end():]


SHEET = "xl/worksheets/sheet1.xml"


def _xlsx_with_sheet(seed: bytes, sheet: bytes) -> bytes:
    """The workbook ``seed`` with its sheet XML replaced by ``sheet``."""
    out = io.BytesIO()
    with zipfile.ZipFile(io.BytesIO(seed)) as src, zipfile.ZipFile(out, "w") as dst:
        for info in src.infolist():
            dst.writestr(info, sheet if info.filename == SHEET else src.read(info))
    return out.getvalue()


def generic_cases(fmt: str, seed: bytes, rng: random.Random) -> list[tuple[str, bytes]]:
    """The generic mutations of one format's seed: (kind, file content)."""
    cases = []
    for kind, count in GENERIC_KINDS:
        for i in range(count):
            if fmt != "xlsx":
                cases.append((kind, generic(fmt, seed, kind, rng)))
            elif kind in ("empty", "junk") or (kind in ("flip", "truncate") and i % 2 == 0):
                cases.append((f"{kind} (zip)", generic(fmt, seed, kind, rng)))
            else:  # the sheet XML inside an intact zip
                with zipfile.ZipFile(io.BytesIO(seed)) as z:
                    sheet = z.read(SHEET)
                cases.append((f"{kind} (sheet)",
                              _xlsx_with_sheet(seed, generic(fmt, sheet, kind, rng))))
    return cases


def _negated(text: str) -> str:
    return text[1:] if text.startswith("-") else "-" + text


def _scaled(text: str, power_of_ten: int) -> str:
    """The decimal ``text`` divided by 10**power_of_ten, exactly."""
    return str(Decimal(text).scaleb(-power_of_ten))


TOML_POINT = re.compile(r"^(\w+\s*= \[)([^,\]]+), ([^,\]]+), ([^,\]]+)\]", re.M)
ADAMS_POINT = re.compile(r"^('\w+'\s+)('[^']*')(\s+)(\S+)(\s+)(\S+)(\s+)(\S+)$", re.M)


def _edit_toml(text: str, axis: int) -> str:
    def sub(m: re.Match[str]) -> str:
        xyz = [m.group(2), m.group(3), m.group(4)]
        xyz[axis] = _negated(xyz[axis])
        return f"{m.group(1)}{', '.join(xyz)}]"
    return TOML_POINT.sub(sub, text)


def _edit_adams(text: str, edit, symmetry: str | None = None) -> str:
    def sub(m: re.Match[str]) -> str:
        xyz = edit([m.group(4), m.group(6), m.group(8)])
        sym = m.group(2) if symmetry is None else f"'{symmetry}'"
        return (f"{m.group(1)}{sym}{m.group(3)}{xyz[0]}{m.group(5)}{xyz[1]}{m.group(7)}"
                f"{xyz[2]}")
    return ADAMS_POINT.sub(sub, text)


def _flip(axis: int):
    def edit(xyz: list[str]) -> list[str]:
        return [_negated(v) if i == axis else v for i, v in enumerate(xyz)]
    return edit


def _in(power_of_ten: int):
    def edit(xyz: list[str]) -> list[str]:
        return [_scaled(v, power_of_ten) for v in xyz]
    return edit


def _edit_chrono(text: str, edit) -> str:
    doc = json.loads(text)

    def walk(node: Any) -> Any:
        if isinstance(node, dict):
            return {k: (edit(v) if (k.startswith("Location") or k == "COM") else walk(v))
                    for k, v in node.items()}
        return node
    return json.dumps(walk(doc), indent=2)


def _edit_csv(text: str, header: str | None, edit=None) -> str:
    rows = list(csv.reader(io.StringIO(text)))
    if header is not None:
        rows[0] = ["name", *(header.format(axis=a) for a in "xyz")]
    if edit is not None:
        rows[1:] = [[row[0], *edit(row[1:])] for row in rows[1:]]
    out = io.StringIO()
    csv.writer(out, lineterminator="\n").writerows(rows)
    return out.getvalue()


def _edit_xlsx(seed: bytes, header: str | None, edit=None) -> bytes:
    import openpyxl

    book = openpyxl.load_workbook(io.BytesIO(seed))
    sheet = book.active
    assert sheet is not None
    if header is not None:
        for col, axis in zip("BCD", "xyz", strict=True):
            sheet[f"{col}1"] = header.format(axis=axis)
    if edit is not None:
        for row in sheet.iter_rows(min_row=2):
            texts = edit([repr(float(c.value)) for c in row[1:4]])  # type: ignore[arg-type]
            for cell, value in zip(row[1:4], texts, strict=True):
                cell.value = float(value)
    out = io.BytesIO()
    book.save(out)
    return out.getvalue()


def semantic_cases(fmt: str, seed: bytes) -> list[tuple[str, bytes]]:
    """Other units over the same numbers, the frame flipped, and equivalent files."""
    text = seed.decode() if fmt != "xlsx" else ""
    cases: list[tuple[str, str | bytes]] = []
    if fmt == "toml":
        cases += [(f"units {u!r}", text.replace('units = "mm"', f'units = "{u}"'))
                  for u in ("m", "meter", "cm", "inch", "km")]
        cases += [('frame "iso"', text.replace('frame = "adams"', 'frame = "iso"')),
                  ("x -> -x", _edit_toml(text, 0)), ("y -> -y", _edit_toml(text, 1)),
                  ('x -> -x, frame "iso"',
                   _edit_toml(text, 0).replace('frame = "adams"', 'frame = "iso"'))]
    elif fmt == "adams":
        length = "LENGTH  =  'mm'"
        assert length in text
        cases += [(f"LENGTH {u!r}", text.replace(length, f"LENGTH  =  '{u}'"))
                  for u in ("inch", "meter", "cm", "foot", "km")]
        cases += [("LENGTH 'meter', values in m",
                   _edit_adams(text, _in(3)).replace(length, "LENGTH  =  'meter'")),
                  ("LENGTH 'cm', values in cm",
                   _edit_adams(text, _in(1)).replace(length, "LENGTH  =  'cm'")),
                  ("x -> -x", _edit_adams(text, _flip(0))),
                  ("y -> -y", _edit_adams(text, _flip(1))),
                  ("y -> -y, symmetry 'right'", _edit_adams(text, _flip(1), "right")),
                  ("symmetry 'single'", _edit_adams(text, lambda xyz: xyz, "single"))]
    elif fmt == "chrono":
        def times(k: float):
            return lambda xyz: [v * k for v in xyz]
        cases += [("values in mm", _edit_chrono(text, times(1000.0))),
                  ("values in cm", _edit_chrono(text, times(100.0))),
                  ("values in inches", _edit_chrono(text, times(1000.0 / 25.4))),
                  ("x -> -x", _edit_chrono(text, lambda p: [-p[0], p[1], p[2]])),
                  ("y -> -y", _edit_chrono(text, lambda p: [p[0], -p[1], p[2]]))]
    else:
        def variant(header: str | None, edit=None) -> str | bytes:
            return _edit_xlsx(seed, header, edit) if fmt == "xlsx" else \
                _edit_csv(text, header, edit)
        cases += [(f"header {h.format(axis='x')!r}", variant(h))
                  for h in ("{axis}_m", "{axis} [m]", "{axis}_cm", "{axis} (inch)", "{axis}/in",
                            "{axis}_km")]
        cases += [("header 'x' (mm by default)", variant("{axis}")),
                  ("header 'x [m]', values in m", variant("{axis} [m]", _in(3))),
                  ("x -> -x", variant(None, _flip(0))), ("y -> -y", variant(None, _flip(1)))]
    return [(kind, body.encode() if isinstance(body, str) else body) for kind, body in cases]


# ---------------------------------------------------------------- the worker subprocess

class _Timeout(BaseException):
    """Raised by the alarm of a case that ran past its limit."""


def _on_alarm(signum: int, frame: object) -> None:
    raise _Timeout


def _columns(folder: Path) -> dict[str, list[float]] | None:
    table = folder / "sweep.csv"
    if not table.is_file():
        return None
    with table.open() as f:
        rows = list(csv.DictReader(f))
    return {key: [float(r[key]) for r in rows] for key in ("travel_mm", "camber_deg", "toe_deg")}


def _run_case(case: dict[str, Any]) -> dict[str, Any]:
    from hardpoint.cli import main
    from hardpoint.errors import HardpointError

    out, err = io.StringIO(), io.StringIO()
    result: dict[str, Any] = {"id": case["id"], "traceback": False, "hang": False}
    t0 = time.perf_counter()
    signal.setitimer(signal.ITIMER_REAL, case["limit"])
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            if case["mode"] == "cli":
                result["status"] = main(case["argv"])
            else:  # the study file's parsing and every stage's options
                from hardpoint.io.study_file import load
                from hardpoint.pipeline.study import study_stages

                try:
                    study_stages(load(case["file"]), Path(case["out"]))
                    result["status"] = 0
                except HardpointError as exc:
                    result["status"] = 2
                    print(f"error: {exc}", file=sys.stderr)
    except _Timeout:
        result["hang"] = True
        result["status"] = None
    except BaseException:  # what would be a traceback on the terminal
        result["traceback"] = True
        result["status"] = 1
        err.write(traceback.format_exc())
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
    result["elapsed"] = time.perf_counter() - t0
    lines = _error_lines(err.getvalue())
    result["error_lines"] = [ln[:400] for ln in lines]
    result["longest_error_line"] = max(map(len, lines), default=0)
    result["err"] = err.getvalue()[-3000:]
    result["traceback"] = result["traceback"] or "Traceback" in out.getvalue() + err.getvalue()
    if case["mode"] == "cli" and result["status"] == 0 and case.get("columns"):
        result["columns"] = _columns(Path(case["out"]))
    return result


def work(cases_path: str, results_path: str) -> None:
    """Run the cases of ``cases_path`` one after the other; one JSON line each."""
    signal.signal(signal.SIGALRM, _on_alarm)
    cases = json.loads(Path(cases_path).read_text())
    with open(results_path, "a") as sink:
        for case in cases:
            sink.write(json.dumps(_run_case(case)) + "\n")
            sink.flush()


def run_cases(cases: list[dict[str, Any]], folder: Path) -> dict[str, dict[str, Any]]:
    """Run ``cases`` in one subprocess; a case that never reports (the subprocess stuck in
    it past every limit) is a hang."""
    folder.mkdir(parents=True, exist_ok=True)
    cases_path, results_path = folder / "cases.json", folder / "results.jsonl"
    cases_path.write_text(json.dumps(cases))
    results_path.write_text("")
    code = (f"import sys; sys.path[:0] = [{str(SRC)!r}, {str(TESTS)!r}]; import test_fuzz; "
            "test_fuzz.work(sys.argv[1], sys.argv[2])")
    budget = sum(c["limit"] for c in cases) + 60.0
    try:
        subprocess.run([sys.executable, "-c", code, str(cases_path), str(results_path)],
                       timeout=budget, check=False, capture_output=True)
    except subprocess.TimeoutExpired:
        pass
    results = {r["id"]: r for r in map(json.loads, results_path.read_text().splitlines())}
    for case in cases:
        results.setdefault(case["id"], {"id": case["id"], "status": None, "hang": True,
                                        "traceback": False, "elapsed": None, "err": ""})
    return results


# ---------------------------------------------------------------- the corner-file fuzz

@pytest.fixture(scope="module")
def fuzzed(tmp_path_factory: pytest.TempPathFactory
           ) -> tuple[list[dict[str, Any]], dict[str, dict[str, Any]]]:
    """Every corner-file and study-file case and its result."""
    from hardpoint.cli import main

    root = tmp_path_factory.mktemp("fuzz")
    rng = random.Random(SEED)
    cases: list[dict[str, Any]] = []

    def add(group: str, kind: str, body: bytes, suffix: str, *, semantic: bool = False,
            mode: str = "cli", limit: float = CASE_LIMIT_S) -> None:
        n = len(cases)
        path = root / "cases" / f"{n:04d}-{group}{suffix}"
        path.parent.mkdir(exist_ok=True)
        path.write_bytes(body)
        out = root / "out" / f"{n:04d}"
        argv = ["sweep", str(path), "--out", str(out)]
        if mode == "study":
            argv = ["study", str(path), "--out", str(out)]
        cases.append({"id": f"{n:04d}", "group": group, "kind": kind, "semantic": semantic,
                      "file": str(path), "out": str(out), "argv": argv, "limit": limit,
                      "mode": "load" if mode == "load" else "cli",
                      "columns": mode == "cli"})

    seeds = root / "seeds"
    seeds.mkdir()
    with contextlib.redirect_stdout(io.StringIO()):
        for name in SEEDS.values():
            assert main(["export", "--preset", "lunar-rover", "--to", str(seeds / name)]) == 0
        assert main(["study", "--init", str(seeds / "study.toml")]) == 0
    for fmt, name in SEEDS.items():
        seed = (seeds / name).read_bytes()
        suffix = Path(name).suffix
        add(fmt, "seed", seed, suffix)
        for kind, body in generic_cases(fmt, seed, rng):
            add(fmt, kind, body, suffix)
        for kind, body in semantic_cases(fmt, seed):
            add(fmt, kind, body, suffix, semantic=True)

    study = tiny_study((seeds / "study.toml").read_text()).encode()
    add("study", "seed", study, ".toml", mode="load")
    loaded_kinds = []
    for kind, body in generic_cases("study", study, rng):
        add("study", kind, body, ".toml", mode="load")
        loaded_kinds.append(cases[-1])
    results = run_cases(cases, root / "run1")

    # whole study runs: the seed, the first mutants that load to the seed's own settings
    # (a changed comment) and the first mutants refused at load, through `hardpoint study`
    want = _settings(cases[-len(loaded_kinds) - 1]["file"])
    same = [c for c in loaded_kinds if results[c["id"]]["status"] == 0
            and _settings(c["file"]) == want][:2]
    refused = [c for c in loaded_kinds if results[c["id"]]["status"] == 2][:3]
    first = len(cases)
    add("study run", "seed", study, ".toml", mode="study", limit=STUDY_LIMIT_S)
    for c in same + refused:
        add("study run", c["kind"], Path(c["file"]).read_bytes(), ".toml", mode="study",
            limit=STUDY_LIMIT_S)
    results.update(run_cases(cases[first:], root / "run2"))
    return cases, results


def _settings(path: str) -> object:
    """The settings of a study file, read under one name (equal for equal settings)."""
    from hardpoint.io.files import read_toml
    from hardpoint.io.study_file import parse

    return parse(read_toml(path), "study", Path(path).parent)


def tiny_study(text: str) -> str:
    """The default study file shrunk to a run of a few seconds."""
    for old, new in (("points = 241", "points = 21"), ("population = 100", "population = 8"),
                     ("generations = 200", "generations = 2"), ("restarts = 2 ", "restarts = 1 "),
                     ("feasibility_starts = 8 ", "feasibility_starts = 1 "),
                     ("build_ready = true ", "build_ready = false ")):
        assert old in text, old
        text = text.replace(old, new)
    return re.sub(r"^enabled = true", "enabled = false", text, flags=re.M)  # drive, analyses


def _error_lines(err: str) -> list[str]:
    return [ln for ln in err.splitlines() if ": error: " in ln or ln.startswith("error: ")]


def _outcome(case: dict[str, Any], result: dict[str, Any],
             reference: dict[str, list[float]] | None) -> str:
    """refused, accepted, equivalent (a semantic variant with the seed's results),
    silent wrong, traceback, hang, bad status, or a refusal not in one line naming the file."""
    if result["hang"] or (result["elapsed"] or 0.0) > case["limit"]:
        return "hang"
    if result["traceback"]:
        return "traceback"
    if result["status"] == 2:
        lines = result["error_lines"]
        name = Path(case["file"]).name
        one = (len(lines) == 1 and name in lines[0]
               and result["longest_error_line"] <= MAX_ERROR_LINE)
        return "refused" if one else "refusal not one short line"
    if result["status"] != 0:
        return "bad status"
    if not case["semantic"]:
        return "accepted"
    got = result.get("columns")
    assert reference is not None
    same = got is not None and all(
        len(got[k]) == len(reference[k])
        and all(abs(a - b) <= TOLERANCE_DEG for a, b in zip(got[k], reference[k], strict=True))
        for k in reference)
    return "equivalent" if same else "silent wrong"


def _tally(cases: list[dict[str, Any]], results: dict[str, dict[str, Any]], group: str
           ) -> tuple[Counter[str], list[str]]:
    chosen = [c for c in cases if c["group"] == group]
    seed = next(c for c in chosen if c["kind"] == "seed")
    reference = results[seed["id"]].get("columns")
    counts: Counter[str] = Counter()
    problems = []
    for case in chosen:
        result = results[case["id"]]
        outcome = _outcome(case, result, reference)
        counts[outcome] += 1
        counts["cases"] += 1
        counts["semantic"] += case["semantic"]
        if outcome not in ("refused", "accepted", "equivalent"):
            problems.append(f"{case['id']} {case['kind']}: {outcome}: status {result['status']}"
                            f", {result['elapsed']} s: {result['err'][-1500:]}")
    slowest = max((results[c["id"]]["elapsed"] or 0.0) for c in chosen)
    print(f"\nfuzz: {group}: {counts['cases']} cases ({counts['semantic']} semantic): "
          f"{counts['refused']} refused, {counts['accepted']} accepted, "
          f"{counts['equivalent']} equivalent, {counts['silent wrong']} silent wrong, "
          f"{counts['traceback']} tracebacks, {counts['hang']} hangs; slowest {slowest:.2f} s")
    return counts, problems


@pytest.mark.slow
@pytest.mark.parametrize("group", [*SEEDS, "study", "study run"])
def test_fuzz_never_a_traceback_a_hang_or_a_silent_wrong_result(
        fuzzed: tuple[list[dict[str, Any]], dict[str, dict[str, Any]]], group: str) -> None:
    cases, results = fuzzed
    counts, problems = _tally(cases, results, group)
    assert not problems, "\n".join(problems)
    seed = next(c for c in cases if c["group"] == group and c["kind"] == "seed")
    assert results[seed["id"]]["status"] == 0  # the seed itself is accepted
    if group not in ("study", "study run"):
        assert counts["refused"] and counts["accepted"]  # the fuzz reaches both


# ---------------------------------------------------------------- the server

REQUEST_LIMIT_S = 60.0
"""Timeout of one request to the server (the client's socket timeout)."""


def _upload_body(port: int, http: Any, contents: object, filename: object) -> bytes:
    """The page's own upload callback (``state.data``), with these contents and file name."""
    from hardpoint.io.corner_file import load_preset
    from hardpoint.serve import state as edit_state
    from hardpoint.serve.client import COORDINATES, callback_body, find_callback

    status, _kind, text = http(port, "GET", "/_dash-dependencies",
                               {"Host": f"127.0.0.1:{port}"})
    assert status == 200, text[:300]
    state = edit_state.initial(load_preset("lunar-rover"))
    values = {"coord.value": [f"{v:.10g}" for v in state.points.ravel()],
              "state.data": edit_state.to_json(state), "loaded.data": 0,
              "upload.contents": contents, "upload.filename": filename}
    body = callback_body(find_callback(json.loads(text), "state.data"), values,
                         {"coord": COORDINATES, "dv": []}, ["upload.contents"])
    return json.dumps(body).encode()


def _server_requests(port: int, http: Any, sliders: bytes, seeds: dict[str, bytes],
                     rng: random.Random) -> list[tuple[str, str, str, dict[str, str],
                                                       bytes | None, tuple[int, ...]]]:
    """(name, method, path, headers, body, allowed statuses) of every request."""
    from hardpoint.serve.app import MAX_REQUEST_BYTES

    host = {"Host": f"127.0.0.1:{port}"}
    ok = (200, 400, 429)
    update = "/_dash-update-component"
    out: list[tuple[str, str, str, dict[str, str], bytes | None, tuple[int, ...]]] = []
    bad_json = [b"", b"{", b"[]", b"null", b'"x"', b"{}", b"\xff\xfe\x00", b"NaN",
                b'{"output": 1e400}', b"[" * 100_000 + b"]" * 100_000, sliders[:len(sliders) // 2],
                sliders.replace(b'"inputs"', b'"inputs": 1e999, "x"', 1)]
    out += [(f"bad JSON {i}", "POST", update, host, body, ok) for i, body in enumerate(bad_json)]
    for i in range(10):
        out.append((f"flipped sliders body {i}", "POST", update, host,
                    generic("json", sliders, "flip", rng), ok))
    out.append(("oversized body", "POST", update, host, b" " * (MAX_REQUEST_BYTES + 1), (413,)))
    out.append(("oversized upload", "POST", update, host,
                _upload_body(port, http, "data:;base64," + "QUFB" * (MAX_REQUEST_BYTES // 3),
                             "big.toml"), (413,)))
    # uploads: mutated files of every format, base64-encoded as the browser sends them
    for fmt, seed in seeds.items():
        suffix = Path(SEEDS[fmt]).suffix
        bodies = [("seed", seed), *rng.sample(generic_cases(fmt, seed, rng), 3),
                  *rng.sample(semantic_cases(fmt, seed), 2)]
        for kind, data in bodies:
            contents = "data:application/octet-stream;base64," + base64.b64encode(data).decode()
            out.append((f"upload {fmt} {kind}", "POST", update, host,
                        _upload_body(port, http, contents, f"corner{suffix}"), (200,)))
    for name, contents, filename in (
            ("upload, not base64", "data:;base64,@@@@", "c.toml"),
            ("upload, base64 with a byte flipped", "data:;base64," + base64.b64encode(
                seeds["toml"]).decode().replace("A", "*", 1), "c.toml"),
            ("upload without a file name", "data:;base64,QUFB", None),
            ("upload of a number", 12, "c.toml"),
            ("upload of another kind", "data:;base64,QUFB", "c.exe")):
        out.append((name, "POST", update, host, _upload_body(port, http, contents, filename),
                    (200, 400)))
    for header in ("evil.example", "", "x" * 10_000, f"127.0.0.1:{port}:{port}",
                   "[::1", "127.0.0.1:99999999"):
        out.append((f"Host {header[:20]!r}", "GET", "/", {"Host": header}, None, (403, 400)))
    for origin in ("http://evil.example", "null", "http://127.0.0.1:1", "\x00"):
        out.append((f"Origin {origin!r}", "POST", update, {**host, "Origin": origin},
                    sliders, (403,)))
    for path in ("/../../etc/passwd", "/_dash-component-suites/x/../../x.py", "/%00",
                 "/_dash-layout?x=" + "%" * 5_000):
        out.append((f"GET {path[:30]}", "GET", path, host, None, (200, 400, 404)))
    return out


@pytest.mark.slow
def test_fuzz_server_requests_never_a_traceback(tmp_path: Path) -> None:
    from hardpoint.cli import main
    from test_reliability import _http, _sliders_request, _start_server

    with contextlib.redirect_stdout(io.StringIO()):
        for name in SEEDS.values():
            assert main(["export", "--preset", "lunar-rover", "--to", str(tmp_path / name)]) == 0
    seeds = {fmt: (tmp_path / name).read_bytes() for fmt, name in SEEDS.items()}
    log = tmp_path / "server.log"
    proc, port = _start_server(log)
    statuses: Counter[int] = Counter()
    problems = []
    tracebacks = hangs = 0
    try:
        requests = _server_requests(port, _http, _sliders_request(port), seeds,
                                    random.Random(SEED))
        slowest = 0.0
        for name, method, path, headers, body, allowed in requests:
            t0 = time.monotonic()
            try:
                status, _kind, text = _http(port, method, path, headers, body)
            except (ConnectionError, OSError) as exc:  # e.g. the server closed early
                status, text = -1, f"{type(exc).__name__}: {exc}"
            elapsed = time.monotonic() - t0
            slowest = max(slowest, elapsed)
            statuses[status] += 1
            tracebacks += "Traceback" in text
            hangs += elapsed > REQUEST_LIMIT_S
            if status not in allowed or "Traceback" in text or elapsed > REQUEST_LIMIT_S:
                problems.append(f"{name}: {status} in {elapsed:.1f} s: {text[:300]}")
        alive = proc.poll() is None
        assert alive  # still serving
        status, _kind, text = _http(port, "GET", "/_dash-layout", {"Host": f"127.0.0.1:{port}"})
        assert status == 200 and "lca_outer" in text
    finally:
        proc.terminate()
        proc.wait(timeout=30)
    print(f"\nfuzz: server: {len(requests)} requests: "
          + ", ".join(f"{n} x {s}" for s, n in sorted(statuses.items()))
          + f"; {tracebacks} tracebacks, {hangs} hangs; slowest {slowest:.2f} s; "
          f"alive at the end: {alive}")
    assert not problems, "\n".join(problems)
    assert "Traceback" not in log.read_text()
